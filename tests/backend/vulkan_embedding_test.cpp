// Embedding: the application makes its own VkInstance/VkDevice/VkQueue, nlbt renders with them, and the
// application destroys them after the nlbt device. The validation layer must stay silent throughout.
#include "test_support.hpp"
#include "vulkan/vulkan_device.hpp"
#include "vulkan_app.hpp"
#include "vulkan_test_kit.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

using namespace nlbt;
using namespace nlbt::test::vulkan_kit;
using nlbt::test::vulkan_app::App;
using nlbt::test::vulkan_app::g_app_messages;

namespace {

// A green triangle over the upper-left half of a size x size target cleared to black, read back (RGBA8).
std::vector<uint8_t> draw_triangle(gpu::Device& device, uint32_t size) {
    const float positions[] = {-1, -1, 0.5f, 1, -1, 1, 0.5f, 1, 1, -1, 0.5f, 1};
    auto vbuf = buffer(device, sizeof(positions), gpu::BufferUsageStorage, positions);
    auto vert = shader(device, gpu::ShaderStage::Vertex, "pulled.vert", kPulledVert);
    auto frag = shader(device, gpu::ShaderStage::Fragment, "color.frag", kColorFrag);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex = vert.get();
    desc.fragment = frag.get();
    desc.bindings = {{0, gpu::BindingType::StorageBuffer}};
    desc.push_constant_bytes = sizeof(Push);
    desc.color_formats = {gpu::Format::RGBA8Unorm};
    desc.cull = gpu::CullMode::Back;
    auto pipe = pipeline(device, desc);
    auto target = texture(device, size, size, gpu::Format::RGBA8Unorm, gpu::TextureUsageColorTarget, "embedded");
    auto list = device.create_command_list();
    gpu::RenderPassDesc pass;
    pass.colors = {{target.get(), gpu::LoadOp::Clear, {0, 0, 0, 1}}};
    list->begin_render_pass(pass);
    list->bind_pipeline(*pipe);
    list->bind_buffer(0, *vbuf);
    const Push push{{0, 1, 0, 1}, {}};
    list->push_constants(&push, sizeof(push));
    list->draw(3);
    list->end_render_pass();
    device.submit(*list);
    return read_rgba8(device, *target);
}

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

        const auto rgba = draw_triangle(*device, 32);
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

namespace {

// The application's host allocator: counts what goes through it (aligned, with the size kept in front).
struct CountingAllocator {
    std::atomic<long> live{0}, allocations{0};
    static void* allocate(void* user, size_t size, size_t alignment, VkSystemAllocationScope) {
        auto& self = *static_cast<CountingAllocator*>(user);
        const size_t header = std::max<size_t>(alignment, 16);
        auto* base = static_cast<uint8_t*>(std::aligned_alloc(header, (header + size + header - 1) / header * header));
        if (!base) return nullptr;
        std::memcpy(base, &size, sizeof size);
        std::memcpy(base + sizeof size, &header, sizeof header);
        ++self.live;
        ++self.allocations;
        return base + header;
    }
    static void* reallocate(void* user, void* original, size_t size, size_t alignment, VkSystemAllocationScope scope) {
        if (!original) return allocate(user, size, alignment, scope);
        if (size == 0) {
            release(user, original);
            return nullptr;
        }
        void* out = allocate(user, size, alignment, scope);
        if (!out) return nullptr;
        const auto* p = static_cast<uint8_t*>(original);
        size_t header = 0, old = 0;
        std::memcpy(&header, p - sizeof header, sizeof header);
        std::memcpy(&old, p - header, sizeof old);
        std::memcpy(out, original, std::min(old, size));
        release(user, original);
        return out;
    }
    static void release(void* user, void* memory) {
        if (!memory) return;
        auto* p = static_cast<uint8_t*>(memory);
        size_t header = 0;
        std::memcpy(&header, p - sizeof header, sizeof header);
        --static_cast<CountingAllocator*>(user)->live;
        std::free(p - header);
    }
    VkAllocationCallbacks callbacks() {
        VkAllocationCallbacks c{};
        c.pUserData = this;
        c.pfnAllocation = allocate;
        c.pfnReallocation = reallocate;
        c.pfnFree = release;
        return c;
    }
};

}  // namespace

TEST_CASE("vulkan embedding: the application's allocation callbacks serve every object nlbt creates, all freed") {
    test::clear_device_messages();
    g_app_messages = 0;
    App app;
    app.create();
    CountingAllocator counting;
    const VkAllocationCallbacks callbacks = counting.callbacks();
    gpu::VulkanDeviceOptions options;
    options.validation = true;
    options.on_message = test::test_device_options().on_message;
    {
        auto objects = app.objects();
        objects.allocation_callbacks = &callbacks;
        auto created = gpu::create_vulkan_device_over(objects, options);
        REQUIRE_MESSAGE(created.has_value(), (created ? std::string() : created.error().message));
        auto device = std::move(created).value();
        const auto rgba = draw_triangle(*device, 16);
        CHECK(pixel(rgba, 16, 2, 2) == std::array{0, 255, 0, 255});
        CHECK(counting.allocations > 0);  // the driver asked the application's allocator
        MESSAGE("allocations through the application's callbacks: " << counting.allocations.load() << ", live "
                                                                    << counting.live.load());
    }
    CHECK(counting.live == 0);  // everything nlbt created was destroyed through them
    app.destroy();
    CHECK(g_app_messages == 0);
    test::check_no_messages();
}
