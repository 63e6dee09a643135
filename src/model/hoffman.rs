//! The paper's scattering model (Hoffman–Preetham, eq. 2–8), in f64: the reference every GPU
//! output is checked against. Mirror of `shaders/common/hoffman.wgsl`.
//!
//! Two homogeneous layers over a spherical planet: air (Rayleigh) of thickness HR and haze (Mie)
//! of thickness HM. For a view ray with zenith cosine `mu`:
//! - optical depth `τ(mu) = βR·sR(mu) + (βM + βMa)·sM(mu)`, `s_H` the path inside layer H;
//! - extinction `fEx(mu) = exp(−τ(mu))`;
//! - in-scattering `Lin = Esun·fEx(mu_s)·vis(mu_s) · (βR φR(γ) + βM φHG(γ)) / βEx · (1 − fEx(mu))`
//!   with `βEx = βR + βM + βMa` per channel and `vis` the part of the sun above the horizon.
//!
//! The LUTs hold the phase-free, visibility-free parts `Esun·fEx(mu_s)·βX·(1 − fEx(mu))/βEx`
//! (X = R, M); the renderer multiplies them by the phases and `vis` per pixel.

use super::geometry::{path_in_shell, path_in_shell_to, ray_hits_ground, sun_visibility};
use super::phase::{phase_mie, phase_mode_factors, phase_rayleigh, SecondLobe};
use super::{sun_disk_radiance, Aerial, Rgb, SkyModel, SkySample};
use crate::atmosphere::{Atmosphere, PhaseMode};

/// The model's constants, derived once from an [`Atmosphere`].
#[derive(Clone, Debug, PartialEq)]
pub struct Hoffman {
    /// βR, 1/m.
    pub beta_rayleigh: Rgb,
    /// βM (after turbidity), 1/m.
    pub beta_mie: Rgb,
    /// βM + βMa, 1/m.
    pub beta_mie_extinction: Rgb,
    /// HR, m.
    pub rayleigh_height: f64,
    /// HM, m.
    pub mie_height: f64,
    /// R, m.
    pub planet_radius: f64,
    /// Viewer radius r = R + h, m.
    pub viewer_radius: f64,
    /// Esun, W·m⁻²·nm⁻¹.
    pub sun_irradiance: Rgb,
    /// Sun disk angular radius, rad.
    pub sun_angular_radius: f64,
    /// Henyey–Greenstein g.
    pub g: f64,
    /// The haze's second phase lobe.
    pub second_lobe: SecondLobe,
    /// Phase constants.
    pub phase: PhaseMode,
}

impl Hoffman {
    /// Derives the constants. `atm` should be validated; nothing here panics if it is not.
    #[must_use]
    pub fn new(atm: &Atmosphere) -> Self {
        let beta_mie = atm.mie_scattering_effective();
        let absorption = atm.mie_absorption_effective();
        Self {
            beta_rayleigh: atm.rayleigh_scattering_effective(),
            beta_mie,
            beta_mie_extinction: std::array::from_fn(|c| beta_mie[c] + absorption[c]),
            rayleigh_height: atm.rayleigh_scale_height,
            mie_height: atm.mie_scale_height,
            planet_radius: atm.planet_radius,
            viewer_radius: atm.viewer_radius(),
            sun_irradiance: atm.sun_irradiance,
            sun_angular_radius: atm.sun_angular_radius,
            g: atm.mie_g,
            second_lobe: SecondLobe::of(atm),
            phase: atm.phase,
        }
    }

    /// Whether a view ray with zenith cosine `mu` hits the ground.
    #[must_use]
    pub fn hits_ground(&self, mu: f64) -> bool {
        ray_hits_ground(self.viewer_radius, mu, self.planet_radius)
    }

    /// Path lengths `(sR, sM)` through the two layers, m; `hits_ground` as in [`path_in_shell`].
    #[must_use]
    pub fn layer_paths(&self, mu: f64, hits_ground: bool) -> (f64, f64) {
        let (r, pr) = (self.viewer_radius, self.planet_radius);
        (
            path_in_shell(r, mu, pr, pr + self.rayleigh_height, hits_ground),
            path_in_shell(r, mu, pr, pr + self.mie_height, hits_ground),
        )
    }

