//! Deformation in a compute pass: the asset's buffers, the morph and skinning pipelines,
//! and the per-frame upload and dispatch (see `gpu_data` for the layout).

use glam::Mat4;

use super::GpuError;
use super::device_util::{buffer_with, workgroups, zeroed_buffer};
use super::gpu_data::{DeformedVertex, MorphDispatch, MorphSum, SkinParams};
use super::scene_data::SceneData;
use crate::mesh::{MeshAsset, ScenePose};

/// Whether `device`'s limits allow the compute deformer (WebGL2-level limits, as eframe
/// requests on the GL backend, allow no storage buffers at all).
pub(crate) fn compute_supported(device: &wgpu::Device) -> bool {
    let limits = device.limits();
    limits.max_storage_buffers_per_shader_stage >= 4
        && limits.max_uniform_buffers_per_shader_stage >= 1
        && limits.max_compute_workgroups_per_dimension >= 1
        && limits.max_compute_invocations_per_workgroup >= 64
        && limits.max_compute_workgroup_size_x >= 64
}

/// Morph + skinning on the GPU for one asset.
pub(crate) struct ComputeDeformer {
    queue: wgpu::Queue,
    /// The asset's nodes and skins (no meshes): what posing needs.
    rig: MeshAsset,
    /// The scene layout, with the big per-vertex arrays already uploaded and dropped.
    data: SceneData,
    vertex_count: u32,
    max_workgroups: u32,
    dispatch_stride: u64,
    palette: wgpu::Buffer,
    deformed: wgpu::Buffer,
    params: wgpu::Buffer,
    dispatch: wgpu::Buffer,
    skin_pipeline: wgpu::ComputePipeline,
    morph_pipeline: wgpu::ComputePipeline,
    skin_group: wgpu::BindGroup,
    morph_group: wgpu::BindGroup,
}

const STORAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE;

fn entry(binding: u32, ty: wgpu::BufferBindingType, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

const READ: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: true };
const WRITE: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: false };
const UNIFORM: wgpu::BufferBindingType = wgpu::BufferBindingType::Uniform;

