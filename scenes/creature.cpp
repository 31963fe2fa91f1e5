// The walking creature and the butterflies: swept tubes and flapping wing grids, posed per frame.
#include "scenes/creature.hpp"

#include <algorithm>
#include <cmath>

namespace nlbt::samples {
namespace {

constexpr float kPi = 3.14159265f;

glm::vec3 quadratic_through(glm::vec3 a, glm::vec3 mid, glm::vec3 b, float s) {
    // The quadratic Bézier from a to b that passes through mid at s = 1/2.
    const glm::vec3 control = 2.0f * mid - 0.5f * (a + b);
    const float u = 1.0f - s;
    return u * u * a + 2.0f * u * s * control + s * s * b;
}

float smooth_bump(float s, float centre, float width) {
    const float d = (s - centre) / width;
    return std::exp(-d * d);
}

}  // namespace

Tube append_tube(Primitive& mesh, int rings, int segments, glm::vec3 reference) {
    Tube tube;
    tube.first_vertex = uint32_t(mesh.positions.size());
    tube.rings = std::max(rings, 2);
    tube.segments = std::max(segments, 3);
    tube.reference = reference;
    const uint32_t n = uint32_t(tube.rings * tube.segments + 2);
    mesh.positions.resize(mesh.positions.size() + n, glm::vec3(0.0f));
    mesh.normals.resize(mesh.normals.size() + n, glm::vec3(0.0f, 1.0f, 0.0f));
    const auto at = [&](int i, int j) { return tube.first_vertex + uint32_t(i * tube.segments + (j % tube.segments)); };
    for (int i = 0; i + 1 < tube.rings; ++i)
        for (int j = 0; j < tube.segments; ++j)
            // Around, then along: faces along (around x along), outward (see pose_tube's frame).
            mesh.indices.insert(mesh.indices.end(),
                                {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    const uint32_t start_pole = tube.first_vertex + uint32_t(tube.rings * tube.segments), end_pole = start_pole + 1;
    for (int j = 0; j < tube.segments; ++j) {
        mesh.indices.insert(mesh.indices.end(), {start_pole, at(0, j + 1), at(0, j)});
        mesh.indices.insert(mesh.indices.end(), {end_pole, at(tube.rings - 1, j), at(tube.rings - 1, j + 1)});
    }
    return tube;
}

void pose_tube(Primitive& mesh, const Tube& tube, const std::function<glm::vec3(float)>& spine,
               const std::function<float(float)>& radius) {
    const float ds = 1.0f / float(tube.rings - 1);
    for (int i = 0; i < tube.rings; ++i) {
        const float s = float(i) * ds;
        const glm::vec3 c = spine(s);
        const float h = 0.5f * ds;
        const glm::vec3 d = spine(std::min(1.0f, s + h)) - spine(std::max(0.0f, s - h));
        const glm::vec3 tangent = glm::normalize(d);
        glm::vec3 n = tube.reference - glm::dot(tube.reference, tangent) * tangent;
        n = glm::length(n) > 1e-6f ? glm::normalize(n)
                                   : glm::normalize(glm::cross(tangent, glm::vec3(0.3f, 0.1f, 0.9f)));
        const glm::vec3 b = glm::cross(tangent, n);
        const float r = radius(s);
        // The surface leans against the spine where the radius changes: dr/ds over the spine's speed.
        const float slope = (radius(std::min(1.0f, s + h)) - radius(std::max(0.0f, s - h))) / glm::length(d);
        for (int j = 0; j < tube.segments; ++j) {
            const float a = 2.0f * kPi * float(j) / float(tube.segments);
            const glm::vec3 radial = std::cos(a) * n + std::sin(a) * b;
            const size_t v = tube.first_vertex + size_t(i * tube.segments + j);
            mesh.positions[v] = c + r * radial;
            mesh.normals[v] = glm::normalize(radial - slope * tangent);
        }
    }
    // Rounded caps: the poles stand out from the end rings by half their radius.
    const size_t poles = tube.first_vertex + size_t(tube.rings * tube.segments);
    const glm::vec3 t0 = glm::normalize(spine(ds) - spine(0.0f)), t1 = glm::normalize(spine(1.0f) - spine(1.0f - ds));
    mesh.positions[poles] = spine(0.0f) - 0.5f * radius(0.0f) * t0;
    mesh.normals[poles] = -t0;
    mesh.positions[poles + 1] = spine(1.0f) + 0.5f * radius(1.0f) * t1;
    mesh.normals[poles + 1] = t1;
}

Primitive make_creature(float detail, CreatureRig& rig) {
    Primitive mesh;
    const auto count = [&](float base) { return std::max(3, int(std::lround(base * detail))); };
    rig.body = append_tube(mesh, count(24), count(20), {0, 1, 0});
    rig.neck = append_tube(mesh, count(14), count(14), {0, 0, 1});
    rig.tail = append_tube(mesh, count(8), count(6), {0, 1, 0});
    for (Tube& leg : rig.legs) leg = append_tube(mesh, count(14), count(8), {1, 0, 0});
    pose_creature(mesh, rig, 0.0f);
    return mesh;
}

void pose_creature(Primitive& mesh, const CreatureRig& rig, float t) {
    const float stride = 2.0f * kPi * 1.1f * t;  // gait cycles of 1.1 Hz
    const float bob = 0.06f * std::sin(2.0f * stride), flex = 0.08f * std::sin(stride);
    const float length = 3.0f, girth = 0.42f, back = 1.95f + bob;
    const auto body_spine = [&](float s) {
        const float x = (s - 0.5f) * length;
        return glm::vec3(x, back + 0.12f * std::sin(kPi * s), flex * std::sin(kPi * s));
    };
    pose_tube(mesh, rig.body, body_spine, [&](float s) {
        return girth * (0.35f + 0.65f * std::sqrt(std::max(0.0f, std::sin(kPi * (0.08f + 0.86f * s))))) *
               (0.9f + 0.15f * s);
    });
    const glm::vec3 chest = body_spine(0.92f), nod(0.0f, 0.1f * std::sin(2.0f * stride + 0.6f), 0.0f);
    const glm::vec3 poll = chest + glm::vec3(0.55f, 1.0f, 0.0f) + nod,
                    muzzle = poll + glm::vec3(0.7f, -0.35f, 0.0f) + nod;
    pose_tube(
        mesh, rig.neck, [&](float s) { return quadratic_through(chest, poll, muzzle, s); },
        [&](float s) { return 0.26f * (1.0f - 0.5f * s) + 0.1f * smooth_bump(s, 0.62f, 0.12f); });
    const glm::vec3 rump = body_spine(0.02f);
    const float swish = 0.35f * std::sin(1.5f * stride);
    pose_tube(
        mesh, rig.tail,
        [&](float s) {
            return quadratic_through(rump, rump + glm::vec3(-0.4f, -0.3f, 0.5f * swish),
                                     rump + glm::vec3(-0.55f, -1.1f, swish), s);
        },
        [](float s) { return 0.09f * (1.0f - 0.6f * s); });
    // Lateral-sequence walk: left hind, left fore, right hind, right fore a quarter cycle apart.
    const float phases[4] = {0.25f, 0.75f, 0.0f, 0.5f};
    for (int leg = 0; leg < 4; ++leg) {
        const bool fore = leg < 2;
        const float side = (leg % 2 == 0) ? 1.0f : -1.0f;
        const float p = stride + 2.0f * kPi * phases[leg];
        const glm::vec3 hip = body_spine(fore ? 0.82f : 0.18f) + glm::vec3(0.0f, -0.1f, 0.22f * side);
        const float swing = 0.42f * std::sin(p), knee_bend = 0.7f * std::max(0.0f, std::sin(p + 0.5f * kPi));
        const float upper = 0.95f, lower = 0.98f;
        const glm::vec3 knee = hip + upper * glm::vec3(std::sin(swing), -std::cos(swing), 0.0f);
        const float shin = swing + (fore ? -knee_bend : knee_bend);
        const glm::vec3 hoof = knee + lower * glm::vec3(std::sin(shin), -std::cos(shin), 0.0f);
        pose_tube(
            mesh, rig.legs[leg], [&](float s) { return quadratic_through(hip, knee, hoof, s); },
            [&](float s) { return 0.14f * (1.0f - 0.45f * s) + 0.03f * smooth_bump(s, 0.5f, 0.08f); });
    }
    mesh.bounds = Aabb{};
    for (const glm::vec3& p : mesh.positions) mesh.bounds.extend(p);
}

Primitive make_butterfly(int detail, ButterflyRig& rig) {
    Primitive mesh;
    const int d = std::max(detail, 1);
    rig.body = append_tube(mesh, 2 + 2 * d, 3 + 2 * d, {0, 1, 0});
    rig.wing_span = 2 + 3 * d;
    rig.wing_chord = 2 + 2 * d;
    rig.wing_first_vertex = uint32_t(mesh.positions.size());
    const int columns = rig.wing_chord + 1, per_wing = (rig.wing_span + 1) * columns;
    mesh.positions.resize(mesh.positions.size() + size_t(2 * per_wing), glm::vec3(0.0f));
    mesh.normals.resize(mesh.positions.size(), glm::vec3(0.0f, 1.0f, 0.0f));
    for (int w = 0; w < 2; ++w) {
        const uint32_t base = rig.wing_first_vertex + uint32_t(w * per_wing);
        for (int i = 0; i < rig.wing_span; ++i)
            for (int j = 0; j < rig.wing_chord; ++j) {
                const uint32_t a = base + uint32_t(i * columns + j), b = a + 1, c = a + uint32_t(columns) + 1,
                               e = a + uint32_t(columns);
                // Mirror images need opposite winding to face up alike.
                if (w == 0)
                    mesh.indices.insert(mesh.indices.end(), {a, c, b, a, e, c});
                else
                    mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, e});
            }
    }
    pose_butterfly(mesh, rig, 0.0f);
    return mesh;
}

void pose_butterfly(Primitive& mesh, const ButterflyRig& rig, float t) {
    const float beat = 2.0f * kPi * rig.rate * t + rig.phase;
    const float flap = 0.15f + 0.95f * std::sin(beat), breathe = 1.0f + 0.06f * std::sin(beat + 1.0f);
    pose_tube(
        mesh, rig.body, [](float s) { return glm::vec3(0.16f - 0.32f * s, 0.0f, 0.0f); },
        [&](float s) { return breathe * (0.025f + 0.015f * std::sin(kPi * s)); });
    const int columns = rig.wing_chord + 1, per_wing = (rig.wing_span + 1) * columns;
    for (int w = 0; w < 2; ++w) {
        const float side = w == 0 ? 1.0f : -1.0f;
        for (int i = 0; i <= rig.wing_span; ++i) {
            const float s = float(i) / float(rig.wing_span);
            // The wing bends along its span: the tip lags the root's angle.
            const float angle = flap * (0.75f + 0.25f * s) - 0.2f * s * std::cos(beat);
            const float reach = 0.3f * s;
            const glm::vec3 spar(0.0f, reach * std::sin(angle), side * (0.02f + reach * std::cos(angle)));
            // Fore and hind lobes: the chord is widest two thirds out.
            const float chord = 0.07f + 0.13f * std::sin(kPi * std::min(1.0f, 0.15f + 0.9f * s));
            for (int j = 0; j <= rig.wing_chord; ++j) {
                const float c = float(j) / float(rig.wing_chord) * 2.0f - 1.0f;
                mesh.positions[rig.wing_first_vertex + size_t(w * per_wing + i * columns + j)] =
                    spar + glm::vec3(0.03f + c * chord - 0.05f * s * c * c, 0.0f, 0.0f);
            }
        }
    }
    // Wing normals from the grid itself (area-weighted face normals), recomputed with the pose.
    const size_t wing_vertices = size_t(2 * per_wing);
    for (size_t v = 0; v < wing_vertices; ++v) mesh.normals[rig.wing_first_vertex + v] = glm::vec3(0.0f);
    const size_t wing_indices = size_t(2 * rig.wing_span * rig.wing_chord * 6);
    for (size_t k = mesh.indices.size() - wing_indices; k < mesh.indices.size(); k += 3) {
        const uint32_t a = mesh.indices[k], b = mesh.indices[k + 1], c = mesh.indices[k + 2];
        const glm::vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        mesh.normals[a] += n;
        mesh.normals[b] += n;
        mesh.normals[c] += n;
    }
    for (size_t v = 0; v < wing_vertices; ++v) {
        glm::vec3& n = mesh.normals[rig.wing_first_vertex + v];
        n = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f);
    }
    mesh.bounds = Aabb{};
    for (const glm::vec3& p : mesh.positions) mesh.bounds.extend(p);
}

