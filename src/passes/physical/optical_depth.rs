//! `shaders/physical/optical_depth.wgsl`: the optical depth τ to the top of the atmosphere over Bruneton's
//! (x_mu, x_r) parametrization, rgba32float (a linear interpolation of τ is a log-space one of
//! the transmittance).
//!
//! CPU mirror: [`Profile::optical_depth_to_top`](crate::model::physical::Profile::optical_depth_to_top)
//! at [`optical_depth_ray`](crate::model::physical::optical_depth_ray).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, PARAMS};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "physical/optical_depth.wgsl",
        group: 0,
        entries: &[PARAMS, out("out_tau")],
    },
    rebake: Rebake::Medium,
};
