//! Renders on real wgpu (lavapipe in CI): a pose change changes only the pixels where the
//! mesh moved; MSAA and single-sample renders agree; the image is sRGB-encoded.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support;

use glam::{Quat, Vec2};
use image::RgbaImage;
use posespace::gpu::{Camera, DeformPath, GpuContext, Renderer, RendererOptions, ViewOptions};
use posespace::mesh::deform::part_primitive;
use posespace::mesh::{DeformedScene, MeshAsset, ScenePose, deform};
use support::{context, load};

const SIZE: [u32; 2] = [192, 160];
/// How far (pixels) a moved triangle's projected box is grown: MSAA coverage, rounding and
/// the wireframe's one-pixel lines reach a little beyond the exact projection.
const DILATE: f32 = 3.0;

fn render(
    renderer: &mut Renderer,
    pose: &ScenePose,
    camera: &Camera,
    view: &ViewOptions,
) -> RgbaImage {
    renderer.set_pose(pose).unwrap();
    renderer.render(camera, view).unwrap();
    renderer.read_image().unwrap()
}

/// Marks, for both poses, the dilated screen box of every triangle with a vertex that moved
/// (position or normal) between `a` and `b`.
fn moved_mask(
    asset: &MeshAsset,
    a: &DeformedScene,
    b: &DeformedScene,
    camera: &Camera,
) -> Vec<bool> {
    let [w, h] = SIZE;
    let mut mask = vec![false; (w * h) as usize];
    let mut moved_triangles = 0;
    for (pa, pb) in a.parts.iter().zip(&b.parts) {
        let primitive = part_primitive(asset, pa.part).unwrap();
        let moved: Vec<bool> = (0..pa.positions.len())
            .map(|v| {
                pa.positions[v].distance(pb.positions[v]) > 1e-7
                    || pa.normals[v].distance(pb.normals[v]) > 1e-7
            })
            .collect();
        for t in primitive.indices.chunks_exact(3) {
            if !t.iter().any(|&v| moved[v as usize]) {
                continue;
            }
            moved_triangles += 1;
            for scene in [pa, pb] {
                let corners: Vec<Vec2> = t
                    .iter()
                    .map(|&v| camera.project(scene.positions[v as usize], SIZE).unwrap())
                    .collect();
                let lo = corners.iter().fold(Vec2::MAX, |m, c| m.min(*c)) - DILATE;
                let hi = corners.iter().fold(Vec2::MIN, |m, c| m.max(*c)) + DILATE;
                let (x0, y0) = (lo.x.max(0.0) as u32, lo.y.max(0.0) as u32);
                let (x1, y1) = (hi.x.min(w as f32 - 1.0), hi.y.min(h as f32 - 1.0));
                if x1 < 0.0 || y1 < 0.0 {
                    continue;
                }
                for y in y0..=y1 as u32 {
                    for x in x0..=x1 as u32 {
                        mask[(y * w + x) as usize] = true;
                    }
                }
            }
        }
    }
    assert!(moved_triangles > 0, "the pose change moved nothing");
    mask
}

/// Renders `a` and `b` and checks that pixels changed only inside the moved triangles'
/// boxes, and that enough changed inside.
fn check_changes_are_local(
    context: &GpuContext,
    asset: &MeshAsset,
    a: &ScenePose,
    b: &ScenePose,
    view: &ViewOptions,
) {
    let bounds = deform(asset, a)
        .bounds()
        .unwrap()
        .union(deform(asset, b).bounds().unwrap());
    let camera = Camera::framing(&bounds, SIZE[0] as f32 / SIZE[1] as f32);
    let mut renderer = Renderer::new(
        &context.device,
        &context.queue,
        asset,
        context.renderer_options(),
        SIZE,
    )
    .unwrap();
    let image_a = render(&mut renderer, a, &camera, view);
    let image_b = render(&mut renderer, b, &camera, view);
    let mask = moved_mask(asset, &deform(asset, a), &deform(asset, b), &camera);
    let (mut inside, mut outside) = (0, 0);
    for (i, (p, q)) in image_a.pixels().zip(image_b.pixels()).enumerate() {
        if p != q {
            if mask[i] {
                inside += 1;
            } else {
                outside += 1;
                let (x, y) = (i as u32 % SIZE[0], i as u32 / SIZE[0]);
                eprintln!("changed outside: ({x}, {y}) {p:?} -> {q:?}");
            }
        }
    }
    let masked = mask.iter().filter(|m| **m).count();
    eprintln!(
        "{}: {inside} pixels changed inside the {masked}-pixel moved region, {outside} outside",
        asset.name
    );
    assert_eq!(outside, 0, "pixels changed where nothing moved");
    assert!(
        inside >= 20,
        "too few pixels changed ({inside}) where the mesh moved"
    );
    assert!(
        masked < mask.len() / 2,
        "the moved region covers most of the image: a weak test"
    );
}

#[test]
fn morph_changes_only_the_moved_region() {
    let Some(context) = context() else { return };
    let Some(asset) = load("MorphStressTest/MorphStressTest.glb") else {
        return;
    };
    let a = ScenePose::rest(&asset);
    let mut a = a;
    a.weights.fill(0.0);
    let mut b = a.clone();
    b.weights[1] = 1.0;
    let view = ViewOptions {
        wireframe: true,
        ..ViewOptions::default()
    };
    check_changes_are_local(context, &asset, &a, &b, &view);
}

