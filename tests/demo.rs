#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The built-in demo character: conventions, reference deformer, correctives, figures.
//!
//! Run `cargo test --test demo -- --nocapture` to see the figures (sparsity of each shape,
//! errors over random poses).

use glam::Vec3;
use posespace::interp::{Location, Locator};
use posespace::mesh::demo::{DemoCharacter, ErrorStats, FIGURE_SEED, build_demo, random_poses};
use posespace::rig::Channel;

fn demo() -> &'static DemoCharacter {
    static DEMO: std::sync::OnceLock<DemoCharacter> = std::sync::OnceLock::new();
    DEMO.get_or_init(build_demo)
}

fn world_position(demo: &DemoCharacter, values: &[f64], node: &str) -> Vec3 {
    let index = demo
        .asset
        .nodes
        .iter()
        .position(|n| n.name == node)
        .unwrap();
    let world = demo.asset.world_from_local(&demo.locals_for(values));
    world[index].w_axis.truncate()
}

fn one_hot(demo: &DemoCharacter, shape: Option<&str>) -> Vec<f64> {
    let mesh = &demo.asset.meshes[0];
    let mut weights = vec![0.0; mesh.target_names.len()];
    if let Some(shape) = shape {
        let target = demo.asset.find_shape(shape).unwrap().target;
        weights[target] = 1.0;
    }
    weights
}

#[test]
fn region_and_dof_conventions() {
    let demo = demo();
    let region = &demo.region;
    assert_eq!(region.name, "arm");
    let dofs: Vec<(&str, &str, Channel)> = region
        .dofs
        .iter()
        .map(|d| (d.name.as_str(), d.joint.as_str(), d.channel))
        .collect();
    assert_eq!(
        dofs,
        [
            ("shoulder_abduct", "shoulder", Channel::SwingZ),
            ("shoulder_flex", "shoulder", Channel::SwingY),
            ("elbow_flex", "elbow", Channel::RotateY),
        ]
    );
    assert!(region.dofs.iter().all(|d| d.default == 0.0 && d.min == 0.0));
    assert_eq!(region.default_values(), [0.0; 3]);
    // The rest pose carries no shape; every other pose carries its own, which exists.
    for pose in &region.poses {
        match pose.values.iter().all(|&v| v == 0.0) {
            true => assert_eq!(pose.shape, None),
            false => {
                let shape = pose.shape.as_deref().unwrap();
                assert_eq!(shape, format!("arm/{}", pose.name));
                assert!(demo.asset.find_shape(shape).is_some());
            }
        }
    }
    assert_eq!(region.poses.len(), demo.asset.shapes().len() + 1);
}

#[test]
fn dof_directions_through_the_editor_path() {
    let demo = demo();
    let shoulder = world_position(demo, &[0.0; 3], "shoulder");
    let elbow = world_position(demo, &[0.0; 3], "elbow");
    let wrist = |values: &[f64]| world_position(demo, values, "wrist");
    let arm = (wrist(&[0.0; 3]) - shoulder).normalize();
    assert!(arm.abs_diff_eq(Vec3::NEG_X, 1e-6), "rest: {arm}");
    let up = (wrist(&[90.0, 0.0, 0.0]) - shoulder).normalize();
    assert!(
        up.abs_diff_eq(Vec3::Y, 1e-5),
        "abduct +90 raises the arm: {up}"
    );
    let forward = (wrist(&[0.0, 90.0, 0.0]) - shoulder).normalize();
    assert!(
        forward.abs_diff_eq(Vec3::Z, 1e-5),
        "flex +90 swings it forward: {forward}"
    );
    let bent = (wrist(&[0.0, 0.0, 90.0]) - elbow).normalize();
    assert!(
        bent.abs_diff_eq(Vec3::Z, 1e-5),
        "elbow +90 bends forward: {bent}"
    );
    // Half-way values move the same way.
    assert!(wrist(&[30.0, 0.0, 0.0]).y > wrist(&[0.0; 3]).y);
    assert!(wrist(&[0.0, 30.0, 0.0]).z > wrist(&[0.0; 3]).z);
}

#[test]
fn reference_is_the_rest_mesh_at_rest() {
    let demo = demo();
    let rest = &demo.asset.meshes[0].primitives[0].positions;
    let reference = demo.reference_positions(&[0.0; 3]);
    let worst = rest
        .iter()
        .zip(&reference)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-6, "{worst}");
    assert!(demo.corrective_error(&[0.0; 3], &[]).max < 1e-6);
}

