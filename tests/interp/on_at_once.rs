//! Item 9 of issue 13: how many shapes are on at once. Not `d + 1` in general: the weights of a pose
//! come from the poses of the one Delaunay cell whose symmetric split holds it (or holds its nearest
//! hull point), so a co-spherical cell of `m` poses can turn all `m` on through its centroid.

use posespace::interp::{BuildOptions, Location, Locator, PoseSpace, SplitMix64};

fn corners_of_a_box_and_rest(d: usize) -> Vec<Vec<f64>> {
    let mut samples = vec![vec![0.0; d]];
    for bits in 0..(1u32 << d) {
        samples.push(
            (0..d)
                .map(|c| if bits >> c & 1 == 1 { 90.0 } else { -90.0 })
                .collect(),
        );
    }
    samples
}

fn grid(d: usize, per_axis: usize) -> Vec<Vec<f64>> {
    let mut samples = Vec::new();
    let total = per_axis.pow(d as u32);
    for mut i in 0..total {
        let mut p = Vec::with_capacity(d);
        for _ in 0..d {
            p.push((i % per_axis) as f64 * 45.0);
            i /= per_axis;
        }
        samples.push(p);
    }
    samples
}

/// Checks, for seeded random queries (inside and outside the hull) and for every cell's centroid, that
/// the shapes on are poses of the cell the pose landed in; returns the most on at once.
fn most_on_at_once(samples: &[Vec<f64>], lo: f64, hi: f64) -> (usize, usize) {
    let space = PoseSpace::build(samples, &BuildOptions::default()).unwrap();
    space.sanity_check().unwrap();
    let d = space.dim();
    let cells = space.cells();
    let largest_cell = cells.iter().map(Vec::len).max().unwrap();
    let mut locator = Locator::default();
    let mut queries: Vec<Vec<f64>> = cells
        .iter()
        .map(|cell| {
            (0..d)
                .map(|c| cell.iter().map(|&s| samples[s][c]).sum::<f64>() / cell.len() as f64)
                .collect()
        })
        .collect();
    let mut rng = SplitMix64::new(9);
    for _ in 0..2000 {
        queries.push((0..d).map(|_| lo + (hi - lo) * rng.uniform()).collect());
    }
    let mut most = 0;
    for q in &queries {
        let e = space.evaluate(q, &mut locator).unwrap();
        let simplex = match e.location {
            Location::Inside { simplex } | Location::Outside { simplex, .. } => simplex,
            Location::Single => unreachable!("many samples"),
        };
        let cell = &cells[space.simplex(simplex).cell];
        let on: Vec<usize> = e
            .weights
            .entries()
            .iter()
            .filter(|e| e.1 > 0.0)
            .map(|e| e.0)
            .collect();
        assert!(
            on.iter().all(|s| cell.contains(s)),
            "{q:?}: shapes {on:?} outside its cell {cell:?}"
        );
        most = most.max(on.len());
    }
    (most, largest_cell)
}

#[test]
fn the_corners_of_a_six_dimensional_box_and_rest_turn_on_up_to_33() {
    let samples = corners_of_a_box_and_rest(6);
    let (most, largest_cell) = most_on_at_once(&samples, -120.0, 120.0);
    // Each cell is rest and the 32 corners of one 5-face of the box.
    assert_eq!(largest_cell, 33);
    assert_eq!(
        most, 33,
        "at the centroid of a cell, every pose of it is on"
    );
    assert!(most > 6 + 1, "so `d + 1` is not a bound");
}

#[test]
fn a_grid_of_three_per_axis_in_four_dofs_turns_on_up_to_16() {
    let samples = grid(4, 3);
    let (most, largest_cell) = most_on_at_once(&samples, -20.0, 110.0);
    // Each cell is a unit box of the grid: 2^4 poses.
    assert_eq!(largest_cell, 16);
    assert_eq!(most, 16);
}

#[test]
fn in_general_position_at_most_d_plus_one_are_on() {
    let mut rng = SplitMix64::new(3);
    let samples: Vec<Vec<f64>> = (0..30)
        .map(|_| (0..4).map(|_| -90.0 + 180.0 * rng.uniform()).collect())
        .collect();
    let (most, largest_cell) = most_on_at_once(&samples, -120.0, 120.0);
    assert_eq!(largest_cell, 5);
    assert!(most <= 5, "{most}");
}

#[test]
fn the_readme_states_the_true_bound() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        !readme.contains("at most `d + 1` shapes are on at once"),
        "the old, wrong guarantee"
    );
    assert!(readme.contains("the poses of one Delaunay cell"));
    assert!(readme.contains("33 for the 64 corners of a 6-D box"));
}
