//! The posed mesh as a file: each mesh deformed by the instance that shows it, in its own vertex
//! order, ready for the OBJ writer or as an unskinned asset for the glb writer.
//!
//! A mesh's vertices are its primitives' vertices one after the other ([`mesh_vertex_ranges`]);
//! a mesh is posed by the first instance that shows it, and a mesh no instance shows is written as
//! it is stored (mesh space, no shapes), so that every mesh of the asset has its vertices in the
//! file. This is the one place that says which vertex of a file is which vertex of the asset.

use glam::Vec3;

use super::deform::DeformedScene;
use super::obj::ObjMesh;
use super::{Mesh, MeshAsset, MeshInstance, Node, Primitive, Transform};

/// For each mesh, the range of its vertices among all of the asset's vertices (mesh order, then
/// primitive order): where an OBJ file written by [`posed_meshes`] holds them.
pub fn mesh_vertex_ranges(asset: &MeshAsset) -> Vec<std::ops::Range<usize>> {
    let mut start = 0;
    asset
        .meshes
        .iter()
        .map(|mesh| {
            let count: usize = mesh.primitives.iter().map(Primitive::vertex_count).sum();
            start += count;
            start - count..start
        })
        .collect()
}

/// Every mesh of `asset` as posed in `scene` (the result of [`super::deform()`]): positions and
/// normals in the mesh's vertex order and its triangles, one [`ObjMesh`] per mesh.
pub fn posed_meshes(asset: &MeshAsset, scene: &DeformedScene) -> Vec<ObjMesh> {
    asset
        .meshes
        .iter()
        .enumerate()
        .map(|(m, mesh)| {
            let instance = asset.instances.iter().position(|i| i.mesh == m);
            let mut out = ObjMesh {
                name: mesh.name.clone(),
                ..ObjMesh::default()
            };
            for (p, primitive) in mesh.primitives.iter().enumerate() {
                let base = out.positions.len() as u32;
                let deformed = instance.and_then(|instance| {
                    scene
                        .parts
                        .iter()
                        .find(|d| d.part.instance == instance && d.part.primitive == p)
                });
                match deformed {
                    Some(d) if d.positions.len() == primitive.vertex_count() => {
                        out.positions.extend_from_slice(&d.positions);
                        out.normals.extend_from_slice(&d.normals);
                    }
                    _ => {
                        out.positions.extend_from_slice(&primitive.positions);
                        out.normals.extend(
                            (0..primitive.vertex_count())
                                .map(|v| primitive.normals.get(v).copied().unwrap_or(Vec3::Z)),
                        );
                    }
                }
                out.triangles.extend(
                    primitive
                        .indices
                        .chunks_exact(3)
                        .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
                );
            }
            out
        })
        .collect()
}

/// Every mesh of `asset` as posed in `scene`, laid out as the file it came from: a mesh with a
/// control-point map (FBX) as its control points, in the file's units and axes, with the file's
/// polygons (what Maya and Blender write as OBJ, and so what a sculpt made there looks like); any
/// other mesh as [`posed_meshes`] writes it. The layout [`control_point_positions`] reads back.
pub fn posed_file_meshes(asset: &MeshAsset, scene: &DeformedScene) -> Vec<ObjMesh> {
    let file_from_world = asset.source.file_from_world;
    let mut meshes = posed_meshes(asset, scene);
    for (m, out) in meshes.iter_mut().enumerate() {
        let (Some(map), Some(mesh)) = (
            asset.source.control_points.iter().find(|c| c.mesh == m),
            asset.meshes.get(m),
        ) else {
            continue;
        };
        let mut points = vec![Vec3::ZERO; map.count];
        let mut offset = 0;
        for (primitive, cps) in mesh.primitives.iter().zip(&map.vertex_control_points) {
            for (v, &cp) in cps.iter().enumerate() {
                if let (Some(slot), Some(&p)) =
                    (points.get_mut(cp as usize), out.positions.get(offset + v))
                {
                    *slot = file_from_world.map_or(p, |f| f.transform_point3(p));
                }
            }
            offset += primitive.vertex_count();
        }
        *out = ObjMesh {
            name: std::mem::take(&mut out.name),
            positions: points,
            polygons: map.polygons.clone(),
            ..ObjMesh::default()
        };
    }
    meshes
}

