// sRGB conversion, PNG I/O (stb, from Debian's libstb) and image comparison.
#include "core/image.hpp"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

namespace nlbt {

float srgb_to_linear(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float c) {
    if (!(c > 0.0f)) return 0.0f;  // also maps NaN to 0
    if (c >= 1.0f) return 1.0f;
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

static uint8_t to_byte(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

Image8 encode_srgb(const ImageF& image) {
    Image8 out(image.width, image.height);
    const size_t n = size_t(image.width) * size_t(image.height);
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) out.rgba[i * 4 + c] = to_byte(linear_to_srgb(image.rgba[i * 4 + c]));
        out.rgba[i * 4 + 3] = to_byte(image.rgba[i * 4 + 3]);
    }
    return out;
}

Result<Image8> read_png(const std::string& path) {
    int w = 0, h = 0, comp = 0;
    stbi_uc* data = stbi_load(path.c_str(), &w, &h, &comp, 4);
    if (!data) {
        const char* why = stbi_failure_reason();
        return Error::invalid(path + ": cannot read image (" + (why ? why : "unknown reason") + ")");
    }
    Image8 img(w, h);
    std::copy(data, data + size_t(w) * size_t(h) * 4, img.rgba.begin());
    stbi_image_free(data);
    return img;
}

Status write_png(const std::string& path, const Image8& image) {
    if (image.width <= 0 || image.height <= 0) return Error::runtime(path + ": refusing to write an empty image");
    // Write beside the target, then rename: a failed write never leaves a partial PNG behind.
    const std::string tmp = path + ".tmp-nlbt";
    if (!stbi_write_png(tmp.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4)) {
        std::remove(tmp.c_str());
        return Error::runtime(path + ": cannot write PNG (is the folder there and writable?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        return Error::runtime(path + ": cannot write PNG (" + ec.message() + ")");
    }
    return ok();
}

Status write_text_file(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp-nlbt";
    {
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        if (!f) {
            std::remove(tmp.c_str());
            return Error::runtime(path + ": cannot write");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        return Error::runtime(path + ": cannot write (" + ec.message() + ")");
    }
    return ok();
}

static int pixel_max_diff(const uint8_t* a, const uint8_t* b) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
    return d;
}

ImageDifference compare_images(const Image8& a, const Image8& b, int threshold) {
    ImageDifference r;
    r.threshold = threshold;
    r.pixels = int64_t(a.width) * a.height;
    double sq = 0.0;
    int64_t over = 0;
    for (int64_t i = 0; i < r.pixels; ++i) {
        const uint8_t* pa = &a.rgba[size_t(i) * 4];
        const uint8_t* pb = &b.rgba[size_t(i) * 4];
        for (int c = 0; c < 3; ++c) {
            const double d = double(pa[c]) - double(pb[c]);
            sq += d * d;
        }
        const int m = pixel_max_diff(pa, pb);
        r.max_channel_diff = std::max(r.max_channel_diff, m);
        if (m > threshold) ++over;
    }
    const double mse = r.pixels > 0 ? sq / double(r.pixels * 3) : 0.0;
    r.psnr_db = mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
    r.fraction_over = r.pixels > 0 ? double(over) / double(r.pixels) : 0.0;
    return r;
}

double fraction_within(const Image8& a, const Image8& b, int tolerance, const std::vector<uint8_t>* mask) {
    int64_t total = 0, within = 0;
    const int64_t n = int64_t(a.width) * a.height;
    for (int64_t i = 0; i < n; ++i) {
        if (mask && !(*mask)[size_t(i)]) continue;
        ++total;
        if (pixel_max_diff(&a.rgba[size_t(i) * 4], &b.rgba[size_t(i) * 4]) <= tolerance) ++within;
    }
    return total > 0 ? double(within) / double(total) : 1.0;
}

Result<ImageDifference> compare_checked(const Image8& a, const Image8& b, int threshold) {
    if (a.width != b.width || a.height != b.height)
        return Error::invalid("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                              " against " + std::to_string(b.width) + "x" + std::to_string(b.height));
    return compare_images(a, b, threshold);
}

Image8 difference_image(const Image8& a, const Image8& b, int threshold) {
    Image8 out(a.width, a.height);
    const size_t n = size_t(a.width) * size_t(a.height);
    for (size_t i = 0; i < n; ++i) {
        const int m = pixel_max_diff(&a.rgba[i * 4], &b.rgba[i * 4]);
        uint8_t* p = &out.rgba[i * 4];
        const uint8_t grey = uint8_t(std::min(255, m * 8));
        if (m > threshold) {
            p[0] = uint8_t(std::max<int>(96, grey));
            p[1] = 0;
            p[2] = 0;
        } else {
            p[0] = p[1] = p[2] = grey;
        }
        p[3] = 255;
    }
    return out;
}

Image8 side_by_side(const Image8& a, const Image8& b) {
    Image8 out(a.width + b.width, std::max(a.height, b.height));
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            uint8_t* p = out.pixel(x, y);
            const Image8& src = x < a.width ? a : b;
            const int sx = x < a.width ? x : x - a.width;
            if (y < src.height) std::copy(src.pixel(sx, y), src.pixel(sx, y) + 4, p);
            else p[3] = 255;
        }
    }
    return out;
}

}  // namespace nlbt
