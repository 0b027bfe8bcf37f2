//! The editor: the eframe app, the only place that builds widgets.
//!
//! [`run`] opens the window on the wgpu renderer (Vulkan, Metal, DX12 or GL; Mesa's lavapipe without a
//! GPU) and falls back to eframe's OpenGL renderer, where the viewport draws with the CPU reference
//! deformer.

pub mod app;
mod apply;
mod autosave;
pub mod command;
mod config;
mod coverage_panel;
mod cpu_view;
mod derived;
mod dialog;
mod document;
mod file_browser;
mod history;
mod jobs;
pub mod live_link;
mod live_link_bar;
mod menu;
mod messages;
mod modals;
pub mod pose_space;
mod pose_space_panel;
mod regions;
pub mod sculpt_pose;
mod shortcuts;
mod status;
mod viewport;
mod views;
mod weights;
mod worker;

pub use app::{EditorApp, EditorOptions};
pub use command::{Command, DialogRequest, FilePurpose};
pub use derived::Derived;
pub use document::Document;
pub use modals::{Modal, joint_choices};
pub use viewport::{Backend, Viewport};
pub use views::{Message, Views};

/// Opens the editor window and runs it until it closes.
pub fn run(options: EditorOptions) -> Result<(), String> {
    let native = |renderer| eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("posespace")
            .with_inner_size([1440.0, 880.0])
            .with_min_inner_size([720.0, 480.0])
            .with_drag_and_drop(true),
        renderer,
        ..eframe::NativeOptions::default()
    };
    let wgpu = {
        let options = options.clone();
        eframe::run_native(
            "posespace",
            native(eframe::Renderer::Wgpu),
            Box::new(move |cc| Ok(Box::new(EditorApp::new(cc, options)))),
        )
    };
    match wgpu {
        Ok(()) => Ok(()),
        Err(wgpu_error) => eframe::run_native(
            "posespace",
            native(eframe::Renderer::Glow),
            Box::new(move |cc| Ok(Box::new(EditorApp::new(cc, options)))),
        )
        .map_err(|glow_error| {
            format!("no renderer could open a window: wgpu: {wgpu_error}; OpenGL: {glow_error}")
        }),
    }
}
