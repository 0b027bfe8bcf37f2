//! `posespace inspect [FILE] [--json]`: what a mesh or project holds, and how well a project's poses
//! cover their DOF box.
//!
//! A `.glb`/`.gltf` shows its meshes, primitives, shapes (`mesh/target`, with per-target fingerprints),
//! skins, animations and the import report. A project (`.json`) shows the same for its mesh, then per
//! region its DOFs, poses, pose space (rank, simplices, Delaunay cells, co-spherical splits), the
//! covered fraction of the DOF box with a 95 % interval, the worst-covered pose and a suggested next
//! pose. Without FILE the built-in demo project is inspected.
//!
//! `--json` prints one JSON document whose keys always appear, in this order (`null` where a value
//! does not apply); numbers are JSON numbers, distances normalised units, DOF values degrees:
//!
//! ```text
//! schema 1, kind "mesh"|"project", file, builtin,
//! mesh { file, name, nodes, totals { meshes, primitives, vertices, triangles, shapes, joints },
//!        meshes [ { name, targets [ { name, shape, default_weight, position_l1, nonzero_vertices } ],
//!                   primitives [ { vertices, indices, triangles, normals "file"|"generated", skinned,
//!                                  targets [ { shape, position_l1, nonzero_vertices,
//!                                              normal_l1|null, normal_nonzero_vertices|null } ] } ] } ],
//!        skins [ { name, joints } ], animations [ { name, duration, channels } ],
//!        import { warnings [..], normalized_skin_weights, clamped_joint_indices, generated_normals,
//!                 converted_primitives, skipped_primitives } },
//! project null | { mesh, regions [ { name,
//!        dofs [ { name, joint, channel, min, max, default, range [lo, hi] } ],
//!        poses [ { name, values [..], shape|null, enabled } ], rest_pose|null,
//!        extrapolation { mode "clamp"|"fade"|"radial", radius (fade only) },
//!        space null | { samples, rank, simplices, cells, cospherical_cells, symmetric, virtual_vertices,
//!                       hull_facets },
//!        coverage null | { samples, seed, fraction, ci95 [lo, hi], mean_distance,
//!                          worst { values, normalized, distance } },
//!        next_pose null | { values, normalized, distance, added_coverage, step },
//!        error null | "why the pose space could not be built" } ] }
//! ```
//!
//! Each key is documented on the struct that holds it ([`InspectReport`], [`MeshReport`],
//! [`ProjectReport`] and theirs).

mod mesh_report;
mod project_report;
mod text;

pub use mesh_report::MeshReport;
pub use project_report::{CoverageSettings, ProjectReport};

use super::{CliError, Output};
use crate::demo;
use crate::mesh::{MeshAsset, import_mesh_file};
use crate::rig::{LoadedProject, load_project};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The version of the `--json` document; it changes only when a key changes meaning or goes away.
pub const SCHEMA: u32 = 1;

/// Arguments of `posespace inspect`.
#[derive(Debug, clap::Args)]
pub struct InspectArgs {
    /// A mesh (`.glb`, `.gltf`) or project (`.json`); default: the built-in demo project.
    pub file: Option<PathBuf>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
    /// Monte Carlo points per region for the coverage estimate.
    #[arg(long, value_name = "N", default_value_t = 20_000,
          value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub samples: u64,
    /// Seed of the coverage estimate (the same seed gives the same figures).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Rounding step of the suggested next pose, degrees (0: the exact corner of the DOF box).
    #[arg(long, value_name = "DEG", default_value_t = 5.0, value_parser = parse_step)]
    pub step: f64,
}

fn parse_step(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(step) if step.is_finite() && step >= 0.0 => Ok(step),
        _ => Err(format!(
            "'{text}' is not a step in degrees (a number >= 0; 0 for none)"
        )),
    }
}

/// The whole report, as `--json` prints it.
#[derive(Clone, Debug, Serialize)]
pub struct InspectReport {
    /// [`SCHEMA`].
    pub schema: u32,
    /// `"mesh"` or `"project"`.
    pub kind: &'static str,
    /// The inspected file as given (the demo's repository path for the built-in demo).
    pub file: String,
    /// Whether this is the built-in demo project.
    pub builtin: bool,
    /// The mesh: the file itself, or the project's mesh.
    pub mesh: MeshReport,
    /// The project; `null` for a mesh file.
    pub project: Option<ProjectReport>,
}

/// What kind of file a path names, by its extension.
enum FileKind {
    Mesh,
    Project,
}

fn kind_of(path: &Path) -> Result<FileKind, CliError> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("glb" | "gltf" | "fbx") => Ok(FileKind::Mesh),
        Some("json") => Ok(FileKind::Project),
        _ => Err(CliError::input(format!(
            "{}: not a mesh (.glb, .gltf, .fbx) or project (.json)",
            path.display()
        ))),
    }
}

/// Builds the report for `args` (reads the file, builds every region's pose space).
pub fn report(args: &InspectArgs) -> Result<InspectReport, CliError> {
    let settings = CoverageSettings {
        samples: usize::try_from(args.samples).unwrap_or(usize::MAX),
        seed: args.seed,
        step: args.step,
    };
    let Some(path) = &args.file else {
        let demo = demo::demo_project().map_err(|e| CliError::internal(e.to_string()))?;
        let mesh_file = demo.project.mesh.clone();
        return Ok(project_report(&demo, mesh_file, true, settings));
    };
    match kind_of(path)? {
        FileKind::Mesh => {
            let asset = import_mesh_file(path).map_err(|e| CliError::input(e.to_string()))?;
            let file = path.display().to_string();
            Ok(InspectReport {
                schema: SCHEMA,
                kind: "mesh",
                mesh: MeshReport::new(&file, &asset),
                file,
                builtin: false,
                project: None,
            })
        }
        FileKind::Project => {
            let loaded = load_project(path).map_err(|e| CliError::input(e.to_string()))?;
            let mesh_file = crate::rig::file::mesh_path(path, &loaded.project)
                .display()
                .to_string();
            Ok(project_report(&loaded, mesh_file, false, settings))
        }
    }
}

fn project_report(
    loaded: &LoadedProject,
    mesh_file: String,
    builtin: bool,
    settings: CoverageSettings,
) -> InspectReport {
    let shapes = shape_names(&loaded.asset);
    InspectReport {
        schema: SCHEMA,
        kind: "project",
        file: loaded.path.display().to_string(),
        builtin,
        mesh: MeshReport::new(&mesh_file, &loaded.asset),
        project: Some(ProjectReport::new(&loaded.project, &shapes, settings)),
    }
}

fn shape_names(asset: &MeshAsset) -> Vec<String> {
    asset.shapes().into_iter().map(|s| s.name).collect()
}

/// The report as the `--json` document (pretty-printed, trailing newline).
pub fn to_json(report: &InspectReport) -> Result<String, CliError> {
    let mut text = serde_json::to_string_pretty(report)
        .map_err(|e| CliError::internal(format!("cannot write the report as JSON: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// Runs the command, writing text or JSON to `out` once the whole report is ready.
pub fn run(args: &InspectArgs, out: &mut Output) -> Result<(), CliError> {
    let report = report(args)?;
    let text = if args.json {
        to_json(&report)?
    } else {
        text::render(&report)
    };
    out.write(&text)
}
