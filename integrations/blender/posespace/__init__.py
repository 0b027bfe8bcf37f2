"""posespace for Blender: drive an armature's shape keys from its bones with the region setups that
`posespace export` writes, exactly as posespace computes them.

File > Import > posespace region setup (.json) binds every DOF of every setup in the file to its bone
and channel and every shape ("mesh/target") to the shape key `target` of the mesh `mesh`; a
frame-change and a depsgraph handler then evaluate the weights and set the shape key values on
playback, scrubbing, rendering and bone edits. The 3D view's sidebar (N) has a posespace tab that
lists the regions with their live weights and an on/off switch.

Bone rotations are read as posespace reads a joint: the pose bone's rotation relative to its rest
(`matrix_basis`), turned into the glTF node's local axes. Blender's glTF importer turns bones so that
+Y points at a child (its "Bone Dir" option), so the importer asks for the glTF file the armature came
from and reads each node's rest frame from it. Without that file the bones' axes must be the glTF
nodes' own: an import with Bone Dir "Blender (best for re-importing)", or a rig made in Blender and
exported to glTF for posespace.
"""

bl_info = {
    "name": "posespace region setups",
    "author": "posespace",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > posespace region setup (.json); View3D > Sidebar > posespace",
    "description": "Drives shape keys from bones with posespace's pose-space interpolation",
    "category": "Animation",
}

import bpy
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, CollectionProperty, PointerProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

import json

from . import posespace_setup
from .gltf_rest import node_world_rotations
from .posespace_setup import (
    Evaluator,
    SetupError,
    channel_from_rotation,
    parse_setups,
    quat_conj,
    quat_mul,
    quat_normalize,
)

#: Blender's axes from glTF's: +90 degrees about X (glTF +Y up becomes Blender +Z up).
_GLTF_TO_BLENDER = (0.5**0.5, 0.5**0.5, 0.0, 0.0)

# ---------------------------------------------------------------------------------------------
# Scene data (saved with the .blend) and the runtime built from it


def _on_toggle(item, context):
    if not item.enabled:
        runtime = _runtime(item)
        if runtime is not None:
            for targets in runtime.columns:
                for obj_name, key_name in targets:
                    _set_key(obj_name, key_name, 0.0)
    _update(context.scene, None)


class PosespaceRegion(bpy.types.PropertyGroup):
    """One installed region setup: its JSON text, the armature it reads and whether it drives."""

    region: StringProperty(name="Region")
    setup_json: StringProperty(name="Setup", options={"HIDDEN"})
    source: StringProperty(name="File", subtype="FILE_PATH")
    armature: PointerProperty(name="Armature", type=bpy.types.Object)
    bone_frames: StringProperty(name="Bone frames", options={"HIDDEN"}, default="{}")
    enabled: BoolProperty(name="Drive", default=True, update=_on_toggle)


class Runtime:
    """A region's evaluator and its binding to the scene: per DOF the bone; per shape column the
    (mesh object, shape key) names it sets. `error` says why it cannot run (None when it can)."""

    def __init__(self, setup, columns, frames, error=None):
        self.setup = setup
        self.evaluator = Evaluator(setup) if error is None else None
        self.columns = columns
        self.frames = frames
        self.weights = [0.0] * (len(setup.shapes) if error is None else 0)
        self.error = error


# Runtimes by (scene name, region name, hashes of the JSON texts); rebuilt after a file load.
_RUNTIMES = {}
_BUSY = [False]


def _key_of(item):
    return (item.id_data.name, item.region, hash(item.setup_json), hash(item.bone_frames))


def _runtime(item):
    """The runtime of a scene's region item, built on first use (and after a file load)."""
    key = _key_of(item)
    runtime = _RUNTIMES.get(key)
    if runtime is None:
        setup, columns, frames = None, [], {}
        try:
            setup = parse_setups(item.setup_json, item.source or item.region)[0]
            columns, problems = _bind(setup, item.armature)
            frames = {b: tuple(q) for b, q in json.loads(item.bone_frames or "{}").items()}
        except (SetupError, ValueError, TypeError) as e:
            problems = [str(e)]
        runtime = Runtime(setup, columns, frames, "; ".join(problems) if problems else None)
        _RUNTIMES[key] = runtime
    return runtime


