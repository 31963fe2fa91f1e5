// The GL state nlbt changes, saved and put back when nlbt runs in an application's context: a GL device over the
// current context wraps every submission and pixel transfer in a GlStateGuard, so the application finds each piece of
// state it set as it left it (pinned by tests/backend/gl_embedding_test.cpp, which sets unusual values and reads them
// all back after a beam-traced frame).
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <cstdint>

namespace nlbt::gpu {

class GlStateGuard {
public:
    // Saves the state when `active` (an application's context), else does nothing.
    explicit GlStateGuard(bool active);
    ~GlStateGuard();  // restores what was saved
    GlStateGuard(const GlStateGuard&) = delete;
    GlStateGuard& operator=(const GlStateGuard&) = delete;

    // Binding slots saved: every slot of the device interface's flat slot space plus the push-constant UBO.
    static constexpr int kSlots = 16;
    static constexpr int kColorMasks = 8;

private:
    struct IndexedBuffer {
        GLint buffer = 0;
        GLint64 start = 0, size = 0;
    };
    bool active_ = false;
    bool has_parameter_buffer_ = false;
    std::array<GLboolean, 17> enabled_{};
    GLint draw_fbo_ = 0, read_fbo_ = 0, vao_ = 0, program_ = 0, active_texture_ = 0;
    std::array<GLint, 8> buffers_{};  // generic binding points (kBufferTargets)
    GLint clip_origin_ = 0, clip_depth_ = 0, front_face_ = 0, cull_face_ = 0, depth_func_ = 0;
    GLboolean depth_mask_ = GL_TRUE;
    std::array<std::array<GLboolean, 4>, kColorMasks> color_mask_{};
    GLint color_masks_ = 0;
    GLint polygon_mode_[2] = {};
    GLfloat viewport_[4] = {};
    GLdouble depth_range_[2] = {};
    GLint scissor_[4] = {};
    std::array<GLint, 8> pixel_store_{};
    std::array<IndexedBuffer, kSlots> ubo_{}, ssbo_{};
    std::array<GLint, kSlots> texture_{}, sampler_{};
};

}  // namespace nlbt::gpu
