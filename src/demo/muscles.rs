//! Muscle volume of the reference deformer: a biceps that bulges as the elbow flexes and a
//! deltoid that bunches up as the shoulder swings.
//!
//! Both are rest-space radial offsets in the shoulder's rest frame (`(a, y, z)`, see
//! [`super::shape`]), applied before the joints bend, and both vanish at rest.

use glam::DVec3;

/// Peak biceps bulge at full flexion (180°; about 9.5 mm at 145°), metres.
const BICEPS_MAX: f64 = 0.010;
/// Centre and half-length of the biceps along the upper arm, metres from the shoulder.
const BICEPS_AT: (f64, f64) = (0.15, 0.11);
/// Peak deltoid bulge at a 180° swing, metres.
const DELTOID_MAX: f64 = 0.012;
/// Centre and half-length of the deltoid, metres from the shoulder.
const DELTOID_AT: (f64, f64) = (0.05, 0.09);

/// `(1 − u²)³` inside `|u| < 1`, else 0: a C² bump.
fn bump(u: f64) -> f64 {
    let s = 1.0 - u * u;
    if s > 0.0 { s * s * s } else { 0.0 }
}

/// The radial offset of the rest point `q` (shoulder rest frame) for elbow flexion
/// `elbow` and shoulder swing angle `swing` (radians).
///
/// The biceps sits on the front (local −Z, the side the forearm folds towards), the deltoid
/// on top (local +Y); each grows like `(1 − cos angle) / 2`, which is smooth in the DOFs.
pub(crate) fn bulge(q: DVec3, elbow: f64, swing: f64) -> DVec3 {
    let offset = DVec3::new(0.0, q.y, q.z);
    let Some(radial) = offset.try_normalize() else {
        return DVec3::ZERO;
    };
    let biceps = {
        let front = 0.5 * (1.0 - radial.z);
        BICEPS_MAX
            * 0.5
            * (1.0 - elbow.cos())
            * bump((q.x - BICEPS_AT.0) / BICEPS_AT.1)
            * front.powi(6)
    };
    let deltoid = {
        let top = 0.5 * (1.0 + radial.y);
        DELTOID_MAX
            * 0.5
            * (1.0 - swing.cos())
            * bump((q.x - DELTOID_AT.0) / DELTOID_AT.1)
            * top.powi(3)
    };
    radial * (biceps + deltoid)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn bulges_grow_with_flexion_and_vanish_at_rest() {
        let front = DVec3::new(0.15, 0.0, -0.045);
        assert_eq!(bulge(front, 0.0, 0.0), DVec3::ZERO);
        let half = bulge(front, 90f64.to_radians(), 0.0).length();
        let full = bulge(front, 145f64.to_radians(), 0.0).length();
        assert!(half > 0.004 && full > half && full < 0.01, "{half} {full}");
        let back = DVec3::new(0.15, 0.0, 0.045);
        assert!(bulge(back, 145f64.to_radians(), 0.0).length() < 1e-6);
        let top = DVec3::new(0.05, 0.056, 0.0);
        assert!(bulge(top, 0.0, 90f64.to_radians()).y > 0.005);
    }
}
