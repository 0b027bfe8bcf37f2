//! Radial basis function interpolation of the samples' weights: the pose-space deformation baseline of
//! Lewis, Cordner and Fong (SIGGRAPH 2000), kept as a comparison for simplicial interpolation, not as
//! the product.
//!
//! Each sample carries a one-hot weight vector (or any targets); the interpolant is
//! `f(u) = Σ_i c_i φ(|u - x_i|) + p(u)` in normalised coordinates, solved once per sample set so that
//! `f(x_i)` is sample `i`'s target. Unlike barycentric weights these can be negative or above 1 between
//! and beyond the samples: that overshoot is what the comparison shows.
//!
//! Conventions follow `scipy.interpolate.RBFInterpolator` with its defaults (no smoothing): the
//! Gaussian `φ(r) = exp(-(ε r)²)` with a constant polynomial term (degree 0), the thin-plate spline
//! `φ(r) = r² log r` with an affine term (degree 1). The polynomial lives in the samples' affine hull
//! (the working frame of [`PoseSpace`]), so flat sample sets stay solvable.

use super::pose_space::PoseSpace;
use thiserror::Error;

/// The radial kernel of an [`Rbf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RbfKernel {
    /// `exp(-(ε r)²)`, with a constant term; `epsilon` is the inverse width in normalised units.
    Gaussian {
        /// Shape parameter ε (> 0).
        epsilon: f64,
    },
    /// `r² log r`, with an affine term; scale-free.
    ThinPlate,
}

impl RbfKernel {
    /// A short name for legends.
    pub fn name(&self) -> &'static str {
        match self {
            RbfKernel::Gaussian { .. } => "Gaussian RBF",
            RbfKernel::ThinPlate => "thin-plate RBF",
        }
    }

    fn phi(&self, r: f64) -> f64 {
        match *self {
            RbfKernel::Gaussian { epsilon } => (-(epsilon * r).powi(2)).exp(),
            RbfKernel::ThinPlate => {
                if r > 0.0 {
                    r * r * r.ln()
                } else {
                    0.0
                }
            }
        }
    }

    /// Whether the polynomial term is affine (else constant).
    fn affine(&self) -> bool {
        matches!(self, RbfKernel::ThinPlate)
    }
}

/// Why an [`Rbf`] could not be built.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RbfError {
    /// The kernel's parameter is not usable.
    #[error("bad RBF kernel: {0}")]
    BadKernel(String),
    /// The targets do not give `outputs` values per sample.
    #[error(
        "expected {expected} target values ({samples} samples × {outputs} outputs), found {found}"
    )]
    TargetCount {
        /// Values expected.
        expected: usize,
        /// Number of samples.
        samples: usize,
        /// Outputs per sample.
        outputs: usize,
        /// Values given.
        found: usize,
    },
    /// The interpolation system is singular (numerically).
    #[error("the RBF system is singular")]
    Singular,
}

/// An RBF interpolant of per-sample values over a [`PoseSpace`]'s samples, in normalised coordinates.
#[derive(Clone, Debug)]
pub struct Rbf {
    kernel: RbfKernel,
    dim: usize,
    n: usize,
    outputs: usize,
    lower: Vec<f64>,
    width: Vec<f64>,
    centers: Vec<f64>,
    origin: Vec<f64>,
    basis: Vec<Vec<f64>>,
    /// `(n + terms) × outputs`, row-major: kernel coefficients, then polynomial coefficients.
    coefficients: Vec<f64>,
}

impl Rbf {
    /// Interpolates one-hot weights: output `i` is 1 at sample `i` and 0 at the others, so
    /// [`Rbf::weights`] is directly comparable with [`PoseSpace::weights`].
    pub fn build(space: &PoseSpace, kernel: RbfKernel) -> Result<Self, RbfError> {
        let n = space.num_samples();
        let mut targets = vec![0.0; n * n];
        for i in 0..n {
            targets[i * n + i] = 1.0;
        }
        Self::with_targets(space, kernel, &targets, n)
    }

