//! `shaders/hoffman/extinction.wgsl`: the extinction fEx by view-axis texel and by sun-axis
//! texel, one invocation per texel of the longer axis.
//!
//! CPU mirror: [`Hoffman::extinction_view`](crate::model::hoffman::Hoffman::extinction_view)
//! and [`Hoffman::extinction_sun`](crate::model::hoffman::Hoffman::extinction_sun).

use crate::gpu::bindings::Bindings;

use super::super::compute::{out, LutPass, Rebake, PARAMS};

/// The bindings of the shader, and what re-bakes it.
pub(crate) const PASS: LutPass = LutPass {
    bindings: Bindings {
        shader: "hoffman/extinction.wgsl",
        group: 0,
        entries: &[PARAMS, out("out_view"), out("out_sun")],
    },
    rebake: Rebake::Viewer,
};
