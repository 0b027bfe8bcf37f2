//! Point location in the complex: a visibility walk inside, the nearest hull point outside.

use super::complex::Complex;
use super::delaunay::NONE;
use super::nearest::nearest_point_of_hull;

/// Largest working dimension.
pub(crate) const MAX_DIM: usize = 8;

/// Barycentric coordinates above `-INSIDE_TOLERANCE` count as inside (and are clamped to zero).
const INSIDE_TOLERANCE: f64 = 1e-12;

/// Remembers where the last query landed, so that a pose dragged smoothly costs a short walk.
///
/// Keep one per stream of related queries (a slider drag, an animation); a fresh one starts from the
/// sample nearest the first pose.
#[derive(Clone, Copy, Debug)]
pub struct Locator {
    pub(crate) simplex: u32,
    pub(crate) facet: u32,
}

impl Default for Locator {
    fn default() -> Self {
        Self {
            simplex: NONE,
            facet: NONE,
        }
    }
}

/// Where a working-space point landed and the barycentric coordinates that give its weights.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Landing {
    /// The simplex whose vertices carry the weights.
    pub simplex: u32,
    /// Barycentric coordinates in that simplex (`dim + 1` used), clamped to be non-negative.
    pub bary: [f64; MAX_DIM + 1],
    /// For a point outside the hull: the hull facet holding its nearest hull point and the distance.
    pub outside: Option<(u32, f64)>,
}

impl Complex {
    /// Locates `z`: the simplex holding it, or the nearest point of the hull.
    pub fn locate(&self, z: &[f64], hint: &mut Locator) -> Landing {
        let start = if (hint.simplex as usize) < self.len() {
            hint.simplex
        } else {
            self.nearest_sample_simplex(z)
        };
        let landing = match self.walk(z, start) {
            Walk::Inside(s, bary) => Landing {
                simplex: s,
                bary,
                outside: None,
            },
            Walk::Exit(facet) => {
                let first = if (hint.facet as usize) < self.hull.facets.len() {
                    hint.facet
                } else {
                    facet
                };
                self.clamp_to_hull(z, first, facet)
            }
        };
        hint.simplex = landing.simplex;
        if let Some((f, _)) = landing.outside {
            hint.facet = f;
        }
        landing
    }

    /// A simplex incident to the sample nearest `z` (a good walk start for an unrelated query).
    pub fn nearest_sample_simplex(&self, z: &[f64]) -> u32 {
        let k = self.dim;
        let mut best = (f64::INFINITY, 0u32);
        for v in 0..self.n_samples {
            let p = &self.coords[v * k..(v + 1) * k];
            let d: f64 = (0..k).map(|c| (p[c] - z[c]).powi(2)).sum();
            if d < best.0 && self.sample_simplex[v] != NONE {
                best = (d, self.sample_simplex[v]);
            }
        }
        best.1
    }

    fn walk(&self, z: &[f64], start: u32) -> Walk {
        let w = self.dim + 1;
        let mut bary = [0.0; MAX_DIM + 1];
        let mut s = start as usize;
        let max_steps = 64 + 4 * self.len();
        let mut previous = NONE;
        for _ in 0..max_steps {
            self.barycentric(s, z, &mut bary);
            let mut low = (0usize, f64::INFINITY);
            for (i, &b) in bary[..w].iter().enumerate() {
                // Never step straight back: on degenerate input that could ping-pong forever.
                if b < low.1 && self.neighbor(s, i) != previous {
                    low = (i, b);
                }
            }
            if low.1 >= -INSIDE_TOLERANCE {
                if bary[..w].iter().all(|&b| b >= -INSIDE_TOLERANCE) {
                    clamp_normalize(&mut bary[..w]);
                    return Walk::Inside(s as u32, bary);
                }
                break;
            }
            let n = self.neighbor(s, low.0);
            if n == NONE {
                return Walk::Exit(self.hull_facet_of(s, low.0));
            }
            previous = s as u32;
            s = n as usize;
        }
        self.scan(z)
    }

