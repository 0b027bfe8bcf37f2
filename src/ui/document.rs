//! The document being edited: the project, its mesh, where it lives, its undo history, the selection
//! and the DOF values; whether it is saved is a comparison of two numbers, never of serialised text.
//!
//! The mesh the editor shows is derived: the mesh as its file has it, with the project's sculpted
//! shapes merged in ([`crate::rig::SculptedShapes::merge_into`], as loading the project does). Undo
//! restores the project and the source mesh together, so undoing a sculpt or a mesh import gives back
//! the mesh that went with it.

use super::history::History;
use crate::mesh::MeshAsset;
use crate::rig::sidecar::SculptedShapes;
use crate::rig::{LoadedProject, Project, linked_dofs};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// A revision no document of this process has had: revisions come from one counter, so that a
/// result computed for another document (a rebuild or a coverage still running when a file was
/// opened) never matches this one's.
fn next_revision() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// What one undo step restores: the project and the mesh it was edited against.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The project.
    pub project: Project,
    /// The mesh as its file has it, without the project's sculpted shapes.
    pub source: Arc<MeshAsset>,
    /// The mesh file (absolute); `None` for the built-in demo's embedded mesh.
    pub mesh_file: Option<PathBuf>,
}

/// A project open in the editor, with everything the user changes about it.
#[derive(Clone, Debug)]
pub struct Document {
    /// The project being edited.
    pub project: Project,
    /// The mesh as shown: `source` with the project's sculpted shapes merged in.
    asset: Arc<MeshAsset>,
    /// The mesh as its file has it.
    source: Arc<MeshAsset>,
    /// The sculpted shapes merged into `asset` (to tell when it must be derived again).
    merged: SculptedShapes,
    /// Bumped whenever `asset` is derived again (a sculpt, its undo, a mesh import).
    asset_revision: u64,
    /// Why the sculpted shapes were left out of `asset`, until the app shows it.
    problem: Option<String>,
    /// Where the project is saved; `None` until the first "Save As" (the built-in demo, an imported
    /// mesh).
    pub path: Option<PathBuf>,
    /// The mesh file (absolute); `None` for the built-in demo's embedded mesh.
    pub mesh_file: Option<PathBuf>,
    /// Undo and redo.
    pub history: History<Snapshot>,
    /// The current DOF values, per region.
    pub values: Vec<Vec<f64>>,
    /// The selected region (an index kept in range by every edit).
    pub region: usize,
    /// The selected pose of the selected region (kept in range by every edit).
    pub selected_pose: Option<usize>,
    /// New on every change of the project or its mesh (edit, undo, redo), so derived data can tell
    /// it changed without comparing it; unique in the process ([`next_revision`]).
    pub revision: u64,
    /// Which state of the project this is: each edit makes a new one, undo and redo go back to one.
    content: u64,
    /// The `content` last saved or loaded.
    saved_content: u64,
    /// The next fresh `content`.
    next_content: u64,
}

impl Document {
    /// A document for a project loaded from `path` (`None`: the built-in demo).
    pub fn from_loaded(loaded: LoadedProject, path: Option<PathBuf>) -> Self {
        let mesh_file = path
            .as_ref()
            .map(|p| absolute(&crate::rig::file::mesh_path(p, &loaded.project)));
        let asset = Arc::new(loaded.asset);
        let source = loaded.source.map_or_else(|| asset.clone(), Arc::new);
        let merged = loaded.project.sculpted.clone();
        let mut doc = Self::unsaved(loaded.project, MeshAsset::default(), mesh_file);
        doc.asset = asset;
        doc.source = source;
        doc.merged = merged;
        doc.path = path;
        doc
    }

    /// A new, unsaved document for a mesh read from `mesh_file` (a project whose sculpted shapes are
    /// merged into the mesh here).
    pub fn unsaved(project: Project, asset: MeshAsset, mesh_file: Option<PathBuf>) -> Self {
        let values = project.regions.iter().map(|r| r.default_values()).collect();
        let source = Arc::new(asset);
        let mut doc = Self {
            project,
            asset: source.clone(),
            source,
            merged: SculptedShapes::default(),
            asset_revision: 0,
            problem: None,
            path: None,
            mesh_file,
            history: History::default(),
            values,
            region: 0,
            selected_pose: None,
            revision: next_revision(),
            content: 0,
            saved_content: 0,
            next_content: 1,
        };
        doc.derive_asset_or_report();
        doc
    }

    /// The mesh as shown and used everywhere: the source mesh with the sculpted shapes.
    pub fn asset(&self) -> &MeshAsset {
        &self.asset
    }

