#!/usr/bin/python3
"""Writes the bad-input corpus tests/data/bad/ that tests/bad_input_test.cc runs (issue 23).

Each case is a file made from a valid one (the e2e lot scenario, the default rig, a short TUM
trajectory, a CSM scan) with one thing broken, and a line of tests/data/bad/cases.tsv:

    name <TAB> expected exit code <TAB> a fragment the message must contain <TAB> vilivo arguments

where {bad} in the arguments stands for tests/data/bad. The fragment is what a user needs to find
the fault: the field's name (as the parsers spell it) or the file. The corpus is committed; run
this script again after a format changes (it needs PyYAML, which the tests do not):

    /usr/bin/python3 scripts/make_bad_corpus.py
"""

import copy
import json
import os
import shutil

import yaml

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "tests", "data", "bad")


def load(path):
    with open(os.path.join(ROOT, path)) as f:
        return yaml.safe_load(f)


def set_path(doc, path, value):
    """path: dotted keys and [i] indices; value None deletes the key."""
    parts = []
    for p in path.split("."):
        while "[" in p:
            head, rest = p.split("[", 1)
            if head:
                parts.append(head)
            idx, p = rest.split("]", 1)
            parts.append(int(idx))
        if p:
            parts.append(p)
    node = doc
    for k in parts[:-1]:
        node = node[k]
    if value is DELETE:
        del node[parts[-1]]
    else:
        node[parts[-1]] = value


DELETE = object()
cases = []
if os.path.isdir(OUT):
    shutil.rmtree(OUT)
os.makedirs(OUT)


def write(kind, name, text):
    os.makedirs(os.path.join(OUT, kind), exist_ok=True)
    with open(os.path.join(OUT, kind, name), "w") as f:
        f.write(text)
    return "{bad}/%s/%s" % (kind, name)


def add(name, code, fragment, args):
    assert "\t" not in fragment and "\t" not in args
    cases.append((name, code, fragment, args))


# ---- scenarios: `vilivo scenario show FILE` ----
scenario = load("tests/data/e2e/lot-10s.yaml")
scenario["scene"] = "../../../../scenes/outdoor-lot.glb"
scenario["rig"] = "../../../../scenes/rigs/default-640x400.yaml"
scenario_mutations = [
    ("seed", -1), ("seed", 1.5), ("seed", "abc"), ("seed", 1e20),
    ("rates.camera_hz", 0), ("rates.camera_hz", -5), ("rates.camera_hz", 1e9), ("rates.camera_hz", "x"),
    ("rates.camera_hz", 1e300), ("rates.can_hz", 0), ("rates.can_hz", -1), ("rates.can_hz", 1e6),
    ("speed.max", 0), ("speed.max", -1), ("speed.max", "fast"), ("speed.mean", 0), ("speed.mean", -0.5),
    ("limits.accel", 0), ("limits.accel", -1), ("limits.decel", 0), ("limits.max_steering_rate_deg_s", 0),
    ("limits.max_steering_rate_deg_s", -30), ("limits.accel", "x"),
    ("noise.wheel_speed.scale_error", -1), ("noise.wheel_speed.scale_error", "x"),
    ("noise.wheel_speed.stddev", -0.01), ("noise.wheel_speed.resolution", -1),
    ("noise.steering.bias_deg", "x"), ("noise.steering.stddev_deg", -1),
    ("noise.gyro.bias_deg_s", "x"), ("noise.gyro.stddev_deg_s", -1),
    ("camera.exposure", -1), ("camera.exposure", "x"), ("camera.vignetting", -0.5), ("camera.full_well", 0),
    ("camera.read_noise", -1), ("camera.noise", "yes"), ("camera.noise", 1),
    ("segmentation_noise.preset", "gentle"), ("segmentation_noise.preset", 3),
    ("segmentation_noise.boundary_displacement_px", -1), ("segmentation_noise.boundary_displacement_px", 1e6),
    ("segmentation_noise.boundary_range_exponent", 9), ("segmentation_noise.boundary_range_exponent", -1),
    ("segmentation_noise.boundary_static_share", 1.5), ("segmentation_noise.boundary_erosion_limit", 2),
    ("segmentation_noise.boundary_period_frames", 0), ("segmentation_noise.boundary_period_frames", 2.5),
    ("segmentation_noise.flicker", 2), ("segmentation_noise.missed_thin_probability", 1.5),
    ("segmentation_noise.false_obstacle_blobs", -3), ("segmentation_noise.blob_range_exponent", 40),
    ("segmentation_noise.blob_radius_px", "x"), ("segmentation_noise.unknown_key", 1),
    ("output.rgb_format", "bmp"), ("output.jpeg_quality", 0), ("output.jpeg_quality", 101),
    ("output.jpeg_quality", 50.5), ("output.png_compression", 10), ("output.png_compression", -1),
    ("output.depth", "maybe"), ("check_collisions", "no"), ("check_collisions", 0),
    ("waypoints.turn_radius", 0), ("waypoints.turn_radius", -6), ("waypoints.points", []),
    ("waypoints.points", [[27, 0]]), ("waypoints.points", [[27, 0], ["a", 0]]),
    ("waypoints.points", [[27, 0], [34.5]]), ("waypoints.points", "here"),
    ("name", "../escape"), ("name", "a/b"), ("name", ""), ("name", ".."),
    ("scene", "../../../../scenes/no-such.glb"), ("rig", "../../../../scenes/rigs/no-such.yaml"),
    ("scene", DELETE), ("rig", DELETE), ("scene", 5), ("rates", "fast"), ("noise", [1, 2]),
    ("unknown_section", {"a": 1}),
]
# Every numeric field of the scenario also as NaN, infinity and a list.
numeric_scenario = ["seed", "rates.camera_hz", "rates.can_hz", "speed.max", "speed.mean", "limits.accel",
                    "limits.decel", "limits.max_steering_rate_deg_s", "noise.wheel_speed.scale_error",
                    "noise.wheel_speed.stddev", "noise.wheel_speed.resolution", "noise.steering.bias_deg",
                    "noise.steering.stddev_deg", "noise.gyro.bias_deg_s", "noise.gyro.stddev_deg_s",
                    "camera.exposure", "camera.vignetting", "camera.full_well", "camera.read_noise",
                    "output.png_compression", "waypoints.turn_radius"]
