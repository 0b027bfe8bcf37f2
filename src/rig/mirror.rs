//! Left/right mirroring of a region: the other side's joints and shapes by name, and each DOF's sign
//! from how the two sides' joint frames actually mirror each other.
//!
//! Mirroring across the character's YZ plane (x → −x) maps a rotation `R` to `M R M` with
//! `M = diag(−1, 1, 1)`. A rotation axis is a pseudovector, so the left joint's channel axis `e`
//! (local X, Y or Z; in world `R_left e`) becomes `−M R_left e` in world, which in the right joint's
//! frame is `a = R_rightᵀ (−M R_left e)`. For a mirror-symmetric rig `a = ±e`: the sign is the DOF's
//! sign on the other side. This covers rigs mirrored by behaviour (same values give mirrored motion)
//! and by orientation (some channels flip) without asking which one the rigger used.

use super::dof::Channel;
use super::project::Project;
use super::region::{Dof, Region};
use crate::mesh::MeshAsset;
use glam::{Mat3, Vec3};
use thiserror::Error;

/// Name patterns tried, in order, when none is given: the first that occurs in a joint name is used.
pub const DEFAULT_PATTERNS: [(&str, &str); 6] = [
    ("_L", "_R"),
    ("_l", "_r"),
    (".L", ".R"),
    ("Left", "Right"),
    ("left", "right"),
    ("L_", "R_"),
];

/// Why a region could not be mirrored.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MirrorError {
    /// No region of that name.
    #[error("no region \"{0}\"")]
    UnknownRegion(String),
    /// The new name is taken.
    #[error("a region \"{0}\" already exists")]
    NameTaken(String),
    /// No joint name of the region carries a side marker.
    #[error(
        "no joint of region \"{0}\" has a left/right marker ({1}); give the mapping, e.g. _L=_R"
    )]
    NoSideMarker(String, String),
    /// The mirrored joint is not in the mesh.
    #[error("the mirror of joint \"{from}\" would be \"{to}\", which the mesh does not have")]
    MissingJoint {
        /// The region's joint.
        from: String,
        /// Its mirrored name.
        to: String,
    },
    /// The two joints' frames are not mirror images, so the DOF has no mirrored channel.
    #[error(
        "joints \"{left}\" and \"{right}\" are not mirror images for channel {channel} (axis maps to {axis})"
    )]
    NotSymmetric {
        /// The region's joint.
        left: String,
        /// The other side's joint.
        right: String,
        /// The channel.
        channel: &'static str,
        /// Where the mirrored axis lands in the other joint's frame.
        axis: String,
    },
}

/// Renames `name` to the other side with the first pattern that occurs in it, in either direction.
pub fn mirror_name(name: &str, patterns: &[(String, String)]) -> String {
    for (a, b) in patterns {
        if name.contains(a.as_str()) {
            return name.replace(a.as_str(), b);
        }
        if name.contains(b.as_str()) {
            return name.replace(b.as_str(), a);
        }
    }
    name.to_owned()
}

fn channel_axis(channel: Channel) -> Vec3 {
    match channel {
        Channel::RotateX | Channel::TwistX => Vec3::X,
        Channel::RotateY | Channel::SwingY => Vec3::Y,
        Channel::RotateZ | Channel::SwingZ => Vec3::Z,
    }
}

/// The sign a DOF takes on the other side: from the two joints' rest frames when the mesh is given,
/// else as for joints whose frames are oriented alike (rotations about X keep their sign, about Y and Z
/// flip).
fn dof_sign(dof: &Dof, right_joint: &str, asset: Option<&MeshAsset>) -> Result<f64, MirrorError> {
    let e = channel_axis(dof.channel);
    let (left_frame, right_frame) = match asset {
        None => (Mat3::IDENTITY, Mat3::IDENTITY),
        Some(asset) => {
            let world = asset.world_from_local(&asset.rest_locals());
            let find = |name: &str| asset.nodes.iter().position(|n| n.name == name);
            let (Some(l), Some(r)) = (find(&dof.joint), find(right_joint)) else {
                return Err(MirrorError::MissingJoint {
                    from: dof.joint.clone(),
                    to: right_joint.to_owned(),
                });
            };
            let rotation = |m: glam::Mat4| {
                let (_, q, _) = m.to_scale_rotation_translation();
                Mat3::from_quat(q)
            };
            (rotation(world[l]), rotation(world[r]))
        }
    };
    let reflect = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    let mirrored = -(reflect * (left_frame * e));
    let a = right_frame.transpose() * mirrored;
    let along = a.dot(e);
    if along.abs() < 0.99 {
        return Err(MirrorError::NotSymmetric {
            left: dof.joint.clone(),
            right: right_joint.to_owned(),
            channel: dof.channel.name(),
            axis: format!("({:.3}, {:.3}, {:.3})", a.x, a.y, a.z),
        });
    }
    Ok(along.signum() as f64)
}

