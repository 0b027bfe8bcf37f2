//! Benchmarks of the interpolation engine (filled in with the engine).
fn main() {}
