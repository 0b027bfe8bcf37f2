//! Deformation on the CPU (the reference deformer) uploaded into the vertex buffer: the
//! path for devices whose limits allow no compute pass, such as the WebGL2-level limits
//! eframe requests on the GL backend.

use super::GpuError;
use super::device_util::zeroed_buffer;
use super::gpu_data::DeformedVertex;
use super::scene_data::SceneData;
use crate::mesh::{MeshAsset, ScenePose, deform};

/// Morph + skinning by [`crate::mesh::deform()`], uploaded each frame.
pub(crate) struct CpuDeformer {
    queue: wgpu::Queue,
    asset: MeshAsset,
    data: SceneData,
    deformed: wgpu::Buffer,
    vertex_count: u32,
}

impl CpuDeformer {
    /// Keeps a copy of `asset` and creates the vertex buffer.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        asset: &MeshAsset,
        mut data: SceneData,
    ) -> Result<Self, GpuError> {
        let vertex_count = data.vertex_count()?;
        let deformed = zeroed_buffer(
            device,
            "deformed vertices",
            u64::from(vertex_count) * size_of::<DeformedVertex>() as u64,
            wgpu::BufferUsages::VERTEX
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
        )?;
        data.release_vertex_data();
        Ok(Self {
            queue: queue.clone(),
            asset: asset.clone(),
            data,
            deformed,
            vertex_count,
        })
    }

    /// The scene layout.
    pub fn data(&self) -> &SceneData {
        &self.data
    }

    /// Deforms `pose` on the CPU and queues the upload. Returns the node world matrices.
    pub fn set_pose(&self, pose: &ScenePose) -> Vec<glam::Mat4> {
        let scene = deform(&self.asset, pose);
        let mut vertices = Vec::with_capacity(self.vertex_count as usize);
        for part in &scene.parts {
            for v in 0..part.positions.len() {
                vertices.push(DeformedVertex {
                    position: part.positions[v].to_array(),
                    displacement: part.displacement[v],
                    normal: part.normals[v].to_array(),
                    pad: 0.0,
                });
            }
        }
        if !vertices.is_empty() {
            self.queue
                .write_buffer(&self.deformed, 0, bytemuck::cast_slice(&vertices));
        }
        self.asset.world_from_local(&pose.locals)
    }

    /// The deformed vertex buffer.
    pub fn deformed(&self) -> &wgpu::Buffer {
        &self.deformed
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> u32 {
        self.vertex_count
    }
}
