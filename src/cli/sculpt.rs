//! `posespace sculpt`: a sculpt of the posed mesh (OBJ or glb) becomes the pose's rest-space
//! corrective, saved in the project's sidecar of sculpted shapes.

use super::{CliError, Output};
use crate::rig::sculpt::{SculptOptions, apply_sculpt, find_pose, invert_sculpt, read_sculpt};
use crate::rig::{load_project, save_project};
use std::path::PathBuf;

/// Arguments of `posespace sculpt`.
#[derive(Debug, clap::Args)]
pub struct SculptArgs {
    /// The project; the shape is saved in its sidecar `NAME.shapes.glb` (previous files kept as `.bak`).
    pub project: PathBuf,
    /// The sample pose the sculpt was made at.
    #[arg(long, value_name = "REGION/POSE")]
    pub pose: String,
    /// The sculpted posed mesh (`.obj` or `.glb`), same vertices in the same order as `posespace
    /// posed` wrote them; faces may be left out.
    #[arg(long, value_name = "SCULPT.obj|SCULPT.glb")]
    pub mesh: PathBuf,
    /// The shape to write, `MESH/NAME` (default: the pose's shape, else `MESH/POSE`).
    #[arg(long, value_name = "MESH/NAME")]
    pub shape: Option<String>,
    /// Leave the deltas of vertices whose skinning transform cannot be inverted as they are, instead
    /// of failing.
    #[arg(long)]
    pub allow_singular: bool,
}

/// Runs the command; a one-line summary goes to `out`.
pub fn run(args: &SculptArgs, out: &mut Output) -> Result<(), CliError> {
    let mut loaded = load_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let project_at = |e: crate::rig::sculpt::SculptError| {
        CliError::input(format!("{}: {e}", args.project.display()))
    };
    let target = find_pose(&loaded.project, &args.pose).map_err(project_at)?;
    let sculpt = read_sculpt(&loaded.asset, &args.mesh).map_err(CliError::input)?;
    let options = SculptOptions {
        shape: args.shape.clone(),
        allow_singular: args.allow_singular,
    };
    let outcome = invert_sculpt(&loaded.project, &loaded.asset, target, &sculpt, &options)
        .map_err(|e| CliError::input(format!("{}: {e}", args.mesh.display())))?;
    apply_sculpt(&mut loaded.project, &mut loaded.asset, &outcome);
    crate::rig::file::check_against_mesh(&args.project, &loaded.project, &loaded.asset)
        .map_err(|e| CliError::input(e.to_string()))?;
    save_project(&loaded.project, &args.project).map_err(|e| CliError::input(e.to_string()))?;
    let mut summary = format!(
        "{}: {} shape \"{}\" for pose {}: {} of {} vertices sculpted, {} nonzero deltas, largest {:.6}\n",
        args.project.display(),
        if outcome.replaces {
            "replaced"
        } else {
            "added"
        },
        outcome.shape,
        args.pose,
        outcome.moved,
        outcome.vertices,
        outcome.nonzero,
        outcome.max_delta
    );
    if !outcome.singular.is_empty() {
        summary.push_str(&format!(
            "{} vertices with a singular skinning transform kept their deltas\n",
            outcome.singular.len()
        ));
    }
    out.write(&summary)
}
