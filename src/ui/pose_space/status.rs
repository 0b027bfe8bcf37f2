//! The view's words: tooltips under the pointer and the status line under the canvas.

use super::canvas::{Marks, sample_tooltip_ui};
use super::plane::{PlaneFrame, format_value};
use super::scene::Scene;
use super::{PoseSpaceView, ViewMode};
use crate::interp::{Location, Locator};
use egui::Ui;

/// Tooltips: a sample under the pointer; else, on a plane, what lies there (the slice's cell or the
/// DOF values).
pub(super) fn hover_ui(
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
        let text = location_text(scene, e.location);
        if text.contains("(centre)") {
            ui.weak(super::words::CENTRE);
        }
        ui.label(text);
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

/// The hover explanation of a location text: the words it uses ("simplex", "(centre)", the hull).
fn location_hover(text: &str) -> String {
    let mut parts = vec![super::words::HULL];
    if text.contains("simplex") {
        parts.push(super::words::SIMPLEX);
    }
    if text.contains("(centre)") {
        parts.push(super::words::CENTRE);
    }
    parts.join("\n\n")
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
pub(super) fn status_ui(ui: &mut Ui, view: &PoseSpaceView, scene: &Scene<'_>) {
    if let Some(location) = scene.location() {
        let text = location_text(scene, location);
        let hover = location_hover(&text);
        ui.label(text).on_hover_text(hover);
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
        if let Some(why) = view.slice.failure() {
            text.push_str(&format!(
                "{}the slice could not be computed: {why}",
                if text.is_empty() { "" } else { "; " }
            ));
        }
        if !text.is_empty() {
            ui.weak(text);
        }
    }
}
