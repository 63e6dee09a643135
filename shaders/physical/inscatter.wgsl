// Physical tier, pass 4: the sky LUTs, phase-free single Rayleigh and Mie scattering and the
// multiple scattering, for each view texel (x) and each sun texel of each azimuth slice
// (y = azimuth · sun_rows + sun texel). Storage format from LutSettings.
#include "common/physical.wgsl"
#include "common/mapping.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var optical_depth_table: texture_2d<f32>;
@group(0) @binding(2) var multiple_table: texture_2d<f32>;
@group(0) @binding(3) var bands_table: texture_2d<f32>;
@group(0) @binding(4) var out_rayleigh: texture_storage_2d<{{LUT_FORMAT}}, write>;
@group(0) @binding(5) var out_mie: texture_storage_2d<{{LUT_FORMAT}}, write>;
@group(0) @binding(6) var out_multiple: texture_storage_2d<{{LUT_FORMAT}}, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let rows = sun_rows(params);
    if (id.x >= 2u * params.view_half || id.y >= rows * params.azimuth_size) {
        return;
    }
    let coord = f32(id.x);
    let mu = mu_from_view_coord(params, coord);
    let mu_s = mu_from_sun_coord(params, f32(id.y % rows));
    let nu = nu_from(mu, mu_s, azimuth_from_coord(params, f32(id.y / rows)));
    let ground = view_coord_hits_ground(params, coord);
    let r = params.viewer_radius;
    let parts = march_view(params, optical_depth_table, multiple_table, bands_table, {{USE_BANDS}}, r, params.viewer_altitude, mu, ground, mu_s, nu, params.steps, false);
    let e = params.sun_irradiance.rgb;
    textureStore(out_rayleigh, id.xy, vec4f(parts.rayleigh * e, 1.0));
    textureStore(out_mie, id.xy, vec4f(parts.mie * e, 1.0));
    textureStore(out_multiple, id.xy, vec4f(parts.multiple * e, 1.0));
}
