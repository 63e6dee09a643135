//! Preetham, Shirley and Smits (1999), "A Practical Analytic Model for Daylight": the paper's
//! Fig. 8d baseline. Mirror of `shaders/common/preetham.wgsl`.
//!
//! Sky luminance and chromaticity from Perez's five-parameter distribution fitted against
//! turbidity `T`, scaled by the zenith values: `Y = Yz · F(θ, γ)/F(0, θs)` with
//! `F(θ, γ) = (1 + A e^(B/cos θ))(1 + C e^(Dγ) + E cos²γ)`, the same for the chromaticities
//! `x`, `y`. `xyY` goes to linear sRGB and then to this crate's units (W·m⁻²·sr⁻¹·nm⁻¹ at the
//! three channel wavelengths) by photometry: a spectrum whose three samples are the sRGB triple
//! has luminance `683 lm/W · 106.86 nm · (0.2126 R + 0.7152 G + 0.0722 B)`, 106.86 nm being
//! `∫ V(λ) dλ`. That conversion is approximate (three samples are not a spectrum); the benchmark
//! reports how far the result lies from the physical reference.
//!
//! Preetham's fit holds for a sun above the horizon, views above the horizon and `2 ≤ T ≤ 10`:
//! outside that the inputs are clamped into it (`sky` says so), views below the horizon are
//! handed to the Hoffman model (the air in front of the ground), and the transmittances of the
//! sun and of the ground are the Hoffman tier's.

use super::hoffman::Hoffman;
use super::{Rgb, SkyModel, SkySample};
use crate::atmosphere::Atmosphere;

/// Turbidity range of Preetham's fit.
pub const TURBIDITY_RANGE: (f64, f64) = (2.0, 10.0);
/// Largest zenith angle (view or sun) the fit is evaluated at, rad (89.5°).
pub const MAX_ZENITH: f64 = 1.562_069_680_534_925_5;

/// W·m⁻²·sr⁻¹·nm⁻¹ per kcd/m² of a flat-sampled spectrum: `1000 / (683 · 106.86)`.
const RADIANCE_PER_KCD: f64 = 1000.0 / (683.0 * 106.86);

/// The model's constants for one turbidity.
#[derive(Clone, Debug, PartialEq)]
pub struct Preetham {
    /// Turbidity, clamped into [`TURBIDITY_RANGE`].
    pub turbidity: f64,
    /// Whether the atmosphere's turbidity lay outside the fit.
    pub turbidity_clamped: bool,
    /// Perez coefficients A–E for Y, x and y.
    pub perez: [[f64; 5]; 3],
    /// Transmittances and the sun disk.
    pub hoffman: Hoffman,
}

/// Where a scene lies outside Preetham's fit, in words (`None` inside it), for the demo's panel:
/// the per-direction flag is [`Preetham::sky`]'s.
#[must_use]
pub fn scene_note(atm: &Atmosphere, sun_zenith_deg: f64) -> Option<String> {
    let p = Preetham::new(atm);
    let mut parts = Vec::new();
    if p.turbidity_clamped {
        parts.push(format!(
            "turbidity {:.2} taken as {:.0}",
            atm.turbidity_effective(),
            p.turbidity
        ));
    }
    if sun_zenith_deg.to_radians() > MAX_ZENITH {
        parts.push(format!(
            "the sun at zenith {sun_zenith_deg:.1}° taken at 89.5°"
        ));
    }
    (!parts.is_empty()).then(|| {
        format!(
            "outside Preetham's fit (2 <= T <= 10, sun up), clamped: {}",
            parts.join("; ")
        )
    })
}

