//! The render pass: the lit surface, the wireframe and the skeleton overlay.

use glam::{Mat4, Vec3};

use super::GpuError;
use super::camera::Camera;
use super::deformer::DeformedBuffers;
use super::device_util::{buffer_with, zeroed_buffer};
use super::gpu_data::{DeformedVertex, FLAG_HEATMAP, FrameUniform, OverlayVertex};
use super::gpu_data::{pack_color, srgb_from_linear};
use super::scene_data::SceneData;
use super::targets::{COLOR_FORMAT, DEPTH_FORMAT, RenderTargets};
use super::view::ViewOptions;

/// Bone colour (linear): a warm orange that stands out on grey and on the heat map.
const BONE_COLOR: [f32; 4] = [1.0, 0.45, 0.05, 1.0];
/// Joint dot colour (linear).
const JOINT_COLOR: [f32; 4] = [1.0, 0.95, 0.6, 1.0];

/// Pipelines and the per-asset buffers they draw from.
pub(crate) struct MeshPasses {
    frame: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    mesh: wgpu::RenderPipeline,
    wire: wgpu::RenderPipeline,
    bone: wgpu::RenderPipeline,
    joint: wgpu::RenderPipeline,
    colors: wgpu::Buffer,
    triangles: wgpu::Buffer,
    triangle_count: u32,
    edges: wgpu::Buffer,
    edge_count: u32,
    bones: wgpu::Buffer,
    bone_pairs: Vec<(usize, usize)>,
    joints: wgpu::Buffer,
    joint_nodes: Vec<usize>,
    max_delta: f32,
}

/// Vertex layout of [`DeformedVertex`]: position, displacement, normal.
const DEFORMED_ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32, 2 => Float32x3
];
const COLOR_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![3 => Unorm8x4];
const OVERLAY_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];

fn deformed_layout(attributes: &[wgpu::VertexAttribute]) -> wgpu::VertexBufferLayout<'_> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<DeformedVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes,
    }
}

fn overlay_layout(step_mode: wgpu::VertexStepMode) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<OverlayVertex>() as u64,
        step_mode,
        attributes: &OVERLAY_ATTRIBUTES,
    }
}