#[test]
fn face_shape_and_hand_joint_change_only_their_regions() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let a = ScenePose::rest(&asset);
    let mut b = a.clone();
    assert!(b.set_weight_by_name(&asset, "Head/Angry", 1.0));
    let hand = asset
        .nodes
        .iter()
        .position(|n| n.name == "LowerArm.L")
        .expect("RobotExpressive has a LowerArm.L joint");
    b.locals[hand].rotation = Quat::from_rotation_x(0.8) * b.locals[hand].rotation;
    check_changes_are_local(context, &asset, &a, &b, &ViewOptions::default());
}

#[test]
fn heatmap_changes_only_the_moved_region() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let mut a = ScenePose::rest(&asset);
    a.weights.fill(0.0);
    let mut b = a.clone();
    assert!(b.set_weight_by_name(&asset, "Head/Surprised", 0.7));
    let view = ViewOptions {
        heatmap: true,
        heat_scale: Some(0.05),
        ..ViewOptions::default()
    };
    check_changes_are_local(context, &asset, &a, &b, &view);
}

#[test]
fn msaa_and_single_sample_agree_away_from_edges() {
    let Some(context) = context() else { return };
    let Some(asset) = load("Fox/Fox.glb") else {
        return;
    };
    let pose = ScenePose::rest(&asset);
    // From the side: the fox is long.
    let mut camera = Camera {
        yaw: std::f32::consts::FRAC_PI_2,
        ..Camera::default()
    };
    let aspect = SIZE[0] as f32 / SIZE[1] as f32;
    camera.frame_bounds(&deform(&asset, &pose).bounds().unwrap(), aspect);
    let view = ViewOptions::default();
    let mut images = Vec::new();
    for sample_count in [1, 4] {
        let options = RendererOptions {
            sample_count,
            ..RendererOptions::default()
        };
        let mut renderer =
            Renderer::new(&context.device, &context.queue, &asset, options, SIZE).unwrap();
        images.push(render(&mut renderer, &pose, &camera, &view));
    }
    let differing = images[0]
        .pixels()
        .zip(images[1].pixels())
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 8))
        .count();
    let fox = images[0]
        .pixels()
        .filter(|p| **p != images[0][(0, 0)])
        .count();
    eprintln!("MSAA changed {differing} of {fox} fox pixels");
    assert!(fox > 1000, "the fox is missing ({fox} pixels)");
    assert!(differing > 0, "MSAA had no effect");
    assert!(differing < fox / 4, "MSAA changed more than edges");
    assert_eq!(
        context.renderer_options().sample_count,
        4,
        "lavapipe supports 4x MSAA"
    );
}

#[test]
fn background_is_srgb_encoded() {
    let Some(context) = context() else { return };
    let view = ViewOptions {
        background: [0.2, 0.5, 0.0],
        ..ViewOptions::default()
    };
    let image = posespace::gpu::render_image(
        context,
        &MeshAsset::default(),
        &ScenePose::default(),
        &Camera::default(),
        [4, 4],
        &view,
    )
    .unwrap();
    // sRGB(0.2) = 0.4845 -> 124, sRGB(0.5) = 0.7354 -> 188.
    let p = image[(1, 1)];
    assert!(
        p[0].abs_diff(124) <= 1 && p[1].abs_diff(188) <= 1 && p[2] == 0 && p[3] == 255,
        "{p:?}"
    );
}

#[test]
fn cpu_and_gpu_deform_paths_render_alike() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let mut pose = ScenePose::rest(&asset);
    assert!(pose.set_weight_by_name(&asset, "Head/Sad", 0.9));
    let camera = Camera::framing(
        &deform(&asset, &pose).bounds().unwrap(),
        SIZE[0] as f32 / SIZE[1] as f32,
    );
    let view = ViewOptions {
        heatmap: true,
        wireframe: true,
        ..ViewOptions::default()
    };
    let mut images = Vec::new();
    for path in [DeformPath::Gpu, DeformPath::Cpu] {
        let options = RendererOptions {
            deform: path,
            ..context.renderer_options()
        };
        let mut renderer =
            Renderer::new(&context.device, &context.queue, &asset, options, SIZE).unwrap();
        assert_eq!(renderer.deform_path(), path);
        images.push(render(&mut renderer, &pose, &camera, &view));
        let (dp, dn, dd) =
            support::max_errors(&deform(&asset, &pose), &renderer.read_deformed().unwrap());
        assert!(
            dp <= 1e-5 && dn <= 1e-5 && dd <= 1e-5,
            "{path:?}: {dp} {dn} {dd}"
        );
    }
    let difference = support::golden::compare(&images[0], &images[1]);
    eprintln!("GPU vs CPU deform path: {difference:?}");
    assert!(difference.acceptable(), "{difference:?}");
}

#[test]
fn demo_elbow_bend_changes_only_the_forearm_side() {
    let Some(context) = context() else { return };
    let demo = posespace::demo::demo_project().unwrap();
    let mut driver = posespace::rig::PoseDriver::new(&demo.project, &demo.asset).unwrap();
    let mut pose_at = |elbow: f64| {
        driver
            .pose(&demo.project, &demo.asset, &[vec![20.0, 10.0, elbow]])
            .0
    };
    let (a, b) = (pose_at(30.0), pose_at(70.0));
    // The correctives are on in both poses, and differ.
    assert_ne!(a.weights, b.weights);
    check_changes_are_local(context, &demo.asset, &a, &b, &ViewOptions::default());
}
