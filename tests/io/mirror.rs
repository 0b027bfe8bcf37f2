//! Mirroring a region: names map to the other side, DOF signs follow the joint frames, and mirrored
//! poses give mirrored weights and mirrored motion.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Mat3, Quat, Vec3};
use posespace::interp::{BuildOptions, PoseSpace};
use posespace::mesh::{Mesh, MeshAsset, MeshInstance, MorphTarget, Node, Primitive, Transform};
use posespace::rig::mirror::{MirrorError, mirror_region};
use posespace::rig::{
    Channel, Dof, Pose, Project, Region, RegionSettings, RotationOrder, pose_locals,
};

/// A root with a left and a right shoulder, the right frame being the left's mirror image times
/// `correction` (identity: mirrored by orientation; a half turn about X: by behaviour).
fn rig(correction: Quat) -> MeshAsset {
    let left = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.4, 0.2);
    let m = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    let right = Quat::from_mat3(&(m * Mat3::from_quat(left) * m)) * correction;
    let node = |name: &str, parent: Option<usize>, translation: Vec3, rotation: Quat| Node {
        name: name.into(),
        parent,
        children: Vec::new(),
        rest: Transform {
            translation,
            rotation,
            scale: Vec3::ONE,
        },
    };
    let mut nodes = vec![
        node("root", None, Vec3::ZERO, Quat::IDENTITY),
        node("shoulder_L", Some(0), Vec3::new(0.2, 1.4, 0.0), left),
        node("shoulder_R", Some(0), Vec3::new(-0.2, 1.4, 0.0), right),
    ];
    nodes[0].children = vec![1, 2];
    let target = MorphTarget {
        position_deltas: vec![Vec3::X; 3],
        normal_deltas: None,
    };
    let primitive = Primitive {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::Z; 3],
        indices: vec![0, 1, 2],
        targets: vec![target; 4],
        ..Primitive::default()
    };
    let mesh = Mesh {
        name: "body".into(),
        primitives: vec![primitive],
        target_names: ["raise_L", "front_L", "raise_R", "front_R"]
            .map(String::from)
            .to_vec(),
        default_weights: vec![0.0; 4],
    };
    MeshAsset {
        name: "rig".into(),
        nodes,
        meshes: vec![mesh],
        instances: vec![MeshInstance {
            node: 0,
            mesh: 0,
            skin: None,
            weights: None,
        }],
        ..MeshAsset::default()
    }
}

fn left_region(channels: [Channel; 2]) -> Region {
    let dof = |name: &str, channel| Dof {
        name: name.into(),
        joint: "shoulder_L".into(),
        channel,
        rotation_order: RotationOrder::Xyz,
        min: -30.0,
        max: 100.0,
        default: 0.0,
    };
    let pose = |name: &str, values: [f64; 2], shape: Option<&str>| Pose {
        name: name.into(),
        values: values.to_vec(),
        shape: shape.map(String::from),
        enabled: true,
    };
    Region {
        name: "shoulder_L".into(),
        dofs: vec![dof("raise_L", channels[0]), dof("front_L", channels[1])],
        poses: vec![
            pose("rest", [0.0, 0.0], None),
            pose("raise_L", [90.0, 0.0], Some("body/raise_L")),
            pose("front_L", [0.0, 80.0], Some("body/front_L")),
            pose("both_L", [70.0, 60.0], None),
        ],
        settings: RegionSettings::default(),
    }
}

fn world_rotation(asset: &MeshAsset, project: &Project, values: &[Vec<f64>], joint: &str) -> Mat3 {
    let locals = pose_locals(asset, project, values);
    let world = asset.world_from_local(&locals);
    let node = asset.nodes.iter().position(|n| n.name == joint).unwrap();
    Mat3::from_quat(world[node].to_scale_rotation_translation().1)
}

