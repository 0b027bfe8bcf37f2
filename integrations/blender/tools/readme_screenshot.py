"""Makes assets/readme/blender.png: the demo arm in Blender, driven by the add-on, with its panel.

    posespace export assets/demo_arm.project.json --out /tmp/arm.setup.json
    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup EMPTY.blend \\
        --python integrations/blender/tools/readme_screenshot.py -- /tmp/arm.setup.json OUT.png

(EMPTY.blend: any saved default scene; opening a file keeps the splash screen away.) The arm is posed
at shoulder_abduct = 40, elbow_flex = 115, the pose of the editor's README screenshot.
"""

import os
import sys

import bpy
import mathutils
import numpy

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", "..", ".."))
setup_path, out_path = sys.argv[sys.argv.index("--") + 1 :][:2]
sys.path.insert(0, os.path.join(repo, "integrations", "blender"))

import posespace  # noqa: E402
from posespace import posespace_setup  # noqa: E402

posespace.register()
# The panel in the sidebar's open tab (Blender 3.4 cannot switch sidebar tabs from Python).
bpy.utils.unregister_class(posespace.VIEW3D_PT_posespace)
posespace.VIEW3D_PT_posespace.bl_category = "Item"
bpy.utils.register_class(posespace.VIEW3D_PT_posespace)
glb = os.path.join(repo, "assets", "demo_arm.glb")


def pose():
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    bpy.ops.import_scene.gltf(filepath=glb)
    arm = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
    mesh = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    bpy.context.view_layer.objects.active = arm
    bpy.ops.import_scene.posespace_setup(filepath=setup_path, gltf_file=glb)
    for bone, channels in (("shoulder", {"swing_z": 40.0}), ("elbow", {"rotate_y": 115.0})):
        pb = arm.pose.bones[bone]
        pb.rotation_mode = "QUATERNION"
        delta = posespace_setup.rotation_from_channels(channels)
        pb.rotation_quaternion = posespace.basis_from_delta(posespace.scene_bone_frame(bpy.context.scene, bone), delta)
    arm.hide_set(True)
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    mesh.select_set(True)
    bpy.context.view_layer.objects.active = mesh
    for area in bpy.context.screen.areas:
        if area.type == "VIEW_3D":
            space = area.spaces.active
            space.show_region_ui = True
            space.region_3d.view_rotation = mathutils.Euler((1.2, 0.0, 0.3)).to_quaternion()
            window = next(r for r in area.regions if r.type == "WINDOW")
            with bpy.context.temp_override(area=area, region=window):
                bpy.ops.view3d.view_selected()
    bpy.context.view_layer.update()
    bpy.app.timers.register(shoot, first_interval=3.0)


def shoot():
    full = out_path + ".full.png"
    bpy.ops.screen.screenshot(filepath=full)
    image = bpy.data.images.load(full)
    w, h = image.size
    pixels = numpy.array(image.pixels[:], dtype=numpy.float32).reshape(h, w, 4)
    # The 3D view and its sidebar (rows count from the bottom).
    crop = pixels[h - 910 : h - 80, 0:1300]
    out = bpy.data.images.new("crop", crop.shape[1], crop.shape[0])
    out.pixels = crop.ravel()
    out.scale(crop.shape[1] * 3 // 4, crop.shape[0] * 3 // 4)
    out.filepath_raw = out_path
    out.file_format = "PNG"
    out.save()
    os.remove(full)
    bpy.ops.wm.quit_blender()


bpy.app.timers.register(pose, first_interval=2.0)
