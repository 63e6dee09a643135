//! Hošek and Wilkie (2012), "An Analytic Model for Full Spectral Sky-Dome Radiance": the
//! analytic sky most renderers use, a baseline beside Preetham's. Mirror of
//! `shaders/common/hosek_wilkie.wgsl`.
//!
//! Their fit gives, per wavelength band (320 to 720 nm by 40), nine coefficients `A…I` and a
//! radiance scale `R`, each a quintic Bézier over the sun's elevation `η` (`x = (η/(π/2))^⅓`),
//! tabulated at the integer turbidities 1…10 and the ground albedos 0 and 1 and mixed linearly
//! in both ([`state`]). The sky is then
//!
//! `L(θ, γ) = R · (1 + A e^(B/(cos θ + 0.01))) · (C + D e^(Eγ) + F cos²γ + G χ(H, γ) + I √cos θ)`,
//!
//! `χ(H, γ) = (1 + cos²γ) / (1 + H² − 2H cos γ)^(3/2)`, θ the view's zenith angle and γ its
//! angle from the sun; between bands the radiance is linear in the wavelength. It is spectral
//! radiance, W·m⁻²·sr⁻¹·nm⁻¹, for the model's own sun (their level, not skydome's `Esun`).
//!
//! The numbers are theirs (version 1.4a of their sample implementation), in `spectral.json`
//! beside this file under the 3-clause BSD licence in `LICENSE` there, which any copy keeps.
//!
//! skydome's three wavelengths (680, 550, 440 nm) take four bands: 680 and 440 nm are bands,
//! 550 nm lies a quarter of the way from 560 to 520 nm. Each channel's albedo is the ground's
//! in that channel ([`Atmosphere::ground_albedo`]). The fit holds for a sun above the
//! horizon, views above it and `1 ≤ T ≤ 10`: outside that the inputs are clamped into it
//! ([`HosekWilkie::sky`] says so), views below the horizon are handed to the Hoffman model,
//! and the transmittances of the sun and of the ground are the Hoffman tier's, as for
//! Preetham's baseline ([`Fitted`](super::fitted::Fitted)).

use std::sync::OnceLock;

use serde::Deserialize;

use super::fitted::SkyFit;
use super::Rgb;
use crate::atmosphere::{Atmosphere, WAVELENGTHS};

/// Turbidity range of the fit.
pub const TURBIDITY_RANGE: (f64, f64) = (1.0, 10.0);
/// The bands' wavelengths, nm: 320 to 720 by 40.
pub const BANDS_NM: [f64; 11] = [
    320.0, 360.0, 400.0, 440.0, 480.0, 520.0, 560.0, 600.0, 640.0, 680.0, 720.0,
];
/// The bands skydome's channels are made of: at most this many ([`slots`]).
pub const SLOTS: usize = 4;

/// One band's numbers, as `spectral.json` holds them.
struct Band {
    /// `[albedo 0..2][turbidity 1..10][control point 0..6][coefficient 0..9]`, the
    /// coefficients in the order A, B, C, D, E, F, G, I, H.
    sky: Vec<f64>,
    /// `[albedo 0..2][turbidity 1..10][control point 0..6]`.
    radiance: Vec<f64>,
}

#[derive(Deserialize)]
struct Dataset {
    wavelengths_nm: Vec<f64>,
    sky: std::collections::BTreeMap<String, Vec<f64>>,
    sky_radiance: std::collections::BTreeMap<String, Vec<f64>>,
}

/// The eleven bands, parsed once from the shipped data (checked by its unit test).
fn bands() -> &'static [Band] {
    static BANDS: OnceLock<Vec<Band>> = OnceLock::new();
    BANDS.get_or_init(|| {
        let data: Dataset = serde_json::from_str(include_str!("spectral.json"))
            .expect("src/model/hosek_wilkie/spectral.json is the shipped data");
        assert_eq!(
            data.wavelengths_nm, BANDS_NM,
            "spectral.json: wavelengths_nm"
        );
        BANDS_NM
            .iter()
            .map(|nm| {
                let key = format!("{nm:.0}");
                let band = Band {
                    sky: data.sky[&key].clone(),
                    radiance: data.sky_radiance[&key].clone(),
                };
                assert_eq!(band.sky.len(), 1080, "spectral.json: sky[{key}]");
                assert_eq!(
                    band.radiance.len(),
                    120,
                    "spectral.json: sky_radiance[{key}]"
                );
                band
            })
            .collect()
    })
}

