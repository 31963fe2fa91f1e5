// An application that embeds nlbt from its installed package: it makes its own Vulkan device and its own EGL context,
// builds a mirror scene in code (nothing read from nlbt's source tree), renders it through both, and checks the
// pixels: the mirror shows the floor's checkers, and the two APIs agree. Then, on each, it has nlbt render the frame
// into a target of its own (render_to: a VkImage recorded into its own command buffer; a GL texture), reads that back
// itself and finds render()'s picture there.
#include <nlbt/nlbt.hpp>
#include <nlbt/vulkan.hpp>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <vulkan/vulkan.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr int kWidth = 160, kHeight = 120;

bool fail(const std::string& what) {
    std::fprintf(stderr, "consumer: %s\n", what.c_str());
    return false;
}

// ---- The scene: a checkered floor and a mirror sphere under the sky. ----

int add_material(nlbt::Scene& s, const nlbt::Material& m) {
    s.materials.push_back(m);
    return int(s.materials.size()) - 1;
}

void add_object(nlbt::Scene& s, nlbt::Primitive p) {
    for (const glm::vec3& v : p.positions) p.bounds.extend(v);
    nlbt::Mesh mesh;
    mesh.primitives.push_back(std::move(p));
    s.meshes.push_back(std::move(mesh));
    nlbt::Node node;
    node.mesh = int(s.meshes.size()) - 1;
    s.nodes.push_back(node);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

nlbt::Scene mirror_scene() {
    nlbt::Scene s;
    s.environment = nlbt::Environment::Sky;
    nlbt::SceneImage checker;
    checker.width = checker.height = 8;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const bool dark = (x + y) % 2;
            const uint8_t c[4] = {uint8_t(dark ? 30 : 235), uint8_t(dark ? 50 : 235), uint8_t(dark ? 170 : 235), 255};
            checker.rgba.insert(checker.rgba.end(), c, c + 4);
        }
    s.images.push_back(checker);
    nlbt::SceneTexture texture;
    texture.image = 0;
    texture.mag = texture.min = nlbt::FilterMode::Nearest;
    s.textures.push_back(texture);

    nlbt::Material floor;
    floor.metallic = 0.0f;
    floor.base_color_texture = 0;
    floor.double_sided = true;
    nlbt::Primitive quad;
    quad.material = add_material(s, floor);
    quad.positions = {{-5, 0, 5}, {5, 0, 5}, {5, 0, -5}, {-5, 0, -5}};
    quad.normals.assign(4, glm::vec3(0, 1, 0));
    quad.texcoords = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    add_object(s, quad);

    nlbt::Material mirror;
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    nlbt::Primitive sphere;
    sphere.material = add_material(s, mirror);
    const int segments = 32, rings = 16;
    const glm::vec3 centre(0.0f, 1.0f, 0.0f);
    for (int r = 0; r <= rings; ++r)
        for (int k = 0; k <= segments; ++k) {
            const float theta = 3.14159265f * float(r) / float(rings), phi = 6.2831853f * float(k) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            sphere.positions.push_back(centre + n);
            sphere.normals.push_back(n);
        }
    for (int r = 0; r < rings; ++r)
        for (int k = 0; k < segments; ++k) {
            const uint32_t a = uint32_t(r * (segments + 1) + k), b = a + uint32_t(segments + 1);
            if (r > 0) sphere.indices.insert(sphere.indices.end(), {a, b, a + 1});
            if (r < rings - 1) sphere.indices.insert(sphere.indices.end(), {a + 1, b, b + 1});
        }
    add_object(s, sphere);

    nlbt::Light sun;
    sun.type = nlbt::LightType::Directional;
    sun.intensity = 2.0f;
    s.lights.push_back(sun);
    nlbt::Node light;
    light.light = 0;
    light.rotation = glm::quat(glm::vec3(-1.0f, 0.5f, 0.0f));
    s.nodes.push_back(light);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return s;
}

