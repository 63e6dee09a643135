//! Error metrics between a rendered image and its reference: relative errors of radiance, and a
//! perceptual difference (CIEDE2000) after a fixed display transform — the samples shown as
//! linear sRGB through the per-channel ACES fit, whatever the scene's own colour settings, so
//! that a model's figures compare across versions and with the shipped benchmark table. The
//! colour a viewer sees is judged by tests/colour.rs and, against real skies, `skydome measured`.

use crate::colour::{aces_fit, ciede2000, lab, linear_to_srgb, D65_WHITE, SRGB_TO_XYZ};
use crate::model::Rgb;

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
    let shown = |l: &Rgb| l.map(|v| linear_to_srgb(aces_fit(v.max(0.0) * exposure)));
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
            aces_fit(v.max(0.0) * exposure)
        } else {
            0.0
        }
    });
    lab(SRGB_TO_XYZ * glam::DVec3::from_array(rgb), D65_WHITE)
}

#[cfg(test)]
mod tests {
    use super::*;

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
