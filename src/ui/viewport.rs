//! The 3-D viewport: the posed mesh drawn by the GPU renderer into a texture egui shows, orbit, pan
//! and zoom with the mouse; or, with no usable GPU, the CPU reference deformer drawn with egui's
//! painter.

use super::cpu_view::paint_cpu_mesh;
use crate::gpu::{
    Camera, DeformPath, GpuError, Renderer, RendererOptions, ViewOptions, describe_adapter,
};
use crate::mesh::{Aabb, MeshAsset, ScenePose, deform};
use eframe::egui_wgpu::{self, wgpu};
use egui::{Rect, Sense, Vec2};
use std::time::Instant;

/// The GPU side of the viewport: eframe's device, one renderer for the asset, and the egui texture
/// that shows its colour target.
struct GpuView {
    render_state: egui_wgpu::RenderState,
    renderer: Renderer,
    texture: Option<(egui::TextureId, u64)>,
}

/// What the viewport draws with.
#[derive(Clone, Debug, PartialEq)]
pub enum Backend {
    /// The wgpu renderer on this adapter.
    Gpu(String),
    /// The CPU reference deformer and egui's painter, with the reason.
    Cpu(String),
}

/// The viewport's state: camera, display switches and the renderer.
pub struct Viewport {
    /// The orbit camera.
    pub camera: Camera,
    /// Wireframe, heat map, skeleton.
    pub view: ViewOptions,
    gpu: Option<GpuView>,
    render_state: Option<egui_wgpu::RenderState>,
    backend: Backend,
    /// Bounds of the mesh at rest, for "frame all".
    rest_bounds: Option<Aabb>,
    /// The pose last drawn, the camera and size it was drawn with.
    drawn: Option<(ScenePose, Camera, ViewOptions, [u32; 2])>,
    /// Time the last GPU update took (pose upload, compute, render, wait), in milliseconds.
    pub gpu_ms: f64,
    /// Keep the mesh framed for the viewport's shape at each draw, until the user pans or zooms
    /// (the panels settle over the first frames, and a resized window should stay framed).
    auto_frame: bool,
}

impl Viewport {
    /// A viewport for `asset`, drawing with `render_state`'s device when there is one.
    pub fn new(render_state: Option<egui_wgpu::RenderState>, asset: &MeshAsset) -> Self {
        let mut viewport = Self {
            camera: Camera::default(),
            view: ViewOptions {
                skeleton: true,
                ..ViewOptions::default()
            },
            gpu: None,
            render_state,
            backend: Backend::Cpu("starting".into()),
            rest_bounds: None,
            drawn: None,
            gpu_ms: 0.0,
            auto_frame: true,
        };
        viewport.set_asset(asset);
        viewport
    }

    /// What draws the mesh, for the status bar.
    pub fn backend(&self) -> &Backend {
        &self.backend
    }

    /// Switches to another mesh (a new project or an import): a new renderer, the view framed on it.
    pub fn set_asset(&mut self, asset: &MeshAsset) {
        self.drawn = None;
        self.rest_bounds = deform(asset, &ScenePose::rest(asset)).bounds();
        self.frame_all();
        if let Some(gpu) = self.gpu.take()
            && let Some((id, _)) = gpu.texture
        {
            gpu.render_state.renderer.write().free_texture(&id);
        }
        self.backend = match &self.render_state {
            None => Backend::Cpu("no GPU adapter: drawing with the CPU reference deformer".into()),
            Some(rs) => {
                let mut options = RendererOptions::for_adapter(&rs.adapter, &rs.device);
                // Multisampling costs a software rasteriser 2.5x per frame; lavapipe stays interactive
                // without it.
                if rs.adapter.get_info().device_type == wgpu::DeviceType::Cpu {
                    options.sample_count = 1;
                }
                match Renderer::new(&rs.device, &rs.queue, asset, options, [64, 64]) {
                    Ok(renderer) => {
                        let mut name = describe_adapter(&rs.adapter.get_info());
                        if renderer.deform_path() == DeformPath::Cpu {
                            name.push_str(", deforming on the CPU (no compute shaders)");
                        }
                        self.gpu = Some(GpuView {
                            render_state: rs.clone(),
                            renderer,
                            texture: None,
                        });
                        Backend::Gpu(name)
                    }
                    Err(e) => Backend::Cpu(format!(
                        "GPU renderer unavailable ({e}): drawing with the CPU"
                    )),
                }
            }
        };
    }

