//! Tests of the coverage analysis against figures worked out by hand.

use super::*;
use crate::interp::BuildOptions;

/// Rest at the centre of the box and one pose at each end of each axis: the cross-polytope, `1/d!` of
/// its bounding box.
fn cross_polytope(d: usize, ranges: &[(f64, f64)]) -> PoseSpace {
    let centre: Vec<f64> = ranges.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
    let mut samples = vec![centre.clone()];
    for c in 0..d {
        for end in [ranges[c].0, ranges[c].1] {
            let mut p = centre.clone();
            p[c] = end;
            samples.push(p);
        }
    }
    build(&samples, ranges)
}

fn build(samples: &[Vec<f64>], ranges: &[(f64, f64)]) -> PoseSpace {
    PoseSpace::build(
        samples,
        &BuildOptions {
            ranges: Some(ranges.to_vec()),
            ..BuildOptions::default()
        },
    )
    .unwrap()
}

fn unit(d: usize) -> Vec<(f64, f64)> {
    vec![(0.0, 1.0); d]
}

#[test]
fn wilson_interval_matches_published_values() {
    let (lo, hi) = wilson_interval(5, 10);
    assert!(
        (lo - 0.2366).abs() < 1e-4 && (hi - 0.7634).abs() < 1e-4,
        "{lo} {hi}"
    );
    let (lo, hi) = wilson_interval(0, 10);
    assert_eq!(lo, 0.0);
    assert!((hi - 0.2775).abs() < 1e-4, "{hi}");
    let (lo, hi) = wilson_interval(10, 10);
    assert!((lo - 0.7225).abs() < 1e-4 && hi == 1.0, "{lo} {hi}");
    assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
}

#[test]
fn cross_polytope_covers_one_over_d_factorial() {
    for (d, exact) in [(2, 0.5), (3, 1.0 / 6.0), (4, 1.0 / 24.0)] {
        let space = cross_polytope(d, &vec![(-1.0, 1.0); d]);
        let cov = coverage(&space, 20_000, 1);
        let (lo, hi) = cov.interval;
        assert!(
            lo <= exact && exact <= hi,
            "d = {d}: {exact} outside [{lo}, {hi}]"
        );
        assert!(hi - lo < 0.015, "d = {d}: interval [{lo}, {hi}] too wide");
        assert!(lo <= cov.fraction && cov.fraction <= hi);
        assert_eq!(cov.samples, 20_000);
        assert_eq!(cov.fraction, cov.inside as f64 / 20_000.0);
        // The exact hull volume, facet by facet, agrees with 1/d!.
        let grown = HullGeometry::new(&space);
        let centre = vec![0.5; d];
        let HullGeometry::Facets { planes, .. } = &grown else {
            panic!("full rank");
        };
        let factorial: f64 = (1..=d).map(|i| i as f64).product();
        let volume: f64 = planes
            .iter()
            .map(|(n, offset, _)| (offset - dot(n, &centre)).abs() / factorial)
            .sum();
        assert!((volume - exact).abs() < 1e-12, "d = {d}: volume {volume}");
    }
}

#[test]
fn worst_corner_of_the_cross_polytope_is_at_its_facet_distance() {
    // In normalised units the cross-polytope is |x - ½|₁ ≤ ½. The corner (1, ..., 1) is (½, ..., ½) from
    // the centre; its nearest facet is Σ(x_i - ½) = ½ with unit normal (1, ..., 1)/√d, so the distance is
    // (d/2 - 1/2)/√d = (d - 1)/(2√d); its foot (1/(2d), ...) from the centre lies inside that facet.
    for d in 2..=4 {
        let ranges: Vec<(f64, f64)> = (0..d).map(|c| (-10.0 * c as f64, 90.0)).collect();
        let space = cross_polytope(d, &ranges);
        let worst = coverage(&space, 10, 3).worst;
        let expected = (d as f64 - 1.0) / (2.0 * (d as f64).sqrt());
        assert!(
            (worst.distance - expected).abs() < 1e-9,
            "d = {d}: {} != {expected}",
            worst.distance
        );
        assert!(worst.normalized.iter().all(|&x| x == 0.0 || x == 1.0));
        // Every corner is equally bad: the first in corner order is reported, all at the minimum.
        assert!(worst.normalized.iter().all(|&x| x == 0.0));
        assert_eq!(worst.pose, ranges.iter().map(|r| r.0).collect::<Vec<_>>());
    }
}

