//! The benchmark inputs are bit-identical to the ones `benches/scipy_reference.py` times.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

#[path = "../../benches/inputs.rs"]
#[allow(dead_code)]
mod inputs;

#[test]
fn splitmix_matches_the_published_reference_values() {
    let mut rng = inputs::SplitMix64::new(1234567);
    let values: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
    assert_eq!(
        values,
        [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423
        ]
    );
    let mut rng = inputs::SplitMix64::new(1);
    assert_eq!(rng.uniform(), 0.5665615751722809);
}

#[test]
fn sets_and_queries_match_the_python_generator() {
    // Printed by `python3 benches/splitmix.py`.
    let set = inputs::build_set(2, 10);
    assert_eq!(set[0], [0.20928450291556167, 0.5964966505101287]);
    let q = inputs::query_batch(&set, 10_000);
    assert_eq!(q[..2], [0.5848770288263179, 0.4708825694415435]);
    let set = inputs::build_set(6, 200);
    let q = inputs::query_batch(&set, 10_000);
    assert_eq!(
        q[..6],
        [
            0.4780847380647719,
            0.4556128873349839,
            0.456149158117463,
            0.5233109417865283,
            0.6657103037980705,
            0.6130843723951359
        ]
    );
}
