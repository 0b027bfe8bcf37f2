//! The pose-space view: where in a region's joint range its sculpts interpolate, where they
//! extrapolate, and which pose to sculpt next.
//!
//! [`pose_space_ui`] shows, for the region being edited:
//! - a 2-D **projection** onto two DOFs: the samples (labelled, coloured by shape), every simplex edge
//!   projected, the current pose and the active simplex filled with its vertices' colours and weights;
//! - a **slice** (the honest view past two DOFs): the plane through the current pose spanned by the two
//!   DOFs, the others held, each cell shaded by the simplex it falls in and darkened outside the hull by
//!   the distance, with the exact section of the hull boundary; classified on a worker thread;
//! - a **3-D** view of three DOFs, orbited with the mouse, with the simplex edges and the hull's faces;
//! - a 1-D strip for a single-DOF region (for two DOFs the projection is the plane itself, and shows
//!   the slice's shading);
//! - below, **weight curves** along the path from the rest pose (or the recent slider history) under
//!   simplicial interpolation and, for comparison, the RBF baselines of Lewis et al. 2000.
//!
//! Dragging the current pose moves the two axes' DOF values (direct manipulation: the widget writes
//! `values`, the editor re-evaluates); clicking a sample returns [`PoseSpaceAction::GoToPose`].
//! [`pose_space_view_ui`] and [`weight_curves_ui`] draw the two parts separately, so the editor can put
//! other panels (coverage) between them.

mod canvas;
mod colors;
mod curves;
pub mod labels;
mod model;
mod modes;
mod plane;
mod projection_layer;
mod scene;
mod slice_layer;
mod status;
mod strip;
mod three_d;
mod toolbar;
pub mod words;

pub use curves::{CurvePath, HISTORY_LEN, History};
pub use three_d::Orbit;

use crate::interp::{Evaluation, Locator};
use crate::rig::{Region, RegionSpace, rest_pose};
use canvas::{Marks, PoseDrag};
use curves::{CurveInput, Curves};
use egui::{Pos2, Ui};
use model::{Model, fingerprint};
use modes::{plane_ui, strip_ui, three_d_ui};
use plane::DEFAULT_WINDOW;
use scene::Scene;
use slice_layer::SliceLayer;
use status::status_ui;
use std::sync::Arc;
use three_d::Hull3;
use toolbar::toolbar_ui;

/// Largest side of the view's canvas (points): the rest of the panel is left to other panels.
pub const MAX_CANVAS: f32 = 440.0;

/// Height of the 1-D strip (points).
const STRIP_HEIGHT: f32 = 72.0;

/// Largest height of the weight-curve plot (points); it takes what the panel has left, down to
/// [`CURVES_MIN_HEIGHT`], so it fits without a hidden scroll.
pub const CURVES_HEIGHT: f32 = 260.0;

/// Smallest height of the weight-curve plot (points): below it the panel scrolls.
pub const CURVES_MIN_HEIGHT: f32 = 90.0;

/// Height the canvas leaves below itself for the status line, the coverage panel and the weight
/// curves (points), so the whole panel fits a usual window without scrolling.
pub const BELOW_CANVAS: f32 = 460.0;

/// Sample labels are drawn for at most this many samples (beyond, on hover only).
const MAX_LABELS: usize = 40;

/// What the view shows of the region being edited, borrowed from the editor each frame.
#[derive(Clone, Copy, Debug)]
pub struct PoseSpaceInput<'a> {
    /// The region: its DOFs (names, limits) and poses (names, shapes).
    pub region: &'a Region,
    /// Its pose space, built by the editor from `region`'s enabled poses.
    pub space: &'a RegionSpace,
    /// The evaluation of the current values, if the editor has it (else the view evaluates them).
    pub evaluation: Option<&'a Evaluation>,
    /// The editor's shape columns, which `space.sample_shape` indexes: the names in the curves' legend.
    pub shape_names: &'a [String],
}

/// What the user did in the view this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PoseSpaceAction {
    /// Nothing.
    #[default]
    None,
    /// The current pose was dragged or clicked to a new place: `values` changed.
    Moved,
    /// A sample was clicked: the editor should go to (and may select) this pose, by index in the
    /// region's poses. The view leaves `values` alone.
    GoToPose(usize),
}

