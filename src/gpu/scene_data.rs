//! Flattening a [`MeshAsset`] into the GPU's arrays (pure CPU, so it is unit-tested
//! without a device), and the per-frame palette and dispatch lists.
//!
//! Every part (instance × primitive, in [`scene_parts`] order) gets a contiguous vertex
//! range in one big vertex list; triangle and edge indices are global. Morph entries are
//! grouped by shape (in [`MeshAsset::shapes`] order); within a shape, by part and vertex.

use glam::Mat4;

use super::GpuError;
use super::gpu_data::{MorphDelta, MorphDispatch, NO_NORMALS, NormalDelta, RestVertex};
use super::gpu_data::{pack_color, pack_joints};
use crate::mesh::deform::{PartBinding, PartRef, part_binding, part_primitive, scene_parts};
use crate::mesh::{MeshAsset, ScenePose};

/// Where one part's vertices are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PartSpan {
    /// The part.
    pub part: PartRef,
    /// Its first vertex in the scene's vertex list.
    pub first_vertex: u32,
    /// Its number of vertices.
    pub vertex_count: u32,
}

/// Where one shape's entries are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct ShapeSpan {
    /// First [`MorphDelta`].
    pub first: u32,
    /// Number of entries (vertices the shape moves, over all parts).
    pub count: u32,
    /// First [`NormalDelta`], or [`NO_NORMALS`].
    pub normal_first: u32,
}

/// The palette slots of one instance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct InstanceSlots {
    /// The instance's skin and its first slot, when a part of it is skinned.
    pub skin: Option<(usize, u16)>,
    /// The slot holding the node's world matrix, when a part of it is rigid.
    pub node_slot: Option<u16>,
    /// The instance's node.
    pub node: usize,
}

/// Everything the GPU needs about an asset that does not change with the pose.
#[derive(Clone, Debug, Default)]
pub(crate) struct SceneData {
    /// One per scene vertex.
    pub rest: Vec<RestVertex>,
    /// Base colour of each vertex's part, packed by [`pack_color`].
    pub colors: Vec<u32>,
    /// Triangle list over the scene's vertices.
    pub triangles: Vec<u32>,
    /// Line list of the unique triangle edges (the wireframe).
    pub edges: Vec<u32>,
    /// Nonzero position deltas, shape after shape.
    pub deltas: Vec<MorphDelta>,
    /// Normal deltas of shapes that have them, parallel to their entries.
    pub normal_deltas: Vec<NormalDelta>,
    /// One per shape of the asset, then one per in-between target of a blend channel.
    pub shapes: Vec<ShapeSpan>,
    /// Blend channels with in-betweens: the shape whose weight is the channel weight, and
    /// `(span in shapes, full weight)` of each of its targets.
    pub channels: Vec<(usize, Vec<(usize, f32)>)>,
    /// One per part.
    pub parts: Vec<PartSpan>,
    /// One per instance.
    pub instances: Vec<InstanceSlots>,
    /// Palette length (slot 0 is the identity).
    pub palette_len: usize,
    /// The largest |Δp| of any entry: the default heat-map scale.
    pub max_delta: f32,
    /// Skeleton joints: nodes that are a joint of some skin, ascending.
    pub joints: Vec<usize>,
    /// Skeleton bones as (parent, child) node pairs, both joints.
    pub bones: Vec<(usize, usize)>,
}

/// The largest palette: slots are packed into 16 bits.
const MAX_PALETTE: usize = 1 << 16;

impl SceneData {
    /// Flattens `asset`. Fails only when it exceeds the 32-bit vertex and index ranges or
    /// needs more than 65536 palette slots.
    pub fn build(asset: &MeshAsset) -> Result<Self, GpuError> {
        let mut data = Self {
            palette_len: 1,
            ..Self::default()
        };
        data.assign_palette(asset)?;
        data.flatten_parts(asset)?;
        data.gather_shapes(asset)?;
        data.edges = unique_edges(&data.triangles);
        data.build_skeleton(asset);
        Ok(data)
    }

