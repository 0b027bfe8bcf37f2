//! The built-in demo project (the `arm` region of a generated right arm), embedded in the binary so the
//! editor and the command line open it from anywhere.

use super::build_demo;
use crate::rig::Project;
use crate::rig::file::{LoadedProject, ProjectError, check_against_mesh, parse_project};
use std::path::{Path, PathBuf};

/// The committed demo project file.
pub const DEMO_PROJECT_JSON: &str = include_str!("../../assets/demo_arm.project.json");

/// The committed demo mesh.
pub const DEMO_MESH_GLB: &[u8] = include_bytes!("../../assets/demo_arm.glb");

/// Where the demo lives in the repository, for messages and as the "Save As" suggestion.
pub fn demo_project_path() -> PathBuf {
    PathBuf::from("assets/demo_arm.project.json")
}

/// The demo project, as the generator makes it today (what `assets/demo_arm.project.json` must hold).
pub fn generate_demo_project() -> Project {
    Project {
        mesh: "demo_arm.glb".into(),
        sculpted: Default::default(),
        regions: vec![build_demo().region],
    }
}

/// Loads the embedded demo project and mesh.
pub fn demo_project() -> Result<LoadedProject, ProjectError> {
    let path = demo_project_path();
    let project = parse_project(&path, DEMO_PROJECT_JSON)?;
    let asset =
        crate::mesh::import_gltf_slice(DEMO_MESH_GLB, None, "demo_arm.glb").map_err(|e| {
            ProjectError::Mesh {
                path: path.clone(),
                source: Box::new(e),
            }
        })?;
    check_against_mesh(Path::new(&path), &project, &asset)?;
    Ok(LoadedProject {
        path,
        project,
        asset,
        source: None,
    })
}