/// The view's picture of the space (for two or more DOFs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViewMode {
    /// Everything projected onto two DOFs.
    #[default]
    Projection,
    /// The plane through the current pose spanned by two DOFs, the others held.
    Slice,
    /// Three DOFs in perspective.
    ThreeD,
}

/// The view's persistent state: what it shows and what it computed. One per editor; it follows
/// whatever region it is given (caches are keyed by the pose space's contents).
pub struct PoseSpaceView {
    /// The picture shown.
    pub mode: ViewMode,
    /// The DOFs along x, y (and z in 3-D), as indices into the region's DOFs.
    pub axes: [usize; 3],
    /// Cells per side of the slice grid.
    pub slice_resolution: usize,
    /// The path the weight curves follow.
    pub curve_path: CurvePath,
    /// Whether the curves show the Gaussian RBF baseline.
    pub show_gaussian: bool,
    /// Whether the curves show the thin-plate RBF baseline.
    pub show_thin_plate: bool,
    /// The 3-D camera.
    pub orbit: Orbit,
    window: [(f64, f64); 2],
    drag: Option<PoseDrag>,
    model: Option<Arc<Model>>,
    slice: SliceLayer,
    hull3: Hull3,
    curves: Curves,
    history: History,
    marks: Marks,
    canvas: Option<egui::Rect>,
    locator: Locator,
}

impl Default for PoseSpaceView {
    fn default() -> Self {
        Self {
            mode: ViewMode::default(),
            axes: [0, 1, 2],
            slice_resolution: 128,
            curve_path: CurvePath::default(),
            show_gaussian: true,
            show_thin_plate: true,
            orbit: Orbit::default(),
            window: DEFAULT_WINDOW,
            drag: None,
            model: None,
            slice: SliceLayer::default(),
            hull3: Hull3::default(),
            curves: Curves::default(),
            history: History::default(),
            marks: Marks::default(),
            canvas: None,
            locator: Locator::default(),
        }
    }
}

impl std::fmt::Debug for PoseSpaceView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PoseSpaceView")
            .field("mode", &self.mode)
            .field("axes", &self.axes)
            .field("window", &self.window)
            .finish_non_exhaustive()
    }
}

impl PoseSpaceView {
    /// Where the last frame drew the current pose's marker (screen points), for tests and tooling.
    pub fn marker_position(&self) -> Option<Pos2> {
        self.marks.marker
    }

    /// Where the last frame drew the sample of pose `pose` (index in the region's poses).
    pub fn sample_position(&self, pose: usize) -> Option<Pos2> {
        self.marks
            .samples
            .iter()
            .find(|m| m.pose == pose)
            .map(|m| m.pos)
    }

    /// Where the last frame drew the sample labels (screen points), for tests and tooling.
    pub fn label_rects(&self) -> &[egui::Rect] {
        &self.marks.labels
    }

    /// The axis ticks and names the last frame drew, which labels keep off (screen points).
    pub fn reserved_rects(&self) -> &[egui::Rect] {
        &self.marks.reserved
    }

    /// The canvas the last frame drew (screen points).
    pub fn canvas_rect(&self) -> Option<egui::Rect> {
        self.canvas
    }

    /// Whether a slice is being computed for the current pose (the one shown is older).
    pub fn is_computing(&self) -> bool {
        self.slice.is_stale()
    }

    /// Tells the view that no slice is on screen this frame (no pose space to show), so that none is
    /// waited for.
    pub fn hide_slice(&mut self) {
        self.slice.hide();
    }

    /// How long the last slice took on the worker thread, in milliseconds.
    pub fn last_slice_millis(&self) -> Option<f64> {
        self.slice.last_millis
    }

    /// The recent poses of the current region.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Resets the 2-D window to the DOFs' ranges and the camera to its default.
    pub fn reset_view(&mut self) {
        self.window = DEFAULT_WINDOW;
        self.orbit = Orbit::default();
    }

