// GL shader objects (SPIR-V or driver GLSL) and programs, checked against the pipeline's bindings.
#include "gl/gl_objects.hpp"
#include "shader/shader_compiler.hpp"

#include <optional>
#include <set>

namespace nlbt::gpu::gl {

namespace {

std::string shader_log(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

std::string program_log(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    for (char& c : log)
        if (c == '\n') c = ' ';
    return log;
}

bool is_sampler_type(GLint type) {
    switch (type) {
        case GL_SAMPLER_1D:
        case GL_SAMPLER_2D:
        case GL_SAMPLER_3D:
        case GL_SAMPLER_CUBE:
        case GL_SAMPLER_2D_SHADOW:
        case GL_SAMPLER_2D_ARRAY:
        case GL_SAMPLER_2D_ARRAY_SHADOW:
        case GL_SAMPLER_CUBE_SHADOW:
        case GL_INT_SAMPLER_2D:
        case GL_INT_SAMPLER_3D:
        case GL_INT_SAMPLER_CUBE:
        case GL_INT_SAMPLER_2D_ARRAY:
        case GL_UNSIGNED_INT_SAMPLER_2D:
        case GL_UNSIGNED_INT_SAMPLER_3D:
        case GL_UNSIGNED_INT_SAMPLER_CUBE:
        case GL_UNSIGNED_INT_SAMPLER_2D_ARRAY: return true;
        default: return false;
    }
}

const char* type_name(BindingType type) {
    switch (type) {
        case BindingType::UniformBuffer: return "uniform buffer";
        case BindingType::StorageBuffer: return "storage buffer";
        case BindingType::SampledTexture: return "sampled texture";
    }
    return "binding";
}

// Every resource the linked program uses must be declared by the pipeline with the same type, as
// Vulkan's pipeline layout demands; this catches on GL what Vulkan's validation layer would.
Status check_program_resources(GLuint program, const std::vector<BindingDesc>& bindings, uint32_t push_constant_bytes,
                               const std::string& where) {
    auto declared = [&](GLint slot) -> std::optional<BindingType> {
        for (const BindingDesc& b : bindings)
            if (GLint(b.slot) == slot) return b.type;
        return std::nullopt;
    };
    auto expect = [&](GLint slot, BindingType type) -> Status {
        const auto d = declared(slot);
        if (d && *d == type) return ok();
        return Error::invalid(where + ": the shaders use a " + type_name(type) + " at slot " + std::to_string(slot) +
                              (d ? std::string(", declared as a ") + type_name(*d) : std::string(", not declared")) +
                              " in the pipeline's bindings");
    };

    GLint blocks = 0;
    glGetProgramInterfaceiv(program, GL_UNIFORM_BLOCK, GL_ACTIVE_RESOURCES, &blocks);
    for (GLint i = 0; i < blocks; ++i) {
        const GLenum props[] = {GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE};
        GLint values[2] = {};
        glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, GLuint(i), 2, props, 2, nullptr, values);
        if (values[0] == GLint(kPushConstantSlot)) {
            if (push_constant_bytes == 0)
                return Error::invalid(where + ": the shaders use push constants but push_constant_bytes is 0");
            if (uint32_t(values[1]) > kMaxPushConstantBytes)
                return Error::invalid(where + ": the push-constant block is " + std::to_string(values[1]) +
                                      " bytes, more than " + std::to_string(kMaxPushConstantBytes));
            continue;
        }
        NLBT_TRY(expect(values[0], BindingType::UniformBuffer));
    }
    glGetProgramInterfaceiv(program, GL_SHADER_STORAGE_BLOCK, GL_ACTIVE_RESOURCES, &blocks);
    for (GLint i = 0; i < blocks; ++i) {
        const GLenum prop = GL_BUFFER_BINDING;
        GLint binding = 0;
        glGetProgramResourceiv(program, GL_SHADER_STORAGE_BLOCK, GLuint(i), 1, &prop, 1, nullptr, &binding);
        NLBT_TRY(expect(binding, BindingType::StorageBuffer));
    }
    GLint uniforms = 0;
    glGetProgramInterfaceiv(program, GL_UNIFORM, GL_ACTIVE_RESOURCES, &uniforms);
    for (GLint i = 0; i < uniforms; ++i) {
        const GLenum props[] = {GL_TYPE, GL_LOCATION, GL_BLOCK_INDEX};
        GLint values[3] = {};
        glGetProgramResourceiv(program, GL_UNIFORM, GLuint(i), 3, props, 3, nullptr, values);
        if (values[2] != -1 || !is_sampler_type(values[0]) || values[1] < 0) continue;
        GLint unit = 0;
        glGetUniformiv(program, values[1], &unit);
        NLBT_TRY(expect(unit, BindingType::SampledTexture));
    }
    return ok();
}

// Mesa links SPIR-V stages without matching their interfaces (its GLSL linker does match them);
// Vulkan's validation layer would flag the mismatch, so report it here as a link error.
Status check_interface(const GlShader& vertex, const GlShader& fragment, const std::string& where) {
    const SpirvFacts& out = vertex.facts();
    const SpirvFacts& in = fragment.facts();
    if (!out.has_interface || !in.has_interface) return ok();
    for (const auto& [location, type] : in.inputs) {
        auto it = out.outputs.find(location);
        if (it == out.outputs.end())
            return Error::invalid(where + ": link failed: fragment shader input at location " +
                                  std::to_string(location) + " has no matching vertex shader output");
        if (it->second != type)
            return Error::invalid(where + ": link failed: vertex shader output at location " +
                                  std::to_string(location) + " is " + it->second +
                                  " but the fragment shader input is " + type);
    }
    return ok();
}

Status check_slots(const std::vector<BindingDesc>& bindings, const std::string& where) {
    std::set<uint32_t> slots;
    for (const BindingDesc& b : bindings) {
        if (b.slot >= kMaxBindingSlots)
            return Error::invalid(where + ": binding slot " + std::to_string(b.slot) + " is not below " +
                                  std::to_string(kMaxBindingSlots));
        if (!slots.insert(b.slot).second)
            return Error::invalid(where + ": binding slot " + std::to_string(b.slot) + " is declared twice");
    }
    return ok();
}

// Links the shaders into a program checked against the pipeline's bindings (graphics and compute alike).
Result<GLuint> link_program(std::initializer_list<const GlShader*> shaders, const std::vector<BindingDesc>& bindings,
                            uint32_t push_constant_bytes, const std::string& debug_name, const std::string& where) {
    const GLuint program = glCreateProgram();
    if (program == 0) return Error::runtime(where + ": glCreateProgram failed");
    for (const GlShader* sh : shaders) glAttachShader(program, sh->id());
    glLinkProgram(program);
    for (const GlShader* sh : shaders) glDetachShader(program, sh->id());
    GLint status = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &status);
    if (status != GL_TRUE) {
        const std::string log = program_log(program);
        glDeleteProgram(program);
        return Error::invalid(where + ": link failed: " + log);
    }
    if (auto checked = check_program_resources(program, bindings, push_constant_bytes, where); !checked) {
        glDeleteProgram(program);
        return checked.error();
    }
    if (!debug_name.empty()) glObjectLabel(GL_PROGRAM, program, GLsizei(debug_name.size()), debug_name.c_str());
    return program;
}

Status check_pipeline_desc(const GraphicsPipelineDesc& desc, const std::string& where) {
    if (!desc.vertex || !desc.fragment) return Error::invalid(where + ": needs a vertex and a fragment shader");
    if (desc.vertex->stage() != ShaderStage::Vertex) return Error::invalid(where + ": `vertex` is not a vertex shader");
    if (desc.fragment->stage() != ShaderStage::Fragment)
        return Error::invalid(where + ": `fragment` is not a fragment shader");
    if (desc.push_constant_bytes > kMaxPushConstantBytes)
        return Error::invalid(where + ": push_constant_bytes " + std::to_string(desc.push_constant_bytes) +
                              " exceeds " + std::to_string(kMaxPushConstantBytes));
    if (desc.color_formats.size() > FramebufferCache::kMaxColors)
        return Error::invalid(where + ": more than " + std::to_string(FramebufferCache::kMaxColors) +
                              " colour attachments");
    for (Format f : desc.color_formats)
        if (is_depth_format(f)) return Error::invalid(where + ": a depth format among the colour formats");
    if (desc.has_depth && !is_depth_format(desc.depth_format))
        return Error::invalid(where + ": depth_format is not a depth format");
    return check_slots(desc.bindings, where);
}

}  // namespace

