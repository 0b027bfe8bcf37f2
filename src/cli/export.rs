//! `posespace export`: a project's regions as setups a runtime evaluates without posespace.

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
    #[arg(long, value_name = "F.json")]
    pub out: PathBuf,
}

/// Runs the command.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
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
    write_file_atomically(&args.out, &text)
}
