// The physical tier: exponential profiles, ray-marched single scattering, Hillaire's multiple
// scattering. Mirror of src/model/physical.rs, where the model is written out.
//
// f32 care: radii near 6.4e6 m keep only half a metre, so altitudes along a ray are carried as
// altitudes (h + (t² + 2rtμ)/(r_t + r), no difference of radii), and squared-radius differences
// are formed from altitudes as in geometry.wgsl.
#include "common/params.wgsl"
#include "common/geometry.wgsl"
#include "common/phase.wgsl"
#include "common/bands.wgsl"

const OZONE_CENTER: f32 = 25000.0;
const OZONE_HALF_WIDTH: f32 = 15000.0;

struct Medium {
    rayleigh: vec3f,
    mie: vec3f,
    extinction: vec3f,
    // The extinction of the light a band pass's field carries: δ-M leaves the haze's forward
    // peak in the direction of travel (Physical::forward_peak).
    diffuse: vec3f,
}

fn medium_at(p: AtmosphereParams, altitude: f32) -> Medium {
    let h = max(altitude, 0.0);
    let dr = exp(-h / p.rayleigh_height);
    let dm = exp(-h / p.mie_height);
    let dozone = max(1.0 - abs(h - OZONE_CENTER) / OZONE_HALF_WIDTH, 0.0);
    var m: Medium;
    m.rayleigh = p.rayleigh_scattering.rgb * dr;
    m.mie = p.mie_scattering.rgb * dm;
    m.extinction = m.rayleigh + p.mie_extinction.rgb * dm + p.ozone_absorption.rgb * dozone;
    m.diffuse = m.extinction - p.mie_forward * m.mie;
    return m;
}

// A point along a ray from radius r (altitude h) with zenith cosine mu, at distance t.
struct RayPoint {
    r: f32,
    h: f32,
}

fn ray_point(r: f32, h: f32, mu: f32, t: f32) -> RayPoint {
    let q = t * (t + 2.0 * r * mu);
    let rt = sqrt(max(r * r + q, 0.0));
    return RayPoint(rt, h + q / (rt + r));
}

// top² − r² and r² − R² from the altitude.
fn c_top_at(p: AtmosphereParams, h: f32) -> f32 {
    return (p.atmosphere_height - h) * (2.0 * p.planet_radius + p.atmosphere_height + h);
}

fn c_ground_at(p: AtmosphereParams, h: f32) -> f32 {
    return max(h, 0.0) * (2.0 * p.planet_radius + max(h, 0.0));
}

fn horizon_mu_at(p: AtmosphereParams, r: f32, h: f32) -> f32 {
    return -sqrt(c_ground_at(p, h)) / r;
}

fn ray_length(p: AtmosphereParams, r: f32, h: f32, mu: f32, hits_ground: bool) -> f32 {
    if (hits_ground) {
        return distance_to_ground(r, mu, c_ground_at(p, h));
    }
    return distance_to_top(r, mu, max(c_top_at(p, h), 0.0));
}

// Step i of n along a ray of length tmax: (midpoint, length). Steps grow quadratically from
// the viewer, where the air is densest (ray_step in physical.rs).
fn ray_step(i: u32, n: u32, tmax: f32) -> vec2f {
    let a = f32(i) / f32(n);
    let b = f32(i + 1u) / f32(n);
    let t0 = tmax * a * a;
    let t1 = tmax * b * b;
    return vec2f(0.5 * (t0 + t1), t1 - t0);
}

// (1 − e^(−σ·dt))/σ: a step's light weighted by its own extinction, right for thick steps.
fn step_weight(sigma: vec3f, dt: f32) -> vec3f {
    let x = sigma * dt;
    return select((1.0 - exp(-x)) / max(sigma, vec3f(1e-30)), dt * (1.0 - 0.5 * x), x < vec3f(1e-4));
}

