//! Colours of the view: stable distinct colours per shape and per simplex, and the tint of cells outside
//! the hull.

use crate::interp::Location;
use egui::Color32;
use egui::ecolor::Hsva;

/// Golden-ratio hue steps: neighbouring indices get far-apart hues, and an index keeps its colour.
fn golden_hue(i: usize) -> f32 {
    // In f64: the fractional part of a large product would be lost in f32.
    (i as f64 * 0.618_033_988_75 + 0.12).fract() as f32
}

/// The colour of shape column `column` (of the editor's shape list); grey for a sample without a shape
/// (the rest pose, poses that only shape the interpolation).
pub fn shape_color(column: Option<usize>) -> Color32 {
    match column {
        Some(c) => Hsva::new(golden_hue(c), 0.7, 0.95, 1.0).into(),
        None => Color32::from_gray(170),
    }
}

/// The mean of `colors` weighted by `weights` (for a virtual vertex, a point between samples).
pub fn blend(colors: &[(Color32, f32)]) -> Color32 {
    let total: f32 = colors.iter().map(|c| c.1).sum();
    if total <= 0.0 {
        return Color32::GRAY;
    }
    let mut rgb = [0.0f32; 3];
    for (c, w) in colors {
        for (k, v) in rgb.iter_mut().enumerate() {
            *v += f32::from(c.to_array()[k]) * w / total;
        }
    }
    Color32::from_rgb(rgb[0] as u8, rgb[1] as u8, rgb[2] as u8)
}

/// A distinct, muted colour for simplex `s`, so that neighbouring cells of a slice differ.
pub fn simplex_color(s: usize) -> Color32 {
    // Consecutive indices (often neighbours) get hues a golden angle apart, and three saturations and
    // values cycle on top, so that cells of adjacent simplices differ even where hues come close.
    let saturation = [0.45, 0.3, 0.6][s % 3];
    let value = [0.78, 0.62, 0.7][(s / 3) % 3];
    Hsva::new(golden_hue(s), saturation, value, 1.0).into()
}

/// Distance from the hull (normalised units) at which the outside tint is at about two thirds.
pub const OUTSIDE_SCALE: f64 = 0.15;

/// How strongly a cell at `distance` outside the hull is tinted, in `[0, 1)`.
pub fn outside_strength(distance: f64) -> f32 {
    (1.0 - (-distance / OUTSIDE_SCALE).exp()) as f32
}

/// The dark tint that outside cells fade towards.
pub const OUTSIDE_TINT: Color32 = Color32::from_rgb(40, 22, 48);

/// The colours of slice cells: a cell's simplex's colour inside; outside, the colour of the simplex
/// holding the nearest hull point, darkened towards [`OUTSIDE_TINT`] with the distance. Remembers each
/// simplex's colours (the colour conversions would otherwise dominate a slice's cost).
#[derive(Default)]
pub struct CellPalette {
    /// Per simplex: its colour inside, and the darkened base outside.
    cache: Vec<Option<(Color32, Color32)>>,
}

impl CellPalette {
    /// The colour of a cell at `location`.
    pub fn color(&mut self, location: Location) -> Color32 {
        match location {
            Location::Single => Color32::from_gray(90),
            Location::Inside { simplex } => self.simplex(simplex).0,
            Location::Outside { simplex, distance } => self
                .simplex(simplex)
                .1
                .lerp_to_gamma(OUTSIDE_TINT, 0.35 + 0.65 * outside_strength(distance)),
        }
    }

    fn simplex(&mut self, s: usize) -> (Color32, Color32) {
        if s >= self.cache.len() {
            self.cache.resize(s + 1, None);
        }
        *self.cache[s].get_or_insert_with(|| {
            let inside = simplex_color(s);
            (inside, inside.gamma_multiply(0.55).to_opaque())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_stable_and_distinct() {
        assert_eq!(shape_color(Some(3)), shape_color(Some(3)));
        assert_ne!(shape_color(Some(0)), shape_color(Some(1)));
        assert_ne!(simplex_color(0), simplex_color(1));
    }

    #[test]
    fn farther_outside_is_darker() {
        let mut palette = CellPalette::default();
        let near = palette.color(Location::Outside {
            simplex: 2,
            distance: 0.01,
        });
        let far = palette.color(Location::Outside {
            simplex: 2,
            distance: 0.5,
        });
        let brightness = |c: Color32| c.r() as u32 + c.g() as u32 + c.b() as u32;
        assert!(brightness(far) < brightness(near));
        assert!(brightness(near) < brightness(palette.color(Location::Inside { simplex: 2 })));
    }
}
