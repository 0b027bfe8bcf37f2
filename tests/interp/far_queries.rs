//! Item 5 of issue 13: queries far outside the DOF ranges (up to 1e300 in any coordinate) still get
//! weights that are finite, in [0, 1] and sum to 1, in every extrapolation mode.

use posespace::interp::{BuildOptions, Extrapolation, PoseSpace};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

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

fn assert_partition(space: &PoseSpace, q: &[f64], mode: &str) {
    let w = space.weights(q);
    let entries = w.entries();
    assert!(!entries.is_empty(), "{mode}: no weights for {q:?}");
    let total: f64 = entries.iter().map(|e| e.1).sum();
    assert!(
        entries
            .iter()
            .all(|e| e.1.is_finite() && (0.0..=1.0).contains(&e.1)),
        "{mode}: weights {entries:?} for {q:?}"
    );
    assert!(
        (total - 1.0).abs() <= 1e-12,
        "{mode}: weights sum to {total} for {q:?}: {entries:?}"
    );
}

/// A far coordinate: a sign and a magnitude from 1e3 to 1e300 (log-uniform), or an ordinary value.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -120.0f64..120.0,
        (any::<bool>(), 3.0f64..300.0).prop_map(|(neg, e)| {
            let v = 10f64.powf(e);
            if neg { -v } else { v }
        }),
    ]
}

/// Sample sets in 1 to 6 DOFs with the rest pose (all zeros) first and strictly inside the hull,
/// so that every extrapolation mode can be built.
fn sample_set() -> impl Strategy<Value = (usize, Vec<Vec<f64>>)> {
    (1usize..=6).prop_flat_map(|d| {
        let extra = proptest::collection::vec(proptest::collection::vec(-90.0f64..90.0, d), 0..8);
        (Just(d), extra).prop_map(move |(d, extra)| {
            let mut samples = vec![vec![0.0; d]];
            // The rest strictly inside: a cross of poses at +-60 on every axis.
            for axis in 0..d {
                for sign in [-60.0, 60.0] {
                    let mut p = vec![0.0; d];
                    p[axis] = sign;
                    samples.push(p);
                }
            }
            samples.extend(extra);
            (d, samples)
        })
    })
}

fn modes() -> [Extrapolation; 4] {
    [
        Extrapolation::Clamp,
        Extrapolation::Fade { radius: 0.5 },
        Extrapolation::Fade { radius: 1e300 },
        Extrapolation::Radial,
    ]
}

#[test]
fn far_queries_give_a_partition_of_unity_in_every_mode() {
    let mut runner = runner(64, 13);
    let strategy = sample_set().prop_flat_map(|(d, samples)| {
        (
            Just(samples),
            proptest::collection::vec(proptest::collection::vec(coordinate(), d), 12),
        )
    });
    runner
        .run(&strategy, |(samples, queries)| {
            for mode in modes() {
                let options = BuildOptions {
                    extrapolation: mode,
                    rest: Some(0),
                    ..BuildOptions::default()
                };
                // Random extras may duplicate a pose or put the rest on the hull: skip those sets.
                let Ok(space) = PoseSpace::build(&samples, &options) else {
                    continue;
                };
                for q in &queries {
                    assert_partition(&space, q, mode.name());
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_reported_clamp_queries_sum_to_one() {
    // The reproduction: one DOF, `flex`, answering 0,0,0,0 at 1e18 and 0,0,0.5,0.5 at 3e17.
    let samples = [vec![0.0], vec![45.0], vec![90.0], vec![135.0]];
    let space = PoseSpace::build(&samples, &BuildOptions::default()).unwrap();
    for q in [1e18, 3e17, -1e18, 1e300, -1e300, f64::MAX] {
        assert_partition(&space, &[q], "clamp");
    }
    // Far past the last pose, the last pose alone is on.
    let w = space.weights(&[1e18]);
    assert_eq!(w.entries(), &[(3, 1.0)]);
}

#[test]
fn ordinary_far_queries_clamp_to_the_nearest_hull_point() {
    // A 2-D square: a query far out along +x lands on the right edge at its own height.
    let samples = [
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![0.0, 1.0],
        vec![1.0, 1.0],
    ];
    let space = PoseSpace::build(&samples, &BuildOptions::default()).unwrap();
    for far in [1e3, 1e9, 1e200] {
        let w = space.weights(&[far, 0.25]);
        let on: Vec<_> = w.entries().iter().filter(|e| e.1 > 1e-9).collect();
        assert_eq!(on.len(), 2, "{far}: {w:?}");
        assert!(on.iter().all(|e| e.0 == 1 || e.0 == 3), "{far}: {w:?}");
        let top: f64 = w.entries().iter().filter(|e| e.0 == 3).map(|e| e.1).sum();
        assert!((top - 0.25).abs() < 1e-6, "{far}: {w:?}");
    }
}

#[test]
fn a_sample_a_denormal_distance_from_an_edge_is_folded_onto_it() {
    // Fuzz find (csv_samples): (0.5, 1e-320) made a triangle that cannot be inverted; a query at
    // that very sample answered all zeros. It was a build error; now the sliver is folded away
    // (`interp/flat_hull.rs`) and the sample is a vertex on the hull edge it lies on.
    let samples = [
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![0.0, 1.0],
        vec![1.0, 1.0],
        vec![0.5, 1e-320],
    ];
    let space = PoseSpace::build(&samples, &BuildOptions::default()).unwrap();
    space.sanity_check().unwrap();
    for (i, pose) in samples.iter().enumerate() {
        let w = space.weights(pose);
        let own = w.entries().iter().find(|e| e.0 == i).map_or(0.0, |e| e.1);
        assert!((own - 1.0).abs() < 1e-12, "sample {i}: {w:?}");
    }
    // Halfway along the edge from (0, 0) to the sample: those two poses, half each.
    let w = space.weights(&[0.25, 0.0]);
    assert_eq!(w.entries().len(), 2, "{w:?}");
    assert!(
        w.entries()
            .iter()
            .all(|e| (e.0 == 0 || e.0 == 4) && (e.1 - 0.5).abs() < 1e-12),
        "{w:?}"
    );
}

#[test]
fn far_queries_against_a_hull_with_slivers_still_sum_to_one() {
    // Fuzz find (csv_samples): one DOF spans 1e23, so the others' poses are 1e-21 apart in
    // normalised space; a query at (-1e300, 3e17) answered all zeros in clamp mode.
    let samples = [
        vec![99999999999999999999999.0, 0.0],
        vec![90.0, 0.0],
        vec![0.0, 90.0],
        vec![0.0, -90.0],
    ];
    for mode in [Extrapolation::Clamp, Extrapolation::Fade { radius: 0.3 }] {
        let options = BuildOptions {
            extrapolation: mode,
            rest: Some(0),
            ..BuildOptions::default()
        };
        let space = PoseSpace::build(&samples, &options).unwrap();
        for q in [[-1e300, 3e17], [1e18, 1e18], [0.0, -1.0], [-1e300, -1e300]] {
            assert_partition(&space, &q, mode.name());
        }
    }
}
