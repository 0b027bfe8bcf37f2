//! Slice mode's picture: the grid of the plane through the current pose classified on a worker thread
//! (each cell shaded by its simplex, darkened outside the hull by the distance), shown as a texture,
//! with the exact section of the hull boundary and the outline of the active simplex.

use super::colors::cell_color;
use super::model::Model;
use super::plane::PlaneFrame;
use super::worker::Worker;
use crate::interp::{Segment, Slice, SliceSpec, hull_section, simplex_section};
use egui::{Color32, ColorImage, Painter, Rect, Stroke, TextureHandle, TextureOptions, pos2};
use std::sync::Arc;
use std::time::Instant;

/// What a slice depends on; the slice is recomputed only when this changes (moving the pose within
/// the plane does not change it).
#[derive(Clone, Debug, PartialEq)]
struct SliceKey {
    fingerprint: u64,
    /// The held DOFs' normalised values (the two axes' entries zeroed).
    held: Vec<f64>,
    axes: [usize; 2],
    window: [(f64, f64); 2],
    size: usize,
}

/// A slice computed on the worker.
struct SliceResult {
    key: SliceKey,
    image: ColorImage,
    hull: Vec<Segment>,
    millis: f64,
}

/// The slice shown now.
struct Shown {
    key: SliceKey,
    texture: TextureHandle,
    hull: Vec<Segment>,
}

/// Slice mode's state: the worker, what was last asked of it, and what is on screen.
pub(crate) struct SliceLayer {
    worker: Worker<SliceResult>,
    requested: Option<SliceKey>,
    shown: Option<Shown>,
    /// Milliseconds the last slice took on the worker (classification, image and hull section).
    pub last_millis: Option<f64>,
}

impl Default for SliceLayer {
    fn default() -> Self {
        Self {
            worker: Worker::new("posespace slice"),
            requested: None,
            shown: None,
            last_millis: None,
        }
    }
}

/// Classifies the slice and paints its image (row 0 of the image is the top: the high end of y).
fn compute(space: &crate::interp::PoseSpace, key: SliceKey, origin: Vec<f64>) -> SliceResult {
    let start = Instant::now();
    let spec = SliceSpec {
        origin: origin.clone(),
        axes: key.axes,
        window: key.window,
        size: [key.size, key.size],
    };
    let n = key.size;
    let image = match Slice::classify(space, spec) {
        Ok(slice) => {
            let cells = slice.cells();
            let mut pixels = Vec::with_capacity(n * n);
            for img_row in 0..n {
                let row = n - 1 - img_row;
                pixels.extend(cells[row * n..(row + 1) * n].iter().map(|&c| cell_color(c)));
            }
            ColorImage::new([n, n], pixels)
        }
        Err(_) => ColorImage::filled([1, 1], Color32::TRANSPARENT),
    };
    let hull = hull_section(space, &origin, key.axes);
    SliceResult {
        key,
        image,
        hull,
        millis: start.elapsed().as_secs_f64() * 1e3,
    }
}

impl SliceLayer {
    /// Asks for the slice through normalised pose `u` if it is not the one shown or asked for, and takes
    /// in a finished one.
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        model: &Arc<Model>,
        u: &[f64],
        axes: [usize; 2],
        window: [(f64, f64); 2],
        size: usize,
    ) {
        let mut held = u.to_vec();
        held[axes[0]] = 0.0;
        held[axes[1]] = 0.0;
        let key = SliceKey {
            fingerprint: model.fingerprint,
            held,
            axes,
            window,
            size: size.clamp(8, 512),
        };
        if self.requested.as_ref() != Some(&key) {
            self.requested = Some(key.clone());
            let space = Arc::clone(&model.space);
            let origin = u.to_vec();
            if let Some(done) = self
                .worker
                .submit(ctx, move || compute(&space, key, origin))
            {
                self.take(ctx, done);
            }
        }
        if let Some(done) = self.worker.poll() {
            self.take(ctx, done);
        }
    }

    fn take(&mut self, ctx: &egui::Context, done: SliceResult) {
        self.last_millis = Some(done.millis);
        let options = TextureOptions::NEAREST;
        match &mut self.shown {
            Some(shown) => {
                shown.texture.set(done.image, options);
                shown.key = done.key;
                shown.hull = done.hull;
            }
            None => {
                self.shown = Some(Shown {
                    texture: ctx.load_texture("pose space slice", done.image, options),
                    key: done.key,
                    hull: done.hull,
                });
            }
        }
    }

    /// Whether the slice on screen is older than the one asked for.
    pub fn is_stale(&self) -> bool {
        self.worker.is_busy()
    }

    /// Paints the slice: the cells and the hull's section. Shows nothing for a slice of other axes or
    /// another space than asked for.
    pub fn paint(
        &self,
        painter: &Painter,
        frame: &PlaneFrame,
        model: &Model,
        axes: [usize; 2],
        ink: Color32,
    ) {
        let Some(shown) = &self.shown else {
            return;
        };
        if shown.key.axes != axes || shown.key.fingerprint != model.fingerprint {
            return;
        }
        let rect = frame.screen_rect(shown.key.window);
        let uv = Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0));
        painter.image(shown.texture.id(), rect, uv, Color32::WHITE);
        for s in &shown.hull {
            painter.line_segment(
                [frame.screen_pos(s[0]), frame.screen_pos(s[1])],
                Stroke::new(2.0, ink),
            );
        }
    }
}

/// Outlines where the plane through normalised pose `u` crosses simplex `simplex` (the active one).
pub fn paint_active(
    painter: &Painter,
    frame: &PlaneFrame,
    model: &Model,
    u: &[f64],
    axes: [usize; 2],
    simplex: usize,
    ink: Color32,
) {
    for s in simplex_section(&model.space, simplex, u, axes) {
        painter.line_segment(
            [frame.screen_pos(s[0]), frame.screen_pos(s[1])],
            Stroke::new(1.5, ink.gamma_multiply(0.8)),
        );
    }
}
