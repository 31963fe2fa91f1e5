// The OpenGL 4.5 core device: resources, submission with fences, readback, debug output.
#include "gl/gl_device.hpp"

#include "gl/gl_command_list.hpp"
#include "gl/gl_context.hpp"
#include "gl/gl_objects.hpp"
#include "gl/gl_state.hpp"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <deque>
#include <unordered_map>

namespace nlbt::gpu {

namespace {

using namespace gl;

std::string gl_string(GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return s ? s : "";
}

// GL_OUT_OF_MEMORY is the one GL error a user can cause by asking for too much; drain the rest.
bool out_of_memory() {
    bool oom = false;
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) oom = oom || e == GL_OUT_OF_MEMORY;
    return oom;
}

void GLAPIENTRY debug_callback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                               const GLchar* message, const void* user) {
    const auto* shared = static_cast<const GlShared*>(user);
    if (shared->previous_debug_callback)
        shared->previous_debug_callback(source, type, id, severity, length, message, shared->previous_debug_user);
    // Low and notification messages (labels, debug groups, driver chatter) are not problems.
    if (severity != GL_DEBUG_SEVERITY_HIGH && severity != GL_DEBUG_SEVERITY_MEDIUM) return;
    const char* kind = type == GL_DEBUG_TYPE_ERROR                 ? "error"
                       : type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR  ? "undefined behaviour"
                       : type == GL_DEBUG_TYPE_PERFORMANCE         ? "performance"
                       : type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR ? "deprecated"
                                                                   : "message";
    shared->report(severity == GL_DEBUG_SEVERITY_HIGH ? MessageSeverity::Error : MessageSeverity::Warning,
                   std::string("OpenGL ") + kind + ": " + message);
}

