#include "vulkan_window.hpp"

#include "core/error.hpp"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace nlbt::viewer {

namespace {

Error vk_failed(const char* what, VkResult r) {
    return Error::runtime(std::string("view: ") + what + " failed (VkResult " + std::to_string(int(r)) + ")");
}

#define VIEW_VK(call, what)                               \
    do {                                                  \
        const VkResult r_ = (call);                       \
        if (r_ != VK_SUCCESS) return vk_failed(what, r_); \
    } while (0)

bool has_device_extension(VkPhysicalDevice pd, const char* name) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> props(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, props.data());
    return std::any_of(props.begin(), props.end(),
                       [&](const VkExtensionProperties& p) { return !std::strcmp(p.extensionName, name); });
}

// The swapchain formats nlbt renders into, best first (sRGB: the picture is linear radiance).
struct FormatChoice {
    VkFormat vk;
    TargetFormat nlbt;
    bool bgra;
};
constexpr FormatChoice kFormats[] = {{VK_FORMAT_B8G8R8A8_SRGB, TargetFormat::BGRA8Srgb, true},
                                     {VK_FORMAT_R8G8B8A8_SRGB, TargetFormat::RGBA8Srgb, false},
                                     {VK_FORMAT_B8G8R8A8_UNORM, TargetFormat::BGRA8Unorm, true},
                                     {VK_FORMAT_R8G8B8A8_UNORM, TargetFormat::RGBA8Unorm, false}};

}  // namespace

