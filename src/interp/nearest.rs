//! The nearest point of a convex hull, by Wolfe's minimum-norm-point method.
//!
//! Used for poses outside the hull of the samples (the `Clamp` extrapolation): the nearest hull point is
//! unique and depends continuously on the pose, so its weights do too. Wolfe's method works on the hull
//! vertices directly and finishes in a few iterations of `O(vertices × dim)`. Those iterations' scans
//! over every vertex are most of its time: [`HullPoints`] keeps the vertices axis by axis as well, so a
//! scan runs over a block of vertices at once (one vector lane per vertex, each with the same
//! operations in the same order as one at a time, so the same bits).

/// Most points a support set can hold: one more than the largest dimension.
const MAX_SUPPORT: usize = 9;

/// Vertices per block of a scan: their running sums stay in registers (four SSE2 registers of two).
const LANES: usize = 8;

/// The points of a hull, row by row (one point's `dim` coordinates together, for the support set's
/// small solves) and axis by axis in blocks of [`LANES`] points (one block's coordinates on one axis
/// together, for the scans; the last block padded with zeros).
#[derive(Clone, Debug, Default)]
pub(crate) struct HullPoints {
    dim: usize,
    rows: Vec<f64>,
    /// Axis `c` of block `b` at `b * dim + c`: a block's axes together, so that a scan reads each
    /// block as one slice of known length (one bounds check per block, not one per axis).
    axes: Vec<[f64; LANES]>,
}

impl HullPoints {
    /// The points of `rows` (`dim` coordinates each, row-major).
    pub fn new(rows: Vec<f64>, dim: usize) -> Self {
        let dim_or_1 = dim.max(1);
        let n = rows.len() / dim_or_1;
        let blocks = n.div_ceil(LANES);
        let mut axes = vec![[0.0; LANES]; blocks * dim];
        for (i, row) in rows.chunks_exact(dim_or_1).enumerate() {
            for (c, &x) in row.iter().enumerate() {
                axes[(i / LANES) * dim + c][i % LANES] = x;
            }
        }
        Self { dim, rows, axes }
    }

    /// How many points.
    pub fn len(&self) -> usize {
        self.rows.len() / self.dim.max(1)
    }

    /// For every point `v_i` in order, `sum_c a(c, v_i[c] - z[c])` accumulated over `c` from 0 up
    /// (the sum starts at 0), handed to `each` a [`Block`] at a time: each axis of a block is one
    /// vector, with the same operations in the same order for every point as one at a time would do.
    #[inline(always)]
    fn scan<const K: usize>(
        &self,
        z: &[f64],
        a: impl Fn(usize, f64) -> f64,
        mut each: impl FnMut(&Block),
    ) {
        let n = self.len();
        let blocks = n.div_ceil(LANES);
        let Some(z) = z.first_chunk::<K>() else {
            return; // never: `z` has the hull's dimension
        };
        for (block, columns) in self.axes.chunks_exact(K).enumerate().take(blocks) {
            let Some(columns) = columns.first_chunk::<K>() else {
                continue; // never: the chunks are `K` long
            };
            let mut values = [0.0f64; LANES];
            for c in 0..K {
                let column = &columns[c];
                let zc = z[c];
                for (sum, &v) in values.iter_mut().zip(column) {
                    *sum += a(c, v - zc);
                }
            }
            let start = block * LANES;
            each(&Block {
                start,
                len: LANES.min(n - start),
                values,
            });
        }
    }
}

/// The values of a scan for up to [`LANES`] consecutive points.
struct Block {
    /// The first point's index.
    start: usize,
    /// How many of `values` belong to points (the rest is padding).
    len: usize,
    values: [f64; LANES],
}

impl Block {
    /// The points' `(index, value)`, in order.
    #[inline(always)]
    fn each(&self, mut f: impl FnMut(usize, f64)) {
        if self.len == LANES {
            // A full block: a loop of known length, unrolled.
            for (l, &value) in self.values.iter().enumerate() {
                f(self.start + l, value);
            }
        } else {
            let tail = self.values;
            for (l, &value) in tail[..self.len].iter().enumerate() {
                f(self.start + l, value);
            }
        }
    }

