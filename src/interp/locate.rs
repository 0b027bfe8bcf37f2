//! Point location in the complex: a visibility walk inside, the nearest hull point outside.

use super::complex::Complex;
use super::delaunay::NONE;
use super::nearest::nearest_point_of_hull_k;

/// Largest working dimension.
pub(crate) const MAX_DIM: usize = 8;

/// Barycentric coordinates above `-INSIDE_TOLERANCE` count as inside (and are clamped to zero).
const INSIDE_TOLERANCE: f64 = 1e-12;

/// Remembers where the last query landed, so that a pose dragged smoothly costs a short walk.
///
/// Keep one per stream of related queries (a slider drag, an animation); a fresh one starts from a
/// precomputed grid of start simplices.
#[derive(Clone, Copy, Debug)]
pub struct Locator {
    pub(crate) simplex: u32,
    pub(crate) facet: u32,
    /// In a batch, how the last answer is used (`None` for a drag).
    pub(crate) batch: Option<BatchStart>,
    /// For [`BatchStart::Unrelated`]: a running score of how often the last simplex held the next
    /// query, to skip that check when the queries come in no useful order.
    pub(crate) repeat_score: i32,
    /// For [`BatchStart::Check`]: queries since the last simplex last held the next one. Past 8 the
    /// check is made only every 32nd query (random batches rarely repeat a simplex, and a missed
    /// check costs a barycentric solve); a hit resets it. Either way the landing is the same.
    pub(crate) check_misses: u32,
}

/// How a batch query uses the previous query's simplex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum BatchStart {
    /// Check whether it holds the query, else start from the grid (batches in the caller's order).
    Check,
    /// Walk from it (batches sorted along the Morton curve).
    Walk,
    /// Unrelated queries (the coverage estimate's random points): check it while that keeps paying
    /// off, else start from the grid; outside the hull, start the search for the nearest hull point
    /// from the last query's facet.
    Unrelated,
}

impl Default for Locator {
    fn default() -> Self {
        Self {
            simplex: NONE,
            facet: NONE,
            batch: None,
            repeat_score: 0,
            check_misses: 0,
        }
    }
}

impl Locator {
    /// A locator for a batch: one that walks from the last answer if `sorted`, else only checks it.
    pub(crate) fn for_batch(sorted: bool) -> Self {
        Self {
            batch: Some(if sorted {
                BatchStart::Walk
            } else {
                BatchStart::Check
            }),
            ..Self::default()
        }
    }

    /// For a batch: whether the next query walks from the last answer or only checks it.
    #[inline]
    pub(crate) fn walk_from_last(&mut self, walk: bool) {
        self.batch = Some(if walk {
            BatchStart::Walk
        } else {
            BatchStart::Check
        });
    }