struct PipelineSpec<'a> {
    module: &'a wgpu::ShaderModule,
    vertex: &'a str,
    fragment: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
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
        let shader = |label, body: &str| {
            let source = format!("{}\n{body}", include_str!("../../shaders/frame.wgsl"));
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        let mesh_module = shader("mesh.wgsl", include_str!("../../shaders/mesh.wgsl"));
        let skeleton_module = shader("skeleton.wgsl", include_str!("../../shaders/skeleton.wgsl"));
        let pipeline = |spec: PipelineSpec<'_>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.vertex),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: spec.module,
                    entry_point: Some(spec.vertex),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: spec.buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: spec.topology,
                    // Two-sided: riggers look inside mouths and under eyelids.
                    cull_mode: None,
                    ..wgpu::PrimitiveState::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(spec.depth_write),
                    depth_compare: Some(spec.depth_compare),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    ..wgpu::MultisampleState::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: spec.module,
                    entry_point: Some(spec.fragment),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let color_layout = wgpu::VertexBufferLayout {
            array_stride: 4,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &COLOR_ATTRIBUTES,
        };
        // Reversed depth: nearer is greater.
        let mesh = pipeline(PipelineSpec {
            module: &mesh_module,
            vertex: "vs_mesh",
            fragment: "fs_mesh",
            buffers: &[
                Some(deformed_layout(&DEFORMED_ATTRIBUTES)),
                Some(color_layout),
            ],
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Greater,
        });
        let wire = pipeline(PipelineSpec {
            module: &mesh_module,
            vertex: "vs_wire",
            fragment: "fs_wire",
            buffers: &[Some(deformed_layout(&DEFORMED_ATTRIBUTES[..1]))],
            topology: wgpu::PrimitiveTopology::LineList,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::GreaterEqual,
        });
        let bone = pipeline(PipelineSpec {
            module: &skeleton_module,
            vertex: "vs_bone",
            fragment: "fs_overlay",
            buffers: &[Some(overlay_layout(wgpu::VertexStepMode::Vertex))],
            topology: wgpu::PrimitiveTopology::LineList,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
        });
        let joint = pipeline(PipelineSpec {
            module: &skeleton_module,
            vertex: "vs_joint",
            fragment: "fs_overlay",
            buffers: &[Some(overlay_layout(wgpu::VertexStepMode::Instance))],
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
        });
        let static_usage = wgpu::BufferUsages::VERTEX;
        let index_usage = wgpu::BufferUsages::INDEX;
        let overlay_usage = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST;
        let count = |len: usize| {
            u32::try_from(len).map_err(|_| GpuError::Unsupported("too many indices".into()))
        };
        Ok(Self {
            frame,
            frame_group,
            mesh,
            wire,
            bone,
            joint,
            colors: buffer_with(
                device,
                "part colours",
                bytemuck::cast_slice(&data.colors),
                static_usage,
            )?,
            triangles: buffer_with(
                device,
                "triangles",
                bytemuck::cast_slice(&data.triangles),
                index_usage,
            )?,
            triangle_count: count(data.triangles.len())?,
            edges: buffer_with(
                device,
                "edges",
                bytemuck::cast_slice(&data.edges),
                index_usage,
            )?,
            edge_count: count(data.edges.len())?,
            bones: zeroed_buffer(
                device,
                "bones",
                (data.bones.len() * 2 * size_of::<OverlayVertex>()) as u64,
                overlay_usage,
            )?,
            bone_pairs: data.bones.clone(),
            joints: zeroed_buffer(
                device,
                "joints",
                (data.joints.len() * size_of::<OverlayVertex>()) as u64,
                overlay_usage,
            )?,
            joint_nodes: data.joints.clone(),
            max_delta: data.max_delta,
        })
    }

    /// Uploads the skeleton overlay for node world matrices `world`.
    pub fn update_skeleton(&self, queue: &wgpu::Queue, world: &[Mat4]) {
        let at = |node: usize| {
            world
                .get(node)
                .map_or(Vec3::ZERO, |m| m.w_axis.truncate())
                .to_array()
        };
        let bone_color = pack_color(BONE_COLOR);
        let bones: Vec<OverlayVertex> = self
            .bone_pairs
            .iter()
            .flat_map(|&(parent, child)| [parent, child])
            .map(|node| OverlayVertex {
                position: at(node),
                color: bone_color,
            })
            .collect();
        let joint_color = pack_color(JOINT_COLOR);
        let joints: Vec<OverlayVertex> = self
            .joint_nodes
            .iter()
            .map(|&node| OverlayVertex {
                position: at(node),
                color: joint_color,
            })
            .collect();
        if !bones.is_empty() {
            queue.write_buffer(&self.bones, 0, bytemuck::cast_slice(&bones));
        }
        if !joints.is_empty() {
            queue.write_buffer(&self.joints, 0, bytemuck::cast_slice(&joints));
        }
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
        let [r, g, b] = view.background.map(|c| f64::from(srgb_from_linear(c)));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("mesh"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color_view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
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
            if !self.bone_pairs.is_empty() {
                pass.set_pipeline(&self.bone);
                pass.set_vertex_buffer(0, self.bones.slice(..));
                pass.draw(0..(self.bone_pairs.len() * 2) as u32, 0..1);
            }
            if !self.joint_nodes.is_empty() {
                pass.set_pipeline(&self.joint);
                pass.set_vertex_buffer(0, self.joints.slice(..));
                pass.draw(0..6, 0..self.joint_nodes.len() as u32);
            }
        }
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
        let heat_scale = view
            .heat_scale
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or(self.max_delta)
            .max(1e-9);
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
