//! The RBF baseline (Lewis et al. 2000) against `scipy.interpolate.RBFInterpolator` with its defaults
//! (Gaussian with a constant term, thin-plate spline with an affine term, no smoothing) on three 1-D
//! poses at 0, 0.5 and 1 with one-hot weights, evaluated over [-0.5, 1.5]:
//!
//! ```python
//! RBFInterpolator(x, np.eye(3), kernel="gaussian", epsilon=1.0)(q)
//! RBFInterpolator(x, np.eye(3), kernel="thin_plate_spline")(q)
//! ```
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::interp::{BuildOptions, PoseSpace, Rbf, RbfKernel};

fn three() -> PoseSpace {
    PoseSpace::build(&[[0.0], [0.5], [1.0]], &BuildOptions::default()).unwrap()
}

/// `(min over [0, 1], max over [-0.5, 1.5])` of every output.
fn extremes(rbf: &Rbf) -> (f64, f64) {
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=2000 {
        let x = -0.5 + 2.0 * i as f64 / 2000.0;
        for w in rbf.weights(&[x]) {
            if (0.0..=1.0).contains(&x) {
                low = low.min(w);
            }
            high = high.max(w);
        }
    }
    (low, high)
}

#[test]
fn gaussian_dips_between_and_overshoots_beyond_the_samples() {
    let rbf = Rbf::build(&three(), RbfKernel::Gaussian { epsilon: 1.0 }).unwrap();
    let (low, high) = extremes(&rbf);
    assert!((low - -0.15).abs() < 0.02, "min inside {low}");
    assert!((high - 1.70).abs() < 0.02, "max outside {high}");
    // scipy's values, to its precision.
    let cases = [
        (-0.5, [1.7018157435, -1.338325907, 0.6365101635]),
        (-0.25, [1.4714070888, -0.7882849261, 0.3168778373]),
        (0.75, [-0.1483783211, 0.7120102154, 0.4363681057]),
    ];
    for (x, expected) in cases {
        for (w, e) in rbf.weights(&[x]).iter().zip(expected) {
            assert!((w - e).abs() < 1e-8, "x {x}: {w} != {e}");
        }
    }
}

#[test]
fn thin_plate_overshoots_beyond_the_samples() {
    let rbf = Rbf::build(&three(), RbfKernel::ThinPlate).unwrap();
    let (low, high) = extremes(&rbf);
    assert!((high - 1.78).abs() < 0.02, "max outside {high}");
    assert!(
        low < 0.0,
        "thin-plate dips below 0 between samples too: {low}"
    );
    let cases = [
        (-0.5, [1.7830828133, -0.5661656266, -0.2169171867]),
        (0.25, [0.4457707033, 0.6084585933, -0.0542292967]),
        (1.5, [-0.2169171867, -0.5661656266, 1.7830828133]),
    ];
    for (x, expected) in cases {
        for (w, e) in rbf.weights(&[x]).iter().zip(expected) {
            assert!((w - e).abs() < 1e-8, "x {x}: {w} != {e}");
        }
    }
}

#[test]
fn simplicial_weights_stay_in_the_unit_interval_where_rbf_does_not() {
    let space = three();
    let rbf = Rbf::build(&space, RbfKernel::Gaussian { epsilon: 1.0 }).unwrap();
    let x = 0.75;
    let simplicial = space.weights(&[x]).to_dense(3);
    assert!(simplicial.iter().all(|w| (0.0..=1.0).contains(w)));
    assert!(rbf.weights(&[x]).iter().any(|w| *w < 0.0));
}

#[test]
fn targets_per_shape_sum_the_samples_that_share_it() {
    let space = three();
    // Samples 0 and 2 carry shape 0, sample 1 shape 1.
    let targets = [1.0, 0.0, 0.0, 1.0, 1.0, 0.0];
    let per_shape = Rbf::with_targets(&space, RbfKernel::ThinPlate, &targets, 2).unwrap();
    let per_sample = Rbf::build(&space, RbfKernel::ThinPlate).unwrap();
    for x in [-0.3, 0.1, 0.6, 1.2] {
        let s = per_sample.weights(&[x]);
        let g = per_shape.weights(&[x]);
        assert!((g[0] - (s[0] + s[2])).abs() < 1e-9);
        assert!((g[1] - s[1]).abs() < 1e-9);
    }
    assert_eq!(per_shape.weights(&[f64::NAN]), vec![0.0, 0.0]);
}
