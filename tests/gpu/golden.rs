//! Golden images: renders of shared models against committed PNGs in `tests/golden/`
//! (`POSESPACE_UPDATE_GOLDEN=1` regenerates them; see `gpu_support/golden.rs` for the
//! tolerances), and tests of the comparison itself.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support;

use image::{Rgba, RgbaImage};
use posespace::gpu::{Camera, ViewOptions};
use posespace::mesh::{Aabb, MeshAsset, ScenePose, deform};
use support::golden::{assert_golden, compare};
use support::{context, golden_render, load};

/// RobotExpressive in its rest pose with `Head/Angry` at 0.8.
fn angry_robot(asset: &MeshAsset) -> ScenePose {
    let mut pose = ScenePose::rest(asset);
    assert!(pose.set_weight_by_name(asset, "Head/Angry", 0.8));
    pose
}

/// The box around the parts of mesh `mesh_name` at `pose`.
fn mesh_bounds(asset: &MeshAsset, pose: &ScenePose, mesh_name: &str) -> Aabb {
    let scene = deform(asset, pose);
    let points = scene.parts.iter().filter(|part| {
        let mesh = asset.instances[part.part.instance].mesh;
        asset.meshes[mesh].name == mesh_name
    });
    Aabb::from_points(points.flat_map(|p| p.positions.iter().copied())).unwrap()
}

#[test]
fn robot_expressive_angry() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let pose = angry_robot(&asset);
    let mut camera = Camera {
        yaw: 0.45,
        pitch: 0.15,
        ..Camera::default()
    };
    camera.frame_bounds(&deform(&asset, &pose).bounds().unwrap(), 1.0);
    let image = golden_render(context, &asset, &pose, &camera, &ViewOptions::default());
    assert_golden("robot_expressive_angry", &image);
}

#[test]
fn robot_expressive_head_overlays() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let pose = angry_robot(&asset);
    let mut camera = Camera {
        yaw: 0.3,
        pitch: 0.1,
        ..Camera::default()
    };
    camera.frame_bounds(&mesh_bounds(&asset, &pose, "Head"), 1.0);
    let view = ViewOptions {
        wireframe: true,
        heatmap: true,
        skeleton: true,
        ..ViewOptions::default()
    };
    let image = golden_render(context, &asset, &pose, &camera, &view);
    assert_golden("robot_expressive_head_overlays", &image);
}

fn checker(size: u32) -> RgbaImage {
    RgbaImage::from_fn(size, size, |x, y| {
        let v = if (x / 16 + y / 16) % 2 == 0 { 40 } else { 200 };
        Rgba([v, v / 2, 255 - v, 255])
    })
}

#[test]
fn comparison_accepts_edge_noise() {
    let golden = checker(128);
    let mut noisy = golden.clone();
    // A few scattered pixels far off (rasteriser edge disagreements), and a faint
    // difference everywhere.
    for y in (8..128).step_by(16) {
        for x in (8..128).step_by(16) {
            noisy.put_pixel(x, y, Rgba([255, 255, 255, 255]));
        }
    }
    for pixel in noisy.pixels_mut() {
        pixel[1] = pixel[1].saturating_add(1);
    }
    assert!(compare(&golden, &golden).acceptable());
    assert!(
        compare(&golden, &noisy).acceptable(),
        "{:?}",
        compare(&golden, &noisy)
    );
}

#[test]
fn comparison_rejects_real_changes() {
    let golden = checker(128);
    // A small moved feature: a 4×4 block changed (0.1% of the pixels).
    let mut block = golden.clone();
    for y in 60..64 {
        for x in 60..64 {
            block.put_pixel(x, y, Rgba([0, 255, 0, 255]));
        }
    }
    assert!(
        !compare(&golden, &block).acceptable(),
        "{:?}",
        compare(&golden, &block)
    );
    // A faint change everywhere (lighting).
    let mut dim = golden.clone();
    for pixel in dim.pixels_mut() {
        for c in 0..3 {
            pixel[c] = pixel[c].saturating_sub(3);
        }
    }
    assert!(
        !compare(&golden, &dim).acceptable(),
        "{:?}",
        compare(&golden, &dim)
    );
}

#[test]
fn demo_arm_at_a_fixed_pose() {
    let Some(context) = context() else { return };
    let demo = posespace::demo::demo_project().unwrap();
    let mut driver = posespace::rig::PoseDriver::new(&demo.project, &demo.asset).unwrap();
    let (pose, _) = driver.pose(&demo.project, &demo.asset, &[vec![40.0, 25.0, 110.0]]);
    let rest = ScenePose::rest(&demo.asset);
    let mut camera = Camera {
        yaw: 0.5,
        pitch: 0.25,
        ..Camera::default()
    };
    camera.frame_bounds(&deform(&demo.asset, &rest).bounds().unwrap(), 1.0);
    let image = golden_render(
        context,
        &demo.asset,
        &pose,
        &camera,
        &ViewOptions::default(),
    );
    assert_golden("demo_arm_bent", &image);
}