// Optical depth to the top (or the ground) over ray_step's steps.
fn optical_depth_march(p: AtmosphereParams, r: f32, h: f32, mu: f32, hits_ground: bool, steps: u32) -> vec3f {
    let tmax = ray_length(p, r, h, mu, hits_ground);
    var tau = vec3f(0.0);
    for (var i = 0u; i < steps; i++) {
        let st = ray_step(i, steps, tmax);
        let q = ray_point(r, h, mu, st.x);
        tau += medium_at(p, q.h).extinction * st.y;
    }
    return tau;
}

// Bruneton's transmittance-table coordinates (x_mu, x_r) in [0, 1].
fn optical_depth_uv(p: AtmosphereParams, r: f32, h: f32, mu: f32) -> vec2f {
    let big_h = sqrt(c_ground_at(p, p.atmosphere_height));
    let rho = sqrt(c_ground_at(p, h));
    let d = distance_to_top(r, mu, max(c_top_at(p, h), 0.0));
    let d_min = p.atmosphere_height - h;
    let d_max = rho + big_h;
    let x_mu = select(0.0, (d - d_min) / (d_max - d_min), d_max > d_min);
    return clamp(vec2f(x_mu, rho / big_h), vec2f(0.0), vec2f(1.0));
}

// The ray (r, h, mu) of transmittance-table coordinates.
fn optical_depth_ray(p: AtmosphereParams, uv: vec2f) -> vec3f {
    let big_h = sqrt(c_ground_at(p, p.atmosphere_height));
    let rho = big_h * uv.y;
    let r = sqrt(rho * rho + p.planet_radius * p.planet_radius);
    // h = r − R = ρ²/(r + R) without cancellation.
    let h = rho * rho / (r + p.planet_radius);
    let d_min = p.atmosphere_height - h;
    let d = d_min + uv.x * (rho + big_h - d_min);
    let mu = select(clamp((big_h * big_h - rho * rho - d * d) / (2.0 * r * d), -1.0, 1.0), 1.0, d <= 0.0);
    return vec3f(r, h, mu);
}

// One texel of a table, as it is or as its logarithm (texels below 1e-37 count as 1e-37).
fn table_texel(t: texture_2d<f32>, at: vec2i, log_space: bool) -> vec3f {
    let v = textureLoad(t, at, 0).rgb;
    if (log_space) {
        return log(max(v, vec3f(1e-37)));
    }
    return v;
}

// Bilinear value of a table at unit coordinates (0 and 1 the end texel centres), of the texels
// or of their logarithms (then exp of the result: exact for exponential fall-offs).
fn table_bilinear_in(t: texture_2d<f32>, uv: vec2f, log_space: bool) -> vec3f {
    let size = vec2f(textureDimensions(t));
    let c = clamp(uv, vec2f(0.0), vec2f(1.0)) * (size - 1.0);
    let i = vec2i(min(floor(c), max(size - 2.0, vec2f(0.0))));
    let w = clamp(c - vec2f(i), vec2f(0.0), vec2f(1.0));
    let hi = vec2i(size) - 1;
    let t00 = table_texel(t, min(i, hi), log_space);
    let t10 = table_texel(t, min(i + vec2i(1, 0), hi), log_space);
    let t01 = table_texel(t, min(i + vec2i(0, 1), hi), log_space);
    let t11 = table_texel(t, min(i + vec2i(1, 1), hi), log_space);
    let v = mix(mix(t00, t10, w.x), mix(t01, t11, w.x), w.y);
    if (log_space) {
        return exp(v);
    }
    return v;
}

fn table_bilinear(t: texture_2d<f32>, uv: vec2f) -> vec3f {
    return table_bilinear_in(t, uv, false);
}

