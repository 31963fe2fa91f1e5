// Creation and deferred destruction of Vulkan buffers, textures, samplers, shaders and query pools.
#include "vulkan/vulkan_resources.hpp"

#include "shader/shader_compiler.hpp"

namespace nlbt::gpu::vk {

VkFormat to_vk_format(Format format) {
    switch (format) {
        case Format::RGBA8Unorm: return VK_FORMAT_R8G8B8A8_UNORM;
        case Format::RGBA8Srgb: return VK_FORMAT_R8G8B8A8_SRGB;
        case Format::BGRA8Unorm: return VK_FORMAT_B8G8R8A8_UNORM;
        case Format::BGRA8Srgb: return VK_FORMAT_B8G8R8A8_SRGB;
        case Format::RGBA16Float: return VK_FORMAT_R16G16B16A16_SFLOAT;
        case Format::RGBA32Float: return VK_FORMAT_R32G32B32A32_SFLOAT;
        case Format::R32Uint: return VK_FORMAT_R32_UINT;
        case Format::RGBA32Uint: return VK_FORMAT_R32G32B32A32_UINT;
        case Format::D32Float: return VK_FORMAT_D32_SFLOAT;
    }
    return VK_FORMAT_UNDEFINED;
}

namespace {

const char* format_name(Format format) {
    switch (format) {
        case Format::RGBA8Unorm: return "RGBA8Unorm";
        case Format::RGBA8Srgb: return "RGBA8Srgb";
        case Format::BGRA8Unorm: return "BGRA8Unorm";
        case Format::BGRA8Srgb: return "BGRA8Srgb";
        case Format::RGBA16Float: return "RGBA16Float";
        case Format::RGBA32Float: return "RGBA32Float";
        case Format::R32Uint: return "R32Uint";
        case Format::RGBA32Uint: return "RGBA32Uint";
        case Format::D32Float: return "D32Float";
    }
    return "?";
}

std::string quoted(const std::string& name) {
    return name.empty() ? std::string() : " '" + name + "'";
}

}  // namespace

VulkanBuffer::~VulkanBuffer() {
    ctx_->defer([ctx = ctx_.get(), b = buffer, m = memory] {
        ctx->vk.vkDestroyBuffer(ctx->device, b, ctx->allocator);
        ctx->vk.vkFreeMemory(ctx->device, m, ctx->allocator);
    });
}

VulkanTexture::~VulkanTexture() {
    ctx_->defer([ctx = ctx_.get(), i = owns_image ? image : VK_NULL_HANDLE, m = memory, v = view] {
        ctx->vk.vkDestroyImageView(ctx->device, v, ctx->allocator);
        ctx->vk.vkDestroyImage(ctx->device, i, ctx->allocator);
        ctx->vk.vkFreeMemory(ctx->device, m, ctx->allocator);
    });
}

VulkanSampler::~VulkanSampler() {
    ctx_->defer([ctx = ctx_.get(), s = sampler] { ctx->vk.vkDestroySampler(ctx->device, s, ctx->allocator); });
}

VulkanShader::~VulkanShader() {
    // Pipelines made from it keep working without it; nothing on the GPU refers to a module.
    ctx_->vk.vkDestroyShaderModule(ctx_->device, module, ctx_->allocator);
}

PipelineObjects::~PipelineObjects() {
    ctx_->defer([ctx = ctx_.get(), p = pipeline, l = layout, s = set_layout] {
        ctx->vk.vkDestroyPipeline(ctx->device, p, ctx->allocator);
        ctx->vk.vkDestroyPipelineLayout(ctx->device, l, ctx->allocator);
        ctx->vk.vkDestroyDescriptorSetLayout(ctx->device, s, ctx->allocator);
    });
}

VulkanQueryPool::~VulkanQueryPool() {
    ctx_->defer([ctx = ctx_.get(), p = pool] { ctx->vk.vkDestroyQueryPool(ctx->device, p, ctx->allocator); });
}

Result<std::unique_ptr<Buffer>> create_vk_buffer(const std::shared_ptr<Context>& ctx, const BufferDesc& desc) {
    const std::string what = "buffer" + quoted(desc.debug_name) + " of " + std::to_string(desc.size) + " bytes";
    if (desc.size == 0) return Error::invalid("create_buffer: " + what + ": size is 0");
    if ((desc.usage & (BufferUsageStorage | BufferUsageUniform | BufferUsageIndex | BufferUsageIndirect)) == 0)
        return Error::invalid("create_buffer: " + what + ": no usage given");
    auto out = std::make_unique<VulkanBuffer>(ctx, desc);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    if (desc.usage & BufferUsageStorage) info.usage |= VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (desc.usage & BufferUsageUniform) info.usage |= VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
    if (desc.usage & BufferUsageIndex) info.usage |= VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
    if (desc.usage & BufferUsageIndirect) info.usage |= VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkResult r = ctx->vk.vkCreateBuffer(ctx->device, &info, ctx->allocator, &out->buffer);
    if (r != VK_SUCCESS) return vk_error("vkCreateBuffer", r, what);
    VkMemoryRequirements req;
    ctx->vk.vkGetBufferMemoryRequirements(ctx->device, out->buffer, &req);
    auto memory = ctx->allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what.c_str());
    if (!memory) return memory.error();
    out->memory = *memory;
    r = ctx->vk.vkBindBufferMemory(ctx->device, out->buffer, out->memory, 0);
    if (r != VK_SUCCESS) return vk_error("vkBindBufferMemory", r, what);
    ctx->set_name(VK_OBJECT_TYPE_BUFFER, uint64_t(out->buffer), desc.debug_name);
    return std::unique_ptr<Buffer>(std::move(out));
}

