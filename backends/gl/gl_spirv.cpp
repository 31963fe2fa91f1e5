// A little SPIR-V reflection: which storage buffers a shader may write, and its stage interface.
#include "gl/gl_objects.hpp"

#include <set>
#include <unordered_map>
#include <unordered_set>

namespace nlbt::gpu::gl {

namespace {

enum : uint32_t {
    OpTypeBool = 20,
    OpTypeInt = 21,
    OpTypeFloat = 22,
    OpTypeVector = 23,
    OpTypeMatrix = 24,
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
    DecorationLocation = 30
};
enum : uint32_t { StorageInput = 1, StorageUniform = 2, StorageOutput = 3, StorageBuffer = 12 };

struct Module {
    std::unordered_map<uint32_t, std::vector<uint32_t>> types;  // id -> the defining instruction
    std::unordered_map<uint32_t, uint32_t> constants;           // id -> first value word
    std::unordered_set<uint32_t> buffer_blocks, non_writable, built_ins, structs_with_built_ins;
    std::unordered_map<uint32_t, std::set<uint32_t>> non_writable_members;
    std::unordered_map<uint32_t, uint32_t> locations;
    struct Variable {
        uint32_t type, id, storage;
    };
    std::vector<Variable> variables;
};

bool parse(const std::vector<uint32_t>& words, Module& m) {
    if (words.size() < 5 || words[0] != 0x07230203u) return false;
    for (size_t i = 5; i < words.size();) {
        const uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size()) return false;
        const uint32_t* w = &words[i];
        if (op == OpDecorate && count >= 3) {
            if (w[2] == DecorationBufferBlock) m.buffer_blocks.insert(w[1]);
            if (w[2] == DecorationNonWritable) m.non_writable.insert(w[1]);
            if (w[2] == DecorationBuiltIn) m.built_ins.insert(w[1]);
            if (w[2] == DecorationLocation && count >= 4) m.locations[w[1]] = w[3];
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
    return true;
}

uint32_t op_of(const std::vector<uint32_t>& instruction) {
    return instruction[0] & 0xffffu;
}

uint32_t pointee(const Module& m, uint32_t pointer_type) {
    auto it = m.types.find(pointer_type);
    return it != m.types.end() && op_of(it->second) == OpTypePointer && it->second.size() >= 4 ? it->second[3] : 0;
}

// A type as GLSL would spell it, enough to compare a vertex output with a fragment input.
std::string type_name(const Module& m, uint32_t id, int depth = 0) {
    auto it = m.types.find(id);
    if (it == m.types.end() || depth > 8) return "?";
    const auto& t = it->second;
    switch (op_of(t)) {
        case OpTypeBool: return "bool";
        case OpTypeInt: return t.size() >= 4 && t[3] ? "int" : "uint";
        case OpTypeFloat: return t.size() >= 3 && t[2] == 64 ? "double" : "float";
        case OpTypeVector: {
            const std::string c = type_name(m, t[2], depth + 1);
            const std::string prefix = c == "float"    ? ""
                                       : c == "double" ? "d"
                                       : c == "int"    ? "i"
                                       : c == "uint"   ? "u"
                                                       : "b";
            return prefix + "vec" + std::to_string(t[3]);
        }
        case OpTypeMatrix: return "mat(" + type_name(m, t[2], depth + 1) + ")x" + std::to_string(t[3]);
        case OpTypeArray: {
            auto c = m.constants.find(t[3]);
            return type_name(m, t[2], depth + 1) + "[" + (c != m.constants.end() ? std::to_string(c->second) : "?") +
                   "]";
        }
        case OpTypeStruct: {
            std::string s = "struct{";
            for (size_t i = 2; i < t.size(); ++i) s += type_name(m, t[i], depth + 1) + ";";
            return s + "}";
        }
        default: return "?";
    }
}

}  // namespace

SpirvFacts reflect_spirv(const std::vector<uint32_t>& words) {
    SpirvFacts facts;
    Module m;
    if (!parse(words, m)) return facts;  // writes_storage stays true: assume the worst
    facts.writes_storage = false;
    facts.has_interface = true;
    for (const Module::Variable& v : m.variables) {
        uint32_t type = pointee(m, v.type);
        if (v.storage == StorageInput || v.storage == StorageOutput) {
            if (m.built_ins.count(v.id) || m.structs_with_built_ins.count(type)) continue;  // gl_Position & co.
            auto location = m.locations.find(v.id);
            if (location == m.locations.end()) continue;  // an interface block: not compared
            auto& side = v.storage == StorageInput ? facts.inputs : facts.outputs;
            side[location->second] = type_name(m, type);
            continue;
        }
        if (v.storage != StorageUniform && v.storage != StorageBuffer) continue;
        while (m.types.count(type) &&
               (op_of(m.types[type]) == OpTypeArray || op_of(m.types[type]) == OpTypeRuntimeArray))
            type = m.types[type][2];
        auto t = m.types.find(type);
        if (t == m.types.end() || op_of(t->second) != OpTypeStruct) continue;
        if (v.storage == StorageUniform && !m.buffer_blocks.count(type)) continue;  // a uniform block
        if (m.non_writable.count(v.id)) continue;
        if (m.non_writable_members[type].size() >= t->second.size() - 2) continue;  // every member readonly
        facts.writes_storage = true;
    }
    return facts;
}

}  // namespace nlbt::gpu::gl
