// The glslang front end: every built-in shader compiles for every target; errors name file and line.
#include "shader/shader_compiler.hpp"

#include <doctest/doctest.h>

using namespace nlbt;

static gpu::ShaderStage stage_of(const std::string& name) {
    return name.ends_with(".vert") ? gpu::ShaderStage::Vertex : gpu::ShaderStage::Fragment;
}

TEST_CASE("every built-in shader compiles for Vulkan, GL SPIR-V and GL GLSL") {
    int stages = 0;
    for (const std::string& name : shader::library_files()) {
        if (!name.ends_with(".vert") && !name.ends_with(".frag")) continue;
        ++stages;
        for (auto target : {shader::Target::Vulkan, shader::Target::OpenGLSpirv, shader::Target::OpenGLGlsl}) {
            auto r = shader::compile(stage_of(name), name, "", target);
            INFO(name << " target " << int(target));
            REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
            if (target == shader::Target::OpenGLGlsl) {
                CHECK(r->glsl.rfind("#version 450", 0) == 0);
                CHECK(r->glsl.find("GL_GOOGLE_include_directive") == std::string::npos);
            } else {
                REQUIRE(r->spirv.size() > 5);
                CHECK(r->spirv[0] == 0x07230203u);  // SPIR-V magic
            }
        }
    }
    CHECK(stages >= 2);
}

TEST_CASE("a compile error names the file and the line") {
    const std::string src = "#version 450\nvoid main() {\n  float x = undefined_thing;\n}\n";
    auto r = shader::compile(gpu::ShaderStage::Fragment, "broken.frag", src, shader::Target::Vulkan);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("broken.frag:3") != std::string::npos);
    CHECK(r.error().message.find("undefined_thing") != std::string::npos);
}

TEST_CASE("an error inside an included file names that file") {
    const std::string src = "#version 450\n#extension GL_GOOGLE_include_directive : require\n"
                            "#include \"shared/bindings.h\"\nvoid main() { int y = NLBT_SLOT_FRAME + nope; }\n";
    auto r = shader::compile(gpu::ShaderStage::Fragment, "user.frag", src, shader::Target::OpenGLSpirv);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("user.frag:4") != std::string::npos);
    auto missing = shader::compile(gpu::ShaderStage::Fragment, "passes/none.frag", "", shader::Target::Vulkan);
    REQUIRE_FALSE(missing.has_value());
    CHECK(missing.error().message.find("passes/none.frag") != std::string::npos);
}
