// Internals of ReferenceTracer shared by its source files: the Embree scene of one frame and its geometry records.
#pragma once

#include "reference/reference_renderer.hpp"

#include <embree3/rtcore.h>

#include <string>
#include <vector>

namespace nlbt::reference {

// One draw item in world space, as Embree geometry `geom_id` (geometries are attached with their record's index).
struct GeometryRecord {
    int draw = -1;
    const Material* material = nullptr;
    SurfaceKind kind = SurfaceKind::Diffuse;
    bool cull_back_faces = true;       // single-sided and not a refractor
    bool mirrored = false;             // det(world) < 0: the front side is the clockwise one in world space
    std::vector<glm::vec3> positions;  // world space; one extra element, since Embree reads vertices 16 bytes wide
    // normal_matrix × object normal, left unnormalized: the eye pass interpolates these and normalizes per pixel.
    std::vector<glm::vec3> normals;
    const std::vector<glm::vec2>* texcoords = nullptr;  // empty when the primitive has none (uv = 0)
    const std::vector<uint32_t>* indices = nullptr;
    const SceneImage* image = nullptr;  // base colour texture, or null
    const SceneTexture* texture = nullptr;
    // A mirror's normal map (bump-mapped reflection), or null; world tangents per vertex (scene/normal_map.hpp).
    const SceneImage* normal_image = nullptr;
    const SceneTexture* normal_texture = nullptr;
    float normal_scale = 1.0f;
    std::vector<glm::vec4> tangents;

    // Unit normal of the front side of a triangle.
    glm::vec3 front_normal(uint32_t triangle) const;
};

// An intersect context that also carries the triangle a secondary ray leaves, so that it never hits it again.
// Embree hands the context to the filter functions; it must stay the first member (standard layout).
struct TraceContext {
    RTCIntersectContext rtc;
    unsigned skip_geometry = RTC_INVALID_GEOMETRY_ID;
    unsigned skip_triangle = RTC_INVALID_GEOMETRY_ID;
};

struct ReferenceTracer::Impl {
    const Scene* scene = nullptr;
    ReferenceOptions options;
    CameraView camera;
    glm::mat4 inverse_projection{1.0f};  // of camera.projection at the image's aspect: camera rays unproject through it
    Environment environment = Environment::Black;  // the frame's: what rays that hit nothing see
    std::vector<WorldLight> world_lights;
    int first_directional = -1;  // index into world_lights, -1: none
    std::vector<glsl::ShadingLight> lights;
    std::vector<GeometryRecord> geometries;  // index = Embree geometry id
    std::vector<unsigned> geometry_of_draw;  // RTC_INVALID_GEOMETRY_ID for draws without triangles
    float epsilon = 1e-5f;  // start distance of secondary and shadow rays, relative to the scene's size

    RTCDevice device = nullptr;
    RTCScene rtc_scene = nullptr;
    std::string device_error;  // the last message of Embree's error callback

    CausticMap caustics;  // ReferenceOptions::caustics

    ~Impl();
    // Traces the caustic map's photons (after build).
    void trace_caustics(const SceneFrame& frame);
    // Fills `geometries` from the frame (already validated) and commits the Embree scene.
    Status build(const SceneFrame& frame);
    // Nearest accepted hit; skip names the triangle a secondary ray starts on (or none).
    std::optional<RayHit> intersect(const Ray& ray, unsigned skip_geometry, unsigned skip_triangle) const;
    // Whether anything at all (both sides of every surface) lies on the ray.
    bool occluded(const Ray& ray, unsigned skip_geometry, unsigned skip_triangle) const;
};

// One perfect specular bounce off a hit (reference_tracer.cpp): about the shading normal, or the geometric one where
// the shading normal's would leave on the wrong side.
struct Bounce {
    glm::vec3 direction{0.0f};
    bool total_internal_reflection = false;
    bool valid = false;  // on the side of the surface's plane where it belongs
};
Bounce specular_bounce(const RayHit& hit, glm::vec3 d, float ior);

// Checks everything create() promises to check; the frame may then be used without further checks.
Status validate_frame(const Scene& scene, const SceneFrame& frame, const ReferenceOptions& options);

}  // namespace nlbt::reference
