// Physical tier, pass 3 (run lut.band_passes times, after one over the ground row alone): the
// light field's bands on the grid of the Ψ table (x: μs by multiple_mu, y: altitude),
// band_tiles() tiles side by side: tile 0 the ln of the band-0 coefficient per unit Esun,
// then the others over it, then the aureole's M(s) over it. The light arriving at each texel's point from every direction
// of the sphere rule — single scattering with the real phases, multiple scattering from the
// pass before (Ψ for the first), the ground's light — projected onto the bands. Mirror:
// Physical::bands_at (src/model/physical.rs).
#include "common/physical.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var optical_depth_table: texture_2d<f32>;
@group(0) @binding(2) var multiple_table: texture_2d<f32>;
@group(0) @binding(3) var bands_table: texture_2d<f32>;
@group(0) @binding(4) var out_bands: texture_storage_2d<rgba32float, write>;

// The sphere rule (physical/multiple.wgsl has its layout), from src/model/quadrature.rs.
{{MULTIPLE_RULE}}

// Which pass: 0, the ground row alone from Ψ (the sky the first pass's ground reflects); 1, the
// first pass: its multiple scattering Ψ's, the ground's skylight from that row; 2, a later one:
// both from the pass before (Physical::new).
const STAGE: u32 = {{BAND_STAGE}};
const USE_BANDS: bool = STAGE == 2u;

// The light arriving at (r, h) from the direction (mu, nu), per unit Esun: every order but the
// sun's own and Mie's single scattering, and that phase-free; the ground's light where the
// direction meets it (light_arriving).
struct Arriving {
    rest: vec3f,
    mie: vec3f,
}

fn light_arriving(r: f32, h: f32, mu: f32, ground: bool, mu_s: f32, nu: f32) -> Arriving {
    let tmax = ray_length(params, r, h, mu, ground);
    let pr = phase_mode_factors(params.phase_mode, params.mie_g).x * phase_rayleigh(1.0 - nu);
    var tau = vec3f(0.0);
    var out = Arriving(vec3f(0.0), vec3f(0.0));
    for (var k = 0u; k < params.multiple_steps; k++) {
        let s = march_step(params, optical_depth_table, r, h, mu, mu_s, nu, k, params.multiple_steps, tmax, false);
        let m = s.medium;
        let mu_t = clamp((r * mu + s.t) / s.point.r, -1.0, 1.0);
        // δ-M: the haze's forward peak goes on with the diffuse extinction (Physical::bands_at).
        let j = multiple_source(params, multiple_table, bands_table, USE_BANDS, s.point.h, mu_t, s.mu_s, nu, true);
        let w = exp(-tau) * step_weight(m.diffuse, s.dt);
        out.rest += w * (m.rayleigh * pr * s.sun + m.rayleigh * j.rayleigh + m.mie * j.mie);
        out.mie += w * m.mie * s.sun;
        tau += m.diffuse * s.dt;
    }
    if (ground) {
        // The ground's light: the sun's, and the sky's from the pass before (ground_light).
        let mu_g = ground_mu_s(params, r, mu_s, nu, tmax);
        var light = ground_sunlight(params, optical_depth_table, mu_g);
        if (STAGE > 0u) {
            // Row 0 of bands_table, the ground's (in stage 1 the only row written: its weight
            // of row 1 is exactly 0).
            let sky = band_irradiance_up(params, bands_table, band_lookup(params, bands_table, vec2f(multiple_u(mu_g), 0.0)));
            light += params.ground_albedo.rgb / PI * sky;
        }
        out.rest += exp(-tau) * light;
    }
    return out;
}

