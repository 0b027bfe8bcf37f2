//! The editor application: the document, what is derived from it and the views; the frame loop that
//! lets the panels read them and push commands, which [`EditorApp::apply`] carries out in one place.

use super::autosave;
use super::command::{Command, Commands, FilePurpose, Pending};
use super::config::{recent_files, remember_recent};
use super::derived::Derived;
use super::document::{Document, absolute};
use super::file_browser::FileBrowser;
use super::jobs::{JobDone, Jobs, NativeAnswer, NativeDialogFn, file_dialog};
use super::menu::{MenuInfo, menu_bar_ui};
use super::messages::messages_ui;
use super::modals::{Modal, modal_ui};
use super::pose_space_panel::pose_space_panel_ui;
use super::regions::regions_ui;
use super::shortcuts::{collect_shortcuts, help_window};
use super::status::{StatusInfo, status_bar_ui};
use super::viewport::Viewport;
use super::views::Views;
use super::weights::weights_ui;
use crate::demo::{DEMO_MESH_GLB, demo_project};
use crate::mesh::MeshAsset;
use crate::rig::{PoseDriver, Project, load_project, save_project};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::time::Instant;

/// How the editor was started.
#[derive(Clone, Debug, Default)]
pub struct EditorOptions {
    /// A project or mesh to open (default: the built-in demo).
    pub file: Option<PathBuf>,
    /// Save a screenshot here after `exit_after_frames` frames.
    pub screenshot: Option<PathBuf>,
    /// Close after this many frames.
    pub exit_after_frames: Option<u64>,
    /// DOF settings `REGION/DOF=VALUE` to pose the rig with once the file has opened.
    pub pose: Vec<String>,
    /// Set when the screenshot could not be written (the process then exits with status 1).
    pub failed: Arc<AtomicBool>,
    /// The editor's own folder (recent files, autosave of a never-saved project); default
    /// `$XDG_CONFIG_HOME/posespace`.
    pub config_dir: Option<PathBuf>,
    /// Choose files in the editor's own browser from the start (else the desktop's dialog first).
    pub in_app_files: bool,
    /// Replaces the desktop's file dialog (tests: one that answers at once, as rfd does without a
    /// portal).
    pub native_dialog: Option<NativeDialogFn>,
}

/// The editor.
pub struct EditorApp {
    /// The open project, its history, selection and DOF values.
    pub doc: Document,
    /// What is computed from the document.
    pub derived: Derived,
    /// What is shown and how.
    pub views: Views,
    jobs: Jobs,
    config: Option<PathBuf>,
    options: EditorOptions,
    frames: u64,
    screenshot: Option<Receiver<Arc<egui::ColorImage>>>,
    /// When the last autosave was written, for which revision.
    last_autosave: Option<(Instant, u64)>,
    /// The last autosave error shown (shown again only when it changes).
    autosave_error: Option<String>,
    close_confirmed: bool,
    /// `EditorOptions::pose`, applied once nothing is loading.
    pending_pose: Vec<String>,
    /// The [`Document::asset_revision`] the viewport draws.
    shown_asset: u64,
    /// The pose being sculpted in another application, and the file watched for its saves.
    pub live_link: Option<super::live_link::LiveLink>,
}

impl EditorApp {
    /// Builds the editor inside eframe (the GPU renderer uses eframe's wgpu device when there is one).
    pub fn new(cc: &eframe::CreationContext<'_>, options: EditorOptions) -> Self {
        Self::with_render_state(&cc.egui_ctx, cc.wgpu_render_state.clone(), options)
    }

