//! One module per compute or render pass, named as its shader: `shaders/X.wgsl` is owned by
//! `src/passes/X.rs`, which holds its bindings table, its own uniform struct (named as in its
//! WGSL), its pipeline, the code that records it, what re-runs it, and a `CPU mirror:` link to
//! the f64 code the tests hold it to. Structs of `shaders/common/` files live beside the mirrors
//! of those files. `tests/layout.rs` holds the pairing; `tests/shader_validation.rs` the tables
//! and the struct layouts.

use crate::gpu::bindings::Bindings;

pub mod clouds;
pub(crate) mod compute;
pub mod frame;
pub(crate) mod hoffman;
pub mod luts;
pub mod params;
pub(crate) mod physical;
pub mod probe;
pub(crate) mod variants;

pub use clouds::bake::CloudBaker;
pub use frame::sky_slice::{SkySlice, SkySlicePass};
pub use luts::LutBaker;
pub use probe::{sky::Prober, ProbeOutput};

/// The tables of every pass's bind groups, with the shader each is checked against (the
/// dome's once more for the light probe, which binds it too). The host's aerial-perspective
/// group is not here: a host's own shader declares it, as the ones that draw with it in the
/// tests do.
pub const ALL: &[Bindings] = &[
    hoffman::extinction::PASS.bindings,
    hoffman::inscatter::PASS.bindings,
    physical::optical_depth::PASS.bindings,
    physical::multiple::PASS.bindings,
    physical::multiple_bands::PASS.bindings,
    physical::inscatter::PASS.bindings,
    physical::extinction::PASS.bindings,
    clouds::bake::BINDINGS,
    clouds::shade::BINDINGS,
    frame::sky_slice::BINDINGS,
    probe::sky::BINDINGS,
    probe::sky_slice::BINDINGS,
    probe::half_rounding::BINDINGS,
    clouds::mix::BINDINGS,
    frame::panorama::BINDINGS,
    frame::meter::BINDINGS,
    frame::sky_dome::BINDINGS,
    Bindings {
        shader: "frame/lighting.wgsl",
        ..frame::sky_dome::BINDINGS
    },
    frame::lighting::BINDINGS,
    frame::aerial::BINDINGS,
];