#[test]
fn square_of_corner_poses_covers_everything() {
    let samples = vec![
        vec![0.0, 0.0],
        vec![90.0, 0.0],
        vec![0.0, 90.0],
        vec![90.0, 90.0],
    ];
    let space = build(&samples, &[(0.0, 90.0), (0.0, 90.0)]);
    let cov = coverage(&space, 5_000, 7);
    assert_eq!(cov.fraction, 1.0);
    assert_eq!(cov.inside, 5_000);
    assert!(cov.interval.0 > 0.999 && cov.interval.1 == 1.0);
    assert!(cov.worst.distance <= 1e-12);
    assert_eq!(cov.mean_distance, 0.0);
    assert_eq!(suggest_next_pose(&space, &[5.0, 5.0]), None);
}

#[test]
fn flat_sets_cover_nothing_and_name_the_far_corner() {
    // A triangle at twist 0 in a 3-DOF box: no volume. The farthest corner is (1, 1, 1): its foot on
    // the plane, (1, 1), is nearest to the edge x + y = 1 at (½, ½), so the distance is √(½ + 1).
    let samples = vec![
        vec![0.0, 0.0, 0.0],
        vec![90.0, 0.0, 0.0],
        vec![0.0, 90.0, 0.0],
    ];
    let ranges = [(0.0, 90.0), (0.0, 90.0), (0.0, 60.0)];
    let space = build(&samples, &ranges);
    assert_eq!(space.rank(), 2);
    let cov = coverage(&space, 2_000, 11);
    assert_eq!(cov.inside, 0);
    assert_eq!(cov.fraction, 0.0);
    assert!(cov.interval.1 < 0.002);
    assert!((cov.worst.distance - 1.5f64.sqrt()).abs() < 1e-9);
    assert_eq!(cov.worst.pose, [90.0, 90.0, 60.0]);
    assert!(cov.mean_distance > 0.0);
    // One sample: the farthest corner is the opposite one.
    let one = build(&[vec![0.0, 0.0, 0.0]], &ranges);
    let cov = coverage(&one, 100, 11);
    assert_eq!(cov.inside, 0);
    assert!((cov.worst.distance - 3f64.sqrt()).abs() < 1e-12);
    assert_eq!(cov.worst.pose, [90.0, 90.0, 60.0]);
}

#[test]
fn the_same_seed_gives_the_same_coverage() {
    let space = cross_polytope(3, &unit(3));
    let a = coverage(&space, 3_000, 42);
    assert_eq!(a, coverage(&space, 3_000, 42));
    assert_ne!(a.inside, coverage(&space, 3_000, 43).inside);
    let none = coverage(&space, 0, 42);
    assert_eq!((none.fraction, none.interval), (0.0, (0.0, 1.0)));
    assert_eq!(none.worst, a.worst);
}

#[test]
fn added_volume_of_a_corner_is_the_triangle_it_adds() {
    // The diamond of d = 2 and the corner (1, 1): it sees the edge (1, ½)-(½, 1) and adds the triangle
    // with it, of area ⅛.
    let space = cross_polytope(2, &unit(2));
    let geometry = HullGeometry::new(&space);
    assert!((geometry.added_volume(&[1.0, 1.0]) - 0.125).abs() < 1e-12);
    assert_eq!(geometry.added_volume(&[0.5, 0.5]), 0.0);
    // (1, ¾) sees only the edge (1, ½)-(½, 1) (it lies inside the line x - y = ½ of the other edge
    // through (1, ½)) and adds ½·|det((0, -¼), (-½, ¼))| = 1/16.
    assert!((geometry.added_volume(&[1.0, 0.75]) - 0.0625).abs() < 1e-12);
}