    /// Builds the editor for a context, with or without a wgpu device (tests, the GL fallback).
    pub fn with_render_state(
        ctx: &egui::Context,
        render_state: Option<eframe::egui_wgpu::RenderState>,
        options: EditorOptions,
    ) -> Self {
        let (doc, startup_error) = match demo_project() {
            Ok(loaded) => (Document::from_loaded(loaded, None), None),
            Err(e) => (
                Document::unsaved(Project::default(), MeshAsset::default(), None),
                Some(format!("the built-in demo failed to load: {e}")),
            ),
        };
        let viewport = Viewport::new(render_state, doc.asset());
        let mut views = Views::new(viewport);
        views.in_app_files = options.in_app_files;
        let mut app = Self {
            doc,
            derived: Derived::default(),
            views,
            jobs: Jobs::default(),
            config: options
                .config_dir
                .clone()
                .or_else(super::config::default_config_dir),
            pending_pose: options.pose.clone(),
            options,
            frames: 0,
            screenshot: None,
            last_autosave: None,
            autosave_error: None,
            close_confirmed: false,
            shown_asset: 0,
            live_link: None,
        };
        app.views.viewport.reset_view();
        if let Some(e) = startup_error {
            app.error(e);
        }
        app.derived.update(&app.doc, &mut app.jobs, ctx);
        match app.options.file.clone() {
            Some(file) => app.open(ctx, file),
            None => app.offer_recovery(None),
        }
        app
    }

    /// Shows an error until the user dismisses it.
    pub fn error(&mut self, text: impl Into<String>) {
        self.views.error(text);
    }

    /// Shows a note until the user dismisses it.
    pub fn note(&mut self, text: impl Into<String>) {
        self.views.note(text);
    }

    /// Whether background work (opening, importing, rebuilding, a file dialog, measuring coverage) is
    /// in flight.
    pub fn is_busy(&self) -> bool {
        !self.jobs.running.is_empty() || self.derived.is_measuring()
    }

    /// The recently used files.
    pub fn recent_files(&self) -> Vec<PathBuf> {
        recent_files(self.config.as_deref())
    }

    /// The pose driver, once built for the current project.
    pub fn driver(&self) -> Option<&PoseDriver> {
        self.derived.driver()
    }

    /// The coverage of the selected region, once measured for the current pose spaces.
    pub fn coverage_report(&self) -> Option<&super::jobs::CoverageReport> {
        self.derived.coverage_report(self.doc.region)
    }

    /// Asks for a file for `purpose`: in the desktop's dialog, or in the editor's own browser when
    /// that dialog is unavailable or the user chose the browser.
    pub(super) fn choose_file(&mut self, ctx: &egui::Context, purpose: FilePurpose) {
        let suggested = match purpose {
            FilePurpose::ImportMesh => self.doc.mesh_file.clone(),
            FilePurpose::SaveAs if self.doc.path.is_none() => {
                Some(absolute(Path::new("arm.posespace.json")))
            }
            FilePurpose::ExportRegion => {
                let name = self
                    .doc
                    .project
                    .regions
                    .get(self.doc.region)
                    .map_or("region".to_owned(), |r| r.name.clone());
                let dir = self
                    .doc
                    .path
                    .as_ref()
                    .and_then(|p| p.parent().map(Path::to_owned))
                    .unwrap_or_else(|| absolute(Path::new(".")));
                Some(dir.join(format!("{name}.setup.json")))
            }
            FilePurpose::ExportRig => {
                let project = self
                    .doc
                    .path
                    .clone()
                    .unwrap_or_else(|| absolute(Path::new("rig.json")));
                let stem = project
                    .file_stem()
                    .map_or_else(|| "rig".to_owned(), |s| s.to_string_lossy().into_owned());
                Some(project.with_file_name(format!("{stem}.rig.glb")))
            }
            _ => self.doc.path.clone(),
        };
        let unavailable = match self.options.native_dialog {
            Some(_) => None,
            None => super::jobs::native_dialog_unavailable(),
        };
        if self.views.in_app_files || unavailable.is_some() {
            if unavailable.is_some() {
                self.views.in_app_files = true;
            }
            self.open_file_browser(purpose, suggested.as_deref(), unavailable);
        } else {
            file_dialog(
                &mut self.jobs,
                ctx,
                purpose,
                suggested,
                self.options.native_dialog,
            );
        }
    }

