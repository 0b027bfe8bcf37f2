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
use glam::{Mat4, Quat, Vec3};
use posespace::gpu::gpu_data::{DeformedVertex, MorphDelta, MorphSum, NormalDelta, RestVertex};
use posespace::gpu::{Camera, GpuContext, Renderer, RendererOptions, ViewOptions};
use posespace::mesh::{
    Mesh, MeshAsset, MeshInstance, MorphTarget, Node, Primitive, ScenePose, Skin, SkinAttributes,
    Transform, area_weighted_normals, deform,
};

const GRID: usize = 317;
const SHAPES: usize = 64;
const JOINTS: usize = 32;
const TOUCHED: f32 = 0.10;
const ACTIVE: [usize; 2] = [4, 64];
const FRAME: [u32; 2] = [1280, 720];

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The synthetic asset (see the module docs).
fn synthetic_asset() -> MeshAsset {
    let mut rng = Rng(42);
    let mut positions = Vec::with_capacity(GRID * GRID);
    for j in 0..GRID {
        for i in 0..GRID {
            let (x, z) = (i as f32 / (GRID - 1) as f32, j as f32 / (GRID - 1) as f32);
            let y = 0.05 * (x * 19.0).sin() * (z * 13.0).cos();
            positions.push(Vec3::new(x * 2.0 - 1.0, y, z * 2.0 - 1.0));
        }
    }
    let mut indices = Vec::with_capacity((GRID - 1) * (GRID - 1) * 6);
    for j in 0..GRID - 1 {
        for i in 0..GRID - 1 {
            let a = (j * GRID + i) as u32;
            let (b, c, d) = (a + 1, a + GRID as u32, a + GRID as u32 + 1);
            indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    let normals = area_weighted_normals(&positions, &indices);
    // Joints along x; each vertex weighted to the four nearest.
    let joint_x = |k: usize| k as f32 / (JOINTS - 1) as f32 * 2.0 - 1.0;
    let (joints, weights) = positions
        .iter()
        .map(|p| {
            let nearest = ((p.x + 1.0) * 0.5 * (JOINTS - 1) as f32).round() as usize;
            let first = nearest.saturating_sub(1).min(JOINTS - 4);
            let slots: [u16; 4] = std::array::from_fn(|s| (first + s) as u16);
            let raw = slots.map(|k| 1.0 / (0.05 + (p.x - joint_x(usize::from(k))).abs()));
            let sum: f32 = raw.iter().sum();
            (slots, raw.map(|w| w / sum))
        })
        .unzip();
    // Each shape is a smooth bump over a disc covering TOUCHED of the sheet, as a
    // corrective acts on a region; its normal deltas tilt the normals along the slope.
    let radius = (4.0 * TOUCHED / std::f32::consts::PI).sqrt();
    let targets = (0..SHAPES)
        .map(|_| {
            let center = Vec3::new(
                (rng.unit() * 2.0 - 1.0) * (1.0 - radius),
                0.0,
                (rng.unit() * 2.0 - 1.0) * (1.0 - radius),
            );
            let mut position_deltas = vec![Vec3::ZERO; positions.len()];
            let mut normal_deltas = vec![Vec3::ZERO; positions.len()];
            for (v, p) in positions.iter().enumerate() {
                let offset = Vec3::new(p.x - center.x, 0.0, p.z - center.z);
                let t = offset.length() / radius;
                if t < 1.0 {
                    let falloff = 1.0 - t * t;
                    position_deltas[v] = Vec3::new(0.0, 0.08 * falloff * falloff, 0.0);
                    // Normal of the bump: minus its gradient in x and z.
                    let slope = 0.08 * 4.0 * falloff / (radius * radius);
                    normal_deltas[v] = offset * slope;
                }
            }
            MorphTarget {
                position_deltas,
                normal_deltas: Some(normal_deltas),
            }
        })
        .collect();
    let mut nodes: Vec<Node> = (0..JOINTS)
        .map(|k| Node {
            name: format!("joint{k}"),
            parent: k.checked_sub(1),
            children: if k + 1 < JOINTS {
                vec![k + 1]
            } else {
                Vec::new()
            },
            rest: Transform {
                translation: if k == 0 {
                    Vec3::new(joint_x(0), 0.0, 0.0)
                } else {
                    Vec3::new(joint_x(k) - joint_x(k - 1), 0.0, 0.0)
                },
                ..Transform::IDENTITY
            },
        })
        .collect();
    nodes.push(Node {
        name: "sheet".into(),
        parent: None,
        children: Vec::new(),
        rest: Transform::IDENTITY,
    });
    let mut asset = MeshAsset {
        name: "synthetic".into(),
        nodes,
        meshes: vec![Mesh {
            name: "sheet".into(),
            primitives: vec![Primitive {
                positions,
                normals,
                normals_generated: true,
                indices,
                targets,
                skin: Some(SkinAttributes { joints, weights }),
                base_color: [0.8, 0.7, 0.6, 1.0],
            }],
            target_names: (0..SHAPES).map(|s| format!("shape{s}")).collect(),
            default_weights: vec![0.0; SHAPES],
        }],
        skins: Vec::new(),
        instances: vec![MeshInstance {
            node: JOINTS,
            mesh: 0,
            skin: Some(0),
            weights: None,
        }],
        ..MeshAsset::default()
    };
    let world = asset.world_from_local(&asset.rest_locals());
    asset.skins.push(Skin {
        name: "chain".into(),
        joints: (0..JOINTS).collect(),
        inverse_bind_matrices: world[..JOINTS].iter().map(Mat4::inverse).collect(),
        skeleton: Some(0),
    });
    asset
}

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
        asset: synthetic_asset(),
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
