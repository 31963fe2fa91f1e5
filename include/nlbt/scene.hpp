// The engine's scene graph: what a glTF file (or a procedural sample) becomes, independent of any API.
#pragma once

#include <nlbt/image.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace nlbt {

// How a surface interacts with light, decided once from its glTF material (see Material::kind).
enum class SurfaceKind {
    Diffuse,    // Lambert with the punctual lights plus ambient
    Unlit,      // KHR_materials_unlit: emits its base colour
    Mirror,     // metallic 1, roughness 0: a perfect mirror
    Refractor,  // KHR_materials_transmission 1: a perfect refractor with its ior
};

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };
enum class FilterMode { Nearest, Linear };

// Pixels of one image, decoded: 8-bit RGBA, top row first (glTF's uv (0,0) is the top-left texel).
struct SceneImage {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;
};

struct SceneTexture {
    int image = -1;  // index into Scene::images
    WrapMode wrap_s = WrapMode::Repeat;
    WrapMode wrap_t = WrapMode::Repeat;
    FilterMode mag = FilterMode::Linear;
    FilterMode min = FilterMode::Linear;  // mip levels are not used: every renderer samples level 0
};

struct Material {
    std::string name;
    glm::vec4 base_color{1.0f};   // linear
    int base_color_texture = -1;  // index into Scene::textures; sRGB-encoded texels
    int base_color_texcoord = 0;
    float metallic = 1.0f;  // glTF defaults
    float roughness = 1.0f;
    // Tangent-space normal map (glTF normalTexture: linear RGB, +x along u, +y against v, +z off the surface), its
    // texel vectors' x and y scaled by normal_scale. The beam tracer and the reference perturb mirrors by it (bump-
    // mapped reflection); the other kinds are shaded with their smooth normals for now.
    int normal_texture = -1;
    float normal_scale = 1.0f;
    bool double_sided = false;
    bool unlit = false;         // KHR_materials_unlit
    float transmission = 0.0f;  // KHR_materials_transmission
    float ior = 1.5f;           // KHR_materials_ior

    // The project's one reading of a material (README: "material meaning").
    SurfaceKind kind() const {
        if (unlit) return SurfaceKind::Unlit;
        if (transmission >= 0.999f) return SurfaceKind::Refractor;
        if (metallic >= 0.999f && roughness <= 0.001f) return SurfaceKind::Mirror;
        return SurfaceKind::Diffuse;
    }
};

struct Aabb {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};
    bool empty() const { return min.x > max.x; }
    // Corner c (0..7): bit 0 picks max.x, bit 1 max.y, bit 2 max.z.
    glm::vec3 corner(int c) const {
        return {(c & 1) ? max.x : min.x, (c & 2) ? max.y : min.y, (c & 4) ? max.z : min.z};
    }
    void extend(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void extend(const Aabb& b) {
        if (!b.empty()) {
            extend(b.min);
            extend(b.max);
        }
    }
};

// One triangle list with one material. Always indexed; attributes are per vertex.
struct Primitive {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // unit length; computed (flat, as glTF asks) when the file has none
    std::vector<glm::vec2> texcoords;  // TEXCOORD_0; empty when absent
    // TANGENT: xyz unit, along increasing u; w = ±1, the bitangent w · cross(normal, tangent) runs against v (glTF's
    // convention). Empty when absent: primitive_tangents generates them where a normal map needs them.
    std::vector<glm::vec4> tangents;
    std::vector<uint32_t> indices;  // 3 per triangle
    // A mirror's or refractor's own BT mesh (§4.4), optional: a coarse triangulation over this primitive's vertices
    // (3 indices per triangle into positions), e.g. the base grid of a subdivided water surface, as the paper's
    // procedural interfaces do. Empty: the beam renderer decimates the primitive once. Either way a primitive whose
    // vertices move (SceneRenderer::update_meshes) moves its BT mesh with it, topology kept. Not read from glTF.
    std::vector<uint32_t> bt_indices;
    int material = -1;  // -1: the glTF default material
    Aabb bounds;        // object space

    size_t triangle_count() const { return indices.size() / 3; }
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
};

struct Camera {
    std::string name;
    float yfov = 0.8f;                  // radians
    std::optional<float> aspect_ratio;  // the renderers use the output's aspect; kept for reference
    float znear = 0.01f;
    std::optional<float> zfar;  // absent: infinite projection
};

