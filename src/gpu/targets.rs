//! The renderer's own colour and depth textures, their size rules, and image read-back.
//!
//! # Colour format
//!
//! [`COLOR_FORMAT`] is `Rgba8Unorm` holding *sRGB-encoded* values, written by the shaders
//! (`srgb_from_linear` in `shaders/frame.wgsl`). That is what both consumers want:
//! egui-wgpu's `register_native_texture` requires `Rgba8Unorm` and its shader treats texture
//! samples as gamma-space colour (`tex_gamma` in `egui.wgsl`), so an `Rgba8UnormSrgb` view
//! would be decoded to linear and shown too dark; and a PNG stores sRGB bytes, so read-back
//! is a plain copy. An `Rgba8UnormSrgb` texture with an `Rgba8Unorm` view would also work but
//! needs the `VIEW_FORMATS` downlevel capability, which the GL backend lacks. The price is
//! that the MSAA resolve averages encoded rather than linear values: edges between very
//! different colours come out a little dark, which egui itself also does when blending.

use image::RgbaImage;

use super::GpuError;
use super::device_util::{map_and_read, scoped, zeroed_buffer};

/// The colour format (see the module docs).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth format: 32-bit float, for reversed-Z precision.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The most pixels a render may have (8192 × 8192). Bigger images would need gigabytes
/// with 4× MSAA, and are refused before any allocation.
pub const MAX_PIXELS: u64 = 1 << 26;

/// The colour (single-sample, what egui shows and read-back copies), the optional
/// multisampled colour it is resolved from, and depth.
pub(crate) struct RenderTargets {
    size: [u32; 2],
    sample_count: u32,
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
    generation: u64,
}

/// Checks a requested image size against the device: each side in `1..=` the largest
/// texture side, and at most [`MAX_PIXELS`] pixels.
pub fn validate_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), GpuError> {
    let max = device.limits().max_texture_dimension_2d;
    let pixels = u64::from(width) * u64::from(height);
    if width == 0 || height == 0 || width > max || height > max || pixels > MAX_PIXELS {
        return Err(GpuError::InvalidSize { width, height, max });
    }
    Ok(())
}

impl RenderTargets {
    /// Targets of `width` × `height` (validated by [`validate_size`]).
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        sample_count: u32,
    ) -> Result<Self, GpuError> {
        validate_size(device, width, height)?;
        scoped(device, "creating render targets", || {
            let texture = |label, format, samples, usage| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let color = texture(
                "colour",
                COLOR_FORMAT,
                1,
                attachment | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
            );
            let msaa_view = (sample_count > 1).then(|| {
                texture(
                    "colour (multisampled)",
                    COLOR_FORMAT,
                    sample_count,
                    attachment,
                )
                .create_view(&wgpu::TextureViewDescriptor::default())
            });
            let depth = texture("depth", DEPTH_FORMAT, sample_count, attachment);
            Ok(Self {
                size: [width, height],
                sample_count,
                color_view: color.create_view(&wgpu::TextureViewDescriptor::default()),
                color,
                msaa_view,
                depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
                generation: 0,
            })
        })
    }

    /// Recreates the textures at a new size (nothing happens when it is unchanged).
    pub fn resize(
        &mut self,
        device: &wgpu::Device,
        width: u32,
        height: u32,
    ) -> Result<(), GpuError> {
        if self.size == [width, height] {
            return Ok(());
        }
        let generation = self.generation + 1;
        *self = Self::new(device, width, height, self.sample_count)?;
        self.generation = generation;
        Ok(())
    }

    /// Width and height in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Bumped whenever the textures are recreated (the egui texture must then be updated).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The single-sample colour view: what egui displays.
    pub fn color_view(&self) -> &wgpu::TextureView {
        &self.color_view
    }

    /// The colour attachment to draw into and the view to resolve into (if multisampled).
    pub fn color_attachment(&self) -> (&wgpu::TextureView, Option<&wgpu::TextureView>) {
        match &self.msaa_view {
            Some(msaa) => (msaa, Some(&self.color_view)),
            None => (&self.color_view, None),
        }
    }

    /// The depth view.
    pub fn depth_view(&self) -> &wgpu::TextureView {
        &self.depth_view
    }

    /// Copies the colour texture into an image (waiting for the device). The bytes are the
    /// texture's sRGB-encoded values, so the image is ready to save as PNG.
    pub fn read_image(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RgbaImage, GpuError> {
        let [width, height] = self.size;
        let row = u64::from(width) * 4;
        let padded_row = row.next_multiple_of(u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT));
        let size = padded_row * u64::from(height);
        let staging = scoped(device, "reading the image back", || {
            let staging = zeroed_buffer(
                device,
                "image read-back",
                size,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            )?;
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("image read-back"),
            });
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.color,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &staging,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded_row as u32),
                        rows_per_image: Some(height),
                    },
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            );
            queue.submit([encoder.finish()]);
            Ok(staging)
        })?;
        let bytes = map_and_read(device, &staging, size)?;
        let mut pixels = Vec::with_capacity((row * u64::from(height)) as usize);
        for line in bytes.chunks_exact(padded_row as usize) {
            pixels.extend_from_slice(&line[..row as usize]);
        }
        RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| GpuError::Readback("image buffer has the wrong size".into()))
    }
}