#[test]
fn signs_follow_the_joint_frames_and_the_motion_is_mirrored() {
    let m = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    for (correction, expected) in [
        (Quat::IDENTITY, [-1.0, -1.0]),
        (Quat::from_rotation_x(std::f32::consts::PI), [1.0, 1.0]),
    ] {
        for channels in [
            [Channel::RotateZ, Channel::RotateY],
            [Channel::SwingZ, Channel::SwingY],
        ] {
            let asset = rig(correction);
            let mut project = Project {
                mesh: "rig.glb".into(),
                sculpted: Default::default(),
                regions: vec![left_region(channels)],
            };
            let right =
                mirror_region(&project, "shoulder_L", "shoulder_R", &[], Some(&asset)).unwrap();
            assert_eq!(right.dofs[0].joint, "shoulder_R");
            assert_eq!(right.dofs[0].name, "raise_R");
            assert_eq!(right.poses[1].shape.as_deref(), Some("body/raise_R"));
            for (d, sign) in expected.iter().enumerate() {
                assert_eq!(
                    right.poses[1 + d].values[d],
                    sign * [90.0, 80.0][d],
                    "{channels:?} {correction:?}"
                );
                if *sign < 0.0 {
                    assert_eq!((right.dofs[d].min, right.dofs[d].max), (-100.0, 30.0));
                }
            }
            project.regions.push(right.clone());
            // The right joint moves as the mirror image of the left one.
            let left_values = vec![35.0, -20.0];
            let right_values: Vec<f64> = left_values
                .iter()
                .zip(expected)
                .map(|(v, s)| v * s)
                .collect();
            let values = vec![left_values, right_values];
            let wl = world_rotation(&asset, &project, &values, "shoulder_L");
            let wr = world_rotation(&asset, &project, &values, "shoulder_R");
            let c = Mat3::from_quat(correction);
            let mirrored = m * wl * m * c;
            assert!(
                (mirrored - wr).abs_diff_eq(Mat3::ZERO, 1e-5),
                "{channels:?} {correction:?}"
            );
            // And mirrored poses give the same weights to corresponding poses.
            let build = |r: &Region| {
                let samples: Vec<Vec<f64>> = r.poses.iter().map(|p| p.values.clone()).collect();
                let ranges = r.dofs.iter().map(|d| (d.min, d.max)).collect();
                PoseSpace::build(
                    &samples,
                    &BuildOptions {
                        ranges: Some(ranges),
                        ..BuildOptions::default()
                    },
                )
                .unwrap()
            };
            let (sl, sr) = (build(&project.regions[0]), build(&right));
            for q in [[40.0, 10.0], [95.0, 70.0], [-25.0, 90.0], [10.0, 10.0]] {
                let qr = [q[0] * expected[0], q[1] * expected[1]];
                let (wl, wr) = (sl.weights(&q), sr.weights(&qr));
                for i in 0..4 {
                    assert!((wl.get(i) - wr.get(i)).abs() < 1e-12, "pose {i} at {q:?}");
                }
            }
        }
    }
}

#[test]
fn mirroring_reports_what_it_cannot_do() {
    let asset = rig(Quat::IDENTITY);
    let project = Project {
        mesh: "rig.glb".into(),
        sculpted: Default::default(),
        regions: vec![left_region([Channel::RotateZ, Channel::RotateY])],
    };
    assert_eq!(
        mirror_region(&project, "elbow", "x", &[], Some(&asset)).unwrap_err(),
        MirrorError::UnknownRegion("elbow".into())
    );
    assert!(matches!(
        mirror_region(&project, "shoulder_L", "shoulder_L", &[], Some(&asset)),
        Err(MirrorError::NameTaken(_))
    ));
    let wrong_map = vec![("shoulder".to_owned(), "hip".to_owned())];
    assert!(matches!(
        mirror_region(&project, "shoulder_L", "hip", &wrong_map, Some(&asset)),
        Err(MirrorError::MissingJoint { .. })
    ));
    // A rig that is not mirror symmetric: the right shoulder turned a quarter about Y.
    let mut skewed = rig(Quat::IDENTITY);
    skewed.nodes[2].rest.rotation = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    assert!(matches!(
        mirror_region(&project, "shoulder_L", "shoulder_R", &[], Some(&skewed)),
        Err(MirrorError::NotSymmetric { .. })
    ));
}