Primitive make_water(const WaterRig& rig) {
    Primitive p;
    const int n = rig.cells;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float u = float(i) / float(n), v = float(j) / float(n);
            p.positions.push_back({-rig.half + 2.0f * rig.half * u, 0.0f, -rig.half + 2.0f * rig.half * v});
            p.normals.push_back({0.0f, 1.0f, 0.0f});
            p.texcoords.push_back({u, v});
        }
    const auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    // Counter-clockwise seen from above (+y): x then -z; the base grid the same over every base_every-th line.
    const auto quad = [&](std::vector<uint32_t>& out, int i, int j, int step) {
        out.insert(out.end(), {at(i, j + step), at(i + step, j + step), at(i + step, j), at(i, j + step),
                               at(i + step, j), at(i, j)});
    };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) quad(p.indices, i, j, 1);
    const int step = std::max(1, rig.base_every);
    for (int j = 0; j + step <= n; j += step)
        for (int i = 0; i + step <= n; i += step) quad(p.bt_indices, i, j, step);
    pose_water(p, rig, 0.0f);
    return p;
}

float water_height(const WaterRig& rig, float x, float z, float t) {
    float h = 0.0f;
    for (const WaterWave& w : rig.waves) {
        const float k = 2.0f * kPi / w.wavelength;
        h += w.amplitude * std::sin(k * (w.direction.x * x + w.direction.y * z - w.speed * t) + w.phase);
    }
    return h;
}

