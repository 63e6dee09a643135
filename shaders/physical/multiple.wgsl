// Physical tier, pass 2: Hillaire's multiple-scattering table Ψ(μs, altitude), x: μs from −1 to
// 1 by multiple_mu, y: altitude by multiple_v, texel i at i/(n − 1). Mirror:
// Physical::multiple_at (src/model/physical.rs).
#include "common/physical.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var optical_depth_table: texture_2d<f32>;
@group(0) @binding(2) var out_multiple: texture_storage_2d<rgba32float, write>;

// The sphere rule, written here by src/model/quadrature.rs (MultipleRule::define):
// MULTIPLE_ABOVE, Gauss–Legendre (u, weight) on [0, 1] for μ above the point's horizon,
// μ = μh + (1 − μh)u²; MULTIPLE_BELOW, the same below it, μ = −1 + (1 + μh)u (with their
// _COUNT); MULTIPLE_AZIMUTHS midpoints over [0, π], each standing for its mirror image too.
{{MULTIPLE_RULE}}

struct Sums {
    l2: vec3f,
    f: vec3f,
}

// ∫ μ ∫ T σs dt dω over the sky seen from the ground (its horizon at μ = 0, every azimuth
// alike): the irradiance on the ground of an isotropic source of unit Ψ in all the air
// (Physical::ground_return).
fn ground_return() -> vec3f {
    var above = MULTIPLE_ABOVE;
    var out = vec3f(0.0);
    for (var i = 0u; i < MULTIPLE_ABOVE_COUNT; i++) {
        let u = above[i].x;
        let mu = u * u;
        let tmax = ray_length(params, params.planet_radius, 0.0, mu, false);
        var tau = vec3f(0.0);
        for (var k = 0u; k < params.multiple_steps; k++) {
            let st = ray_step(k, params.multiple_steps, tmax);
            let m = medium_at(params, ray_point(params.planet_radius, 0.0, mu, st.x).h);
            let source = (m.rayleigh + m.mie) * exp(-tau) * step_weight(m.extinction, st.y);
            out += 2.0 * PI * mu * source * 2.0 * u * above[i].y;
            tau += m.extinction * st.y;
        }
    }
    return out;
}

// One direction's (∫ T σs Tsun/(4π) dt, ∫ T σs dt), weighted by its solid angle; where it meets
// the ground, the sunlight the ground reflects and its share of the series (a/π of
// ground_return), through the air between.
fn direction_sums(r: f32, h: f32, mu: f32, ground: bool, mu_s: f32, weight: f32, up: vec3f) -> Sums {
    var out = Sums(vec3f(0.0), vec3f(0.0));
    let sun_sin = sqrt(max(1.0 - mu_s * mu_s, 0.0));
    let s = sqrt(max(1.0 - mu * mu, 0.0));
    let tmax = ray_length(params, r, h, mu, ground);
    let d_phi = 2.0 * PI / f32(MULTIPLE_AZIMUTHS);
    for (var j = 0u; j < MULTIPLE_AZIMUTHS; j++) {
        let phi = PI * (f32(j) + 0.5) / f32(MULTIPLE_AZIMUTHS);
        let nu = s * cos(phi) * sun_sin + mu * mu_s;
        var tau = vec3f(0.0);
        for (var k = 0u; k < params.multiple_steps; k++) {
            let st = march_step(params, optical_depth_table, r, h, mu, mu_s, nu, k, params.multiple_steps, tmax, false);
            let m = st.medium;
            let ss = (m.rayleigh + m.mie) * exp(-tau) * step_weight(m.extinction, st.dt) * weight * d_phi;
            out.l2 += ss * st.sun / (4.0 * PI);
            out.f += ss;
            tau += m.extinction * st.dt;
        }
        if (ground) {
            let mu_g = ground_mu_s(params, r, mu_s, nu, tmax);
            let through = exp(-tau) * weight * d_phi;
            out.l2 += through * ground_sunlight(params, optical_depth_table, mu_g);
            out.f += through * params.ground_albedo.rgb / PI * up;
        }
    }
    return out;
}

// Ψ = L2/(1 − fms) at (r, h, mu_s): the sphere integral of one texel.
fn multiple_at(r: f32, h: f32, mu_s: f32) -> vec3f {
    let mu_h = horizon_mu_at(params, r, h);
    var above = MULTIPLE_ABOVE;
    var below = MULTIPLE_BELOW;
    var sums = Sums(vec3f(0.0), vec3f(0.0));
    let up = ground_return();
    for (var i = 0u; i < MULTIPLE_ABOVE_COUNT; i++) {
        let u = above[i].x;
        let d = direction_sums(r, h, mu_h + (1.0 - mu_h) * u * u, false, mu_s, (1.0 - mu_h) * 2.0 * u * above[i].y, up);
        sums.l2 += d.l2;
        sums.f += d.f;
    }
    for (var i = 0u; i < MULTIPLE_BELOW_COUNT; i++) {
        let d = direction_sums(r, h, -1.0 + (1.0 + mu_h) * below[i].x, true, mu_s, (1.0 + mu_h) * below[i].y, up);
        sums.l2 += d.l2;
        sums.f += d.f;
    }
    // The second isotropic phase, 1/(4π), of the light arriving from every direction.
    let k = 1.0 / (4.0 * PI);
    return sums.l2 * k / max(1.0 - sums.f * k, vec3f(1e-3));
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(out_multiple);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let q = multiple_texel(params, id.xy, size);
    textureStore(out_multiple, id.xy, vec4f(multiple_at(q.r, q.h, q.mu_s), 1.0));
}