    /// Whether some point's value is below `bound` (NaN never is): a comparison per lane, folded
    /// without a branch, so that a scan for a minimum looks at each point only in the few blocks
    /// that hold a new one.
    #[inline(always)]
    fn has_below(&self, bound: f64) -> bool {
        let values = self.values;
        let mut below = false;
        if self.len == LANES {
            for v in values {
                below |= v < bound;
            }
        } else {
            for &v in &values[..self.len.min(LANES)] {
                below |= v < bound;
            }
        }
        below
    }

    /// The largest of the points' values (NaN ignored), or `floor` if it is larger.
    #[inline(always)]
    fn max_with(&self, floor: f64) -> f64 {
        let mut m = floor;
        self.each(|_, v| {
            if v > m {
                m = v;
            }
        });
        m
    }
}

/// Nearest point to `z` of the convex hull of `vertices` (each `z.len()` coordinates, row-major), written
/// into `out`.
#[cfg(test)]
pub(crate) fn nearest_point_of_hull(vertices: &[f64], z: &[f64], out: &mut [f64]) {
    let points = HullPoints::new(vertices.to_vec(), z.len());
    match z.len() {
        1 => nearest_point_of_hull_k::<1>(&points, z, out),
        2 => nearest_point_of_hull_k::<2>(&points, z, out),
        3 => nearest_point_of_hull_k::<3>(&points, z, out),
        4 => nearest_point_of_hull_k::<4>(&points, z, out),
        5 => nearest_point_of_hull_k::<5>(&points, z, out),
        6 => nearest_point_of_hull_k::<6>(&points, z, out),
        7 => nearest_point_of_hull_k::<7>(&points, z, out),
        _ => nearest_point_of_hull_k::<8>(&points, z, out),
    }
}

/// [`nearest_point_of_hull`] for a dimension `K = z.len()` known at compile time (the same arithmetic,
/// with the loops over coordinates unrolled), compiled twice: for the x86-64 baseline, and with AVX2
/// (pulp's `x86-v3`) for CPUs that have it, chosen at run time. The scans then take four lanes per
/// instruction instead of two. Both compile the same operations in the same order (Rust fuses no
/// multiply into an add), so they give the same bits.
pub(crate) fn nearest_point_of_hull_k<const K: usize>(
    points: &HullPoints,
    z: &[f64],
    out: &mut [f64],
) {
    /// One call of Wolfe's method, for pulp to compile once per instruction set.
    struct Wolfe<'a, const K: usize> {
        points: &'a HullPoints,
        z: &'a [f64],
        out: &'a mut [f64],
    }
    impl<const K: usize> pulp::WithSimd for Wolfe<'_, K> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) {
            wolfe_k::<K>(self.points, self.z, self.out);
        }
    }
    pulp::Arch::new().dispatch(Wolfe::<K> { points, z, out });
}

