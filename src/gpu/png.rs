//! One-call rendering to an image, for the CLI (`posespace render`) and golden tests.

use image::RgbaImage;

use super::{Camera, GpuContext, GpuError, Renderer, ViewOptions};
use crate::mesh::{MeshAsset, ScenePose};

/// Renders `asset` at `pose` seen by `camera` into a `width` × `height` sRGB image, on a
/// headless device found for the purpose (see [`GpuContext::new_headless`]), with 4× MSAA
/// where supported. Save it with `image.save("out.png")`.
pub fn render_png(
    asset: &MeshAsset,
    pose: &ScenePose,
    camera: &Camera,
    size: [u32; 2],
    view: &ViewOptions,
) -> Result<RgbaImage, GpuError> {
    let context = GpuContext::new_headless()?;
    render_image(&context, asset, pose, camera, size, view)
}

/// [`render_png`] on an existing context (many images, one device).
pub fn render_image(
    context: &GpuContext,
    asset: &MeshAsset,
    pose: &ScenePose,
    camera: &Camera,
    size: [u32; 2],
    view: &ViewOptions,
) -> Result<RgbaImage, GpuError> {
    let mut renderer = Renderer::new(
        &context.device,
        &context.queue,
        asset,
        context.renderer_options(),
        size,
    )?;
    renderer.set_pose(pose)?;
    renderer.render(camera, view)?;
    renderer.read_image()
}
