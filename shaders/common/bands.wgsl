// The light arriving at a point as spherical harmonics of bands 0–2, even about the sun's
// vertical plane, through which multiple scattering takes the real phases. Mirror of
// src/model/bands.rs, where the method is written out.
//
// Local frame: z up, x towards the sun's azimuth.

const BAND_COEFFICIENTS: u32 = 6u;
// Tiles of a bands table: the coefficients and the aureole's phase-free M(s) (bands::TILES).
const BAND_TILES: u32 = 7u;

// The six orthonormal real spherical harmonics at a direction of zenith cosine mu and component
// x towards the sun's azimuth: bands 0, 1 (z, x), 2 (3z² − 1, xz, x² − y²).
fn band_basis(mu: f32, x: f32) -> array<f32, 6> {
    let y2 = max(1.0 - mu * mu - x * x, 0.0);
    return array<f32, 6>(
        0.28209479,
        0.48860251 * mu,
        0.48860251 * x,
        0.31539157 * (3.0 * mu * mu - 1.0),
        1.0925484 * x * mu,
        0.54627422 * (x * x - y2),
    );
}

// The component towards the sun's azimuth of a direction of zenith cosine mu whose cosine to
// the sun (zenith cosine mu_s) is nu, within the direction's horizontal extent.
fn toward_sun(mu: f32, mu_s: f32, nu: f32) -> f32 {
    let sin_s = sqrt(max(1.0 - mu_s * mu_s, 0.0));
    let sin = sqrt(max(1.0 - mu * mu, 0.0));
    return clamp((nu - mu * mu_s) / max(sin_s, 1e-6), -sin, sin);
}

// The band of each coefficient.
fn coefficient_band(k: u32) -> u32 {
    return select(select(2u, 1u, k < 3u), 0u, k == 0u);
}

// The phases' Legendre coefficients of bands 0–2 (Rayleigh in .xyz of the first, Mie of the
// second), the phase mode's factors in.
fn phase_bands(p: AtmosphereParams) -> array<vec3f, 2> {
    let k = phase_mode_factors(p.phase_mode, p.mie_g);
    let k2 = phase_mode_factors(p.phase_mode, p.mie_g2).y;
    let g = p.mie_g;
    let g2 = p.mie_g2;
    let w = p.mie_g2_share;
    // A Henyey–Greenstein lobe's coefficients are g^l; the two lobes mix linearly.
    let mie = (1.0 - w) * k.y * vec3f(1.0, g, g * g) + w * k2 * vec3f(1.0, g2, g2 * g2);
    return array<vec3f, 2>(vec3f(k.x, 0.0, 0.1 * k.x), mie);
}

// What bands 0–2 leave out of the second scattering of the haze's aureole, per unit of its
// phase-free M(s): the phase convolved with itself, Σ_ij w_i w_j φHG(g_i g_j), less its bands
// 0–2 (bands::aureole_remainder, where it is written out).
// `haze`: the Mie phase's bands 0–2 (phase_bands(p)[1]), which the caller has at hand.
fn aureole_remainder(p: AtmosphereParams, haze: vec3f, one_minus_cos: f32) -> f32 {
    let w = vec2f((1.0 - p.mie_g2_share) * phase_mode_factors(p.phase_mode, p.mie_g).y, p.mie_g2_share * phase_mode_factors(p.phase_mode, p.mie_g2).y);
    let g = vec2f(p.mie_g, p.mie_g2);
    var whole = w.x * w.x * phase_henyey_greenstein(one_minus_cos, g.x * g.x);
    if (w.y != 0.0) {
        whole += 2.0 * w.x * w.y * phase_henyey_greenstein(one_minus_cos, g.x * g.y) + w.y * w.y * phase_henyey_greenstein(one_minus_cos, g.y * g.y);
    }
    let nu = 1.0 - one_minus_cos;
    let kept = (haze.x * haze.x + 3.0 * haze.y * haze.y * nu + 5.0 * haze.z * haze.z * 0.5 * (3.0 * nu * nu - 1.0)) / (4.0 * PI);
    return whole - kept;
}

// The irradiance on a horizontal surface facing up of the light of coefficients c: Σ Â_l c_k
// Y_k(zenith), Â = (π, 2π/3, π/4) the clamped cosine's bands (irradiance_up in bands.rs).
fn band_irradiance_up(c: array<vec3f, 6>) -> vec3f {
    return 0.88622693 * c[0] + 1.0233267 * c[1] + 0.49541591 * c[3];
}

// The light scattered towards (mu, x) per unit scattering coefficient, Rayleigh and Mie.
struct Scattered {
    rayleigh: vec3f,
    mie: vec3f,
}

fn scattered(c: array<vec3f, 6>, mu: f32, x: f32, phases: array<vec3f, 2>) -> Scattered {
    let y = band_basis(mu, x);
    var out = Scattered(vec3f(0.0), vec3f(0.0));
    for (var k = 0u; k < BAND_COEFFICIENTS; k++) {
        let l = coefficient_band(k);
        out.rayleigh += phases[0][l] * y[k] * c[k];
        out.mie += phases[1][l] * y[k] * c[k];
    }
    return Scattered(max(out.rayleigh, vec3f(0.0)), max(out.mie, vec3f(0.0)));
}