    /// Checks the input and brings the model up to date; `None` (with a message shown) if the values do
    /// not fit the region.
    fn prepare(
        &mut self,
        ui: &mut Ui,
        input: &PoseSpaceInput<'_>,
        values: &[f64],
    ) -> Option<Arc<Model>> {
        let d = input.space.space.dim();
        if values.len() != d || input.region.dofs.len() != d {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!(
                    "the pose space has {d} DOFs, the region {} and the pose {} values",
                    input.region.dofs.len(),
                    values.len()
                ),
            );
            return None;
        }
        if values.iter().any(|v| !v.is_finite()) {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "the current pose has a non-finite value",
            );
            return None;
        }
        let fp = fingerprint(input.space, input.shape_names.len());
        if self.model.as_ref().is_none_or(|m| m.fingerprint != fp) {
            self.model = Some(Arc::new(Model::new(
                input.space,
                input.shape_names.len(),
                fp,
            )));
            self.locator = Locator::default();
        }
        self.fix_axes(d);
        self.history.record(&input.region.name, values);
        self.model.clone()
    }

    /// Keeps the axes distinct DOFs of a `d`-DOF region.
    fn fix_axes(&mut self, d: usize) {
        for k in 0..3 {
            let taken: Vec<usize> = self.axes[..k].to_vec();
            if self.axes[k] >= d || taken.contains(&self.axes[k]) {
                self.axes[k] = (0..d).find(|a| !taken.contains(a)).unwrap_or(0);
            }
        }
    }
}

/// The whole view: the picture of the space, then the weight curves. Returns what the user did.
pub fn pose_space_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    input: &PoseSpaceInput<'_>,
    values: &mut [f64],
) -> PoseSpaceAction {
    let action = pose_space_view_ui(ui, view, input, values);
    ui.add_space(6.0);
    weight_curves_ui(ui, view, input, values);
    action
}

/// The picture of the space alone (mode and axis pickers, the canvas, a status line).
pub fn pose_space_view_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    input: &PoseSpaceInput<'_>,
    values: &mut [f64],
) -> PoseSpaceAction {
    let Some(model) = view.prepare(ui, input, values) else {
        view.slice.hide();
        return PoseSpaceAction::None;
    };
    let d = model.space.dim();
    toolbar_ui(ui, view, input.region, d);
    let evaluation = match input.evaluation {
        Some(e) => Some(e.clone()),
        None => model.space.evaluate(values, &mut view.locator).ok(),
    };
    let scene = Scene {
        input,
        model: &model,
        u: model.space.normalize(values),
        evaluation: evaluation.as_ref(),
        ink: ui.visuals().strong_text_color(),
    };
    let action = if d == 1 {
        view.slice.hide();
        strip_ui(ui, view, &scene, values)
    } else if view.mode == ViewMode::ThreeD && d >= 3 {
        view.slice.hide();
        three_d_ui(ui, view, &scene)
    } else {
        plane_ui(ui, view, &scene, values)
    };
    status_ui(ui, view, &scene);
    action
}

/// The weight curves alone (path and baseline pickers, the plot).
pub fn weight_curves_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    input: &PoseSpaceInput<'_>,
    values: &[f64],
) {
    let Some(model) = view.prepare(ui, input, values) else {
        return;
    };
    ui.horizontal_wrapped(|ui| {
        ui.label("Weights along");
        ui.selectable_value(&mut view.curve_path, CurvePath::FromRest, "rest to pose")
            .on_hover_text("the straight path from the rest pose to the current pose");
        ui.selectable_value(&mut view.curve_path, CurvePath::History, "history")
            .on_hover_text("the poses visited recently, newest at 0");
        ui.checkbox(&mut view.show_gaussian, "Gaussian RBF")
            .on_hover_text("dashed: exp(-(εr)²) with a constant term, ε = 1 (normalised units)");
        ui.checkbox(&mut view.show_thin_plate, "thin-plate RBF")
            .on_hover_text("dotted: r² log r with an affine term");
    });
    let rest = rest_pose(input.region)
        .and_then(|p| input.region.poses.get(p))
        .map(|p| p.values.clone())
        .filter(|v| v.len() == values.len())
        .unwrap_or_else(|| input.region.default_values());
    let normalize = |p: &[f64]| model.space.normalize(p);
    let curve_input = CurveInput {
        model: &model,
        path: view.curve_path,
        rest: model.space.normalize(&rest),
        current: model.space.normalize(values),
        history: &view.history,
        normalize: &normalize,
    };
    view.curves.update(ui.ctx(), &curve_input);
    view.curves.plot_ui(
        ui,
        model.fingerprint,
        view.curve_path,
        input.shape_names,
        [view.show_gaussian, view.show_thin_plate],
        (CURVES_MIN_HEIGHT, CURVES_HEIGHT),
    );
}
