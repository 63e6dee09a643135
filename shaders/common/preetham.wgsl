// Preetham, Shirley and Smits (1999), the analytic daylight model. Mirror of
// src/model/preetham.rs, where the constants and the spectral conversion are explained.
#include "common/params.wgsl"
#include "common/phase.wgsl"

const PREETHAM_MAX_ZENITH: f32 = 1.5620697;
// The CIE daylight basis S0, S1, S2 at 680, 550, 440 nm, and each one's luminous integral
// ∫ Si V dλ (nm): src/model/preetham.rs (DAYLIGHT_AT_CHANNELS, daylight_luminous_integrals;
// tests/shader_validation.rs checks these against it).
const PREETHAM_S0: vec3f = vec3f(81.3, 104.4, 113.9);
const PREETHAM_S1: vec3f = vec3f(-13.6, 1.9, 36.7);
const PREETHAM_S2: vec3f = vec3f(10.2, -0.3, -2.6);
const PREETHAM_LUMINOUS: vec3f = vec3f(10676.753, 191.21303, 75.881881);

fn perez(k: array<f32, 5>, cos_theta: f32, gamma: f32, cos_gamma: f32) -> f32 {
    return (1.0 + k[0] * exp(k[1] / cos_theta)) * (1.0 + k[2] * exp(k[3] * gamma) + k[4] * cos_gamma * cos_gamma);
}

fn perez_coefficients(t: f32, i: u32) -> array<f32, 5> {
    if (i == 0u) {
        return array<f32, 5>(0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771, -0.0670 * t + 0.3703);
    }
    if (i == 1u) {
        return array<f32, 5>(-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989, -0.0033 * t + 0.0452);
    }
    return array<f32, 5>(-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537, -0.0109 * t + 0.0529);
}

// (Y kcd/m², x, y) at the zenith.
fn preetham_zenith(t: f32, theta_s: f32) -> vec3f {
    let chi = (4.0 / 9.0 - t / 120.0) * (PI - 2.0 * theta_s);
    let y = (4.0453 * t - 4.9710) * tan(chi) - 0.2155 * t + 2.4192;
    let th = vec4f(theta_s * theta_s * theta_s, theta_s * theta_s, theta_s, 1.0);
    let x = t * t * dot(vec4f(0.00166, -0.00375, 0.00209, 0.0), th)
        + t * dot(vec4f(-0.02903, 0.06377, -0.03202, 0.00394), th)
        + dot(vec4f(0.11693, -0.21196, 0.06052, 0.25886), th);
    let yc = t * t * dot(vec4f(0.00275, -0.00610, 0.00317, 0.0), th)
        + t * dot(vec4f(-0.04214, 0.08970, -0.04153, 0.00516), th)
        + dot(vec4f(0.15346, -0.26756, 0.06670, 0.26688), th);
    return vec3f(y, x, yc);
}

// Spectral radiance at the channels of the daylight spectrum of chromaticity (x, y) and
// luminance lum kcd/m²: the basis weights M1, M2, scaled so 683 ∫ S V dλ = lum.
fn xyy_to_spectral(x: f32, y: f32, lum: f32) -> vec3f {
    let d = 0.0241 + 0.2562 * x - 0.7341 * y;
    let m1 = (-1.3515 - 1.7703 * x + 5.9114 * y) / d;
    let m2 = (0.0300 - 31.4424 * x + 30.0717 * y) / d;
    let luminous = dot(vec3f(1.0, m1, m2), PREETHAM_LUMINOUS);
    return (PREETHAM_S0 + m1 * PREETHAM_S1 + m2 * PREETHAM_S2) * (1000.0 * lum / (683.0 * luminous));
}

// Sky radiance for turbidity t (already clamped to the fit's range), view and sun unit vectors.
fn preetham_sky(t: f32, view: vec3f, sun: vec3f) -> vec3f {
    let theta = min(acos(clamp(view.y, -1.0, 1.0)), PREETHAM_MAX_ZENITH);
    let theta_s = min(acos(clamp(sun.y, -1.0, 1.0)), PREETHAM_MAX_ZENITH);
    let cos_gamma = clamp(dot(view, sun), -1.0, 1.0);
    let gamma = acos(cos_gamma);
    let z = preetham_zenith(t, theta_s);
    var v: array<f32, 3>;
    for (var i = 0u; i < 3u; i++) {
        let k = perez_coefficients(t, i);
        v[i] = z[i] * perez(k, cos(theta), gamma, cos_gamma) / perez(k, 1.0, theta_s, cos(theta_s));
    }
    return max(xyy_to_spectral(v[1], v[2], max(v[0], 0.0)), vec3f(0.0));
}
