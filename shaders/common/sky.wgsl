// The sky from the LUTs, as the renderer evaluates it: LUT lookups, then the phases, the sun's
// visibility and the sun disk. CPU mirror: src/passes/frame/sky_slice.rs; f64 references: the tier's
// model (src/model/hoffman.rs, src/model/physical.rs).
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
// sun axis starts at row `first` (the azimuth slice) and ends at first + y_last. Past the end
// (a sun below the twilight rows) the last two rows' log-space line goes on, never rising: the
// twilight sky falls off nearly exponentially with the sun's depth, tenfold in 2° there.
fn sample_column(t: texture_2d<f32>, x: i32, y: f32, y_last: i32, first: i32) -> vec3f {
    let b = axis_lerp(y, 0, y_last);
    let j = first + i32(b.x);
    let lo = ln_texel(t, x, j);
    let hi = ln_texel(t, x, j + 1);
    let beyond = max(y - f32(y_last), 0.0);
    return exp(mix(lo, hi, b.y) + min(hi - lo, vec3f(0.0)) * beyond);
}

// Whether the LUTs are the physical tier's (azimuth slices, a multiple-scattering LUT, the sun's
// visibility already in), fixed per pipeline: src/passes/variants.rs, src/passes/probe/sky.rs.
override PHYSICAL_LUT: bool = false;

// The slice's contract (mirror: src/passes/frame/sky_slice.rs). frame/sky_slice.wgsl resolves the sun axis
// once per frame into one texel per view-axis texel of `column_parts`; slice_sky (shading.wgsl)
// then interpolates those texels as `sky_sample` below interpolates the same values taken
// straight from the LUTs: the view axis linearly, the azimuth from the light linearly, then the
// phases. Rows (A = azimuth slices, 1 for the Hoffman tier):
//   3(l·A + a) + k: part k (Rayleigh, Mie, multiple) of light l (0 sun, 1 moon), azimuth a;
//   6A:             texel 0 the sun's transmittance (rgb) and visibility (a), texel 1 the moon's;
//   6A + 1:         ln of the view-extinction LUT (the fragment shader's log-space lerp).
fn slice_light_rows(p: AtmosphereParams) -> i32 {
    return 6 * i32(p.azimuth_size);
}

// The phase-free light at view-axis texel x from a light at sun coordinate cs, azimuth slice a:
// Rayleigh, Mie (times the light's visibility vis, unless the LUTs hold it already: physical)
// and multiple scattering (physical), the sun axis interpolated in log space.
fn column_parts(p: AtmosphereParams, rayleigh_lut: texture_2d<f32>, mie_lut: texture_2d<f32>, multiple_lut: texture_2d<f32>, x: i32, cs: f32, a: i32, vis: f32) -> array<vec3f, 3> {
    let rows = i32(sun_rows(p));
    let first = a * rows;
    let physical = p.physical == 1u;
    let v = select(vis, 1.0, physical);
    var ms = vec3f(0.0);
    if (physical) {
        ms = sample_column(multiple_lut, x, cs, rows - 1, first);
    }
    return array<vec3f, 3>(
        v * sample_column(rayleigh_lut, x, cs, rows - 1, first),
        v * sample_column(mie_lut, x, cs, rows - 1, first),
        ms,
    );
}

// A light's transmittance to the viewer (rgb) and its visibility (a).
fn light_transmittance(p: AtmosphereParams, extinction_sun_lut: texture_2d<f32>, dir: vec3f) -> vec4f {
    let cs = sun_coord_from_mu(p, dir.y);
    let t = sample_row(extinction_sun_lut, cs, vec2i(0, i32(sun_rows(p)) - 1));
    return vec4f(t, sun_visibility_at(p, dir.y));
}

// View-axis texel (as f32) and weight of a view direction.
fn view_texels(p: AtmosphereParams, view: vec3f) -> vec2f {
    let cv = view_coord_from_mu(p, view.y);
    let range = view_half_range(p, cv);
    return axis_lerp(cv, range.x, range.y);
}

// Azimuth slice (as f32) and weight of a view and a light direction; (0, 0) for the Hoffman tier.
fn azimuth_texels(p: AtmosphereParams, view: vec3f, dir: vec3f) -> vec2f {
    if (!PHYSICAL_LUT) {
        return vec2f(0.0);
    }
    return axis_lerp(azimuth_coord(p, view, dir), 0, i32(p.azimuth_size) - 1);
}

fn mix_parts(a: array<vec3f, 3>, b: array<vec3f, 3>, t: f32) -> array<vec3f, 3> {
    return array<vec3f, 3>(mix(a[0], b[0], t), mix(a[1], b[1], t), mix(a[2], b[2], t));
}

// The light of interpolated parts scattered into the view ray: the phases of the angle between
// the view and the light.
fn phase_parts(p: AtmosphereParams, parts: array<vec3f, 3>, view: vec3f, dir: vec3f) -> vec3f {
    let chord = view - dir;
    let ph = phases(p, 0.5 * dot(chord, chord));
    return parts[0] * ph.x + parts[1] * ph.y + parts[2];
}

// L0·fEx + Lin, L0 the (uniform) sun disk inside the disk.
fn sky_radiance(p: AtmosphereParams, view: vec3f, sun: vec3f, extinction: vec3f, inscatter: vec3f) -> vec3f {
    let chord = view - sun;
    let half = sin(0.5 * p.sun_angular_radius);
    let in_disk = dot(chord, chord) <= 4.0 * half * half && view.y >= p.mu_horizon;
    return select(vec3f(0.0), sun_disk_radiance(p), in_disk) * extinction + inscatter;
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

// The sky the dome draws, for any sun: slice_sky's interpolation of the values the slice would
// hold for this sun, taken from the LUTs directly (both tiers; PHYSICAL_LUT as the LUTs are).
// view and sun: unit vectors in the (east, up, north) frame.
fn sky_sample(
    p: AtmosphereParams,
    extinction_view_lut: texture_2d<f32>,
    extinction_sun_lut: texture_2d<f32>,
    inscatter_rayleigh_lut: texture_2d<f32>,
    inscatter_mie_lut: texture_2d<f32>,
    inscatter_multiple_lut: texture_2d<f32>,
    view: vec3f,
    sun: vec3f,
) -> SkySample {
    let vt = view_texels(p, view);
    let i = i32(vt.x);
    let az = azimuth_texels(p, view, sun);
    let a = i32(az.x);
    let cs = sun_coord_from_mu(p, sun.y);
    let light = light_transmittance(p, extinction_sun_lut, sun);
    let r = inscatter_rayleigh_lut;
    let m = inscatter_mie_lut;
    let ms = inscatter_multiple_lut;
    var parts = mix_parts(column_parts(p, r, m, ms, i, cs, a, light.a), column_parts(p, r, m, ms, i + 1, cs, a, light.a), vt.y);
    if (PHYSICAL_LUT) {
        let next = mix_parts(column_parts(p, r, m, ms, i, cs, a + 1, light.a), column_parts(p, r, m, ms, i + 1, cs, a + 1, light.a), vt.y);
        parts = mix_parts(parts, next, az.y);
    }
    var s: SkySample;
    s.extinction = exp(mix(ln_texel(extinction_view_lut, i, 0), ln_texel(extinction_view_lut, i + 1, 0), vt.y));
    s.inscatter = phase_parts(p, parts, view, sun);
    s.radiance = sky_radiance(p, view, sun, s.extinction, s.inscatter);
    s.sun_transmittance = light.rgb * light.a;
    return s;
}
