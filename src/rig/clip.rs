//! Reading DOF values off an animation clip: sample it at a frame rate, pose the skeleton, measure each
//! DOF from its joint's rotation relative to rest (swing-twist included), for baking.
//!
//! The clip may come from another file than the project's mesh (an animation exported on its own): its
//! channels are matched to the mesh's nodes by name, and the DOFs are measured against the mesh's rest
//! orientations, the ones the DOFs are defined against.

use super::posing::dof_values;
use super::project::Project;
use crate::mesh::{AnimatedProperty, Animation, MeshAsset, Node};
use thiserror::Error;

/// The most frames one clip may bake to (a guard against a mistyped frame rate).
pub const MAX_FRAMES: usize = 10_000_000;

/// Why a clip could not be sampled.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClipError {
    /// The frame rate is not a positive number.
    #[error("frame rate {0} is not a positive number")]
    BadFrameRate(f64),
    /// The clip would give more than [`MAX_FRAMES`] frames.
    #[error("clip \"{clip}\" at {fps} fps would give more than {MAX_FRAMES} frames")]
    TooManyFrames {
        /// The clip's name.
        clip: String,
        /// The frame rate asked for.
        fps: f64,
    },
    /// No rotation channel of the clip drives a joint that a DOF reads.
    #[error("clip \"{clip}\" rotates none of the project's joints ({joints})")]
    NoProjectJoints {
        /// The clip's name.
        clip: String,
        /// The joints the project's DOFs read.
        joints: String,
    },
}

/// DOF values per frame, read off a clip.
#[derive(Clone, Debug, PartialEq)]
pub struct ClipFrames {
    /// The time of each frame (seconds, the clip's own clock).
    pub times: Vec<f64>,
    /// Per frame, every region's DOF values in project order (row-major, as [`super::bake::Baker`]
    /// takes them).
    pub values: Vec<f64>,
}

/// `clip` (whose channels index `from`'s nodes) with its channels moved onto `to`'s nodes by name;
/// channels of nodes `to` lacks are dropped.
pub fn retarget(clip: &Animation, from: &[Node], to: &[Node]) -> Animation {
    let channels = clip
        .channels
        .iter()
        .filter_map(|c| {
            let name = &from.get(c.node)?.name;
            let node = to.iter().position(|n| &n.name == name)?;
            let mut channel = c.clone();
            channel.node = node;
            Some(channel)
        })
        .collect();
    Animation {
        name: clip.name.clone(),
        channels,
    }
}

/// The times a clip is sampled at: from its first key to its last, `1 / fps` apart (the last frame is
/// the last one at or before the end; a clip without length gives one frame).
pub fn frame_times(clip: &Animation, fps: f64) -> Result<Vec<f64>, ClipError> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(ClipError::BadFrameRate(fps));
    }
    let start = f64::from(clip.start_time());
    let end = f64::from(clip.duration()).max(start);
    // A frame that lands a rounding error (of f32 key times) past the end still counts; sampling
    // holds the last key there.
    let steps = ((end - start) * fps + 1e-3).floor();
    if steps.is_nan() || steps >= MAX_FRAMES as f64 {
        return Err(ClipError::TooManyFrames {
            clip: clip.name.clone(),
            fps,
        });
    }
    Ok((0..=steps as usize)
        .map(|i| start + i as f64 / fps)
        .collect())
}

/// Samples `clip` (already on `skeleton`'s nodes, see [`retarget`]) at `fps` and reads every region's
/// DOF values off each frame's pose.
pub fn sample_clip(
    skeleton: &MeshAsset,
    project: &Project,
    clip: &Animation,
    fps: f64,
) -> Result<ClipFrames, ClipError> {
    let joints: Vec<&str> = project
        .regions
        .iter()
        .flat_map(|r| r.dofs.iter().map(|d| d.joint.as_str()))
        .fold(Vec::new(), |mut seen, j| {
            if !seen.contains(&j) {
                seen.push(j);
            }
            seen
        });
    let drives_a_joint = clip.channels.iter().any(|c| {
        c.property() == AnimatedProperty::Rotation
            && skeleton
                .nodes
                .get(c.node)
                .is_some_and(|n| joints.contains(&n.name.as_str()))
    });
    if !drives_a_joint {
        return Err(ClipError::NoProjectJoints {
            clip: clip.name.clone(),
            joints: joints.join(", "),
        });
    }
    let times = frame_times(clip, fps)?;
    let rest = skeleton.rest_locals();
    let width: usize = project.regions.iter().map(|r| r.dofs.len()).sum();
    let mut values = Vec::with_capacity(times.len() * width);
    for &t in &times {
        let locals = clip.sample_local(&rest, t as f32);
        for region in &project.regions {
            values.extend(dof_values(skeleton, region, &locals));
        }
    }
    Ok(ClipFrames { times, values })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::mesh::{AnimationChannel, ChannelValues, Interpolation};

    fn clip(times: &[f32]) -> Animation {
        Animation {
            name: "c".into(),
            channels: vec![AnimationChannel {
                node: 0,
                interpolation: Interpolation::Linear,
                times: times.to_vec(),
                values: ChannelValues::Weights(vec![0.0; times.len()]),
            }],
        }
    }

    #[test]
    fn frames_run_from_the_first_key_to_the_last() {
        let t = frame_times(&clip(&[0.5, 1.5]), 4.0).unwrap();
        assert_eq!(t, [0.5, 0.75, 1.0, 1.25, 1.5]);
        assert_eq!(frame_times(&clip(&[0.0, 0.3]), 10.0).unwrap().len(), 4);
        assert_eq!(frame_times(&clip(&[2.0]), 30.0).unwrap(), [2.0]);
        assert!(frame_times(&clip(&[0.0, 1.0]), 0.0).is_err());
        assert!(frame_times(&clip(&[0.0, 1.0]), f64::NAN).is_err());
        assert!(frame_times(&clip(&[0.0, 1e9]), 30.0).is_err());
    }
}
