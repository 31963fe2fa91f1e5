#!/usr/bin/env python3
"""Writes the small glTF files of tests/data/gltf/ and tests/data/bad/ (run from anywhere; stdlib only).

The generated files are committed; rerun this after changing it. Good files carry their buffers as data URIs
unless they test external files; box.glb is the binary container case. Every bad file breaks exactly one rule.
See README.md for what each file holds.
"""
import math
import os
import struct
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gltf_builder import *  # noqa: E402,F401,F403  (Gltf, png, data_uri, shapes, constants)

HERE = os.path.dirname(os.path.abspath(__file__))
BAD = os.path.join(HERE, "..", "bad")


# ---- loader unit-test files ----

def index_types():
    g = Gltf()
    pos, nrm, _, idx = quad(-0.5, -0.5, 0.5, 0.5)
    for i, ctype in enumerate((U8, U16, U32)):
        g.mesh([g.primitive(pos, idx, nrm, index_type=ctype)], name="quad_%d" % ctype)
        g.add("nodes", {"mesh": i, "translation": [2.0 * i - 2.0, 0, 0]})
    g.doc["scenes"] = [{"nodes": [0, 1, 2]}]
    g.doc["scene"] = 0
    g.write_gltf(os.path.join(HERE, "index_types.gltf"))


def modes():
    g = Gltf()
    strip = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0)]
    fan = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0)]
    tris = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (2, 0, 0), (3, 0, 0), (2, 1, 0)]
    up = lambda n: [(0, 0, 1)] * n
    g.mesh([g.primitive(strip, None, up(5), mode=STRIP),
            g.primitive(fan, [0, 1, 2, 3, 4], up(5), mode=FAN),
            g.primitive(tris, None, up(6)),
            g.primitive(tris, None, up(6), mode=POINTS),
            g.primitive(tris, [0, 1, 1, 2], up(6), mode=LINES)])
    g.add("nodes", {"mesh": 0})
    g.doc["scenes"] = [{"nodes": [0]}]
    g.write_gltf(os.path.join(HERE, "modes.gltf"))


def no_normals():
    g = Gltf()
    pos, _, uv, idx = quad(0, 0, 1, 1)
    g.mesh([g.primitive(pos, idx, None, uv), g.primitive([(0, 0, 0), (1, 0, 0), (0, 0, -1)], [0, 1, 2])])
    g.add("nodes", {"mesh": 0})
    g.doc["scenes"] = [{"nodes": [0]}]
    g.write_gltf(os.path.join(HERE, "no_normals.gltf"))