Result<std::unique_ptr<Shader>> create_gl_shader(const std::shared_ptr<GlShared>& shared, const ShaderDesc& desc,
                                                 bool use_spirv) {
    const auto target = use_spirv ? shader::Target::OpenGLSpirv : shader::Target::OpenGLGlsl;
    auto compiled = shader::compile(desc.stage, desc.name, desc.source, target);
    if (!compiled) return compiled.error();

    const GLenum type = desc.stage == ShaderStage::Vertex     ? GL_VERTEX_SHADER
                        : desc.stage == ShaderStage::Fragment ? GL_FRAGMENT_SHADER
                                                              : GL_COMPUTE_SHADER;
    const GLuint id = glCreateShader(type);
    if (id == 0) return Error::runtime("shader " + desc.name + ": glCreateShader failed");
    SpirvFacts facts;
    if (use_spirv) {
        const auto& spirv = compiled->spirv;
        glShaderBinary(1, &id, GL_SHADER_BINARY_FORMAT_SPIR_V_ARB, spirv.data(), GLsizei(spirv.size() * 4));
        glSpecializeShaderARB(id, "main", 0, nullptr, nullptr);
        facts = reflect_spirv(spirv);
    } else {
        const char* text = compiled->glsl.c_str();
        glShaderSource(id, 1, &text, nullptr);
        glCompileShader(id);
        // The SPIR-V of the same source only tells which storage buffers are written (failing that,
        // all may be); the driver's linker checks the interface itself.
        auto spirv = shader::compile(desc.stage, desc.name, desc.source, shader::Target::OpenGLSpirv);
        if (spirv) facts.writes_storage = reflect_spirv(spirv->spirv).writes_storage;
    }
    GLint status = GL_FALSE;
    glGetShaderiv(id, GL_COMPILE_STATUS, &status);
    if (status != GL_TRUE) {
        const std::string log = shader_log(id);
        glDeleteShader(id);
        return Error::invalid("shader " + desc.name + ": the GL driver rejected it (" +
                              (use_spirv ? "SPIR-V" : "GLSL") + "): " + log);
    }
    return std::unique_ptr<Shader>(std::make_unique<GlShader>(shared, desc.stage, desc.name, id, std::move(facts)));
}