nlbt::FrameDesc frame_desc() {
    nlbt::FrameDesc d;
    d.width = kWidth;
    d.height = kHeight;
    d.view = glm::lookAt(glm::vec3(0.0f, 2.0f, 4.0f), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(0, 1, 0));
    d.projection = nlbt::clip_from_gl(glm::perspective(0.8f, float(kWidth) / float(kHeight), 0.1f, 100.0f));
    return d;
}

// Renders the scene on `context` and keeps the picture, sRGB-encoded.
bool render(nlbt::Context& context, const nlbt::Scene& scene, nlbt::Image8& out) {
    auto renderer = context.create_renderer(scene);
    if (!renderer) return fail("create_renderer: " + renderer.error().message);
    auto frame = (*renderer)->render(frame_desc());
    if (!frame) return fail("render: " + frame.error().message);
    if (!frame->beam_traced || frame->stats.beams == 0) return fail("the mirror was not beam traced");
    std::printf("consumer: %s: %zu beams, %.0f ms, %llu CPU waits\n", context.device_name().c_str(), frame->stats.beams,
                frame->render_ms, static_cast<unsigned long long>(frame->cpu_waits));
    out = nlbt::encode_srgb(frame->image);
    return true;
}

// ---- The application's Vulkan device, created as an engine would, with what nlbt needs enabled. ----

