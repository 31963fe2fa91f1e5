// Shared by all tests: the backend under test, a validated device, image expectations with artifacts.
#pragma once

#include "backends.hpp"
#include "core/image.hpp"
#include "device/device.hpp"

#include <memory>
#include <string>
#include <vector>

namespace nlbt::test {

// From NLBT_TEST_BACKEND (gl | vulkan), set by ctest for PER_BACKEND tests; vulkan when unset.
gpu::BackendType backend_under_test();
std::string backend_label();

// A device of the backend under test with the validation layer / debug output on. Every message it
// reports is recorded; the tests expect none (check_no_messages).
std::unique_ptr<gpu::Device> create_test_device();
const std::vector<std::string>& device_messages();
void clear_device_messages();
// Fails the current test if any validation or debug message arrived since the last clear.
void check_no_messages();
gpu::DeviceOptions test_device_options();

// Folder for failure artifacts: $NLBT_TEST_ARTIFACTS (created on demand).
std::string artifact_dir();
// Path of a file under the source tree ($NLBT_SOURCE_DIR), e.g. "tests/data/x.gltf".
std::string source_path(const std::string& relative);

// Checks that at most `max_fraction_over` of the pixels differ by more than `tolerance` (1/255 units,
// largest RGB channel). On failure writes NAME.actual.png, NAME.expected.png and NAME.diff.png.
// Returns true when the expectation holds.
bool expect_images_close(const std::string& name, const Image8& actual, const Image8& expected, int tolerance,
                         double max_fraction_over);

// The fraction of the pixels where mask is set whose largest RGB channel difference is at most `tolerance` (1/255
// units; 1 when the mask is empty); `count` gets the number of masked pixels.
double fraction_within(const Image8& a, const Image8& b, const std::vector<uint8_t>& mask, int tolerance,
                       size_t* count = nullptr);

}  // namespace nlbt::test
