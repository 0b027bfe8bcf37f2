//! What every 2-D canvas of the view shares: the marks it drew (samples, the current pose) for hit
//! testing, clicking a sample, dragging the pose, zooming and panning, and the sample tooltips.

use super::PoseSpaceAction;
use super::labels::place_labels;
use super::plane::{PlaneFrame, format_value, pan, zoom};
use crate::rig::Region;
use egui::{Color32, FontId, PointerButton, Pos2, Rect, Response, Stroke, Ui, Vec2};

/// How close (points) the pointer must be to a mark to hit it.
pub const HIT_RADIUS: f32 = 9.0;

/// A sample as drawn this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleMark {
    /// The sample index in the pose space.
    pub sample: usize,
    /// Its pose index in the region.
    pub pose: usize,
    /// Where it was drawn.
    pub pos: Pos2,
    /// How visible it is (1: on the plane; less when far from a slice).
    pub alpha: f32,
}

/// The marks of the last frame, for hit testing and for tests that drive the view.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marks {
    /// The samples drawn.
    pub samples: Vec<SampleMark>,
    /// The current pose's marker.
    pub marker: Option<Pos2>,
    /// Text the labels must keep off: axis ticks and names.
    pub reserved: Vec<Rect>,
    /// The sample labels drawn, where.
    pub labels: Vec<Rect>,
}

impl Marks {
    /// The visible sample nearest `p` within [`HIT_RADIUS`].
    pub fn sample_at(&self, p: Pos2) -> Option<SampleMark> {
        self.samples
            .iter()
            .filter(|m| m.alpha > 0.2 && m.pos.distance(p) <= HIT_RADIUS)
            .min_by(|a, b| a.pos.distance(p).total_cmp(&b.pos.distance(p)))
            .copied()
    }
}

/// Pointer handling of a plane canvas.
pub struct PlaneInteraction<'a> {
    /// The canvas's response (sensing clicks and drags).
    pub response: &'a Response,
    /// Its mapping.
    pub frame: PlaneFrame,
    /// What it drew.
    pub marks: &'a Marks,
    /// The DOFs the canvas's x (and y, if two) move.
    pub axes: &'a [usize],
    /// The region (for the DOFs' limits).
    pub region: &'a Region,
    /// The space's normalisation ranges.
    pub ranges: &'a [(f64, f64)],
}

