// embed_vulkan: the code an integrator copies. A minimal Vulkan "engine" owns its instance, device, queue, command
// buffers, colour and depth targets and fences, and runs two frames in flight. Each frame it records nlbt into its
// own command buffer (SceneRenderer::render_to: the scene with its mirror, beam traced, into the engine's targets,
// depth included), then draws its own objects over that picture with its own pipeline and the depth nlbt left, and
// submits once, adding nlbt's timeline signal. nlbt never waits and never submits; its statistics arrive frames
// later (take_stats). Only the public API (<nlbt/nlbt.hpp>, <nlbt/vulkan.hpp>) is used.
//
//   embed_vulkan [--frames N] [--width W] [--height H] [--out DIR] [--validation 0|1] [--compare-render 0|1]
//                [--gltf SCENE.gltf]
//
// It checks itself: zero CPU waits in nlbt per frame; the engine's markers in front of nlbt's objects and hidden
// behind them (nlbt's depth in the engine's projection); and with --compare-render 1, every other pixel of the last
// frame equal to render()'s picture of the same frame, and a JSON line with both paths' time per frame (the frames
// in flight, to the GPU's end, against render()'s). --gltf renders a glTF scene from its own camera instead of the
// engine's scene, without markers (e.g. the Fig. 1 scene: mirror_teapot --write-gltf fig1.glb).
#include <nlbt/nlbt.hpp>
#include <nlbt/vulkan.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

// The engine's shaders (marker.vert, marker.frag), compiled to SPIR-V at build time by glslangValidator.
#include "marker_frag.h"
#include "marker_vert.h"

