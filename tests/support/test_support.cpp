// Test support: device creation per backend under test, message capture, image expectations.
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace nlbt::test {

namespace {
std::mutex g_mutex;
std::vector<std::string> g_messages;
}  // namespace

gpu::BackendType backend_under_test() {
    const char* env = std::getenv("NLBT_TEST_BACKEND");
    if (env && std::string(env) == "gl") return gpu::BackendType::OpenGL;
    return gpu::BackendType::Vulkan;
}

std::string backend_label() {
    return gpu::backend_name(backend_under_test());
}

gpu::DeviceOptions test_device_options() {
    gpu::DeviceOptions options;
    options.validation = true;
    options.on_message = [](gpu::MessageSeverity severity, const std::string& text) {
        if (severity == gpu::MessageSeverity::Info) return;
        std::lock_guard lock(g_mutex);
        g_messages.push_back(text);
    };
    return options;
}

std::unique_ptr<gpu::Device> create_test_device() {
    auto device = gpu::create_device(backend_under_test(), test_device_options());
    if (!device) {
        FAIL_CHECK("cannot create the " << backend_label() << " device: " << device.error().message);
        return nullptr;
    }
    return std::move(device).value();
}

const std::vector<std::string>& device_messages() {
    return g_messages;
}

void clear_device_messages() {
    std::lock_guard lock(g_mutex);
    g_messages.clear();
}

void check_no_messages() {
    std::lock_guard lock(g_mutex);
    for (const auto& m : g_messages) FAIL_CHECK(backend_label() << " validation/debug message: " << m);
    g_messages.clear();
}

std::string artifact_dir() {
    const char* env = std::getenv("NLBT_TEST_ARTIFACTS");
    std::string dir = env ? env : "test-artifacts";
    std::filesystem::create_directories(dir);
    return dir;
}

std::string source_path(const std::string& relative) {
    const char* env = std::getenv("NLBT_SOURCE_DIR");
    return (env ? std::string(env) + "/" : std::string()) + relative;
}

bool expect_images_close(const std::string& name, const Image8& actual, const Image8& expected, int tolerance,
                         double max_fraction_over) {
    if (actual.width != expected.width || actual.height != expected.height) {
        FAIL_CHECK(name << ": sizes differ (" << actual.width << "x" << actual.height << " against " << expected.width
                        << "x" << expected.height << ")");
        return false;
    }
    const ImageDifference d = compare_images(actual, expected, tolerance);
    const bool pass = d.fraction_over <= max_fraction_over;
    if (!pass) {
        const std::string base = artifact_dir() + "/" + name + "." + backend_label();
        (void)write_png(base + ".actual.png", actual);
        (void)write_png(base + ".expected.png", expected);
        (void)write_png(base + ".diff.png", difference_image(actual, expected, tolerance));
        FAIL_CHECK(name << ": " << d.fraction_over * 100.0 << " % of pixels differ by more than " << tolerance
                        << "/255 (allowed " << max_fraction_over * 100.0 << " %), PSNR " << d.psnr_db
                        << " dB; artifacts at " << base << ".*.png");
    } else {
        MESSAGE(name << " [" << backend_label() << "]: " << d.fraction_over * 100.0 << " % over " << tolerance
                     << "/255, max diff " << d.max_channel_diff << ", PSNR " << d.psnr_db << " dB");
    }
    return pass;
}

double fraction_within(const Image8& a, const Image8& b, const std::vector<uint8_t>& mask, int tolerance,
                       size_t* count) {
    size_t n = 0, good = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c])));
        ++n;
        good += d <= tolerance;
    }
    if (count) *count = n;
    return n ? double(good) / double(n) : 1.0;
}

}  // namespace nlbt::test