enum class LightType { Directional, Point, Spot };

struct Light {
    std::string name;
    LightType type = LightType::Point;
    glm::vec3 color{1.0f};
    float intensity = 1.0f;      // candela (point, spot) or lux (directional), as in KHR_lights_punctual
    std::optional<float> range;  // absent: unlimited
    float inner_cone_angle = 0.0f;
    float outer_cone_angle = 0.7853982f;
};

struct Node {
    std::string name;
    int parent = -1;
    std::vector<int> children;
    // Local transform: either TRS or a matrix (glTF forbids animating a matrix node).
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
    glm::vec3 scale{1.0f};
    std::optional<glm::mat4> matrix;
    int mesh = -1;
    int camera = -1;
    int light = -1;
};

enum class AnimationPath { Translation, Rotation, Scale };
enum class Interpolation { Linear, Step, CubicSpline };

struct AnimationChannel {
    int node = -1;
    AnimationPath path = AnimationPath::Translation;
    Interpolation interpolation = Interpolation::Linear;
    std::vector<float> times;       // seconds, strictly increasing
    std::vector<glm::vec4> values;  // xyz for T/S, xyzw quaternion for R; 3 per key for CubicSpline
};

struct Animation {
    std::string name;
    std::vector<AnimationChannel> channels;
};

// What rays that leave the scene see (the same in every renderer and the reference).
enum class Environment {
    Black,  // opaque black: a glTF scene's default
    Sky,    // the procedural sky (environment_radiance)
    Map,    // Scene::environment_map, an equirectangular image (environment_map_uv)
};

struct Scene {
    std::string source;  // file it came from, for messages
    Environment environment = Environment::Black;
    // Environment::Map's image: linear RGB, latitude-longitude (scene/environment_map.hpp), at least 2x1.
    ImageF environment_map;
    std::vector<Node> nodes;
    std::vector<int> roots;  // nodes of the glTF default scene
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<SceneTexture> textures;
    std::vector<SceneImage> images;
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    std::vector<Animation> animations;

    // The glTF default material: white, metallic 1, roughness 1 → Diffuse.
    const Material& material(int index) const;
};

// Whether some primitive is a mirror or a refractor (then the scene is beam traced).
bool scene_has_mirrors(const Scene& scene);

// ---- Bump maps ----

// A primitive's per-vertex tangents: its own TANGENT when it has them, else generated from its positions, normals
// and TEXCOORD_0 (per-triangle UV derivatives summed over each vertex's triangles, made orthogonal to the normal,
// handedness from the bitangent; MikkTSpace gives the same frames on smooth, seam-free parameterizations and differs
// where UVs are mirrored or degenerate). Empty when the primitive has no texcoords.
std::vector<glm::vec4> primitive_tangents(const Primitive& primitive);

// The paper's kind of bump (§4.3.2, Fig. 7): a smooth height field h = sin(2π f u) · sin(2π f v) over the texture
// coordinates, as a tangent-space normal map whose normals tilt from the smooth one by at most angle_degrees.
// An integer frequency tiles seamlessly under the Repeat wrap.
struct BumpField {
    float frequency = 8.0f;       // bumps per unit of u and of v, > 0
    float angle_degrees = 10.0f;  // the largest tilt of the perturbed normal, 0..60
    int resolution = 0;           // texels per side of the baked map; 0: 32 per bump, 256..2048
};

// Bakes `field` into an RGBA8 normal map (a new Scene::images and Scene::textures entry, Repeat, Linear) and makes it
// material `material`'s normal texture (scale 1). Returns the texture's index. Errors name the field: a material
// out of range, a frequency that is not positive or finite, an angle outside 0..60, a resolution outside 0..8192.
Result<int> add_procedural_bump(Scene& scene, int material, const BumpField& field);

// ---- The scene evaluated at one time t: flat world-space lists every renderer consumes. ----

struct DrawItem {
    int node = -1;
    int mesh = -1;
    int primitive = -1;
    glm::mat4 world{1.0f};
    glm::mat3 normal_matrix{1.0f};  // inverse transpose of world's upper 3x3
    bool mirrored = false;          // det(world) < 0: winding flips
    Aabb world_bounds;
};

