//! The 1-D strip, for a region with a single DOF: the samples on a line, each segment between them (a
//! simplex) in its colour, the outside darkened by the distance, and the current pose.

use super::colors::CellPalette;
use super::model::Model;
use super::plane::PlaneFrame;
use crate::interp::Locator;
use egui::{Painter, Rect, pos2};

/// Cells the strip is shaded with.
const CELLS: usize = 160;

/// Paints the strip's shading on `frame` (its x window; y spans the canvas).
pub fn paint(painter: &Painter, frame: &PlaneFrame, model: &Model) {
    let (lo, hi) = frame.window[0];
    let mut locator = Locator::default();
    let mut palette = CellPalette::default();
    let band = frame
        .rect
        .shrink2(egui::vec2(0.0, frame.rect.height() * 0.3));
    for i in 0..CELLS {
        let x0 = lo + (hi - lo) * i as f64 / CELLS as f64;
        let x1 = lo + (hi - lo) * (i + 1) as f64 / CELLS as f64;
        let location = model
            .space
            .locate_normalized(&[(x0 + x1) / 2.0], &mut locator);
        let a = frame.screen_pos([x0, 0.5]).x;
        let b = frame.screen_pos([x1, 0.5]).x;
        painter.rect_filled(
            Rect::from_min_max(pos2(a, band.top()), pos2(b + 0.5, band.bottom())),
            0.0,
            palette.color(location),
        );
    }
}
