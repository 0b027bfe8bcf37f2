//! The files posespace reads and writes: FBX import (the shared Maya and Blender files against the
//! frames those applications evaluated, hostile files), glTF import (real models made by others, crafted and hostile
//! files) and export, the project file, mirroring, exported setups read by an independent runtime,
//! the built-in demo character, and sculpting at a pose (posed export, inversion, the sidecar).
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod demo;
mod export_runtime;
mod fbx;
mod gltf_export;
mod gltf_import;
mod mirror;
mod project_file;
mod sculpt;
