//! Colour, a leaf: from the model's spectral samples to CIE XYZ ([`spectrum`]), white balance
//! (a Bradford adaptation), linear sRGB, and CIELAB with its ΔE2000 difference.
//!
//! Every colour skydome hands out (the dome's pixels, `SkyLighting`, the aerial volume's
//! in-scattering) is [`display_matrix`] times the model's samples: linear sRGB (Rec. 709
//! primaries, D65 white), white-balanced to the scene's illuminant, with Y in the samples' own
//! unit (a flat spectrum of 1 W·m⁻²·sr⁻¹·nm⁻¹ has Y = 1).

pub mod spectrum;
mod tone;

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

pub use spectrum::{samples_spectrum, samples_to_xyz, spectrum_to_xyz};
pub use tone::{aces_fit, ToneMap};

/// A row-major 3×3 matrix as a [`DMat3`] (glam's are column-major).
const fn rows(m: [[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array(&[
        m[0][0], m[1][0], m[2][0], m[0][1], m[1][1], m[2][1], m[0][2], m[1][2], m[2][2],
    ])
}

/// CIE XYZ → linear sRGB (IEC 61966-2-1, D65), the display's primaries.
pub const XYZ_TO_SRGB: DMat3 = rows([
    [3.240_454_2, -1.537_138_5, -0.498_531_4],
    [-0.969_266_0, 1.876_010_8, 0.041_556_0],
    [0.055_643_4, -0.204_025_9, 1.057_225_2],
]);

/// Linear sRGB → CIE XYZ.
pub const SRGB_TO_XYZ: DMat3 = rows([
    [0.412_456_4, 0.357_576_1, 0.180_437_5],
    [0.212_672_9, 0.715_152_2, 0.072_175_0],
    [0.019_333_9, 0.119_192_0, 0.950_304_1],
]);

/// The XYZ of sRGB's white, D65 at Y = 1 (IEC 61966-2-1).
pub const D65_WHITE: DVec3 = DVec3::new(0.950_47, 1.0, 1.088_83);

/// Bradford's cone-response matrix (Lam 1985, as in ICC v4 and CIECAM97s).
const BRADFORD: DMat3 = rows([
    [0.8951, 0.2664, -0.1614],
    [-0.7502, 1.7135, 0.0367],
    [0.0389, -0.0685, 1.0296],
]);

/// The Bradford chromatic adaptation from a scene whose white is `from` to one whose white is
/// `to` (XYZ; only their chromaticities matter: `from`'s luminance is kept).
#[must_use]
pub fn adapt(from: DVec3, to: DVec3) -> DMat3 {
    let (src, dst) = (BRADFORD * (from / from.y), BRADFORD * (to / to.y));
    BRADFORD.inverse() * DMat3::from_diagonal(dst / src) * BRADFORD
}

/// What a scene's colours are balanced to: the light that displays as white.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WhiteBalance {
    /// The sun's light at the ground with the sun 30° from the zenith (a noon sun at
    /// mid-latitudes), through the scene's own atmosphere: a camera's "daylight" setting, fixed
    /// for the scene, so a white surface under the noon sun is grey and a sunset stays orange.
    #[default]
    Sun,
    /// D65, the display's own white: no adaptation (a spectrum shaped like D65 is grey).
    D65,
}

/// The matrix from the model's samples to linear sRGB, with `white` (samples: the illuminant's
/// three values) shown as neutral at its own luminance; `None` for no adaptation (D65).
#[must_use]
pub fn display_matrix(white: Option<[f64; 3]>) -> DMat3 {
    let to_xyz = samples_to_xyz();
    let balance = white.map_or(DMat3::IDENTITY, |w| {
        adapt(to_xyz * DVec3::from_array(w), D65_WHITE)
    });
    XYZ_TO_SRGB * balance * to_xyz
}

/// sRGB encoding of a linear value (negative values encode as 0 would, linearly).
#[must_use]
pub fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear sRGB brought into the gamut: a colour with a negative channel (a spectrum more
/// saturated than the primaries, e.g. a sunset's deep red) is desaturated towards its own
/// luminance until that channel is 0, so hue and luminance hold; black if its luminance is not
/// positive.
#[must_use]
pub fn into_gamut(rgb: DVec3) -> DVec3 {
    let y = SRGB_TO_XYZ.row(1).dot(rgb);
    let least = rgb.min_element();
    if least >= 0.0 {
        rgb
    } else if y <= 0.0 {
        DVec3::ZERO
    } else {
        DVec3::splat(y) + (rgb - DVec3::splat(y)) * (y / (y - least))
    }
}

/// CIE L\*a\*b\* of `xyz` against the reference white `white` (both XYZ in one unit).
#[must_use]
pub fn lab(xyz: DVec3, white: DVec3) -> [f64; 3] {
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let r = xyz / white;
    let (fx, fy, fz) = (f(r.x), f(r.y), f(r.z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// The CIELAB hue angle h_ab of `lab`, degrees in [0, 360) (0: red-magenta, 90: yellow, 180:
/// green, 270: blue).
#[must_use]
pub fn hue_degrees(lab: [f64; 3]) -> f64 {
    lab[2].atan2(lab[1]).to_degrees().rem_euclid(360.0)
}

/// CIEDE2000 colour difference (Sharma, Wu and Dalal 2005), kL = kC = kH = 1.
#[must_use]
pub fn ciede2000(lab1: [f64; 3], lab2: [f64; 3]) -> f64 {
    use std::f64::consts::PI;
    let [l1, a1, b1] = lab1;
    let [l2, a2, b2] = lab2;
    let c_mean = 0.5 * (a1.hypot(b1) + a2.hypot(b2));
    let c7 = c_mean.powi(7);
    let g = 0.5 * (1.0 - (c7 / (c7 + 25f64.powi(7))).sqrt());
    let (a1p, a2p) = ((1.0 + g) * a1, (1.0 + g) * a2);
    let (c1p, c2p) = (a1p.hypot(b1), a2p.hypot(b2));
    let hue = |b: f64, a: f64| {
        if a == 0.0 && b == 0.0 {
            0.0
        } else {
            b.atan2(a).rem_euclid(2.0 * PI)
        }
    };
    let (h1p, h2p) = (hue(b1, a1p), hue(b2, a2p));
    let dl = l2 - l1;
    let dc = c2p - c1p;
    let dh = if c1p * c2p == 0.0 {
        0.0
    } else {
        let d = h2p - h1p;
        if d > PI {
            d - 2.0 * PI
        } else if d < -PI {
            d + 2.0 * PI
        } else {
            d
        }
    };
    let d_big_h = 2.0 * (c1p * c2p).sqrt() * (0.5 * dh).sin();
    let l_mean = 0.5 * (l1 + l2);
    let cp_mean = 0.5 * (c1p + c2p);
    let h_mean = if c1p * c2p == 0.0 {
        h1p + h2p
    } else if (h1p - h2p).abs() <= PI {
        0.5 * (h1p + h2p)
    } else if h1p + h2p < 2.0 * PI {
        0.5 * (h1p + h2p + 2.0 * PI)
    } else {
        0.5 * (h1p + h2p - 2.0 * PI)
    };
    let deg = PI / 180.0;
    let t = 1.0 - 0.17 * (h_mean - 30.0 * deg).cos()
        + 0.24 * (2.0 * h_mean).cos()
        + 0.32 * (3.0 * h_mean + 6.0 * deg).cos()
        - 0.20 * (4.0 * h_mean - 63.0 * deg).cos();
    let d_theta = 30.0 * deg * (-((h_mean / deg - 275.0) / 25.0).powi(2)).exp();
    let cp7 = cp_mean.powi(7);
    let r_c = 2.0 * (cp7 / (cp7 + 25f64.powi(7))).sqrt();
    let l50 = (l_mean - 50.0).powi(2);
    let s_l = 1.0 + 0.015 * l50 / (20.0 + l50).sqrt();
    let s_c = 1.0 + 0.045 * cp_mean;
    let s_h = 1.0 + 0.015 * cp_mean * t;
    let r_t = -(2.0 * d_theta).sin() * r_c;
    ((dl / s_l).powi(2)
        + (dc / s_c).powi(2)
        + (d_big_h / s_h).powi(2)
        + r_t * (dc / s_c) * (d_big_h / s_h))
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ciede2000_matches_sharmas_published_pairs() {
        // Pairs 1, 7, 19 and 25 of Sharma, Wu and Dalal's table 1, with their ΔE00.
        let pairs = [
            ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
            ([50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
            ([50.0, 2.5, 0.0], [56.0, -27.0, -3.0], 31.9030),
            (
                [60.2574, -34.0099, 36.2677],
                [60.4626, -34.1751, 39.4387],
                1.2644,
            ),
        ];
        for (a, b, want) in pairs {
            approx::assert_abs_diff_eq!(ciede2000(a, b), want, epsilon = 1e-4);
        }
    }

    #[test]
    fn the_srgb_matrices_are_inverse_and_take_d65_to_white() {
        let id = XYZ_TO_SRGB * SRGB_TO_XYZ;
        for c in 0..3 {
            // The standard prints both to 7 digits.
            assert!(id.col(c).abs_diff_eq(DMat3::IDENTITY.col(c), 2e-6), "{id}");
            approx::assert_abs_diff_eq!((XYZ_TO_SRGB * D65_WHITE)[c], 1.0, epsilon = 1e-4);
        }
    }

    #[test]
    fn the_balanced_white_is_neutral_at_its_own_luminance() {
        let white = [1.474, 1.8504, 1.91198];
        let m = display_matrix(Some(white));
        let rgb = m * DVec3::from_array(white);
        let y = (samples_to_xyz() * DVec3::from_array(white)).y;
        for c in 0..3 {
            approx::assert_relative_eq!(rgb[c], y, max_relative = 2e-4);
        }
        // Adapting a white to itself does nothing.
        let a = adapt(D65_WHITE * 3.0, D65_WHITE);
        approx::assert_abs_diff_eq!((a * D65_WHITE).x, D65_WHITE.x, epsilon = 1e-12);
    }

    #[test]
    fn lab_of_the_white_is_100_0_0_and_hues_run_red_yellow_green_blue() {
        let [l, a, b] = lab(D65_WHITE * 2.0, D65_WHITE * 2.0);
        approx::assert_abs_diff_eq!(l, 100.0, epsilon = 1e-9);
        approx::assert_abs_diff_eq!(a.hypot(b), 0.0, epsilon = 1e-9);
        let hue = |rgb: [f64; 3]| hue_degrees(lab(SRGB_TO_XYZ * DVec3::from_array(rgb), D65_WHITE));
        // sRGB's primaries and secondaries in CIELAB: red 40°, yellow 103°, green 136°,
        // blue 306°.
        approx::assert_abs_diff_eq!(hue([1.0, 0.0, 0.0]), 40.0, epsilon = 1.0);
        approx::assert_abs_diff_eq!(hue([1.0, 1.0, 0.0]), 102.9, epsilon = 1.0);
        approx::assert_abs_diff_eq!(hue([0.0, 1.0, 0.0]), 136.0, epsilon = 1.0);
        approx::assert_abs_diff_eq!(hue([0.0, 0.0, 1.0]), 306.3, epsilon = 1.0);
    }
}
