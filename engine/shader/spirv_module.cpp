// Reads SPIR-V instructions into a Module: decorations, types, constants and variables, nothing else.
#include "shader/spirv_module.hpp"

namespace nlbt::shader::spirv {

uint32_t Module::type_opcode(uint32_t id) const {
    auto it = types.find(id);
    return it == types.end() ? 0 : opcode(it->second);
}

uint32_t Module::pointee(uint32_t pointer_type) const {
    auto it = types.find(pointer_type);
    return it != types.end() && opcode(it->second) == OpTypePointer && it->second.size() >= 4 ? it->second[3] : 0;
}

std::optional<Module> parse(const std::vector<uint32_t>& words) {
    if (words.size() < 5 || words[0] != 0x07230203u) return std::nullopt;
    Module m;
    for (size_t i = 5; i < words.size();) {
        const uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size()) return std::nullopt;
        const uint32_t* w = &words[i];
        if (op == OpDecorate && count >= 3) {
            if (w[2] == DecorationBlock) m.blocks.insert(w[1]);
            if (w[2] == DecorationBufferBlock) m.buffer_blocks.insert(w[1]);
            if (w[2] == DecorationNonWritable) m.non_writable.insert(w[1]);
            if (w[2] == DecorationBuiltIn) m.built_ins.insert(w[1]);
            if (count >= 4) {
                if (w[2] == DecorationLocation) m.locations[w[1]] = w[3];
                if (w[2] == DecorationBinding) m.bindings[w[1]] = w[3];
                if (w[2] == DecorationDescriptorSet) m.sets[w[1]] = w[3];
            }
        } else if (op == OpMemberDecorate && count >= 4) {
            if (w[3] == DecorationNonWritable) m.non_writable_members[w[1]].insert(w[2]);
            if (w[3] == DecorationBuiltIn) m.structs_with_built_ins.insert(w[1]);
        } else if (op >= OpTypeBool && op <= OpTypePointer && count >= 2) {
            m.types[w[1]] = std::vector<uint32_t>(w, w + count);
        } else if (op == OpConstant && count >= 4) {
            m.constants[w[2]] = w[3];
        } else if (op == OpVariable && count >= 4) {
            m.variables.push_back({w[1], w[2], w[3]});
        }
        i += count;
    }
    return m;
}

}  // namespace nlbt::shader::spirv
