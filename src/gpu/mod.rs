//! The GPU plumbing every pass shares: the device, bind-group tables, readback (awaited by a
//! host, waited for by bakes, tools and tests) and timing.

internal!(
    mod bindings;
);
internal!(
    mod blocking;
);
pub mod context;
pub mod readback;
internal!(
    mod timing;
);

/// The largest 2D texture side every WebGPU device supports: the limit sizes are checked
/// against before a device is open (a device's own limit is checked again when it is).
pub const PORTABLE_TEXTURE_SIZE: u32 = 8192;

pub use context::GpuContext;
