//! `posespace posed`: the mesh as deformed at a pose (skinning and every active corrective, what the
//! viewport shows), as Wavefront OBJ or binary glTF, for sculpting in another application.

use super::{CliError, load_project_or_demo};
use crate::mesh::obj::{ObjMesh, write_obj};
use crate::mesh::{
    MeshAsset, ScenePose, deform, posed_asset, posed_control_points, posed_file_meshes,
    posed_meshes, write_glb,
};
use crate::rig::{LoadedProject, PoseDriver};
use std::path::{Path, PathBuf};

/// Arguments of `posespace posed`.
#[derive(Debug, clap::Args)]
pub struct PosedArgs {
    /// A project (`.json`) or a mesh (`.glb`, `.gltf`, `.fbx`); default: the built-in demo.
    pub file: Option<PathBuf>,
    /// A DOF value in the DOF's units (degrees for rotations). Repeatable; other DOFs stay at their
    /// defaults.
    #[arg(long = "pose", value_name = "REGION/DOF=VALUE")]
    pub poses: Vec<String>,
    /// Where to write: `.obj` (one object per mesh, the mesh's vertex order) or `.glb`.
    #[arg(long, value_name = "OUT.obj|OUT.glb")]
    pub out: PathBuf,
    /// Pose the mesh by a clip instead of DOF values: a `.glb`, `.gltf` or `.fbx` file with
    /// animation clips (it may be FILE itself). The clip's joints and blend-shape weights are used,
    /// as the application that made the file evaluates it.
    #[arg(long, value_name = "A.glb|A.gltf|A.fbx", conflicts_with = "poses")]
    pub animation: Option<PathBuf>,
    /// The clip of `--animation` (may be left out when the file has exactly one).
    #[arg(long, value_name = "NAME", requires = "animation")]
    pub clip: Option<String>,
    /// The time in the clip, in seconds (default 0).
    #[arg(long, value_name = "SECONDS", requires = "animation")]
    pub time: Option<f64>,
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
        PosedFormat::Obj => Ok(write_obj(&posed_file_meshes(asset, &scene)).into_bytes()),
        PosedFormat::Glb => write_glb(&posed_asset(asset, &scene))
            .map_err(|e| CliError::internal(format!("cannot write the posed mesh: {e}"))),
    }
}

/// The mesh posed by clip `clip` of `animation` at `time` seconds, as OBJ. An FBX mesh is written
/// as the file has it (its `v` lines the control points in FBX order, its faces the FBX polygons:
/// what Maya and Blender write); a glTF mesh in its own vertex order with its triangles.
pub fn clip_obj(
    loaded: &LoadedProject,
    animation: &Path,
    clip: Option<&str>,
    time: f64,
) -> Result<String, CliError> {
    if !time.is_finite() {
        return Err(CliError::input(format!(
            "--time {time}: not a finite number"
        )));
    }
    let clip = super::bake::pick_clip(loaded, animation, clip)?;
    let asset = &loaded.asset;
    if asset.source.control_points.is_empty() {
        let pose = ScenePose::from_animation(asset, &clip, time as f32);
        return Ok(write_obj(&posed_meshes(asset, &deform(asset, &pose))));
    }
    let meshes: Vec<ObjMesh> = posed_control_points(asset, Some(&clip), time as f32)
        .into_iter()
        .map(|posed| ObjMesh {
            name: posed.node_name,
            positions: posed.positions,
            polygons: posed.polygons,
            ..ObjMesh::default()
        })
        .collect();
    Ok(write_obj(&meshes))
}

/// Runs the command.
pub fn run(args: &PosedArgs) -> Result<(), CliError> {
    let format = format_of(&args.out)?;
    let loaded = load_project_or_demo(args.file.as_deref())?;
    let bytes = match &args.animation {
        Some(animation) => {
            if format != PosedFormat::Obj {
                return Err(CliError::input(format!(
                    "{}: a clip's frame is written as OBJ (.obj), to compare with the OBJ your application writes",
                    args.out.display()
                )));
            }
            clip_obj(
                &loaded,
                animation,
                args.clip.as_deref(),
                args.time.unwrap_or(0.0),
            )?
            .into_bytes()
        }
        None => {
            let (pose, _) = pose_at(&loaded, &args.poses)?;
            posed_bytes(&loaded.asset, &pose, format)?
        }
    };
    crate::fileio::write_atomically(&args.out, &bytes, false)
        .map_err(|e| CliError::input(format!("{}: cannot write: {e}", args.out.display())))
}
