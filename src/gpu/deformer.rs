//! The deformer a renderer uses: the compute pass where the device allows, else the CPU
//! reference uploaded per frame. Both fill the same vertex buffer of
//! [`DeformedVertex`]s, so the render pass does not care which.

use glam::{Mat4, Vec3};

use super::GpuError;
use super::compute_deformer::{ComputeDeformer, compute_supported};
use super::cpu_deformer::CpuDeformer;
use super::device_util::{read_buffer, scoped};
use super::gpu_data::DeformedVertex;
use super::options::DeformPath;
use super::scene_data::SceneData;
use crate::mesh::{DeformedPart, DeformedScene, MeshAsset, ScenePose};

/// What the render pass needs from the deformer.
pub(crate) struct DeformedBuffers<'a> {
    /// The deformed vertices ([`DeformedVertex`]), usable as a vertex buffer.
    pub vertices: &'a wgpu::Buffer,
    /// Number of vertices.
    pub vertex_count: u32,
}

/// One of the two deformers.
pub(crate) enum Deformer {
    /// Morph + skinning in a compute pass.
    Compute(ComputeDeformer),
    /// The CPU reference, uploaded.
    Cpu(CpuDeformer),
}

impl Deformer {
    /// The deformer `path` asks for; [`DeformPath::Auto`] picks compute where
    /// [`compute_supported`].
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        asset: &MeshAsset,
        data: SceneData,
        path: DeformPath,
    ) -> Result<Self, GpuError> {
        let compute = match path {
            DeformPath::Auto => compute_supported(device),
            DeformPath::Gpu => true,
            DeformPath::Cpu => false,
        };
        Ok(if compute {
            Self::Compute(ComputeDeformer::new(device, queue, asset, data)?)
        } else {
            Self::Cpu(CpuDeformer::new(device, queue, asset, data)?)
        })
    }

    /// Which path this is.
    pub fn path(&self) -> DeformPath {
        match self {
            Self::Compute(_) => DeformPath::Gpu,
            Self::Cpu(_) => DeformPath::Cpu,
        }
    }

    /// The scene layout (parts, shapes, skeleton).
    pub fn data(&self) -> &SceneData {
        match self {
            Self::Compute(d) => d.data(),
            Self::Cpu(d) => d.data(),
        }
    }

    /// Uploads `pose` and deforms (submitted, not waited for). Returns the node world
    /// matrices, for overlays.
    pub fn set_pose(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pose: &ScenePose,
    ) -> Result<Vec<Mat4>, GpuError> {
        scoped(device, "set_pose", || match self {
            Self::Compute(deformer) => {
                let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("set_pose"),
                });
                let world = deformer.encode_pose(&mut encoder, pose);
                queue.submit([encoder.finish()]);
                Ok(world)
            }
            Self::Cpu(deformer) => Ok(deformer.set_pose(pose)),
        })
    }

    /// The deformed vertex buffer, for drawing.
    pub fn buffers(&self) -> DeformedBuffers<'_> {
        let (vertices, vertex_count) = match self {
            Self::Compute(d) => (d.deformed(), d.vertex_count()),
            Self::Cpu(d) => (d.deformed(), d.vertex_count()),
        };
        DeformedBuffers {
            vertices,
            vertex_count,
        }
    }

    /// Reads the deformed vertex buffer back (waiting for the device), split into parts
    /// like [`crate::mesh::deform()`]'s output.
    pub fn read_deformed(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<DeformedScene, GpuError> {
        let buffers = self.buffers();
        let size = u64::from(buffers.vertex_count) * size_of::<DeformedVertex>() as u64;
        let bytes = read_buffer(device, queue, buffers.vertices, size)?;
        let vertices: Vec<DeformedVertex> = bytes
            .chunks_exact(size_of::<DeformedVertex>())
            .map(bytemuck::pod_read_unaligned)
            .collect();
        let parts = self
            .data()
            .parts
            .iter()
            .map(|span| {
                let start = span.first_vertex as usize;
                let range = vertices
                    .get(start..start + span.vertex_count as usize)
                    .unwrap_or(&[]);
                DeformedPart {
                    part: span.part,
                    positions: range.iter().map(|v| Vec3::from(v.position)).collect(),
                    normals: range.iter().map(|v| Vec3::from(v.normal)).collect(),
                    displacement: range.iter().map(|v| v.displacement).collect(),
                }
            })
            .collect();
        Ok(DeformedScene { parts })
    }
}