/// The asset's vertices (in [`mesh_vertex_ranges`] order, world space) from positions laid out as
/// [`posed_file_meshes`] writes them, or `None` when the asset has no control-point map or `points`
/// is not that many. A control point no vertex uses is ignored.
pub fn control_point_positions(asset: &MeshAsset, points: &[Vec3]) -> Option<Vec<Vec3>> {
    if asset.source.control_points.is_empty() || points.len() != file_point_count(asset) {
        return None;
    }
    let world_from_file = asset.source.file_from_world.map(|m| m.inverse());
    let mut out = Vec::new();
    let mut start = 0;
    for (m, mesh) in asset.meshes.iter().enumerate() {
        match asset.source.control_points.iter().find(|c| c.mesh == m) {
            Some(map) => {
                let block = points.get(start..start + map.count)?;
                for (primitive, cps) in mesh.primitives.iter().zip(&map.vertex_control_points) {
                    if cps.len() != primitive.vertex_count() {
                        return None;
                    }
                    for &cp in cps {
                        let p = *block.get(cp as usize)?;
                        out.push(world_from_file.map_or(p, |w| w.transform_point3(p)));
                    }
                }
                start += map.count;
            }
            None => {
                let count: usize = mesh.primitives.iter().map(Primitive::vertex_count).sum();
                out.extend_from_slice(points.get(start..start + count)?);
                start += count;
            }
        }
    }
    Some(out)
}

/// How many points [`posed_file_meshes`] writes: control points for a mapped mesh, vertices else.
pub fn file_point_count(asset: &MeshAsset) -> usize {
    asset
        .meshes
        .iter()
        .enumerate()
        .map(|(m, mesh)| {
            asset
                .source
                .control_points
                .iter()
                .find(|c| c.mesh == m)
                .map_or_else(
                    || mesh.primitives.iter().map(Primitive::vertex_count).sum(),
                    |map| map.count,
                )
        })
        .sum()
}

/// The posed meshes as an unskinned asset (one root node per mesh, no shapes, no skins), for the
/// glb writer: what a viewer shows of the pose.
pub fn posed_asset(asset: &MeshAsset, scene: &DeformedScene) -> MeshAsset {
    let posed = posed_meshes(asset, scene);
    let mut out = MeshAsset {
        name: format!("{}_posed", asset.name),
        ..MeshAsset::default()
    };
    for (m, (mesh, posed)) in asset.meshes.iter().zip(posed).enumerate() {
        let mut start = 0;
        let primitives = mesh
            .primitives
            .iter()
            .map(|primitive| {
                let range = start..start + primitive.vertex_count();
                start = range.end;
                Primitive {
                    positions: posed
                        .positions
                        .get(range.clone())
                        .unwrap_or_default()
                        .to_vec(),
                    normals: posed.normals.get(range).unwrap_or_default().to_vec(),
                    normals_generated: false,
                    indices: primitive.indices.clone(),
                    targets: Vec::new(),
                    skin: None,
                    base_color: primitive.base_color,
                }
            })
            .collect();
        out.meshes.push(Mesh {
            name: mesh.name.clone(),
            primitives,
            target_names: Vec::new(),
            default_weights: Vec::new(),
        });
        out.nodes.push(Node {
            name: mesh.name.clone(),
            parent: None,
            children: Vec::new(),
            rest: Transform::IDENTITY,
        });
        out.instances.push(MeshInstance {
            node: m,
            mesh: m,
            skin: None,
            weights: None,
        });
    }
    out
}