    /// Interpolates arbitrary targets: `targets[i * outputs + j]` is output `j` at sample `i` (for
    /// instance the weight of shape `j`, summing samples that share a shape).
    pub fn with_targets(
        space: &PoseSpace,
        kernel: RbfKernel,
        targets: &[f64],
        outputs: usize,
    ) -> Result<Self, RbfError> {
        if let RbfKernel::Gaussian { epsilon } = kernel
            && !(epsilon.is_finite() && epsilon > 0.0)
        {
            return Err(RbfError::BadKernel(format!(
                "Gaussian epsilon {epsilon} must be positive"
            )));
        }
        let n = space.num_samples();
        if targets.len() != n * outputs {
            return Err(RbfError::TargetCount {
                expected: n * outputs,
                samples: n,
                outputs,
                found: targets.len(),
            });
        }
        let dim = space.dim();
        let (origin, basis) = if kernel.affine() {
            space.working_frame()
        } else {
            (vec![0.0; dim], Vec::new())
        };
        let (lower, width) = space.ranges().iter().map(|&(l, h)| (l, h - l)).unzip();
        let centers: Vec<f64> = (0..n)
            .flat_map(|i| space.normalized_sample(i).iter().copied())
            .collect();
        let mut rbf = Self {
            kernel,
            dim,
            n,
            outputs,
            lower,
            width,
            centers,
            origin,
            basis,
            coefficients: Vec::new(),
        };
        rbf.solve(targets)?;
        Ok(rbf)
    }

    fn terms(&self) -> usize {
        1 + self.basis.len()
    }

    /// The polynomial terms at `u`: 1, then the working coordinates.
    fn polynomial(&self, u: &[f64], out: &mut [f64]) {
        out[0] = 1.0;
        for (r, row) in self.basis.iter().enumerate() {
            out[r + 1] = row
                .iter()
                .zip(u.iter().zip(&self.origin))
                .map(|(b, (x, o))| b * (x - o))
                .sum();
        }
    }

    fn center(&self, i: usize) -> &[f64] {
        &self.centers[i * self.dim..(i + 1) * self.dim]
    }

    fn solve(&mut self, targets: &[f64]) -> Result<(), RbfError> {
        let (n, t, m) = (self.n, self.terms(), self.outputs);
        let size = n + t;
        let mut a = vec![0.0; size * size];
        let mut p = vec![0.0; t];
        for i in 0..n {
            for j in 0..n {
                a[i * size + j] = self.kernel.phi(distance(self.center(i), self.center(j)));
            }
            let c = self.center(i).to_vec();
            self.polynomial(&c, &mut p);
            for (q, &v) in p.iter().enumerate() {
                a[i * size + n + q] = v;
                a[(n + q) * size + i] = v;
            }
        }
        let mut rhs = vec![0.0; size * m];
        rhs[..n * m].copy_from_slice(targets);
        solve_in_place(&mut a, size, &mut rhs, m)?;
        self.coefficients = rhs;
        Ok(())
    }

    /// Number of outputs (samples, for [`Rbf::build`]).
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// The kernel.
    pub fn kernel(&self) -> RbfKernel {
        self.kernel
    }