namespace {

int fail(const std::string& what) {
    std::fprintf(stderr, "embed_vulkan: error: %s\n", what.c_str());
    return 1;
}

#define VK_CHECK(call)                                                                               \
    do {                                                                                             \
        const VkResult r_ = (call);                                                                  \
        if (r_ != VK_SUCCESS) throw std::runtime_error(#call " failed: " + std::to_string(int(r_))); \
    } while (0)

// ---- The engine's scene as it describes it to nlbt: a floor, two boxes, a mirror sphere, a sun, the sky. ----

nlbt::Primitive box(glm::vec3 centre, glm::vec3 half, int material) {
    nlbt::Primitive p;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = side;
            const glm::vec3 u = glm::vec3(n.y, n.z, n.x), v = glm::cross(n, u);
            const auto base = uint32_t(p.positions.size());
            for (auto [a, b] : {std::pair{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}}) {
                p.positions.push_back(centre + (n + a * u + b * v) * half);
                p.normals.push_back(n);
            }
            p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    p.material = material;
    for (const glm::vec3& x : p.positions) p.bounds.extend(x);
    return p;
}

nlbt::Primitive sphere(float radius, int segments, int rings, int material) {
    nlbt::Primitive p;
    for (int r = 0; r <= rings; ++r)
        for (int k = 0; k <= segments; ++k) {
            const float theta = 3.14159265f * float(r) / float(rings), phi = 6.2831853f * float(k) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            p.positions.push_back(radius * n);
            p.normals.push_back(n);
        }
    for (int r = 0; r < rings; ++r)
        for (int k = 0; k < segments; ++k) {
            const uint32_t a = uint32_t(r * (segments + 1) + k), b = a + uint32_t(segments + 1);
            if (r > 0) p.indices.insert(p.indices.end(), {a, b, a + 1});
            if (r < rings - 1) p.indices.insert(p.indices.end(), {a + 1, b, b + 1});
        }
    p.material = material;
    for (const glm::vec3& x : p.positions) p.bounds.extend(x);
    return p;
}

struct EngineScene {
    nlbt::Scene scene;
    int red_node = -1;
};

EngineScene describe() {
    EngineScene e;
    nlbt::Scene& s = e.scene;
    s.environment = nlbt::Environment::Sky;
    auto material = [&](glm::vec3 colour, bool mirror) {
        nlbt::Material m;
        m.base_color = glm::vec4(colour, 1.0f);
        m.metallic = mirror ? 1.0f : 0.0f;
        m.roughness = mirror ? 0.0f : 1.0f;
        s.materials.push_back(m);
        return int(s.materials.size()) - 1;
    };
    auto object = [&](nlbt::Primitive p, glm::mat4 world) {
        s.meshes.push_back({"", {std::move(p)}});
        nlbt::Node node;
        node.mesh = int(s.meshes.size()) - 1;
        node.matrix = world;
        s.nodes.push_back(node);
        s.roots.push_back(int(s.nodes.size()) - 1);
        return int(s.nodes.size()) - 1;
    };
    object(box({0.0f, -0.05f, 0.0f}, {6.0f, 0.05f, 6.0f}, material({0.75f, 0.72f, 0.65f}, false)), glm::mat4(1.0f));
    e.red_node = object(box({}, {0.4f, 0.4f, 0.4f}, material({0.85f, 0.2f, 0.15f}, false)), glm::mat4(1.0f));
    object(box({-1.8f, 0.7f, -1.2f}, {0.3f, 0.7f, 0.3f}, material({0.2f, 0.45f, 0.85f}, false)), glm::mat4(1.0f));
    object(sphere(0.9f, 40, 20, material(glm::vec3(1.0f), true)), glm::translate(glm::mat4(1.0f), {0.4f, 0.9f, 0.0f}));
    nlbt::Light sun;
    sun.type = nlbt::LightType::Directional;
    sun.intensity = 2.0f;
    s.lights.push_back(sun);
    nlbt::Node light;
    light.light = 0;
    light.rotation = glm::quat(glm::vec3(-1.0f, 0.6f, 0.0f));
    s.nodes.push_back(light);
    s.roots.push_back(int(s.nodes.size()) - 1);
    return e;
}

// ---- The engine's Vulkan side. ----

struct Engine {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0, api = VK_API_VERSION_1_2;
    std::vector<std::string> device_extensions;
    std::vector<std::string> instance_extensions;
    VkPhysicalDeviceDynamicRenderingFeaturesKHR dynamic_rendering{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceMemoryProperties memory{};

    void create(bool validation) {
        uint32_t loader = VK_API_VERSION_1_0;
        vkEnumerateInstanceVersion(&loader);
        if (loader < VK_API_VERSION_1_2) throw std::runtime_error("the Vulkan loader is older than 1.2");
        api = std::min(loader, VK_API_VERSION_1_3);
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "embed_vulkan";
        app.apiVersion = api;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        if (validation) instance_extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        std::vector<const char*> ext;
        for (const auto& e : instance_extensions) ext.push_back(e.c_str());
        VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        info.pApplicationInfo = &app;
        info.enabledLayerCount = validation ? 1 : 0;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = uint32_t(ext.size());
        info.ppEnabledExtensionNames = ext.data();
        VK_CHECK(vkCreateInstance(&info, nullptr, &instance));
        uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        vkEnumeratePhysicalDevices(instance, &n, devices.data());
        bool core13 = false;
        for (VkPhysicalDevice pd : devices) {
            VkPhysicalDeviceProperties props;
            vkGetPhysicalDeviceProperties(pd, &props);
            if (props.apiVersion >= VK_API_VERSION_1_2) {
                physical = pd;
                core13 = std::min(props.apiVersion, api) >= VK_API_VERSION_1_3;
                break;
            }
        }
        if (!physical) throw std::runtime_error("no Vulkan 1.2 device");
        vkGetPhysicalDeviceMemoryProperties(physical, &memory);
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, fp.data());
        while (family < families && !(fp[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;
        if (family == families) throw std::runtime_error("no graphics queue");
        // The engine's own needs, and nlbt's (nlbt/vulkan.hpp lists them; Context::create names what is missing).
        device_extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
        VkPhysicalDeviceFeatures have{};
        vkGetPhysicalDeviceFeatures(physical, &have);
        features.features.fragmentStoresAndAtomics = have.fragmentStoresAndAtomics;
        features.features.vertexPipelineStoresAndAtomics = have.vertexPipelineStoresAndAtomics;
        features.features.occlusionQueryPrecise = have.occlusionQueryPrecise;
        v12.timelineSemaphore = VK_TRUE;
        features.pNext = &v12;
        if (core13) {
            v13.dynamicRendering = VK_TRUE;
            v12.pNext = &v13;
        } else {
            device_extensions.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
            dynamic_rendering.dynamicRendering = VK_TRUE;
            v12.pNext = &dynamic_rendering;
        }
        std::vector<const char*> dext;
        for (const auto& e : device_extensions) dext.push_back(e.c_str());
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        q.queueFamilyIndex = family;
        q.queueCount = 1;
        q.pQueuePriorities = &priority;
        VkDeviceCreateInfo d{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
        d.queueCreateInfoCount = 1;
        d.pQueueCreateInfos = &q;
        d.enabledExtensionCount = uint32_t(dext.size());
        d.ppEnabledExtensionNames = dext.data();
        VK_CHECK(vkCreateDevice(physical, &d, nullptr, &device));
        vkGetDeviceQueue(device, family, 0, &queue);
    }

    nlbt::VulkanObjects objects() const {
        nlbt::VulkanObjects o;
        o.instance = instance;
        o.physical_device = physical;
        o.device = device;
        o.queue = queue;
        o.queue_family = family;
        o.api_version = api;
        o.enabled_device_extensions = device_extensions;
        o.enabled_instance_extensions = instance_extensions;
        o.enabled_features = &features;
        return o;
    }

    VkDeviceMemory allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags flags) const {
        for (uint32_t t = 0; t < memory.memoryTypeCount; ++t)
            if ((req.memoryTypeBits & (1u << t)) && (memory.memoryTypes[t].propertyFlags & flags) == flags) {
                VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
                info.allocationSize = req.size;
                info.memoryTypeIndex = t;
                VkDeviceMemory m = VK_NULL_HANDLE;
                VK_CHECK(vkAllocateMemory(device, &info, nullptr, &m));
                return m;
            }
        throw std::runtime_error("no memory type");
    }
};

// One frame in flight: the engine's targets, command buffer, fence and a host copy of the finished picture.
struct FrameSlot {
    VkImage colour = VK_NULL_HANDLE, depth = VK_NULL_HANDLE;
    VkImageView colour_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
    VkDeviceMemory colour_memory = VK_NULL_HANDLE, depth_memory = VK_NULL_HANDLE, host_memory = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VkBuffer host = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool submitted = false;
    int frame = -1;
};

// The engine's marker objects: boxes of its own, not in nlbt's scene, drawn after nlbt with nlbt's depth.
struct Marker {
    glm::mat4 world;
    glm::vec4 colour;  // linear
};

struct Push {
    glm::mat4 clip_from_object;
    glm::vec4 colour;
};

}  // namespace

int main(int argc, char** argv) {
    int frames = 4, width = 320, height = 240;
    bool validation = false, compare = false;
    std::string out = ".", gltf;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i], value = argv[i + 1];
        if (key == "--frames")
            frames = std::atoi(value.c_str());
        else if (key == "--width")
            width = std::atoi(value.c_str());
        else if (key == "--height")
            height = std::atoi(value.c_str());
        else if (key == "--out")
            out = value;
        else if (key == "--validation")
            validation = value == "1";
        else if (key == "--compare-render")
            compare = value == "1";
        else if (key == "--gltf")
            gltf = value;
        else
            return fail("unknown option " + key +
                        " (--frames N, --width W, --height H, --out DIR, --validation 0|1, --compare-render 0|1, "
                        "--gltf FILE)");
    }
    if (argc % 2 == 0) return fail("every option takes a value");
    if (frames < 1 || width < 16 || height < 16 || width > 4096 || height > 4096)
        return fail("--frames must be at least 1 and --width/--height within 16..4096");

    Engine e;
    int code = 0;
    try {
        e.create(validation);
        const uint32_t w = uint32_t(width), h = uint32_t(height);

        // The engine's render pass over nlbt's output: load nlbt's colour and depth, draw, leave them for the copy.
        VkAttachmentDescription attachments[2] = {};
        attachments[0].format = VK_FORMAT_R8G8B8A8_SRGB;
        attachments[1].format = VK_FORMAT_D32_SFLOAT;
        for (VkAttachmentDescription& a : attachments) {
            a.samples = VK_SAMPLE_COUNT_1_BIT;
            a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
            a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        }
        attachments[0].initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;  // where nlbt leaves it
        attachments[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        attachments[1].initialLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        const VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkSubpassDescription subpass{};
        subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        subpass.colorAttachmentCount = 1;
        subpass.pColorAttachments = &colour_ref;
        subpass.pDepthStencilAttachment = &depth_ref;
        VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        rp.attachmentCount = 2;
        rp.pAttachments = attachments;
        rp.subpassCount = 1;
        rp.pSubpasses = &subpass;
        VkRenderPass render_pass = VK_NULL_HANDLE;
        VK_CHECK(vkCreateRenderPass(e.device, &rp, nullptr, &render_pass));

        // The engine's pipeline (its shaders compiled at build time by glslangValidator).
        auto module = [&](const uint32_t* code_words, size_t bytes) {
            VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
            info.codeSize = bytes;
            info.pCode = code_words;
            VkShaderModule m = VK_NULL_HANDLE;
            VK_CHECK(vkCreateShaderModule(e.device, &info, nullptr, &m));
            return m;
        };
        const VkShaderModule vs = module(kMarkerVert, sizeof kMarkerVert), fs = module(kMarkerFrag, sizeof kMarkerFrag);
        VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Push)};
        VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        pl.pushConstantRangeCount = 1;
        pl.pPushConstantRanges = &range;
        VkPipelineLayout layout = VK_NULL_HANDLE;
        VK_CHECK(vkCreatePipelineLayout(e.device, &pl, nullptr, &layout));
        VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                     {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = vs;
        stages[0].pName = "main";
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = fs;
        stages[1].pName = "main";
        const VkVertexInputBindingDescription binding{0, 12, VK_VERTEX_INPUT_RATE_VERTEX};
        const VkVertexInputAttributeDescription attribute{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0};
        VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vin.vertexBindingDescriptionCount = 1;
        vin.pVertexBindingDescriptions = &binding;
        vin.vertexAttributeDescriptionCount = 1;
        vin.pVertexAttributeDescriptions = &attribute;
        VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        const VkViewport viewport{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
        const VkRect2D scissor{{0, 0}, {w, h}};
        VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
        vp.viewportCount = 1;
        vp.pViewports = &viewport;
        vp.scissorCount = 1;
        vp.pScissors = &scissor;
        VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
        rs.cullMode = VK_CULL_MODE_NONE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        ds.depthTestEnable = VK_TRUE;  // against the depth nlbt wrote: its objects hide the engine's
        ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        VkPipelineColorBlendAttachmentState blend{};
        blend.colorWriteMask = 0xF;
        VkPipelineColorBlendStateCreateInfo cbs{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cbs.attachmentCount = 1;
        cbs.pAttachments = &blend;
        VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        gp.stageCount = 2;
        gp.pStages = stages;
        gp.pVertexInputState = &vin;
        gp.pInputAssemblyState = &ia;
        gp.pViewportState = &vp;
        gp.pRasterizationState = &rs;
        gp.pMultisampleState = &ms;
        gp.pDepthStencilState = &ds;
        gp.pColorBlendState = &cbs;
        gp.layout = layout;
        gp.renderPass = render_pass;
        VkPipeline pipeline = VK_NULL_HANDLE;
        VK_CHECK(vkCreateGraphicsPipelines(e.device, VK_NULL_HANDLE, 1, &gp, nullptr, &pipeline));

        // The markers' mesh: a unit cube, 36 vertices.
        std::vector<glm::vec3> cube;
        const nlbt::Primitive unit = box({}, glm::vec3(1.0f), 0);
        for (uint32_t i : unit.indices) cube.push_back(unit.positions[i]);
        VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bi.size = cube.size() * sizeof(glm::vec3);
        bi.usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
        VkBuffer vertices = VK_NULL_HANDLE;
        VK_CHECK(vkCreateBuffer(e.device, &bi, nullptr, &vertices));
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(e.device, vertices, &req);
        const VkDeviceMemory vertex_memory =
            e.allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        VK_CHECK(vkBindBufferMemory(e.device, vertices, vertex_memory, 0));
        void* vmap = nullptr;
        VK_CHECK(vkMapMemory(e.device, vertex_memory, 0, VK_WHOLE_SIZE, 0, &vmap));
        std::memcpy(vmap, cube.data(), bi.size);

        // Two frames in flight.
        VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        cp.queueFamilyIndex = e.family;
        VkCommandPool pool = VK_NULL_HANDLE;
        VK_CHECK(vkCreateCommandPool(e.device, &cp, nullptr, &pool));
        FrameSlot slots[2];
        for (FrameSlot& s : slots) {
            auto image = [&](VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect, VkImage& img,
                             VkDeviceMemory& mem, VkImageView& view) {
                VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
                ii.imageType = VK_IMAGE_TYPE_2D;
                ii.format = format;
                ii.extent = {w, h, 1};
                ii.mipLevels = 1;
                ii.arrayLayers = 1;
                ii.samples = VK_SAMPLE_COUNT_1_BIT;
                ii.tiling = VK_IMAGE_TILING_OPTIMAL;
                ii.usage = usage;
                VK_CHECK(vkCreateImage(e.device, &ii, nullptr, &img));
                VkMemoryRequirements r;
                vkGetImageMemoryRequirements(e.device, img, &r);
                mem = e.allocate(r, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
                VK_CHECK(vkBindImageMemory(e.device, img, mem, 0));
                VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
                vi.image = img;
                vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
                vi.format = format;
                vi.subresourceRange = {aspect, 0, 1, 0, 1};
                VK_CHECK(vkCreateImageView(e.device, &vi, nullptr, &view));
            };
            image(VK_FORMAT_R8G8B8A8_SRGB, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                  VK_IMAGE_ASPECT_COLOR_BIT, s.colour, s.colour_memory, s.colour_view);
            image(VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, s.depth,
                  s.depth_memory, s.depth_view);
            const VkImageView views[2] = {s.colour_view, s.depth_view};
            VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
            fb.renderPass = render_pass;
            fb.attachmentCount = 2;
            fb.pAttachments = views;
            fb.width = w;
            fb.height = h;
            fb.layers = 1;
            VK_CHECK(vkCreateFramebuffer(e.device, &fb, nullptr, &s.framebuffer));
            VkBufferCreateInfo hb{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
            hb.size = uint64_t(w) * h * 4;
            hb.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
            VK_CHECK(vkCreateBuffer(e.device, &hb, nullptr, &s.host));
            vkGetBufferMemoryRequirements(e.device, s.host, &req);
            s.host_memory = e.allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
            VK_CHECK(vkBindBufferMemory(e.device, s.host, s.host_memory, 0));
            VK_CHECK(vkMapMemory(e.device, s.host_memory, 0, VK_WHOLE_SIZE, 0, &s.mapped));
            VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
            ca.commandPool = pool;
            ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
            ca.commandBufferCount = 1;
            VK_CHECK(vkAllocateCommandBuffers(e.device, &ca, &s.cb));
            VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            VK_CHECK(vkCreateFence(e.device, &fi, nullptr, &s.fence));
        }

        {
            // nlbt on the engine's device.
            EngineScene scene = describe();
            const bool own_scene = gltf.empty();
            if (!own_scene) {
                auto loaded = nlbt::load_gltf(gltf);
                if (!loaded) return fail(loaded.error().message);
                scene.scene = std::move(loaded).value();
                scene.red_node = -1;
            }
            const nlbt::VulkanObjects objects = e.objects();
            nlbt::ContextDesc desc;
            desc.backend = nlbt::Backend::Vulkan;
            desc.vulkan = &objects;
            desc.validation = validation;
            int messages = 0;
            desc.on_message = [&messages](nlbt::MessageSeverity, const std::string& m) {
                std::fprintf(stderr, "embed_vulkan: nlbt: %s\n", m.c_str());
                ++messages;
            };
            auto context = nlbt::Context::create(desc);
            if (!context) return fail(context.error().message);
            auto renderer = (*context)->create_renderer(scene.scene);
            if (!renderer) return fail(renderer.error().message);
            const VkSemaphore timeline = nlbt::timeline_semaphore(**context);

            auto frame_of = [&](int f, glm::mat4& view, glm::mat4& projection, glm::mat4& red) {
                const float t = float(f) / 10.0f;
                view = glm::lookAt(glm::vec3(3.2f * std::sin(0.3f * t), 2.0f, 4.2f), glm::vec3(0.0f, 0.7f, 0.0f),
                                   glm::vec3(0, 1, 0));
                projection = nlbt::clip_from_gl(glm::perspective(0.8f, float(w) / float(h), 0.1f, 60.0f));
                red = glm::translate(glm::mat4(1.0f), {1.9f * std::cos(t), 0.4f, 1.6f * std::sin(t)});
            };
            // The engine's frame f: its camera and the red box moving around the mirror; a glTF scene's own camera
            // and animation time.
            std::vector<nlbt::NodeTransform> moved(1);
            auto frame_desc = [&](int f) {
                nlbt::FrameDesc fd;
                fd.width = width;
                fd.height = height;
                if (own_scene) {
                    glm::mat4 view, projection, red;
                    frame_of(f, view, projection, red);
                    moved[0] = {scene.red_node, red};
                    fd.view = view;
                    fd.projection = projection;
                    fd.node_transforms = moved;
                } else {
                    fd.time = float(f) / 30.0f;
                }
                return fd;
            };
            // The engine's markers: a yellow one in front of everything, a green one behind nlbt's blue box.
            const std::vector<Marker> markers = {
                {glm::scale(glm::translate(glm::mat4(1.0f), {-0.9f, 1.9f, 2.0f}), glm::vec3(0.12f)), {1, 0.85f, 0, 1}},
                {glm::scale(glm::translate(glm::mat4(1.0f), {-2.0f, 0.55f, -1.8f}), glm::vec3(0.1f)), {0, 1, 0, 1}}};

            std::vector<nlbt::FrameResult> results(static_cast<size_t>(frames));
            std::vector<nlbt::FrameStats> stats;
            uint64_t waits = 0;
            auto t_start = std::chrono::steady_clock::now();
            for (int f = 0; f < frames; ++f) {
                FrameSlot& s = slots[f % 2];
                // The engine's frame pacing: this slot's previous frame must be done before its targets are reused.
                if (s.submitted) VK_CHECK(vkWaitForFences(e.device, 1, &s.fence, VK_TRUE, UINT64_MAX));
                VK_CHECK(vkResetFences(e.device, 1, &s.fence));
                glm::mat4 view, projection, red;
                frame_of(f, view, projection, red);
                VK_CHECK(vkResetCommandBuffer(s.cb, 0));
                VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
                begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
                VK_CHECK(vkBeginCommandBuffer(s.cb, &begin));

                // 1. nlbt into the engine's command buffer and targets.
                const nlbt::FrameDesc fd = frame_desc(f);
                nlbt::VulkanFrameTargets vt;
                vt.command_buffer = s.cb;
                vt.color = {s.colour, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
                vt.depth = {s.depth, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
                nlbt::FrameTargets targets;
                targets.color_format = nlbt::TargetFormat::RGBA8Srgb;
                targets.vulkan = &vt;
                auto result = (*renderer)->render_to(fd, targets);
                if (!result) {
                    code = fail(result.error().message);
                    break;
                }
                waits += result->cpu_waits;

                // 2. The engine's own objects over nlbt's picture, depth-tested against nlbt's depth.
                VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
                rb.renderPass = render_pass;
                rb.framebuffer = s.framebuffer;
                rb.renderArea = scissor;
                vkCmdBeginRenderPass(s.cb, &rb, VK_SUBPASS_CONTENTS_INLINE);
                vkCmdBindPipeline(s.cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
                const VkDeviceSize zero = 0;
                vkCmdBindVertexBuffers(s.cb, 0, 1, &vertices, &zero);
                for (const Marker& m : own_scene ? markers : std::vector<Marker>{}) {
                    const Push push{projection * view * m.world, m.colour};
                    vkCmdPushConstants(s.cb, layout, range.stageFlags, 0, sizeof push, &push);
                    vkCmdDraw(s.cb, uint32_t(cube.size()), 1, 0, 0);
                }
                vkCmdEndRenderPass(s.cb);

                // 3. The engine's own use of its frame: here a copy to the host (a real one would present it).
                VkBufferImageCopy region{};
                region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                region.imageExtent = {w, h, 1};
                vkCmdCopyImageToBuffer(s.cb, s.colour, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.host, 1, &region);
                VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
                host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
                host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
                vkCmdPipelineBarrier(s.cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0,
                                     nullptr, 0, nullptr);
                VK_CHECK(vkEndCommandBuffer(s.cb));

                // 4. One submission, with nlbt's timeline signal added to the engine's own.
                VkTimelineSemaphoreSubmitInfo values{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
                values.signalSemaphoreValueCount = 1;
                values.pSignalSemaphoreValues = &result->vulkan_signal_value;
                VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO, &values};
                submit.commandBufferCount = 1;
                submit.pCommandBuffers = &s.cb;
                submit.signalSemaphoreCount = 1;
                submit.pSignalSemaphores = &timeline;
                VK_CHECK(vkQueueSubmit(e.queue, 1, &submit, s.fence));
                s.submitted = true;
                s.frame = f;
                results[size_t(f)] = std::move(result).value();
                if (f == 0 && frames > 1) {
                    // Time per frame from the second frame on: the first compiles nlbt's pipelines.
                    VK_CHECK(vkWaitForFences(e.device, 1, &s.fence, VK_TRUE, UINT64_MAX));
                    t_start = std::chrono::steady_clock::now();
                }

                // Statistics of earlier frames, as the GPU finishes them (no wait).
                for (nlbt::FrameStats& st : (*renderer)->take_stats()) stats.push_back(std::move(st));
                std::printf(
                    "embed_vulkan: frame %d recorded: %zu beams, %.0f ms in nlbt, %llu CPU waits; statistics "
                    "of %zu frames arrived so far\n",
                    f, results[size_t(f)].stats.beams, results[size_t(f)].render_ms,
                    static_cast<unsigned long long>(results[size_t(f)].cpu_waits), stats.size());
            }
            for (FrameSlot& s : slots)
                if (s.submitted) VK_CHECK(vkWaitForFences(e.device, 1, &s.fence, VK_TRUE, UINT64_MAX));
            const double per_frame =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count() /
                double(std::max(frames - 1, 1));
            // The engine is done with its frames: the rest of the statistics, waiting (briefly) if the timeline has
            // not caught up with the fences yet.
            for (nlbt::FrameStats& st : (*renderer)->take_stats(true)) stats.push_back(std::move(st));

            if (code == 0) {
                // The checks: no wait in nlbt, every frame's statistics back, markers where the depth says.
                const FrameSlot& last = slots[(frames - 1) % 2];
                nlbt::Image8 image(width, height);
                std::memcpy(image.rgba.data(), last.mapped, image.rgba.size());
                auto pixel_of = [&](const Marker& m) {
                    glm::mat4 view, projection, red;
                    frame_of(frames - 1, view, projection, red);
                    const glm::vec4 c = projection * view * m.world * glm::vec4(0, 0, 0, 1);
                    const int x = int((c.x / c.w * 0.5f + 0.5f) * float(width));
                    const int y = int((c.y / c.w * 0.5f + 0.5f) * float(height));
                    const size_t i =
                        (size_t(std::clamp(y, 0, height - 1)) * size_t(width) + size_t(std::clamp(x, 0, width - 1))) *
                        4;
                    return glm::ivec3(image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]);
                };
                const glm::ivec3 front = pixel_of(markers[0]), hidden = pixel_of(markers[1]);
                const bool yellow = !own_scene || (front.r > 240 && front.g > 200 && front.b < 30);
                const bool green = own_scene && hidden.g > 240 && hidden.r < 30 && hidden.b < 30;
                if (waits != 0) code = fail("nlbt waited " + std::to_string(waits) + " times in render_to");
                if (stats.size() != size_t(frames))
                    code = fail(std::to_string(stats.size()) + " frames' statistics of " + std::to_string(frames));
                if (!yellow) code = fail("the engine's marker in front of nlbt's picture is not there");
                if (green) code = fail("the engine's marker behind nlbt's blue box shows through nlbt's depth");
                if (auto w_ok = nlbt::write_png(out + "/embed_vulkan.png", image); !w_ok)
                    code = fail(w_ok.error().message);
                double render_ms = 0.0;
                uint64_t render_waits = 0;
                if (compare && code == 0) {
                    // The same frames through render() (a CPU image; it waits), for the time per frame and the
                    // picture: outside the markers the engine's last frame is render()'s.
                    nlbt::FrameResult r;
                    auto t0 = std::chrono::steady_clock::now();
                    for (int f = 0; f < frames; ++f) {
                        auto rr = (*renderer)->render(frame_desc(f));
                        if (!rr) return fail(rr.error().message);
                        render_waits += rr->cpu_waits;
                        r = std::move(rr).value();
                        if (f == 0) t0 = std::chrono::steady_clock::now();  // the same frames as above
                    }
                    render_ms =
                        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
                        double(std::max(frames - 1, 1));
                    const nlbt::Image8 expected = nlbt::encode_srgb(r.image);
                    size_t differ = 0, marker = 0;
                    for (size_t i = 0; i < image.rgba.size(); i += 4) {
                        int d = 0;
                        for (int c = 0; c < 3; ++c)
                            d = std::max(d, std::abs(int(image.rgba[i + c]) - int(expected.rgba[i + c])));
                        const bool is_marker =
                            own_scene && image.rgba[i] > 240 && image.rgba[i + 1] > 200 && image.rgba[i + 2] < 30;
                        marker += is_marker;
                        differ += d > 2 && !is_marker;
                    }
                    if (differ * 1000 > image.rgba.size() / 4)
                        code = fail(std::to_string(differ) + " pixels outside the markers differ from render()'s");
                    std::printf(
                        "embed_vulkan: the last frame: %zu marker pixels, %zu others beyond 2/255 of "
                        "render()'s picture\n",
                        marker, differ);
                }
                const nlbt::FrameStats& ls = stats.back();
                std::printf(
                    "{\"frames\": %d, \"width\": %d, \"height\": %d, \"beams\": %zu, \"fragments\": %llu, "
                    "\"overdraw\": %.3f, \"render_to_ms_per_frame\": %.1f, \"render_to_cpu_waits\": %llu, "
                    "\"render_ms_per_frame\": %.1f, \"render_cpu_waits\": %llu, \"messages\": %d}\n",
                    frames, width, height, ls.stats.beams, static_cast<unsigned long long>(ls.stats.fragments),
                    ls.stats.overdraw, per_frame, static_cast<unsigned long long>(waits), render_ms,
                    static_cast<unsigned long long>(render_waits), messages);
                if (messages != 0) code = fail(std::to_string(messages) + " messages from nlbt");
            }
            renderer->reset();
            context->reset();
        }
        vkDeviceWaitIdle(e.device);
        for (FrameSlot& s : slots) {
            vkDestroyFence(e.device, s.fence, nullptr);
            vkDestroyFramebuffer(e.device, s.framebuffer, nullptr);
            vkDestroyImageView(e.device, s.colour_view, nullptr);
            vkDestroyImageView(e.device, s.depth_view, nullptr);
            vkDestroyImage(e.device, s.colour, nullptr);
            vkDestroyImage(e.device, s.depth, nullptr);
            vkDestroyBuffer(e.device, s.host, nullptr);
            for (VkDeviceMemory m : {s.colour_memory, s.depth_memory, s.host_memory})
                vkFreeMemory(e.device, m, nullptr);
        }
        vkDestroyCommandPool(e.device, pool, nullptr);
        vkDestroyBuffer(e.device, vertices, nullptr);
        vkFreeMemory(e.device, vertex_memory, nullptr);
        vkDestroyPipeline(e.device, pipeline, nullptr);
        vkDestroyPipelineLayout(e.device, layout, nullptr);
        vkDestroyShaderModule(e.device, vs, nullptr);
        vkDestroyShaderModule(e.device, fs, nullptr);
        vkDestroyRenderPass(e.device, render_pass, nullptr);
    } catch (const std::exception& ex) {
        code = fail(ex.what());
    }
    if (e.device) vkDestroyDevice(e.device, nullptr);
    if (e.instance) vkDestroyInstance(e.instance, nullptr);
    return code;
}
