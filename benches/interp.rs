//! Benchmarks of the interpolation engine on the inputs `benches/scipy_reference.py` times with scipy:
//! building the pose space, dragged single queries (returned, and into a kept result), random
//! batches, and poses outside the hull.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod inputs;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use posespace::interp::{BatchWeights, BuildOptions, Evaluation, Locator, PoseSpace};
use std::hint::black_box;
use std::time::Duration;

fn unit_box(d: usize) -> BuildOptions {
    BuildOptions {
        ranges: Some(vec![(0.0, 1.0); d]),
        ..BuildOptions::default()
    }
}

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for d in 2..=6 {
        for n in [10, 50, 200, 1000] {
            let points = inputs::build_set(d, n);
            let options = unit_box(d);
            group.bench_with_input(BenchmarkId::new(format!("d{d}"), n), &points, |b, p| {
                b.iter(|| PoseSpace::build(black_box(p), &options).unwrap())
            });
        }
    }
    group.finish();
}

/// A smooth closed path through the middle of the samples, the way a slider drag moves.
fn drag_path(points: &[Vec<f64>], steps: usize) -> Vec<f64> {
    let d = points[0].len();
    let mean: Vec<f64> = (0..d)
        .map(|c| points.iter().map(|p| p[c]).sum::<f64>() / points.len() as f64)
        .collect();
    let mut out = Vec::with_capacity(steps * d);
    for i in 0..steps {
        let t = i as f64 / steps as f64 * std::f64::consts::TAU;
        for c in 0..d {
            out.push(mean[c] + 0.2 * ((c + 1) as f64 * t + c as f64).sin());
        }
    }
    out
}

fn queries(c: &mut Criterion) {
    let sets = [
        (2, 10),
        (2, 50),
        (2, 200),
        (2, 1000),
        (2, 2000),
        (3, 200),
        (4, 200),
        (6, 50),
        (6, 200),
    ];
    // Each set is triangulated once, for both groups.
    let spaces: Vec<(usize, usize, Vec<Vec<f64>>, PoseSpace)> = sets
        .iter()
        .map(|&(d, n)| {
            let points = inputs::build_set(d, n);
            let space = PoseSpace::build(&points, &unit_box(d)).unwrap();
            (d, n, points, space)
        })
        .collect();
    let mut group = c.benchmark_group("batch");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for (d, n, points, space) in &spaces {
        let (d, n) = (*d, *n);
        let batch = inputs::query_batch(points, 10_000);
        let mut out = BatchWeights::default();
        group.throughput(Throughput::Elements(10_000));
        group.bench_function(BenchmarkId::new(format!("d{d}"), n), |b| {
            b.iter(|| space.weights_batch(black_box(&batch), &mut out))
        });
    }
    group.finish();
    drag_group(c, "drag", &spaces, |space, q, locator| {
        black_box(space.evaluate(q, locator).unwrap());
    });
    // The same drag into one kept result (`evaluate_into`, what a bake or a driver uses).
    let mut kept = Evaluation::default();
    drag_group(c, "drag_kept", &spaces, |space, q, locator| {
        space.evaluate_into(q, locator, &mut kept).unwrap();
        black_box(&kept);
    });
}

/// One benchmark group of drags: `query` on each pose of each set's path, with one `Locator` per
/// pass.
fn drag_group(
    c: &mut Criterion,
    name: &str,
    spaces: &[(usize, usize, Vec<Vec<f64>>, PoseSpace)],
    mut query: impl FnMut(&PoseSpace, &[f64], &mut Locator),
) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for (d, n, points, space) in spaces {
        let (d, n) = (*d, *n);
        let path = drag_path(points, 4096);
        group.throughput(Throughput::Elements(4096));
        group.bench_function(BenchmarkId::new(format!("d{d}"), n), |b| {
            b.iter(|| {
                let mut locator = Locator::default();
                for q in path.chunks_exact(d) {
                    query(space, q, &mut locator);
                }
            })
        });
    }
    group.finish();
}

fn outside(c: &mut Criterion) {
    let mut group = c.benchmark_group("outside");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    let (d, n) = (6, 100);
    let points = inputs::build_set(d, n);
    let space = PoseSpace::build(&points, &unit_box(d)).unwrap();
    // Poses well outside the unit box in random directions, each evaluated from a fresh locator.
    let mut rng = inputs::SplitMix64::new(99);
    let far: Vec<Vec<f64>> = (0..1000)
        .map(|_| (0..d).map(|_| rng.uniform() * 3.0 - 1.0).collect())
        .collect();
    let far: Vec<Vec<f64>> = far
        .into_iter()
        .filter(|q| q.iter().any(|&x| !(0.0..=1.0).contains(&x)))
        .collect();
    group.throughput(Throughput::Elements(far.len() as u64));
    group.bench_function(BenchmarkId::new("d6", n), |b| {
        b.iter(|| {
            for q in &far {
                black_box(space.evaluate(q, &mut Locator::default()).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, build, queries, outside);
criterion_main!(benches);
