//! The GPU tests, on whatever adapter wgpu finds (Mesa lavapipe on a machine without a GPU): the morph
//! and skin deformer against the CPU reference, renders against golden images, egui painting, and
//! robustness against hostile scenes.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod support;

mod deform;
mod egui_paint;
mod golden;
mod render;
mod robust;
