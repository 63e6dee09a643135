// Bakes the Rayleigh and Mie in-scattering LUTs (phase-free), x: view axis, y: sun axis.
#include "common/hoffman.wgsl"
#include "common/mapping.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var out_rayleigh: texture_storage_2d<{{LUT_FORMAT}}, write>;
@group(0) @binding(2) var out_mie: texture_storage_2d<{{LUT_FORMAT}}, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= 2u * params.view_half || id.y >= params.sun_size) {
        return;
    }
    let coord = f32(id.x);
    let mu = mu_from_view_coord(params, coord);
    let mu_sun = mu_from_sun_coord(params, f32(id.y));
    let parts = inscatter_parts(params, mu, view_coord_hits_ground(params, coord), mu_sun);
    textureStore(out_rayleigh, id.xy, vec4f(parts.rayleigh, 1.0));
    textureStore(out_mie, id.xy, vec4f(parts.mie, 1.0));
}
