//! The nearest point of a convex hull, by Wolfe's minimum-norm-point method.
//!
//! Used for poses outside the hull of the samples (the `Clamp` extrapolation): the nearest hull point is
//! unique and depends continuously on the pose, so its weights do too. Wolfe's method works on the hull
//! vertices directly and finishes in a few iterations of `O(vertices × dim)`.

/// Most points a support set can hold: one more than the largest dimension.
const MAX_SUPPORT: usize = 9;

/// Nearest point to `z` of the convex hull of `vertices` (each `z.len()` coordinates, row-major), written
/// into `out`.
#[cfg(test)]
pub(crate) fn nearest_point_of_hull(vertices: &[f64], z: &[f64], out: &mut [f64]) {
    match z.len() {
        1 => nearest_point_of_hull_k::<1>(vertices, z, out),
        2 => nearest_point_of_hull_k::<2>(vertices, z, out),
        3 => nearest_point_of_hull_k::<3>(vertices, z, out),
        4 => nearest_point_of_hull_k::<4>(vertices, z, out),
        5 => nearest_point_of_hull_k::<5>(vertices, z, out),
        6 => nearest_point_of_hull_k::<6>(vertices, z, out),
        7 => nearest_point_of_hull_k::<7>(vertices, z, out),
        _ => nearest_point_of_hull_k::<8>(vertices, z, out),
    }
}

/// [`nearest_point_of_hull`] for a dimension `K = z.len()` known at compile time (the same arithmetic,
/// with the loops over coordinates unrolled).
pub(crate) fn nearest_point_of_hull_k<const K: usize>(
    vertices: &[f64],
    z: &[f64],
    out: &mut [f64],
) {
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
}
