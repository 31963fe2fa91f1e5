// SceneRenderer::render_to as an engine uses it: the application owns the device (its own VkDevice, or its own EGL
// context), the command buffers and the colour and depth targets; nlbt records frames into them without a CPU wait,
// two frames in flight, and the statistics arrive frames later. Each picture must equal render()'s of the same frame,
// its depth the application's projection of the surface seen, and the validation layer must stay silent.
#include "app_scene.hpp"
#include "scenes/dynamic_scene.hpp"
#include "test_support.hpp"

#include <nlbt/nlbt.hpp>

#ifdef NLBT_TEST_VULKAN
#include "vulkan_app.hpp"
#endif
#ifdef NLBT_TEST_GL
#include "gl_app_context.hpp"

#include <epoxy/gl.h>
#endif

#include <glm/gtc/matrix_transform.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

using namespace nlbt;

namespace {

// The application's side: its GPU objects, two sets of targets (frames in flight), and its own readback of them.
class AppGpu {
public:
    virtual ~AppGpu() = default;
    virtual ContextDesc context_desc() = 0;
    virtual void create_targets(int width, int height) = 0;
    // render_to into target set `slot`, then the application's own submission (Vulkan) of what was recorded.
    virtual Result<FrameResult> record(Context& context, SceneRenderer& renderer, const FrameDesc& desc, int slot) = 0;
    // Without waiting: has the GPU finished the frame of `slot`? (GL: unknown, false.)
    virtual bool finished(int slot) = 0;
    virtual void wait_all() = 0;  // the application's own wait (its fences / glFinish), not nlbt's
    virtual Image8 color(int slot) = 0;
    virtual std::vector<float> depth(int slot) = 0;
    virtual std::string backend() const = 0;
    FrameTargets::Content content = FrameTargets::Content::Frame;  // what record asks for
    bool srgb =
        true;  // the colour targets' format: RGBA8 sRGB, else RGBA8 unorm (linear values); before create_targets
};

#ifdef NLBT_TEST_VULKAN
class VulkanApp final : public AppGpu {
public:
    VulkanApp() { app_.create(); }
    ~VulkanApp() override {
        vkDeviceWaitIdle(app_.device);
        for (Slot& s : slots_) {
            vkDestroyImage(app_.device, s.color, nullptr);
            vkDestroyImage(app_.device, s.depth, nullptr);
            vkDestroyBuffer(app_.device, s.readback, nullptr);
            for (VkDeviceMemory m : {s.color_memory, s.depth_memory, s.readback_memory})
                vkFreeMemory(app_.device, m, nullptr);
            vkDestroyFence(app_.device, s.fence, nullptr);
        }
        if (pool_) vkDestroyCommandPool(app_.device, pool_, nullptr);
        app_.destroy();
    }
    std::string backend() const override { return "vulkan"; }

    ContextDesc context_desc() override {
        objects_ = app_.objects();
        ContextDesc d;
        d.backend = Backend::Vulkan;
        d.validation = true;
        d.on_message = test::test_device_options().on_message;
        d.vulkan = &objects_;
        return d;
    }