    /// Optical depth τ along a ray.
    #[must_use]
    pub fn optical_depth(&self, mu: f64, hits_ground: bool) -> Rgb {
        let (sr, sm) = self.layer_paths(mu, hits_ground);
        std::array::from_fn(|c| self.beta_rayleigh[c] * sr + self.beta_mie_extinction[c] * sm)
    }

    /// `fEx` along a view ray that does or does not stop at the ground.
    #[must_use]
    pub fn extinction_view(&self, mu: f64, hits_ground: bool) -> Rgb {
        self.optical_depth(mu, hits_ground).map(|t| (-t).exp())
    }

    /// `fEx` towards the sun (the planet ignored; see [`Self::sun_visibility`]).
    #[must_use]
    pub fn extinction_sun(&self, mu_sun: f64) -> Rgb {
        self.optical_depth(mu_sun, false).map(|t| (-t).exp())
    }

    /// Fraction of the sun disk above the horizon.
    #[must_use]
    pub fn sun_visibility(&self, mu_sun: f64) -> f64 {
        sun_visibility(
            self.viewer_radius,
            mu_sun,
            self.planet_radius,
            self.sun_angular_radius,
        )
    }

    /// `(1 − fEx(mu)) / βEx` per channel, m, stable as the coefficients go to 0: written as
    /// `s̄ · (1 − e^(−τ))/τ` with `s̄ = τ/βEx` the extinction-weighted mean path, and
    /// `(1 − e^(−τ))/τ = −expm1(−τ)/τ → 1`.
    #[must_use]
    pub fn inscatter_depth(&self, mu: f64, hits_ground: bool) -> Rgb {
        let (sr, sm) = self.layer_paths(mu, hits_ground);
        self.depth_of_paths(sr, sm)
    }

    /// [`Self::inscatter_depth`] for paths `(sR, sM)` through the two layers.
    fn depth_of_paths(&self, sr: f64, sm: f64) -> Rgb {
        std::array::from_fn(|c| {
            let (br, bm) = (self.beta_rayleigh[c], self.beta_mie_extinction[c]);
            let beta = br + bm;
            let tau = br * sr + bm * sm;
            let mean_path = if beta > 0.0 { tau / beta } else { sr.max(sm) };
            let ratio = if tau > 1e-300 {
                -(-tau).exp_m1() / tau
            } else {
                1.0
            };
            mean_path * ratio
        })
    }

    /// The two LUT values at `(mu, mu_sun)`: the Rayleigh and Mie in-scattering without phase
    /// and without sun visibility, `Esun·fEx(mu_s)·βX·(1 − fEx(mu))/βEx`.
    #[must_use]
    pub fn inscatter_parts(&self, mu: f64, hits_ground: bool, mu_sun: f64) -> (Rgb, Rgb) {
        let sun = self.extinction_sun(mu_sun);
        let depth = self.inscatter_depth(mu, hits_ground);
        let light: Rgb = std::array::from_fn(|c| self.sun_irradiance[c] * sun[c] * depth[c]);
        (
            std::array::from_fn(|c| light[c] * self.beta_rayleigh[c]),
            std::array::from_fn(|c| light[c] * self.beta_mie[c]),
        )
    }

    /// Eq. 1 of the paper over the first `distance` metres of the view ray: `fEx(s)` and
    /// `Lin(s)`, the layers' paths clipped to the segment, the sunlight as on the whole ray
    /// (`Esun·fEx(μs)`, the sun's visibility, the phases at the view's angle to the sun). The
    /// host's objects may lie below the planet's ground (terrain under a viewer at altitude 0):
    /// the path does not stop there, the layers go on below it.
    #[must_use]
    pub fn aerial(&self, view: [f64; 3], sun: [f64; 3], distance: f64) -> Aerial {
        let (r, pr, mu, d) = (self.viewer_radius, self.planet_radius, view[1], distance);
        let sr = path_in_shell_to(r, mu, pr, pr + self.rayleigh_height, false, d);
        let sm = path_in_shell_to(r, mu, pr, pr + self.mie_height, false, d);
        let depth = self.depth_of_paths(sr, sm);
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let (phr, phm) = self.phases(0.5 * chord2);
        let light = self
            .extinction_sun(sun[1])
            .map(|t| t * self.sun_visibility(sun[1]));
        Aerial {
            inscatter: std::array::from_fn(|c| {
                self.sun_irradiance[c]
                    * light[c]
                    * depth[c]
                    * (self.beta_rayleigh[c] * phr + self.beta_mie[c] * phm)
            }),
            transmittance: std::array::from_fn(|c| {
                (-(self.beta_rayleigh[c] * sr + self.beta_mie_extinction[c] * sm)).exp()
            }),
        }
    }

