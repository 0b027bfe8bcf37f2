//! The affine subspace spanned by the samples, for pose sets that are flat or too few.
//!
//! When every pose has, say, shoulder twist 0, or there are fewer than `d + 1` poses, the samples span
//! only a `k`-dimensional affine subspace of the normalised pose space. The triangulation is built in
//! that subspace and each query is projected orthogonally onto it (which, by Pythagoras, keeps the
//! nearest hull point nearest). Axes on which all samples agree are dropped exactly, without rounding;
//! any remaining dependency is removed with an orthonormal basis from an eigen-decomposition.

/// Orthogonal projection from the normalised pose space (`dim` axes) to the working space (`rank` axes).
#[derive(Clone, Debug)]
pub(crate) struct AffineFrame {
    dim: usize,
    rank: usize,
    origin: Vec<f64>,
    projection: Projection,
}

#[derive(Clone, Debug)]
enum Projection {
    /// Keep these axes as they are.
    Axes(Vec<usize>),
    /// `rank` orthonormal rows of `dim` values.
    Basis(Vec<f64>),
}

impl AffineFrame {
    /// The frame of `points` (`dim` coordinates each); directions along which the points extend less than
    /// `tolerance` count as flat.
    pub fn fit(points: &[f64], dim: usize, tolerance: f64) -> Self {
        let n = points.len() / dim;
        let moving: Vec<usize> = (0..dim)
            .filter(|&c| {
                let (lo, hi) = (0..n).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
                    let v = points[i * dim + c];
                    (lo.min(v), hi.max(v))
                });
                hi - lo > tolerance
            })
            .collect();
        let mut origin: Vec<f64> = (0..dim)
            .map(|c| if n > 0 { points[c] } else { 0.0 })
            .collect();
        if moving.is_empty() {
            return Self {
                dim,
                rank: 0,
                origin,
                projection: Projection::Axes(Vec::new()),
            };
        }
        let m = moving.len();
        let mean: Vec<f64> = moving
            .iter()
            .map(|&c| (0..n).map(|i| points[i * dim + c]).sum::<f64>() / n as f64)
            .collect();
        let mut cov = vec![0.0; m * m];
        for i in 0..n {
            for a in 0..m {
                let da = points[i * dim + moving[a]] - mean[a];
                for b in 0..m {
                    cov[a * m + b] += da * (points[i * dim + moving[b]] - mean[b]);
                }
            }
        }
        let (values, vectors) = jacobi_eigen(cov, m);
        // Extent of the samples along each eigenvector.
        let extent: Vec<f64> = (0..m)
            .map(|e| {
                (0..n)
                    .map(|i| {
                        (0..m)
                            .map(|a| (points[i * dim + moving[a]] - mean[a]) * vectors[a * m + e])
                            .sum::<f64>()
                            .abs()
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let significant: Vec<usize> = (0..m)
            .filter(|&e| extent[e] > tolerance && values[e] > 0.0)
            .collect();
        if significant.len() == m {
            for &c in &moving {
                origin[c] = 0.0;
            }
            return Self {
                dim,
                rank: m,
                origin,
                projection: Projection::Axes(moving),
            };
        }
        for (a, &c) in moving.iter().enumerate() {
            origin[c] = mean[a];
        }
        let mut basis = vec![0.0; significant.len() * dim];
        for (r, &e) in significant.iter().enumerate() {
            for (a, &c) in moving.iter().enumerate() {
                basis[r * dim + c] = vectors[a * m + e];
            }
        }
        Self {
            dim,
            rank: significant.len(),
            origin,
            projection: Projection::Basis(basis),
        }
    }

    /// Number of working axes `k`.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Whether working coordinates are the normalised ones themselves (a full-rank space: every axis
    /// kept, no rotation), so that [`Self::working`] returns its point unchanged.
    pub fn is_identity(&self) -> bool {
        matches!(&self.projection, Projection::Axes(axes) if axes.len() == self.dim)
    }

    /// Whether the working space keeps the normalised axes (no rotation).
    #[cfg(test)]
    pub fn is_axis_aligned(&self) -> bool {
        matches!(self.projection, Projection::Axes(_))
    }

    /// The origin `o` of the working frame (normalised coordinates, `dim` values).
    pub fn origin(&self) -> &[f64] {
        &self.origin
    }

    /// The `rank` orthonormal rows `b_r` of the working frame: working coordinate `r` of a normalised
    /// point `u` is `b_r · (u - o)`.
    pub fn basis_rows(&self) -> Vec<Vec<f64>> {
        match &self.projection {
            Projection::Axes(axes) => axes
                .iter()
                .map(|&a| {
                    (0..self.dim)
                        .map(|c| if c == a { 1.0 } else { 0.0 })
                        .collect()
                })
                .collect(),
            Projection::Basis(basis) => basis.chunks(self.dim).map(<[f64]>::to_vec).collect(),
        }
    }

    /// Working coordinates of the normalised point `u`, written to `z[..rank]`; returns the squared
    /// distance from `u` to the subspace.
    pub fn project(&self, u: &[f64], z: &mut [f64]) -> f64 {
        match &self.projection {
            // Every axis kept (the axes are increasing, so all of them is the identity: a full-rank
            // space, the common case): a copy, and no distance.
            Projection::Axes(axes) if axes.len() == self.dim => {
                z[..self.dim].copy_from_slice(&u[..self.dim]);
                0.0
            }
            Projection::Axes(axes) => {
                let mut off = 0.0;
                let mut next = 0;
                for c in 0..self.dim {
                    if next < axes.len() && axes[next] == c {
                        z[next] = u[c];
                        next += 1;
                    } else {
                        off += (u[c] - self.origin[c]).powi(2);
                    }
                }
                off
            }
            Projection::Basis(basis) => {
                let mut total = 0.0;
                for c in 0..self.dim {
                    total += (u[c] - self.origin[c]).powi(2);
                }
                let mut inside = 0.0;
                for r in 0..self.rank {
                    let row = &basis[r * self.dim..(r + 1) * self.dim];
                    let v: f64 = (0..self.dim)
                        .map(|c| row[c] * (u[c] - self.origin[c]))
                        .sum();
                    z[r] = v;
                    inside += v * v;
                }
                (total - inside).max(0.0)
            }
        }
    }

    /// [`Self::project`] for a query: the working coordinates of `u` (`z` holds them, `rank` long)
    /// and the squared distance from `u` to the subspace, except that a full-rank space (the
    /// common case) returns `u` itself, without a copy.
    #[inline]
    pub fn working<'a>(&self, u: &'a [f64], z: &'a mut [f64]) -> (&'a [f64], f64) {
        if self.is_identity() && u.len() == self.dim {
            return (u, 0.0);
        }
        let off = self.project(u, z);
        (&z[..self.rank.min(z.len())], off)
    }

    /// The normalised point with working coordinates `z`.
    pub fn unproject(&self, z: &[f64]) -> Vec<f64> {
        let mut u = self.origin.clone();
        match &self.projection {
            Projection::Axes(axes) => {
                for (r, &c) in axes.iter().enumerate() {
                    u[c] = z[r];
                }
            }
            Projection::Basis(basis) => {
                for r in 0..self.rank {
                    for c in 0..self.dim {
                        u[c] += basis[r * self.dim + c] * z[r];
                    }
                }
            }
        }
        u
    }
}

/// Eigen-decomposition of a symmetric `m × m` matrix by cyclic Jacobi rotations. Returns the eigenvalues
/// and the eigenvectors as the columns of a row-major matrix.
fn jacobi_eigen(mut a: Vec<f64>, m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; m * m];
    for i in 0..m {
        v[i * m + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..m)
            .flat_map(|i| (0..m).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * m + j].powi(2))
            .sum();
        let diag: f64 = (0..m).map(|i| a[i * m + i].powi(2)).sum();
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..m {
            for q in p + 1..m {
                let apq = a[p * m + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * m + q] - a[p * m + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..m {
                    let akp = a[k * m + p];
                    let akq = a[k * m + q];
                    a[k * m + p] = c * akp - s * akq;
                    a[k * m + q] = s * akp + c * akq;
                }
                for k in 0..m {
                    let apk = a[p * m + k];
                    let aqk = a[q * m + k];
                    a[p * m + k] = c * apk - s * aqk;
                    a[q * m + k] = s * apk + c * aqk;
                }
                for k in 0..m {
                    let vkp = v[k * m + p];
                    let vkq = v[k * m + q];
                    v[k * m + p] = c * vkp - s * vkq;
                    v[k * m + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..m).map(|i| a[i * m + i]).collect(), v)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn constant_axes_are_dropped_exactly() {
        // Three poses with the middle DOF fixed at 0.25.
        let pts = [0.0, 0.25, 0.0, 1.0, 0.25, 0.0, 0.0, 0.25, 1.0];
        let f = AffineFrame::fit(&pts, 3, 1e-9);
        assert_eq!(f.rank(), 2);
        assert!(f.is_axis_aligned());
        let mut z = [0.0; 2];
        let off = f.project(&[0.3, 0.75, 0.6], &mut z);
        assert_eq!(z, [0.3, 0.6]);
        assert!((off - 0.25).abs() < 1e-15);
        assert_eq!(f.unproject(&z), vec![0.3, 0.25, 0.6]);
    }

    #[test]
    fn a_diagonal_segment_gets_rank_one_and_projects_orthogonally() {
        let pts = [0.0, 0.0, 1.0, 1.0, 0.5, 0.5];
        let f = AffineFrame::fit(&pts, 2, 1e-9);
        assert_eq!(f.rank(), 1);
        let mut z = [0.0];
        let off = f.project(&[1.0, 0.0], &mut z);
        assert!((off - 0.5).abs() < 1e-12, "distance^2 to the diagonal");
        let back = f.unproject(&z);
        assert!((back[0] - 0.5).abs() < 1e-12 && (back[1] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_single_point_has_rank_zero() {
        let f = AffineFrame::fit(&[0.2, 0.4], 2, 1e-9);
        assert_eq!(f.rank(), 0);
        let mut z = [0.0; 0];
        assert!((f.project(&[0.2, 0.5], &mut z) - 0.01).abs() < 1e-15);
    }
}
