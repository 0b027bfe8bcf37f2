//! The `posespace` binary.
fn main() {}
