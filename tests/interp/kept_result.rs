//! A result kept from one query to the next (`PoseSpace::evaluate_into`, what a drag or a bake uses):
//! each query's weights and location exactly what a fresh `evaluate` gives, whatever the previous
//! query left in it (more than nine samples on, a pose outside the hull, an error).

use posespace::interp::{BuildOptions, Evaluation, Extrapolation, Locator, PoseSpace, SplitMix64};

/// A 3⁴ lattice: its hypercubes are co-spherical, so a pose inside one turns on its 16 corners (more
/// than the nine entries a result holds without the heap).
fn lattice_space(extrapolation: Extrapolation) -> PoseSpace {
    let samples: Vec<Vec<f64>> = (0..81)
        .map(|i| (0..4).map(|c| ((i / 3usize.pow(c)) % 3) as f64).collect())
        .collect();
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 2.0); 4]),
        extrapolation,
        rest: Some(40),
    };
    let space = PoseSpace::build(&samples, &options).unwrap();
    space.sanity_check().unwrap();
    space
}

#[test]
fn a_kept_result_gives_each_query_what_a_fresh_evaluation_does() {
    for extrapolation in [Extrapolation::Clamp, Extrapolation::Fade { radius: 0.5 }] {
        let space = lattice_space(extrapolation);
        let mut rng = SplitMix64::new(21);
        let mut kept = Evaluation::default();
        let (mut into_locator, mut fresh_locator) = (Locator::default(), Locator::default());
        let (mut many, mut outside, mut errors) = (0, 0, 0);
        for i in 0..600 {
            let pose: Vec<f64> = match i % 4 {
                // The middle of a hypercube: all 16 corners on.
                0 => (0..4)
                    .map(|_| 0.5 + (rng.next_u64() % 2) as f64 + 0.01 * rng.uniform())
                    .collect(),
                // Outside the lattice.
                1 => (0..4).map(|_| -1.0 + 4.0 * rng.uniform()).collect(),
                // A pose with a NaN.
                2 if i % 3 == 0 => vec![1.0, f64::NAN, 1.0, 1.0],
                _ => (0..4).map(|_| 2.0 * rng.uniform()).collect(),
            };
            let before = kept.clone();
            let fresh = space.evaluate(&pose, &mut fresh_locator);
            let into = space.evaluate_into(&pose, &mut into_locator, &mut kept);
            match fresh {
                Ok(fresh) => {
                    assert!(into.is_ok(), "pose {i} {pose:?}");
                    let bits = |e: &Evaluation| -> Vec<(usize, u64)> {
                        e.weights
                            .entries()
                            .iter()
                            .map(|&(s, w)| (s, w.to_bits()))
                            .collect()
                    };
                    assert_eq!(bits(&kept), bits(&fresh), "pose {i} {pose:?}");
                    assert_eq!(kept.location, fresh.location, "pose {i} {pose:?}");
                    many += usize::from(kept.weights.len() > 9);
                    outside += usize::from(pose.iter().any(|v| !(0.0..=2.0).contains(v)));
                }
                Err(error) => {
                    // The same error (compared as text: its value is a NaN, which equals nothing).
                    let into = into.expect_err("the kept path refuses the pose too");
                    assert_eq!(format!("{into:?}"), format!("{error:?}"), "pose {i}");
                    assert_eq!(kept, before, "an error leaves the kept result as it was");
                    errors += 1;
                }
            }
        }
        assert!(many > 100, "{many} results with more than nine samples on");
        assert!(
            outside > 100 && errors > 20,
            "{outside} outside, {errors} errors"
        );
    }
}
