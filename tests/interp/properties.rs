//! Seeded property tests of the interpolation engine in 1 to 6 dimensions.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::interp::{BuildOptions, Location, Locator, PoseSpace, Weights};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A runner with a fixed seed, so that every CI run checks the same cases.
fn runner(cases: u32, seed: u8) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// Random sample sets: `n` poses in `[-90, 90]^d`, with a query box a little larger than the samples.
fn sample_set() -> impl Strategy<Value = (usize, Vec<Vec<f64>>)> {
    (1usize..=6).prop_flat_map(|d| {
        let n = (d + 1)..(d + 12);
        (
            Just(d),
            proptest::collection::vec(proptest::collection::vec(-90.0f64..90.0, d), n),
        )
    })
}

fn build(samples: &[Vec<f64>]) -> PoseSpace {
    let space = PoseSpace::build(samples, &BuildOptions::default()).unwrap();
    space.sanity_check().unwrap();
    space
}

fn combination(space: &PoseSpace, w: &Weights) -> Vec<f64> {
    let mut x = vec![0.0; space.dim()];
    for &(s, wi) in w.entries() {
        for (c, v) in space.normalized_sample(s).iter().enumerate() {
            x[c] += wi * v;
        }
    }
    x
}

fn assert_partition_of_unity(w: &Weights) {
    assert!(!w.is_empty());
    let total: f64 = w.entries().iter().map(|e| e.1).sum();
    assert!((total - 1.0).abs() < 1e-12, "weights sum to {total}");
    assert!(w.entries().iter().all(|e| e.1 >= 0.0 && e.1 <= 1.0 + 1e-12));
}

#[test]
fn weights_are_a_convex_combination_reproducing_the_query() {
    let mut runner = runner(96, 1);
    let strategy = sample_set().prop_flat_map(|(d, samples)| {
        let q = proptest::collection::vec(-120.0f64..120.0, d);
        (Just(samples), proptest::collection::vec(q, 16))
    });
    runner
        .run(&strategy, |(samples, queries)| {
            let space = build(&samples);
            let k = space.rank();
            let mut locator = Locator::default();
            for q in &queries {
                let e = space.evaluate(q, &mut locator).unwrap();
                assert_partition_of_unity(&e.weights);
                let u = space.normalize(q);
                let x = combination(&space, &e.weights);
                match e.location {
                    Location::Inside { simplex } => {
                        // Random samples are in general position: support within one simplex.
                        assert!(e.weights.len() <= k + 1);
                        let verts = space.simplex(simplex).vertices;
                        assert!(e.weights.entries().iter().all(|(s, _)| verts.contains(s)));
                        for c in 0..u.len() {
                            assert!((x[c] - u[c]).abs() < 1e-9, "Σ w x = q inside");
                        }
                    }
                    Location::Outside { distance, .. } => {
                        // x is the nearest point of the hull: (q - x) . (s - x) <= 0 for every sample.
                        for s in 0..space.num_samples() {
                            let p = space.normalized_sample(s);
                            let dot: f64 =
                                (0..u.len()).map(|c| (u[c] - x[c]) * (p[c] - x[c])).sum();
                            assert!(dot <= 1e-8, "not the nearest hull point: {dot}");
                        }
                        let d: f64 = (0..u.len())
                            .map(|c| (u[c] - x[c]).powi(2))
                            .sum::<f64>()
                            .sqrt();
                        assert!((d - distance).abs() < 1e-8);
                    }
                    Location::Single => unreachable!("several samples"),
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn a_sample_pose_gets_its_own_weight() {
    let mut runner = runner(64, 2);
    runner
        .run(&sample_set(), |(_, samples)| {
            let space = build(&samples);
            for (i, s) in samples.iter().enumerate() {
                let w = space.weights(s);
                assert!(
                    (w.get(i) - 1.0).abs() < 1e-12,
                    "sample {i} weight {}",
                    w.get(i)
                );
            }
            Ok(())
        })
        .unwrap();
}

/// Weight jump left after bisecting `depth` times towards the largest change between `a` and `b`: a
/// real discontinuity keeps its jump at every scale, a steep but continuous change shrinks with the step.
fn discontinuity(space: &PoseSpace, a: &[f64], b: &[f64], depth: u32) -> f64 {
    let n = space.num_samples();
    let jump = |a: &[f64], b: &[f64]| {
        let wa = space.weights(a).to_dense(n);
        let wb = space.weights(b).to_dense(n);
        wa.iter()
            .zip(&wb)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (mut a, mut b) = (a.to_vec(), b.to_vec());
    let mut current = jump(&a, &b);
    for _ in 0..depth {
        if current < 1e-9 {
            break;
        }
        let mid: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
        let left = jump(&a, &mid);
        let right = jump(&mid, &b);
        if left >= right {
            b = mid;
            current = left;
        } else {
            a = mid;
            current = right;
        }
    }
    current
}

#[test]
fn weights_are_continuous_along_random_segments() {
    let mut runner = runner(24, 3);
    let strategy = sample_set().prop_flat_map(|(d, samples)| {
        let p = proptest::collection::vec(-120.0f64..120.0, d);
        (Just(samples), p.clone(), p)
    });
    runner
        .run(&strategy, |(samples, a, b)| {
            let space = build(&samples);
            let steps = 64;
            let mut prev = a.clone();
            for i in 1..=steps {
                let t = i as f64 / steps as f64;
                let next: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
                let jump = discontinuity(&space, &prev, &next, 36);
                assert!(
                    jump < 1e-5,
                    "weights jump by {jump} between {prev:?} and {next:?}"
                );
                prev = next;
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn weights_do_not_depend_on_the_input_order() {
    let mut runner = runner(48, 4);
    let strategy = sample_set().prop_flat_map(|(d, samples)| {
        let n = samples.len();
        let q = proptest::collection::vec(-100.0f64..100.0, d);
        (
            Just(samples),
            Just(n).prop_shuffle_indices(),
            proptest::collection::vec(q, 8),
        )
    });
    runner
        .run(&strategy, |(samples, order, queries)| {
            let shuffled: Vec<Vec<f64>> = order.iter().map(|&i| samples[i].clone()).collect();
            let a = build(&samples);
            let b = build(&shuffled);
            for q in &queries {
                let wa = a.weights(q);
                let wb = b.weights(q);
                for (j, &i) in order.iter().enumerate() {
                    assert!(
                        (wa.get(i) - wb.get(j)).abs() < 1e-10,
                        "order changed a weight"
                    );
                }
            }
            Ok(())
        })
        .unwrap();
}

trait ShuffleIndices {
    fn prop_shuffle_indices(self) -> BoxedStrategy<Vec<usize>>;
}

impl ShuffleIndices for Just<usize> {
    fn prop_shuffle_indices(self) -> BoxedStrategy<Vec<usize>> {
        let n = self.0;
        Just((0..n).collect::<Vec<usize>>()).prop_shuffle().boxed()
    }
}