impl ComputeDeformer {
    /// Uploads `data` (built from `asset`) and builds the pipelines.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        asset: &MeshAsset,
        mut data: SceneData,
    ) -> Result<Self, GpuError> {
        let limits = device.limits();
        if !compute_supported(device) {
            return Err(GpuError::Unsupported(format!(
                "the device's limits allow no compute deformer ({} storage buffers per \
                 shader stage, {} compute invocations per workgroup)",
                limits.max_storage_buffers_per_shader_stage,
                limits.max_compute_invocations_per_workgroup
            )));
        }
        let vertex_count = data.vertex_count()?;
        let vertex_bytes = |size: usize| data.rest.len() as u64 * size as u64;
        let rest = buffer_with(
            device,
            "rest vertices",
            bytemuck::cast_slice(&data.rest),
            STORAGE,
        )?;
        let palette = zeroed_buffer(
            device,
            "joint palette",
            (data.palette_len * size_of::<Mat4>()) as u64,
            STORAGE | wgpu::BufferUsages::COPY_DST,
        )?;
        let sums = zeroed_buffer(
            device,
            "morph sums",
            vertex_bytes(size_of::<MorphSum>()),
            STORAGE,
        )?;
        let deformed = zeroed_buffer(
            device,
            "deformed vertices",
            vertex_bytes(size_of::<DeformedVertex>()),
            STORAGE | wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC,
        )?;
        let deltas = buffer_with(
            device,
            "morph deltas",
            bytemuck::cast_slice(&data.deltas),
            STORAGE,
        )?;
        let normal_deltas = buffer_with(
            device,
            "morph normal deltas",
            bytemuck::cast_slice(&data.normal_deltas),
            STORAGE,
        )?;
        let uniform_usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        let params = zeroed_buffer(
            device,
            "skin params",
            size_of::<SkinParams>() as u64,
            uniform_usage,
        )?;
        let dispatch_stride = u64::from(limits.min_uniform_buffer_offset_alignment)
            .max(size_of::<MorphDispatch>() as u64);
        let slots = data.shapes.iter().filter(|s| s.count > 0).count().max(1) as u64;
        let dispatch = zeroed_buffer(
            device,
            "morph dispatches",
            slots * dispatch_stride,
            uniform_usage,
        )?;

        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("morph.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/morph.wgsl").into()),
        });
        let skin_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("skin"),
            entries: &[
                entry(0, READ, false),
                entry(1, READ, false),
                entry(2, WRITE, false),
                entry(3, WRITE, false),
                entry(4, UNIFORM, false),
            ],
        });
        let morph_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("morph"),
            entries: &[
                entry(0, WRITE, false),
                entry(1, READ, false),
                entry(2, READ, false),
                entry(3, UNIFORM, true),
            ],
        });
        let pipeline = |layouts: &[Option<&wgpu::BindGroupLayout>], entry_point: &str| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(entry_point),
                bind_group_layouts: layouts,
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry_point),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry_point),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                cache: None,
            })
        };
        let skin_pipeline = pipeline(&[Some(&skin_layout)], "skin_vertices");
        let morph_pipeline = pipeline(&[None, Some(&morph_layout)], "morph_shape");
        let skin_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("skin"),
            layout: &skin_layout,
            entries: &[
                bind(0, rest.as_entire_binding()),
                bind(1, palette.as_entire_binding()),
                bind(2, sums.as_entire_binding()),
                bind(3, deformed.as_entire_binding()),
                bind(4, params.as_entire_binding()),
            ],
        });
        let morph_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("morph"),
            layout: &morph_layout,
            entries: &[
                bind(0, sums.as_entire_binding()),
                bind(1, deltas.as_entire_binding()),
                bind(2, normal_deltas.as_entire_binding()),
                bind(
                    3,
                    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &dispatch,
                        offset: 0,
                        size: wgpu::BufferSize::new(size_of::<MorphDispatch>() as u64),
                    }),
                ),
            ],
        });
        // The per-vertex arrays live on the GPU now.
        data.release_vertex_data();
        Ok(Self {
            queue: queue.clone(),
            rig: MeshAsset {
                nodes: asset.nodes.clone(),
                skins: asset.skins.clone(),
                ..MeshAsset::default()
            },
            data,
            vertex_count,
            max_workgroups: limits.max_compute_workgroups_per_dimension,
            dispatch_stride,
            palette,
            deformed,
            params,
            dispatch,
            skin_pipeline,
            morph_pipeline,
            skin_group,
            morph_group,
        })
    }

    /// The scene layout (parts, shapes, skeleton).
    pub fn data(&self) -> &SceneData {
        &self.data
    }

    /// Uploads `pose` (palette and active shapes) and records its compute pass into
    /// `encoder`. Returns the node world matrices, for overlays. The uploads go through
    /// the queue, so they land before `encoder`'s work whenever it is submitted.
    pub fn encode_pose(&self, encoder: &mut wgpu::CommandEncoder, pose: &ScenePose) -> Vec<Mat4> {
        let world = self.rig.world_from_local(&pose.locals);
        let palette = self.data.palette(&self.rig, &world);
        self.queue
            .write_buffer(&self.palette, 0, bytemuck::cast_slice(&palette));
        let dispatches = self.data.dispatches(pose);
        if !dispatches.is_empty() {
            let stride = self.dispatch_stride as usize;
            let mut slots = vec![0u8; dispatches.len() * stride];
            for (k, d) in dispatches.iter().enumerate() {
                slots[k * stride..k * stride + size_of::<MorphDispatch>()]
                    .copy_from_slice(bytemuck::bytes_of(d));
            }
            self.queue.write_buffer(&self.dispatch, 0, &slots);
        }
        let params = SkinParams {
            vertex_count: self.vertex_count,
            read_sums: u32::from(!dispatches.is_empty()),
            pad: [0; 2],
        };
        self.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        if self.vertex_count == 0 {
            return world;
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("morph + skin"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.morph_pipeline);
        for (k, d) in dispatches.iter().enumerate() {
            // `k * stride` fits: the buffer holding the slots was created with this size.
            let offset = (k as u64 * self.dispatch_stride) as u32;
            pass.set_bind_group(1, &self.morph_group, &[offset]);
            let (x, y) = workgroups(d.count, self.max_workgroups);
            pass.dispatch_workgroups(x, y, 1);
        }
        pass.set_pipeline(&self.skin_pipeline);
        pass.set_bind_group(0, &self.skin_group, &[]);
        let (x, y) = workgroups(self.vertex_count, self.max_workgroups);
        pass.dispatch_workgroups(x, y, 1);
        world
    }

    /// The deformed vertex buffer ([`DeformedVertex`]s).
    pub fn deformed(&self) -> &wgpu::Buffer {
        &self.deformed
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> u32 {
        self.vertex_count
    }
}

fn bind(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}
