// Embedding: the application makes its own VkInstance/VkDevice/VkQueue, nlbt renders with them, and the
// application destroys them after the nlbt device. The validation layer must stay silent throughout.
#include "test_support.hpp"
#include "vulkan/vulkan_device.hpp"
#include "vulkan_test_kit.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cstring>

using namespace nlbt;
using namespace nlbt::test::vulkan_kit;

namespace {

std::atomic<int> g_app_messages{0};

// The application's own messenger: catches what nlbt's cannot (instance and device creation/destruction).
VKAPI_ATTR VkBool32 VKAPI_CALL app_messenger(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++g_app_messages;
    FAIL_CHECK("application messenger: " << (data && data->pMessage ? data->pMessage : "?"));
    return VK_FALSE;
}

bool has_extension(VkPhysicalDevice pd, const char* name) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> props(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, props.data());
    return std::any_of(props.begin(), props.end(),
                       [&](const VkExtensionProperties& p) { return !std::strcmp(p.extensionName, name); });
}

// The application side, written as an application would: its own choices, nlbt's needs added.
struct App {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0;
    uint32_t api = VK_API_VERSION_1_2;
    bool core_dynamic_rendering = false;
    std::vector<std::string> device_extensions;
    VkPhysicalDeviceDynamicRenderingFeaturesKHR dynamic_rendering{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};