/// Wolfe's minimum-norm-point method for a dimension `K` known at compile time: the body of
/// [`nearest_point_of_hull_k`], always inlined into its callers so that each is compiled for its
/// caller's instruction set.
#[inline(always)]
fn wolfe_k<const K: usize>(points: &HullPoints, z: &[f64], out: &mut [f64]) {
    let k = K;
    let vertices = &points.rows[..];
    let p = |i: usize, c: usize| vertices[i * k + c] - z[c];
    let mut scale = 0.0f64;
    let mut first = 0;
    let mut best = f64::INFINITY;
    points.scan::<K>(
        z,
        |_, d| d * d,
        #[inline(always)]
        |block| {
            // The largest is exact in any order; the first of the smallest is kept as before.
            scale = block.max_with(scale);
            if block.has_below(best) {
                block.each(|i, d| {
                    if d < best {
                        best = d;
                        first = i;
                    }
                });
            }
        },
    );
    let tolerance = 1e-14 * scale.max(f64::MIN_POSITIVE);
    let mut support = [0usize; MAX_SUPPORT];
    let mut lambda = [0.0f64; MAX_SUPPORT];
    let mut size = 1;
    support[0] = first;
    lambda[0] = 1.0;
    let mut x = [0.0f64; MAX_SUPPORT];
    for c in 0..k {
        x[c] = p(first, c);
    }
    for _ in 0..(20 * (k + 1) + 50) {
        let xx: f64 = x[..k].iter().map(|v| v * v).sum();
        if xx <= tolerance {
            break;
        }
        let (mut j, mut lowest) = (usize::MAX, f64::INFINITY);
        points.scan::<K>(
            z,
            |c, d| x[c] * d,
            #[inline(always)]
            |block| {
                if block.has_below(lowest) {
                    block.each(|i, dot| {
                        if dot < lowest {
                            lowest = dot;
                            j = i;
                        }
                    });
                }
            },
        );
        if j == usize::MAX || xx - lowest <= tolerance || support[..size].contains(&j) || size > k {
            break;
        }
        support[size] = j;
        lambda[size] = 0.0;
        size += 1;
        // Minor cycle: move towards the affine minimiser of the support until it lies inside its hull.
        loop {
            let Some(mu) = affine_minimizer(&support[..size], &p, k) else {
                size -= 1;
                break;
            };
            if mu[..size].iter().all(|&m| m > 1e-15) {
                lambda[..size].copy_from_slice(&mu[..size]);
                break;
            }
            let mut theta = 1.0f64;
            for i in 0..size {
                let (l, m) = (lambda[i], mu[i]);
                if m <= 1e-15 && l - m > 0.0 {
                    theta = theta.min(l / (l - m));
                }
            }
            for i in 0..size {
                lambda[i] += theta * (mu[i] - lambda[i]);
            }
            let mut kept = 0;
            for i in 0..size {
                if lambda[i] > 1e-15 {
                    support[kept] = support[i];
                    lambda[kept] = lambda[i];
                    kept += 1;
                }
            }
            size = kept;
            if size == 0 {
                support[0] = j;
                lambda[0] = 1.0;
                size = 1;
            }
            let total: f64 = lambda[..size].iter().sum();
            lambda[..size].iter_mut().for_each(|l| *l /= total);
            if size == 1 {
                break;
            }
        }
        for c in 0..k {
            x[c] = (0..size).map(|i| lambda[i] * p(support[i], c)).sum();
        }
    }
    for c in 0..k {
        out[c] = x[c] + z[c];
    }
}

