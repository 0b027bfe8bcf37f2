//! The CPU reference deformer: morph targets, then linear-blend skinning.
//!
//! This is the definition of what the GPU deformer (`crate::gpu`) computes, written for
//! clarity, and the editor's fallback when there is no GPU adapter. Per vertex of every
//! primitive of every instance ("part"):
//!
//! 1. morph in mesh space (a blend channel's weight first spread over its in-between targets,
//!    [`crate::mesh::SourceInfo::expand_channels`]): `d = Σ_s w_s Δp_s`, `p = base + d`, `n = base_n + Σ_s w_s Δn_s`,
//!    summing shapes in ascending shape order;
//! 2. skin: `M = Σ_j w_j M_j` over the vertex's four joint slots (slot order), with `M_j` the
//!    instance skin's [`crate::mesh::Skin::joint_matrices`]; a part that is not skinned uses
//!    its node's world matrix as `M` (a rigid part is "skinned to its node with weight 1");
//! 3. `p' = M p`, and `n' = normalize(sign(det L) · cof(L) n)` with `L` the linear part of `M`
//!    and `cof(L) = det(L) L⁻ᵀ` its cofactor matrix.
//!
//! Normals use the cofactor (the inverse transpose up to a positive factor once the sign of
//! the determinant is restored) rather than `L` itself: the two agree for rotations and
//! uniform scale, but only the cofactor keeps normals perpendicular to the surface under the
//! non-uniform scales glTF nodes and joints may carry. It needs no inverse, so a singular
//! `L` cannot blow up; where `n'` has length 0 the result is the zero vector.
//!
//! `displacement` is `|d|`, the length of the morph offset in mesh space: what the heat map
//! shows (where the correctives act, before skinning moves things around).

use glam::{Mat3, Mat4, Vec3};

use super::{Aabb, MeshAsset, Primitive, ScenePose};

/// One drawable part of a scene: primitive `primitive` of the mesh of instance `instance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PartRef {
    /// Index into [`MeshAsset::instances`].
    pub instance: usize,
    /// Index into that instance's mesh's primitives.
    pub primitive: usize,
}

/// How a part's vertices reach world space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartBinding {
    /// Skinned with skin `skin` (index into [`MeshAsset::skins`]).
    Skinned {
        /// The skin.
        skin: usize,
    },
    /// Placed rigidly by the world matrix of node `node`.
    Rigid {
        /// The node.
        node: usize,
    },
}

/// Every part of `asset`, in instance then primitive order: the order of
/// [`DeformedScene::parts`] on the CPU and on the GPU. Instances naming a mesh that does not
/// exist (only possible in a hand-built asset) have no parts.
pub fn scene_parts(asset: &MeshAsset) -> Vec<PartRef> {
    let mut parts = Vec::new();
    for (instance_index, instance) in asset.instances.iter().enumerate() {
        let Some(mesh) = asset.meshes.get(instance.mesh) else {
            continue;
        };
        for primitive in 0..mesh.primitives.len() {
            parts.push(PartRef {
                instance: instance_index,
                primitive,
            });
        }
    }
    parts
}

/// The primitive a part draws, if the references are valid.
pub fn part_primitive(asset: &MeshAsset, part: PartRef) -> Option<&Primitive> {
    let instance = asset.instances.get(part.instance)?;
    asset
        .meshes
        .get(instance.mesh)?
        .primitives
        .get(part.primitive)
}

/// How `part` is placed: skinned when its instance has a valid skin *and* the primitive has
/// skin attributes, rigid by its node otherwise (a skinned node's primitive without
/// `JOINTS_0` is invalid glTF; placing it by the node is the forgiving choice).
pub fn part_binding(asset: &MeshAsset, part: PartRef) -> PartBinding {
    let instance = asset.instances.get(part.instance);
    let node = instance.map_or(0, |i| i.node);
    let has_attributes = part_primitive(asset, part).is_some_and(|p| p.skin.is_some());
    match instance.and_then(|i| i.skin) {
        Some(skin) if skin < asset.skins.len() && has_attributes => PartBinding::Skinned { skin },
        _ => PartBinding::Rigid { node },
    }
}

/// For every mesh, the shape index (into [`MeshAsset::shapes`]) of each of its targets.
pub fn shape_indices(asset: &MeshAsset) -> Vec<Vec<usize>> {
    let mut table = vec![Vec::new(); asset.meshes.len()];
    for (index, shape) in asset.shapes().iter().enumerate() {
        if let Some(row) = table.get_mut(shape.mesh) {
            if row.len() <= shape.target {
                row.resize(shape.target + 1, usize::MAX);
            }
            row[shape.target] = index;
        }
    }
    table
}

