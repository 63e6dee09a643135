// The dome's own path for a list of views: slice_sky (shading.wgsl) on the slice that
// frame/sky_slice.wgsl resolved for one sun and moon, as the dome's fragment shader reads it.
// Outputs as probe/sky.wgsl's (inscatter: the sun's and the moon's; radiance: with the sun disk).
#include "common/shading.wgsl"
#include "common/probe_output.wgsl"

// sun: direction; moon: direction and irradiance over the sun's (FrameParams::moon).
struct SliceLights {
    sun: vec4f,
    moon: vec4f,
}

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var sky_slice: texture_2d<f32>;
@group(0) @binding(2) var<uniform> lights: SliceLights;
@group(0) @binding(3) var<storage, read> views: array<vec4f>;
@group(0) @binding(4) var<storage, read_write> results: array<ProbeOutput>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= arrayLength(&views)) {
        return;
    }
    var f: FrameParams;
    f.sun = lights.sun;
    f.moon = lights.moon;
    let view = normalize(views[id.x].xyz);
    let s = slice_sky(f, params, sky_slice, view);
    results[id.x] = ProbeOutput(
        vec4f(s.extinction, 0.0),
        vec4f(s.inscatter, 0.0),
        vec4f(sky_radiance(params, view, f.sun.xyz, s.extinction, s.inscatter), 0.0),
        vec4f(s.sun_transmittance, 0.0),
    );
}
