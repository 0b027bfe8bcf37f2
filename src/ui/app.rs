//! The editor application: its state, the edits it makes to the project, and the frame loop.

use super::autosave;
use super::config::{recent_files, remember_recent};
use super::document::{Document, absolute};
use super::history::History;
use super::jobs::{CoverageReport, DialogPurpose, JobDone, Jobs, file_dialog};
use super::modals::Modal;
use super::pose_space::{
    PoseSpaceAction, PoseSpaceInput, PoseSpaceView, pose_space_view_ui, weight_curves_ui,
};
use super::viewport::Viewport;
use crate::demo::{DEMO_MESH_GLB, demo_project};
use crate::interp::Evaluation;
use crate::mesh::{MeshAsset, ScenePose};
use crate::rig::{PoseDriver, Project, linked_dofs, load_project, save_project};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::time::Instant;

/// Pose spaces with at most this many poses (over all regions) are rebuilt in the frame of the edit;
/// bigger ones on a thread, so the window never freezes.
const INLINE_REBUILD_POSES: usize = 64;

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
}

/// A message for the user: an error to read, or a note.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Whether it is an error.
    pub error: bool,
    /// The text (for errors: naming the file and place).
    pub text: String,
}

/// Something that must wait for "Save / Discard / Cancel" about unsaved changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    /// Quit the editor.
    Quit,
    /// Open this file.
    Open(PathBuf),
    /// Go back to the built-in demo.
    Demo,
}

