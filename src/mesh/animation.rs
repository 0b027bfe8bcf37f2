//! Animation clips and their sampling, used to bake clips into pose-space DOF values.

use glam::{Quat, Vec3};

use super::Transform;

/// An animation clip: channels that drive node properties over time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Animation {
    /// The clip's name in the file, or `animation{i}` when it has none.
    pub name: String,
    /// The channels, in file order.
    pub channels: Vec<AnimationChannel>,
}

/// What a channel drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AnimatedProperty {
    /// The node's translation.
    Translation,
    /// The node's rotation.
    Rotation,
    /// The node's scale.
    Scale,
    /// The morph weights of the node's mesh.
    Weights,
}

/// How values between keyframes are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Hold each key's value until the next key.
    Step,
    /// Linear for vectors and weights, spherical (shortest arc) for rotations.
    Linear,
    /// Cubic Hermite spline with per-key in and out tangents.
    CubicSpline,
}

/// Keyframe values of a channel. For [`Interpolation::CubicSpline`] each key holds three
/// elements in glTF order, in-tangent, value, out-tangent; otherwise one.
#[derive(Clone, Debug, PartialEq)]
pub enum ChannelValues {
    /// Translations.
    Translation(Vec<Vec3>),
    /// Unit rotations (tangents of cubic splines are not unit).
    Rotation(Vec<Quat>),
    /// Scales.
    Scale(Vec<Vec3>),
    /// Morph weights, flattened: each element is `len / (keys * elements_per_key)` weights.
    Weights(Vec<f32>),
}

impl ChannelValues {
    /// The property these values drive.
    pub fn property(&self) -> AnimatedProperty {
        match self {
            Self::Translation(_) => AnimatedProperty::Translation,
            Self::Rotation(_) => AnimatedProperty::Rotation,
            Self::Scale(_) => AnimatedProperty::Scale,
            Self::Weights(_) => AnimatedProperty::Weights,
        }
    }

    fn flat(&self) -> &[f32] {
        match self {
            Self::Translation(v) | Self::Scale(v) => bytemuck::cast_slice(v),
            Self::Rotation(v) => bytemuck::cast_slice(v),
            Self::Weights(v) => v,
        }
    }
}

/// One property of one node over time.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationChannel {
    /// The animated node (index into [`crate::mesh::MeshAsset::nodes`]).
    pub node: usize,
    /// How to interpolate between keys.
    pub interpolation: Interpolation,
    /// Key times in seconds, non-decreasing.
    pub times: Vec<f32>,
    /// Key values (see [`ChannelValues`] for the layout).
    pub values: ChannelValues,
}

impl AnimationChannel {
    /// The property this channel drives.
    pub fn property(&self) -> AnimatedProperty {
        self.values.property()
    }

    fn elements_per_key(&self) -> usize {
        match self.interpolation {
            Interpolation::CubicSpline => 3,
            _ => 1,
        }
    }

    /// Floats per element: 3 for translation and scale, 4 for rotation, the number of morph
    /// targets for weights.
    pub fn width(&self) -> usize {
        match &self.values {
            ChannelValues::Translation(_) | ChannelValues::Scale(_) => 3,
            ChannelValues::Rotation(_) => 4,
            ChannelValues::Weights(w) => {
                w.len() / (self.times.len() * self.elements_per_key()).max(1)
            }
        }
    }

