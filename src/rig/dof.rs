//! Degrees of freedom: which joint rotation axis a pose-space coordinate drives, and the rotation math
//! both ways (DOF values → joint rotation for posing, joint rotation → DOF values for baking).
//!
//! Hinges use Euler channels about the joint's local axes with the joint's rotation order. Ball joints
//! use a swing-twist decomposition about the bone axis (local X): Euler angles on ball joints flip and
//! pop near gimbal lock, and the correctives they drive pop with them.

use glam::{EulerRot, Quat, Vec3};
use serde::{Deserialize, Serialize};

/// The rotation a DOF measures, in the joint's local frame (relative to its rest orientation), degrees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Euler rotation about local X.
    RotateX,
    /// Euler rotation about local Y.
    RotateY,
    /// Euler rotation about local Z.
    RotateZ,
    /// Swing about local Y (the Y part of the swing's rotation vector), for ball joints.
    SwingY,
    /// Swing about local Z (the Z part of the swing's rotation vector), for ball joints.
    SwingZ,
    /// Twist about the bone axis, local X, for ball joints.
    TwistX,
}

impl Channel {
    /// Every channel, in a stable order.
    pub const ALL: [Channel; 6] = [
        Channel::RotateX,
        Channel::RotateY,
        Channel::RotateZ,
        Channel::SwingY,
        Channel::SwingZ,
        Channel::TwistX,
    ];

    /// Whether the channel belongs to the swing-twist family (the others are Euler).
    pub fn is_swing_twist(self) -> bool {
        matches!(self, Channel::SwingY | Channel::SwingZ | Channel::TwistX)
    }

    /// The name used in project files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Channel::RotateX => "rotate_x",
            Channel::RotateY => "rotate_y",
            Channel::RotateZ => "rotate_z",
            Channel::SwingY => "swing_y",
            Channel::SwingZ => "swing_z",
            Channel::TwistX => "twist_x",
        }
    }
}

/// The order Euler rotations are applied in, named as in Maya: `Xyz` rotates about X first, then Y,
/// then Z (all about the parent-aligned rest axes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotationOrder {
    /// X, then Y, then Z.
    #[default]
    Xyz,
    /// X, then Z, then Y.
    Xzy,
    /// Y, then X, then Z.
    Yxz,
    /// Y, then Z, then X.
    Yzx,
    /// Z, then X, then Y.
    Zxy,
    /// Z, then Y, then X.
    Zyx,
}

impl RotationOrder {
    fn euler(self) -> EulerRot {
        match self {
            RotationOrder::Xyz => EulerRot::XYZEx,
            RotationOrder::Xzy => EulerRot::XZYEx,
            RotationOrder::Yxz => EulerRot::YXZEx,
            RotationOrder::Yzx => EulerRot::YZXEx,
            RotationOrder::Zxy => EulerRot::ZXYEx,
            RotationOrder::Zyx => EulerRot::ZYXEx,
        }
    }

    /// The three axes in application order (0 = X, 1 = Y, 2 = Z).
    fn axes(self) -> [usize; 3] {
        match self {
            RotationOrder::Xyz => [0, 1, 2],
            RotationOrder::Xzy => [0, 2, 1],
            RotationOrder::Yxz => [1, 0, 2],
            RotationOrder::Yzx => [1, 2, 0],
            RotationOrder::Zxy => [2, 0, 1],
            RotationOrder::Zyx => [2, 1, 0],
        }
    }
}