#[test]
fn reference_is_continuous_along_dof_paths() {
    let demo = demo();
    let paths: [([f64; 3], [f64; 3]); 4] = [
        ([0.0; 3], [90.0, 0.0, 0.0]),
        ([0.0; 3], [0.0, 90.0, 0.0]),
        ([0.0; 3], [0.0, 0.0, 145.0]),
        ([0.0; 3], [90.0, 90.0, 145.0]),
    ];
    for (from, to) in paths {
        let steps = 400;
        let mut last = demo.reference_positions(&from);
        let mut worst_step = 0.0f32;
        for k in 1..=steps {
            let t = f64::from(k) / f64::from(steps);
            let values: Vec<f64> = from.iter().zip(&to).map(|(a, b)| a + t * (b - a)).collect();
            let now = demo.reference_positions(&values);
            assert!(now.iter().all(|p| p.is_finite()));
            let step = now
                .iter()
                .zip(&last)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0f32, f32::max);
            worst_step = worst_step.max(step);
            last = now;
        }
        // Rigid motion of the hand alone moves up to ~3 mm per step on the diagonal path.
        assert!(
            worst_step < 0.006,
            "{from:?} -> {to:?}: jump of {worst_step} m"
        );
    }
}

#[test]
fn correctives_are_exact_at_the_sample_poses() {
    let demo = demo();
    for pose in &demo.region.poses {
        let weights = one_hot(demo, pose.shape.as_deref());
        let corrected = demo.corrective_error(&pose.values, &weights);
        assert!(corrected.max < 1e-5, "{}: {corrected:?}", pose.name);
        if pose.shape.is_some() {
            let plain = demo.corrective_error(&pose.values, &one_hot(demo, None));
            assert!(
                plain.max > 0.01,
                "{}: LBS alone is already right",
                pose.name
            );
        }
    }
}

#[test]
#[allow(clippy::print_stderr)]
fn correctives_are_non_trivial_and_sparse() {
    let demo = demo();
    let mesh = &demo.asset.meshes[0];
    let primitive = &mesh.primitives[0];
    let n = primitive.vertex_count() as f64;
    eprintln!("shape                  nonzero   max |δ| (mm)");
    for (name, target) in mesh.target_names.iter().zip(&primitive.targets) {
        let fraction = target.nonzero_vertices() as f64 / n;
        let max = target
            .position_deltas
            .iter()
            .map(|d| d.length())
            .fold(0.0f32, f32::max);
        eprintln!(
            "{name:<22} {:>6.1} %  {:>8.1}",
            100.0 * fraction,
            1000.0 * max
        );
        assert!(fraction > 0.05 && fraction < 0.75, "{name}: {fraction}");
        let normals = target.normal_deltas.as_ref().unwrap();
        assert_eq!(normals.len(), primitive.vertex_count());
    }
    let elbow = &primitive.targets[demo.asset.find_shape("arm/elbow_90").unwrap().target];
    let max = elbow
        .position_deltas
        .iter()
        .map(|d| d.length())
        .fold(0.0f32, f32::max);
    // The arm is ~8 cm thick at the elbow; the elbow_90 corrective moves skin by centimetres.
    assert!(max > 0.01, "elbow_90 max |δ| = {max}");
}

/// RMS over all vertices and poses, mean of the per-pose maxima, worst maximum.
fn summary(stats: &[ErrorStats]) -> (f64, f64, f64) {
    let n = stats.len() as f64;
    let rms = (stats.iter().map(|s| s.rms * s.rms).sum::<f64>() / n).sqrt();
    let mean_max = stats.iter().map(|s| s.max).sum::<f64>() / n;
    let worst = stats.iter().map(|s| s.max).fold(0.0, f64::max);
    (rms, mean_max, worst)
}

#[test]
#[allow(clippy::print_stderr)]
fn posespace_correctives_beat_plain_lbs_over_random_poses() {
    let demo = demo();
    let space = demo.pose_space().unwrap();
    let poses = random_poses(&demo.region, 200, FIGURE_SEED);
    let none = one_hot(demo, None);
    let mut locator = Locator::default();
    let (mut plain, mut interpolated, mut inside) = (Vec::new(), Vec::new(), 0);
    for pose in &poses {
        let evaluation = space.evaluate(pose, &mut locator).unwrap();
        if matches!(evaluation.location, Location::Inside { .. }) {
            inside += 1;
        }
        plain.push(demo.corrective_error(pose, &none));
        interpolated.push(demo.corrective_error(pose, &demo.shape_weights(&evaluation.weights)));
    }
    let (a, b) = (summary(&plain), summary(&interpolated));
    eprintln!("200 random poses (seed {FIGURE_SEED}), {inside} inside the hull of the samples");
    eprintln!("                   RMS (mm)  mean max (mm)  worst (mm)");
    for (label, (rms, mean_max, worst)) in [("plain LBS", a), ("posespace", b)] {
        eprintln!(
            "{label:<18} {:>8.2}  {:>13.2}  {:>10.2}",
            1000.0 * rms,
            1000.0 * mean_max,
            1000.0 * worst
        );
    }
    assert!(b.0 < 0.7 * a.0, "RMS: posespace {} vs LBS {}", b.0, a.0);
    assert!(b.1 < a.1, "mean max: posespace {} vs LBS {}", b.1, a.1);
    let better = plain
        .iter()
        .zip(&interpolated)
        .filter(|(p, i)| i.rms < p.rms)
        .count();
    assert!(
        better > 150,
        "posespace better on only {better} of 200 poses"
    );
}
