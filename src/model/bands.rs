//! The light arriving at a point of the atmosphere as spherical harmonics, so that the multiple
//! scattering it sends into a view ray can take the real phases (mirror of
//! `shaders/common/bands.wgsl`).
//!
//! Hillaire's `Ψ` scatters the light of every direction isotropically: `J = σs·Ψ` whatever the
//! direction. In a spherically symmetric atmosphere lit by a distant sun, the light arriving at a
//! point depends only on its altitude, the sun's zenith there and the direction (its zenith
//! cosine and its azimuth from the sun's), and it is even about the sun's vertical plane. Its
//! projection onto the real spherical harmonics of bands 0 … L that are even in that plane
//! (`(L + 1)(L + 2)/2` functions) is enough for Rayleigh scattering *exactly* from `L = 2`: by
//! the Funk–Hecke theorem `∫ p(ω·ω') L(ω') dω' = Σ_l p̂_l L_l(ω)`, with `L_l` band `l` of `L` and
//! `p̂_l` the phase's Legendre coefficients, and Rayleigh's phase has only `p̂_0 = 1` and
//! `p̂_2 = 1/10`. Henyey–Greenstein's are `g^l` for every `l`; bands 0–2 keep its broad part,
//! enough for clear air, and a haze's sharper peak needs band 8 (the lost bands carry the
//! double forward scattering of the aureole).
//!
//! Local frame of a point: `z` up, `x` towards the sun's azimuth; a direction with zenith cosine
//! `μ` has `x = (ν − μ·μs)/sin θs` (ν its cosine to the sun), and `x² − y² = 2x² − (1 − μ²)`.

use super::phase::SecondLobe;
use super::Rgb;
use crate::atmosphere::PhaseMode;

/// The highest band a light field holds: 8, the size of the shaders' arrays
/// (`shaders/common/bands.wgsl`, held to it by `tests/shader_validation.rs`). A field is cut at
/// its own band, [`PhysicalSettings::field_band`](super::physical::PhysicalSettings::field_band):
/// 2 for clear air, where the aureole is broad enough for bands 0–2 (0.3–0.6 % against the
/// path-traced reference by day), up to 8 for haze, whose sharp forward peak the low bands
/// spread over the sky, and whose band 6 still rings 4–7 % about a low sun's vertical
/// (docs/measurements.md, "What the haze needs").
pub const MAX_BAND: usize = 8;
/// Coefficients per channel of a field of [`MAX_BAND`]: the arrays' length.
pub const MAX_COEFFICIENTS: usize = coefficients(MAX_BAND);
/// The band of each coefficient: band-major, `k = l(l+1)/2 + m`, so a field cut at band `L`
/// holds the first [`coefficients`]`(L)`.
pub const BAND: [usize; MAX_COEFFICIENTS] = band_of_each();

/// Coefficients per channel of a field cut at `band`: band `l` has `l + 1` (its even azimuthal
/// orders `m = 0 … l`).
#[must_use]
pub const fn coefficients(band: usize) -> usize {
    (band + 1) * (band + 2) / 2
}

/// Tiles of a bands table of a field cut at `band`: its coefficients, and the haze's single
/// scattering arriving from the sun's own direction, phase-free, `M(s)`: the aureole whose
/// second scattering [`aureole_remainder`] completes.
#[must_use]
pub const fn tiles(band: usize) -> usize {
    coefficients(band) + 1
}

/// A field's coefficients per channel; those past its band are 0.
pub type Coefficients = [Rgb; MAX_COEFFICIENTS];

const fn band_of_each() -> [usize; MAX_COEFFICIENTS] {
    let mut out = [0; MAX_COEFFICIENTS];
    let (mut l, mut k) = (0, 0);
    while l <= MAX_BAND {
        let mut m = 0;
        while m <= l {
            out[k] = l;
            k += 1;
            m += 1;
        }
        l += 1;
    }
    out
}

/// `K_lm` of [`basis`], band-major: `√((2l + 1)/(4π)·(l − m)!/(l + m)!)`, times `√2` for
/// `m > 0`, once (the shaders walk them by their ratio from `l − 1`: `band_walk`).
fn norms() -> &'static [f64; MAX_COEFFICIENTS] {
    static NORMS: std::sync::LazyLock<[f64; MAX_COEFFICIENTS]> = std::sync::LazyLock::new(|| {
        std::array::from_fn(|k| {
            let (l, m) = (BAND[k], k - BAND[k] * (BAND[k] + 1) / 2);
            let ratio: f64 = ((l - m + 1)..=(l + m)).map(|i| 1.0 / i as f64).product();
            let norm = ((2 * l + 1) as f64 / (4.0 * std::f64::consts::PI) * ratio).sqrt();
            if m == 0 {
                norm
            } else {
                std::f64::consts::SQRT_2 * norm
            }
        })
    });
    &NORMS
}