Result<std::unique_ptr<Texture>> create_vk_texture(const std::shared_ptr<Context>& ctx, const TextureDesc& desc) {
    const std::string what = "texture" + quoted(desc.debug_name) + " " + std::to_string(desc.width) + "x" +
                             std::to_string(desc.height) + " " + format_name(desc.format);
    const uint32_t max_size = ctx->properties.limits.maxImageDimension2D;
    if (desc.width == 0 || desc.height == 0) return Error::invalid("create_texture: " + what + ": empty size");
    if (desc.width > max_size || desc.height > max_size)
        return Error::invalid("create_texture: " + what + ": larger than the device's limit of " +
                              std::to_string(max_size));
    const bool depth = is_depth_format(desc.format);
    if ((desc.usage & TextureUsageDepthTarget) && !depth)
        return Error::invalid("create_texture: " + what + ": depth-target usage needs a depth format");
    if ((desc.usage & TextureUsageColorTarget) && depth)
        return Error::invalid("create_texture: " + what + ": a depth format cannot be a colour target");

    const VkFormat format = to_vk_format(desc.format);
    VkFormatProperties props;
    ctx->vk.vkGetPhysicalDeviceFormatProperties(ctx->physical_device, format, &props);
    const VkFormatFeatureFlags have = props.optimalTilingFeatures;
    auto need = [&](uint32_t usage, VkFormatFeatureFlags feature, const char* name) -> Status {
        if ((desc.usage & usage) && !(have & feature))
            return Error::runtime("create_texture: " + what + ": the device cannot use this format as " + name);
        return ok();
    };
    NLBT_TRY(need(TextureUsageSampled, VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT, "a sampled texture"));
    NLBT_TRY(need(TextureUsageColorTarget, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT, "a colour target"));
    NLBT_TRY(need(TextureUsageDepthTarget, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT, "a depth target"));

    auto out = std::make_unique<VulkanTexture>(ctx, desc);
    out->aspect = depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    // Transfers both ways always: write_texture and read_texture work on every texture.
    info.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if (desc.usage & TextureUsageSampled) info.usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
    if (desc.usage & TextureUsageColorTarget) info.usage |= VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    if (desc.usage & TextureUsageDepthTarget) info.usage |= VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkResult r = ctx->vk.vkCreateImage(ctx->device, &info, ctx->allocator, &out->image);
    if (r != VK_SUCCESS) return vk_error("vkCreateImage", r, what);
    VkMemoryRequirements req;
    ctx->vk.vkGetImageMemoryRequirements(ctx->device, out->image, &req);
    auto memory = ctx->allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what.c_str());
    if (!memory) return memory.error();
    out->memory = *memory;
    r = ctx->vk.vkBindImageMemory(ctx->device, out->image, out->memory, 0);
    if (r != VK_SUCCESS) return vk_error("vkBindImageMemory", r, what);

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = out->image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {out->aspect, 0, 1, 0, 1};
    r = ctx->vk.vkCreateImageView(ctx->device, &view, ctx->allocator, &out->view);
    if (r != VK_SUCCESS) return vk_error("vkCreateImageView", r, what);
    ctx->set_name(VK_OBJECT_TYPE_IMAGE, uint64_t(out->image), desc.debug_name);
    return std::unique_ptr<Texture>(std::move(out));
}

