#!/usr/bin/env python3
"""Writes the small hand-made glTF fixtures of sim/scene/gltf_loader_test.cc (run from this folder).

Each is a .gltf with its buffer (and images) as base64 data: URIs, so a fixture is one file.
The expected values in the test are derived by hand from what is written here.
"""
import base64, json, math, struct, zlib


def data_uri(raw, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(raw).decode())


def png(width, height, channels, pixels):
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    rows = b"".join(b"\0" + bytes(pixels[y * width * channels:(y + 1) * width * channels])
                    for y in range(height))
    def chunk(tag, data):
        return (struct.pack(">I", len(data)) + tag + data +
                struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) +
            chunk(b"IEND", b""))


class Buf:
    def __init__(self):
        self.data = b""
        self.views = []
        self.accessors = []

    def view(self, raw, stride=None):
        while len(self.data) % 4:
            self.data += b"\0"
        v = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)}
        if stride:
            v["byteStride"] = stride
        self.data += raw
        self.views.append(v)
        return len(self.views) - 1

    def accessor(self, raw, count, ctype, typ, stride=None, offset=0, normalized=False, **extra):
        a = {"bufferView": self.view(raw, stride), "byteOffset": offset, "componentType": ctype,
             "count": count, "type": typ}
        if normalized:
            a["normalized"] = True
        a.update(extra)
        self.accessors.append(a)
        return len(self.accessors) - 1


FLOAT, U8, U16, U32 = 5126, 5121, 5123, 5125


def floats(vs):
    return b"".join(struct.pack("<%df" % len(v), *v) for v in vs)


