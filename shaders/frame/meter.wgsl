// The sky's light for the scene, metered on the GPU from the same sky the dome draws, so that an
// atmosphere change costs only GPU work: the ambient light of clouds and ground (the sky's
// horizontal irradiance over π), the sunlight and moonlight after the atmosphere, ln fEx straight
// up (the clouds' air), and the auto exposure, the mean radiance of five directions mapped to
// KEY. Mirror: `SceneLight::new` (src/frame/uniforms.rs) with `exposure`
// (src/frame/exposure.rs), on the f64 model. One invocation; src/render/sky.rs copies the
// result into the dome's uniform.
#include "common/shading.wgsl"

// Keep in sync with `MeterParams` in src/passes/frame/meter.rs.
struct MeterParams {
    sun: vec4f,
    moon: vec4f,
    probes: array<vec4f, 5>,
    colour: mat3x3f,
    compensation: f32,
    auto_exposure: u32,
    night_glow: vec4f,
    hosek_wilkie: array<vec4f, 12>,
}

// From src/frame/exposure.rs (pipeline constants, one source).
override KEY: f32;
override NIGHT_FLOOR: f32;
override FIXED_EXPOSURE: f32;

@group(0) @binding(0) var<uniform> atmosphere: AtmosphereParams;
@group(0) @binding(1) var sky_slice: texture_2d<f32>;
@group(0) @binding(2) var<uniform> meter: MeterParams;
@group(0) @binding(3) var<storage, read_write> light: SkyLight;

// The air's light in `view` (no sun disk, no clouds) with the night sky's glow, as the dome
// takes it.
fn air_light(f: FrameParams, view: vec3f) -> vec3f {
    var s: SliceSky;
    if (SKY_METHOD == 0u) {
        s = slice_sky(f, atmosphere, sky_slice, view);
    } else {
        s = pixel_sky(f, atmosphere, sky_slice, view);
    }
    return s.inscatter + night_glow(f, view) * s.extinction;
}

@compute @workgroup_size(1)
fn main() {
    var f: FrameParams;
    f.sun = meter.sun;
    f.moon = meter.moon;
    f.night_glow = meter.night_glow;
    f.hosek_wilkie = meter.hosek_wilkie;
    var sum = 0.0;
    var ring = vec3f(0.0);
    for (var i = 0u; i < 5u; i++) {
        let l = air_light(f, meter.probes[i].xyz);
        sum += (l.r + l.g + l.b) / 3.0;
        if (i > 0u) {
            ring += l / 4.0;
        }
    }
    var exposure = meter.compensation * FIXED_EXPOSURE;
    if (meter.auto_exposure == 1u) {
        exposure = meter.compensation * KEY / max(sum / 5.0, NIGHT_FLOOR);
    }
    // The ambient light is the sky's irradiance on a horizontal surface over π, from the
    // probes: the cap within 45° of the zenith and the ring below it each weigh half of the
    // cosine (a uniform sky gives its own radiance back; a sunset's bright horizon counts).
    // At the zenith the air's radiance is its in-scattered light (no ground).
    let air = pixel_air(f, atmosphere, sky_slice, vec3f(0.0, 1.0, 0.0));
    light.ambient = vec4f(0.5 * air.radiance + 0.5 * ring, 0.0);
    light.sun = vec4f(air.sun_light, 0.0);
    light.moon = vec4f(air.moon_light, 0.0);
    light.ln_extinction_up = vec4f(air.ln_extinction, 0.0);
    light.colour = meter.colour;
    light.exposure = exposure;
}