    /// The interpolated values at `pose` (DOF units); dense, unbounded. A pose of the wrong length or
    /// with a non-finite value gives zeros.
    pub fn weights(&self, pose: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs];
        if pose.len() == self.dim && pose.iter().all(|v| v.is_finite()) {
            let u: Vec<f64> = pose
                .iter()
                .zip(self.lower.iter().zip(&self.width))
                .map(|(v, (l, w))| (v - l) / w)
                .collect();
            self.weights_normalized_into(&u, &mut out);
        }
        out
    }

    /// The interpolated values at normalised coordinates `u` (`dim` values).
    pub fn weights_normalized(&self, u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs];
        self.weights_normalized_into(u, &mut out);
        out
    }

    /// [`Rbf::weights_normalized`] into `out` (`outputs()` values), without allocating per call beyond
    /// the polynomial terms.
    pub fn weights_normalized_into(&self, u: &[f64], out: &mut [f64]) {
        let m = self.outputs;
        out.iter_mut().for_each(|o| *o = 0.0);
        if u.len() != self.dim || out.len() != m {
            return;
        }
        for i in 0..self.n {
            let phi = self.kernel.phi(distance(u, self.center(i)));
            if phi == 0.0 {
                continue;
            }
            let row = &self.coefficients[i * m..(i + 1) * m];
            for (o, c) in out.iter_mut().zip(row) {
                *o += phi * c;
            }
        }
        let mut p = [0.0; super::MAX_DOFS + 1];
        let t = self.terms();
        self.polynomial(u, &mut p[..t]);
        for (q, &v) in p[..t].iter().enumerate() {
            let row = &self.coefficients[(self.n + q) * m..(self.n + q + 1) * m];
            for (o, c) in out.iter_mut().zip(row) {
                *o += v * c;
            }
        }
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Solves `A X = B` for `X` (written over `b`, `size × m`), Gaussian elimination with partial pivoting.
fn solve_in_place(a: &mut [f64], size: usize, b: &mut [f64], m: usize) -> Result<(), RbfError> {
    let scale = a
        .iter()
        .fold(0.0f64, |s, v| s.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for col in 0..size {
        let pivot = (col..size)
            .max_by(|&i, &j| a[i * size + col].abs().total_cmp(&a[j * size + col].abs()))
            .unwrap_or(col);
        if a[pivot * size + col].abs() <= 1e-13 * scale {
            return Err(RbfError::Singular);
        }
        if pivot != col {
            for c in 0..size {
                a.swap(col * size + c, pivot * size + c);
            }
            for c in 0..m {
                b.swap(col * m + c, pivot * m + c);
            }
        }
        let d = a[col * size + col];
        for row in col + 1..size {
            let f = a[row * size + col] / d;
            if f == 0.0 {
                continue;
            }
            for c in col..size {
                a[row * size + c] -= f * a[col * size + c];
            }
            for c in 0..m {
                b[row * m + c] -= f * b[col * m + c];
            }
        }
    }
    for col in (0..size).rev() {
        let d = a[col * size + col];
        for c in 0..m {
            let mut v = b[col * m + c];
            for k in col + 1..size {
                v -= a[col * size + k] * b[k * m + c];
            }
            b[col * m + c] = v / d;
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::interp::BuildOptions;

    fn three() -> PoseSpace {
        PoseSpace::build(&[[0.0], [0.5], [1.0]], &BuildOptions::default()).unwrap()
    }

    #[test]
    fn interpolates_the_samples() {
        let space = three();
        for kernel in [RbfKernel::Gaussian { epsilon: 1.0 }, RbfKernel::ThinPlate] {
            let rbf = Rbf::build(&space, kernel).unwrap();
            for i in 0..3 {
                let w = rbf.weights(space.normalized_sample(i));
                for (j, v) in w.iter().enumerate() {
                    let expected = if i == j { 1.0 } else { 0.0 };
                    assert!((v - expected).abs() < 1e-9, "{kernel:?} {i} {j}: {v}");
                }
            }
        }
    }

    #[test]
    fn a_bad_epsilon_is_rejected() {
        let space = three();
        assert!(matches!(
            Rbf::build(&space, RbfKernel::Gaussian { epsilon: 0.0 }),
            Err(RbfError::BadKernel(_))
        ));
        assert!(matches!(
            Rbf::with_targets(&space, RbfKernel::ThinPlate, &[1.0], 1),
            Err(RbfError::TargetCount { .. })
        ));
    }

    #[test]
    fn flat_samples_stay_solvable_with_an_affine_term() {
        // Collinear samples in 2-D: the affine term lives on their line.
        let space = PoseSpace::build(
            &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]],
            &BuildOptions::default(),
        )
        .unwrap();
        let rbf = Rbf::build(&space, RbfKernel::ThinPlate).unwrap();
        let w = rbf.weights(&[0.5, 0.5]);
        assert!((w[1] - 1.0).abs() < 1e-9);
    }
}
