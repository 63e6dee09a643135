// Bakes the two extinction LUTs: fEx by view-axis texel, and fEx by sun-axis texel.
// One invocation per texel of the longer axis. The storage format comes from LutSettings.
#include "common/hoffman.wgsl"
#include "common/mapping.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var out_view: texture_storage_2d<{{LUT_FORMAT}}, write>;
@group(0) @binding(2) var out_sun: texture_storage_2d<{{LUT_FORMAT}}, write>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x < 2u * params.view_half) {
        let coord = f32(id.x);
        let ground = view_coord_hits_ground(params, coord);
        let value = extinction_view(params, mu_from_view_coord(params, coord), ground);
        textureStore(out_view, vec2u(id.x, 0u), vec4f(value, 1.0));
    }
    if (id.x < params.sun_size) {
        let mu_sun = mu_from_sun_coord(params, f32(id.x));
        textureStore(out_sun, vec2u(id.x, 0u), vec4f(extinction_sun(params, mu_sun), 1.0));
    }
}
