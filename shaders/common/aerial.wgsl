// Aerial perspective for the host's shaders: the light between the viewer and a point of the
// scene, from the volume frame/aerial.wgsl writes when the sky changes. Include this file, bind
// SkyRenderer::aerial_bind_group() (its layout: aerial_bind_group_layout()) and call
//   apply_aerial_perspective(aerial, aerial_inscatter, aerial_transmittance, aerial_sampler,
//                            color, direction, distance)
// with the direction in the sky's (east, up, north) axes and the distance in metres; `color` in
// the exposed unit of everything skydome hands a host (radiance times the exposure, as
// SkyLighting's values and the dome's HDR pixels). Mirror:
// src/frame/aerial.rs, where the layout is explained.
#include "common/panorama.wgsl"

// Keep in sync with `AerialParams` in src/frame/aerial.rs.
struct AerialParams {
    // The sun's and the moon's directions; moon.w is its irradiance over the sun's.
    sun: vec4f,
    moon: vec4f,
    // The viewer's horizon (zenith cosine), where the direction map splits sky from ground.
    mu_horizon: f32,
    // Directions per side of a slice, and slices.
    size: u32,
    slices: u32,
    // The last slice's distance, m.
    distance: f32,
}

// The distance of slice k: quadratic in k, so that slices crowd near the viewer.
fn aerial_slice_distance(a: AerialParams, k: u32) -> f32 {
    let x = f32(k + 1u) / f32(a.slices);
    return a.distance * x * x;
}

struct AerialLight {
    inscatter: vec3f,
    transmittance: vec3f,
}

// One slice's light in `view`: a bilinear fetch inside the slice's rows.
fn aerial_fetch(a: AerialParams, inscatter: texture_2d<f32>, transmittance: texture_2d<f32>, s: sampler, uv: vec2f, k: u32) -> AerialLight {
    let v = (f32(k) + uv.y) / f32(a.slices);
    let at = vec2f(uv.x, v);
    return AerialLight(textureSampleLevel(inscatter, s, at, 0.0).rgb, textureSampleLevel(transmittance, s, at, 0.0).rgb);
}

// The light between the viewer and the point `distance` m away along `view`: linear in the
// distance between the two slices around it (from nothing at d = 0 before the first: the light
// of a short path grows with its length); beyond the last slice, the last slice's.
fn aerial_light(a: AerialParams, inscatter: texture_2d<f32>, transmittance: texture_2d<f32>, s: sampler, view: vec3f, distance: f32) -> AerialLight {
    let uv = panorama_uv(a.mu_horizon, panorama_rows(a.mu_horizon, a.size), view, a.size);
    let x = sqrt(clamp(distance / a.distance, 0.0, 1.0)) * f32(a.slices);
    if (x <= 1.0) {
        let t = clamp(distance / aerial_slice_distance(a, 0u), 0.0, 1.0);
        let first = aerial_fetch(a, inscatter, transmittance, s, uv, 0u);
        return AerialLight(first.inscatter * t, mix(vec3f(1.0), first.transmittance, t));
    }
    let k0 = min(u32(x) - 1u, a.slices - 2u);
    let k1 = k0 + 1u;
    let d0 = aerial_slice_distance(a, k0);
    let t = clamp((distance - d0) / (aerial_slice_distance(a, k1) - d0), 0.0, 1.0);
    let l0 = aerial_fetch(a, inscatter, transmittance, s, uv, k0);
    let l1 = aerial_fetch(a, inscatter, transmittance, s, uv, k1);
    return AerialLight(mix(l0.inscatter, l1.inscatter, t), mix(l0.transmittance, l1.transmittance, t));
}

// An object's colour as seen through the air: color · T + the air's light in front of it.
fn apply_aerial_perspective(a: AerialParams, inscatter: texture_2d<f32>, transmittance: texture_2d<f32>, s: sampler, color: vec3f, view: vec3f, distance: f32) -> vec3f {
    let l = aerial_light(a, inscatter, transmittance, s, view, distance);
    return color * l.transmittance + l.inscatter;
}
