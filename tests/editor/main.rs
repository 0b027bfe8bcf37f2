//! The editor's tests (egui_kittest, with and without a GPU): sessions of pose authoring, undo, save
//! and reload, crash recovery, the pose-space view in every mode with its labels, and the viewport
//! (F frames the posed mesh, the frame never waits for the GPU).
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod commands;
mod dialogs;
mod fbx;
mod files;
mod imports;
mod labels;
mod live_link;
mod pose_space;
mod recovery;
mod sculpt;
mod session;
mod slice;
mod support;
mod viewport;
