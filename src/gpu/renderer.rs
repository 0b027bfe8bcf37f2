//! The renderer: one per mesh asset, long-lived, drawing into its own textures.

use std::sync::atomic::{AtomicU64, Ordering};

use image::RgbaImage;

use super::camera::Camera;
use super::deformer::Deformer;
use super::device_util::scoped;
use super::passes::MeshPasses;
use super::scene_data::SceneData;
use super::targets::RenderTargets;
use super::view::ViewOptions;
use super::{DeformPath, GpuError, RendererOptions};
use crate::mesh::{DeformedScene, MeshAsset, ScenePose};

/// Deforms and draws one [`MeshAsset`] offscreen, on a device it does not own.
///
/// Per frame: [`Renderer::set_pose`] (uploads shape weights and joint matrices and runs the
/// compute pass), then [`Renderer::render`] (draws into the renderer's colour texture). The
/// texture is then read back ([`Renderer::read_image`], for tests and the CLI) or shown by
/// egui: register [`Renderer::color_view`] once with
/// `egui_wgpu::Renderer::register_native_texture` and, whenever
/// [`Renderer::target_generation`] changes (after a resize), re-point the id with
/// `update_egui_texture_from_wgpu_texture`.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    deformer: Deformer,
    passes: MeshPasses,
    targets: RenderTargets,
    options: RendererOptions,
    /// Calls that waited for the GPU ([`Renderer::wait`], the read-backs), so a caller that must
    /// never block (the editor's frame) can be held to it.
    blocking_calls: AtomicU64,
}

impl Renderer {
    /// Uploads `asset` and builds the pipelines, with `width` × `height` targets, and poses
    /// the asset at rest ([`ScenePose::rest`]).
    ///
    /// Errors: [`GpuError::InvalidSize`] for a bad size, [`GpuError::TooLarge`] or
    /// [`GpuError::Unsupported`] for an asset beyond the device's limits or a device without
    /// what the renderer needs, [`GpuError::Device`] for anything the device rejects.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        asset: &MeshAsset,
        options: RendererOptions,
        [width, height]: [u32; 2],
    ) -> Result<Self, GpuError> {
        if !matches!(options.sample_count, 1 | 4) {
            return Err(GpuError::Unsupported(format!(
                "sample count {} (use 1 or 4)",
                options.sample_count
            )));
        }
        let data = SceneData::build(asset)?;
        scoped(device, "creating the renderer", || {
            let targets = RenderTargets::new(device, width, height, options.sample_count)?;
            let passes = MeshPasses::new(device, &data, options.sample_count)?;
            let deformer = Deformer::new(device, queue, asset, data, options.deform)?;
            Ok(Self {
                device: device.clone(),
                queue: queue.clone(),
                deformer,
                passes,
                targets,
                options,
                blocking_calls: AtomicU64::new(0),
            })
        })
        .and_then(|mut renderer| {
            // So that a render before the first `set_pose` shows the asset at rest.
            renderer.set_pose(&ScenePose::rest(asset))?;
            Ok(renderer)
        })
    }

    /// The options it was built with.
    pub fn options(&self) -> RendererOptions {
        self.options
    }

    /// Where the mesh is deformed: [`DeformPath::Gpu`] or [`DeformPath::Cpu`] (what
    /// [`DeformPath::Auto`] chose), for the status bar.
    pub fn deform_path(&self) -> DeformPath {
        self.deformer.path()
    }

    /// Poses the asset: uploads `pose` and runs the morph and skinning compute pass. The
    /// work is submitted, not waited for.
    pub fn set_pose(&mut self, pose: &ScenePose) -> Result<(), GpuError> {
        let world = self.deformer.set_pose(&self.device, &self.queue, pose)?;
        self.passes.update_skeleton(&self.queue, &world);
        Ok(())
    }

    /// Draws the posed asset into the colour texture (submitted, not waited for).
    pub fn render(&mut self, camera: &Camera, view: &ViewOptions) -> Result<(), GpuError> {
        scoped(&self.device, "render", || {
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("render"),
                });
            self.passes.encode(
                &self.queue,
                &mut encoder,
                &self.targets,
                self.deformer.buffers(),
                camera,
                view,
            );
            self.queue.submit([encoder.finish()]);
            Ok(())
        })
    }

    /// Resizes the targets (no-op at the same size). Errors with
    /// [`GpuError::InvalidSize`] for a zero side, a side beyond the device's limit or more
    /// than [`super::MAX_PIXELS`] pixels; the old targets are kept then.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), GpuError> {
        self.targets.resize(&self.device, width, height)
    }

    /// The targets' width and height in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.targets.size()
    }

    /// The colour texture's view (`Rgba8Unorm`, sRGB-encoded values): what egui displays.
    pub fn color_view(&self) -> &wgpu::TextureView {
        self.targets.color_view()
    }

    /// Changes whenever the colour texture is recreated, so an egui texture id registered
    /// for [`Renderer::color_view`] must be updated.
    pub fn target_generation(&self) -> u64 {
        self.targets.generation()
    }

    /// Waits for the last render and returns it as an sRGB image.
    pub fn read_image(&self) -> Result<RgbaImage, GpuError> {
        self.blocking_calls.fetch_add(1, Ordering::Relaxed);
        self.targets.read_image(&self.device, &self.queue)
    }

    /// Waits for the last [`Renderer::set_pose`] and returns the deformed vertices, in the
    /// form of [`crate::mesh::deform()`]'s output (world space, per part).
    pub fn read_deformed(&self) -> Result<DeformedScene, GpuError> {
        self.blocking_calls.fetch_add(1, Ordering::Relaxed);
        self.deformer.read_deformed(&self.device, &self.queue)
    }

    /// Blocks until all submitted work is done (for benchmarks and tests).
    pub fn wait(&self) -> Result<(), GpuError> {
        self.blocking_calls.fetch_add(1, Ordering::Relaxed);
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Readback(e.to_string()))
    }

    /// How many calls so far waited for the GPU ([`Renderer::wait`], [`Renderer::read_image`],
    /// [`Renderer::read_deformed`]): 0 for a caller that never blocks.
    pub fn blocking_calls(&self) -> u64 {
        self.blocking_calls.load(Ordering::Relaxed)
    }

    /// The queue the renderer submits to (for [`super::FrameTiming`]).
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The displacement the heat map shows as full red with `view`, in mesh units (what the
    /// editor's legend labels).
    pub fn heat_scale(&self, view: &ViewOptions) -> f32 {
        self.passes.heat_scale(view)
    }

    /// Statistics of the uploaded scene.
    pub fn stats(&self) -> SceneStats {
        let data = self.deformer.data();
        SceneStats {
            vertices: data.parts.iter().map(|p| p.vertex_count as usize).sum(),
            parts: data.parts.len(),
            shapes: data.shapes.len(),
            morph_entries: data.shapes.iter().map(|s| s.count as usize).sum(),
            palette: data.palette_len,
            joints: data.joints.len(),
        }
    }
}

/// Sizes of what a [`Renderer`] holds, for status bars and benchmarks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneStats {
    /// Vertices over all parts.
    pub vertices: usize,
    /// Parts (instance × primitive).
    pub parts: usize,
    /// Shapes.
    pub shapes: usize,
    /// Nonzero morph entries over all shapes.
    pub morph_entries: usize,
    /// Joint palette slots.
    pub palette: usize,
    /// Skeleton joints.
    pub joints: usize,
}
