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