struct AppVulkan {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    nlbt::VulkanObjects objects;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};

    bool create() {
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "nlbt consumer";
        app.apiVersion = VK_API_VERSION_1_3;
        VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        info.pApplicationInfo = &app;
        if (vkCreateInstance(&info, nullptr, &instance) != VK_SUCCESS) return fail("vkCreateInstance failed");
        uint32_t n = 1;
        if (vkEnumeratePhysicalDevices(instance, &n, &physical) < 0 || n == 0) return fail("no Vulkan device");
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(physical, &props);
        if (props.apiVersion < VK_API_VERSION_1_3) return fail("the device is not Vulkan 1.3");
        VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        vkGetPhysicalDeviceFeatures2(physical, &supported);
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, fp.data());
        uint32_t family = 0;
        while (family < families && !(fp[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;
        if (family == families) return fail("no graphics queue");

        v13.dynamicRendering = VK_TRUE;
        v12.timelineSemaphore = VK_TRUE;
        v12.pNext = &v13;
        features.pNext = &v12;
        features.features.fragmentStoresAndAtomics = supported.features.fragmentStoresAndAtomics;
        features.features.vertexPipelineStoresAndAtomics = supported.features.vertexPipelineStoresAndAtomics;
        const char* extension = VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        q.queueFamilyIndex = family;
        q.queueCount = 1;
        q.pQueuePriorities = &priority;
        VkDeviceCreateInfo dinfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
        dinfo.queueCreateInfoCount = 1;
        dinfo.pQueueCreateInfos = &q;
        dinfo.enabledExtensionCount = 1;
        dinfo.ppEnabledExtensionNames = &extension;
        if (vkCreateDevice(physical, &dinfo, nullptr, &device) != VK_SUCCESS) return fail("vkCreateDevice failed");
        objects.instance = instance;
        objects.physical_device = physical;
        objects.device = device;
        vkGetDeviceQueue(device, family, 0, &objects.queue);
        objects.queue_family = family;
        objects.api_version = VK_API_VERSION_1_3;
        objects.enabled_device_extensions = {extension};
        objects.enabled_features = &features;
        objects.get_instance_proc_addr = vkGetInstanceProcAddr;
        return true;
    }
    ~AppVulkan() {
        if (device) vkDestroyDevice(device, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

// The frame rendered by nlbt into the application's own image, recorded into its own command buffer, which it submits
// with nlbt's timeline signal and reads back itself.
bool render_to_own_image(AppVulkan& app, nlbt::Context& context, const nlbt::Scene& scene, nlbt::Image8& out) {
    auto renderer = context.create_renderer(scene);
    if (!renderer) return fail("create_renderer: " + renderer.error().message);
    VkDevice d = app.device;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = VK_FORMAT_R8G8B8A8_SRGB;
    ii.extent = {uint32_t(kWidth), uint32_t(kHeight), 1};
    ii.mipLevels = ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    VkImage image = VK_NULL_HANDLE;
    if (vkCreateImage(d, &ii, nullptr, &image) != VK_SUCCESS) return fail("vkCreateImage failed");
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = uint64_t(kWidth) * kHeight * 4;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    if (vkCreateBuffer(d, &bi, nullptr, &buffer) != VK_SUCCESS) return fail("vkCreateBuffer failed");
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(app.physical, &mem);
    auto allocate = [&](VkMemoryRequirements req, VkMemoryPropertyFlags want) {
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        while (ai.memoryTypeIndex < mem.memoryTypeCount &&
               !((req.memoryTypeBits >> ai.memoryTypeIndex & 1u) &&
                 (mem.memoryTypes[ai.memoryTypeIndex].propertyFlags & want) == want))
            ++ai.memoryTypeIndex;
        VkDeviceMemory m = VK_NULL_HANDLE;
        vkAllocateMemory(d, &ai, nullptr, &m);
        return m;
    };
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(d, image, &req);
    VkDeviceMemory image_memory = allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    vkBindImageMemory(d, image, image_memory, 0);
    vkGetBufferMemoryRequirements(d, buffer, &req);
    VkDeviceMemory host = allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    vkBindBufferMemory(d, buffer, host, 0);
    VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cp.queueFamilyIndex = app.objects.queue_family;
    VkCommandPool pool = VK_NULL_HANDLE;
    vkCreateCommandPool(d, &cp, nullptr, &pool);
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ca.commandPool = pool;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    vkAllocateCommandBuffers(d, &ca, &cb);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cb, &begin);
    nlbt::VulkanFrameTargets targets;
    targets.command_buffer = cb;
    targets.color = {image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
    nlbt::FrameTargets t;
    t.color_format = nlbt::TargetFormat::RGBA8Srgb;
    t.vulkan = &targets;
    auto frame = (*renderer)->render_to(frame_desc(), t);
    bool ok = bool(frame);
    if (!frame) fail("render_to: " + frame.error().message);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(kWidth), uint32_t(kHeight), 1};
    if (ok) vkCmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0, nullptr, 0,
                         nullptr);
    vkEndCommandBuffer(cb);
    if (ok) {
        const VkSemaphore timeline = nlbt::timeline_semaphore(context);
        VkTimelineSemaphoreSubmitInfo values{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
        values.signalSemaphoreValueCount = 1;
        values.pSignalSemaphoreValues = &frame->vulkan_signal_value;
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO, &values};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cb;
        submit.signalSemaphoreCount = 1;
        submit.pSignalSemaphores = &timeline;
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VkFence fence = VK_NULL_HANDLE;
        vkCreateFence(d, &fi, nullptr, &fence);
        ok = vkQueueSubmit(app.objects.queue, 1, &submit, fence) == VK_SUCCESS &&
             vkWaitForFences(d, 1, &fence, VK_TRUE, UINT64_MAX) == VK_SUCCESS;
        vkDestroyFence(d, fence, nullptr);
        void* mapped = nullptr;
        out = nlbt::Image8(kWidth, kHeight);
        if (ok && vkMapMemory(d, host, 0, VK_WHOLE_SIZE, 0, &mapped) == VK_SUCCESS) {
            std::memcpy(out.rgba.data(), mapped, out.rgba.size());
            vkUnmapMemory(d, host);
        }
        std::printf("consumer: vulkan render_to into the application's image: %llu CPU waits\n",
                    static_cast<unsigned long long>(frame->cpu_waits));
        if (frame->cpu_waits != 0) ok = fail("render_to waited");
    }
    renderer->reset();
    vkDestroyCommandPool(d, pool, nullptr);
    vkDestroyBuffer(d, buffer, nullptr);
    vkDestroyImage(d, image, nullptr);
    vkFreeMemory(d, host, nullptr);
    vkFreeMemory(d, image_memory, nullptr);
    return ok;
}

// ---- The application's GL context: EGL, surfaceless, 4.5 core. ----

struct AppGl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;

    bool create() {
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        display = get_platform_display
                      ? get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                      : eglGetDisplay(EGL_DEFAULT_DISPLAY);
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) return fail("no EGL display");
        if (!eglBindAPI(EGL_OPENGL_API)) return fail("EGL has no desktop OpenGL");
        const EGLint attribs[] = {
            EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
        if (context == EGL_NO_CONTEXT) return fail("no GL 4.5 core context");
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) return fail("eglMakeCurrent failed");
        return true;
    }
    ~AppGl() {
        if (context != EGL_NO_CONTEXT) {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display, context);
        }
        if (display != EGL_NO_DISPLAY) eglTerminate(display);
    }
};

