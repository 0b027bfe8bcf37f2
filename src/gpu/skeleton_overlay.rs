//! The skeleton overlay: a line from each joint to its parent joint and a dot per joint,
//! drawn over everything (a rigger needs to see the joints inside the mesh).

use glam::{Mat4, Vec3};

use super::GpuError;
use super::device_util::zeroed_buffer;
use super::gpu_data::{OverlayVertex, pack_color};
use super::pipelines::{PipelineSpec, frame_shader, render_pipeline};
use super::scene_data::SceneData;

/// Bone colour (linear): a warm orange that stands out on grey and on the heat map.
const BONE_COLOR: [f32; 4] = [1.0, 0.45, 0.05, 1.0];
/// Joint dot colour (linear).
const JOINT_COLOR: [f32; 4] = [1.0, 0.95, 0.6, 1.0];

const OVERLAY_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];

fn overlay_layout(step_mode: wgpu::VertexStepMode) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<OverlayVertex>() as u64,
        step_mode,
        attributes: &OVERLAY_ATTRIBUTES,
    }
}

/// Pipelines and per-frame buffers of the skeleton overlay.
pub(crate) struct SkeletonOverlay {
    bone_pipeline: wgpu::RenderPipeline,
    joint_pipeline: wgpu::RenderPipeline,
    bones: wgpu::Buffer,
    bone_pairs: Vec<(usize, usize)>,
    joints: wgpu::Buffer,
    joint_nodes: Vec<usize>,
}

impl SkeletonOverlay {
    /// Pipelines (with the frame bind group `layout`) and buffers for `data`'s skeleton.
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        data: &SceneData,
        sample_count: u32,
    ) -> Result<Self, GpuError> {
        let module = frame_shader(
            device,
            "skeleton.wgsl",
            include_str!("../../shaders/skeleton.wgsl"),
        );
        // Drawn over everything: no depth test, no depth write.
        let bone_pipeline = render_pipeline(
            device,
            layout,
            sample_count,
            PipelineSpec {
                module: &module,
                vertex: "vs_bone",
                fragment: "fs_overlay",
                buffers: &[Some(overlay_layout(wgpu::VertexStepMode::Vertex))],
                topology: wgpu::PrimitiveTopology::LineList,
                depth_write: false,
                depth_compare: wgpu::CompareFunction::Always,
            },
        );
        let joint_pipeline = render_pipeline(
            device,
            layout,
            sample_count,
            PipelineSpec {
                module: &module,
                vertex: "vs_joint",
                fragment: "fs_overlay",
                buffers: &[Some(overlay_layout(wgpu::VertexStepMode::Instance))],
                topology: wgpu::PrimitiveTopology::TriangleList,
                depth_write: false,
                depth_compare: wgpu::CompareFunction::Always,
            },
        );
        let usage = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST;
        let vertex_size = size_of::<OverlayVertex>() as u64;
        Ok(Self {
            bone_pipeline,
            joint_pipeline,
            bones: zeroed_buffer(
                device,
                "bones",
                data.bones.len() as u64 * 2 * vertex_size,
                usage,
            )?,
            bone_pairs: data.bones.clone(),
            joints: zeroed_buffer(
                device,
                "joints",
                data.joints.len() as u64 * vertex_size,
                usage,
            )?,
            joint_nodes: data.joints.clone(),
        })
    }

    /// Uploads the joint positions for node world matrices `world`.
    pub fn update(&self, queue: &wgpu::Queue, world: &[Mat4]) {
        let at = |node: usize| {
            world
                .get(node)
                .map_or(Vec3::ZERO, |m| m.w_axis.truncate())
                .to_array()
        };
        let vertex = |node: usize, color: u32| OverlayVertex {
            position: at(node),
            color,
        };
        let bone_color = pack_color(BONE_COLOR);
        let bones: Vec<OverlayVertex> = self
            .bone_pairs
            .iter()
            .flat_map(|&(parent, child)| [vertex(parent, bone_color), vertex(child, bone_color)])
            .collect();
        let joint_color = pack_color(JOINT_COLOR);
        let joints: Vec<OverlayVertex> = self
            .joint_nodes
            .iter()
            .map(|&node| vertex(node, joint_color))
            .collect();
        if !bones.is_empty() {
            queue.write_buffer(&self.bones, 0, bytemuck::cast_slice(&bones));
        }
        if !joints.is_empty() {
            queue.write_buffer(&self.joints, 0, bytemuck::cast_slice(&joints));
        }
    }

    /// Draws bones then joints into `pass` (whose frame bind group is set).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if !self.bone_pairs.is_empty() {
            pass.set_pipeline(&self.bone_pipeline);
            pass.set_vertex_buffer(0, self.bones.slice(..));
            pass.draw(0..(self.bone_pairs.len() * 2) as u32, 0..1);
        }
        if !self.joint_nodes.is_empty() {
            pass.set_pipeline(&self.joint_pipeline);
            pass.set_vertex_buffer(0, self.joints.slice(..));
            pass.draw(0..6, 0..self.joint_nodes.len() as u32);
        }
    }
}
