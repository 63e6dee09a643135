//! Error metrics between a rendered image and its reference: relative errors of radiance, and a
//! perceptual difference (CIEDE2000) after the display transform.

use crate::model::Rgb;
use crate::render::display::{linear_to_srgb, tone_map};

/// How far an image lies from its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImageError {
    /// Root mean square of the per-channel relative error.
    pub rel_rmse: f64,
    /// Largest per-channel relative error.
    pub max_rel: f64,
    /// Mean CIEDE2000 difference after exposure, tone map and sRGB (1 ≈ just noticeable).
    pub delta_e: f64,
    /// Pixels (or channels) that were NaN, infinite or negative.
    pub invalid: usize,
}

/// Compares `got` with `want` (radiance, same layout). Relative errors use a floor of `floor`
/// times the reference's mean radiance, so near-black pixels (the ground at night) count by
/// their absolute error against the scene's light, not as a ratio of two tiny numbers.
/// `exposure` is the multiplier the display transform applies (the reference scene's).
#[must_use]
pub fn compare(got: &[Rgb], want: &[Rgb], exposure: f64, floor: f64) -> ImageError {
    let n = got.len().min(want.len());
    let mean = want.iter().flatten().sum::<f64>() / (3 * n.max(1)) as f64;
    let floor = (floor * mean).max(1e-30);
    let (mut sum2, mut max, mut de, mut invalid) = (0.0, 0.0f64, 0.0, 0);
    for (g, w) in got.iter().zip(want) {
        for c in 0..3 {
            if !g[c].is_finite() || g[c] < 0.0 {
                invalid += 1;
                continue;
            }
            let e = (g[c] - w[c]).abs() / w[c].abs().max(floor);
            sum2 += e * e;
            max = max.max(e);
        }
        de += ciede2000(display_lab(*g, exposure), display_lab(*w, exposure));
    }
    ImageError {
        rel_rmse: (sum2 / (3 * n.max(1)) as f64).sqrt(),
        max_rel: max,
        delta_e: de / n.max(1) as f64,
        invalid,
    }
}

/// Peak signal-to-noise ratio, dB, of two displayed images (values 0–1 after the display
/// transform), as Bruneton's tests measure it.
#[must_use]
pub fn psnr(got: &[Rgb], want: &[Rgb], exposure: f64) -> f64 {
    let shown = |l: &Rgb| l.map(|v| linear_to_srgb(tone_map(v.max(0.0) * exposure)));
    let mut sum = 0.0;
    for (g, w) in got.iter().zip(want) {
        let (a, b) = (shown(g), shown(w));
        sum += (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>();
    }
    let mse = sum / (3 * got.len().max(1)) as f64;
    10.0 * (1.0 / mse.max(1e-30)).log10()
}

/// PSNR in dB of two 8-bit RGBA images over their RGB channels (alpha ignored); infinite for
/// identical images.
#[must_use]
pub fn psnr_rgba8(a: &[u8], b: &[u8]) -> f64 {
    let se: f64 = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .flat_map(|(p, q)| (0..3).map(move |c| (f64::from(p[c]) - f64::from(q[c])).powi(2)))
        .sum();
    let mse = se / (3 * (a.len() / 4).max(1)) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

/// CIE L*a*b* (D65) of a radiance as displayed: exposure, tone map, then the display-referred
/// linear sRGB → XYZ → Lab. Non-finite input is shown as black.
#[must_use]
pub fn display_lab(radiance: Rgb, exposure: f64) -> [f64; 3] {
    let rgb = radiance.map(|v| {
        if v.is_finite() {
            tone_map(v.max(0.0) * exposure)
        } else {
            0.0
        }
    });
    let x = 0.4124 * rgb[0] + 0.3576 * rgb[1] + 0.1805 * rgb[2];
    let y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    let z = 0.0193 * rgb[0] + 0.1192 * rgb[1] + 0.9505 * rgb[2];
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x / 0.95047), f(y), f(z / 1.08883));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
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
    fn identical_images_have_no_error() {
        let img = vec![[0.01, 0.02, 0.03]; 10];
        let e = compare(&img, &img, 10.0, 1e-3);
        assert_eq!(
            (e.rel_rmse, e.max_rel, e.delta_e, e.invalid),
            (0.0, 0.0, 0.0, 0)
        );
        assert!(psnr(&img, &img, 10.0) > 200.0);
    }
}