for path in numeric_scenario:
    for value in (float("nan"), float("inf"), [1, 2]):
        scenario_mutations.append((path, value))
for i, (path, value) in enumerate(scenario_mutations):
    doc = copy.deepcopy(scenario)
    set_path(doc, path, value)
    field = path.split("[")[0]
    if field == "segmentation_noise.unknown_key":
        field = "unknown_key"
    if field == "unknown_section":
        field = "unknown_section"
    name = "scenario-%03d.yaml" % i
    add(name, 2, field, "scenario show " + write("scenario", name, yaml.safe_dump(doc, sort_keys=False)))

# Perturbations (docs/scenario-format.md#perturbations): each bad field names itself.
perturbation_mutations = [
    ("perturbations.camera_mount", {"roof": {"yaw_deg": 1}}, "perturbations.camera_mount"),
    ("perturbations.camera_mount", {"front": {"yaw_deg": 45}}, "perturbations.camera_mount.front.yaw_deg"),
    ("perturbations.camera_mount", {"front": {"x": 1}}, "perturbations.camera_mount.front.x"),
    ("perturbations.camera_mount", {"front": {"spin": 1}}, "perturbations.camera_mount.front.spin"),
    ("perturbations.camera_mount", {"front": {"drift_deg_min": {"yaw": 50}}},
     "perturbations.camera_mount.front.drift_deg_min.yaw"),
    ("perturbations.camera_mount", [1, 2], "perturbations.camera_mount"),
    ("perturbations.dropouts", {"rate": 1.5}, "perturbations.dropouts.rate"),
    ("perturbations.dropouts", {"rate": -0.1}, "perturbations.dropouts.rate"),
    ("perturbations.dropouts", {"rate": 0.1, "burst_frames": 0}, "perturbations.dropouts.burst_frames"),
    ("perturbations.dropouts", {"rate": 0.1, "burst_frames": 2.5}, "perturbations.dropouts.burst_frames"),
    ("perturbations.dropouts", {"rate": 0.1, "kinds": ["gone"]}, "perturbations.dropouts.kinds[0]"),
    ("perturbations.dropouts", {"rate": 0.1, "kinds": []}, "perturbations.dropouts.kinds"),
    ("perturbations.dropouts", {"rate": 0.1, "kinds": ["black", "black"]}, "perturbations.dropouts.kinds[1]"),
    ("perturbations.dropouts", {"rate": 0.1, "cameras": ["roof"]}, "perturbations.dropouts.cameras[0]"),
    ("perturbations.dropouts", {"rate": 0.1, "cameras": "front"}, "perturbations.dropouts.cameras"),
    ("perturbations.exposure_steps", {"period_s": 2, "stops": 9}, "perturbations.exposure_steps.stops"),
    ("perturbations.exposure_steps", {"period_s": -1}, "perturbations.exposure_steps.period_s"),
    ("perturbations.sun_glare", {"strength": 20}, "perturbations.sun_glare.strength"),
    ("perturbations.sun_glare", {"strength": 1, "radius_deg": 0}, "perturbations.sun_glare.radius_deg"),
    ("perturbations.can", {"time_offset_s": 1}, "perturbations.can.time_offset_s"),
    ("perturbations.can", {"jitter_s": 0.1}, "perturbations.can.jitter_s"),
    ("perturbations.can", {"jitter_s": -0.001}, "perturbations.can.jitter_s"),
    ("perturbations.wheel_slip", {"from_s": 1}, "perturbations.wheel_slip"),
    ("perturbations.wheel_slip", [{"from_s": 5, "to_s": 2, "slip": 0.1}], "perturbations.wheel_slip[0].to_s"),
    ("perturbations.wheel_slip", [{"from_s": 1, "to_s": 2, "slip": 5}], "perturbations.wheel_slip[0].slip"),
    ("perturbations.wheel_slip", [{"from_s": 1, "slip": 0.1}], "perturbations.wheel_slip[0].to_s"),
    ("perturbations.seed", -1, "seed"),
    ("perturbations.unknown", 1, "perturbations.unknown"),
    ("perturbations", "all", "perturbations"),
]
for i, (path, value, fragment) in enumerate(perturbation_mutations):
    doc = copy.deepcopy(scenario)
    if path != "perturbations":
        doc.setdefault("perturbations", {})
    set_path(doc, path, value)
    name = "perturbation-%03d.yaml" % i
    add(name, 2, fragment, "scenario show " + write("scenario", name, yaml.safe_dump(doc, sort_keys=False)))

# Actors (docs/scenario-format.md#actors): each bad field names itself; an actor in the ego's way
# names the actor.
car = {"name": "c", "kind": "vehicle", "start": {"x": 20, "y": 8, "yaw_deg": 0}, "speed": {"max": 1},
       "path": [{"straight": 5}]}
walker = {"name": "p", "kind": "pedestrian", "points": [[20, 8], [22, 8]]}
actor_mutations = [
    ("actors", "many", "actors"),
    ("actors", [dict(car, kind="bus")], "actors[0].kind"),
    ("actors", [{k: v for k, v in car.items() if k != "name"}], "actors[0].name"),
    ("actors", [dict(car, name="../x")], "actors[0].name"),
    ("actors", [car, dict(walker, name="c")], "actors[1].name"),
    ("actors", [dict(car, wings=2)], "actors[0].wings"),
    ("actors", [dict(car, path=[{"arc": {"radius": 2, "angle_deg": 90}}])], "actors[0].path[0].arc.radius"),
    ("actors", [dict(car, path=[{"straight": 5}, {"stop": "auto"}, {"straight": 5}])], "actors[0].path[1].stop"),
    ("actors", [dict(car, speed={"max": 9})], "actors[0].speed.max"),
    ("actors", [{k: v for k, v in car.items() if k != "speed"}], "actors[0].speed"),
    ("actors", [dict(car, model="no-such.glb")], "actors[0].model"),
    ("actors", [dict(car, **{"class": "sky"})], "actors[0].class"),
    ("actors", [dict(car, start_time_s=-1)], "actors[0].start_time_s"),
    ("actors", [dict(walker, points=[[0, 0]])], "actors[0].points"),
    ("actors", [dict(walker, points=[[0, 0], [0, 0]])], "actors[0].points[1]"),
    ("actors", [dict(walker, walking_speed=9)], "actors[0].walking_speed"),
    ("actors", [dict(walker, gait_bob_m=1)], "actors[0].gait_bob_m"),
    ("actors", [dict(walker, path=[{"straight": 1}])], "actors[0].path"),
    ("actors", [dict(walker, points=[[28, 0], [28, 3]], start_time_s=100)], "actors[0]"),
]
for i, (path, value, fragment) in enumerate(actor_mutations):
    doc = copy.deepcopy(scenario)
    set_path(doc, path, value)
    name = "actor-%03d.yaml" % i
    add(name, 2, fragment, "scenario show " + write("scenario", name, yaml.safe_dump(doc, sort_keys=False)))

