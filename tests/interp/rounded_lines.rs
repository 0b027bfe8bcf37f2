//! Poses on a line or a plane of the boundary that rounding moved off it (every 0.1 along a diagonal,
//! a lattice on the plane of dependent DOFs): the triangulation keeps no hull sliver, each pose gets
//! its own shape whole, and the blend along the line runs from pose to pose.
use posespace::interp::{BatchWeights, BuildOptions, PoseSpace, simplex_quality};

fn build(samples: &[Vec<f64>]) -> PoseSpace {
    let d = samples[0].len();
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 1.0); d]),
        ..BuildOptions::default()
    };
    let space = PoseSpace::build(samples, &options).unwrap();
    space.sanity_check().unwrap();
    space
}

/// Every sample's pose gives that sample all the weight, single and batched, and no simplex is a
/// rounding-error sliver.
fn assert_poses_are_whole(space: &PoseSpace, samples: &[Vec<f64>], what: &str) {
    for (i, pose) in samples.iter().enumerate() {
        let w = space.weights(pose);
        let own = w.entries().iter().find(|e| e.0 == i).map_or(0.0, |e| e.1);
        assert!(
            (own - 1.0).abs() < 1e-9,
            "{what}: sample {i} gets {own} of its own shape"
        );
    }
    let poses: Vec<f64> = samples.iter().flatten().copied().collect();
    let mut batch = BatchWeights::default();
    space.weights_batch(&poses, &mut batch);
    for (i, pose) in samples.iter().enumerate() {
        let row: Vec<(usize, f64)> = batch.row(i).collect();
        assert_eq!(
            row.as_slice(),
            space.weights(pose).entries(),
            "{what}: row {i}"
        );
    }
    let worst = (0..space.num_simplices())
        .map(|s| simplex_quality(space, s))
        .fold(f64::INFINITY, f64::min);
    assert!(worst > 1e-6, "{what}: a simplex of quality {worst}");
}

fn diagonal() -> Vec<Vec<f64>> {
    let mut samples: Vec<Vec<f64>> = (1..10)
        .map(|i| {
            let t = f64::from(i) * 0.1;
            vec![1.0 - t, t]
        })
        .collect();
    samples.extend([vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]]);
    samples
}

#[test]
fn poses_every_tenth_along_a_diagonal_edge_are_fanned_without_slivers() {
    let samples = diagonal();
    let space = build(&samples);
    // The fan from the corner: one triangle per step along the diagonal, nothing else.
    assert_eq!(space.num_simplices(), 10);
    assert_poses_are_whole(&space, &samples, "diagonal");
    // Between two neighbouring poses on the edge the blend is theirs alone, half and half.
    for i in 1u32..9 {
        let t = (f64::from(i) + 0.5) * 0.1;
        let w = space.weights(&[1.0 - t, t]);
        let entries = w.entries();
        assert_eq!(entries.len(), 2, "t = {t}: {entries:?}");
        assert_eq!(
            (entries[0].0, entries[1].0),
            (i as usize - 1, i as usize),
            "t = {t}: {entries:?}"
        );
        assert!((entries[0].1 - 0.5).abs() < 1e-9, "t = {t}: {entries:?}");
    }
}

#[test]
fn a_lattice_on_the_plane_of_dependent_dofs_keeps_every_pose_whole() {
    // The middle DOF is the mean of the others: the poses span a rotated plane, and the projection
    // onto it rounds collinear lattice points off their lines.
    let samples: Vec<Vec<f64>> = (0..40)
        .map(|i| {
            let a = f64::from(i % 7) / 6.0;
            let b = f64::from((3 * i) % 11) / 10.0;
            vec![a, 0.5 * (a + b), b]
        })
        .collect();
    let space = build(&samples);
    assert_eq!(space.rank(), 2);
    assert_poses_are_whole(&space, &samples, "rotated lattice");
    // The same poses in reverse order give the same weights.
    let reversed: Vec<Vec<f64>> = samples.iter().rev().cloned().collect();
    let other = build(&reversed);
    let n = samples.len();
    for q in 0..200 {
        let (a, b) = (f64::from(q % 17) / 16.0, f64::from(q % 13) / 12.0);
        let pose = [a, 0.5 * (a + b), b];
        let mut ours: Vec<(usize, f64)> = space.weights(&pose).entries().to_vec();
        let mut theirs: Vec<(usize, f64)> = other
            .weights(&pose)
            .entries()
            .iter()
            .map(|&(i, w)| (n - 1 - i, w))
            .collect();
        ours.sort_by_key(|e| e.0);
        theirs.sort_by_key(|e| e.0);
        assert_eq!(ours.len(), theirs.len(), "pose {pose:?}");
        for (x, y) in ours.iter().zip(&theirs) {
            assert!(
                x.0 == y.0 && (x.1 - y.1).abs() < 1e-9,
                "pose {pose:?}: {ours:?} {theirs:?}"
            );
        }
    }
}

#[test]
fn lattices_on_a_slanted_hull_face_and_in_a_rotated_space_keep_every_pose_whole() {
    // A triangular lattice on the face x + y + z = 1 of a corner, in steps of 0.2.
    let mut face = vec![vec![0.0, 0.0, 0.0]];
    for i in 0..=5 {
        for j in 0..=(5 - i) {
            let (a, b) = (f64::from(i) * 0.2, f64::from(j) * 0.2);
            face.push(vec![a, b, 1.0 - a - b]);
        }
    }
    let space = build(&face);
    assert_poses_are_whole(&space, &face, "slanted face");
    // A 3 x 3 x 3 lattice in four DOFs, the last the mean of the first three.
    let rotated: Vec<Vec<f64>> = (0..27)
        .map(|i| {
            let (a, b, c) = (
                f64::from(i % 3) / 2.0,
                f64::from(i / 3 % 3) / 2.0,
                f64::from(i / 9) / 2.0,
            );
            vec![a, b, c, (a + b + c) / 3.0]
        })
        .collect();
    let space = build(&rotated);
    assert_eq!(space.rank(), 3);
    assert_poses_are_whole(&space, &rotated, "rotated 3-D lattice");
    // A full 20 x 20 lattice on the rotated plane: ten rounds of folding.
    let plane: Vec<Vec<f64>> = (0..400)
        .map(|i| {
            let (a, b) = (f64::from(i % 20) / 19.0, f64::from(i / 20) / 19.0);
            vec![a, 0.5 * (a + b), b]
        })
        .collect();
    let space = build(&plane);
    assert_poses_are_whole(&space, &plane, "rotated 20 x 20 lattice");
}