def bone_frames(armature, joints, gltf_path):
    """{bone: K}: the rotation from each bone's axes to its glTF node's axes, read from the glTF the
    armature was imported from (identity for every bone without a file). Raises SetupError naming a
    joint the file lacks."""
    if not gltf_path:
        return {}
    nodes = node_world_rotations(gltf_path)
    frames = {}
    for joint in sorted(joints):
        node = nodes.get(joint)
        bone = armature.data.bones.get(joint)
        if node is None:
            raise SetupError("%s: no node \"%s\"" % (gltf_path, joint))
        if bone is None:
            continue
        world = (armature.matrix_world @ bone.matrix_local).to_3x3().normalized().to_quaternion()
        w = (world[0], world[1], world[2], world[3])
        k = quat_mul(quat_conj(node), quat_mul(quat_conj(_GLTF_TO_BLENDER), w))
        frames[joint] = quat_normalize(k)
    return frames


def delta_from_basis(frame, basis):
    """posespace's joint rotation (glTF node axes) from a pose bone's rotation `basis`: K B K^-1."""
    if frame is None:
        return basis
    return quat_mul(frame, quat_mul(basis, quat_conj(frame)))


def basis_from_delta(frame, delta):
    """The pose bone rotation that shows posespace's joint rotation `delta`: K^-1 D K."""
    if frame is None:
        return delta
    return quat_mul(quat_conj(frame), quat_mul(delta, frame))


def scene_bone_frame(scene, bone):
    """The frame (K) an installed region of the scene uses for `bone`, or None (identity)."""
    for item in scene.posespace_regions:
        frame = _runtime(item).frames.get(bone)
        if frame is not None:
            return frame
    return None


# ---------------------------------------------------------------------------------------------
# Binding


def _strip_suffix(name):
    """Blender's ".001" duplicate suffix removed."""
    base, dot, tail = name.rpartition(".")
    return base if dot and len(tail) == 3 and tail.isdigit() else name


def _meshes_of(armature):
    """The mesh objects the armature deforms (an Armature modifier on it, or parented to it)."""
    out = []
    for obj in bpy.data.objects:
        if obj.type != "MESH":
            continue
        uses = obj.parent == armature or any(
            m.type == "ARMATURE" and m.object == armature for m in obj.modifiers
        )
        if uses:
            out.append(obj)
    return out


def _shape_targets(shape, meshes):
    """(object name, key block name) of every mesh that has posespace shape `shape` ("mesh/target")."""
    mesh_name, slash, target = shape.rpartition("/")
    if not slash:
        mesh_name, target = None, shape
    found = []
    for obj in meshes:
        keys = obj.data.shape_keys
        if keys is None or keys.key_blocks.get(target) is None:
            continue
        names = {obj.data.name, obj.name, _strip_suffix(obj.data.name), _strip_suffix(obj.name)}
        if mesh_name is None or mesh_name in names:
            found.append((obj.name, target))
    return found


def _bind(setup, armature):
    """Per shape column, the shape keys it sets; and every problem found (missing bones, shapes)."""
    problems = []
    if armature is None or armature.type != "ARMATURE":
        return [], ['region "%s": no armature' % setup.region]
    for dof in setup.dofs:
        if armature.pose.bones.get(dof.joint) is None:
            problems.append(
                'region "%s": DOF "%s": the armature "%s" has no bone "%s"'
                % (setup.region, dof.name, armature.name, dof.joint)
            )
    meshes = _meshes_of(armature)
    columns = []
    for shape in setup.shapes:
        targets = _shape_targets(shape, meshes)
        if not targets:
            problems.append(
                'region "%s": no mesh of the armature "%s" has the shape key of "%s"'
                % (setup.region, armature.name, shape)
            )
        columns.append(targets)
    return columns, problems


