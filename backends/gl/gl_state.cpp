// GlStateGuard: every piece of GL state that nlbt's replay and transfers set, read before and written back after.
#include "gl_state.hpp"

namespace nlbt::gpu {

namespace {

// Capabilities the replay enables or disables (set_fixed_state, pipelines), in the order of enabled_.
constexpr GLenum kCaps[] = {GL_BLEND,
                            GL_STENCIL_TEST,
                            GL_DITHER,
                            GL_POLYGON_OFFSET_FILL,
                            GL_RASTERIZER_DISCARD,
                            GL_DEPTH_CLAMP,
                            GL_PRIMITIVE_RESTART,
                            GL_PRIMITIVE_RESTART_FIXED_INDEX,
                            GL_COLOR_LOGIC_OP,
                            GL_SAMPLE_ALPHA_TO_COVERAGE,
                            GL_SAMPLE_COVERAGE,
                            GL_SAMPLE_MASK,
                            GL_SAMPLE_SHADING,
                            GL_SCISSOR_TEST,
                            GL_FRAMEBUFFER_SRGB,
                            GL_CULL_FACE,
                            GL_DEPTH_TEST};
static_assert(std::size(kCaps) == 17);

// Generic buffer binding points the replay and the transfers bind (indexed binds set UNIFORM / SHADER_STORAGE too).
constexpr GLenum kBufferTargets[] = {
    GL_DRAW_INDIRECT_BUFFER, GL_DISPATCH_INDIRECT_BUFFER, GL_PARAMETER_BUFFER_ARB,  GL_PIXEL_PACK_BUFFER,
    GL_PIXEL_UNPACK_BUFFER,  GL_UNIFORM_BUFFER,           GL_SHADER_STORAGE_BUFFER, GL_QUERY_BUFFER};
constexpr GLenum kBufferBindings[] = {GL_DRAW_INDIRECT_BUFFER_BINDING,  GL_DISPATCH_INDIRECT_BUFFER_BINDING,
                                      GL_PARAMETER_BUFFER_BINDING_ARB,  GL_PIXEL_PACK_BUFFER_BINDING,
                                      GL_PIXEL_UNPACK_BUFFER_BINDING,   GL_UNIFORM_BUFFER_BINDING,
                                      GL_SHADER_STORAGE_BUFFER_BINDING, GL_QUERY_BUFFER_BINDING};

constexpr GLenum kPixelStore[] = {GL_UNPACK_ALIGNMENT, GL_UNPACK_ROW_LENGTH, GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS,
                                  GL_PACK_ALIGNMENT,   GL_PACK_ROW_LENGTH,   GL_PACK_SKIP_ROWS,   GL_PACK_SKIP_PIXELS};

void restore_indexed(GLenum target, GLuint index, GLint buffer, GLint64 start, GLint64 size) {
    if (buffer != 0 && size > 0)
        glBindBufferRange(target, index, GLuint(buffer), GLintptr(start), GLsizeiptr(size));
    else
        glBindBufferBase(target, index, GLuint(buffer));
}

}  // namespace

GlStateGuard::GlStateGuard(bool active) : active_(active) {
    if (!active_) return;
    for (size_t i = 0; i < std::size(kCaps); ++i) enabled_[i] = glIsEnabled(kCaps[i]);
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
    glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active_texture_);
    // GL_PARAMETER_BUFFER exists with GL 4.6 or ARB_indirect_parameters only (the replay binds it only then).
    has_parameter_buffer_ = epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_ARB_indirect_parameters");
    for (size_t i = 0; i < std::size(kBufferBindings); ++i)
        if (kBufferTargets[i] != GL_PARAMETER_BUFFER_ARB || has_parameter_buffer_)
            glGetIntegerv(kBufferBindings[i], &buffers_[i]);
    glGetIntegerv(GL_CLIP_ORIGIN, &clip_origin_);
    glGetIntegerv(GL_CLIP_DEPTH_MODE, &clip_depth_);
    glGetIntegerv(GL_FRONT_FACE, &front_face_);
    glGetIntegerv(GL_CULL_FACE_MODE, &cull_face_);
    glGetIntegerv(GL_DEPTH_FUNC, &depth_func_);
    glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask_);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &color_masks_);
    if (color_masks_ > kColorMasks) color_masks_ = kColorMasks;
    for (GLint i = 0; i < color_masks_; ++i)
        glGetBooleani_v(GL_COLOR_WRITEMASK, GLuint(i), color_mask_[size_t(i)].data());
    glGetIntegerv(GL_POLYGON_MODE, polygon_mode_);
    glGetFloati_v(GL_VIEWPORT, 0, viewport_);
    glGetDoublei_v(GL_DEPTH_RANGE, 0, depth_range_);
    glGetIntegeri_v(GL_SCISSOR_BOX, 0, scissor_);
    for (size_t i = 0; i < std::size(kPixelStore); ++i) glGetIntegerv(kPixelStore[i], &pixel_store_[i]);
    for (GLuint s = 0; s < kSlots; ++s) {
        glGetIntegeri_v(GL_UNIFORM_BUFFER_BINDING, s, &ubo_[s].buffer);
        glGetInteger64i_v(GL_UNIFORM_BUFFER_START, s, &ubo_[s].start);
        glGetInteger64i_v(GL_UNIFORM_BUFFER_SIZE, s, &ubo_[s].size);
        glGetIntegeri_v(GL_SHADER_STORAGE_BUFFER_BINDING, s, &ssbo_[s].buffer);
        glGetInteger64i_v(GL_SHADER_STORAGE_BUFFER_START, s, &ssbo_[s].start);
        glGetInteger64i_v(GL_SHADER_STORAGE_BUFFER_SIZE, s, &ssbo_[s].size);
        glActiveTexture(GL_TEXTURE0 + s);
        glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture_[s]);
        glGetIntegerv(GL_SAMPLER_BINDING, &sampler_[s]);
    }
    glActiveTexture(GLenum(active_texture_));
}

