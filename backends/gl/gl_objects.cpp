// GL object lifetimes, the format table and the framebuffer cache.
#include "gl/gl_objects.hpp"

#include <cassert>
#include <iterator>

namespace nlbt::gpu::gl {

GlFormat gl_format(Format format) {
    switch (format) {
        case Format::RGBA8Unorm: return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, false};
        case Format::RGBA8Srgb: return {GL_SRGB8_ALPHA8, GL_RGBA, GL_UNSIGNED_BYTE, false};
        // No BGRA internal format in GL: stored as RGBA, transferred in BGRA order.
        case Format::BGRA8Unorm: return {GL_RGBA8, GL_BGRA, GL_UNSIGNED_BYTE, false};
        case Format::BGRA8Srgb: return {GL_SRGB8_ALPHA8, GL_BGRA, GL_UNSIGNED_BYTE, false};
        case Format::RGBA16Float: return {GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, false};
        case Format::RGBA32Float: return {GL_RGBA32F, GL_RGBA, GL_FLOAT, false};
        case Format::R32Uint: return {GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, true};
        case Format::RGBA32Uint: return {GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT, true};
        case Format::D32Float: return {GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, false};
    }
    assert(false && "unknown format");
    return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, false};
}

namespace {

const char* framebuffer_status_name(GLenum status) {
    switch (status) {
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
        default: return "incomplete";
    }
}

}  // namespace

GLuint FramebufferCache::get(const Key& key, std::string& error) {
    if (auto it = fbos_.find(key); it != fbos_.end()) return it->second;
    GLuint fbo = 0;
    glCreateFramebuffers(1, &fbo);
    GLenum draw_buffers[kMaxColors];
    GLsizei count = 0;
    for (size_t i = 0; i < kMaxColors && key.colors[i] != 0; ++i) {
        glNamedFramebufferTexture(fbo, GLenum(GL_COLOR_ATTACHMENT0 + i), key.colors[i], 0);
        draw_buffers[count++] = GLenum(GL_COLOR_ATTACHMENT0 + i);
    }
    if (key.depth != 0) glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, key.depth, 0);
    if (count > 0) {
        glNamedFramebufferDrawBuffers(fbo, count, draw_buffers);
        glNamedFramebufferReadBuffer(fbo, GL_COLOR_ATTACHMENT0);
    } else {
        glNamedFramebufferDrawBuffer(fbo, GL_NONE);
        glNamedFramebufferReadBuffer(fbo, GL_NONE);
    }
    const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        glDeleteFramebuffers(1, &fbo);
        error = std::string("the attachments do not form a complete framebuffer (") + framebuffer_status_name(status) +
                "); check that their usages and formats allow rendering";
        return 0;
    }
    fbos_.emplace(key, fbo);
    return fbo;
}

void FramebufferCache::forget_texture(GLuint texture) {
    for (auto it = fbos_.begin(); it != fbos_.end();) {
        const Key& k = it->first;
        bool uses = k.depth == texture;
        for (GLuint c : k.colors) uses = uses || c == texture;
        if (uses) {
            glDeleteFramebuffers(1, &it->second);
            it = fbos_.erase(it);
        } else {
            ++it;
        }
    }
}

void FramebufferCache::clear() {
    for (auto& [key, fbo] : fbos_) glDeleteFramebuffers(1, &fbo);
    fbos_.clear();
}

GlBuffer::~GlBuffer() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteBuffers(1, &id_);
}

GlTexture::~GlTexture() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    // GL reuses names: an FBO left holding this one would alias the next texture.
    shared_->framebuffers.forget_texture(id_);
    if (owned_) glDeleteTextures(1, &id_);
}

GlSampler::~GlSampler() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteSamplers(1, &id_);
}

GlShader::~GlShader() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteShader(id_);
}

GlPipeline::~GlPipeline() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteProgram(program_);
}

GlComputePipeline::~GlComputePipeline() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteProgram(program_);
}

GlQueryPool::~GlQueryPool() {
    if (!shared_->alive) return;
    shared_->ensure_current();
    glDeleteQueries(GLsizei(ids_.size()), ids_.data());
}

}  // namespace nlbt::gpu::gl
