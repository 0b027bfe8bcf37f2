//! The measurement that chose the sparse morph layout of `posespace::gpu` (see the
//! `gpu_data` module docs for the numbers it gave on lavapipe). Kept so the choice can be
//! re-checked on real GPUs: `cargo bench --bench morph_layout`.
//!
//! Synthetic mesh: 100k vertices skinned to 32 joints (four influences each), 64 shapes each
//! moving a random 10% of the vertices (position and normal deltas). Two layouts:
//!
//! - **per-shape lists**: each shape's touched vertices with their deltas; per frame one
//!   dispatch per *active* shape adds `w Δ` into a per-vertex sum buffer (vertices within a
//!   shape are distinct, and dispatches are ordered, so there are no races), then one pass
//!   over all vertices reads the sums, zeroes them and skins;
//! - **per-vertex CSR**: each vertex's (shape, Δp, Δn) entries; one fused pass over all
//!   vertices reads every entry's shape id and the deltas of those whose weight is nonzero.
//!
//! Each timed iteration uploads the weights, dispatches, submits and waits.
#![allow(clippy::print_stdout, clippy::unwrap_used, clippy::expect_used)]

use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Quat, Vec3};
use posespace::gpu::GpuContext;
use wgpu::util::DeviceExt;

const VERTICES: usize = 100_000;
const SHAPES: usize = 64;
const JOINTS: usize = 32;
const TOUCHED: f64 = 0.10;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ShapeDispatch {
    first: u32,
    count: u32,
    normal_first: u32,
    weight: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Params {
    vertex_count: u32,
    read_sums: u32,
    pad: [u32; 2],
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Layout {
    PerShape,
    /// CSR that skips zero-weight deltas.
    Csr,
    /// CSR that reads every delta (no divergent branch).
    CsrDense,
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
}

struct Data {
    base: Vec<[f32; 8]>,
    skin: Vec<[u32; 6]>,
    palette: Vec<Mat4>,
    /// Per shape: (vertex, Δp, Δn), vertices ascending.
    shapes: Vec<Vec<(u32, Vec3, Vec3)>>,
}

/// `localized`: each shape moves a random 10% of a window of 25% of the vertex range (a
/// corrective acts on a region); else a random 10% of all vertices.
fn synthetic(localized: bool) -> Data {
    let mut rng = Rng(7);
    let base = (0..VERTICES)
        .map(|_| {
            let p = [rng.unit(), rng.unit(), rng.unit()];
            [p[0], p[1], p[2], 1.0, 0.0, 1.0, 0.0, 0.0]
        })
        .collect();
    let skin = (0..VERTICES)
        .map(|_| {
            let j: Vec<u32> = (0..4)
                .map(|_| (rng.next() % JOINTS as u64) as u32)
                .collect();
            let w = [0.4f32, 0.3, 0.2, 0.1];
            [
                j[0] | (j[1] << 16),
                j[2] | (j[3] << 16),
                w[0].to_bits(),
                w[1].to_bits(),
                w[2].to_bits(),
                w[3].to_bits(),
            ]
        })
        .collect();
    let palette = (0..JOINTS)
        .map(|j| {
            Mat4::from_rotation_translation(
                Quat::from_rotation_y(j as f32 * 0.1),
                Vec3::splat(j as f32 * 0.01),
            )
        })
        .collect();
    let shapes = (0..SHAPES)
        .map(|_| {
            let mut entries = Vec::new();
            let (start, len, p) = if localized {
                let len = VERTICES / 4;
                let start = (rng.next() as usize) % (VERTICES - len);
                (start, len, TOUCHED as f32 * 4.0)
            } else {
                (0, VERTICES, TOUCHED as f32)
            };
            for v in start as u32..(start + len) as u32 {
                if rng.unit() < p {
                    entries.push((v, Vec3::splat(rng.unit() - 0.5), Vec3::splat(0.01)));
                }
            }
            entries
        })
        .collect();
    Data {
        base,
        skin,
        palette,
        shapes,
    }
}

fn storage(read_only: bool, binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn uniform(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

fn buffer(device: &wgpu::Device, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents,
        usage,
    })
}

fn bind(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(u32, wgpu::BindingResource<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry<'_>> = buffers
        .iter()
        .map(|(binding, resource)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: resource.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout,
        entries: &entries,
    })
}

fn groups(items: usize) -> (u32, u32) {
    let g = items.div_ceil(64) as u32;
    if g <= 65_535 {
        (g.max(1), 1)
    } else {
        (65_535, g.div_ceil(65_535))
    }
}

fn main() {
    let context = GpuContext::new_headless().expect("no adapter");
    let device = &context.device;
    let queue = &context.queue;
    println!("adapter: {}", context.describe());
    let localized = std::env::args().any(|a| a == "--localized");
    let data = synthetic(localized);
    println!("shapes localized to regions: {localized} (pass --localized to change)");
    let nnz: usize = data.shapes.iter().map(Vec::len).sum();
    println!("{VERTICES} vertices, {SHAPES} shapes, {nnz} nonzero deltas");

    let usage_ro = wgpu::BufferUsages::STORAGE;
    let usage_rw = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
    let base = buffer(device, bytemuck::cast_slice(&data.base), usage_ro);
    let skin = buffer(device, bytemuck::cast_slice(&data.skin), usage_ro);
    let palette = buffer(device, bytemuck::cast_slice(&data.palette), usage_rw);
    let out = buffer(device, &vec![0u8; VERTICES * 32], usage_rw);
    let sums = buffer(device, &vec![0u8; VERTICES * 32], usage_rw);
    let params_buffer = buffer(
        device,
        &[0u8; 16],
        wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    );

    // Per-shape lists.
    let mut shape_dp = Vec::with_capacity(nnz);
    let mut shape_dn = Vec::with_capacity(nnz);
    let mut ranges = Vec::new();
    for entries in &data.shapes {
        ranges.push((shape_dp.len() as u32, entries.len() as u32));
        for (v, dp, dn) in entries {
            shape_dp.push([dp.x, dp.y, dp.z, f32::from_bits(*v)]);
            shape_dn.push([dn.x, dn.y, dn.z, 0.0]);
        }
    }
    // Per-vertex CSR.
    let mut per_vertex: Vec<Vec<(u32, Vec3, Vec3)>> = vec![Vec::new(); VERTICES];
    for (s, entries) in data.shapes.iter().enumerate() {
        for (v, dp, dn) in entries {
            per_vertex[*v as usize].push((s as u32, *dp, *dn));
        }
    }
    let mut row = vec![0u32];
    let (mut csr_shape, mut csr_dp, mut csr_dn) = (Vec::new(), Vec::new(), Vec::new());
    for entries in &per_vertex {
        for (s, dp, dn) in entries {
            csr_shape.push(*s);
            csr_dp.push([dp.x, dp.y, dp.z, 0.0]);
            csr_dn.push([dn.x, dn.y, dn.z, 0.0]);
        }
        row.push(csr_shape.len() as u32);
    }

    let align = device.limits().min_uniform_buffer_offset_alignment as usize;
    let slot = align.max(size_of::<ShapeDispatch>());
    let dispatch_buffer = buffer(
        device,
        &vec![0u8; slot * SHAPES],
        wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    );
    let weights_buffer = buffer(device, &vec![0u8; SHAPES * 4], usage_rw);
    let shape_dp_buffer = buffer(device, bytemuck::cast_slice(&shape_dp), usage_ro);
    let shape_dn_buffer = buffer(device, bytemuck::cast_slice(&shape_dn), usage_ro);
    let row_buffer = buffer(device, bytemuck::cast_slice(&row), usage_ro);
    let csr_shape_buffer = buffer(device, bytemuck::cast_slice(&csr_shape), usage_ro);
    let csr_dp_buffer = buffer(device, bytemuck::cast_slice(&csr_dp), usage_ro);
    let csr_dn_buffer = buffer(device, bytemuck::cast_slice(&csr_dn), usage_ro);

    let layout0 = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[
            storage(true, 0),
            storage(true, 1),
            storage(true, 2),
            storage(false, 3),
            storage(false, 4),
            uniform(5, false),
        ],
    });
    let layout1 = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[storage(true, 0), storage(true, 1), uniform(2, true)],
    });
    let layout2 = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[
            storage(true, 0),
            storage(true, 1),
            storage(true, 2),
            storage(true, 3),
            storage(true, 4),
        ],
    });
    let group0 = bind(
        device,
        &layout0,
        &[
            (0, base.as_entire_binding()),
            (1, skin.as_entire_binding()),
            (2, palette.as_entire_binding()),
            (3, out.as_entire_binding()),
            (4, sums.as_entire_binding()),
            (5, params_buffer.as_entire_binding()),
        ],
    );
    let group1 = bind(
        device,
        &layout1,
        &[
            (0, shape_dp_buffer.as_entire_binding()),
            (1, shape_dn_buffer.as_entire_binding()),
            (
                2,
                wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &dispatch_buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(16),
                }),
            ),
        ],
    );
    let group2 = bind(
        device,
        &layout2,
        &[
            (0, row_buffer.as_entire_binding()),
            (1, csr_shape_buffer.as_entire_binding()),
            (2, csr_dp_buffer.as_entire_binding()),
            (3, csr_dn_buffer.as_entire_binding()),
            (4, weights_buffer.as_entire_binding()),
        ],
    );
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(include_str!("morph_layout.wgsl").into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&layout0), Some(&layout1), Some(&layout2)],
        immediate_size: 0,
    });
    let pipeline = |entry: &str| {
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&layout),
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    };
    let shape_morph = pipeline("shape_morph");
    let shape_skin = pipeline("shape_skin");
    let csr_deform = pipeline("csr_deform");
    let csr_dense = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("csr_dense"),
        layout: Some(&layout),
        module: &module,
        entry_point: Some("csr_deform"),
        compilation_options: wgpu::PipelineCompilationOptions {
            constants: &[("CSR_SKIP_ZERO", 0.0)],
            ..Default::default()
        },
        cache: None,
    });

    let run = |layout: Layout, active: usize| {
        let csr = layout != Layout::PerShape;
        // Active shapes spread over the range, as a rigger's few correctives would be.
        let active_shapes: Vec<usize> = (0..active).map(|k| k * SHAPES / active.max(1)).collect();
        let mut weights = vec![0f32; SHAPES];
        for &s in &active_shapes {
            weights[s] = 0.5;
        }
        let mut slots = vec![0u8; slot * SHAPES];
        for (k, &s) in active_shapes.iter().enumerate() {
            let d = ShapeDispatch {
                first: ranges[s].0,
                count: ranges[s].1,
                normal_first: ranges[s].0,
                weight: weights[s],
            };
            slots[k * slot..k * slot + 16].copy_from_slice(bytemuck::bytes_of(&d));
        }
        let params = Params {
            vertex_count: VERTICES as u32,
            read_sums: u32::from(active > 0),
            pad: [0; 2],
        };
        let mut encoder = device.create_command_encoder(&Default::default());
        if csr {
            queue.write_buffer(&weights_buffer, 0, bytemuck::cast_slice(&weights));
        } else {
            queue.write_buffer(&dispatch_buffer, 0, &slots[..slot * active.max(1)]);
        }
        queue.write_buffer(&params_buffer, 0, bytemuck::bytes_of(&params));
        queue.write_buffer(&palette, 0, bytemuck::cast_slice(&data.palette));
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_bind_group(0, &group0, &[]);
            pass.set_bind_group(1, &group1, &[0]);
            pass.set_bind_group(2, &group2, &[]);
            if csr {
                pass.set_pipeline(if layout == Layout::Csr {
                    &csr_deform
                } else {
                    &csr_dense
                });
                let (x, y) = groups(VERTICES);
                pass.dispatch_workgroups(x, y, 1);
            } else {
                pass.set_pipeline(&shape_morph);
                for (k, &s) in active_shapes.iter().enumerate() {
                    pass.set_bind_group(1, &group1, &[(k * slot) as u32]);
                    let (x, y) = groups(ranges[s].1 as usize);
                    pass.dispatch_workgroups(x, y, 1);
                }
                pass.set_pipeline(&shape_skin);
                let (x, y) = groups(VERTICES);
                pass.dispatch_workgroups(x, y, 1);
            }
        }
        queue.submit([encoder.finish()]);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("poll");
    };

    // The machine may be shared: configurations are interleaved over rounds and each
    // reports its fastest frame, the least disturbed estimate of its own cost.
    let layouts = [Layout::PerShape, Layout::Csr, Layout::CsrDense];
    let actives = [0, 4, 16, 64];
    let mut best = vec![Duration::MAX; layouts.len() * actives.len()];
    for _round in 0..12 {
        for (l, &layout) in layouts.iter().enumerate() {
            for (a, &active) in actives.iter().enumerate() {
                run(layout, active);
                for _ in 0..4 {
                    let start = Instant::now();
                    run(layout, active);
                    let slot = &mut best[l * actives.len() + a];
                    *slot = (*slot).min(start.elapsed());
                }
            }
        }
    }
    println!("layout      active  ms/frame (fastest of 48, interleaved)");
    for (l, layout) in layouts.iter().enumerate() {
        let name = match layout {
            Layout::PerShape => "per-shape",
            Layout::Csr => "csr",
            Layout::CsrDense => "csr-dense",
        };
        for (a, active) in actives.iter().enumerate() {
            let ms = best[l * actives.len() + a].as_secs_f64() * 1e3;
            println!("{name:<11} {active:>6}  {ms:>8.3}");
        }
    }
}