void pose_water(Primitive& mesh, const WaterRig& rig, float t) {
    mesh.bounds = Aabb{};
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        glm::vec3& p = mesh.positions[v];
        float dx = 0.0f, dz = 0.0f;  // the height's gradient
        p.y = 0.0f;
        for (const WaterWave& w : rig.waves) {
            const float k = 2.0f * kPi / w.wavelength;
            const float arg = k * (w.direction.x * p.x + w.direction.y * p.z - w.speed * t) + w.phase;
            p.y += w.amplitude * std::sin(arg);
            const float slope = w.amplitude * k * std::cos(arg);
            dx += slope * w.direction.x;
            dz += slope * w.direction.y;
        }
        mesh.normals[v] = glm::normalize(glm::vec3(-dx, 1.0f, -dz));
        mesh.bounds.extend(p);
    }
}

Primitive make_fish(int detail, float length, FishRig& rig) {
    Primitive mesh;
    rig.length = length;
    rig.body = append_tube(mesh, 10 * std::max(1, detail), 8 * std::max(1, detail), {0, 1, 0});
    pose_fish(mesh, rig, 0.0f);
    return mesh;
}

void pose_fish(Primitive& mesh, const FishRig& rig, float t) {
    // s = 0 at the tail, 1 at the head: the wag grows towards the tail and travels back along the body.
    const float beat = 2.0f * kPi * rig.rate * t + rig.phase;
    const float L = rig.length;
    pose_tube(
        mesh, rig.body,
        [&](float s) {
            const float tail = (1.0f - s) * (1.0f - s);
            return glm::vec3((s - 0.5f) * L, 0.0f, 0.12f * L * tail * std::sin(beat + 3.0f * s));
        },
        [&](float s) {
            // A spindle, fullest a third from the head, with a flared tail fin at the end.
            const float body = 0.16f * L * std::pow(std::max(0.0f, std::sin(kPi * (0.1f + 0.88f * s))), 0.7f);
            const float fin = 0.09f * L * std::max(0.0f, 1.0f - s / 0.12f);
            return std::max(body, fin) + 0.01f * L;
        });
    mesh.bounds = Aabb{};
    for (const glm::vec3& p : mesh.positions) mesh.bounds.extend(p);
}

}  // namespace nlbt::samples