    /// The phases `(φR, φM)` at `1 − cos γ`, with the paper's constants if asked for.
    #[must_use]
    pub fn phases(&self, one_minus_cos: f64) -> (f64, f64) {
        let (kr, _) = phase_mode_factors(self.phase, self.g);
        (
            kr * phase_rayleigh(one_minus_cos),
            phase_mie(one_minus_cos, self.g, self.second_lobe, self.phase),
        )
    }

    /// Radiance of the sun disk (uniform), so that the disk's irradiance is Esun.
    #[must_use]
    pub fn sun_disk_radiance(&self) -> Rgb {
        sun_disk_radiance(self.sun_irradiance, self.sun_angular_radius)
    }

    /// The full model for unit vectors `view` and `sun` in the (east, up, north) frame.
    #[must_use]
    pub fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        let (mu, mu_sun) = (view[1], sun[1]);
        // 1 − cos γ = |v − s|²/2 for unit vectors.
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let (pr, pm) = self.phases(0.5 * chord2);
        let vis = self.sun_visibility(mu_sun);
        let ground = self.hits_ground(mu);
        let (lr, lm) = self.inscatter_parts(mu, ground, mu_sun);
        let extinction = self.extinction_view(mu, ground);
        let inscatter: Rgb = std::array::from_fn(|c| vis * (lr[c] * pr + lm[c] * pm));
        SkySample::with_disk(
            inscatter,
            extinction,
            self.extinction_sun(mu_sun).map(|t| vis * t),
            chord2,
            ground,
            self.sun_irradiance,
            self.sun_angular_radius,
        )
    }
}

impl SkyModel for Hoffman {
    fn aerial(&self, view: [f64; 3], sun: [f64; 3], distance: f64) -> Option<Aerial> {
        Some(Hoffman::aerial(self, view, sun, distance))
    }

    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        Hoffman::sample(self, view, sun)
    }

    fn hits_ground(&self, mu: f64) -> bool {
        Hoffman::hits_ground(self, mu)
    }

    fn sun_irradiance(&self) -> Rgb {
        self.sun_irradiance
    }

    fn sun_angular_radius(&self) -> f64 {
        self.sun_angular_radius
    }

    fn rayleigh_height(&self) -> f64 {
        self.rayleigh_height
    }

    fn set_phase(&mut self, g: f64, phase: PhaseMode) {
        self.g = g;
        self.phase = phase;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zenith_extinction_is_the_vertical_optical_depth() {
        let m = Hoffman::new(&Atmosphere::default());
        let f = m.extinction_view(1.0, false);
        let tau: f64 = 33.1e-6 * 8000.0 + (3.996e-6 + 4.4e-7) * 1200.0;
        approx::assert_relative_eq!(f[2], (-tau).exp(), max_relative = 1e-12);
    }

    #[test]
    fn inscatter_depth_tends_to_the_path_as_coefficients_vanish() {
        let atm = Atmosphere {
            rayleigh_scattering: [1e-30; 3],
            mie_scattering: [0.0; 3],
            mie_absorption: [0.0; 3],
            ..Atmosphere::default()
        };
        let m = Hoffman::new(&atm);
        // Only Rayleigh left: (1 − e^(−βs))/β → s = HR at the zenith.
        approx::assert_relative_eq!(
            m.inscatter_depth(1.0, false)[0],
            8000.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn sun_disk_irradiance_is_esun() {
        let m = Hoffman::new(&Atmosphere::default());
        let a = m.sun_angular_radius;
        let omega = 2.0 * std::f64::consts::PI * (1.0 - a.cos());
        approx::assert_relative_eq!(
            m.sun_disk_radiance()[1] * omega,
            1.8504,
            max_relative = 1e-9
        );
    }
}
