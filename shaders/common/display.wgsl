// The display transform: ACES filmic, sRGB encoding, a dither. Mirror: src/render/display.rs.
#include "common/noise.wgsl"

// ACES filmic curve, Narkowicz's fit (2015): maps [0, ∞) to [0, 1).
fn tone_map(x: vec3f) -> vec3f {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3f(0.0), vec3f(1.0));
}

fn linear_to_srgb(c: vec3f) -> vec3f {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3f(0.0031308)), vec3f(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3f(0.0031308));
}

fn srgb_to_linear(c: vec3f) -> vec3f {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3f(2.4));
    return select(hi, lo, c <= vec3f(0.04045));
}

// Triangular dither of ±1 display step in sRGB space, from a hash of the pixel: breaks the
// bands an 8-bit target would show in a smooth sky gradient.
fn dither(pixel: vec2u, seed: u32) -> f32 {
    let h = pcg_hash(pixel.x + pcg_hash(pixel.y + seed));
    let a = f32(h & 0xffffu) / 65536.0;
    let b = f32(h >> 16u) / 65536.0;
    return (a + b - 1.0) / 255.0;
}
