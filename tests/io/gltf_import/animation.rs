//! Sampling the real models' clips: keys give back their values, and between keys the
//! interpolation is right.

use glam::Quat;
use posespace::mesh::{AnimatedProperty, Interpolation, import_gltf};

use super::support::model;

#[test]
fn simple_skin_rotation_keys_and_slerp() {
    let Some(path) = model("SimpleSkin/SimpleSkin.gltf") else {
        return;
    };
    let asset = import_gltf(&path).unwrap();
    let clip = &asset.animations[0];
    let channel = &clip.channels[0];
    assert_eq!(
        (channel.node, channel.property(), channel.interpolation),
        (2, AnimatedProperty::Rotation, Interpolation::Linear)
    );
    assert_eq!(channel.times.len(), 12);
    assert_eq!(clip.duration(), 5.5);
    // Key values as decoded by hand from the file's base64 (x, y, z, w).
    let keys = [
        (0.0, 0.0, 1.0),
        (0.5, 0.383, 0.924),
        (1.0, 0.707, 0.707),
        (3.5, -0.383, 0.924),
    ];
    let rest = asset.rest_locals();
    for (t, z, w) in keys {
        let want = Quat::from_xyzw(0.0, 0.0, z, w).normalize();
        let got = clip.sample_local(&rest, t)[2].rotation;
        assert!(
            got.dot(want).abs() > 1.0 - 1e-6,
            "t={t}: {got:?} vs {want:?}"
        );
    }
    // Halfway between 0.5 (45° about Z) and 1.0 (90°): 67.5°, by slerp.
    let want = Quat::from_rotation_z(67.5_f32.to_radians());
    let got = clip.sample_local(&rest, 0.75)[2].rotation;
    assert!(got.dot(want).abs() > 1.0 - 1e-5, "{got:?} vs {want:?}");
    // Other nodes keep their rest transforms; translation of node 2 is untouched.
    let posed = clip.sample_local(&rest, 0.75);
    assert_eq!(posed[1], rest[1]);
    assert_eq!(posed[2].translation, rest[2].translation);
}

#[test]
fn animated_morph_cube_weight_keys_and_lerp() {
    let Some(path) = model("AnimatedMorphCube/AnimatedMorphCube.glb") else {
        return;
    };
    let asset = import_gltf(&path).unwrap();
    let clip = &asset.animations[0];
    assert_eq!(clip.name, "Square");
    let channel = &clip.channels[0];
    assert_eq!(channel.property(), AnimatedProperty::Weights);
    assert_eq!(channel.width(), 2);
    assert_eq!(channel.times.len(), 127);
    assert!((clip.duration() - 4.2).abs() < 1e-4);
    // Keys decoded independently from the GLB: (key, time, weight 0, weight 1).
    let keys = [
        (0usize, 0.0f32, 0.0f32, 0.0f32),
        (1, 0.033_333_335, 0.001_284, 0.0),
        (30, 1.000_000_4, 0.683_594, 0.0),
        (60, 1.999_999_4, 0.805_556_1, 0.194_443_9),
        (100, 3.333_331_6, 0.004_066_086, 0.995_933_9),
    ];
    for (k, t, w0, w1) in keys {
        assert!((channel.times[k] - t).abs() < 1e-6);
        let got = clip.sample_weights(0, channel.times[k]).unwrap();
        assert!(
            (got[0] - w0).abs() < 1e-5 && (got[1] - w1).abs() < 1e-5,
            "key {k}: {got:?}"
        );
    }
    // A quarter of the way from key 60 to key 61 (values from the file).
    let (t60, t61) = (channel.times[60], channel.times[61]);
    let got = clip.sample_weights(0, t60 + 0.25 * (t61 - t60)).unwrap();
    let want = [
        0.805_556_1 + 0.25 * (0.778_59 - 0.805_556_1),
        0.194_443_9 + 0.25 * (0.221_41 - 0.194_443_9),
    ];
    assert!(
        (got[0] - want[0]).abs() < 1e-5 && (got[1] - want[1]).abs() < 1e-5,
        "{got:?} vs {want:?}"
    );
}

#[test]
fn every_clip_samples_finite_transforms() {
    for relative in [
        "Fox/Fox.glb",
        "RobotExpressive/RobotExpressive.glb",
        "MorphStressTest/MorphStressTest.glb",
    ] {
        let Some(path) = model(relative) else {
            continue;
        };
        let asset = import_gltf(&path).unwrap();
        let rest = asset.rest_locals();
        for clip in &asset.animations {
            for step in 0..=20 {
                let t = clip.duration() * step as f32 / 20.0;
                let locals = clip.sample_local(&rest, t);
                let world = asset.world_from_local(&locals);
                assert!(
                    world.iter().all(|m| m.is_finite()),
                    "{relative} {} t={t}",
                    clip.name
                );
                assert!(
                    locals
                        .iter()
                        .all(|l| (l.rotation.length() - 1.0).abs() < 1e-4)
                );
            }
        }
    }
}
