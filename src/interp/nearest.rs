//! The nearest point of a convex hull, by Wolfe's minimum-norm-point method.
//!
//! Used for poses outside the hull of the samples (the `Clamp` extrapolation): the nearest hull point is
//! unique and depends continuously on the pose, so its weights do too. Wolfe's method works on the hull
//! vertices directly and finishes in a few iterations of `O(vertices × dim)`.

/// Nearest point to `z` of the convex hull of `vertices` (each `z.len()` coordinates, row-major). Returns
/// the point, written into `out`.
pub(crate) fn nearest_point_of_hull(vertices: &[f64], z: &[f64], out: &mut [f64]) {
    let k = z.len();
    let n = vertices.len() / k;
    let p = |i: usize, c: usize| vertices[i * k + c] - z[c];
    let norm2 = |i: usize| (0..k).map(|c| p(i, c) * p(i, c)).sum::<f64>();
    let mut scale = 0.0f64;
    let mut first = 0;
    let mut best = f64::INFINITY;
    for i in 0..n {
        let d = norm2(i);
        scale = scale.max(d);
        if d < best {
            best = d;
            first = i;
        }
    }
    let tolerance = 1e-14 * scale.max(f64::MIN_POSITIVE);
    let mut support: Vec<usize> = vec![first];
    let mut lambda: Vec<f64> = vec![1.0];
    let mut x: Vec<f64> = (0..k).map(|c| p(first, c)).collect();
    for _ in 0..(20 * (k + 1) + 50) {
        let xx: f64 = x.iter().map(|v| v * v).sum();
        if xx <= tolerance {
            break;
        }
        let (mut j, mut lowest) = (usize::MAX, f64::INFINITY);
        for i in 0..n {
            let dot: f64 = (0..k).map(|c| x[c] * p(i, c)).sum();
            if dot < lowest {
                lowest = dot;
                j = i;
            }
        }
        if j == usize::MAX || xx - lowest <= tolerance || support.contains(&j) || support.len() > k
        {
            break;
        }
        support.push(j);
        lambda.push(0.0);
        // Minor cycle: move towards the affine minimiser of the support until it lies inside its hull.
        loop {
            let Some(mu) = affine_minimizer(&support, &p, k) else {
                support.pop();
                lambda.pop();
                break;
            };
            if mu.iter().all(|&m| m > 1e-15) {
                lambda = mu;
                break;
            }
            let mut theta = 1.0f64;
            for (l, m) in lambda.iter().zip(&mu) {
                if *m <= 1e-15 && l - m > 0.0 {
                    theta = theta.min(l / (l - m));
                }
            }
            for (l, m) in lambda.iter_mut().zip(&mu) {
                *l += theta * (m - *l);
            }
            let mut i = 0;
            while i < support.len() {
                if lambda[i] <= 1e-15 {
                    support.remove(i);
                    lambda.remove(i);
                } else {
                    i += 1;
                }
            }
            if support.is_empty() {
                support.push(j);
                lambda.push(1.0);
            }
            let total: f64 = lambda.iter().sum();
            lambda.iter_mut().for_each(|l| *l /= total);
            if support.len() == 1 {
                break;
            }
        }
        for c in 0..k {
            x[c] = support
                .iter()
                .zip(&lambda)
                .map(|(&i, &l)| l * p(i, c))
                .sum();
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
) -> Option<Vec<f64>> {
    let m = support.len();
    if m == 1 {
        return Some(vec![1.0]);
    }
    // y = P0 + sum_i a_i (P_i - P0); normal equations G a = -D^T P0.
    let base = support[0];
    let d: Vec<Vec<f64>> = support[1..]
        .iter()
        .map(|&i| (0..k).map(|c| p(i, c) - p(base, c)).collect())
        .collect();
    let r = m - 1;
    let mut g = vec![0.0; r * (r + 1)];
    for a in 0..r {
        for b in 0..r {
            g[a * (r + 1) + b] = d[a].iter().zip(&d[b]).map(|(x, y)| x * y).sum();
        }
        g[a * (r + 1) + r] = -(0..k).map(|c| d[a][c] * p(base, c)).sum::<f64>();
    }
    let diag_scale = (0..r).map(|a| g[a * (r + 1) + a]).fold(0.0f64, f64::max);
    for col in 0..r {
        let mut piv = col;
        for row in col + 1..r {
            if g[row * (r + 1) + col].abs() > g[piv * (r + 1) + col].abs() {
                piv = row;
            }
        }
        if g[piv * (r + 1) + col].abs() <= 1e-13 * diag_scale {
            return None;
        }
        if piv != col {
            for c in 0..=r {
                g.swap(col * (r + 1) + c, piv * (r + 1) + c);
            }
        }
        let pv = g[col * (r + 1) + col];
        for row in 0..r {
            if row != col {
                let f = g[row * (r + 1) + col] / pv;
                for c in col..=r {
                    g[row * (r + 1) + c] -= f * g[col * (r + 1) + c];
                }
            }
        }
    }
    let a: Vec<f64> = (0..r)
        .map(|i| g[i * (r + 1) + r] / g[i * (r + 1) + i])
        .collect();
    let mut mu = Vec::with_capacity(m);
    mu.push(1.0 - a.iter().sum::<f64>());
    mu.extend(a);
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