def _pick_armature(context, setups):
    """The active armature (or the active mesh's), else the scene's armature with every joint."""
    obj = context.active_object
    candidates = []
    if obj is not None and obj.type == "ARMATURE":
        candidates.append(obj)
    elif obj is not None and obj.type == "MESH":
        candidates += [m.object for m in obj.modifiers if m.type == "ARMATURE" and m.object]
        if obj.parent is not None and obj.parent.type == "ARMATURE":
            candidates.append(obj.parent)
    candidates += [o for o in context.scene.objects if o.type == "ARMATURE"]
    joints = {d.joint for s in setups for d in s.dofs}
    for arm in candidates:
        if all(arm.pose.bones.get(j) is not None for j in joints):
            return arm
    return candidates[0] if candidates else None


# ---------------------------------------------------------------------------------------------
# Evaluation


def bone_rotation(armature, bone_name, depsgraph=None):
    """The bone's rotation relative to rest (w, x, y, z), posespace's joint delta, as evaluated."""
    arm = armature
    if depsgraph is not None:
        try:
            arm = armature.evaluated_get(depsgraph)
        except (RuntimeError, ReferenceError):
            arm = armature
    pb = arm.pose.bones.get(bone_name)
    if pb is None:
        return None
    if pb.rotation_mode == "QUATERNION":
        q = pb.rotation_quaternion
    else:
        q = pb.matrix_basis.to_3x3().normalized().to_quaternion()
    return (q[0], q[1], q[2], q[3])


def region_values(runtime, armature, depsgraph=None):
    """The DOF values of a region read off the armature's bones."""
    values = []
    for dof in runtime.setup.dofs:
        q = bone_rotation(armature, dof.joint, depsgraph)
        if q is not None:
            q = delta_from_basis(runtime.frames.get(dof.joint), q)
        values.append(dof.default if q is None else channel_from_rotation(q, dof.channel, dof.rotation_order))
    return values


def _set_key(obj_name, key_name, value):
    obj = bpy.data.objects.get(obj_name)
    if obj is None or obj.data.shape_keys is None:
        return
    block = obj.data.shape_keys.key_blocks.get(key_name)
    if block is None:
        return
    if value < block.slider_min:
        block.slider_min = value
    if value > block.slider_max:
        block.slider_max = value
    if block.value != value:
        block.value = value


def _update(scene, depsgraph):
    """Evaluates every enabled region of the scene and sets the shape keys (summing regions)."""
    if _BUSY[0] or scene is None or not hasattr(scene, "posespace_regions"):
        return
    _BUSY[0] = True
    try:
        totals = {}
        for item in scene.posespace_regions:
            runtime = _runtime(item)
            if runtime.error is not None or not item.enabled or item.armature is None:
                continue
            try:
                values = region_values(runtime, item.armature, depsgraph)
                runtime.weights = runtime.evaluator.weights(values)
            except Exception as e:  # noqa: BLE001 - a handler must never raise into Blender
                runtime.error = "evaluation failed: %s" % e
                continue
            for targets, w in zip(runtime.columns, runtime.weights):
                for target in targets:
                    totals[target] = totals.get(target, 0.0) + w
        for (obj_name, key_name), w in totals.items():
            _set_key(obj_name, key_name, w)
    finally:
        _BUSY[0] = False


@persistent
def _on_frame_change(scene, depsgraph=None):
    _update(scene, depsgraph)


@persistent
def _on_depsgraph_update(scene, depsgraph=None):
    _update(scene, depsgraph)


@persistent
def _on_load(_dummy=None, _other=None):
    _RUNTIMES.clear()


# ---------------------------------------------------------------------------------------------
# Operators and panel


