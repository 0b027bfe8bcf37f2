//! The 2-D canvas: normalised coordinates along two DOF axes ↔ screen points, the window (zoom), and
//! the axes drawn with the DOFs' names and values.

use egui::{Align2, Color32, FontId, Pos2, Rect, Stroke, Vec2, pos2};

/// The default window: the normalisation box (the DOFs' ranges) with a margin, wider on the left and
/// at the bottom for the values.
pub const DEFAULT_WINDOW: [(f64, f64); 2] = [(-0.17, 1.05), (-0.09, 1.05)];

/// Maps normalised coordinates `[x, y]` (along the two axes) to the canvas and back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneFrame {
    /// The canvas on screen.
    pub rect: Rect,
    /// Normalised `(low, high)` along x and along y.
    pub window: [(f64, f64); 2],
}

impl PlaneFrame {
    /// Screen position of normalised `[x, y]` (y grows upwards).
    pub fn screen_pos(&self, p: [f64; 2]) -> Pos2 {
        let [(x0, x1), (y0, y1)] = self.window;
        let tx = ((p[0] - x0) / (x1 - x0)) as f32;
        let ty = ((p[1] - y0) / (y1 - y0)) as f32;
        pos2(
            self.rect.left() + tx * self.rect.width(),
            self.rect.bottom() - ty * self.rect.height(),
        )
    }

    /// Normalised `[x, y]` at screen position `p`.
    pub fn plane_pos(&self, p: Pos2) -> [f64; 2] {
        let [(x0, x1), (y0, y1)] = self.window;
        let tx = f64::from((p.x - self.rect.left()) / self.rect.width());
        let ty = f64::from((self.rect.bottom() - p.y) / self.rect.height());
        [x0 + tx * (x1 - x0), y0 + ty * (y1 - y0)]
    }

    /// The screen rectangle of a normalised window (for placing a texture computed for it).
    pub fn screen_rect(&self, window: [(f64, f64); 2]) -> Rect {
        Rect::from_two_pos(
            self.screen_pos([window[0].0, window[1].0]),
            self.screen_pos([window[0].1, window[1].1]),
        )
    }
}

/// Zooms `window` by `factor` (> 1 zooms in) about normalised point `at`, within sensible bounds.
pub fn zoom(window: [(f64, f64); 2], factor: f64, at: [f64; 2]) -> [(f64, f64); 2] {
    let mut out = window;
    for (k, w) in out.iter_mut().enumerate() {
        let span = ((w.1 - w.0) / factor).clamp(0.01, 4.0);
        let t = (at[k] - w.0) / (w.1 - w.0);
        let lo = at[k] - t * span;
        *w = (lo, lo + span);
    }
    out
}

/// Moves `window` by a screen drag of `delta` on canvas `frame`.
pub fn pan(frame: &PlaneFrame, delta: Vec2) -> [(f64, f64); 2] {
    let a = frame.plane_pos(frame.rect.center());
    let b = frame.plane_pos(frame.rect.center() - delta);
    let mut out = frame.window;
    for (k, w) in out.iter_mut().enumerate() {
        let d = b[k] - a[k];
        *w = (w.0 + d, w.1 + d);
    }
    out
}

/// A DOF value for labels: whole degrees, one decimal below 10 unless whole.
pub fn format_value(v: f64) -> String {
    if v.abs() >= 10.0 || v.fract() == 0.0 {
        format!("{v:.0}°")
    } else {
        format!("{v:.1}°")
    }
}

/// Draws the normalisation box (each DOF's range) with its end and middle values beside it (within the
/// canvas when zoomed). `ranges` are the space's normalisation ranges; the axes' names are in the
/// toolbar. Returns the ticks' text rectangles, which the sample labels keep off.
pub fn draw_axes(
    painter: &egui::Painter,
    frame: &PlaneFrame,
    axes: [usize; 2],
    ranges: &[(f64, f64)],
    ink: Color32,
) -> Vec<Rect> {
    let mut ticks = Vec::new();
    let faint = ink.gamma_multiply(0.45);
    let box_rect = frame.screen_rect([(0.0, 1.0), (0.0, 1.0)]);
    painter.rect_stroke(
        box_rect,
        0.0,
        Stroke::new(1.0, ink.gamma_multiply(0.3)),
        egui::StrokeKind::Middle,
    );
    let font = FontId::proportional(11.0);
    let range = |a: usize| ranges.get(a).copied().unwrap_or((0.0, 1.0));
    let clip = frame.rect.shrink(2.0);
    let (x_lo, x_hi) = range(axes[0]);
    let (y_lo, y_hi) = range(axes[1]);
    // Clear of the dots of samples on the box's edges (radius 5).
    let below = (box_rect.bottom() + 6.0).min(clip.bottom() - 12.0);
    let left = (box_rect.left() - 7.0).max(clip.left() + 30.0);
    for (t, v) in [(0.0, x_lo), (0.5, (x_lo + x_hi) / 2.0), (1.0, x_hi)] {
        let p = frame.screen_pos([t, 0.0]);
        if clip.x_range().contains(p.x) {
            ticks.push(painter.text(
                pos2(p.x, below),
                Align2::CENTER_TOP,
                format_value(v),
                font.clone(),
                faint,
            ));
        }
    }
    for (t, v) in [(0.0, y_lo), (0.5, (y_lo + y_hi) / 2.0), (1.0, y_hi)] {
        let p = frame.screen_pos([0.0, t]);
        if clip.y_range().contains(p.y) {
            ticks.push(painter.text(
                pos2(left, p.y),
                Align2::RIGHT_CENTER,
                format_value(v),
                font.clone(),
                faint,
            ));
        }
    }
    ticks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_plane_round_trip() {
        let frame = PlaneFrame {
            rect: Rect::from_min_size(pos2(10.0, 20.0), Vec2::new(200.0, 100.0)),
            window: [(0.0, 1.0), (-1.0, 1.0)],
        };
        let p = frame.screen_pos([0.25, 0.5]);
        assert_eq!(p, pos2(60.0, 45.0));
        let back = frame.plane_pos(p);
        assert!((back[0] - 0.25).abs() < 1e-6 && (back[1] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn zoom_keeps_the_point_under_the_pointer() {
        let w = zoom([(0.0, 1.0), (0.0, 1.0)], 2.0, [0.25, 0.75]);
        assert!((w[0].0 - 0.125).abs() < 1e-12 && (w[0].1 - 0.625).abs() < 1e-12);
        assert!((w[1].0 - 0.375).abs() < 1e-12);
    }
}
