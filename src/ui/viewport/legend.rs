//! The heat map's legend: the colour ramp the mesh shader uses, with its scale in scene units, so a
//! rigger can read how far a corrective moves the surface, not only where.

use egui::{Align2, Color32, FontId, Mesh, Painter, Pos2, Rect, Rgba, Stroke, StrokeKind, Vec2};

/// Width of the colour bar (points).
const BAR_WIDTH: f32 = 168.0;

/// Height of the colour bar (points).
const BAR_HEIGHT: f32 = 10.0;

/// The heat ramp of `shaders/mesh.wgsl` (`heat_ramp`): blue (barely moved) through green and yellow
/// to red at `t = 1` (linear RGB, clamped).
pub fn heat_ramp(t: f32) -> [f32; 3] {
    let x = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let ramp = |centre: f32| (1.5 - (4.0 * x - centre).abs()).clamp(0.0, 1.0);
    [ramp(3.0), ramp(2.0), ramp(1.0)]
}

/// A length in scene units with three significant digits (`0.0123`, `1.50`, `250`).
pub fn format_length(v: f32) -> String {
    if !v.is_finite() {
        return "?".to_owned();
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}")
}

/// Where the legend goes in a viewport of `rect`: its bottom-left corner, inset.
pub fn legend_rect(rect: Rect) -> Rect {
    let size = Vec2::new(BAR_WIDTH + 20.0, 52.0);
    Rect::from_min_size(
        Pos2::new(rect.left() + 8.0, rect.bottom() - size.y - 8.0),
        size,
    )
}

/// Draws the legend for a heat map whose full red is `scale` scene units.
pub fn heat_legend(painter: &Painter, rect: Rect, scale: f32) {
    let frame = legend_rect(rect);
    let ink = Color32::from_gray(225);
    painter.rect_filled(frame, 4.0, Color32::from_black_alpha(170));
    let font = FontId::proportional(11.0);
    painter.text(
        frame.left_top() + Vec2::new(10.0, 4.0),
        Align2::LEFT_TOP,
        "shape displacement (scene units)",
        font.clone(),
        ink,
    );
    let bar = Rect::from_min_size(
        frame.left_top() + Vec2::new(10.0, 20.0),
        Vec2::new(BAR_WIDTH, BAR_HEIGHT),
    );
    let mut mesh = Mesh::default();
    let steps = 32;
    for i in 0..=steps {
        let t = i as f32 / steps as f32;
        let [r, g, b] = heat_ramp(t);
        let color: Color32 = Rgba::from_rgb(r, g, b).into();
        let x = bar.left() + t * bar.width();
        mesh.colored_vertex(Pos2::new(x, bar.top()), color);
        mesh.colored_vertex(Pos2::new(x, bar.bottom()), color);
        if i > 0 {
            let k = 2 * i;
            mesh.add_triangle(k - 2, k - 1, k);
            mesh.add_triangle(k - 1, k + 1, k);
        }
    }
    painter.add(mesh);
    painter.rect_stroke(bar, 0.0, Stroke::new(1.0, ink), StrokeKind::Outside);
    for (t, align) in [
        (0.0, Align2::LEFT_TOP),
        (0.5, Align2::CENTER_TOP),
        (1.0, Align2::RIGHT_TOP),
    ] {
        let x = bar.left() + t * bar.width();
        painter.line_segment(
            [Pos2::new(x, bar.bottom()), Pos2::new(x, bar.bottom() + 3.0)],
            Stroke::new(1.0, ink),
        );
        let label = if t == 1.0 {
            format!("≥ {}", format_length(scale))
        } else {
            format_length(scale * t)
        };
        painter.text(
            Pos2::new(x, bar.bottom() + 4.0),
            align,
            label,
            font.clone(),
            ink,
        );
    }
}

/// Says that the heat map needs the GPU renderer (the CPU fallback draws the base colour).
pub fn heat_unavailable(painter: &Painter, rect: Rect) {
    let frame = legend_rect(rect);
    painter.text(
        Pos2::new(frame.left(), frame.bottom()),
        Align2::LEFT_BOTTOM,
        "heat map: needs the GPU renderer",
        FontId::proportional(11.0),
        Color32::from_gray(220),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_runs_blue_to_red() {
        assert_eq!(heat_ramp(0.0), [0.0, 0.0, 0.5]);
        assert_eq!(heat_ramp(1.0), [0.5, 0.0, 0.0]);
        assert_eq!(heat_ramp(0.5), [0.5, 1.0, 0.5]);
        assert_eq!(heat_ramp(f32::NAN), heat_ramp(0.0));
    }

    #[test]
    fn lengths_have_three_significant_digits() {
        assert_eq!(format_length(0.012345), "0.0123");
        assert_eq!(format_length(1.5), "1.50");
        assert_eq!(format_length(250.0), "250");
        assert_eq!(format_length(0.0), "0");
        assert_eq!(format_length(f32::INFINITY), "?");
    }
}
