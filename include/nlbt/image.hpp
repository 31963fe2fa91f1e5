// CPU images of the public API: linear float RGBA for rendering results, 8-bit sRGB for files.
#pragma once

#include <nlbt/result.hpp>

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

}  // namespace nlbt