/// The blended skinning matrix `Σ_j w_j M_j`, summed in slot order. A joint slot outside
/// `joint_matrices` contributes the identity (the importer rules this out for weighted
/// slots; hand-built assets may not).
pub fn blend_matrix(joints: [u16; 4], weights: [f32; 4], joint_matrices: &[Mat4]) -> Mat4 {
    let mut m = Mat4::ZERO;
    for slot in 0..4 {
        let joint = joint_matrices
            .get(usize::from(joints[slot]))
            .copied()
            .unwrap_or(Mat4::IDENTITY);
        m += joint * weights[slot];
    }
    m
}

/// A normal taken through `m`: `normalize(sign(det L) · cof(L) n)` with `L` the linear part
/// of `m` (see the module docs); zero when that has no length.
pub fn transform_normal(m: &Mat4, n: Vec3) -> Vec3 {
    let l = Mat3::from_mat4(*m);
    let c0 = l.y_axis.cross(l.z_axis);
    let c1 = l.z_axis.cross(l.x_axis);
    let c2 = l.x_axis.cross(l.y_axis);
    let det = l.x_axis.dot(c0);
    let sign = if det < 0.0 { -1.0 } else { 1.0 };
    let out = (c0 * n.x + c1 * n.y + c2 * n.z) * sign;
    out.normalize_or_zero()
}

/// The deformed vertices of one part, in world space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DeformedPart {
    /// Which part this is.
    pub part: PartRef,
    /// Deformed positions, one per vertex of the primitive.
    pub positions: Vec<Vec3>,
    /// Deformed unit normals (zero where degenerate), one per vertex.
    pub normals: Vec<Vec3>,
    /// `|Σ w Δp|` per vertex, in mesh space: how far the shapes moved it.
    pub displacement: Vec<f32>,
}

/// The deformed vertices of every part, in [`scene_parts`] order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DeformedScene {
    /// One entry per part.
    pub parts: Vec<DeformedPart>,
}

impl DeformedScene {
    /// The box around every deformed vertex, or `None` for a scene without vertices.
    pub fn bounds(&self) -> Option<Aabb> {
        Aabb::from_points(self.parts.iter().flat_map(|p| p.positions.iter().copied()))
    }

    /// The total number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.parts.iter().map(|p| p.positions.len()).sum()
    }
}

/// The joint matrices of every skin for the given node world matrices.
fn skin_matrices(asset: &MeshAsset, world: &[Mat4]) -> Vec<Vec<Mat4>> {
    asset
        .skins
        .iter()
        .map(|skin| skin.joint_matrices(world))
        .collect()
}

/// Deforms every part of `asset` into `pose` on the CPU (see the module docs for the maths).
pub fn deform(asset: &MeshAsset, pose: &ScenePose) -> DeformedScene {
    let world = asset.world_from_local(&pose.locals);
    let skins = skin_matrices(asset, &world);
    let shape_table = shape_indices(asset);
    let parts = scene_parts(asset)
        .into_iter()
        .filter_map(|part| {
            let primitive = part_primitive(asset, part)?;
            let mesh = asset.instances.get(part.instance)?.mesh;
            let shapes = shape_table.get(mesh).map_or(&[][..], Vec::as_slice);
            let mut weights: Vec<f32> = (0..primitive.targets.len())
                .map(|t| shapes.get(t).map_or(0.0, |&s| pose.weight(s)))
                .collect();
            asset.source.expand_channels(mesh, &mut weights);
            let placement = match part_binding(asset, part) {
                PartBinding::Skinned { skin } => Placement::Skinned(&skins[skin]),
                PartBinding::Rigid { node } => {
                    Placement::Rigid(world.get(node).copied().unwrap_or(Mat4::IDENTITY))
                }
            };
            Some(deform_part(part, primitive, &weights, placement))
        })
        .collect();
    DeformedScene { parts }
}

enum Placement<'a> {
    Skinned(&'a [Mat4]),
    Rigid(Mat4),
}