    fn open_file_browser(
        &mut self,
        purpose: FilePurpose,
        suggested: Option<&Path>,
        reason: Option<String>,
    ) {
        let reason = reason.map(|r| {
            format!("{r} Choose the file here instead (File menu: \"Use the editor's own file browser\").")
        });
        self.views.modal = Some(Modal::Files(Box::new(FileBrowser::new(
            purpose, suggested, reason,
        ))));
    }

    /// Replaces the current project's mesh by a glTF file, keeping the regions.
    pub fn import_mesh(&mut self, ctx: &egui::Context, path: PathBuf) {
        self.jobs.spawn("importing", ctx, move || {
            let result = crate::mesh::import_mesh_file(&path)
                .map(Box::new)
                .map_err(|e| e.to_string());
            JobDone::Mesh(result, path, FilePurpose::ImportMesh)
        });
    }

    /// Opens a project (`.json`) or a mesh (`.glb`/`.gltf`, as a new project) on a thread.
    pub fn open(&mut self, ctx: &egui::Context, path: PathBuf) {
        if self.doc.is_dirty() {
            self.views.modal = Some(Modal::Unsaved(Pending::Open(path)));
            return;
        }
        self.open_now(ctx, path);
    }

    fn open_now(&mut self, ctx: &egui::Context, path: PathBuf) {
        let is_mesh = crate::mesh::is_mesh_file(&path);
        if is_mesh {
            self.jobs.spawn("importing", ctx, move || {
                let result = crate::mesh::import_mesh_file(&path)
                    .map(Box::new)
                    .map_err(|e| e.to_string());
                JobDone::Mesh(result, path, FilePurpose::Open)
            });
        } else {
            self.jobs.spawn("opening", ctx, move || {
                let result = load_project(&path).map(Box::new).map_err(|e| e.to_string());
                JobDone::Project(result, path)
            });
        }
    }

    /// Goes back to the built-in demo.
    pub fn open_demo(&mut self) {
        if self.doc.is_dirty() {
            self.views.modal = Some(Modal::Unsaved(Pending::Demo));
            return;
        }
        self.open_demo_now();
    }

