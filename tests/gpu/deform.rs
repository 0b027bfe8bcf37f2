//! The GPU deformer against the CPU reference (`posespace::mesh::deform`), on real models
//! and real wgpu (lavapipe in CI), with seeded random weights and poses.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support;

use posespace::gpu::{Renderer, RendererOptions};
use posespace::mesh::{MeshAsset, ScenePose, deform};
use support::{Rng, context, load, max_errors, random_pose};

/// Positions are compared relative to the scene's radius (at least 1): f32 rounding of a
/// position scales with its magnitude, and GPU and CPU may fuse multiply-adds differently.
const TOLERANCE: f32 = 1e-5;
const CASES: u64 = 20;

fn check(asset: &MeshAsset, name: &str, poses: impl Fn(&mut Rng) -> ScenePose) {
    let Some(context) = context() else { return };
    let mut renderer = Renderer::new(
        &context.device,
        &context.queue,
        asset,
        RendererOptions::default(),
        [8, 8],
    )
    .unwrap();
    let mut worst = (0f32, 0f32, 0f32);
    for seed in 0..CASES {
        let mut rng = Rng::new(seed * 7919 + 1);
        let pose = poses(&mut rng);
        renderer.set_pose(&pose).unwrap();
        let gpu = renderer.read_deformed().unwrap();
        let cpu = deform(asset, &pose);
        assert!(cpu.vertex_count() > 0);
        // Not a vacuous comparison: unit normals, and the shapes moved something.
        for part in &gpu.parts {
            assert!(part.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
        }
        let moved = gpu
            .parts
            .iter()
            .flat_map(|p| &p.displacement)
            .filter(|d| **d > 0.0);
        assert_eq!(
            moved.count() > 0,
            !asset.shapes().is_empty() && pose.weights.iter().any(|w| *w != 0.0),
            "{name} seed {seed}"
        );
        let (dp, dn, dd) = max_errors(&cpu, &gpu);
        assert!(
            dp <= TOLERANCE && dn <= TOLERANCE && dd <= TOLERANCE,
            "{name} seed {seed}: position {dp:e}, normal {dn:e}, displacement {dd:e}"
        );
        worst = (worst.0.max(dp), worst.1.max(dn), worst.2.max(dd));
    }
    eprintln!(
        "{name}: worst of {CASES} cases: position {:e}, normal {:e}, displacement {:e}",
        worst.0, worst.1, worst.2
    );
    assert!(context.take_errors().is_empty());
}

fn random_case(asset: &MeshAsset) -> impl Fn(&mut Rng) -> ScenePose + '_ {
    let rest = ScenePose::rest(asset);
    move |rng| random_pose(asset, &rest, rng)
}

#[test]
fn morph_stress_test_matches_cpu() {
    let Some(asset) = load("MorphStressTest/MorphStressTest.glb") else {
        return;
    };
    assert!(asset.shapes().len() >= 8);
    check(&asset, "MorphStressTest", random_case(&asset));
}

#[test]
fn robot_expressive_matches_cpu() {
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    check(&asset, "RobotExpressive", random_case(&asset));
}

#[test]
fn fox_animation_matches_cpu() {
    let Some(asset) = load("Fox/Fox.glb") else {
        return;
    };
    assert!(!asset.animations.is_empty());
    // A clip sampled at a random time; every other case also perturbed on top.
    check(&asset, "Fox", |rng| {
        let clip = &asset.animations[(rng.next_u64() % asset.animations.len() as u64) as usize];
        let t = rng.range(0.0, clip.duration().max(1e-3));
        let sampled = ScenePose::from_animation(&asset, clip, t);
        if rng.unit() < 0.5 {
            sampled
        } else {
            random_pose(&asset, &sampled, rng)
        }
    });
}

#[test]
fn small_models_match_cpu() {
    for model in [
        "SimpleMorph/SimpleMorph.gltf",
        "AnimatedMorphCube/AnimatedMorphCube.glb",
        "MorphPrimitivesTest/MorphPrimitivesTest.glb",
        "SparseMorphCube/singleBlendshapeCube_sparse.glb",
        "SimpleSkin/SimpleSkin.gltf",
    ] {
        let Some(asset) = load(model) else { continue };
        check(&asset, model, random_case(&asset));
    }
}

/// The built-in demo at poses the rig produces: weights from the pose space, joints from the DOFs.
fn demo_pose(rng: &mut Rng) -> ScenePose {
    let demo = posespace::demo::demo_project().unwrap();
    let mut driver = posespace::rig::PoseDriver::new(&demo.project, &demo.asset).unwrap();
    let values: Vec<Vec<f64>> = demo
        .project
        .regions
        .iter()
        .map(|r| {
            r.dofs
                .iter()
                .map(|d| f64::from(rng.range(d.min as f32 - 20.0, d.max as f32 + 20.0)))
                .collect()
        })
        .collect();
    driver.pose(&demo.project, &demo.asset, &values).0
}

#[test]
fn demo_matches_cpu_at_random_poses() {
    let demo = posespace::demo::demo_project().unwrap();
    check(&demo.asset, "demo", demo_pose);
}
