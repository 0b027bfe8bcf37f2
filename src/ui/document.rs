//! The document being edited: the project, its mesh, where it lives and whether it is saved.

use crate::mesh::MeshAsset;
use crate::rig::{LoadedProject, Project};
use std::path::PathBuf;

/// A project open in the editor.
#[derive(Clone, Debug)]
pub struct Document {
    /// The project being edited.
    pub project: Project,
    /// Its mesh (kept when the project is edited; replaced by an import).
    pub asset: MeshAsset,
    /// Where the project is saved; `None` until the first "Save As" (the built-in demo, an imported
    /// mesh).
    pub path: Option<PathBuf>,
    /// The mesh file (absolute); `None` for the built-in demo's embedded mesh.
    pub mesh_file: Option<PathBuf>,
    /// The project text as last saved or loaded, to tell whether there are unsaved changes.
    saved_text: String,
    /// Bumped on every edit, so views can tell the project changed without comparing it.
    pub revision: u64,
}

impl Document {
    /// A document for a project loaded from `path` (`None`: the built-in demo).
    pub fn from_loaded(loaded: LoadedProject, path: Option<PathBuf>) -> Self {
        let saved_text = if path.is_some() {
            loaded.project.to_json()
        } else {
            String::new()
        };
        let mesh_file = path
            .as_ref()
            .map(|p| absolute(&crate::rig::file::mesh_path(p, &loaded.project)));
        Self {
            project: loaded.project,
            asset: loaded.asset,
            path,
            mesh_file,
            saved_text,
            revision: 0,
        }
    }

    /// A new, unsaved document for a mesh read from `mesh_file`.
    pub fn unsaved(project: Project, asset: MeshAsset, mesh_file: Option<PathBuf>) -> Self {
        Self {
            project,
            asset,
            path: None,
            mesh_file,
            saved_text: String::new(),
            revision: 0,
        }
    }

    /// Whether the project differs from the file on disk (always, for a project never saved that has
    /// been edited).
    pub fn is_dirty(&self) -> bool {
        if self.path.is_none() {
            return self.revision > 0;
        }
        self.project.to_json() != self.saved_text
    }

    /// The project with its mesh path made relative to where it will be saved (`/` separators).
    pub fn project_for(&self, path: &std::path::Path) -> Project {
        let mut project = self.project.clone();
        if let Some(mesh) = &self.mesh_file {
            project.mesh = relative_path(path.parent().unwrap_or(std::path::Path::new(".")), mesh);
        }
        project
    }

    /// Records that the project was just written to `path`.
    pub fn mark_saved(&mut self, path: PathBuf) {
        self.saved_text = self.project.to_json();
        self.path = Some(path);
    }

    /// Bumps the revision after an edit.
    pub fn touch(&mut self) {
        self.revision += 1;
    }

    /// The file name, or what stands for it before the first save.
    pub fn display_name(&self) -> String {
        self.path.as_ref().and_then(|p| p.file_name()).map_or_else(
            || "untitled".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        )
    }

    /// The title shown in the window bar.
    pub fn title(&self) -> String {
        format!(
            "{}{} - posespace",
            if self.is_dirty() { "* " } else { "" },
            self.display_name()
        )
    }
}

/// `path` made absolute against the current directory (without touching the file system).
pub fn absolute(path: &std::path::Path) -> PathBuf {
    if path.is_absolute() {
        path.to_owned()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_owned())
    }
}

/// `target` relative to the folder `base` (both absolute), with `/` separators, as project files store
/// mesh paths; falls back to the absolute path across drives.
pub fn relative_path(base: &std::path::Path, target: &std::path::Path) -> String {
    let base = absolute(base);
    let target = absolute(target);
    let b: Vec<_> = base.components().collect();
    let t: Vec<_> = target.components().collect();
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return target.to_string_lossy().replace('\\', "/");
    }
    let mut parts: Vec<String> = std::iter::repeat_n("..".to_owned(), b.len() - common).collect();
    parts.extend(
        t[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::relative_path;
    use std::path::Path;

    #[test]
    fn mesh_paths_are_relative_to_the_project_folder() {
        assert_eq!(
            relative_path(Path::new("/a/b"), Path::new("/a/b/m.glb")),
            "m.glb"
        );
        assert_eq!(
            relative_path(Path::new("/a/b"), Path::new("/a/c/m.glb")),
            "../c/m.glb"
        );
    }
}
