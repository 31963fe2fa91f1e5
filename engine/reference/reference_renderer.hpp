// The Embree reference ray tracer: renders a SceneFrame as the GPU eye pass would, plus exact mirrors and refractors.
//
// It is the ground truth of the image tests, so it follows the GPU's rules rather than physics where they differ:
//  - camera rays through pixel centres, clipped to [znear, zfar] like rasterization (row 0 = top);
//  - back faces of single-sided, non-refractor materials are invisible (back-face culling), winding flipped for
//    mirrored draws; double-sided back faces shade with the negated normal (the eye pass's !gl_FrontFacing);
//  - shading is shaders/shared/shading.glsl compiled as C++, texture lookups follow the GPU's sampling rules;
//  - no shadows unless ReferenceOptions::shadows; no light through refractors unless ReferenceOptions::caustics.
// Beyond the eye pass: Mirror surfaces reflect and Refractor surfaces refract (Snell, total internal reflection,
// no Fresnel, untinted) about the interpolated normal, up to max_depth bounces; a path that needs more ends as
// ReferenceOptions::exceeded says (by default the surface it reached, shaded as a diffuse one of its base colour:
// the GPU renderer's fallback beyond its last tree level).
//
// Corner cases of interpolated normals, handled the same way every time: a bounce direction computed with the
// shading normal that ends up on the wrong side of the triangle's plane (a reflection going below the surface, a
// refraction staying above it) is recomputed with the geometric normal, which never has that problem.
// Refraction always assumes air outside the refractor: the ior is relative to air on both crossings.
#pragma once

#include <nlbt/scene.hpp>
#include "core/error.hpp"
#include "core/image.hpp"
#include "shared/caustics.glsl"
#include "shared/scene_data.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace nlbt::reference {

// How a path cut at max_depth ends: on the mirror or refractor it reached.
enum class ExceededShading {
    BaseColor,    // shaded as a diffuse surface of its base colour (the beam renderer's fallback)
    Placeholder,  // shared/shading.glsl's placeholder_color (the beam renderer's `placeholders` debug option)
    Black,
};

struct ReferenceOptions {
    int width = 0;
    int height = 0;
    int max_depth = 8;  // mirror/refractor bounces after the primary hit; a path needing more ends as `exceeded`
    // Shadow rays towards every light (or only the first directional one: the GPU renderer's shadow map,
    // BeamOptions::shadows). Every surface occludes, from either side, mirrors and refractors included (no light
    // through glass).
    bool shadows = false;
    bool shadows_first_directional_only = false;
    // Light through refractors (caustics and the shadows cast through them, the paper's Fig. 9c/d): photons of the
    // first directional light traced through one refractor (the Fresnel share if `fresnel`) onto the first surface
    // behind it and splatted into a caustic map (shared/caustics.glsl: caustic_map_side² texels over the
    // refractors seen along the light, caustic_slabs slabs, caustic_photons² photons a texel on a jittered grid),
    // which the diffuse shading gathers for that light. Needs `shadows`: the refractor then blocks the light's
    // straight path, so what lies behind it is lit by the photons alone. Photons meeting a mirror or a second
    // refractor behind the first are dropped (one interface deep).
    bool caustics = false;
    int caustic_map_side = 512;
    int caustic_slabs = 64;  // at most (fit_caustic_view)
    int caustic_photons = 2;
    // Radiance (rgb) and alpha of rays that hit nothing where the frame's environment is Black (as the eye pass
    // clears); with Environment::Sky they see shared/environment.glsl's sky, opaque.
    glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
    // Mirrors and refractors show shared/shading.glsl's placeholder_color instead of reflecting: what the eye
    // pass draws before the beam passes exist, for comparing against it.
    bool eye_pass_placeholders = false;
    ExceededShading exceeded = ExceededShading::BaseColor;
    // Refractors both reflect and refract, weighted by Schlick's Fresnel term (shared/shading.glsl's fresnel_schlick),
    // each branch traced on to max_depth; off, a refractor is a pure refractor (total internal reflection aside).
    bool fresnel = false;
    int threads = 0;  // rows are rendered on this many threads; 0: all hardware threads. Output does not depend on it.
};

// A ray. The hit must satisfy tnear <= t <= tfar, t in units of |direction| (which need not be 1).
struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};
    float tnear = 0.0f;
    float tfar = std::numeric_limits<float>::infinity();
};

