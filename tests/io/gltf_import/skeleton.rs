//! World transforms and skinning matrices.

use glam::{Mat4, Quat, Vec3};
use posespace::mesh::{MeshAsset, Node, Transform, import_gltf};

use super::support::model;

#[test]
fn hand_built_hierarchy() {
    // root (translated +X) -> arm (rotated 90° about Z, offset +Y) -> hand (offset +X, scaled 2).
    let node = |name: &str, parent, rest| Node {
        name: name.into(),
        parent,
        children: Vec::new(),
        rest,
    };
    let asset = MeshAsset {
        nodes: vec![
            node(
                "root",
                None,
                Transform {
                    translation: Vec3::X,
                    ..Transform::IDENTITY
                },
            ),
            node(
                "arm",
                Some(0),
                Transform {
                    translation: Vec3::Y,
                    rotation: Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
                    ..Transform::IDENTITY
                },
            ),
            node(
                "hand",
                Some(1),
                Transform {
                    translation: Vec3::X,
                    scale: Vec3::splat(2.0),
                    ..Transform::IDENTITY
                },
            ),
        ],
        ..MeshAsset::default()
    };
    let world = asset.world_from_local(&asset.rest_locals());
    let origin = |m: &Mat4| m.transform_point3(Vec3::ZERO);
    assert!(origin(&world[0]).abs_diff_eq(Vec3::new(1.0, 0.0, 0.0), 1e-6));
    assert!(origin(&world[1]).abs_diff_eq(Vec3::new(1.0, 1.0, 0.0), 1e-6));
    // The arm's rotation turns the hand's +X offset into +Y.
    assert!(origin(&world[2]).abs_diff_eq(Vec3::new(1.0, 2.0, 0.0), 1e-6));
    // And its scale doubles a unit step along the hand's X (world +Y).
    assert!(
        world[2]
            .transform_vector3(Vec3::X)
            .abs_diff_eq(Vec3::new(0.0, 2.0, 0.0), 1e-6)
    );
    // Short locals fall back to rest transforms.
    assert_eq!(asset.world_from_local(&[]), world);
}

fn skinning_is_identity_at_rest(relative: &str) {
    let Some(path) = model(relative) else { return };
    let asset = import_gltf(&path).unwrap();
    let world = asset.world_from_local(&asset.rest_locals());
    for instance in &asset.instances {
        let Some(skin) = instance.skin else { continue };
        // The mesh node's own world transform is ignored for skinned meshes (glTF 2.0), so at
        // rest world[joint] * inverse_bind is identity whenever the bind pose is the rest pose.
        for (j, m) in asset.skins[skin].joint_matrices(&world).iter().enumerate() {
            assert!(
                m.abs_diff_eq(Mat4::IDENTITY, 1e-5),
                "{relative} joint {j}: {m:?}"
            );
        }
    }
}

#[test]
fn simple_skin_rest_pose_is_identity() {
    skinning_is_identity_at_rest("SimpleSkin/SimpleSkin.gltf");
}

#[test]
fn simple_skin_hierarchy() {
    let Some(path) = model("SimpleSkin/SimpleSkin.gltf") else {
        return;
    };
    let asset = import_gltf(&path).unwrap();
    assert_eq!(asset.nodes[2].parent, Some(1));
    assert_eq!(asset.nodes[1].children, [2]);
    let world = asset.world_from_local(&asset.rest_locals());
    assert!(
        world[2]
            .transform_point3(Vec3::ZERO)
            .abs_diff_eq(Vec3::Y, 1e-6)
    );
}
