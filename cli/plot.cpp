// A tiny chart renderer: axes, decade grid lines of a log y axis, polylines with markers, a 5x7 bitmap font.
#include "plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace nlbt::cli {

namespace {

// 5x7 glyphs, one string of 7 rows per character, '#' set.
struct Glyph {
    char c;
    const char* rows[7];
};
const Glyph kFont[] = {
    {'0', {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "}},
    {'1', {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
    {'2', {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"}},
    {'3', {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "}},
    {'4', {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "}},
    {'5', {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "}},
    {'6', {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "}},
    {'7', {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "}},
    {'8', {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "}},
    {'9', {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "}},
    {'.', {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "}},
    {'-', {"     ", "     ", "     ", "#####", "     ", "     ", "     "}},
    {'(', {"   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "}},
    {')', {" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "}},
    {'/', {"    #", "    #", "   # ", "  #  ", " #   ", "#    ", "#    "}},
    {':', {"     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "}},
    {',', {"     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "}},
    {'=', {"     ", "     ", "#####", "     ", "#####", "     ", "     "}},
    {'A', {" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
    {'B', {"#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "}},
    {'C', {" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "}},
    {'D', {"#### ", "#   #", "#   #", "#   #", "#   #", "#   #", "#### "}},
    {'E', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"}},
    {'F', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "}},
    {'G', {" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"}},
    {'H', {"#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
    {'I', {" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
    {'J', {"  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "}},
    {'K', {"#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"}},
    {'L', {"#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"}},
    {'M', {"#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"}},
    {'N', {"#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"}},
    {'O', {" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
    {'P', {"#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "}},
    {'Q', {" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"}},
    {'R', {"#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"}},
    {'S', {" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "}},
    {'T', {"#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "}},
    {'U', {"#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
    {'V', {"#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "}},
    {'W', {"#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "}},
    {'X', {"#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"}},
    {'Y', {"#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "}},
    {'Z', {"#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"}},
};

struct Canvas {
    Image8 img;
    void set(int x, int y, const uint8_t* rgb) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
        uint8_t* p = img.pixel(x, y);
        p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2], p[3] = 255;
    }
    void line(double x0, double y0, double x1, double y1, const uint8_t* rgb, int thickness = 1, bool dashed = false) {
        const int steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
        for (int i = 0; i <= steps; ++i) {
            if (dashed && (i / 6) % 2 == 1) continue;
            const double t = double(i) / steps;
            const int x = int(std::lround(x0 + (x1 - x0) * t)), y = int(std::lround(y0 + (y1 - y0) * t));
            for (int dy = -(thickness / 2); dy <= thickness / 2; ++dy)
                for (int dx = -(thickness / 2); dx <= thickness / 2; ++dx) set(x + dx, y + dy, rgb);
        }
    }
    void text(int x, int y, const std::string& s, const uint8_t* rgb, bool vertical = false) {
        int pen = 0;
        for (char ch : s) {
            const char c = char(std::toupper(static_cast<unsigned char>(ch)));
            for (const Glyph& g : kFont) {
                if (g.c != c) continue;
                for (int r = 0; r < 7; ++r)
                    for (int k = 0; k < 5; ++k)
                        if (g.rows[r][k] == '#') {
                            if (vertical)
                                set(x + r, y - pen - k, rgb);
                            else
                                set(x + pen + k, y + r, rgb);
                        }
            }
            pen += 6;
        }
    }
};

std::string format_tick(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), v >= 1 ? "%.0f" : "%.2g", v);
    return buf;
}

}  // namespace

Image8 draw_plot(const PlotSpec& spec) {
    Canvas c{Image8(spec.width, spec.height)};
    for (size_t i = 0; i < c.img.rgba.size(); ++i) c.img.rgba[i] = 255;
    const uint8_t black[3] = {0, 0, 0}, grey[3] = {215, 215, 215};
    const int left = 70, right = spec.width - 170, top = 40, bottom = spec.height - 50;

    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& s : spec.series)
        for (size_t i = 0; i < s.x.size(); ++i) {
            if (!(s.y[i] > 0)) continue;
            xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
            ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
        }
    if (xmin > xmax) xmin = 0, xmax = 1, ymin = 1, ymax = 10;
    if (xmax == xmin) xmax = xmin + 1;
    const double lo = std::floor(std::log10(ymin)), hi = std::max(lo + 1, std::ceil(std::log10(ymax)));
    auto px = [&](double x) { return left + (x - xmin) / (xmax - xmin) * (right - left); };
    auto py = [&](double y) { return bottom - (std::log10(y) - lo) / (hi - lo) * (bottom - top); };

    for (double e = lo; e <= hi; e += 1) {  // decade grid lines and labels
        const double y = py(std::pow(10.0, e));
        c.line(left, y, right, y, grey);
        const std::string label = format_tick(std::pow(10.0, e));
        c.text(left - 8 - 6 * int(label.size()), int(y) - 3, label, black);
    }
    for (int i = 0; i <= 5; ++i) {  // x ticks
        const double xv = xmin + (xmax - xmin) * i / 5.0;
        const double x = px(xv);
        c.line(x, bottom, x, bottom + 4, black);
        const std::string label = format_tick(xv);
        c.text(int(x) - 3 * int(label.size()), bottom + 8, label, black);
    }
    c.line(left, top, left, bottom, black);
    c.line(left, bottom, right, bottom, black);
    c.text(left, 14, spec.title, black);
    c.text((left + right) / 2 - 3 * int(spec.x_label.size()), bottom + 24, spec.x_label, black);
    c.text(20, (top + bottom) / 2 + 3 * int(spec.y_label.size()), spec.y_label, black, true);

    int legend_y = top;
    for (const auto& s : spec.series) {
        bool have = false;
        double x0 = 0, y0 = 0;
        for (size_t i = 0; i < s.x.size(); ++i) {
            if (!(s.y[i] > 0)) continue;
            const double x1 = px(s.x[i]), y1 = py(s.y[i]);
            if (have) c.line(x0, y0, x1, y1, s.rgb, 2, s.dashed);
            for (int d = -2; d <= 2; ++d) c.line(x1 - 2, y1 + d, x1 + 2, y1 + d, s.rgb);
            x0 = x1, y0 = y1, have = true;
        }
        c.line(right + 15, legend_y + 3, right + 40, legend_y + 3, s.rgb, 2, s.dashed);
        c.text(right + 46, legend_y, s.name, black);
        legend_y += 14;
    }
    return c.img;
}

}  // namespace nlbt::cli