class IMPORT_SCENE_OT_posespace_setup(bpy.types.Operator, ImportHelper):
    """Import a posespace region setup (the file posespace export writes) and drive the shape keys"""

    bl_idname = "import_scene.posespace_setup"
    bl_label = "Import posespace region setup"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})
    gltf_file: StringProperty(
        name="glTF file",
        description=(
            "The glTF the armature was imported from, for its joints' rest frames "
            "(leave empty for an import with Bone Dir 'Blender' or a rig made in Blender)"
        ),
        subtype="FILE_PATH",
    )

    def execute(self, context):
        try:
            setups = posespace_setup.load_setups(self.filepath)
        except SetupError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        armature = _pick_armature(context, setups)
        problems = []
        for setup in setups:
            problems += _bind(setup, armature)[1]
        if problems:
            self.report({"ERROR"}, "%s: %s" % (self.filepath, "; ".join(problems)))
            return {"CANCELLED"}
        try:
            gltf = bpy.path.abspath(self.gltf_file) if self.gltf_file else ""
            frames = bone_frames(armature, {d.joint for s in setups for d in s.dofs}, gltf)
        except SetupError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        regions = context.scene.posespace_regions
        for setup in setups:
            index = next((i for i, r in enumerate(regions) if r.region == setup.region), None)
            item = regions[index] if index is not None else regions.add()
            item.region = setup.region
            item.setup_json = json.dumps(setup.raw)
            item.source = self.filepath
            item.armature = armature
            item.bone_frames = json.dumps({j: list(frames[j]) for d in setup.dofs for j in [d.joint] if j in frames})
            item.enabled = True
        _update(context.scene, context.evaluated_depsgraph_get())
        self.report({"INFO"}, "posespace: %d region(s) drive %s" % (len(setups), armature.name))
        return {"FINISHED"}


class POSESPACE_OT_remove_region(bpy.types.Operator):
    """Stop driving with this region and forget its setup"""

    bl_idname = "posespace.remove_region"
    bl_label = "Remove posespace region"
    bl_options = {"REGISTER", "UNDO"}

    index: bpy.props.IntProperty()

    def execute(self, context):
        regions = context.scene.posespace_regions
        if not 0 <= self.index < len(regions):
            self.report({"ERROR"}, "posespace: no region %d" % self.index)
            return {"CANCELLED"}
        regions.remove(self.index)
        return {"FINISHED"}


class VIEW3D_PT_posespace(bpy.types.Panel):
    """The regions with their live weights and an on/off switch"""

    bl_label = "posespace"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "posespace"

    def draw(self, context):
        layout = self.layout
        layout.operator(IMPORT_SCENE_OT_posespace_setup.bl_idname, text="Import setup...", icon="IMPORT")
        for i, item in enumerate(context.scene.posespace_regions):
            box = layout.box()
            row = box.row()
            row.prop(item, "enabled", text=item.region)
            row.operator(POSESPACE_OT_remove_region.bl_idname, text="", icon="X").index = i
            runtime = _runtime(item)
            if runtime.error is not None:
                box.label(text=runtime.error, icon="ERROR")
                continue
            box.label(text="Armature: %s" % (item.armature.name if item.armature else "none"))
            col = box.column(align=True)
            for shape, w in zip(runtime.setup.shapes, runtime.weights):
                row = col.split(factor=0.8)
                row.label(text=shape)
                row.label(text="%.3f" % w)


def _menu_import(self, _context):
    self.layout.operator(IMPORT_SCENE_OT_posespace_setup.bl_idname, text="posespace region setup (.json)")


_CLASSES = (PosespaceRegion, IMPORT_SCENE_OT_posespace_setup, POSESPACE_OT_remove_region, VIEW3D_PT_posespace)


def _numpy_bool_alias():
    """Blender 3.4's own glTF importer still uses `numpy.bool`, which numpy 1.24 removed (Debian 12
    ships both): give it back, so that the glTF import the add-on works with does not fail."""
    try:
        import numpy
    except ImportError:
        return
    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def register():
    """Registers the importer, the panel, the scene data and the handlers."""
    _numpy_bool_alias()
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.posespace_regions = CollectionProperty(type=PosespaceRegion)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)
    for handlers, fn in _HANDLERS:
        if fn not in handlers:
            handlers.append(fn)


def unregister():
    """Removes everything register() added."""
    for handlers, fn in _HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    del bpy.types.Scene.posespace_regions
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
    _RUNTIMES.clear()


_HANDLERS = (
    (bpy.app.handlers.frame_change_post, _on_frame_change),
    (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
    (bpy.app.handlers.load_post, _on_load),
)
