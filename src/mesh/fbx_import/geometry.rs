//! FBX meshes into primitives: triangulated polygons, vertices split where normals or UVs
//! differ (with the map back to control points), skin clusters and blend channels.

use std::collections::HashMap;

use glam::{Mat4, Vec3};

use super::scene::{NodeIndex, mat4, vec3};
use crate::mesh::error::{ErrorContext, ImportError, ImportErrorKind};
use crate::mesh::{
    ControlPointMap, ImportReport, Mesh, MeshInstance, MorphTarget, Primitive, ShapeChannel, Skin,
    SkinAttributes, SourceInfo, area_weighted_normals,
};

/// Joint slots per vertex on the GPU (and in glTF's `JOINTS_0`).
const MAX_INFLUENCES: usize = 4;

/// The meshes, skins and instances of a scene, and what the clips need to animate them.
pub(super) struct Built {
    pub meshes: Vec<Mesh>,
    pub skins: Vec<Skin>,
    pub instances: Vec<MeshInstance>,
    /// Per mesh: `(index into scene.blend_channels, the channel's shape target)`.
    pub channels: Vec<Vec<(usize, usize)>>,
}

/// Converts every mesh of `scene`, filling `source` with control-point maps and in-between
/// channels.
pub(super) fn meshes(
    scene: &ufbx::Scene,
    index: &NodeIndex,
    ctx: ErrorContext<'_>,
    report: &mut ImportReport,
    source: &mut SourceInfo,
) -> Result<Built, ImportError> {
    let channel_index: HashMap<u32, usize> = scene
        .blend_channels
        .iter()
        .enumerate()
        .map(|(i, c)| (c.element.element_id, i))
        .collect();
    let mut built = Built {
        meshes: Vec::new(),
        skins: Vec::new(),
        instances: Vec::new(),
        channels: Vec::new(),
    };
    for (m, fbx_mesh) in scene.meshes.iter().enumerate() {
        let nodes: Vec<usize> = fbx_mesh
            .element
            .instances
            .iter()
            .filter_map(|n| index.of(n))
            .collect();
        let name = mesh_name(fbx_mesh, scene, &nodes, m);
        let place = format!("mesh {m} {name:?}");
        let geometry = Geometry::build(fbx_mesh, ctx, &place)?;
        let mut primitive = geometry.primitive();
        let mut skin_index = None;
        if let Some(deformer) = fbx_mesh.skin_deformers.first() {
            if fbx_mesh.skin_deformers.len() > 1 {
                report.warnings.push(format!(
                    "{place}: {} skin deformers, only the first is used",
                    fbx_mesh.skin_deformers.len()
                ));
            }
            let fallback = nodes.first().copied().unwrap_or(0);
            let (mut skin, attributes) =
                skin(deformer, &geometry, index, fallback, ctx, &place, report)?;
            if skin.name.is_empty() {
                skin.name = format!("{name}/skin");
            }
            primitive.skin = Some(attributes);
            skin_index = Some(built.skins.len());
            built.skins.push(skin);
        }
        let mut target_names = Vec::new();
        let mut default_weights = Vec::new();
        let mut mesh_channels = Vec::new();
        for deformer in fbx_mesh.blend_deformers.iter() {
            for channel in deformer.channels.iter() {
                let Some(&channel_at) = channel_index.get(&channel.element.element_id) else {
                    continue;
                };
                let channel_name = channel.element.name.to_string();
                let mut keys: Vec<(f32, &ufbx::BlendShape)> = channel
                    .keyframes
                    .iter()
                    .map(|k| (k.target_weight as f32, &*k.shape))
                    .filter(|(w, _)| w.is_finite())
                    .collect();
                if keys.is_empty() {
                    continue;
                }
                keys.sort_by(|a, b| a.0.total_cmp(&b.0));
                let main = keys.len() - 1;
                let mut channel_keys = Vec::new();
                for (k, (full, shape)) in keys.iter().enumerate() {
                    let target = primitive.targets.len();
                    let deltas = geometry.shape_deltas(shape, ctx, &place, &channel_name)?;
                    primitive.targets.push(MorphTarget {
                        position_deltas: deltas,
                        normal_deltas: None,
                    });
                    target_names.push(if k == main {
                        channel_name.clone()
                    } else {
                        format!("{channel_name}@{full}")
                    });
                    let weight = channel.weight as f32;
                    default_weights.push(if k == main && weight.is_finite() {
                        weight
                    } else {
                        0.0
                    });
                    channel_keys.push((target, *full));
                }
                let shape_target = channel_keys[main].0;
                if channel_keys.len() > 1 || channel_keys[main].1 != 1.0 {
                    source.channels.push(ShapeChannel {
                        mesh: m,
                        shape_target,
                        keys: channel_keys,
                    });
                }
                mesh_channels.push((channel_at, shape_target));
            }
        }
        for &node in &nodes {
            built.instances.push(MeshInstance {
                node,
                mesh: m,
                skin: skin_index,
                // glTF forbids an empty weight list on a node.
                weights: (!default_weights.is_empty()).then(|| default_weights.clone()),
            });
        }
        source.control_points.push(ControlPointMap {
            mesh: m,
            count: geometry.control_points,
            vertex_control_points: if primitive.positions.is_empty() {
                Vec::new()
            } else {
                vec![geometry.vertex_control_points.clone()]
            },
            polygons: geometry.polygons.clone(),
        });
        built.meshes.push(Mesh {
            name,
            primitives: if primitive.positions.is_empty() {
                Vec::new()
            } else {
                vec![primitive]
            },
            target_names,
            default_weights,
        });
        built.channels.push(mesh_channels);
    }
    Ok(built)
}

