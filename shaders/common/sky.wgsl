// The sky from the LUTs, exactly as the renderer evaluates it per pixel: LUT lookups, then the
// phases, the sun's visibility and the sun disk. Its CPU reference is Hoffman::sample in
// src/model/hoffman.rs.
//
// Lookups interpolate each axis in the form its quantity is nearly linear in, with weights
// computed here in f32 (hardware filtering has 8-bit weights on many GPUs and cannot filter
// rgba32float at all). The axes are uniform in a reference path length s (mapping.wgsl):
// - transmittances, exp(−β·s), are interpolated in log space (a^(1−t)·b^t): exact for a pure
//   exponential, where linear interpolation errs by (Δτ)²/8, percents for a hazy sky whose τ
//   reaches 80 at the horizon. That is the extinction rows and the sun axis of the grids;
// - in-scattering along the view axis is (1 − e^(−τ))/β: linear in s while the air is thin,
//   flat once it is thick, so it is interpolated linearly (its logarithm would curve like ln s).
#include "common/hoffman.wgsl"
#include "common/mapping.wgsl"

// Lower texel and weight of a coordinate between texel centres lo and hi (hi > lo).
fn axis_lerp(coord: f32, lo: i32, hi: i32) -> vec2f {
    let i0 = clamp(i32(floor(coord)), lo, hi - 1);
    return vec2f(f32(i0), clamp(coord - f32(i0), 0.0, 1.0));
}

// The half of the view axis a coordinate lies in: (first, last) texel.
fn view_half_range(p: AtmosphereParams, coord: f32) -> vec2i {
    let n = i32(p.view_half);
    if (coord < f32(n)) {
        return vec2i(0, n - 1);
    }
    return vec2i(n, 2 * n - 1);
}

// ln of a texel. Zero texels (no path: the ground seen from the ground) become 1e-37, which
// comes back as 1e-37, not as a NaN from log(0).
fn ln_texel(t: texture_2d<f32>, x: i32, y: i32) -> vec3f {
    return log(max(textureLoad(t, vec2i(x, y), 0).rgb, vec3f(1e-37)));
}

// A 1-texel-high LUT at coordinate x between texel centres lo and hi.
fn sample_row(t: texture_2d<f32>, x: f32, range: vec2i) -> vec3f {
    let a = axis_lerp(x, range.x, range.y);
    let i = i32(a.x);
    return exp(mix(ln_texel(t, i, 0), ln_texel(t, i + 1, 0), a.y));
}

// Column x of an in-scattering LUT at sun coordinate y, interpolated in log space; the column's
// sun axis starts at row `first` (the azimuth slice) and ends at first + y_last.
fn sample_column(t: texture_2d<f32>, x: i32, y: f32, y_last: i32, first: i32) -> vec3f {
    let b = axis_lerp(y, 0, y_last);
    let j = first + i32(b.x);
    return exp(mix(ln_texel(t, x, j), ln_texel(t, x, j + 1), b.y));
}

// An in-scattering LUT: log-space along the sun axis (y), linear along the view axis (x).
fn sample_grid(t: texture_2d<f32>, x: f32, x_range: vec2i, y: f32, y_last: i32) -> vec3f {
    let a = axis_lerp(x, x_range.x, x_range.y);
    let i = i32(a.x);
    return mix(sample_column(t, i, y, y_last, 0), sample_column(t, i + 1, y, y_last, 0), a.y);
}

// Rows of the sky slice (bake_sky_slice.wgsl) that hold scattered light: three parts (Rayleigh,
// Mie, multiple) per azimuth slice per light (sun, moon). Then one row of transmittances and
// one of ln extinction along the view.
fn slice_light_rows(p: AtmosphereParams) -> i32 {
    return 6 * i32(p.azimuth_size);
}

struct SkySample {
    // fEx along the view ray.
    extinction: vec3f,
    // Lin with phases and sun visibility.
    inscatter: vec3f,
    // L0·fEx + Lin, L0 the sun disk inside the disk.
    radiance: vec3f,
    // fEx towards the sun (its colour when it lights something), times its visibility.
    sun_transmittance: vec3f,
}

// view and sun: unit vectors in the (east, up, north) frame.
fn sky_sample(
    p: AtmosphereParams,
    extinction_view_lut: texture_2d<f32>,
    extinction_sun_lut: texture_2d<f32>,
    inscatter_rayleigh_lut: texture_2d<f32>,
    inscatter_mie_lut: texture_2d<f32>,
    view: vec3f,
    sun: vec3f,
) -> SkySample {
    let chord = view - sun;
    let chord2 = dot(chord, chord);
    let ph = phases(p, 0.5 * chord2);
    let vis = sun_visibility_at(p, sun.y);
    let cv = view_coord_from_mu(p, view.y);
    let cs = sun_coord_from_mu(p, sun.y);
    let range = view_half_range(p, cv);
    let last_sun = i32(p.sun_size) - 1;
    let rayleigh = sample_grid(inscatter_rayleigh_lut, cv, range, cs, last_sun);
    let mie = sample_grid(inscatter_mie_lut, cv, range, cs, last_sun);
    var s: SkySample;
    s.extinction = sample_row(extinction_view_lut, cv, range);
    s.inscatter = vis * (rayleigh * ph.x + mie * ph.y);
    let half = sin(0.5 * p.sun_angular_radius);
    let in_disk = chord2 <= 4.0 * half * half && view.y >= p.mu_horizon;
    s.radiance = select(vec3f(0.0), sun_disk_radiance(p), in_disk) * s.extinction + s.inscatter;
    s.sun_transmittance = vis * sample_row(extinction_sun_lut, cs, vec2i(0, last_sun));
    return s;
}
