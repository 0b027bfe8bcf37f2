//! Hostile input (issue 13): the cases a fuzzing campaign found, each kept as a regression test, and
//! the engine's invariants for queries far outside the sampled ranges.
// A failing unwrap is how a test fails.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cases;
mod far_queries;
mod on_at_once;
mod support;