impl PlaneInteraction<'_> {
    /// Handles this frame's clicks and drags: a click on a sample asks to go to its pose; a drag from the
    /// pose marker moves the pose by the pointer's motion, a press elsewhere jumps it there and drags
    /// on; a secondary drag pans, ctrl-scroll or pinch zooms, a double click resets the window.
    /// `drag` holds the drag in progress between frames; `window` is updated by zoom and pan.
    pub fn handle(
        &self,
        ui: &Ui,
        drag: &mut Option<PoseDrag>,
        window: &mut [(f64, f64); 2],
        default_window: [(f64, f64); 2],
        values: &mut [f64],
    ) -> PoseSpaceAction {
        let r = self.response;
        let mut action = PoseSpaceAction::None;
        let press = ui.input(|i| i.pointer.press_origin());
        if r.drag_started_by(PointerButton::Primary)
            && let Some(origin) = press
        {
            let on_marker = self
                .marks
                .marker
                .is_some_and(|m| m.distance(origin) <= HIT_RADIUS);
            // A press on a sample is a click on it; off the marker the pose first jumps to the press.
            let on_sample = !on_marker && self.marks.sample_at(origin).is_some();
            if !on_marker && !on_sample {
                self.set(values, origin);
            }
            *drag = (!on_sample).then(|| PoseDrag {
                origin,
                start: self
                    .axes
                    .iter()
                    .map(|&a| values.get(a).copied().unwrap_or(0.0))
                    .collect(),
            });
        }
        if r.dragged_by(PointerButton::Primary)
            && let (Some(d), Some(p)) = (drag.as_ref(), r.interact_pointer_pos())
        {
            self.move_by(values, d, p);
            action = PoseSpaceAction::Moved;
        }
        if r.drag_stopped() {
            *drag = None;
        }
        if r.clicked()
            && let Some(p) = r.interact_pointer_pos()
        {
            match self.marks.sample_at(p) {
                Some(mark) => action = PoseSpaceAction::GoToPose(mark.pose),
                None => {
                    self.set(values, p);
                    action = PoseSpaceAction::Moved;
                }
            }
        }
        if r.double_clicked() {
            *window = default_window;
        }
        if r.dragged_by(PointerButton::Secondary) {
            *window = pan(&self.frame, r.drag_delta());
        }
        if r.hovered() {
            let factor = ui.input(|i| i.zoom_delta());
            if (factor - 1.0).abs() > 1e-4
                && let Some(p) = r.hover_pos()
            {
                *window = zoom(*window, f64::from(factor), self.frame.plane_pos(p));
            }
        }
        action
    }

    /// Writes the DOF values at screen point `p` (clamped to the DOFs' limits).
    fn set(&self, values: &mut [f64], p: Pos2) {
        let u = self.frame.plane_pos(p);
        for (k, &a) in self.axes.iter().enumerate() {
            if let Some(&(lo, hi)) = self.ranges.get(a) {
                self.write(values, a, lo + u[k] * (hi - lo));
            }
        }
    }

    /// Moves the values from where the drag started by the pointer's motion since (an axis the pointer
    /// did not move along keeps its value exactly).
    fn move_by(&self, values: &mut [f64], drag: &PoseDrag, p: Pos2) {
        let from = self.frame.plane_pos(drag.origin);
        let to = self.frame.plane_pos(p);
        for (k, &a) in self.axes.iter().enumerate() {
            if let (Some(&(lo, hi)), Some(&start)) = (self.ranges.get(a), drag.start.get(k)) {
                self.write(values, a, start + (to[k] - from[k]) * (hi - lo));
            }
        }
    }

    fn write(&self, values: &mut [f64], a: usize, v: f64) {
        let (Some(slot), Some(dof)) = (values.get_mut(a), self.region.dofs.get(a)) else {
            return;
        };
        *slot = if dof.max > dof.min {
            v.clamp(dof.min, dof.max)
        } else {
            v
        };
    }
}

/// A drag of the current pose in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseDrag {
    /// Where the pointer was pressed.
    origin: Pos2,
    /// The axes' DOF values then.
    start: Vec<f64>,
}

