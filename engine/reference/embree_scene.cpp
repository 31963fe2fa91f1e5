// The Embree side of the reference tracer: world-space triangle geometries per draw, back-face culling, queries.
#include "reference/tracer_impl.hpp"

#include "scene/normal_map.hpp"

#include <cmath>

namespace nlbt::reference {
namespace {

void record_device_error(void* user, RTCError code, const char* message) {
    *static_cast<std::string*>(user) =
        "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "(no message)");
}

bool skipped(const TraceContext* context, unsigned geometry, unsigned triangle) {
    return geometry == context->skip_geometry && triangle == context->skip_triangle;
}

// Rejects hits on the triangle a secondary ray starts from and, where the material is single-sided, hits on
// back faces: rasterization culls those, so the ray goes on to whatever lies behind.
void intersect_filter(const RTCFilterFunctionNArguments* args) {
    const auto* record = static_cast<const GeometryRecord*>(args->geometryUserPtr);
    const auto* context = reinterpret_cast<const TraceContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned geometry = RTCHitN_geomID(args->hit, args->N, i);
        const unsigned triangle = RTCHitN_primID(args->hit, args->N, i);
        if (skipped(context, geometry, triangle)) {
            args->valid[i] = 0;
            continue;
        }
        if (!record->cull_back_faces) continue;
        const glm::vec3 direction(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                                  RTCRayN_dir_z(args->ray, args->N, i));
        // Edge-on counts as a back face: the rasterizer draws no pixel of a zero-area triangle either.
        if (!(glm::dot(record->front_normal(triangle), direction) < 0.0f)) args->valid[i] = 0;
    }
}

// Shadow rays: every surface occludes, from either side; only the starting triangle is ignored.
void occluded_filter(const RTCFilterFunctionNArguments* args) {
    const auto* context = reinterpret_cast<const TraceContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        if (skipped(context, RTCHitN_geomID(args->hit, args->N, i), RTCHitN_primID(args->hit, args->N, i)))
            args->valid[i] = 0;
    }
}

RTCRay make_ray(const Ray& ray) {
    RTCRay r{};
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.tnear = ray.tnear;
    r.tfar = ray.tfar;
    r.mask = 0xffffffffu;
    r.flags = 0;
    r.time = 0.0f;
    return r;
}

}  // namespace

glm::vec3 GeometryRecord::front_normal(uint32_t triangle) const {
    const uint32_t* t = &(*indices)[size_t(triangle) * 3];
    const glm::vec3 n = glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
    const float length = glm::length(n);
    if (!(length > 0.0f)) return glm::vec3(0.0f);
    return (mirrored ? -n : n) / length;
}

ReferenceTracer::Impl::~Impl() {
    if (rtc_scene) rtcReleaseScene(rtc_scene);
    if (device) rtcReleaseDevice(device);
}

Status ReferenceTracer::Impl::build(const SceneFrame& frame) {
    device = rtcNewDevice("verbose=0");
    if (!device)
        return Error::runtime("reference: cannot create the Embree device (error " +
                              std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(device, record_device_error, &device_error);

    // Records first, all of them: Embree keeps pointers to their vertex arrays and to the records themselves.
    geometries.reserve(frame.draws.size());
    geometry_of_draw.assign(frame.draws.size(), RTC_INVALID_GEOMETRY_ID);
    float extent = 1.0f;
    for (size_t d = 0; d < frame.draws.size(); ++d) {
        const DrawItem& item = frame.draws[d];
        const Primitive& prim = scene->meshes[size_t(item.mesh)].primitives[size_t(item.primitive)];
        if (prim.triangle_count() == 0) continue;
        geometry_of_draw[d] = unsigned(geometries.size());
        GeometryRecord g;
        g.draw = int(d);
        g.material = &scene->material(prim.material);
        g.kind = g.material->kind();
        g.cull_back_faces = !g.material->double_sided && g.kind != SurfaceKind::Refractor;
        g.mirrored = item.mirrored;
        g.positions.reserve(prim.positions.size() + 1);
        for (const glm::vec3& p : prim.positions) {
            g.positions.push_back(glm::vec3(item.world * glm::vec4(p, 1.0f)));
            extent =
                std::max(extent, glm::max(std::abs(g.positions.back().x),
                                          glm::max(std::abs(g.positions.back().y), std::abs(g.positions.back().z))));
        }
        g.positions.push_back(glm::vec3(0.0f));
        g.normals.reserve(prim.normals.size());
        for (const glm::vec3& n : prim.normals) g.normals.push_back(item.normal_matrix * n);
        g.texcoords = &prim.texcoords;
        g.indices = &prim.indices;
        if (g.material->base_color_texture >= 0) {
            g.texture = &scene->textures[size_t(g.material->base_color_texture)];
            g.image = &scene->images[size_t(g.texture->image)];
        }
        // Bump-mapped mirrors reflect about the normal map's normals, in the frame the beam tracer uses.
        if (g.kind == SurfaceKind::Mirror && g.material->normal_texture >= 0 && !prim.texcoords.empty()) {
            g.normal_texture = &scene->textures[size_t(g.material->normal_texture)];
            g.normal_image = &scene->images[size_t(g.normal_texture->image)];
            g.normal_scale = g.material->normal_scale;
            for (const glm::vec4& t : primitive_tangents(prim))
                g.tangents.push_back(world_tangent(item.world, item.mirrored, t));
        }
        geometries.push_back(std::move(g));
    }
    epsilon = 1e-5f * extent;

    rtc_scene = rtcNewScene(device);
    // Robust mode makes the hit test watertight: no ray slips between two triangles sharing an edge.
    rtcSetSceneFlags(rtc_scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rtc_scene, RTC_BUILD_QUALITY_HIGH);
    for (size_t i = 0; i < geometries.size(); ++i) {
        GeometryRecord& g = geometries[i];
        RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.positions.data(), 0,
                                   sizeof(glm::vec3), g.positions.size() - 1);
        // Embree only reads the index buffer; it takes a non-const pointer for all buffer kinds.
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                   const_cast<uint32_t*>(g.indices->data()), 0, 3 * sizeof(uint32_t),
                                   g.indices->size() / 3);
        rtcSetGeometryUserData(geometry, &g);
        rtcSetGeometryIntersectFilterFunction(geometry, intersect_filter);
        rtcSetGeometryOccludedFilterFunction(geometry, occluded_filter);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(rtc_scene, geometry, unsigned(i));
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(rtc_scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE || !device_error.empty())
        return Error::runtime("reference: building the Embree scene failed: " + device_error);
    return ok();
}

