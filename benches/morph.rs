//! Deformation cost: the CPU reference and the GPU (whatever adapter `GpuContext` finds;
//! lavapipe on the project's machines), on a synthetic character-sized mesh.
//!
//! Mesh: a 317 × 317 wavy sheet (100,489 vertices, 200k triangles) skinned to a chain of
//! 32 joints (four influences per vertex), with 64 shapes each a smooth bump over a random
//! disc covering 10% of the vertices (position and normal deltas). Poses: every joint bent a little, and 4 (then
//! all 64) shapes at weight 0.5.
//!
//! Benchmarks (criterion, throughput in vertices):
//! - `cpu_deform/active`: `posespace::mesh::deform`, the CPU reference;
//! - `gpu_set_pose/active`: one `Renderer::set_pose` and waiting for it (`device.poll`);
//! - `gpu_frame/active`: `set_pose` + `render` at 1280 × 720 (4× MSAA where supported) and
//!   waiting, no read-back.
//!
//! Afterwards a summary compares each GPU `set_pose` with the memory-bandwidth bound of the
//! bytes it touches, using this machine's bandwidth measured by a 256 MiB memcpy, and
//! times whole frames with and without MSAA. `POSESPACE_BENCH_SUMMARY_ONLY=1` prints only
//! the summary (quick, and less exposed to a busy machine: it reports fastest runs).
#![allow(
    clippy::print_stdout,
    clippy::unwrap_used,
    clippy::expect_used,
    missing_docs
)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Quat;
use posespace::gpu::gpu_data::{DeformedVertex, MorphDelta, MorphSum, NormalDelta, RestVertex};
use posespace::gpu::{Camera, GpuContext, Renderer, RendererOptions, ViewOptions};
mod synthetic_mesh;

use posespace::mesh::{MeshAsset, ScenePose, deform};
use synthetic_mesh::{JOINTS, SHAPES};

const ACTIVE: [usize; 2] = [4, 64];
const FRAME: [u32; 2] = [1280, 720];

/// Every joint bent a little; `active` shapes (spread over the range) at weight 0.5.
fn pose(asset: &MeshAsset, active: usize) -> ScenePose {
    let mut pose = ScenePose::rest(asset);
    for local in &mut pose.locals[..JOINTS] {
        local.rotation = Quat::from_rotation_z(0.03);
    }
    for k in 0..active {
        pose.weights[k * SHAPES / active] = 0.5;
    }
    pose
}

/// Bytes a GPU `set_pose` reads and writes in device memory: per vertex the rest vertex,
/// the morph sum (read and cleared, when any shape is active) and the deformed vertex; per
/// active entry its deltas and a read-modify-write of the sum. (The 33-matrix palette stays
/// in cache.)
fn gpu_bytes(vertices: usize, entries: usize, morphing: bool) -> usize {
    let sums = if morphing {
        2 * size_of::<MorphSum>()
    } else {
        0
    };
    let per_vertex = size_of::<RestVertex>() + sums + size_of::<DeformedVertex>();
    let per_entry = size_of::<MorphDelta>() + size_of::<NormalDelta>() + 2 * size_of::<MorphSum>();
    vertices * per_vertex + entries * per_entry
}

/// This machine's memory bandwidth (bytes/s) from the best of five 256 MiB copies, counting
/// the read and the write.
fn memcpy_bandwidth() -> f64 {
    let size = 256 << 20;
    let source = vec![1u8; size];
    let mut target = vec![0u8; size];
    let best = (0..5)
        .map(|_| {
            let start = Instant::now();
            target.copy_from_slice(black_box(&source));
            black_box(&target);
            start.elapsed()
        })
        .min()
        .unwrap_or(Duration::MAX);
    2.0 * size as f64 / best.as_secs_f64()
}

struct Setup {
    asset: MeshAsset,
    context: Option<GpuContext>,
}

fn setup() -> Setup {
    let context = match GpuContext::new_headless() {
        Ok(context) => {
            println!("adapter: {}", context.describe());
            Some(context)
        }
        Err(error) => {
            println!("no adapter ({error}): GPU benchmarks skipped");
            None
        }
    };
    Setup {
        asset: synthetic_mesh::synthetic_asset(SHAPES),
        context,
    }
}

