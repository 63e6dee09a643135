// Preetham, Shirley and Smits (1999), the analytic daylight model. Mirror of
// src/model/preetham.rs, where the constants and the photometric conversion are explained.
#include "common/params.wgsl"
#include "common/phase.wgsl"

const PREETHAM_MAX_ZENITH: f32 = 1.5620697;
const RADIANCE_PER_KCD: f32 = 0.0137014;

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

fn xyy_to_linear_srgb(x: f32, y: f32, lum: f32) -> vec3f {
    let big_x = x / y * lum;
    let big_z = (1.0 - x - y) / y * lum;
    return vec3f(
        3.2406 * big_x - 1.5372 * lum - 0.4986 * big_z,
        -0.9689 * big_x + 1.8758 * lum + 0.0415 * big_z,
        0.0557 * big_x - 0.2040 * lum + 1.0570 * big_z,
    );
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
    let rgb = xyy_to_linear_srgb(v[1], v[2], max(v[0], 0.0));
    return max(rgb, vec3f(0.0)) * RADIANCE_PER_KCD;
}
