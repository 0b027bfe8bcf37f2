//! Sculpting at a pose: the posed export, the inversion of a sculpt into a corrective, the project's
//! sidecar of sculpted shapes, and the `posed` and `sculpt` commands, end to end.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

#[path = "../../cli/cli_support.rs"]
mod cli_support;
mod support;

mod cli_posed;
mod cli_sculpt;
mod gpu;
mod robot;
mod roundtrip;
mod sidecar;