    void create_targets(int width, int height) override {
        width_ = uint32_t(width);
        height_ = uint32_t(height);
        VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pool.queueFamilyIndex = app_.family;
        REQUIRE(vkCreateCommandPool(app_.device, &pool, nullptr, &pool_) == VK_SUCCESS);
        for (Slot& s : slots_) {
            s.color = image(srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, s.color_memory);
            s.depth = image(VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, s.depth_memory);
            VkBufferCreateInfo b{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
            b.size = uint64_t(width_) * height_ * 8;
            b.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
            REQUIRE(vkCreateBuffer(app_.device, &b, nullptr, &s.readback) == VK_SUCCESS);
            VkMemoryRequirements req;
            vkGetBufferMemoryRequirements(app_.device, s.readback, &req);
            s.readback_memory =
                allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
            REQUIRE(vkBindBufferMemory(app_.device, s.readback, s.readback_memory, 0) == VK_SUCCESS);
            REQUIRE(vkMapMemory(app_.device, s.readback_memory, 0, VK_WHOLE_SIZE, 0, &s.mapped) == VK_SUCCESS);
            VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
            a.commandPool = pool_;
            a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
            a.commandBufferCount = 1;
            REQUIRE(vkAllocateCommandBuffers(app_.device, &a, &s.cb) == VK_SUCCESS);
            VkFenceCreateInfo f{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            REQUIRE(vkCreateFence(app_.device, &f, nullptr, &s.fence) == VK_SUCCESS);
        }
    }

    Result<FrameResult> record(Context& context, SceneRenderer& renderer, const FrameDesc& desc, int slot) override {
        Slot& s = slots_[slot];
        vkResetCommandBuffer(s.cb, 0);
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        REQUIRE(vkBeginCommandBuffer(s.cb, &begin) == VK_SUCCESS);
        VulkanFrameTargets v;
        v.command_buffer = s.cb;
        v.color = {s.color, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
        v.depth = {s.depth, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
        FrameTargets targets;
        targets.color_format = srgb ? TargetFormat::RGBA8Srgb : TargetFormat::RGBA8Unorm;
        targets.vulkan = &v;
        targets.content = content;
        auto result = renderer.render_to(desc, targets);
        if (!result) {
            vkEndCommandBuffer(s.cb);  // an InvalidInput error recorded nothing: the application drops it
            return result;
        }
        // The application's own work after nlbt's, in the same command buffer: its copies of both targets.
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {width_, height_, 1};
        vkCmdCopyImageToBuffer(s.cb, s.color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.readback, 1, &region);
        region.bufferOffset = uint64_t(width_) * height_ * 4;
        region.imageSubresource.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
        vkCmdCopyImageToBuffer(s.cb, s.depth, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.readback, 1, &region);
        VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(s.cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0, nullptr,
                             0, nullptr);
        REQUIRE(vkEndCommandBuffer(s.cb) == VK_SUCCESS);
        // Submitted with nlbt's timeline signal added to the application's own (here: its fence).
        const VkSemaphore timeline = timeline_semaphore(context);
        REQUIRE(timeline != VK_NULL_HANDLE);
        VkTimelineSemaphoreSubmitInfo values{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
        values.signalSemaphoreValueCount = 1;
        values.pSignalSemaphoreValues = &result->vulkan_signal_value;
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO, &values};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &s.cb;
        submit.signalSemaphoreCount = 1;
        submit.pSignalSemaphores = &timeline;
        vkResetFences(app_.device, 1, &s.fence);
        REQUIRE(vkQueueSubmit(app_.queue, 1, &submit, s.fence) == VK_SUCCESS);
        s.submitted = true;
        return result;
    }

    bool finished(int slot) override { return vkGetFenceStatus(app_.device, slots_[slot].fence) == VK_SUCCESS; }
    void wait_all() override {
        for (const Slot& s : slots_)
            if (s.submitted) REQUIRE(vkWaitForFences(app_.device, 1, &s.fence, VK_TRUE, UINT64_MAX) == VK_SUCCESS);
    }
    Image8 color(int slot) override {
        Image8 out{int(width_), int(height_)};
        std::memcpy(out.rgba.data(), slots_[slot].mapped, out.rgba.size());
        return out;
    }
    std::vector<float> depth(int slot) override {
        std::vector<float> out(size_t(width_) * height_);
        std::memcpy(out.data(), static_cast<const uint8_t*>(slots_[slot].mapped) + out.size() * 4, out.size() * 4);
        return out;
    }

private:
    struct Slot {
        VkImage color = VK_NULL_HANDLE, depth = VK_NULL_HANDLE;
        VkDeviceMemory color_memory = VK_NULL_HANDLE, depth_memory = VK_NULL_HANDLE, readback_memory = VK_NULL_HANDLE;
        VkBuffer readback = VK_NULL_HANDLE;
        void* mapped = nullptr;
        VkCommandBuffer cb = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        bool submitted = false;
    };

    VkDeviceMemory allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags flags) {
        VkPhysicalDeviceMemoryProperties props;
        vkGetPhysicalDeviceMemoryProperties(app_.physical, &props);
        uint32_t type = 0;
        while (type < props.memoryTypeCount &&
               !((req.memoryTypeBits & (1u << type)) && (props.memoryTypes[type].propertyFlags & flags) == flags))
            ++type;
        REQUIRE(type < props.memoryTypeCount);
        VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        info.allocationSize = req.size;
        info.memoryTypeIndex = type;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        REQUIRE(vkAllocateMemory(app_.device, &info, nullptr, &memory) == VK_SUCCESS);
        return memory;
    }

    VkImage image(VkFormat format, VkImageUsageFlags usage, VkDeviceMemory& memory) {
        VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        info.imageType = VK_IMAGE_TYPE_2D;
        info.format = format;
        info.extent = {width_, height_, 1};
        info.mipLevels = 1;
        info.arrayLayers = 1;
        info.samples = VK_SAMPLE_COUNT_1_BIT;
        info.tiling = VK_IMAGE_TILING_OPTIMAL;
        info.usage = usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        VkImage out = VK_NULL_HANDLE;
        REQUIRE(vkCreateImage(app_.device, &info, nullptr, &out) == VK_SUCCESS);
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(app_.device, out, &req);
        memory = allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        REQUIRE(vkBindImageMemory(app_.device, out, memory, 0) == VK_SUCCESS);
        return out;
    }

    test::vulkan_app::App app_;
    VulkanObjects objects_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    Slot slots_[2];
    uint32_t width_ = 0, height_ = 0;
};
#endif

#ifdef NLBT_TEST_GL
class GlApp final : public AppGpu {
public:
    ~GlApp() override {
        glDeleteTextures(2, colors_);
        glDeleteTextures(2, depths_);
    }
    std::string backend() const override { return "gl"; }
    ContextDesc context_desc() override {
        ContextDesc d;
        d.backend = Backend::OpenGL;
        d.validation = true;
        d.on_message = test::test_device_options().on_message;
        d.gl_use_current_context = true;
        return d;
    }
    void create_targets(int width, int height) override {
        width_ = width;
        height_ = height;
        glCreateTextures(GL_TEXTURE_2D, 2, colors_);
        glCreateTextures(GL_TEXTURE_2D, 2, depths_);
        for (int i = 0; i < 2; ++i) {
            glTextureStorage2D(colors_[i], 1, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, width, height);
            glTextureStorage2D(depths_[i], 1, GL_DEPTH_COMPONENT32F, width, height);
        }
    }
    Result<FrameResult> record(Context&, SceneRenderer& renderer, const FrameDesc& desc, int slot) override {
        FrameTargets targets;
        targets.color_format = srgb ? TargetFormat::RGBA8Srgb : TargetFormat::RGBA8Unorm;
        targets.gl_color_texture = colors_[slot];
        targets.gl_depth_texture = depths_[slot];
        targets.content = content;
        return renderer.render_to(desc, targets);
    }
    bool finished(int) override { return false; }
    void wait_all() override { glFinish(); }
    Image8 color(int slot) override {
        Image8 out(width_, height_);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glGetTextureImage(colors_[slot], 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(out.rgba.size()), out.rgba.data());
        return out;
    }
    std::vector<float> depth(int slot) override {
        std::vector<float> out(size_t(width_) * size_t(height_));
        glGetTextureImage(depths_[slot], 0, GL_DEPTH_COMPONENT, GL_FLOAT, GLsizei(out.size() * 4), out.data());
        return out;
    }
    GLuint color_texture(int slot) const { return colors_[slot]; }

private:
    test::gl::AppContext context_;  // made current first
    GLuint colors_[2] = {}, depths_[2] = {};
    int width_ = 0, height_ = 0;
};
#endif

std::unique_ptr<AppGpu> make_app() {
#ifdef NLBT_TEST_VULKAN
    if (test::backend_under_test() == gpu::BackendType::Vulkan) return std::make_unique<VulkanApp>();
#endif
#ifdef NLBT_TEST_GL
    if (test::backend_under_test() == gpu::BackendType::OpenGL) return std::make_unique<GlApp>();
#endif
    return nullptr;
}

// The application's GPU objects, then nlbt's Context and renderer over them (destroyed in the reverse order).
struct Harness {
    std::unique_ptr<AppGpu> app;
    std::unique_ptr<Context> context;
    std::unique_ptr<SceneRenderer> renderer;
    Harness(const Scene& scene, int width, int height, BeamOptions options = {}, bool srgb = true) {
        app = make_app();
        REQUIRE(app);
        app->srgb = srgb;
        app->create_targets(width, height);
        auto c = Context::create(app->context_desc());
        REQUIRE_MESSAGE(c.has_value(), (c ? std::string() : c.error().message));
        context = std::move(c).value();
        auto r = context->create_renderer(scene, options);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        renderer = std::move(r).value();
    }
    ~Harness() {
        renderer.reset();
        context.reset();
        app.reset();
    }
    FrameResult record(const FrameDesc& desc, int slot) {
        auto r = app->record(*context, *renderer, desc, slot);
        REQUIRE_MESSAGE(r.has_value(), (r ? std::string() : r.error().message));
        return *r;
    }
    // The statistics of `count` frames, polled without waiting (the application has waited for its own work).
    std::vector<FrameStats> stats(size_t count) {
        std::vector<FrameStats> out;
        for (int tries = 0; tries < 2000 && out.size() < count; ++tries) {
            for (FrameStats& s : renderer->take_stats(false)) out.push_back(std::move(s));
            if (out.size() < count) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return out;
    }
};

// The app scene's options: a coarse BT mesh for the sphere, so that frames are quick.
BeamOptions app_options() {
    BeamOptions o;
    o.bt_triangles = 200;
    return o;
}

// The depth the application's projection gives the floor (y = 0) at pixel (x, y), from the ray through its centre.
float floor_depth(const glm::mat4& projection, const glm::mat4& view, int x, int y, int width, int height) {
    const glm::mat4 inv = glm::inverse(projection * view);
    const glm::vec2 ndc(2.0f * (float(x) + 0.5f) / float(width) - 1.0f,
                        2.0f * (float(y) + 0.5f) / float(height) - 1.0f);
    const glm::vec4 a = inv * glm::vec4(ndc, 0.25f, 1.0f), b = inv * glm::vec4(ndc, 0.75f, 1.0f);
    const glm::vec3 p0 = glm::vec3(a) / a.w, p1 = glm::vec3(b) / b.w;
    const glm::vec3 hit = p0 + (p1 - p0) * (-p0.y / (p1.y - p0.y));
    const glm::vec4 clip = projection * view * glm::vec4(hit, 1.0f);
    return clip.z / clip.w;
}

// Reverse-Z of the app frame's perspective (depth 1 at the near plane, 0 at the far one).
glm::mat4 reverse_z_projection() {
    const float f = 1.0f / std::tan(0.45f), aspect = float(test::kWidth) / float(test::kHeight), n = 0.1f, far = 50.0f;
    glm::mat4 p(0.0f);
    p[0][0] = f / aspect;
    p[1][1] = -f;
    p[2][2] = n / (far - n);
    p[2][3] = -1.0f;
    p[3][2] = far * n / (far - n);
    return p;
}

void check_depth(const std::vector<float>& depth, const FrameDesc& desc, float background) {
    const int w = desc.width, h = desc.height;
    // The top row sees the sky: the cleared far plane.
    for (int x = 0; x < w; x += 16) CHECK(depth[size_t(x)] == doctest::Approx(background).epsilon(1e-6));
    // The bottom rows see the floor: the application's projection of it.
    int checked = 0;
    for (int y = h - 8; y < h; ++y)
        for (int x = 4; x < w; x += 12) {
            const float expected = floor_depth(*desc.projection, *desc.view, x, y, w, h);
            CAPTURE(x);
            CAPTURE(y);
            CHECK(depth[size_t(y) * size_t(w) + size_t(x)] == doctest::Approx(expected).epsilon(1e-4));
            ++checked;
        }
    CHECK(checked > 50);
}

}  // namespace

TEST_CASE("render_to: two frames in flight in the application's targets, no CPU wait, equal to render()") {
    test::clear_device_messages();
    const test::AppScene scene = test::app_scene();
    Harness h(scene.scene, test::kWidth, test::kHeight, app_options());

    const FrameDesc a = test::app_frame();
    FrameDesc b = test::app_frame();
    const NodeTransform moved[] = {{scene.sphere_node, glm::translate(glm::mat4(1.0f), glm::vec3(-0.3f, 0.8f, 0.6f))}};
    b.node_transforms = moved;
    b.projection = reverse_z_projection();

    const FrameResult ra = h.record(a, 0);
    const bool a_running = !h.app->finished(0);  // recording the next frame while the GPU still runs this one
    const FrameResult rb = h.record(b, 1);
    const std::string state = h.app->backend() == "gl" ? "unknown to the application (GL)"
                              : a_running              ? "still running"
                                                       : "done";
    MESSAGE(h.app->backend() << ": frame " << ra.frame << " was " << state << " when frame " << rb.frame
                             << " began recording");
    // The target of the issue: a frame recorded into the application's command buffer makes no CPU wait.
    CHECK(ra.cpu_waits == 0);
    CHECK(rb.cpu_waits == 0);
    CHECK(ra.beam_traced);
    CHECK(ra.stats_pending);
    CHECK(ra.image.rgba.empty());
    CHECK(rb.frame == ra.frame + 1);
    CHECK(ra.stats.beams > 0);
    h.app->wait_all();
    const std::vector<FrameStats> stats = h.stats(2);
    REQUIRE(stats.size() == 2);
    CHECK(stats[0].frame == ra.frame);
    CHECK(stats[1].frame == rb.frame);
    const Image8 got_a = h.app->color(0), got_b = h.app->color(1);
    for (int slot : {0, 1})
        CHECK(write_png(test::artifact_dir() + "/render_to_" + std::to_string(slot) + "_" + h.app->backend() + ".png",
                        slot ? got_b : got_a)
                  .has_value());
    const std::vector<float> depth_a = h.app->depth(0), depth_b = h.app->depth(1);

    // The same frames through render(), which reads its picture back: the same picture and statistics.
    auto ea = h.renderer->render(a);
    REQUIRE(ea.has_value());
    auto eb = h.renderer->render(b);
    REQUIRE(eb.has_value());
    CHECK(test::expect_images_close("render_to_a_" + h.app->backend(), got_a, encode_srgb(ea->image), 2, 0.001));
    CHECK(test::expect_images_close("render_to_b_" + h.app->backend(), got_b, encode_srgb(eb->image), 2, 0.001));
    CHECK(compare_images(got_a, got_b, 2).fraction_over > 0.02);  // the moved sphere: two different frames
    CHECK(stats[0].stats.fragments == ea->stats.fragments);
    CHECK(stats[0].stats.covered_px == ea->stats.covered_px);
    CHECK(stats[0].stats.unmapped_mirror_px == ea->stats.unmapped_mirror_px);
    CHECK(stats[0].stats.overdraw == doctest::Approx(ea->stats.overdraw));
    CHECK(stats[1].stats.fragments == eb->stats.fragments);
    CHECK(stats[1].stats.covered_px == eb->stats.covered_px);
    CHECK(stats[0].stats.covered_px > 0);
    CHECK(stats[0].stats.gpu_timed == ea->stats.gpu_timed);
    // And like the independent ray tracer.
    CHECK(test::expect_images_close("render_to_reference_" + h.app->backend(), got_a,
                                    test::reference_of(scene.scene, a, h.renderer->options().max_depth), 16, 0.03));
    // Depth in the application's convention: forward for a, reverse-Z for b.
    check_depth(depth_a, a, 1.0f);
    check_depth(depth_b, b, 0.0f);
    test::check_no_messages();
}

TEST_CASE("render_to: the Fig. 1 scene at its small scale records with no CPU wait") {
    test::clear_device_messages();
    samples::MirrorTeapotScene teapot = samples::build_mirror_teapot_scene({samples::SceneScale::Small});
    const int w = 256, h = 192;
    BeamOptions options;
    options.bt_triangles = 200;  // quick: the small scene, one bounce
    options.max_depth = 1;
    Harness harness(teapot.scene, w, h, options);
    FrameDesc d;
    d.width = w;
    d.height = h;
    const FrameResult r = harness.record(d, 0);
    CHECK(r.cpu_waits == 0);
    CHECK(r.stats.beams > 50);
    harness.app->wait_all();
    REQUIRE(harness.stats(1).size() == 1);
    auto expected = harness.renderer->render(d);
    REQUIRE(expected.has_value());
    MESSAGE(harness.app->backend() << ": Fig. 1 small, " << r.stats.beams << " beams: render_to " << r.render_ms
                                   << " ms of CPU (no wait), render " << expected->render_ms << " ms ("
                                   << expected->cpu_waits << " waits)");
    CHECK(test::expect_images_close("render_to_fig1_" + harness.app->backend(), harness.app->color(0),
                                    encode_srgb(expected->image), 2, 0.001));
    test::check_no_messages();
}

TEST_CASE("render_to: targets that are missing or wrong are errors naming the field, and record nothing") {
    test::clear_device_messages();
    const test::AppScene scene = test::app_scene();
    Harness h(scene.scene, test::kWidth, test::kHeight, app_options());
    const FrameDesc a = test::app_frame();
    auto none = h.renderer->render_to(a, FrameTargets{});
    REQUIRE_FALSE(none.has_value());
    CHECK(none.error().kind == ErrorKind::InvalidInput);
    CHECK(none.error().message.find("FrameTargets::") != std::string::npos);
    MESSAGE(none.error().message);
    // A frame of another size than the targets: GL checks the texture; Vulkan cannot ask an image its size, so
    // the frame's own size check stands for it there.
    FrameDesc bad = a;
    bad.width = 0;
    auto sized = h.app->record(*h.context, *h.renderer, bad, 0);
    REQUIRE_FALSE(sized.has_value());
    CHECK(sized.error().message.find("FrameDesc::width/height") != std::string::npos);
#ifdef NLBT_TEST_GL
    if (h.app->backend() == "gl") {
        FrameDesc small = a;
        small.width = 80;
        FrameTargets t;
        t.gl_color_texture = static_cast<GlApp&>(*h.app).color_texture(0);
        auto r = h.renderer->render_to(small, t);
        REQUIRE_FALSE(r.has_value());
        CHECK(r.error().message.find("FrameTargets::gl_color_texture") != std::string::npos);
        CHECK(r.error().message.find("160x120") != std::string::npos);
        MESSAGE(r.error().message);
        t.color_format = TargetFormat::BGRA8Srgb;
        auto bgra = h.renderer->render_to(a, t);
        REQUIRE_FALSE(bgra.has_value());
        CHECK(bgra.error().message.find("BGRA") != std::string::npos);
    }
#endif
    // The pair pipeline reads its list sizes back inside a frame: refused by name.
    BeamOptions pairs = app_options();
    pairs.raster = BeamOptions::Raster::PairPipeline;
    auto pr = h.context->create_renderer(scene.scene, pairs);
    REQUIRE(pr.has_value());
    auto refused = h.app->record(*h.context, **pr, a, 0);
    REQUIRE_FALSE(refused.has_value());
    CHECK(refused.error().message.find("raster PairPipeline") != std::string::npos);
    // After the errors, a frame still records and comes out right (nothing was left half-recorded).
    const FrameResult ok = h.record(a, 1);
    CHECK(ok.cpu_waits == 0);
    h.app->wait_all();
    auto expected = h.renderer->render(a);
    REQUIRE(expected.has_value());
    CHECK(test::expect_images_close("render_to_after_errors_" + h.app->backend(), h.app->color(1),
                                    encode_srgb(expected->image), 2, 0.001));
    test::check_no_messages();
}

TEST_CASE("render_to: the reflections alone, alpha the mask, for an engine that shades the rest itself") {
    test::clear_device_messages();
    const test::AppScene scene = test::app_scene();
    Harness h(scene.scene, test::kWidth, test::kHeight, app_options());
    const FrameDesc a = test::app_frame();
    h.record(a, 0);
    h.app->content = FrameTargets::Content::Reflections;
    const FrameResult r = h.record(a, 1);
    CHECK(r.cpu_waits == 0);
    h.app->wait_all();
    const Image8 frame = h.app->color(0), reflections = h.app->color(1);
    CHECK(write_png(test::artifact_dir() + "/render_to_reflections_" + h.app->backend() + ".png", reflections)
              .has_value());
    // Inside the mask the frame's own pixels; outside nothing at all.
    size_t masked = 0, differ = 0, stray = 0;
    for (size_t i = 0; i < frame.rgba.size(); i += 4) {
        if (reflections.rgba[i + 3] == 255) {
            ++masked;
            for (int c = 0; c < 3; ++c) differ += std::abs(int(frame.rgba[i + c]) - int(reflections.rgba[i + c])) > 1;
        } else {
            for (int c = 0; c < 4; ++c) stray += reflections.rgba[i + c] != 0;
        }
    }
    const size_t pixels = frame.rgba.size() / 4;
    MESSAGE(h.app->backend() << ": " << masked << " of " << pixels << " pixels are the mirror sphere's");
    CHECK(differ == 0);
    CHECK(stray == 0);
    // The sphere (radius 0.8 at 5.3 from the eye, 0.9 rad field of view) covers about 9 % of the picture.
    CHECK(masked > pixels / 25);
    CHECK(masked < pixels / 6);
    // Depth stays the whole frame's (the floor, the sky).
    check_depth(h.app->depth(1), a, 1.0f);
    test::check_no_messages();
}

TEST_CASE("render_to: a scene without mirrors, into linear RGBA8 targets, equals render()'s picture") {
    test::clear_device_messages();
    test::AppScene scene = test::app_scene();
    // The sphere diffuse: nothing to beam trace, the eye pass alone.
    for (Material& m : scene.scene.materials) m.metallic = 0.0f;
    REQUIRE_FALSE(scene_has_mirrors(scene.scene));
    Harness h(scene.scene, test::kWidth, test::kHeight, {}, false);
    const FrameDesc a = test::app_frame();
    const FrameResult r = h.record(a, 0);
    CHECK_FALSE(r.beam_traced);
    CHECK_FALSE(r.stats_pending);
    CHECK(r.cpu_waits == 0);
    h.app->wait_all();
    CHECK(h.renderer->take_stats(true).empty());
    auto expected = h.renderer->render(a);
    REQUIRE(expected.has_value());
    // An unorm target receives the linear values as they are: render()'s linear picture, quantized.
    const Image8 got = h.app->color(0);
    Image8 linear(a.width, a.height);
    for (size_t i = 0; i < linear.rgba.size(); ++i)
        linear.rgba[i] = uint8_t(std::lround(std::clamp(expected->image.rgba[i], 0.0f, 1.0f) * 255.0f));
    CHECK(test::expect_images_close("render_to_linear_" + h.app->backend(), got, linear, 1, 0.0));
    check_depth(h.app->depth(0), a, 1.0f);
    test::check_no_messages();
}