/// The orthonormal real spherical harmonics even about the sun's plane at a direction with
/// local zenith cosine `mu` and component `x` towards the sun's azimuth:
/// `K_lm·Q_lm(μ)·Re((x + iy)^m)` for `l ≤ band` (0 past it), `Q_lm = P_lm/sin^m θ` the associated Legendre function's
/// polynomial part (no Condon–Shortley sign) and `Re((x + iy)^m) = sin^m θ·cos mφ`.
#[must_use]
pub fn basis(mu: f64, x: f64, band: usize) -> [f64; MAX_COEFFICIENTS] {
    let y = (1.0 - mu * mu - x * x).max(0.0).sqrt();
    let norms = norms();
    let mut out = [0.0; MAX_COEFFICIENTS];
    // Re and Im of (x + iy)^m, and (2m − 1)!!.
    let (mut re, mut im, mut double_factorial) = (1.0, 0.0, 1.0);
    for m in 0..=band {
        let (mut q0, mut q1) = (0.0, double_factorial);
        for l in m..=band {
            if l > m {
                let q2 = ((2 * l - 1) as f64 * mu * q1 - (l + m - 1) as f64 * q0) / (l - m) as f64;
                (q0, q1) = (q1, q2);
            }
            let k = l * (l + 1) / 2 + m;
            out[k] = norms[k] * q1 * re;
        }
        (re, im) = (re * x - im * y, re * y + im * x);
        double_factorial *= (2 * m + 1) as f64;
    }
    out
}

/// The component towards the sun's azimuth of a direction with zenith cosine `mu` whose cosine
/// to the sun (at zenith cosine `mu_s`) is `nu`, kept within the direction's own horizontal
/// extent (the sun at the zenith gives 0: the light is then the same at every azimuth).
#[must_use]
pub fn toward_sun(mu: f64, mu_s: f64, nu: f64) -> f64 {
    let sin_s = (1.0 - mu_s * mu_s).max(0.0).sqrt();
    let sin = (1.0 - mu * mu).max(0.0).sqrt();
    ((nu - mu * mu_s) / sin_s.max(1e-6)).clamp(-sin, sin)
}

/// The phases' Legendre coefficients `p̂_l` for bands 0 … [`MAX_BAND`]: `(Rayleigh, the haze's)`, the
/// phase mode's constant factors in. A Henyey–Greenstein lobe's are `g^l`; the haze's two
/// lobes ([`phase_mie`](super::phase::phase_mie)) mix linearly.
#[must_use]
pub fn phase_bands(g: f64, second: SecondLobe, mode: PhaseMode) -> (Moments, Moments) {
    let (kr, _) = super::phase::phase_mode_factors(mode, g);
    let rayleigh = std::array::from_fn(|l| [kr, 0.0, 0.1 * kr].get(l).copied().unwrap_or(0.0));
    let haze = std::array::from_fn(|l| haze_moment(l as i32, g, second, mode));
    (rayleigh, haze)
}

/// A phase's Legendre coefficients of bands 0 … [`MAX_BAND`].
pub type Moments = [f64; MAX_BAND + 1];

/// The haze phase's Legendre coefficient of band `l`, the phase mode's factors in.
fn haze_moment(l: i32, g: f64, second: SecondLobe, mode: PhaseMode) -> f64 {
    let (_, km) = super::phase::phase_mode_factors(mode, g);
    let (_, km2) = super::phase::phase_mode_factors(mode, second.g);
    let w = second.share;
    (1.0 - w) * km * g.powi(l) + w * km2 * second.g.powi(l)
}

