//! The shapes a project owns: correctives sculpted in posespace, kept in a sidecar beside the project
//! file (`NAME.shapes.glb` for `NAME.json`), never written into the user's source mesh.
//!
//! The sidecar is a plain binary glTF: one mesh per source mesh that has sculpted shapes, with the same
//! name, the same primitives and vertex counts, the source's rest positions, normals and triangles (so
//! any glTF viewer shows it), and one morph target per sculpted shape, named in `extras.targetNames`.
//! Written by [`crate::mesh::write_glb`] and read back by the importer, its deltas come back bit for bit.
//!
//! At load the sidecar's targets are merged into the source mesh's ([`SculptedShapes::merge_into`]): a
//! target with a name the mesh already has replaces it, a new one is appended. From then on a sculpted
//! shape is a shape like any other for every consumer (viewport, bake, export, render, mirror, inspect).

use std::path::{Path, PathBuf};

use crate::mesh::{Mesh, MeshAsset, MorphTarget, Primitive};

/// The largest sidecar the loader reads (bytes).
pub const MAX_SIDECAR_BYTES: u64 = 1 << 31;

/// The sculpted shapes of a project and the sidecar file that stores them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SculptedShapes {
    /// The sidecar file, relative to the project file (`/` separators), as the project names it.
    pub file: Option<String>,
    /// One entry per source mesh with sculpted shapes: its name, its primitives' rest data and, as
    /// morph targets, the sculpted shapes (named by `target_names`).
    pub meshes: Vec<Mesh>,
}

/// The sidecar's file name for a project saved at `project_path`: `NAME.shapes.glb` for `NAME.json`.
pub fn sidecar_name(project_path: &Path) -> String {
    let stem = project_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "project".into());
    format!("{stem}.shapes.glb")
}

impl SculptedShapes {
    /// Whether the project has no sculpted shapes.
    pub fn is_empty(&self) -> bool {
        self.meshes.iter().all(|m| m.target_names.is_empty())
    }

    /// The `"shapes"` value of the project file: the sidecar, when the project has one.
    pub fn reference(&self) -> Option<String> {
        self.file.clone()
    }

    /// The number of sculpted shapes.
    pub fn len(&self) -> usize {
        self.meshes.iter().map(|m| m.target_names.len()).sum()
    }

    /// The full names (`mesh/target`) of the sculpted shapes.
    pub fn names(&self) -> Vec<String> {
        self.meshes
            .iter()
            .flat_map(|m| {
                m.target_names
                    .iter()
                    .map(move |t| format!("{}/{t}", m.name))
            })
            .collect()
    }

    /// Records the sculpted target `target` of `mesh` (one [`MorphTarget`] per primitive),
    /// replacing a sculpted target of that name.
    pub fn set(&mut self, mesh: &Mesh, target: &str, deltas: Vec<MorphTarget>) {
        let index = match self.meshes.iter().position(|m| m.name == mesh.name) {
            Some(i) => i,
            None => {
                self.meshes.push(base_of(mesh));
                self.meshes.len() - 1
            }
        };
        let own = &mut self.meshes[index];
        match own.target_names.iter().position(|t| t == target) {
            Some(t) => {
                for (primitive, delta) in own.primitives.iter_mut().zip(deltas) {
                    if let Some(slot) = primitive.targets.get_mut(t) {
                        *slot = delta;
                    }
                }
            }
            None => {
                own.target_names.push(target.to_owned());
                own.default_weights.push(0.0);
                for (primitive, delta) in own.primitives.iter_mut().zip(deltas) {
                    primitive.targets.push(delta);
                }
            }
        }
    }

    /// The sidecar as an asset for the glb writer.
    pub fn to_asset(&self) -> MeshAsset {
        MeshAsset {
            name: "shapes".into(),
            meshes: self.meshes.clone(),
            ..MeshAsset::default()
        }
    }

    /// The sculpted shapes read from a sidecar asset (its meshes, as the importer gives them).
    pub fn from_asset(file: String, asset: MeshAsset) -> Self {
        Self {
            file: Some(file),
            meshes: asset.meshes,
        }
    }

    /// Merges the sculpted targets into `asset`'s meshes (see the module docs). The error says which
    /// sidecar mesh does not fit the source mesh.
    pub fn merge_into(&self, asset: &mut MeshAsset) -> Result<(), String> {
        for own in &self.meshes {
            let Some(mesh) = asset.meshes.iter_mut().find(|m| m.name == own.name) else {
                return Err(format!("mesh \"{}\" is not in the source mesh", own.name));
            };
            if mesh.primitives.len() != own.primitives.len() {
                return Err(format!(
                    "mesh \"{}\" has {} primitives here and {} in the source mesh",
                    own.name,
                    own.primitives.len(),
                    mesh.primitives.len()
                ));
            }
            for (p, (a, b)) in own.primitives.iter().zip(&mesh.primitives).enumerate() {
                if a.vertex_count() != b.vertex_count() {
                    return Err(format!(
                        "mesh \"{}\" primitive {p} has {} vertices here and {} in the source mesh",
                        own.name,
                        a.vertex_count(),
                        b.vertex_count()
                    ));
                }
                if a.targets.len() != own.target_names.len() {
                    return Err(format!(
                        "mesh \"{}\" primitive {p} has {} targets for {} names",
                        own.name,
                        a.targets.len(),
                        own.target_names.len()
                    ));
                }
            }
            let source_targets = mesh.primitives.first().map_or(0, |p| p.targets.len());
            if mesh.target_names.len() < source_targets {
                mesh.target_names.extend(
                    (mesh.target_names.len()..source_targets).map(|t| format!("target{t}")),
                );
            }
            for (t, name) in own.target_names.iter().enumerate() {
                let existing = mesh.target_names.iter().position(|n| n == name);
                if existing.is_none() {
                    mesh.target_names.push(name.clone());
                    mesh.default_weights.push(0.0);
                }
                for (primitive, sculpted) in mesh.primitives.iter_mut().zip(&own.primitives) {
                    let delta = sculpted.targets.get(t).cloned().unwrap_or_default();
                    match existing {
                        Some(e) => {
                            if let Some(slot) = primitive.targets.get_mut(e) {
                                *slot = delta;
                            }
                        }
                        None => primitive.targets.push(delta),
                    }
                }
            }
            mesh.default_weights.resize(mesh.target_names.len(), 0.0);
        }
        Ok(())
    }
}

/// The rest data of `mesh` without its targets: the start of its sidecar entry.
fn base_of(mesh: &Mesh) -> Mesh {
    Mesh {
        name: mesh.name.clone(),
        primitives: mesh
            .primitives
            .iter()
            .map(|p| Primitive {
                positions: p.positions.clone(),
                normals: p.normals.clone(),
                normals_generated: false,
                indices: p.indices.clone(),
                targets: Vec::new(),
                skin: None,
                base_color: p.base_color,
            })
            .collect(),
        target_names: Vec::new(),
        default_weights: Vec::new(),
    }
}

/// The sidecar's path for a project file at `project_path` that names it `file`.
pub fn sidecar_path(project_path: &Path, file: &str) -> PathBuf {
    let base = project_path.parent().unwrap_or_else(|| Path::new("."));
    base.join(file.replace('/', std::path::MAIN_SEPARATOR_STR))
}
