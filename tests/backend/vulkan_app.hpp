// The application side of the Vulkan embedding tests, written as an application would: its own instance (with the
// validation layer and a messenger that fails the test on any message), device and queue, with what nlbt needs
// added, and the VulkanObjects that hand them to nlbt.
#pragma once

#include <nlbt/vulkan.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <string>
#include <vector>

namespace nlbt::test::vulkan_app {

inline std::atomic<int> g_app_messages{0};

// The application's own messenger: catches what nlbt's cannot (instance and device creation/destruction).
inline VKAPI_ATTR VkBool32 VKAPI_CALL app_messenger(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                    VkDebugUtilsMessageTypeFlagsEXT,
                                                    const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++g_app_messages;
    FAIL_CHECK("application messenger: " << (data && data->pMessage ? data->pMessage : "?"));
    return VK_FALSE;
}

inline bool has_extension(VkPhysicalDevice pd, const char* name) {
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
        // What the beam passes' shaders write from the vertex and fragment stages, where the device has it.
        VkPhysicalDeviceFeatures have{};
        vkGetPhysicalDeviceFeatures(physical, &have);
        features.features.fragmentStoresAndAtomics = have.fragmentStoresAndAtomics;
        features.features.vertexPipelineStoresAndAtomics = have.vertexPipelineStoresAndAtomics;
        features.features.occlusionQueryPrecise = have.occlusionQueryPrecise;  // the atlas's covered texels
        features.features.pipelineStatisticsQuery = have.pipelineStatisticsQuery;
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

}  // namespace nlbt::test::vulkan_app