# Route forms: a path instead of waypoints, with bad manoeuvres.
route = {k: v for k, v in scenario.items() if k != "waypoints"}
route["start"] = {"x": 27, "y": 0, "yaw_deg": 0}
path_mutations = [
    ("path[0].straight", -5), ("path[0].straight", 0), ("path[0].straight", 1e9), ("path[0].straight", "x"),
    ("path[0]", {"teleport": 5}), ("path[0]", {"arc": {"radius": 0, "angle_deg": 90}}),
    ("path[0]", {"arc": {"radius": 6}}), ("path[0]", {"arc": {"steering_deg": 90, "length": 4}}),
    ("path[0]", {"stop": -1}), ("path[0]", {"stop": 1e12}), ("path[0]", {"stop": "soon"}),
    ("path[0]", {"reverse": {"length": -3}}), ("path[0]", {"reverse": {"length": 3, "max_speed": -1}}),
    ("path[0]", {"straight": 5, "arc": 3}), ("path", []), ("path", "forward"),
    ("start.x", "x"), ("start.yaw_deg", "north"), ("start", [0, 0]),
    ("start", {"x": 5000, "y": 0, "yaw_deg": 0}), ("start", {"x": 27, "y": -3000, "yaw_deg": 90}),
]
for i, (path, value) in enumerate(path_mutations):
    doc = copy.deepcopy(route)
    doc["path"] = [{"straight": 5}, {"arc": {"radius": -6, "angle_deg": 45}}]
    set_path(doc, path, value)
    name = "route-%03d.yaml" % i
    field = path.split("[")[0] if not path.startswith("path") else "path"
    if path.startswith("start."):
        field = path
    if isinstance(value, dict) and value.get("x") in (5000, 27) and "yaw_deg" in value:
        field = "on the scene's ground"  # a start off the map: the path leaves the ground at t = 0
    add(name, 2, field, "scenario show " + write("scenario", name, yaml.safe_dump(doc, sort_keys=False)))
# Both route forms at once, and none.
doc = copy.deepcopy(route)
doc["path"] = [{"straight": 5}]
doc["waypoints"] = scenario["waypoints"]
add("route-both.yaml", 2, "waypoints", "scenario show " + write("scenario", "route-both.yaml", yaml.safe_dump(doc, sort_keys=False)))
doc = copy.deepcopy(route)
add("route-none.yaml", 2, "path", "scenario show " + write("scenario", "route-none.yaml", yaml.safe_dump(doc, sort_keys=False)))
# Not YAML, not a map, a duplicate key, empty.
for name, text, fragment in [
    ("text-notyaml.yaml", "name: [unclosed\n", "text-notyaml.yaml"),
    ("text-list.yaml", "- 1\n- 2\n", "text-list.yaml"),
    ("text-empty.yaml", "", "text-empty.yaml"),
    ("text-duplicate.yaml", yaml.safe_dump(scenario, sort_keys=False) + "seed: 5\n", "seed"),
    ("text-binary.yaml", "\x00\x01\x02\xff", "text-binary.yaml"),
    # A complex key (the scenario fuzzer's first finding: yaml-cpp's bad conversion escaped).
    ("text-complex-key.yaml", "? [a, b]\n: 1\n" + yaml.safe_dump(scenario, sort_keys=False), "as a key"),
    ("text-complex-manoeuvre.yaml", yaml.safe_dump({k: v for k, v in route.items()}, sort_keys=False)
     + "path:\n  - ? [straight]\n    : 5\n", "path[0]"),
]:
    add(name, 2, fragment, "scenario show " + write("scenario", name, text))

# ---- glTF scenes: `vilivo scenario show` of a scenario on the broken scene ----
# The base scene is an 80 m square of drivable ground with a texture (tex.png) and a wall, its
# geometry in base.bin; each case breaks one thing in a copy of its JSON (or a .glb, or the bytes).
import base64
import struct
import zlib


