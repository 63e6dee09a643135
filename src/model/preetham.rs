//! Preetham, Shirley and Smits (1999), "A Practical Analytic Model for Daylight": the paper's
//! Fig. 8d baseline. Mirror of `shaders/common/preetham.wgsl`.
//!
//! Sky luminance and chromaticity from Perez's five-parameter distribution fitted against
//! turbidity `T`, scaled by the zenith values: `Y = Yz · F(θ, γ)/F(0, θs)` with
//! `F(θ, γ) = (1 + A e^(B/cos θ))(1 + C e^(Dγ) + E cos²γ)`, the same for the chromaticities
//! `x`, `y`. `xyY` becomes spectral radiance as his paper's appendix does it: the chromaticity
//! gives the CIE daylight basis weights `M1`, `M2`, the spectrum `S = S0 + M1·S1 + M2·S2` is
//! scaled so that `683 lm/W · ∫ S V dλ` is the luminance `Y`, and sampled at the three channel
//! wavelengths (W·m⁻²·sr⁻¹·nm⁻¹ at 680, 550, 440 nm). The basis and `V(λ)` are the CIE tables
//! at 10 nm ([`DAYLIGHT_S0`], [`PHOTOPIC`]); the benchmark reports how far the result lies from
//! the physical reference (its level, the formula's zenith luminance, is his).
//!
//! Preetham's fit holds for a sun above the horizon, views above the horizon and `2 ≤ T ≤ 10`:
//! outside that the inputs are clamped into it (`sky` says so), views below the horizon are
//! handed to the Hoffman model (the air in front of the ground), and the transmittances of the
//! sun and of the ground are the Hoffman tier's ([`Fitted`](super::fitted::Fitted)).

use super::fitted::SkyFit;
use super::Rgb;
use crate::atmosphere::Atmosphere;

/// Turbidity range of Preetham's fit.
pub const TURBIDITY_RANGE: (f64, f64) = (2.0, 10.0);
/// Largest zenith angle (view or sun) the fit is evaluated at, rad (89.5°).
pub const MAX_ZENITH: f64 = 1.562_069_680_534_925_5;

/// CIE daylight basis `S0(λ)` (CIE 15, 380 to 780 nm by 10 nm; `S0(560) = 100`).
pub const DAYLIGHT_S0: [f64; 41] = [
    63.4, 65.8, 94.8, 104.8, 105.9, 96.8, 113.9, 125.6, 125.5, 121.3, 121.3, 113.5, 113.1, 110.8,
    106.5, 108.8, 105.3, 104.4, 100.0, 96.0, 95.1, 89.1, 90.5, 90.3, 88.4, 84.0, 85.1, 81.9, 82.6,
    84.9, 81.3, 71.9, 74.3, 76.4, 63.3, 71.7, 77.0, 65.2, 47.7, 68.6, 65.0,
];
/// `S1(λ)`, the same wavelengths.
pub const DAYLIGHT_S1: [f64; 41] = [
    38.5, 35.0, 43.4, 46.3, 43.9, 37.1, 36.7, 35.9, 32.6, 27.9, 24.3, 20.1, 16.2, 13.2, 8.6, 6.1,
    4.2, 1.9, 0.0, -1.6, -3.5, -3.5, -5.8, -7.2, -8.6, -9.5, -10.9, -10.7, -12.0, -14.0, -13.6,
    -12.0, -13.3, -12.9, -10.6, -11.6, -12.2, -10.2, -7.8, -11.2, -10.4,
];
/// `S2(λ)`, the same wavelengths.
pub const DAYLIGHT_S2: [f64; 41] = [
    3.0, 1.2, -1.1, -0.5, -0.7, -1.2, -2.6, -2.9, -2.8, -2.6, -2.6, -1.8, -1.5, -1.3, -1.2, -1.0,
    -0.5, -0.3, 0.0, 0.2, 0.5, 2.1, 3.2, 4.1, 4.7, 5.1, 6.7, 7.3, 8.6, 9.8, 10.2, 8.3, 9.6, 8.5,
    7.0, 7.6, 8.0, 6.7, 5.2, 7.4, 6.8,
];
/// The CIE 1924 photopic luminous efficiency `V(λ)`, the same wavelengths.
pub const PHOTOPIC: [f64; 41] = [
    0.000039, 0.00012, 0.000396, 0.00121, 0.004, 0.0116, 0.023, 0.038, 0.06, 0.09098, 0.13902,
    0.20802, 0.323, 0.503, 0.71, 0.862, 0.954, 0.99495, 0.995, 0.952, 0.87, 0.757, 0.631, 0.503,
    0.381, 0.265, 0.175, 0.107, 0.061, 0.032, 0.017, 0.00821, 0.004102, 0.002091, 0.001047,
    0.00052, 0.000249, 0.00012, 0.00006, 0.00003, 0.000015,
];

