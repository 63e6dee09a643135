// Physical tier, pass 4: the extinction LUTs, the transmittance along each view texel's ray (the
// same midpoint steps as the sky pass) and towards each sun texel (from the table; the planet
// ignored, its occlusion is the separate sun visibility, as in the Hoffman tier).
#include "common/physical.wgsl"
#include "common/mapping.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var optical_depth_table: texture_2d<f32>;
@group(0) @binding(2) var out_view: texture_storage_2d<{{LUT_FORMAT}}, write>;
@group(0) @binding(3) var out_sun: texture_storage_2d<{{LUT_FORMAT}}, write>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let r = params.viewer_radius;
    let h = params.viewer_altitude;
    if (id.x < 2u * params.view_half) {
        let coord = f32(id.x);
        let mu = mu_from_view_coord(params, coord);
        let ground = view_coord_hits_ground(params, coord);
        let tau = optical_depth_march(params, r, h, mu, ground, params.steps);
        textureStore(out_view, vec2u(id.x, 0u), vec4f(exp(-tau), 1.0));
    }
    if (id.x < sun_rows(params)) {
        let mu_s = mu_from_sun_coord(params, f32(id.x));
        let mu = max(mu_s, horizon_mu_at(params, r, h));
        let tau = table_bilinear(optical_depth_table, optical_depth_uv(params, r, h, mu));
        textureStore(out_sun, vec2u(id.x, 0u), vec4f(exp(-tau), 1.0));
    }
}