def png_bytes(width, height, rgb):
    rows = b"".join(b"\0" + bytes(rgb) * width for _ in range(height))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def gltf_base(positions):
    """Ground (vertices 0-3, with uv) and wall (4-7); the indices of both, then 6 out of range."""
    pos = struct.pack("<%df" % (3 * len(positions)), *[c for p in positions for c in p])  # 96 bytes
    uv = struct.pack("<8f", 0, 0, 1, 0, 1, 1, 0, 1)                                      # 32
    idx = struct.pack("<12H", 0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3)                        # 24
    bad_idx = struct.pack("<6H", 4, 5, 6, 4, 6, 7)                                        # 12
    data = pos + uv + idx + bad_idx
    doc = {
        "asset": {"version": "2.0", "generator": "scripts/make_bad_corpus.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "ground", "mesh": 0}, {"name": "wall", "mesh": 1}],
        "meshes": [
            {"name": "ground_mesh", "extras": {"vilivo_class": "drivable_ground"},
             "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]},
            {"name": "wall_mesh", "extras": {"vilivo_class": "wall"},
             "primitives": [{"attributes": {"POSITION": 3}, "indices": 4}]},
        ],
        "materials": [{"name": "asphalt", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}],
        "images": [{"uri": "tex.png"}],
        "buffers": [{"uri": "base.bin", "byteLength": len(data)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},    # 0 ground positions
            {"buffer": 0, "byteOffset": 96, "byteLength": 32},   # 1 ground uv
            {"buffer": 0, "byteOffset": 128, "byteLength": 12},  # 2 ground indices
            {"buffer": 0, "byteOffset": 48, "byteLength": 48},   # 3 wall positions
            {"buffer": 0, "byteOffset": 140, "byteLength": 12},  # 4 wall indices
            {"buffer": 0, "byteOffset": 152, "byteLength": 12},  # 5 indices out of range
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-40, -40, 0], "max": [40, 40, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
            {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-40, 30, 0], "max": [40, 30, 3]},
            {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
    }
    return doc, data


GROUND_AND_WALL = [(-40, -40, 0), (40, -40, 0), (40, 40, 0), (-40, 40, 0),
                   (-40, 30, 0), (40, 30, 0), (40, 30, 3), (-40, 30, 3)]
gltf_doc, gltf_data = gltf_base(GROUND_AND_WALL)
gdir = os.path.join(OUT, "gltf")
os.makedirs(gdir, exist_ok=True)
with open(os.path.join(gdir, "base.bin"), "wb") as f:
    f.write(gltf_data)
with open(os.path.join(gdir, "tex.png"), "wb") as f:
    f.write(png_bytes(4, 4, (90, 90, 90)))
with open(os.path.join(gdir, "not-an-image.png"), "w") as f:
    f.write("this is text, not a PNG\n")
nan_data = bytearray(gltf_data)
nan_data[4:8] = struct.pack("<f", float("nan"))
with open(os.path.join(gdir, "nan.bin"), "wb") as f:
    f.write(bytes(nan_data))
# Files beside the scene's folder that a URI with '..' would reach (refused, not missing).
with open(os.path.join(OUT, "outside.bin"), "wb") as f:
    f.write(gltf_data)
with open(os.path.join(OUT, "outside.png"), "wb") as f:
    f.write(png_bytes(4, 4, (255, 0, 0)))
with open(os.path.join(gdir, "short.bin"), "wb") as f:
    f.write(gltf_data[:100])
gltf_scenario = {k: v for k, v in scenario.items() if k not in ("waypoints", "scene", "rig")}
gltf_scenario["rig"] = "../../../../scenes/rigs/default-640x400.yaml"
gltf_scenario["start"] = {"x": 0, "y": 0, "yaw_deg": 0}
gltf_scenario["path"] = [{"straight": 3}]
gltf_scenario["speed"] = {"max": 1.0}


def gltf_case(name, fragment, mutate=None, text=None, raw=None, ext="gltf"):
    scene = "%s.%s" % (name, ext)
    if raw is not None:
        with open(os.path.join(gdir, scene), "wb") as f:
            f.write(raw)
    elif text is not None:
        with open(os.path.join(gdir, scene), "w") as f:
            f.write(text)
    else:
        doc = copy.deepcopy(gltf_doc)
        mutate(doc)
        with open(os.path.join(gdir, scene), "w") as f:
            json.dump(doc, f, indent=1)
    sc = dict(gltf_scenario, scene=scene, name=name)
    add("gltf-" + name, 2, fragment, "scenario show " + write("gltf", name + ".yaml", yaml.safe_dump(sc, sort_keys=False)))


def setter(path, value):
    return lambda d: set_path(d, path, value)


# The valid base scene first (so that a case's failure is its fault's): it must pass.
gltf_case("valid", "", setter("asset.generator", "scripts/make_bad_corpus.py"))
cases[-1] = cases[-1][:1] + (0,) + cases[-1][2:]
gltf_cases = [
    ("not-json", "not-json.gltf", None, "{ \"asset\": [", None),
    ("empty-file", "empty-file.gltf", None, "", None),
    ("binary-garbage", "binary-garbage.glb", None, None, b"glTF\x02\x00\x00\x00\xff\xff\xff\x7f" + b"\x00" * 40),
    ("truncated-glb", "truncated-glb.glb", None, None, b"glTF\x02\x00\x00\x00\x00\x10\x00\x00JSON"),
    ("no-asset", "asset", setter("asset", DELETE), None, None),
    ("version-1", "asset.version", setter("asset.version", "1.0"), None, None),
    ("buffer-outside", "inside the scene's folder", setter("buffers[0].uri", "../outside.bin"), None, None),
    ("buffer-absolute", "/etc/passwd", setter("buffers[0].uri", "/etc/passwd"), None, None),
    ("buffer-missing", "missing.bin", setter("buffers[0].uri", "missing.bin"), None, None),
    ("buffer-short", "short.bin", setter("buffers[0].uri", "short.bin"), None, None),
    ("buffer-bad-base64", "buffer", setter("buffers[0].uri", "data:application/octet-stream;base64,@@@@"), None, None),
    ("buffer-length-huge", "requestedBytes", setter("buffers[0].byteLength", 10 ** 15), None, None),
    ("view-past-buffer", "bufferView", setter("bufferViews[4].byteLength", 4000), None, None),
    ("view-bad-buffer", "buffer", setter("bufferViews[0].buffer", 7), None, None),
    ("accessor-past-view", "accessor", setter("accessors[0].count", 400), None, None),
    ("accessor-bad-view", "bufferView", setter("accessors[0].bufferView", 99), None, None),
    ("accessor-type", "POSITION", setter("accessors[0].type", "VEC2"), None, None),
    ("accessor-component", "POSITION", setter("accessors[0].componentType", 5121), None, None),
    ("accessor-count-huge", "count", setter("accessors[0].count", 2 ** 40), None, None),
    ("index-out-of-range", "index", setter("accessors[2].bufferView", 5), None, None),
    ("indices-not-whole", "TRIANGLES", setter("accessors[2].count", 5), None, None),
    ("indices-float", "indices", setter("accessors[2].componentType", 5126), None, None),
    ("position-nan", "finite", setter("buffers[0].uri", "nan.bin"), None, None),
    ("mode-points", "mode", setter("meshes[0].primitives[0].mode", 0), None, None),
    ("mode-unknown", "mode", setter("meshes[0].primitives[0].mode", 9), None, None),
    ("no-position", "POSITION", setter("meshes[0].primitives[0].attributes", {"TEXCOORD_0": 1}), None, None),
    ("texcoord-1", "texCoord", setter("materials[0].pbrMetallicRoughness.baseColorTexture.texCoord", 1), None, None),
    ("no-class", "vilivo_class", setter("meshes[1].extras", DELETE), None, None),
    ("unknown-class", "spaceship", setter("meshes[1].extras.vilivo_class", "spaceship"), None, None),
    ("class-number", "vilivo_class", setter("meshes[1].extras.vilivo_class", 4), None, None),
    ("texture-missing", "tex-gone.png", setter("images[0].uri", "tex-gone.png"), None, None),
    ("texture-outside", "inside the scene's folder", setter("images[0].uri", "../outside.png"), None, None),
    ("texture-not-image", "not-an-image.png", setter("images[0].uri", "not-an-image.png"), None, None),
    ("texture-bad-index", "texture", setter("materials[0].pbrMetallicRoughness.baseColorTexture.index", 5), None, None),
    ("image-bad-index", "image", setter("textures[0].source", 3), None, None),
    ("material-bad-index", "material", setter("meshes[0].primitives[0].material", 4), None, None),
    ("roughness-above-one", "roughnessFactor", setter("materials[0].pbrMetallicRoughness.roughnessFactor", 2.5), None, None),
    ("roughness-negative", "roughnessFactor", setter("materials[0].pbrMetallicRoughness.roughnessFactor", -0.1), None, None),
    ("node-bad-mesh", "mesh", setter("nodes[1].mesh", 9), None, None),
    ("node-cycle", "cycle", setter("nodes[1].children", [1]), None, None),
    ("node-matrix-15", "matrix", setter("nodes[1].matrix", [1] * 15), None, None),
    ("node-scale-zero", "scale", setter("nodes[1].scale", [0, 0, 0]), None, None),
    ("node-rotation-nan", "rotation", setter("nodes[1].rotation", [0, 0, 0, "x"]), None, None),
    ("scene-bad-index", "scene", setter("scene", 4), None, None),
    ("scene-bad-node", "node", setter("scenes[0].nodes", [0, 12]), None, None),
    ("no-scenes", "scene", setter("scenes", []), None, None),
    ("no-scenes-no-nodes", "triangle", lambda d: (d.update({"scenes": [], "nodes": []}), d.pop("scene")), None, None),
    ("no-ground", "drivable ground", setter("scenes[0].nodes", [1]), None, None),
    ("extension-required", "KHR_draco_mesh_compression",
     setter("extensionsRequired", ["KHR_draco_mesh_compression"]), None, None),
    ("spot-light", "spot", lambda d: (d.update({"extensionsUsed": ["KHR_lights_punctual"],
                                                 "extensions": {"KHR_lights_punctual": {"lights": [{"type": "spot", "spot": {}}]}}}),
                                       d["nodes"].append({"name": "lamp", "extensions": {"KHR_lights_punctual": {"light": 0}}}),
                                       d["scenes"][0]["nodes"].append(2)), None, None),
]
for name, fragment, mutate, text, raw in gltf_cases:
    ext = "glb" if raw is not None else "gltf"
    gltf_case(name, fragment, mutate, text, raw, ext)

# ---- rigs: `vilivo calib check FILE` ----
rig = load("scenes/rigs/default-640x400.yaml")
rig_mutations = [
    ("cameras[0].body_mask_px", [[0, 0], [10, 0]]), ("cameras[0].body_mask_px", "bumper"),
    ("cameras[0].body_mask_px", [[0, 0], [1e6, 0], [0, 10]]), ("cameras[0].body_mask_px", [[0, 0], [10, 0], ["a", 5]]),
    ("cameras[0].body_mask_px", [[0, 0], [10, 0], [5]]),
    ("vehicle.wheelbase", 0), ("vehicle.wheelbase", -2.85), ("vehicle.wheelbase", "long"),
    ("vehicle.track", 0), ("vehicle.length", -1), ("vehicle.width", 0), ("vehicle.rear_overhang", -1),
    ("vehicle.max_steering_angle_deg", 0), ("vehicle.max_steering_angle_deg", 95),
    ("vehicle", DELETE), ("cameras", []), ("cameras", "four"), ("name", [1, 2]),
    ("cameras[0].name", "../x"), ("cameras[0].name", "a/b"), ("cameras[0].name", ""),
    ("cameras[1].name", "front"), ("cameras[0].model", "pinhole_magic"), ("cameras[0].model", DELETE),
    ("cameras[0].resolution", [0, 400]), ("cameras[0].resolution", [640]), ("cameras[0].resolution", [-640, 400]),
    ("cameras[0].resolution", [640000, 400000]), ("cameras[0].resolution", "640x400"),
    ("cameras[0].fov_deg", 0), ("cameras[0].fov_deg", 400), ("cameras[0].fov_deg", -190),
    ("cameras[0].intrinsics", DELETE), ("cameras[0].intrinsics.k1", "x"), ("cameras[0].intrinsics.k1", 0),
    ("cameras[0].intrinsics.k1", -169.0), ("cameras[0].intrinsics.aspect_ratio", 0),
    ("cameras[0].intrinsics.unknown", 1),
    ("cameras[0].T_B_C", DELETE), ("cameras[0].T_B_C.quaternion_xyzw", [0, 0, 0, 0]),
    ("cameras[0].T_B_C.quaternion_xyzw", [0, 0, 1]), ("cameras[0].T_B_C.quaternion_xyzw", "up"),
    ("cameras[0].T_B_C.translation", [1, 2]), ("cameras[0].T_B_C.translation", ["a", 0, 0]),
    ("cameras[0].T_B_C.translation", [1e300, 0, 0]), ("cameras[0].unknown_key", 3),
]
numeric_rig = ["vehicle.wheelbase", "vehicle.track", "vehicle.length", "vehicle.width", "vehicle.rear_overhang",
               "vehicle.max_steering_angle_deg", "cameras[0].fov_deg", "cameras[0].intrinsics.k1",
               "cameras[0].intrinsics.k2", "cameras[0].intrinsics.cx_offset", "cameras[0].intrinsics.aspect_ratio"]
for path in numeric_rig:
    for value in (float("nan"), [1, 2]):
        rig_mutations.append((path, value))
# A floor calibration's ground homography kept in the rig (docs/rig-format.md), broken.
K_u = {"fx": 320.0, "fy": 320.0, "cx": 320.0, "cy": 200.0}
H_ok = [[-0.002, 0.0003, 1.9], [0.0001, 0.0046, -2.2], [0.0, 0.0012, 1.0]]
rig_mutations += [
    ("cameras[0].ground_homography", "flat"),
    ("cameras[0].ground_homography", {"undistorted": K_u}),
    ("cameras[0].ground_homography", {"undistorted": K_u, "H_ground_from_undistorted": [[1, 0, 0], [0, 1, 0], [0, 0, 0]]}),
    ("cameras[0].ground_homography", {"undistorted": K_u, "H_ground_from_undistorted": H_ok[:2]}),
    ("cameras[0].ground_homography", {"undistorted": dict(K_u, fx=0), "H_ground_from_undistorted": H_ok}),
    ("cameras[0].ground_homography", {"undistorted": K_u, "H_ground_from_undistorted": H_ok, "scale": 2}),
    ("cameras[0].ground_homography", {"undistorted": K_u, "H_ground_from_undistorted": [[1, 0, "x"]] + H_ok[1:]}),
]
for i, (path, value) in enumerate(rig_mutations):
    doc = copy.deepcopy(rig)
    set_path(doc, path, value)
    field = path.replace("[0]", "").replace("[1]", "")
    leaf = field.split(".")[-1]
    name = "rig-%03d.yaml" % i
    add(name, 2, leaf, "calib check " + write("rig", name, yaml.safe_dump(doc, sort_keys=False)))
many = copy.deepcopy(rig)
many["cameras"] = [dict(copy.deepcopy(rig["cameras"][i % 4]), name="cam%03d" % i) for i in range(100)]
add("rig-100-cameras.yaml", 2, "at most 64 cameras",
    "calib check " + write("rig", "rig-100-cameras.yaml", yaml.safe_dump(many, sort_keys=False)))
for name, text, fragment in [
    ("rig-notyaml.yaml", "cameras: [\n", "rig-notyaml.yaml"),
    ("rig-empty.yaml", "", "rig-empty.yaml"),
    ("rig-duplicate.yaml", yaml.safe_dump(rig, sort_keys=False) + "name: twice\n", "name"),
    # The rig fuzzer's finding: a complex key escaped as yaml-cpp's bad conversion.
    ("rig-complex-key.yaml", "? [a]\n: 1\n" + yaml.safe_dump(rig, sort_keys=False), "as a key"),
]:
    add(name, 2, fragment, "calib check " + write("rig", name, text))

# ---- trajectories: `vilivo eval --gt GOOD --est BAD` ----
good = "# timestamp tx ty tz qx qy qz qw\n" + "".join(
    "%.2f %.3f 0 0 0 0 0 1\n" % (0.1 * i, 0.05 * i) for i in range(60))
gt = write("tum", "good.tum", good)
tum_cases = [
    ("tum-short-line.tum", "0.0 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0\n"),
    ("tum-text.tum", "0.0 1 2 3 0 0 0 1\nzero one two three 0 0 0 1\n"),
    ("tum-nan.tum", "0.0 1 2 3 0 0 0 1\n0.1 nan 2 3 0 0 0 1\n"),
    ("tum-inf.tum", "0.0 1 2 3 0 0 0 1\n0.1 inf 2 3 0 0 0 1\n"),
    ("tum-huge.tum", "0.0 1 2 3 0 0 0 1\n0.1 1e300 2 3 0 0 0 1\n0.2 1 2 3 0 0 0 1\n"),
    ("tum-backwards.tum", "0.2 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0 1\n"),
    ("tum-repeated.tum", "0.1 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0 1\n"),
    ("tum-zero-quaternion.tum", "0.0 1 2 3 0 0 0 0\n0.1 1 2 3 0 0 0 1\n"),
    ("tum-empty.tum", ""),
    ("tum-comments.tum", "# nothing here\n# at all\n"),
    ("tum-extra.tum", "0.0 1 2 3 0 0 0 1 9\n"),
    ("tum-binary.tum", "\x00\x01\xff\xfe"),
    ("tum-disjoint.tum", "".join("%.2f 0 0 0 0 0 0 1\n" % (100 + 0.1 * i) for i in range(20))),
]
for name, text in tum_cases:
    est = write("tum", name, text)
    add(name, 2, name, "eval --gt %s --est %s -o {out}/metrics.json" % (gt, est))

# ---- CSM scans: `vilivo scan-match GOOD BAD` ----
scan = {"nrays": 5, "min_theta": -0.2, "max_theta": 0.2, "theta": [-0.2, -0.1, 0.0, 0.1, 0.2],
        "readings": [2.0, 2.1, 2.2, 2.1, 2.0], "valid": [1, 1, 1, 1, 1],
        "odometry": [0, 0, 0], "estimate": [None, None, None], "true_pose": [None, None, None],
        "timestamp": [1, 0]}
ref = write("csm", "good.json", json.dumps(scan) + "\n")
csm_mutations = [
    ("nrays", -1), ("nrays", 2.5), ("nrays", "five"), ("nrays", 2000000), ("nrays", DELETE), ("nrays", 6),
    ("theta", [0.2, 0.1, 0.0, -0.1, -0.2]), ("theta", [0, 0, 0, 0, 0]), ("theta", "all"),
    ("theta[2]", "x"), ("theta[2]", None), ("readings", [1, 2]), ("readings[1]", -1), ("readings[1]", "far"),
    ("readings[1]", None), ("valid", [1, 1]), ("valid[0]", "yes"), ("valid[0]", 0.5),
    ("odometry", [1, 2]), ("odometry", "origin"), ("timestamp", [1]), ("timestamp", "now"),
]
for i, (path, value) in enumerate(csm_mutations):
    doc = copy.deepcopy(scan)
    set_path(doc, path, value)
    name = "csm-%03d.json" % i
    field = path.split("[")[0]
    sens = write("csm", name, json.dumps(doc) + "\n")
    add(name, 2, field, "scan-match %s %s" % (ref, sens))
for name, text in [("csm-overflow.json", '{"nrays": 1, "theta": [77777e777777777777], "readings": [1], "valid": [1]}'),
                   ("csm-notjson.json", "{nrays: 3"), ("csm-list.json", "[1, 2, 3]\n"), ("csm-empty.json", "")]:
    add(name, 2, name, "scan-match %s %s" % (ref, write("csm", name, text)))

# ---- surround-view tool calibrations: `vilivo calib import --opencv-fisheye ... --layout` ----
layout = {
    "m_per_px": 0.01, "size_px": [1200, 1600], "car_px": {"left": 500, "right": 700, "top": 550, "bottom": 1050},
    "cameras": {
        "front": {"projected_size_px": [1200, 550], "placement": "as_is", "offset_px": [0, 0]},
        "rear": {"projected_size_px": [1200, 550], "placement": "rotate_180", "offset_px": [0, 1050]},
        "left": {"projected_size_px": [1600, 500], "placement": "transpose_flip_rows", "offset_px": [0, 0]},
        "right": {"projected_size_px": [1600, 500], "placement": "transpose_flip_columns", "offset_px": [700, 0]},
    },
    "vehicle": {"wheelbase": 2.7, "track": 1.55, "length": 4.65, "width": 1.85, "rear_overhang": 0.75,
                "max_steering_angle_deg": 35},
}
write("layout", "good.yaml", yaml.safe_dump(layout, sort_keys=False))


def opencv_yaml(k=(300.0, 0.0, 480.0, 0.0, 320.0, 330.0, 0.0, 0.0, 1.0), d=(-0.04, 0.02, -0.02, 0.008),
                res=(960, 640), p=(-0.7, -2.5, 700.0, -0.3, -2.5, 640.0, -0.0006, -0.0045, 1.0),
                scale=(0.7, 0.8), shift=(-150.0, -100.0), drop=None, text=None):
    if text is not None:
        return text
    def mat(name, rows, cols, dt, data):
        if name == drop:
            return ""
        return "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: %s\n   data: [ %s ]\n" % (
            name, rows, cols, dt, ", ".join(repr(float(x)) if dt != "i" else str(int(x)) for x in data))
    return ("%YAML:1.0\n---\n" + mat("camera_matrix", 3, 3, "d", k) + mat("dist_coeffs", 4, 1, "d", d) +
            mat("resolution", 2, 1, "i", res) + mat("project_matrix", 3, 3, "d", p) + mat("scale_xy", 2, 1, "f", scale) +
            mat("shift_xy", 2, 1, "f", shift))


for cam in ("front", "rear", "left", "right"):
    write("opencv", cam + ".yaml", opencv_yaml())
others = "rear={bad}/opencv/rear.yaml,left={bad}/opencv/left.yaml,right={bad}/opencv/right.yaml"


def import_args(front, layout_file):
    return "calib import --opencv-fisheye front=%s,%s --layout %s -o {out}/rig.yaml" % (front, others, layout_file)


layout_mutations = [
    ("m_per_px", 0), ("m_per_px", "cm"), ("size_px", [1200]), ("size_px", [1200, -5]), ("size_px", [1200.5, 1600]),
    ("car_px.left", 800), ("car_px.top", 5000), ("car_px", DELETE), ("car_px.middle", 3),
    ("cameras", {}), ("cameras.front.placement", "mirror"), ("cameras.front.placement", DELETE),
    ("cameras.front.offset_px", [0]), ("cameras.front.projected_size_px", "big"), ("cameras.front.extra", 1),
    ("cameras.front", DELETE), ("vehicle.wheelbase", -1), ("vehicle", DELETE), ("unknown", 1),
]
for i, (path, value) in enumerate(layout_mutations):
    doc = copy.deepcopy(layout)
    set_path(doc, path, value)
    field = {"car_px.middle": "car_px.middle", "cameras.front.extra": "cameras.front.extra",
             "cameras.front": "cameras.front", "vehicle": "vehicle", "car_px": "car_px"}.get(path, path)
    if path == "car_px.left":
        field = "car_px"
    name = "layout-%03d.yaml" % i
    add(name, 2, field.split(".")[0] if path in ("size_px",) else field,
        import_args("{bad}/opencv/front.yaml", write("layout", name, yaml.safe_dump(doc, sort_keys=False))))
opencv_cases = [
    ("no-camera-matrix", "camera_matrix", dict(drop="camera_matrix")),
    ("no-project-matrix", "project_matrix", dict(drop="project_matrix")),
    ("no-shift", "shift_xy", dict(drop="shift_xy")),
    ("skew", "camera_matrix", dict(k=(300.0, 2.0, 480.0, 0.0, 320.0, 330.0, 0.0, 0.0, 1.0))),
    ("negative-focal", "camera_matrix", dict(k=(-300.0, 0.0, 480.0, 0.0, 320.0, 330.0, 0.0, 0.0, 1.0))),
    ("five-coefficients", "dist_coeffs", dict(d=(0.1, 0.0, 0.0, 0.0, 0.0))),
    ("resolution-huge", "resolution", dict(res=(96000, 64000))),
    ("singular-projection", "project_matrix", dict(p=(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 0.0))),
    ("zero-scale", "scale_xy", dict(scale=(0.0, 0.8))),
    ("not-yaml", "not-yaml.yaml", dict(text="camera_matrix: [unclosed\n")),
    # The calibration fuzzer's findings with OpenCV's FileStorage parser (replaced since by yaml-cpp):
    # a matrix of a billion rows (cv::read allocated 8 GB before reading the data), an empty key
    # (std::length_error), a list at the top (cv::Exception); a hang is in the fuzzer's corpus.
    ("rows-huge", "camera_matrix", dict(text="%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 1000000000\n"
                                               "   cols: 1\n   dt: d\n   data: [ 1.0 ]\n")),
    ("empty-key", "shift_xy", dict(text=opencv_yaml().replace("shift_xy: !!opencv-matrix\n   rows: 2\n   cols: 1\n   dt: f\n"
                                                             "   data: [ -150.0, -100.0 ]\n",
                                                             "shift_xy: !!opencv-matrix\n   rows: 1\n   cols: 1\n"
                                                             "   : [ -0.04, 0.02, -0.02, 0.008 0 ]\n"))),
    ("top-level-list", "top-level-list.yaml", dict(text="%YAML:1.0\n---\n- 1\n- 2\n")),
    # OpenCV's parser looped forever on this one (55 bytes); yaml-cpp names the line.
    ("parser-hang", "parser-hang.yaml", dict(text="%YAML:1.0\n---x:\n    - 700\n 2  - 0\nvehicle:\n  wheels: \n")),
    ("empty", "empty.yaml", dict(text="")),
]
for name, fragment, kw in opencv_cases:
    add("opencv-" + name, 2, fragment,
        import_args(write("opencv", name + ".yaml", opencv_yaml(**kw)), "{bad}/layout/good.yaml"))
add("opencv-missing-file", 2, "no-such.yaml", import_args("{bad}/opencv/no-such.yaml", "{bad}/layout/good.yaml"))
add("opencv-pair-without-camera", 2, "--opencv-fisheye",
    "calib import --opencv-fisheye {bad}/opencv/front.yaml --layout {bad}/layout/good.yaml -o {out}/rig.yaml")
add("opencv-no-placement", 2, "cameras.spare",
    "calib import --opencv-fisheye spare={bad}/opencv/front.yaml --layout {bad}/layout/good.yaml -o {out}/rig.yaml")

# ---- recordings: `vilivo dataset import RECORDING --rig RIG --can CAN -o OUT` ----
rec = os.path.join(OUT, "recording")
for cam in ("front", "rear", "left", "right"):
    os.makedirs(os.path.join(rec, cam), exist_ok=True)
    for t in ("1700000000.000", "1700000000.100"):
        with open(os.path.join(rec, cam, t + ".png"), "wb") as f:
            f.write(png_bytes(640, 400, (64, 64, 64)))
rig_file = "scenes/rigs/default-640x400.yaml"
can_cases = [
    ("can-no-speed", "wheel_speed", "time,speed,yaw_rate\n1700000000,1,0\n"),
    ("can-no-steering", "steering_angle", "time,wheel_speed\n1700000000,1\n"),
    ("can-no-time", "time", "t,wheel_speed,yaw_rate\n1700000000,1,0\n"),
    ("can-text", "wheel_speed", "time,wheel_speed,yaw_rate\n1700000000,fast,0\n"),
    ("can-nan", "yaw_rate", "time,wheel_speed,yaw_rate\n1700000000,1,nan\n"),
    ("can-backwards", "time", "time,wheel_speed,yaw_rate\n1700000000.2,1,0\n1700000000.1,1,0\n"),
    ("can-short", "time", "time,wheel_speed,yaw_rate\n1699999999,1,0\n1699999999.5,1,0\n"),
    ("can-empty", "can-empty.csv", ""),
    ("can-header-only", "CAN messages", "time,wheel_speed,yaw_rate\n"),
    ("can-huge-speed", "wheel_speed", "time,wheel_speed,yaw_rate\n1699999999,1e300,0\n1700000001,1,0\n"),
]
for name, fragment, text in can_cases:
    path = write("recording", name + ".csv", text)
    add(name, 2, fragment, "dataset import {bad}/recording --rig %s --can %s -o {out}/ds" % (rig_file, path))
add("recording-missing", 2, "no-such-recording",
    "dataset import {bad}/no-such-recording --rig %s --can {bad}/recording/can-no-speed.csv -o {out}/ds" % rig_file)
add("recording-no-camera-folder", 2, "front",
    "dataset import {bad}/tum --rig %s --can {bad}/recording/can-no-speed.csv -o {out}/ds" % rig_file)

# ---- command lines ----
lot = "tests/data/e2e/lot-10s.yaml"
for i, (args, code, fragment) in enumerate([
    ("experiment %s --resolution 0x200 -o {out}" % lot, 2, "--resolution"),
    ("experiment %s --resolution 320 -o {out}" % lot, 2, "--resolution"),
    ("experiment %s --resolution axb -o {out}" % lot, 2, "--resolution"),
    ("experiment %s --resolution 99999x99999 -o {out}" % lot, 2, "--resolution"),
    ("experiment %s --frames 5:2 -o {out}" % lot, 2, "--frames"),
    ("experiment %s --frames a:b -o {out}" % lot, 2, "--frames"),
    ("experiment %s --run ../x -o {out}" % lot, 2, "--run"),
    ("experiment %s --name a/b -o {out}" % lot, 2, "--name"),
    ("experiment %s --modes scan,warp -o {out}" % lot, 105, "warp"),
    ("experiment %s --segmenter magic -o {out}" % lot, 105, "--segmenter"),
    ("experiment %s --noise-preset gentle -o {out}" % lot, 105, "--noise-preset"),
    ("experiment %s --fusion average -o {out}" % lot, 105, "--fusion"),
    ("experiment %s --renderer povray -o {out}" % lot, 2, "--renderer"),
    ("experiment {bad}/no-such.yaml -o {out}", 2, "no-such.yaml"),
    ("run {bad}/no-such-dataset -o {out}", 2, "no-such-dataset"),
    ("run {bad}/tum -o {out}", 2, "{bad}/tum"),
    ("sim %s -o {out}/sim --resolution 10x10000" % lot, 2, "--resolution"),
    ("scenario show", 106, "SCENARIO"),
    ("calib check", 106, "RIG"),
    ("segmenter fit %s --rounds 500" % lot, 105, "--rounds"),
    ("segmenter errors {bad}/csm", 2, "{bad}/csm"),
    ("dataset verify {bad}/no-such-dataset", 2, "no-such-dataset"),
    ("dataset verify {bad}/tum", 2, "{bad}/tum"),
    ("eval --gt {bad}/tum/good.tum --est {bad}/tum/good.tum -o {bad}/tum/good.tum", 2, "-o"),
    ("eval --gt {bad}/tum/good.tum --est {bad}/tum/good.tum --align mirror -o {out}/m.json", 105, "--align"),
    ("teleport", 2, "teleport"),
    ("--simd-target avx9 calib show %s" % rig_file, 2, "avx9"),
    ("--simd-target neon9 scenario show %s" % lot, 2, "--simd-target"),
    ("experiment %s --sweep perturbations.dropouts.rate -o {out}" % lot, 2, "--sweep"),
    ("experiment %s --sweep perturbations.dropouts.rate=0:0.2:1 -o {out}" % lot, 2, "--sweep"),
    ("experiment %s --sweep perturbations.dropouts.rate=0:x:3 -o {out}" % lot, 2, "--sweep"),
    ("experiment %s --sweep perturbations.dropouts.rate=0:2:3 -o {out}" % lot, 2, "perturbations.dropouts.rate"),
    ("experiment %s --sweep waypoints.points[9]=0:1:2 -o {out}" % lot, 2, "--sweep"),
    ("experiment %s --sweep speed.max.fast=0:1:2 -o {out}" % lot, 2, "--sweep"),
    ("experiment {bad}/tum --sweep speed.max=0.5:1:2 -o {out}", 2, "--sweep"),
]):
    add("cli-%03d" % i, code, fragment, args)

with open(os.path.join(OUT, "cases.tsv"), "w") as f:
    f.write("# name\texit code\tmessage fragment\tvilivo arguments ({bad}: tests/data/bad, {out}: a scratch folder)\n")
    f.write("# Generated by scripts/make_bad_corpus.py; edit that, not this.\n")
    for c in cases:
        f.write("%s\t%d\t%s\t%s\n" % c)
print("%d cases in %s" % (len(cases), OUT))