// The nearest visible surface along a ray.
struct RayHit {
    int draw = -1;          // index into SceneFrame::draws
    uint32_t triangle = 0;  // triangle of that draw's primitive
    float t = 0.0f;
    float u = 0.0f, v = 0.0f;          // Embree's barycentrics: p = (1 - u - v) p0 + u p1 + v p2
    bool front_face = true;            // the ray sees the front (counter-clockwise after the draw's winding) side
    glm::vec3 position{0.0f};          // interpolated from the vertices with (u, v)
    glm::vec3 shading_normal{0.0f};    // normalized interpolated vertex normal, negated on back faces
    glm::vec3 geometric_normal{0.0f};  // unit normal of the triangle, on the side the ray comes from
    glm::vec2 texcoord{0.0f};
    SurfaceKind kind = SurfaceKind::Diffuse;
};

// One surface interaction of a traced path (for tests and debugging).
struct PathVertex {
    RayHit hit;
    glm::vec3 incoming{0.0f};  // unit direction of the ray that reached the hit
    glm::vec3 outgoing{0.0f};  // unit direction leaving a mirror or refractor; 0 where the path ends
    bool total_internal_reflection = false;
};

struct TraceResult {
    glm::vec3 color{0.0f};         // linear radiance
    bool hit = false;              // the first ray hit a surface
    int bounces = 0;               // specular bounces followed
    bool depth_exceeded = false;   // the path was cut at max_depth (ended as ReferenceOptions::exceeded says)
    uint64_t rays = 0;             // rays cast, shadow rays included
    std::vector<PathVertex> path;  // filled when asked for
};

// The photon reference's caustic map (ReferenceOptions::caustics).
struct CausticMap {
    glsl::CausticView view{};      // view.light.w == 0: no map (no directional light or no refractor)
    std::vector<uint32_t> values;  // fixed point (NLBT_CAUSTIC_SCALE), shared/caustics.glsl's layout
    uint64_t photons = 0;          // traced
    uint64_t refracted = 0;        // of those, through a refractor
    uint64_t landed = 0;           // of those, splatted on a surface behind it inside the map
    double splatted = 0.0;         // the photons' power summed (units of e)
    double seconds = 0.0;
};
// The gathered power at p (shared/caustics.glsl's kernel): E × this × |n · l| is the irradiance there.
float caustic_gather(const CausticMap& map, glm::vec3 p);

struct RenderStats {
    uint64_t rays = 0;     // all rays cast
    double seconds = 0.0;  // wall time of tracing (scene build excluded)
};

// The Embree scene of one frame: built once in create(), then traced from any number of threads.
// The Scene passed to create() must outlive the tracer (materials and images are read from it).
class ReferenceTracer {
public:
    // Checks the frame against the scene (indices, attribute counts, finite positions, camera, light count)
    // and the options; every problem comes back as an InvalidInput error naming the draw, material, ....
    static Result<std::unique_ptr<ReferenceTracer>> create(const Scene& scene, const SceneFrame& frame,
                                                           const ReferenceOptions& options);
    ~ReferenceTracer();
    ReferenceTracer(const ReferenceTracer&) = delete;
    ReferenceTracer& operator=(const ReferenceTracer&) = delete;

    // The camera ray through the centre of pixel (x, y), row 0 at the top, limited to [znear, zfar].
    Ray camera_ray(int x, int y) const;
    // Nearest visible surface (back-face culling applied), or nothing.
    std::optional<RayHit> intersect(const Ray& ray) const;
    // Radiance along a ray with all the rules above; depth 0 is a primary ray.
    TraceResult trace(const Ray& ray, bool record_path = false) const;
    // The whole picture: linear RGBA, row 0 = top.
    ImageF render(RenderStats* stats = nullptr) const;
    // The caustic map traced at create() (ReferenceOptions::caustics; empty otherwise).
    const CausticMap& caustic_map() const;

private:
    // trace() from a ray at `depth` bounces, skipping one triangle (the surface the ray leaves).
    TraceResult trace_from(const Ray& ray, int depth, unsigned skip_geometry, unsigned skip_triangle,
                           bool record_path) const;
    struct Impl;
    explicit ReferenceTracer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// render() of a tracer built for this frame.
Result<ImageF> render_reference(const Scene& scene, const SceneFrame& frame, const ReferenceOptions& options,
                                RenderStats* stats = nullptr);

// Level 0 of a base colour texture sampled like the GPU: texel centres at (i + 0.5) / size, the sampler's wrap
// modes, nearest or bilinear by its mag filter, sRGB texels decoded to linear before filtering. Linear RGBA.
glm::vec4 sample_base_color(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv);

}  // namespace nlbt::reference
