//! The GPU side: device choice, uniform layouts, readback, and one struct per compute pass.

pub mod bindings;
pub mod cloud_bake;
pub mod context;
pub mod lut_bake;
pub mod probe;
pub mod readback;
pub mod sky_slice;
pub mod timing;
pub mod uniforms;

/// The largest 2D texture side every WebGPU device supports: the limit sizes are checked
/// against before a device is open (a device's own limit is checked again when it is).
pub const PORTABLE_TEXTURE_SIZE: u32 = 8192;

pub use cloud_bake::CloudBaker;
pub use context::GpuContext;
pub use lut_bake::LutBaker;
pub use probe::{ProbeResult, Prober};
pub use sky_slice::{SkySlice, SkySlicePass};