    /// The mesh as its file has it, without the project's sculpted shapes.
    pub fn source_asset(&self) -> &MeshAsset {
        &self.source
    }

    /// [`Document::asset`], shared (for a thread that reads files against it).
    pub fn shared_asset(&self) -> Arc<MeshAsset> {
        self.asset.clone()
    }

    /// [`Document::source_asset`], shared (to read it while the document is edited).
    pub fn shared_source(&self) -> Arc<MeshAsset> {
        self.source.clone()
    }

    /// Bumped whenever [`Document::asset`] changes (so the viewport knows to upload it again).
    pub fn asset_revision(&self) -> u64 {
        self.asset_revision
    }

    /// Derives `asset` again when the project's sculpted shapes are not the ones merged into it. The
    /// error says why they do not fit the mesh (then the mesh is shown without them).
    fn derive_asset(&mut self) -> Result<(), String> {
        if self.project.sculpted.meshes == self.merged.meshes {
            return Ok(());
        }
        self.merged = self.project.sculpted.clone();
        self.asset_revision += 1;
        if self.merged.is_empty() {
            self.asset = self.source.clone();
            return Ok(());
        }
        let mut asset = (*self.source).clone();
        let merged = self.merged.merge_into(&mut asset);
        self.asset = match merged {
            Ok(()) => Arc::new(asset),
            Err(_) => self.source.clone(),
        };
        merged
    }

    /// [`Document::derive_asset`], keeping its error for [`Document::take_problem`].
    fn derive_asset_or_report(&mut self) {
        if let Err(e) = self.derive_asset() {
            self.problem = Some(format!(
                "the project's sculpted shapes do not fit this mesh and are left out: {e}"
            ));
        }
    }

