// Vulkan buffers, textures, samplers, shaders, pipelines and query pools behind the device interface.
#pragma once

#include "vulkan/spirv_reflect.hpp"
#include "vulkan/vulkan_context.hpp"
#include "vulkan/vulkan_tracking.hpp"

#include <array>
#include <memory>

namespace nlbt::gpu::vk {

VkFormat to_vk_format(Format format);

// Each object keeps the Context alive and hands its handles to Context::defer when destroyed, so the
// GPU may still be using it for a while.
class VulkanBuffer final : public Buffer {
public:
    VulkanBuffer(std::shared_ptr<Context> ctx, const BufferDesc& desc) : ctx_(std::move(ctx)), desc_(desc) {}
    ~VulkanBuffer() override;
    const BufferDesc& desc() const override { return desc_; }

    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    mutable ResourceState state;  // queue-order hazard state, updated while encoding

private:
    std::shared_ptr<Context> ctx_;
    BufferDesc desc_;
};

class VulkanTexture final : public Texture {
public:
    VulkanTexture(std::shared_ptr<Context> ctx, const TextureDesc& desc) : ctx_(std::move(ctx)), desc_(desc) {}
    ~VulkanTexture() override;
    const TextureDesc& desc() const override { return desc_; }

    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    bool owns_image = true;       // false: an application's image (wrap_vulkan_image)
    mutable ResourceState state;  // queue-order hazard state, updated while encoding

private:
    std::shared_ptr<Context> ctx_;
    TextureDesc desc_;
};

class VulkanSampler final : public Sampler {
public:
    explicit VulkanSampler(std::shared_ptr<Context> ctx) : ctx_(std::move(ctx)) {}
    ~VulkanSampler() override;
    VkSampler sampler = VK_NULL_HANDLE;

private:
    std::shared_ptr<Context> ctx_;
};

class VulkanShader final : public Shader {
public:
    VulkanShader(std::shared_ptr<Context> ctx, ShaderStage stage) : ctx_(std::move(ctx)), stage_(stage) {}
    ~VulkanShader() override;
    ShaderStage stage() const override { return stage_; }

    VkShaderModule module = VK_NULL_HANDLE;
    ShaderInterface interface;
    std::string name;

private:
    std::shared_ptr<Context> ctx_;
    ShaderStage stage_;
};

// What graphics and compute pipelines share: their Vulkan objects, destroyed once the GPU is done with them,
// and per slot whether the pipeline declares it, its type, and whether a shader may write the buffer there.
class PipelineObjects {
public:
    explicit PipelineObjects(std::shared_ptr<Context> ctx) : ctx_(std::move(ctx)) {}
    ~PipelineObjects();
    PipelineObjects(const PipelineObjects&) = delete;
    PipelineObjects& operator=(const PipelineObjects&) = delete;

    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    std::array<bool, kMaxBindingSlots> used{};
    std::array<BindingType, kMaxBindingSlots> types{};
    std::array<bool, kMaxBindingSlots> writable{};

private:
    std::shared_ptr<Context> ctx_;
};

class VulkanPipeline final : public Pipeline, public PipelineObjects {
public:
    VulkanPipeline(std::shared_ptr<Context> ctx, const GraphicsPipelineDesc& desc)
        : PipelineObjects(std::move(ctx)), desc_(desc) {}
    const GraphicsPipelineDesc& desc() const override { return desc_; }

private:
    GraphicsPipelineDesc desc_;
};

class VulkanComputePipeline final : public ComputePipeline, public PipelineObjects {
public:
    VulkanComputePipeline(std::shared_ptr<Context> ctx, const ComputePipelineDesc& desc)
        : PipelineObjects(std::move(ctx)), desc_(desc) {}
    const ComputePipelineDesc& desc() const override { return desc_; }

private:
    ComputePipelineDesc desc_;
};

class VulkanQueryPool final : public QueryPool {
public:
    VulkanQueryPool(std::shared_ptr<Context> ctx, const QueryPoolDesc& desc) : ctx_(std::move(ctx)), desc_(desc) {}
    ~VulkanQueryPool() override;
    const QueryPoolDesc& desc() const override { return desc_; }

    VkQueryPool pool = VK_NULL_HANDLE;
    uint64_t last_use = 0;  // the fence of the last submission that used it

private:
    std::shared_ptr<Context> ctx_;
    QueryPoolDesc desc_;
};

Result<std::unique_ptr<Buffer>> create_vk_buffer(const std::shared_ptr<Context>& ctx, const BufferDesc& desc);
Result<std::unique_ptr<Texture>> create_vk_texture(const std::shared_ptr<Context>& ctx, const TextureDesc& desc);
Result<std::unique_ptr<Texture>> wrap_vk_image(const std::shared_ptr<Context>& ctx, VkImage image,
                                               const TextureDesc& desc, VkImageLayout layout);
Result<std::unique_ptr<Sampler>> create_vk_sampler(const std::shared_ptr<Context>& ctx, const SamplerDesc& desc);
Result<std::unique_ptr<Shader>> create_vk_shader(const std::shared_ptr<Context>& ctx, const ShaderDesc& desc);
Result<std::unique_ptr<QueryPool>> create_vk_query_pool(const std::shared_ptr<Context>& ctx, const QueryPoolDesc& desc);
// In vulkan_pipeline.cpp.
Result<std::unique_ptr<Pipeline>> create_vk_pipeline(const std::shared_ptr<Context>& ctx,
                                                     const GraphicsPipelineDesc& desc);
Result<std::unique_ptr<ComputePipeline>> create_vk_compute_pipeline(const std::shared_ptr<Context>& ctx,
                                                                    const ComputePipelineDesc& desc);

}  // namespace nlbt::gpu::vk