std::optional<RayHit> ReferenceTracer::Impl::intersect(const Ray& ray, unsigned skip_geometry,
                                                       unsigned skip_triangle) const {
    TraceContext context;
    rtcInitIntersectContext(&context.rtc);
    context.skip_geometry = skip_geometry;
    context.skip_triangle = skip_triangle;
    RTCRayHit rh{};
    rh.ray = make_ray(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtc_scene, &context.rtc, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

    const GeometryRecord& g = geometries[rh.hit.geomID];
    const uint32_t* t = &(*g.indices)[size_t(rh.hit.primID) * 3];
    RayHit hit;
    hit.draw = g.draw;
    hit.triangle = rh.hit.primID;
    hit.t = rh.ray.tfar;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
    hit.kind = g.kind;
    const float w = 1.0f - hit.u - hit.v;
    hit.position = w * g.positions[t[0]] + hit.u * g.positions[t[1]] + hit.v * g.positions[t[2]];
    const glm::vec3 front = g.front_normal(hit.triangle);
    hit.front_face = glm::dot(front, ray.direction) < 0.0f;
    hit.geometric_normal = hit.front_face ? front : -front;
    const glm::vec3 n = w * g.normals[t[0]] + hit.u * g.normals[t[1]] + hit.v * g.normals[t[2]];
    const float length = glm::length(n);
    // A zero interpolated normal would be NaN on the GPU; the flat normal is the sensible stand-in.
    glm::vec3 shading = length > 0.0f ? n / length : front;
    if (!g.texcoords->empty()) {
        const auto& uv = *g.texcoords;
        hit.texcoord = w * uv[t[0]] + hit.u * uv[t[1]] + hit.v * uv[t[2]];
    }
    if (g.normal_image && !g.tangents.empty() && length > 0.0f) {
        // The frame of the unflipped normal: a reflection about n' and about -n' is the same one.
        const glm::vec4 tangent = w * g.tangents[t[0]] + hit.u * g.tangents[t[1]] + hit.v * g.tangents[t[2]];
        const float handed = g.tangents[t[0]].w;  // one handedness per triangle: its first corner's
        shading = perturb_normal(shading, glm::vec4(glm::vec3(tangent), handed),
                                 sample_normal_map(*g.normal_image, *g.normal_texture, hit.texcoord, g.normal_scale));
    }
    hit.shading_normal = hit.front_face ? shading : -shading;
    return hit;
}

bool ReferenceTracer::Impl::occluded(const Ray& ray, unsigned skip_geometry, unsigned skip_triangle) const {
    TraceContext context;
    rtcInitIntersectContext(&context.rtc);
    context.skip_geometry = skip_geometry;
    context.skip_triangle = skip_triangle;
    RTCRay r = make_ray(ray);
    rtcOccluded1(rtc_scene, &context.rtc, &r);
    return r.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
}

}  // namespace nlbt::reference
