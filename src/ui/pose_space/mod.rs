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
mod model;
mod plane;
mod projection_layer;
mod slice_layer;
mod strip;
mod three_d;
mod worker;

pub use curves::{CurvePath, HISTORY_LEN, History};
pub use three_d::Orbit;

use crate::interp::{Evaluation, Location, Locator};
use crate::rig::{Region, RegionSpace, rest_pose};
use canvas::{
    Marks, PlaneInteraction, PoseDrag, SampleMark, draw_marker, draw_samples, sample_tooltip_ui,
};
use curves::{CurveInput, Curves};
use egui::{Color32, Pos2, Role, Sense, Ui, Vec2, WidgetInfo};
use model::{Model, fingerprint};
use plane::{DEFAULT_WINDOW, PlaneFrame, format_value};
use slice_layer::SliceLayer;
use std::sync::Arc;
use three_d::{Hull3, Scene3};

/// Largest side of the view's canvas (points): the rest of the panel is left to other panels.
pub const MAX_CANVAS: f32 = 440.0;

/// Height of the 1-D strip (points).
const STRIP_HEIGHT: f32 = 72.0;

/// Height of the weight-curve plot (points).
pub const CURVES_HEIGHT: f32 = 170.0;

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

    /// Whether a slice is being computed for the current pose (the one shown is older).
    pub fn is_computing(&self) -> bool {
        self.slice.is_stale()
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
        strip_ui(ui, view, &scene, values)
    } else if view.mode == ViewMode::ThreeD && d >= 3 {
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
        CURVES_HEIGHT,
    );
}

/// What one frame of the canvas works from.
struct Scene<'a> {
    input: &'a PoseSpaceInput<'a>,
    model: &'a Arc<Model>,
    /// The current pose, normalised.
    u: Vec<f64>,
    evaluation: Option<&'a Evaluation>,
    ink: Color32,
}

impl Scene<'_> {
    fn location(&self) -> Option<Location> {
        self.evaluation.map(|e| e.location)
    }

    fn active(&self) -> Option<usize> {
        match self.location()? {
            Location::Inside { simplex } | Location::Outside { simplex, .. } => Some(simplex),
            Location::Single => None,
        }
    }

    fn outside(&self) -> bool {
        matches!(self.location(), Some(Location::Outside { .. }))
    }

    fn weight(&self, sample: usize) -> f64 {
        self.evaluation.map_or(0.0, |e| e.weights.get(sample))
    }

    fn pose_name(&self, pose: usize) -> String {
        self.input
            .region
            .poses
            .get(pose)
            .map_or_else(|| format!("pose {pose}"), |p| p.name.clone())
    }

    fn dof_name(&self, a: usize) -> &str {
        self.input
            .region
            .dofs
            .get(a)
            .map_or("?", |d| d.name.as_str())
    }

    fn ranges(&self) -> Vec<(f64, f64)> {
        self.model.space.ranges()
    }

    fn samples_drawn(&self, marks: &Marks, painter: &egui::Painter) {
        let labels = self.model.space.num_samples() <= MAX_LABELS;
        draw_samples(
            painter,
            marks,
            &self.model.vertex_colors,
            &|p| self.pose_name(p),
            labels,
            &|s| self.weight(s),
            self.ink,
        );
    }
}

fn toolbar_ui(ui: &mut Ui, view: &mut PoseSpaceView, region: &Region, d: usize) {
    ui.horizontal_wrapped(|ui| {
        if d == 2 {
            ui.label("2-D: the plane is the whole space");
        } else if d >= 3 {
            ui.selectable_value(&mut view.mode, ViewMode::Projection, "Projection")
                .on_hover_text("every simplex projected onto the two DOFs (they overlap past 2-D)");
            ui.selectable_value(&mut view.mode, ViewMode::Slice, "Slice")
                .on_hover_text("the plane through the current pose; the other DOFs held");
            ui.selectable_value(&mut view.mode, ViewMode::ThreeD, "3-D")
                .on_hover_text("three DOFs; drag to orbit");
        }
        let shown = match (d, view.mode) {
            (1, _) => 1,
            (3.., ViewMode::ThreeD) => 3,
            _ => 2,
        };
        for (k, label) in ["x", "y", "z"].into_iter().enumerate().take(shown) {
            ui.add_space(4.0);
            axis_combo_ui(ui, view, region, k, label);
        }
        if ui.button("Reset view").clicked() {
            view.reset_view();
        }
    });
}