    fn assign_palette(&mut self, asset: &MeshAsset) -> Result<(), GpuError> {
        let parts = scene_parts(asset);
        for (index, instance) in asset.instances.iter().enumerate() {
            let mut slots = InstanceSlots {
                node: instance.node,
                ..InstanceSlots::default()
            };
            for part in parts.iter().filter(|p| p.instance == index) {
                match part_binding(asset, *part) {
                    PartBinding::Skinned { skin } if slots.skin.is_none() => {
                        let first = self.take_slots(asset.skins[skin].joints.len())?;
                        slots.skin = Some((skin, first));
                    }
                    PartBinding::Rigid { .. } if slots.node_slot.is_none() => {
                        slots.node_slot = Some(self.take_slots(1)?);
                    }
                    _ => {}
                }
            }
            self.instances.push(slots);
        }
        Ok(())
    }

    fn take_slots(&mut self, count: usize) -> Result<u16, GpuError> {
        let first = self.palette_len;
        if count == 0 {
            return Ok(0);
        }
        self.palette_len += count;
        match u16::try_from(first) {
            Ok(first) if self.palette_len <= MAX_PALETTE => Ok(first),
            _ => Err(GpuError::Unsupported(format!(
                "the asset needs {} joint matrices; at most {MAX_PALETTE} are supported",
                self.palette_len
            ))),
        }
    }

