//! Frame time of the editor while a slider is dragged: the whole frame (UI, interpolation, GPU morph,
//! skinning and render of the viewport) of the real app in egui_kittest with wgpu, on the built-in demo
//! and on a 100k-vertex mesh driven by a 2-DOF region of 16 poses.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    missing_docs
)]

mod synthetic_mesh;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use posespace::mesh::write_glb;
use posespace::rig::{
    Channel, Dof, Pose, Project, Region, RegionSettings, RotationOrder, save_project,
};
use posespace::ui::{EditorApp, EditorOptions};
use std::path::PathBuf;
use std::time::{Duration, Instant};

const SHAPES: usize = 16;

/// The synthetic sheet as a project: joint 16 bent about Z and Y, a 4 × 4 grid of poses, each with
/// its shape, plus rest.
fn big_project(dir: &std::path::Path) -> PathBuf {
    let asset = synthetic_mesh::synthetic_asset(SHAPES);
    std::fs::write(dir.join("sheet.glb"), write_glb(&asset).unwrap()).unwrap();
    let dof = |name: &str, channel| Dof {
        name: name.into(),
        joint: "joint16".into(),
        channel,
        rotation_order: RotationOrder::Xyz,
        min: -60.0,
        max: 60.0,
        default: 0.0,
    };
    let mut poses = vec![Pose {
        name: "rest".into(),
        values: vec![0.0, 0.0],
        shape: None,
        enabled: true,
    }];
    for i in 0..SHAPES {
        let (a, b) = ((i % 4) as f64 * 40.0 - 60.0, (i / 4) as f64 * 40.0 - 60.0);
        let values = if a == 0.0 && b == 0.0 {
            vec![5.0, 5.0]
        } else {
            vec![a, b]
        };
        poses.push(Pose {
            name: format!("pose{i}"),
            values,
            shape: Some(format!("sheet/shape{i}")),
            enabled: true,
        });
    }
    let region = Region {
        name: "sheet".into(),
        dofs: vec![dof("bend", Channel::RotateZ), dof("turn", Channel::RotateY)],
        poses,
        settings: RegionSettings::default(),
    };
    let path = dir.join("sheet.json");
    save_project(
        &Project {
            mesh: "sheet.glb".into(),
            sculpted: Default::default(),
            regions: vec![region],
        },
        &path,
    )
    .unwrap();
    path
}

fn editor(file: Option<PathBuf>, config: PathBuf) -> Harness<'static, EditorApp> {
    let options = EditorOptions {
        file,
        config_dir: Some(config),
        ..EditorOptions::default()
    };
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .wgpu()
        .build_eframe(|cc| EditorApp::new(cc, options));
    let started = Instant::now();
    while (harness.state().is_busy() || harness.state().driver().is_none())
        && started.elapsed() < Duration::from_secs(120)
    {
        harness.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    for _ in 0..5 {
        harness.step();
    }
    harness
}

fn frames(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("demo", None),
        ("sheet_100k", Some(big_project(dir.path()))),
    ];
    let mut group = c.benchmark_group("editor_frame");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(6));
    for (name, file) in cases {
        let mut harness = editor(file, dir.path().join("config"));
        let vertices = harness.state().doc.asset().vertex_count();
        println!(
            "{name}: {vertices} vertices, {} regions",
            harness.state().doc.project.regions.len()
        );
        let mut t = 0.0f64;
        group.bench_function(BenchmarkId::new("drag", name), |b| {
            b.iter(|| {
                // A slider drag: a new value of the first DOF every frame.
                t += 0.05;
                let value = 40.0 * t.sin();
                harness.state_mut().doc.set_value(0, 0, value);
                harness.step();
            })
        });
        let app = harness.state();
        println!(
            "{name}: last frame: interpolation {:.3} ms, draw {:.1} ms",
            app.derived.eval_ms, app.views.viewport.gpu_ms
        );
    }
    group.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
