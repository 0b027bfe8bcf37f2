//! Skin weights of the demo arm: smooth two-joint blends across each joint.
//!
//! The blend widths are those a rigger would paint on a real arm (14 cm across the
//! shoulder, 10 cm across the elbow), wide enough that plain linear-blend skinning shows its
//! known faults: the shoulder collapses when raised, the elbow loses volume and its inside
//! folds through itself when bent far.

use super::rig::{FOREARM, UPPER_ARM};

/// Centre and half-width of the root → shoulder blend, metres along the bone.
const SHOULDER_BLEND: (f64, f64) = (0.0, 0.07);
/// Centre and half-width of the shoulder → elbow blend.
const ELBOW_BLEND: (f64, f64) = (UPPER_ARM, 0.05);
/// Centre and half-width of the elbow → wrist blend.
const WRIST_BLEND: (f64, f64) = (UPPER_ARM + FOREARM, 0.03);

/// Skin slots (indices into the skin's joint list).
const ROOT: u16 = 0;
const SHOULDER: u16 = 1;
const ELBOW: u16 = 2;
const WRIST: u16 = 3;

fn smoothstep(a: f64, (centre, half): (f64, f64)) -> f64 {
    let u = ((a - centre + half) / (2.0 * half)).clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// `JOINTS_0` / `WEIGHTS_0` of a vertex at `a` metres along the bone from the shoulder.
pub(crate) fn influences(a: f64) -> ([u16; 4], [f32; 4]) {
    let (from, to, t) = if a < 0.5 * UPPER_ARM {
        (ROOT, SHOULDER, smoothstep(a, SHOULDER_BLEND))
    } else if a < UPPER_ARM + 0.5 * FOREARM {
        (SHOULDER, ELBOW, smoothstep(a, ELBOW_BLEND))
    } else {
        (ELBOW, WRIST, smoothstep(a, WRIST_BLEND))
    };
    if t <= 0.0 {
        ([from, 0, 0, 0], [1.0, 0.0, 0.0, 0.0])
    } else if t >= 1.0 {
        ([to, 0, 0, 0], [1.0, 0.0, 0.0, 0.0])
    } else {
        let w = t as f32;
        ([from, to, 0, 0], [1.0 - w, w, 0.0, 0.0])
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn blends_are_smooth_and_normalised() {
        assert_eq!(influences(-0.2), ([ROOT, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]));
        assert_eq!(
            influences(0.15),
            ([SHOULDER, 0, 0, 0], [1.0, 0.0, 0.0, 0.0])
        );
        let (j, w) = influences(UPPER_ARM);
        assert_eq!(j[..2], [SHOULDER, ELBOW]);
        assert!((w[0] - 0.5).abs() < 1e-6);
        for k in 0..=700 {
            let (_, w) = influences(-0.15 + f64::from(k) * 0.001);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        }
    }
}