/// Where a channel's radiance comes from: a band, and its weight in each channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slot {
    /// Index into [`BANDS_NM`].
    pub band: usize,
    /// Its weight in each of the three channels (linear in the wavelength between bands).
    pub weights: Rgb,
}

/// The bands the three channel wavelengths ([`WAVELENGTHS`]) are interpolated from, and their
/// weights: at most [`SLOTS`] (unused slots have zero weights).
#[must_use]
pub fn slots() -> [Slot; SLOTS] {
    let mut out = [Slot {
        band: 0,
        weights: [0.0; 3],
    }; SLOTS];
    let mut used = 0;
    for (c, l) in WAVELENGTHS.iter().enumerate() {
        // (Snapped to 1e-9 of a band: 680e-9 m is 680.000…1 nm in f64, not a sliver of 720.)
        let x = (((l * 1e9 - BANDS_NM[0]) / 40.0 * 1e9).round() / 1e9).clamp(0.0, 10.0);
        let lo = (x.floor() as usize).min(9);
        let t = x - lo as f64;
        for (band, w) in [(lo, 1.0 - t), (lo + 1, t)] {
            if w == 0.0 {
                continue;
            }
            let i = out[..used]
                .iter()
                .position(|s| s.band == band)
                .unwrap_or_else(|| {
                    assert!(
                        used < SLOTS,
                        "more than {SLOTS} Hosek–Wilkie bands for the channels"
                    );
                    out[used].band = band;
                    used += 1;
                    used - 1
                });
            out[i].weights[c] += w;
        }
    }
    out
}

/// The quintic Bézier over six control points `p(k)` at `x ∈ [0, 1]`.
fn bezier(x: f64, p: impl Fn(usize) -> f64) -> f64 {
    let y = 1.0 - x;
    let w = [
        y.powi(5),
        5.0 * x * y.powi(4),
        10.0 * x * x * y.powi(3),
        10.0 * x.powi(3) * y * y,
        5.0 * x.powi(4) * y,
        x.powi(5),
    ];
    w.iter().enumerate().map(|(k, w)| w * p(k)).sum()
}

/// One band's model for a turbidity, ground albedo and sun elevation: the nine coefficients
/// (A…I, H last) and the radiance scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandState {
    /// A, B, C, D, E, F, G, I, H.
    pub coefficients: [f64; 9],
    /// R, W·m⁻²·sr⁻¹·nm⁻¹.
    pub radiance: f64,
}

/// The model of `band` for turbidity `t` (clamped into [`TURBIDITY_RANGE`]), ground albedo
/// `albedo` (0–1) and sun elevation `elevation` (rad, clamped into 0…π/2).
#[must_use]
pub fn state(band: usize, t: f64, albedo: f64, elevation: f64) -> BandState {
    let b = &bands()[band];
    let t = t.clamp(TURBIDITY_RANGE.0, TURBIDITY_RANGE.1);
    let x =
        (elevation.clamp(0.0, std::f64::consts::FRAC_PI_2) / std::f64::consts::FRAC_PI_2).cbrt();
    // T = lo and lo + 1, at table indices lo − 1 and lo (T = 10 is lo = 9 with weight 1).
    let lo = (t.floor() as usize).min(9);
    let frac = t - lo as f64;
    // (albedo index, turbidity index 0..10, weight) of the four tabulated corners.
    let corners = [0, 1].into_iter().flat_map(|a| {
        let wa = if a == 0 { 1.0 - albedo } else { albedo };
        [(lo - 1, 1.0 - frac), (lo, frac)]
            .into_iter()
            .map(move |(ti, wt)| (a, ti, wa * wt))
    });
    let mut out = BandState {
        coefficients: [0.0; 9],
        radiance: 0.0,
    };
    for (a, ti, w) in corners {
        if w == 0.0 {
            continue;
        }
        let row = a * 10 + ti;
        for (i, c) in out.coefficients.iter_mut().enumerate() {
            *c += w * bezier(x, |k| b.sky[(row * 6 + k) * 9 + i]);
        }
        out.radiance += w * bezier(x, |k| b.radiance[row * 6 + k]);
    }
    out
}

