//! The render pass: the lit surface and the wireframe, then the skeleton overlay.

use glam::{Mat4, Vec3};

use super::GpuError;
use super::camera::Camera;
use super::deformer::DeformedBuffers;
use super::device_util::{buffer_with, zeroed_buffer};
use super::gpu_data::{DeformedVertex, FLAG_HEATMAP, FrameUniform, srgb_from_linear};
use super::pipelines::{PipelineSpec, frame_shader, render_pipeline};
use super::scene_data::SceneData;
use super::skeleton_overlay::SkeletonOverlay;
use super::targets::RenderTargets;
use super::view::ViewOptions;

/// Pipelines and the per-asset buffers they draw from.
pub(crate) struct MeshPasses {
    frame: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    mesh: wgpu::RenderPipeline,
    wire: wgpu::RenderPipeline,
    colors: wgpu::Buffer,
    triangles: wgpu::Buffer,
    triangle_count: u32,
    edges: wgpu::Buffer,
    edge_count: u32,
    skeleton: SkeletonOverlay,
    max_delta: f32,
}

/// Vertex layout of [`DeformedVertex`]: position, displacement, normal.
const DEFORMED_ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32, 2 => Float32x3
];
/// The part colour, a second vertex buffer.
const COLOR_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![3 => Unorm8x4];

fn deformed_layout(attributes: &[wgpu::VertexAttribute]) -> wgpu::VertexBufferLayout<'_> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<DeformedVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes,
    }
}

impl MeshPasses {
    /// Builds the pipelines for `sample_count` and uploads the static geometry of `data`.
    pub fn new(
        device: &wgpu::Device,
        data: &SceneData,
        sample_count: u32,
    ) -> Result<Self, GpuError> {
        let frame = zeroed_buffer(
            device,
            "frame uniform",
            size_of::<FrameUniform>() as u64,
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        )?;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<FrameUniform>() as u64),
                },
                count: None,
            }],
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&frame_layout)],
            immediate_size: 0,
        });
        let module = frame_shader(device, "mesh.wgsl", include_str!("../../shaders/mesh.wgsl"));
        let color_layout = wgpu::VertexBufferLayout {
            array_stride: 4,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &COLOR_ATTRIBUTES,
        };
        // Reversed depth: nearer is greater.
        let mesh = render_pipeline(
            device,
            &layout,
            sample_count,
            PipelineSpec {
                module: &module,
                vertex: "vs_mesh",
                fragment: "fs_mesh",
                buffers: &[
                    Some(deformed_layout(&DEFORMED_ATTRIBUTES)),
                    Some(color_layout),
                ],
                topology: wgpu::PrimitiveTopology::TriangleList,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Greater,
            },
        );
        let wire = render_pipeline(
            device,
            &layout,
            sample_count,
            PipelineSpec {
                module: &module,
                vertex: "vs_wire",
                fragment: "fs_wire",
                buffers: &[Some(deformed_layout(&DEFORMED_ATTRIBUTES[..1]))],
                topology: wgpu::PrimitiveTopology::LineList,
                depth_write: false,
                depth_compare: wgpu::CompareFunction::GreaterEqual,
            },
        );
        let count = |len: usize| {
            u32::try_from(len).map_err(|_| GpuError::Unsupported("too many indices".into()))
        };
        let index = wgpu::BufferUsages::INDEX;
        Ok(Self {
            frame,
            frame_group,
            mesh,
            wire,
            colors: buffer_with(
                device,
                "part colours",
                bytemuck::cast_slice(&data.colors),
                wgpu::BufferUsages::VERTEX,
            )?,
            triangles: buffer_with(
                device,
                "triangles",
                bytemuck::cast_slice(&data.triangles),
                index,
            )?,
            triangle_count: count(data.triangles.len())?,
            edges: buffer_with(device, "edges", bytemuck::cast_slice(&data.edges), index)?,
            edge_count: count(data.edges.len())?,
            skeleton: SkeletonOverlay::new(device, &layout, data, sample_count)?,
            max_delta: data.max_delta,
        })
    }

    /// Uploads the skeleton overlay for node world matrices `world`.
    pub fn update_skeleton(&self, queue: &wgpu::Queue, world: &[Mat4]) {
        self.skeleton.update(queue, world);
    }

    /// Records the render pass into `encoder`.
    pub fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        mesh: DeformedBuffers<'_>,
        camera: &Camera,
        view: &ViewOptions,
    ) {
        let [width, height] = targets.size();
        let aspect = width as f32 / height as f32;
        queue.write_buffer(
            &self.frame,
            0,
            bytemuck::bytes_of(&self.frame_uniform(camera, view, [width, height], aspect)),
        );
        let (color_view, resolve_target) = targets.color_attachment();
        // The target holds encoded values, so the clear colour is encoded too.
        let [r, g, b] = view.background.map(|c| f64::from(srgb_from_linear(c)));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("mesh"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color_view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    // The multisampled target is only needed until it is resolved.
                    store: if resolve_target.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: targets.depth_view(),
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.frame_group, &[]);
        if mesh.vertex_count > 0 && self.triangle_count > 0 {
            pass.set_pipeline(&self.mesh);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, self.colors.slice(..));
            pass.set_index_buffer(self.triangles.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.triangle_count, 0, 0..1);
            if view.wireframe && self.edge_count > 0 {
                pass.set_pipeline(&self.wire);
                pass.set_index_buffer(self.edges.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.edge_count, 0, 0..1);
            }
        }
        if view.skeleton {
            self.skeleton.draw(&mut pass);
        }
    }

    /// The displacement the heat map shows as full red (mesh units, > 0): the view's own scale, or
    /// the largest single delta of any shape.
    pub fn heat_scale(&self, view: &ViewOptions) -> f32 {
        view.heat_scale
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or(self.max_delta)
            .max(1e-9)
    }

    fn frame_uniform(
        &self,
        camera: &Camera,
        view: &ViewOptions,
        [width, height]: [u32; 2],
        aspect: f32,
    ) -> FrameUniform {
        let eye = camera.eye();
        // Key light above-left of the camera, following it as the rigger orbits.
        let forward = (camera.target - eye).normalize_or(Vec3::NEG_Z);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let light = (-forward * 0.8 + up * 0.6 - right * 0.45).normalize_or(Vec3::Y);
        let heat_scale = self.heat_scale(view);
        FrameUniform {
            clip_from_world: camera.clip_from_world(aspect).to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            light: light.extend(0.0).to_array(),
            viewport: [
                width as f32,
                height as f32,
                1.0 / width as f32,
                1.0 / height as f32,
            ],
            heat_scale,
            flags: if view.heatmap { FLAG_HEATMAP } else { 0 },
            joint_size: if view.joint_size.is_finite() {
                view.joint_size.clamp(0.0, 64.0)
            } else {
                0.0
            },
            pad: 0.0,
        }
    }
}
