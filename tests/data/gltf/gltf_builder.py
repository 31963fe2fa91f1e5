"""Builds small glTF 2.0 files for the tests: one binary buffer, accessors, PNG images, simple shapes (stdlib only)."""
import base64
import json
import math
import os
import struct
import zlib

FLOAT, U8, U16, U32, I8, I16 = 5126, 5121, 5123, 5125, 5120, 5122
FORMAT = {FLOAT: "f", U8: "B", U16: "H", U32: "I", I8: "b", I16: "h"}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
POINTS, LINES, TRIANGLES, STRIP, FAN = 0, 1, 4, 5, 6


def png(width, height, pixels):
    """A PNG (RGBA, 8 bit) from rows of (r, g, b, a) tuples, top row first."""
    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in pixels)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def data_uri(data, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())


class Gltf:
    """Accumulates one binary buffer and the JSON that refers to it."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "nlbt tests/data/gltf/make_test_files.py"}}
        self.bin = bytearray()

    def add(self, key, obj):
        self.doc.setdefault(key, []).append(obj)
        return len(self.doc[key]) - 1

    def view(self, data, stride=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        self.bin += data
        return self.add("bufferViews", view)

    def accessor(self, values, ctype, kind, normalized=False, bounds=False):
        """Tightly packed accessor in its own bufferView; values are tuples (or scalars for SCALAR)."""
        rows = [v if isinstance(v, (tuple, list)) else (v,) for v in values]
        data = b"".join(struct.pack("<%d%s" % (len(r), FORMAT[ctype]), *r) for r in rows)
        acc = {"bufferView": self.view(data), "componentType": ctype, "count": len(rows), "type": kind}
        if normalized:
            acc["normalized"] = True
        if bounds:
            # Bounds over finite values only: the bad files put NaN and infinity in the binary data, not the JSON.
            finite = [r for r in rows if all(math.isfinite(c) for c in r)]
            acc["min"] = [min(r[i] for r in finite) for i in range(WIDTH[kind])]
            acc["max"] = [max(r[i] for r in finite) for i in range(WIDTH[kind])]
        return self.add("accessors", acc)

    def positions(self, values):
        return self.accessor(values, FLOAT, "VEC3", bounds=True)

    def primitive(self, positions, indices=None, normals=None, texcoords=None, material=None, mode=None,
                  index_type=U16):
        attributes = {"POSITION": self.positions(positions)}
        if normals is not None:
            attributes["NORMAL"] = self.accessor(normals, FLOAT, "VEC3")
        if texcoords is not None:
            attributes["TEXCOORD_0"] = self.accessor(texcoords, FLOAT, "VEC2")
        prim = {"attributes": attributes}
        if indices is not None:
            prim["indices"] = self.accessor(indices, index_type, "SCALAR")
        if material is not None:
            prim["material"] = material
        if mode is not None:
            prim["mode"] = mode
        return prim

    def mesh(self, primitives, name=None):
        mesh = {"primitives": primitives}
        if name:
            mesh["name"] = name
        return self.add("meshes", mesh)

    def finish(self):
        self.doc["buffers"] = [{"byteLength": len(self.bin)}] if self.bin else []
        return self.doc

    def write_gltf(self, path, external_bin=None):
        doc = self.finish()
        if self.bin:
            if external_bin:
                doc["buffers"][0]["uri"] = external_bin
                with open(os.path.join(os.path.dirname(path), external_bin), "wb") as f:
                    f.write(self.bin)
            else:
                doc["buffers"][0]["uri"] = data_uri(bytes(self.bin))
        else:
            del doc["buffers"]
        write_json(path, doc)

    def glb_bytes(self):
        doc = self.finish()
        text = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode()
        text += b" " * (-len(text) % 4)
        payload = bytes(self.bin) + b"\x00" * (-len(self.bin) % 4)
        body = struct.pack("<II", len(text), 0x4E4F534A) + text
        if payload:
            body += struct.pack("<II", len(payload), 0x004E4942) + payload
        return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def write_json(path, doc):
    with open(path, "w") as f:
        json.dump(doc, f, indent=1, allow_nan=False)
        f.write("\n")


def write_bytes(path, data):
    with open(path, "wb") as f:
        f.write(data)


# ---- shapes ----

def quad(x0, y0, x1, y1, z=0.0):
    """Counter-clockwise seen from +z; texcoord (0, 0) at the top-left corner."""
    pos = [(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]
    uv = [(0, 1), (1, 1), (1, 0), (0, 0)]
    return pos, [(0, 0, 1)] * 4, uv, [0, 1, 2, 0, 2, 3]


def box(cx, cy, cz, hx, hy, hz):
    """24 vertices, outward normals, counter-clockwise from outside."""
    pos, nrm, uv, idx = [], [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0, 0, 0]
            n[axis] = sign
            u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
            if sign < 0:
                u_axis, v_axis = v_axis, u_axis
            base = len(pos)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0, 0, 0]
                p[axis] = sign
                p[u_axis] = du
                p[v_axis] = dv
                pos.append((cx + p[0] * hx, cy + p[1] * hy, cz + p[2] * hz))
                nrm.append(tuple(n))
                uv.append(((du + 1) / 2, (1 - dv) / 2))
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, uv, idx


def look_at(eye, target, up=(0, 1, 0)):
    """Quaternion (x, y, z, w) turning a camera (looking down -z, +y up) at eye towards target."""
    def norm(v):
        l = math.sqrt(sum(c * c for c in v))
        return [c / l for c in v]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    z = norm([e - t for e, t in zip(eye, target)])
    x = norm(cross(up, z))
    y = cross(z, x)
    m = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]  # rows of the rotation matrix
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0:
        s = math.sqrt(trace + 1) * 2
        q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]) * 2
        q = [s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
    elif m[1][1] > m[2][2]:
        s = math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]) * 2
        q = [(m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
    else:
        s = math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]) * 2
        q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s]
    return [round(c, 7) for c in q]


def camera(g, yfov, znear=0.1, zfar=100.0, name="camera"):
    persp = {"yfov": yfov, "znear": znear}
    if zfar:
        persp["zfar"] = zfar
    return g.add("cameras", {"type": "perspective", "name": name, "perspective": persp})


def unlit(g, name, color):
    return g.add("materials", {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(color),
                                                                      "metallicFactor": 0.0},
                               "extensions": {"KHR_materials_unlit": {}}})


def lambert(g, name, color):
    return g.add("materials", {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(color),
                                                                      "metallicFactor": 0.0,
                                                                      "roughnessFactor": 1.0}})


def shape_primitive(g, shape, material):
    pos, nrm, uv, idx = shape
    return g.primitive(pos, idx, nrm, uv, material)


def lights_ext(lights):
    return {"KHR_lights_punctual": {"lights": lights}}
