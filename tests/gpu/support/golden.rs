//! Golden-image comparison: a render against a committed PNG under `tests/golden/`.
//!
//! Different rasterisers (lavapipe in CI, a developer's GPU) disagree on a few edge pixels
//! (MSAA sample positions, interpolation precision), so the comparison tolerates:
//! - per pixel, a max channel difference up to [`PIXEL_TOLERANCE`] (not counted at all);
//! - up to [`MAX_DIFFERING`] of the pixels beyond that (scattered edge pixels);
//! - after a 5×5 box blur of both images, a max channel difference up to
//!   [`BLURRED_TOLERANCE`]: a line of edge pixels each off by a quarter of full scale
//!   passes, while a clump of changed pixels (a moved feature, from about 3×3 pixels up)
//!   fails even when it is too small to matter for the fraction;
//! - a mean absolute channel difference up to [`MEAN_TOLERANCE`] (so a faint change
//!   everywhere, e.g. lighting, fails even though no single pixel is far off).
//!
//! `POSESPACE_UPDATE_GOLDEN=1` rewrites the golden files instead of comparing. On a
//! mismatch the render is written beside the golden as `<name>.png.new` (ignored by git)
//! together with `<name>-diff.png.new`, so the change can be looked at and, if it is
//! intended, accepted by rerunning with the variable set.

use std::path::PathBuf;

use image::{Rgba, RgbaImage};

/// Channel difference (0..=255) below which a pixel counts as equal.
pub const PIXEL_TOLERANCE: u8 = 24;
/// Fraction of pixels allowed to differ by more than [`PIXEL_TOLERANCE`].
pub const MAX_DIFFERING: f64 = 0.005;
/// Largest channel difference allowed between the 5×5-blurred images.
pub const BLURRED_TOLERANCE: f32 = 24.0;
/// Largest mean absolute channel difference allowed.
pub const MEAN_TOLERANCE: f64 = 1.0;

/// Where golden `name` lives.
pub fn golden_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

fn updating() -> bool {
    std::env::var("POSESPACE_UPDATE_GOLDEN").is_ok_and(|v| v == "1")
}

/// How two images differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Fraction of pixels whose max channel difference exceeds [`PIXEL_TOLERANCE`].
    pub differing: f64,
    /// Max channel difference after a 5×5 box blur.
    pub blurred: f32,
    /// Mean absolute channel difference.
    pub mean: f64,
}

impl Difference {
    /// Whether the difference is within the tolerances.
    pub fn acceptable(&self) -> bool {
        self.differing <= MAX_DIFFERING
            && self.blurred <= BLURRED_TOLERANCE
            && self.mean <= MEAN_TOLERANCE
    }
}

/// Compares two images of the same size (RGB only; the renders are opaque).
pub fn compare(a: &RgbaImage, b: &RgbaImage) -> Difference {
    assert_eq!(a.dimensions(), b.dimensions(), "image sizes differ");
    let (w, h) = a.dimensions();
    let mut differing = 0usize;
    let mut sum = 0f64;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        if d > PIXEL_TOLERANCE {
            differing += 1;
        }
        sum += (0..3).map(|c| f64::from(p[c].abs_diff(q[c]))).sum::<f64>();
    }
    let (ba, bb) = (blur(a), blur(b));
    let blurred = ba
        .iter()
        .zip(&bb)
        .map(|(x, y)| (x - y).abs())
        .fold(0f32, f32::max);
    let pixels = (w as usize * h as usize).max(1);
    Difference {
        differing: differing as f64 / pixels as f64,
        blurred,
        mean: sum / (pixels * 3) as f64,
    }
}

/// 5×5 box blur of the RGB channels, as floats, with zeros outside the image (the same
/// zeros for both images compared, so a border pixel weighs as much as any other).
fn blur(image: &RgbaImage) -> Vec<f32> {
    let (w, h) = (image.width() as i64, image.height() as i64);
    let mut out = vec![0f32; (w * h * 3) as usize];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3usize {
                let mut total = 0f32;
                for sy in (y - 2).max(0)..=(y + 2).min(h - 1) {
                    for sx in (x - 2).max(0)..=(x + 2).min(w - 1) {
                        total += f32::from(image.get_pixel(sx as u32, sy as u32)[c]);
                    }
                }
                out[(y * w + x) as usize * 3 + c] = total / 25.0;
            }
        }
    }
    out
}

/// An image showing where `a` and `b` differ: grey where equal, red scaled by the
/// difference.
pub fn diff_image(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        if d == 0 {
            let v = p[0] / 4 + 32;
            Rgba([v, v, v, 255])
        } else {
            Rgba([128 + d / 2, 0, 0, 255])
        }
    })
}

/// Compares `image` with golden `name` (or rewrites it under `POSESPACE_UPDATE_GOLDEN=1`),
/// panicking with the numbers and the paths of the written files on a mismatch.
pub fn assert_golden(name: &str, image: &RgbaImage) {
    let path = golden_path(name);
    let new_path = path.with_extension("png.new");
    if updating() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        image.save(&path).unwrap();
        eprintln!("note: wrote golden {}", path.display());
        return;
    }
    let golden = match image::open(&path) {
        Ok(golden) => golden.to_rgba8(),
        Err(error) => {
            image.save(&new_path).unwrap();
            panic!(
                "golden {} unreadable ({error}); the render is in {}; \
                 rerun with POSESPACE_UPDATE_GOLDEN=1 to accept it",
                path.display(),
                new_path.display()
            );
        }
    };
    if golden.dimensions() != image.dimensions() {
        image.save(&new_path).unwrap();
        panic!(
            "golden {} is {:?}, the render {:?} (in {})",
            path.display(),
            golden.dimensions(),
            image.dimensions(),
            new_path.display()
        );
    }
    let difference = compare(&golden, image);
    if !difference.acceptable() {
        let diff_path = path.with_file_name(format!("{name}-diff.png.new"));
        image.save(&new_path).unwrap();
        diff_image(&golden, image).save(&diff_path).unwrap();
        panic!(
            "render differs from golden {}: {difference:?} (limits: fraction {MAX_DIFFERING}, \
             blurred {BLURRED_TOLERANCE}, mean {MEAN_TOLERANCE}); see {} and {}; \
             rerun with POSESPACE_UPDATE_GOLDEN=1 if the change is intended",
            path.display(),
            new_path.display(),
            diff_path.display()
        );
    }
}