def layout():
    """Interleaved attributes with byteStride, normalized integer texcoords and normals, sparse accessors."""
    g = Gltf()
    verts = [((0, 0, 0), (0, 0, 127), (0, 0)), ((1, 0, 0), (0, 0, 127), (65535, 65535)),
             ((0, 1, 0), (0, 0, 127), (32768, 0))]
    data = b"".join(struct.pack("<3f3bx2H", *p, *n, *t) for p, n, t in verts)
    view = g.view(data, stride=20)
    pos = g.add("accessors", {"bufferView": view, "byteOffset": 0, "componentType": FLOAT, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]})
    nrm = g.add("accessors", {"bufferView": view, "byteOffset": 12, "componentType": I8, "normalized": True,
                              "count": 3, "type": "VEC3"})
    uv = g.add("accessors", {"bufferView": view, "byteOffset": 16, "componentType": U16, "normalized": True,
                             "count": 3, "type": "VEC2"})
    prim0 = {"attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv}}

    # Second primitive: u8 normalized texcoords padded to 4-byte elements, a sparse POSITION accessor
    # (vertex 2 replaced by (5, 5, 5)) and a NORMAL accessor that is all sparse (no bufferView).
    base = g.view(struct.pack("<12f", 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0))
    sparse_idx = g.view(struct.pack("<B", 2))
    sparse_val = g.view(struct.pack("<3f", 5, 5, 5))
    pos1 = g.add("accessors", {"bufferView": base, "componentType": FLOAT, "count": 4, "type": "VEC3",
                               "min": [0, 0, 0], "max": [5, 5, 5],
                               "sparse": {"count": 1, "indices": {"bufferView": sparse_idx, "componentType": U8},
                                          "values": {"bufferView": sparse_val}}})
    all_idx = g.view(struct.pack("<4H", 0, 1, 2, 3))
    all_val = g.view(struct.pack("<12f", *([0, 0, 1] * 4)))
    nrm1 = g.add("accessors", {"componentType": FLOAT, "count": 4, "type": "VEC3",
                               "sparse": {"count": 4, "indices": {"bufferView": all_idx, "componentType": U16},
                                          "values": {"bufferView": all_val}}})
    uv_view = g.view(struct.pack("<2B2x2B2x2B2x2B2x", 0, 0, 255, 0, 255, 128, 0, 255), stride=4)
    uv1 = g.add("accessors", {"bufferView": uv_view, "componentType": U8, "normalized": True, "count": 4,
                              "type": "VEC2"})
    idx1 = g.accessor([0, 1, 2, 0, 2, 3], U8, "SCALAR")
    prim1 = {"attributes": {"POSITION": pos1, "NORMAL": nrm1, "TEXCOORD_0": uv1}, "indices": idx1}
    g.mesh([prim0, prim1])
    g.add("nodes", {"mesh": 0})
    g.doc["scenes"] = [{"nodes": [0]}]
    g.write_gltf(os.path.join(HERE, "layout.gltf"))


def transforms():
    g = Gltf()
    pos, nrm, _, idx = quad(-0.5, -0.5, 0.5, 0.5)
    g.mesh([g.primitive(pos, idx, nrm)])
    s = math.sqrt(0.5)
    g.add("nodes", {"name": "trs", "mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0, s, s],
                    "scale": [2, 2, 2], "children": [1]})
    g.add("nodes", {"name": "matrix_child", "mesh": 0,
                    "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1]})
    g.add("nodes", {"name": "mirrored", "mesh": 0, "scale": [-1, 1, 1]})
    g.add("nodes", {"name": "stretched", "mesh": 0, "scale": [2, 1, 1]})
    g.add("nodes", {"name": "not_in_scene", "mesh": 0})
    g.doc["scenes"] = [{"nodes": [4]}, {"nodes": [0, 2, 3]}]
    g.doc["scene"] = 1
    g.write_gltf(os.path.join(HERE, "transforms.gltf"))


def cameras_lights():
    g = Gltf()
    pos, nrm, _, idx = quad(-1, -1, 1, 1)
    g.mesh([g.primitive(pos, idx, nrm)])
    g.add("cameras", {"type": "perspective", "name": "finite",
                      "perspective": {"yfov": 0.6, "znear": 0.05, "zfar": 50, "aspectRatio": 1.5}})
    g.add("cameras", {"type": "perspective", "name": "infinite", "perspective": {"yfov": 1.0, "znear": 0.1}})
    g.add("cameras", {"type": "orthographic", "name": "ortho",
                      "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}})
    s = math.sqrt(0.5)
    down = [-s, 0, 0, s]  # -90 degrees about x: the node's -z axis points down -y
    g.add("nodes", {"name": "group", "mesh": 0, "children": [1, 2]})
    g.add("nodes", {"name": "ortho_camera", "camera": 2})
    g.add("nodes", {"name": "first_camera", "camera": 1, "translation": [0, 0, 5]})
    g.add("nodes", {"name": "second_camera", "camera": 0})
    g.add("nodes", {"name": "sun", "rotation": down, "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g.add("nodes", {"name": "bulb", "translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 1}}})
    g.add("nodes", {"name": "spot", "translation": [0, 4, 0], "rotation": down,
                    "extensions": {"KHR_lights_punctual": {"light": 2}}})
    g.doc["scenes"] = [{"nodes": [0, 3, 4, 5, 6]}]
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = lights_ext([
        {"type": "directional", "color": [1, 0.5, 0.25], "intensity": 2},
        {"type": "point", "intensity": 5, "range": 10},
        {"type": "spot", "intensity": 7, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}])
    g.write_gltf(os.path.join(HERE, "cameras_lights.gltf"))


def materials():
    """External .bin and .png, a data-URI image, samplers, and every material feature we read."""
    g = Gltf()
    checker = png(2, 2, [[(255, 0, 0, 255), (0, 255, 0, 255)], [(0, 0, 255, 255), (255, 255, 255, 128)]])
    write_bytes(os.path.join(HERE, "materials_checker.png"), checker)
    g.add("images", {"uri": "materials_checker.png"})
    g.add("images", {"uri": data_uri(png(1, 1, [[(128, 128, 255, 255)]]), "image/png"), "name": "flat_normal"})
    g.add("samplers", {"magFilter": 9728, "minFilter": 9986, "wrapS": 33071, "wrapT": 33648})
    g.add("textures", {"source": 0, "sampler": 0})
    g.add("textures", {"source": 1})
    g.add("materials", {"name": "factors", "doubleSided": True,
                        "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.1, 1], "metallicFactor": 0.25,
                                                 "roughnessFactor": 0.75}})
    g.add("materials", {"name": "textured", "normalTexture": {"index": 1, "scale": 0.5},
                        "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}})
    g.add("materials", {"name": "unlit", "extensions": {"KHR_materials_unlit": {}}})
    g.add("materials", {"name": "glass", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
                        "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                                       "KHR_materials_ior": {"ior": 1.33}}})
    g.add("materials", {"name": "mirror", "pbrMetallicRoughness": {"metallicFactor": 1, "roughnessFactor": 0}})
    g.add("materials", {"name": "second_uv_set",
                        "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}}})
    pos, nrm, uv, idx = quad(0, 0, 1, 1)
    g.mesh([g.primitive(pos, idx, nrm, uv, material=m) for m in range(6)] + [g.primitive(pos, idx, nrm, uv)])
    g.add("nodes", {"mesh": 0})
    g.doc["scenes"] = [{"nodes": [0]}]
    g.doc["extensionsUsed"] = ["KHR_materials_unlit", "KHR_materials_transmission", "KHR_materials_ior"]
    g.doc["extensionsRequired"] = ["KHR_materials_unlit"]
    g.write_gltf(os.path.join(HERE, "materials.gltf"), external_bin="materials.bin")


def animation():
    g = Gltf()
    s = math.sqrt(0.5)
    for name in ("mover", "stepper", "spline"):
        g.add("nodes", {"name": name})
    g.doc["scenes"] = [{"nodes": [0, 1, 2]}]

    def sampler(times, values, kind, interpolation="LINEAR"):
        return {"input": g.accessor(times, FLOAT, "SCALAR", bounds=True), "output": g.accessor(values, FLOAT, kind),
                "interpolation": interpolation}

    samplers = [
        sampler([0, 1, 2], [(0, 0, 0), (1, 0, 0), (1, 2, 0)], "VEC3"),
        sampler([0, 1], [(0, 0, 0, 1), (0, 0, s, s)], "VEC4"),
        sampler([0, 1], [(1, 1, 1), (2, 2, 2)], "VEC3", "STEP"),
        sampler([0, 2], [(0, 0, 0), (0, 0, 0), (3, 0, 0), (0, 0, 0), (2, 0, 0), (0, 0, 0)], "VEC3", "CUBICSPLINE"),
        # The second key is the 90-degree rotation negated: slerp must still take the short way.
        sampler([0, 1], [(0, 0, 0, 1), (0, 0, -s, -s)], "VEC4"),
        sampler([0, 1], [0.0, 1.0], "SCALAR"),
    ]
    g.add("animations", {"name": "all", "samplers": samplers, "channels": [
        {"sampler": 0, "target": {"node": 0, "path": "translation"}},
        {"sampler": 1, "target": {"node": 0, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 1, "path": "scale"}},
        {"sampler": 3, "target": {"node": 2, "path": "translation"}},
        {"sampler": 4, "target": {"node": 2, "path": "rotation"}},
        {"sampler": 5, "target": {"node": 1, "path": "weights"}}]})
    g.write_gltf(os.path.join(HERE, "animation.gltf"))


def glb():
    """A textured box in a GLB: BIN chunk buffer, image stored in a bufferView, a camera."""
    g = Gltf()
    checker = png(2, 2, [[(255, 255, 255, 255), (0, 0, 0, 255)], [(0, 0, 0, 255), (255, 255, 255, 255)]])
    g.add("images", {"bufferView": g.view(checker), "mimeType": "image/png"})
    g.add("textures", {"source": 0})
    g.add("materials", {"name": "checker", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                                    "metallicFactor": 0}})
    g.mesh([shape_primitive(g, box(0, 0, 0, 0.5, 0.5, 0.5), 0)], name="box")
    camera(g, 0.8)
    g.add("nodes", {"name": "box", "mesh": 0})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 0, 3]})
    g.doc["scenes"] = [{"nodes": [0, 1]}]
    data = g.glb_bytes()
    write_bytes(os.path.join(HERE, "box.glb"), data)
    return data


# ---- scenes for the image tests (inputs of the renderers' tests; see README.md) ----

def quad_xz(x0, z0, x1, z1, y=0.0):
    """Horizontal quad facing +y."""
    pos = [(x0, y, z1), (x1, y, z1), (x1, y, z0), (x0, y, z0)]
    return pos, [(0, 1, 0)] * 4, [(0, 1), (1, 1), (1, 0), (0, 0)], [0, 1, 2, 0, 2, 3]


def unlit_shapes():
    g = Gltf()
    materials = [unlit(g, n, c) for n, c in (("white", (1, 1, 1, 1)), ("red", (1, 0, 0, 1)),
                                             ("green", (0, 1, 0, 1)), ("blue", (0, 0, 1, 1)))]
    background = quad(-1.6, -0.3, 1.6, 1.4, -3.0)
    red = quad(-1.2, -0.9, 0.4, 0.7, -1.0)
    green = ([(-0.2, -1.0, 0.0), (1.2, -1.0, 0.0), (0.5, 0.6, 0.0)], [(0, 0, 1)] * 3, [(0, 0)] * 3, [0, 1, 2])
    blue = quad(-0.6, -0.4, 0.5, 0.3, 0.5)  # in front of both red and green
    g.mesh([shape_primitive(g, s, m) for s, m in zip((background, red, green, blue), materials)], name="shapes")
    camera(g, 0.8, 0.1, 20.0)
    g.add("nodes", {"name": "shapes", "mesh": 0})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 0, 4]})
    g.doc["scenes"] = [{"nodes": [0, 1]}]
    g.doc["extensionsUsed"] = ["KHR_materials_unlit"]
    g.write_gltf(os.path.join(HERE, "unlit_shapes.gltf"))


def unlit_textured():
    g = Gltf()
    rows = []
    for y in range(8):
        rows.append([(255, 255, 255, 255) if (x + y) % 2 == 0 else (0, 0, 0, 255) for x in range(8)])
    rows[0][0] = (255, 0, 0, 255)  # top-left texel: texcoord (0, 0)
    rows[0][7] = (0, 255, 0, 255)  # top-right
    rows[7][0] = (0, 0, 255, 255)  # bottom-left
    g.add("images", {"uri": data_uri(png(8, 8, rows), "image/png"), "name": "checker8"})
    g.add("samplers", {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071})
    g.add("textures", {"source": 0, "sampler": 0})
    g.add("materials", {"name": "checker", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                                    "metallicFactor": 0},
                        "extensions": {"KHR_materials_unlit": {}}})
    g.mesh([shape_primitive(g, quad(-1, -1, 1, 1), 0)], name="quad")
    camera(g, 2 * math.atan(0.5), 0.1, 10.0)  # the quad spans 80 % of the picture's height
    g.add("nodes", {"name": "quad", "mesh": 0})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 0, 2.5]})
    g.doc["scenes"] = [{"nodes": [0, 1]}]
    g.doc["extensionsUsed"] = ["KHR_materials_unlit"]
    g.write_gltf(os.path.join(HERE, "unlit_textured.gltf"))


