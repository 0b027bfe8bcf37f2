//! The editor's path: the renderer's colour texture registered with egui-wgpu as a native
//! texture and painted by egui into a framebuffer (`Rgba8Unorm`, what eframe prefers, or an
//! sRGB one, which egui-wgpu also handles) must show the same colours as the read-back
//! image. Catches a wrong colour format or gamma
//! (an sRGB view, for instance, would come out much darker).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support;

use eframe::egui;
use eframe::egui_wgpu;
use image::RgbaImage;
use posespace::gpu::{Camera, Renderer, ViewOptions};
use posespace::mesh::{ScenePose, deform};
use support::{context, load};

const SIZE: [u32; 2] = [160, 120];

/// Paints texture `id` over the whole `SIZE` screen with egui into a `format` framebuffer
/// and reads the result back.
fn paint_with_egui(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    egui_renderer: &mut egui_wgpu::Renderer,
    id: egui::TextureId,
    format: wgpu::TextureFormat,
) -> RgbaImage {
    let ctx = egui::Context::default();
    let screen =
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(SIZE[0] as f32, SIZE[1] as f32));
    let input = egui::RawInput {
        screen_rect: Some(screen),
        ..egui::RawInput::default()
    };
    let mut output = ctx.run_ui(input, |ui| {
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter().image(id, screen, uv, egui::Color32::WHITE);
    });
    for (texture, deltas) in &output.textures_delta.set {
        for delta in deltas {
            egui_renderer.update_texture(device, queue, *texture, delta);
        }
    }
    output.textures_delta.clear();
    let jobs = ctx.tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
    let screen_descriptor = egui_wgpu::ScreenDescriptor {
        size_in_pixels: SIZE,
        pixels_per_point: output.pixels_per_point,
    };
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("egui framebuffer"),
        size: wgpu::Extent3d {
            width: SIZE[0],
            height: SIZE[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    let extra =
        egui_renderer.update_buffers(device, queue, &mut encoder, &jobs, &screen_descriptor);
    {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..wgpu::RenderPassDescriptor::default()
        });
        egui_renderer.render(&mut pass.forget_lifetime(), &jobs, &screen_descriptor);
    }
    let row = SIZE[0] * 4;
    let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(padded * SIZE[1]),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        target.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: None,
            },
        },
        target.size(),
    );
    queue.submit(extra.into_iter().chain([encoder.finish()]));
    staging.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let bytes = staging.get_mapped_range(..).unwrap();
    let pixels: Vec<u8> = bytes
        .chunks_exact(padded as usize)
        .flat_map(|line| line[..row as usize].to_vec())
        .collect();
    RgbaImage::from_raw(SIZE[0], SIZE[1], pixels).unwrap()
}

#[test]
fn egui_shows_the_render_in_its_true_colours() {
    let Some(context) = context() else { return };
    let Some(asset) = load("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let (device, queue) = (&context.device, &context.queue);
    let pose = ScenePose::rest(&asset);
    let camera = Camera::framing(
        &deform(&asset, &pose).bounds().unwrap(),
        SIZE[0] as f32 / SIZE[1] as f32,
    );
    let mut renderer =
        Renderer::new(device, queue, &asset, context.renderer_options(), SIZE).unwrap();
    renderer.set_pose(&pose).unwrap();
    renderer.render(&camera, &ViewOptions::default()).unwrap();
    let ours = renderer.read_image().unwrap();

    let options = egui_wgpu::RendererOptions {
        dithering: false,
        ..egui_wgpu::RendererOptions::default()
    };
    let mut last = None;
    for format in [
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureFormat::Rgba8UnormSrgb,
    ] {
        let mut egui_renderer = egui_wgpu::Renderer::new(device, format, options);
        let id = egui_renderer.register_native_texture(
            device,
            renderer.color_view(),
            wgpu::FilterMode::Nearest,
        );
        let shown = paint_with_egui(device, queue, &mut egui_renderer, id, format);
        let worst = ours
            .pixels()
            .zip(shown.pixels())
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0))
            .max()
            .unwrap_or(0);
        eprintln!(
            "{format:?}: largest channel difference between the render and egui's display: {worst}"
        );
        assert!(
            worst <= 2,
            "egui shows different colours on {format:?} (up to {worst} levels off)"
        );
        last = Some((egui_renderer, id));
    }
    let (mut egui_renderer, id) = last.unwrap();
    // And after a resize the same id can be re-pointed at the new texture.
    let generation = renderer.target_generation();
    renderer.resize(SIZE[0], SIZE[1] + 1).unwrap();
    assert_ne!(renderer.target_generation(), generation);
    egui_renderer.update_egui_texture_from_wgpu_texture(
        device,
        renderer.color_view(),
        wgpu::FilterMode::Nearest,
        id,
    );
    assert!(context.take_errors().is_empty());
}
