//! The pose-space view's slice: its classification of grid cells agrees with `PoseSpace::evaluate`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::demo::DEMO_PROJECT_JSON;
use posespace::interp::{
    BuildOptions, Evaluation, Location, Locator, PoseSpace, Slice, SliceSpec, hull_section,
};
use posespace::rig::{RegionSpace, parse_project};
use std::path::Path;

fn demo() -> RegionSpace {
    let project = parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).unwrap();
    let shapes = project.driven_shapes();
    RegionSpace::build(&project.regions[0], &shapes).unwrap()
}

/// A deterministic pseudo-random generator (xorshift), so the sets are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_space(d: usize, n: usize, seed: u64) -> PoseSpace {
    let mut rng = Rng(seed);
    let samples: Vec<Vec<f64>> = (0..n)
        .map(|_| (0..d).map(|_| rng.next()).collect())
        .collect();
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 1.0); d]),
        ..BuildOptions::default()
    };
    PoseSpace::build(&samples, &options).unwrap()
}

/// The samples that simplex `s`'s vertices stand for (virtual vertices share their weight).
fn samples_of(space: &PoseSpace, s: usize) -> Vec<usize> {
    let mut out = Vec::new();
    for v in space.simplex(s).vertices {
        if v < space.num_samples() {
            out.push(v);
        } else {
            let members = space.virtual_vertex(v - space.num_samples());
            out.extend(members.iter().map(|&m| m as usize));
        }
    }
    out
}

/// Checks cell `(col, row)` of `slice` against a fresh evaluation of its pose.
fn check_cell(space: &PoseSpace, slice: &Slice, col: usize, row: usize) -> Location {
    let u = slice.spec().cell_pose(col, row);
    let pose = space.denormalize(&u);
    let Evaluation { weights, location } = space.evaluate(&pose, &mut Locator::default()).unwrap();
    let cell = slice.cell(col, row).unwrap();
    match (cell, location) {
        (Location::Inside { simplex }, Location::Inside { .. }) => {
            // On a face shared by two simplices either may be found; the weights must live on this one.
            let allowed = samples_of(space, simplex);
            for &(sample, w) in weights.entries() {
                assert!(
                    allowed.contains(&sample) || w < 1e-9,
                    "cell ({col}, {row}) in simplex {simplex}, but sample {sample} has weight {w}"
                );
            }
        }
        (Location::Outside { distance: a, .. }, Location::Outside { distance: b, .. }) => assert!(
            (a - b).abs() < 1e-9,
            "cell ({col}, {row}): distance {a} vs {b}"
        ),
        (a, b) => panic!("cell ({col}, {row}): slice {a:?}, evaluate {b:?}"),
    }
    cell
}

fn check_every(space: &PoseSpace, slice: &Slice, step: usize) -> (usize, usize) {
    let [cols, rows] = slice.spec().size;
    let (mut inside, mut outside) = (0, 0);
    for row in (0..rows).step_by(step) {
        for col in (0..cols).step_by(step) {
            match check_cell(space, slice, col, row) {
                Location::Inside { .. } => inside += 1,
                _ => outside += 1,
            }
        }
    }
    (inside, outside)
}

#[test]
fn demo_slices_agree_with_evaluate() {
    let region = demo();
    let space = &region.space;
    for (origin, axes) in [
        (vec![0.0, 0.0, 0.0], [0, 1]),
        (vec![0.3, 0.2, 0.5], [0, 1]),
        (vec![0.3, 0.2, 0.5], [2, 0]),
        (vec![0.5, 0.5, 0.9], [1, 2]),
    ] {
        let spec = SliceSpec {
            origin,
            axes,
            window: [(-0.1, 1.1), (-0.1, 1.1)],
            size: [64, 48],
        };
        let slice = Slice::classify(space, spec).unwrap();
        let (inside, outside) = check_every(space, &slice, 3);
        assert!(
            inside > 0 && outside > 0,
            "{inside} inside, {outside} outside"
        );
    }
}

#[test]
fn a_2d_cell_is_inside_the_simplex_that_holds_it() {
    // Two triangles of the unit square split along the diagonal from (0, 0) to (1, 1).
    let samples = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let space = PoseSpace::build(&samples, &BuildOptions::default()).unwrap();
    let spec = SliceSpec {
        origin: vec![0.0, 0.0],
        axes: [0, 1],
        window: [(-0.5, 1.5), (-0.5, 1.5)],
        size: [20, 20],
    };
    let slice = Slice::classify(&space, spec).unwrap();
    // Cell (12, 6) has centre (0.75, 0.15): below the diagonal, in the triangle with sample 1.
    let Some(Location::Inside { simplex }) = slice.cell(12, 6) else {
        panic!("{:?}", slice.cell(12, 6));
    };
    let vertices = space.simplex(simplex).vertices;
    assert!(
        vertices.contains(&1) && !vertices.contains(&3),
        "{vertices:?}"
    );
    check_cell(&space, &slice, 12, 6);
    // Cell (2, 10) has centre (-0.25, 0.55): outside, 0.25 from the left edge.
    let Some(Location::Outside { distance, .. }) = slice.cell(2, 10) else {
        panic!("{:?}", slice.cell(2, 10));
    };
    assert!((distance - 0.25).abs() < 1e-12, "{distance}");
    // Cell (19, 19) has centre (1.45, 1.45): outside the corner (1, 1).
    let Some(Location::Outside { distance, .. }) = slice.cell(19, 19) else {
        panic!();
    };
    assert!((distance - 0.45 * 2f64.sqrt()).abs() < 1e-12, "{distance}");
    let (inside, outside) = check_every(&space, &slice, 1);
    assert_eq!(inside + outside, 400);
    assert_eq!(inside, 100, "a quarter of the window is the square");
}

#[test]
fn a_6d_slice_agrees_with_evaluate() {
    let space = random_space(6, 200, 0x9e37_79b9_7f4a_7c15);
    let spec = SliceSpec {
        origin: vec![0.5; 6],
        axes: [1, 4],
        window: [(0.0, 1.0), (0.0, 1.0)],
        size: [40, 40],
    };
    let slice = Slice::classify(&space, spec).unwrap();
    let (inside, outside) = check_every(&space, &slice, 3);
    assert!(
        inside > 0 && outside > 0,
        "{inside} inside, {outside} outside"
    );
}

#[test]
fn the_hull_section_separates_inside_from_outside_cells() {
    // Every segment of the section borders inside cells on one side and outside ones on the other:
    // probe just off its midpoint both ways.
    let region = demo();
    let space = &region.space;
    let origin = vec![0.3, 0.2, 0.5];
    let segments = hull_section(space, &origin, [0, 2]);
    assert!(segments.len() >= 3, "{segments:?}");
    for [p, q] in segments {
        let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let len = dx.hypot(dy);
        let normal = [-dy / len * 1e-4, dx / len * 1e-4];
        let at = |sign: f64| {
            let mut u = origin.clone();
            u[0] = mid[0] + sign * normal[0];
            u[2] = mid[1] + sign * normal[1];
            matches!(
                space.locate_normalized(&u, &mut Locator::default()),
                Location::Inside { .. }
            )
        };
        assert_ne!(at(1.0), at(-1.0), "segment {p:?}-{q:?} does not separate");
    }
}