struct CameraView {
    glm::mat4 world{1.0f};  // camera to world (camera looks down -z, +y up)
    float yfov = 0.8f;
    float znear = 0.01f;
    std::optional<float> zfar;
    bool is_default = false;  // placed by the engine because the scene has none
    // The application's projection, camera space to clip space, in nlbt's clip convention (depth in [0, 1], NDC
    // y = -1 the top row: Vulkan's; clip_from_gl converts an OpenGL-convention matrix). Off-centre, infinite and
    // reverse-Z projections are fine; it must be a perspective projection with the eye at the camera's origin. Set, it
    // replaces yfov / znear / zfar for every renderer.
    std::optional<glm::mat4> projection_matrix;
    // A sub-pixel offset of the whole picture (temporal anti-aliasing), in NDC units (2 / width is one pixel).
    glm::vec2 jitter_ndc{0.0f};

    glm::mat4 view() const;  // world to camera
    // Clip space with depth in [0, 1] and NDC y pointing down the image: NDC y = -1 is the top row,
    // so that row 0 of every render target is the top of the picture on both APIs. projection_matrix when set
    // (aspect unused), else the perspective of yfov / znear / zfar; jitter_ndc applied either way. Depth is forward
    // (0 at the near plane): a reverse-Z projection_matrix comes back as its forward twin (z' = w - z), whose
    // picture is the same.
    glm::mat4 projection(float aspect) const;
    glm::mat4 perspective(float aspect) const;  // of yfov / znear / zfar alone
};

// The checks a camera passes before any renderer uses it (messages name the field): a finite rigid `world`;
// projection_matrix finite, invertible, perspective (clip w = -camera z, up to scale) with a depth range; else yfov
// within (0, pi), znear > 0 and zfar beyond it; jitter_ndc finite and within one picture (|x|, |y| <= 2).
Status validate_camera(const CameraView& camera);

// An OpenGL-convention projection (NDC y = +1 at the top, depth in [-1, 1]; glm::perspective's default) in nlbt's
// clip convention, for CameraView::projection_matrix.
glm::mat4 clip_from_gl(const glm::mat4& gl_projection);
// Whether a projection in nlbt's clip convention is reverse-Z (depth 1 at the near plane: clip z's constant term is
// positive).
bool is_reverse_z(const glm::mat4& projection);

struct WorldLight {
    LightType type = LightType::Point;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // where the light points (unit)
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;  // 0: unlimited
    float inner_cone_cos = 1.0f;
    float outer_cone_cos = 0.70710678f;
};

struct SceneFrame {
    std::vector<glm::mat4> node_world;  // per node
    std::vector<DrawItem> draws;
    CameraView camera;
    std::vector<WorldLight> lights;
    bool default_lights = false;                   // the scene has no lights, so the engine placed one
    Aabb bounds;                                   // of all draws
    Environment environment = Environment::Black;  // the scene's
};

// ---- Evaluation: the scene at time t (animation sampling, world transforms, the camera, the lights). ----

// The application's transform of one node for one frame: it replaces the node's local transform (TRS, matrix or
// animation), so the node's children move with it.
struct NodeTransform {
    int node = -1;  // index into Scene::nodes
    glm::mat4 local{1.0f};
};

struct EvaluateOptions {
    float time = 0.0f;    // seconds; animations are sampled here (clamped to each channel's key range)
    float aspect = 1.0f;  // of the output, used to frame a default camera
    std::span<const NodeTransform> node_transforms;  // read during the call only; checked by validate_transforms
};

// Node indices in range, each node at most once, finite matrices (messages name the entry).
Status validate_transforms(const Scene& scene, std::span<const NodeTransform> transforms);

// Samples one animation channel at time t (linear / step / cubic spline; rotations by slerp).
glm::vec4 sample_channel(const AnimationChannel& channel, float t);

// The scene must have passed validate_scene. The first camera found in depth-first order of the
// default scene's roots is used; without one a default camera frames the scene's bounds
// (SceneFrame::camera.is_default). Without lights a default directional light is placed
// (SceneFrame::default_lights).
SceneFrame evaluate_scene(const Scene& scene, const EvaluateOptions& options);

}  // namespace nlbt
