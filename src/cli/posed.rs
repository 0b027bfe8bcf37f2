//! `posespace posed`: the mesh as deformed at a pose (skinning and every active corrective, what the
//! viewport shows), as Wavefront OBJ or binary glTF, for sculpting in another application.

use super::{CliError, load_project_or_demo};
use crate::mesh::obj::write_obj;
use crate::mesh::{MeshAsset, ScenePose, deform, posed_asset, posed_meshes, write_glb};
use crate::rig::{LoadedProject, PoseDriver, Project};
use std::path::{Path, PathBuf};

/// Arguments of `posespace posed`.
#[derive(Debug, clap::Args)]
pub struct PosedArgs {
    /// A project (`.json`) or a mesh (`.glb`, `.gltf`); default: the built-in demo.
    pub file: Option<PathBuf>,
    /// A DOF value in the DOF's units (degrees for rotations). Repeatable; other DOFs stay at their
    /// defaults.
    #[arg(long = "pose", value_name = "REGION/DOF=VALUE")]
    pub poses: Vec<String>,
    /// Where to write: `.obj` (one object per mesh, the mesh's vertex order) or `.glb`.
    #[arg(long, value_name = "OUT.obj|OUT.glb")]
    pub out: PathBuf,
}

/// The output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PosedFormat {
    /// Wavefront OBJ.
    Obj,
    /// Binary glTF.
    Glb,
}

/// The format `path`'s extension asks for.
pub fn format_of(path: &Path) -> Result<PosedFormat, CliError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("obj") => Ok(PosedFormat::Obj),
        Some("glb") => Ok(PosedFormat::Glb),
        _ => Err(CliError::input(format!(
            "{}: the output must end in .obj or .glb",
            path.display()
        ))),
    }
}

/// Loads a project, a bare mesh (a project without regions) or the demo.
pub fn load_file_or_demo(path: Option<&Path>) -> Result<LoadedProject, CliError> {
    let is_mesh = path.is_some_and(|p| {
        matches!(
            p.extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase)
                .as_deref(),
            Some("glb" | "gltf")
        )
    });
    match path {
        Some(p) if is_mesh => {
            let asset = crate::mesh::import_gltf(p).map_err(|e| CliError::input(e.to_string()))?;
            Ok(LoadedProject {
                path: p.to_owned(),
                project: Project::default(),
                asset,
            })
        }
        _ => load_project_or_demo(path),
    }
}

/// The scene pose of `project` at the DOF settings `settings` (`REGION/DOF=VALUE`).
pub fn pose_at(
    loaded: &LoadedProject,
    settings: &[String],
) -> Result<(ScenePose, Vec<Vec<f64>>), CliError> {
    let (project, asset) = (&loaded.project, &loaded.asset);
    let mut values: Vec<Vec<f64>> = project.regions.iter().map(|r| r.default_values()).collect();
    for text in settings {
        let (r, d, v) = super::render::parse_pose(project, text)?;
        values[r][d] = v;
    }
    let mut driver = PoseDriver::new(project, asset)
        .map_err(|e| CliError::input(format!("{}: {e}", loaded.path.display())))?;
    let (pose, _) = driver.pose(project, asset, &values);
    Ok((pose, values))
}

/// The bytes of the posed mesh in `format`.
pub fn posed_bytes(
    asset: &MeshAsset,
    pose: &ScenePose,
    format: PosedFormat,
) -> Result<Vec<u8>, CliError> {
    let scene = deform(asset, pose);
    match format {
        PosedFormat::Obj => Ok(write_obj(&posed_meshes(asset, &scene)).into_bytes()),
        PosedFormat::Glb => write_glb(&posed_asset(asset, &scene))
            .map_err(|e| CliError::internal(format!("cannot write the posed mesh: {e}"))),
    }
}

/// Runs the command.
pub fn run(args: &PosedArgs) -> Result<(), CliError> {
    let format = format_of(&args.out)?;
    let loaded = load_file_or_demo(args.file.as_deref())?;
    let (pose, _) = pose_at(&loaded, &args.poses)?;
    let bytes = posed_bytes(&loaded.asset, &pose, format)?;
    // fileio: the coordinator may switch this to crate::fileio::write_atomically.
    super::output::write_file_atomically(&args.out, bytes)
}
