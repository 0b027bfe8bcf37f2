//! The summary of an imported glTF or FBX asset: what `posespace inspect` says about a mesh.

use crate::mesh::{ImportReport, MeshAsset};
use serde::Serialize;

/// An imported asset: its meshes, skins, animations and what the importer fixed.
#[derive(Clone, Debug, Serialize)]
pub struct MeshReport {
    /// The file the asset was imported from, as given.
    pub file: String,
    /// The asset's name (the file's stem).
    pub name: String,
    /// Number of nodes in the file.
    pub nodes: usize,
    /// Sums over all meshes, for a one-line overview.
    pub totals: Totals,
    /// The meshes, in file order.
    pub meshes: Vec<MeshEntry>,
    /// The skins, in file order.
    pub skins: Vec<SkinEntry>,
    /// The animation clips, in file order.
    pub animations: Vec<AnimationEntry>,
    /// What the importer fixed, generated or skipped.
    pub import: ImportEntry,
    /// The file's own units and up axis, for formats that state them (FBX); absent for glTF.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<UnitsEntry>,
}

/// The units and axes a file states; the importer converts to metres and +Y up.
#[derive(Clone, Debug, Serialize)]
pub struct UnitsEntry {
    /// Metres per file unit (0.01 for Maya's centimetres).
    pub unit_meters: f64,
    /// The file's up axis (`+Y`, `+Z`, ...).
    pub up_axis: String,
}

/// Sums over all meshes of an asset.
#[derive(Clone, Debug, Serialize)]
pub struct Totals {
    /// Meshes.
    pub meshes: usize,
    /// Primitives of all meshes.
    pub primitives: usize,
    /// Vertices of all primitives.
    pub vertices: usize,
    /// Triangles of all primitives.
    pub triangles: usize,
    /// Shapes (morph targets addressed as `mesh/target`).
    pub shapes: usize,
    /// Joints of all skins.
    pub joints: usize,
}

/// One mesh: its shapes and its primitives.
#[derive(Clone, Debug, Serialize)]
pub struct MeshEntry {
    /// The mesh's name (`mesh{i}` when the file has none).
    pub name: String,
    /// Its morph targets, in target order.
    pub targets: Vec<TargetEntry>,
    /// Its primitives, in file order.
    pub primitives: Vec<PrimitiveEntry>,
}

/// A morph target of a mesh, shared by its primitives.
#[derive(Clone, Debug, Serialize)]
pub struct TargetEntry {
    /// The target's own name (`target{i}` when the file has none).
    pub name: String,
    /// The shape name projects use, `mesh/target` (unique in the asset).
    pub shape: String,
    /// The mesh's default weight for it.
    pub default_weight: f64,
    /// Sum of |position delta| over all primitives and components.
    pub position_l1: f64,
    /// Vertices it moves, over all primitives.
    pub nonzero_vertices: usize,
}

/// One triangle list of a mesh.
#[derive(Clone, Debug, Serialize)]
pub struct PrimitiveEntry {
    /// Vertices.
    pub vertices: usize,
    /// Indices of the triangle list (`0..n` for a non-indexed primitive; strips and fans converted).
    pub indices: usize,
    /// Triangles (`indices / 3`).
    pub triangles: usize,
    /// `"file"` when the normals come from the file, `"generated"` when the importer computed them.
    pub normals: &'static str,
    /// Whether it has skin attributes (`JOINTS_0`, `WEIGHTS_0`).
    pub skinned: bool,
    /// Its morph targets, in the mesh's target order.
    pub targets: Vec<PrimitiveTargetEntry>,
}

/// A morph target as one primitive holds it: fingerprints to compare with other parsers.
#[derive(Clone, Debug, Serialize)]
pub struct PrimitiveTargetEntry {
    /// The shape name, `mesh/target`.
    pub shape: String,
    /// Sum over vertices and components of |position delta|.
    pub position_l1: f64,
    /// Vertices with a non-zero position delta.
    pub nonzero_vertices: usize,
    /// Like `position_l1` for the normal deltas; `null` when the target has none.
    pub normal_l1: Option<f64>,
    /// Like `nonzero_vertices` for the normal deltas; `null` when the target has none.
    pub normal_nonzero_vertices: Option<usize>,
}

/// A skin.
#[derive(Clone, Debug, Serialize)]
pub struct SkinEntry {
    /// The skin's name (`skin{i}` when the file has none).
    pub name: String,
    /// Number of joints.
    pub joints: usize,
}

/// An animation clip.
#[derive(Clone, Debug, Serialize)]
pub struct AnimationEntry {
    /// The clip's name (`animation{i}` when the file has none).
    pub name: String,
    /// Time of its last keyframe, seconds.
    pub duration: f64,
    /// Number of channels.
    pub channels: usize,
}

/// What the importer had to fix.
#[derive(Clone, Debug, Serialize)]
pub struct ImportEntry {
    /// Human-readable notes, one per issue.
    pub warnings: Vec<String>,
    /// Vertices whose skin weights did not sum to 1 and were normalised.
    pub normalized_skin_weights: usize,
    /// Zero-weight joint slots whose out-of-range index was set to 0.
    pub clamped_joint_indices: usize,
    /// Primitives that got generated normals.
    pub generated_normals: usize,
    /// Triangle strips and fans converted to lists.
    pub converted_primitives: usize,
    /// Point and line primitives left out.
    pub skipped_primitives: usize,
}