/// The mesh's FBX name, else its first node's, else `mesh{m}`.
fn mesh_name(mesh: &ufbx::Mesh, scene: &ufbx::Scene, nodes: &[usize], m: usize) -> String {
    let own = mesh.element.name.to_string();
    if !own.is_empty() {
        return own;
    }
    nodes
        .first()
        .and_then(|&n| scene.nodes.get(n))
        .map(|n| n.element.name.to_string())
        .filter(|n| !n.is_empty())
        .unwrap_or_else(|| format!("mesh{m}"))
}

/// A mesh's polygons, triangles and split vertices.
struct Geometry {
    control_points: usize,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    normals_generated: bool,
    indices: Vec<u32>,
    vertex_control_points: Vec<u32>,
    polygons: Vec<Vec<u32>>,
}

impl Geometry {
    fn build(mesh: &ufbx::Mesh, ctx: ErrorContext<'_>, place: &str) -> Result<Self, ImportError> {
        let points = &mesh.vertices;
        let corners = &mesh.vertex_indices;
        let invalid = |what: String| ctx.at(place, ImportErrorKind::Invalid(what));
        if points.iter().any(|p| !vec3(p).is_finite()) {
            return Err(invalid("a control point is not finite".into()));
        }
        if points.len() > u32::MAX as usize || corners.len() > u32::MAX as usize {
            return Err(invalid("too many vertices".into()));
        }
        let normal_at = |corner: usize| -> Option<Vec3> {
            let attr = &mesh.vertex_normal;
            if !attr.exists {
                return None;
            }
            let value = attr.values.get(*attr.indices.get(corner)? as usize)?;
            vec3(value).try_normalize()
        };
        let uv_at = |corner: usize| -> [u32; 2] {
            let attr = &mesh.vertex_uv;
            attr.indices
                .get(corner)
                .and_then(|&i| attr.values.get(i as usize))
                .map_or([0; 2], |uv| {
                    [(uv.x as f32).to_bits(), (uv.y as f32).to_bits()]
                })
        };
        let mut geometry = Self {
            control_points: points.len(),
            positions: Vec::new(),
            normals: Vec::new(),
            normals_generated: false,
            indices: Vec::new(),
            vertex_control_points: Vec::new(),
            polygons: Vec::with_capacity(mesh.faces.len()),
        };
        let mut missing_normals = false;
        let mut split: HashMap<(u32, [u32; 3], [u32; 2]), u32> = HashMap::new();
        let mut corner_vertex: HashMap<usize, u32> = HashMap::new();
        let mut triangle_corners = Vec::new();
        for (f, face) in mesh.faces.iter().enumerate() {
            let begin = face.index_begin as usize;
            let count = face.num_indices as usize;
            let Some(face_corners) = begin
                .checked_add(count)
                .filter(|&end| end <= mesh.num_indices)
                .and_then(|end| corners.get(begin..end))
            else {
                return Err(invalid(format!("face {f} lies outside the index list")));
            };
            if let Some(bad) = face_corners.iter().find(|&&c| c as usize >= points.len()) {
                return Err(invalid(format!(
                    "face {f} names control point {bad} of {}",
                    points.len()
                )));
            }
            geometry.polygons.push(face_corners.to_vec());
            if count < 3 {
                continue;
            }
            triangle_corners.resize((count - 2) * 3, 0);
            let triangles = if count == 3 {
                triangle_corners.copy_from_slice(&[
                    face.index_begin,
                    face.index_begin + 1,
                    face.index_begin + 2,
                ]);
                1
            } else {
                mesh.triangulate_face(&mut triangle_corners, *face) as usize
            };
            for &corner in triangle_corners.iter().take(triangles * 3) {
                let corner = corner as usize;
                if corner < begin || corner >= begin + count {
                    return Err(invalid(format!("face {f} triangulates outside itself")));
                }
                let vertex = match corner_vertex.get(&corner) {
                    Some(&v) => v,
                    None => {
                        let cp = corners[corner];
                        let normal = normal_at(corner);
                        missing_normals |= normal.is_none();
                        let n = normal.unwrap_or(Vec3::ZERO);
                        let key = (cp, n.to_array().map(f32::to_bits), uv_at(corner));
                        let next = geometry.positions.len() as u32;
                        let v = *split.entry(key).or_insert(next);
                        if v == next {
                            geometry.positions.push(vec3(&points[cp as usize]));
                            geometry.normals.push(n);
                            geometry.vertex_control_points.push(cp);
                        }
                        corner_vertex.insert(corner, v);
                        v
                    }
                };
                geometry.indices.push(vertex);
            }
        }
        if missing_normals {
            geometry.normals = area_weighted_normals(&geometry.positions, &geometry.indices);
            geometry.normals_generated = true;
        }
        Ok(geometry)
    }

