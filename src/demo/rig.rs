//! The demo's skeleton, its DOFs and the joint frames of a pose.
//!
//! The character faces +Z with +Y up, so its right arm points along world −X in the rest
//! T-pose. The `shoulder` node's rest rotation is 180° about Y, which makes its local +X the
//! bone axis (towards the hand), local +Y world up and local +Z world back (−Z). With that:
//!
//! * `shoulder_abduct` = [`Channel::SwingZ`] on `shoulder`: positive raises the arm (+Y).
//! * `shoulder_flex` = [`Channel::SwingY`] on `shoulder`: positive swings it forward (+Z).
//! * `elbow_flex` = [`Channel::RotateY`] on `elbow`: positive bends the forearm forward.
//!
//! All in degrees, 0 at rest.

use glam::{DMat4, DQuat, DVec3, Mat4, Quat, Vec3};

use crate::mesh::{Node, Skin, Transform};
use crate::rig::{Channel, Dof, Region, RegionSettings, RotationOrder, rotation_from_channels};

/// Node indices of the demo asset.
pub(crate) const ROOT: usize = 0;
/// The shoulder joint.
pub(crate) const SHOULDER: usize = 1;
/// The elbow joint.
pub(crate) const ELBOW: usize = 2;
/// The wrist (no DOF; carries the hand's weights).
pub(crate) const WRIST: usize = 3;
/// The node that shows the skinned mesh.
pub(crate) const MESH_NODE: usize = 4;

/// Where the torso node sits (world, metres).
const ROOT_POSITION: Vec3 = Vec3::new(0.0, 1.2, 0.0);
/// The shoulder joint relative to the torso node.
const SHOULDER_OFFSET: Vec3 = Vec3::new(-0.17, 0.24, 0.0);
/// Shoulder to elbow (metres).
pub(crate) const UPPER_ARM: f64 = 0.29;
/// Elbow to wrist (metres).
pub(crate) const FOREARM: f64 = 0.26;

/// DOF indices in the region (and in every value slice).
pub(crate) const ABDUCT: usize = 0;
/// See [`ABDUCT`].
pub(crate) const FLEX: usize = 1;
/// See [`ABDUCT`].
pub(crate) const ELBOW_FLEX: usize = 2;
/// The number of DOFs.
pub(crate) const DOF_COUNT: usize = 3;

/// The joints the skin binds, in skin order (`JOINTS_0` indexes this list).
pub(crate) const SKIN_JOINTS: [usize; 4] = [ROOT, SHOULDER, ELBOW, WRIST];

fn node(name: &str, parent: Option<usize>, children: Vec<usize>, rest: Transform) -> Node {
    Node {
        name: name.into(),
        parent,
        children,
        rest,
    }
}

fn at(translation: Vec3) -> Transform {
    Transform {
        translation,
        ..Transform::IDENTITY
    }
}

/// The node hierarchy: `root` → `shoulder` → `elbow` → `wrist`, and the mesh node.
pub(crate) fn nodes() -> Vec<Node> {
    let shoulder = Transform {
        translation: SHOULDER_OFFSET,
        // Exactly 180° about Y (from_rotation_y(PI) leaves w at -4e-8 in f32).
        rotation: Quat::from_xyzw(0.0, 1.0, 0.0, 0.0),
        scale: Vec3::ONE,
    };
    vec![
        node("root", None, vec![SHOULDER], at(ROOT_POSITION)),
        node("shoulder", Some(ROOT), vec![ELBOW], shoulder),
        node(
            "elbow",
            Some(SHOULDER),
            vec![WRIST],
            at(Vec3::new(UPPER_ARM as f32, 0.0, 0.0)),
        ),
        node(
            "wrist",
            Some(ELBOW),
            Vec::new(),
            at(Vec3::new(FOREARM as f32, 0.0, 0.0)),
        ),
        node("arm_mesh", None, Vec::new(), Transform::IDENTITY),
    ]
}

/// The skin: the four joints with inverse bind matrices from the rest pose.
pub(crate) fn skin(nodes: &[Node]) -> Skin {
    let world = crate::mesh::world_from_local(nodes, &[]);
    Skin {
        name: "arm_skin".into(),
        joints: SKIN_JOINTS.to_vec(),
        inverse_bind_matrices: SKIN_JOINTS
            .iter()
            .map(|&j| world[j].inverse())
            .collect::<Vec<Mat4>>(),
        skeleton: Some(ROOT),
    }
}

/// The `arm` region: its three DOFs (poses are added by the caller).
pub(crate) fn region_without_poses() -> Region {
    let dof = |name: &str, joint: &str, channel, max| Dof {
        name: name.into(),
        joint: joint.into(),
        channel,
        rotation_order: RotationOrder::Xyz,
        min: 0.0,
        max,
        default: 0.0,
    };
    Region {
        name: "arm".into(),
        dofs: vec![
            dof("shoulder_abduct", "shoulder", Channel::SwingZ, 90.0),
            dof("shoulder_flex", "shoulder", Channel::SwingY, 90.0),
            dof("elbow_flex", "elbow", Channel::RotateY, 145.0),
        ],
        poses: Vec::new(),
        settings: RegionSettings {
            rest_pose: Some("rest".into()),
            ..RegionSettings::default()
        },
    }
}

/// The value of DOF `i`, 0 when `values` is short or the value is not finite.
pub(crate) fn value(values: &[f64], i: usize) -> f64 {
    values
        .get(i)
        .copied()
        .filter(|v| v.is_finite())
        .unwrap_or(0.0)
}

