//! Building the render pipelines: shader modules with the shared frame prelude, and one
//! pipeline shape (colour target, reversed depth, MSAA) for every pass.

use super::targets::{COLOR_FORMAT, DEPTH_FORMAT};

/// What differs between the render pipelines.
pub(crate) struct PipelineSpec<'a> {
    /// The module with both entry points.
    pub module: &'a wgpu::ShaderModule,
    /// Vertex entry point (also the label).
    pub vertex: &'a str,
    /// Fragment entry point.
    pub fragment: &'a str,
    /// Vertex buffer layouts.
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// Triangles or lines.
    pub topology: wgpu::PrimitiveTopology,
    /// Whether it writes depth.
    pub depth_write: bool,
    /// Its depth test (reversed depth: nearer is greater).
    pub depth_compare: wgpu::CompareFunction,
}

/// A shader module of `body` with `shaders/frame.wgsl` (the frame uniform and colour
/// helpers) prepended.
pub(crate) fn frame_shader(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    let source = format!("{}\n{body}", include_str!("../../shaders/frame.wgsl"));
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// A render pipeline drawing into [`COLOR_FORMAT`] and [`DEPTH_FORMAT`] targets with
/// `sample_count` samples, no blending, no culling (two-sided: riggers look inside mouths
/// and under eyelids).
pub(crate) fn render_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    sample_count: u32,
    spec: PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.vertex),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some(spec.vertex),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: spec.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: spec.topology,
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
}
