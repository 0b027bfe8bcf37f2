//! The demo's calisthenic sample poses and seeded random test poses.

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

/// SplitMix64, as `benches/splitmix.py` specifies it.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A float64 in `[0, 1)` from the top 53 bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// `count` poses drawn uniformly from the box of `region`'s DOF ranges (`min..max` per DOF),
/// reproducibly from `seed`: pose `i`, DOF `d` is draw `i * dofs + d` of SplitMix64.
pub fn random_poses(region: &Region, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64(seed);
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
        let mut rng = SplitMix64(0);
        assert_eq!(rng.next(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next(), 0x6E78_9E6A_A1B9_65F4);
    }
}