    void create() {
        uint32_t loader = VK_API_VERSION_1_0;
        vkEnumerateInstanceVersion(&loader);
        REQUIRE(loader >= VK_API_VERSION_1_2);
        api = std::min(loader, VK_API_VERSION_1_3);
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "nlbt embedding test";
        app.apiVersion = api;
        VkDebugUtilsMessengerCreateInfoEXT m{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        m.messageSeverity =
            VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        m.pfnUserCallback = app_messenger;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, &m};
        info.pApplicationInfo = &app;
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = 1;
        info.ppEnabledExtensionNames = &ext;
        REQUIRE(vkCreateInstance(&info, nullptr, &instance) == VK_SUCCESS);
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        REQUIRE_MESSAGE(bool(create_messenger), "no vkCreateDebugUtilsMessengerEXT");
        REQUIRE(create_messenger(instance, &m, nullptr, &messenger) == VK_SUCCESS);

        uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        vkEnumeratePhysicalDevices(instance, &n, devices.data());
        for (VkPhysicalDevice pd : devices) {
            VkPhysicalDeviceProperties props;
            vkGetPhysicalDeviceProperties(pd, &props);
            if (props.apiVersion >= VK_API_VERSION_1_2 && has_extension(pd, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME)) {
                physical = pd;
                core_dynamic_rendering = std::min(props.apiVersion, api) >= VK_API_VERSION_1_3;
                break;
            }
        }
        REQUIRE_MESSAGE(physical != VK_NULL_HANDLE, "no Vulkan 1.2 device with VK_KHR_push_descriptor");
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
        std::vector<VkQueueFamilyProperties> family_props(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, family_props.data());
        while (family < families && !(family_props[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;
        REQUIRE(family < families);

        device_extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
        v12.timelineSemaphore = VK_TRUE;
        features.pNext = &v12;
        if (core_dynamic_rendering) {
            v13.dynamicRendering = VK_TRUE;
            v12.pNext = &v13;
        } else {
            device_extensions.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
            dynamic_rendering.dynamicRendering = VK_TRUE;
            v12.pNext = &dynamic_rendering;
        }
        std::vector<const char*> names;
        for (const auto& e : device_extensions) names.push_back(e.c_str());
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        q.queueFamilyIndex = family;
        q.queueCount = 1;
        q.pQueuePriorities = &priority;
        VkDeviceCreateInfo dinfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
        dinfo.queueCreateInfoCount = 1;
        dinfo.pQueueCreateInfos = &q;
        dinfo.enabledExtensionCount = uint32_t(names.size());
        dinfo.ppEnabledExtensionNames = names.data();
        REQUIRE(vkCreateDevice(physical, &dinfo, nullptr, &device) == VK_SUCCESS);
        vkGetDeviceQueue(device, family, 0, &queue);
    }

    VulkanObjects objects() const {
        VulkanObjects o;
        o.instance = instance;
        o.physical_device = physical;
        o.device = device;
        o.queue = queue;
        o.queue_family = family;
        o.api_version = api;
        o.enabled_device_extensions = device_extensions;
        o.enabled_instance_extensions = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
        o.enabled_features = &features;
        return o;
    }

    void destroy() {
        if (device) vkDestroyDevice(device, nullptr);
        auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (messenger) destroy_messenger(instance, messenger, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

}  // namespace

TEST_CASE("vulkan embedding: nlbt renders a triangle with the application's instance, device and queue") {
    test::clear_device_messages();
    g_app_messages = 0;
    App app;
    app.create();

    gpu::VulkanDeviceOptions options;
    options.validation = true;
    options.on_message = test::test_device_options().on_message;
    {
        auto created = gpu::create_vulkan_device_over(app.objects(), options);
        REQUIRE_MESSAGE(created.has_value(), (created ? std::string() : created.error().message));
        auto device = std::move(created).value();
        CHECK_FALSE(device->info().owns_context);

        const float positions[] = {-1, -1, 0.5f, 1, -1, 1, 0.5f, 1, 1, -1, 0.5f, 1};
        auto vbuf = buffer(*device, sizeof(positions), gpu::BufferUsageStorage, positions);
        auto vert = shader(*device, gpu::ShaderStage::Vertex, "pulled.vert", kPulledVert);
        auto frag = shader(*device, gpu::ShaderStage::Fragment, "color.frag", kColorFrag);
        gpu::GraphicsPipelineDesc desc;
        desc.vertex = vert.get();
        desc.fragment = frag.get();
        desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
        desc.push_constant_bytes = sizeof(Push);
        desc.color_formats = {gpu::Format::RGBA8Unorm};
        desc.cull = gpu::CullMode::Back;
        auto pipe = pipeline(*device, desc);
        auto target = texture(*device, 32, 32, gpu::Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "embedded");
        auto list = device->create_command_list();
        gpu::RenderPassDesc pass;
        pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 0, 0, 1}}};
        list->begin_render_pass(pass);
        list->bind_pipeline(*pipe);
        list->bind_buffer(0, *vbuf);
        const Push push{{0, 1, 0, 1}, {}};
        list->push_constants(&push, sizeof(push));
        list->draw(3);
        list->end_render_pass();
        device->submit(*list);
        const auto rgba = read_rgba8(*device, *target);
        CHECK(pixel(rgba, 32, 2, 2) == std::array{0, 255, 0, 255});  // upper-left half: the triangle
        CHECK(pixel(rgba, 32, 29, 29) == std::array{0, 0, 0, 255});  // lower-right half: the clear
        CHECK(pixel(rgba, 32, 20, 5) == std::array{0, 255, 0, 255});
        CHECK(pixel(rgba, 32, 5, 20) == std::array{0, 255, 0, 255});
        CHECK(pixel(rgba, 32, 20, 20) == std::array{0, 0, 0, 255});
        // Objects die before the device here; the device waits for its own work only.
    }
    // The queue is the application's again; it is idle as far as nlbt is concerned.
    CHECK(vkQueueWaitIdle(app.queue) == VK_SUCCESS);

    // What is missing is named.
    auto objects = app.objects();
    objects.enabled_device_extensions.clear();
    auto no_push = gpu::create_vulkan_device_over(objects, options);
    REQUIRE_FALSE(no_push.has_value());
    CHECK(no_push.error().message.find("VK_KHR_push_descriptor") != std::string::npos);
    objects = app.objects();
    objects.enabled_features = nullptr;
    auto no_features = gpu::create_vulkan_device_over(objects, options);
    REQUIRE_FALSE(no_features.has_value());
    CHECK(no_features.error().message.find("enabled_features") != std::string::npos);
    objects = app.objects();
    objects.enabled_instance_extensions.clear();
    auto no_debug = gpu::create_vulkan_device_over(objects, options);
    REQUIRE_FALSE(no_debug.has_value());
    CHECK(no_debug.error().message.find("VK_EXT_debug_utils") != std::string::npos);
    objects = app.objects();
    objects.device = VK_NULL_HANDLE;
    CHECK_FALSE(gpu::create_vulkan_device_over(objects, options).has_value());

    app.destroy();
    CHECK(g_app_messages == 0);
    test::check_no_messages();
}
