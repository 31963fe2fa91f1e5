// Creating the Vulkan device: own instance and device, or over an application's objects; every missing
// requirement is named in the error.
#include "vulkan/vulkan_device.hpp"
#include "vulkan/vulkan_device_impl.hpp"

#include <algorithm>
#include <cstring>

namespace nlbt::gpu {

namespace {

using vk::Context;

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string version_string(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

bool contains(const std::vector<std::string>& list, const char* name) {
    return std::find(list.begin(), list.end(), name) != list.end();
}

void append(std::string& list, const std::string& item) {
    list += (list.empty() ? "" : ", ") + item;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                VkDebugUtilsMessageTypeFlagsEXT,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    const auto* ctx = static_cast<const Context*>(user);
    const MessageSeverity s = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT     ? MessageSeverity::Error
                              : severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT ? MessageSeverity::Warning
                                                                                            : MessageSeverity::Info;
    ctx->report(s, std::string("Vulkan: ") + (data && data->pMessage ? data->pMessage : "(no text)"));
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Context& ctx) {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = on_debug_message;
    info.pUserData = &ctx;
    return info;
}

Status create_messenger(Context& ctx) {
    const VkDebugUtilsMessengerCreateInfoEXT info = messenger_info(ctx);
    const VkResult r = ctx.vk.vkCreateDebugUtilsMessengerEXT(ctx.instance, &info, nullptr, &ctx.messenger);
    if (r != VK_SUCCESS) return vk::vk_error("vkCreateDebugUtilsMessengerEXT", r, "validation messages");
    return ok();
}

// What one physical device offers, or lacks, against nlbt's needs.
struct Support {
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t api = 0;  // the lower of the instance's and the device's version
    std::string missing;
    uint32_t graphics_family = UINT32_MAX;
    bool core_dynamic_rendering = false;  // else VK_KHR_dynamic_rendering
    bool portability_subset = false;
    vk::OptionalFeatures optional;
};

std::vector<std::string> device_extensions(const vk::Functions& f, VkPhysicalDevice pd) {
    uint32_t n = 0;
    f.vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> props(n);
    f.vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, props.data());
    std::vector<std::string> out;
    for (const auto& p : props) out.push_back(p.extensionName);
    return out;
}

Support examine(const vk::Functions& f, VkPhysicalDevice pd, uint32_t instance_api) {
    Support s;
    VkPhysicalDeviceProperties props;
    f.vkGetPhysicalDeviceProperties(pd, &props);
    s.name = props.deviceName;
    s.type = props.deviceType;
    s.api = std::min(props.apiVersion, instance_api);
    if (s.api < VK_API_VERSION_1_2) {
        s.missing = "Vulkan 1.2 (it offers " + version_string(s.api) + ")";
        return s;
    }
    uint32_t families = 0;
    f.vkGetPhysicalDeviceQueueFamilyProperties(pd, &families, nullptr);
    std::vector<VkQueueFamilyProperties> family(families);
    f.vkGetPhysicalDeviceQueueFamilyProperties(pd, &families, family.data());
    for (uint32_t i = 0; i < families && s.graphics_family == UINT32_MAX; ++i)
        if (family[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) s.graphics_family = i;
    if (s.graphics_family == UINT32_MAX) append(s.missing, "a queue family with graphics");

    const auto extensions = device_extensions(f, pd);
    const bool has_dr_extension = contains(extensions, VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
    s.portability_subset = contains(extensions, "VK_KHR_portability_subset");
    if (!contains(extensions, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
        append(s.missing, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);

    VkPhysicalDeviceDynamicRenderingFeaturesKHR dr{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &v12};
    if (s.api >= VK_API_VERSION_1_3) {
        v12.pNext = &v13;
    } else if (has_dr_extension) {
        v12.pNext = &dr;
    }
    f.vkGetPhysicalDeviceFeatures2(pd, &features);
    if (s.api >= VK_API_VERSION_1_3 && v13.dynamicRendering) {
        s.core_dynamic_rendering = true;
    } else if (!(has_dr_extension && dr.dynamicRendering)) {
        append(s.missing, "dynamic rendering (Vulkan 1.3 or VK_KHR_dynamic_rendering)");
    }
    if (!v12.timelineSemaphore) append(s.missing, "the feature timelineSemaphore");
    s.optional.occlusion_query_precise = features.features.occlusionQueryPrecise;
    s.optional.pipeline_statistics_query = features.features.pipelineStatisticsQuery;
    s.optional.vertex_stores = features.features.vertexPipelineStoresAndAtomics;
    s.optional.fragment_stores = features.features.fragmentStoresAndAtomics;
    s.optional.multi_draw_indirect = features.features.multiDrawIndirect;
    s.optional.draw_indirect_count = v12.drawIndirectCount;
    return s;
}

// Fills what every device shares once ctx->device exists: entry points, properties, timeline, info.
Result<std::unique_ptr<Device>> finish(std::shared_ptr<Context> ctx, bool core_1_3, bool owns) {
    const std::string missing = vk::load_device(ctx->vk, ctx->device, core_1_3);
    if (!missing.empty()) return Error::runtime("Vulkan: the device does not provide " + missing);
    if (!ctx->queue) ctx->vk.vkGetDeviceQueue(ctx->device, ctx->queue_family, 0, &ctx->queue);
    ctx->vk.vkGetPhysicalDeviceProperties(ctx->physical_device, &ctx->properties);
    ctx->vk.vkGetPhysicalDeviceMemoryProperties(ctx->physical_device, &ctx->memory);
    NLBT_TRY(ctx->init_timeline());
    DeviceInfo info;
    info.backend = BackendType::Vulkan;
    info.device_name = ctx->properties.deviceName;
    info.api_version = "Vulkan " + version_string(ctx->properties.apiVersion);
    info.spirv_shaders = true;
    info.max_texture_size = ctx->properties.limits.maxImageDimension2D;
    info.max_storage_buffer_range = ctx->properties.limits.maxStorageBufferRange;
    info.owns_context = owns;
    info.features.compute = true;
    info.features.vertex_storage_writes = ctx->features.vertex_stores;
    info.features.fragment_storage_writes = ctx->features.fragment_stores;
    info.features.software = ctx->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    info.features.max_compute_groups_x = ctx->properties.limits.maxComputeWorkGroupCount[0];
    info.features.multi_draw_indirect = ctx->features.multi_draw_indirect;
    info.features.draw_indirect_count = ctx->features.draw_indirect_count;
    {
        uint32_t families = 0;
        ctx->vk.vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical_device, &families, nullptr);
        std::vector<VkQueueFamilyProperties> family(families);
        ctx->vk.vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical_device, &families, family.data());
        if (ctx->queue_family < families) ctx->timestamp_valid_bits = family[ctx->queue_family].timestampValidBits;
    }
    info.features.timestamps = ctx->timestamp_valid_bits > 0 && ctx->properties.limits.timestampPeriod > 0.0f;
    auto device = std::make_unique<vk::VulkanDevice>(std::move(ctx), std::move(info));
    NLBT_TRY(device->init());
    return std::unique_ptr<Device>(std::move(device));
}

// Returns the API version the instance was created for, which limits every device's.
Result<uint32_t> create_instance(Context& ctx, const VulkanDeviceOptions& options) {
    auto& f = ctx.vk;
    uint32_t version = VK_API_VERSION_1_0;
    if (f.vkEnumerateInstanceVersion) f.vkEnumerateInstanceVersion(&version);
    if (version < VK_API_VERSION_1_2)
        return Error::runtime("Vulkan: the loader offers Vulkan " + version_string(version) + "; nlbt needs 1.2");

    uint32_t n = 0;
    f.vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> ext(n);
    f.vkEnumerateInstanceExtensionProperties(nullptr, &n, ext.data());
    std::vector<std::string> available;
    for (const auto& e : ext) available.push_back(e.extensionName);

    std::vector<const char*> layers, extensions;
    if (options.validation) {
        f.vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        f.vkEnumerateInstanceLayerProperties(&n, props.data());
        const bool found = std::any_of(props.begin(), props.end(), [](const VkLayerProperties& p) {
            return !std::strcmp(p.layerName, kValidationLayer);
        });
        if (!found)
            return Error::runtime(std::string("Vulkan: validation was asked for but ") + kValidationLayer +
                                  " is not installed (Debian: vulkan-validationlayers; or set VK_LAYER_PATH)");
        layers.push_back(kValidationLayer);
        f.vkEnumerateInstanceExtensionProperties(kValidationLayer, &n, nullptr);
        std::vector<VkExtensionProperties> layer_ext(n);
        f.vkEnumerateInstanceExtensionProperties(kValidationLayer, &n, layer_ext.data());
        for (const auto& e : layer_ext) available.push_back(e.extensionName);
        if (!contains(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
            return Error::runtime("Vulkan: validation was asked for but VK_EXT_debug_utils is not available");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        ctx.debug_utils = true;
    }
    VkInstanceCreateFlags flags = 0;
    if (contains(available, "VK_KHR_portability_enumeration")) {
        // Lists portability drivers (MoltenVK) too; they are checked like any other device.
        extensions.push_back("VK_KHR_portability_enumeration");
        flags |= 0x00000001;  // VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR
    }

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "nlbt";
    app.pEngineName = "nlbt";
    app.apiVersion = std::min(version, VK_API_VERSION_1_3);
    // Also receives the messages of vkCreateInstance and vkDestroyInstance themselves.
    const VkDebugUtilsMessengerCreateInfoEXT messenger = messenger_info(ctx);
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, options.validation ? &messenger : nullptr};
    info.flags = flags;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    const VkResult r = f.vkCreateInstance(&info, nullptr, &ctx.instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        return Error::runtime(
            "Vulkan: no driver (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); is an ICD installed?");
    if (r != VK_SUCCESS) return vk::vk_error("vkCreateInstance", r, "");
    ctx.owns_instance = true;
    const std::string missing = vk::load_instance(f, ctx.instance, ctx.debug_utils);
    if (!missing.empty()) return Error::runtime("Vulkan: the instance does not provide " + missing);
    if (options.validation) NLBT_TRY(create_messenger(ctx));
    return app.apiVersion;
}

Result<Support> choose_device(Context& ctx, const VulkanDeviceOptions& options, uint32_t instance_api) {
    auto& f = ctx.vk;
    uint32_t n = 0;
    f.vkEnumeratePhysicalDevices(ctx.instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    f.vkEnumeratePhysicalDevices(ctx.instance, &n, devices.data());
    if (n == 0) return Error::runtime("Vulkan: no physical device found (is a driver installed? VK_ICD_FILENAMES?)");
    if (options.physical_device_index >= int(n))
        return Error::invalid("Vulkan: physical device index " + std::to_string(options.physical_device_index) +
                              " asked for, but there are " + std::to_string(n));
    std::string reasons;
    int chosen = -1;
    Support best;
    for (uint32_t i = 0; i < n; ++i) {
        if (options.physical_device_index >= 0 && int(i) != options.physical_device_index) continue;
        Support s = examine(f, devices[i], instance_api);
        if (!s.missing.empty()) {
            append(reasons, "device " + std::to_string(i) + " '" + s.name + "' lacks " + s.missing);
            continue;
        }
        const bool better = chosen < 0 || (s.type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU &&
                                           best.type != VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU);
        if (better) {
            chosen = int(i);
            best = s;
        }
    }
    if (chosen < 0) return Error::runtime("Vulkan: no suitable device: " + reasons);
    ctx.physical_device = devices[size_t(chosen)];
    return best;
}

Status create_logical_device(Context& ctx, const Support& s) {
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = s.graphics_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;

    std::vector<const char*> extensions{VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (!s.core_dynamic_rendering) extensions.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
    if (s.portability_subset) extensions.push_back("VK_KHR_portability_subset");

    VkPhysicalDeviceDynamicRenderingFeaturesKHR dr{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
    dr.dynamicRendering = VK_TRUE;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    v12.timelineSemaphore = VK_TRUE;
    v12.drawIndirectCount = s.optional.draw_indirect_count;
    v12.pNext = s.core_dynamic_rendering ? static_cast<void*>(&v13) : static_cast<void*>(&dr);
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &v12};
    features.features.occlusionQueryPrecise = s.optional.occlusion_query_precise;
    features.features.pipelineStatisticsQuery = s.optional.pipeline_statistics_query;
    features.features.vertexPipelineStoresAndAtomics = s.optional.vertex_stores;
    features.features.fragmentStoresAndAtomics = s.optional.fragment_stores;
    features.features.multiDrawIndirect = s.optional.multi_draw_indirect;

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    const VkResult r = ctx.vk.vkCreateDevice(ctx.physical_device, &info, nullptr, &ctx.device);
    if (r != VK_SUCCESS) return vk::vk_error("vkCreateDevice", r, s.name);
    ctx.owns_device = true;
    ctx.queue_family = s.graphics_family;
    ctx.features = s.optional;
    return ok();
}

// Over an application's device nothing can be queried about what was enabled, so the application's
// own account (extensions, feature chain) is checked instead.
struct EnabledFeatures {
    bool dynamic_rendering_core = false, dynamic_rendering_khr = false, timeline = false;
    vk::OptionalFeatures optional;
};

EnabledFeatures read_chain(const VkPhysicalDeviceFeatures2* chain) {
    EnabledFeatures e;
    if (chain && chain->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2) {
        e.optional.occlusion_query_precise = chain->features.occlusionQueryPrecise;
        e.optional.pipeline_statistics_query = chain->features.pipelineStatisticsQuery;
        e.optional.vertex_stores = chain->features.vertexPipelineStoresAndAtomics;
        e.optional.fragment_stores = chain->features.fragmentStoresAndAtomics;
        e.optional.multi_draw_indirect = chain->features.multiDrawIndirect;
    }
    for (auto* p = reinterpret_cast<const VkBaseInStructure*>(chain); p; p = p->pNext) {
        switch (p->sType) {
            case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES:
                e.dynamic_rendering_core |=
                    reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(p)->dynamicRendering;
                break;
            case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR:
                e.dynamic_rendering_khr |=
                    reinterpret_cast<const VkPhysicalDeviceDynamicRenderingFeaturesKHR*>(p)->dynamicRendering;
                break;
            case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES:
                e.timeline |= reinterpret_cast<const VkPhysicalDeviceVulkan12Features*>(p)->timelineSemaphore;
                e.optional.draw_indirect_count |=
                    reinterpret_cast<const VkPhysicalDeviceVulkan12Features*>(p)->drawIndirectCount;
                break;
            case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES:
                e.timeline |= reinterpret_cast<const VkPhysicalDeviceTimelineSemaphoreFeatures*>(p)->timelineSemaphore;
                break;
            default: break;
        }
    }
    return e;
}

}  // namespace

Result<std::unique_ptr<Device>> create_vulkan_device_over(const VulkanObjects& objects,
                                                          const VulkanDeviceOptions& options) {
    const std::string where = "create_vulkan_device_over: ";
    if (!objects.instance || !objects.physical_device || !objects.device || !objects.queue)
        return Error::invalid(where + "instance, physical_device, device and queue must all be given");
    auto ctx = std::make_shared<Context>();
    ctx->on_message = options.on_message;
    const std::string loader = vk::load_global(ctx->vk, objects.get_instance_proc_addr);
    if (!loader.empty()) return Error::runtime("Vulkan: " + loader);
    ctx->instance = objects.instance;
    ctx->physical_device = objects.physical_device;
    ctx->allocator = objects.allocation_callbacks;
    const bool debug_utils = contains(objects.enabled_instance_extensions, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    if (options.validation && !debug_utils)
        return Error::invalid(where +
                              "options.validation needs VK_EXT_debug_utils among enabled_instance_extensions "
                              "(the application enables VK_LAYER_KHRONOS_validation itself)");
    ctx->debug_utils = debug_utils;
    const std::string missing_fn = vk::load_instance(ctx->vk, ctx->instance, debug_utils);
    if (!missing_fn.empty()) return Error::runtime("Vulkan: the instance does not provide " + missing_fn);

    VkPhysicalDeviceProperties props;
    ctx->vk.vkGetPhysicalDeviceProperties(objects.physical_device, &props);
    const uint32_t api = std::min(props.apiVersion, objects.api_version);
    std::string missing;
    if (api < VK_API_VERSION_1_2) append(missing, "Vulkan 1.2 (instance and device give " + version_string(api) + ")");
    uint32_t families = 0;
    ctx->vk.vkGetPhysicalDeviceQueueFamilyProperties(objects.physical_device, &families, nullptr);
    std::vector<VkQueueFamilyProperties> family(families);
    ctx->vk.vkGetPhysicalDeviceQueueFamilyProperties(objects.physical_device, &families, family.data());
    if (objects.queue_family >= families || !(family[objects.queue_family].queueFlags & VK_QUEUE_GRAPHICS_BIT))
        append(missing,
               "a queue of a family with graphics (queue_family " + std::to_string(objects.queue_family) + ")");
    const auto& ext = objects.enabled_device_extensions;
    if (!contains(ext, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
        append(missing, std::string("the extension ") + VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
    const EnabledFeatures enabled = read_chain(objects.enabled_features);
    bool core_dynamic_rendering = false;
    if (!objects.enabled_features) {
        append(missing,
               "enabled_features (the feature chain given to vkCreateDevice, to check dynamicRendering and "
               "timelineSemaphore)");
    } else {
        if (api >= VK_API_VERSION_1_3 && enabled.dynamic_rendering_core) {
            core_dynamic_rendering = true;
        } else if (!(contains(ext, VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME) &&
                     (enabled.dynamic_rendering_khr || enabled.dynamic_rendering_core))) {
            append(missing,
                   "dynamic rendering (Vulkan 1.3 with dynamicRendering enabled, or "
                   "VK_KHR_dynamic_rendering with its feature enabled)");
        }
        if (!enabled.timeline) append(missing, "the feature timelineSemaphore");
    }
    if (!missing.empty()) return Error::invalid(where + "the application's Vulkan device lacks " + missing);

    ctx->device = objects.device;
    ctx->queue = objects.queue;
    ctx->queue_family = objects.queue_family;
    ctx->features = enabled.optional;
    if (options.validation) NLBT_TRY(create_messenger(*ctx));
    return finish(std::move(ctx), core_dynamic_rendering, false);
}

Result<std::unique_ptr<Device>> create_vulkan_device(const VulkanDeviceOptions& options) {
    auto ctx = std::make_shared<Context>();
    ctx->on_message = options.on_message;
    const std::string loader = vk::load_global(ctx->vk, nullptr);
    if (!loader.empty()) return Error::runtime("Vulkan: " + loader);
    auto instance_api = create_instance(*ctx, options);
    if (!instance_api) return instance_api.error();
    auto support = choose_device(*ctx, options, *instance_api);
    if (!support) return support.error();
    NLBT_TRY(create_logical_device(*ctx, *support));
    return finish(std::move(ctx), support->core_dynamic_rendering, true);
}

}  // namespace nlbt::gpu