// Sunlight reaching a point per unit Esun: through the air above it (rays below the point's
// horizon take the horizon's value), times the part of the disk above that horizon. `direct`:
// march `steps` steps towards the sun instead of reading the table (the per-pixel ray-march).
fn sun_light(p: AtmosphereParams, transmittance: texture_2d<f32>, r: f32, h: f32, mu_s: f32, steps: u32, direct: bool) -> vec3f {
    let mu_h = horizon_mu_at(p, r, h);
    let vis = sun_visibility(mu_s, mu_h, p.sun_angular_radius);
    let mu = max(mu_s, mu_h);
    var tau: vec3f;
    if (direct) {
        tau = optical_depth_march(p, r, h, mu, false, steps);
    } else {
        tau = table_bilinear(transmittance, optical_depth_uv(p, r, h, mu));
    }
    // A select, not an early return: for the viewer's own sunlight vis is a uniform value, and a
    // branch on it leaks on lavapipe (MARCH_STEPS in shading.wgsl).
    return select(vec3f(0.0), exp(-tau) * vis, vis > 0.0);
}

// The sun's zenith cosine where a ray from r (the sun at zenith cosine mu_s from there, nu =
// cos(ray, sun)) meets the ground, tmax along.
fn ground_mu_s(p: AtmosphereParams, r: f32, mu_s: f32, nu: f32, tmax: f32) -> f32 {
    return clamp((r * mu_s + tmax * nu) / p.planet_radius, -1.0, 1.0);
}

// The sunlight a Lambert ground reflects where the sun's zenith cosine is mu_g, per unit Esun:
// albedo/π times the sun's irradiance there (Physical::ground_light, whose skylight the band
// passes add).
fn ground_sunlight(p: AtmosphereParams, transmittance: texture_2d<f32>, mu_g: f32) -> vec3f {
    let sun = sun_light(p, transmittance, p.planet_radius, 0.0, mu_g, 0u, false);
    return p.ground_albedo.rgb / PI * sun * max(mu_g, 0.0);
}

// The multiple-scattering table's x coordinate of μs, ½ + ½·sign(μs)·√|μs|, and its inverse:
// texels crowd at the horizon, where Ψ turns from daylight to twilight.
fn multiple_u(mu_s: f32) -> f32 {
    return 0.5 + 0.5 * sign(mu_s) * sqrt(min(abs(mu_s), 1.0));
}

fn multiple_mu(u: f32) -> f32 {
    let x = 2.0 * u - 1.0;
    return sign(x) * x * x;
}

// The table's y coordinate of an altitude: the square root of its share of the atmosphere, so
// that the haze's lowest kilometres, where the light field changes fastest with height, get a
// third of the rows (multiple_v in physical.rs).
fn multiple_v(p: AtmosphereParams, h: f32) -> f32 {
    return sqrt(clamp(h / p.atmosphere_height, 0.0, 1.0));
}

// The point and the sun of texel `id` of a table on the Ψ grid of `size` texels: x μs by
// multiple_mu, y altitude by multiple_v, texel i at i/(n − 1) (multiple_texel in physical.rs).
struct GridPoint {
    r: f32,
    h: f32,
    mu_s: f32,
}

fn multiple_texel(p: AtmosphereParams, id: vec2u, size: vec2u) -> GridPoint {
    let uv = vec2f(id) / vec2f(size - 1u);
    let h = uv.y * uv.y * p.atmosphere_height;
    return GridPoint(p.planet_radius + h, h, multiple_mu(uv.x));
}

