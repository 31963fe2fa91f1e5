// Internal GL backend types: the objects behind the device interface and the state they share.
#pragma once

#include "device/device.hpp"

#include <epoxy/gl.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace nlbt::gpu::gl {

struct GlFormat {
    GLenum internal_format;
    GLenum format;  // for pixel transfers
    GLenum type;
    bool is_integer;
};
GlFormat gl_format(Format format);

// Framebuffer objects, one per distinct attachment set. Many passes into one atlas share one FBO,
// which also keeps llvmpipe from flushing its scene between them.
class FramebufferCache {
public:
    static constexpr size_t kMaxColors = 8;
    struct Key {
        std::array<GLuint, kMaxColors> colors{};
        GLuint depth = 0;
        auto operator<=>(const Key&) const = default;
    };
    // Returns 0 (and a message in `error`) when the attachment set is not framebuffer-complete.
    GLuint get(const Key& key, std::string& error);
    void forget_texture(GLuint texture);  // deletes every FBO that uses it
    void clear();
    size_t size() const { return fbos_.size(); }

private:
    std::map<Key, GLuint> fbos_;
};

// What device and objects share; objects that outlive their device skip their GL deletes.
struct GlShared {
    bool alive = true;
    FramebufferCache framebuffers;
    uint64_t texture_barriers = 0;  // glTextureBarrier calls so far
    MessageCallback on_message;
    // Makes the device's own context current if another one is (several owned devices on one
    // thread); empty over a borrowed context, which the application keeps current.
    std::function<void()> make_current;
    void ensure_current() const {
        if (make_current) make_current();
    }
    // An embedding application's own debug callback, still called for every message.
    GLDEBUGPROC previous_debug_callback = nullptr;
    const void* previous_debug_user = nullptr;
    void report(MessageSeverity severity, const std::string& text) const {
        if (on_message) on_message(severity, text);
    }
};

class GlBuffer final : public Buffer {
public:
    GlBuffer(std::shared_ptr<GlShared> shared, const BufferDesc& desc, GLuint id)
        : shared_(std::move(shared)), desc_(desc), id_(id) {}
    ~GlBuffer() override;
    const BufferDesc& desc() const override { return desc_; }
    GLuint id() const { return id_; }

private:
    std::shared_ptr<GlShared> shared_;
    BufferDesc desc_;
    GLuint id_;
};

class GlTexture final : public Texture {
public:
    // owned false: an application's texture (wrap_gl_texture), which nlbt never deletes.
    GlTexture(std::shared_ptr<GlShared> shared, const TextureDesc& desc, GLuint id, bool owned = true)
        : shared_(std::move(shared)), desc_(desc), id_(id), owned_(owned) {}
    ~GlTexture() override;
    const TextureDesc& desc() const override { return desc_; }
    GLuint id() const { return id_; }

    // GlShared::texture_barriers + 1 when rendered to after the latest glTextureBarrier: sampling
    // it while it is attached to the bound framebuffer then needs another barrier.
    uint64_t last_write = 0;

private:
    std::shared_ptr<GlShared> shared_;
    TextureDesc desc_;
    GLuint id_;
    bool owned_;
};

class GlSampler final : public Sampler {
public:
    GlSampler(std::shared_ptr<GlShared> shared, GLuint id) : shared_(std::move(shared)), id_(id) {}
    ~GlSampler() override;
    GLuint id() const { return id_; }

private:
    std::shared_ptr<GlShared> shared_;
    GLuint id_;
};

// What the backend reads from a shader's SPIR-V.
struct SpirvFacts {
    bool writes_storage = true;                       // declares a storage buffer not marked readonly (or unknown)
    bool has_interface = false;                       // inputs/outputs below are known
    std::map<uint32_t, std::string> inputs, outputs;  // location -> type, built-ins left out
};
SpirvFacts reflect_spirv(const std::vector<uint32_t>& spirv);

class GlShader final : public Shader {
public:
    GlShader(std::shared_ptr<GlShared> shared, ShaderStage stage, std::string name, GLuint id, SpirvFacts facts)
        : shared_(std::move(shared)), stage_(stage), name_(std::move(name)), id_(id), facts_(std::move(facts)) {}
    ~GlShader() override;
    ShaderStage stage() const override { return stage_; }
    const std::string& name() const { return name_; }
    GLuint id() const { return id_; }
    // May write a storage buffer: a pass that uses it ends with glMemoryBarrier.
    bool writes_storage() const { return facts_.writes_storage; }
    const SpirvFacts& facts() const { return facts_; }

private:
    std::shared_ptr<GlShared> shared_;
    ShaderStage stage_;
    std::string name_;
    GLuint id_;
    SpirvFacts facts_;
};

class GlPipeline final : public Pipeline {
public:
    GlPipeline(std::shared_ptr<GlShared> shared, const GraphicsPipelineDesc& desc, GLuint program, bool writes_storage)
        : shared_(std::move(shared)), desc_(desc), program_(program), writes_storage_(writes_storage) {}
    ~GlPipeline() override;
    const GraphicsPipelineDesc& desc() const override { return desc_; }
    GLuint program() const { return program_; }
    bool writes_storage() const { return writes_storage_; }

private:
    std::shared_ptr<GlShared> shared_;
    GraphicsPipelineDesc desc_;
    GLuint program_;
    bool writes_storage_;
};

class GlComputePipeline final : public ComputePipeline {
public:
    GlComputePipeline(std::shared_ptr<GlShared> shared, const ComputePipelineDesc& desc, GLuint program)
        : shared_(std::move(shared)), desc_(desc), program_(program) {}
    ~GlComputePipeline() override;
    const ComputePipelineDesc& desc() const override { return desc_; }
    GLuint program() const { return program_; }

private:
    std::shared_ptr<GlShared> shared_;
    ComputePipelineDesc desc_;
    GLuint program_;
};

class GlQueryPool final : public QueryPool {
public:
    GlQueryPool(std::shared_ptr<GlShared> shared, const QueryPoolDesc& desc, GLenum target, std::vector<GLuint> ids)
        : shared_(std::move(shared)), desc_(desc), target_(target), ids_(std::move(ids)) {}
    ~GlQueryPool() override;
    const QueryPoolDesc& desc() const override { return desc_; }
    GLenum target() const { return target_; }
    GLuint id(uint32_t index) const { return ids_[index]; }

private:
    std::shared_ptr<GlShared> shared_;
    QueryPoolDesc desc_;
    GLenum target_;
    std::vector<GLuint> ids_;
};

// Shader objects from source: SPIR-V (GL_ARB_gl_spirv) or the driver's GLSL compiler.
Result<std::unique_ptr<Shader>> create_gl_shader(const std::shared_ptr<GlShared>& shared, const ShaderDesc& desc,
                                                 bool use_spirv);
// Links a program and checks its resources against the pipeline's declared bindings.
Result<std::unique_ptr<Pipeline>> create_gl_pipeline(const std::shared_ptr<GlShared>& shared,
                                                     const GraphicsPipelineDesc& desc);
Result<std::unique_ptr<ComputePipeline>> create_gl_compute_pipeline(const std::shared_ptr<GlShared>& shared,
                                                                    const ComputePipelineDesc& desc);

}  // namespace nlbt::gpu::gl