    fn flatten_parts(&mut self, asset: &MeshAsset) -> Result<(), GpuError> {
        for part in scene_parts(asset) {
            let Some(primitive) = part_primitive(asset, part) else {
                continue;
            };
            let first_vertex = u32::try_from(self.rest.len()).map_err(|_| too_many("vertices"))?;
            let count = primitive.vertex_count();
            let slots = self
                .instances
                .get(part.instance)
                .copied()
                .unwrap_or_default();
            let skin_joint_count = slots
                .skin
                .map_or(0, |(skin, _)| asset.skins[skin].joints.len());
            let binding = part_binding(asset, part);
            for v in 0..count {
                let (joints, weights) = match (binding, &primitive.skin, slots.skin) {
                    (PartBinding::Skinned { .. }, Some(skin), Some((_, first))) => {
                        let local = skin.joints.get(v).copied().unwrap_or([0; 4]);
                        let slot = |j: u16| {
                            if usize::from(j) < skin_joint_count {
                                first + j
                            } else {
                                0
                            }
                        };
                        (
                            local.map(slot),
                            skin.weights.get(v).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]),
                        )
                    }
                    _ => (
                        [slots.node_slot.unwrap_or(0), 0, 0, 0],
                        [1.0, 0.0, 0.0, 0.0],
                    ),
                };
                let position = primitive.positions[v];
                let normal = primitive.normals.get(v).copied().unwrap_or(glam::Vec3::Z);
                self.rest.push(RestVertex {
                    position: position.to_array(),
                    joints01: pack_joints(joints[0], joints[1]),
                    normal: normal.to_array(),
                    joints23: pack_joints(joints[2], joints[3]),
                    weights,
                });
            }
            u32::try_from(self.rest.len()).map_err(|_| too_many("vertices"))?;
            let color = pack_color(primitive.base_color);
            self.colors.extend(std::iter::repeat_n(color, count));
            for &index in &primitive.indices {
                if (index as usize) < count {
                    self.triangles.push(first_vertex + index);
                } else {
                    self.triangles.push(first_vertex);
                }
            }
            u32::try_from(self.triangles.len()).map_err(|_| too_many("indices"))?;
            self.parts.push(PartSpan {
                part,
                first_vertex,
                vertex_count: count as u32,
            });
        }
        Ok(())
    }

    fn gather_shapes(&mut self, asset: &MeshAsset) -> Result<(), GpuError> {
        let shapes = asset.shapes();
        // The shapes, then the in-between targets that only their channel drives.
        let mut targets: Vec<(usize, usize)> = shapes.iter().map(|s| (s.mesh, s.target)).collect();
        for channel in &asset.source.channels {
            let Some(shape) = shapes
                .iter()
                .position(|s| s.mesh == channel.mesh && s.target == channel.shape_target)
            else {
                continue;
            };
            let mut keys = Vec::with_capacity(channel.keys.len());
            for &(target, full) in &channel.keys {
                let span = if target == channel.shape_target {
                    shape
                } else {
                    targets.push((channel.mesh, target));
                    targets.len() - 1
                };
                keys.push((span, full));
            }
            self.channels.push((shape, keys));
        }
        for (mesh, target) in targets {
            let shape = crate::mesh::ShapeInfo {
                name: String::new(),
                mesh,
                target,
            };
            let first = u32::try_from(self.deltas.len()).map_err(|_| too_many("morph deltas"))?;
            let has_normals = self.parts.iter().any(|span| {
                part_primitive(asset, span.part)
                    .and_then(|p| p.targets.get(shape.target))
                    .is_some_and(|t| t.normal_deltas.is_some())
                    && asset.instances[span.part.instance].mesh == shape.mesh
            });
            let normal_first = if has_normals {
                u32::try_from(self.normal_deltas.len()).map_err(|_| too_many("morph deltas"))?
            } else {
                NO_NORMALS
            };
            for span in &self.parts {
                if asset.instances[span.part.instance].mesh != shape.mesh {
                    continue;
                }
                let Some(target) =
                    part_primitive(asset, span.part).and_then(|p| p.targets.get(shape.target))
                else {
                    continue;
                };
                for v in 0..span.vertex_count as usize {
                    let dp = target.position_deltas.get(v).copied().unwrap_or_default();
                    let dn = target
                        .normal_deltas
                        .as_ref()
                        .and_then(|n| n.get(v).copied())
                        .unwrap_or_default();
                    if dp == glam::Vec3::ZERO && dn == glam::Vec3::ZERO {
                        continue;
                    }
                    self.max_delta = self.max_delta.max(dp.length());
                    self.deltas.push(MorphDelta {
                        delta: dp.to_array(),
                        vertex: span.first_vertex + v as u32,
                    });
                    if has_normals {
                        self.normal_deltas.push(NormalDelta {
                            delta: dn.to_array(),
                            pad: 0.0,
                        });
                    }
                }
            }
            let count = u32::try_from(self.deltas.len()).map_err(|_| too_many("morph deltas"))?;
            self.shapes.push(ShapeSpan {
                first,
                count: count - first,
                normal_first,
            });
        }
        Ok(())
    }

    fn build_skeleton(&mut self, asset: &MeshAsset) {
        let mut is_joint = vec![false; asset.nodes.len()];
        for skin in &asset.skins {
            for &joint in &skin.joints {
                if let Some(flag) = is_joint.get_mut(joint) {
                    *flag = true;
                }
            }
        }
        self.joints = (0..asset.nodes.len()).filter(|&n| is_joint[n]).collect();
        self.bones = self
            .joints
            .iter()
            .filter_map(|&child| {
                let parent = asset.nodes[child].parent?;
                is_joint
                    .get(parent)
                    .copied()
                    .unwrap_or(false)
                    .then_some((parent, child))
            })
            .collect();
    }

    /// The number of deformed vertices, as the shaders count them.
    pub fn vertex_count(&self) -> Result<u32, GpuError> {
        u32::try_from(self.rest.len())
            .map_err(|_| GpuError::Unsupported("too many vertices".into()))
    }

    /// How many spans at the end of [`Self::shapes`] are in-between targets.
    fn inbetween_count(&self) -> usize {
        self.channels
            .iter()
            .map(|(shape, keys)| keys.iter().filter(|k| k.0 != *shape).count())
            .sum()
    }

    /// Frees the per-vertex arrays once a deformer holds what it needs of them (on the GPU, or in
    /// the asset it keeps); the palette layout and dispatch tables stay.
    pub fn release_vertex_data(&mut self) {
        self.rest = Vec::new();
        self.deltas = Vec::new();
        self.normal_deltas = Vec::new();
    }

    /// The joint palette for node world matrices `world`: slot 0 the identity, then each
    /// instance's skin joint matrices and node matrix.
    pub fn palette(&self, asset: &MeshAsset, world: &[Mat4]) -> Vec<Mat4> {
        let mut palette = vec![Mat4::IDENTITY; self.palette_len];
        for slots in &self.instances {
            if let Some((skin, first)) = slots.skin {
                for (k, m) in asset.skins[skin]
                    .joint_matrices(world)
                    .into_iter()
                    .enumerate()
                {
                    palette[usize::from(first) + k] = m;
                }
            }
            if let Some(slot) = slots.node_slot {
                palette[usize::from(slot)] =
                    world.get(slots.node).copied().unwrap_or(Mat4::IDENTITY);
            }
        }
        palette
    }

    /// The morph dispatches for `pose`: one per shape with a nonzero weight and entries, in
    /// shape order (the order the CPU reference sums in).
    pub fn dispatches(&self, pose: &ScenePose) -> Vec<MorphDispatch> {
        let mut weights: Vec<f32> = (0..self.shapes.len()).map(|i| pose.weight(i)).collect();
        // In-between spans have no shape of their own; their channel's rule weighs them.
        let first_inbetween = self.shapes.len().saturating_sub(self.inbetween_count());
        for w in weights.iter_mut().skip(first_inbetween) {
            *w = 0.0;
        }
        for (shape, keys) in &self.channels {
            let full: Vec<f32> = keys.iter().map(|k| k.1).collect();
            let effective = crate::mesh::key_weights(&full, pose.weight(*shape));
            for (&(span, _), w) in keys.iter().zip(effective) {
                if let Some(slot) = weights.get_mut(span) {
                    *slot = w;
                }
            }
        }
        self.shapes
            .iter()
            .enumerate()
            .filter_map(|(index, span)| {
                let weight = weights[index];
                (weight != 0.0 && span.count > 0).then_some(MorphDispatch {
                    first: span.first,
                    count: span.count,
                    normal_first: span.normal_first,
                    weight,
                })
            })
            .collect()
    }
}

