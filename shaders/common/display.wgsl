// The display transform: the colour (the scene's matrix, into the gamut), a tone map (filmic,
// PBR Neutral or the per-channel ACES fit), sRGB encoding, a dither. Mirrors:
// src/frame/display.rs, src/colour/tone.rs.
#include "common/noise.wgsl"

// ACES filmic curve, Narkowicz's fit (2015), per channel: maps [0, ∞) to [0, 1).
fn aces_fit(x: vec3f) -> vec3f {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3f(0.0), vec3f(1.0));
}

// Khronos PBR Neutral (2024): linear to 0.76, then a shoulder on the largest channel that
// scales all three alike (hues hold), the brightest light turning white.
const NEUTRAL_START: f32 = 0.76;
const NEUTRAL_DESATURATION: f32 = 0.15;

fn pbr_neutral(rgb: vec3f) -> vec3f {
    let x = min(rgb.r, min(rgb.g, rgb.b));
    let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
    let c = rgb - offset;
    let peak = max(c.r, max(c.g, c.b));
    if (peak < NEUTRAL_START) {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    return mix(c * (new_peak / peak), vec3f(new_peak), desaturation(peak, new_peak));
}

// How far light whose largest channel went from `peak` to `new_peak` turns white.
fn desaturation(peak: f32, new_peak: f32) -> f32 {
    return 1.0 - 1.0 / (NEUTRAL_DESATURATION * max(peak - new_peak, 0.0) + 1.0);
}

// The ACES curve on the largest channel, the three scaled alike (hue and saturation hold),
// light past the display's white (largest channel over 1) turning white by PBR Neutral's rule.
fn filmic(c: vec3f) -> vec3f {
    let peak = max(c.r, max(c.g, c.b));
    if (peak <= 0.0) {
        return vec3f(0.0);
    }
    let new_peak = aces_fit(vec3f(peak)).r;
    return mix(c * (new_peak / peak), vec3f(new_peak), desaturation(max(peak, 1.0), 1.0));
}

// A sample triple's colour: the scene's matrix (src/colour), and a colour with a negative
// channel desaturated towards its own luminance until that channel is 0 (hue and luminance
// hold). Mirror: `to_colour` and `colour::into_gamut`.
fn to_colour(m: mat3x3f, samples: vec3f) -> vec3f {
    let c = m * samples;
    let y = dot(c, vec3f(0.2126729, 0.7151522, 0.0721750));
    let least = min(c.r, min(c.g, c.b));
    if (least >= 0.0) {
        return c;
    }
    if (y <= 0.0) {
        return vec3f(0.0);
    }
    return vec3f(y) + (c - vec3f(y)) * (y / (y - least));
}

// Tone-map codes (ToneMap::code in src/colour/tone.rs).
const TONE_FILMIC: u32 = 0u;
const TONE_NEUTRAL: u32 = 1u;
const TONE_ACES_FIT: u32 = 2u;

// Exposed linear sRGB (negative channels as 0) → [0, 1].
fn tone_map(rgb: vec3f, curve: u32) -> vec3f {
    let c = max(rgb, vec3f(0.0));
    if (curve == TONE_ACES_FIT) {
        return aces_fit(c);
    }
    if (curve == TONE_NEUTRAL) {
        return pbr_neutral(c);
    }
    return filmic(c);
}

fn linear_to_srgb(c: vec3f) -> vec3f {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3f(0.0031308)), vec3f(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3f(0.0031308));
}

// How far a display value moves per step of its sRGB encoding (dL/ds), to within 7.3 %: the
// dither's scale where it is added to a linear value. The exact 2.4/1.055·L^(7/12) above the
// linear segment is r^(7/6) in r = √L, fitted by r·(A + B·r): one square root in place of a
// power, its ratio to the exact slope between 0.928 and 1.073; only the dither's amplitude
// rides on it. Mirror: display::srgb_step.
fn srgb_step(c: vec3f) -> vec3f {
    let r = sqrt(c);
    return select(r * (SRGB_STEP_A + SRGB_STEP_B * r), vec3f(1.0 / 12.92), c <= vec3f(0.0031308));
}

const SRGB_STEP_A: f32 = 1.4215;
const SRGB_STEP_B: f32 = 1.02;

// Triangular dither of ±1 display step (of the sRGB encoding), from a hash of the pixel: breaks
// the bands an 8-bit target would show in a smooth sky gradient.
fn dither(pixel: vec2u, seed: u32) -> f32 {
    let h = pcg_hash(pixel.x + pcg_hash(pixel.y + seed));
    let a = f32(h & 0xffffu) / 65536.0;
    let b = f32(h >> 16u) / 65536.0;
    return (a + b - 1.0) / 255.0;
}
