//! Errors of the GPU renderer.

use thiserror::Error;

/// Why a GPU operation failed. Everything a file, a user or the adapter can influence ends
/// up here rather than in a panic.
#[derive(Debug, Error)]
pub enum GpuError {
    /// No adapter (real or software) was found.
    #[error("no GPU adapter found: {0}")]
    NoAdapter(String),
    /// The adapter or device lacks something the renderer needs.
    #[error("the GPU device cannot run the renderer: {0}")]
    Unsupported(String),
    /// Opening the device failed.
    #[error("could not open the GPU device: {0}")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
    /// A requested image size is zero or beyond what the device can render.
    #[error("image size {width}x{height} is not allowed: each side must be 1..={max}")]
    InvalidSize {
        /// The requested width.
        width: u32,
        /// The requested height.
        height: u32,
        /// The device's largest texture side.
        max: u32,
    },
    /// The asset (or an image) needs a buffer beyond the device's limits.
    #[error("{what} needs {needed} bytes, more than the device allows ({limit})")]
    TooLarge {
        /// What the buffer holds.
        what: &'static str,
        /// The size it would need.
        needed: u64,
        /// The device's limit.
        limit: u64,
    },
    /// The device reported an error (a validation failure or out of memory) while the
    /// renderer was doing `during`.
    #[error("the GPU device reported an error during {during}: {message}")]
    Device {
        /// The operation.
        during: &'static str,
        /// The device's description of the error.
        message: String,
    },
    /// Waiting for the device or mapping a buffer for read-back failed.
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
}
