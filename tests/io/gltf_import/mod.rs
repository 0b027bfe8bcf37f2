//! Integration tests of the glTF importer: the real models in `shared/gltf` against an
//! independent parser's `expected.json`, hostile input, external buffers, skeletons and
//! animation sampling.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod animation;
mod crafted;
mod external;
mod hostile;
mod models;
mod skeleton;
mod support;