    /// A problem found while deriving the mesh (sculpted shapes that do not fit it), for the app to
    /// show once.
    pub fn take_problem(&mut self) -> Option<String> {
        self.problem.take()
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            project: self.project.clone(),
            source: self.source.clone(),
            mesh_file: self.mesh_file.clone(),
        }
    }

    fn restore(&mut self, snapshot: Snapshot) {
        if !Arc::ptr_eq(&snapshot.source, &self.source) {
            self.source = snapshot.source;
            // The same sculpted shapes over another mesh: derive again.
            self.merged = SculptedShapes::default();
            self.asset = self.source.clone();
            self.asset_revision += 1;
        }
        self.mesh_file = snapshot.mesh_file;
        self.project = snapshot.project;
    }

    /// Whether the project differs from the file on disk (for a project never saved: whether it was
    /// edited). Undoing back to the saved state makes it clean again.
    pub fn is_dirty(&self) -> bool {
        self.content != self.saved_content
    }

    /// The project as it will be saved at `path`: its mesh path relative to it (`/` separators) and
    /// its sculpted shapes in the sidecar beside it, as [`crate::rig::save_project`] names it.
    pub fn project_for(&self, path: &std::path::Path) -> Project {
        let mut project = self.project.clone();
        if let Some(mesh) = &self.mesh_file {
            project.mesh = relative_path(path.parent().unwrap_or(std::path::Path::new(".")), mesh);
        }
        if !project.sculpted.is_empty() {
            project.sculpted.file = Some(crate::rig::sidecar::sidecar_name(path));
        }
        project
    }

    /// Records that `project` (this document's, with the mesh path as written) was just written to
    /// `path`.
    pub fn mark_saved(&mut self, path: PathBuf, project: Project) {
        if project != self.project {
            self.project = project;
            self.revision = next_revision();
        }
        self.saved_content = self.content;
        self.path = Some(path);
    }

    /// Marks the project as changed without an undo step (recovered changes that still need a save).
    pub fn mark_changed(&mut self) {
        self.content = self.fresh_content();
        self.revision = next_revision();
    }

    fn fresh_content(&mut self) -> u64 {
        let c = self.next_content;
        self.next_content += 1;
        c
    }

    /// Applies an edit to the project, recorded for undo under `label`; returns whether it changed
    /// anything.
    pub fn edit(&mut self, label: &str, change: impl FnOnce(&mut Project)) -> bool {
        let before = self.snapshot();
        change(&mut self.project);
        if self.project == before.project {
            return false;
        }
        self.history.record(label, before, self.content);
        self.content = self.fresh_content();
        self.after_change();
        true
    }

    /// Replaces the mesh, recorded for undo (the project's mesh path changes with it).
    pub fn replace_mesh(&mut self, asset: MeshAsset, path: PathBuf) {
        let before = self.snapshot();
        self.source = Arc::new(asset);
        self.merged = SculptedShapes::default();
        self.asset = self.source.clone();
        self.asset_revision += 1;
        self.project.mesh = path.to_string_lossy().into_owned();
        self.mesh_file = Some(path);
        self.history.record("import mesh", before, self.content);
        self.content = self.fresh_content();
        self.after_change();
    }

    /// Undoes the last edit; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        let step = self.history.undo(&self.snapshot(), self.content);
        self.go_to(step)
    }

    /// Redoes the last undone edit; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        let step = self.history.redo(&self.snapshot(), self.content);
        self.go_to(step)
    }

    /// Restores the state an undo or redo step gives back (with its content id), if there was one.
    fn go_to(&mut self, step: Option<(Snapshot, u64)>) -> bool {
        let Some((snapshot, content)) = step else {
            return false;
        };
        self.restore(snapshot);
        self.content = content;
        self.after_change();
        true
    }

    fn after_change(&mut self) {
        self.revision = next_revision();
        self.derive_asset_or_report();
        self.sync_values();
        self.region = self
            .region
            .min(self.project.regions.len().saturating_sub(1));
        if let Some(p) = self.selected_pose
            && self
                .project
                .regions
                .get(self.region)
                .is_none_or(|r| p >= r.poses.len())
        {
            self.selected_pose = None;
        }
    }

    /// Keeps the current values in step with the regions and DOFs (matched by name).
    fn sync_values(&mut self) {
        let old = std::mem::take(&mut self.values);
        self.values = self
            .project
            .regions
            .iter()
            .enumerate()
            .map(|(r, region)| {
                region
                    .dofs
                    .iter()
                    .enumerate()
                    .map(|(d, dof)| {
                        old.get(r)
                            .and_then(|v| v.get(d))
                            .copied()
                            .filter(|v| v.is_finite())
                            .unwrap_or(dof.default)
                    })
                    .collect()
            })
            .collect();
    }

    /// Sets one DOF value, and the DOFs of other regions that read the same joint channel.
    pub fn set_value(&mut self, region: usize, dof: usize, value: f64) {
        if !value.is_finite() {
            return;
        }
        if let Some(v) = self.values.get_mut(region).and_then(|r| r.get_mut(dof)) {
            *v = value;
        }
        for group in linked_dofs(&self.project) {
            if group.contains(&(region, dof)) {
                for (r, d) in group {
                    if let Some(v) = self.values.get_mut(r).and_then(|x| x.get_mut(d)) {
                        *v = value;
                    }
                }
            }
        }
    }

    /// The index of region `name`.
    pub fn region_index(&self, name: &str) -> Option<usize> {
        self.project.regions.iter().position(|r| r.name == name)
    }

    /// The indices of pose `pose` of region `region`.
    pub fn pose_index(&self, region: &str, pose: &str) -> Option<(usize, usize)> {
        let r = self.region_index(region)?;
        let p = self
            .project
            .regions
            .get(r)?
            .poses
            .iter()
            .position(|x| x.name == pose)?;
        Some((r, p))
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
    use super::{Document, relative_path};
    use std::path::Path;

    #[test]
    fn undoing_a_mesh_import_gives_back_the_mesh_and_its_file() {
        let demo = crate::demo::demo_project().unwrap();
        let vertices = demo.asset.vertex_count();
        let mut doc = Document::from_loaded(demo, None);
        let revision = doc.asset_revision();
        doc.replace_mesh(crate::mesh::MeshAsset::default(), "/m/other.glb".into());
        assert_eq!(doc.asset().vertex_count(), 0);
        assert!(doc.asset_revision() > revision, "the viewport is told");
        assert!(doc.undo());
        assert_eq!(doc.asset().vertex_count(), vertices);
        assert_eq!(doc.mesh_file, None);
        assert!(doc.redo());
        assert_eq!(doc.asset().vertex_count(), 0);
        assert_eq!(doc.mesh_file.as_deref(), Some(Path::new("/m/other.glb")));
    }

    #[test]
    fn no_two_documents_share_a_revision() {
        // A result still running for the demo must not match the file opened after it.
        let mut first = Document::from_loaded(crate::demo::demo_project().unwrap(), None);
        let second = Document::from_loaded(crate::demo::demo_project().unwrap(), None);
        assert_ne!(first.revision, second.revision);
        let before = first.revision;
        first.mark_changed();
        assert_ne!(first.revision, before);
        assert_ne!(first.revision, second.revision);
    }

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