Result<std::unique_ptr<Texture>> wrap_vk_image(const std::shared_ptr<Context>& ctx, VkImage image,
                                               const TextureDesc& desc, VkImageLayout layout) {
    if (!image) return Error::invalid("wrap_vulkan_image: VK_NULL_HANDLE");
    const bool depth = is_depth_format(desc.format);
    auto out = std::make_unique<VulkanTexture>(ctx, desc);
    out->image = image;
    out->owns_image = false;
    out->aspect = depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
    // Whatever the application did before: its writes are waited for at the first use.
    out->state.layout = layout;
    out->state.write_stages = VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
    out->state.write_access = VK_ACCESS_MEMORY_WRITE_BIT;
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = to_vk_format(desc.format);
    view.subresourceRange = {out->aspect, 0, 1, 0, 1};
    const VkResult r = ctx->vk.vkCreateImageView(ctx->device, &view, ctx->allocator, &out->view);
    if (r != VK_SUCCESS) return vk_error("vkCreateImageView", r, "the application's image " + desc.debug_name);
    return std::unique_ptr<Texture>(std::move(out));
}

Result<std::unique_ptr<Sampler>> create_vk_sampler(const std::shared_ptr<Context>& ctx, const SamplerDesc& desc) {
    auto filter = [](Filter f) { return f == Filter::Linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST; };
    auto address = [](AddressMode m) {
        switch (m) {
            case AddressMode::Repeat: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
            case AddressMode::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
            case AddressMode::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        }
        return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    };
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter(desc.mag_filter);
    info.minFilter = filter(desc.min_filter);
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = address(desc.address_u);
    info.addressModeV = address(desc.address_v);
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    info.maxLod = 0.0f;  // textures have one level
    info.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    auto out = std::make_unique<VulkanSampler>(ctx);
    const VkResult r = ctx->vk.vkCreateSampler(ctx->device, &info, ctx->allocator, &out->sampler);
    if (r != VK_SUCCESS) return vk_error("vkCreateSampler", r, "sampler");
    return std::unique_ptr<Sampler>(std::move(out));
}

Result<std::unique_ptr<Shader>> create_vk_shader(const std::shared_ptr<Context>& ctx, const ShaderDesc& desc) {
    auto compiled = shader::compile(desc.stage, desc.name, desc.source, shader::Target::Vulkan);
    if (!compiled) return compiled.error();
    auto interface = reflect_spirv(compiled->spirv, desc.name);
    if (!interface) return interface.error();
    auto out = std::make_unique<VulkanShader>(ctx, desc.stage);
    out->interface = std::move(interface).value();
    out->name = desc.name;
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = compiled->spirv.size() * sizeof(uint32_t);
    info.pCode = compiled->spirv.data();
    const VkResult r = ctx->vk.vkCreateShaderModule(ctx->device, &info, ctx->allocator, &out->module);
    if (r != VK_SUCCESS) return vk_error("vkCreateShaderModule", r, "shader " + desc.name);
    ctx->set_name(VK_OBJECT_TYPE_SHADER_MODULE, uint64_t(out->module), desc.name);
    return std::unique_ptr<Shader>(std::move(out));
}

Result<std::unique_ptr<QueryPool>> create_vk_query_pool(const std::shared_ptr<Context>& ctx,
                                                        const QueryPoolDesc& desc) {
    if (desc.count == 0) return Error::invalid("create_query_pool: count is 0");
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryCount = desc.count;
    if (desc.type == QueryType::Occlusion) {
        if (!ctx->features.occlusion_query_precise)
            return Error::runtime(
                "create_query_pool: exact occlusion counts need the Vulkan feature occlusionQueryPrecise, which "
                "this device does not offer or the application did not enable");
        info.queryType = VK_QUERY_TYPE_OCCLUSION;
    } else if (desc.type == QueryType::Timestamp) {
        if (ctx->timestamp_valid_bits == 0)
            return Error::runtime("create_query_pool: this device's queue has no timestamps (timestampValidBits 0)");
        info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    } else {
        if (!ctx->features.pipeline_statistics_query)
            return Error::runtime(
                "create_query_pool: fragment-invocation queries need the Vulkan feature pipelineStatisticsQuery, "
                "which this device does not offer or the application did not enable");
        info.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
        info.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT;
    }
    auto out = std::make_unique<VulkanQueryPool>(ctx, desc);
    const VkResult r = ctx->vk.vkCreateQueryPool(ctx->device, &info, ctx->allocator, &out->pool);
    if (r != VK_SUCCESS) return vk_error("vkCreateQueryPool", r, "query pool of " + std::to_string(desc.count));
    return std::unique_ptr<QueryPool>(std::move(out));
}

}  // namespace nlbt::gpu::vk
