// The atlas layout: disjoint regions, guard bands under bilinear lookups, texel <-> barycentric.
#include "bt/atlas.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace nlbt {
namespace {

TEST_CASE("atlas: regions are disjoint, every texel has at most one owner, all inside the atlas") {
    for (int guard : {1, 2}) {
        for (size_t count : {size_t(1), size_t(7), size_t(941), size_t(1000)}) {
            CAPTURE(guard);
            CAPTURE(count);
            AtlasOptions options;
            options.width = 512;
            options.height = 384;
            options.guard_texels = guard;
            auto layout = layout_atlas(count, options);
            REQUIRE(layout.has_value());
            REQUIRE(layout->regions.size() == count);
            CHECK(layout->leg >= options.min_leg_texels);
            std::vector<int> owners(size_t(options.width) * size_t(options.height), 0);
            std::vector<int> owned(count, 0);
            for (size_t r = 0; r < count; ++r) {
                const AtlasRegion& region = layout->regions[r];
                CHECK(region.x + region.size <= options.width);
                CHECK(region.y + region.size <= options.height);
                // Only the region's own cell can hold its texels: look one cell further for strays.
                for (int j = std::max(0, region.y - region.size);
                     j < std::min(options.height, region.y + 2 * region.size); ++j)
                    for (int i = std::max(0, region.x - region.size);
                         i < std::min(options.width, region.x + 2 * region.size); ++i)
                        if (region.owns_texel(i, j)) {
                            owners[size_t(j) * size_t(options.width) + size_t(i)]++;
                            owned[r]++;
                            CHECK(layout->owner_of_texel(i, j) == int(r));
                        }
            }
            for (int o : owners) REQUIRE(o <= 1);
            // Each region owns about its guarded triangle's area.
            const double expected = 0.5 * double(layout->leg + 4 * guard) * double(layout->leg + 4 * guard);
            for (int o : owned) CHECK(std::abs(double(o) - expected) < 2.0 * double(layout->leg + 4 * guard));
            // The cell is as large as the atlas allows.
            const int bigger = layout->cell + 1;
            CHECK(size_t(options.width / bigger) * size_t(options.height / bigger) < (count + 1) / 2);
        }
    }
}

TEST_CASE("atlas: a bilinear lookup anywhere in a region's triangle reads only that region") {
    AtlasOptions options;
    options.width = 256;
    options.height = 256;
    auto layout = layout_atlas(300, options);
    REQUIRE(layout.has_value());
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (size_t r = 0; r < layout->regions.size(); ++r) {
        const AtlasRegion& region = layout->regions[r];
        for (int s = 0; s < 64; ++s) {
            // Corners and edges first, where the guard band matters, then random interior points.
            glm::vec3 b;
            if (s < 3)
                b = glm::vec3(s == 0, s == 1, s == 2);
            else if (s < 6)
                b = glm::vec3(s == 3 ? 0.0f : 0.5f, s == 4 ? 0.0f : 0.5f, s == 5 ? 0.0f : 0.5f);
            else {
                float u = unit(rng), v = unit(rng);
                if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
                b = glm::vec3(1.0f - u - v, u, v);
            }
            const glm::vec2 p = region.texel_of(b);
            const int i0 = int(std::floor(p.x - 0.5f)), j0 = int(std::floor(p.y - 0.5f));
            for (int dj = 0; dj < 2; ++dj)
                for (int di = 0; di < 2; ++di) REQUIRE(layout->owner_of_texel(i0 + di, j0 + dj) == int(r));
        }
    }
}

TEST_CASE("atlas: texel and barycentric coordinates round-trip") {
    AtlasOptions options;
    auto layout = layout_atlas(941, options);  // Table 3's Fig. 1 beam count in a 2048^2 atlas
    REQUIRE(layout.has_value());
    CHECK(layout->cell >= 90);
    for (size_t r = 0; r < layout->regions.size(); r += 17) {
        const AtlasRegion& region = layout->regions[r];
        for (glm::vec3 b : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(0.2f, 0.3f, 0.5f),
                            glm::vec3(-0.01f, 0.5f, 0.51f)}) {
            const glm::vec3 back = region.bary_of(region.texel_of(b));
            CHECK(glm::distance(back, b) < 1e-5f);
        }
        const glm::vec2 uv = layout->uv_of(r, glm::vec3(1.0f / 3.0f));
        CHECK(uv.x > 0.0f);
        CHECK(uv.x < 1.0f);
        CHECK(uv.y > 0.0f);
        CHECK(uv.y < 1.0f);
        // The guarded triangle's corners sit at barycentrics that are a guard band outside.
        for (const glm::vec2& c : region.guarded_corners()) {
            const glm::vec3 b = region.bary_of(c);
            CHECK(std::min({b.x, b.y, b.z}) < 0.0f);
        }
    }
}

TEST_CASE("atlas: too small an atlas is an error naming the size that fits") {
    AtlasOptions options;
    options.width = 64;
    options.height = 64;
    auto layout = layout_atlas(2000, options);
    REQUIRE_FALSE(layout.has_value());
    INFO(layout.error().message);
    // 1000 cells of at least 4 + 4 + 1 = 9 texels: 32 x 32 cells.
    CHECK(layout.error().message.find("288x288") != std::string::npos);
    options.width = options.height = 288;
    CHECK(layout_atlas(2000, options).has_value());
    options.width = options.height = 287;
    CHECK_FALSE(layout_atlas(2000, options).has_value());
    options.guard_texels = 0;
    CHECK_FALSE(layout_atlas(10, options).has_value());
}

}  // namespace
}  // namespace nlbt
