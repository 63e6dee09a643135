// The renderer's cloud mix, once per frame: the scrolled layers mixed at every texel centre
// with the same filtered fetches the dome makes per pixel without it (cloud_noise_filtered),
// so a texel holds exactly the value the per-pixel mix has there, as its distance above the
// cover threshold (cloud_edge: f16 is finest at the clouds' edges). A render pass over the texture
// (one full-screen triangle into an r16float target): rasterised writes are far cheaper than
// storage writes on a software GPU.
#include "common/clouds.wgsl"
#include "common/fullscreen.wgsl"

@group(0) @binding(0) var<uniform> params: CloudParams;
@group(0) @binding(1) var layers: texture_2d<f32>;
@group(0) @binding(2) var layer_sampler: sampler;

@fragment
fn fs_main(@builtin(position) texel: vec4f) -> @location(0) vec4f {
    // texel.xy is the texel's centre (i + 0.5).
    let uv = texel.xy / f32(params.size);
    return vec4f(cloud_edge(cloud_noise_filtered(layers, layer_sampler, params, uv), params.cover));
}
