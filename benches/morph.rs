//! Benchmarks of the GPU and CPU deformers (filled in with the GPU module).
fn main() {}
