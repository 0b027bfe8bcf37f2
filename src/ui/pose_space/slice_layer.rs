//! Slice mode's picture: the grid of the plane through the current pose classified on a worker thread
//! (each cell shaded by its simplex, darkened outside the hull by the distance; a quarter-resolution
//! preview first), shown as a texture, with the exact section of the hull boundary and the outline of
//! the active simplex.

use super::colors::CellPalette;
use super::model::Model;
use super::plane::PlaneFrame;
use crate::interp::{PoseSpace, Segment, Slice, SliceSpec, hull_section, simplex_section};
use crate::ui::worker::{Progress, Worker};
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
    /// A quick low-resolution preview; the full slice follows unless superseded.
    coarse: bool,
    millis: f64,
}

/// The slice shown now.
struct Shown {
    key: SliceKey,
    texture: TextureHandle,
    hull: Vec<Segment>,
    coarse: bool,
}

/// Slice mode's state: the worker, what was last asked of it, and what is on screen.
pub(crate) struct SliceLayer {
    worker: Worker<SliceResult>,
    requested: Option<SliceKey>,
    shown: Option<Shown>,
    /// Milliseconds the last full slice took on the worker (classification, image and hull section).
    pub last_millis: Option<f64>,
    /// The slice asked for whose job ended without it (it panicked), and why: not waited for.
    failed: Option<(SliceKey, String)>,
}

impl Default for SliceLayer {
    fn default() -> Self {
        Self {
            worker: Worker::new("posespace slice"),
            requested: None,
            shown: None,
            last_millis: None,
            failed: None,
        }
    }
}

/// Grids at least this fine get a preview at a quarter of the resolution first.
const PREVIEW_FROM: usize = 64;

/// Classifies an `n × n` grid, in horizontal bands on up to `threads` threads (each band walks its rows
/// in a serpentine with its own locator), and paints it (image row 0 is the top: the high end of y).
fn classify_image(
    space: &PoseSpace,
    origin: &[f64],
    axes: [usize; 2],
    window: [(f64, f64); 2],
    n: usize,
) -> ColorImage {
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 4)
        .min(n.div_ceil(16));
    let per = n.div_ceil(threads);
    let (y0, y1) = window[1];
    let band = |first: usize| -> Vec<Color32> {
        let rows = per.min(n - first);
        let at = |r: usize| y0 + (y1 - y0) * r as f64 / n as f64;
        let spec = SliceSpec {
            origin: origin.to_vec(),
            axes,
            window: [window[0], (at(first), at(first + rows))],
            size: [n, rows],
        };
        match Slice::classify(space, spec) {
            Ok(slice) => {
                let mut palette = CellPalette::default();
                slice.cells().iter().map(|&c| palette.color(c)).collect()
            }
            Err(_) => vec![Color32::TRANSPARENT; n * rows],
        }
    };
    let firsts: Vec<usize> = (0..n).step_by(per).collect();
    let bands: Vec<Vec<Color32>> = if firsts.len() == 1 {
        vec![band(0)]
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = firsts
                .iter()
                .map(|&f| scope.spawn(move || band(f)))
                .collect();
            handles
                .into_iter()
                .zip(&firsts)
                .map(|(h, &f)| {
                    h.join()
                        .unwrap_or_else(|_| vec![Color32::TRANSPARENT; n * per.min(n - f)])
                })
                .collect()
        })
    };
    // Bands hold rows bottom-up; the image wants them top-down.
    let rows: Vec<&[Color32]> = bands.iter().flat_map(|b| b.chunks_exact(n)).collect();
    let pixels = rows.iter().rev().flat_map(|r| r.iter().copied()).collect();
    ColorImage::new([n, n], pixels)
}

/// The slice job: a coarse preview (unless the grid is small), then, if no newer pose is waiting, the
/// full slice with the hull's section.
fn compute(
    space: &PoseSpace,
    key: SliceKey,
    origin: &[f64],
    progress: &mut Progress<'_, SliceResult>,
) {
    let start = Instant::now();
    let n = key.size;
    if n >= PREVIEW_FROM {
        progress.emit(SliceResult {
            key: key.clone(),
            image: classify_image(space, origin, key.axes, key.window, n / 4),
            hull: hull_section(space, origin, key.axes),
            coarse: true,
            millis: start.elapsed().as_secs_f64() * 1e3,
        });
        if progress.superseded() {
            return;
        }
    }
    let start = Instant::now();
    let image = classify_image(space, origin, key.axes, key.window, n);
    let hull = hull_section(space, origin, key.axes);
    progress.emit(SliceResult {
        key,
        image,
        hull,
        coarse: false,
        millis: start.elapsed().as_secs_f64() * 1e3,
    });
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
                .submit(ctx, move |p| compute(&space, key, &origin, p))
            {
                self.take(ctx, done);
            }
        }
        let polled = self.worker.poll();
        let missing = polled.missing("the slice's job ended without a result");
        for done in polled.results {
            self.take(ctx, done);
        }
        if let Some(why) = missing
            && self.is_stale()
            && let Some(requested) = &self.requested
        {
            self.failed = Some((requested.clone(), why));
        }
    }

    /// Why the slice asked for could not be computed, if its job failed.
    pub fn failure(&self) -> Option<&str> {
        match (&self.failed, &self.requested) {
            (Some((key, why)), Some(requested)) if key == requested => Some(why),
            _ => None,
        }
    }

    fn take(&mut self, ctx: &egui::Context, done: SliceResult) {
        if !done.coarse {
            self.last_millis = Some(done.millis);
        }
        let options = TextureOptions::NEAREST;
        match &mut self.shown {
            Some(shown) => {
                shown.texture.set(done.image, options);
                shown.key = done.key;
                shown.hull = done.hull;
                shown.coarse = done.coarse;
            }
            None => {
                self.shown = Some(Shown {
                    texture: ctx.load_texture("pose space slice", done.image, options),
                    key: done.key,
                    hull: done.hull,
                    coarse: done.coarse,
                });
            }
        }
    }

    /// Forgets the slice asked for, when the view no longer shows one (another mode, another
    /// document, no region): a result still on its way is no longer waited for, and a later
    /// [`SliceLayer::update`] asks again.
    pub fn hide(&mut self) {
        self.requested = None;
    }

    /// Whether the slice on screen is older or coarser than the one asked for, and that one is
    /// still on its way (not failed).
    pub fn is_stale(&self) -> bool {
        if self.failure().is_some() {
            return false;
        }
        match (&self.shown, &self.requested) {
            (Some(shown), Some(requested)) => shown.coarse || &shown.key != requested,
            (None, requested) => requested.is_some(),
            (Some(_), None) => false,
        }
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