/// Their distribution `F(θ, γ)` of one band's coefficients (without `R`), for a view whose
/// zenith cosine is `cos_theta` and whose squared chord to the sun is `chord2` (`|v − s|²`:
/// `1 − cos γ = chord²/2`, which keeps its digits near the sun in the shader's f32).
#[must_use]
pub fn distribution(k: &[f64; 9], cos_theta: f64, chord2: f64) -> f64 {
    let [a, b, c, d, e, f, g, i, h] = *k;
    let gamma = 2.0 * (0.5 * chord2.sqrt()).min(1.0).asin();
    let cos_gamma = 1.0 - 0.5 * chord2;
    // 1 + H² − 2H cos γ = (1 − H)² + H·chord² ≥ 0, zero only for H = 1 towards the sun: the
    // floor keeps it finite there (and matches the shader's).
    let base = ((1.0 - h) * (1.0 - h) + h * chord2).max(1e-6);
    let chi = (1.0 + cos_gamma * cos_gamma) / (base * base.sqrt());
    (1.0 + a * (b / (cos_theta + 0.01)).exp())
        * (c + d * (e * gamma).exp() + f * cos_gamma * cos_gamma + g * chi + i * cos_theta.sqrt())
}

/// The model for an atmosphere: its turbidity ([`Atmosphere::turbidity_effective`]) and its
/// ground's albedo.
#[derive(Clone, Debug, PartialEq)]
pub struct HosekWilkie {
    /// Turbidity, clamped into [`TURBIDITY_RANGE`].
    pub turbidity: f64,
    /// Whether the atmosphere's turbidity lay outside the fit.
    pub turbidity_clamped: bool,
    /// The ground's albedo per channel.
    pub albedo: Rgb,
}

/// One slot's band for turbidity `t`, the ground's albedo in the channel the slot weighs most
/// in, and the sun's elevation.
fn slot_state(slot: &Slot, t: f64, albedo: Rgb, sun_elevation: f64) -> BandState {
    let c = (0..3)
        .max_by(|&a, &b| slot.weights[a].total_cmp(&slot.weights[b]))
        .unwrap_or(0);
    state(slot.band, t, albedo[c], sun_elevation)
}

/// The four bands' models for an atmosphere and a sun elevation (rad), packed as the shader
/// takes them (`FrameParams.hosek_wilkie`): rows 0–8 the coefficients A…I, H of the [`slots`],
/// rows 9–11 each channel's weights of the slots times their radiance scale.
#[must_use]
pub fn packed(atm: &Atmosphere, sun_elevation: f64) -> [[f32; 4]; 12] {
    let t = atm.turbidity_effective();
    let mut out = [[0.0f32; 4]; 12];
    for (s, slot) in slots().iter().enumerate() {
        if slot.weights == [0.0; 3] {
            continue;
        }
        let st = slot_state(slot, t, atm.ground_albedo, sun_elevation);
        for (row, k) in out.iter_mut().zip(st.coefficients) {
            row[s] = k as f32;
        }
        for (row, w) in out[9..].iter_mut().zip(slot.weights) {
            row[s] = (w * st.radiance) as f32;
        }
    }
    out
}

impl HosekWilkie {
    /// The model for an atmosphere.
    #[must_use]
    pub fn new(atm: &Atmosphere) -> Self {
        let raw = atm.turbidity_effective();
        let t = raw.clamp(TURBIDITY_RANGE.0, TURBIDITY_RANGE.1);
        Self {
            turbidity: t,
            turbidity_clamped: t != raw,
            albedo: atm.ground_albedo,
        }
    }

    /// Sky radiance for unit `view` and `sun` (east-up-north), and whether the view or the sun
    /// had to be clamped into the fit's domain.
    #[must_use]
    pub fn sky(&self, view: [f64; 3], sun: [f64; 3]) -> (Rgb, bool) {
        let clamped = view[1] < 0.0 || sun[1] < 0.0 || self.turbidity_clamped;
        let cos_theta = view[1].max(0.0);
        let elevation = sun[1].clamp(-1.0, 1.0).asin();
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let mut out = [0.0; 3];
        for slot in slots() {
            if slot.weights == [0.0; 3] {
                continue;
            }
            let st = slot_state(&slot, self.turbidity, self.albedo, elevation);
            let l = st.radiance * distribution(&st.coefficients, cos_theta, chord2);
            for (o, w) in out.iter_mut().zip(slot.weights) {
                *o += w * l;
            }
        }
        (out.map(|c| c.max(0.0)), clamped)
    }
}

