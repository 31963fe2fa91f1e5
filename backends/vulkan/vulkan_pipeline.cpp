// Graphics pipelines for dynamic rendering: one push-descriptor set at set 0, push constants, no vertex input.
#include "vulkan/vulkan_resources.hpp"

namespace nlbt::gpu::vk {

namespace {

VkCompareOp to_vk(CompareOp op) {
    switch (op) {
        case CompareOp::Never: return VK_COMPARE_OP_NEVER;
        case CompareOp::Less: return VK_COMPARE_OP_LESS;
        case CompareOp::LessOrEqual: return VK_COMPARE_OP_LESS_OR_EQUAL;
        case CompareOp::Greater: return VK_COMPARE_OP_GREATER;
        case CompareOp::GreaterOrEqual: return VK_COMPARE_OP_GREATER_OR_EQUAL;
        case CompareOp::Equal: return VK_COMPARE_OP_EQUAL;
        case CompareOp::Always: return VK_COMPARE_OP_ALWAYS;
    }
    return VK_COMPARE_OP_ALWAYS;
}

VkDescriptorType to_vk(BindingType type) {
    switch (type) {
        case BindingType::UniformBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case BindingType::StorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case BindingType::SampledTexture: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

const char* type_name(BindingType type) {
    switch (type) {
        case BindingType::UniformBuffer: return "a uniform buffer";
        case BindingType::StorageBuffer: return "a storage buffer";
        case BindingType::SampledTexture: return "a sampled texture";
    }
    return "?";
}

// The slots of a pipeline against what its shaders declare, so that a mismatch is an error naming the
// slot instead of a validation-layer message at draw time. Fills used / types / writable per slot.
Status check_slots(const Context& ctx, const std::vector<BindingDesc>& bindings,
                   std::initializer_list<const Shader*> shaders, uint32_t push_constant_bytes, const std::string& where,
                   PipelineObjects& out) {
    if (push_constant_bytes > kMaxPushConstantBytes || push_constant_bytes % 4 != 0)
        return Error::invalid(where + ": push_constant_bytes " + std::to_string(push_constant_bytes) + " (at most " +
                              std::to_string(kMaxPushConstantBytes) + ", a multiple of 4)");
    std::array<const BindingDesc*, kMaxBindingSlots> slots{};
    for (const BindingDesc& b : bindings) {
        if (b.slot >= kMaxBindingSlots)
            return Error::invalid(where + ": slot " + std::to_string(b.slot) + " out of range (< " +
                                  std::to_string(kMaxBindingSlots) + ")");
        if (slots[b.slot]) return Error::invalid(where + ": slot " + std::to_string(b.slot) + " given twice");
        slots[b.slot] = &b;
        out.used[b.slot] = true;
        out.types[b.slot] = b.type;
    }
    for (const Shader* s : shaders) {
        const auto& shader = static_cast<const VulkanShader&>(*s);
        if (shader.interface.push_constants && push_constant_bytes == 0)
            return Error::invalid(where + ": shader " + shader.name +
                                  " declares push constants but push_constant_bytes is 0");
        for (const ShaderBinding& b : shader.interface.bindings) {
            const std::string slot = "shader " + shader.name + " binding " + std::to_string(b.binding);
            if (b.set != 0)
                return Error::invalid(where + ": " + slot + " is in set " + std::to_string(b.set) +
                                      "; nlbt binds set 0 only");
            if (b.binding >= kMaxBindingSlots || !slots[b.binding])
                return Error::invalid(where + ": " + slot + " is not among the pipeline's bindings");
            if (slots[b.binding]->type != b.type)
                return Error::invalid(where + ": " + slot + " is " + type_name(b.type) + " in the shader but " +
                                      type_name(slots[b.binding]->type) + " in the pipeline");
            if (b.writable) {
                const ShaderStage stage = s->stage();
                if ((stage == ShaderStage::Vertex && !ctx.features.vertex_stores) ||
                    (stage == ShaderStage::Fragment && !ctx.features.fragment_stores))
                    return Error::runtime(
                        where + ": " + slot + " is a writable storage buffer, which needs " +
                        (stage == ShaderStage::Vertex ? "vertexPipelineStoresAndAtomics" : "fragmentStoresAndAtomics") +
                        " (absent or not enabled); declare it readonly if it is only read");
                out.writable[b.binding] = true;
            }
        }
    }
    return ok();
}

Status check(const Context& ctx, const GraphicsPipelineDesc& d, const std::string& where, VulkanPipeline& out) {
    if (!d.vertex || !d.fragment) return Error::invalid(where + ": needs a vertex and a fragment shader");
    if (d.vertex->stage() != ShaderStage::Vertex || d.fragment->stage() != ShaderStage::Fragment)
        return Error::invalid(where + ": shader stages swapped");
    if (d.color_formats.size() > ctx.properties.limits.maxColorAttachments)
        return Error::invalid(where + ": more colour attachments than the device's " +
                              std::to_string(ctx.properties.limits.maxColorAttachments));
    for (Format f : d.color_formats)
        if (is_depth_format(f)) return Error::invalid(where + ": a depth format among the colour formats");
    if (d.has_depth && !is_depth_format(d.depth_format))
        return Error::invalid(where + ": depth_format is not a depth format");
    return check_slots(ctx, d.bindings, {d.vertex, d.fragment}, d.push_constant_bytes, where, out);
}

// One push-descriptor set layout at set 0 and the push-constant range, for `stages`.
Status make_layout(const Context& ctx, const std::vector<BindingDesc>& slots, uint32_t push_constant_bytes,
                   VkShaderStageFlags stages, const std::string& where, VkDescriptorSetLayout& set_layout,
                   VkPipelineLayout& layout) {
    const auto& vk = ctx.vk;
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (const BindingDesc& b : slots) bindings.push_back({b.slot, to_vk(b.type), 1, stages, nullptr});
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = uint32_t(bindings.size());
    set_info.pBindings = bindings.data();
    VkResult r = vk.vkCreateDescriptorSetLayout(ctx.device, &set_info, ctx.allocator, &set_layout);
    if (r != VK_SUCCESS) return vk_error("vkCreateDescriptorSetLayout", r, where);

    const VkPushConstantRange push{stages, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout;
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &push;
    r = vk.vkCreatePipelineLayout(ctx.device, &layout_info, ctx.allocator, &layout);
    if (r != VK_SUCCESS) return vk_error("vkCreatePipelineLayout", r, where);
    return ok();
}

}  // namespace

Result<std::unique_ptr<Pipeline>> create_vk_pipeline(const std::shared_ptr<Context>& ctx,
                                                     const GraphicsPipelineDesc& d) {
    const std::string where = "create_pipeline" + (d.debug_name.empty() ? std::string() : " '" + d.debug_name + "'");
    auto out = std::make_unique<VulkanPipeline>(ctx, d);
    NLBT_TRY(check(*ctx, d, where, *out));
    const auto& vk = ctx->vk;
    NLBT_TRY(make_layout(*ctx, d.bindings, d.push_constant_bytes,
                         VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, where, out->set_layout,
                         out->layout));
    VkResult r = VK_SUCCESS;

    VkPipelineShaderStageCreateInfo shader_stages[2]{};
    shader_stages[0] = {
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,      VK_SHADER_STAGE_VERTEX_BIT,
        static_cast<const VulkanShader*>(d.vertex)->module,  "main",  nullptr};
    shader_stages[1] = {
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,  nullptr, 0,      VK_SHADER_STAGE_FRAGMENT_BIT,
        static_cast<const VulkanShader*>(d.fragment)->module, "main",  nullptr};

    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = d.cull == CullMode::Back    ? VK_CULL_MODE_BACK_BIT
                      : d.cull == CullMode::Front ? VK_CULL_MODE_FRONT_BIT
                                                  : VK_CULL_MODE_NONE;
    // With a positive-height viewport, Vulkan's framebuffer y runs down the picture, so its
    // counter-clockwise is the interface's "counter-clockwise as seen on the picture".
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = d.has_depth && d.depth_test;
    depth.depthWriteEnable = d.has_depth && d.depth_write;
    depth.depthCompareOp = to_vk(d.depth_compare);
    std::vector<VkPipelineColorBlendAttachmentState> blend(d.color_formats.size());
    for (auto& b : blend)
        b.colorWriteMask =
            VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo blend_state{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend_state.attachmentCount = uint32_t(blend.size());
    blend_state.pAttachments = blend.data();
    const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;

    std::vector<VkFormat> color_formats;
    for (Format f : d.color_formats) color_formats.push_back(to_vk_format(f));
    VkPipelineRenderingCreateInfoKHR rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO_KHR};
    rendering.colorAttachmentCount = uint32_t(color_formats.size());
    rendering.pColorAttachmentFormats = color_formats.data();
    rendering.depthAttachmentFormat = d.has_depth ? to_vk_format(d.depth_format) : VK_FORMAT_UNDEFINED;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = shader_stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend_state;
    info.pDynamicState = &dynamic;
    info.layout = out->layout;
    r = vk.vkCreateGraphicsPipelines(ctx->device, VK_NULL_HANDLE, 1, &info, ctx->allocator, &out->pipeline);
    if (r != VK_SUCCESS) return vk_error("vkCreateGraphicsPipelines", r, where);
    ctx->set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(out->pipeline), d.debug_name);
    return std::unique_ptr<Pipeline>(std::move(out));
}

Result<std::unique_ptr<ComputePipeline>> create_vk_compute_pipeline(const std::shared_ptr<Context>& ctx,
                                                                    const ComputePipelineDesc& d) {
    const std::string where =
        "create_compute_pipeline" + (d.debug_name.empty() ? std::string() : " '" + d.debug_name + "'");
    if (!d.compute || d.compute->stage() != ShaderStage::Compute)
        return Error::invalid(where + ": needs a compute shader");
    auto out = std::make_unique<VulkanComputePipeline>(ctx, d);
    NLBT_TRY(check_slots(*ctx, d.bindings, {d.compute}, d.push_constant_bytes, where, *out));
    NLBT_TRY(make_layout(*ctx, d.bindings, d.push_constant_bytes, VK_SHADER_STAGE_COMPUTE_BIT, where, out->set_layout,
                         out->layout));
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,      VK_SHADER_STAGE_COMPUTE_BIT,
                  static_cast<const VulkanShader*>(d.compute)->module, "main",  nullptr};
    info.layout = out->layout;
    const VkResult r =
        ctx->vk.vkCreateComputePipelines(ctx->device, VK_NULL_HANDLE, 1, &info, ctx->allocator, &out->pipeline);
    if (r != VK_SUCCESS) return vk_error("vkCreateComputePipelines", r, where);
    ctx->set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(out->pipeline), d.debug_name);
    return std::unique_ptr<ComputePipeline>(std::move(out));
}

}  // namespace nlbt::gpu::vk
