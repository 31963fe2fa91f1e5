// Line charts as PNG images (for `nlbt overdraw --plot`): log-scale y, labelled axes, a legend. No dependencies.
#pragma once

#include "core/image.hpp"

#include <string>
#include <vector>

namespace nlbt::cli {

struct PlotSeries {
    std::string name;
    uint8_t rgb[3] = {0, 0, 0};
    std::vector<double> x, y;  // y > 0 (log scale); non-positive values are skipped
    bool dashed = false;
};

struct PlotSpec {
    std::string title;
    std::string x_label;
    std::string y_label;
    std::vector<PlotSeries> series;
    int width = 720;
    int height = 480;
};

Image8 draw_plot(const PlotSpec& spec);

}  // namespace nlbt::cli