    /// The channel's value at time `t` (seconds), as flat floats of [`AnimationChannel::width`];
    /// before the first key it holds the first value, after the last the last. `None` when
    /// the channel has no keys or too few values for its keys.
    pub fn sample_flat(&self, t: f32) -> Option<Vec<f32>> {
        let width = self.width();
        let per_key = self.elements_per_key();
        let flat = self.values.flat();
        let needed = self
            .times
            .len()
            .saturating_mul(per_key)
            .saturating_mul(width);
        if self.times.is_empty() || width == 0 || flat.len() < needed {
            return None;
        }
        // The value element of key k.
        let element = |k: usize, which: usize| {
            let start = (k * per_key + which) * width;
            &flat[start..start + width]
        };
        let value_slot = if per_key == 3 { 1 } else { 0 };
        let last = self.times.len() - 1;
        if t.is_nan() || t <= self.times[0] {
            return Some(element(0, value_slot).to_vec());
        }
        if t >= self.times[last] {
            return Some(element(last, value_slot).to_vec());
        }
        // times[k] <= t < times[k + 1]
        let k = self
            .times
            .partition_point(|&key| key <= t)
            .saturating_sub(1)
            .min(last - 1);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        if dt <= 0.0 {
            return Some(element(k + 1, value_slot).to_vec());
        }
        let s = (t - t0) / dt;
        Some(match self.interpolation {
            Interpolation::Step => element(k, 0).to_vec(),
            Interpolation::Linear => {
                let (a, b) = (element(k, 0), element(k + 1, 0));
                if let ChannelValues::Rotation(_) = self.values {
                    let qa = Quat::from_slice(a);
                    let qb = Quat::from_slice(b);
                    qa.slerp(qb, s).to_array().to_vec()
                } else {
                    a.iter().zip(b).map(|(a, b)| a + (b - a) * s).collect()
                }
            }
            Interpolation::CubicSpline => {
                let (v0, out0) = (element(k, 1), element(k, 2));
                let (in1, v1) = (element(k + 1, 0), element(k + 1, 1));
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                (0..width)
                    .map(|c| h00 * v0[c] + h10 * dt * out0[c] + h01 * v1[c] + h11 * dt * in1[c])
                    .collect()
            }
        })
    }
}

impl Animation {
    /// The time of the clip's last keyframe (seconds). glTF clips play from time 0, so this
    /// is the clip's length; 0 for a clip without keys.
    pub fn duration(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.times.last().copied())
            .fold(0.0, f32::max)
    }

    /// The time of the clip's first keyframe (seconds), 0 for a clip without keys.
    pub fn start_time(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.times.first().copied())
            .reduce(f32::min)
            .unwrap_or(0.0)
    }

    /// Every node's local transform at time `t`: `rest` with the clip's translation, rotation
    /// and scale channels applied. Channels for nodes beyond `rest.len()` are ignored.
    pub fn sample_local(&self, rest: &[Transform], t: f32) -> Vec<Transform> {
        let mut locals = rest.to_vec();
        for channel in &self.channels {
            let Some(local) = locals.get_mut(channel.node) else {
                continue;
            };
            let Some(value) = channel.sample_flat(t) else {
                continue;
            };
            match channel.property() {
                AnimatedProperty::Translation => local.translation = Vec3::from_slice(&value),
                AnimatedProperty::Scale => local.scale = Vec3::from_slice(&value),
                AnimatedProperty::Rotation => {
                    local.rotation = Quat::from_slice(&value).try_normalize_or_identity();
                }
                AnimatedProperty::Weights => {}
            }
        }
        locals
    }

    /// The morph weights the clip gives `node`'s mesh at time `t`, or `None` when the clip
    /// does not animate that node's weights.
    pub fn sample_weights(&self, node: usize, t: f32) -> Option<Vec<f32>> {
        self.channels
            .iter()
            .filter(|c| c.node == node && c.property() == AnimatedProperty::Weights)
            .find_map(|c| c.sample_flat(t))
    }
}

trait TryNormalizeOrIdentity {
    fn try_normalize_or_identity(self) -> Self;
}