    /// Frames the mesh at rest, for the viewport's shape, until the user pans or zooms.
    pub fn frame_all(&mut self) {
        self.auto_frame = true;
    }

    /// Back to the default angles, framed.
    pub fn reset_view(&mut self) {
        self.camera = Camera {
            yaw: 25f32.to_radians(),
            pitch: 12f32.to_radians(),
            ..Camera::default()
        };
        self.frame_all();
    }

    /// Draws the viewport for `pose` into the rest of `ui`, handling orbit (left drag), pan (right or
    /// middle drag, or shift + left drag) and zoom (scroll).
    pub fn ui(&mut self, ui: &mut egui::Ui, asset: &MeshAsset, pose: &ScenePose) {
        let size = ui.available_size().max(Vec2::splat(32.0));
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        let aspect = rect.width() / rect.height();
        if self.auto_frame
            && let Some(bounds) = &self.rest_bounds
        {
            self.camera.frame_bounds(bounds, aspect);
        }
        self.handle_input(ui, &response, rect);
        let pixels_per_point = ui.ctx().pixels_per_point();
        let pixel_size = [
            ((rect.width() * pixels_per_point).round() as u32).clamp(1, 8192),
            ((rect.height() * pixels_per_point).round() as u32).clamp(1, 8192),
        ];
        if self.gpu.is_some() {
            match self.draw_gpu(pose, pixel_size) {
                Ok(Some(texture)) => {
                    let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                    ui.painter().image(texture, rect, uv, egui::Color32::WHITE);
                    return;
                }
                Ok(None) => {}
                Err(e) => {
                    self.gpu = None;
                    self.backend = Backend::Cpu(format!("GPU error ({e}): drawing with the CPU"));
                }
            }
        }
        let started = Instant::now();
        paint_cpu_mesh(
            ui.painter_at(rect),
            rect,
            asset,
            pose,
            &self.camera,
            &self.view,
        );
        self.gpu_ms = started.elapsed().as_secs_f64() * 1e3;
    }

    fn handle_input(&mut self, ui: &egui::Ui, response: &egui::Response, rect: Rect) {
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) && !shift {
            self.camera.orbit(-delta.x * 0.01, delta.y * 0.01);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            let eye = self.camera.eye();
            let forward = (self.camera.target - eye).normalize_or_zero();
            let right = forward.cross(glam::Vec3::Y).normalize_or_zero();
            let up = right.cross(forward);
            let scale = 2.0 * self.camera.distance * (self.camera.fov_y * 0.5).tan()
                / rect.height().max(1.0);
            self.camera.target += (-delta.x * right + delta.y * up) * scale;
            self.auto_frame = false;
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.002).exp());
                self.auto_frame = false;
            }
        }
        if response.double_clicked() {
            self.frame_all();
        }
    }

    /// Uploads the pose and renders when anything changed; returns the texture to show.
    fn draw_gpu(
        &mut self,
        pose: &ScenePose,
        size: [u32; 2],
    ) -> Result<Option<egui::TextureId>, GpuError> {
        let Some(gpu) = &mut self.gpu else {
            return Ok(None);
        };
        let unchanged = self.drawn.as_ref().is_some_and(|(p, c, v, s)| {
            p == pose && *c == self.camera && *v == self.view && *s == size
        });
        if !unchanged {
            let started = Instant::now();
            if gpu.renderer.size() != size {
                gpu.renderer.resize(size[0], size[1])?;
            }
            gpu.renderer.set_pose(pose)?;
            gpu.renderer.render(&self.camera, &self.view)?;
            gpu.renderer.wait()?;
            self.gpu_ms = started.elapsed().as_secs_f64() * 1e3;
            self.drawn = Some((pose.clone(), self.camera, self.view, size));
        }
        let generation = gpu.renderer.target_generation();
        let rs = &gpu.render_state;
        let id = match gpu.texture {
            Some((id, drawn_generation)) if drawn_generation == generation => id,
            Some((id, _)) => {
                rs.renderer.write().update_egui_texture_from_wgpu_texture(
                    &rs.device,
                    gpu.renderer.color_view(),
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => rs.renderer.write().register_native_texture(
                &rs.device,
                gpu.renderer.color_view(),
                wgpu::FilterMode::Linear,
            ),
        };
        gpu.texture = Some((id, generation));
        Ok(Some(id))
    }
}
