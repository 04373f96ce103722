# blender -b --python-exit-code 1 --python tests/cli/blender_import_glb.py -- FILE.glb JOINTS FRAMES
# Imports a GLB of the s2m writer with Blender's glTF importer and checks what a user gets: one
# armature with a bone per joint (named after the nodes), and, when there are frames, one action
# with a rotation curve per bone and a key per frame over frames 0 .. FRAMES-1. The importer places
# keys at t * scene.render.fps (an integer), so that is set from the file's time line first.
import json
import struct
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
path, joints, frames = argv[0], int(argv[1]), int(argv[2])


def fail(what):
    print(f"FAIL: {path}: {what}", file=sys.stderr)
    sys.exit(1)


with open(path, "rb") as f:
    data = f.read()
magic, version, _ = struct.unpack_from("<III", data, 0)
if magic != 0x46546C67 or version != 2:
    fail("not a GLB 2.0 file")
json_length, = struct.unpack_from("<I", data, 12)
doc = json.loads(data[20:20 + json_length])
node_names = sorted(n["name"] for n in doc["nodes"])

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
last_time = 0.0
if frames > 1:
    times = doc["accessors"][doc["animations"][0]["samplers"][0]["input"]]
    last_time = times["max"][0]
    scene.render.fps = max(1, round((times["count"] - 1) / last_time))
bpy.ops.import_scene.gltf(filepath=path)

armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
if len(armatures) != 1:
    fail(f"{len(armatures)} armatures, expected 1 (objects: {[(o.name, o.type) for o in bpy.data.objects]})")
arm = armatures[0]
bones = sorted(b.name for b in arm.data.bones)
if len(bones) != joints:
    fail(f"armature has {len(bones)} bones, expected {joints}")
if bones != node_names:
    fail(f"bone names {bones} differ from the node names {node_names}")

actions = [a for a in bpy.data.actions if a.fcurves]
if frames == 0:
    if actions:
        fail(f"a file without frames imported with actions {[a.name for a in actions]}")
    print(f"blender: {path}: armature '{arm.name}' with {len(bones)} bones, no animation")
    sys.exit(0)
if len(actions) != 1:
    fail(f"{len(actions)} actions, expected 1")
action = actions[0]
if arm.animation_data is None or arm.animation_data.action != action:
    fail("the action is not the armature's")
start, end = action.frame_range
# The last key at the last time times the whole frame rate (992.996 for CMU's frame time 0.0083333 at
# 120 fps), which rounds to the last frame; Blender widens the range of a single key to one frame.
want_end = last_time * scene.render.fps if frames > 1 else 1
if abs(start) > 1e-3 or abs(end - want_end) > 1e-3 or round(end) != max(frames - 1, 1):
    fail(f"action frame range ({start}, {end}), expected (0, {want_end:g}), i.e. frames 0 to {frames - 1}")
rotations = [c for c in action.fcurves if c.data_path.endswith("rotation_quaternion")]
if len(rotations) != 4 * joints:
    fail(f"{len(rotations)} quaternion curves, expected {4 * joints}")
short = [c.data_path for c in action.fcurves if len(c.keyframe_points) != frames]
if short:
    fail(f"curves without a key per frame: {short[:4]}")
print(f"blender: {path}: armature '{arm.name}' with {len(bones)} bones; action '{action.name}' frames "
      f"{start:g} to {end:g} at {scene.render.fps} fps, {len(action.fcurves)} curves")
