//! The GPU deformer and renderer (wgpu): morph targets and linear-blend skinning in a
//! compute pass, then a lit, depth-tested, multisampled render into offscreen textures.
//!
//! - [`Renderer`]: one per asset, on any device (the editor passes eframe's
//!   `wgpu_render_state()` device and queue; tests and the CLI a [`GpuContext`]). Per
//!   frame [`Renderer::set_pose`] then [`Renderer::render`]; the result is read back as an
//!   image or shown by egui as a native texture.
//! - [`render_png`]: one call from asset and pose to an image, for `posespace render`.
//! - [`crate::mesh::deform()`] is the CPU reference of the same deformation and the fallback
//!   where no adapter exists; the tests hold the GPU to it. On a device whose limits allow
//!   no compute pass (eframe asks for WebGL2 limits on the GL backend) the renderer deforms
//!   with it and uploads the result ([`DeformPath`]); drawing is the same.
//!
//! Data layout and the measurement behind it: [`gpu_data`]. Shaders: `shaders/morph.wgsl`
//! (compute), `shaders/mesh.wgsl` and `shaders/skeleton.wgsl` (render, each prefixed with
//! `shaders/frame.wgsl`).

mod camera;
mod compute_deformer;
mod context;
mod cpu_deformer;
mod deformer;
mod device_util;
mod error;
mod frame_timing;
pub mod gpu_data;
mod options;
mod passes;
mod pipelines;
mod png;
mod renderer;
mod scene_data;
mod skeleton_overlay;
mod targets;
mod view;

pub use camera::Camera;
pub use context::{GpuContext, describe_adapter};
pub use error::GpuError;
pub use frame_timing::{FrameMark, FrameTiming, MAX_IN_FLIGHT};
pub use options::{DeformPath, RendererOptions};
pub use png::{render_image, render_png};
pub use renderer::{Renderer, SceneStats};
pub use targets::{COLOR_FORMAT, DEPTH_FORMAT, MAX_PIXELS, validate_size};
pub use view::ViewOptions;
