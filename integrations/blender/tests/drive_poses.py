"""Headless Blender half of tests/blender/addon.rs (run by it, not by hand):

    BLENDER_USER_SCRIPTS=SCRATCH blender -b --factory-startup --python-exit-code 1 \
        --python drive_poses.py -- ADDON_PARENT GLB SETUP POSES_JSON OUT_DIR BONE_DIR [BAD_SETUP...]

Installs the add-on from a zip of ADDON_PARENT/posespace through Blender's preferences, imports GLB
with Blender's glTF importer (its "Bone Dir" option BONE_DIR: with TEMPERANCE, Blender's default, the
setup import is given GLB for the joints' rest frames; with BLENDER it is not), tries each BAD_SETUP
(each must be refused with a report, never a traceback), imports SETUP, keys the bones at the poses
of POSES_JSON on frames 1..N, plays them back with frame_set and records for every frame the shape
key values and the evaluated mesh (armature and shape keys, world space, glTF axes), and renders the
first frames. Then it drops
the keys, sets the first poses by hand (a bone edit) and records the key values the depsgraph
handler set, draws the panel, switches the regions off and on, and saves and reopens the file. Writes OUT_DIR/result.json,
OUT_DIR/rest.f32 and OUT_DIR/posed.f32.
"""

import json
import os
import sys
import zipfile

import bpy
import numpy

args = sys.argv[sys.argv.index("--") + 1 :]
addon_parent, glb, setup_path, poses_path, out_dir, bone_dir = args[:6]
bad_setups = args[6:]
gltf_file = glb if bone_dir != "BLENDER" else ""

# Installed as a user would: the package zipped, installed and enabled through Blender's preferences
# (the caller points BLENDER_USER_SCRIPTS at a scratch folder).
archive = os.path.join(out_dir, "posespace.zip")
with zipfile.ZipFile(archive, "w") as z:
    for name in sorted(os.listdir(os.path.join(addon_parent, "posespace"))):
        if name.endswith(".py"):
            z.write(os.path.join(addon_parent, "posespace", name), "posespace/" + name)
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.preferences.addon_install(filepath=archive)
bpy.ops.preferences.addon_enable(module="posespace")
import posespace  # noqa: E402
from posespace import posespace_setup  # noqa: E402

# Enabling the add-on gave Blender's glTF importer back the numpy.bool alias it needs (numpy 1.24).
assert "bool" in numpy.__dict__

assert posespace.__file__.startswith(os.environ["BLENDER_USER_SCRIPTS"]), posespace.__file__
bpy.ops.import_scene.gltf(filepath=glb, bone_heuristic=bone_dir)
scene = bpy.context.scene
armature = next(o for o in scene.objects if o.type == "ARMATURE")
meshes = [o for o in scene.objects if o.type == "MESH"]
assert len(meshes) == 1, "the test mesh has one object"
mesh_obj = meshes[0]
bpy.context.view_layer.objects.active = armature

refusals = []
for bad in bad_setups:
    try:
        result = bpy.ops.import_scene.posespace_setup(filepath=bad, gltf_file=gltf_file)
        refusals.append({"file": bad, "result": sorted(result), "message": None})
    except RuntimeError as e:  # an operator's error report reaches Python as a RuntimeError
        refusals.append({"file": bad, "result": ["CANCELLED"], "message": str(e)})
regions_after_refusals = len(scene.posespace_regions)

result = bpy.ops.import_scene.posespace_setup(filepath=setup_path, gltf_file=gltf_file)
assert result == {"FINISHED"}, result
setups = posespace_setup.load_setups(setup_path)

with open(poses_path) as f:
    spec = json.load(f)
orders = spec["orders"]  # joint -> rotation order
poses = spec["poses"]  # per pose: joint -> {channel: degrees}
shapes = spec["shapes"]  # "mesh/target" names to read back


def pose_bones(pose, frame=None):
    for joint, channels in pose.items():
        pb = armature.pose.bones[joint]
        pb.rotation_mode = "QUATERNION"
        delta = posespace_setup.rotation_from_channels(channels, orders[joint])
        pb.rotation_quaternion = posespace.basis_from_delta(posespace.scene_bone_frame(scene, joint), delta)
        if frame is not None:
            pb.keyframe_insert("rotation_quaternion", frame=frame)