/// An `f32` as the `f64` of its shortest decimal (`3.4166667`, not `3.4166667461395264`), so the
/// JSON shows what the file holds.
pub fn shortest(value: f32) -> f64 {
    format!("{value}").parse().unwrap_or(f64::from(value))
}

impl MeshReport {
    /// Summarises `asset`, imported from `file`.
    pub fn new(file: &str, asset: &MeshAsset) -> Self {
        let shapes = asset.shapes();
        let shape_name = |mesh: usize, target: usize| {
            let own = |target: usize| {
                shapes
                    .iter()
                    .find(|s| s.mesh == mesh && s.target == target)
                    .map(|s| s.name.clone())
            };
            // An in-between target is named after its channel's shape and its full weight.
            let inbetween = asset.source.channels.iter().find_map(|c| {
                let key = c
                    .keys
                    .iter()
                    .find(|k| k.0 == target && c.shape_target != target);
                (c.mesh == mesh).then_some(key).flatten().map(|k| {
                    format!(
                        "{} @{}",
                        own(c.shape_target).unwrap_or_default(),
                        shortest(k.1)
                    )
                })
            });
            inbetween
                .or_else(|| own(target))
                .unwrap_or_else(|| format!("target{target}"))
        };
        let meshes: Vec<MeshEntry> = asset
            .meshes
            .iter()
            .enumerate()
            .map(|(m, mesh)| {
                let count = mesh
                    .primitives
                    .iter()
                    .map(|p| p.targets.len())
                    .max()
                    .unwrap_or(0)
                    .max(mesh.target_names.len());
                let targets = (0..count)
                    .map(|t| {
                        let of_target = mesh.primitives.iter().filter_map(|p| p.targets.get(t));
                        TargetEntry {
                            name: mesh
                                .target_names
                                .get(t)
                                .cloned()
                                .unwrap_or_else(|| format!("target{t}")),
                            shape: shape_name(m, t),
                            default_weight: mesh
                                .default_weights
                                .get(t)
                                .copied()
                                .map_or(0.0, shortest),
                            position_l1: of_target.clone().map(|x| x.position_l1()).sum(),
                            nonzero_vertices: of_target.map(|x| x.nonzero_vertices()).sum(),
                        }
                    })
                    .collect();
                let primitives = mesh
                    .primitives
                    .iter()
                    .map(|p| PrimitiveEntry {
                        vertices: p.vertex_count(),
                        indices: p.indices.len(),
                        triangles: p.triangle_count(),
                        normals: if p.normals_generated {
                            "generated"
                        } else {
                            "file"
                        },
                        skinned: p.skin.is_some(),
                        targets: p
                            .targets
                            .iter()
                            .enumerate()
                            .map(|(t, target)| PrimitiveTargetEntry {
                                shape: shape_name(m, t),
                                position_l1: target.position_l1(),
                                nonzero_vertices: target.nonzero_vertices(),
                                normal_l1: target.normal_l1(),
                                normal_nonzero_vertices: target.normal_nonzero_vertices(),
                            })
                            .collect(),
                    })
                    .collect();
                MeshEntry {
                    name: mesh.name.clone(),
                    targets,
                    primitives,
                }
            })
            .collect();
        let primitives = || meshes.iter().flat_map(|m| &m.primitives);
        let totals = Totals {
            meshes: meshes.len(),
            primitives: primitives().count(),
            vertices: primitives().map(|p| p.vertices).sum(),
            triangles: primitives().map(|p| p.triangles).sum(),
            shapes: shapes.len(),
            joints: asset.skins.iter().map(|s| s.joints.len()).sum(),
        };
        Self {
            file: file.to_owned(),
            name: asset.name.clone(),
            nodes: asset.nodes.len(),
            totals,
            meshes,
            skins: asset
                .skins
                .iter()
                .map(|s| SkinEntry {
                    name: s.name.clone(),
                    joints: s.joints.len(),
                })
                .collect(),
            animations: asset
                .animations
                .iter()
                .map(|a| AnimationEntry {
                    name: a.name.clone(),
                    duration: shortest(a.duration()),
                    channels: a.channels.len(),
                })
                .collect(),
            import: import_entry(&asset.report),
            units: asset.source.unit_meters.map(|unit_meters| UnitsEntry {
                unit_meters,
                up_axis: asset.source.up_axis.clone().unwrap_or_else(|| "?".into()),
            }),
        }
    }
}

fn import_entry(report: &ImportReport) -> ImportEntry {
    ImportEntry {
        warnings: report.warnings.clone(),
        normalized_skin_weights: report.normalized_skin_weights,
        clamped_joint_indices: report.clamped_joint_indices,
        generated_normals: report.generated_normals,
        converted_primitives: report.converted_primitives,
        skipped_primitives: report.skipped_primitives,
    }
}