GlStateGuard::~GlStateGuard() {
    if (!active_) return;
    for (size_t i = 0; i < std::size(kCaps); ++i) {
        if (enabled_[i])
            glEnable(kCaps[i]);
        else
            glDisable(kCaps[i]);
    }
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_fbo_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_fbo_));
    glBindVertexArray(GLuint(vao_));
    glUseProgram(GLuint(program_));
    glClipControl(GLenum(clip_origin_), GLenum(clip_depth_));
    glFrontFace(GLenum(front_face_));
    glCullFace(GLenum(cull_face_));
    glDepthFunc(GLenum(depth_func_));
    glDepthMask(depth_mask_);
    for (GLint i = 0; i < color_masks_; ++i) {
        const auto& m = color_mask_[size_t(i)];
        glColorMaski(GLuint(i), m[0], m[1], m[2], m[3]);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GLenum(polygon_mode_[0]));
    glViewportIndexedfv(0, viewport_);
    glDepthRangeIndexed(0, depth_range_[0], depth_range_[1]);
    glScissorIndexedv(0, scissor_);
    for (size_t i = 0; i < std::size(kPixelStore); ++i) glPixelStorei(kPixelStore[i], pixel_store_[i]);
    // Indexed binds first: each also sets its target's generic binding, restored after them.
    for (GLuint s = 0; s < kSlots; ++s) {
        restore_indexed(GL_UNIFORM_BUFFER, s, ubo_[s].buffer, ubo_[s].start, ubo_[s].size);
        restore_indexed(GL_SHADER_STORAGE_BUFFER, s, ssbo_[s].buffer, ssbo_[s].start, ssbo_[s].size);
        glActiveTexture(GL_TEXTURE0 + s);
        glBindTexture(GL_TEXTURE_2D, GLuint(texture_[s]));
        glBindSampler(s, GLuint(sampler_[s]));
    }
    glActiveTexture(GLenum(active_texture_));
    for (size_t i = 0; i < std::size(kBufferTargets); ++i)
        if (kBufferTargets[i] != GL_PARAMETER_BUFFER_ARB || has_parameter_buffer_)
            glBindBuffer(kBufferTargets[i], GLuint(buffers_[i]));
}

}  // namespace nlbt::gpu
