//! Batches (`PoseSpace::weights_batch`): every row bit for bit the single query's answer, whatever
//! the order of the batch, the thread split, the Morton sort or the simplex a walk reaches, including
//! poses placed exactly on faces and vertices, outside the hull in every extrapolation mode, empty and
//! one-pose batches, and invalid poses.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use posespace::interp::{
    BatchWeights, BuildOptions, Extrapolation, PoseSpace, QueryError, SplitMix64,
};

fn unit_space(d: usize, n: usize, seed: u64, extrapolation: Extrapolation) -> PoseSpace {
    let mut rng = SplitMix64::new(seed);
    let mut samples: Vec<Vec<f64>> = vec![vec![0.5; d]];
    samples.extend((1..n).map(|_| (0..d).map(|_| rng.uniform()).collect::<Vec<f64>>()));
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 1.0); d]),
        extrapolation,
        rest: Some(0),
    };
    let space = PoseSpace::build(&samples, &options).unwrap();
    space.sanity_check().unwrap();
    space
}

/// Asserts that every row of `batch` is exactly (same samples, same bits) the single query's answer.
fn assert_rows_match_singles(space: &PoseSpace, poses: &[f64], batch: &BatchWeights, what: &str) {
    let d = space.dim();
    assert_eq!(batch.len(), poses.len() / d, "{what}: row count");
    for (i, pose) in poses.chunks_exact(d).enumerate() {
        let single = space.weights(pose);
        let row: Vec<(usize, f64)> = batch.row(i).collect();
        assert_eq!(
            row.as_slice(),
            single.entries(),
            "{what}: pose {i} {pose:?}"
        );
    }
}

/// Poses exactly on the triangulation's vertices, on its edges (midpoints) and on its facets
/// (centroids), in the unit box (so normalised coordinates are the pose values).
fn poses_on_faces(space: &PoseSpace, simplices: usize) -> Vec<f64> {
    let mut out = Vec::new();
    for s in 0..space.num_simplices().min(simplices) {
        let verts = space.simplex(s).vertices;
        let coords: Vec<Vec<f64>> = verts.iter().map(|&v| space.vertex_normalized(v)).collect();
        out.extend_from_slice(&coords[0]);
        let mid: Vec<f64> = (0..space.dim())
            .map(|c| 0.5 * (coords[0][c] + coords[1][c]))
            .collect();
        out.extend_from_slice(&mid);
        let facet: Vec<f64> = (0..space.dim())
            .map(|c| coords[1..].iter().map(|p| p[c]).sum::<f64>() / (coords.len() - 1) as f64)
            .collect();
        out.extend_from_slice(&facet);
    }
    out
}

fn random_poses(d: usize, m: usize, seed: u64, lo: f64, hi: f64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    (0..m * d).map(|_| lo + (hi - lo) * rng.uniform()).collect()
}

#[test]
fn sorted_and_unsorted_batches_match_single_queries_bit_for_bit() {
    // Small complexes take the unsorted path, large ones (d = 5, 200 poses: 16,000 simplices) the
    // Morton sort.
    for (d, n) in [(2, 10), (2, 300), (3, 40), (4, 120), (5, 200)] {
        let space = unit_space(d, n, 100 + d as u64, Extrapolation::Clamp);
        if n == 200 {
            assert!(space.num_simplices() > 8192, "{}", space.num_simplices());
        }
        let poses = random_poses(d, 5000, 7 + d as u64, 0.0, 1.0);
        let mut batch = BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, &format!("d{d} n{n}"));
    }
}

#[test]
fn every_dimension_lattices_and_flat_sets_match_single_queries_bit_for_bit() {
    // Each working dimension 1..=8 has its own compiled batch row; a lattice has co-spherical cells
    // (virtual vertices, so the general row), and a flat set a working space of lower rank (rotated,
    // or axis-aligned with an axis dropped), which takes the general path.
    for d in 1..=8 {
        let n = [0, 6, 12, 16, 20, 24, 22, 20, 18][d];
        let space = unit_space(d, n, 400 + d as u64, Extrapolation::Fade { radius: 0.3 });
        let mut poses = random_poses(d, 3000, 19 + d as u64, -0.3, 1.3);
        poses.extend(poses_on_faces(&space, 500));
        let mut batch = BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, &format!("d{d} n{n}"));
    }
    let lattice: Vec<Vec<f64>> = (0..16)
        .map(|i| vec![f64::from(i % 4) / 3.0, f64::from(i / 4) / 3.0])
        .collect();
    let mut rng = SplitMix64::new(29);
    let rotated: Vec<Vec<f64>> = (0..40)
        .map(|_| {
            let (a, b) = (rng.uniform(), rng.uniform());
            vec![a, 0.5 * (a + b), b]
        })
        .collect();
    let dropped: Vec<Vec<f64>> = rotated.iter().map(|p| vec![p[0], 0.25, p[2]]).collect();
    for (what, samples) in [
        ("lattice", lattice),
        ("rotated", rotated),
        ("dropped", dropped),
    ] {
        let d = samples[0].len();
        let options = BuildOptions {
            ranges: Some(vec![(0.0, 1.0); d]),
            ..BuildOptions::default()
        };
        let space = PoseSpace::build(&samples, &options).unwrap();
        space
            .sanity_check()
            .map_err(|e| format!("{what}: {e}"))
            .unwrap();
        let mut poses = random_poses(d, 3000, 23, -0.2, 1.2);
        poses.extend(poses_on_faces(&space, 300));
        poses.extend(samples.iter().flatten());
        let mut batch = BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, what);
    }
}