def key_values():
    blocks = mesh_obj.data.shape_keys.key_blocks
    return [blocks[s.rpartition("/")[2]].value for s in shapes]


def evaluated_positions():
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = mesh_obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    co = numpy.empty(len(mesh.vertices) * 3, dtype=numpy.float64)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    co = co.reshape(-1, 3)
    m = numpy.array(evaluated.matrix_world)
    world = co @ m[:3, :3].T + m[:3, 3]
    # Blender's Z-up to glTF's Y-up: (x, y, z) -> (x, z, -y).
    return numpy.stack([world[:, 0], world[:, 2], -world[:, 1]], axis=1).astype("<f4")


scene.frame_set(0)
rest = evaluated_positions()  # the bones at rest, before any key
rest.tofile(os.path.join(out_dir, "rest.f32"))

for i, pose in enumerate(poses):
    pose_bones(pose, frame=i + 1)
scene.frame_start, scene.frame_end = 1, len(poses)

played = []
with open(os.path.join(out_dir, "posed.f32"), "wb") as posed:
    for i in range(len(poses)):
        scene.frame_set(i + 1)
        played.append(key_values())
        evaluated_positions().tofile(posed)

# Rendering the first frames (Cycles, 4 x 4 pixels, one sample): the shape key values each frame
# renders with.
rendered = []
bpy.app.handlers.render_post.append(lambda *_: rendered.append(key_values()))
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
scene.render.engine = "CYCLES"
scene.cycles.samples = 1
scene.cycles.use_denoising = False
scene.render.resolution_x = scene.render.resolution_y = 4
scene.frame_start, scene.frame_end = 1, spec["renders"]
scene.render.filepath = os.path.join(out_dir, "render", "frame")
scene.frame_set(len(poses))
bpy.ops.render.render(animation=True)
bpy.app.handlers.render_post.clear()

# A bone edit without animation: the depsgraph handler follows.
armature.animation_data_clear()
edited = []
for pose in poses[: spec["edits"]]:
    pose_bones(pose)
    bpy.context.view_layer.update()
    edited.append(key_values())

# The panel, drawn into a stand-in layout that records its labels.
class Layout:
    def __init__(self, labels):
        self.labels = labels

    def label(self, text="", icon="NONE"):
        self.labels.append(text)

    def prop(self, data, name, text=""):
        self.labels.append("[%s] %s" % ("x" if getattr(data, name) else " ", text))

    def operator(self, *args, **kwargs):
        return type("Props", (), {})()

    def box(self):
        return self

    def row(self, **kwargs):
        return self

    def column(self, **kwargs):
        return self

    def split(self, **kwargs):
        return self


labels = []
posespace.VIEW3D_PT_posespace.draw(type("Panel", (), {"layout": Layout(labels)})(), bpy.context)

panel_weights = {item.region: list(posespace._runtime(item).weights) for item in scene.posespace_regions}

# Switched off, a region's shapes drop to 0 and stay there when the bones move.
for item in scene.posespace_regions:
    item.enabled = False
pose_bones(poses[0])
bpy.context.view_layer.update()
disabled = key_values()
for item in scene.posespace_regions:
    item.enabled = True

# Saved and opened again, the scene still drives its shape keys.
regions_in_scene = [item.region for item in scene.posespace_regions]
bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "scene.blend"))
bpy.ops.wm.open_mainfile(filepath=os.path.join(out_dir, "scene.blend"))
scene = bpy.context.scene
armature = next(o for o in scene.objects if o.type == "ARMATURE")
mesh_obj = next(o for o in scene.objects if o.type == "MESH")
pose_bones(poses[1])
bpy.context.view_layer.update()
reloaded = key_values()

with open(os.path.join(out_dir, "result.json"), "w") as f:
    json.dump(
        {
            "refusals": refusals,
            "regions_after_refusals": regions_after_refusals,
            "regions": regions_in_scene,
            "reloaded": reloaded,
            "played": played,
            "edited": edited,
            "rendered": rendered,
            "panel_weights": panel_weights,
            "panel": labels,
            "disabled": disabled,
            "vertices": len(mesh_obj.data.vertices),
            "setups": len(setups),
            "frames": {b: list(posespace.scene_bone_frame(scene, b) or []) for b in orders},
        },
        f,
    )