/// What bands 0 … `band` leave out of the second scattering of the haze's aureole, per unit of
/// its phase-free light `M(s)`: the light field holds the aureole `M(s)·φM(ω'·s)` as
/// `M(s)·p̂_l` in each band, which scatters into `M(s)·Σ_{l≤band} (2l+1)/(4π)·p̂_l²·P_l(ν)`, while the whole
/// is `M(s)·Φ2(ν)`, `Φ2` the phase convolved with itself. A Henyey–Greenstein lobe's
/// coefficients are `g^l`, so two lobes convolve into the lobe of `g_i·g_j` and
/// `Φ2 = Σ_ij w_i·w_j·φHG(g_i·g_j)` exactly (the phase mode's factors in). Cut at band 2,
/// the sharp aureole scattered again spreads over the sphere: at `g = 0.76`, 5.5× too much
/// of it back towards the sun's opposite horizon and 2.6× too little at 90°.
#[must_use]
pub fn aureole_remainder(
    one_minus_cos: f64,
    g: f64,
    second: SecondLobe,
    mode: PhaseMode,
    band: usize,
) -> f64 {
    let (_, k1) = super::phase::phase_mode_factors(mode, g);
    let (_, k2) = super::phase::phase_mode_factors(mode, second.g);
    let w = second.share;
    let lobes = [((1.0 - w) * k1, g), (w * k2, second.g)];
    let mut whole = 0.0;
    for (wi, gi) in lobes {
        for (wj, gj) in lobes {
            if wi * wj != 0.0 {
                whole += wi * wj * super::phase::phase_henyey_greenstein(one_minus_cos, gi * gj);
            }
        }
    }
    let kept: f64 = (0..=band as i32)
        .zip(legendre(1.0 - one_minus_cos))
        .map(|(l, p_l)| {
            let p = haze_moment(l, g, second, mode);
            f64::from(2 * l + 1) / (4.0 * std::f64::consts::PI) * p * p * p_l
        })
        .sum();
    whole - kept
}

/// The Legendre polynomials `P_0(x), P_1(x), …` by their three-term recurrence.
fn legendre(x: f64) -> impl Iterator<Item = f64> {
    let mut l = 0.0;
    std::iter::successors(Some((0.0, 1.0)), move |&(p0, p1)| {
        l += 1.0;
        Some((p1, ((2.0 * l - 1.0) * x * p1 - (l - 1.0) * p0) / l))
    })
    .map(|(_, p)| p)
}

/// The δ-M forward peak of the haze's phase (Wiscombe 1977) for a field cut at `band`: its
/// coefficient `f` of band `band + 1`, the share of its scattering that the field cannot
/// carry and that goes on in the direction it came from. The light field's band passes scatter
/// with `f·δ + Σ_{l≤band} (p̂_l − f)·P_l`: bands `p̂_l − f` and, for the δ, a haze extinction
/// of `σext − f·σs` along the rays that gather the field. Cut without it (`f = 0`), the phase
/// keeps its energy but spreads its forward peak over the sphere, and a hazy sky's light
/// scattered twice and more comes out too broad.
#[must_use]
pub fn forward_peak(g: f64, second: SecondLobe, mode: PhaseMode, band: usize) -> f64 {
    haze_moment(band as i32 + 1, g, second, mode)
}

/// The irradiance on a horizontal surface facing up of the light whose coefficients are `c`:
/// `∫ L(ω)·max(μ, 0) dω = Σ_l Â_l·c_l0·Y_l0(zenith)`, with `Â_l` the clamped cosine's own band
/// coefficients (Ramamoorthi & Hanrahan 2001: π, 2π/3, π/4, then 0 for odd `l` and
/// `2π·(−1)^(l/2 − 1)/((l + 2)(l − 1))·l!/(2^l·((l/2)!)²)` for even). Only the zonal
/// coefficients (`m = 0`) are not zero at the zenith. The bands past band 2 weigh little here:
/// `Â_3 = 0`, `|Â_4| = π/24`.
#[must_use]
pub fn irradiance_up(c: &Coefficients) -> Rgb {
    let zonal = zonal_irradiance();
    std::array::from_fn(|ch| {
        (0..=MAX_BAND)
            .map(|l| zonal[l] * c[l * (l + 1) / 2][ch])
            .sum()
    })
}

/// `Â_l·Y_l0(zenith)` of [`irradiance_up`], bands 0 … [`MAX_BAND`] (the shaders'
/// `ZONAL_IRRADIANCE`).
#[must_use]
pub fn zonal_irradiance() -> [f64; MAX_BAND + 1] {
    use std::f64::consts::PI;
    let clamped = |l: usize| -> f64 {
        match l {
            0 => PI,
            1 => 2.0 * PI / 3.0,
            _ if l % 2 == 1 => 0.0,
            _ => {
                let half: f64 = (1..=l / 2).map(|i| i as f64).product();
                let whole: f64 = (1..=l).map(|i| i as f64).product();
                let sign = if (l / 2) % 2 == 1 { 1.0 } else { -1.0 };
                2.0 * PI * sign / ((l + 2) as f64 * (l - 1) as f64) * whole
                    / (2f64.powi(l as i32) * half * half)
            }
        }
    };
    std::array::from_fn(|l| clamped(l) * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt())
}