/// The mirror of region `region` named `new_name`: joints, shapes and pose names mapped by `patterns`
/// (or the first of [`DEFAULT_PATTERNS`] that occurs in a joint name when empty), DOF signs, ranges,
/// defaults and pose values flipped per channel. With `asset`, the signs come from the joint frames and
/// every mirrored joint must exist.
pub fn mirror_region(
    project: &Project,
    region: &str,
    new_name: &str,
    patterns: &[(String, String)],
    asset: Option<&MeshAsset>,
) -> Result<Region, MirrorError> {
    let source = project
        .regions
        .iter()
        .find(|r| r.name == region)
        .ok_or_else(|| MirrorError::UnknownRegion(region.to_owned()))?;
    if project.regions.iter().any(|r| r.name == new_name) {
        return Err(MirrorError::NameTaken(new_name.to_owned()));
    }
    let patterns: Vec<(String, String)> = if patterns.is_empty() {
        let found = DEFAULT_PATTERNS
            .iter()
            .find(|(a, b)| {
                source
                    .dofs
                    .iter()
                    .any(|d| d.joint.contains(a) || d.joint.contains(b))
            })
            .ok_or_else(|| {
                let tried: Vec<String> = DEFAULT_PATTERNS
                    .iter()
                    .map(|(a, b)| format!("{a}={b}"))
                    .collect();
                MirrorError::NoSideMarker(source.name.clone(), tried.join(", "))
            })?;
        vec![(found.0.to_owned(), found.1.to_owned())]
    } else {
        patterns.to_vec()
    };
    let mut signs = Vec::with_capacity(source.dofs.len());
    let mut dofs = Vec::with_capacity(source.dofs.len());
    for dof in &source.dofs {
        let joint = mirror_name(&dof.joint, &patterns);
        let sign = dof_sign(dof, &joint, asset)?;
        let (min, max) = if sign < 0.0 {
            (-dof.max, -dof.min)
        } else {
            (dof.min, dof.max)
        };
        dofs.push(Dof {
            name: mirror_name(&dof.name, &patterns),
            joint,
            min,
            max,
            default: sign * dof.default,
            ..dof.clone()
        });
        signs.push(sign);
    }
    let flip = |values: &[f64]| {
        values
            .iter()
            .zip(&signs)
            .map(|(v, s)| s * v + 0.0)
            .collect::<Vec<f64>>()
    };
    let poses = source
        .poses
        .iter()
        .map(|p| super::region::Pose {
            name: mirror_name(&p.name, &patterns),
            values: flip(&p.values),
            shape: p.shape.as_ref().map(|s| mirror_name(s, &patterns)),
            enabled: p.enabled,
        })
        .collect();
    let mut settings = source.settings.clone();
    if let Some(ranges) = &mut settings.ranges {
        for (range, s) in ranges.iter_mut().zip(&signs) {
            if *s < 0.0 {
                *range = [-range[1], -range[0]];
            }
        }
    }
    settings.rest_pose = settings.rest_pose.map(|r| mirror_name(&r, &patterns));
    Ok(Region {
        name: new_name.to_owned(),
        dofs,
        poses,
        settings,
    })
}

/// Parses `A=B` mapping arguments.
pub fn parse_patterns(args: &[String]) -> Result<Vec<(String, String)>, String> {
    args.iter()
        .map(|a| match a.split_once('=') {
            Some((l, r)) if !l.is_empty() && !r.is_empty() && l != r => {
                Ok((l.to_owned(), r.to_owned()))
            }
            _ => Err(format!("'{a}': expected LEFT=RIGHT, e.g. _L=_R")),
        })
        .collect()
}
