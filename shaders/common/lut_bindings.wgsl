// The LUTs bound as the passes that resolve them declare them (bindings 0–5 of group 0):
// frame/sky_slice.wgsl and probe/sky.wgsl. Their tables (src/passes/frame/sky_slice.rs, src/passes/probe/sky.rs)
// start with gpu::bindings::after_luts, the same six in this order.
#include "common/sky.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var extinction_view_lut: texture_2d<f32>;
@group(0) @binding(2) var extinction_sun_lut: texture_2d<f32>;
@group(0) @binding(3) var inscatter_rayleigh_lut: texture_2d<f32>;
@group(0) @binding(4) var inscatter_mie_lut: texture_2d<f32>;
@group(0) @binding(5) var inscatter_multiple_lut: texture_2d<f32>;