/// Index into the 10 nm tables of a wavelength (nm, a multiple of 10 in 380–780).
const fn at_nm(nm: usize) -> usize {
    (nm - 380) / 10
}

/// `[S0, S1, S2]` at the channels' wavelengths, 680, 550, 440 nm (`PREETHAM_S0` … in
/// `preetham.wgsl`).
pub const DAYLIGHT_AT_CHANNELS: [[f64; 3]; 3] = {
    let (r, g, b) = (at_nm(680), at_nm(550), at_nm(440));
    [
        [DAYLIGHT_S0[r], DAYLIGHT_S0[g], DAYLIGHT_S0[b]],
        [DAYLIGHT_S1[r], DAYLIGHT_S1[g], DAYLIGHT_S1[b]],
        [DAYLIGHT_S2[r], DAYLIGHT_S2[g], DAYLIGHT_S2[b]],
    ]
};

/// `∫ Si V dλ` (nm) of each basis function, by the 10 nm sums (`PREETHAM_LUMINOUS`).
#[must_use]
pub fn daylight_luminous_integrals() -> [f64; 3] {
    let integral = |s: &[f64; 41]| 10.0 * s.iter().zip(&PHOTOPIC).map(|(a, v)| a * v).sum::<f64>();
    [
        integral(&DAYLIGHT_S0),
        integral(&DAYLIGHT_S1),
        integral(&DAYLIGHT_S2),
    ]
}

/// The CIE daylight basis weights `(M1, M2)` of chromaticity `(x, y)`.
#[must_use]
pub fn daylight_weights(x: f64, y: f64) -> (f64, f64) {
    let d = 0.0241 + 0.2562 * x - 0.7341 * y;
    (
        (-1.3515 - 1.7703 * x + 5.9114 * y) / d,
        (0.0300 - 31.4424 * x + 30.0717 * y) / d,
    )
}

/// Spectral radiance at the three channel wavelengths of the daylight spectrum of chromaticity
/// `(x, y)` and luminance `lum` kcd/m².
#[must_use]
pub fn xyy_to_spectral(x: f64, y: f64, lum: f64) -> Rgb {
    let (m1, m2) = daylight_weights(x, y);
    let k = daylight_luminous_integrals();
    let luminous = k[0] + m1 * k[1] + m2 * k[2];
    let scale = 1000.0 * lum / (683.0 * luminous);
    let s = DAYLIGHT_AT_CHANNELS;
    std::array::from_fn(|c| (s[0][c] + m1 * s[1][c] + m2 * s[2][c]) * scale)
}

/// The model's constants for one turbidity.
#[derive(Clone, Debug, PartialEq)]
pub struct Preetham {
    /// Turbidity, clamped into [`TURBIDITY_RANGE`].
    pub turbidity: f64,
    /// Whether the atmosphere's turbidity lay outside the fit.
    pub turbidity_clamped: bool,
    /// Perez coefficients A–E for Y, x and y.
    pub perez: [[f64; 5]; 3],
}