/// The rotation (relative to rest) that a joint's channel values describe. Channels not given are 0.
///
/// `values` are degrees per channel; a joint uses either Euler channels or swing-twist channels, and
/// mixing them is rejected by validation before this is called (here the Euler part is applied after
/// the swing-twist part).
pub fn rotation_from_channels(values: &[(Channel, f64)], order: RotationOrder) -> Quat {
    let mut euler = [0.0f64; 3];
    let mut swing = [0.0f64; 2];
    let mut twist = 0.0f64;
    for &(channel, v) in values {
        match channel {
            Channel::RotateX => euler[0] += v,
            Channel::RotateY => euler[1] += v,
            Channel::RotateZ => euler[2] += v,
            Channel::SwingY => swing[0] += v,
            Channel::SwingZ => swing[1] += v,
            Channel::TwistX => twist += v,
        }
    }
    let swing_vector = Vec3::new(
        0.0,
        swing[0].to_radians() as f32,
        swing[1].to_radians() as f32,
    );
    let swing_twist =
        Quat::from_scaled_axis(swing_vector) * Quat::from_rotation_x(twist.to_radians() as f32);
    let axes = order.axes();
    let angles = axes.map(|a| euler[a].to_radians() as f32);
    let e = Quat::from_euler(order.euler(), angles[0], angles[1], angles[2]);
    swing_twist * e
}

/// The value of `channel` in the rotation `delta` (relative to rest), in degrees: the inverse of
/// [`rotation_from_channels`] for a joint whose channels are all Euler (with `order`) or all swing-twist.
pub fn channel_from_rotation(delta: Quat, channel: Channel, order: RotationOrder) -> f64 {
    let delta = delta.normalize();
    if channel.is_swing_twist() {
        let (swing, twist) = swing_twist(delta);
        match channel {
            Channel::TwistX => {
                let angle = 2.0 * f64::from(twist.x).atan2(f64::from(twist.w));
                wrap_degrees(angle.to_degrees())
            }
            Channel::SwingY => f64::from(swing.to_scaled_axis().y).to_degrees(),
            _ => f64::from(swing.to_scaled_axis().z).to_degrees(),
        }
    } else {
        let angles = euler_nearest_rest(delta, order);
        let axis = match channel {
            Channel::RotateX => 0,
            Channel::RotateY => 1,
            _ => 2,
        };
        let slot = order.axes().iter().position(|&x| x == axis).unwrap_or(0);
        angles[slot]
    }
}

/// The Euler angles of `delta` (degrees, in application order) nearest to rest.
///
/// Every rotation has two Euler triples, `(a, b, c)` with the middle angle in `[-90°, 90°]` (what
/// glam returns) and `(a + 180°, 180° - b, c + 180°)`. The first alone cannot say a hinge bent past
/// 90° about the middle axis (an elbow at 145° would read as `(180°, 35°, 180°)`); the triple with the
/// smaller angles can.
fn euler_nearest_rest(delta: Quat, order: RotationOrder) -> [f64; 3] {
    let (a, b, c) = delta.to_euler(order.euler());
    let first = [a, b, c].map(|x| f64::from(x).to_degrees());
    let second = [
        wrap_degrees(first[0] + 180.0),
        wrap_degrees(180.0 - first[1]),
        wrap_degrees(first[2] + 180.0),
    ];
    let size = |t: &[f64; 3]| t.iter().map(|x| x * x).sum::<f64>();
    if size(&second) < size(&first) {
        second
    } else {
        first
    }
}

/// Splits `q` into `swing * twist` with `twist` about local X and `swing` about an axis orthogonal
/// to X. The shortest-arc representative is used for both.
pub fn swing_twist(q: Quat) -> (Quat, Quat) {
    let q = if q.w < 0.0 { -q } else { q };
    let t = Quat::from_xyzw(q.x, 0.0, 0.0, q.w);
    let len = t.length();
    let twist = if len < 1e-9 { Quat::IDENTITY } else { t / len };
    let swing = q * twist.conjugate();
    (swing, twist)
}