/// The light scattered towards direction `(mu, x)` per unit scattering coefficient, Rayleigh and
/// Mie, from the coefficients of a field cut at `band`: `Σ_k p̂_{l(k)}·c_k·Y_k`, never negative
/// (a truncated series of a positive field can dip below zero).
#[must_use]
pub fn scattered(
    c: &Coefficients,
    mu: f64,
    x: f64,
    phases: &(Moments, Moments),
    band: usize,
) -> (Rgb, Rgb) {
    let y = basis(mu, x, band);
    let (mut rayleigh, mut mie) = ([0.0; 3], [0.0; 3]);
    for (k, c) in c.iter().take(coefficients(band)).enumerate() {
        let (pr, pm) = (phases.0[BAND[k]] * y[k], phases.1[BAND[k]] * y[k]);
        for ch in 0..3 {
            rayleigh[ch] += pr * c[ch];
            mie[ch] += pm * c[ch];
        }
    }
    (rayleigh.map(|v| v.max(0.0)), mie.map(|v| v.max(0.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::phase::{phase_mie, phase_rayleigh};
    use crate::model::quadrature::MultipleRule;
    use std::f64::consts::PI;

    /// The sphere integral of `f(mu, x)` (even about the sun's plane) by the tier's rule of `n`.
    fn integrate(n: u32, f: impl Fn(f64, f64) -> f64) -> f64 {
        let rule = MultipleRule::new(n);
        let d_phi = 2.0 * PI / f64::from(rule.azimuths);
        let mut sum = 0.0;
        for (mu, d_mu) in rule.zenith_nodes(-0.1) {
            let sin = (1.0 - mu * mu).max(0.0).sqrt();
            for j in 0..rule.azimuths {
                let phi = PI * (f64::from(j) + 0.5) / f64::from(rule.azimuths);
                sum += f(mu, sin * phi.cos()) * d_mu * d_phi;
            }
        }
        sum
    }

    #[test]
    fn the_forward_peak_is_the_phases_first_coefficient_past_the_field() {
        // p̂_L = 2π ∫ φ(μ) P_L(μ) dμ (L = band + 1) by a midpoint sum of 200 000 steps (the peak
        // of g = 0.76 is 0.1 wide in μ: the sum's error is far under the bound).
        let (g, second) = (
            0.76,
            SecondLobe {
                g: -0.2,
                share: 0.3,
            },
        );
        let n = 200_000;
        for band in 0..=MAX_BAND {
            let want: f64 = (0..n)
                .map(|i| {
                    let mu = -1.0 + 2.0 * (f64::from(i) + 0.5) / f64::from(n);
                    let p_l = legendre(mu).nth(band + 1).unwrap_or(0.0);
                    let phase = phase_mie(1.0 - mu, g, second, PhaseMode::Normalized);
                    2.0 * PI * phase * p_l * 2.0 / f64::from(n)
                })
                .sum();
            let got = forward_peak(g, second, PhaseMode::Normalized, band);
            assert!((got - want).abs() < 1e-6, "band {band}: {got} {want}");
        }
    }

    #[test]
    fn the_aureole_remainder_is_the_self_convolutions_bands_past_the_field() {
        // Φ2's Legendre series past the field's band, `Σ_{l>band} (2l+1)/(4π)·p̂_l²·P_l(ν)` by the
        // recurrence to band 400 (the terms fall as (g·g)^l: 0.76² → under 1e-90), against the
        // closed form of lobes of g_i·g_j.
        for (g, second) in [
            (0.76, SecondLobe::default()),
            (0.95, SecondLobe { g: 0.6, share: 0.6 }),
            (
                0.7,
                SecondLobe {
                    g: -0.3,
                    share: 0.2,
                },
            ),
        ] {
            for (band, nu) in [2, 6]
                .into_iter()
                .flat_map(|band| [1.0, 0.99, 0.9, 0.3, 0.0, -0.5, -1.0].map(|nu| (band, nu)))
            {
                let want: f64 = (0..400)
                    .zip(legendre(nu))
                    .skip(band + 1)
                    .map(|(l, p_l)| {
                        let c = haze_moment(l, g, second, PhaseMode::Normalized);
                        f64::from(2 * l + 1) / (4.0 * PI) * c * c * p_l
                    })
                    .sum();
                let got = aureole_remainder(1.0 - nu, g, second, PhaseMode::Normalized, band);
                assert!(
                    (got - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "g {g} {second:?} band {band} ν {nu}: {got} {want}"
                );
            }
        }
    }

    #[test]
    fn the_basis_is_orthonormal() {
        // Products of two band-8 harmonics: polynomials of degree 16 (33 in the sky side's
        // u, μ = μh + (1 − μh)·u²), which the rule of 24 integrates exactly (its 24 sky nodes to
        // degree 47, its 12 ground nodes to 23, its 24 azimuths to order 47).
        for a in 0..MAX_COEFFICIENTS {
            for b in 0..MAX_COEFFICIENTS {
                let y = |mu, x| basis(mu, x, MAX_BAND);
                let dot = integrate(24, |mu, x| y(mu, x)[a] * y(mu, x)[b]);
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < 1e-12, "{a} {b}: {dot}");
            }
        }
    }

    #[test]
    fn the_irradiance_of_a_band_limited_field_is_its_cosine_integral() {
        // A field of bands 0–4 projected and turned into irradiance, against the upper
        // hemisphere's integral of field × μ by the rule of 48 (the horizon at μ = 0 a node
        // boundary: exact for polynomials up to its degree on each side).
        let field = |mu: f64, x: f64| {
            let p4 = (35.0 * mu.powi(4) - 30.0 * mu * mu + 3.0) / 8.0;
            1.0 + 0.7 * mu + 0.3 * x + 0.5 * (1.0 - mu * mu) + 0.2 * x * mu + 0.4 * p4
        };
        let c: Coefficients = std::array::from_fn(|k| {
            [integrate(16, |mu, x| field(mu, x) * basis(mu, x, MAX_BAND)[k]); 3]
        });
        let rule = MultipleRule::new(48);
        let d_phi = 2.0 * PI / f64::from(rule.azimuths);
        let mut direct = 0.0;
        for (mu, d_mu) in rule.zenith_nodes(0.0) {
            let sin = (1.0 - mu * mu).max(0.0).sqrt();
            for j in 0..rule.azimuths {
                let phi = PI * (f64::from(j) + 0.5) / f64::from(rule.azimuths);
                direct += field(mu, sin * phi.cos()) * mu.max(0.0) * d_mu * d_phi;
            }
        }
        let got = irradiance_up(&c)[0];
        assert!((got - direct).abs() < 1e-9 * direct, "{got} {direct}");
        // A uniform unit field gives π.
        let uniform: Coefficients =
            std::array::from_fn(|k| [if k == 0 { (4.0 * PI).sqrt() } else { 0.0 }; 3]);
        assert!((irradiance_up(&uniform)[0] - PI).abs() < 1e-12);
    }

    #[test]
    fn rayleigh_scattering_of_a_band_limited_field_is_exact() {
        // A field of bands 0–2 (a bright horizon, a brighter sun side) scattered by Rayleigh's
        // phase: the sum over its coefficients against the sphere integral of phase × field.
        let field = |mu: f64, x: f64| 1.0 + 0.3 * x + 0.5 * (1.0 - mu * mu) + 0.2 * x * mu;
        let c: Coefficients = std::array::from_fn(|k| {
            [integrate(16, |mu, x| field(mu, x) * basis(mu, x, MAX_BAND)[k]); 3]
        });
        // The haze's phase with a backward lobe: a band-limited field's scattering is exact for
        // any phase (Funk–Hecke), so the two lobes' mixed coefficients are checked the same way
        // (a broad phase: the 48-point rule resolves it; a sharp one would need more).
        let (g, second) = (
            0.4,
            SecondLobe {
                g: -0.3,
                share: 0.25,
            },
        );
        let phases = phase_bands(g, second, PhaseMode::Normalized);
        for (mu, x) in [(0.9f64, 0.3f64), (0.1, -0.8), (-0.5, 0.0), (0.0, 1.0)] {
            let y = (1.0 - mu * mu - x * x).max(0.0).sqrt();
            let (rayleigh, mie) = scattered(&c, mu, x, &phases, MAX_BAND);
            let direct = |phase: &dyn Fn(f64) -> f64| {
                integrate(48, |m, xx| {
                    // cos between (mu, x, y) and (m, xx, ±yy), both signs of the other's y.
                    let yy = (1.0 - m * m - xx * xx).max(0.0).sqrt();
                    let omc = |s: f64| 1.0 - (mu * m + x * xx + s * y * yy);
                    0.5 * (phase(omc(1.0)) + phase(omc(-1.0))) * field(m, xx)
                })
            };
            let want = direct(&phase_rayleigh);
            assert!(
                (rayleigh[0] - want).abs() < 1e-9 * want,
                "{mu} {x}: {} {want}",
                rayleigh[0]
            );
            let want = direct(&|omc| phase_mie(omc, g, second, PhaseMode::Normalized));
            assert!(
                (mie[0] - want).abs() < 1e-6 * want,
                "{mu} {x}: {} {want}",
                mie[0]
            );
        }
    }
}
