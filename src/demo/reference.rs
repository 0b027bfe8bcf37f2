//! The reference deformer: where a better rig than linear-blend skinning puts every vertex.
//!
//! It uses the skeleton's joint frames but never the skin weights. Per vertex (rest position
//! `v`, in the shoulder's rest frame):
//!
//! 1. volume: `v' = v + muscles(v) + displaced(v)`: a biceps bulge with elbow flexion, a
//!    deltoid bulge with shoulder swing, and at each joint the flesh its bend squeezes out of
//!    the crease, pushed onto the inner side and the flanks (`∝ 2·tan(φ/2) − φ`);
//! 2. elbow: `v'` bent about the elbow by [`super::bend`] in the elbow's bending plane
//!    (upper-arm space, as if the shoulder were at rest), the offset along the bend's hinge
//!    axis widened where the bend squeezes the sleeve (flesh pushed sideways);
//! 3. shoulder: the same bend about the shoulder with the swing's axis and angle, applied to
//!    `v'`; the elbow's displacement `e − v'` rides along, turned by the shoulder bend's local
//!    rotation at `v'`. Where the shoulder bend is rigid this is exactly the upper arm's
//!    transform applied to step 2.
//!
//! At rest every step is the identity; the result is C¹ in the DOFs (a test checks). Outside
//! the joints' windows each vertex moves rigidly with its bone, exactly as the skeleton says,
//! so the correctives it implies are local to the joints. The windows grow with the mitre
//! depth `h·tan(φ/2)`: at full elbow flexion the inner side's window spans most of both
//! limbs, as a tube that thick really presses together over that length.
//!
//! Volume change against the rest mesh (LBS in brackets): within ±0.6 % (−1.2 … −4.6 %)
//! at every 90° sample, −1.7 … −2.1 % (−2.2 … −5.6 %) at full flexion.

use glam::{DQuat, DVec3};

use super::bend::{BendShape, bend, spread};
use super::muscles::bulge;
use super::rig::{PoseFrames, UPPER_ARM};

/// How the elbow bends: a tight fillet (a fairly pointed elbow) and a crease inside.
const ELBOW: BendShape = BendShape {
    fillet: 0.015,
    window: 0.03,
    window_growth: 1.7,
    crease_softness: 0.006,
    window_h_cap: 0.06,
};

/// How the shoulder bends: a rounder fillet (the armpit) and a wider window; no cap, as the
/// torso stub is the shoulder's own proximal side.
const SHOULDER: BendShape = BendShape {
    fillet: 0.03,
    window: 0.04,
    window_growth: 1.7,
    crease_softness: 0.008,
    window_h_cap: 1.0,
};

/// Displaced flesh around a joint: peak radial offset per unit of `2·tan(φ/2) − φ` (metres),
/// the leading term of the volume that the mitre contact squeezes out, and the half-length
/// of the bulge along the bones.
const ELBOW_DISPLACED: (f64, f64) = (0.0030, 0.14);
/// See [`ELBOW_DISPLACED`].
const SHOULDER_DISPLACED: (f64, f64) = (0.0080, 0.14);

/// Exponent of the sideways spread: where the bend compresses the sleeve's neutral line to
/// `s` of its length, the section widens along the hinge axis by `s^-γ` (see
/// [`super::bend::spread`]).
const SPREAD: f64 = 0.35;

/// One joint's bend in its own frame: swing axis `axis` (unit, perpendicular to the bone
/// X), angle `phi`.
struct JointBend<'a> {
    shape: &'a BendShape,
    displaced: (f64, f64),
    axis: DVec3,
    inward: DVec3,
    phi: f64,
}

impl<'a> JointBend<'a> {
    fn new(shape: &'a BendShape, displaced: (f64, f64), swing: DVec3) -> Self {
        let phi = swing.length();
        let axis = if phi > 0.0 { swing / phi } else { DVec3::Z };
        Self {
            shape,
            displaced,
            axis,
            inward: axis.cross(DVec3::X),
            phi,
        }
    }

    /// The rest-space offset of `q` (joint frame) by the flesh the bend displaces: radial,
    /// on the inner side and the flanks (none on the outside, over the bone), fading along the
    /// bones. Vanishes at rest and grows like φ³ for small angles, so it is smooth in the DOFs.
    fn displaced(&self, q: DVec3) -> DVec3 {
        let (gain, length) = self.displaced;
        let Some(radial) = DVec3::new(0.0, q.y, q.z).try_normalize() else {
            return DVec3::ZERO;
        };
        let amount = gain * (2.0 * (0.5 * self.phi).tan() - self.phi);
        let along = 1.0 - (q.x / length).powi(2);
        if amount <= 0.0 || along <= 0.0 {
            return DVec3::ZERO;
        }
        let across = radial.dot(self.inward);
        radial * (amount * along.powi(3) * (1.0 - across * across))
    }

    /// The bent position of `q` (joint frame, joint at the origin) and the local rotation.
    fn apply(&self, q: DVec3) -> (DVec3, DQuat) {
        if self.phi <= 0.0 {
            return (q, DQuat::IDENTITY);
        }
        let h = q.dot(self.inward);
        let side = q - q.x * DVec3::X - h * self.inward;
        let p = bend(self.shape, self.phi, q.x, h);
        let spread = spread(self.shape, self.phi, q.x, SPREAD);
        let posed = p.x * DVec3::X + p.h * self.inward + spread * side;
        (posed, DQuat::from_axis_angle(self.axis, p.angle))
    }
}

/// The reference deformer of the demo arm.
#[derive(Clone, Debug)]
pub(crate) struct Reference {
    /// Rest positions in the shoulder's rest frame.
    local: Vec<DVec3>,
}

impl Reference {
    /// A reference for rest positions `local` (shoulder rest frame).
    pub(crate) fn new(local: Vec<DVec3>) -> Self {
        Self { local }
    }

    /// World positions in the pose of `frames`.
    pub(crate) fn positions(&self, frames: &PoseFrames) -> Vec<DVec3> {
        let swing = frames.shoulder_swing;
        let shoulder = JointBend::new(&SHOULDER, SHOULDER_DISPLACED, swing);
        let elbow = JointBend::new(
            &ELBOW,
            ELBOW_DISPLACED,
            DVec3::new(0.0, frames.elbow_angle, 0.0),
        );
        let base = frames.shoulder_base;
        let elbow_at = DVec3::new(UPPER_ARM, 0.0, 0.0);
        self.local
            .iter()
            .map(|&v| {
                let muscled = v
                    + bulge(v, frames.elbow_angle, swing.length())
                    + elbow.displaced(v - elbow_at)
                    + shoulder.displaced(v);
                let (bent, _) = elbow.apply(muscled - elbow_at);
                let elbow_moved = bent + elbow_at - muscled;
                let (at_shoulder, turn) = shoulder.apply(muscled);
                base.transform_point3(at_shoulder + turn * elbow_moved)
            })
            .collect()
    }
}
