// GLSL 450 → SPIR-V (Vulkan, GL_ARB_gl_spirv) or → preprocessed GLSL (the GL driver's compiler) via glslang.
#pragma once

#include "core/error.hpp"
#include "device/device.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace nlbt::shader {

enum class Target {
    Vulkan,       // SPIR-V for Vulkan 1.2
    OpenGLSpirv,  // SPIR-V for OpenGL 4.5 with GL_ARB_gl_spirv
    OpenGLGlsl,   // GLSL 450 text, preprocessed (includes resolved), for glShaderSource
};

// Built-in shader files, embedded at build time from shaders/ (path relative to shaders/).
// Returns nullptr when there is no such file.
const std::string* find_library_file(const std::string& path);
std::vector<std::string> library_files();

// The per-target prelude: macros that flatten API differences (NLBT_VULKAN / NLBT_OPENGL,
// NLBT_VERTEX_INDEX, NLBT_SET_BINDING(slot), NLBT_PUSH_CONSTANTS). See docs/ARCHITECTURE.md (shaders/, under "Layers").
std::string prelude(Target target);

// The source of a variant of library file `include` (a .glsl without #version): the #version line and the include
// extension, one #define per entry of `defines` ("NAME" or "NAME VALUE"), then the #include. Variants instead of
// branches on uniforms: software rasterizers run every branch of a shader, taken or not.
std::string variant_source(const std::string& include, const std::vector<std::string>& defines);

struct Compiled {
    std::vector<uint32_t> spirv;  // SPIR-V targets
    std::string glsl;             // OpenGLGlsl
};

// `name` is used in messages and resolves relative #include; `source` empty means: read `name` from
// the library. Errors read "shader passes/eye.frag:12: 'x' : undeclared identifier".
Result<Compiled> compile(gpu::ShaderStage stage, const std::string& name, const std::string& source, Target target);

}  // namespace nlbt::shader
