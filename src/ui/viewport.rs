//! The 3-D viewport: the posed mesh drawn by the GPU renderer into a texture egui shows, orbit, pan
//! and zoom (towards the pointer) with the mouse; or, with no usable GPU, the CPU reference deformer
//! drawn with egui's painter. The frame never waits for the GPU: the draw time shown is the latest
//! finished frame's ([`FrameTiming`]), and the heat map has a legend in scene units.

mod legend;

use super::cpu_view::paint_cpu_mesh;
use crate::gpu::{
    Camera, DeformPath, FrameTiming, GpuError, Renderer, RendererOptions, ViewOptions,
    describe_adapter,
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
    timing: FrameTiming,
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
    /// The bounds the view frames: the posed mesh's when "frame all" was asked for.
    framed: Option<Aabb>,
    /// "Frame all" was asked for: measure the posed mesh at the next draw.
    frame_requested: bool,
    /// The pose last drawn, the camera and size it was drawn with.
    drawn: Option<(ScenePose, Camera, ViewOptions, [u32; 2])>,
    /// Time the latest finished draw took, in milliseconds: on the GPU from the pose upload to the GPU
    /// finishing the render (read from a completion callback, never waited for); on the CPU the
    /// painter's time.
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
            framed: None,
            frame_requested: true,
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
        self.framed = deform(asset, &ScenePose::rest(asset)).bounds();
        self.frame_all();
        self.reload_asset(asset);
    }

    /// Draws a changed version of the same mesh (a sculpted shape added, replaced or undone): a new
    /// renderer, the camera where it was.
    pub fn reload_asset(&mut self, asset: &MeshAsset) {
        self.drawn = None;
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
                            timing: FrameTiming::with_poller(rs.device.clone()),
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

    /// Frames the mesh as posed at the next draw (its deformed bounds, not the rest bounds), for the
    /// viewport's shape, and keeps it framed until the user pans or zooms.
    pub fn frame_all(&mut self) {
        self.auto_frame = true;
        self.frame_requested = true;
    }

    /// The bounds the view frames (the posed mesh's at the last "frame all"), if the mesh has any.
    pub fn framed_bounds(&self) -> Option<Aabb> {
        self.framed
    }

    /// How many times the GPU renderer waited for the GPU since it was made (0: the frame never
    /// blocks); `None` when drawing on the CPU.
    pub fn blocking_waits(&self) -> Option<u64> {
        self.gpu.as_ref().map(|g| g.renderer.blocking_calls())
    }

    /// How many GPU frames have finished and been timed (see [`Viewport::gpu_ms`]); `None` on the CPU.
    pub fn timed_frames(&self) -> Option<usize> {
        self.gpu.as_ref().map(|g| g.timing.completed())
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
        if self.frame_requested {
            self.frame_requested = false;
            // One CPU deformation per request (a key press), not per frame.
            if let Some(bounds) = deform(asset, pose).bounds() {
                self.framed = Some(bounds);
            }
        }
        if self.auto_frame
            && let Some(bounds) = &self.framed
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
                    if let Some(gpu) = &self.gpu {
                        if self.view.heatmap {
                            let scale = gpu.renderer.heat_scale(&self.view);
                            legend::heat_legend(&ui.painter_at(rect), rect, scale);
                        }
                        // One more frame lets wgpu run the completion callback (egui's submit
                        // maintains the queue), so the draw time shown catches up.
                        if gpu.timing.in_flight() > 0 {
                            ui.ctx()
                                .request_repaint_after(std::time::Duration::from_millis(30));
                        }
                    }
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
        if self.view.heatmap {
            legend::heat_unavailable(&ui.painter_at(rect), rect);
        }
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
                let factor = (-scroll * 0.002).exp();
                match response.hover_pos() {
                    Some(p) => {
                        let local = p - rect.min;
                        self.camera.zoom_towards(
                            factor,
                            glam::Vec2::new(local.x, local.y),
                            [rect.width(), rect.height()],
                        );
                    }
                    None => self.camera.zoom(factor),
                }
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
            // Timed by completion callbacks, read at a later frame: never waited for here.
            let mark = gpu.timing.begin(gpu.renderer.queue(), Instant::now());
            let renderer = &mut gpu.renderer;
            let drawn = (|| {
                if renderer.size() != size {
                    renderer.resize(size[0], size[1])?;
                }
                renderer.set_pose(pose)?;
                renderer.render(&self.camera, &self.view)
            })();
            if let Some(mark) = mark {
                gpu.timing.submitted(gpu.renderer.queue(), mark);
            }
            drawn?;
            self.drawn = Some((pose.clone(), self.camera, self.view, size));
        }
        if let Some(ms) = gpu.timing.last_ms() {
            self.gpu_ms = ms;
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
