//! The canvases of the view's modes: the 2-D plane (projection or slice), the 1-D strip and the 3-D
//! view, each drawing its picture, the samples and the pose, and handling the pointer.

use super::canvas::{Marks, PlaneInteraction, SampleMark, draw_marker};
use super::plane::{self, DEFAULT_WINDOW, PlaneFrame, format_value};
use super::scene::Scene;
use super::status::hover_ui;
use super::three_d::{self, Orbit, Scene3};
use super::{BELOW_CANVAS, MAX_CANVAS, PoseSpaceAction, PoseSpaceView, STRIP_HEIGHT, ViewMode};
use super::{projection_layer, slice_layer, strip};
use egui::{Role, Sense, Ui, Vec2, WidgetInfo};

/// Allocates the canvas: a square as wide as the panel allows, up to [`MAX_CANVAS`], and short
/// enough to leave [`BELOW_CANVAS`] for the panels under it (never below 160 points).
fn canvas_ui(ui: &mut Ui, height: Option<f32>) -> (egui::Response, egui::Painter) {
    let width = ui.available_width().max(120.0);
    let side = width
        .min(MAX_CANVAS)
        .min((ui.available_height() - BELOW_CANVAS).max(160.0));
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
pub(super) fn plane_ui(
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
    } else {
        view.slice.hide();
    }
    if projecting {
        projection_layer::paint(&painter, &frame, model, axes, scene.active(), scene.ink);
    }
    let ranges = scene.ranges();
    let ticks = plane::draw_axes(&painter, &frame, axes, &ranges, scene.ink);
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
    let mut marks = Marks {
        samples,
        marker: Some(marker),
        reserved: ticks,
        labels: Vec::new(),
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
    scene.samples_drawn(&mut marks, &painter);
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
    view.canvas = Some(response.rect);
    view.marks = marks;
    action
}

/// The 1-D strip.
pub(super) fn strip_ui(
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
    let mut reserved = Vec::new();
    for (t, v) in [(0.0, lo), (1.0, hi)] {
        let p = frame.screen_pos([t, 0.0]);
        reserved.push(painter.text(
            p,
            egui::Align2::CENTER_BOTTOM,
            format_value(v),
            font.clone(),
            scene.ink.gamma_multiply(0.5),
        ));
    }
    reserved.push(painter.text(
        response.rect.left_top() + Vec2::new(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("x: {}", scene.dof_name(0)),
        font,
        scene.ink.gamma_multiply(0.7),
    ));
    let samples = (0..model.space.num_samples())
        .map(|i| SampleMark {
            sample: i,
            pose: model.sample_pose.get(i).copied().unwrap_or(i),
            pos: frame.screen_pos([model.sample(i)[0], 0.5]),
            alpha: 1.0,
        })
        .collect();
    let marker = frame.screen_pos([scene.u[0], 0.5]);
    let mut marks = Marks {
        samples,
        marker: Some(marker),
        reserved,
        labels: Vec::new(),
    };
    scene.samples_drawn(&mut marks, &painter);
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
    view.canvas = Some(response.rect);
    view.marks = marks;
    action
}

/// The 3-D view: drag orbits, a click on a sample goes to it.
pub(super) fn three_d_ui(
    ui: &mut Ui,
    view: &mut PoseSpaceView,
    scene: &Scene<'_>,
) -> PoseSpaceAction {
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
    let mut marks = three_d::paint(
        &painter,
        response.rect,
        view.orbit,
        &mut view.hull3,
        &scene3,
    );
    scene.samples_drawn(&mut marks, &painter);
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
    view.canvas = Some(response.rect);
    view.marks = marks;
    action
}
