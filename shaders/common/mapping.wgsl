// LUT axes: continuous texel coordinates (texel i centred at i). Mirror of src/lut/mapping.rs,
// where the choice of mapping is explained.
#include "common/params.wgsl"
#include "common/geometry.wgsl"
#include "common/phase.wgsl"

// Path through the reference layer of thickness mapping_height above the viewer.
fn reference_path(p: AtmosphereParams, mu: f32) -> f32 {
    let h = p.mapping_height;
    return distance_to_top(p.viewer_radius, mu, h * (2.0 * p.viewer_radius + h));
}

fn mu_from_reference_path(p: AtmosphereParams, s: f32) -> f32 {
    let r = p.viewer_radius;
    let h = p.mapping_height;
    return clamp((h * (2.0 * r + h) - s * s) / (2.0 * r * s), -1.0, 1.0);
}

// The path's excess over the zenith's, s − H = 2rH(1 − μ)/(s + 2rμ + H): without the f32
// cancellation of s − H, which the sun axis's square root would amplify near the zenith.
fn reference_path_excess(p: AtmosphereParams, mu: f32) -> f32 {
    let r = p.viewer_radius;
    let h = p.mapping_height;
    return 2.0 * r * h * (1.0 - mu) / (reference_path(p, mu) + 2.0 * r * mu + h);
}

fn path_fraction(p: AtmosphereParams, mu: f32, mu_end: f32) -> f32 {
    return clamp(reference_path_excess(p, mu) / reference_path_excess(p, mu_end), 0.0, 1.0);
}

fn mu_from_path_fraction(p: AtmosphereParams, x: f32, mu_end: f32) -> f32 {
    let h = p.mapping_height;
    return mu_from_reference_path(p, h + x * (reference_path(p, mu_end) - h));
}

fn view_coord_from_mu(p: AtmosphereParams, mu: f32) -> f32 {
    let n = f32(p.view_half);
    if (mu >= p.mu_horizon) {
        return sqrt(path_fraction(p, mu, p.mu_horizon)) * (n - 1.0);
    }
    let x = sqrt(clamp((p.mu_horizon - mu) / (1.0 + p.mu_horizon), 0.0, 1.0));
    return n + x * (n - 1.0);
}

// Whether a view-axis coordinate lies in the ground half.
fn view_coord_hits_ground(p: AtmosphereParams, coord: f32) -> bool {
    return coord >= f32(p.view_half);
}

fn mu_from_view_coord(p: AtmosphereParams, coord: f32) -> f32 {
    let n = f32(p.view_half);
    if (coord < n) {
        let x = clamp(coord / (n - 1.0), 0.0, 1.0);
        return mu_from_path_fraction(p, x * x, p.mu_horizon);
    }
    let x = clamp((coord - n) / (n - 1.0), 0.0, 1.0);
    return p.mu_horizon - x * x * (1.0 + p.mu_horizon);
}

// Sun axis: uniform in the reference path down to the horizon (texel sun_size − 1), then, for
// the physical tier, twilight_size texels uniform in angle down to TWILIGHT_DEPTH further; a
// sun deeper still has a coordinate past the last row, where sample_column carries on the last
// rows' fall (night: the sun's light is not the last row's, 3 % of the airglow).
const TWILIGHT_DEPTH: f32 = 0.31415927;

fn sun_coord_from_mu(p: AtmosphereParams, mu_sun: f32) -> f32 {
    let last = f32(p.sun_size - 1u);
    if (mu_sun >= p.mu_sun_min || p.twilight_size == 0u) {
        return sqrt(path_fraction(p, mu_sun, p.mu_sun_min)) * last;
    }
    // The angle below the last texel, θ − θ_last, as atan2 of its sine and cosine: a difference
    // of two acos would carry acos's error, which software GPUs approximate to 5e-5 rad (half
    // a percent of a tail texel, percents of the twilight sky in log space).
    let mu = clamp(mu_sun, -1.0, 1.0);
    let s = sqrt(max(1.0 - mu * mu, 0.0));
    let sin_last = sin(p.sun_theta_last);
    let below = atan2(s * p.mu_sun_min - mu * sin_last, mu * p.mu_sun_min + s * sin_last);
    return last + max(below / TWILIGHT_DEPTH, 0.0) * f32(p.twilight_size);
}

fn mu_from_sun_coord(p: AtmosphereParams, coord: f32) -> f32 {
    let last = f32(p.sun_size - 1u);
    if (coord <= last || p.twilight_size == 0u) {
        let x = clamp(coord / last, 0.0, 1.0);
        return mu_from_path_fraction(p, x * x, p.mu_sun_min);
    }
    let x = min((coord - last) / f32(p.twilight_size), 1.0);
    return cos(p.sun_theta_last + x * TWILIGHT_DEPTH);
}

// Texels along the sun axis, above and below the horizon.
fn sun_rows(p: AtmosphereParams) -> u32 {
    return p.sun_size + p.twilight_size;
}

// Azimuth between view and sun (0 to π) at an azimuth-axis coordinate.
fn azimuth_from_coord(p: AtmosphereParams, coord: f32) -> f32 {
    if (p.azimuth_size < 2u) {
        return 0.0;
    }
    return PI * clamp(coord / f32(p.azimuth_size - 1u), 0.0, 1.0);
}

// Azimuth-axis coordinate of a view and a light direction: the angle between their horizontal
// parts, 0 when either is vertical (where every azimuth gives the same light).
fn azimuth_coord(p: AtmosphereParams, view: vec3f, light: vec3f) -> f32 {
    if (p.azimuth_size < 2u) {
        return 0.0;
    }
    let a = view.xz;
    let b = light.xz;
    // atan2 of the sine and cosine rather than acos of the cosine: acos is flat near ±1 and
    // approximated to 5e-5 rad on software GPUs; this is exact to f32 everywhere.
    let angle = atan2(abs(a.x * b.y - a.y * b.x), dot(a, b));
    return select(0.0, angle, dot(a, a) * dot(b, b) > 1e-24) / PI * f32(p.azimuth_size - 1u);
}

// cos γ from the view and sun zenith cosines and the azimuth between them.
fn nu_from(mu: f32, mu_sun: f32, azimuth: f32) -> f32 {
    let s = sqrt(max((1.0 - mu * mu) * (1.0 - mu_sun * mu_sun), 0.0));
    return clamp(mu * mu_sun + s * cos(azimuth), -1.0, 1.0);
}
