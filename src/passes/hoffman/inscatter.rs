//! `shaders/hoffman/inscatter.wgsl`: the phase-free Rayleigh and Mie in-scattering, x the view
//! axis, y the sun axis.
//!
//! CPU mirror: [`Hoffman::inscatter_parts`](crate::model::hoffman::Hoffman::inscatter_parts).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, PARAMS};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "hoffman/inscatter.wgsl",
        group: 0,
        entries: &[PARAMS, out("out_rayleigh"), out("out_mie")],
    },
    rebake: Rebake::Viewer,
};
