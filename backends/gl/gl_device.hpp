// OpenGL 4.5 core backend of the device interface: headless through EGL's surfaceless platform,
// or over the GL context that is current on the calling thread (an application's own).
#pragma once

#include "device/device.hpp"

#include <memory>

namespace nlbt::gpu {

struct GlDeviceOptions {
    bool debug_output = false;  // KHR_debug messages of severity medium and high go to on_message
    MessageCallback on_message;
    bool use_spirv = true;  // GL_ARB_gl_spirv when the driver has it; false: the driver's GLSL compiler
};

// Creates an EGL display (surfaceless), a 4.5 core context, and makes it current on this thread.
// The device must then be used from this thread only. Fails with a message naming what is missing.
Result<std::unique_ptr<Device>> create_gl_device(const GlDeviceOptions& options);

// Uses the context current on the calling thread; creates no context and destroys none. Every piece of GL state
// that nlbt's submissions and transfers set is put back when they return (gl_state.hpp).
Result<std::unique_ptr<Device>> create_gl_device_over_current_context(const GlDeviceOptions& options);

// An application's texture (GL_TEXTURE_2D with immutable storage of desc's size and format) as a texture nlbt
// renders into; nlbt never deletes it. Errors: not a texture of that kind, size or format.
Result<std::unique_ptr<Texture>> wrap_gl_texture(Device& device, unsigned texture, const TextureDesc& desc);

}  // namespace nlbt::gpu