/// Draws the samples: a dot in the shape's colour and, if `labels` (always for a sample that is on),
/// the pose's name followed by its current weight. Labels are placed by [`place_labels`]: beside their
/// dot, inside the canvas (`painter`'s clip rectangle), off `marks.reserved` (the axis ticks and
/// names), off every dot and the pose marker, and off each other; samples drawn at one place get
/// their labels stacked. Labels of samples with a weight are placed first. Returns the labels'
/// rectangles (for tests); a label with no room is left out.
#[allow(clippy::too_many_arguments)]
pub fn draw_samples(
    painter: &egui::Painter,
    marks: &Marks,
    colors: &[Color32],
    names: &dyn Fn(usize) -> String,
    labels: bool,
    weights: &dyn Fn(usize) -> f64,
    ink: Color32,
) -> Vec<Rect> {
    let font = FontId::proportional(11.0);
    let mono = FontId::monospace(11.0);
    let color_of = |m: &SampleMark| colors.get(m.sample).copied().unwrap_or(Color32::GRAY);
    let radius = if marks.samples.len() > 40 { 3.5 } else { 5.0 };
    for m in &marks.samples {
        painter.circle(
            m.pos,
            radius,
            color_of(m).gamma_multiply(m.alpha),
            Stroke::new(1.0, ink.gamma_multiply(0.8 * m.alpha)),
        );
    }
    let mut obstacles: Vec<Rect> = marks.reserved.clone();
    obstacles.extend(
        marks
            .samples
            .iter()
            .filter(|m| m.alpha > 0.3)
            .map(|m| Rect::from_center_size(m.pos, Vec2::splat(2.0 * radius))),
    );
    if let Some(p) = marks.marker {
        obstacles.push(Rect::from_center_size(p, Vec2::splat(14.0)));
    }
    // Weighted samples first (their labels carry the numbers), then left to right, top to bottom.
    let mut order: Vec<&SampleMark> = marks
        .samples
        .iter()
        .filter(|m| (labels || weights(m.sample) > 0.0) && m.alpha > 0.3)
        .collect();
    order.sort_by(|a, b| {
        let (wa, wb) = (weights(a.sample) > 0.0, weights(b.sample) > 0.0);
        wb.cmp(&wa)
            .then(a.pos.x.total_cmp(&b.pos.x))
            .then(a.pos.y.total_cmp(&b.pos.y))
    });
    let texts: Vec<_> = order
        .iter()
        .map(|m| {
            let w = weights(m.sample);
            let name = painter.layout_no_wrap(
                names(m.pose),
                font.clone(),
                ink.gamma_multiply(0.9 * m.alpha),
            );
            let weight = (w > 0.0).then(|| {
                painter.layout_no_wrap(
                    format!("{w:.2}"),
                    mono.clone(),
                    color_of(m).to_opaque().gamma_multiply(m.alpha),
                )
            });
            (name, weight)
        })
        .collect();
    let sizes: Vec<Vec2> = texts
        .iter()
        .map(|(name, weight)| {
            let w = weight.as_ref().map_or(Vec2::ZERO, |g| g.size());
            Vec2::new(
                name.size().x + if w.x > 0.0 { w.x + 4.0 } else { 0.0 },
                name.size().y.max(w.y),
            )
        })
        .collect();
    let anchors: Vec<Pos2> = order.iter().map(|m| m.pos).collect();
    let bounds = painter.clip_rect().shrink(2.0);
    let placed = place_labels(&anchors, &sizes, bounds, &obstacles, 1.0);
    let mut drawn = Vec::new();
    for ((name, weight), at) in texts.into_iter().zip(placed) {
        let Some(r) = at else {
            continue;
        };
        let name_width = name.size().x;
        painter.galley(r.min, name, ink);
        if let Some(g) = weight {
            painter.galley(Pos2::new(r.min.x + name_width + 4.0, r.min.y), g, ink);
        }
        drawn.push(r);
    }
    drawn
}

/// Draws the current pose's marker: a ring with a cross, hollow and orange when outside the hull.
pub fn draw_marker(painter: &egui::Painter, p: Pos2, outside: bool, ink: Color32) {
    let color = if outside {
        Color32::from_rgb(255, 150, 40)
    } else {
        ink
    };
    painter.circle_stroke(p, 7.0, Stroke::new(2.0, color));
    painter.line_segment(
        [p - Vec2::X * 11.0, p - Vec2::X * 4.0],
        Stroke::new(1.5, color),
    );
    painter.line_segment(
        [p + Vec2::X * 4.0, p + Vec2::X * 11.0],
        Stroke::new(1.5, color),
    );
    painter.line_segment(
        [p - Vec2::Y * 11.0, p - Vec2::Y * 4.0],
        Stroke::new(1.5, color),
    );
    painter.line_segment(
        [p + Vec2::Y * 4.0, p + Vec2::Y * 11.0],
        Stroke::new(1.5, color),
    );
}

/// The tooltip of a sample: its pose's name, values and shape, and its weight now.
pub fn sample_tooltip_ui(ui: &mut Ui, region: &Region, pose: usize, weight: f64) {
    let Some(p) = region.poses.get(pose) else {
        return;
    };
    ui.strong(&p.name);
    for (dof, v) in region.dofs.iter().zip(&p.values) {
        ui.label(format!("{} = {}", dof.name, format_value(*v)));
    }
    ui.label(match &p.shape {
        Some(s) => format!("shape: {s}"),
        None => "no shape".to_owned(),
    });
    ui.label(format!("weight now: {weight:.3}"));
    ui.weak("click to go to this pose");
}
