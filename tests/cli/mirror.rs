//! `posespace mirror` end to end: a project file with a left region gains its right twin.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Mat3, Quat, Vec3};
use posespace::mesh::{
    Mesh, MeshAsset, MeshInstance, MorphTarget, Node, Primitive, Transform, write_glb,
};
use posespace::rig::{
    Channel, Dof, Pose, Project, Region, RegionSettings, RotationOrder, read_project, save_project,
};
use std::process::Command;

fn two_sided_rig() -> MeshAsset {
    let left = Quat::from_euler(glam::EulerRot::XYZ, 0.2, -0.3, 0.1);
    let m = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    let right = Quat::from_mat3(&(m * Mat3::from_quat(left) * m));
    let node = |name: &str, parent: Option<usize>, x: f32, rotation: Quat| Node {
        name: name.into(),
        parent,
        children: Vec::new(),
        rest: Transform {
            translation: Vec3::new(x, 1.4, 0.0),
            rotation,
            scale: Vec3::ONE,
        },
    };
    let mut nodes = vec![
        node("root", None, 0.0, Quat::IDENTITY),
        node("arm_L", Some(0), 0.2, left),
        node("arm_R", Some(0), -0.2, right),
    ];
    nodes[0].children = vec![1, 2];
    let target = MorphTarget {
        position_deltas: vec![Vec3::X, Vec3::ZERO, Vec3::ZERO],
        normal_deltas: None,
    };
    MeshAsset {
        name: "rig".into(),
        nodes,
        meshes: vec![Mesh {
            name: "body".into(),
            primitives: vec![Primitive {
                positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
                normals: vec![Vec3::Z; 3],
                indices: vec![0, 1, 2],
                targets: vec![target; 2],
                base_color: [1.0; 4],
                ..Primitive::default()
            }],
            target_names: vec!["raise_L".into(), "raise_R".into()],
            default_weights: vec![0.0; 2],
        }],
        instances: vec![MeshInstance {
            node: 0,
            mesh: 0,
            skin: None,
            weights: None,
        }],
        ..MeshAsset::default()
    }
}

#[test]
fn mirror_adds_the_other_side_and_keeps_a_backup() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("rig.glb"),
        write_glb(&two_sided_rig()).unwrap(),
    )
    .unwrap();
    let dof = Dof {
        name: "raise_L".into(),
        joint: "arm_L".into(),
        channel: Channel::RotateZ,
        rotation_order: RotationOrder::Xyz,
        min: -10.0,
        max: 120.0,
        default: 0.0,
    };
    let pose = |name: &str, v: f64, shape: Option<&str>| Pose {
        name: name.into(),
        values: vec![v],
        shape: shape.map(String::from),
        enabled: true,
    };
    let region = Region {
        name: "arm_L".into(),
        dofs: vec![dof],
        poses: vec![
            pose("rest", 0.0, None),
            pose("raise_L", 90.0, Some("body/raise_L")),
        ],
        settings: RegionSettings::default(),
    };
    let path = dir.path().join("rig.json");
    save_project(
        &Project {
            mesh: "rig.glb".into(),
            sculpted: Default::default(),
            regions: vec![region],
        },
        &path,
    )
    .unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_posespace"))
            .arg("mirror")
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&[path.to_str().unwrap(), "--region", "arm_L", "--as", "arm_R"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let project = read_project(&path).unwrap();
    assert_eq!(project.regions.len(), 2);
    let right = &project.regions[1];
    assert_eq!(right.dofs[0].joint, "arm_R");
    // Mirrored by orientation: a rotation about Z flips its sign.
    assert_eq!((right.dofs[0].min, right.dofs[0].max), (-120.0, 10.0));
    assert_eq!(right.poses[1].values, [-90.0]);
    assert_eq!(right.poses[1].shape.as_deref(), Some("body/raise_R"));
    assert!(dir.path().join("rig.json.bak").exists());
    // Errors: exit status 2, the project untouched.
    let before = std::fs::read_to_string(&path).unwrap();
    for (args, expected) in [
        (vec!["--region", "leg", "--as", "x"], "no region \"leg\""),
        (vec!["--region", "arm_L", "--as", "arm_R"], "already exists"),
        (
            vec!["--region", "arm_L", "--as", "y", "--map", "oops"],
            "expected LEFT=RIGHT",
        ),
    ] {
        let mut all = vec![path.to_str().unwrap()];
        all.extend(args);
        let out = run(&all);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(expected),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
}
