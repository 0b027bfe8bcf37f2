//! FBX import: the shared Maya and Blender files against their manifest and the frames Maya
//! and Blender evaluated, hostile files, and a fuzz-style robustness test.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod cli_posed;
mod frames;
mod gpu;
mod hostile;
mod models;
mod sculpt;
mod support;