/// The editor.
pub struct EditorApp {
    /// The open project.
    pub doc: Document,
    /// Undo and redo.
    pub history: History,
    /// The current DOF values, per region.
    pub values: Vec<Vec<f64>>,
    /// The selected region.
    pub region: usize,
    /// The selected pose of the selected region.
    pub selected_pose: Option<usize>,
    /// Messages shown until dismissed.
    pub messages: Vec<Message>,
    /// The open modal dialog.
    pub modal: Option<Modal>,
    /// The 3-D view.
    pub viewport: Viewport,
    /// Whether the shortcut help is shown.
    pub show_help: bool,
    jobs: Jobs,
    config: Option<PathBuf>,
    driver: Option<PoseDriver>,
    driver_revision: u64,
    rebuild_requested: Option<u64>,
    /// The last region build error, shown in the region panel.
    pub build_error: Option<String>,
    /// The scene pose of the current values, and each region's evaluation.
    pub pose: ScenePose,
    /// Per region: weights and where the pose landed.
    pub evaluations: Vec<Option<Evaluation>>,
    evaluated: Option<(u64, Vec<Vec<f64>>)>,
    /// Time of the last interpolation (all regions), milliseconds.
    pub eval_ms: f64,
    options: EditorOptions,
    frames: u64,
    screenshot: Option<Receiver<Arc<egui::ColorImage>>>,
    last_autosave: Option<(Instant, u64)>,
    close_confirmed: bool,
    /// The pose-space view's state.
    pub pose_space: PoseSpaceView,
    coverage: Option<(u64, usize, Box<CoverageReport>)>,
    coverage_requested: Option<(u64, usize)>,
    /// `EditorOptions::pose`, applied once nothing is loading.
    pending_pose: Vec<String>,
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
        let viewport = Viewport::new(render_state, &doc.asset);
        let pending_pose = options.pose.clone();
        let mut app = Self {
            values: doc
                .project
                .regions
                .iter()
                .map(|r| r.default_values())
                .collect(),
            doc,
            history: History::default(),
            region: 0,
            selected_pose: None,
            messages: Vec::new(),
            modal: None,
            viewport,
            show_help: false,
            jobs: Jobs::default(),
            config: options
                .config_dir
                .clone()
                .or_else(super::config::default_config_dir),
            driver: None,
            driver_revision: u64::MAX,
            rebuild_requested: None,
            build_error: None,
            pose: ScenePose::default(),
            evaluations: Vec::new(),
            evaluated: None,
            eval_ms: 0.0,
            options,
            frames: 0,
            screenshot: None,
            last_autosave: None,
            close_confirmed: false,
            // The slice is the honest picture when a region has more than two DOFs; its default plane
            // crosses the first and third DOFs, which in the usual region (a ball joint's two swing
            // DOFs, then a hinge) spans both joints.
            pose_space: {
                let mut view = PoseSpaceView::default();
                view.mode = super::pose_space::ViewMode::Slice;
                view.axes = [0, 2, 1];
                view
            },
            coverage: None,
            coverage_requested: None,
            pending_pose,
        };
        app.viewport.reset_view();
        if let Some(e) = startup_error {
            app.error(e);
        }
        app.rebuild(ctx);
        match app.options.file.clone() {
            Some(file) => app.open(ctx, file),
            None => app.offer_recovery(None),
        }
        app
    }

    /// Shows an error until the user dismisses it.
    pub fn error(&mut self, text: impl Into<String>) {
        self.messages.push(Message {
            error: true,
            text: text.into(),
        });
    }

    /// Shows a note until the user dismisses it.
    pub fn note(&mut self, text: impl Into<String>) {
        self.messages.push(Message {
            error: false,
            text: text.into(),
        });
    }

    /// Whether background work (opening, importing, rebuilding, a file dialog) is in flight.
    pub fn is_busy(&self) -> bool {
        !self.jobs.running.is_empty()
    }

    /// The recently used files.
    pub fn recent_files(&self) -> Vec<PathBuf> {
        recent_files(self.config.as_deref())
    }

    /// Opens a file dialog for `purpose` on a thread.
    pub fn file_dialog(&mut self, ctx: &egui::Context, purpose: DialogPurpose) {
        let suggested = match purpose {
            DialogPurpose::ImportMesh => self.doc.mesh_file.clone(),
            _ => self.doc.path.clone(),
        };
        file_dialog(&mut self.jobs, ctx, purpose, suggested);
    }

    /// The coverage of the selected region, once measured for the current pose spaces.
    pub fn coverage_report(&self) -> Option<&CoverageReport> {
        match &self.coverage {
            Some((revision, region, report))
                if *revision == self.driver_revision && *region == self.region =>
            {
                Some(report)
            }
            _ => None,
        }
    }

    /// Measures the selected region's coverage on a thread when the pose spaces changed.
    fn request_coverage(&mut self, ctx: &egui::Context) {
        let key = (self.driver_revision, self.region);
        if self.coverage_report().is_some() || self.coverage_requested == Some(key) {
            return;
        }
        let Some(space) = self
            .driver
            .as_ref()
            .and_then(|d| d.evaluator().regions.get(self.region))
            .map(|r| r.space.clone())
        else {
            return;
        };
        self.coverage_requested = Some(key);
        self.jobs.spawn("coverage", ctx, move || {
            JobDone::Coverage(
                key.0,
                key.1,
                Box::new(super::coverage_panel::measure(&space)),
            )
        });
    }

    /// The right panel: the pose-space view, the coverage panel and the weight curves.
    fn pose_space_panel_ui(&mut self, ui: &mut egui::Ui) {
        let r = self.region;
        let (Some(region), Some(space)) = (
            self.doc.project.regions.get(r),
            self.driver
                .as_ref()
                .and_then(|d| d.evaluator().regions.get(r)),
        ) else {
            ui.label("No pose space yet: add a region with poses.");
            return;
        };
        let shape_names = &self
            .driver
            .as_ref()
            .map(|d| d.evaluator().shapes.clone())
            .unwrap_or_default();
        let Some(values) = self.values.get(r).cloned() else {
            return;
        };
        let mut edited = values.clone();
        let evaluation = self.evaluations.get(r).and_then(|e| e.as_ref());
        let input = PoseSpaceInput {
            region,
            space,
            evaluation,
            shape_names,
        };
        let action = pose_space_view_ui(ui, &mut self.pose_space, &input, &mut edited);
        match action {
            PoseSpaceAction::GoToPose(p) => super::regions::go_to_pose(self, r, p),
            _ if edited != values => {
                for (d, v) in edited.into_iter().enumerate() {
                    if v.is_finite() {
                        self.set_value(r, d, v);
                    }
                }
            }
            _ => {}
        }
        ui.separator();
        super::coverage_panel::coverage_ui(self, ui);
        ui.separator();
        let (Some(region), Some(space), Some(values)) = (
            self.doc.project.regions.get(r),
            self.driver
                .as_ref()
                .and_then(|d| d.evaluator().regions.get(r)),
            self.values.get(r),
        ) else {
            return;
        };
        let curves_input = PoseSpaceInput {
            region,
            space,
            evaluation: self.evaluations.get(r).and_then(|e| e.as_ref()),
            shape_names,
        };
        weight_curves_ui(ui, &mut self.pose_space, &curves_input, values);
    }

    /// The pose driver, once built for the current project.
    pub fn driver(&self) -> Option<&PoseDriver> {
        self.driver.as_ref()
    }

    /// Applies an edit to the project, recorded for undo under `label`.
    pub fn edit(&mut self, ctx: &egui::Context, label: &str, change: impl FnOnce(&mut Project)) {
        let before = self.doc.project.clone();
        change(&mut self.doc.project);
        if self.doc.project == before {
            return;
        }
        self.history.record(label, before);
        self.after_project_change(ctx);
    }

    /// Undoes the last edit.
    pub fn undo(&mut self, ctx: &egui::Context) {
        if let Some(project) = self.history.undo(&self.doc.project) {
            self.doc.project = project;
            self.after_project_change(ctx);
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self, ctx: &egui::Context) {
        if let Some(project) = self.history.redo(&self.doc.project) {
            self.doc.project = project;
            self.after_project_change(ctx);
        }
    }

    fn after_project_change(&mut self, ctx: &egui::Context) {
        self.doc.touch();
        self.sync_values();
        self.region = self
            .region
            .min(self.doc.project.regions.len().saturating_sub(1));
        if let Some(p) = self.selected_pose
            && self
                .doc
                .project
                .regions
                .get(self.region)
                .is_none_or(|r| p >= r.poses.len())
        {
            self.selected_pose = None;
        }
        self.rebuild(ctx);
    }

    /// Keeps the current values in step with the regions and DOFs (matched by name).
    fn sync_values(&mut self) {
        let old = std::mem::take(&mut self.values);
        self.values = self
            .doc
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
        if let Some(v) = self.values.get_mut(region).and_then(|r| r.get_mut(dof)) {
            *v = value;
        }
        for group in linked_dofs(&self.doc.project) {
            if group.contains(&(region, dof)) {
                for (r, d) in group {
                    if let Some(v) = self.values.get_mut(r).and_then(|x| x.get_mut(d)) {
                        *v = value;
                    }
                }
            }
        }
    }

    /// Rebuilds the pose spaces for the current project: at once for small projects, else on a thread.
    fn rebuild(&mut self, ctx: &egui::Context) {
        let revision = self.doc.revision;
        let poses: usize = self.doc.project.regions.iter().map(|r| r.poses.len()).sum();
        let shapes: Vec<String> = self
            .doc
            .asset
            .shapes()
            .into_iter()
            .map(|s| s.name)
            .collect();
        if poses <= INLINE_REBUILD_POSES {
            let result = PoseDriver::with_shapes(&self.doc.project, shapes);
            self.install_driver(revision, result);
        } else if self.rebuild_requested != Some(revision) {
            self.rebuild_requested = Some(revision);
            let project = self.doc.project.clone();
            self.jobs.spawn("rebuilding", ctx, move || {
                JobDone::Rebuilt(revision, PoseDriver::with_shapes(&project, shapes))
            });
        }
    }

    fn install_driver(
        &mut self,
        revision: u64,
        result: Result<PoseDriver, crate::rig::RegionError>,
    ) {
        if revision != self.doc.revision {
            return;
        }
        match result {
            Ok(driver) => {
                self.driver = Some(driver);
                self.build_error = None;
            }
            Err(e) => {
                // Keep the last working pose spaces for display; say what is wrong with the new ones.
                self.build_error = Some(e.to_string());
            }
        }
        self.driver_revision = revision;
        self.evaluated = None;
    }

    /// Re-evaluates the weights and the scene pose when the values or the pose spaces changed.
    fn evaluate(&mut self) {
        let key = (self.driver_revision, self.values.clone());
        if self.evaluated.as_ref() == Some(&key) {
            return;
        }
        let started = Instant::now();
        match &mut self.driver {
            Some(driver) if driver.evaluator().regions.len() == self.doc.project.regions.len() => {
                let (pose, evaluations) =
                    driver.pose(&self.doc.project, &self.doc.asset, &self.values);
                self.pose = pose;
                self.evaluations = evaluations;
            }
            _ => {
                self.pose = ScenePose::rest(&self.doc.asset);
                self.pose.locals =
                    crate::rig::pose_locals(&self.doc.asset, &self.doc.project, &self.values);
                self.evaluations = vec![None; self.doc.project.regions.len()];
            }
        }
        self.eval_ms = started.elapsed().as_secs_f64() * 1e3;
        self.evaluated = Some(key);
    }

    /// Replaces the document (after open, new, recover).
    fn set_document(&mut self, doc: Document) {
        self.doc = doc;
        self.history.clear();
        self.values = self
            .doc
            .project
            .regions
            .iter()
            .map(|r| r.default_values())
            .collect();
        self.region = 0;
        self.selected_pose = None;
        self.viewport.set_asset(&self.doc.asset);
        self.viewport.reset_view();
        self.driver = None;
        self.driver_revision = u64::MAX;
        self.rebuild_requested = None;
        self.evaluated = None;
        self.last_autosave = None;
    }

    /// Opens a project (`.json`) or a mesh (`.glb`/`.gltf`, as a new project) on a thread.
    pub fn open(&mut self, ctx: &egui::Context, path: PathBuf) {
        if self.doc.is_dirty() {
            self.modal = Some(Modal::Unsaved(Pending::Open(path)));
            return;
        }
        self.open_now(ctx, path);
    }

    fn open_now(&mut self, ctx: &egui::Context, path: PathBuf) {
        let is_mesh = crate::mesh::is_mesh_file(&path);
        if is_mesh {
            self.jobs.spawn("importing", ctx, move || {
                let result = crate::mesh::import_mesh_file(&path).map_err(|e| e.to_string());
                JobDone::Mesh(result, path, DialogPurpose::Open)
            });
        } else {
            self.jobs.spawn("opening", ctx, move || {
                let result = load_project(&path).map_err(|e| e.to_string());
                JobDone::Project(result, path)
            });
        }
    }

    /// Goes back to the built-in demo.
    pub fn open_demo(&mut self) {
        if self.doc.is_dirty() {
            self.modal = Some(Modal::Unsaved(Pending::Demo));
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

    /// Replaces the current project's mesh by a glTF file, keeping the regions.
    pub fn import_mesh(&mut self, ctx: &egui::Context, path: PathBuf) {
        self.jobs.spawn("importing", ctx, move || {
            let result = crate::mesh::import_mesh_file(&path).map_err(|e| e.to_string());
            JobDone::Mesh(result, path, DialogPurpose::ImportMesh)
        });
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
        if self.doc.path.is_some() {
            self.file_dialog(ctx, DialogPurpose::SaveAs);
        } else {
            file_dialog(
                &mut self.jobs,
                ctx,
                DialogPurpose::SaveAs,
                Some(PathBuf::from("arm.posespace.json")),
            );
        }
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
                self.doc.project = project;
                self.doc.mark_saved(path.clone());
                autosave::remove(old_path.as_deref(), self.config.as_deref());
                autosave::remove(Some(&path), self.config.as_deref());
                remember_recent(self.config.as_deref(), &path);
                true
            }
            Err(e) => {
                self.error(e.to_string());
                false
            }
        }
    }

    /// Writes the selected region's setup for a runtime (what `posespace export` writes).
    pub fn export_region(&mut self, path: &Path) -> bool {
        let Some(region) = self
            .doc
            .project
            .regions
            .get(self.region)
            .map(|r| r.name.clone())
        else {
            return false;
        };
        let written = crate::rig::export::export_region(&self.doc.project, self.region)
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

    /// Offers the autosave of a document at `path`, if one was left behind.
    fn offer_recovery(&mut self, path: Option<&Path>) {
        if let Some((file, sidecar)) = autosave::find(path, self.config.as_deref()) {
            self.modal = Some(Modal::Recover(file, Box::new(sidecar)));
        }
    }

    /// Restores an autosave.
    pub fn recover(&mut self, sidecar: &autosave::Sidecar) {
        let label = sidecar
            .project_path
            .clone()
            .unwrap_or_else(|| PathBuf::from("untitled"));
        let project = match crate::rig::parse_project(&label, &sidecar.project) {
            Ok(p) => p,
            Err(e) => return self.error(format!("the autosave could not be read: {e}")),
        };
        let asset = match &sidecar.mesh_path {
            Some(mesh) => crate::mesh::import_mesh_file(mesh).map_err(|e| e.to_string()),
            None => crate::mesh::import_gltf_slice(DEMO_MESH_GLB, None, "demo_arm.glb")
                .map_err(|e| e.to_string()),
        };
        match asset {
            Ok(asset) => {
                let mut doc = Document::unsaved(project, asset, sidecar.mesh_path.clone());
                doc.path = sidecar.project_path.clone();
                doc.touch();
                self.set_document(doc);
                self.note("recovered the unsaved changes; save to keep them");
            }
            Err(e) => self.error(format!("the autosave's mesh could not be read: {e}")),
        }
    }

    /// Carries out what waited for the unsaved-changes question.
    pub fn resume(&mut self, ctx: &egui::Context, pending: Pending) {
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
                Ok((region, dof, value)) => self.set_value(region, dof, value),
                Err(why) => self.error(format!("--pose {why}")),
            }
        }
    }

    fn handle_jobs(&mut self, ctx: &egui::Context) {
        for done in self.jobs.poll() {
            match done {
                JobDone::Project(Ok(loaded), path) => {
                    let path = absolute(&path);
                    remember_recent(self.config.as_deref(), &path);
                    self.set_document(Document::from_loaded(loaded, Some(path.clone())));
                    self.offer_recovery(Some(&path));
                }
                JobDone::Project(Err(e), _) | JobDone::Mesh(Err(e), _, _) => self.error(e),
                JobDone::Mesh(Ok(asset), path, DialogPurpose::ImportMesh) => {
                    let path = absolute(&path);
                    let before = self.doc.project.clone();
                    self.doc.asset = asset;
                    self.doc.mesh_file = Some(path.clone());
                    self.doc.project.mesh = path.to_string_lossy().into_owned();
                    self.history.record("import mesh", before);
                    self.viewport.set_asset(&self.doc.asset);
                    let problems = crate::rig::validate(&self.doc.project, Some(&self.doc.asset));
                    for p in problems {
                        self.error(format!("{}: {p}", path.display()));
                    }
                    self.after_project_change(ctx);
                }
                JobDone::Mesh(Ok(asset), path, _) => {
                    let path = absolute(&path);
                    remember_recent(self.config.as_deref(), &path);
                    let project = Project {
                        mesh: path.to_string_lossy().into_owned(),
                        sculpted: Default::default(),
                        regions: Vec::new(),
                    };
                    self.set_document(Document::unsaved(project, asset, Some(path)));
                    self.note("a new project for this mesh: add a region to start");
                }
                JobDone::Rebuilt(revision, result) => {
                    if self.rebuild_requested == Some(revision) {
                        self.rebuild_requested = None;
                    }
                    self.install_driver(revision, result);
                }
                JobDone::Coverage(revision, region, report) => {
                    self.coverage = Some((revision, region, report));
                    self.coverage_requested = None;
                }
                JobDone::Dialog(_, None) => {}
                JobDone::Dialog(DialogPurpose::Open, Some(path)) => self.open(ctx, path),
                JobDone::Dialog(DialogPurpose::ImportMesh, Some(path)) => {
                    self.import_mesh(ctx, path)
                }
                JobDone::Dialog(DialogPurpose::SaveAs, Some(path)) => {
                    self.save_to(&path);
                }
                JobDone::Dialog(DialogPurpose::ExportRegion, Some(path)) => {
                    self.export_region(&path);
                }
            }
        }
        if self.driver_revision != self.doc.revision && self.rebuild_requested.is_none() {
            self.rebuild(ctx);
        }
    }

    fn handle_files_dropped(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_owned())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        if let Some(path) = dropped.into_iter().next() {
            self.open(ctx, path);
        }
    }

    fn handle_close(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested())
            && !self.close_confirmed
            && self.doc.is_dirty()
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.modal = Some(Modal::Unsaved(Pending::Quit));
        }
    }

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
        if due {
            autosave::write(&self.doc, self.config.as_deref());
            self.last_autosave = Some((Instant::now(), self.doc.revision));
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

    /// One frame of the editor (what eframe's `ui` calls; tests call it through kittest).
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.handle_jobs(&ctx);
        self.apply_pending_pose();
        self.handle_files_dropped(&ctx);
        self.handle_close(&ctx);
        super::shortcuts::handle(self, &ctx);
        self.evaluate();
        ctx.send_viewport_cmd(egui::ViewportCommand::Title(self.doc.title()));
        egui::Panel::top("menu").show(ui, |ui| super::menu::menu_bar_ui(self, ui));
        egui::Panel::bottom("status").show(ui, |ui| super::status::status_bar_ui(self, ui));
        egui::Panel::left("regions")
            .resizable(true)
            .default_size(280.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| super::regions::regions_ui(self, ui));
            });
        self.request_coverage(&ctx);
        egui::Panel::right("pose space")
            .resizable(true)
            .default_size(400.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.pose_space_panel_ui(ui));
            });
        egui::Panel::bottom("weights")
            .resizable(true)
            .default_size(150.0)
            .show(ui, |ui| {
                super::weights::weights_ui(self, ui);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let (asset, pose) = (&self.doc.asset, &self.pose);
            self.viewport.ui(ui, asset, pose);
        });
        super::modals::modal_ui(self, &ctx);
        super::messages::messages_ui(self, &ctx);
        if self.show_help {
            super::shortcuts::help_window(&ctx, &mut self.show_help);
        }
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
