//! The display transform, mirror of `shaders/common/display.wgsl`: the colour matrix (the
//! model's samples to white-balanced linear sRGB, [`crate::colour`]), the exposure, a tone map,
//! sRGB encoding and a triangular dither of ±1 step of that encoding. The CPU renderer, the image metrics and the
//! LUT previews all show radiance through it.

use crate::atmosphere::Atmosphere;
pub use crate::colour::linear_to_srgb;
use crate::colour::{display_matrix, into_gamut, ToneMap, WhiteBalance};
use crate::model::Rgb;
use crate::noise::pcg_hash;
use crate::scene::SkyParams;
use glam::DVec3;

/// Triangular dither of ±1 display step from a hash of the pixel and the frame's `seed`
/// ([`super::uniforms::FrameParams::dither_seed`]).
#[must_use]
pub fn dither(x: u32, y: u32, seed: u32) -> f64 {
    let h = pcg_hash(x.wrapping_add(pcg_hash(y.wrapping_add(seed))));
    let a = f64::from(h & 0xffff) / 65536.0;
    let b = f64::from(h >> 16) / 65536.0;
    (a + b - 1.0) / 255.0
}

/// How far a display value moves per step of its sRGB encoding, to within 7.3 %: what the
/// dither is scaled by where it is added to a linear value (`srgb_step` in
/// `shaders/common/display.wgsl`, where the approximation is explained).
#[must_use]
pub fn srgb_step(c: f64) -> f64 {
    if c <= 0.003_130_8 {
        1.0 / 12.92
    } else {
        let r = c.sqrt();
        r * (SRGB_STEP_A + SRGB_STEP_B * r)
    }
}

/// `SRGB_STEP_A` in `shaders/common/display.wgsl`. Above the linear segment the exact slope
/// `2.4/1.055·L^(7/12)` is `r^(7/6)` in `r = √L` (the constant in); `r·(A + B·r)` fits it for
/// `r` from `√0.0031308` to 1 within 7.3 %, A and B chosen for the least worst error of a ±½ or
/// ±1-step dither's move (`tests::a_linear_dither_is_a_step_of_the_encoding`).
pub const SRGB_STEP_A: f64 = 1.4215;
/// `SRGB_STEP_B`: see [`SRGB_STEP_A`].
pub const SRGB_STEP_B: f64 = 1.02;

/// The sun's zenith angle of [`WhiteBalance::Sun`]'s white, degrees: a noon sun at
/// mid-latitudes.
pub const WHITE_SUN_ZENITH: f64 = 30.0;

/// The illuminant [`WhiteBalance::Sun`] balances to, as the model's samples: the sun's
/// irradiance at the ground with the sun [`WHITE_SUN_ZENITH`] from the zenith,
/// `Esun · e^(−τ / cos θ)` for the vertical optical depth τ of the air, the haze (scattering
/// and absorption) and the ozone (its tent's area is 15 km times its peak).
#[must_use]
pub fn white_sun(atmosphere: &Atmosphere) -> [f64; 3] {
    let a = atmosphere.phase_free();
    let air_mass = 1.0 / WHITE_SUN_ZENITH.to_radians().cos();
    std::array::from_fn(|c| {
        let tau = a.rayleigh_scattering[c] * a.rayleigh_scale_height
            + (a.mie_scattering[c] + a.mie_absorption[c]) * a.mie_scale_height
            + a.ozone_absorption[c] * 15_000.0;
        a.sun_irradiance[c] * (-tau * air_mass).exp()
    })
}

/// A sample triple's colour: the matrix applied, brought into the gamut
/// ([`crate::colour::into_gamut`]); `to_colour` in `shaders/common/display.wgsl`.
#[must_use]
pub fn to_colour(matrix: &glam::DMat3, samples: Rgb) -> Rgb {
    into_gamut(*matrix * DVec3::from_array(samples)).to_array()
}

/// The samples a float target's colour reads back as (`skydome_harness::headless::Frame::radiance`):
/// `samples` through the matrix, into the gamut and back — the samples themselves wherever their
/// colour lies within sRGB's gamut.
#[must_use]
pub fn as_read_back(matrix: &glam::DMat3, samples: Rgb) -> Rgb {
    (matrix.inverse() * DVec3::from_array(to_colour(matrix, samples))).to_array()
}

/// How a scene is shown: its colour matrix and tone map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Display {
    /// Samples → white-balanced linear sRGB.
    pub colour: glam::DMat3,
    /// The curve.
    pub tone_map: ToneMap,
}

impl Display {
    /// The scene's (`render.white_balance`, `render.tone_map`).
    #[must_use]
    pub fn for_scene(params: &SkyParams) -> Self {
        Self {
            colour: display_matrix(match params.render.white_balance {
                WhiteBalance::Sun => Some(white_sun(&params.atmosphere)),
                WhiteBalance::D65 => None,
            }),
            tone_map: params.render.tone_map,
        }
    }

    /// The 8-bit sRGB pixel `(x, y)` for a radiance at `exposure`, dithered by `seed` by ±1 step
    /// added in linear terms (`display_linear` in `shaders/common/shading.wgsl`).
    #[must_use]
    pub fn pixel(&self, radiance: Rgb, exposure: f64, seed: u32, x: u32, y: u32) -> [u8; 3] {
        let d = dither(x, y, seed);
        let shown = self
            .tone_map
            .apply(to_colour(&self.colour, radiance).map(|v| v * exposure));
        shown.map(|v| {
            let dithered = (v + d * srgb_step(v)).clamp(0.0, 1.0);
            (linear_to_srgb(dithered) * 255.0).round() as u8
        })
    }
}

/// A matrix as the shaders take a `mat3x3f`: three columns of four floats (w unused).
#[must_use]
pub fn columns(m: &glam::DMat3) -> [[f32; 4]; 3] {
    [m.x_axis, m.y_axis, m.z_axis].map(|c| [c.x as f32, c.y as f32, c.z as f32, 0.0])
}

/// The matrix back from [`columns`].
#[must_use]
pub fn from_columns(c: &[[f32; 4]; 3]) -> glam::DMat3 {
    let col = |v: [f32; 4]| DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
    glam::DMat3::from_cols(col(c[0]), col(c[1]), col(c[2]))
}

/// The matrix from an exposed colour (what a float target, `SkyLighting` or the meter holds)
/// back to the model's samples in physical units: the colour matrix (by columns, as the
/// buffers carry it) inverted, over the exposure.
#[must_use]
pub fn physical_from_exposed(colour: &[[f32; 4]; 3], exposure: f32) -> glam::DMat3 {
    from_columns(colour).inverse() / f64::from(exposure).max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dither added in linear terms moves the sRGB encoding by what it would have added
    /// there, to within 14 % of a step, over the whole range and for dithers within ±1 step.
    #[test]
    fn a_linear_dither_is_a_step_of_the_encoding() {
        let mut worst = 0.0f64;
        for i in 1..=4000 {
            let v = f64::from(i) / 4000.0 * 0.998;
            for d in [-1.0, -0.5, 0.5, 1.0].map(|k| k / 255.0) {
                let moved = linear_to_srgb(v + d * srgb_step(v)) - linear_to_srgb(v);
                worst = worst.max((moved / d - 1.0).abs());
            }
        }
        // The slope's fit (its ratio to the exact slope lies in [0.928, 1.073]) and the curve's
        // bend over the step: measured 7.9 %, a step down from just above the linear segment,
        // whose slope the step then crosses into.
        assert!(worst < 0.08, "a dither of one step moved the encoding by {worst:.3} off a step");
    }
}
