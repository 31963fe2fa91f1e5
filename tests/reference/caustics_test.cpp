// The photon reference of caustics and of shadows cast through a refractor (ReferenceOptions::caustics): known answers
// for flat water, where Snell's law says where the light lands and energy is conserved.
#include "test_scenes.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace nlbt;
using namespace nlbt::test;
using reference::ReferenceTracer;

namespace {

// The gathered power averaged over a square of side 0.4 around (x, y, z) (the photons' own noise averaged out).
float mean_gather(const reference::CausticMap& map, glm::vec3 at) {
    double sum = 0.0;
    int n = 0;
    for (float dx = -0.2f; dx <= 0.2f; dx += 0.01f)
        for (float dz = -0.2f; dz <= 0.2f; dz += 0.01f, ++n)
            sum += reference::caustic_gather(map, at + glm::vec3(dx, 0, dz));
    return float(sum / n);
}

std::unique_ptr<ReferenceTracer> photons(const TestScene& s, bool fresnel) {
    reference::ReferenceOptions o = options(64, 64);
    o.shadows = true;
    o.caustics = true;
    o.fresnel = fresnel;
    o.caustic_map_side = 256;
    o.caustic_photons = 4;
    auto tracer = ReferenceTracer::create(s.scene, s.frame, o);
    REQUIRE_MESSAGE(tracer.has_value(), (tracer ? "" : tracer.error().message));
    return std::move(tracer.value());
}

}  // namespace

TEST_CASE("photon reference: light through flat water reaches the bed with the transmitted share, energy conserved") {
    for (bool fresnel : {false, true}) {
        CAPTURE(fresnel);
        const TestScene pond = flat_pond({0, -1, 0}, false);
        const auto tracer = photons(pond, fresnel);
        const reference::CausticMap& map = tracer->caustic_map();
        REQUIRE(map.view.light.w == 1.0f);
        // Straight down: no bending, T = 1 - F(0) = 1 - ((1.33 - 1) / 2.33)^2 with Fresnel.
        const float t = fresnel ? 1.0f - std::pow(0.33f / 2.33f, 2.0f) : 1.0f;
        for (glm::vec2 at : {glm::vec2(0, 0), glm::vec2(1.5f, -1.2f), glm::vec2(-1.6f, 1.6f)})
            CHECK(mean_gather(map, {at.x, -1.0f, at.y}) == doctest::Approx(t).epsilon(0.01));
        CHECK(reference::caustic_gather(map, {2.4f, -1.0f, 0.0f}) == doctest::Approx(0.0f).scale(1.0).epsilon(1e-4));
        // Every photon through the water lands on the bed, with its share.
        CHECK(map.landed == map.refracted);
        const double water_texels = 16.0 / double(map.view.params.w);
        CHECK(map.splatted == doctest::Approx(water_texels * t).epsilon(0.01));
        double stored = 0.0;
        for (uint32_t v : map.values) stored += double(v) / double(NLBT_CAUSTIC_SCALE);
        CHECK(stored == doctest::Approx(map.splatted).epsilon(1e-3));
        // Without Fresnel the bed under the water is lit as the bed beside it (photons = the direct light), up to the
        // photons' noise: a 6 x 6 block of pixels on either side.
        if (!fresnel) {
            const ImageF image = tracer->render();
            // The camera 7 above the bed sees x = +-4.8 at the image's sides: the centre is under the water, x = 3
            // beside it.
            float under = 0.0f, beside = 0.0f;
            for (int y = 29; y < 35; ++y)
                for (int x = 0; x < 6; ++x) {
                    under += image.pixel(29 + x, y)[0] / 36.0f;
                    beside += image.pixel(50 + x, y)[0] / 36.0f;
                }
            CAPTURE(under);
            CAPTURE(beside);
            CHECK(under == doctest::Approx(beside).epsilon(0.02));
        }
    }
}

TEST_CASE("photon reference: a slanted light lands where Snell's law says, and an occluder's shadow bends with it") {
    // The light 30° from the vertical, travelling towards +x: refracted to asin(sin 30° / 1.33) = 22.1°.
    const float theta = 30.0f * 3.14159265f / 180.0f, refracted = std::asin(std::sin(theta) / 1.33f);
    const glm::vec3 light(std::sin(theta), -std::cos(theta), 0.0f);
    const TestScene pond = flat_pond(light, true);
    const auto tracer = photons(pond, false);
    const reference::CausticMap& map = tracer->caustic_map();
    // Photons the occluder stops never reach the water; all others land on the bed, inside the map.
    CHECK(map.landed == map.refracted);
    CHECK(map.refracted < map.photons);
    // The lit patch on the bed starts tan(22.1°) past the water's edge at x = -2.
    const float edge = -2.0f + std::tan(refracted);
    CHECK(reference::caustic_gather(map, {edge - 0.05f, -1.0f, 1.0f}) < 0.02f);
    CHECK(mean_gather(map, {edge + 0.25f, -1.0f, 1.0f}) == doctest::Approx(1.0f).epsilon(0.02));
    // The occluder's shadow on the bed: through the water it falls tan 30° + tan 22.1° past the occluder's centre
    // (0.98), where a straight shadow would fall at 2 tan 30° (1.15).
    double sum = 0.0, weight = 0.0;
    for (float x = -0.5f; x <= 2.2f; x += 0.01f)
        for (float z = -0.6f; z <= 0.6f; z += 0.01f) {
            const float dark = reference::caustic_gather(map, {x, -1.0f, z}) < 0.5f ? 1.0f : 0.0f;
            sum += double(dark * x);
            weight += double(dark);
        }
    REQUIRE(weight > 0.0);
    const double centre = sum / weight, expected = std::tan(theta) + std::tan(refracted);
    MESSAGE("shadow centre x = " << centre << " (Snell: " << expected << ", straight: " << 2.0 * std::tan(theta)
                                 << ")");
    CHECK(centre == doctest::Approx(expected).epsilon(0.02));
}

TEST_CASE("photon reference: caustics need shadows, and a map that cannot work is refused") {
    const TestScene pond = flat_pond({0, -1, 0}, false);
    reference::ReferenceOptions o = options(16, 16);
    o.caustics = true;
    auto r = ReferenceTracer::create(pond.scene, pond.frame, o);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("caustics need shadows") != std::string::npos);
    o.shadows = true;
    o.caustic_map_side = 8;
    r = ReferenceTracer::create(pond.scene, pond.frame, o);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().message.find("caustic map 8 texels") != std::string::npos);
}
