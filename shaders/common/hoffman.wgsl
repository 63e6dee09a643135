// The paper's scattering model (Hoffman–Preetham). Mirror of src/model/hoffman.rs, where the
// equations are written out.
#include "common/params.wgsl"
#include "common/geometry.wgsl"
#include "common/phase.wgsl"

// r² − R² of the viewer and top² − r² of the two layers' tops, (ground, Rayleigh, Mie), from the
// altitude without cancellation.
fn layer_shells(p: AtmosphereParams) -> vec3f {
    let h = p.viewer_altitude;
    let two_r0 = 2.0 * p.planet_radius;
    return vec3f(
        h * (two_r0 + h),
        (p.rayleigh_height - h) * (two_r0 + p.rayleigh_height + h),
        (p.mie_height - h) * (two_r0 + p.mie_height + h),
    );
}

// Path lengths (sR, sM) through the Rayleigh and Mie layers.
fn layer_paths(p: AtmosphereParams, mu: f32, hits_ground: bool) -> vec2f {
    let c = layer_shells(p);
    let r = p.viewer_radius;
    return vec2f(path_in_shell(r, mu, c.y, c.x, hits_ground), path_in_shell(r, mu, c.z, c.x, hits_ground));
}

// layer_paths within the first d metres of the ray.
fn layer_paths_to(p: AtmosphereParams, mu: f32, hits_ground: bool, d: f32) -> vec2f {
    let c = layer_shells(p);
    let r = p.viewer_radius;
    return vec2f(path_in_shell_to(r, mu, c.y, c.x, hits_ground, d), path_in_shell_to(r, mu, c.z, c.x, hits_ground, d));
}

fn optical_depth(p: AtmosphereParams, mu: f32, hits_ground: bool) -> vec3f {
    let s = layer_paths(p, mu, hits_ground);
    return p.rayleigh_scattering.rgb * s.x + p.mie_extinction.rgb * s.y;
}

// fEx along a view ray; hits_ground as in path_in_shell.
fn extinction_view(p: AtmosphereParams, mu: f32, hits_ground: bool) -> vec3f {
    return exp(-optical_depth(p, mu, hits_ground));
}

fn extinction_sun(p: AtmosphereParams, mu_sun: f32) -> vec3f {
    return exp(-optical_depth(p, mu_sun, false));
}

// (1 − fEx(mu)) / βEx = s̄ · (1 − e^(−τ))/τ, stable as the coefficients go to 0.
fn inscatter_depth(p: AtmosphereParams, mu: f32, hits_ground: bool) -> vec3f {
    return depth_of_paths(p, layer_paths(p, mu, hits_ground));
}

// inscatter_depth for paths s = (sR, sM) through the two layers.
fn depth_of_paths(p: AtmosphereParams, s: vec2f) -> vec3f {
    let br = p.rayleigh_scattering.rgb;
    let bm = p.mie_extinction.rgb;
    let beta = br + bm;
    let tau = br * s.x + bm * s.y;
    let mean_path = select(vec3f(max(s.x, s.y)), tau / max(beta, vec3f(1e-38)), beta > vec3f(0.0));
    // Below τ = 0.01 the series 1 − τ/2 + τ²/6 is exact to 4e-8; above it 1 − e^(−τ) has no
    // cancellation worse than 6e-6 relative.
    let series = 1.0 - tau * (0.5 - tau / 6.0);
    let ratio = select((1.0 - exp(-tau)) / max(tau, vec3f(1e-38)), series, tau < vec3f(0.01));
    return mean_path * ratio;
}

struct InscatterParts {
    rayleigh: vec3f,
    mie: vec3f,
}

// The LUT values: in-scattering without phase and without sun visibility.
fn inscatter_parts(p: AtmosphereParams, mu: f32, hits_ground: bool, mu_sun: f32) -> InscatterParts {
    let depth = inscatter_depth(p, mu, hits_ground);
    let light = p.sun_irradiance.rgb * extinction_sun(p, mu_sun) * depth;
    return InscatterParts(light * p.rayleigh_scattering.rgb, light * p.mie_scattering.rgb);
}

// (φR, φM) at 1 − cos γ, with the paper's constants if asked for.
fn phases(p: AtmosphereParams, one_minus_cos: f32) -> vec2f {
    let kr = phase_mode_factors(p.phase_mode, p.mie_g).x;
    return vec2f(kr * phase_rayleigh(one_minus_cos), phase_mie(one_minus_cos, p.mie_g, p.mie_g2, p.mie_g2_share, p.phase_mode));
}

fn sun_visibility_at(p: AtmosphereParams, mu_sun: f32) -> f32 {
    return sun_visibility(mu_sun, p.mu_horizon, p.sun_angular_radius);
}

// Uniform sun disk whose irradiance is Esun: Esun / (4π sin²(α/2)).
fn sun_disk_radiance(p: AtmosphereParams) -> vec3f {
    let half = sin(0.5 * p.sun_angular_radius);
    return p.sun_irradiance.rgb / (4.0 * PI * half * half);
}
