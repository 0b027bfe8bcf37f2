//! The pose sets riggers actually make: squares, grids, rest plus extremes, flat sets, one or two
//! poses; the errors; and the extrapolation modes.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::interp::{
    BuildError, BuildOptions, Extrapolation, Location, Locator, PoseSpace, QueryError,
};

fn build(samples: &[Vec<f64>]) -> PoseSpace {
    let space = PoseSpace::build(samples, &BuildOptions::default()).unwrap();
    space.sanity_check().unwrap();
    space
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

/// Poses at (±1, ±1): scipy gives {0.70, 0.05, 0.25} at (0.5, 0.4) but {0.45, 0.30, 0.25} at its
/// mirror image. The symmetric split must use all four corners and mirror exactly.
#[test]
fn a_square_of_poses_gives_mirror_symmetric_weights_from_all_four_corners() {
    let square = vec![
        vec![-1.0, -1.0],
        vec![1.0, -1.0],
        vec![1.0, 1.0],
        vec![-1.0, 1.0],
    ];
    let space = build(&square);
    assert_eq!(
        space.cells(),
        vec![vec![0, 1, 2, 3]],
        "one co-spherical cell"
    );
    let w = space.weights(&[0.5, 0.4]);
    let m = space.weights(&[-0.5, 0.4]);
    assert_eq!(w.len(), 4, "all four corners are on");
    // Mirror x -> -x swaps corners 0 <-> 1 and 2 <-> 3.
    for (a, b) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
        assert!(
            close(w.get(a), m.get(b)),
            "corner {a} vs {b}: {} {}",
            w.get(a),
            m.get(b)
        );
    }
    // And the centre weighs all corners alike.
    let c = space.weights(&[0.0, 0.0]);
    for i in 0..4 {
        assert!(close(c.get(i), 0.25));
    }
}

#[test]
fn co_spherical_weights_do_not_depend_on_the_input_order() {
    let square = vec![
        vec![-1.0, -1.0],
        vec![1.0, -1.0],
        vec![1.0, 1.0],
        vec![-1.0, 1.0],
    ];
    let permuted = vec![
        square[2].clone(),
        square[0].clone(),
        square[3].clone(),
        square[1].clone(),
    ];
    let (a, b) = (build(&square), build(&permuted));
    for q in [[0.5, 0.4], [-0.7, 0.1], [0.2, -0.9], [1.5, 0.3]] {
        let (wa, wb) = (a.weights(&q), b.weights(&q));
        for (i, j) in [(2, 0), (0, 1), (3, 2), (1, 3)] {
            assert!(close(wa.get(i), wb.get(j)), "query {q:?}");
        }
    }
}

/// A 3 × 3 × 3 grid of poses (every combination of -1, 0, 1): eight cubes, every face shared.
#[test]
fn a_grid_of_poses_is_split_consistently_and_symmetrically() {
    let mut grid = Vec::new();
    for x in [-1.0, 0.0, 1.0] {
        for y in [-1.0, 0.0, 1.0] {
            for z in [-1.0, 0.0, 1.0] {
                grid.push(vec![x, y, z]);
            }
        }
    }
    let space = build(&grid);
    assert_eq!(space.cells().len(), 8);
    let index = |p: [f64; 3]| grid.iter().position(|g| g[..] == p[..]).unwrap();
    // Mirror symmetry in each axis, at queries inside and across shared faces.
    for q in [[0.3, 0.6, -0.2], [0.0, 0.45, 0.7], [0.8, -0.1, 0.0]] {
        let w = space.weights(&q);
        for axis in 0..3 {
            let mut mq = q;
            mq[axis] = -mq[axis];
            let mw = space.weights(&mq);
            for (i, g) in grid.iter().enumerate() {
                let mut mg = [g[0], g[1], g[2]];
                mg[axis] = -mg[axis];
                assert!(
                    close(w.get(i), mw.get(index(mg))),
                    "axis {axis}, query {q:?}"
                );
            }
        }
        let total: f64 = w.entries().iter().map(|e| e.1).sum();
        assert!(close(total, 1.0));
    }
}