/// Where a scene lies outside Preetham's fit, in words (`None` inside it), for the demo's panel:
/// the per-direction flag is [`Preetham::sky`]'s.
#[must_use]
pub fn scene_note(atm: &Atmosphere, sun_zenith_deg: f64) -> Option<String> {
    let p = Preetham::new(atm);
    super::fitted::outside_note(
        "Preetham's",
        "2 <= T <= 10, sun up",
        p.turbidity_clamped
            .then(|| (atm.turbidity_effective(), p.turbidity)),
        (sun_zenith_deg.to_radians() > MAX_ZENITH)
            .then(|| format!("the sun at zenith {sun_zenith_deg:.1}° taken at 89.5°")),
    )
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
        let radiance = xyy_to_spectral(v[1], v[2], v[0].max(0.0));
        (radiance.map(|c| c.max(0.0)), clamped)
    }
}

impl SkyFit for Preetham {
    fn sky(&self, view: [f64; 3], sun: [f64; 3]) -> (Rgb, bool) {
        Preetham::sky(self, view, sun)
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
    fn the_zenith_radiance_samples_a_daylight_spectrum_of_his_luminance() {
        // At the zenith the model is the formula's (Y, x, y); its three channels are samples of
        // the daylight spectrum of that chromaticity whose luminance, 683 lm/W · ∫ L V dλ over
        // the whole 10 nm table, is Y.
        let atm = Atmosphere {
            turbidity: Some(3.0),
            ..Atmosphere::default()
        };
        let m = Preetham::new(&atm);
        let theta_s = 50f64.to_radians();
        let sun = super::super::geometry::direction(theta_s, 0.0);
        let (got, clamped) = m.sky([0.0, 1.0, 0.0], sun);
        assert!(!clamped);
        let [lum, x, y] = zenith_values(m.turbidity, theta_s);
        let (m1, m2) = daylight_weights(x, y);
        let spectrum: Vec<f64> = (0..41)
            .map(|i| DAYLIGHT_S0[i] + m1 * DAYLIGHT_S1[i] + m2 * DAYLIGHT_S2[i])
            .collect();
        let luminous: f64 = 10.0
            * spectrum
                .iter()
                .zip(&PHOTOPIC)
                .map(|(s, v)| s * v)
                .sum::<f64>();
        let scale = 1000.0 * lum / (683.0 * luminous);
        for (c, nm) in [680, 550, 440].into_iter().enumerate() {
            let want = spectrum[at_nm(nm)] * scale;
            approx::assert_relative_eq!(got[c], want, max_relative = 1e-12);
        }
        // A clear sky's zenith is bluish: more radiance at 440 than at 680 nm.
        assert!(got[2] > 1.5 * got[0], "{got:?}");
        // The basis against its own definition: D65's chromaticity weighs S1 and S2 by about
        // −0.3 and −0.7, and S0's luminous integral is 100 × ∫V (S0 is 100 at 560 nm, flat
        // near V's peak) within 1 %.
        let (d1, d2) = daylight_weights(0.3127, 0.3290);
        assert!(
            (d1 + 0.29).abs() < 0.02 && (d2 + 0.68).abs() < 0.03,
            "{d1} {d2}"
        );
        let v: f64 = 10.0 * PHOTOPIC.iter().sum::<f64>();
        let k0 = daylight_luminous_integrals()[0];
        assert!((k0 / (100.0 * v) - 1.0).abs() < 0.01, "{k0} {v}");
    }

    #[test]
    fn the_sky_is_bluer_at_the_zenith_than_at_the_horizon() {
        let m = Preetham::new(&Atmosphere::default());
        let sun = super::super::geometry::direction(1.0, 0.0);
        let (zenith, _) = m.sky([0.0, 1.0, 0.0], sun);
        let (horizon, _) = m.sky(
            super::super::geometry::direction(1.55, std::f64::consts::PI),
            sun,
        );
        assert!(zenith[2] / zenith[0] > horizon[2] / horizon[0]);
    }
}
