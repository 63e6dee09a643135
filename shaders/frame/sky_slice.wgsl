// The LUTs resolved for this frame's sun and moon: every pixel of a frame shares the sun's
// zenith, so the sun-axis interpolation (log space) is done once per view-axis texel here instead
// of once per pixel. The rows and their meaning: the slice's contract in sky.wgsl; CPU mirror:
// SkySlice::bake in src/passes/frame/sky_slice.rs.
#include "common/lut_bindings.wgsl"

// Keep in sync with `SliceLights` in src/passes/frame/sky_slice.rs.
struct SliceLights {
    sun: vec4f,
    moon: vec4f,
}

@group(0) @binding(6) var<uniform> lights: SliceLights;
@group(0) @binding(7) var out_slice: texture_storage_2d<rgba32float, write>;

fn store_light(x: i32, light: i32, dir: vec3f) {
    let cs = sun_coord_from_mu(params, dir.y);
    let vis = sun_visibility_at(params, dir.y);
    let n = i32(params.azimuth_size);
    for (var a = 0; a < n; a++) {
        let parts = column_parts(params, inscatter_rayleigh_lut, inscatter_mie_lut, inscatter_multiple_lut, x, cs, a, vis);
        let row = 3 * (light * n + a);
        textureStore(out_slice, vec2i(x, row), vec4f(parts[0], 0.0));
        textureStore(out_slice, vec2i(x, row + 1), vec4f(parts[1], 0.0));
        textureStore(out_slice, vec2i(x, row + 2), vec4f(parts[2], 0.0));
    }
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let x = i32(id.x);
    if (id.x >= 2u * params.view_half) {
        return;
    }
    store_light(x, 0, lights.sun.xyz);
    store_light(x, 1, lights.moon.xyz);
    let rows = slice_light_rows(params);
    textureStore(out_slice, vec2i(x, rows + 1), vec4f(ln_texel(extinction_view_lut, x, 0), 0.0));
    if (x == 0) {
        textureStore(out_slice, vec2i(0, rows), light_transmittance(params, extinction_sun_lut, lights.sun.xyz));
        textureStore(out_slice, vec2i(1, rows), light_transmittance(params, extinction_sun_lut, lights.moon.xyz));
    }
}
