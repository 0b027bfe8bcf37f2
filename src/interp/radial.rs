//! The `Radial` extrapolation: where the straight path from the rest pose to a pose outside leaves
//! the hull.
//!
//! The answer is defined as the hull facet whose hyperplane the path crosses first (the smallest
//! crossing parameter `t`, the lowest facet index on a tie), as a scan of every facet finds it. The
//! search visits only the facets with `t` within `SLACK` of the best found so far, starting from a
//! facet near the exit (the nearest hull point's): those are the facets visible from the point
//! `r + (t + SLACK)(z - r)`, and the facets visible from a point outside a convex polytope form a
//! connected patch across ridges, so the search reaches the scan's facet; the scan stays the fallback
//! when the patch is larger than the search's fixed buffer.

use super::complex::Complex;
use super::delaunay::NONE;
use super::locate::{Landing, MAX_DIM};

/// How far past the best crossing so far a facet's crossing may lie and still be searched: far above
/// the rounding of `t` (a few ulps of 1), far below the gap to facets the path does not exit through.
const SLACK: f64 = 1e-9;

/// Facets the search may visit before it gives up for the scan.
const VISITS: usize = 256;

impl Complex {
    /// For `z` outside the hull and `r` strictly inside: the landing where the segment from `r` to `z`
    /// leaves the hull. `near` is a hull facet near the exit (where the search starts).
    pub fn radial_exit(&self, r: &[f64], z: &[f64], near: u32) -> Option<Landing> {
        let k = self.dim;
        let (t, facet) = self.exit_facet(r, z, near)?;
        let t = t.clamp(0.0, 1.0);
        let mut x = [0.0; MAX_DIM];
        for c in 0..k {
            x[c] = r[c] + t * (z[c] - r[c]);
        }
        let distance = (0..k).map(|c| (z[c] - x[c]).powi(2)).sum::<f64>().sqrt();
        let f = self.boundary_walk(&x[..k], facet);
        let mut bary = [0.0; MAX_DIM + 1];
        self.project_onto_facet(f as usize, &x[..k], &mut bary);
        Some(self.landing_on_facet(f, bary, distance))
    }

    /// Where the path from `r` towards `z` crosses the hyperplane of facet `f`, as a multiple of
    /// `z - r`; `None` if it runs parallel to it or away from it.
    #[inline]
    fn crossing(&self, f: usize, r: &[f64], z: &[f64]) -> Option<f64> {
        let k = self.dim;
        let n = &self.hull.normals[f * k..(f + 1) * k];
        let along: f64 = (0..k).map(|c| n[c] * (z[c] - r[c])).sum();
        if along <= 0.0 {
            return None;
        }
        Some((self.hull.offsets[f] - (0..k).map(|c| n[c] * r[c]).sum::<f64>()) / along)
    }

    /// The facet the path leaves through and its crossing: the scan's answer, found by a search of
    /// the facets near the exit.
    pub(super) fn exit_facet(&self, r: &[f64], z: &[f64], near: u32) -> Option<(f64, u32)> {
        let facets = self.hull.facets.len();
        if (near as usize) >= facets {
            return self.exit_facet_scan(r, z);
        }
        let w = self.dim + 1;
        let mut visited = [NONE; VISITS];
        let mut crossings = [f64::INFINITY; VISITS];
        visited[0] = near;
        crossings[0] = self.crossing(near as usize, r, z).unwrap_or(f64::INFINITY);
        let mut best = (crossings[0], near);
        let mut seen = 1;
        let mut next = 0;
        // A queue over `visited`: each facet within the slack of the best crossing so far has its
        // ridge neighbours looked at once.
        while next < seen {
            let (f, t) = (visited[next] as usize, crossings[next]);
            next += 1;
            if t > best.0 + SLACK {
                continue;
            }
            for j in 0..w {
                let g = self.hull.ridge_neighbors[f * w + j];
                if g == NONE || visited[..seen].contains(&g) {
                    continue;
                }
                let Some(tg) = self.crossing(g as usize, r, z) else {
                    continue;
                };
                if tg > best.0 + SLACK {
                    continue;
                }
                if seen == VISITS {
                    return self.exit_facet_scan(r, z);
                }
                visited[seen] = g;
                crossings[seen] = tg;
                seen += 1;
                if tg < best.0 || (tg == best.0 && g < best.1) {
                    best = (tg, g);
                }
            }
        }
        if !best.0.is_finite() {
            // No facet near the start is crossed (the start was far from the exit): look at all.
            return self.exit_facet_scan(r, z);
        }
        Some(best)
    }

    /// The exit facet by a scan of every hull facet: the definition the search reproduces.
    pub(super) fn exit_facet_scan(&self, r: &[f64], z: &[f64]) -> Option<(f64, u32)> {
        let mut best = (f64::INFINITY, NONE);
        for f in 0..self.hull.facets.len() {
            let Some(t) = self.crossing(f, r, z) else {
                continue;
            };
            if t < best.0 {
                best = (t, f as u32);
            }
        }
        if best.1 == NONE || !best.0.is_finite() {
            return None;
        }
        Some(best)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::super::{BuildOptions, Extrapolation, PoseSpace, SplitMix64};

    #[test]
    fn the_search_finds_the_scans_exit_facet_on_random_regions() {
        for d in 2..=6 {
            for (set, n) in [(0u64, 3 * d), (1, 30), (2, 90)] {
                let mut rng = SplitMix64::new(1000 * d as u64 + set);
                let mut samples: Vec<Vec<f64>> = vec![vec![0.5; d]];
                samples.extend((1..n).map(|_| (0..d).map(|_| rng.uniform()).collect::<Vec<f64>>()));
                let options = BuildOptions {
                    ranges: Some(vec![(0.0, 1.0); d]),
                    extrapolation: Extrapolation::Radial,
                    rest: Some(0),
                };
                let Ok(space) = PoseSpace::build(&samples, &options) else {
                    continue; // the rest pose fell on the hull of a small set
                };
                let complex = space.complex().unwrap();
                let k = complex.dim;
                let r = complex.vertex(0).to_vec();
                let facets = complex.hull.facets.len() as u32;
                let mut searched = 0;
                for q in 0..300 {
                    let z: Vec<f64> = (0..k).map(|_| rng.uniform() * 3.0 - 1.0).collect();
                    let scan = complex.exit_facet_scan(&r, &z);
                    // From the facet the clamp lands on, and from an arbitrary one.
                    let mut hint = super::super::Locator::default();
                    let landing = complex.locate(&z, &mut hint);
                    let Some((near, _)) = landing.outside else {
                        continue;
                    };
                    for start in [near, (q * 7919) % facets] {
                        assert_eq!(
                            complex.exit_facet(&r, &z, start),
                            scan,
                            "d {d} n {n} query {q} from facet {start}"
                        );
                    }
                    searched += 1;
                }
                assert!(searched > 50, "d {d} n {n}: {searched} queries outside");
            }
        }
    }
}