/// A DOF picker for axis `k`; picking a DOF shown on another axis swaps the two.
fn axis_combo_ui(ui: &mut Ui, view: &mut PoseSpaceView, region: &Region, k: usize, label: &str) {
    let before = view.axes[k];
    let mut chosen = before;
    let name = |a: usize| {
        region
            .dofs
            .get(a)
            .map_or("?", |d| d.name.as_str())
            .to_owned()
    };
    let caption = ui.label(format!("{label}:"));
    egui::ComboBox::from_id_salt(("pose space axis", k))
        .selected_text(name(before))
        .show_ui(ui, |ui| {
            for (i, dof) in region.dofs.iter().enumerate() {
                ui.selectable_value(&mut chosen, i, &dof.name);
            }
        })
        .response
        .labelled_by(caption.id);
    if chosen != before {
        if let Some(other) = view.axes.iter().position(|&a| a == chosen) {
            view.axes[other] = before;
        }
        view.axes[k] = chosen;
    }
}

/// Allocates the canvas: a square as wide as the panel allows, up to [`MAX_CANVAS`].
fn canvas_ui(ui: &mut Ui, height: Option<f32>) -> (egui::Response, egui::Painter) {
    let width = ui.available_width().max(120.0);
    let side = width.min(MAX_CANVAS);
    let size = Vec2::new(
        if height.is_some() { width } else { side },
        height.unwrap_or(side),
    );
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    response.widget_info(|| WidgetInfo::labeled(Role::Canvas, true, "pose space view"));
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
    (response, painter)
}

/// The 2-D canvas: projection or slice (both for a 2-DOF region).
fn plane_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    scene: &Scene<'_>,
    values: &mut [f64],
) -> PoseSpaceAction {
    let (response, painter) = canvas_ui(ui, None);
    let model = scene.model;
    let d = model.space.dim();
    let axes = [view.axes[0], view.axes[1]];
    let frame = PlaneFrame {
        rect: response.rect,
        window: view.window,
    };
    let slicing = d == 2 || view.mode == ViewMode::Slice;
    let projecting = d == 2 || view.mode == ViewMode::Projection;
    if slicing {
        view.slice.update(
            ui.ctx(),
            model,
            &scene.u,
            axes,
            view.window,
            view.slice_resolution,
        );
        view.slice.paint(&painter, &frame, model, axes, scene.ink);
        if let Some(simplex) = scene.active() {
            slice_layer::paint_active(&painter, &frame, model, &scene.u, axes, simplex, scene.ink);
        }
    }
    if projecting {
        projection_layer::paint(&painter, &frame, model, axes, scene.active(), scene.ink);
    }
    let ranges = scene.ranges();
    plane::draw_axes(&painter, &frame, axes, &ranges, scene.ink);
    // Samples: on a slice, faded by their distance from the plane.
    let samples = (0..model.space.num_samples())
        .map(|i| {
            let x = model.sample(i);
            let alpha = if slicing && d > 2 {
                let off: f64 = (0..d)
                    .filter(|c| !axes.contains(c))
                    .map(|c| (x[c] - scene.u[c]).powi(2))
                    .sum();
                ((-off / 0.02).exp() as f32).max(0.12)
            } else {
                1.0
            };
            SampleMark {
                sample: i,
                pose: model.sample_pose.get(i).copied().unwrap_or(i),
                pos: frame.screen_pos([x[axes[0]], x[axes[1]]]),
                alpha,
            }
        })
        .collect();
    let marker = frame.screen_pos([scene.u[axes[0]], scene.u[axes[1]]]);
    let marks = Marks {
        samples,
        marker: Some(marker),
    };
    if scene.outside()
        && let Some(e) = scene.evaluation
    {
        projection_layer::paint_extrapolation(
            &painter,
            &frame,
            model,
            axes,
            marker,
            e.weights.entries(),
        );
    }
    scene.samples_drawn(&marks, &painter);
    draw_marker(&painter, marker, scene.outside(), scene.ink);
    let interaction = PlaneInteraction {
        response: &response,
        frame,
        marks: &marks,
        axes: &axes,
        region: scene.input.region,
        ranges: &ranges,
    };
    let action = interaction.handle(ui, &mut view.drag, &mut view.window, DEFAULT_WINDOW, values);
    hover_ui(&response, scene, &marks, Some((&frame, axes, slicing)));
    view.marks = marks;
    action
}

