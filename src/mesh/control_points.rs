//! A deformed mesh in the file's own vertex order and space: what Maya and Blender write as OBJ
//! (`v` lines are the control points, `f` lines the polygons), and what `posed` writes.

use glam::Vec3;

use super::deform::{DeformedScene, scene_parts};
use super::{Animation, MeshAsset, ScenePose, deform};

/// One mesh instance's deformed control points.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PosedControlPoints {
    /// The instance's node name (the OBJ object name Maya and Blender write).
    pub node_name: String,
    /// Index into [`MeshAsset::instances`].
    pub instance: usize,
    /// Deformed positions, one per control point, in the file's units and axes.
    pub positions: Vec<Vec3>,
    /// The polygons as control-point indices (empty when the asset has no map: glTF).
    pub polygons: Vec<Vec<u32>>,
}

/// The asset posed by `clip` at `time` seconds (the rest pose without a clip), per instance,
/// in control-point order and file space. For a glTF asset, which has no control points, the
/// vertices of its primitives are listed in order instead. A control point that no triangle
/// uses (a stray point, or one only on a face of fewer than three corners) has no vertex to
/// deform and is left at the origin.
pub fn posed_control_points(
    asset: &MeshAsset,
    clip: Option<&Animation>,
    time: f32,
) -> Vec<PosedControlPoints> {
    let pose = match clip {
        Some(clip) => ScenePose::from_animation(asset, clip, time),
        None => ScenePose::rest(asset),
    };
    control_points_of(asset, &deform(asset, &pose))
}

/// [`posed_control_points`] for a scene already deformed (by the CPU or read back from the GPU,
/// in [`scene_parts`] order).
pub fn control_points_of(asset: &MeshAsset, scene: &DeformedScene) -> Vec<PosedControlPoints> {
    let file_from_world = asset.source.file_from_world;
    let to_file = |p: Vec3| file_from_world.map_or(p, |m| m.transform_point3(p));
    let parts = scene_parts(asset);
    let mut out = Vec::new();
    for (i, instance) in asset.instances.iter().enumerate() {
        let map = asset
            .source
            .control_points
            .iter()
            .find(|c| c.mesh == instance.mesh);
        let mut positions = vec![Vec3::ZERO; map.map_or(0, |m| m.count)];
        for (part, deformed) in parts.iter().zip(&scene.parts) {
            if part.instance != i {
                continue;
            }
            let cps = map.and_then(|m| m.vertex_control_points.get(part.primitive));
            for (v, &p) in deformed.positions.iter().enumerate() {
                match cps {
                    Some(cps) => {
                        if let Some(slot) = cps.get(v).and_then(|&c| positions.get_mut(c as usize))
                        {
                            *slot = to_file(p);
                        }
                    }
                    None => positions.push(to_file(p)),
                }
            }
        }
        out.push(PosedControlPoints {
            node_name: asset
                .nodes
                .get(instance.node)
                .map(|n| n.name.clone())
                .unwrap_or_default(),
            instance: i,
            positions,
            polygons: map.map(|m| m.polygons.clone()).unwrap_or_default(),
        });
    }
    out
}