    /// Exhaustive location, the fallback of a walk that did not finish.
    fn scan(&self, z: &[f64]) -> Walk {
        let w = self.dim + 1;
        let mut bary = [0.0; MAX_DIM + 1];
        let mut best = (f64::NEG_INFINITY, 0usize);
        for s in 0..self.len() {
            self.barycentric(s, z, &mut bary);
            let low = bary[..w].iter().copied().fold(f64::INFINITY, f64::min);
            if low > best.0 {
                best = (low, s);
            }
        }
        if best.0 >= -INSIDE_TOLERANCE {
            self.barycentric(best.1, z, &mut bary);
            clamp_normalize(&mut bary[..w]);
            return Walk::Inside(best.1 as u32, bary);
        }
        // Outside: the hull facet whose plane `z` is farthest beyond.
        let k = self.dim;
        let mut far = (f64::NEG_INFINITY, 0u32);
        for f in 0..self.hull.facets.len() {
            let n = &self.hull.normals[f * k..(f + 1) * k];
            let h: f64 = (0..k).map(|c| n[c] * z[c]).sum::<f64>() - self.hull.offsets[f];
            if h > far.0 {
                far = (h, f as u32);
            }
        }
        Walk::Exit(far.1)
    }

    fn hull_facet_of(&self, s: usize, slot: usize) -> u32 {
        // Facets are few per simplex; find the one with this (simplex, slot).
        let key = (s as u32, slot as u32);
        self.hull
            .facets
            .binary_search(&key)
            .map(|f| f as u32)
            .unwrap_or(0)
    }

    /// Barycentric coordinates (in the facet's simplex) of the orthogonal projection of `x` onto the
    /// hyperplane of hull facet `f`.
    pub fn project_onto_facet(&self, f: usize, x: &[f64], bary: &mut [f64; MAX_DIM + 1]) {
        let w = self.dim + 1;
        let (s, slot) = self.hull_facet(f);
        self.barycentric(s, x, bary);
        let along = bary[slot];
        let c = &self.hull.projection[f * w..(f + 1) * w];
        for j in 0..w {
            bary[j] = if j == slot {
                0.0
            } else {
                bary[j] - along * c[j]
            };
        }
    }

    /// The nearest hull point of `z` (outside), as a landing on a hull facet. `first` is where to start
    /// looking, `exit` the facet the walk left through.
    fn clamp_to_hull(&self, z: &[f64], first: u32, exit: u32) -> Landing {
        let k = self.dim;
        let mut bary = [0.0; MAX_DIM + 1];
        // Fast path: the orthogonal projection onto a facet that `z` is beyond, landing inside it.
        for f in [first, exit] {
            let n = &self.hull.normals[f as usize * k..(f as usize + 1) * k];
            let h: f64 = (0..k).map(|c| n[c] * z[c]).sum::<f64>() - self.hull.offsets[f as usize];
            if h > 0.0 {
                self.project_onto_facet(f as usize, z, &mut bary);
                if bary[..=k].iter().all(|&b| b >= -INSIDE_TOLERANCE) {
                    return self.landing_on_facet(f, bary, h);
                }
            }
        }
        let mut x = [0.0; MAX_DIM];
        let hull_points: Vec<f64> = self
            .hull
            .samples
            .iter()
            .flat_map(|&v| self.vertex(v).iter().copied())
            .collect();
        nearest_point_of_hull(&hull_points, z, &mut x[..k]);
        let distance = (0..k).map(|c| (x[c] - z[c]).powi(2)).sum::<f64>().sqrt();
        let f = self.boundary_walk(&x[..k], exit);
        self.project_onto_facet(f as usize, &x[..k], &mut bary);
        self.landing_on_facet(f, bary, distance)
    }

    fn landing_on_facet(&self, f: u32, mut bary: [f64; MAX_DIM + 1], distance: f64) -> Landing {
        let (s, _) = self.hull_facet(f as usize);
        clamp_normalize(&mut bary[..=self.dim]);
        Landing {
            simplex: s as u32,
            bary,
            outside: Some((f, distance)),
        }
    }