/// The 1-D strip.
fn strip_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    scene: &Scene<'_>,
    values: &mut [f64],
) -> PoseSpaceAction {
    let (response, painter) = canvas_ui(ui, Some(STRIP_HEIGHT));
    let model = scene.model;
    let frame = PlaneFrame {
        rect: response.rect,
        window: [view.window[0], (0.0, 1.0)],
    };
    strip::paint(&painter, &frame, model);
    let ranges = scene.ranges();
    let (lo, hi) = ranges.first().copied().unwrap_or((0.0, 1.0));
    let font = egui::FontId::proportional(11.0);
    for (t, v) in [(0.0, lo), (1.0, hi)] {
        let p = frame.screen_pos([t, 0.0]);
        painter.text(
            p,
            egui::Align2::CENTER_BOTTOM,
            format_value(v),
            font.clone(),
            scene.ink.gamma_multiply(0.5),
        );
    }
    painter.text(
        response.rect.left_top() + Vec2::new(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("x: {}", scene.dof_name(0)),
        font,
        scene.ink.gamma_multiply(0.7),
    );
    let samples = (0..model.space.num_samples())
        .map(|i| SampleMark {
            sample: i,
            pose: model.sample_pose.get(i).copied().unwrap_or(i),
            pos: frame.screen_pos([model.sample(i)[0], 0.5]),
            alpha: 1.0,
        })
        .collect();
    let marker = frame.screen_pos([scene.u[0], 0.5]);
    let marks = Marks {
        samples,
        marker: Some(marker),
    };
    scene.samples_drawn(&marks, &painter);
    draw_marker(&painter, marker, scene.outside(), scene.ink);
    let interaction = PlaneInteraction {
        response: &response,
        frame,
        marks: &marks,
        axes: &[0],
        region: scene.input.region,
        ranges: &ranges,
    };
    let mut window = [view.window[0], (0.0, 1.0)];
    let action = interaction.handle(ui, &mut view.drag, &mut window, DEFAULT_WINDOW, values);
    view.window[0] = window[0];
    hover_ui(&response, scene, &marks, None);
    view.marks = marks;
    action
}

/// The 3-D view: drag orbits, a click on a sample goes to it.
fn three_d_ui(ui: &mut Ui, view: &mut PoseSpaceView, scene: &Scene<'_>) -> PoseSpaceAction {
    let (response, painter) = canvas_ui(ui, None);
    if response.dragged() {
        view.orbit.drag(response.drag_delta());
    }
    let axes = view.axes;
    let scene3 = Scene3 {
        model: scene.model,
        axes,
        u: &scene.u,
        active: scene.active(),
        names: axes.map(|a| scene.dof_name(a)),
        ink: scene.ink,
    };
    let marks = three_d::paint(
        &painter,
        response.rect,
        view.orbit,
        &mut view.hull3,
        &scene3,
    );
    scene.samples_drawn(&marks, &painter);
    if let Some(m) = marks.marker {
        draw_marker(&painter, m, scene.outside(), scene.ink);
    }
    let mut action = PoseSpaceAction::None;
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
        && let Some(mark) = marks.sample_at(p)
    {
        action = PoseSpaceAction::GoToPose(mark.pose);
    }
    if response.double_clicked() {
        view.orbit = Orbit::default();
    }
    hover_ui(&response, scene, &marks, None);
    view.marks = marks;
    action
}

/// Tooltips: a sample under the pointer; else, on a plane, what lies there (the slice's cell or the
/// DOF values).
fn hover_ui(
    response: &egui::Response,
    scene: &Scene<'_>,
    marks: &Marks,
    plane: Option<(&PlaneFrame, [usize; 2], bool)>,
) {
    let Some(p) = response.hover_pos() else {
        return;
    };
    if response.dragged() {
        return;
    }
    if let Some(mark) = marks.sample_at(p) {
        let weight = scene.weight(mark.sample);
        response.clone().on_hover_ui_at_pointer(|ui| {
            sample_tooltip_ui(ui, scene.input.region, mark.pose, weight)
        });
        return;
    }
    let Some((frame, axes, slicing)) = plane else {
        return;
    };
    let at = frame.plane_pos(p);
    let mut u = scene.u.clone();
    u[axes[0]] = at[0];
    u[axes[1]] = at[1];
    let ranges = scene.ranges();
    let dof_value = |a: usize| {
        let (lo, hi) = ranges[a];
        lo + u[a] * (hi - lo)
    };
    response.clone().on_hover_ui_at_pointer(|ui| {
        for a in axes {
            ui.label(format!(
                "{} = {}",
                scene.dof_name(a),
                format_value(dof_value(a))
            ));
        }
        if !slicing {
            return;
        }
        let e = scene
            .model
            .space
            .evaluate_normalized(&u, &mut Locator::default());
        ui.label(location_text(scene, e.location));
        for &(sample, w) in e.weights.entries() {
            let pose = scene
                .model
                .sample_pose
                .get(sample)
                .copied()
                .unwrap_or(sample);
            ui.label(format!("{:.3}  {}", w, scene.pose_name(pose)));
        }
    });
}

/// Says where a pose landed, naming the simplex's poses.
fn location_text(scene: &Scene<'_>, location: Location) -> String {
    let poses = |s: usize| {
        let n = scene.model.space.num_samples();
        let names: Vec<String> = scene
            .model
            .space
            .simplex(s)
            .vertices
            .iter()
            .map(|&v| {
                if v < n {
                    scene.pose_name(scene.model.sample_pose.get(v).copied().unwrap_or(v))
                } else {
                    "(centre)".to_owned()
                }
            })
            .collect();
        names.join(", ")
    };
    match location {
        Location::Single => "a single pose carries every weight".to_owned(),
        Location::Inside { simplex } => {
            format!("interpolating in simplex {simplex}: {}", poses(simplex))
        }
        Location::Outside { simplex, distance } => format!(
            "extrapolating ({}): {distance:.3} outside the hull, from simplex {simplex}: {}",
            scene.model.space.extrapolation().name(),
            poses(simplex)
        ),
    }
}

/// The line under the canvas: where the current pose is, what the slice holds, how long it took.
fn status_ui(ui: &mut Ui, view: &PoseSpaceView, scene: &Scene<'_>) {
    if let Some(location) = scene.location() {
        ui.label(location_text(scene, location));
    }
    let d = scene.model.space.dim();
    let projecting = d == 2 || (d > 2 && view.mode != ViewMode::Slice);
    if projecting && scene.model.edges().is_none() {
        ui.weak(format!(
            "{} simplices: too many edges to draw; showing the active simplex's",
            scene.model.space.num_simplices()
        ));
    }
    let slicing = d == 2 || (d > 2 && view.mode == ViewMode::Slice);
    if slicing {
        let ranges = scene.ranges();
        let held: Vec<String> = (0..d)
            .filter(|a| !view.axes[..2].contains(a))
            .map(|a| {
                let (lo, hi) = ranges[a];
                format!(
                    "{} = {}",
                    scene.dof_name(a),
                    format_value(lo + scene.u[a] * (hi - lo))
                )
            })
            .collect();
        let mut text = String::new();
        if !held.is_empty() {
            text = format!("held: {}", held.join(", "));
        }
        if let Some(ms) = view.slice.last_millis {
            let n = view.slice_resolution;
            text.push_str(&format!(
                "{}slice {n}×{n} in {ms:.1} ms",
                if text.is_empty() { "" } else { "; " }
            ));
        }
        if view.is_computing() {
            text.push_str(" (updating…)");
        }
        if !text.is_empty() {
            ui.weak(text);
        }
    }
}
