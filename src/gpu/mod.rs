//! The GPU plumbing every pass shares: the device, bind-group tables, readback and timing. The
//! passes themselves are in [`crate::passes`].

pub mod bindings;
pub mod context;
pub mod readback;
pub mod timing;

/// The largest 2D texture side every WebGPU device supports: the limit sizes are checked
/// against before a device is open (a device's own limit is checked again when it is).
pub const PORTABLE_TEXTURE_SIZE: u32 = 8192;

pub use context::GpuContext;