fn too_many(what: &str) -> GpuError {
    GpuError::Unsupported(format!(
        "the asset has more {what} than 32-bit indices can address"
    ))
}

/// The unique edges of a triangle list, as a line list (each edge once, smaller index first).
pub(crate) fn unique_edges(triangles: &[u32]) -> Vec<u32> {
    let mut keys: Vec<u64> = triangles
        .chunks_exact(3)
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (u64::from(a.min(b)) << 32) | u64::from(a.max(b)))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.into_iter()
        .flat_map(|k| [(k >> 32) as u32, k as u32])
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::mesh::Transform;
    use crate::mesh::{Mesh, MeshInstance, MorphTarget, Node, Primitive, Skin, SkinAttributes};

    fn node(parent: Option<usize>) -> Node {
        Node {
            name: String::new(),
            parent,
            children: Vec::new(),
            rest: Transform::IDENTITY,
        }
    }

    fn quad(skinned: bool) -> Primitive {
        Primitive {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE],
            normals: vec![Vec3::Z; 4],
            indices: vec![0, 1, 2, 2, 1, 3],
            targets: vec![
                MorphTarget {
                    position_deltas: vec![Vec3::ZERO, Vec3::Z, Vec3::ZERO, Vec3::ZERO],
                    normal_deltas: Some(vec![Vec3::ZERO, Vec3::ZERO, Vec3::X, Vec3::ZERO]),
                },
                MorphTarget {
                    position_deltas: vec![Vec3::ZERO; 4],
                    normal_deltas: None,
                },
            ],
            skin: skinned.then(|| SkinAttributes {
                joints: vec![[0, 1, 7, 0]; 4],
                weights: vec![[0.5, 0.5, 0.0, 0.0]; 4],
            }),
            base_color: [1.0, 0.0, 0.0, 1.0],
            ..Primitive::default()
        }
    }

    fn asset() -> MeshAsset {
        MeshAsset {
            nodes: vec![node(None), node(Some(0)), node(None)],
            meshes: vec![Mesh {
                name: "m".into(),
                primitives: vec![quad(true), quad(false)],
                target_names: vec!["a".into(), "b".into()],
                default_weights: vec![0.0, 0.0],
            }],
            skins: vec![Skin {
                name: "s".into(),
                joints: vec![0, 1],
                inverse_bind_matrices: vec![Mat4::IDENTITY; 2],
                skeleton: None,
            }],
            instances: vec![MeshInstance {
                node: 2,
                mesh: 0,
                skin: Some(0),
                weights: None,
            }],
            ..MeshAsset::default()
        }
    }

    #[test]
    fn parts_are_contiguous_and_indices_global() {
        let data = SceneData::build(&asset()).unwrap();
        assert_eq!(data.rest.len(), 8);
        assert_eq!(data.parts[1].first_vertex, 4);
        assert_eq!(&data.triangles[6..9], &[4, 5, 6]);
        assert_eq!(data.edges.len() / 2, 2 * 5);
        assert_eq!(data.colors.len(), 8);
    }

    #[test]
    fn skinned_and_rigid_parts_get_palette_slots() {
        let data = SceneData::build(&asset()).unwrap();
        // Slot 0 identity, slots 1..=2 the skin, slot 3 the node of the rigid primitive.
        assert_eq!(data.palette_len, 4);
        let skinned = data.rest[0];
        // Local joint 7 is outside the skin: identity slot 0.
        assert_eq!(skinned.joints01, pack_joints(1, 2));
        assert_eq!(skinned.joints23, pack_joints(0, 1));
        let rigid = data.rest[4];
        assert_eq!(rigid.joints01, pack_joints(3, 0));
        assert_eq!(rigid.weights, [1.0, 0.0, 0.0, 0.0]);
        let world = vec![Mat4::from_translation(Vec3::X); 3];
        let palette = data.palette(&asset(), &world);
        assert_eq!(palette[0], Mat4::IDENTITY);
        assert_eq!(palette[3], world[2]);
    }

    #[test]
    fn shapes_keep_only_nonzero_entries() {
        let data = SceneData::build(&asset()).unwrap();
        // Shape a: vertex 1 (Δp) and vertex 2 (Δn only), in both parts.
        assert_eq!(data.shapes[0].count, 4);
        assert_eq!(data.normal_deltas.len(), 4);
        assert_eq!(data.deltas[0].vertex, 1);
        assert_eq!(data.deltas[1].vertex, 2);
        assert_eq!(data.deltas[2].vertex, 5);
        assert_eq!(data.shapes[1].count, 0);
        assert_eq!(data.shapes[1].normal_first, NO_NORMALS);
        assert_eq!(data.max_delta, 1.0);
        let pose = ScenePose {
            weights: vec![0.5, 1.0],
            locals: Vec::new(),
        };
        let dispatches = data.dispatches(&pose);
        assert_eq!(dispatches.len(), 1);
        assert_eq!(dispatches[0].weight, 0.5);
    }

    #[test]
    fn skeleton_links_joint_parents() {
        let data = SceneData::build(&asset()).unwrap();
        assert_eq!(data.joints, [0, 1]);
        assert_eq!(data.bones, [(0, 1)]);
    }

    #[test]
    fn inbetween_targets_get_their_channel_rule_weights() {
        // Target 0 is an in-between of the channel whose shape is target 1 (full at 0.5 and 1).
        let mut asset = asset();
        asset.meshes[0].primitives[1].targets[1].position_deltas[3] = Vec3::X;
        asset.source.channels.push(crate::mesh::ShapeChannel {
            mesh: 0,
            shape_target: 1,
            keys: vec![(0, 0.5), (1, 1.0)],
        });
        assert_eq!(asset.shapes().len(), 1, "the in-between is not a shape");
        let data = SceneData::build(&asset).unwrap();
        assert_eq!(data.shapes.len(), 2, "the shape, then the in-between");
        assert!(data.shapes.iter().all(|s| s.count > 0));
        let at = |x: f32| {
            let pose = ScenePose {
                weights: vec![x],
                locals: Vec::new(),
            };
            let d = data.dispatches(&pose);
            let weight = |first: u32| {
                d.iter()
                    .find(|m| m.first == first)
                    .map_or(0.0, |m| m.weight)
            };
            (weight(data.shapes[0].first), weight(data.shapes[1].first))
        };
        // (main target, in-between)
        assert_eq!(at(0.25), (0.0, 0.5));
        assert_eq!(at(0.5), (0.0, 1.0));
        assert_eq!(at(0.75), (0.5, 0.5));
        assert_eq!(at(1.0), (1.0, 0.0));
        assert_eq!(at(0.0), (0.0, 0.0));
    }

    #[test]
    fn empty_asset_builds() {
        let data = SceneData::build(&MeshAsset::default()).unwrap();
        assert!(data.rest.is_empty() && data.edges.is_empty());
        assert_eq!(data.palette_len, 1);
    }

    #[test]
    fn edges_are_unique() {
        assert_eq!(
            unique_edges(&[0, 1, 2, 2, 1, 3]),
            [0, 1, 0, 2, 1, 2, 1, 3, 2, 3]
        );
    }
}
