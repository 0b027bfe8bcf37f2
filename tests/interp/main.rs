//! The engine's tests: hand-made cases, properties over random sets, the comparisons with scipy and
//! spade, the RBF baseline, the benchmark inputs, and the layering of the crate's modules.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod against_scipy;
mod against_spade;
mod batch;
mod bench_inputs;
mod cases;
mod far_queries;
mod kept_result;
mod layering;
mod on_at_once;
mod properties;
mod rbf;
mod rounded_lines;
