//! Work that must not freeze the window (imports, file dialogs, rebuilding big pose spaces) runs on a
//! thread; its result comes back through a channel the app drains every frame.

use super::command::FilePurpose;
use crate::mesh::MeshAsset;
use crate::rig::{LoadedProject, PoseDriver, RegionError};
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

/// How a native file dialog ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NativeAnswer {
    /// The user chose this file.
    Chosen(PathBuf),
    /// The user cancelled.
    Cancelled,
    /// The dialog could not open (the reason, for the user).
    Unavailable(String),
}

/// A stand-in for the desktop's file dialog (tests): answers `None` like a cancel, or a file.
pub type NativeDialogFn = fn(FilePurpose, Option<PathBuf>) -> Option<PathBuf>;

/// A native dialog that answers "nothing" sooner than this was not shown to anyone: rfd answers at
/// once, as for a cancel, when no XDG desktop portal runs (a person takes far longer to cancel).
const UNAVAILABLE_WITHIN: Duration = Duration::from_millis(150);

/// A finished background task.
pub enum JobDone {
    /// A project and its mesh were read.
    Project(Result<Box<LoadedProject>, String>, PathBuf),
    /// A mesh was imported (for a new project, or to replace the current mesh).
    Mesh(Result<Box<MeshAsset>, String>, PathBuf, FilePurpose),
    /// The pose spaces were rebuilt for document revision `revision`.
    Rebuilt(u64, Result<PoseDriver, RegionError>),
    /// A native file dialog closed.
    Dialog(FilePurpose, NativeAnswer),
}

/// What the coverage panel shows of one region.
#[derive(Clone, Debug)]
pub struct CoverageReport {
    /// The Monte Carlo coverage and the worst-covered point.
    pub coverage: crate::interp::Coverage,
    /// The pose to sculpt next, for the lowest error ([`crate::interp::sculpt_next`]).
    pub sculpt_next: Option<crate::interp::FillSuggestion>,
    /// The pose that widens the hull most ([`crate::interp::suggest_next_pose`]).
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
            };
            if let Some(i) = self.running.iter().position(|l| *l == label) {
                self.running.remove(i);
            }
        }
        done
    }
}

/// Why the desktop's file dialog cannot open here, when that is known without trying.
pub fn native_dialog_unavailable() -> Option<String> {
    if cfg!(target_os = "linux") && std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_none() {
        return Some(
            "The desktop's file dialog is not available (no D-Bus session, so no XDG desktop portal)."
                .into(),
        );
    }
    None
}

/// Opens a native file dialog on a thread (rfd's portal dialog blocks its caller); `stand_in`
/// replaces rfd (tests).
pub fn file_dialog(
    jobs: &mut Jobs,
    ctx: &egui::Context,
    purpose: FilePurpose,
    suggested: Option<PathBuf>,
    stand_in: Option<NativeDialogFn>,
) {
    jobs.spawn("dialog", ctx, move || {
        let started = Instant::now();
        let chosen = match stand_in {
            Some(f) => f(purpose, suggested),
            None => rfd_dialog(purpose, suggested),
        };
        let answer = match chosen {
            Some(path) => NativeAnswer::Chosen(path),
            None if started.elapsed() < UNAVAILABLE_WITHIN => NativeAnswer::Unavailable(
                "The desktop's file dialog did not open (it answered at once: no XDG desktop portal \
                 is running?)."
                    .into(),
            ),
            None => NativeAnswer::Cancelled,
        };
        JobDone::Dialog(purpose, answer)
    });
}

fn rfd_dialog(purpose: FilePurpose, suggested: Option<PathBuf>) -> Option<PathBuf> {
    let mut dialog = rfd::FileDialog::new().set_title(purpose.title());
    dialog = match purpose {
        FilePurpose::Open => dialog
            .add_filter("posespace project or mesh", &["json", "glb", "gltf", "fbx"])
            .add_filter("any file", &["*"]),
        FilePurpose::ImportMesh => dialog.add_filter("glTF or FBX mesh", &["glb", "gltf", "fbx"]),
        FilePurpose::SaveAs => dialog.add_filter("posespace project", &["json"]),
        FilePurpose::ExportRegion => dialog.add_filter("region setup", &["json"]),
        FilePurpose::ExportRig => dialog.add_filter("binary glTF", &["glb"]),
    };
    if let Some(path) = &suggested {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            dialog = dialog.set_directory(dir);
        }
        if let Some(name) = path.file_name() {
            dialog = dialog.set_file_name(name.to_string_lossy());
        }
    }
    if purpose.writes() {
        dialog.save_file()
    } else {
        dialog.pick_file()
    }
}