    /// Walks over hull facets (across their ridges) to the facet that holds the boundary point `x`.
    fn boundary_walk(&self, x: &[f64], start: u32) -> u32 {
        let w = self.dim + 1;
        let mut bary = [0.0; MAX_DIM + 1];
        let mut f = start;
        let mut previous = NONE;
        for _ in 0..(64 + 4 * self.hull.facets.len()) {
            self.project_onto_facet(f as usize, x, &mut bary);
            let (_, slot) = self.hull_facet(f as usize);
            let mut low = (usize::MAX, f64::INFINITY);
            for j in 0..w {
                let g = self.hull.ridge_neighbors[f as usize * w + j];
                if j != slot && bary[j] < low.1 && g != previous {
                    low = (j, bary[j]);
                }
            }
            if low.0 == usize::MAX || low.1 >= -INSIDE_TOLERANCE {
                if (0..w).all(|j| j == slot || bary[j] >= -INSIDE_TOLERANCE) {
                    return f;
                }
                break;
            }
            let g = self.hull.ridge_neighbors[f as usize * w + low.0];
            if g == NONE {
                break;
            }
            previous = f;
            f = g;
        }
        // Fallback: the facet nearest `x` whose projection lands best.
        let k = self.dim;
        let mut best = (f64::NEG_INFINITY, start);
        for g in 0..self.hull.facets.len() {
            let n = &self.hull.normals[g * k..(g + 1) * k];
            let h = ((0..k).map(|c| n[c] * x[c]).sum::<f64>() - self.hull.offsets[g]).abs();
            self.project_onto_facet(g, x, &mut bary);
            let (_, slot) = self.hull_facet(g);
            let low = (0..w)
                .filter(|&j| j != slot)
                .map(|j| bary[j])
                .fold(f64::INFINITY, f64::min);
            let score = low.min(0.0) - h;
            if score > best.0 {
                best = (score, g as u32);
            }
        }
        best.1
    }
}

enum Walk {
    Inside(u32, [f64; MAX_DIM + 1]),
    Exit(u32),
}

/// Clamps tiny negative barycentric coordinates to zero and rescales to sum 1.
fn clamp_normalize(bary: &mut [f64]) {
    let mut total = 0.0;
    for b in bary.iter_mut() {
        if *b < 0.0 {
            *b = 0.0;
        }
        total += *b;
    }
    if total > 0.0 {
        bary.iter_mut().for_each(|b| *b /= total);
    }
}

impl Complex {
    /// For `z` outside the hull and `r` strictly inside: the landing where the segment from `r` to `z`
    /// leaves the hull.
    pub fn radial_exit(&self, r: &[f64], z: &[f64]) -> Option<Landing> {
        let k = self.dim;
        let mut best = (f64::INFINITY, NONE);
        for f in 0..self.hull.facets.len() {
            let n = &self.hull.normals[f * k..(f + 1) * k];
            let along: f64 = (0..k).map(|c| n[c] * (z[c] - r[c])).sum();
            if along <= 0.0 {
                continue;
            }
            let t = (self.hull.offsets[f] - (0..k).map(|c| n[c] * r[c]).sum::<f64>()) / along;
            if t < best.0 {
                best = (t, f as u32);
            }
        }
        if best.1 == NONE || !best.0.is_finite() {
            return None;
        }
        let t = best.0.clamp(0.0, 1.0);
        let mut x = [0.0; MAX_DIM];
        for c in 0..k {
            x[c] = r[c] + t * (z[c] - r[c]);
        }
        let distance = (0..k).map(|c| (z[c] - x[c]).powi(2)).sum::<f64>().sqrt();
        let f = self.boundary_walk(&x[..k], best.1);
        let mut bary = [0.0; MAX_DIM + 1];
        self.project_onto_facet(f as usize, &x[..k], &mut bary);
        Some(self.landing_on_facet(f, bary, distance))
    }
}