/// Where a scene lies outside the fit, in words (`None` inside it), for the demo's panel.
#[must_use]
pub fn scene_note(atm: &Atmosphere, sun_zenith_deg: f64) -> Option<String> {
    let m = HosekWilkie::new(atm);
    super::fitted::outside_note(
        "Hosek–Wilkie's",
        "1 <= T <= 10, sun up",
        m.turbidity_clamped
            .then(|| (atm.turbidity_effective(), m.turbidity)),
        (sun_zenith_deg > 90.0)
            .then(|| format!("the sun at zenith {sun_zenith_deg:.1}° taken on the horizon")),
    )
}

impl SkyFit for HosekWilkie {
    fn sky(&self, view: [f64; 3], sun: [f64; 3]) -> (Rgb, bool) {
        HosekWilkie::sky(self, view, sun)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::direction;

    #[test]
    fn the_channels_are_four_bands() {
        let s = slots();
        let nm: Vec<f64> = s.iter().map(|s| BANDS_NM[s.band]).collect();
        assert_eq!(nm, [680.0, 520.0, 560.0, 440.0]);
        // 680 and 440 nm are bands; 550 nm is 3/4 of 560 and 1/4 of 520.
        assert_eq!(s[0].weights, [1.0, 0.0, 0.0]);
        approx::assert_relative_eq!(s[1].weights[1], 0.25, max_relative = 1e-12);
        approx::assert_relative_eq!(s[2].weights[1], 0.75, max_relative = 1e-12);
        assert_eq!(s[3].weights, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn the_state_is_the_tables_at_their_corners() {
        // At an integer turbidity, albedo 0 and the sun on the horizon (x = 0), the Bézier is
        // its first control point: the table's number itself, read by the documented index.
        let data: serde_json::Value = serde_json::from_str(include_str!("spectral.json")).unwrap();
        for (band, t) in [(3, 1.0), (6, 4.0), (9, 10.0)] {
            let key = format!("{:.0}", BANDS_NM[band]);
            let st = state(band, t, 0.0, 0.0);
            let ti = t as usize - 1;
            for i in 0..9 {
                let want = data["sky"][&key][(ti * 6) * 9 + i].as_f64().unwrap();
                assert_eq!(
                    st.coefficients[i], want,
                    "band {key}, T {t}, coefficient {i}"
                );
            }
            // The sun at the zenith (x = 1), albedo 1: the last control point of the second half.
            let st = state(band, t, 1.0, std::f64::consts::FRAC_PI_2);
            let want = data["sky_radiance"][&key][(10 + ti) * 6 + 5]
                .as_f64()
                .unwrap();
            approx::assert_relative_eq!(st.radiance, want, max_relative = 1e-12);
        }
        // Halfway between two turbidities and albedos: the mean of the four corners.
        let corners: f64 = [(2.0, 0.0), (3.0, 0.0), (2.0, 1.0), (3.0, 1.0)]
            .iter()
            .map(|&(t, a)| state(5, t, a, 0.7).radiance)
            .sum();
        approx::assert_relative_eq!(
            state(5, 2.5, 0.5, 0.7).radiance,
            corners / 4.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn a_clear_sky_is_blue_brighter_towards_the_sun_and_the_horizon() {
        let atm = Atmosphere {
            turbidity: Some(2.0),
            ..Atmosphere::default()
        };
        let m = HosekWilkie::new(&atm);
        let sun = direction(50f64.to_radians(), 0.0);
        let (zenith, clamped) = m.sky([0.0, 1.0, 0.0], sun);
        assert!(!clamped);
        // Blue overhead, of the order of a clear day's sky (the physical tier gives 0.010,
        // 0.028, 0.047 W/m²/sr/nm here).
        assert!(zenith[2] > 2.0 * zenith[0], "{zenith:?}");
        assert!(zenith[1] > 0.01 && zenith[1] < 0.1, "{zenith:?}");
        let aureole = m.sky(direction(45f64.to_radians(), 0.0), sun).0;
        let horizon = m
            .sky(direction(88f64.to_radians(), std::f64::consts::PI), sun)
            .0;
        let opposite = m
            .sky(direction(40f64.to_radians(), std::f64::consts::PI), sun)
            .0;
        assert!(aureole[1] > 3.0 * zenith[1], "{aureole:?} {zenith:?}");
        assert!(horizon[1] > opposite[1], "{horizon:?} {opposite:?}");
        // Below the horizon and for a sun under it, clamped and said.
        assert!(m.sky(direction(100f64.to_radians(), 0.0), sun).1);
        assert!(m.sky([0.0, 1.0, 0.0], direction(95f64.to_radians(), 0.0)).1);
        assert!(scene_note(&atm, 95.0)
            .unwrap()
            .contains("taken on the horizon"));
    }
}
