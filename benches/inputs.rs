//! Benchmark inputs shared bit for bit with `benches/scipy_reference.py` (see `benches/splitmix.py`).

/// SplitMix64 as `benches/splitmix.py` specifies it: the library's own generator.
pub use posespace::interp::SplitMix64;

/// The build set `(d, n)`: `n` points of `d` uniform coordinates, one `Vec` per point.
pub fn build_set(d: usize, n: usize) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new((1000 * d + n) as u64);
    (0..n)
        .map(|_| (0..d).map(|_| rng.uniform()).collect())
        .collect()
}

/// `m` queries inside the hull of the build set `(d, n)`: random convex combinations of `d + 1` points,
/// flattened row-major.
pub fn query_batch(points: &[Vec<f64>], m: usize) -> Vec<f64> {
    let n = points.len();
    let d = points[0].len();
    let mut rng = SplitMix64::new((7_000_000 + 1000 * d + n) as u64);
    let mut out = Vec::with_capacity(m * d);
    for _ in 0..m {
        let idx: Vec<usize> = (0..=d)
            .map(|_| (rng.next_u64() % n as u64) as usize)
            .collect();
        let w: Vec<f64> = (0..=d).map(|_| rng.uniform() + 1e-3).collect();
        let s = w.iter().fold(0.0, |acc, x| acc + x);
        for c in 0..d {
            let mut x = 0.0;
            for j in 0..=d {
                x += (w[j] / s) * points[idx[j]][c];
            }
            out.push(x);
        }
    }
    out
}