// The multiple scattering sent along a direction of local zenith cosine mu from a point at
// altitude h (sun at local zenith cosine mu_s, nu = cos(direction, sun)), per unit Esun and per
// unit Rayleigh and Mie scattering coefficient: from the light field's bands (tile 0 the ln of
// the band-0 coefficient, then the others and the aureole's M(s) over it) with the real
// phases when use_bands, else Hillaire's isotropic Ψ for both (Physical::multiple_source). Along
// a view ray the haze scatters the aureole a second time whole (aureole_remainder); for the band
// passes' light field (`field`) by δ-M, less its forward peak, which their march carries on
// (Physical::source). Both tables: x
// multiple_u(μs), y multiple_v(h); log space for the values that fall off
// exponentially once the sun is below a point's horizon.
fn multiple_source(p: AtmosphereParams, multiple: texture_2d<f32>, bands: texture_2d<f32>, use_bands: bool, h: f32, mu: f32, mu_s: f32, nu: f32, field: bool) -> Scattered {
    let uv = vec2f(multiple_u(mu_s), multiple_v(p, h));
    let forward = select(0.0, p.mie_forward, field);
    if (!use_bands) {
        let psi = table_bilinear_in(multiple, uv, true);
        return Scattered(psi, (1.0 - forward) * psi);
    }
    let q = band_lookup(p, bands, uv);
    let c0 = band_c0(bands, q);
    var j = band_scattered(p, bands, q, c0, mu, toward_sun(mu, mu_s, nu), forward);
    if (!field) {
        // No forward peak was taken out of the phases: their Mie bands are the haze's own.
        j.mie = max(j.mie + band_aureole(bands, q, c0) * aureole_remainder(p, 1.0 - nu), vec3f(0.0));
    }
    return j;
}

struct PhysicalParts {
    rayleigh: vec3f,
    mie: vec3f,
    multiple: vec3f,
    transmittance: vec3f,
}

// Step i of n along a ray from (r, h) with zenith cosine mu: where it is, the air there, and the
// sunlight reaching it (the sun at zenith cosine mu_s from the ray's start, nu = cos γ).
struct MarchStep {
    t: f32,
    dt: f32,
    point: RayPoint,
    medium: Medium,
    mu_s: f32,
    sun: vec3f,
}

fn march_step(p: AtmosphereParams, transmittance: texture_2d<f32>, r: f32, h: f32, mu: f32, mu_s: f32, nu: f32, i: u32, n: u32, tmax: f32, direct: bool) -> MarchStep {
    let st = ray_step(i, n, tmax);
    let q = ray_point(r, h, mu, st.x);
    let mu_st = clamp((r * mu_s + st.x * nu) / q.r, -1.0, 1.0);
    let sun = sun_light(p, transmittance, q.r, q.h, mu_st, n, direct);
    return MarchStep(st.x, st.y, q, medium_at(p, q.h), mu_st, sun);
}

// The phase-free light along a ray from (r, h) with zenith cosine mu; the sun at zenith cosine
// mu_s, nu = cos γ, in `steps` steps. Per unit Esun. `direct`: sunlight by a nested march and no
// multiple scattering (the per-pixel ray-march); `use_bands`: multiple_source's (a constant of
// the shader: on lavapipe a branch on a uniform runs both sides).
fn march_view(p: AtmosphereParams, transmittance: texture_2d<f32>, multiple: texture_2d<f32>, bands: texture_2d<f32>, use_bands: bool, r: f32, h: f32, mu: f32, hits_ground: bool, mu_s: f32, nu: f32, steps: u32, direct: bool) -> PhysicalParts {
    let tmax = ray_length(p, r, h, mu, hits_ground);
    var out = PhysicalParts(vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0));
    var tau = vec3f(0.0);
    for (var i = 0u; i < steps; i++) {
        let s = march_step(p, transmittance, r, h, mu, mu_s, nu, i, steps, tmax, direct);
        let m = s.medium;
        let tr = exp(-tau) * step_weight(m.extinction, s.dt);
        out.rayleigh += tr * m.rayleigh * s.sun;
        out.mie += tr * m.mie * s.sun;
        if (!direct) {
            let mu_t = clamp((r * mu + s.t) / s.point.r, -1.0, 1.0);
            let j = multiple_source(p, multiple, bands, use_bands, s.point.h, mu_t, s.mu_s, nu, false);
            out.multiple += tr * (m.rayleigh * j.rayleigh + m.mie * j.mie);
        }
        tau += m.extinction * s.dt;
    }
    out.transmittance = exp(-tau);
    return out;
}