#[test]
fn no_point_of_the_box_adds_more_than_the_best_corner() {
    // The shadow-system argument, checked: random candidates never beat the best corner.
    let mut rng = SplitMix64::new(5);
    let samples: Vec<Vec<f64>> = (0..12)
        .map(|_| (0..3).map(|_| 0.2 + 0.6 * rng.uniform()).collect())
        .collect();
    let space = build(&samples, &unit(3));
    let geometry = HullGeometry::new(&space);
    let best = corners(3)
        .map(|u| geometry.added_volume(&u))
        .fold(0.0, f64::max);
    for _ in 0..2_000 {
        let u: Vec<f64> = (0..3).map(|_| rng.uniform()).collect();
        assert!(geometry.added_volume(&u) <= best + 1e-12);
    }
}

fn with(samples: &[Vec<f64>], pose: &[f64]) -> Vec<Vec<f64>> {
    let mut more = samples.to_vec();
    more.push(pose.to_vec());
    more
}

#[test]
fn sculpting_the_suggestion_raises_the_coverage_by_its_gain() {
    let ranges = [(-37.0, 52.0), (0.0, 90.0), (0.0, 145.0)];
    let centre: Vec<f64> = ranges.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
    let mut samples = vec![centre.clone()];
    for c in 0..3 {
        for end in [ranges[c].0, ranges[c].1] {
            let mut p = centre.clone();
            p[c] = end;
            samples.push(p);
        }
    }
    let space = build(&samples, &ranges);
    let before = coverage(&space, 40_000, 9);
    let s = suggest_next_pose(&space, &[5.0, 5.0, 5.0]).unwrap();
    // Snapped inward to multiples of 5: -37 -> -35, 52 -> 50; 0, 90 and 145 stay.
    for (c, v) in s.pose.iter().enumerate() {
        assert!(
            (v / 5.0 - (v / 5.0).round()).abs() < 1e-9,
            "{v} is not a multiple of 5"
        );
        assert!(*v >= ranges[c].0 && *v <= ranges[c].1);
    }
    assert!(s.distance > 0.0 && s.added_coverage > 0.0);
    let after_space = build(&with(&samples, &s.pose), &ranges);
    let after = coverage(&after_space, 40_000, 9);
    assert!(after.fraction > before.fraction);
    let gain = after.fraction - before.fraction;
    assert!(
        (gain - s.added_coverage).abs() < 0.01,
        "gain {gain} vs predicted {}",
        s.added_coverage
    );
    // The exact gain: the hull grows by exactly what the suggestion said.
    let grown = HullGeometry::new(&after_space);
    let old = HullGeometry::new(&space);
    let volume = |g: &HullGeometry| match g {
        HullGeometry::Facets { planes, .. } => planes
            .iter()
            .map(|(n, o, _)| (o - dot(n, &[0.5, 0.5, 0.5])).abs() / 6.0)
            .sum::<f64>(),
        _ => panic!("full rank"),
    };
    assert!((volume(&grown) - volume(&old) - s.added_coverage).abs() < 1e-12);
    // Without snapping the suggestion is a corner of the box.
    let exact = suggest_next_pose(&space, &[]).unwrap();
    assert!(exact.normalized.iter().all(|&x| x == 0.0 || x == 1.0));
    assert!(exact.added_coverage >= s.added_coverage);
}

