//! `shaders/physical/multiple_bands.wgsl`: the light field's bands on the Ψ table's grid, run `lut.band_passes`
//! times, each reading the one before (ping-pong).
//!
//! CPU mirror: [`Physical::bands_at`](crate::model::physical::Physical::bands_at).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, BANDS, PARAMS, PSI, TAU};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "physical/multiple_bands.wgsl",
        group: 0,
        entries: &[PARAMS, TAU, PSI, BANDS, out("out_bands")],
    },
    rebake: Rebake::Medium,
};
