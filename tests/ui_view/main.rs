//! The viewport and the pose-space view as a rigger sees them: the sample labels keep off the axis
//! ticks and each other and stay inside the view, F frames the posed mesh, and the viewport's frame
//! never waits for the GPU. (New for issue 12; the coordinator may fold it into `tests/editor`.)
// A failing unwrap is how a test fails; tests print what they skip.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod labels;
mod viewport;