    fn primitive(&self) -> Primitive {
        Primitive {
            positions: self.positions.clone(),
            normals: self.normals.clone(),
            normals_generated: self.normals_generated,
            indices: self.indices.clone(),
            targets: Vec::new(),
            skin: None,
            base_color: [1.0; 4],
        }
    }

    /// A blend shape's offsets per vertex of the primitive.
    fn shape_deltas(
        &self,
        shape: &ufbx::BlendShape,
        ctx: ErrorContext<'_>,
        place: &str,
        channel: &str,
    ) -> Result<Vec<Vec3>, ImportError> {
        let mut per_point = vec![Vec3::ZERO; self.control_points];
        let offsets = &shape.position_offsets;
        let weights = &shape.offset_weights;
        for (k, (&cp, offset)) in shape.offset_vertices.iter().zip(offsets.iter()).enumerate() {
            let weight = if weights.len() == offsets.len() {
                weights.get(k).map_or(1.0, |&w| w as f32)
            } else {
                1.0
            };
            let delta = vec3(offset) * weight;
            let slot = per_point.get_mut(cp as usize);
            match slot {
                Some(slot) if delta.is_finite() => *slot = delta,
                _ => {
                    return Err(ctx.at(
                        format_args!("{place} channel {channel:?}"),
                        ImportErrorKind::Invalid(format!(
                            "offset {k} names control point {cp} of {} or is not finite",
                            self.control_points
                        )),
                    ));
                }
            }
        }
        Ok(self
            .vertex_control_points
            .iter()
            .map(|&cp| per_point[cp as usize])
            .collect())
    }
}

