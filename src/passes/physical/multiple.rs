//! `shaders/physical/multiple.wgsl`: Hillaire's multiple-scattering table Ψ(μs, altitude).
//!
//! CPU mirror: [`Physical::multiple_at`](crate::model::physical::Physical::multiple_at).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, PARAMS, TAU};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "physical/multiple.wgsl",
        group: 0,
        entries: &[PARAMS, TAU, out("out_multiple")],
    },
    rebake: Rebake::Medium,
};
