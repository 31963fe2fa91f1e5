// The reference tracer's rays and shading: camera rays, the eye pass's shading model, mirror and refractor paths.
#include "reference/tracer_impl.hpp"
#include "render/shading_data.hpp"

// The very shading code of the GPU eye pass, compiled as C++ (see shaders/shared/glsl_cpp.h).
#include "scene/environment_map.hpp"
#include "shared/environment.glsl"
#include "shared/glsl_cpp.h"
#include "shared/ray_match.glsl"
#include "shared/shading.glsl"

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace nlbt::reference {
namespace {

constexpr unsigned kNoGeometry = RTC_INVALID_GEOMETRY_ID;

// One perfect specular bounce of unit direction d about normal n (facing the incoming side). eta = 0: mirror;
// otherwise refraction with the ratio of indices (incoming over outgoing), reflecting on total internal reflection.
// ng (unit geometric normal, incoming side) judges which side of the plane the result lies on. The direction is the
// GPU's (shared/ray_match.glsl: the exact secondary ray of the ray-matched lookup).
Bounce scatter(glm::vec3 d, glm::vec3 n, glm::vec3 ng, float eta) {
    Bounce b;
    const float cos_in = glm::dot(d, n);
    if (!(cos_in < 0.0f)) return b;  // the normal does not face the ray: no meaningful bounce about it
    const bool refracts = eta > 0.0f && glsl::specular_refracted_cos2(d, n, eta) >= 0.0f;
    b.total_internal_reflection = eta > 0.0f && !refracts;
    b.direction = glsl::specular_direction(d, n, refracts ? eta : 0.0f);
    b.valid = refracts ? glm::dot(b.direction, ng) < 0.0f : glm::dot(b.direction, ng) > 0.0f;
    return b;
}

}  // namespace

// The bounce about the shading normal, or, where that leaves on the wrong side of the triangle (interpolated
// normals can tilt far enough), the bounce about the geometric normal, which always leaves on the right side.
Bounce specular_bounce(const RayHit& hit, glm::vec3 d, float ior) {
    float eta = 0.0f;
    if (hit.kind == SurfaceKind::Refractor) eta = hit.front_face ? 1.0f / ior : ior;  // front face: entering
    const Bounce shaded = scatter(d, hit.shading_normal, hit.geometric_normal, eta);
    if (shaded.valid) return shaded;
    Bounce flat = scatter(d, hit.geometric_normal, hit.geometric_normal, eta);
    if (!flat.valid && glm::dot(flat.direction, flat.direction) == 0.0f) {
        // Exactly edge-on: no side to prefer; go straight on.
        flat.direction = d;
    }
    return flat;
}

ReferenceTracer::ReferenceTracer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReferenceTracer::~ReferenceTracer() = default;

Result<std::unique_ptr<ReferenceTracer>> ReferenceTracer::create(const Scene& scene, const SceneFrame& frame,
                                                                 const ReferenceOptions& options) {
    NLBT_TRY(validate_frame(scene, frame, options));
    auto impl = std::make_unique<Impl>();
    impl->scene = &scene;
    impl->options = options;
    impl->camera = frame.camera;
    impl->inverse_projection = glm::inverse(frame.camera.projection(float(options.width) / float(options.height)));
    impl->environment = frame.environment;
    impl->world_lights = frame.lights;
    impl->first_directional = first_directional_light(frame);  // the GPU's rule
    for (const WorldLight& light : frame.lights) impl->lights.push_back(to_shading_light(light));
    NLBT_TRY(impl->build(frame));
    if (options.caustics) impl->trace_caustics(frame);
    return std::unique_ptr<ReferenceTracer>(new ReferenceTracer(std::move(impl)));
}

Ray ReferenceTracer::camera_ray(int x, int y) const {
    const ReferenceOptions& o = impl_->options;
    const CameraView& c = impl_->camera;
    // The pixel centre in NDC (y = -1 is row 0, the top), back through the very projection the GPU renderers use
    // (CameraView::projection: the application's matrix or the yfov perspective, jitter included) to the clip
    // range's two ends in camera space.
    const float ndc_x = 2.0f * (float(x) + 0.5f) / float(o.width) - 1.0f;
    const float ndc_y = 2.0f * (float(y) + 0.5f) / float(o.height) - 1.0f;
    const glm::vec4 a = impl_->inverse_projection * glm::vec4(ndc_x, ndc_y, 0.0f, 1.0f);
    const glm::vec4 b = impl_->inverse_projection * glm::vec4(ndc_x, ndc_y, 1.0f, 1.0f);
    // Depth 0 and 1 are the near and far planes (swapped when reverse-Z); w = 0 is a plane at infinity.
    const auto view_depth = [](const glm::vec4& p) {
        return std::abs(p.w) < 1e-30f ? std::numeric_limits<float>::infinity() : -p.z / p.w;
    };
    const float da = view_depth(a), db = view_depth(b);
    const glm::vec4& finite_end = std::isfinite(da) ? a : b;
    // Camera-space z = -1, so t along this direction is the view depth: the clip range is [near, far] in t.
    const glm::vec3 p = glm::vec3(finite_end) / finite_end.w;
    const glm::vec3 camera_dir = p / -p.z;
    Ray ray;
    ray.origin = glm::vec3(c.world[3]);
    ray.direction = glm::mat3(c.world) * camera_dir;
    ray.tnear = std::min(da, db);
    ray.tfar = std::max(da, db);
    return ray;
}

std::optional<RayHit> ReferenceTracer::intersect(const Ray& ray) const {
    return impl_->intersect(ray, kNoGeometry, kNoGeometry);
}

TraceResult ReferenceTracer::trace(const Ray& primary, bool record_path) const {
    return trace_from(primary, 0, kNoGeometry, kNoGeometry, record_path);
}

TraceResult ReferenceTracer::trace_from(const Ray& start, int first_depth, unsigned skip_geometry,
                                        unsigned skip_triangle, bool record_path) const {
    const Impl& im = *impl_;
    TraceResult result;
    Ray ray = start;
    // Fresnel: the reflected branches split off along the path, traced on their own and added here; the path
    // followed further is the refracted one, weighted by what is left.
    glm::vec3 reflected(0.0f);
    float throughput = 1.0f;
    const auto finish = [&](TraceResult& r) -> TraceResult& {
        r.color = reflected + throughput * r.color;
        return r;
    };
    for (int depth = first_depth;; ++depth) {
        ++result.rays;
        const std::optional<RayHit> hit = im.intersect(ray, skip_geometry, skip_triangle);
        if (!hit) {
            result.color = im.environment == Environment::Sky ? glsl::environment_radiance(NLBT_ENV_SKY, ray.direction)
                           : im.environment == Environment::Map
                               ? sample_environment_map(im.scene->environment_map, ray.direction)
                               : glm::vec3(im.options.background);
            return finish(result);
        }
        if (depth == 0) result.hit = true;
        const unsigned geometry = im.geometry_of_draw[size_t(hit->draw)];
        const GeometryRecord& g = im.geometries[geometry];
        PathVertex vertex{*hit, glm::normalize(ray.direction)};

        const bool specular = hit->kind == SurfaceKind::Mirror || hit->kind == SurfaceKind::Refractor;
        bool fallback = false;  // a specular surface shaded as a diffuse one (ExceededShading::BaseColor)
        if (specular && !im.options.eye_pass_placeholders) {
            if (depth + 1 > im.options.max_depth) {
                result.depth_exceeded = true;
                if (im.options.exceeded != ExceededShading::BaseColor) {
                    result.color = im.options.exceeded == ExceededShading::Placeholder
                                       ? glsl::placeholder_color(hit->kind == SurfaceKind::Mirror ? NLBT_KIND_MIRROR
                                                                                                  : NLBT_KIND_REFRACTOR)
                                       : glm::vec3(0.0f);
                    if (record_path) result.path.push_back(vertex);
                    return finish(result);
                }
                fallback = true;
            } else {
                const Bounce b = specular_bounce(*hit, vertex.incoming, g.material->ior);
                if (im.options.fresnel && hit->kind == SurfaceKind::Refractor && !b.total_internal_reflection) {
                    // The reflected share, traced as its own path from here.
                    const float ior = g.material->ior;
                    const float f = glsl::fresnel_schlick(-glm::dot(vertex.incoming, hit->shading_normal),
                                                          hit->front_face ? 1.0f : ior, hit->front_face ? ior : 1.0f);
                    RayHit as_mirror = *hit;
                    as_mirror.kind = SurfaceKind::Mirror;
                    const Bounce m = specular_bounce(as_mirror, vertex.incoming, ior);
                    const TraceResult branch =
                        trace_from(Ray{hit->position, m.direction, im.epsilon, std::numeric_limits<float>::infinity()},
                                   depth + 1, geometry, hit->triangle, false);
                    result.rays += branch.rays;
                    reflected += throughput * f * branch.color;
                    throughput *= 1.0f - f;
                }
                vertex.outgoing = b.direction;
                vertex.total_internal_reflection = b.total_internal_reflection;
                if (record_path) result.path.push_back(vertex);
                ++result.bounces;
                ray = Ray{hit->position, b.direction, im.epsilon, std::numeric_limits<float>::infinity()};
                skip_geometry = geometry;
                skip_triangle = hit->triangle;
                continue;
            }
        }
        if (record_path) result.path.push_back(vertex);

        glm::vec4 base = g.material->base_color;
        if (g.image) base *= sample_base_color(*g.image, *g.texture, hit->texcoord);
        const glm::vec3 albedo(base);
        if (specular && !fallback) {
            result.color =
                glsl::placeholder_color(hit->kind == SurfaceKind::Mirror ? NLBT_KIND_MIRROR : NLBT_KIND_REFRACTOR);
        } else if (hit->kind == SurfaceKind::Unlit) {
            result.color = albedo;
        } else {
            glm::vec3 color = albedo * NLBT_AMBIENT;
            for (size_t k = 0; k < im.lights.size(); ++k) {
                glm::vec3 l;
                const glm::vec3 incident = glsl::light_incident(im.lights[k], hit->position, l);
                const WorldLight& wl = im.world_lights[k];
                const bool casts = !im.options.shadows_first_directional_only || int(k) == im.first_directional;
                if (im.options.caustics && int(k) + 1 == int(im.caustics.view.light.w)) {
                    // Light through the refractors: the photons gathered here (the straight path is the shadow
                    // ray's, below).
                    const float e = caustic_gather(im.caustics, hit->position);
                    if (e > 0.0f) color += glsl::lambert(albedo, hit->shading_normal, l, incident * e);
                }
                if (im.options.shadows && casts && glm::dot(hit->shading_normal, l) > 0.0f) {
                    const float distance = wl.type == LightType::Directional
                                               ? std::numeric_limits<float>::infinity()
                                               : glm::length(wl.position - hit->position) * (1.0f - 1e-5f);
                    ++result.rays;
                    if (im.occluded(Ray{hit->position, l, im.epsilon, distance}, geometry, hit->triangle)) continue;
                }
                color += glsl::lambert(albedo, hit->shading_normal, l, incident);
            }
            result.color = color;
        }
        return finish(result);
    }
}

ImageF ReferenceTracer::render(RenderStats* stats) const {
    const ReferenceOptions& o = impl_->options;
    ImageF image(o.width, o.height);
    const auto start = std::chrono::steady_clock::now();
    std::atomic<int> next_row{0};
    std::atomic<uint64_t> rays{0};
    // Every pixel is traced on its own, so the image is the same whatever thread takes which row.
    auto work = [&] {
        uint64_t local_rays = 0;
        for (int y = next_row++; y < o.height; y = next_row++) {
            for (int x = 0; x < o.width; ++x) {
                const TraceResult r = trace(camera_ray(x, y));
                local_rays += r.rays;
                float* p = image.pixel(x, y);
                p[0] = r.color.x;
                p[1] = r.color.y;
                p[2] = r.color.z;
                p[3] = r.hit || impl_->environment != Environment::Black ? 1.0f : o.background.w;
            }
        }
        rays += local_rays;
    };
    int threads = o.threads > 0 ? o.threads : int(std::thread::hardware_concurrency());
    threads = std::max(1, std::min(threads, o.height));
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (stats) {
        stats->rays = rays;
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return image;
}

Result<ImageF> render_reference(const Scene& scene, const SceneFrame& frame, const ReferenceOptions& options,
                                RenderStats* stats) {
    auto tracer = ReferenceTracer::create(scene, frame, options);
    if (!tracer) return tracer.error();
    return (*tracer)->render(stats);
}

}  // namespace nlbt::reference