/// A skin deformer as a skin (joints and bind matrices) and per-vertex influences.
fn skin(
    deformer: &ufbx::SkinDeformer,
    geometry: &Geometry,
    index: &NodeIndex,
    fallback_node: usize,
    ctx: ErrorContext<'_>,
    place: &str,
    report: &mut ImportReport,
) -> Result<(Skin, SkinAttributes), ImportError> {
    let mut joints = Vec::new();
    let mut inverse_bind_matrices = Vec::new();
    let mut unbound = 0;
    for cluster in deformer.clusters.iter() {
        let node = cluster.bone_node.as_ref().and_then(|n| index.of(n));
        let matrix = mat4(&cluster.geometry_to_bone);
        match node {
            Some(node) if matrix.is_finite() => {
                joints.push(node);
                inverse_bind_matrices.push(matrix);
            }
            _ => {
                unbound += 1;
                joints.push(fallback_node);
                inverse_bind_matrices.push(Mat4::IDENTITY);
            }
        }
    }
    if unbound > 0 {
        report.warnings.push(format!(
            "{place}: {unbound} skin clusters without a bone or with a broken bind matrix follow the mesh's node"
        ));
    }
    // Slot for control points without weights: they follow the mesh's node, as in ufbx.
    let rigid_slot = joints.len();
    let mut needs_rigid = false;
    let mut per_point = Vec::with_capacity(geometry.control_points);
    let mut reduced = 0usize;
    for cp in 0..geometry.control_points {
        let mut influences: Vec<(usize, f32)> = deformer
            .vertices
            .get(cp)
            .and_then(|v| {
                let begin = v.weight_begin as usize;
                deformer
                    .weights
                    .get(begin..begin.checked_add(v.num_weights as usize)?)
            })
            .unwrap_or(&[])
            .iter()
            .map(|w| (w.cluster_index as usize, w.weight as f32))
            .filter(|&(c, w)| c < rigid_slot && w.is_finite() && w > 0.0)
            .collect();
        influences.sort_by(|a, b| b.1.total_cmp(&a.1));
        if influences.len() > MAX_INFLUENCES {
            reduced += 1;
            influences.truncate(MAX_INFLUENCES);
        }
        let total: f32 = influences.iter().map(|i| i.1).sum();
        let mut slots = [0u16; 4];
        let mut weights = [0.0f32; 4];
        if total > 0.0 && total.is_finite() {
            for (k, (c, w)) in influences.iter().enumerate() {
                slots[k] = u16::try_from(*c).unwrap_or(0);
                weights[k] = w / total;
            }
        } else {
            needs_rigid = true;
            slots[0] = u16::try_from(rigid_slot).unwrap_or(0);
            weights[0] = 1.0;
        }
        per_point.push((slots, weights));
    }
    if needs_rigid {
        joints.push(fallback_node);
        inverse_bind_matrices.push(Mat4::IDENTITY);
    }
    if joints.len() > usize::from(u16::MAX) {
        return Err(ctx.at(
            place,
            ImportErrorKind::Unsupported(format!("{} skin clusters", joints.len())),
        ));
    }
    if reduced > 0 {
        report.warnings.push(format!(
            "{place}: {reduced} vertices have more than {MAX_INFLUENCES} skin influences; the {MAX_INFLUENCES} strongest are kept and renormalised"
        ));
    }
    let (joint_slots, weights) = geometry
        .vertex_control_points
        .iter()
        .map(|&cp| {
            per_point
                .get(cp as usize)
                .copied()
                .unwrap_or(([0; 4], [1.0, 0.0, 0.0, 0.0]))
        })
        .unzip();
    let name = deformer.element.name.to_string();
    Ok((
        Skin {
            name,
            joints,
            inverse_bind_matrices,
            skeleton: None,
        },
        SkinAttributes {
            joints: joint_slots,
            weights,
        },
    ))
}