struct VulkanWindow::Impl {
    GLFWwindow* window = nullptr;
    bool overlay = false;
    VkInstance instance = VK_NULL_HANDLE;
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0, api = VK_API_VERSION_1_2;
    VkPhysicalDeviceDynamicRenderingFeaturesKHR dynamic_rendering{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VulkanObjects objects;
    VkSemaphore timeline = VK_NULL_HANDLE;  // nlbt's

    FormatChoice format{};
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkExtent2D extent{};
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    VkRenderPass render_pass = VK_NULL_HANDLE;  // the overlay's, over nlbt's picture; ends in PRESENT_SRC_KHR
    VkDescriptorPool descriptors = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    struct Slot {
        VkCommandBuffer cb = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkSemaphore acquired = VK_NULL_HANDLE, rendered = VK_NULL_HANDLE;
        bool submitted = false;
    };
    Slot slots[2];
    uint64_t frames = 0;
    bool imgui_ready = false;

    Status create_instance(bool validation);
    Status create_device();
    Status create_swapchain();
    void destroy_swapchain();
    Status init_overlay();
    Status screenshot(VkImage image, const std::string& path);
};

Status VulkanWindow::Impl::create_instance(bool validation) {
    uint32_t loader = VK_API_VERSION_1_0;
    vkEnumerateInstanceVersion(&loader);
    if (loader < VK_API_VERSION_1_2) return Error::runtime("view: the Vulkan loader is older than 1.2");
    api = std::min(loader, VK_API_VERSION_1_3);
    uint32_t count = 0;
    const char** glfw_ext = glfwGetRequiredInstanceExtensions(&count);
    if (!glfw_ext) return Error::runtime("view: GLFW finds no Vulkan surface support in this window system");
    std::vector<const char*> ext(glfw_ext, glfw_ext + count);
    if (validation) ext.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    for (const char* e : ext) objects.enabled_instance_extensions.emplace_back(e);
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "nlbt view";
    app.apiVersion = api;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = validation ? 1 : 0;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = uint32_t(ext.size());
    info.ppEnabledExtensionNames = ext.data();
    VIEW_VK(vkCreateInstance(&info, nullptr, &instance), "vkCreateInstance");
    VIEW_VK(glfwCreateWindowSurface(instance, window, nullptr, &surface), "glfwCreateWindowSurface");
    return ok();
}

Status VulkanWindow::Impl::create_device() {
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(instance, &n, devices.data());
    bool core13 = false;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(pd, &props);
        if (props.apiVersion < VK_API_VERSION_1_2 || !has_device_extension(pd, VK_KHR_SWAPCHAIN_EXTENSION_NAME) ||
            !has_device_extension(pd, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
            continue;
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &families, fp.data());
        for (uint32_t f = 0; f < families; ++f) {
            VkBool32 present = VK_FALSE;
            vkGetPhysicalDeviceSurfaceSupportKHR(pd, f, surface, &present);
            if ((fp[f].queueFlags & VK_QUEUE_GRAPHICS_BIT) && present) {
                physical = pd;
                family = f;
                core13 = std::min(props.apiVersion, api) >= VK_API_VERSION_1_3;
                break;
            }
        }
        if (physical) break;
    }
    if (!physical)
        return Error::runtime(
            "view: no Vulkan 1.2 device with VK_KHR_swapchain and VK_KHR_push_descriptor presents to this window");
    std::vector<const char*> ext = {VK_KHR_SWAPCHAIN_EXTENSION_NAME, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    VkPhysicalDeviceFeatures have{};
    vkGetPhysicalDeviceFeatures(physical, &have);
    features.features.fragmentStoresAndAtomics = have.fragmentStoresAndAtomics;
    features.features.vertexPipelineStoresAndAtomics = have.vertexPipelineStoresAndAtomics;
    features.features.occlusionQueryPrecise = have.occlusionQueryPrecise;
    features.features.pipelineStatisticsQuery = have.pipelineStatisticsQuery;
    v12.timelineSemaphore = VK_TRUE;
    features.pNext = &v12;
    if (core13) {
        v13.dynamicRendering = VK_TRUE;
        v12.pNext = &v13;
    } else {
        ext.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
        dynamic_rendering.dynamicRendering = VK_TRUE;
        v12.pNext = &dynamic_rendering;
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    q.queueFamilyIndex = family;
    q.queueCount = 1;
    q.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &q;
    info.enabledExtensionCount = uint32_t(ext.size());
    info.ppEnabledExtensionNames = ext.data();
    VIEW_VK(vkCreateDevice(physical, &info, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
    objects.instance = instance;
    objects.physical_device = physical;
    objects.device = device;
    objects.queue = queue;
    objects.queue_family = family;
    objects.api_version = api;
    for (const char* e : ext) objects.enabled_device_extensions.emplace_back(e);
    objects.enabled_features = &features;

    VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cp.queueFamilyIndex = family;
    VIEW_VK(vkCreateCommandPool(device, &cp, nullptr, &pool), "vkCreateCommandPool");
    for (Slot& s : slots) {
        VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        a.commandPool = pool;
        a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        a.commandBufferCount = 1;
        VIEW_VK(vkAllocateCommandBuffers(device, &a, &s.cb), "vkAllocateCommandBuffers");
        VkFenceCreateInfo f{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VIEW_VK(vkCreateFence(device, &f, nullptr, &s.fence), "vkCreateFence");
        VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VIEW_VK(vkCreateSemaphore(device, &sem, nullptr, &s.acquired), "vkCreateSemaphore");
        VIEW_VK(vkCreateSemaphore(device, &sem, nullptr, &s.rendered), "vkCreateSemaphore");
    }

    uint32_t count = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(count);
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data());
    bool found = false;
    for (const FormatChoice& c : kFormats) {
        for (const VkSurfaceFormatKHR& f : formats)
            if (f.format == c.vk && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                format = c;
                found = true;
                break;
            }
        if (found) break;
    }
    if (!found) return Error::runtime("view: the window's surface offers no 8-bit RGBA or BGRA format");

    // The overlay's pass: nlbt leaves the image in COLOR_ATTACHMENT_OPTIMAL; the pass leaves it for presenting.
    VkAttachmentDescription colour{};
    colour.format = format.vk;
    colour.samples = VK_SAMPLE_COUNT_1_BIT;
    colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    colour.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    colour.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    const VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &colour;
    rp.subpassCount = 1;
    rp.pSubpasses = &subpass;
    VIEW_VK(vkCreateRenderPass(device, &rp, nullptr, &render_pass), "vkCreateRenderPass");
    return ok();
}

Status VulkanWindow::Impl::create_swapchain() {
    VkSurfaceCapabilitiesKHR caps;
    VIEW_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps),
            "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{uint32_t(w), uint32_t(h)};
    extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (extent.width == 0 || extent.height == 0) return ok();  // minimised
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    if ((caps.supportedUsageFlags & usage) != usage)
        return Error::runtime("view: the window's swapchain images cannot be colour targets and copied from");
    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface;
    info.minImageCount = std::max(caps.minImageCount, 2u);
    if (caps.maxImageCount) info.minImageCount = std::min(info.minImageCount, caps.maxImageCount);
    info.imageFormat = format.vk;
    info.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = usage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always there
    info.clipped = VK_TRUE;
    VIEW_VK(vkCreateSwapchainKHR(device, &info, nullptr, &swapchain), "vkCreateSwapchainKHR");
    uint32_t n = 0;
    vkGetSwapchainImagesKHR(device, swapchain, &n, nullptr);
    images.resize(n);
    vkGetSwapchainImagesKHR(device, swapchain, &n, images.data());
    for (VkImage image : images) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = image;
        v.viewType = VK_IMAGE_VIEW_TYPE_2D;
        v.format = format.vk;
        v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        VIEW_VK(vkCreateImageView(device, &v, nullptr, &view), "vkCreateImageView");
        views.push_back(view);
        VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fb.renderPass = render_pass;
        fb.attachmentCount = 1;
        fb.pAttachments = &view;
        fb.width = extent.width;
        fb.height = extent.height;
        fb.layers = 1;
        VkFramebuffer framebuffer = VK_NULL_HANDLE;
        VIEW_VK(vkCreateFramebuffer(device, &fb, nullptr, &framebuffer), "vkCreateFramebuffer");
        framebuffers.push_back(framebuffer);
    }
    return ok();
}

void VulkanWindow::Impl::destroy_swapchain() {
    if (device) vkDeviceWaitIdle(device);
    for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(device, f, nullptr);
    for (VkImageView v : views) vkDestroyImageView(device, v, nullptr);
    framebuffers.clear();
    views.clear();
    images.clear();
    if (swapchain) vkDestroySwapchainKHR(device, swapchain, nullptr);
    swapchain = VK_NULL_HANDLE;
}

Status VulkanWindow::Impl::init_overlay() {
    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dp.maxSets = 4;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    VIEW_VK(vkCreateDescriptorPool(device, &dp, nullptr, &descriptors), "vkCreateDescriptorPool");
    ImGui_ImplGlfw_InitForVulkan(window, false);
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = instance;
    info.PhysicalDevice = physical;
    info.Device = device;
    info.QueueFamily = family;
    info.Queue = queue;
    info.DescriptorPool = descriptors;
    info.MinImageCount = 2;
    info.ImageCount = uint32_t(std::max<size_t>(images.size(), 2));
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    if (!ImGui_ImplVulkan_Init(&info, render_pass)) return Error::runtime("view: ImGui's Vulkan backend did not start");
    imgui_ready = true;
    // The font atlas, uploaded once.
    VkCommandBuffer cb = slots[0].cb;
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VIEW_VK(vkBeginCommandBuffer(cb, &begin), "vkBeginCommandBuffer");
    ImGui_ImplVulkan_CreateFontsTexture(cb);
    VIEW_VK(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cb;
    VIEW_VK(vkQueueSubmit(queue, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
    vkQueueWaitIdle(queue);
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    return ok();
}

Status VulkanWindow::Impl::screenshot(VkImage image, const std::string& path) {
    // A one-off copy of the presented image (the screenshot waits for it; frames in flight do not matter here).
    const uint64_t bytes = uint64_t(extent.width) * extent.height * 4;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = bytes;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    VIEW_VK(vkCreateBuffer(device, &bi, nullptr, &buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, buffer, &req);
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(physical, &mem);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = 0;
    while (type < mem.memoryTypeCount &&
           !((req.memoryTypeBits & (1u << type)) && (mem.memoryTypes[type].propertyFlags & want) == want))
        ++type;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VIEW_VK(vkAllocateMemory(device, &ai, nullptr, &memory), "vkAllocateMemory");
    vkBindBufferMemory(device, buffer, memory, 0);
    VkCommandBuffer cb = VK_NULL_HANDLE;
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ca.commandPool = pool;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    VIEW_VK(vkAllocateCommandBuffers(device, &ca, &cb), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cb, &begin);
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                         nullptr, 0, nullptr, 1, &b);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
    b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    b.dstAccessMask = 0;
    b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    vkEndCommandBuffer(cb);
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cb;
    VIEW_VK(vkQueueSubmit(queue, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
    vkQueueWaitIdle(queue);
    void* mapped = nullptr;
    vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped);
    Image8 picture{int(extent.width), int(extent.height)};
    std::memcpy(picture.rgba.data(), mapped, bytes);
    for (size_t i = 0; i < picture.rgba.size(); i += 4) {
        if (format.bgra) std::swap(picture.rgba[i], picture.rgba[i + 2]);
        picture.rgba[i + 3] = 255;
    }
    vkUnmapMemory(device, memory);
    vkFreeCommandBuffers(device, pool, 1, &cb);
    vkDestroyBuffer(device, buffer, nullptr);
    vkFreeMemory(device, memory, nullptr);
    return write_png(path, picture);
}

VulkanWindow::VulkanWindow(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

VulkanWindow::~VulkanWindow() {
    Impl& s = *impl_;
    if (s.device) vkDeviceWaitIdle(s.device);
    if (s.imgui_ready) {
        ImGui_ImplVulkan_Shutdown();
        ImGui_ImplGlfw_Shutdown();
    }
    s.destroy_swapchain();
    if (s.device) {
        for (Impl::Slot& slot : s.slots) {
            vkDestroyFence(s.device, slot.fence, nullptr);
            vkDestroySemaphore(s.device, slot.acquired, nullptr);
            vkDestroySemaphore(s.device, slot.rendered, nullptr);
        }
        if (s.descriptors) vkDestroyDescriptorPool(s.device, s.descriptors, nullptr);
        if (s.render_pass) vkDestroyRenderPass(s.device, s.render_pass, nullptr);
        if (s.pool) vkDestroyCommandPool(s.device, s.pool, nullptr);
        vkDestroyDevice(s.device, nullptr);
    }
    if (s.surface) vkDestroySurfaceKHR(s.instance, s.surface, nullptr);
    if (s.instance) vkDestroyInstance(s.instance, nullptr);
}

Result<std::unique_ptr<VulkanWindow>> VulkanWindow::create(GLFWwindow* window, bool validation, bool overlay) {
    auto impl = std::make_unique<Impl>();
    impl->window = window;
    impl->overlay = overlay;
    std::unique_ptr<VulkanWindow> out(new VulkanWindow(std::move(impl)));
    Impl& s = *out->impl_;
    NLBT_TRY(s.create_instance(validation));
    NLBT_TRY(s.create_device());
    NLBT_TRY(s.create_swapchain());
    if (overlay) NLBT_TRY(s.init_overlay());
    return out;
}

const VulkanObjects& VulkanWindow::objects() const {
    return impl_->objects;
}

void VulkanWindow::set_context(const Context& context) {
    impl_->timeline = timeline_semaphore(context);
}

Result<FrameResult> VulkanWindow::frame(SceneRenderer& renderer, FrameDesc desc, const std::function<void()>& ui,
                                        const std::optional<std::string>& screenshot, FrameResult* recorded) {
    Impl& s = *impl_;
    Impl::Slot& slot = s.slots[s.frames % 2];
    if (slot.submitted) vkWaitForFences(s.device, 1, &slot.fence, VK_TRUE, UINT64_MAX);  // its semaphores are free
    uint32_t index = 0;
    for (int attempt = 0;; ++attempt) {
        VkResult r = VK_ERROR_OUT_OF_DATE_KHR;
        if (s.swapchain)
            r = vkAcquireNextImageKHR(s.device, s.swapchain, UINT64_MAX, slot.acquired, VK_NULL_HANDLE, &index);
        if (r == VK_SUCCESS || r == VK_SUBOPTIMAL_KHR) break;
        if (r != VK_ERROR_OUT_OF_DATE_KHR || attempt > 2) return vk_failed("vkAcquireNextImageKHR", r);
        s.destroy_swapchain();  // the window changed size
        NLBT_TRY(s.create_swapchain());
        if (!s.swapchain) return FrameResult{};  // minimised
    }
    const VkImage image = s.images[index];
    vkResetFences(s.device, 1, &slot.fence);
    vkResetCommandBuffer(slot.cb, 0);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(slot.cb, &begin);
    desc.width = int(s.extent.width);
    desc.height = int(s.extent.height);
    VulkanFrameTargets vt;
    vt.command_buffer = slot.cb;
    vt.color = {image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    FrameTargets targets;
    targets.color_format = s.format.nlbt;
    targets.vulkan = &vt;
    auto result = renderer.render_to(desc, targets);
    if (!result) {
        // Nothing the GPU needs was recorded (or the error says otherwise): the semaphore still has to be waited on.
        vkEndCommandBuffer(slot.cb);
        VkPipelineStageFlags stage = VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT;
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.waitSemaphoreCount = 1;
        submit.pWaitSemaphores = &slot.acquired;
        submit.pWaitDstStageMask = &stage;
        vkQueueSubmit(s.queue, 1, &submit, slot.fence);
        slot.submitted = true;
        ++s.frames;
        return result.error();
    }
    if (recorded) *recorded = *result;
    // The overlay over nlbt's picture; the pass leaves the image ready to present.
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = s.render_pass;
    rb.framebuffer = s.framebuffers[index];
    rb.renderArea = {{0, 0}, s.extent};
    vkCmdBeginRenderPass(slot.cb, &rb, VK_SUBPASS_CONTENTS_INLINE);
    if (ui && s.imgui_ready) {
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        ui();
        ImGui::Render();
        ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), slot.cb);
    }
    vkCmdEndRenderPass(slot.cb);
    vkEndCommandBuffer(slot.cb);
    // One submission: after the image is acquired; signals the present's semaphore and nlbt's timeline.
    const VkSemaphore signals[2] = {slot.rendered, s.timeline};
    const uint64_t values[2] = {0, result->vulkan_signal_value};
    VkTimelineSemaphoreSubmitInfo timeline{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
    timeline.signalSemaphoreValueCount = 2;
    timeline.pSignalSemaphoreValues = values;
    const VkPipelineStageFlags stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO, &timeline};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &slot.acquired;
    submit.pWaitDstStageMask = &stage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &slot.cb;
    submit.signalSemaphoreCount = 2;
    submit.pSignalSemaphores = signals;
    VIEW_VK(vkQueueSubmit(s.queue, 1, &submit, slot.fence), "vkQueueSubmit");
    slot.submitted = true;
    ++s.frames;
    if (screenshot) {
        vkQueueWaitIdle(s.queue);
        NLBT_TRY(s.screenshot(image, *screenshot));
    }
    VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &slot.rendered;
    present.swapchainCount = 1;
    present.pSwapchains = &s.swapchain;
    present.pImageIndices = &index;
    const VkResult r = vkQueuePresentKHR(s.queue, &present);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
        s.destroy_swapchain();
        NLBT_TRY(s.create_swapchain());
    } else if (r != VK_SUCCESS) {
        return vk_failed("vkQueuePresentKHR", r);
    }
    return result;
}

}  // namespace nlbt::viewer