// One zenith node's directions at every azimuth, projected and added to `c`; Mie's single
// scattering as pM·(M(ω') − M(s)), `peak` = M(s) (main projects M(s) itself exactly).
fn add_direction(c: ptr<function, array<vec3f, MAX_BAND_COEFFICIENTS>>, r: f32, h: f32, mu: f32, ground: bool, mu_s: f32, weight: f32, peak: vec3f) {
    let sun_sin = sqrt(max(1.0 - mu_s * mu_s, 0.0));
    let sin = sqrt(max(1.0 - mu * mu, 0.0));
    let d_phi = 2.0 * PI / f32(MULTIPLE_AZIMUTHS);
    for (var j = 0u; j < MULTIPLE_AZIMUTHS; j++) {
        let phi = PI * (f32(j) + 0.5) / f32(MULTIPLE_AZIMUTHS);
        let x = sin * cos(phi);
        let nu = x * sun_sin + mu * mu_s;
        let a = light_arriving(r, h, mu, ground, mu_s, nu);
        let pm = phase_mie(1.0 - nu, params.mie_g, params.mie_g2, params.mie_g2_share, params.phase_mode);
        let light = (a.rest + pm * (a.mie - peak)) * weight * d_phi;
        let y = band_basis(mu, x);
        for (var i = 0u; i < band_count(); i++) {
            (*c)[i] += light * y[i];
        }
    }
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let dims = textureDimensions(out_bands);
    let tiles = band_tiles();
    let size = vec2u(dims.x / tiles, dims.y);
    if (id.x >= size.x || id.y >= size.y || (STAGE == 0u && id.y > 0u)) {
        return;
    }
    let q = multiple_texel(params, id.xy, size);
    let mu_h = horizon_mu_at(params, q.r, q.h);
    // The Mie single scattering's peak towards the sun is narrower than the rule's spacing: its
    // phase-free light from the sun's own direction is projected exactly (Funk–Hecke:
    // ∫ pM(ω'·s) Y(ω') dω' = p̂_l Y(s)), only what differs from it by the rule (bands_at).
    let sun_ground = q.mu_s < mu_h;
    let peak = light_arriving(q.r, q.h, q.mu_s, sun_ground, q.mu_s, 1.0).mie;
    let y_sun = band_basis(q.mu_s, sqrt(max(1.0 - q.mu_s * q.mu_s, 0.0)));
    let lobes = haze_lobes(params);
    var c: array<vec3f, MAX_BAND_COEFFICIENTS>;
    var n = 0u;
    var powers = vec2f(1.0);
    for (var l = 0u; l <= FIELD_BAND; l++) {
        for (var m = 0u; m <= l; m++) {
            c[n] = peak * dot(lobes, powers) * y_sun[n];
            n++;
        }
        powers *= vec2f(params.mie_g, params.mie_g2);
    }
    var above = MULTIPLE_ABOVE;
    var below = MULTIPLE_BELOW;
    for (var i = 0u; i < MULTIPLE_ABOVE_COUNT; i++) {
        let u = above[i].x;
        add_direction(&c, q.r, q.h, mu_h + (1.0 - mu_h) * u * u, false, q.mu_s, (1.0 - mu_h) * 2.0 * u * above[i].y, peak);
    }
    for (var i = 0u; i < MULTIPLE_BELOW_COUNT; i++) {
        add_direction(&c, q.r, q.h, -1.0 + (1.0 + mu_h) * below[i].x, true, q.mu_s, (1.0 + mu_h) * below[i].y, peak);
    }
    textureStore(out_bands, id.xy, vec4f(log(max(c[0], vec3f(1e-37))), 1.0));
    for (var k = 1u; k < tiles; k++) {
        // The last tile: the aureole's M(s), whose second scattering a view ray completes.
        let v = select(c[min(k, MAX_BAND_COEFFICIENTS - 1u)], peak, k + 1u == tiles);
        let ratio = select(vec3f(0.0), v / max(c[0], vec3f(1e-30)), c[0] > vec3f(1e-30));
        textureStore(out_bands, vec2u(id.x + k * size.x, id.y), vec4f(ratio, 1.0));
    }
}
