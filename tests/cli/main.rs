//! The command-line tests: the real `posespace` binary run on real files, its outputs checked against
//! the library, and every bad input answered with exit status 2 and the file and place named.
//! One test binary for all of them, so the large dependency tree is linked once.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod cli_support;

mod bake;
mod export;
mod hostile;
mod inspect;
mod mirror;
mod render;
mod rig_gltf;
mod weights;