/// Coefficients `mu` (summing to 1) of the point of the affine hull of the support nearest the origin.
#[inline(always)]
fn affine_minimizer(
    support: &[usize],
    p: &impl Fn(usize, usize) -> f64,
    k: usize,
) -> Option<[f64; MAX_SUPPORT]> {
    let m = support.len();
    let mut mu = [0.0f64; MAX_SUPPORT];
    if m == 1 {
        mu[0] = 1.0;
        return Some(mu);
    }
    // y = P0 + sum_i a_i (P_i - P0); normal equations G a = -D^T P0.
    let base = support[0];
    let r = m - 1;
    let mut d = [[0.0f64; MAX_SUPPORT]; MAX_SUPPORT];
    for (a, &i) in support[1..].iter().enumerate() {
        for c in 0..k {
            d[a][c] = p(i, c) - p(base, c);
        }
    }
    let mut g = [[0.0f64; MAX_SUPPORT + 1]; MAX_SUPPORT];
    for a in 0..r {
        for b in 0..r {
            g[a][b] = (0..k).map(|c| d[a][c] * d[b][c]).sum();
        }
        g[a][r] = -(0..k).map(|c| d[a][c] * p(base, c)).sum::<f64>();
    }
    let diag_scale = (0..r).map(|a| g[a][a]).fold(0.0f64, f64::max);
    for col in 0..r {
        let mut piv = col;
        for row in col + 1..r {
            if g[row][col].abs() > g[piv][col].abs() {
                piv = row;
            }
        }
        if g[piv][col].abs() <= 1e-13 * diag_scale {
            return None;
        }
        g.swap(col, piv);
        let pivot = g[col];
        for row in 0..r {
            if row != col {
                let f = g[row][col] / pivot[col];
                for c in col..=r {
                    g[row][c] -= f * pivot[c];
                }
            }
        }
    }
    let mut total = 0.0;
    for i in 0..r {
        let a = g[i][r] / g[i][i];
        mu[i + 1] = a;
        total += a;
    }
    mu[0] = 1.0 - total;
    Some(mu)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn nearest(vertices: &[f64], z: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; z.len()];
        nearest_point_of_hull(vertices, z, &mut out);
        out
    }

    #[test]
    fn square_nearest_points_on_edges_and_corners() {
        let sq = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(close(&nearest(&sq, &[0.5, -2.0]), &[0.5, 0.0]));
        assert!(close(&nearest(&sq, &[3.0, 3.0]), &[1.0, 1.0]));
        assert!(close(&nearest(&sq, &[-1.0, 0.25]), &[0.0, 0.25]));
        // Inside: the point itself.
        assert!(close(&nearest(&sq, &[0.3, 0.6]), &[0.3, 0.6]));
    }

    #[test]
    fn matches_brute_force_on_a_random_hull_in_four_dimensions() {
        let mut s = 3u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let k = 4;
        let verts: Vec<f64> = (0..30 * k).map(|_| rnd()).collect();
        for _ in 0..50 {
            let z: Vec<f64> = (0..k).map(|_| rnd() * 4.0 - 1.5).collect();
            let x = nearest(&verts, &z);
            let d_best: f64 = x
                .iter()
                .zip(&z)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            // No convex combination (sampled) is nearer, and no vertex is.
            for i in 0..30 {
                let d: f64 = (0..k)
                    .map(|c| (verts[i * k + c] - z[c]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(d >= d_best - 1e-12);
            }
            // Optimality: (z - x) . (v - x) <= 0 for every vertex v.
            for i in 0..30 {
                let dot: f64 = (0..k)
                    .map(|c| (z[c] - x[c]) * (verts[i * k + c] - x[c]))
                    .sum();
                assert!(dot <= 1e-10, "not optimal: {dot}");
            }
        }
    }

    /// The method as it was before the scans went axis by axis (one vertex at a time, row-major):
    /// the reference the blocked scans must match bit for bit.
    fn reference_nearest_k<const K: usize>(vertices: &[f64], z: &[f64], out: &mut [f64]) {
        let k = K;
        let n = vertices.len() / k;
        let p = |i: usize, c: usize| vertices[i * k + c] - z[c];
        let mut scale = 0.0f64;
        let mut first = 0;
        let mut best = f64::INFINITY;
        for i in 0..n {
            let d: f64 = (0..k).map(|c| p(i, c) * p(i, c)).sum();
            scale = scale.max(d);
            if d < best {
                best = d;
                first = i;
            }
        }
        let tolerance = 1e-14 * scale.max(f64::MIN_POSITIVE);
        let mut support = [0usize; MAX_SUPPORT];
        let mut lambda = [0.0f64; MAX_SUPPORT];
        let mut size = 1;
        support[0] = first;
        lambda[0] = 1.0;
        let mut x = [0.0f64; MAX_SUPPORT];
        for c in 0..k {
            x[c] = p(first, c);
        }
        for _ in 0..(20 * (k + 1) + 50) {
            let xx: f64 = x[..k].iter().map(|v| v * v).sum();
            if xx <= tolerance {
                break;
            }
            let (mut j, mut lowest) = (usize::MAX, f64::INFINITY);
            for i in 0..n {
                let row = &vertices[i * k..(i + 1) * k];
                let mut dot = 0.0;
                for c in 0..k {
                    dot += x[c] * (row[c] - z[c]);
                }
                if dot < lowest {
                    lowest = dot;
                    j = i;
                }
            }
            if j == usize::MAX
                || xx - lowest <= tolerance
                || support[..size].contains(&j)
                || size > k
            {
                break;
            }
            support[size] = j;
            lambda[size] = 0.0;
            size += 1;
            // Minor cycle: move towards the affine minimiser of the support until it lies inside its hull.
            loop {
                let Some(mu) = affine_minimizer(&support[..size], &p, k) else {
                    size -= 1;
                    break;
                };
                if mu[..size].iter().all(|&m| m > 1e-15) {
                    lambda[..size].copy_from_slice(&mu[..size]);
                    break;
                }
                let mut theta = 1.0f64;
                for i in 0..size {
                    let (l, m) = (lambda[i], mu[i]);
                    if m <= 1e-15 && l - m > 0.0 {
                        theta = theta.min(l / (l - m));
                    }
                }
                for i in 0..size {
                    lambda[i] += theta * (mu[i] - lambda[i]);
                }
                let mut kept = 0;
                for i in 0..size {
                    if lambda[i] > 1e-15 {
                        support[kept] = support[i];
                        lambda[kept] = lambda[i];
                        kept += 1;
                    }
                }
                size = kept;
                if size == 0 {
                    support[0] = j;
                    lambda[0] = 1.0;
                    size = 1;
                }
                let total: f64 = lambda[..size].iter().sum();
                lambda[..size].iter_mut().for_each(|l| *l /= total);
                if size == 1 {
                    break;
                }
            }
            for c in 0..k {
                x[c] = (0..size).map(|i| lambda[i] * p(support[i], c)).sum();
            }
        }
        for c in 0..k {
            out[c] = x[c] + z[c];
        }
    }

    fn reference_nearest(vertices: &[f64], z: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; z.len()];
        match z.len() {
            1 => reference_nearest_k::<1>(vertices, z, &mut out),
            2 => reference_nearest_k::<2>(vertices, z, &mut out),
            3 => reference_nearest_k::<3>(vertices, z, &mut out),
            4 => reference_nearest_k::<4>(vertices, z, &mut out),
            5 => reference_nearest_k::<5>(vertices, z, &mut out),
            6 => reference_nearest_k::<6>(vertices, z, &mut out),
            7 => reference_nearest_k::<7>(vertices, z, &mut out),
            _ => reference_nearest_k::<8>(vertices, z, &mut out),
        }
        out
    }

    /// `nearest_point_of_hull_k` runs the copy of Wolfe's method compiled for AVX2 where the CPU has
    /// it; `wolfe_k` called from here is the copy compiled for the x86-64 baseline. The two must
    /// give the same bits.
    fn both_compilations_k<const K: usize>(rng: &mut crate::interp::random::SplitMix64) -> usize {
        let mut compared = 0;
        for n in [1, 5, LANES, 3 * LANES + 1, 100] {
            let verts: Vec<f64> = (0..n * K).map(|_| rng.uniform()).collect();
            let points = HullPoints::new(verts, K);
            for q in 0..30 {
                let spread = [0.5, 2.0, 30.0][q % 3];
                let z: Vec<f64> = (0..K)
                    .map(|_| 0.5 + spread * (rng.uniform() - 0.5))
                    .collect();
                let mut dispatched = vec![0.0; K];
                let mut baseline = vec![0.0; K];
                nearest_point_of_hull_k::<K>(&points, &z, &mut dispatched);
                wolfe_k::<K>(&points, &z, &mut baseline);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&dispatched),
                    bits(&baseline),
                    "k = {K}, n = {n}, z = {z:?}"
                );
                compared += 1;
            }
        }
        compared
    }

    #[test]
    fn the_avx2_compilation_gives_the_baseline_bits() {
        let mut rng = crate::interp::random::SplitMix64::new(77);
        let compared = both_compilations_k::<1>(&mut rng)
            + both_compilations_k::<2>(&mut rng)
            + both_compilations_k::<3>(&mut rng)
            + both_compilations_k::<4>(&mut rng)
            + both_compilations_k::<5>(&mut rng)
            + both_compilations_k::<6>(&mut rng)
            + both_compilations_k::<7>(&mut rng)
            + both_compilations_k::<8>(&mut rng);
        assert_eq!(compared, 8 * 5 * 30);
    }

    #[test]
    fn the_blocked_scans_give_the_one_at_a_time_bits() {
        let mut rng = crate::interp::random::SplitMix64::new(41);
        let mut compared = 0;
        for k in 1..=8 {
            // Fewer points than a block, exactly one, several blocks with a ragged end, and the
            // corners of the unit cube (2^k of them, many at the same distance: ties).
            let corners: Vec<f64> = (0..1usize << k)
                .flat_map(|i| (0..k).map(move |c| ((i >> c) & 1) as f64))
                .collect();
            for n in [3, LANES, 4 * LANES + 3, 150, 0] {
                let verts: Vec<f64> = if n == 0 {
                    corners.clone()
                } else {
                    (0..n * k).map(|_| rng.uniform()).collect()
                };
                for q in 0..40 {
                    // Inside, just outside, and far outside the unit box; for the cube, on a grid
                    // of halves as well, where several vertices tie.
                    let spread = [0.5, 1.5, 40.0, 3.0][q % 4];
                    let z: Vec<f64> = (0..k)
                        .map(|_| {
                            let t = 0.5 + spread * (rng.uniform() - 0.5);
                            if q % 4 == 3 {
                                (2.0 * t).round() / 2.0
                            } else {
                                t
                            }
                        })
                        .collect();
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(&nearest(&verts, &z)),
                        bits(&reference_nearest(&verts, &z)),
                        "k = {k}, n = {n}, z = {z:?}"
                    );
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 8 * 5 * 40);
    }
}
