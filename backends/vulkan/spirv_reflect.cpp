// Walks a SPIR-V module's decorations, types and variables to list its descriptor bindings.
#include "vulkan/spirv_reflect.hpp"

#include <unordered_map>

namespace nlbt::gpu::vk {

namespace {

// The few opcodes, decorations and storage classes of the SPIR-V specification that matter here.
enum : uint32_t {
    OpTypeImage = 25,
    OpTypeSampler = 26,
    OpTypeSampledImage = 27,
    OpTypeArray = 28,
    OpTypeRuntimeArray = 29,
    OpTypeStruct = 30,
    OpTypePointer = 32,
    OpVariable = 59,
    OpDecorate = 71,
    OpMemberDecorate = 72,
};
enum : uint32_t {
    DecorationBlock = 2,
    DecorationBufferBlock = 3,
    DecorationNonWritable = 24,
    DecorationBinding = 33,
    DecorationDescriptorSet = 34
};
enum : uint32_t { StorageUniformConstant = 0, StorageUniform = 2, StoragePushConstant = 9, StorageBuffer = 12 };

struct Id {
    uint32_t opcode = 0;
    std::vector<uint32_t> operands;  // after the result id
    bool block = false, buffer_block = false, non_writable = false;
    uint32_t members = 0, non_writable_members = 0;
    int binding = -1, set = -1;
};

}  // namespace

Result<ShaderInterface> reflect_spirv(const std::vector<uint32_t>& code, const std::string& name) {
    if (code.size() < 5 || code[0] != 0x07230203u) return Error::invalid("shader " + name + ": not SPIR-V");
    std::unordered_map<uint32_t, Id> ids;
    std::vector<uint32_t> variables;
    for (size_t i = 5; i < code.size();) {
        const uint32_t count = code[i] >> 16, op = code[i] & 0xffffu;
        if (count == 0 || i + count > code.size()) return Error::invalid("shader " + name + ": truncated SPIR-V");
        const uint32_t* w = &code[i];
        if (op == OpDecorate && count >= 3) {
            Id& id = ids[w[1]];
            if (w[2] == DecorationBlock) id.block = true;
            if (w[2] == DecorationBufferBlock) id.buffer_block = true;
            if (w[2] == DecorationNonWritable) id.non_writable = true;
            if (w[2] == DecorationBinding && count >= 4) id.binding = int(w[3]);
            if (w[2] == DecorationDescriptorSet && count >= 4) id.set = int(w[3]);
        } else if (op == OpMemberDecorate && count >= 4 && w[3] == DecorationNonWritable) {
            ++ids[w[1]].non_writable_members;
        } else if (op == OpTypeStruct && count >= 2) {
            Id& id = ids[w[1]];
            id.opcode = op;
            id.members = count - 2;
        } else if ((op >= OpTypeImage && op <= OpTypeRuntimeArray) || op == OpTypePointer) {
            Id& id = ids[w[1]];
            id.opcode = op;
            id.operands.assign(w + 2, w + count);
        } else if (op == OpVariable && count >= 4) {
            Id& id = ids[w[2]];
            id.opcode = op;
            id.operands = {w[1], w[3]};  // pointer type, storage class
            variables.push_back(w[2]);
        }
        i += count;
    }

    ShaderInterface out;
    for (uint32_t v : variables) {
        const Id& var = ids[v];
        const uint32_t storage = var.operands[1];
        if (storage == StoragePushConstant) {
            out.push_constants = true;
            continue;
        }
        if (storage != StorageUniformConstant && storage != StorageUniform && storage != StorageBuffer) continue;
        const std::string where =
            "shader " + name + ": binding " + std::to_string(var.binding) + " (set " + std::to_string(var.set) + ")";
        const Id& pointer = ids[var.operands[0]];
        if (pointer.operands.size() < 2) continue;
        uint32_t type_id = pointer.operands[1];
        if (ids[type_id].opcode == OpTypeArray || ids[type_id].opcode == OpTypeRuntimeArray)
            return Error::invalid(where + " is an array of descriptors, which nlbt does not bind");
        const Id& type = ids[type_id];
        ShaderBinding b;
        b.set = uint32_t(var.set < 0 ? 0 : var.set);
        b.binding = uint32_t(var.binding < 0 ? 0 : var.binding);
        if (storage == StorageUniformConstant) {
            if (type.opcode == OpTypeSampledImage) {
                b.type = BindingType::SampledTexture;
            } else if (type.opcode == OpTypeImage || type.opcode == OpTypeSampler) {
                return Error::invalid(where + " is a separate image or sampler; nlbt binds combined samplers only");
            } else {
                continue;  // not a descriptor (e.g. an acceleration structure would land here; unsupported)
            }
        } else if (storage == StorageUniform && type.block) {
            b.type = BindingType::UniformBuffer;
        } else {
            b.type = BindingType::StorageBuffer;
            const bool all_members_readonly = type.members > 0 && type.non_writable_members >= type.members;
            b.writable = !(var.non_writable || all_members_readonly);
        }
        if (var.binding < 0) return Error::invalid(where + " has no binding decoration");
        out.bindings.push_back(b);
    }
    return out;
}

}  // namespace nlbt::gpu::vk