fn renderer(setup: &Setup, context: &GpuContext) -> Renderer {
    Renderer::new(
        &context.device,
        &context.queue,
        &setup.asset,
        context.renderer_options(),
        FRAME,
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    let setup = setup();
    if std::env::var("POSESPACE_BENCH_SUMMARY_ONLY").is_ok_and(|v| v == "1") {
        if let Some(context) = &setup.context {
            let mut renderer = renderer(&setup, context);
            summary(&setup, &mut renderer);
            frame_summary(
                &setup,
                context,
                &frame_camera(&setup),
                &ViewOptions::default(),
            );
        }
        return;
    }
    let vertices = setup.asset.meshes[0].primitives[0].vertex_count() as u64;
    let mut group = c.benchmark_group("cpu_deform");
    group.throughput(Throughput::Elements(vertices));
    for active in ACTIVE {
        let pose = pose(&setup.asset, active);
        group.bench_with_input(BenchmarkId::from_parameter(active), &pose, |b, pose| {
            b.iter(|| deform(&setup.asset, black_box(pose)));
        });
    }
    group.finish();
    let Some(context) = &setup.context else {
        return;
    };
    let mut renderer = renderer(&setup, context);
    let camera = frame_camera(&setup);
    let view = ViewOptions::default();
    let mut group = c.benchmark_group("gpu_set_pose");
    group.throughput(Throughput::Elements(vertices));
    for active in ACTIVE {
        let pose = pose(&setup.asset, active);
        group.bench_with_input(BenchmarkId::from_parameter(active), &pose, |b, pose| {
            b.iter(|| {
                renderer.set_pose(pose).unwrap();
                renderer.wait().unwrap();
            });
        });
    }
    group.finish();
    let mut group = c.benchmark_group("gpu_frame");
    group.throughput(Throughput::Elements(vertices));
    for active in ACTIVE {
        let pose = pose(&setup.asset, active);
        group.bench_with_input(BenchmarkId::from_parameter(active), &pose, |b, pose| {
            b.iter(|| {
                renderer.set_pose(pose).unwrap();
                renderer.render(&camera, &view).unwrap();
                renderer.wait().unwrap();
            });
        });
    }
    group.finish();
    summary(&setup, &mut renderer);
    frame_summary(&setup, context, &camera, &view);
}

/// Where a frame's time goes: `set_pose` alone, and whole frames with and without MSAA.
fn frame_summary(setup: &Setup, context: &GpuContext, camera: &Camera, view: &ViewOptions) {
    let pose = pose(&setup.asset, 4);
    println!();
    println!(
        "frame at {}x{}, 4 active shapes (fastest of 5):",
        FRAME[0], FRAME[1]
    );
    for sample_count in [1, 4] {
        let options = RendererOptions {
            sample_count,
            ..context.renderer_options()
        };
        let Ok(mut renderer) = Renderer::new(
            &context.device,
            &context.queue,
            &setup.asset,
            options,
            FRAME,
        ) else {
            println!("  {sample_count}x MSAA: unsupported");
            continue;
        };
        let time = fastest(5, || {
            renderer.set_pose(&pose).unwrap();
            renderer.render(camera, view).unwrap();
            renderer.wait().unwrap();
        });
        println!(
            "  {sample_count}x MSAA: {:.1} ms per frame",
            time.as_secs_f64() * 1e3
        );
    }
}

/// Looking down at the sheet from 0.6 rad above the horizon.
fn frame_camera(setup: &Setup) -> Camera {
    Camera {
        pitch: 0.6,
        ..Camera::framing(
            &deform(&setup.asset, &pose(&setup.asset, 0))
                .bounds()
                .unwrap(),
            FRAME[0] as f32 / FRAME[1] as f32,
        )
    }
}

/// Fastest of `runs` calls of `f`.
fn fastest(runs: usize, mut f: impl FnMut()) -> Duration {
    f();
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .min()
        .unwrap_or(Duration::MAX)
}

fn summary(setup: &Setup, renderer: &mut Renderer) {
    let bandwidth = memcpy_bandwidth();
    let stats = renderer.stats();
    println!();
    println!(
        "memcpy bandwidth: {:.2} GB/s (256 MiB copy, read + write)",
        bandwidth / 1e9
    );
    println!(
        "mesh: {} vertices, {} shapes, {} nonzero deltas",
        stats.vertices, stats.shapes, stats.morph_entries
    );
    // Interleaved rounds, fastest run of each: the least disturbed estimate on a shared
    // machine.
    let actives = [0, 4, 16, 64];
    let poses: Vec<ScenePose> = actives.iter().map(|&a| pose(&setup.asset, a)).collect();
    let mut best = vec![Duration::MAX; actives.len()];
    for _round in 0..8 {
        for (k, pose) in poses.iter().enumerate() {
            let time = fastest(4, || {
                renderer.set_pose(pose).unwrap();
                renderer.wait().unwrap();
            });
            best[k] = best[k].min(time);
        }
    }
    println!("active  set_pose   Mvert/s   bytes touched  bound      of bound");
    let targets = &setup.asset.meshes[0].primitives[0].targets;
    for (k, &active) in actives.iter().enumerate() {
        let entries: usize = (0..SHAPES)
            .filter(|&s| poses[k].weight(s) != 0.0)
            .map(|s| targets[s].nonzero_vertices())
            .sum();
        let bytes = gpu_bytes(stats.vertices, entries, active > 0);
        let bound = bytes as f64 / bandwidth;
        let time = best[k].as_secs_f64();
        println!(
            "{active:>6}  {:>7.2} ms  {:>7.1}  {:>9.1} MB  {:>6.2} ms  {:>6.1}%",
            time * 1e3,
            stats.vertices as f64 / time / 1e6,
            bytes as f64 / 1e6,
            bound * 1e3,
            100.0 * bound / time
        );
    }
}

criterion_group! {
    name = morph;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    targets = benches
}
criterion_main!(morph);
