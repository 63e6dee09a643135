//! The display transform, mirror of `shaders/common/display.wgsl`: exposure, ACES filmic
//! (Narkowicz's fit), sRGB encoding and a triangular dither of ±1 step. The CPU renderer, the
//! image metrics and the LUT previews all show radiance through it.

use crate::model::Rgb;
use crate::noise::pcg_hash;

/// ACES filmic curve, Narkowicz's fit: maps [0, ∞) to [0, 1).
#[must_use]
pub fn tone_map(x: f64) -> f64 {
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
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

/// Triangular dither of ±1 display step from a hash of the pixel and the frame's `seed`
/// ([`super::uniforms::FrameUniforms::dither_seed`]).
#[must_use]
pub fn dither(x: u32, y: u32, seed: u32) -> f64 {
    let h = pcg_hash(x.wrapping_add(pcg_hash(y.wrapping_add(seed))));
    let a = f64::from(h & 0xffff) / 65536.0;
    let b = f64::from(h >> 16) / 65536.0;
    (a + b - 1.0) / 255.0
}

/// The 8-bit sRGB pixel `(x, y)` for a radiance at `exposure`, dithered by `seed`.
#[must_use]
pub fn display_pixel(radiance: Rgb, exposure: f32, seed: u32, x: u32, y: u32) -> [u8; 3] {
    let d = dither(x, y, seed);
    radiance.map(|l| {
        let v = (linear_to_srgb(tone_map(l * f64::from(exposure))) + d).clamp(0.0, 1.0);
        (v * 255.0).round() as u8
    })
}
