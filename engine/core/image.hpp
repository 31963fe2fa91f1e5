// CPU images: linear float RGBA for rendering results, 8-bit sRGB for files and comparisons.
#pragma once

#include "core/error.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace nlbt {

// Linear-light RGBA, top row first (row 0 is the top of the picture).
struct ImageF {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  // width * height * 4

    ImageF() = default;
    ImageF(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0.0f) {}
    float* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// 8-bit RGBA, top row first. Colour channels are sRGB-encoded when the image came from a render.
struct Image8 {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4

    Image8() = default;
    Image8(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0) {}
    uint8_t* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
    const uint8_t* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

float srgb_to_linear(float c);
float linear_to_srgb(float c);

// Linear float → 8-bit sRGB (alpha stays linear, as in PNG).
Image8 encode_srgb(const ImageF& image);

// PNG files. Writing goes through a temporary file and a rename, so a failure leaves no partial file.
Result<Image8> read_png(const std::string& path);
Status write_png(const std::string& path, const Image8& image);
// A text file (JSON reports), written beside the target and renamed like write_png: never a partial file.
Status write_text_file(const std::string& path, const std::string& text);

struct ImageDifference {
    double psnr_db = 0.0;          // over RGB; infinity when identical
    int max_channel_diff = 0;      // largest |a - b| over RGB channels, in 1/255
    double fraction_over = 0.0;    // pixels whose largest RGB difference exceeds the threshold
    int threshold = 2;             // the threshold used for fraction_over, in 1/255
    int64_t pixels = 0;
};

// Compares RGB (alpha ignored). Sizes must match: that is the caller's check (see compare_checked).
ImageDifference compare_images(const Image8& a, const Image8& b, int threshold = 2);
// Fraction of pixels whose largest RGB difference is at most `tolerance`, optionally within a mask.
double fraction_within(const Image8& a, const Image8& b, int tolerance, const std::vector<uint8_t>* mask = nullptr);
Result<ImageDifference> compare_checked(const Image8& a, const Image8& b, int threshold = 2);
// Per-pixel largest RGB difference, scaled ×8 for visibility, as a grey-on-black image; red where > threshold.
Image8 difference_image(const Image8& a, const Image8& b, int threshold = 2);
// Two images side by side (b to the right of a), for sample outputs.
Image8 side_by_side(const Image8& a, const Image8& b);

}  // namespace nlbt