impl TryNormalizeOrIdentity for Quat {
    fn try_normalize_or_identity(self) -> Self {
        let length = self.length();
        if length.is_finite() && length > 1e-12 {
            self / length
        } else {
            Quat::IDENTITY
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn channel(
        interpolation: Interpolation,
        times: &[f32],
        values: ChannelValues,
    ) -> AnimationChannel {
        AnimationChannel {
            node: 0,
            interpolation,
            times: times.to_vec(),
            values,
        }
    }

    #[test]
    fn linear_translation_between_and_outside_keys() {
        let c = channel(
            Interpolation::Linear,
            &[1.0, 3.0],
            ChannelValues::Translation(vec![Vec3::ZERO, Vec3::new(2.0, 4.0, 6.0)]),
        );
        assert_eq!(c.sample_flat(2.0).unwrap(), [1.0, 2.0, 3.0]);
        assert_eq!(c.sample_flat(0.0).unwrap(), [0.0, 0.0, 0.0]);
        assert_eq!(c.sample_flat(9.0).unwrap(), [2.0, 4.0, 6.0]);
        assert_eq!(c.sample_flat(f32::NAN).unwrap(), [0.0, 0.0, 0.0]);
    }

    #[test]
    fn step_holds_the_previous_key() {
        let c = channel(
            Interpolation::Step,
            &[0.0, 1.0, 2.0],
            ChannelValues::Weights(vec![0.0, 1.0, 0.5]),
        );
        assert_eq!(c.sample_flat(0.99).unwrap(), [0.0]);
        assert_eq!(c.sample_flat(1.0).unwrap(), [1.0]);
        assert_eq!(c.sample_flat(1.5).unwrap(), [1.0]);
    }

    #[test]
    fn slerp_takes_the_short_way() {
        let a = Quat::from_rotation_z(0.0);
        let b = -Quat::from_rotation_z(1.0); // same rotation, opposite hemisphere
        let c = channel(
            Interpolation::Linear,
            &[0.0, 1.0],
            ChannelValues::Rotation(vec![a, b]),
        );
        let anim = Animation {
            name: "r".into(),
            channels: vec![c],
        };
        let mid = anim.sample_local(&[Transform::IDENTITY], 0.5)[0].rotation;
        assert!(mid.dot(Quat::from_rotation_z(0.5)).abs() > 1.0 - 1e-6);
    }

    #[test]
    fn cubic_spline_is_hermite() {
        // Scalar weights: keys at 0 and 2, values 0 and 1, out-tangent 3 at key 0, in-tangent -1 at key 1.
        let values = vec![0.0, 0.0, 3.0, -1.0, 1.0, 0.0];
        let c = channel(
            Interpolation::CubicSpline,
            &[0.0, 2.0],
            ChannelValues::Weights(values),
        );
        assert_eq!(c.width(), 1);
        assert_eq!(c.sample_flat(0.0).unwrap(), [0.0]);
        assert_eq!(c.sample_flat(2.0).unwrap(), [1.0]);
        let s: f32 = 0.25;
        let dt = 2.0;
        let want = (s.powi(3) - 2.0 * s * s + s) * dt * 3.0
            + (-2.0 * s.powi(3) + 3.0 * s * s) * 1.0
            - (s.powi(3) - s * s) * dt;
        assert!((c.sample_flat(0.5).unwrap()[0] - want).abs() < 1e-6);
    }

    #[test]
    fn duplicate_times_and_short_values_do_not_panic() {
        let c = channel(
            Interpolation::Linear,
            &[0.0, 1.0, 1.0, 2.0],
            ChannelValues::Weights(vec![0.0, 1.0, 2.0, 3.0]),
        );
        assert_eq!(c.sample_flat(1.0).unwrap(), [2.0]);
        let short = channel(
            Interpolation::CubicSpline,
            &[0.0, 1.0],
            ChannelValues::Translation(vec![Vec3::ONE]),
        );
        assert!(short.sample_flat(0.5).is_none());
        let empty = channel(Interpolation::Linear, &[], ChannelValues::Scale(vec![]));
        assert!(empty.sample_flat(0.5).is_none());
    }

    #[test]
    fn duration_and_weights() {
        let anim = Animation {
            name: "w".into(),
            channels: vec![channel(
                Interpolation::Linear,
                &[0.5, 4.0],
                ChannelValues::Weights(vec![0.0, 1.0, 1.0, 0.0]),
            )],
        };
        assert_eq!(anim.duration(), 4.0);
        assert_eq!(anim.start_time(), 0.5);
        assert_eq!(anim.sample_weights(0, 4.0).unwrap(), [1.0, 0.0]);
        assert!(anim.sample_weights(1, 4.0).is_none());
    }
}
