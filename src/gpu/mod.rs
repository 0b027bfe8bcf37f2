//! The GPU renderer (work in progress).

mod context;
mod error;
mod options;
mod targets;

pub use context::{GpuContext, describe_adapter};
pub use error::GpuError;
pub use options::RendererOptions;
