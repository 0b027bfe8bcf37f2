//! Autosave while there are unsaved changes, and recovery after a crash.
//!
//! The sidecar of `NAME.json` is `.NAME.json.autosave` beside it; a project never saved autosaves to
//! the editor's folder. A sidecar is removed once the project is saved or its changes are discarded, so
//! finding one at start means the editor did not get to do that: it offers to recover it.
//!
//! A project with sculpted shapes (the live link, a sculpt import) autosaves them too, beside the
//! sidecar (`.NAME.json.autosave.shapes.glb`, the same binary glTF as the project's own sidecar), so
//! a crash loses no sculpt.

use super::document::Document;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Seconds between autosaves while the project has unsaved changes.
pub const INTERVAL_SECONDS: f64 = 20.0;

/// What an autosave holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// The project file the changes belong to (`None`: never saved).
    pub project_path: Option<PathBuf>,
    /// The mesh (absolute); `None`: the built-in demo mesh.
    pub mesh_path: Option<PathBuf>,
    /// The project text at the time of the autosave.
    pub project: String,
    /// The project's sculpted shapes at that time, when it had any (an autosave written before this
    /// key existed has none).
    #[serde(default)]
    pub shapes: Option<PathBuf>,
}

/// Where the sculpted shapes of the autosave `sidecar_file` go.
fn shapes_path(sidecar_file: &Path) -> PathBuf {
    let mut name = sidecar_file.as_os_str().to_owned();
    name.push(".shapes.glb");
    PathBuf::from(name)
}

/// The sidecar file for a document saved at `path` (or never saved: in the editor's folder `config`).
pub fn sidecar_path(path: Option<&Path>, config: Option<&Path>) -> Option<PathBuf> {
    match path {
        Some(p) => {
            let name = p.file_name()?.to_string_lossy().into_owned();
            Some(p.with_file_name(format!(".{name}.autosave")))
        }
        None => config.map(|d| d.join("untitled.autosave")),
    }
}

/// Writes the document's sidecar; an error names the file.
pub fn write(doc: &Document, config: Option<&Path>) -> Result<(), String> {
    let Some(path) = sidecar_path(doc.path.as_deref(), config) else {
        return Err("no folder for the autosave (set HOME or XDG_CONFIG_HOME)".into());
    };
    let shapes = if doc.project.sculpted.is_empty() {
        None
    } else {
        let file = shapes_path(&path);
        let bytes = crate::mesh::write_glb_with(&doc.project.sculpted.to_asset(), true)
            .map_err(|e| format!("{}: cannot encode the sculpted shapes: {e}", file.display()))?;
        if let Some(dir) = file.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        crate::fileio::write_atomically(&file, &bytes, false)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        Some(file)
    };
    let sidecar = Sidecar {
        project_path: doc.path.clone(),
        mesh_path: doc.mesh_file.clone(),
        project: doc.project.to_json(),
        shapes,
    };
    let text = serde_json::to_string_pretty(&sidecar)
        .map_err(|e| format!("{}: cannot encode: {e}", path.display()))?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    crate::fileio::write_atomically(&path, text.as_bytes(), false)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// A sidecar left for a document at `path`, if one exists and is newer than the project file.
pub fn find(path: Option<&Path>, config: Option<&Path>) -> Option<(PathBuf, Sidecar)> {
    let sidecar_file = sidecar_path(path, config)?;
    let text = std::fs::read_to_string(&sidecar_file).ok()?;
    let sidecar: Sidecar = serde_json::from_str(&text).ok()?;
    if let Some(project) = path {
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        if let (Some(saved), Some(autosaved)) = (modified(project), modified(&sidecar_file))
            && autosaved < saved
        {
            return None;
        }
    }
    Some((sidecar_file, sidecar))
}

/// Removes the sidecar of a document at `path` (after a save or a discard).
pub fn remove(path: Option<&Path>, config: Option<&Path>) {
    if let Some(p) = sidecar_path(path, config) {
        let _ = std::fs::remove_file(shapes_path(&p));
        let _ = std::fs::remove_file(p);
    }
}

/// The sculpted shapes an autosave holds, read back (`None` when it holds none); `name` is the
/// project's own sidecar name they are saved under. The error names the file.
pub fn read_shapes(
    sidecar: &Sidecar,
    name: Option<String>,
) -> Result<Option<crate::rig::sidecar::SculptedShapes>, String> {
    let Some(file) = &sidecar.shapes else {
        return Ok(None);
    };
    let bytes = crate::fileio::read_regular_file(file, crate::rig::sidecar::MAX_SIDECAR_BYTES)
        .map_err(|e| format!("{}: {e}", file.display()))?;
    let label = file.display().to_string();
    let asset =
        crate::mesh::import_gltf_slice(&bytes, file.parent(), &label).map_err(|e| e.to_string())?;
    let name = name.unwrap_or_else(|| "project.shapes.glb".into());
    Ok(Some(crate::rig::sidecar::SculptedShapes::from_asset(
        name, asset,
    )))
}
