// Normal maps as every CPU renderer reads them (the Embree reference, the BT meshes' bump bounds): texel lookups the
// way the GPU samples level 0, tangent-space decoding and the perturbed normal. shaders/passes/bump_directions.frag is
// the GPU's side of the same formulas.
#pragma once

#include <nlbt/scene.hpp>

#include <glm/glm.hpp>

namespace nlbt {

// Level 0 of a texture sampled like the GPU: texel centres at (i + 0.5) / size, the sampler's wrap modes, nearest or
// bilinear by its mag filter; sRGB texels decoded to linear before filtering when `srgb`, else unorm (x / 255).
glm::vec4 sample_texture(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, bool srgb);

// An integer texel coordinate after a wrap mode, as the APIs wrap them.
int wrap_texel(int i, int size, WrapMode mode);

// A normal map's tangent-space vector at uv: the filtered texel (2 x - 1), x and y times `scale`, normalised
// ((0, 0, 1) where that vector has no length).
glm::vec3 sample_normal_map(const SceneImage& image, const SceneTexture& texture, glm::vec2 uv, float scale);

// The tilt from (0, 0, 1) of a tangent-space vector of any length, radians (0 .. π; no length: flat).
float tangent_tilt(glm::vec3 v);

// The tilt of one texel's tangent-space normal from (0, 0, 1), radians, after `scale`: the largest a bilinear
// lookup among texels can produce is the largest of theirs (a convex combination of vectors within a cone stays in
// it). π/2 and beyond for texels that point sideways or back.
float texel_tilt(const SceneImage& image, int x, int y, float scale);

// The normal a tangent-space vector `ts` gives on a surface with unit normal n and tangent t (xyz, w = handedness):
// t made orthogonal to n, bitangent w · cross(n, t), then ts in that frame. The tilt of the result from n is ts's
// tilt from (0, 0, 1) exactly. Falls back to n where t has no part orthogonal to n.
glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 t, glm::vec3 ts);

// The tangent of a world-space draw: the object tangent through the world matrix's upper 3x3 (tangents follow the
// surface, normals its inverse transpose), its handedness flipped under a mirroring transform.
glm::vec4 world_tangent(const glm::mat4& world, bool mirrored, glm::vec4 object_tangent);

// Texels per side of a baked BumpField (resolution 0 picks 32 per bump within 256..2048).
int bump_resolution(const BumpField& field);

}  // namespace nlbt
