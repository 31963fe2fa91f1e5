// A broken Vulkan environment (no validation layer, no driver) gives an error that says so, not a crash.
// ctest runs this with NLBT_VULKAN_BROKEN=no_layer (VK_LAYER_PATH pointing nowhere) and =no_driver
// (VK_ICD_FILENAMES pointing nowhere).
#include "vulkan/vulkan_device.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

using namespace nlbt;

TEST_CASE("vulkan: a broken environment gives a clear error") {
    const char* mode_env = std::getenv("NLBT_VULKAN_BROKEN");
    REQUIRE_MESSAGE(mode_env != nullptr, "run through ctest, which sets NLBT_VULKAN_BROKEN");
    const std::string mode = mode_env;
    int messages = 0;
    gpu::VulkanDeviceOptions options;
    options.on_message = [&](gpu::MessageSeverity, const std::string&) { ++messages; };

    if (mode == "no_layer") {
        options.validation = true;
        auto device = gpu::create_vulkan_device(options);
        REQUIRE_FALSE(device.has_value());
        MESSAGE(device.error().message);
        CHECK(device.error().message.find("VK_LAYER_KHRONOS_validation is not installed") != std::string::npos);
        CHECK(device.error().kind == ErrorKind::Runtime);
        // Without validation the same environment works.
        options.validation = false;
        auto plain = gpu::create_vulkan_device(options);
        CHECK_MESSAGE(plain.has_value(), (plain ? std::string() : plain.error().message));
    } else if (mode == "no_driver") {
        for (bool validation : {false, true}) {
            options.validation = validation;
            auto device = gpu::create_vulkan_device(options);
            REQUIRE_FALSE(device.has_value());
            MESSAGE(device.error().message);
            const std::string& m = device.error().message;
            CHECK((m.find("no driver") != std::string::npos || m.find("no physical device") != std::string::npos));
        }
    } else {
        FAIL("unknown NLBT_VULKAN_BROKEN=" << mode);
    }
    MESSAGE(messages << " loader/layer messages were forwarded");
}
