// glslang front end shared by both backends: one GLSL source, a short prelude per target.
#include "shader/shader_compiler.hpp"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <mutex>
#include <sstream>

namespace nlbt::shader {

std::string variant_source(const std::string& include, const std::vector<std::string>& defines) {
    std::string s = "#version 450\n#extension GL_GOOGLE_include_directive : require\n";
    for (const std::string& d : defines) s += "#define " + d + "\n";
    return s + "#include \"" + include + "\"\n";
}

std::string prelude(Target target) {
    std::string p;
    if (target == Target::Vulkan) {
        p += "#define NLBT_VULKAN 1\n";
        p += "#define NLBT_VERTEX_INDEX gl_VertexIndex\n";
        p += "#define NLBT_SET_BINDING(slot) set = 0, binding = slot\n";
        p += "#define NLBT_PUSH_CONSTANTS layout(push_constant) uniform\n";
    } else {
        p += "#define NLBT_OPENGL 1\n";
        p += "#define NLBT_VERTEX_INDEX gl_VertexID\n";
        p += "#define NLBT_SET_BINDING(slot) binding = slot\n";
        p += "#define NLBT_PUSH_CONSTANTS layout(std140, binding = " + std::to_string(gpu::kPushConstantSlot) +
             ") uniform\n";
    }
    return p;
}

namespace {

std::string directory_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Resolves #include "x" against the including file's folder, then against shaders/ itself.
class LibraryIncluder : public glslang::TShader::Includer {
public:
    IncludeResult* includeLocal(const char* header, const char* includer, size_t) override {
        const std::string relative = directory_of(includer) + header;
        if (const std::string* text = find_library_file(relative)) return make(relative, *text);
        return includeSystem(header, includer, 0);
    }
    IncludeResult* includeSystem(const char* header, const char*, size_t) override {
        if (const std::string* text = find_library_file(header)) return make(header, *text);
        return nullptr;
    }
    void releaseInclude(IncludeResult* result) override { delete result; }

private:
    static IncludeResult* make(const std::string& name, const std::string& text) {
        return new IncludeResult(name, text.data(), text.size(), nullptr);
    }
};

EShLanguage language(gpu::ShaderStage stage) {
    switch (stage) {
        case gpu::ShaderStage::Vertex: return EShLangVertex;
        case gpu::ShaderStage::Fragment: return EShLangFragment;
        case gpu::ShaderStage::Compute: return EShLangCompute;
    }
    return EShLangVertex;
}

// glslang's messages start with "ERROR: " and carry "file:line:"; keep the useful lines only.
std::string tidy_log(const std::string& log) {
    std::istringstream in(log);
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.empty() || line.find("compilation terminated") != std::string::npos) continue;
        if (line.rfind("ERROR: ", 0) == 0) line = line.substr(7);
        if (line.find("errors generated") != std::string::npos || line.find("error(s) generated") != std::string::npos)
            continue;
        if (!out.empty()) out += "; ";
        out += line;
    }
    return out.empty() ? log : out;
}

// Mesa's GLSL compiler knows neither GL_GOOGLE_include_directive nor named #line directives.
std::string strip_for_driver(const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.rfind("#extension GL_GOOGLE_include_directive", 0) == 0) continue;
        if (line.rfind("#extension GL_GOOGLE_cpp_style_line_directive", 0) == 0) continue;
        if (line.rfind("#line", 0) == 0) continue;
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        out += line;
        out += '\n';
    }
    return out;
}

std::once_flag g_init;

}  // namespace

Result<Compiled> compile(gpu::ShaderStage stage, const std::string& name, const std::string& source, Target target) {
    std::call_once(g_init, [] { glslang::InitializeProcess(); });

    const std::string* text = &source;
    if (source.empty()) {
        text = find_library_file(name);
        if (!text) return Error::invalid("shader " + name + ": no such file in the shader library");
    }

    const EShLanguage lang = language(stage);
    glslang::TShader shader(lang);
    const char* strings[] = {text->c_str()};
    const int lengths[] = {int(text->size())};
    const char* names[] = {name.c_str()};
    shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
    const std::string pre = prelude(target);
    shader.setPreamble(pre.c_str());
    if (target == Target::Vulkan) {
        shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
        shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
        shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
    } else {
        shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientOpenGL, 100);
        shader.setEnvClient(glslang::EShClientOpenGL, glslang::EShTargetOpenGL_450);
        shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
    }

    const auto messages =
        EShMessages(EShMsgDefault | EShMsgSpvRules | (target == Target::Vulkan ? EShMsgVulkanRules : EShMsgDefault));
    LibraryIncluder includer;
    const TBuiltInResource* resources = GetDefaultResources();

    Compiled out;
    if (target == Target::OpenGLGlsl) {
        std::string preprocessed;
        if (!shader.preprocess(resources, 450, ECoreProfile, false, false, messages, &preprocessed, includer))
            return Error::invalid("shader " + tidy_log(shader.getInfoLog()));
        // Macros (the prelude's included) are expanded by now; the driver gets plain GLSL 450.
        out.glsl = strip_for_driver(preprocessed);
        // Also parse it, so that errors surface here with file and line rather than in the driver's log.
        if (!shader.parse(resources, 450, ECoreProfile, false, false, messages, includer))
            return Error::invalid("shader " + tidy_log(shader.getInfoLog()));
        return out;
    }

    if (!shader.parse(resources, 450, ECoreProfile, false, false, messages, includer))
        return Error::invalid("shader " + tidy_log(shader.getInfoLog()));
    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) return Error::invalid("shader " + name + ": link: " + tidy_log(program.getInfoLog()));
    glslang::SpvOptions options;
    options.generateDebugInfo = false;
    options.validate = true;
    spv::SpvBuildLogger logger;
    glslang::GlslangToSpv(*program.getIntermediate(lang), out.spirv, &logger, &options);
    if (out.spirv.empty())
        return Error::invalid("shader " + name + ": SPIR-V generation failed: " + logger.getAllMessages());
    return out;
}

}  // namespace nlbt::shader
