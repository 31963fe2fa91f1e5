// Lists a SPIR-V module's descriptor bindings (from the shared parser, shader/spirv_module.hpp).
#include "vulkan/spirv_reflect.hpp"

#include "shader/spirv_module.hpp"

namespace nlbt::gpu::vk {

Result<ShaderInterface> reflect_spirv(const std::vector<uint32_t>& code, const std::string& name) {
    namespace sp = shader::spirv;
    const std::optional<sp::Module> parsed = sp::parse(code);
    if (!parsed) return Error::invalid("shader " + name + ": not valid SPIR-V");
    const sp::Module& m = *parsed;
    auto decoration = [](const std::unordered_map<uint32_t, uint32_t>& map, uint32_t id) {
        auto it = map.find(id);
        return it == map.end() ? -1 : int(it->second);
    };

    ShaderInterface out;
    for (const sp::Module::Variable& var : m.variables) {
        if (var.storage == sp::StoragePushConstant) {
            out.push_constants = true;
            continue;
        }
        if (var.storage != sp::StorageUniformConstant && var.storage != sp::StorageUniform &&
            var.storage != sp::StorageBuffer)
            continue;
        const int binding = decoration(m.bindings, var.id), set = decoration(m.sets, var.id);
        const std::string where =
            "shader " + name + ": binding " + std::to_string(binding) + " (set " + std::to_string(set) + ")";
        const uint32_t type_id = m.pointee(var.type);
        if (type_id == 0) continue;
        const uint32_t op = m.type_opcode(type_id);
        if (op == sp::OpTypeArray || op == sp::OpTypeRuntimeArray)
            return Error::invalid(where + " is an array of descriptors, which nlbt does not bind");
        ShaderBinding b;
        b.set = uint32_t(set < 0 ? 0 : set);
        b.binding = uint32_t(binding < 0 ? 0 : binding);
        if (var.storage == sp::StorageUniformConstant) {
            if (op == sp::OpTypeSampledImage) {
                b.type = BindingType::SampledTexture;
            } else if (op == sp::OpTypeImage || op == sp::OpTypeSampler) {
                return Error::invalid(where + " is a separate image or sampler; nlbt binds combined samplers only");
            } else {
                continue;  // not a descriptor nlbt knows (e.g. an acceleration structure: unsupported)
            }
        } else if (var.storage == sp::StorageUniform && m.blocks.count(type_id)) {
            b.type = BindingType::UniformBuffer;
        } else {
            b.type = BindingType::StorageBuffer;
            const size_t members = op == sp::OpTypeStruct ? m.types.at(type_id).size() - 2 : 0;
            auto readonly = m.non_writable_members.find(type_id);
            const size_t readonly_members = readonly == m.non_writable_members.end() ? 0 : readonly->second.size();
            b.writable = !(m.non_writable.count(var.id) || (members > 0 && readonly_members >= members));
        }
        if (binding < 0) return Error::invalid(where + " has no binding decoration");
        out.bindings.push_back(b);
    }
    return out;
}

}  // namespace nlbt::gpu::vk
