//! The editor's tests (egui_kittest, with and without a GPU): sessions of pose authoring, undo, save
//! and reload, crash recovery, and the pose-space view in every mode.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod commands;
mod dialogs;
mod files;
mod imports;
mod pose_space;
mod recovery;
mod session;
mod slice;