#[test]
fn a_flat_set_is_lifted_by_the_farthest_pose() {
    let samples = vec![
        vec![0.0, 0.0, 0.0],
        vec![90.0, 0.0, 0.0],
        vec![0.0, 90.0, 0.0],
        vec![90.0, 90.0, 0.0],
    ];
    let ranges = [(0.0, 90.0), (0.0, 90.0), (0.0, 60.0)];
    let space = build(&samples, &ranges);
    let s = suggest_next_pose(&space, &[5.0, 5.0, 5.0]).unwrap();
    // The square at twist 0 plus any pose at twist 60 is a pyramid of volume 1 · 1 / 3.
    assert_eq!(s.pose[2], 60.0);
    assert!((s.added_coverage - 1.0 / 3.0).abs() < 1e-12);
    let after = coverage(&build(&with(&samples, &s.pose), &ranges), 20_000, 2);
    let (lo, hi) = after.interval;
    assert!(lo <= 1.0 / 3.0 && 1.0 / 3.0 <= hi, "[{lo}, {hi}]");
    // Two samples (a segment) in 3 DOFs: no gain possible; the farthest corner is proposed.
    let segment = build(&samples[..2], &ranges);
    let s = suggest_next_pose(&segment, &[]).unwrap();
    assert_eq!(s.added_coverage, 0.0);
    assert!((s.distance - coverage(&segment, 1, 0).worst.distance).abs() < 1e-12);
}

#[test]
fn a_snapped_corner_that_is_already_covered_falls_back_to_the_exact_corner() {
    // Samples at the snapped corners (multiples of 10 inside 1..99): the snapped box is covered, the
    // slivers to the true corners are not.
    let samples = vec![
        vec![10.0, 10.0],
        vec![90.0, 10.0],
        vec![10.0, 90.0],
        vec![90.0, 90.0],
    ];
    let ranges = [(1.0, 99.0), (1.0, 99.0)];
    let space = build(&samples, &ranges);
    let s = suggest_next_pose(&space, &[10.0, 10.0]).unwrap();
    assert!(
        s.pose.iter().all(|&v| v == 1.0 || v == 99.0),
        "{:?}",
        s.pose
    );
    assert!(s.added_coverage > 0.0);
}

#[test]
fn one_dof_prediction_equals_the_coverage_after_sculpting_it() {
    // The editor's first state for a 1-DOF region: the rest pose alone. The suggestion used to say
    // "adds 0.0 %" and sculpting it then covered the whole segment.
    for (ranges, rest, expected) in [
        ([(0.0, 90.0)], 0.0, 1.0),
        ([(-90.0, 90.0)], 0.0, 0.5),
        ([(-37.0, 52.0)], 10.0, (10.0 + 35.0) / 89.0),
    ] {
        let samples = vec![vec![rest]];
        let space = build(&samples, &ranges);
        let before = coverage(&space, 20_000, 3);
        assert_eq!(before.fraction, 0.0);
        let s = suggest_next_pose(&space, &[5.0]).unwrap();
        assert!(
            (s.added_coverage - expected).abs() < 1e-12,
            "{ranges:?}: predicted {} for {:?}, expected {expected}",
            s.added_coverage,
            s.pose
        );
        let after = coverage(&build(&with(&samples, &s.pose), &ranges), 20_000, 3);
        let (lo, hi) = after.interval;
        assert!(
            lo <= s.added_coverage && s.added_coverage <= hi,
            "{ranges:?}: predicted {} outside measured [{lo}, {hi}]",
            s.added_coverage
        );
        // And the second step: from the segment, the prediction still matches.
        let grown = build(&with(&samples, &s.pose), &ranges);
        if let Some(next) = suggest_next_pose(&grown, &[5.0]) {
            let third = coverage(
                &build(&with(&with(&samples, &s.pose), &next.pose), &ranges),
                20_000,
                3,
            );
            let gain = third.fraction - after.fraction;
            assert!(
                (gain - next.added_coverage).abs() < 0.02,
                "{ranges:?}: second gain {gain} vs predicted {}",
                next.added_coverage
            );
        }
    }
}
