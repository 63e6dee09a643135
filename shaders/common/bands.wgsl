// The light arriving at a point as spherical harmonics of bands 0 … FIELD_BAND, even about
// the sun's vertical plane, through which multiple scattering takes the real phases. Mirror of
// src/model/bands.rs, where the method is written out.
//
// Local frame: z up, x towards the sun's azimuth. Coefficients are band-major, k = l(l+1)/2 + m.
// The march's lookup (band_scattered) is written out coefficient by coefficient: a loop over
// the coefficients, with an array indexed in it, is not unrolled by a software GPU's compiler
// and cost the default field's bake twice its time on lavapipe (16× with the arrays in memory).

// The field's highest band (LutSettings::field_band), set by the pipelines that read or write a
// bands table (physical/inscatter, physical/multiple_bands, frame/aerial). A pipeline constant,
// not a uniform: the loops over the bands then have constant bounds, which the compiler
// unrolls (with a uniform bound, the default field's bake took twice as long on lavapipe).
override FIELD_BAND: u32 = 2u;
const MAX_FIELD_BAND: u32 = 8u;
const MAX_BAND_COEFFICIENTS: u32 = 45u;
// Â_l·Y_l0(zenith), the clamped cosine's bands at the zenith (bands::zonal_irradiance).
const ZONAL_IRRADIANCE = array<f32, 9>(0.886226925, 1.02332671, 0.495415912, 0.0, -0.110778366, 0.0, 0.0499271347, 0.0, -0.0285469314);

// Coefficients per channel of the field (bands::coefficients).
fn band_count() -> u32 {
    return (FIELD_BAND + 1u) * (FIELD_BAND + 2u) / 2u;
}

// Tiles of a bands table: the coefficients and the aureole's phase-free M(s) (bands::tiles).
fn band_tiles() -> u32 {
    return band_count() + 1u;
}

