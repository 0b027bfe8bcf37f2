//! The Blender add-on (`integrations/blender/posespace`) held to posespace: headless Blender drives the
//! demo's shape keys and deforms its mesh exactly as posespace does, and the add-on's standalone
//! evaluator (`posespace_setup.py`, plain python3) gives the engine's weights.
//!
//! Blender and python3 are external programs: a test skips (with a message) when one is missing,
//! except under `CI=true`, where it fails.
// A failing unwrap is how a test fails; tests print the figures they measure.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod support;

mod addon;
mod evaluator;