/// Rest plus ±extreme per axis: the cross-polytope. Inside, weights stay on rest and the extremes.
#[test]
fn rest_plus_extremes_covers_a_cross_polytope() {
    for d in 2..=6 {
        let mut samples = vec![vec![0.0; d]];
        for axis in 0..d {
            for sign in [-1.0, 1.0] {
                let mut p = vec![0.0; d];
                p[axis] = 90.0 * sign;
                samples.push(p);
            }
        }
        let space = build(&samples);
        assert_eq!(space.num_simplices(), 1 << d, "d = {d}");
        let mut q = vec![0.0; d];
        q[0] = 45.0;
        let w = space.weights(&q);
        assert!(
            close(w.get(0), 0.5) && close(w.get(2), 0.5),
            "halfway to +x"
        );
    }
}

#[test]
fn flat_sets_are_triangulated_in_their_subspace_and_queries_projected() {
    // Every pose has shoulder twist (the last DOF) at 0.
    let samples = vec![
        vec![0.0, 0.0, 0.0],
        vec![90.0, 0.0, 0.0],
        vec![0.0, 90.0, 0.0],
        vec![90.0, 90.0, 0.0],
    ];
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 90.0); 3]),
        ..BuildOptions::default()
    };
    let space = PoseSpace::build(&samples, &options).unwrap();
    space.sanity_check().unwrap();
    assert_eq!(space.rank(), 2);
    let on = space.weights(&[45.0, 45.0, 0.0]);
    let off = space.weights(&[45.0, 45.0, 30.0]);
    for i in 0..4 {
        assert!(close(on.get(i), 0.25));
        assert!(close(off.get(i), on.get(i)), "the twist is projected away");
    }
    let mut locator = Locator::default();
    let e = space.evaluate(&[45.0, 45.0, 30.0], &mut locator).unwrap();
    match e.location {
        Location::Outside { distance, .. } => assert!((distance - 30.0 / 90.0).abs() < 1e-12),
        other => panic!("expected outside, got {other:?}"),
    }
    // A tilted plane (not axis aligned) too: x + y + z = 1 in a cube of side 1.
    let tilted = vec![
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 1.0],
        vec![0.5, 0.5, 0.0],
    ];
    let unit = BuildOptions {
        ranges: Some(vec![(0.0, 1.0); 3]),
        ..BuildOptions::default()
    };
    let space = PoseSpace::build(&tilted, &unit).unwrap();
    space.sanity_check().unwrap();
    assert_eq!(space.rank(), 2);
    let w = space.weights(&[1.0 / 3.0 + 0.1, 1.0 / 3.0 + 0.1, 1.0 / 3.0 + 0.1]);
    assert!(w.entries().iter().all(|e| e.1 >= 0.0));
    assert!((w.entries().iter().map(|e| e.1).sum::<f64>() - 1.0).abs() < 1e-12);
}