// The product of two complex numbers as (re, im).
fn complex_times(a: vec2f, b: vec2f) -> vec2f {
    return vec2f(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

// Q_lm from Q_(l−1)m and Q_(l−2)m: ((2l − 1)·μ·Q_(l−1)m − (l + m − 1)·Q_(l−2)m)/(l − m).
fn legendre_step(l: u32, m: u32, mu: f32, q1: f32, q0: f32) -> f32 {
    return (f32(2u * l - 1u) * mu * q1 - f32(l + m - 1u) * q0) / f32(l - m);
}

// K_lm of the basis, band-major (bands::norms).
const BAND_NORMS = array<f32, 45>(0.282094792, 0.488602512, 0.488602512, 0.630783131, 0.36418281, 0.182091405, 0.746352665, 0.3046972, 0.0963537148, 0.0393362393, 0.846284375, 0.267618617, 0.0630783131, 0.0168583883, 0.00596034034, 0.93560258, 0.241571547, 0.0456527313, 0.00931882475, 0.00219646806, 0.000694584187, 1.01710724, 0.221950995, 0.0350935337, 0.00584892228, 0.00106786222, 0.000227668991, 6.57223766e-05, 1.09254843, 0.206472246, 0.0280973138, 0.00397356023, 0.000599036743, 9.98394572e-05, 1.95801285e-05, 5.23300945e-06, 1.16310662, 0.193851104, 0.0231696385, 0.00285198535, 0.000368189726, 5.10587283e-05, 7.87853282e-06, 1.43841671e-06, 3.59604179e-07);

// The orthonormal real spherical harmonics of bands 0 … MAX_FIELD_BAND at a direction of zenith
// cosine mu and component x towards the sun's azimuth: K_lm·Q_lm(μ)·Re((x + iy)^m), Q_lm by its
// recurrence in l (bands::basis). Written out: every index a constant, the array lives in
// registers, and what a field of a lower band does not read is never computed.
fn band_basis(mu: f32, x: f32) -> array<f32, MAX_BAND_COEFFICIENTS> {
    let y = sqrt(max(1.0 - mu * mu - x * x, 0.0));
    // (x + iy)^m as (re, im).
    let z1 = vec2f(x, y);
    let z2 = complex_times(z1, z1);
    let z3 = complex_times(z2, z1);
    let z4 = complex_times(z3, z1);
    let z5 = complex_times(z4, z1);
    let z6 = complex_times(z5, z1);
    let z7 = complex_times(z6, z1);
    let z8 = complex_times(z7, z1);
    // Q_lm by legendre_step from Q_mm = (2m − 1)!! and Q_(m+1)m = (2m + 1)·μ·Q_mm.
    let q00 = 1.0;
    let q10 = 1.0 * mu * q00;
    let q20 = legendre_step(2u, 0u, mu, q10, q00);
    let q30 = legendre_step(3u, 0u, mu, q20, q10);
    let q40 = legendre_step(4u, 0u, mu, q30, q20);
    let q50 = legendre_step(5u, 0u, mu, q40, q30);
    let q60 = legendre_step(6u, 0u, mu, q50, q40);
    let q70 = legendre_step(7u, 0u, mu, q60, q50);
    let q80 = legendre_step(8u, 0u, mu, q70, q60);
    let q11 = 1.0;
    let q21 = 3.0 * mu * q11;
    let q31 = legendre_step(3u, 1u, mu, q21, q11);
    let q41 = legendre_step(4u, 1u, mu, q31, q21);
    let q51 = legendre_step(5u, 1u, mu, q41, q31);
    let q61 = legendre_step(6u, 1u, mu, q51, q41);
    let q71 = legendre_step(7u, 1u, mu, q61, q51);
    let q81 = legendre_step(8u, 1u, mu, q71, q61);
    let q22 = 3.0;
    let q32 = 5.0 * mu * q22;
    let q42 = legendre_step(4u, 2u, mu, q32, q22);
    let q52 = legendre_step(5u, 2u, mu, q42, q32);
    let q62 = legendre_step(6u, 2u, mu, q52, q42);
    let q72 = legendre_step(7u, 2u, mu, q62, q52);
    let q82 = legendre_step(8u, 2u, mu, q72, q62);
    let q33 = 15.0;
    let q43 = 7.0 * mu * q33;
    let q53 = legendre_step(5u, 3u, mu, q43, q33);
    let q63 = legendre_step(6u, 3u, mu, q53, q43);
    let q73 = legendre_step(7u, 3u, mu, q63, q53);
    let q83 = legendre_step(8u, 3u, mu, q73, q63);
    let q44 = 105.0;
    let q54 = 9.0 * mu * q44;
    let q64 = legendre_step(6u, 4u, mu, q54, q44);
    let q74 = legendre_step(7u, 4u, mu, q64, q54);
    let q84 = legendre_step(8u, 4u, mu, q74, q64);
    let q55 = 945.0;
    let q65 = 11.0 * mu * q55;
    let q75 = legendre_step(7u, 5u, mu, q65, q55);
    let q85 = legendre_step(8u, 5u, mu, q75, q65);
    let q66 = 10395.0;
    let q76 = 13.0 * mu * q66;
    let q86 = legendre_step(8u, 6u, mu, q76, q66);
    let q77 = 135135.0;
    let q87 = 15.0 * mu * q77;
    let q88 = 2027025.0;
    let n = BAND_NORMS;
    return array<f32, 45>(
        n[0] * q00,
        n[1] * q10, n[2] * q11 * z1.x,
        n[3] * q20, n[4] * q21 * z1.x, n[5] * q22 * z2.x,
        n[6] * q30, n[7] * q31 * z1.x, n[8] * q32 * z2.x, n[9] * q33 * z3.x,
        n[10] * q40, n[11] * q41 * z1.x, n[12] * q42 * z2.x, n[13] * q43 * z3.x, n[14] * q44 * z4.x,
        n[15] * q50, n[16] * q51 * z1.x, n[17] * q52 * z2.x, n[18] * q53 * z3.x, n[19] * q54 * z4.x, n[20] * q55 * z5.x,
        n[21] * q60, n[22] * q61 * z1.x, n[23] * q62 * z2.x, n[24] * q63 * z3.x, n[25] * q64 * z4.x, n[26] * q65 * z5.x, n[27] * q66 * z6.x,
        n[28] * q70, n[29] * q71 * z1.x, n[30] * q72 * z2.x, n[31] * q73 * z3.x, n[32] * q74 * z4.x, n[33] * q75 * z5.x, n[34] * q76 * z6.x, n[35] * q77 * z7.x,
        n[36] * q80, n[37] * q81 * z1.x, n[38] * q82 * z2.x, n[39] * q83 * z3.x, n[40] * q84 * z4.x, n[41] * q85 * z5.x, n[42] * q86 * z6.x, n[43] * q87 * z7.x, n[44] * q88 * z8.x,
    );
}

// The component towards the sun's azimuth of a direction of zenith cosine mu whose cosine to
// the sun (zenith cosine mu_s) is nu, within the direction's horizontal extent.
fn toward_sun(mu: f32, mu_s: f32, nu: f32) -> f32 {
    let sin_s = sqrt(max(1.0 - mu_s * mu_s, 0.0));
    let sin = sqrt(max(1.0 - mu * mu, 0.0));
    return clamp((nu - mu * mu_s) / max(sin_s, 1e-6), -sin, sin);
}

// The haze phase's Legendre coefficients are the two lobes' g^l mixed (bands::phase_bands):
// weights (1 − w)·k(g), w·k(g2), the phase mode's factors in.
fn haze_lobes(p: AtmosphereParams) -> vec2f {
    let k = phase_mode_factors(p.phase_mode, p.mie_g).y;
    let k2 = phase_mode_factors(p.phase_mode, p.mie_g2).y;
    return vec2f((1.0 - p.mie_g2_share) * k, p.mie_g2_share * k2);
}

// What bands 0 … FIELD_BAND leave out of the second scattering of the haze's aureole, per unit
// of its phase-free M(s): the phase convolved with itself, Σ_ij w_i w_j φHG(g_i g_j), less
// its bands (bands::aureole_remainder, where it is written out).
fn aureole_remainder(p: AtmosphereParams, one_minus_cos: f32) -> f32 {
    let w = haze_lobes(p);
    let g = vec2f(p.mie_g, p.mie_g2);
    var whole = w.x * w.x * phase_henyey_greenstein(one_minus_cos, g.x * g.x);
    if (w.y != 0.0) {
        whole += 2.0 * w.x * w.y * phase_henyey_greenstein(one_minus_cos, g.x * g.y) + w.y * w.y * phase_henyey_greenstein(one_minus_cos, g.y * g.y);
    }
    // Σ (2l + 1)·p̂_l²·P_l(ν), the Legendre polynomials by their recurrence.
    let nu = 1.0 - one_minus_cos;
    var p0 = 0.0;
    var p1 = 1.0;
    var powers = vec2f(1.0);
    var kept = 0.0;
    for (var l = 0u; l <= FIELD_BAND; l++) {
        let haze = dot(w, powers);
        kept += f32(2u * l + 1u) * haze * haze * p1;
        let next = (f32(2u * l + 1u) * nu * p1 - f32(l) * p0) / f32(l + 1u);
        p0 = p1;
        p1 = next;
        powers *= g;
    }
    return whole - kept / (4.0 * PI);
}

// The bilinear lookup of a point in every tile of a bands table: its texels and weights once.
struct BandLookup {
    a: vec2i,
    b: vec2i,
    w: vec2f,
    width: i32,
}

fn band_lookup(p: AtmosphereParams, bands: texture_2d<f32>, uv: vec2f) -> BandLookup {
    let dims = textureDimensions(bands);
    let width = dims.x / band_tiles();
    let size = vec2f(f32(width), f32(dims.y));
    let c = clamp(uv, vec2f(0.0), vec2f(1.0)) * (size - 1.0);
    let i = vec2i(min(floor(c), max(size - 2.0, vec2f(0.0))));
    let hi = vec2i(size) - 1;
    return BandLookup(min(i, hi), min(i + 1, hi), clamp(c - vec2f(i), vec2f(0.0), vec2f(1.0)), i32(width));
}

// Tile k at the lookup's point: 4 texels (tile 0 is the ln of the band-0 coefficient, the
// others are over it).
fn band_tile(bands: texture_2d<f32>, q: BandLookup, k: u32) -> vec3f {
    let x = i32(k) * q.width;
    let t00 = textureLoad(bands, vec2i(x + q.a.x, q.a.y), 0).rgb;
    let t10 = textureLoad(bands, vec2i(x + q.b.x, q.a.y), 0).rgb;
    let t01 = textureLoad(bands, vec2i(x + q.a.x, q.b.y), 0).rgb;
    let t11 = textureLoad(bands, vec2i(x + q.b.x, q.b.y), 0).rgb;
    return mix(mix(t00, t10, q.w.x), mix(t01, t11, q.w.x), q.w.y);
}

// The light scattered towards (mu, x) per unit scattering coefficient, Rayleigh and Mie.
struct Scattered {
    rayleigh: vec3f,
    mie: vec3f,
}

// The field at the lookup's point scattered towards (mu, x): Σ_k p̂_l(k)·c_k·Y_k, the haze's
// bands less `forward` (δ-M), never negative (bands::scattered); c_k come straight from the
// tiles, the march's costliest lookup (4 texels a coefficient: 24 a step at band 2, 112 at 6, 180 at 8).
// `c0`: the band-0 coefficient there (band_c0), which the other tiles are over.
fn band_scattered(p: AtmosphereParams, bands: texture_2d<f32>, q: BandLookup, c0: vec3f, mu: f32, x: f32, forward: f32) -> Scattered {
    let y = band_basis(mu, x);
    // Σ_m c_lm·Y_lm per band l, written out (see band_basis), each band only up to FIELD_BAND.
    var s = array<vec3f, MAX_FIELD_BAND + 1u>(vec3f(y[0]), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0));
    if (FIELD_BAND >= 1u) {
        s[1] = y[1] * band_tile(bands, q, 1u) + y[2] * band_tile(bands, q, 2u);
    }
    if (FIELD_BAND >= 2u) {
        s[2] = y[3] * band_tile(bands, q, 3u) + y[4] * band_tile(bands, q, 4u) + y[5] * band_tile(bands, q, 5u);
    }
    if (FIELD_BAND >= 3u) {
        s[3] = y[6] * band_tile(bands, q, 6u) + y[7] * band_tile(bands, q, 7u) + y[8] * band_tile(bands, q, 8u) + y[9] * band_tile(bands, q, 9u);
    }
    if (FIELD_BAND >= 4u) {
        s[4] = y[10] * band_tile(bands, q, 10u) + y[11] * band_tile(bands, q, 11u) + y[12] * band_tile(bands, q, 12u) + y[13] * band_tile(bands, q, 13u) + y[14] * band_tile(bands, q, 14u);
    }
    if (FIELD_BAND >= 5u) {
        s[5] = y[15] * band_tile(bands, q, 15u) + y[16] * band_tile(bands, q, 16u) + y[17] * band_tile(bands, q, 17u) + y[18] * band_tile(bands, q, 18u) + y[19] * band_tile(bands, q, 19u) + y[20] * band_tile(bands, q, 20u);
    }
    if (FIELD_BAND >= 6u) {
        s[6] = y[21] * band_tile(bands, q, 21u) + y[22] * band_tile(bands, q, 22u) + y[23] * band_tile(bands, q, 23u) + y[24] * band_tile(bands, q, 24u) + y[25] * band_tile(bands, q, 25u) + y[26] * band_tile(bands, q, 26u) + y[27] * band_tile(bands, q, 27u);
    }
    if (FIELD_BAND >= 7u) {
        s[7] = y[28] * band_tile(bands, q, 28u) + y[29] * band_tile(bands, q, 29u) + y[30] * band_tile(bands, q, 30u) + y[31] * band_tile(bands, q, 31u) + y[32] * band_tile(bands, q, 32u) + y[33] * band_tile(bands, q, 33u) + y[34] * band_tile(bands, q, 34u) + y[35] * band_tile(bands, q, 35u);
    }
    if (FIELD_BAND >= 8u) {
        s[8] = y[36] * band_tile(bands, q, 36u) + y[37] * band_tile(bands, q, 37u) + y[38] * band_tile(bands, q, 38u) + y[39] * band_tile(bands, q, 39u) + y[40] * band_tile(bands, q, 40u) + y[41] * band_tile(bands, q, 41u) + y[42] * band_tile(bands, q, 42u) + y[43] * band_tile(bands, q, 43u) + y[44] * band_tile(bands, q, 44u);
    }
    // The phases' bands: Rayleigh's 1 and 1/10 at bands 0 and 2; the haze's lobes' g^l mixed,
    // less the δ-M forward peak.
    let kr = phase_mode_factors(p.phase_mode, p.mie_g).x;
    let lobes = haze_lobes(p);
    let g = vec2f(p.mie_g, p.mie_g2);
    var powers = vec2f(1.0);
    var mie = vec3f(0.0);
    for (var l = 0u; l <= MAX_FIELD_BAND; l++) {
        mie += (dot(lobes, powers) - forward) * s[l];
        powers *= g;
    }
    return Scattered(max(kr * (s[0] + 0.1 * s[2]) * c0, vec3f(0.0)), max(mie * c0, vec3f(0.0)));
}

// The band-0 coefficient at the lookup's point (tile 0 holds its ln).
fn band_c0(bands: texture_2d<f32>, q: BandLookup) -> vec3f {
    return exp(band_tile(bands, q, 0u));
}

// The aureole's M(s) at the lookup's point (the last tile, over c0).
fn band_aureole(bands: texture_2d<f32>, q: BandLookup, c0: vec3f) -> vec3f {
    return band_tile(bands, q, band_count()) * c0;
}

// The irradiance on a horizontal surface facing up of the field at the lookup's point:
// Σ_l Â_l c_l0 Y_l0(zenith) (irradiance_up in bands.rs).
fn band_irradiance_up(p: AtmosphereParams, bands: texture_2d<f32>, q: BandLookup) -> vec3f {
    var out = vec3f(ZONAL_IRRADIANCE[0]);
    for (var l = 1u; l <= FIELD_BAND; l++) {
        out += ZONAL_IRRADIANCE[l] * band_tile(bands, q, l * (l + 1u) / 2u);
    }
    return out * band_c0(bands, q);
}
