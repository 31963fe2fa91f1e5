// The BT texture's layout: cells, their two triangles, guard bands, texel <-> barycentric.
#include "bt/atlas.hpp"

#include "shared/atlas_region.glsl"

#include <cmath>
#include <string>

namespace nlbt {
namespace {

// The legs and the guard band leave the two triangles' guarded hypotenuses apart: the first's
// reaches x + y = 4g + leg (from the cell's corner), the second's starts at 2 size - 4g - leg, and
// texel centres have integer x + y, so leg = size - 4g - 1 leaves the one diagonal in between free.
int leg_for(int cell, int guard) {
    return cell - 4 * guard - 1;
}

}  // namespace

glm::vec3 AtlasRegion::bary_of(glm::vec2 texel) const {
    const glm::vec2 e1 = corner[1] - corner[0], e2 = corner[2] - corner[0], d = texel - corner[0];
    const float det = e1.x * e2.y - e1.y * e2.x;
    const float b1 = (d.x * e2.y - d.y * e2.x) / det, b2 = (e1.x * d.y - e1.y * d.x) / det;
    return {1.0f - b1 - b2, b1, b2};
}

bool AtlasRegion::owns_texel(int i, int j) const {
    // In the frame of the right angle with the legs pointing into the cell, the guarded triangle
    // is u >= -g, v >= -g, u + v <= leg + 2g.
    const float sign = second ? -1.0f : 1.0f;
    const float u = sign * (float(i) + 0.5f - corner[0].x), v = sign * (float(j) + 0.5f - corner[0].y);
    const float g = float(guard);
    return u >= -g && v >= -g && u + v <= float(leg) + 2.0f * g;
}

std::array<glm::vec2, 3> AtlasRegion::guarded_corners() const {
    // The same triangle as owns_texel's: right angle at (-g, -g), legs of leg + 4g.
    const glm::vec2 dir = second ? glm::vec2(-1.0f) : glm::vec2(1.0f);
    const glm::vec2 o = corner[0] - float(guard) * dir;
    const float grown = float(leg + 4 * guard);
    return {o, o + glm::vec2(dir.x * grown, 0.0f), o + glm::vec2(0.0f, dir.y * grown)};
}

int AtlasLayout::owner_of_texel(int i, int j) const {
    if (cell <= 0 || i < 0 || j < 0) return -1;
    const int columns = width / cell;
    const int cx = i / cell, cy = j / cell;
    if (cx >= columns || cy >= height / cell) return -1;
    // The one candidate (the free diagonal between a cell's two triangles belongs to neither), as the shading finds it.
    const size_t r = glsl::atlas_region_of_texel(glm::ivec2(i, j), uint32_t(cell), uint32_t(columns));
    return r < regions.size() && regions[r].owns_texel(i, j) ? int(r) : -1;
}

Result<AtlasLayout> layout_atlas(size_t triangle_count, const AtlasOptions& options) {
    if (options.width <= 0 || options.height <= 0)
        return Error::invalid("layout_atlas: the atlas size must be positive, got " + std::to_string(options.width) +
                              "x" + std::to_string(options.height));
    if (options.guard_texels < 1)
        return Error::invalid("layout_atlas: the guard band must be at least 1 texel, got " +
                              std::to_string(options.guard_texels));
    const int g = options.guard_texels;
    const int min_cell = std::max(options.min_leg_texels, 1) + 4 * g + 1;
    const size_t cells = (triangle_count + 1) / 2;
    AtlasLayout layout;
    layout.width = options.width;
    layout.height = options.height;
    layout.guard = g;
    if (triangle_count == 0) return layout;
    // The largest cell with enough of them in the atlas.
    int cell = std::min(options.width, options.height);
    while (cell >= min_cell && size_t(options.width / cell) * size_t(options.height / cell) < cells) --cell;
    if (cell < min_cell) {
        const int side = min_cell * int(std::ceil(std::sqrt(double(cells)) - 1e-9));
        return Error::invalid(
            "layout_atlas: a " + std::to_string(options.width) + "x" + std::to_string(options.height) +
            " atlas is too small for " + std::to_string(triangle_count) + " BT triangles (guard band " +
            std::to_string(g) + ", legs of at least " + std::to_string(options.min_leg_texels) +
            " texels); the smallest square atlas that fits is " + std::to_string(side) + "x" + std::to_string(side));
    }
    layout.cell = cell;
    layout.leg = leg_for(cell, g);
    const int columns = options.width / cell;
    const float leg = float(layout.leg);
    for (size_t t = 0; t < triangle_count; ++t) {
        AtlasRegion r;
        const size_t c = t / 2;
        r.x = int(c % size_t(columns)) * cell;
        r.y = int(c / size_t(columns)) * cell;
        r.size = cell;
        r.leg = layout.leg;
        r.guard = g;
        r.second = (t % 2) == 1;
        if (!r.second) {
            const glm::vec2 o(float(r.x + g), float(r.y + g));
            r.corner = {o, o + glm::vec2(leg, 0.0f), o + glm::vec2(0.0f, leg)};
        } else {
            const glm::vec2 o(float(r.x + cell - g), float(r.y + cell - g));
            r.corner = {o, o - glm::vec2(leg, 0.0f), o - glm::vec2(0.0f, leg)};
        }
        layout.regions.push_back(r);
    }
    return layout;
}

}  // namespace nlbt