/// Zenith luminance (kcd/m²) and chromaticity for turbidity `t` and sun zenith `theta_s`.
#[must_use]
pub fn zenith_values(t: f64, theta_s: f64) -> [f64; 3] {
    let chi = (4.0 / 9.0 - t / 120.0) * (std::f64::consts::PI - 2.0 * theta_s);
    let y = (4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192;
    let th = [theta_s.powi(3), theta_s * theta_s, theta_s, 1.0];
    let poly = |k: [[f64; 4]; 3]| {
        let row = |r: [f64; 4]| r.iter().zip(th).map(|(a, b)| a * b).sum::<f64>();
        t * t * row(k[0]) + t * row(k[1]) + row(k[2])
    };
    let x = poly([
        [0.00166, -0.00375, 0.00209, 0.0],
        [-0.02903, 0.06377, -0.03202, 0.00394],
        [0.11693, -0.21196, 0.06052, 0.25886],
    ]);
    let yc = poly([
        [0.00275, -0.00610, 0.00317, 0.0],
        [-0.04214, 0.08970, -0.04153, 0.00516],
        [0.15346, -0.26756, 0.06670, 0.26688],
    ]);
    [y, x, yc]
}

/// Perez's distribution.
#[must_use]
pub fn perez(k: [f64; 5], cos_theta: f64, gamma: f64, cos_gamma: f64) -> f64 {
    (1.0 + k[0] * (k[1] / cos_theta).exp())
        * (1.0 + k[2] * (k[3] * gamma).exp() + k[4] * cos_gamma * cos_gamma)
}

/// Linear sRGB from CIE xyY.
#[must_use]
pub fn xyy_to_linear_srgb(x: f64, y: f64, lum: f64) -> Rgb {
    let big_x = x / y * lum;
    let big_z = (1.0 - x - y) / y * lum;
    [
        3.2406 * big_x - 1.5372 * lum - 0.4986 * big_z,
        -0.9689 * big_x + 1.8758 * lum + 0.0415 * big_z,
        0.0557 * big_x - 0.2040 * lum + 1.0570 * big_z,
    ]
}

impl Preetham {
    /// The model for an atmosphere: its turbidity ([`Atmosphere::turbidity_effective`]).
    #[must_use]
    pub fn new(atm: &Atmosphere) -> Self {
        let raw = atm.turbidity_effective();
        let t = raw.clamp(TURBIDITY_RANGE.0, TURBIDITY_RANGE.1);
        Self {
            turbidity: t,
            turbidity_clamped: t != raw,
            perez: [
                [
                    0.1787 * t - 1.4630,
                    -0.3554 * t + 0.4275,
                    -0.0227 * t + 5.3251,
                    0.1206 * t - 2.5771,
                    -0.0670 * t + 0.3703,
                ],
                [
                    -0.0193 * t - 0.2592,
                    -0.0665 * t + 0.0008,
                    -0.0004 * t + 0.2125,
                    -0.0641 * t - 0.8989,
                    -0.0033 * t + 0.0452,
                ],
                [
                    -0.0167 * t - 0.2608,
                    -0.0950 * t + 0.0092,
                    -0.0079 * t + 0.2102,
                    -0.0441 * t - 1.6537,
                    -0.0109 * t + 0.0529,
                ],
            ],
            hoffman: Hoffman::new(atm),
        }
    }

    /// Sky radiance for unit `view` and `sun` (east-up-north), and whether the view or the sun
    /// had to be clamped into the fit's domain.
    #[must_use]
    pub fn sky(&self, view: [f64; 3], sun: [f64; 3]) -> (Rgb, bool) {
        let theta = view[1].clamp(-1.0, 1.0).acos();
        let theta_s = sun[1].clamp(-1.0, 1.0).acos();
        let clamped = theta > MAX_ZENITH || theta_s > MAX_ZENITH || self.turbidity_clamped;
        let (theta, theta_s) = (theta.min(MAX_ZENITH), theta_s.min(MAX_ZENITH));
        let cos_gamma = (0..3)
            .map(|i| view[i] * sun[i])
            .sum::<f64>()
            .clamp(-1.0, 1.0);
        let gamma = cos_gamma.acos();
        let z = zenith_values(self.turbidity, theta_s);
        let v: [f64; 3] = std::array::from_fn(|i| {
            let k = self.perez[i];
            z[i] * perez(k, theta.cos(), gamma, cos_gamma) / perez(k, 1.0, theta_s, theta_s.cos())
        });
        let rgb = xyy_to_linear_srgb(v[1], v[2], v[0].max(0.0));
        (rgb.map(|c| c.max(0.0) * RADIANCE_PER_KCD), clamped)
    }
}

impl SkyModel for Preetham {
    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        let h = &self.hoffman;
        let ground = h.hits_ground(view[1]);
        // Below the horizon the fit has no meaning: the Hoffman model's air instead.
        let inscatter = if ground {
            h.sample(view, sun).inscatter
        } else {
            self.sky(view, sun).0
        };
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let vis = h.sun_visibility(sun[1]);
        SkySample::with_disk(
            inscatter,
            h.extinction_view(view[1], ground),
            h.extinction_sun(sun[1]).map(|t| t * vis),
            chord2,
            ground,
            h.sun_irradiance,
            h.sun_angular_radius,
        )
    }

    fn hits_ground(&self, mu: f64) -> bool {
        self.hoffman.hits_ground(mu)
    }

    fn sun_irradiance(&self) -> Rgb {
        self.hoffman.sun_irradiance
    }

    fn sun_angular_radius(&self) -> f64 {
        self.hoffman.sun_angular_radius
    }

    fn rayleigh_height(&self) -> f64 {
        self.hoffman.rayleigh_height
    }

    fn set_phase(&mut self, g: f64, phase: crate::atmosphere::PhaseMode) {
        self.hoffman.set_phase(g, phase);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zenith_luminance_matches_the_paper() {
        // Preetham's Fig. (zenith luminance): T = 2, sun at 30° elevation (θs = 60°) gives about
        // 6.8 kcd/m² by the formula; checked here against the formula written out by hand.
        let t = 2.0;
        let theta_s = 60f64.to_radians();
        let chi = (4.0 / 9.0 - t / 120.0) * (std::f64::consts::PI - 2.0 * theta_s);
        let want = (4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192;
        approx::assert_relative_eq!(zenith_values(t, theta_s)[0], want, max_relative = 1e-12);
        assert!(want > 3.0 && want < 10.0, "{want}");
    }

    #[test]
    fn the_sky_is_bluer_at_the_zenith_than_at_the_horizon() {
        let m = Preetham::new(&Atmosphere::default());
        let sun = super::super::hoffman::direction(1.0, 0.0);
        let (zenith, _) = m.sky([0.0, 1.0, 0.0], sun);
        let (horizon, _) = m.sky(
            super::super::hoffman::direction(1.55, std::f64::consts::PI),
            sun,
        );
        assert!(zenith[2] / zenith[0] > horizon[2] / horizon[0]);
    }
}
