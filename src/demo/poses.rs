//! The demo's calisthenic sample poses and seeded random test poses.

use crate::interp::SplitMix64;
use crate::rig::Region;

/// The sample poses as `(name, [shoulder_abduct, shoulder_flex, elbow_flex])` in degrees.
///
/// The rest pose, each DOF at its sculpting extreme (the elbow at 90° and fully bent), and
/// the combinations where the joints' correctives interact: raised or forward arm with a bent
/// elbow, and the diagonal of the shoulder's swing.
pub const SAMPLE_POSES: [(&str, [f64; 3]); 10] = [
    ("rest", [0.0, 0.0, 0.0]),
    ("elbow_90", [0.0, 0.0, 90.0]),
    ("elbow_145", [0.0, 0.0, 145.0]),
    ("abduct_90", [90.0, 0.0, 0.0]),
    ("flex_90", [0.0, 90.0, 0.0]),
    ("abduct_45_flex_45", [45.0, 45.0, 0.0]),
    ("abduct_90_elbow_90", [90.0, 0.0, 90.0]),
    ("flex_90_elbow_90", [0.0, 90.0, 90.0]),
    ("abduct_90_elbow_145", [90.0, 0.0, 145.0]),
    ("flex_90_elbow_145", [0.0, 90.0, 145.0]),
];

/// The seed of the demo's figure of merit (random poses in the DOF box).
pub const FIGURE_SEED: u64 = 20_260_314;

/// `count` poses drawn uniformly from the box of `region`'s DOF ranges (`min..max` per DOF),
/// reproducibly from `seed`: pose `i`, DOF `d` is draw `i * dofs + d` of SplitMix64.
pub fn random_poses(region: &Region, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            region
                .dofs
                .iter()
                .map(|d| d.min + (d.max - d.min) * rng.uniform())
                .collect()
        })
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_vector() {
        // First outputs of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }
}
