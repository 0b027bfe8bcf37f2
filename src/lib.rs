//! posespace: a pose-space editor for character riggers.
#![forbid(unsafe_code)]

pub mod cli;
pub mod demo;
pub mod fileio;
pub mod gpu;
pub mod interp;
pub mod mesh;
pub mod rig;
pub mod ui;
