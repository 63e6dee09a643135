//! Phase functions (mirror of `shaders/common/phase.wgsl`).
//!
//! Both take `1 − cos γ`, γ the angle between the view and the sun: the GPU computes it from the
//! chord `|v − s|²/2`, which keeps the Henyey–Greenstein peak exact in f32 where `1 − cos γ`
//! would cancel.

use std::f64::consts::PI;

use crate::atmosphere::{Atmosphere, PhaseMode};

/// Rayleigh phase function, normalised over the sphere: `3/(16π)(1 + cos²γ)`.
#[must_use]
pub fn phase_rayleigh(one_minus_cos: f64) -> f64 {
    let c = 1.0 - one_minus_cos;
    3.0 / (16.0 * PI) * (1.0 + c * c)
}

/// Henyey–Greenstein phase function, normalised: `(1−g²) / (4π (1+g²−2g cosγ)^{3/2})`, with
/// `1 + g² − 2g cosγ = (1 − g)² + 2g(1 − cosγ)`.
#[must_use]
pub fn phase_henyey_greenstein(one_minus_cos: f64, g: f64) -> f64 {
    let denom = ((1.0 - g) * (1.0 - g) + 2.0 * g * one_minus_cos).max(1e-12);
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// The haze's second Henyey–Greenstein lobe ([`Atmosphere::mie_g2`]): its asymmetry and the
/// share of the haze's scattering it takes (0: one lobe, the phase of `mie_g` alone).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SecondLobe {
    /// Its asymmetry g.
    pub g: f64,
    /// Its share of the haze's scattering, 0 to 1.
    pub share: f64,
}

impl SecondLobe {
    /// The atmosphere's second lobe.
    #[must_use]
    pub fn of(atm: &Atmosphere) -> Self {
        Self {
            g: atm.mie_g2,
            share: atm.mie_g2_share,
        }
    }
}

/// The haze's phase function, a two-term Henyey–Greenstein mixture
/// `(1 − w)·φHG(g) + w·φHG(g₂)` (`w`, `g₂`: `second`), each lobe with the phase mode's factor
/// ([`phase_mode_factors`]); with `w = 0` exactly the one lobe of `g`.
#[must_use]
pub fn phase_mie(one_minus_cos: f64, g: f64, second: SecondLobe, mode: PhaseMode) -> f64 {
    let lobe = |g: f64| phase_mode_factors(mode, g).1 * phase_henyey_greenstein(one_minus_cos, g);
    (1.0 - second.share) * lobe(g) + second.share * lobe(second.g)
}

/// The factor by which the paper's printed constants differ from the normalised functions:
/// `(rayleigh, mie)` = `(16, (1−g)/(1+g))` for [`PhaseMode::Paper`], `(1, 1)` otherwise.
///
/// The paper (eq. 6) prints `3/π` where the normalised value is `3/(16π)`, and (eq. 7) `(1−g)²`
/// where it is `1−g²`.
#[must_use]
pub fn phase_mode_factors(mode: PhaseMode, g: f64) -> (f64, f64) {
    match mode {
        PhaseMode::Normalized => (1.0, 1.0),
        PhaseMode::Paper => (16.0, (1.0 - g) / (1.0 + g)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ f(cosγ) dω over the sphere = 2π ∫_{-1}^{1} f(x) dx, by composite Simpson on a grid that
    /// is refined towards x = 1, where the HG peak is (substitution x = 1 − 2t², t ∈ [0, 1]).
    fn sphere_integral(f: impl Fn(f64) -> f64) -> f64 {
        let n = 200_000; // even
        let h = 1.0 / n as f64;
        let g = |t: f64| f(1.0 - 2.0 * t * t) * 4.0 * t; // dx = 4t dt
        let mut sum = g(0.0) + g(1.0);
        for i in 1..n {
            sum += g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        2.0 * PI * sum * h / 3.0
    }

    #[test]
    fn phase_functions_integrate_to_one() {
        // Simpson with 2e5 panels on a smooth integrand: error far below 1e-9; the HG peak at
        // g = 0.99 is 1.6e4 sr⁻¹ wide 0.01 rad, resolved by the t-substitution.
        approx::assert_relative_eq!(
            sphere_integral(|x| phase_rayleigh(1.0 - x)),
            1.0,
            max_relative = 1e-9
        );
        for g in [-0.9, -0.3, 0.0, 0.5, 0.8, 0.99] {
            let total = sphere_integral(|x| phase_henyey_greenstein(1.0 - x, g));
            approx::assert_relative_eq!(total, 1.0, max_relative = 1e-6);
        }
    }

    #[test]
    fn two_lobes_mix_and_integrate_to_one() {
        // A sharp forward lobe with a backward one: the mixture's integral is 1, its mean
        // cosine the weighted lobes' (HG's mean cosine is g), and a share of 0 is the first
        // lobe bit for bit.
        let second = SecondLobe {
            g: -0.3,
            share: 0.2,
        };
        let total = sphere_integral(|x| phase_mie(1.0 - x, 0.9, second, PhaseMode::Normalized));
        approx::assert_relative_eq!(total, 1.0, max_relative = 1e-6);
        let mean_cos =
            sphere_integral(|x| x * phase_mie(1.0 - x, 0.9, second, PhaseMode::Normalized));
        approx::assert_relative_eq!(mean_cos, 0.8 * 0.9 - 0.2 * 0.3, max_relative = 1e-5);
        let one = SecondLobe {
            g: -0.3,
            share: 0.0,
        };
        for omc in [0.0, 0.01, 1.0, 2.0] {
            assert_eq!(
                phase_mie(omc, 0.8, one, PhaseMode::Normalized),
                phase_henyey_greenstein(omc, 0.8)
            );
        }
    }

    #[test]
    fn paper_switch_differs_by_the_printed_constants() {
        let g = 0.8;
        let (kr, km) = phase_mode_factors(PhaseMode::Paper, g);
        // The paper's 3/π (1 + cos²) integrates to 16, its (1−g)² HG to (1−g)/(1+g) = 1/9.
        let paper_r = sphere_integral(|x| 3.0 / PI * (1.0 + x * x));
        let paper_m = sphere_integral(|x| {
            (1.0 - g) * (1.0 - g) / (4.0 * PI * (1.0 + g * g - 2.0 * g * x).powf(1.5))
        });
        approx::assert_relative_eq!(paper_r, kr, max_relative = 1e-9);
        approx::assert_relative_eq!(paper_m, km, max_relative = 1e-6);
        approx::assert_relative_eq!(km, 1.0 / 9.0, max_relative = 1e-12);
        assert_eq!(phase_mode_factors(PhaseMode::Normalized, g), (1.0, 1.0));
    }
}
