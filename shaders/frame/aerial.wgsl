// The aerial-perspective volume: for each direction of the panorama's map (common/panorama.wgsl)
// and each of `slices` distances (aerial_slice_distance), the light scattered towards the viewer
// by the air in front of a point at that distance (times the exposure, phases in, sun and moon)
// and the transmittance to it. Slice k is rows k·size … (k+1)·size − 1 of both textures. Baked
// when the air changes; hosts read it through common/aerial.wgsl. One invocation per direction
// walks out along its ray. Mirror: src/frame/aerial.rs (layout, lookup) and the models'
// `aerial` (src/model/hoffman.rs, physical.rs).
#include "common/shading.wgsl"
#include "common/aerial.wgsl"

@group(0) @binding(0) var<uniform> atmosphere: AtmosphereParams;
// The physical tier's τ and Ψ tables (placeholders for the other methods).
@group(0) @binding(1) var optical_depth_table: texture_2d<f32>;
@group(0) @binding(2) var multiple_table: texture_2d<f32>;
@group(0) @binding(3) var bands_table: texture_2d<f32>;
@group(0) @binding(4) var<uniform> light: SkyLight;
@group(0) @binding(5) var<uniform> aerial: AerialParams;
@group(0) @binding(6) var out_inscatter: texture_storage_2d<rgba16float, write>;
@group(0) @binding(7) var out_transmittance: texture_storage_2d<rgba16float, write>;

// 0: the Hoffman model's closed form (eq. 1 of the paper over the segment); 1: the physical
// tier's march with its τ and Ψ tables; 2: the same march with the sunlight marched too and no
// multiple scattering (the per-pixel ray-march's model); 3: method 1 with the multiple
// scattering from the light field's bands (lut.band_passes > 0).
override AERIAL_METHOD: u32 = 0u;
// March steps per slice (methods 1 and 2), and the nested steps towards the light (method 2).
override SLICE_STEPS: u32 = 4u;
override LIGHT_STEPS: u32 = 8u;

fn store(texel: vec2u, k: u32, inscatter: vec3f, transmittance: vec3f) {
    let at = vec2u(texel.x, k * aerial.size + texel.y);
    textureStore(out_inscatter, at, vec4f(exposed(light, inscatter), 0.0));
    textureStore(out_transmittance, at, vec4f(transmittance, 0.0));
}

// The phases (Rayleigh, Mie) between `view` and a light in direction `dir`.
fn light_phases(view: vec3f, dir: vec3f) -> vec2f {
    let chord = view - dir;
    return phases(atmosphere, 0.5 * dot(chord, chord));
}

// Eq. 1's Lin over the segment for one light, per unit Esun·fEx of the light at the viewer.
fn hoffman_light_in(view: vec3f, dir: vec3f, depth: vec3f) -> vec3f {
    let p = atmosphere;
    let ph = light_phases(view, dir);
    let lit = extinction_sun(p, dir.y) * sun_visibility_at(p, dir.y);
    return p.sun_irradiance.rgb * lit * depth * (p.rayleigh_scattering.rgb * ph.x + p.mie_scattering.rgb * ph.y);
}

// The paths do not stop at the planet's ground: the host's objects may lie below it (terrain
// under a viewer at altitude 0), and the air below is the ground's (the layers go on).
fn hoffman(texel: vec2u, view: vec3f) {
    let p = atmosphere;
    for (var k = 0u; k < aerial.slices; k++) {
        let s = layer_paths_to(p, view.y, false, aerial_slice_distance(aerial, k));
        let depth = depth_of_paths(p, s);
        var inscatter = hoffman_light_in(view, aerial.sun.xyz, depth);
        inscatter += aerial.moon.w * hoffman_light_in(view, aerial.moon.xyz, depth);
        let tau = p.rayleigh_scattering.rgb * s.x + p.mie_extinction.rgb * s.y;
        store(texel, k, inscatter, exp(-tau));
    }
}

// The physical march's phase-free sums for one light.
struct LightSums {
    rayleigh: vec3f,
    mie: vec3f,
    multiple: vec3f,
}

fn add_light(sums: ptr<function, LightSums>, r: f32, mu: f32, t: f32, q: RayPoint, m: Medium, tr: vec3f, dir: vec3f, nu: f32) {
    let p = atmosphere;
    let mu_l = clamp((r * dir.y + t * nu) / q.r, -1.0, 1.0);
    let direct = AERIAL_METHOD == 2u;
    // Below the ground the light is the ground's.
    let h = max(q.h, 0.0);
    let sun = sun_light(p, optical_depth_table, p.planet_radius + h, h, mu_l, LIGHT_STEPS, direct);
    (*sums).rayleigh += tr * m.rayleigh * sun;
    (*sums).mie += tr * m.mie * sun;
    if (!direct) {
        let mu_t = clamp((r * mu + t) / q.r, -1.0, 1.0);
        let j = multiple_source(p, multiple_table, bands_table, AERIAL_METHOD == 3u, h, mu_t, mu_l, nu, false);
        (*sums).multiple += tr * (m.rayleigh * j.rayleigh + m.mie * j.mie);
    }
}

fn with_phases(sums: LightSums, view: vec3f, dir: vec3f) -> vec3f {
    let ph = light_phases(view, dir);
    return atmosphere.sun_irradiance.rgb * (sums.rayleigh * ph.x + sums.mie * ph.y + sums.multiple);
}

fn physical(texel: vec2u, view: vec3f) {
    let p = atmosphere;
    let r = p.viewer_radius;
    let h = p.viewer_altitude;
    let mu = view.y;
    let tmax = ray_length(p, r, h, mu, false);
    let sun = aerial.sun.xyz;
    let moon = aerial.moon.xyz;
    let nu_sun = dot(view, sun);
    let nu_moon = dot(view, moon);
    var sun_sums = LightSums(vec3f(0.0), vec3f(0.0), vec3f(0.0));
    var moon_sums = LightSums(vec3f(0.0), vec3f(0.0), vec3f(0.0));
    var tau = vec3f(0.0);
    var start = 0.0;
    for (var k = 0u; k < aerial.slices; k++) {
        // The segment from the last slice to this one, stopped at the ground or the top.
        let end = min(aerial_slice_distance(aerial, k), tmax);
        let dt = max(end - start, 0.0) / f32(SLICE_STEPS);
        for (var i = 0u; i < SLICE_STEPS; i++) {
            let t = start + (f32(i) + 0.5) * dt;
            let q = ray_point(r, h, mu, t);
            let m = medium_at(p, q.h);
            let tr = exp(-tau) * step_weight(m.extinction, dt);
            add_light(&sun_sums, r, mu, t, q, m, tr, sun, nu_sun);
            if (aerial.moon.w > 0.0) {
                add_light(&moon_sums, r, mu, t, q, m, tr, moon, nu_moon);
            }
            tau += m.extinction * dt;
        }
        start = max(start, end);
        let inscatter = with_phases(sun_sums, view, sun) + aerial.moon.w * with_phases(moon_sums, view, moon);
        store(texel, k, inscatter, exp(-tau));
    }
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= aerial.size || id.y >= aerial.size) {
        return;
    }
    let view = panorama_direction(aerial.mu_horizon, id.xy, vec2u(aerial.size, aerial.size));
    if (AERIAL_METHOD == 0u) {
        hoffman(id.xy, view);
    } else {
        physical(id.xy, view);
    }
}