#[test]
fn poses_on_faces_and_vertices_get_the_single_answer_in_any_order() {
    for (d, n) in [(2, 12), (2, 400), (3, 60), (4, 90), (6, 30), (5, 200)] {
        let space = unit_space(d, n, 200 + d as u64, Extrapolation::Clamp);
        let mut poses = poses_on_faces(&space, 3000);
        // Interleave random poses so that each face pose is reached from somewhere else.
        poses.extend(random_poses(d, 2000, 3, 0.0, 1.0));
        let mut batch = BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, &format!("faces d{d} n{n}"));
        // The same poses reversed: every walk comes from the other side.
        let reversed: Vec<f64> = poses.chunks_exact(d).rev().flatten().copied().collect();
        space.weights_batch(&reversed, &mut batch);
        assert_rows_match_singles(&space, &reversed, &batch, &format!("reversed d{d} n{n}"));
    }
}

#[test]
fn poses_outside_match_single_queries_in_every_extrapolation_mode() {
    let modes = [
        Extrapolation::Clamp,
        Extrapolation::Fade { radius: 0.25 },
        Extrapolation::Radial,
    ];
    for mode in modes {
        for (d, n) in [(2, 30), (3, 200), (4, 60)] {
            let space = unit_space(d, n, 300 + d as u64, mode);
            let poses = random_poses(d, 3000, 11, -0.5, 1.5);
            let mut batch = BatchWeights::default();
            space.weights_batch(&poses, &mut batch);
            assert_rows_match_singles(&space, &poses, &batch, &format!("{mode:?} d{d} n{n}"));
        }
    }
}

#[test]
fn rows_at_the_thread_split_and_reused_tables_match() {
    let space = unit_space(3, 200, 5, Extrapolation::Clamp);
    let mut batch = BatchWeights::default();
    // Around the sizes where a second thread starts and where chunks end.
    for m in [2047, 2048, 4095, 4096, 4097, 6145, 300, 9000] {
        let poses = random_poses(3, m, m as u64, -0.2, 1.2);
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, &format!("m = {m}"));
        // A fresh table gives the same rows as the reused one.
        let mut fresh = BatchWeights::default();
        space.weights_batch(&poses, &mut fresh);
        assert_eq!(fresh.offsets, batch.offsets, "m = {m}");
        assert_eq!(fresh.samples, batch.samples, "m = {m}");
        assert_eq!(fresh.values, batch.values, "m = {m}");
    }
}

#[test]
fn empty_and_one_pose_batches() {
    let space = unit_space(2, 20, 9, Extrapolation::Clamp);
    let mut batch = BatchWeights::default();
    space.weights_batch(&[0.3, 0.4, 0.5, 0.5], &mut batch);
    assert_eq!(batch.len(), 2);
    space.weights_batch(&[], &mut batch);
    assert_eq!(batch.len(), 0);
    assert!(batch.is_empty());
    assert_eq!(batch.offsets, vec![0]);
    assert!(batch.samples.is_empty() && batch.values.is_empty());
    space.weights_batch(&[0.3, 0.4], &mut batch);
    assert_rows_match_singles(&space, &[0.3, 0.4], &batch, "one pose");
    // A trailing partial pose is not a row.
    space.weights_batch(&[0.3, 0.4, 0.1], &mut batch);
    assert_eq!(batch.len(), 1);
    assert_eq!(
        space.batch_error(&[0.3, 0.4, 0.1]),
        Some((
            1,
            QueryError::WrongLength {
                expected: 2,
                found: 1
            }
        ))
    );
}

#[test]
fn an_invalid_pose_gets_the_single_querys_empty_row_and_error() {
    for (d, n) in [(2, 10), (5, 200)] {
        let space = unit_space(d, n, 13, Extrapolation::Clamp);
        let mut poses = random_poses(d, 5000, 17, 0.0, 1.0);
        poses[37 * d + 1] = f64::NAN;
        poses[4000 * d] = f64::INFINITY;
        let mut batch = BatchWeights::default();
        space.weights_batch(&poses, &mut batch);
        assert_rows_match_singles(&space, &poses, &batch, "with NaN");
        assert_eq!(batch.row(37).count(), 0);
        assert_eq!(batch.row(4000).count(), 0);
        let bad = &poses[37 * d..38 * d];
        let single = space
            .evaluate(bad, &mut posespace::interp::Locator::default())
            .unwrap_err();
        // NaN is not equal to itself: compare the errors as reported.
        let (at, error) = space.batch_error(&poses).unwrap();
        assert_eq!((at, error.to_string()), (37, single.to_string()));
        assert!(matches!(
            space.batch_error(&poses),
            Some((37, QueryError::NonFinite { dof: 1, .. }))
        ));
        assert_eq!(space.batch_error(&poses[..30 * d]), None);
    }
}