/// The shoulder's swing as a rotation vector in its local frame (radians):
/// `(0, flex, abduct)`, as [`rotation_from_channels`] builds it.
pub(crate) fn shoulder_swing(values: &[f64]) -> DVec3 {
    DVec3::new(
        0.0,
        value(values, FLEX).to_radians(),
        value(values, ABDUCT).to_radians(),
    )
}

/// The elbow's flexion (radians) about its local Y.
pub(crate) fn elbow_angle(values: &[f64]) -> f64 {
    value(values, ELBOW_FLEX).to_radians()
}

/// Node local transforms for DOF values (f32, through the rig's own channel maths, as the
/// editor poses any character). `values` follow the region's DOF order.
pub(crate) fn locals_for(nodes: &[Node], values: &[f64]) -> Vec<Transform> {
    let mut locals: Vec<Transform> = nodes.iter().map(|n| n.rest).collect();
    let shoulder = rotation_from_channels(
        &[
            (Channel::SwingZ, value(values, ABDUCT)),
            (Channel::SwingY, value(values, FLEX)),
        ],
        RotationOrder::Xyz,
    );
    let elbow = rotation_from_channels(
        &[(Channel::RotateY, value(values, ELBOW_FLEX))],
        RotationOrder::Xyz,
    );
    locals[SHOULDER].rotation = (nodes[SHOULDER].rest.rotation * shoulder).normalize();
    locals[ELBOW].rotation = (nodes[ELBOW].rest.rotation * elbow).normalize();
    locals
}

fn local64(t: &Transform, delta: DQuat) -> DMat4 {
    let rotation = DQuat::from_xyzw(
        f64::from(t.rotation.x),
        f64::from(t.rotation.y),
        f64::from(t.rotation.z),
        f64::from(t.rotation.w),
    ) * delta;
    DMat4::from_scale_rotation_translation(t.scale.as_dvec3(), rotation, t.translation.as_dvec3())
}

/// World matrices of the skeleton in a pose, in f64 (the accurate twin of
/// `world_from_local(locals_for(values))`), plus each joint's *base* frame: its rest
/// orientation under its posed parent, where the bend of that joint starts.
#[derive(Clone, Debug)]
pub(crate) struct PoseFrames {
    /// `world_from_node` for every node.
    pub world: Vec<DMat4>,
    /// The shoulder's base frame (posed root, shoulder's rest local).
    pub shoulder_base: DMat4,
    /// The shoulder's swing vector (local, radians).
    pub shoulder_swing: DVec3,
    /// The elbow's flexion (radians).
    pub elbow_angle: f64,
}

impl PoseFrames {
    /// The frames of `values` for `nodes` (the demo's hierarchy).
    pub(crate) fn new(nodes: &[Node], values: &[f64]) -> Self {
        let swing = shoulder_swing(values);
        let elbow = elbow_angle(values);
        let deltas = [
            DQuat::IDENTITY,
            DQuat::from_scaled_axis(swing),
            DQuat::from_rotation_y(elbow),
            DQuat::IDENTITY,
            DQuat::IDENTITY,
        ];
        let local: Vec<DMat4> = nodes
            .iter()
            .zip(deltas)
            .map(|(n, d)| local64(&n.rest, d))
            .collect();
        let world = vec![
            local[ROOT],
            local[ROOT] * local[SHOULDER],
            local[ROOT] * local[SHOULDER] * local[ELBOW],
            local[ROOT] * local[SHOULDER] * local[ELBOW] * local[WRIST],
            local[MESH_NODE],
        ];
        let shoulder_base = local[ROOT] * local64(&nodes[SHOULDER].rest, DQuat::IDENTITY);
        Self {
            world,
            shoulder_base,
            shoulder_swing: swing,
            elbow_angle: elbow,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn f64_frames_match_the_editor_path() {
        let nodes = nodes();
        let as_asset = crate::mesh::MeshAsset {
            nodes: nodes.clone(),
            ..Default::default()
        };
        for values in [[0.0, 0.0, 0.0], [90.0, 0.0, 90.0], [33.0, 71.0, 140.0]] {
            let frames = PoseFrames::new(&nodes, &values);
            let world = as_asset.world_from_local(&locals_for(&nodes, &values));
            for (a, b) in frames.world.iter().zip(&world) {
                assert!(a.as_mat4().abs_diff_eq(*b, 2e-6), "{values:?}");
            }
        }
    }

    #[test]
    fn dof_directions() {
        let nodes = nodes();
        let wrist = |values: &[f64]| {
            PoseFrames::new(&nodes, values).world[WRIST]
                .w_axis
                .truncate()
        };
        let shoulder = PoseFrames::new(&nodes, &[0.0; 3]).world[SHOULDER]
            .w_axis
            .truncate();
        let rest = wrist(&[0.0, 0.0, 0.0]);
        assert!(
            (rest - shoulder)
                .normalize()
                .abs_diff_eq(DVec3::NEG_X, 1e-12)
        );
        let up = wrist(&[90.0, 0.0, 0.0]) - shoulder;
        assert!(up.normalize().abs_diff_eq(DVec3::Y, 1e-9), "abduct: {up}");
        let forward = wrist(&[0.0, 90.0, 0.0]) - shoulder;
        assert!(
            forward.normalize().abs_diff_eq(DVec3::Z, 1e-9),
            "flex: {forward}"
        );
        let elbow = PoseFrames::new(&nodes, &[0.0; 3]).world[ELBOW]
            .w_axis
            .truncate();
        let bent = wrist(&[0.0, 0.0, 90.0]) - elbow;
        assert!(
            bent.normalize().abs_diff_eq(DVec3::Z, 1e-9),
            "elbow: {bent}"
        );
    }
}
