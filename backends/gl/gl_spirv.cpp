// A little SPIR-V reflection (on the shared parser): which storage buffers a shader may write, and its stage interface.
#include "gl/gl_objects.hpp"

#include "shader/spirv_module.hpp"

#include <optional>

namespace nlbt::gpu::gl {

namespace {

namespace sp = shader::spirv;
using sp::Module;

// A type as GLSL would spell it, enough to compare a vertex output with a fragment input.
std::string type_name(const Module& m, uint32_t id, int depth = 0) {
    auto it = m.types.find(id);
    if (it == m.types.end() || depth > 8) return "?";
    const auto& t = it->second;
    switch (Module::opcode(t)) {
        case sp::OpTypeBool: return "bool";
        case sp::OpTypeInt: return t.size() >= 4 && t[3] ? "int" : "uint";
        case sp::OpTypeFloat: return t.size() >= 3 && t[2] == 64 ? "double" : "float";
        case sp::OpTypeVector: {
            const std::string c = type_name(m, t[2], depth + 1);
            const std::string prefix = c == "float"    ? ""
                                       : c == "double" ? "d"
                                       : c == "int"    ? "i"
                                       : c == "uint"   ? "u"
                                                       : "b";
            return prefix + "vec" + std::to_string(t[3]);
        }
        case sp::OpTypeMatrix: return "mat(" + type_name(m, t[2], depth + 1) + ")x" + std::to_string(t[3]);
        case sp::OpTypeArray: {
            auto c = m.constants.find(t[3]);
            return type_name(m, t[2], depth + 1) + "[" + (c != m.constants.end() ? std::to_string(c->second) : "?") +
                   "]";
        }
        case sp::OpTypeStruct: {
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
    const std::optional<Module> parsed = sp::parse(words);
    if (!parsed) return facts;  // writes_storage stays true: assume the worst
    const Module& m = *parsed;
    facts.writes_storage = false;
    facts.has_interface = true;
    for (const Module::Variable& v : m.variables) {
        uint32_t type = m.pointee(v.type);
        if (v.storage == sp::StorageInput || v.storage == sp::StorageOutput) {
            if (m.built_ins.count(v.id) || m.structs_with_built_ins.count(type)) continue;  // gl_Position & co.
            auto location = m.locations.find(v.id);
            if (location == m.locations.end()) continue;  // an interface block: not compared
            auto& side = v.storage == sp::StorageInput ? facts.inputs : facts.outputs;
            side[location->second] = type_name(m, type);
            continue;
        }
        if (v.storage != sp::StorageUniform && v.storage != sp::StorageBuffer) continue;
        while (m.type_opcode(type) == sp::OpTypeArray || m.type_opcode(type) == sp::OpTypeRuntimeArray)
            type = m.types.at(type)[2];
        auto t = m.types.find(type);
        if (t == m.types.end() || Module::opcode(t->second) != sp::OpTypeStruct) continue;
        if (v.storage == sp::StorageUniform && !m.buffer_blocks.count(type)) continue;  // a uniform block
        if (m.non_writable.count(v.id)) continue;
        auto readonly = m.non_writable_members.find(type);
        const size_t readonly_members = readonly == m.non_writable_members.end() ? 0 : readonly->second.size();
        if (readonly_members >= t->second.size() - 2) continue;  // every member readonly
        facts.writes_storage = true;
    }
    return facts;
}

}  // namespace nlbt::gpu::gl
