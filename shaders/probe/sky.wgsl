// Evaluates sky_sample (the sky the dome draws, for any sun) for a list of directions, so the
// values a pixel would get can be compared with the CPU model: `skydome probe` and the accuracy
// tests. probe/sky_slice.wgsl evaluates the dome's own path, through the slice, for one sun.
#include "common/lut_bindings.wgsl"
#include "common/probe_output.wgsl"

struct ProbeInput {
    view: vec4f,
    sun: vec4f,
}

@group(0) @binding(6) var<storage, read> probes: array<ProbeInput>;
@group(0) @binding(7) var<storage, read_write> results: array<ProbeOutput>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= arrayLength(&probes)) {
        return;
    }
    let q = probes[id.x];
    let s = sky_sample(
        params,
        extinction_view_lut,
        extinction_sun_lut,
        inscatter_rayleigh_lut,
        inscatter_mie_lut,
        inscatter_multiple_lut,
        normalize(q.view.xyz),
        normalize(q.sun.xyz),
    );
    results[id.x] = ProbeOutput(
        vec4f(s.extinction, 0.0),
        vec4f(s.inscatter, 0.0),
        vec4f(s.radiance, 0.0),
        vec4f(s.sun_transmittance, 0.0),
    );
}
