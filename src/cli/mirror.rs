//! `posespace mirror`: the right-side region from the left one (or the other way round).

use super::CliError;
use crate::rig::file::check_against_mesh;
use crate::rig::mirror::{mirror_region, parse_patterns};
use crate::rig::{load_project, save_project};
use std::path::PathBuf;

/// Arguments of `posespace mirror`.
#[derive(Debug, clap::Args)]
pub struct MirrorArgs {
    /// The project; the mirrored region is added to it (the previous file is kept as `.bak`).
    pub project: PathBuf,
    /// The region to mirror.
    #[arg(long)]
    pub region: String,
    /// The new region's name.
    #[arg(long = "as", value_name = "NAME")]
    pub new_name: String,
    /// How joint, shape and pose names map between the sides, e.g. `_L=_R` (repeatable; default: the
    /// first common convention found in the region's joint names).
    #[arg(long = "map", value_name = "LEFT=RIGHT")]
    pub maps: Vec<String>,
}

/// Runs the command.
pub fn run(args: &MirrorArgs) -> Result<(), CliError> {
    let patterns = parse_patterns(&args.maps).map_err(|e| CliError::input(format!("--map {e}")))?;
    let mut loaded = load_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let region = mirror_region(
        &loaded.project,
        &args.region,
        &args.new_name,
        &patterns,
        Some(&loaded.asset),
    )
    .map_err(|e| CliError::input(format!("{}: {e}", args.project.display())))?;
    loaded.project.regions.push(region);
    check_against_mesh(&args.project, &loaded.project, &loaded.asset)
        .map_err(|e| CliError::input(e.to_string()))?;
    save_project(&loaded.project, &args.project).map_err(|e| CliError::input(e.to_string()))
}
