//! "Sculpt next" for the lowest interpolation error: the pose that brings the DOF box, on average,
//! closest to a sculpted pose.
//!
//! Why this criterion. Simplicial interpolation is exact at the sculpted poses and linear between
//! them, so at a pose its error grows with how far the pose is from the sculpted poses around it
//! (with the square of that distance for a smooth corrective field, the error of linear
//! interpolation). Animation visits the whole DOF box, so the quantity to lower is the mean, over the
//! box, of the squared distance from a pose to its nearest sculpted pose. Adding pose `c` lowers it by
//! `mean over x of max(0, d(x)² − |x − c|²)`, estimated on Monte Carlo points `x` of the box; the
//! candidate with the largest gain wins. This is the greedy step of a space-filling (k-means) design.
//!
//! It differs from [`super::suggest_next_pose`], which widens the hull: that one picks the box
//! corner that adds the most hull volume, where the correctives are largest and, blended into the
//! interior, can raise the error (on the demo arm it does: see the README's error table).

use super::PoseSpace;
use super::random::SplitMix64;

/// A proposed next sample pose for the lowest error (see [`suggest_fill_pose`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FillSuggestion {
    /// The pose, in the DOFs' units, snapped to the requested steps.
    pub pose: Vec<f64>,
    /// The same pose in normalised coordinates.
    pub normalized: Vec<f64>,
    /// The box's root-mean-square distance to the nearest sculpted pose now (normalised units).
    pub rms_distance_before: f64,
    /// The same once this pose is sculpted.
    pub rms_distance_after: f64,
}

/// Monte Carlo points of the box that [`sculpt_next`] estimates with.
pub const SCULPT_NEXT_POINTS: usize = 4096;

/// The seed of those points (fixed, so that the suggestion is the same each time it is asked).
pub const SCULPT_NEXT_SEED: u64 = 1;

/// The coverage panel's "Sculpt next": [`suggest_fill_pose`] with [`SCULPT_NEXT_POINTS`] points
/// drawn from [`SCULPT_NEXT_SEED`].
pub fn sculpt_next(space: &PoseSpace, steps: &[f64], sizes: &[f64]) -> Option<FillSuggestion> {
    suggest_fill_pose(space, steps, SCULPT_NEXT_POINTS, SCULPT_NEXT_SEED, sizes)
}

/// Proposes the pose whose sculpt most lowers the box's mean squared distance to the nearest
/// sculpted pose (module docs), estimated on `points` Monte Carlo points of the box drawn from
/// `seed`; the candidates are those points and the box's corners, snapped to multiples of `steps`
/// (in DOF units, as [`super::suggest_next_pose`] snaps). `None` when no candidate lowers it (no
/// points, or every candidate is a sculpted pose already).
pub fn suggest_fill_pose(
    space: &PoseSpace,
    steps: &[f64],
    points: usize,
    seed: u64,
    sizes: &[f64],
) -> Option<FillSuggestion> {
    let d = space.dim();
    if points == 0 || d == 0 {
        return None;
    }
    let mut rng = SplitMix64::new(seed);
    let box_points: Vec<f64> = (0..points * d).map(|_| rng.uniform()).collect();
    let nearest: Vec<f64> = box_points
        .chunks_exact(d)
        .map(|x| {
            (0..space.num_samples())
                .map(|i| squared_distance(x, space.normalized_sample(i)))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let importance = importance(space, &box_points, sizes);
    let before = nearest.iter().sum::<f64>() / nearest.len() as f64;
    let gains = Gains {
        box_points: &box_points,
        nearest: &nearest,
        importance: &importance,
    };
    let corners = (0..1usize << d.min(8)).map(|m| (0..d).map(|c| ((m >> c) & 1) as f64).collect());
    let candidates: Vec<Vec<f64>> = box_points
        .chunks_exact(d)
        .map(<[f64]>::to_vec)
        .chain(corners)
        .map(|candidate| snap(space, &candidate, steps))
        .collect();
    let mut best: Option<(f64, &[f64])> = None;
    for block in candidates.chunks(LANES) {
        for (gain, c) in gains.of(block).into_iter().zip(block) {
            if gain > best.map_or(0.0, |b| b.0) {
                best = Some((gain, c));
            }
        }
    }
    let (gain, normalized) = best.map(|(g, c)| (g, c.to_vec()))?;
    let after = (before - gain / nearest.len() as f64).max(0.0);
    Some(FillSuggestion {
        pose: space.denormalize(&normalized),
        normalized,
        rms_distance_before: before.sqrt(),
        rms_distance_after: after.sqrt(),
    })
}

/// Candidates whose gains are summed side by side (see [`Gains`]).
const LANES: usize = 8;

/// The gain of a candidate `c`: `sum over x of importance(x) * max(0, nearest(x) - |x - c|²)` over
/// the box points in their order. [`LANES`] candidates are summed side by side in one pass over the
/// points, each in its own accumulator, so that the sums (a chain of dependent additions per
/// candidate) overlap and vectorise across candidates while each keeps the plain loop's order and
/// bits: only its terms' order matters, and a zero term adds nothing.
struct Gains<'a> {
    /// The box points one after another (`nearest.len()` of them, of equal dimension).
    box_points: &'a [f64],
    nearest: &'a [f64],
    importance: &'a [f64],
}

impl Gains<'_> {
    /// The gains of up to [`LANES`] candidates, in their order.
    fn of(&self, candidates: &[Vec<f64>]) -> Vec<f64> {
        let d = self.box_points.len() / self.nearest.len().max(1);
        // Coordinate `k` of every lane's candidate; lanes past the last candidate repeat it.
        let mut by_axis = vec![[0.0; LANES]; d];
        for (k, lanes) in by_axis.iter_mut().enumerate() {
            for (b, lane) in lanes.iter_mut().enumerate() {
                let c = candidates.get(b).or(candidates.last());
                *lane = c.and_then(|c| c.get(k)).copied().unwrap_or(0.0);
            }
        }
        let mut gains = [0.0; LANES];
        let points = self.box_points.chunks_exact(d.max(1));
        for ((x, &n), &i) in points.zip(self.nearest).zip(self.importance) {
            let mut dist = [0.0; LANES];
            for (&xk, ck) in x.iter().zip(&by_axis) {
                for (dist, &c) in dist.iter_mut().zip(ck) {
                    *dist += (xk - c) * (xk - c);
                }
            }
            for (gain, &dist) in gains.iter_mut().zip(&dist) {
                *gain += if dist < n { i * (n - dist) } else { 0.0 };
            }
        }
        gains[..candidates.len().min(LANES)].to_vec()
    }
}

