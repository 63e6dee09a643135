//! `shaders/physical/extinction.wgsl`: the transmittance along each view texel's ray and towards each sun
//! texel (from τ).
//!
//! CPU mirror: [`Physical::extinction_view`](crate::model::physical::Physical::extinction_view) and
//! [`Physical::extinction_sun`](crate::model::physical::Physical::extinction_sun).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, PARAMS, TAU};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "physical/extinction.wgsl",
        group: 0,
        entries: &[PARAMS, TAU, out("out_view"), out("out_sun")],
    },
    rebake: Rebake::Viewer,
};
