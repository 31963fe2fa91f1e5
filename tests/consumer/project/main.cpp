// An application that embeds nlbt from its installed package: it makes its own Vulkan device and its own EGL context,
// builds a mirror scene in code (nothing read from nlbt's source tree), renders it through both, and checks the
// pixels: the mirror shows the floor's checkers, and the two APIs agree.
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
        VkPhysicalDevice physical = VK_NULL_HANDLE;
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

    nlbt::Image8 vulkan_image, gl_image;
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
        if (eglGetCurrentContext() != app.context) return fail("nlbt changed the current GL context"), 1;
    }
    if (argc > 1) {  // a folder for the pictures, to look at
        (void)nlbt::write_png(std::string(argv[1]) + "/consumer_vulkan.png", vulkan_image);
        (void)nlbt::write_png(std::string(argv[1]) + "/consumer_gl.png", gl_image);
    }
    if (!mirror_shows_floor(vulkan_image, "vulkan") || !mirror_shows_floor(gl_image, "gl")) return 1;
    // The two APIs agree: at most 0.5 % of the pixels beyond 2/255.
    int over = 0;
    for (size_t i = 0; i + 3 < vulkan_image.rgba.size(); i += 4) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(vulkan_image.rgba[i + c]) - int(gl_image.rgba[i + c])));
        over += d > 2;
    }
    std::printf("consumer: GL vs Vulkan: %d of %d pixels beyond 2/255\n", over, kWidth * kHeight);
    if (over * 200 > kWidth * kHeight) return fail("GL and Vulkan disagree"), 1;
    if (messages) return fail(std::to_string(messages) + " driver messages"), 1;
    std::printf("consumer: ok\n");
    return 0;
}