// The frame rendered by nlbt into the application's own GL texture; the GL entry points are the application's own
// (asked of EGL: an engine has its loader).
bool render_to_own_texture(nlbt::Context& context, const nlbt::Scene& scene, nlbt::Image8& out) {
    using CreateTextures = void (*)(unsigned, int, unsigned*);
    using TextureStorage2D = void (*)(unsigned, int, unsigned, int, int);
    using GetTextureImage = void (*)(unsigned, int, unsigned, unsigned, int, void*);
    using DeleteTextures = void (*)(int, const unsigned*);
    using PixelStorei = void (*)(unsigned, int);
    const auto create = reinterpret_cast<CreateTextures>(eglGetProcAddress("glCreateTextures"));
    const auto storage = reinterpret_cast<TextureStorage2D>(eglGetProcAddress("glTextureStorage2D"));
    const auto get = reinterpret_cast<GetTextureImage>(eglGetProcAddress("glGetTextureImage"));
    const auto destroy = reinterpret_cast<DeleteTextures>(eglGetProcAddress("glDeleteTextures"));
    const auto pixel_store = reinterpret_cast<PixelStorei>(eglGetProcAddress("glPixelStorei"));
    if (!create || !storage || !get || !destroy || !pixel_store) return fail("no GL 4.5 entry points");
    constexpr unsigned kTexture2D = 0x0DE1, kSrgb8Alpha8 = 0x8C43, kRgba = 0x1908, kUnsignedByte = 0x1401,
                       kPackAlignment = 0x0D05;
    auto renderer = context.create_renderer(scene);
    if (!renderer) return fail("create_renderer: " + renderer.error().message);
    unsigned texture = 0;
    create(kTexture2D, 1, &texture);
    storage(texture, 1, kSrgb8Alpha8, kWidth, kHeight);
    nlbt::FrameTargets t;
    t.color_format = nlbt::TargetFormat::RGBA8Srgb;
    t.gl_color_texture = texture;
    auto frame = (*renderer)->render_to(frame_desc(), t);
    bool ok = bool(frame);
    if (!frame) fail("render_to: " + frame.error().message);
    if (ok) {
        out = nlbt::Image8(kWidth, kHeight);
        pixel_store(kPackAlignment, 1);
        get(texture, 0, kRgba, kUnsignedByte, int(out.rgba.size()), out.rgba.data());
        std::printf("consumer: gl render_to into the application's texture: %llu CPU waits\n",
                    static_cast<unsigned long long>(frame->cpu_waits));
        if (frame->cpu_waits != 0) ok = fail("render_to waited");
    }
    renderer->reset();
    destroy(1, &texture);
    return ok;
}

