// CPU images inside the engine: the public types (nlbt/image.hpp), text files and image comparisons.
#pragma once

#include "core/error.hpp"

#include <nlbt/image.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace nlbt {

// A text file (JSON reports), written beside the target and renamed like write_png: never a partial file.
Status write_text_file(const std::string& path, const std::string& text);

struct ImageDifference {
    double psnr_db = 0.0;        // over RGB; infinity when identical
    int max_channel_diff = 0;    // largest |a - b| over RGB channels, in 1/255
    double fraction_over = 0.0;  // pixels whose largest RGB difference exceeds the threshold
    int threshold = 2;           // the threshold used for fraction_over, in 1/255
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
