// A SPIR-V module read into the few facts backends need (types, decorations, variables): one parser for both APIs.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace nlbt::shader::spirv {

// The opcodes, decorations and storage classes of the SPIR-V specification that the backends look at.
enum : uint32_t {
    OpTypeBool = 20,
    OpTypeInt = 21,
    OpTypeFloat = 22,
    OpTypeVector = 23,
    OpTypeMatrix = 24,
    OpTypeImage = 25,
    OpTypeSampler = 26,
    OpTypeSampledImage = 27,
    OpTypeArray = 28,
    OpTypeRuntimeArray = 29,
    OpTypeStruct = 30,
    OpTypePointer = 32,
    OpConstant = 43,
    OpVariable = 59,
    OpDecorate = 71,
    OpMemberDecorate = 72,
};
enum : uint32_t {
    DecorationBlock = 2,
    DecorationBufferBlock = 3,
    DecorationBuiltIn = 11,
    DecorationNonWritable = 24,
    DecorationLocation = 30,
    DecorationBinding = 33,
    DecorationDescriptorSet = 34,
};
enum : uint32_t {
    StorageUniformConstant = 0,
    StorageInput = 1,
    StorageUniform = 2,
    StorageOutput = 3,
    StoragePushConstant = 9,
    StorageBuffer = 12,
};

struct Module {
    std::unordered_map<uint32_t, std::vector<uint32_t>> types;  // result id -> its whole defining instruction
    std::unordered_map<uint32_t, uint32_t> constants;           // id -> first value word
    std::unordered_set<uint32_t> blocks, buffer_blocks, non_writable, built_ins, structs_with_built_ins;
    std::unordered_map<uint32_t, std::set<uint32_t>> non_writable_members;  // struct id -> member indices
    std::unordered_map<uint32_t, uint32_t> locations, bindings, sets;
    struct Variable {
        uint32_t type = 0, id = 0, storage = 0;
    };
    std::vector<Variable> variables;

    static uint32_t opcode(const std::vector<uint32_t>& instruction) { return instruction[0] & 0xffffu; }
    // The opcode of type `id`, 0 when unknown.
    uint32_t type_opcode(uint32_t id) const;
    // What a pointer type points to, 0 when `pointer_type` is no pointer.
    uint32_t pointee(uint32_t pointer_type) const;
};

// nullopt when the words are not a well-formed SPIR-V module.
std::optional<Module> parse(const std::vector<uint32_t>& words);

}  // namespace nlbt::shader::spirv
