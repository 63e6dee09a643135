//! Every bind group of the crate's passes as its table names it ([`Bindings`]): the list
//! `tests/shader_validation.rs` holds to the shaders as naga reads them.

use crate::gpu::bindings::Bindings;
use crate::{gpu, render};

/// The tables of every pass's bind groups, with the shader each is checked against (the
/// dome's once more for the light probe, which binds it too). The host's aerial-perspective
/// group is not here: a host's own shader declares it, as the ones that draw with it in the
/// tests do.
pub const ALL: &[Bindings] = &[
    gpu::lut_bake::HOFFMAN_EXTINCTION,
    gpu::lut_bake::HOFFMAN_INSCATTER,
    gpu::lut_bake::OPTICAL_DEPTH,
    gpu::lut_bake::MULTIPLE,
    gpu::lut_bake::MULTIPLE_BANDS,
    gpu::lut_bake::PHYSICAL_INSCATTER,
    gpu::lut_bake::PHYSICAL_EXTINCTION,
    gpu::cloud_bake::BAKE_BINDINGS,
    gpu::cloud_bake::SHADE_BINDINGS,
    gpu::sky_slice::BINDINGS,
    gpu::probe::SKY_BINDINGS,
    gpu::probe::SLICE_BINDINGS,
    gpu::readback::HALF_ROUNDING_BINDINGS,
    render::cloud_mix::BINDINGS,
    render::panorama::BINDINGS,
    render::sky::METER_BINDINGS,
    render::sky::DOME_BINDINGS,
    Bindings {
        shader: "frame/lighting.wgsl",
        ..render::sky::DOME_BINDINGS
    },
    render::lighting::BINDINGS,
    render::aerial::BAKE_BINDINGS,
];