// At most 0.5 % of the pixels beyond 2/255 of each other.
bool agree(const nlbt::Image8& a, const nlbt::Image8& b, const std::string& what) {
    int over = 0;
    for (size_t i = 0; i + 3 < a.rgba.size() && i + 3 < b.rgba.size(); i += 4) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
        over += d > 2;
    }
    std::printf("consumer: %s: %d of %d pixels beyond 2/255\n", what.c_str(), over, kWidth * kHeight);
    if (a.rgba.size() != b.rgba.size() || over * 200 > kWidth * kHeight) return fail(what + ": the pictures differ");
    return true;
}

// The mirror shows the floor: in the lower half of the sphere's disc (centred in the picture), both checker colours.
bool mirror_shows_floor(const nlbt::Image8& image, const char* api) {
    int dark = 0, light = 0, total = 0;
    const int cx = kWidth / 2, cy = kHeight / 2, radius = 25;
    for (int y = cy + 4; y < cy + radius; ++y)
        for (int x = cx - radius; x < cx + radius; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
            const uint8_t* p = image.pixel(x, y);
            ++total;
            dark += p[2] > p[0] + 60;
            light += p[0] > 150 && p[1] > 150 && p[2] > 150;
        }
    std::printf("consumer: %s: lower mirror disc %d px, %d blue, %d white\n", api, total, dark, light);
    if (dark * 20 < total || light * 20 < total) return fail(std::string(api) + ": the mirror does not show the floor");
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::printf("consumer: nlbt %s\n", nlbt::kVersion);
    const nlbt::Scene scene = mirror_scene();
    int messages = 0;
    const nlbt::MessageCallback on_message = [&](nlbt::MessageSeverity, const std::string& m) {
        ++messages;
        std::fprintf(stderr, "consumer: nlbt message: %s\n", m.c_str());
    };

    nlbt::Image8 vulkan_image, gl_image, vulkan_own, gl_own;
    {
        AppVulkan app;
        if (!app.create()) return 1;
        nlbt::ContextDesc desc;
        desc.backend = nlbt::Backend::Vulkan;
        desc.vulkan = &app.objects;
        desc.on_message = on_message;
        auto context = nlbt::Context::create(desc);
        if (!context) return fail("Vulkan context: " + context.error().message), 1;
        if (!render(**context, scene, vulkan_image)) return 1;
        if (!render_to_own_image(app, **context, scene, vulkan_own)) return 1;
    }
    {
        AppGl app;
        if (!app.create()) return 1;
        nlbt::ContextDesc desc;
        desc.backend = nlbt::Backend::OpenGL;
        desc.gl_use_current_context = true;
        desc.on_message = on_message;
        auto context = nlbt::Context::create(desc);
        if (!context) return fail("GL context: " + context.error().message), 1;
        if (!render(**context, scene, gl_image)) return 1;
        if (!render_to_own_texture(**context, scene, gl_own)) return 1;
        if (eglGetCurrentContext() != app.context) return fail("nlbt changed the current GL context"), 1;
    }
    if (argc > 1) {  // a folder for the pictures, to look at
        (void)nlbt::write_png(std::string(argv[1]) + "/consumer_vulkan.png", vulkan_image);
        (void)nlbt::write_png(std::string(argv[1]) + "/consumer_gl.png", gl_image);
    }
    if (!mirror_shows_floor(vulkan_image, "vulkan") || !mirror_shows_floor(gl_image, "gl")) return 1;
    // The two APIs agree, and each one's picture in the application's own target is render()'s.
    if (!agree(vulkan_image, gl_image, "GL vs Vulkan")) return 1;
    if (!agree(vulkan_own, vulkan_image, "Vulkan render_to vs render")) return 1;
    if (!agree(gl_own, gl_image, "GL render_to vs render")) return 1;
    if (messages) return fail(std::to_string(messages) + " driver messages"), 1;
    std::printf("consumer: ok\n");
    return 0;
}
