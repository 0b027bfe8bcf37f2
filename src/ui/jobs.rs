//! Work that must not freeze the window (imports, file dialogs, rebuilding big pose spaces) runs on a
//! thread; its result comes back through a channel the app drains every frame.

use crate::mesh::MeshAsset;
use crate::rig::{LoadedProject, PoseDriver, RegionError};
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, Sender, channel};

/// What a file dialog was opened for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogPurpose {
    /// Open a project or a mesh.
    Open,
    /// Replace the mesh of the current project.
    ImportMesh,
    /// Choose where to save the project.
    SaveAs,
    /// Choose where to write the selected region's setup for a runtime.
    ExportRegion,
}

/// A finished background task.
pub enum JobDone {
    /// A project and its mesh were read.
    Project(Result<LoadedProject, String>, PathBuf),
    /// A mesh was imported (for a new project, or to replace the current mesh).
    Mesh(Result<MeshAsset, String>, PathBuf, DialogPurpose),
    /// The pose spaces were rebuilt for document revision `revision`.
    Rebuilt(u64, Result<PoseDriver, RegionError>),
    /// A file dialog closed (`None`: cancelled).
    Dialog(DialogPurpose, Option<PathBuf>),
    /// The coverage of region `region` at document revision `revision` was measured.
    Coverage(u64, usize, Box<CoverageReport>),
}

/// What the coverage panel shows of one region.
#[derive(Clone, Debug)]
pub struct CoverageReport {
    /// The Monte Carlo coverage and the worst-covered point.
    pub coverage: crate::interp::Coverage,
    /// The pose to sculpt next.
    pub suggestion: Option<crate::interp::Suggestion>,
    /// Poorly shaped simplices, worst first.
    pub slivers: Vec<crate::interp::Sliver>,
}

/// The background tasks in flight and the channel their results arrive on.
pub struct Jobs {
    sender: Sender<JobDone>,
    receiver: Receiver<JobDone>,
    /// Labels of the tasks running, for the status bar.
    pub running: Vec<&'static str>,
}

impl Default for Jobs {
    fn default() -> Self {
        let (sender, receiver) = channel();
        Self {
            sender,
            receiver,
            running: Vec::new(),
        }
    }
}

impl Jobs {
    /// Runs `work` on a new thread; its result arrives through [`Self::poll`] and wakes the UI.
    pub fn spawn(
        &mut self,
        label: &'static str,
        ctx: &egui::Context,
        work: impl FnOnce() -> JobDone + Send + 'static,
    ) {
        self.running.push(label);
        let sender = self.sender.clone();
        let ctx = ctx.clone();
        std::thread::spawn(move || {
            let done = work();
            let _ = sender.send(done);
            ctx.request_repaint();
        });
    }

    /// The tasks that finished since the last call.
    pub fn poll(&mut self) -> Vec<JobDone> {
        let done: Vec<JobDone> = self.receiver.try_iter().collect();
        for d in &done {
            let label = match d {
                JobDone::Project(..) => "opening",
                JobDone::Mesh(..) => "importing",
                JobDone::Rebuilt(..) => "rebuilding",
                JobDone::Dialog(..) => "dialog",
                JobDone::Coverage(..) => "coverage",
            };
            if let Some(i) = self.running.iter().position(|l| *l == label) {
                self.running.remove(i);
            }
        }
        done
    }
}

/// Opens a native file dialog on a thread (rfd's portal dialog blocks its caller).
pub fn file_dialog(
    jobs: &mut Jobs,
    ctx: &egui::Context,
    purpose: DialogPurpose,
    suggested: Option<PathBuf>,
) {
    jobs.spawn("dialog", ctx, move || {
        let mut dialog = rfd::FileDialog::new();
        dialog = match purpose {
            DialogPurpose::Open => dialog
                .add_filter("posespace project or mesh", &["json", "glb", "gltf", "fbx"])
                .add_filter("any file", &["*"]),
            DialogPurpose::ImportMesh => {
                dialog.add_filter("glTF or FBX mesh", &["glb", "gltf", "fbx"])
            }
            DialogPurpose::SaveAs => dialog.add_filter("posespace project", &["json"]),
            DialogPurpose::ExportRegion => dialog.add_filter("region setup", &["json"]),
        };
        if let Some(path) = &suggested {
            if let Some(dir) = path.parent() {
                dialog = dialog.set_directory(dir);
            }
            if let Some(name) = path.file_name() {
                dialog = dialog.set_file_name(name.to_string_lossy());
            }
        }
        let chosen = match purpose {
            DialogPurpose::Open | DialogPurpose::ImportMesh => dialog.pick_file(),
            DialogPurpose::SaveAs | DialogPurpose::ExportRegion => dialog.save_file(),
        };
        JobDone::Dialog(purpose, chosen)
    });
}