def lit_scene():
    g = Gltf()
    ground, red, blue = (lambert(g, "ground", (0.8, 0.8, 0.8, 1)), lambert(g, "red", (0.8, 0.1, 0.1, 1)),
                         lambert(g, "blue", (0.1, 0.2, 0.8, 1)))
    g.mesh([shape_primitive(g, quad_xz(-3, -3, 3, 3), ground),
            shape_primitive(g, box(-0.8, 0.5, 0.0, 0.5, 0.5, 0.5), red),
            shape_primitive(g, box(0.9, 0.35, 0.4, 0.35, 0.35, 0.35), blue)], name="scene")
    camera(g, 0.7, 0.1, 50.0)
    g.add("nodes", {"name": "scene", "mesh": 0})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 3, 6], "rotation": look_at((0, 3, 6),
                                                                                                 (0, 0.3, 0))})
    g.add("nodes", {"name": "bulb", "translation": [0, 2.5, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g.add("nodes", {"name": "sun", "rotation": look_at((0, 0, 0), (-0.3, -1, -0.5)),
                    "extensions": {"KHR_lights_punctual": {"light": 1}}})
    g.doc["scenes"] = [{"nodes": [0, 1, 2, 3]}]
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = lights_ext([{"type": "point", "name": "bulb", "intensity": 15},
                                      {"type": "directional", "name": "sun", "intensity": 1.5}])
    g.write_gltf(os.path.join(HERE, "lit_scene.gltf"))


def animated_scene():
    """A lit scene whose boxes move (translation, rotation, step scale) and whose light moves: for image tests at time t."""
    g = Gltf()
    ground, red, blue = (lambert(g, "ground", (0.7, 0.7, 0.7, 1)), lambert(g, "red", (0.8, 0.15, 0.1, 1)),
                         lambert(g, "blue", (0.1, 0.25, 0.85, 1)))
    g.mesh([shape_primitive(g, quad_xz(-3, -3, 3, 3), ground)], name="ground")
    g.mesh([shape_primitive(g, box(0, 0, 0, 0.45, 0.45, 0.45), red)], name="red box")
    g.mesh([shape_primitive(g, box(0, 0, 0, 0.35, 0.35, 0.35), blue)], name="blue box")
    camera(g, 0.7, 0.1, 50.0)
    g.add("nodes", {"name": "ground", "mesh": 0})
    g.add("nodes", {"name": "slider", "mesh": 1, "translation": [-1.2, 0.45, 0]})
    g.add("nodes", {"name": "spinner", "mesh": 2, "translation": [1.0, 0.6, 0.5]})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 3, 6], "rotation": look_at((0, 3, 6),
                                                                                                 (0, 0.3, 0))})
    g.add("nodes", {"name": "bulb", "translation": [-1, 2.5, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g.doc["scenes"] = [{"nodes": [0, 1, 2, 3, 4]}]
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = lights_ext([{"type": "point", "name": "bulb", "intensity": 18}])
    s = math.sqrt(0.5)

    def sampler(times, values, kind, interpolation="LINEAR"):
        return {"input": g.accessor(times, FLOAT, "SCALAR", bounds=True), "output": g.accessor(values, FLOAT, kind),
                "interpolation": interpolation}

    samplers = [sampler([0, 1], [(-1.2, 0.45, 0), (0.2, 0.45, -1.0)], "VEC3"),
                sampler([0, 1], [(0, 0, 0, 1), (0, s, 0, s)], "VEC4"),
                sampler([0, 0.5], [(1, 1, 1), (1.4, 0.7, 1.4)], "VEC3", "STEP"),
                sampler([0, 1], [(-1, 2.5, 1.5), (1.5, 2.0, 1.0)], "VEC3")]
    g.add("animations", {"name": "motion", "samplers": samplers, "channels": [
        {"sampler": 0, "target": {"node": 1, "path": "translation"}},
        {"sampler": 1, "target": {"node": 2, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 2, "path": "scale"}},
        {"sampler": 3, "target": {"node": 4, "path": "translation"}}]})
    g.write_gltf(os.path.join(HERE, "animated_scene.gltf"))


def mirror_plane():
    g = Gltf()
    mirror = g.add("materials", {"name": "mirror", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1],
                                                                            "metallicFactor": 1,
                                                                            "roughnessFactor": 0}})
    orange, green, wall = (lambert(g, "orange", (0.9, 0.45, 0.1, 1)), lambert(g, "green", (0.1, 0.7, 0.2, 1)),
                           lambert(g, "wall", (0.6, 0.65, 0.8, 1)))
    g.mesh([shape_primitive(g, quad_xz(-2, -2, 2, 2), mirror)], name="mirror")
    g.mesh([shape_primitive(g, box(0, 0.8, 0, 0.4, 0.4, 0.4), orange),
            shape_primitive(g, box(1.2, 0.25, 0.6, 0.25, 0.25, 0.25), green),
            shape_primitive(g, quad(-2, 0, 2, 2.5, -2), wall)], name="objects")
    camera(g, 0.8, 0.1, 50.0)
    g.add("nodes", {"name": "mirror", "mesh": 0})
    g.add("nodes", {"name": "objects", "mesh": 1})
    g.add("nodes", {"name": "camera", "camera": 0, "translation": [0, 2.2, 4.5],
                    "rotation": look_at((0, 2.2, 4.5), (0, 0.3, 0))})
    g.add("nodes", {"name": "sun", "rotation": look_at((0, 0, 0), (0.4, -1, -0.6)),
                    "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g.add("nodes", {"name": "bulb", "translation": [-1, 2, 1.5], "extensions": {"KHR_lights_punctual": {"light": 1}}})
    g.doc["scenes"] = [{"nodes": [0, 1, 2, 3, 4]}]
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = lights_ext([{"type": "directional", "name": "sun", "intensity": 2},
                                      {"type": "point", "name": "bulb", "intensity": 8}])
    g.write_gltf(os.path.join(HERE, "mirror_plane.gltf"))


# ---- bad inputs: each breaks one rule (the test lists the message fragment each must produce) ----

def simple(positions=None, indices=None, extra=None):
    """A one-triangle scene to break; extra(g) may edit g.doc before writing."""
    g = Gltf()
    pos = positions or [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
    g.mesh([g.primitive(pos, indices, [(0, 0, 1)] * len(pos))])
    g.add("nodes", {"mesh": 0})
    g.doc["scenes"] = [{"nodes": [0]}]
    if extra:
        extra(g)
    return g


def bad(name, g):
    g.write_gltf(os.path.join(BAD, name))


def bad_files(glb_data):
    os.makedirs(BAD, exist_ok=True)
    write_bytes(os.path.join(BAD, "truncated.glb"), glb_data[: len(glb_data) * 3 // 5])
    write_bytes(os.path.join(BAD, "bad_magic.glb"), b"GLTX" + glb_data[4:])
    # BIN chunk header claims more bytes than the container holds.
    json_len = struct.unpack_from("<I", glb_data, 12)[0]
    broken = bytearray(glb_data)
    struct.pack_into("<I", broken, 20 + json_len, len(glb_data))
    write_bytes(os.path.join(BAD, "bin_chunk_overrun.glb"), bytes(broken))
    with open(os.path.join(BAD, "malformed.gltf"), "w") as f:
        f.write('{"asset": {"version": "2.0"}, "nodes": [{"name": "a"},\n')
    with open(os.path.join(BAD, "not_object.gltf"), "w") as f:
        f.write('[1, 2, 3]\n')
    write_bytes(os.path.join(BAD, "empty.gltf"), b"")
    write_json(os.path.join(BAD, "version1.gltf"), {"asset": {"version": "1.0"}})

    g = simple()
    g.write_gltf(os.path.join(BAD, "missing_bin.gltf"), external_bin="missing_bin.bin")
    os.remove(os.path.join(BAD, "missing_bin.bin"))

    def missing_image(g):
        g.add("images", {"uri": "does_not_exist.png"})
        g.add("textures", {"source": 0})
        g.add("materials", {"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})
    bad("missing_image.gltf", simple(extra=missing_image))

    def undecodable_image(g):
        g.add("images", {"uri": data_uri(b"this is not a PNG file", "image/png")})
        g.add("textures", {"source": 0})
    bad("undecodable_image.gltf", simple(extra=undecodable_image))

    def accessor_overrun(g):
        g.doc["accessors"][0]["count"] = 8  # POSITION: 8 vertices in a 36-byte view
    bad("accessor_out_of_range.gltf", simple(extra=accessor_overrun))

    def short_stride(g):
        g.doc["bufferViews"][0]["byteStride"] = 8
    bad("stride_too_small.gltf", simple(extra=short_stride))

    def view_overrun(g):
        g.doc["bufferViews"][1]["byteLength"] = 4096
    bad("view_out_of_buffer.gltf", simple(extra=view_overrun))

    bad("index_out_of_range.gltf", simple(indices=[0, 1, 2, 0, 2, 7]))
    bad("nan_position.gltf", simple(positions=[(0, 0, 0), (1, float("nan"), 0), (0, 1, 0)]))
    bad("infinite_position.gltf", simple(positions=[(0, 0, 0), (1, 0, 0), (0, float("inf"), 0)]))

    def draco(g):
        g.doc["extensionsUsed"] = ["KHR_draco_mesh_compression"]
        g.doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    bad("unsupported_extension.gltf", simple(extra=draco))

    def cycle(g):
        g.doc["nodes"] += [{"name": "a", "children": [2]}, {"name": "b", "children": [3]}, {"name": "c",
                                                                                           "children": [1]}]
    bad("cycle.gltf", simple(extra=cycle))

    def self_cycle(g):
        g.doc["nodes"][0]["children"] = [0]
    bad("self_cycle.gltf", simple(extra=self_cycle))

    def two_parents(g):
        g.doc["nodes"] += [{"name": "p1", "children": [3]}, {"name": "p2", "children": [3]}, {"name": "child"}]
        g.doc["scenes"][0]["nodes"] += [1, 2]
    bad("two_parents.gltf", simple(extra=two_parents))

    def mesh_ref(g):
        g.doc["nodes"][0]["mesh"] = 5
    bad("bad_mesh_ref.gltf", simple(extra=mesh_ref))

    def material_ref(g):
        g.doc["meshes"][0]["primitives"][0]["material"] = 2
    bad("bad_material_ref.gltf", simple(extra=material_ref))

    def texture_ref(g):
        g.add("materials", {"pbrMetallicRoughness": {"baseColorTexture": {"index": 3}}})
    bad("bad_texture_ref.gltf", simple(extra=texture_ref))

    def light_ref(g):
        g.doc["nodes"][0]["extensions"] = {"KHR_lights_punctual": {"light": 4}}
        g.doc["extensions"] = lights_ext([{"type": "point"}])
    bad("bad_light_ref.gltf", simple(extra=light_ref))

    def camera_ref(g):
        g.doc["nodes"][0]["camera"] = 0
    bad("bad_camera_ref.gltf", simple(extra=camera_ref))

    def bad_times(g):
        g.add("animations", {"samplers": [{"input": g.accessor([0, 1, 1], FLOAT, "SCALAR", bounds=True),
                                           "output": g.accessor([(0, 0, 0)] * 3, FLOAT, "VEC3")}],
                             "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]})
    bad("animation_times.gltf", simple(extra=bad_times))

    def bad_count(g):
        g.add("animations", {"samplers": [{"input": g.accessor([0, 1, 2], FLOAT, "SCALAR", bounds=True),
                                           "output": g.accessor([(0, 0, 0)] * 2, FLOAT, "VEC3")}],
                             "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}}]})
    bad("animation_count.gltf", simple(extra=bad_count))

    def bad_sparse(g):
        g.doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": g.view(struct.pack("<H", 9)),
                                                                  "componentType": U16},
                                           "values": {"bufferView": g.view(struct.pack("<3f", 1, 1, 1))}}
    bad("sparse_index.gltf", simple(extra=bad_sparse))


def main():
    index_types()
    modes()
    no_normals()
    layout()
    transforms()
    cameras_lights()
    materials()
    animation()
    data = glb()
    unlit_shapes()
    unlit_textured()
    lit_scene()
    mirror_plane()
    animated_scene()
    bad_files(data)


if __name__ == "__main__":
    main()
