//! Mirror symmetry within a region: a DOF whose range is symmetric about zero (abduction ±, flexion ±)
//! usually deserves sculpts on both sides; a pose without its mirror image leaves one side
//! extrapolating.

use super::region::Region;

/// A pose whose mirror image across one DOF is not among the region's poses.
#[derive(Clone, Debug, PartialEq)]
pub struct MissingMirror {
    /// Index of the pose.
    pub pose: usize,
    /// The DOF across which it is not mirrored.
    pub dof: usize,
    /// The mirror image's values.
    pub mirror: Vec<f64>,
}

/// For every DOF with a range symmetric about zero, the enabled poses off that DOF's zero whose mirror
/// image (that DOF negated) no enabled pose matches.
pub fn missing_mirrors(region: &Region) -> Vec<MissingMirror> {
    let mut out = Vec::new();
    for (d, dof) in region.dofs.iter().enumerate() {
        let width = dof.max - dof.min;
        if width.is_nan() || width <= 0.0 || (dof.min + dof.max).abs() > 1e-9 * width {
            continue;
        }
        let tolerance = 1e-6 * width;
        for (p, pose) in region.poses.iter().enumerate() {
            if !pose.enabled
                || pose.values.len() != region.dofs.len()
                || pose.values[d].abs() <= tolerance
            {
                continue;
            }
            let mut mirror = pose.values.clone();
            mirror[d] = -mirror[d];
            let found = region.poses.iter().any(|q| {
                q.enabled
                    && q.values.len() == mirror.len()
                    && q.values
                        .iter()
                        .zip(&mirror)
                        .all(|(a, b)| (a - b).abs() <= tolerance)
            });
            if !found {
                out.push(MissingMirror {
                    pose: p,
                    dof: d,
                    mirror,
                });
            }
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::rig::{Channel, Dof, Pose, RegionSettings, RotationOrder};

    #[test]
    fn an_unmirrored_pose_on_a_symmetric_dof_is_reported() {
        let dof = |name: &str, min, max| Dof {
            name: name.into(),
            joint: "j".into(),
            channel: Channel::SwingY,
            rotation_order: RotationOrder::Xyz,
            min,
            max,
            default: 0.0,
        };
        let pose = |v: [f64; 2]| Pose {
            name: format!("{v:?}"),
            values: v.to_vec(),
            shape: None,
            enabled: true,
        };
        let region = Region {
            name: "r".into(),
            dofs: vec![dof("flex", -90.0, 90.0), dof("elbow", 0.0, 145.0)],
            poses: vec![
                pose([0.0, 0.0]),
                pose([90.0, 0.0]),
                pose([-90.0, 0.0]),
                pose([45.0, 90.0]),
            ],
            settings: RegionSettings::default(),
        };
        let missing = missing_mirrors(&region);
        assert_eq!(
            missing,
            vec![MissingMirror {
                pose: 3,
                dof: 0,
                mirror: vec![-45.0, 90.0]
            }]
        );
    }
}
