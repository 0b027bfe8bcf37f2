//! How much of the DOF box the sample poses cover, where coverage is worst, and which pose to sculpt
//! next.
//!
//! Inside the hull of the samples a pose is interpolated; outside it is extrapolated (clamped, faded or
//! radial), which is the common case at 4–6 DOFs: rest plus ±extremes per axis cover only `1/d!` of the
//! box. A rigger needs three numbers to judge a region: the covered fraction of the normalisation box
//! (`[0, 1]^d` in normalised units), the pose farthest from the hull (where extrapolation is worst), and a
//! proposal for the next sculpt. All distances are in normalised units (each DOF mapped to `[0, 1]` by
//! its range), the units [`super::Extrapolation::Fade`] uses.

use super::pose_space::{Location, POSE_TOLERANCE, PoseSpace};
use super::random::SplitMix64;
use super::{Locator, MAX_DOFS};

/// The covered fraction of the DOF box, with its uncertainty, and the worst-covered point.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Monte Carlo points drawn uniformly in the box.
    pub samples: usize,
    /// The seed of the generator (the same seed gives the same result).
    pub seed: u64,
    /// How many of the points fell inside the hull of the samples.
    pub inside: usize,
    /// `inside / samples`: the estimated fraction of the box inside the hull (0 without points).
    pub fraction: f64,
    /// 95 % confidence interval of the fraction (Wilson score; `(0, 1)` without points).
    pub interval: (f64, f64),
    /// Mean distance from the hull over the points (normalised units; 0 without points): how far a
    /// uniformly random pose extrapolates on average.
    pub mean_distance: f64,
    /// The point of the box farthest from the hull (exact, not sampled).
    pub worst: WorstPoint,
}

/// The pose of the DOF box farthest from the hull of the samples.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstPoint {
    /// The pose, in the DOFs' units.
    pub pose: Vec<f64>,
    /// The same pose in normalised coordinates (a corner of `[0, 1]^d`).
    pub normalized: Vec<f64>,
    /// Its distance from the hull, normalised units (0 when the whole box is covered).
    pub distance: f64,
}

/// A proposed next sample pose (see [`suggest_next_pose`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Suggestion {
    /// The pose, in the DOFs' units, snapped to the requested steps.
    pub pose: Vec<f64>,
    /// The same pose in normalised coordinates.
    pub normalized: Vec<f64>,
    /// Its distance from the current hull, normalised units (always positive: it is a new pose).
    pub distance: f64,
    /// The fraction of the box the hull would grow by if this pose were sculpted. Exact when the samples
    /// and the pose lie in the box and the samples span at least `d - 1` dimensions (with one DOF a single
    /// sample spans `d - 1 = 0`: the gain is the segment to the pose); 0 when they span fewer (one more
    /// pose cannot give the hull volume).
    pub added_coverage: f64,
}

/// Estimates how much of the normalisation box lies inside the hull of `space`'s samples, with `samples`
/// Monte Carlo points drawn from a SplitMix64 generator seeded with `seed`, and finds the worst-covered
/// point exactly.
///
/// The fraction is a binomial proportion, so its 95 % interval is the Wilson score interval (which,
/// unlike the normal approximation, stays inside `[0, 1]` and is sensible at 0 and 1, the fractions of a
/// flat or a fully covered set). The worst point needs no sampling: the distance to a convex set is a
/// convex function, and a convex function on a box takes its maximum at a corner, so all `2^d ≤ 256`
/// corners are evaluated and the farthest wins (the first in corner order on ties, so the answer is
/// stable).
pub fn coverage(space: &PoseSpace, samples: usize, seed: u64) -> Coverage {
    let d = space.dim();
    let mut rng = SplitMix64::new(seed);
    let mut locator = Locator::for_unrelated();
    let mut u = vec![0.0; d];
    let mut inside = 0;
    let mut total_distance = 0.0;
    for _ in 0..samples {
        u.iter_mut().for_each(|x| *x = rng.uniform());
        let distance = distance_normalized(space, &u, &mut locator);
        if distance <= POSE_TOLERANCE {
            inside += 1;
        }
        total_distance += distance;
    }
    let (fraction, mean_distance) = if samples == 0 {
        (0.0, 0.0)
    } else {
        (
            inside as f64 / samples as f64,
            total_distance / samples as f64,
        )
    };
    Coverage {
        samples,
        seed,
        inside,
        fraction,
        interval: wilson_interval(inside, samples),
        mean_distance,
        worst: worst_corner(space),
    }
}