fn wrap_degrees(a: f64) -> f64 {
    let mut a = a % 360.0;
    if a > 180.0 {
        a -= 360.0;
    } else if a < -180.0 {
        a += 360.0;
    }
    a
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn close(a: Quat, b: Quat) -> bool {
        a.dot(b).abs() > 1.0 - 1e-6
    }

    #[test]
    fn maya_xyz_applies_x_first() {
        let (x, y, z) = (10.0f64, 20.0f64, 30.0f64);
        let q = rotation_from_channels(
            &[
                (Channel::RotateX, x),
                (Channel::RotateY, y),
                (Channel::RotateZ, z),
            ],
            RotationOrder::Xyz,
        );
        let expected = Quat::from_rotation_z(z.to_radians() as f32)
            * Quat::from_rotation_y(y.to_radians() as f32)
            * Quat::from_rotation_x(x.to_radians() as f32);
        assert!(close(q, expected));
    }

    #[test]
    fn euler_channels_round_trip_in_every_order() {
        let orders = [
            RotationOrder::Xyz,
            RotationOrder::Xzy,
            RotationOrder::Yxz,
            RotationOrder::Yzx,
            RotationOrder::Zxy,
            RotationOrder::Zyx,
        ];
        for order in orders {
            let values = [
                (Channel::RotateX, 25.0),
                (Channel::RotateY, -40.0),
                (Channel::RotateZ, 70.0),
            ];
            let q = rotation_from_channels(&values, order);
            for &(channel, v) in &values {
                let back = channel_from_rotation(q, channel, order);
                assert!(
                    (back - v).abs() < 1e-3,
                    "{order:?} {channel:?}: {back} != {v}"
                );
            }
        }
    }

    #[test]
    fn a_hinge_bent_past_ninety_degrees_about_the_middle_axis_reads_back() {
        let orders = [
            (RotationOrder::Xyz, Channel::RotateY),
            (RotationOrder::Yxz, Channel::RotateX),
            (RotationOrder::Xzy, Channel::RotateZ),
        ];
        for (order, channel) in orders {
            for v in [-170.0, -120.0, 91.0, 145.0, 179.0] {
                let q = rotation_from_channels(&[(channel, v)], order);
                let back = channel_from_rotation(q, channel, order);
                assert!(
                    (back - v).abs() < 1e-3,
                    "{order:?} {channel:?}: {back} != {v}"
                );
                for other in [Channel::RotateX, Channel::RotateY, Channel::RotateZ] {
                    if other != channel {
                        assert!(channel_from_rotation(q, other, order).abs() < 1e-3);
                    }
                }
            }
        }
        // The other triple describes the same rotation.
        let values = [
            (Channel::RotateX, 25.0),
            (Channel::RotateY, 130.0),
            (Channel::RotateZ, -70.0),
        ];
        let q = rotation_from_channels(&values, RotationOrder::Xyz);
        let back: Vec<(Channel, f64)> = values
            .iter()
            .map(|&(c, _)| (c, channel_from_rotation(q, c, RotationOrder::Xyz)))
            .collect();
        assert!(close(rotation_from_channels(&back, RotationOrder::Xyz), q));
    }

    #[test]
    fn swing_twist_round_trips_and_twist_is_about_the_bone() {
        let values = [
            (Channel::SwingY, 35.0),
            (Channel::SwingZ, -60.0),
            (Channel::TwistX, 45.0),
        ];
        let q = rotation_from_channels(&values, RotationOrder::Xyz);
        for &(channel, v) in &values {
            let back = channel_from_rotation(q, channel, RotationOrder::Xyz);
            assert!((back - v).abs() < 1e-3, "{channel:?}: {back} != {v}");
        }
        // A pure twist leaves the bone axis where it is.
        let t = rotation_from_channels(&[(Channel::TwistX, 80.0)], RotationOrder::Xyz);
        assert!((t * Vec3::X - Vec3::X).length() < 1e-6);
        // A pure swing has no twist component.
        let s = rotation_from_channels(&[(Channel::SwingZ, 90.0)], RotationOrder::Xyz);
        assert!(channel_from_rotation(s, Channel::TwistX, RotationOrder::Xyz).abs() < 1e-3);
        assert!(
            (s * Vec3::X - Vec3::Y).length() < 1e-6,
            "swing Z raises the X axis to Y"
        );
    }
}