    fn open_demo_now(&mut self) {
        match demo_project() {
            Ok(loaded) => self.set_document(Document::from_loaded(loaded, None)),
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Replaces the document (after open, new, recover); closes the dialogs about the old one.
    pub(super) fn set_document(&mut self, doc: Document) {
        self.doc = doc;
        self.live_link = None;
        self.views.viewport.set_asset(self.doc.asset());
        self.shown_asset = self.doc.asset_revision();
        self.views.viewport.reset_view();
        self.derived.reset();
        self.last_autosave = None;
        if self
            .views
            .modal
            .as_ref()
            .is_some_and(Modal::is_about_the_project)
        {
            self.views.modal = None;
        }
    }

    /// Saves to the document's file, or asks where first.
    pub fn save(&mut self, ctx: &egui::Context) {
        match self.doc.path.clone() {
            Some(path) => {
                self.save_to(&path);
            }
            None => self.save_as(ctx),
        }
    }

    /// Asks where to save.
    pub fn save_as(&mut self, ctx: &egui::Context) {
        self.choose_file(ctx, FilePurpose::SaveAs);
    }

    /// Writes the project to `path` (atomically, keeping a `.bak`); the demo's embedded mesh is written
    /// beside it the first time.
    pub fn save_to(&mut self, path: &Path) -> bool {
        let path = absolute(path);
        if self.doc.mesh_file.is_none() {
            let mesh = path.with_file_name("demo_arm.glb");
            if !mesh.exists()
                && let Err(e) = crate::fileio::write_atomically(&mesh, DEMO_MESH_GLB, false)
            {
                self.error(format!(
                    "{}: cannot write the demo mesh: {e}",
                    mesh.display()
                ));
                return false;
            }
            self.doc.mesh_file = Some(mesh);
        }
        let project = self.doc.project_for(&path);
        match save_project(&project, &path) {
            Ok(()) => {
                let old_path = self.doc.path.clone();
                self.doc.mark_saved(path.clone(), project);
                autosave::remove(old_path.as_deref(), self.config.as_deref());
                autosave::remove(Some(&path), self.config.as_deref());
                self.remember(&path);
                self.note(format!("saved {}", path.display()));
                true
            }
            Err(e) => {
                self.error(e.to_string());
                false
            }
        }
    }

    /// Puts `path` first in the recent files; says so when the list cannot be written.
    fn remember(&mut self, path: &Path) {
        if let Err(e) = remember_recent(self.config.as_deref(), path) {
            self.error(e);
        }
    }

    /// Writes the selected region's setup for a runtime (what `posespace export` writes).
    pub fn export_region(&mut self, path: &Path) -> bool {
        let r = self.doc.region;
        let Some(region) = self.doc.project.regions.get(r).map(|r| r.name.clone()) else {
            return false;
        };
        let written = crate::rig::export::export_region(&self.doc.project, r)
            .map_err(|e| e.to_string())
            .and_then(|setup| {
                crate::fileio::write_atomically(path, setup.to_json().as_bytes(), false)
                    .map_err(|e| format!("{}: cannot write: {e}", path.display()))
            });
        match written {
            Ok(()) => {
                self.note(format!(
                    "exported region \"{region}\" to {}",
                    path.display()
                ));
                true
            }
            Err(e) => {
                self.error(e);
                false
            }
        }
    }

    /// Writes the rig (mesh, skin, skeleton, every corrective the project uses as named morph
    /// targets) as one binary glTF at `path`, as `posespace export --gltf` does; says where or why not.
    pub fn export_rig(&mut self, path: &Path) -> bool {
        let loaded = crate::rig::LoadedProject {
            path: self
                .doc
                .path
                .clone()
                .unwrap_or_else(|| PathBuf::from("untitled")),
            project: self.doc.project.clone(),
            asset: self.doc.asset().clone(),
            source: None,
        };
        let written = crate::rig::rig_gltf::rig_glb(&loaded, None)
            .map_err(|e| format!("cannot export the rig: {e}"))
            .and_then(|(bytes, _)| {
                crate::fileio::write_atomically(path, &bytes, false)
                    .map_err(|e| format!("{}: cannot write: {e}", path.display()))
            });
        match written {
            Ok(()) => {
                self.note(format!("exported the rig to {}", path.display()));
                true
            }
            Err(e) => {
                self.error(e);
                false
            }
        }
    }

    /// Offers the autosave of a document at `path`, if one was left behind.
    fn offer_recovery(&mut self, path: Option<&Path>) {
        if let Some((file, sidecar)) = autosave::find(path, self.config.as_deref()) {
            let written = std::fs::metadata(&file).and_then(|m| m.modified()).ok();
            self.views.modal = Some(Modal::Recover(file, written, Box::new(sidecar)));
        }
    }

    /// Restores an autosave.
    pub fn recover(&mut self, sidecar: &autosave::Sidecar) {
        let label = sidecar
            .project_path
            .clone()
            .unwrap_or_else(|| PathBuf::from("untitled"));
        let mut project = match crate::rig::parse_project(&label, &sidecar.project) {
            Ok(p) => p,
            Err(e) => return self.error(format!("the autosave could not be read: {e}")),
        };
        let name = sidecar
            .project_path
            .as_deref()
            .map(crate::rig::sidecar::sidecar_name)
            .or_else(|| project.sculpted.file.clone());
        match autosave::read_shapes(sidecar, name) {
            Ok(Some(shapes)) => project.sculpted = shapes,
            Ok(None) => {}
            Err(e) => self.error(format!(
                "the autosave's sculpted shapes could not be read, recovering without them: {e}"
            )),
        }
        let asset = match &sidecar.mesh_path {
            Some(mesh) => crate::mesh::import_mesh_file(mesh).map_err(|e| e.to_string()),
            None => crate::mesh::import_gltf_slice(DEMO_MESH_GLB, None, "demo_arm.glb")
                .map_err(|e| e.to_string()),
        };
        match asset {
            Ok(asset) => {
                let mut doc = Document::unsaved(project, asset, sidecar.mesh_path.clone());
                doc.path = sidecar.project_path.clone();
                doc.mark_changed();
                self.set_document(doc);
                self.note("recovered the unsaved changes; save to keep them");
            }
            Err(e) => self.error(format!("the autosave's mesh could not be read: {e}")),
        }
    }

    /// Carries out what waited for the unsaved-changes question.
    pub(super) fn resume(&mut self, ctx: &egui::Context, pending: Pending) {
        autosave::remove(self.doc.path.as_deref(), self.config.as_deref());
        match pending {
            Pending::Quit => {
                self.close_confirmed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Pending::Open(path) => self.open_now(ctx, path),
            Pending::Demo => self.open_demo_now(),
        }
    }

    /// Poses the rig with the `--pose` settings once the file has opened (or failed to).
    fn apply_pending_pose(&mut self) {
        if self.pending_pose.is_empty() || self.is_busy() {
            return;
        }
        for text in std::mem::take(&mut self.pending_pose) {
            match crate::rig::parse_dof_setting(&self.doc.project, &text) {
                Ok((region, dof, value)) => self.doc.set_value(region, dof, value),
                Err(why) => self.error(format!("--pose {why}")),
            }
        }
    }

    fn handle_jobs(&mut self, ctx: &egui::Context, commands: &mut Commands) {
        for done in self.jobs.poll() {
            match done {
                JobDone::Project(Ok(loaded), path) => {
                    let path = absolute(&path);
                    self.remember(&path);
                    self.set_document(Document::from_loaded(*loaded, Some(path.clone())));
                    self.offer_recovery(Some(&path));
                }
                JobDone::Project(Err(e), _) | JobDone::Mesh(Err(e), _, _) => self.error(e),
                JobDone::Mesh(Ok(asset), path, FilePurpose::ImportMesh) => {
                    let path = absolute(&path);
                    self.doc.replace_mesh(*asset, path.clone());
                    self.views.viewport.set_asset(self.doc.asset());
                    self.shown_asset = self.doc.asset_revision();
                    let problems = crate::rig::validate(&self.doc.project, Some(self.doc.asset()));
                    for p in problems {
                        self.error(format!("{}: {p}", path.display()));
                    }
                    self.revalidate_dialog();
                }
                JobDone::Mesh(Ok(asset), path, _) => {
                    let path = absolute(&path);
                    self.remember(&path);
                    let project = Project {
                        mesh: path.to_string_lossy().into_owned(),
                        sculpted: Default::default(),
                        regions: Vec::new(),
                    };
                    self.set_document(Document::unsaved(project, *asset, Some(path)));
                    self.note("a new project for this mesh: add a region to start");
                }
                JobDone::Rebuilt(revision, result) => {
                    self.derived.rebuilt(&self.doc, revision, result)
                }
                JobDone::Dialog(_, NativeAnswer::Cancelled) => {}
                JobDone::Dialog(purpose, NativeAnswer::Chosen(path)) => {
                    commands.push(Command::FileChosen(purpose, path))
                }
                JobDone::Dialog(purpose, NativeAnswer::Unavailable(reason)) => {
                    self.views.in_app_files = true;
                    let suggested = self.doc.path.clone();
                    self.open_file_browser(purpose, suggested.as_deref(), Some(reason));
                }
            }
        }
        let _ = ctx;
    }

    /// Closes the dialog if what it is about no longer exists (after an edit, undo, redo, import).
    pub(super) fn revalidate_dialog(&mut self) {
        if let Some(modal) = &self.views.modal
            && !modal.still_valid(&self.doc)
        {
            self.views.modal = None;
            self.note("the dialog closed: what it was about no longer exists");
        }
    }

    fn handle_files_dropped(&mut self, ctx: &egui::Context, commands: &mut Commands) {
        let dropped: Option<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_owned())
                .find(|p| !p.as_os_str().is_empty())
        });
        if let Some(path) = dropped {
            commands.push(Command::OpenPath(path));
        }
    }