    /// A locator for unrelated queries that need not match fresh ones bit for bit (the coverage
    /// estimate).
    pub(crate) fn for_unrelated() -> Self {
        Self {
            batch: Some(BatchStart::Unrelated),
            ..Self::default()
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
    /// Whether `bary` is certainly a partition of unity ([`clamp_normalize`] said so), so that the
    /// plain path need not check it again; false only on degenerate input, where it checks.
    pub partition: bool,
}

impl Complex {
    /// Locates `z`: the simplex holding it, or the nearest point of the hull.
    pub fn locate(&self, z: &[f64], hint: &mut Locator) -> Landing {
        match self.dim {
            1 => self.locate_k::<1>(z, hint),
            2 => self.locate_k::<2>(z, hint),
            3 => self.locate_k::<3>(z, hint),
            4 => self.locate_k::<4>(z, hint),
            5 => self.locate_k::<5>(z, hint),
            6 => self.locate_k::<6>(z, hint),
            7 => self.locate_k::<7>(z, hint),
            _ => self.locate_k::<8>(z, hint),
        }
    }

    pub(crate) fn locate_k<const K: usize>(&self, z: &[f64], hint: &mut Locator) -> Landing {
        let valid = (hint.simplex as usize) < self.len_k::<K>();
        let start = match hint.batch {
            None if valid => hint.simplex,
            None => self.grid.start_k::<K>(z),
            Some(BatchStart::Unrelated) => {
                // Try the last simplex while that keeps paying off (sorted queries, an animation);
                // every 32nd query tries it anyway, so a change of order is noticed.
                let try_last = hint.repeat_score > -8 || hint.repeat_score % 32 == 0;
                if valid
                    && try_last
                    && let Some((bary, partition)) = self.holds_k::<K>(hint.simplex, z)
                {
                    hint.repeat_score = (hint.repeat_score + 4).min(64);
                    return Landing {
                        simplex: hint.simplex,
                        bary,
                        outside: None,
                        partition,
                    };
                }
                hint.repeat_score = (hint.repeat_score - 1).max(-1024);
                self.grid.start_k::<K>(z)
            }
            Some(how) => return self.locate_batch_k::<K>(z, hint, how),
        };
        let landing = self.walk_landing_k::<K>(z, start, hint.facet);
        hint.simplex = landing.simplex;
        if let Some((f, _)) = landing.outside {
            hint.facet = f;
        }
        landing
    }

    /// Where a walk from `start` lands: the simplex it ends in, or, when it leaves the hull, the
    /// nearest hull point, searched from hull facet `facet` if that is one, else from the exit.
    #[inline(always)]
    fn walk_landing_k<const K: usize>(&self, z: &[f64], start: u32, facet: u32) -> Landing {
        match self.walk_k::<K>(z, start) {
            Walk::Inside(s, bary, partition) => Landing {
                simplex: s,
                bary,
                outside: None,
                partition,
            },
            Walk::Exit(exit) => {
                let first = if (facet as usize) < self.hull.facets.len() {
                    facet
                } else {
                    exit
                };
                self.clamp_to_hull_k::<K>(z, first, exit)
            }
        }
    }

    /// A batch query: the simplex reached from the last answer when it is certified to be the only one
    /// holding `z` (its smallest barycentric coordinate above [`Complex::unique`]'s bound), so that a
    /// fresh query lands there too; otherwise (near a face, outside the hull) exactly what a fresh
    /// query finds. Either way the landing is bit for bit a fresh query's.
    fn locate_batch_k<const K: usize>(
        &self,
        z: &[f64],
        hint: &mut Locator,
        how: BatchStart,
    ) -> Landing {
        let last = hint.simplex;
        if (last as usize) < self.len_k::<K>() {
            let found = match how {
                BatchStart::Walk => match self.walk_k::<K>(z, last) {
                    Walk::Inside(s, bary, partition) => Some((s, bary, partition)),
                    Walk::Exit(_) => None,
                },
                BatchStart::Unrelated => None,
                BatchStart::Check => {
                    let misses = hint.check_misses;
                    hint.check_misses = misses.wrapping_add(1);
                    if misses >= 8 && !misses.is_multiple_of(32) {
                        None
                    } else {
                        let held = self.holds_k::<K>(last, z);
                        if held.is_some() {
                            hint.check_misses = 0;
                        }
                        held.map(|(bary, partition)| (last, bary, partition))
                    }
                }
            };
            if let Some((s, bary, partition)) = found {
                let low = bary[..=K].iter().copied().fold(f64::INFINITY, f64::min);
                if low > self.unique[s as usize] {
                    hint.simplex = s;
                    return Landing {
                        simplex: s,
                        bary,
                        outside: None,
                        partition,
                    };
                }
            }
        }
        // A fresh query's location (what `locate_k` does with a default locator), inline.
        let landing = self.walk_landing_k::<K>(z, self.grid.start_k::<K>(z), NONE);
        hint.simplex = landing.simplex;
        landing
    }

    /// Whether simplex `s` holds `z` (every barycentric coordinate at least `-INSIDE_TOLERANCE`):
    /// then its coordinates, clamped and normalised, and whether they are certainly a partition
    /// ([`clamp_normalize`]). The test on the last simplex that unrelated and batch queries make.
    #[inline(always)]
    fn holds_k<const K: usize>(&self, s: u32, z: &[f64]) -> Option<([f64; MAX_DIM + 1], bool)> {
        let mut bary = self.barycentric_k::<K>(s as usize, z);
        if !bary[..=K].iter().all(|&b| b >= -INSIDE_TOLERANCE) {
            return None;
        }
        let partition = clamp_normalize(&mut bary[..=K]);
        Some((bary, partition))
    }

    /// [`Self::len`] for a working dimension `K` known at compile time: a division by a constant
    /// (`len` divides by the runtime `dim + 1`), for the walk's bounds.
    #[inline(always)]
    fn len_k<const K: usize>(&self) -> usize {
        self.simplices.len() / (K + 1)
    }

    /// Barycentric coordinates of `z` in simplex `s`, for a working dimension `K` known at compile time.
    /// Always inlined: returned through memory, its coordinates were stored one by one and read back
    /// two at a time, which stalled the load (a sixth of the walk's time in a drag).
    #[inline(always)]
    fn barycentric_k<const K: usize>(&self, s: usize, z: &[f64]) -> [f64; MAX_DIM + 1] {
        let stride = K + K * K;
        let block = &self.affine_block(s)[..stride];
        let (origin, inv) = block.split_at(K);
        let mut d = [0.0f64; K];
        for c in 0..K {
            d[c] = z[c] - origin[c];
        }
        let mut out = [0.0f64; MAX_DIM + 1];
        let mut rest = 1.0;
        for (j, row) in inv.chunks_exact(K).enumerate() {
            let mut acc = 0.0;
            for c in 0..K {
                acc += row[c] * d[c];
            }
            out[j + 1] = acc;
            rest -= acc;
        }
        out[0] = rest;
        out
    }

    /// A visibility walk towards `z` from simplex `start`.
    #[inline(always)]
    pub(crate) fn walk_k<const K: usize>(&self, z: &[f64], start: u32) -> Walk {
        let mut s = start as usize;
        let max_steps = 64 + 4 * self.len_k::<K>();
        let mut previous = NONE;
        for _ in 0..max_steps {
            let bary = self.barycentric_k::<K>(s, z);
            // Inside (the usual last step, and a drag's only one): no neighbour need be looked at.
            if bary[..=K].iter().all(|&b| b >= -INSIDE_TOLERANCE) {
                let mut bary = bary;
                let partition = clamp_normalize(&mut bary[..=K]);
                return Walk::Inside(s as u32, bary, partition);
            }
            let mut low = (0usize, f64::INFINITY);
            for (i, &b) in bary[..=K].iter().enumerate() {
                // Never step straight back: on degenerate input that could ping-pong forever.
                if b < low.1 {
                    let n = self.neighbor(s, i);
                    if n == NONE || n != previous {
                        low = (i, b);
                    }
                }
            }
            // Every coordinate but the one back towards the last simplex is inside: stuck on
            // degenerate input, so scan.
            if low.1 >= -INSIDE_TOLERANCE {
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
            let partition = clamp_normalize(&mut bary[..w]);
            return Walk::Inside(best.1 as u32, bary, partition);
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

    /// [`Self::project_onto_facet`] for a working dimension `K` known at compile time (the same
    /// arithmetic).
    #[inline]
    fn project_onto_facet_k<const K: usize>(
        &self,
        f: usize,
        x: &[f64],
        bary: &mut [f64; MAX_DIM + 1],
    ) {
        let w = K + 1;
        let (s, slot) = self.hull_facet(f);
        let b = self.barycentric_k::<K>(s, x);
        let along = b[slot];
        let c = &self.hull.projection[f * w..(f + 1) * w];
        for j in 0..w {
            bary[j] = if j == slot { 0.0 } else { b[j] - along * c[j] };
        }
    }

    /// The nearest hull point of `z` (outside), as a landing on a hull facet. `first` is where to start
    /// looking, `exit` the facet the walk left through.
    fn clamp_to_hull_k<const K: usize>(&self, z: &[f64], first: u32, exit: u32) -> Landing {
        let k = K;
        let mut bary = [0.0; MAX_DIM + 1];
        // Fast path: the orthogonal projection onto a facet that `z` is beyond, landing inside it, is the
        // nearest hull point (the facet's normal is the normal cone there). Look for one near where the
        // last query landed, then near where the walk left the hull.
        let w = k + 1;
        for (pass, from) in [first, exit].into_iter().enumerate() {
            if pass == 1 && from == first {
                break; // the same search again would fail the same way
            }
            let mut f = from;
            // The descent is deterministic: back at a facet it already left, it would go round the
            // same cycle without landing, so it stops there (the outcome the full budget of steps gives,
            // sooner: far outside, most descents cycle within five steps and the search falls to
            // Wolfe's method anyway).
            let mut seen = [NONE; 2 * MAX_DIM + 2];
            for step in 0..(2 * k + 2) {
                if seen[..step].contains(&f) {
                    break;
                }
                seen[step] = f;
                let n = &self.hull.normals[f as usize * k..(f as usize + 1) * k];
                let h: f64 =
                    (0..k).map(|c| n[c] * z[c]).sum::<f64>() - self.hull.offsets[f as usize];
                self.project_onto_facet_k::<K>(f as usize, z, &mut bary);
                let (_, slot) = self.hull_facet(f as usize);
                let mut low = (usize::MAX, -INSIDE_TOLERANCE);
                for j in 0..w {
                    if j != slot && bary[j] < low.1 {
                        low = (j, bary[j]);
                    }
                }
                if low.0 == usize::MAX {
                    if h > 0.0 {
                        return self.landing_on_facet(f, bary, h);
                    }
                    break;
                }
                let g = self.hull.ridge_neighbors[f as usize * w + low.0];
                if g == NONE {
                    break;
                }
                f = g;
            }
        }
        let mut x = [0.0; MAX_DIM];
        nearest_point_of_hull_k::<K>(&self.hull.sample_points, z, &mut x[..k]);
        let distance = (0..k).map(|c| (x[c] - z[c]).powi(2)).sum::<f64>().sqrt();
        let f = self.boundary_walk_k::<K>(&x[..k], exit);
        self.project_onto_facet_k::<K>(f as usize, &x[..k], &mut bary);
        self.landing_on_facet(f, bary, distance)
    }

    pub(super) fn landing_on_facet(
        &self,
        f: u32,
        mut bary: [f64; MAX_DIM + 1],
        distance: f64,
    ) -> Landing {
        let (s, _) = self.hull_facet(f as usize);
        let partition = clamp_normalize(&mut bary[..=self.dim]);
        Landing {
            simplex: s as u32,
            bary,
            outside: Some((f, distance)),
            partition,
        }
    }

    /// Walks over hull facets (across their ridges) to the facet that holds the boundary point `x`.
    pub(super) fn boundary_walk(&self, x: &[f64], start: u32) -> u32 {
        match self.dim {
            1 => self.boundary_walk_k::<1>(x, start),
            2 => self.boundary_walk_k::<2>(x, start),
            3 => self.boundary_walk_k::<3>(x, start),
            4 => self.boundary_walk_k::<4>(x, start),
            5 => self.boundary_walk_k::<5>(x, start),
            6 => self.boundary_walk_k::<6>(x, start),
            7 => self.boundary_walk_k::<7>(x, start),
            _ => self.boundary_walk_k::<8>(x, start),
        }
    }

    /// [`Self::boundary_walk`] for a working dimension `K` known at compile time (the same arithmetic).
    fn boundary_walk_k<const K: usize>(&self, x: &[f64], start: u32) -> u32 {
        let w = K + 1;
        let mut bary = [0.0; MAX_DIM + 1];
        let mut f = start;
        let mut previous = NONE;
        for _ in 0..(64 + 4 * self.hull.facets.len()) {
            self.project_onto_facet_k::<K>(f as usize, x, &mut bary);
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
        let k = K;
        let mut best = (f64::NEG_INFINITY, start);
        for g in 0..self.hull.facets.len() {
            let n = &self.hull.normals[g * k..(g + 1) * k];
            let h = ((0..k).map(|c| n[c] * x[c]).sum::<f64>() - self.hull.offsets[g]).abs();
            self.project_onto_facet_k::<K>(g, x, &mut bary);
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

/// How a walk ended.
pub(crate) enum Walk {
    /// In a simplex, with its clamped coordinates and [`Landing::partition`].
    Inside(u32, [f64; MAX_DIM + 1], bool),
    Exit(u32),
}

/// Sets rounding-level coordinates (and tiny negative ones) to zero and rescales to sum 1, so that a
/// pose on a face of its simplex turns on only that face's samples.
///
/// Returns whether the coordinates are then certainly a partition of unity as
/// [`Blend::plain_entries`](super::blend::Blend::plain_entries) checks it: true when their sum was
/// finite and positive. Every kept coordinate is then at least 1e-14 and at most the sum (a sum of
/// non-negative terms rounds to no less than any of them), so each quotient is at most 1, and the
/// quotients sum to 1 within a few roundings, far inside the check's 1e-9; a sum of exactly 1 is
/// not divided, and its terms sum to exactly 1 again in the same order.
fn clamp_normalize(bary: &mut [f64]) -> bool {
    let mut total = 0.0;
    for b in bary.iter_mut() {
        if *b < 1e-14 {
            *b = 0.0;
        }
        total += *b;
    }
    // Dividing by exactly 1 changes no bit: skipped (most coordinates already sum to 1 exactly).
    if total > 0.0 && total != 1.0 {
        bary.iter_mut().for_each(|b| *b /= total);
    }
    total > 0.0 && total.is_finite()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::clamp_normalize;
    use crate::interp::blend::passes_partition_check;
    use crate::interp::random::SplitMix64;

    #[test]
    fn a_partition_by_clamp_normalize_passes_the_plain_check() {
        let mut rng = SplitMix64::new(5);
        let mut claimed = 0;
        for case in 0..200_000 {
            let n = 2 + case % 8;
            // Coordinates from rounding level to far above 1, both signs, the clamp's threshold,
            // exact zeros and ones, and now and then an infinity or a NaN.
            let mut bary: Vec<f64> = (0..n)
                .map(|_| {
                    let r = rng.uniform();
                    match (rng.next_u64() % 16) as u8 {
                        0 => 0.0,
                        1 => 1.0,
                        2 => 1e-14 * (1.0 + r),
                        3 => -1e-13 * r,
                        4 => 10f64.powf(20.0 * r - 10.0),
                        5 if case % 97 == 0 => f64::INFINITY,
                        6 if case % 89 == 0 => f64::NAN,
                        _ => r,
                    }
                })
                .collect();
            if clamp_normalize(&mut bary) {
                claimed += 1;
                assert!(passes_partition_check(&bary), "{bary:?}");
            }
        }
        assert!(claimed > 150_000, "{claimed}");
    }
}
