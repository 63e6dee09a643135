//! Tone maps: from exposed linear colour to the display's [0, 1]. Mirror of the curves in
//! `shaders/common/display.wgsl`.

use serde::{Deserialize, Serialize};

/// The curve from exposed linear colour to the display's [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ToneMap {
    /// Narkowicz's ACES curve on the largest channel, the three scaled alike: hue and
    /// saturation hold through the toe and the mid-tones (which are as bright as the per-channel
    /// fit's), and light past the display's white (largest channel over 1) turns towards white
    /// by how far past it is, by Khronos PBR Neutral's rule.
    #[default]
    Filmic,
    /// Khronos PBR Neutral (2024): linear up to 0.76, then a shoulder on the largest channel
    /// that scales all three alike; its toe darkens values below 0.08 quadratically (a dark
    /// ground under a low sun turns black).
    Neutral,
    /// Narkowicz's fit of ACES filmic (2015), per channel: the earlier default. Bright warm
    /// light saturates towards pure orange, and hues drift as channels compress apart.
    AcesFit,
}

impl ToneMap {
    /// The code the shader's `FrameParams.tone_map` takes.
    #[must_use]
    pub fn code(self) -> u32 {
        match self {
            Self::Filmic => 0,
            Self::Neutral => 1,
            Self::AcesFit => 2,
        }
    }

    /// Maps exposed linear sRGB (negative channels are taken as 0) into [0, 1].
    #[must_use]
    pub fn apply(self, rgb: [f64; 3]) -> [f64; 3] {
        let c = rgb.map(|v| v.max(0.0));
        match self {
            Self::Filmic => filmic(c),
            Self::AcesFit => c.map(aces_fit),
            Self::Neutral => pbr_neutral(c),
        }
    }
}

/// ACES filmic curve, Narkowicz's fit: maps [0, ∞) to [0, 1).
#[must_use]
pub fn aces_fit(x: f64) -> f64 {
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

/// [`ToneMap::Filmic`].
fn filmic(c: [f64; 3]) -> [f64; 3] {
    let peak = c[0].max(c[1]).max(c[2]);
    if peak <= 0.0 {
        return [0.0; 3];
    }
    let new_peak = aces_fit(peak);
    // Only light past the display's white turns white: the toe and the mid-tones keep their
    // saturation exactly.
    let g = desaturation(peak.max(1.0), 1.0);
    c.map(|v| (v * new_peak / peak) * (1.0 - g) + new_peak * g)
}

/// How far light whose largest channel the curve took from `peak` to `new_peak` turns white
/// (Khronos PBR Neutral's rule).
fn desaturation(peak: f64, new_peak: f64) -> f64 {
    1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak).max(0.0) + 1.0)
}

/// Where Khronos PBR Neutral's shoulder starts (0.8 less its toe's 0.04) and how fast the
/// compressed light turns white.
const NEUTRAL_START: f64 = 0.76;
const NEUTRAL_DESATURATION: f64 = 0.15;

/// Khronos PBR Neutral tone mapping (the Khronos 3D Formats group's specification, 2024).
fn pbr_neutral(c: [f64; 3]) -> [f64; 3] {
    let x = c[0].min(c[1]).min(c[2]);
    // A toe that darkens the darkest channel quadratically below 0.08, then by a fixed 0.04.
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let c = c.map(|v| v - offset);
    let peak = c[0].max(c[1]).max(c[2]);
    if peak < NEUTRAL_START {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    let g = desaturation(peak, new_peak);
    c.map(|v| (v * new_peak / peak) * (1.0 - g) + new_peak * g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::{hue_degrees, lab, D65_WHITE, SRGB_TO_XYZ};

    fn hue(rgb: [f64; 3]) -> f64 {
        hue_degrees(lab(SRGB_TO_XYZ * glam::DVec3::from_array(rgb), D65_WHITE))
    }

    #[test]
    fn filmic_is_the_aces_curve_on_grey_and_never_passes_1() {
        for x in [0.0, 0.01, 0.18, 1.0, 10.0, 1e4] {
            let g = ToneMap::Filmic.apply([x; 3]);
            approx::assert_relative_eq!(g[0], aces_fit(x), max_relative = 1e-12);
            assert!(g[0] == g[2] && g[0] <= 1.0);
        }
        let bright = ToneMap::Filmic.apply([50.0, 10.0, 1.0]);
        assert!(bright.iter().all(|v| (0.0..=1.0).contains(v)), "{bright:?}");
    }

    #[test]
    fn neutral_is_linear_below_its_shoulder_and_grey_stays_grey() {
        // Past the toe (min channel ≥ 0.08) it only subtracts 0.04 up to a peak of 0.76.
        let c = ToneMap::Neutral.apply([0.5, 0.3, 0.1]);
        for (got, want) in c.iter().zip([0.46, 0.26, 0.06]) {
            approx::assert_abs_diff_eq!(*got, want, epsilon = 1e-12);
        }
        for x in [0.01, 0.18, 1.0, 10.0, 1e4] {
            let g = ToneMap::Neutral.apply([x; 3]);
            assert!(g[0] == g[1] && g[1] == g[2] && g[0] <= 1.0, "{x}: {g:?}");
        }
        // Monotonic in the level, and never past 1.
        let mut last = 0.0;
        for k in 0..200 {
            let y = ToneMap::Neutral.apply([1.02f64.powi(k) * 0.01; 3])[0];
            assert!(y >= last && y <= 1.0);
            last = y;
        }
    }

    #[test]
    fn neutral_keeps_the_hue_of_bright_warm_light_where_the_aces_fit_shifts_it() {
        // A sunset sky's orange, 1 to 4 stops over white. The per-channel fit compresses red
        // more than green, pulling the hue towards yellow; Neutral scales the channels alike
        // (within a few degrees, from its toe's offset and its desaturation).
        for stops in 1..=4 {
            let k = f64::from(1 << stops);
            let warm = [0.9 * k, 0.45 * k, 0.12 * k];
            let want = hue(warm);
            let aces = (hue(ToneMap::AcesFit.apply(warm)) - want).abs();
            for curve in [ToneMap::Filmic, ToneMap::Neutral] {
                let kept = (hue(curve.apply(warm)) - want).abs();
                assert!(
                    kept < 6.0 && kept < aces,
                    "{curve:?}, {stops} stops: {kept} vs {aces}"
                );
            }
        }
        // Below the shoulder Filmic keeps the channels' ratios exactly (a dark ground's colour).
        let dark = ToneMap::Filmic.apply([0.02, 0.015, 0.01]);
        approx::assert_relative_eq!(dark[0] / dark[2], 2.0, max_relative = 1e-3);
    }
}