/// How much each box point matters: with `sizes` (one per sample: how large its corrective is), the
/// interpolated size there plus a tenth of the largest (so that empty regions still count); without,
/// 1 everywhere. `points` holds the box points one after another, `space.dim()` coordinates each.
fn importance(space: &PoseSpace, points: &[f64], sizes: &[f64]) -> Vec<f64> {
    let d = space.dim().max(1);
    let largest = sizes
        .iter()
        .copied()
        .filter(|s| s.is_finite())
        .fold(0.0, f64::max);
    if sizes.len() != space.num_samples() || largest <= 0.0 {
        return vec![1.0; points.len() / d];
    }
    let mut locator = super::Locator::default();
    points
        .chunks_exact(d)
        .map(|x| {
            let w = space.evaluate_normalized(x, &mut locator).weights;
            let size: f64 = w
                .entries()
                .iter()
                .map(|&(i, w)| {
                    w * sizes
                        .get(i)
                        .copied()
                        .filter(|s| s.is_finite())
                        .unwrap_or(0.0)
                })
                .sum();
            (size + 0.1 * largest) / largest
        })
        .collect()
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// `u` (normalised) snapped to the nearest multiple of `steps[c]` (DOF units) inside each DOF's
/// range, back in normalised units; a missing, zero or non-finite step leaves the coordinate.
fn snap(space: &PoseSpace, u: &[f64], steps: &[f64]) -> Vec<f64> {
    let ranges = space.ranges();
    u.iter()
        .enumerate()
        .map(|(c, &x)| {
            let Some(&(lo, hi)) = ranges.get(c) else {
                return x;
            };
            let step = steps.get(c).copied().unwrap_or(0.0);
            let width = hi - lo;
            if !(step.is_finite() && step > 0.0 && width > 0.0) {
                return x;
            }
            let value = lo + x * width;
            let mut snapped = (value / step).round() * step;
            if snapped > hi {
                snapped -= step;
            }
            if snapped < lo {
                snapped += step;
            }
            if !(lo..=hi).contains(&snapped) {
                return x;
            }
            (snapped - lo) / width
        })
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::BuildOptions;

    fn space(samples: &[[f64; 2]]) -> PoseSpace {
        let options = BuildOptions {
            ranges: Some(vec![(0.0, 100.0), (0.0, 100.0)]),
            ..BuildOptions::default()
        };
        PoseSpace::build(samples, &options).unwrap()
    }

    #[test]
    fn the_suggestion_fills_the_largest_empty_region_not_a_corner() {
        // Three corners sculpted: the empty region is around the fourth, but the best single pose
        // sits inside the box, between it and the centre, not on the corner itself.
        let s = space(&[[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]]);
        let next = suggest_fill_pose(&s, &[5.0, 5.0], 4096, 7, &[]).unwrap();
        assert!(
            next.pose[0] > 50.0 && next.pose[1] > 50.0,
            "{:?}",
            next.pose
        );
        assert!(
            next.pose[0] < 100.0 && next.pose[1] < 100.0,
            "{:?}",
            next.pose
        );
        assert!(next.rms_distance_after < next.rms_distance_before);
        for v in &next.pose {
            assert_eq!(v % 5.0, 0.0, "snapped to 5: {v}");
        }
    }

    #[test]
    fn sculpting_the_suggestion_lowers_the_distance_it_said() {
        let mut samples = vec![[0.0, 0.0], [100.0, 0.0], [0.0, 100.0], [100.0, 100.0]];
        let mut last = f64::INFINITY;
        for _ in 0..6 {
            let s = space(&samples);
            let next = suggest_fill_pose(&s, &[], 2048, 11, &[]).unwrap();
            assert!(next.rms_distance_before < last + 1e-12, "never goes up");
            assert!(next.rms_distance_after < next.rms_distance_before);
            last = next.rms_distance_after;
            samples.push([next.pose[0], next.pose[1]]);
            // The estimate on the same points is exact: rebuilding and asking again starts there.
            let again = suggest_fill_pose(&space(&samples), &[], 2048, 11, &[]).unwrap();
            assert!((again.rms_distance_before - last).abs() < 1e-12);
        }
    }

    /// The search as first written: every candidate against every box point, in plain loops.
    fn plain_fill_pose(
        space: &PoseSpace,
        steps: &[f64],
        points: usize,
        seed: u64,
        sizes: &[f64],
    ) -> Option<FillSuggestion> {
        let d = space.dim();
        let mut rng = SplitMix64::new(seed);
        let box_points: Vec<Vec<f64>> = (0..points)
            .map(|_| (0..d).map(|_| rng.uniform()).collect())
            .collect();
        let nearest: Vec<f64> = box_points
            .iter()
            .map(|x| {
                (0..space.num_samples())
                    .map(|i| squared_distance(x, space.normalized_sample(i)))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        if nearest.is_empty() {
            return None;
        }
        let importance = importance(space, &box_points.concat(), sizes);
        let before = nearest.iter().sum::<f64>() / nearest.len() as f64;
        let corners =
            (0..1usize << d.min(8)).map(|m| (0..d).map(|c| ((m >> c) & 1) as f64).collect());
        let mut best: Option<(f64, Vec<f64>)> = None;
        for candidate in box_points.iter().cloned().chain(corners) {
            let c = snap(space, &candidate, steps);
            let gain: f64 = box_points
                .iter()
                .zip(&nearest)
                .zip(&importance)
                .map(|((x, &n), &i)| i * (n - squared_distance(x, &c)).max(0.0))
                .sum();
            if gain > best.as_ref().map_or(0.0, |b| b.0) {
                best = Some((gain, c));
            }
        }
        let (gain, normalized) = best?;
        let after = (before - gain / nearest.len() as f64).max(0.0);
        Some(FillSuggestion {
            pose: space.denormalize(&normalized),
            normalized,
            rms_distance_before: before.sqrt(),
            rms_distance_after: after.sqrt(),
        })
    }

    #[test]
    fn the_search_has_the_bits_of_the_plain_loops() {
        let mut rng = SplitMix64::new(5);
        for d in 1..=6 {
            for n in [1, 2, d + 1, 3 * d + 4] {
                let samples: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..d).map(|_| 100.0 * rng.uniform()).collect())
                    .collect();
                let options = BuildOptions {
                    ranges: Some(vec![(0.0, 100.0); d]),
                    ..BuildOptions::default()
                };
                let Ok(space) = PoseSpace::build(&samples, &options) else {
                    continue;
                };
                let sizes: Vec<f64> = (0..space.num_samples()).map(|i| i as f64).collect();
                for (steps, sizes) in [(vec![], vec![]), (vec![5.0; d], sizes)] {
                    let seed = rng.next_u64();
                    let fast = suggest_fill_pose(&space, &steps, 300, seed, &sizes);
                    let plain = plain_fill_pose(&space, &steps, 300, seed, &sizes);
                    let bits = |f: &Option<FillSuggestion>| {
                        f.as_ref().map(|f| {
                            let mut all = f.normalized.clone();
                            all.extend(&f.pose);
                            all.extend([f.rms_distance_before, f.rms_distance_after]);
                            all.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                        })
                    };
                    assert_eq!(bits(&fast), bits(&plain), "d = {d}, n = {n}");
                    assert!(fast.is_some(), "d = {d}, n = {n}: some pose gains");
                }
            }
        }
    }

    #[test]
    fn no_points_no_suggestion() {
        let s = space(&[[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]]);
        assert_eq!(suggest_fill_pose(&s, &[5.0, 5.0], 0, 1, &[]), None);
    }
}