#[test]
fn one_pose_takes_all_the_weight_and_two_poses_make_a_segment() {
    let one = build(&[vec![10.0, 20.0]]);
    assert_eq!(one.rank(), 0);
    assert_eq!(one.weights(&[-50.0, 3.0]).entries(), &[(0, 1.0)]);
    let two = build(&[vec![0.0, 0.0], vec![90.0, 30.0]]);
    assert_eq!(two.rank(), 1);
    let mid = two.weights(&[45.0, 15.0]);
    assert!(close(mid.get(0), 0.5) && close(mid.get(1), 0.5));
    // Beyond the far end: clamped to it; off to the side: projected onto the segment.
    assert!(close(two.weights(&[200.0, 60.0]).get(1), 1.0));
    let side = two.weights(&[45.0, 0.0]);
    assert!(close(side.get(0) + side.get(1), 1.0) && side.get(0) > 0.0 && side.get(1) > 0.0);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let empty: Vec<Vec<f64>> = Vec::new();
    assert_eq!(
        PoseSpace::build(&empty, &BuildOptions::default()).unwrap_err(),
        BuildError::NoSamples
    );
    assert_eq!(
        PoseSpace::build(&[Vec::<f64>::new()], &BuildOptions::default()).unwrap_err(),
        BuildError::NoDimensions
    );
    let ragged = vec![vec![0.0, 1.0], vec![1.0]];
    assert!(matches!(
        PoseSpace::build(&ragged, &BuildOptions::default()),
        Err(BuildError::RaggedSample {
            sample: 1,
            expected: 2,
            found: 1
        })
    ));
    let nan = vec![vec![0.0, 1.0], vec![f64::NAN, 2.0]];
    assert!(matches!(
        PoseSpace::build(&nan, &BuildOptions::default()),
        Err(BuildError::NonFinite {
            sample: 1,
            dof: 0,
            ..
        })
    ));
    let inf = vec![vec![0.0, f64::INFINITY]];
    assert!(matches!(
        PoseSpace::build(&inf, &BuildOptions::default()),
        Err(BuildError::NonFinite {
            sample: 0,
            dof: 1,
            ..
        })
    ));
    let dup = vec![
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![0.0, 1.0],
        vec![1.0, 1e-12],
    ];
    assert_eq!(
        PoseSpace::build(&dup, &BuildOptions::default()).unwrap_err(),
        BuildError::DuplicatePoses {
            first: 1,
            second: 3
        }
    );
    let nine = vec![vec![0.0; 9]];
    assert!(matches!(
        PoseSpace::build(&nine, &BuildOptions::default()),
        Err(BuildError::TooManyDimensions { .. })
    ));
    let bad_range = BuildOptions {
        ranges: Some(vec![(0.0, 1.0), (2.0, 2.0)]),
        ..BuildOptions::default()
    };
    assert!(matches!(
        PoseSpace::build(&[vec![0.0, 0.0]], &bad_range),
        Err(BuildError::BadRange { dof: 1, .. })
    ));
    let fade = BuildOptions {
        extrapolation: Extrapolation::Fade { radius: 0.5 },
        ..BuildOptions::default()
    };
    assert!(matches!(
        PoseSpace::build(&[vec![0.0, 0.0]], &fade),
        Err(BuildError::MissingRest { .. })
    ));
    // Queries.
    let space = build(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]]);
    let mut locator = Locator::default();
    assert!(matches!(
        space.evaluate(&[0.1], &mut locator),
        Err(QueryError::WrongLength { .. })
    ));
    assert!(matches!(
        space.evaluate(&[0.1, f64::NAN], &mut locator),
        Err(QueryError::NonFinite { dof: 1, .. })
    ));
    assert!(space.weights(&[f64::NAN, 0.0]).is_empty());
}

#[test]
fn clamp_keeps_the_nearest_hull_point_weights() {
    let tri = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
    let space = build(&tri);
    // Below the bottom edge: projected straight up.
    let w = space.weights(&[0.25, -3.0]);
    assert!(close(w.get(0), 0.75) && close(w.get(1), 0.25));
    // Far beyond the corner (1, 0): that corner alone.
    assert!(close(space.weights(&[5.0, -1.0]).get(1), 1.0));
}

#[test]
fn fade_blends_to_rest_with_distance() {
    let samples = vec![
        vec![0.0, 0.0],
        vec![90.0, 0.0],
        vec![0.0, 90.0],
        vec![90.0, 90.0],
    ];
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 90.0); 2]),
        extrapolation: Extrapolation::Fade { radius: 0.5 },
        rest: Some(0),
    };
    let space = PoseSpace::build(&samples, &options).unwrap();
    let at_hull = space.weights(&[90.0, 45.0]);
    assert!(close(at_hull.get(1), 0.5) && close(at_hull.get(3), 0.5));
    // Halfway through the fade (distance 0.25 normalised): smoothstep(0.5) = 0.5.
    let half = space.weights(&[90.0 + 22.5, 45.0]);
    assert!(close(half.get(0), 0.5) && close(half.get(1), 0.25) && close(half.get(3), 0.25));
    let gone = space.weights(&[90.0 + 60.0, 45.0]);
    assert!(close(gone.get(0), 1.0));
}

