//! Benchmarks of what the pose-space view computes per change of pose: a 128×128 slice (classified
//! through the `Locator`'s walk) and the hull's section, for the demo region and a random 6-D set of
//! 200 samples; the RBF baselines' build and a 100-point weight curve; and what the coverage panel
//! measures after each edit (coverage, Sculpt next, the hull-widening suggestion), for the demo
//! region and the same 6-D set.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

#[allow(dead_code)] // shared with the interp bench, which uses more of it
mod inputs;

use criterion::{Criterion, criterion_group, criterion_main};
use posespace::demo::DEMO_PROJECT_JSON;
use posespace::interp::{
    BuildOptions, Locator, PoseSpace, Rbf, RbfKernel, Slice, SliceSpec, coverage, hull_section,
    sculpt_next, suggest_next_pose,
};
use posespace::rig::{RegionSpace, parse_project};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn demo() -> PoseSpace {
    let project = parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).unwrap();
    let shapes = project.driven_shapes();
    RegionSpace::build(&project.regions[0], &shapes)
        .unwrap()
        .space
}

fn random6() -> PoseSpace {
    let options = BuildOptions {
        ranges: Some(vec![(0.0, 1.0); 6]),
        ..BuildOptions::default()
    };
    PoseSpace::build(&inputs::build_set(6, 200), &options).unwrap()
}

fn spaces() -> [(&'static str, PoseSpace, Vec<f64>); 3] {
    [
        ("demo_rest", demo(), vec![0.0, 0.0, 0.0]),
        ("demo_mid", demo(), vec![0.3, 0.2, 0.5]),
        ("d6_n200", random6(), vec![0.5; 6]),
    ]
}

fn slice(c: &mut Criterion) {
    let mut group = c.benchmark_group("slice128");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, space, origin) in spaces() {
        let spec = SliceSpec {
            origin: origin.clone(),
            axes: [0, 1],
            window: [(0.0, 1.0), (0.0, 1.0)],
            size: [128, 128],
        };
        group.bench_function(name, |b| {
            b.iter(|| Slice::classify(black_box(&space), spec.clone()).unwrap())
        });
        group.bench_function(format!("{name}_hull_section"), |b| {
            b.iter(|| hull_section(black_box(&space), &origin, [0, 1]))
        });
    }
    group.finish();
}

fn curves(c: &mut Criterion) {
    let mut group = c.benchmark_group("curves");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, space, origin) in spaces() {
        let d = space.dim();
        group.bench_function(format!("{name}_rbf_build"), |b| {
            b.iter(|| Rbf::build(black_box(&space), RbfKernel::ThinPlate).unwrap())
        });
        let gaussian = Rbf::build(&space, RbfKernel::Gaussian { epsilon: 1.0 }).unwrap();
        let thin = Rbf::build(&space, RbfKernel::ThinPlate).unwrap();
        let mut out = vec![0.0; space.num_samples()];
        group.bench_function(format!("{name}_curve100"), |b| {
            b.iter(|| {
                let mut locator = Locator::default();
                let mut u = vec![0.0; d];
                for i in 0..100 {
                    let t = i as f64 / 99.0;
                    u.iter_mut().zip(&origin).for_each(|(x, o)| *x = t * o);
                    black_box(space.evaluate_normalized(&u, &mut locator));
                    gaussian.weights_normalized_into(&u, &mut out);
                    thin.weights_normalized_into(&u, &mut out);
                }
            })
        });
    }
    group.finish();
}

/// The coverage panel's steps, with its settings (20,000 coverage samples, 5-unit steps, every
/// corrective of size 1).
fn coverage_panel(c: &mut Criterion) {
    let mut group = c.benchmark_group("coverage_panel");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, space) in [("demo", demo()), ("d6_n200", random6())] {
        let steps = vec![5.0; space.dim()];
        let sizes = vec![1.0; space.num_samples()];
        group.bench_function(format!("{name}_coverage"), |b| {
            b.iter(|| coverage(black_box(&space), 20_000, 1))
        });
        group.bench_function(format!("{name}_sculpt_next"), |b| {
            b.iter(|| sculpt_next(black_box(&space), &steps, &sizes))
        });
        group.bench_function(format!("{name}_suggest_next_pose"), |b| {
            b.iter(|| suggest_next_pose(black_box(&space), &steps))
        });
    }
    group.finish();
}

criterion_group!(benches, slice, curves, coverage_panel);
criterion_main!(benches);