Result<std::unique_ptr<Pipeline>> create_gl_pipeline(const std::shared_ptr<GlShared>& shared,
                                                     const GraphicsPipelineDesc& desc) {
    std::string where = "pipeline '" + desc.debug_name + "'";
    NLBT_TRY(check_pipeline_desc(desc, where));
    const auto* vertex = static_cast<const GlShader*>(desc.vertex);
    const auto* fragment = static_cast<const GlShader*>(desc.fragment);
    where += " (" + vertex->name() + " + " + fragment->name() + ")";
    NLBT_TRY(check_interface(*vertex, *fragment, where));

    auto program = link_program({vertex, fragment}, desc.bindings, desc.push_constant_bytes, desc.debug_name, where);
    if (!program) return program.error();
    const bool writes = vertex->writes_storage() || fragment->writes_storage();
    return std::unique_ptr<Pipeline>(std::make_unique<GlPipeline>(shared, desc, *program, writes));
}

Result<std::unique_ptr<ComputePipeline>> create_gl_compute_pipeline(const std::shared_ptr<GlShared>& shared,
                                                                   const ComputePipelineDesc& desc) {
    std::string where = "compute pipeline '" + desc.debug_name + "'";
    if (!desc.compute || desc.compute->stage() != ShaderStage::Compute)
        return Error::invalid(where + ": needs a compute shader");
    if (desc.push_constant_bytes > kMaxPushConstantBytes)
        return Error::invalid(where + ": push_constant_bytes " + std::to_string(desc.push_constant_bytes) +
                              " exceeds " + std::to_string(kMaxPushConstantBytes));
    NLBT_TRY(check_slots(desc.bindings, where));
    const auto* shader = static_cast<const GlShader*>(desc.compute);
    where += " (" + shader->name() + ")";
    auto program = link_program({shader}, desc.bindings, desc.push_constant_bytes, desc.debug_name, where);
    if (!program) return program.error();
    return std::unique_ptr<ComputePipeline>(std::make_unique<GlComputePipeline>(shared, desc, *program));
}

}  // namespace nlbt::gpu::gl