class GlDevice final : public Device {
public:
    GlDevice(std::unique_ptr<GlContext> context, const GlDeviceOptions& options)
        : context_(std::move(context)), shared_(std::make_shared<GlShared>()) {
        shared_->on_message = options.on_message;
        if (context_->owned()) shared_->make_current = [context = context_.get()] { context->make_current(); };
        info_.backend = BackendType::OpenGL;
        info_.device_name = gl_string(GL_RENDERER);
        info_.api_version = "OpenGL " + gl_string(GL_VERSION);
        info_.spirv_shaders = options.use_spirv && epoxy_has_gl_extension("GL_ARB_gl_spirv");
        info_.owns_context = context_->owned();
        GLint value = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &value);
        info_.max_texture_size = uint32_t(value);
        GLint64 block = 0;
        glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &block);
        info_.max_storage_buffer_range = uint64_t(std::max<GLint64>(block, 0));
        // GL 4.5 core has compute and storage writes in every stage; 64-bit atomics are an extension
        // (GL_NV_shader_atomic_int64) that Mesa's software drivers lack.
        info_.features.compute = true;
        info_.features.vertex_storage_writes = true;
        info_.features.fragment_storage_writes = true;
        info_.features.int64_atomics = epoxy_has_gl_extension("GL_NV_shader_atomic_int64");
        // GL cannot be asked for a device type; Mesa's CPU drivers name themselves.
        for (const char* software : {"llvmpipe", "softpipe", "SwiftShader"})
            if (info_.device_name.find(software) != std::string::npos) info_.features.software = true;
        glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &value);
        info_.features.max_compute_groups_x = uint32_t(value);
        glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &value);
        const uint32_t align = uint32_t(std::max(value, 1));
        push_stride_ = (kMaxPushConstantBytes + align - 1) / align * align;
        has_pipeline_statistics_ =
            epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_ARB_pipeline_statistics_query");
        // glMultiDraw*Indirect is GL 4.3 core; counts from a buffer are GL 4.6 or GL_ARB_indirect_parameters.
        info_.features.multi_draw_indirect = true;
        info_.features.draw_indirect_count =
            epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_ARB_indirect_parameters");
        GLint timestamp_bits = 0;
        glGetQueryiv(GL_TIMESTAMP, GL_QUERY_COUNTER_BITS, &timestamp_bits);
        info_.features.timestamps = timestamp_bits > 0;
        if (options.debug_output) install_debug_output();

        glCreateVertexArrays(1, &resources_.vao);
        glCreateBuffers(1, &resources_.push_buffer);
        resources_.borrowed_context = !context_->owned();
        if (info_.features.software) resources_.passes_per_flush = 4;
    }

    ~GlDevice() override {
        shared_->ensure_current();
        wait_idle();
        for (auto& [id, r] : readbacks_) {
            glDeleteSync(r.sync);
            glDeleteBuffers(1, &r.buffer);
        }
        shared_->framebuffers.clear();
        glDeleteVertexArrays(1, &resources_.vao);
        glDeleteBuffers(1, &resources_.push_buffer);
        if (debug_installed_) {
            glDebugMessageCallback(previous_callback_, previous_user_);
            if (!previous_debug_enabled_) glDisable(GL_DEBUG_OUTPUT);
        }
        shared_->alive = false;  // objects that outlive the device must not touch a dead context
        // context_ goes last, as a member declared first.
    }

    const DeviceInfo& info() const override { return info_; }
    uint64_t cpu_waits() const override { return cpu_waits_; }

    Result<std::unique_ptr<Buffer>> create_buffer(const BufferDesc& desc) override {
        shared_->ensure_current();
        if (desc.size == 0) return Error::invalid("buffer '" + desc.debug_name + "': size is 0");
        GLuint id = 0;
        glCreateBuffers(1, &id);
        glNamedBufferStorage(id, GLsizeiptr(desc.size), nullptr, GL_DYNAMIC_STORAGE_BIT);
        if (out_of_memory()) {
            glDeleteBuffers(1, &id);
            return Error::runtime("buffer '" + desc.debug_name + "': out of GPU memory for " +
                                  std::to_string(desc.size) + " bytes");
        }
        label(GL_BUFFER, id, desc.debug_name);
        return std::unique_ptr<Buffer>(std::make_unique<GlBuffer>(shared_, desc, id));
    }

    Result<std::unique_ptr<Texture>> create_texture(const TextureDesc& desc) override {
        shared_->ensure_current();
        if (desc.width == 0 || desc.height == 0 || desc.width > info_.max_texture_size ||
            desc.height > info_.max_texture_size)
            return Error::invalid("texture '" + desc.debug_name + "': size " + std::to_string(desc.width) + "x" +
                                  std::to_string(desc.height) + " is outside 1.." +
                                  std::to_string(info_.max_texture_size));
        GLuint id = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &id);
        glTextureStorage2D(id, 1, gl_format(desc.format).internal_format, GLsizei(desc.width), GLsizei(desc.height));
        if (out_of_memory()) {
            glDeleteTextures(1, &id);
            return Error::runtime("texture '" + desc.debug_name + "': out of GPU memory");
        }
        label(GL_TEXTURE, id, desc.debug_name);
        return std::unique_ptr<Texture>(std::make_unique<GlTexture>(shared_, desc, id));
    }

    Result<std::unique_ptr<Sampler>> create_sampler(const SamplerDesc& desc) override {
        shared_->ensure_current();
        auto filter = [](Filter f) { return GLint(f == Filter::Nearest ? GL_NEAREST : GL_LINEAR); };
        auto wrap = [](AddressMode m) {
            return GLint(m == AddressMode::Repeat        ? GL_REPEAT
                         : m == AddressMode::ClampToEdge ? GL_CLAMP_TO_EDGE
                                                         : GL_MIRRORED_REPEAT);
        };
        GLuint id = 0;
        glCreateSamplers(1, &id);
        glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, filter(desc.min_filter));
        glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, filter(desc.mag_filter));
        glSamplerParameteri(id, GL_TEXTURE_WRAP_S, wrap(desc.address_u));
        glSamplerParameteri(id, GL_TEXTURE_WRAP_T, wrap(desc.address_v));
        return std::unique_ptr<Sampler>(std::make_unique<GlSampler>(shared_, id));
    }

    Result<std::unique_ptr<Shader>> create_shader(const ShaderDesc& desc) override {
        shared_->ensure_current();
        return create_gl_shader(shared_, desc, info_.spirv_shaders);
    }

    Result<std::unique_ptr<Pipeline>> create_pipeline(const GraphicsPipelineDesc& desc) override {
        shared_->ensure_current();
        return create_gl_pipeline(shared_, desc);
    }

    Result<std::unique_ptr<ComputePipeline>> create_compute_pipeline(const ComputePipelineDesc& desc) override {
        shared_->ensure_current();
        return create_gl_compute_pipeline(shared_, desc);
    }

    Result<std::unique_ptr<QueryPool>> create_query_pool(const QueryPoolDesc& desc) override {
        shared_->ensure_current();
        if (desc.count == 0) return Error::invalid("query pool: count is 0");
        GLenum target = GL_SAMPLES_PASSED;
        if (desc.type == QueryType::Timestamp) {
            if (!info_.features.timestamps)
                return Error::runtime("OpenGL: " + info_.device_name +
                                      " has no timestamp queries (GL_QUERY_COUNTER_BITS 0)");
            target = GL_TIMESTAMP;
        }
        if (desc.type == QueryType::FragmentInvocations) {
            if (!has_pipeline_statistics_)
                return Error::runtime(
                    "OpenGL: fragment-invocation queries need GL_ARB_pipeline_statistics_query, "
                    "which " +
                    info_.device_name + " (" + info_.api_version + ") lacks");
            target = GL_FRAGMENT_SHADER_INVOCATIONS_ARB;
        }
        // glGenQueries, not glCreateQueries: Mesa 22 rejects pipeline-statistics targets in the latter.
        std::vector<GLuint> ids(desc.count);
        glGenQueries(GLsizei(desc.count), ids.data());
        return std::unique_ptr<QueryPool>(std::make_unique<GlQueryPool>(shared_, desc, target, std::move(ids)));
    }

    void write_buffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t bytes) override {
        shared_->ensure_current();
        assert(offset + bytes <= buffer.desc().size);
        if (bytes == 0) return;
        glNamedBufferSubData(static_cast<GlBuffer&>(buffer).id(), GLintptr(offset), GLsizeiptr(bytes), data);
    }

    void write_texture(Texture& texture, const void* data) override {
        shared_->ensure_current();
        const auto& t = static_cast<GlTexture&>(texture);
        const GlFormat f = gl_format(t.desc().format);
        const GlStateGuard guard(resources_.borrowed_context);
        set_pixel_store(GL_PIXEL_UNPACK_BUFFER, GL_UNPACK_ALIGNMENT, GL_UNPACK_ROW_LENGTH, GL_UNPACK_SKIP_ROWS,
                        GL_UNPACK_SKIP_PIXELS);
        glTextureSubImage2D(t.id(), 0, 0, 0, GLsizei(t.desc().width), GLsizei(t.desc().height), f.format, f.type, data);
    }

    std::unique_ptr<CommandList> create_command_list() override {
        shared_->ensure_current();
        return std::make_unique<GlCommandList>(shared_, push_stride_);
    }

    Fence submit(CommandList& commands) override {
        shared_->ensure_current();
        auto& list = static_cast<GlCommandList&>(commands);
        assert(!list.spent && "a command list is submitted once");
        list.spent = true;
        replay(list, *shared_, resources_);
        GLsync sync = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
        glFlush();
        pending_.push_back({++last_fence_, sync});
        retire_signaled();
        return last_fence_;
    }

    void wait(Fence fence) override {
        shared_->ensure_current();
        while (!pending_.empty() && pending_.front().fence <= fence) {
            const GLsync sync = pending_.front().sync;
            GLint status = GL_UNSIGNALED;
            glGetSynciv(sync, GL_SYNC_STATUS, 1, nullptr, &status);
            if (status != GL_SIGNALED) ++cpu_waits_;
            // Fences signal in submission order: waiting for the newest one covered would suffice,
            // but each is waited for (cheaply, once signalled) so that all get deleted.
            while (true) {
                const GLenum r = glClientWaitSync(sync, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000'000);
                if (r != GL_TIMEOUT_EXPIRED) break;
            }
            glDeleteSync(sync);
            pending_.pop_front();
        }
    }

    void wait_idle() override {
        shared_->ensure_current();
        ++cpu_waits_;
        glFinish();
        for (auto& p : pending_) glDeleteSync(p.sync);
        pending_.clear();
    }

    void read_texture(const Texture& texture, const Rect& rect, void* out) override {
        shared_->ensure_current();
        const auto& t = static_cast<const GlTexture&>(texture);
        assert(rect.x >= 0 && rect.y >= 0 && rect.x + rect.width <= t.desc().width &&
               rect.y + rect.height <= t.desc().height);
        const GlFormat f = gl_format(t.desc().format);
        const GlStateGuard guard(resources_.borrowed_context);
        ++cpu_waits_;
        set_pixel_store(GL_PIXEL_PACK_BUFFER, GL_PACK_ALIGNMENT, GL_PACK_ROW_LENGTH, GL_PACK_SKIP_ROWS,
                        GL_PACK_SKIP_PIXELS);
        const uint64_t bytes = uint64_t(rect.width) * rect.height * format_bytes_per_pixel(t.desc().format);
        // GL's row 0 is the row NDC y = -1 lands on (see set_fixed_state): rows come out top first.
        glGetTextureSubImage(t.id(), 0, rect.x, rect.y, 0, GLsizei(rect.width), GLsizei(rect.height), 1, f.format,
                             f.type, GLsizei(bytes), out);
    }

    void read_buffer(const Buffer& buffer, uint64_t offset, uint64_t bytes, void* out) override {
        shared_->ensure_current();
        assert(offset + bytes <= buffer.desc().size);
        if (bytes == 0) return;
        ++cpu_waits_;
        glGetNamedBufferSubData(static_cast<const GlBuffer&>(buffer).id(), GLintptr(offset), GLsizeiptr(bytes), out);
    }

    Readback read_buffer_later(const Buffer& buffer, uint64_t offset, uint64_t bytes) override {
        shared_->ensure_current();
        if (bytes == 0 || offset + bytes > buffer.desc().size) {
            shared_->report(MessageSeverity::Error, "read_buffer_later: " + std::to_string(bytes) + " bytes at " +
                                                        std::to_string(offset) + " are not within the buffer of " +
                                                        std::to_string(buffer.desc().size) + "; nothing read");
            return 0;
        }
        const GLuint copy = readback_buffer(bytes);
        glCopyNamedBufferSubData(static_cast<const GlBuffer&>(buffer).id(), copy, GLintptr(offset), 0,
                                 GLsizeiptr(bytes));
        return add_readback(copy, bytes);
    }

    Readback read_queries_later(QueryPool& pool, uint32_t first, uint32_t count) override {
        shared_->ensure_current();
        if (count == 0 || uint64_t(first) + count > pool.desc().count) {
            shared_->report(MessageSeverity::Error, "read_queries_later: queries " + std::to_string(first) + "+" +
                                                        std::to_string(count) + " are not within the pool of " +
                                                        std::to_string(pool.desc().count) + "; nothing read");
            return 0;
        }
        const auto& p = static_cast<const GlQueryPool&>(pool);
        const GLuint copy = readback_buffer(uint64_t(count) * 8);
        // Written by the GL server once each result is there (GL 4.5's query buffer objects): no client wait.
        for (uint32_t i = 0; i < count; ++i)
            glGetQueryBufferObjectui64v(p.id(first + i), copy, GL_QUERY_RESULT, GLintptr(i) * 8);
        return add_readback(copy, uint64_t(count) * 8);
    }

    bool take_readback(Readback readback, void* out, bool wait) override {
        shared_->ensure_current();
        const auto it = readbacks_.find(readback);
        if (it == readbacks_.end()) {
            shared_->report(MessageSeverity::Error,
                            "take_readback: readback " + std::to_string(readback) + " does not exist (taken already?)");
            return false;
        }
        GlReadback& r = it->second;
        GLenum status = glClientWaitSync(r.sync, 0, 0);
        if (status == GL_TIMEOUT_EXPIRED) {
            if (!wait) return false;
            ++cpu_waits_;
            while (status == GL_TIMEOUT_EXPIRED)
                status = glClientWaitSync(r.sync, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000'000);
        }
        glGetNamedBufferSubData(r.buffer, 0, GLsizeiptr(r.bytes), out);
        drop_readback(readback);
        return true;
    }

    void drop_readback(Readback readback) override {
        const auto it = readbacks_.find(readback);
        if (it == readbacks_.end()) return;
        shared_->ensure_current();
        glDeleteSync(it->second.sync);
        glDeleteBuffers(1, &it->second.buffer);
        readbacks_.erase(it);
    }

    Result<std::unique_ptr<Texture>> wrap_texture(GLuint id, const TextureDesc& desc) {
        shared_->ensure_current();
        const std::string what = "wrap_gl_texture: texture " + std::to_string(id);
        if (!glIsTexture(id)) return Error::invalid(what + " is not a texture name of the current context");
        GLint target = 0, immutable = 0, width = 0, height = 0, internal = 0;
        glGetTextureParameteriv(id, GL_TEXTURE_TARGET, &target);
        if (GLenum(target) != GL_TEXTURE_2D) return Error::invalid(what + " is not a GL_TEXTURE_2D");
        glGetTextureParameteriv(id, GL_TEXTURE_IMMUTABLE_FORMAT, &immutable);
        glGetTextureLevelParameteriv(id, 0, GL_TEXTURE_WIDTH, &width);
        glGetTextureLevelParameteriv(id, 0, GL_TEXTURE_HEIGHT, &height);
        glGetTextureLevelParameteriv(id, 0, GL_TEXTURE_INTERNAL_FORMAT, &internal);
        if (!immutable) return Error::invalid(what + " has no immutable storage (glTextureStorage2D)");
        if (uint32_t(width) != desc.width || uint32_t(height) != desc.height)
            return Error::invalid(what + " is " + std::to_string(width) + "x" + std::to_string(height) +
                                  ", the frame " + std::to_string(desc.width) + "x" + std::to_string(desc.height));
        if (GLenum(internal) != gl_format(desc.format).internal_format)
            return Error::invalid(what + ": its internal format 0x" + hex(GLenum(internal)) + " is not 0x" +
                                  hex(gl_format(desc.format).internal_format) + " as the format given says");
        return std::unique_ptr<Texture>(std::make_unique<GlTexture>(shared_, desc, id, false));
    }

    void read_queries(QueryPool& pool, uint32_t first, uint32_t count, uint64_t* out) override {
        shared_->ensure_current();
        assert(first + count <= pool.desc().count);
        const auto& p = static_cast<const GlQueryPool&>(pool);
        // Results go to client memory only while no query buffer is bound (an application's may be).
        const GlStateGuard guard(resources_.borrowed_context);
        glBindBuffer(GL_QUERY_BUFFER, 0);
        ++cpu_waits_;
        for (uint32_t i = 0; i < count; ++i) {
            GLuint64 value = 0;
            glGetQueryObjectui64v(p.id(first + i), GL_QUERY_RESULT, &value);
            out[i] = value;
        }
    }

private:
    struct Pending {
        Fence fence;
        GLsync sync;
    };
    struct GlReadback {
        GLuint buffer = 0;
        GLsync sync = nullptr;
        uint64_t bytes = 0;
    };

    static std::string hex(GLenum value) {
        char text[16];
        std::snprintf(text, sizeof text, "%X", unsigned(value));
        return text;
    }

    static GLuint readback_buffer(uint64_t bytes) {
        GLuint id = 0;
        glCreateBuffers(1, &id);
        glNamedBufferStorage(id, GLsizeiptr(bytes), nullptr, GL_CLIENT_STORAGE_BIT);
        return id;
    }

    Readback add_readback(GLuint buffer, uint64_t bytes) {
        GlReadback r{buffer, glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0), bytes};
        glFlush();  // so that the fence signals without anyone waiting on it
        const Readback id = next_readback_++;
        readbacks_[id] = r;
        return id;
    }

    static void label(GLenum kind, GLuint id, const std::string& name) {
        if (!name.empty()) glObjectLabel(kind, id, GLsizei(name.size()), name.c_str());
    }

    // Pixel transfers use tightly packed client memory, whatever the application set.
    static void set_pixel_store(GLenum buffer, GLenum alignment, GLenum row_length, GLenum skip_rows,
                                GLenum skip_pixels) {
        glBindBuffer(buffer, 0);
        glPixelStorei(alignment, 1);
        glPixelStorei(row_length, 0);
        glPixelStorei(skip_rows, 0);
        glPixelStorei(skip_pixels, 0);
    }

    void install_debug_output() {
        previous_debug_enabled_ = glIsEnabled(GL_DEBUG_OUTPUT);
        glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, reinterpret_cast<void**>(&previous_callback_));
        glGetPointerv(GL_DEBUG_CALLBACK_USER_PARAM, const_cast<void**>(&previous_user_));
        shared_->previous_debug_callback = previous_callback_;
        shared_->previous_debug_user = previous_user_;
        glEnable(GL_DEBUG_OUTPUT);
        glDebugMessageCallback(debug_callback, shared_.get());
        if (context_->owned()) {
            // Report in the call that caused it; an application's own context keeps its setting.
            glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
            glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_LOW, 0, nullptr, GL_FALSE);
            glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr, GL_FALSE);
        }
        debug_installed_ = true;
    }

    void retire_signaled() {
        while (!pending_.empty()) {
            const GLenum r = glClientWaitSync(pending_.front().sync, 0, 0);
            if (r != GL_ALREADY_SIGNALED && r != GL_CONDITION_SATISFIED) break;
            glDeleteSync(pending_.front().sync);
            pending_.pop_front();
        }
    }

    std::unique_ptr<GlContext> context_;  // first member: destroyed last
    std::shared_ptr<GlShared> shared_;
    DeviceInfo info_;
    ReplayResources resources_;
    uint32_t push_stride_ = kMaxPushConstantBytes;
    bool has_pipeline_statistics_ = false;
    std::deque<Pending> pending_;
    std::unordered_map<Readback, GlReadback> readbacks_;
    Readback next_readback_ = 1;
    Fence last_fence_ = 0;
    bool debug_installed_ = false;
    bool previous_debug_enabled_ = false;
    uint64_t cpu_waits_ = 0;
    GLDEBUGPROC previous_callback_ = nullptr;
    const void* previous_user_ = nullptr;
};

}  // namespace

Result<std::unique_ptr<Device>> create_gl_device(const GlDeviceOptions& options) {
    auto context = create_owned_context(options.debug_output);
    if (!context) return context.error();
    return std::unique_ptr<Device>(std::make_unique<GlDevice>(std::move(context).value(), options));
}

Result<std::unique_ptr<Texture>> wrap_gl_texture(Device& device, unsigned texture, const TextureDesc& desc) {
    if (device.info().backend != BackendType::OpenGL) return Error::invalid("wrap_gl_texture: not an OpenGL device");
    return static_cast<GlDevice&>(device).wrap_texture(texture, desc);
}

Result<std::unique_ptr<Device>> create_gl_device_over_current_context(const GlDeviceOptions& options) {
    auto context = borrow_current_context();
    if (!context) return context.error();
    return std::unique_ptr<Device>(std::make_unique<GlDevice>(std::move(context).value(), options));
}

}  // namespace nlbt::gpu