    fn handle_close(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested())
            && !self.close_confirmed
            && self.doc.is_dirty()
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.views.modal = Some(Modal::Unsaved(Pending::Quit));
        }
    }

    /// Writes the autosave every few seconds while there are unsaved changes; a failure is shown
    /// (once per distinct error), never dropped.
    fn autosave(&mut self) {
        if !self.doc.is_dirty() {
            return;
        }
        let due = match self.last_autosave {
            None => true,
            Some((at, revision)) => {
                revision != self.doc.revision
                    && at.elapsed().as_secs_f64() >= autosave::INTERVAL_SECONDS
            }
        };
        if !due {
            return;
        }
        self.last_autosave = Some((Instant::now(), self.doc.revision));
        match autosave::write(&self.doc, self.config.as_deref()) {
            Ok(()) => self.autosave_error = None,
            Err(e) => {
                if self.autosave_error.as_deref() != Some(e.as_str()) {
                    self.error(format!("autosave failed: {e}"));
                    self.autosave_error = Some(e);
                }
            }
        }
    }

    /// Counts frames for `--exit-after-frames` and takes the `--screenshot`.
    fn scripted_exit(&mut self, ctx: &egui::Context) {
        self.frames += 1;
        if let Some(rx) = &self.screenshot {
            if let Ok(image) = rx.try_recv() {
                if let Some(path) = &self.options.screenshot
                    && let Err(e) = save_screenshot(&image, path)
                {
                    self.options.failed.store(true, Ordering::SeqCst);
                    self.error(e);
                }
                self.close_confirmed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            ctx.request_repaint();
            return;
        }
        let Some(limit) = self.options.exit_after_frames else {
            return;
        };
        // Keep frames coming until the limit; wait for background loads first.
        ctx.request_repaint();
        if self.frames < limit || self.is_busy() {
            return;
        }
        if self.options.screenshot.is_some() {
            let (tx, rx) = std::sync::mpsc::channel();
            ctx.request_screenshot(move |image| {
                let _ = tx.send(image);
            });
            self.screenshot = Some(rx);
        } else {
            self.close_confirmed = true;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// Turns each save of the live-linked file into the pose's corrective (one undoable step each),
    /// or says why it cannot.
    fn handle_live_link(&mut self) {
        let Some(link) = &mut self.live_link else {
            return;
        };
        let (region, pose, file) = (link.region.clone(), link.pose.clone(), link.file.clone());
        for update in link.poll() {
            let outcome = match update {
                super::live_link::LinkUpdate::Sculpt(sculpt) => {
                    super::sculpt_pose::import_sculpt(&mut self.doc, &region, &pose, &file, &sculpt)
                }
                super::live_link::LinkUpdate::Failed(why) => Err(why),
            };
            if let Err(why) = &outcome {
                self.views.error(why.clone());
            }
            if let Some(link) = &mut self.live_link {
                link.last = Some((std::time::SystemTime::now(), outcome));
            }
        }
        self.sync_mesh();
    }

    /// Applies the commands queued so far, then brings the viewport's mesh up to date.
    fn apply_all(&mut self, ctx: &egui::Context, commands: &mut Commands) {
        for command in commands.take() {
            self.apply(ctx, command);
        }
        self.sync_mesh();
    }

    /// Uploads the document's mesh again when it changed (a sculpt, its undo or redo), keeping the
    /// camera; shows why sculpted shapes were left out, if they were.
    fn sync_mesh(&mut self) {
        if let Some(problem) = self.doc.take_problem() {
            self.error(problem);
        }
        if self.shown_asset != self.doc.asset_revision() {
            self.shown_asset = self.doc.asset_revision();
            self.views.viewport.reload_asset(self.doc.asset());
        }
    }

    /// One frame of the editor (what eframe's `ui` calls; tests call it through kittest).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        let mut commands = Commands::default();
        self.handle_jobs(&ctx, &mut commands);
        self.handle_live_link();
        self.apply_pending_pose();
        self.handle_files_dropped(&ctx, &mut commands);
        self.handle_close(&ctx);
        collect_shortcuts(&ctx, self.views.modal.is_some(), &mut commands);
        self.apply_all(&ctx, &mut commands);
        self.derived.update(&self.doc, &mut self.jobs, &ctx);
        ctx.send_viewport_cmd(egui::ViewportCommand::Title(self.doc.title()));
        let menu = MenuInfo {
            live_link: self.live_link.is_some(),
            view: self.views.viewport.view,
            in_app_files: self.views.in_app_files,
            config: self.config.as_deref(),
        };
        egui::Panel::top("menu").show(ui, |ui| menu_bar_ui(ui, &self.doc, &menu, &mut commands));
        let status = StatusInfo {
            backend: self.views.viewport.backend(),
            gpu_ms: self.views.viewport.gpu_ms,
            busy: self.is_busy(),
        };
        if let Some(link) = &self.live_link {
            egui::Panel::top("live link").show(ui, |ui| {
                super::live_link_bar::live_link_ui(ui, link, &mut commands)
            });
        }
        egui::Panel::bottom("status").show(ui, |ui| {
            status_bar_ui(ui, &self.doc, &self.derived, &status)
        });
        egui::Panel::left("regions")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    regions_ui(ui, &self.doc, &self.derived, &mut commands)
                });
            });
        let region_poses = self
            .doc
            .project
            .regions
            .get(self.doc.region)
            .map_or(&[][..], |r| &r.poses[..]);
        self.derived.request_coverage(
            self.doc.region,
            super::coverage_panel::measure,
            self.doc.asset(),
            region_poses,
            &ctx,
        );
        egui::Panel::right("pose space")
            .resizable(true)
            .default_size(400.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    pose_space_panel_ui(
                        ui,
                        &mut self.views.pose_space,
                        &self.doc,
                        &self.derived,
                        &mut commands,
                    )
                });
            });
        egui::Panel::bottom("weights")
            .resizable(true)
            .default_size(150.0)
            .show(ui, |ui| weights_ui(ui, &self.doc, &self.derived));
        egui::CentralPanel::default().show(ui, |ui| {
            self.views
                .viewport
                .ui(ui, self.doc.asset(), &self.derived.pose);
        });
        if let Some(modal) = &mut self.views.modal
            && modal_ui(&ctx, modal, &self.doc, &mut commands) == super::dialog::Outcome::Close
        {
            self.views.modal = None;
        }
        let top = if self.live_link.is_some() { 64.0 } else { 40.0 };
        messages_ui(&ctx, &mut self.views.messages, top);
        if self.views.show_help {
            help_window(&ctx, &mut self.views.show_help);
        }
        self.apply_all(&ctx, &mut commands);
        self.autosave();
        self.scripted_exit(&ctx);
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }
}

fn save_screenshot(image: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let rgba =
        image::RgbaImage::from_raw(w as u32, h as u32, bytes).ok_or("screenshot size mismatch")?;
    let mut png = std::io::Cursor::new(Vec::new());
    rgba.write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| format!("{}: cannot encode the screenshot: {e}", path.display()))?;
    crate::fileio::write_atomically(path, png.get_ref(), false)
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))
}
