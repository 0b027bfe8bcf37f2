//! `posespace export`: a project's regions as setups a runtime evaluates without posespace, or
//! (`--gltf`) the whole rig as one glTF file.

use super::CliError;
use super::output::write_file_atomically;
use crate::rig::export::{export_all, export_region, setups_to_json};
use crate::rig::read_project;
use std::path::PathBuf;

/// Arguments of `posespace export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The project file (`.json`).
    pub project: PathBuf,
    /// The region to export; the file then holds one setup object. Without it, every region is
    /// exported and the file holds a JSON array of setups, in project order.
    #[arg(long, value_name = "NAME")]
    pub region: Option<String>,
    /// Where to write the setup JSON (replaced atomically).
    #[arg(long, value_name = "F.json", required_unless_present = "gltf")]
    pub out: Option<PathBuf>,
    /// Write the whole rig as one binary glTF instead: mesh, skin, skeleton and every corrective
    /// as morph targets (names in `extras.targetNames`), replaced atomically. A mesh file
    /// (`.glb`, `.gltf`, `.fbx`) may stand for the project.
    #[arg(long, value_name = "RIG.glb", conflicts_with_all = ["out", "region"])]
    pub gltf: Option<PathBuf>,
    /// With `--gltf`: one clip in the file, with the joint animation and the baked corrective
    /// weights as a morph-weights channel. A CSV of DOF values (frame `n` at `n / fps` seconds)
    /// or a `.glb` / `.gltf` / `.fbx` clip (sampled at `--fps`).
    #[arg(long, value_name = "A.csv|A.glb|A.fbx", requires = "gltf")]
    pub animation: Option<PathBuf>,
    /// With `--animation` from a glTF or FBX file: the clip (may be left out when there is one).
    #[arg(long, value_name = "NAME", requires = "animation")]
    pub clip: Option<String>,
    /// With `--animation`: frames per second (default 30).
    #[arg(long, value_name = "FPS", requires = "animation")]
    pub fps: Option<f64>,
}

/// Runs the command.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    if let Some(gltf) = &args.gltf {
        return super::export_gltf::run(args, gltf);
    }
    let Some(out) = &args.out else {
        return Err(CliError::input(
            "name the output with --out F.json or --gltf RIG.glb",
        ));
    };
    let file = args.project.display().to_string();
    let project = read_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let built = |e: crate::rig::export::SetupError| match e {
        crate::rig::export::SetupError::Build(region) => CliError::region(&file, &region),
        other => CliError::input(format!("{file}: {other}")),
    };
    let text = match &args.region {
        Some(name) => {
            let index = project.region_index(name).ok_or_else(|| {
                let names: Vec<&str> = project.regions.iter().map(|r| r.name.as_str()).collect();
                CliError::input(format!(
                    "{file}: no region \"{name}\" (the project has {})",
                    if names.is_empty() {
                        "none".to_owned()
                    } else {
                        names.join(", ")
                    }
                ))
            })?;
            export_region(&project, index).map_err(built)?.to_json()
        }
        None => setups_to_json(&export_all(&project).map_err(built)?),
    };
    write_file_atomically(out, &text)
}
