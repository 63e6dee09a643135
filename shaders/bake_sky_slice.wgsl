// The LUTs resolved for this frame's sun and moon: every pixel of a frame shares the sun's
// zenith, so the sun-axis interpolation of sky_sample (log space, exact same arithmetic) is done
// once per view-axis texel here instead of once per pixel. Rows (A = azimuth slices, 1 for the
// Hoffman tier; slice_light_rows in sky.wgsl):
//   3(l·A + a) + k: part k (Rayleigh, Mie, multiple) of light l (0 sun, 1 moon), azimuth a,
//                   times the light's visibility unless the LUTs hold it already (physical);
//   6A:             texel 0 the sun's transmittance (rgb) and visibility (a), texel 1 the moon's;
//   6A + 1:         ln of the view-extinction LUT (the fragment shader's log-space lerp).
#include "common/sky.wgsl"

// Keep in sync with `SliceUniforms` in src/render/uniforms.rs.
struct SliceLights {
    sun: vec4f,
    moon: vec4f,
}

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var extinction_view_lut: texture_2d<f32>;
@group(0) @binding(2) var extinction_sun_lut: texture_2d<f32>;
@group(0) @binding(3) var inscatter_rayleigh_lut: texture_2d<f32>;
@group(0) @binding(4) var inscatter_mie_lut: texture_2d<f32>;
@group(0) @binding(5) var inscatter_multiple_lut: texture_2d<f32>;
@group(0) @binding(6) var<uniform> lights: SliceLights;
@group(0) @binding(7) var out_slice: texture_storage_2d<rgba32float, write>;

fn store_light(x: i32, light: i32, dir: vec3f) {
    let cs = sun_coord_from_mu(params, dir.y);
    let rows = i32(sun_rows(params));
    let n = i32(params.azimuth_size);
    let physical = params.physical == 1u;
    let vis = select(sun_visibility_at(params, dir.y), 1.0, physical);
    for (var a = 0; a < n; a++) {
        let row = 3 * (light * n + a);
        let first = a * rows;
        let r = vis * sample_column(inscatter_rayleigh_lut, x, cs, rows - 1, first);
        let m = vis * sample_column(inscatter_mie_lut, x, cs, rows - 1, first);
        var ms = vec3f(0.0);
        if (physical) {
            ms = sample_column(inscatter_multiple_lut, x, cs, rows - 1, first);
        }
        textureStore(out_slice, vec2i(x, row), vec4f(r, 0.0));
        textureStore(out_slice, vec2i(x, row + 1), vec4f(m, 0.0));
        textureStore(out_slice, vec2i(x, row + 2), vec4f(ms, 0.0));
    }
}

fn transmittance(light: vec3f) -> vec4f {
    let cs = sun_coord_from_mu(params, light.y);
    let t = sample_row(extinction_sun_lut, cs, vec2i(0, i32(sun_rows(params)) - 1));
    return vec4f(t, sun_visibility_at(params, light.y));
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
        textureStore(out_slice, vec2i(0, rows), transmittance(lights.sun.xyz));
        textureStore(out_slice, vec2i(1, rows), transmittance(lights.moon.xyz));
    }
}