fn deform_part(
    part: PartRef,
    primitive: &Primitive,
    weights: &[f32],
    placement: Placement<'_>,
) -> DeformedPart {
    let count = primitive.vertex_count();
    let mut offsets = vec![Vec3::ZERO; count];
    let mut normal_offsets = vec![Vec3::ZERO; count];
    for (target, &w) in primitive.targets.iter().zip(weights) {
        if w == 0.0 {
            continue;
        }
        for (offset, delta) in offsets.iter_mut().zip(&target.position_deltas) {
            *offset += w * *delta;
        }
        if let Some(normal_deltas) = &target.normal_deltas {
            for (offset, delta) in normal_offsets.iter_mut().zip(normal_deltas) {
                *offset += w * *delta;
            }
        }
    }
    let mut out = DeformedPart {
        part,
        positions: Vec::with_capacity(count),
        normals: Vec::with_capacity(count),
        displacement: Vec::with_capacity(count),
    };
    for v in 0..count {
        let position = primitive.positions[v] + offsets[v];
        let normal = primitive.normals.get(v).copied().unwrap_or(Vec3::Z) + normal_offsets[v];
        let m = match &placement {
            Placement::Rigid(m) => *m,
            Placement::Skinned(joint_matrices) => match &primitive.skin {
                Some(skin) => blend_matrix(
                    skin.joints.get(v).copied().unwrap_or([0; 4]),
                    skin.weights.get(v).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]),
                    joint_matrices,
                ),
                None => Mat4::IDENTITY,
            },
        };
        out.positions.push(m.transform_point3(position));
        out.normals.push(transform_normal(&m, normal));
        out.displacement.push(offsets[v].length());
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use glam::Quat;

    use super::*;
    use crate::mesh::{Mesh, MeshInstance, MorphTarget, Node, Skin, SkinAttributes, Transform};

    fn node(parent: Option<usize>, translation: Vec3) -> Node {
        Node {
            name: String::new(),
            parent,
            children: Vec::new(),
            rest: Transform {
                translation,
                ..Transform::IDENTITY
            },
        }
    }

    fn triangle() -> Primitive {
        Primitive {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 3],
            indices: vec![0, 1, 2],
            targets: vec![MorphTarget {
                position_deltas: vec![Vec3::ZERO, Vec3::ZERO, Vec3::new(0.0, 0.0, 2.0)],
                normal_deltas: None,
            }],
            base_color: [1.0; 4],
            ..Primitive::default()
        }
    }

    fn rigid_asset() -> MeshAsset {
        MeshAsset {
            nodes: vec![node(None, Vec3::new(10.0, 0.0, 0.0))],
            meshes: vec![Mesh {
                name: "m".into(),
                primitives: vec![triangle()],
                target_names: vec!["up".into()],
                default_weights: vec![0.0],
            }],
            instances: vec![MeshInstance {
                node: 0,
                mesh: 0,
                skin: None,
                weights: None,
            }],
            ..MeshAsset::default()
        }
    }

    #[test]
    fn rigid_part_is_morphed_then_placed() {
        let asset = rigid_asset();
        let mut pose = ScenePose::rest(&asset);
        pose.weights[0] = 0.5;
        let scene = deform(&asset, &pose);
        let part = &scene.parts[0];
        assert_eq!(part.positions[2], Vec3::new(10.0, 1.0, 1.0));
        assert_eq!(part.positions[0], Vec3::new(10.0, 0.0, 0.0));
        assert_eq!(part.displacement, [0.0, 0.0, 1.0]);
        assert_eq!(part.normals[0], Vec3::Z);
    }

    #[test]
    fn skinned_part_blends_joints() {
        let mut asset = rigid_asset();
        asset.nodes.push(node(None, Vec3::ZERO));
        asset.nodes.push(node(None, Vec3::new(0.0, 4.0, 0.0)));
        asset.skins.push(Skin {
            name: "s".into(),
            joints: vec![1, 2],
            inverse_bind_matrices: vec![Mat4::IDENTITY, Mat4::IDENTITY],
            skeleton: None,
        });
        asset.instances[0].skin = Some(0);
        asset.meshes[0].primitives[0].skin = Some(SkinAttributes {
            joints: vec![[0, 1, 0, 0]; 3],
            weights: vec![[0.5, 0.5, 0.0, 0.0]; 3],
        });
        let scene = deform(&asset, &ScenePose::rest(&asset));
        // The node's own translation is ignored; half of joint 2's lift applies.
        assert_eq!(scene.parts[0].positions[1], Vec3::new(1.0, 2.0, 0.0));
        assert_eq!(
            part_binding(&asset, scene.parts[0].part),
            PartBinding::Skinned { skin: 0 }
        );
    }

    #[test]
    fn normals_stay_perpendicular_under_nonuniform_scale() {
        let m = Mat4::from_scale_rotation_translation(
            Vec3::new(4.0, 1.0, 1.0),
            Quat::from_rotation_z(0.3),
            Vec3::ZERO,
        );
        // A plane through the origin with a tilted normal; any tangent stays perpendicular.
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        let tangent = Vec3::new(1.0, -1.0, 0.0);
        let n2 = transform_normal(&m, n);
        let t2 = m.transform_vector3(tangent);
        assert!(n2.dot(t2).abs() < 1e-5);
        assert!((n2.length() - 1.0).abs() < 1e-6);
        // A mirror keeps the normal on the same side of the (mirrored) surface.
        let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        assert_eq!(transform_normal(&mirror, Vec3::X), -Vec3::X);
        assert_eq!(transform_normal(&Mat4::ZERO, Vec3::X), Vec3::ZERO);
    }

    #[test]
    fn blend_matrix_out_of_range_is_identity() {
        let m = blend_matrix([9, 0, 0, 0], [1.0, 0.0, 0.0, 0.0], &[]);
        assert_eq!(m, Mat4::IDENTITY);
    }

    #[test]
    fn bad_references_give_no_parts() {
        let mut asset = rigid_asset();
        asset.instances[0].mesh = 5;
        assert!(deform(&asset, &ScenePose::rest(&asset)).parts.is_empty());
        assert!(DeformedScene::default().bounds().is_none());
    }
}
