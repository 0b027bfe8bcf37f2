//! Simplex quality: slivers (nearly flat simplices) make weights change fast across a small move of the
//! pose, which a rigger sees as popping. Measured in normalised space.

use super::PoseSpace;

/// A poorly shaped simplex.
#[derive(Clone, Debug, PartialEq)]
pub struct Sliver {
    /// Index of the simplex.
    pub simplex: usize,
    /// Its quality in `(0, 1]` (see [`simplex_quality`]).
    pub quality: f64,
    /// Its vertices (samples, or virtual centroids past `num_samples()`).
    pub vertices: Vec<usize>,
}

/// The volume of simplex `s` relative to a regular simplex with the same longest edge: 1 for a regular
/// simplex, near 0 for a sliver. Scale-free; 1 for a segment.
pub fn simplex_quality(space: &PoseSpace, s: usize) -> f64 {
    let vertices = space.simplex(s).vertices;
    let k = vertices.len() - 1;
    if k <= 1 {
        return 1.0;
    }
    let points: Vec<Vec<f64>> = vertices.iter().map(|&v| space.vertex_working(v)).collect();
    let mut longest = 0.0f64;
    for i in 0..=k {
        for j in i + 1..=k {
            let d: f64 = points[i]
                .iter()
                .zip(&points[j])
                .map(|(a, b)| (a - b).powi(2))
                .sum();
            longest = longest.max(d.sqrt());
        }
    }
    if longest == 0.0 {
        return 0.0;
    }
    // Volume by Gram-Schmidt: the product of the edge vectors' residual lengths, over k!.
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(k);
    let mut product = 1.0;
    for p in &points[1..] {
        let mut r: Vec<f64> = p.iter().zip(&points[0]).map(|(a, b)| a - b).collect();
        for b in &basis {
            let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
            r.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
        }
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        product *= norm;
        if norm > 0.0 {
            basis.push(r.iter().map(|x| x / norm).collect());
        }
    }
    let factorial: f64 = (1..=k).map(|i| i as f64).product();
    let volume = product / factorial;
    // A regular k-simplex of edge a has volume a^k / k! * sqrt((k + 1) / 2^k).
    let regular =
        longest.powi(k as i32) / factorial * ((k + 1) as f64 / 2f64.powi(k as i32)).sqrt();
    (volume / regular).clamp(0.0, 1.0)
}

/// The simplices whose quality is below `threshold`, worst first.
///
/// The pieces of a co-spherical cell split at its centroid are left out: their shape comes from the
/// symmetric split, not from where the rigger put the poses, so no pose edit would fix them.
pub fn slivers(space: &PoseSpace, threshold: f64) -> Vec<Sliver> {
    let samples = space.num_samples();
    let mut out: Vec<Sliver> = (0..space.num_simplices())
        .filter(|&s| space.simplex(s).vertices.iter().all(|&v| v < samples))
        .map(|s| (s, simplex_quality(space, s)))
        .filter(|&(_, q)| q < threshold)
        .map(|(simplex, quality)| Sliver {
            simplex,
            quality,
            vertices: space.simplex(simplex).vertices,
        })
        .collect();
    out.sort_by(|a, b| a.quality.total_cmp(&b.quality));
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::BuildOptions;

    #[test]
    fn a_regular_triangle_is_one_and_a_flat_one_is_near_zero() {
        let h = 3f64.sqrt() / 2.0;
        let unit = BuildOptions {
            ranges: Some(vec![(0.0, 1.0); 2]),
            ..BuildOptions::default()
        };
        let regular =
            PoseSpace::build(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![0.5, h]], &unit).unwrap();
        assert!((simplex_quality(&regular, 0) - 1.0).abs() < 1e-12);
        let flat =
            PoseSpace::build(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![0.5, 0.01]], &unit).unwrap();
        let q = simplex_quality(&flat, 0);
        assert!(q > 0.0 && q < 0.02, "{q}");
        assert_eq!(slivers(&flat, 0.1).len(), 1);
        assert!(slivers(&regular, 0.1).is_empty());
    }

    #[test]
    fn the_pieces_of_a_split_cospherical_cell_are_not_listed() {
        let square = [
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 1.0],
            vec![0.0, 1.0],
        ];
        let space = PoseSpace::build(&square, &BuildOptions::default()).unwrap();
        assert!(
            space.num_simplices() >= 4,
            "the square is split at its centroid"
        );
        // Every simplex is below a threshold above 1, yet none is reported: all hold the centroid.
        assert!(slivers(&space, 1.5).is_empty());
        let triangle = PoseSpace::build(&square[..3], &BuildOptions::default()).unwrap();
        assert_eq!(slivers(&triangle, 1.5).len(), 1);
    }
}