/// The 95 % Wilson score interval of a binomial proportion: `successes` out of `trials`; `(0, 1)` for
/// no trials.
pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    const Z: f64 = 1.959_963_984_540_054;
    let n = trials as f64;
    let p = successes.min(trials) as f64 / n;
    let z2 = Z * Z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At 0 and at 1 the bound is exactly 0 (or 1); rounding would leave it a hair off.
    let lo = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if successes >= trials {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// Proposes the pose whose sculpt would most reduce extrapolation: the corner of the DOF box that adds
/// the most volume to the hull, snapped to round values, or `None` when the box is covered.
///
/// Why a corner. Adding a pose `c` grows the hull to `conv(H ∪ {c})`. The volume of that hull is a
/// convex function of `c` (a point moving along a line is a Rogers–Shephard shadow system, whose hull
/// volume is convex in the motion), so over the box it is largest at a corner, and while the samples lie
/// in the box the new hull does too, so this volume is exactly the new covered fraction. The gain is
/// computed exactly, facet by facet: each hull facet that `c` sees adds the simplex it spans with `c`.
/// When the samples are too flat for any single pose to give the hull volume, every gain is 0 and the
/// corner farthest from the hull wins (the worst-covered point); ties on the gain go to the farther
/// corner, then to the first in corner order. Monte Carlo candidates inside the box could never beat the
/// best corner, so none are drawn.
///
/// Snapping. `steps[c]` is a round step for DOF `c` in its units (5 for 5 degrees); a corner coordinate
/// moves inward to the nearest multiple of the step inside the range (the range is kept when no
/// multiple fits; a missing, zero or non-finite step means no snapping). Snapped corners lie slightly
/// inside the box, so their gains are recomputed; a candidate must stay a new pose, strictly outside
/// the hull. If no snapped corner is, the exact corners are tried.
pub fn suggest_next_pose(space: &PoseSpace, steps: &[f64]) -> Option<Suggestion> {
    let geometry = HullGeometry::new(space);
    let snapped: Vec<Vec<f64>> = corners(space.dim())
        .map(|u| snap_corner(space, &u, steps))
        .collect();
    best_candidate(space, &geometry, &snapped).or_else(|| {
        let exact: Vec<Vec<f64>> = corners(space.dim()).collect();
        best_candidate(space, &geometry, &exact)
    })
}

/// The best of `candidates` (normalised coordinates): largest gain, then largest distance, then first.
fn best_candidate(
    space: &PoseSpace,
    geometry: &HullGeometry,
    candidates: &[Vec<f64>],
) -> Option<Suggestion> {
    let mut locator = Locator::default();
    let mut best: Option<Suggestion> = None;
    for u in candidates {
        let distance = distance_normalized(space, u, &mut locator);
        if distance <= POSE_TOLERANCE {
            continue;
        }
        let added_coverage = geometry.added_volume(u);
        let better = match &best {
            None => true,
            Some(b) => {
                let tie = 1e-12 * b.added_coverage.abs().max(added_coverage.abs()).max(1.0);
                added_coverage > b.added_coverage + tie
                    || (added_coverage >= b.added_coverage - tie && distance > b.distance + 1e-12)
            }
        };
        if better {
            best = Some(Suggestion {
                pose: space.denormalize(u),
                normalized: u.clone(),
                distance,
                added_coverage,
            });
        }
    }
    best
}

/// The corners of `[0, 1]^d`, corner `m` having coordinate `c` equal to bit `c` of `m`.
fn corners(d: usize) -> impl Iterator<Item = Vec<f64>> {
    (0..1usize << d).map(move |m| (0..d).map(|c| ((m >> c) & 1) as f64).collect())
}

/// A normalised corner snapped inward to multiples of `steps` (in DOF units), back in normalised units.
fn snap_corner(space: &PoseSpace, u: &[f64], steps: &[f64]) -> Vec<f64> {
    let ranges = space.ranges();
    let pose: Vec<f64> = u
        .iter()
        .enumerate()
        .map(|(c, &x)| {
            let (lo, hi) = ranges[c];
            let step = steps.get(c).copied().unwrap_or(0.0);
            let at_max = x > 0.5;
            if !(step.is_finite() && step > 0.0) {
                return if at_max { hi } else { lo };
            }
            // A tiny slack keeps 145/5 = 28.999999... from snapping a whole step in.
            let slack = 1e-9;
            let value = if at_max {
                (hi / step + slack).floor() * step
            } else {
                (lo / step - slack).ceil() * step
            };
            if value >= lo && value <= hi {
                value + 0.0
            } else if at_max {
                hi
            } else {
                lo
            }
        })
        .collect();
    space.normalize(&pose)
}

/// The distance of a normalised point from the hull of the samples.
fn distance_normalized(space: &PoseSpace, u: &[f64], locator: &mut Locator) -> f64 {
    match space.evaluate_normalized(u, locator).location {
        Location::Inside { .. } => 0.0,
        Location::Outside { distance, .. } => distance,
        Location::Single => u
            .iter()
            .zip(space.normalized_sample(0))
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt(),
    }
}

/// The corner of the box farthest from the hull.
fn worst_corner(space: &PoseSpace) -> WorstPoint {
    let mut locator = Locator::default();
    let mut worst: Option<(Vec<f64>, f64)> = None;
    for u in corners(space.dim()) {
        let distance = distance_normalized(space, &u, &mut locator);
        if worst.as_ref().is_none_or(|w| distance > w.1 + 1e-12) {
            worst = Some((u, distance));
        }
    }
    let (normalized, distance) = worst.unwrap_or_else(|| (vec![0.0; space.dim()], 0.0));
    WorstPoint {
        pose: space.denormalize(&normalized),
        normalized,
        distance,
    }
}

/// What the gain of a candidate pose needs: the hull's facet planes (full rank) or its volume and
/// subspace (rank `d - 1`).
enum HullGeometry {
    /// Full rank: per hull facet `f`, `D_f(c) = offset - normal · c` is `d!` times the signed volume of
    /// the simplex spanned by the facet and `c`, and `inside_sign` its sign for an interior point.
    Facets {
        planes: Vec<(Vec<f64>, f64, f64)>,
        dim: usize,
    },
    /// Rank `d - 1`: the hull is a flat `(d - 1)`-polytope; a pose at height `h` off its hyperplane makes a
    /// pyramid of volume `area · h / d`. With one DOF the hull is a single point (`area` 1) and the
    /// pyramid the segment from it.
    Flat {
        area: f64,
        origin: Vec<f64>,
        rows: Vec<Vec<f64>>,
    },
    /// Lower rank: one more pose cannot give the hull volume.
    Thin,
}

impl HullGeometry {
    fn new(space: &PoseSpace) -> Self {
        let d = space.dim();
        let k = space.rank();
        if k == d {
            let n = space.num_samples();
            let mut interior = vec![0.0; d];
            for i in 0..n {
                for (c, v) in space.normalized_sample(i).iter().enumerate() {
                    interior[c] += v / n as f64;
                }
            }
            let planes = space
                .hull_facets()
                .iter()
                .map(|facet| {
                    let points: Vec<Vec<f64>> =
                        facet.iter().map(|&v| space.vertex_normalized(v)).collect();
                    let normal = facet_normal(&points, d);
                    let offset = dot(&normal, &points[0]);
                    let inside = offset - dot(&normal, &interior);
                    (normal, offset, inside.signum())
                })
                .collect();
            HullGeometry::Facets { planes, dim: d }
        } else if k + 1 == d && k == 0 {
            // One DOF and one sample: the hull is a point, whose 0-dimensional volume is 1 (a point
            // counts itself), and a second pose makes a segment of length `height`. Without this case
            // the sum over simplices below is empty (a single sample has no triangulation), the gain read
            // 0 and the panel said "adds 0.0 %" for a pose that covers the whole segment to it.
            HullGeometry::Flat {
                area: 1.0,
                origin: space.normalized_sample(0).to_vec(),
                rows: Vec::new(),
            }
        } else if k + 1 == d {
            let area: f64 = (0..space.num_simplices())
                .map(|s| {
                    let vertices: Vec<Vec<f64>> = space
                        .simplex(s)
                        .vertices
                        .iter()
                        .map(|&v| space.vertex_working(v))
                        .collect();
                    simplex_volume(&vertices, k)
                })
                .sum();
            let (origin, rows) = space.working_frame();
            HullGeometry::Flat { area, origin, rows }
        } else {
            HullGeometry::Thin
        }
    }

    /// Volume (fraction of the unit box) that the normalised point `u` adds to the hull.
    fn added_volume(&self, u: &[f64]) -> f64 {
        match self {
            HullGeometry::Facets { planes, dim } => {
                let factorial: f64 = (1..=*dim).map(|i| i as f64).product();
                planes
                    .iter()
                    .map(|(normal, offset, inside)| {
                        let signed = offset - dot(normal, u);
                        // Visible: `u` and the interior lie on opposite sides of the facet's plane.
                        if signed * inside < 0.0 {
                            signed.abs() / factorial
                        } else {
                            0.0
                        }
                    })
                    .sum()
            }
            HullGeometry::Flat { area, origin, rows } => {
                let offset: Vec<f64> = u.iter().zip(origin).map(|(a, o)| a - o).collect();
                let total: f64 = offset.iter().map(|x| x * x).sum();
                let along: f64 = rows.iter().map(|r| dot(r, &offset).powi(2)).sum();
                let height = (total - along).max(0.0).sqrt();
                area * height / u.len() as f64
            }
            HullGeometry::Thin => 0.0,
        }
    }
}

/// The vector `n` with `det[p_0 - c; p_1 - p_0; ...; p_{d-1} - p_0] = n · p_0 - n · c` for every `c`:
/// the cofactors of the first row.
fn facet_normal(points: &[Vec<f64>], d: usize) -> Vec<f64> {
    (0..d)
        .map(|j| {
            let mut m = [[0.0; MAX_DOFS]; MAX_DOFS];
            m[0][j] = 1.0;
            for r in 1..d {
                for c in 0..d {
                    m[r][c] = points[r][c] - points[0][c];
                }
            }
            determinant(&mut m, d)
        })
        .collect()
}

/// Unsigned volume of the simplex with `k + 1` vertices of `k` coordinates.
fn simplex_volume(vertices: &[Vec<f64>], k: usize) -> f64 {
    let mut m = [[0.0; MAX_DOFS]; MAX_DOFS];
    for r in 0..k {
        for c in 0..k {
            m[r][c] = vertices[r + 1][c] - vertices[0][c];
        }
    }
    let factorial: f64 = (1..=k).map(|i| i as f64).product();
    determinant(&mut m, k).abs() / factorial
}

/// Determinant of the leading `n × n` block, by Gaussian elimination with partial pivoting.
fn determinant(m: &mut [[f64; MAX_DOFS]; MAX_DOFS], n: usize) -> f64 {
    let mut det = 1.0;
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        if m[pivot][col] == 0.0 {
            return 0.0;
        }
        if pivot != col {
            m.swap(pivot, col);
            det = -det;
        }
        det *= m[col][col];
        for r in col + 1..n {
            let factor = m[r][col] / m[col][col];
            for c in col..n {
                m[r][c] -= factor * m[col][c];
            }
        }
    }
    det
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
#[path = "coverage_tests.rs"]
mod tests;