#[test]
fn radial_follows_the_direction_from_rest() {
    // Rest in the middle of a square of extremes (a ball joint sampled around its rest).
    let samples = vec![
        vec![0.0, 0.0],
        vec![-1.0, -1.0],
        vec![1.0, -1.0],
        vec![1.0, 1.0],
        vec![-1.0, 1.0],
    ];
    let options = BuildOptions {
        extrapolation: Extrapolation::Radial,
        rest: Some(0),
        ..BuildOptions::default()
    };
    let space = PoseSpace::build(&samples, &options).unwrap();
    // (4, 2) leaves the square at (1, 0.5) along the ray from rest; clamp would pick (1, 1).
    let radial = space.weights(&[4.0, 2.0]);
    assert!(
        close(radial.get(2), 0.25) && close(radial.get(3), 0.75),
        "{radial:?}"
    );
    let clamp = PoseSpace::build(&samples, &BuildOptions::default()).unwrap();
    assert!(close(clamp.weights(&[4.0, 2.0]).get(3), 1.0));
    // Rest on the hull cannot be radial.
    let corner = BuildOptions {
        extrapolation: Extrapolation::Radial,
        rest: Some(1),
        ..BuildOptions::default()
    };
    assert_eq!(
        PoseSpace::build(&samples, &corner).unwrap_err(),
        BuildError::RestOnHull
    );
}

#[test]
fn a_dragged_pose_walks_from_where_it_was() {
    let mut samples = Vec::new();
    let mut s = 11u64;
    for _ in 0..60 {
        let mut p = Vec::new();
        for _ in 0..4 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            p.push(((s >> 11) as f64 / (1u64 << 53) as f64) * 180.0 - 90.0);
        }
        samples.push(p);
    }
    let space = build(&samples);
    let mut locator = Locator::default();
    for i in 0..500 {
        let t = i as f64 / 500.0;
        let q = [
            60.0 * (6.0 * t).sin(),
            50.0 * (4.0 * t).cos(),
            40.0 * t - 20.0,
            10.0 * (9.0 * t).sin(),
        ];
        let dragged = space.evaluate(&q, &mut locator).unwrap().weights;
        let fresh = space.weights(&q);
        for j in 0..samples.len() {
            assert!((dragged.get(j) - fresh.get(j)).abs() < 1e-12);
        }
    }
}

#[test]
fn a_batch_gives_the_same_weights_as_single_queries() {
    let mut s = 5u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for d in [2, 3, 5] {
        let samples: Vec<Vec<f64>> = (0..30)
            .map(|_| (0..d).map(|_| rnd() * 100.0).collect())
            .collect();
        let space = build(&samples);
        // Enough queries for the parallel path, some far outside, one invalid.
        let mut poses: Vec<f64> = (0..5000 * d).map(|_| rnd() * 140.0 - 20.0).collect();
        poses[7 * d] = f64::NAN;
        let mut batch = posespace::interp::BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_eq!(batch.len(), 5000);
        for (i, pose) in poses.chunks(d).enumerate() {
            let single = space.weights(pose);
            let row: Vec<(usize, f64)> = batch.row(i).collect();
            assert_eq!(row.len(), single.len(), "query {i}");
            for ((a, wa), (b, wb)) in row.iter().zip(single.entries()) {
                assert_eq!(a, b);
                assert!((wa - wb).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn the_working_frame_maps_samples_to_their_vertices() {
    let samples = vec![
        vec![0.0, 5.0, 0.0],
        vec![90.0, 5.0, 30.0],
        vec![0.0, 5.0, 90.0],
        vec![45.0, 5.0, 45.0],
    ];
    let space = build(&samples);
    let (origin, basis) = space.working_frame();
    assert_eq!(basis.len(), space.rank());
    for (i, s) in samples.iter().enumerate() {
        let u = space.normalize(s);
        let z: Vec<f64> = basis
            .iter()
            .map(|b| {
                b.iter()
                    .zip(&u)
                    .zip(&origin)
                    .map(|((b, u), o)| b * (u - o))
                    .sum()
            })
            .collect();
        let v = space.vertex_working(i);
        for (a, b) in z.iter().zip(&v) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