def write(name, doc, buf):
    doc["asset"] = {"version": "2.0", "generator": "tests/data/gltf/make_fixtures.py"}
    doc["buffers"] = [{"byteLength": len(buf.data), "uri": data_uri(buf.data)}]
    doc["bufferViews"] = buf.views
    doc["accessors"] = buf.accessors
    with open(name, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


# A unit quad in z = 0 (two triangles), with indices of each type.
QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_IDX = [0, 1, 2, 0, 2, 3]
for ctype, fmt, tag in ((U8, "B", "u8"), (U16, "H", "u16"), (U32, "I", "u32")):
    b = Buf()
    pos = b.accessor(floats(QUAD), 4, FLOAT, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
    raw = struct.pack("<6" + fmt, *QUAD_IDX)
    idx = b.accessor(raw, 6, ctype, "SCALAR")
    doc = {"scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": [{"name": "floor", "mesh": 0, "extras": {"vilivo_class": "drivable_ground"}}],
           "meshes": [{"name": "quad_" + tag, "primitives": [{"attributes": {"POSITION": pos},
                                                               "indices": idx}]}]}
    write("indices_%s.gltf" % tag, doc, b)

# A node hierarchy: parent TRS, child matrix, grandchild mirrored; a class inherited down the
# tree; interleaved (strided) vertex data with normals and normalized u16 texture coordinates.
b = Buf()
# One triangle, interleaved: position (12 bytes), normal (12), uv as 2 x u16 normalized (4) = 28,
# padded to a 32-byte stride.
tri = [((1, 0, 0), (0, 0, 1), (0, 0)), ((0, 1, 0), (0, 0, 1), (65535, 0)),
       ((0, 0, 1), (0, 0, 1), (0, 65535))]
raw = b"".join(struct.pack("<3f3f2H4x", *p, *n, *uv) for p, n, uv in tri)
view = b.view(raw, stride=32)
b.accessors += [
    {"bufferView": view, "byteOffset": 0, "componentType": FLOAT, "count": 3, "type": "VEC3",
     "min": [0, 0, 0], "max": [1, 1, 1]},
    {"bufferView": view, "byteOffset": 12, "componentType": FLOAT, "count": 3, "type": "VEC3"},
    {"bufferView": view, "byteOffset": 24, "componentType": U16, "normalized": True, "count": 3,
     "type": "VEC2"}]
s = math.sqrt(0.5)
doc = {
    "scene": 0,
    "scenes": [{"name": "hierarchy", "nodes": [0]}],
    "nodes": [
        # 90 degrees about +z, scale 2, then translate (10, 0, 0).
        {"name": "parent", "translation": [10, 0, 0], "rotation": [0, 0, s, s],
         "scale": [2, 2, 2], "children": [1], "extras": {"vilivo_class": "wall"}},
        # Column-major: translate (1, 0, 0).
        {"name": "child", "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1],
         "mesh": 0, "children": [2]},
        # Mirror x: the winding flips, the class is overridden.
        {"name": "mirror", "scale": [-1, 1, 1], "mesh": 0,
         "extras": {"vilivo_class": "pillar"}},
    ],
    "meshes": [{"name": "tri", "primitives": [
        {"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}]}],
}
write("hierarchy.gltf", doc, b)

# Materials, textures and lights; classes from mesh and material extras and the scene default.
b = Buf()
pos = b.accessor(floats(QUAD), 4, FLOAT, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
uv = b.accessor(floats([(0, 0), (1, 0), (1, 1), (0, 1)]), 4, FLOAT, "VEC2")
idx = b.accessor(struct.pack("<6H", *QUAD_IDX), 6, U16, "SCALAR")
grey = png(2, 2, 1, [0, 85, 170, 255])
rgba = png(2, 1, 4, [255, 0, 0, 255, 0, 255, 0, 128])
prim = {"attributes": {"POSITION": pos, "TEXCOORD_0": uv}, "indices": idx}
doc = {
    "scene": 0,
    "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
    "scenes": [{"name": "materials", "nodes": [0, 1, 2, 3, 4, 5],
                "extras": {"vilivo": {"default_class": "other_obstacle",
                                      "sky_zenith": [0.1, 0.2, 0.5], "sky_horizon": [0.4, 0.5, 0.6],
                                      "ambient": [0.01, 0.02, 0.03]}}}],
    "nodes": [
        {"name": "ground", "mesh": 0},
        {"name": "marking", "mesh": 1, "translation": [0, 0, 0.01]},
        {"name": "thing", "mesh": 2, "translation": [5, 0, 0]},
        {"name": "sun", "rotation": [s, 0, 0, s],  # 90 deg about x: -z turns to +y
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "lamp", "translation": [1, 2, 3],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"name": "lamp_shade", "mesh": 3, "translation": [1, 2, 3.1]},
    ],
    "meshes": [
        {"name": "ground_mesh", "primitives": [dict(prim, material=0)],
         "extras": {"vilivo_class": "drivable_ground"}},
        {"name": "marking_mesh", "primitives": [dict(prim, material=1)]},
        {"name": "thing_mesh", "primitives": [dict(prim, material=2)]},
        {"name": "shade_mesh", "primitives": [dict(prim)]},
    ],
    "materials": [
        {"name": "asphalt", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 0.125, 1],
                                                     "baseColorTexture": {"index": 0}}},
        {"name": "paint", "extras": {"vilivo_class": "lane_marking"},
         "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}},
        {"name": "glow", "emissiveFactor": [1, 0.5, 0],
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}},
    ],
    "textures": [{"sampler": 0, "source": 0}, {"sampler": 1, "source": 1}],
    "samplers": [{"wrapS": 33071, "wrapT": 33648}, {}],
    "images": [{"name": "grey", "uri": data_uri(grey, "image/png")},
               {"name": "rgba", "uri": data_uri(rgba, "image/png")}],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"name": "the_sun", "type": "directional", "color": [1, 0.5, 0.25], "intensity": 800},
        {"name": "bulb", "type": "point", "color": [1, 1, 1], "intensity": 50, "range": 12}]}},
}
write("materials.gltf", doc, b)

# Triangle strip and fan, and a non-indexed triangle list.
b = Buf()
pos = b.accessor(floats(QUAD), 4, FLOAT, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
strip = b.accessor(struct.pack("<4B", 0, 1, 3, 2), 4, U8, "SCALAR")
doc = {"scene": 0, "scenes": [{"nodes": [0]}],
       "nodes": [{"name": "n", "mesh": 0, "extras": {"vilivo_class": "curb"}}],
       "meshes": [{"name": "modes", "primitives": [
           {"attributes": {"POSITION": pos}, "indices": strip, "mode": 5},
           {"attributes": {"POSITION": pos}, "mode": 6},
           {"attributes": {"POSITION": pos}, "mode": 4, "indices": strip}]}]}
# The third primitive is broken on purpose in the test (4 indices for TRIANGLES); keep it out here.
doc["meshes"][0]["primitives"].pop()
write("modes.gltf", doc, b)
