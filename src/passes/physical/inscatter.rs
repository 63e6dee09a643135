//! `shaders/physical/inscatter.wgsl`: the sky LUTs: phase-free single Rayleigh and Mie scattering and the
//! multiple scattering, for each view texel and each sun texel of each azimuth slice.
//!
//! CPU mirror: [`Physical::inscatter_parts`](crate::model::physical::Physical::inscatter_parts).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, BANDS, PARAMS, PSI, TAU};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "physical/inscatter.wgsl",
        group: 0,
        entries: &[
            PARAMS,
            TAU,
            PSI,
            BANDS,
            out("out_rayleigh"),
            out("out_mie"),
            out("out_multiple"),
        ],
    },
    rebake: Rebake::Viewer,
};
