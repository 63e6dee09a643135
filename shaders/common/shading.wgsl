// What the dome's fragment shader adds to the sky of sky.wgsl: moon, ground, clouds, and
// the display transform. Mirror of src/frame/shading.rs, where the choices are explained
// (the display's functions: display.wgsl).
#include "common/sky.wgsl"
#include "common/physical.wgsl"
#include "common/preetham.wgsl"
#include "common/hosek_wilkie.wgsl"
#include "common/clouds.wgsl"
#include "common/noise.wgsl"
#include "common/panorama.wgsl"
#include "common/display.wgsl"
#include "common/stars.wgsl"

// Keep in sync with `FrameParams` in src/frame/uniforms.rs.
struct FrameParams {
    view_proj: mat4x4f,
    // Unit vectors (east, up, north); moon.w = its irradiance over the sun's (0: no moon).
    sun: vec4f,
    moon: vec4f,
    // The ambient light of clouds and ground: the sky's horizontal irradiance over π.
    ambient: vec4f,
    ground_albedo: vec4f,
    // The model's samples → white-balanced linear sRGB (src/colour): every colour that leaves.
    colour: mat3x3f,
    // Radiance → display: multiplier before the tone map.
    exposure: f32,
    cloud_height: f32,
    cloud_tile: f32,
    // Star brightness multiplier.
    star_brightness: f32,
    // A pixel's width and height in NDC (2/W, 2/H): what the stars' sprites are sized by.
    pixel_size: vec2f,
    moon_angular_radius: f32,
    // pcg_hash of the frame counter (the dither pattern's seed, hashed once on the CPU).
    dither_seed: u32,
    // Clip z over w the dome is drawn at: 1 (standard depth), 0 (reverse Z).
    far_depth: f32,
    // Texels around the horizon of the panorama (frame/panorama.wgsl).
    panorama_size: u32,
    // The largest value the target holds (65504 in half floats): OUTPUT_LINEAR clamps to it.
    linear_max: f32,
    // The panorama's row map (panorama_rows in common/panorama.wgsl).
    panorama_horizon: f32,
    panorama_sky: f32,
    panorama_ground: f32,
    // The sky's (east, up, north) axes → ICRS, where the star catalogue lies (astro.rs).
    icrs_from_enu: mat3x3f,
    // The night sky's own light at the zenith; w = (R/(R + h))² of its layer
    // (src/frame/night_glow.rs).
    night_glow: vec4f,
    // The planets: ICRS direction, w = irradiance at 550 nm; their 680 and 440 nm irradiance over
    // it, two planets to a vector (src/frame/uniforms.rs).
    planets: array<vec4f, 4>,
    planet_colours: array<vec4f, 2>,
    // SKY_METHOD 4: the four Hosek–Wilkie bands for the frame's sun (common/hosek_wilkie.wgsl).
    hosek_wilkie: array<vec4f, 12>,
    // ln fEx straight up, from the viewer to space: what the air in front of the clouds is
    // scaled from (compose). The GPU's dome reads it from the meter (SkyLight), as the ambient.
    ln_extinction_up: vec4f,
}

// Tone-mapped and dithered for an *Srgb target / linear radiance / tone-mapped for a plain
// unorm target (values already sRGB-encoded): Output in src/frame/uniforms.rs.
const OUTPUT_SRGB: u32 = 0u;
const OUTPUT_LINEAR: u32 = 1u;
const OUTPUT_UNORM: u32 = 2u;

// Which terms a pipeline computes, fixed when it is created (src/render/sky.rs picks them from
// the scene): software rasterisers run both sides of every branch, so a term a scene does not
// show (the moon by day, clouds at zero cover) must be compiled out to
// cost nothing.
override HAS_MOON: bool = true;
// The sun and moon disks: on in the sprites that draw them over the dome (frame/sprites.wgsl) and
// in the per-vertex dome; off in the dome's other pipelines and in the light probe (the host gets
// the sun and the moon as directional lights).
override HAS_DISKS: bool = true;
override HAS_CLOUDS: bool = true;
// Where the sky comes from: 0 the LUT slice (frame/sky_slice.wgsl), 1 the Hoffman model per
// pixel, 2 a per-pixel ray-march, 3 Preetham's model, 4 Hosek–Wilkie's (Method::shader_code). (PHYSICAL_LUT, the
// slice's tier, is in sky.wgsl.)
override SKY_METHOD: u32 = 0u;
// The per-pixel ray-march's steps (LutSettings::samples). A constant, not the uniform the bakes
// loop over: on lavapipe (Mesa 22.3) a fragment shader whose control flow depends on uniform
// values leaks host memory on every draw (1.6 MB a frame, found by `skydome soak`).
override MARCH_STEPS: u32 = 8u;
// The sun disk (off while the sun is below the horizon).
override HAS_SUN: bool = true;
// The air from the panorama (frame/panorama.wgsl) instead of per pixel (LUT methods).
override PANORAMA: bool = false;
// The cloud texture holds the frame's mix of the layers (clouds/shade.wgsl), not the layers.
override PREMIXED_CLOUDS: bool = false;
// The air is evaluated at the dome's vertices and interpolated (frame/sky_dome.wgsl; lut.per_vertex).
override VERTEX_AIR: bool = false;
// Measurement only (Terms in src/frame/uniforms.rs): the air and the display transform can be
// compiled out to time the rest of the frame without them.
override HAS_AIR: bool = true;
override HAS_DISPLAY: bool = true;
// What the target is written (OUTPUT_*: from its format, src/passes/frame/sky_dome.rs) and the
// tone map (TONE_*, common/display.wgsl): constants too, since a branch on a uniform costs
// both of its sides on a software rasteriser (the three tone maps and the sRGB encoding in
// every pixel).
override OUTPUT: u32 = OUTPUT_SRGB;
override TONE_MAP: u32 = 0u;

// Keep in sync with `SkyLight` in src/frame/uniforms.rs: the meter pass's output
// (frame/meter.wgsl), the light the sky gives the scene.
struct SkyLight {
    // The ambient light of clouds and ground: the sky's horizontal irradiance over π.
    ambient: vec4f,
    // Sunlight and moonlight after the atmosphere, Esun·fEx·visibility.
    sun: vec4f,
    moon: vec4f,
    // ln fEx straight up (FrameParams.ln_extinction_up).
    ln_extinction_up: vec4f,
    // Samples → linear sRGB, and the exposure: what every colour handed out is multiplied by
    // (exposed()).
    colour: mat3x3f,
    exposure: f32,
}

// The unit skydome hands out: colour × exposure.
fn exposed(light: SkyLight, radiance: vec3f) -> vec3f {
    return to_colour(light.colour, radiance * light.exposure);
}

const MOON_ALBEDO: f32 = 0.12;
const LIMB_DARKENING: f32 = 0.6;

// The moon's surface radiance where the view ray meets its disk, 0 elsewhere.
fn moon_disk(f: FrameParams, p: AtmosphereParams, view: vec3f) -> vec3f {
    if (!moon_covers(f, view)) {
        return vec3f(0.0);
    }
    let m = f.moon.xyz;
    let q = (view - m * dot(view, m)) / sin(f.moon_angular_radius);
    let normal = q - m * sqrt(max(1.0 - dot(q, q), 0.0));
    let lit = max(dot(normal, f.sun.xyz), 0.0);
    return p.sun_irradiance.rgb * (MOON_ALBEDO / PI) * lit;
}

// Whether `view` meets the moon's disk.
fn moon_covers(f: FrameParams, view: vec3f) -> bool {
    let c = dot(view, f.moon.xyz);
    return f.moon.w > 0.0 && c > 0.0 && 1.0 - c * c < sin(f.moon_angular_radius) * sin(f.moon_angular_radius);
}

// Limb darkening I(μ)/I(1) = 1 − u(1 − μ), normalised so the disk keeps the irradiance Esun.
fn limb_darkening(view: vec3f, sun: vec3f, angular_radius: f32) -> f32 {
    let chord = view - sun;
    let half = 2.0 * sin(0.5 * angular_radius);
    let r2 = clamp(dot(chord, chord) / (half * half), 0.0, 1.0);
    return (1.0 - LIMB_DARKENING * (1.0 - sqrt(1.0 - r2))) / (1.0 - LIMB_DARKENING / 3.0);
}

struct SliceSky {
    // fEx along the view ray, and its logarithm (for powers of it without pow).
    extinction: vec3f,
    ln_extinction: vec3f,
    // The sun's and the moon's light scattered into the view ray (phases and visibility in).
    inscatter: vec3f,
    // The sun's and the moon's transmitted light (times visibility), per unit irradiance.
    sun_transmittance: vec3f,
    moon_transmittance: vec3f,
}

fn slice_texel(slice: texture_2d<f32>, x: i32, row: i32) -> vec4f {
    return textureLoad(slice, vec2i(x, row), 0);
}

// The phase-free parts of light `light` (0 sun, 1 moon), azimuth slice a, view-axis texel x.
fn slice_parts(slice: texture_2d<f32>, p: AtmosphereParams, light: u32, a: i32, x: i32) -> array<vec3f, 3> {
    let row = 3 * (i32(light) * i32(p.azimuth_size) + a);
    var ms = vec3f(0.0);
    if (PHYSICAL_LUT) {
        ms = slice_texel(slice, x, row + 2).rgb;
    }
    return array<vec3f, 3>(slice_texel(slice, x, row).rgb, slice_texel(slice, x, row + 1).rgb, ms);
}

// The slice's light scattered into the view ray: sky_sample's interpolation (sky.wgsl) of the
// slice's texels i, i + 1 (weight t) and, for the physical tier, azimuth slices.
fn slice_light(p: AtmosphereParams, slice: texture_2d<f32>, light: u32, i: i32, t: f32, view: vec3f, dir: vec3f) -> vec3f {
    let az = azimuth_texels(p, view, dir);
    let a = i32(az.x);
    var parts = mix_parts(slice_parts(slice, p, light, a, i), slice_parts(slice, p, light, a, i + 1), t);
    if (PHYSICAL_LUT) {
        let next = mix_parts(slice_parts(slice, p, light, a + 1, i), slice_parts(slice, p, light, a + 1, i + 1), t);
        parts = mix_parts(parts, next, az.y);
    }
    return phase_parts(p, parts, view, dir);
}

// The sky of the sun and the moon from the slice (frame/sky_slice.wgsl): two texel pairs per
// quantity and no logarithms. CPU mirror: SkySlice::slice_sky in src/passes/frame/sky_slice.rs.
fn slice_sky(f: FrameParams, p: AtmosphereParams, slice: texture_2d<f32>, view: vec3f) -> SliceSky {
    let vt = view_texels(p, view);
    let i = i32(vt.x);
    let t = vt.y;
    let rows = slice_light_rows(p);
    let sun_light = slice_texel(slice, 0, rows);
    var s: SliceSky;
    s.ln_extinction = mix(slice_texel(slice, i, rows + 1), slice_texel(slice, i + 1, rows + 1), t).rgb;
    s.extinction = exp(s.ln_extinction);
    s.inscatter = slice_light(p, slice, 0u, i, t, view, f.sun.xyz);
    s.sun_transmittance = sun_light.rgb * sun_light.a;
    s.moon_transmittance = vec3f(0.0);
    if (HAS_MOON) {
        let moon_light = slice_texel(slice, 1, rows);
        s.inscatter += f.moon.w * slice_light(p, slice, 1u, i, t, view, f.moon.xyz);
        s.moon_transmittance = moon_light.rgb * moon_light.a * f.moon.w;
    }
    return s;
}

// The Hoffman model per pixel, no LUT (SKY_METHOD 1).
fn hoffman_light(p: AtmosphereParams, view: vec3f, dir: vec3f, ground: bool) -> vec3f {
    let chord = view - dir;
    let ph = phases(p, 0.5 * dot(chord, chord));
    let parts = inscatter_parts(p, view.y, ground, dir.y);
    return sun_visibility_at(p, dir.y) * (parts.rayleigh * ph.x + parts.mie * ph.y);
}

// Single scattering ray-marched per pixel, no LUT (SKY_METHOD 2); `dummy` stands in for the
// tables march_view does not read in its direct mode.
fn raymarch_light(p: AtmosphereParams, dummy: texture_2d<f32>, view: vec3f, dir: vec3f, ground: bool) -> PhysicalParts {
    let chord = view - dir;
    let ph = phases(p, 0.5 * dot(chord, chord));
    let nu = 1.0 - 0.5 * dot(chord, chord);
    var parts = march_view(p, dummy, dummy, dummy, false, p.viewer_radius, p.viewer_altitude, view.y, ground, dir.y, nu, MARCH_STEPS, true);
    parts.rayleigh = p.sun_irradiance.rgb * (parts.rayleigh * ph.x + parts.mie * ph.y);
    return parts;
}

// The per-pixel methods' SliceSky: the sky from the model, the transmittances from the Hoffman
// model except for the ray-march, which has its own along the view.
fn pixel_sky(f: FrameParams, p: AtmosphereParams, dummy: texture_2d<f32>, view: vec3f) -> SliceSky {
    let ground = view.y < p.mu_horizon;
    var s: SliceSky;
    s.extinction = extinction_view(p, view.y, ground);
    s.sun_transmittance = extinction_sun(p, f.sun.y) * sun_visibility_at(p, f.sun.y);
    s.moon_transmittance = vec3f(0.0);
    if (HAS_MOON) {
        s.moon_transmittance = extinction_sun(p, f.moon.y) * sun_visibility_at(p, f.moon.y) * f.moon.w;
    }
    if (SKY_METHOD == 1u) {
        s.inscatter = hoffman_light(p, view, f.sun.xyz, ground);
        if (HAS_MOON) {
            s.inscatter += f.moon.w * hoffman_light(p, view, f.moon.xyz, ground);
        }
    } else if (SKY_METHOD == 2u) {
        let sun = raymarch_light(p, dummy, view, f.sun.xyz, ground);
        let r = p.viewer_radius;
        let h = p.viewer_altitude;
        s.inscatter = sun.rayleigh;
        s.extinction = sun.transmittance;
        s.sun_transmittance = sun_light(p, dummy, r, h, f.sun.y, MARCH_STEPS, true);
        if (HAS_MOON) {
            s.inscatter += f.moon.w * raymarch_light(p, dummy, view, f.moon.xyz, ground).rayleigh;
            s.moon_transmittance = sun_light(p, dummy, r, h, f.moon.y, MARCH_STEPS, true) * f.moon.w;
        }
    } else if (ground) {
        // Below the horizon the analytic fits have no meaning: the Hoffman model's air instead.
        s.inscatter = hoffman_light(p, view, f.sun.xyz, ground);
    } else if (SKY_METHOD == 3u) {
        s.inscatter = preetham_sky(p.turbidity, view, f.sun.xyz);
    } else {
        s.inscatter = hosek_wilkie_sky(f.hosek_wilkie, view, f.sun.xyz);
    }
    s.ln_extinction = log(max(s.extinction, vec3f(1e-37)));
    return s;
}

// The air's part of a pixel: what lies in front of the sun disk, the moon, the stars and the
// clouds, and the light that reaches them. The renderer takes it from the panorama
// (frame/panorama.wgsl, the LUT methods) or evaluates it per pixel (pixel_air).
struct Air {
    // Light scattered into the view ray, plus the lit ground where the ray meets it.
    radiance: vec3f,
    // ln fEx along the view ray. The panorama leaves it out (zero) where nothing reads it: only
    // the disks do (HAS_DISKS), the clouds' air is scaled from the zenith's.
    ln_extinction: vec3f,
    // The clouds' forward lobe towards the sun: phase_henyey_greenstein(·, CLOUD_G).
    cloud_phase: f32,
    // Sunlight and moonlight after the atmosphere, Esun·fEx·visibility (W/m²/nm).
    sun_light: vec3f,
    moon_light: vec3f,
}

// Asymmetry of the clouds' single-scattering lobe (the silver lining).
const CLOUD_G: f32 = 0.6;

// The moonless night sky's own light in `view` above the air (airglow and faint stars, brighter
// towards the horizon by van Rhijn's factor); 0 below the horizon. Mirror: night_glow::glow.
fn night_glow(f: FrameParams, view: vec3f) -> vec3f {
    let van_rhijn = inverseSqrt(1.0 - f.night_glow.w * (1.0 - view.y * view.y));
    return select(vec3f(0.0), f.night_glow.rgb * van_rhijn, view.y >= 0.0);
}

// The Air of a SliceSky: its light, with the night sky's glow through its extinction; the
// ground, where the ray meets it, is a Lambert surface lit by the sun and the moon after
// extinction and by the sky (f.ambient).
fn air_from_sky(f: FrameParams, p: AtmosphereParams, s: SliceSky, view: vec3f) -> Air {
    var a: Air;
    a.sun_light = p.sun_irradiance.rgb * s.sun_transmittance;
    a.moon_light = p.sun_irradiance.rgb * s.moon_transmittance;
    a.radiance = s.inscatter + night_glow(f, view) * s.extinction;
    if (view.y < p.mu_horizon) {
        let lit = a.sun_light * max(f.sun.y, 0.0) + a.moon_light * max(f.moon.y, 0.0);
        a.radiance += f.ground_albedo.rgb / PI * (lit + PI * f.ambient.rgb) * s.extinction;
    }
    a.ln_extinction = s.ln_extinction;
    let chord = view - f.sun.xyz;
    a.cloud_phase = phase_henyey_greenstein(0.5 * dot(chord, chord), CLOUD_G);
    return a;
}

// The air evaluated for this pixel: from the slice (LUT methods) or the model (per-pixel ones).
fn pixel_air(f: FrameParams, p: AtmosphereParams, slice: texture_2d<f32>, view: vec3f) -> Air {
    if (!HAS_AIR) {
        // Measurement only (Terms::air off): a constant air that keeps the rest of the frame.
        var a: Air;
        a.radiance = vec3f(0.05);
        a.ln_extinction = vec3f(-0.2);
        a.cloud_phase = 0.1;
        a.sun_light = p.sun_irradiance.rgb * 0.8;
        a.moon_light = vec3f(0.0);
        return a;
    }
    var s: SliceSky;
    if (SKY_METHOD == 0u) {
        s = slice_sky(f, p, slice, view);
    } else {
        s = pixel_sky(f, p, slice, view);
    }
    return air_from_sky(f, p, s, view);
}

// The air in `view` from the panorama: the radiance times the exposure it was baked for with the
// clouds' phase, ln fEx where the disks need it (HAS_DISKS: the sprites', not the dome's: a
// filtered fetch a pixel less), and the lights the meter measured.
fn panorama_air(f: FrameParams, p: AtmosphereParams, radiance: texture_2d<f32>, ln_extinction: texture_2d<f32>, s: sampler, light: SkyLight, view: vec3f) -> Air {
    let rows = vec3f(f.panorama_horizon, f.panorama_sky, f.panorama_ground);
    let uv = panorama_uv(p.mu_horizon, rows, view, f.panorama_size);
    let a = textureSampleLevel(radiance, s, uv, 0.0);
    var air: Air;
    air.radiance = a.rgb * (1.0 / light.exposure);
    air.cloud_phase = a.a;
    if (HAS_DISKS) {
        air.ln_extinction = textureSampleLevel(ln_extinction, s, uv, 0.0).rgb;
    }
    air.sun_light = light.sun.rgb;
    air.moon_light = light.moon.rgb;
    return air;
}

// The frame's parameters with the meter's light (frame/meter.wgsl): its ambient, its ln fEx
// straight up and its exposure.
fn metered(f: FrameParams, light: SkyLight) -> FrameParams {
    var m = f;
    m.ambient = light.ambient;
    m.ln_extinction_up = light.ln_extinction_up;
    m.exposure = light.exposure;
    return m;
}

// The dome's air in `view`: from the panorama (PANORAMA) or evaluated here.
fn dome_air(f: FrameParams, p: AtmosphereParams, slice: texture_2d<f32>, radiance: texture_2d<f32>, ln_extinction: texture_2d<f32>, s: sampler, light: SkyLight, view: vec3f) -> Air {
    if (PANORAMA && HAS_AIR) {
        return panorama_air(f, p, radiance, ln_extinction, s, light, view);
    }
    return pixel_air(f, p, slice, view);
}

// compose() with the clouds from this frame's mix (PREMIXED_CLOUDS) or from the layers.
fn dome_compose(f: FrameParams, p: AtmosphereParams, cp: CloudParams, layers: texture_2d<f32>, mixed: texture_2d<f32>, s: sampler, view: vec3f, air: Air) -> Composed {
    if (PREMIXED_CLOUDS) {
        return compose(f, p, cp, mixed, s, view, air);
    }
    return compose(f, p, cp, layers, s, view, air);
}

struct Composed {
    // The pixel's radiance, the stars left out.
    radiance: vec3f,
    // What a star's radiance above the air adds to it per unit (the air's transmittance, under
    // the clouds' and the moon's cover): the star sprites' (frame/sprites.wgsl).
    star_gain: vec3f,
}

// The pixel: the air, what lies behind it (the sun disk, limb-darkened, and the moon; the
// ground is in the air's radiance), and the clouds in front; the stars are drawn over it as
// sprites, through star_gain.
fn compose(f: FrameParams, p: AtmosphereParams, cp: CloudParams, clouds_tex: texture_2d<f32>, clouds_sampler: sampler, view: vec3f, air: Air) -> Composed {
    var total = air.radiance;
    let transmittance = exp(air.ln_extinction);
    var star_gain = vec3f(0.0);
    if (view.y >= p.mu_horizon && HAS_DISKS) {
        var behind = vec3f(0.0);
        if (HAS_SUN) {
            let chord = view - f.sun.xyz;
            let half = sin(0.5 * p.sun_angular_radius);
            if (dot(chord, chord) <= 4.0 * half * half) {
                behind = sun_disk_radiance(p) * limb_darkening(view, f.sun.xyz, p.sun_angular_radius);
            }
        }
        star_gain = transmittance;
        if (HAS_MOON) {
            behind += moon_disk(f, p, view);
            // The moon hides the stars behind it.
            star_gain = select(transmittance, vec3f(0.0), moon_covers(f, view));
        }
        if (HAS_SUN || HAS_MOON) {
            total += behind * transmittance;
        }
    }
    // Clouds on a plane cloud_height above the viewer; no pinching at the zenith, faded towards
    // the horizon where the plane recedes to a line.
    if (HAS_CLOUDS && view.y > 0.0) {
        let uv = view.xz / view.y * (f.cloud_height / f.cloud_tile);
        var edge: f32;
        if (PREMIXED_CLOUDS) {
            edge = textureSampleLevel(clouds_tex, clouds_sampler, uv, 0.0).r;
        } else {
            edge = cloud_edge(cloud_noise_filtered(clouds_tex, clouds_sampler, cp, uv), cp.cover);
        }
        let coverage = coverage_beyond_edge(edge, cp.sharpness);
        let tau = cp.thickness * coverage;
        // e^(−τ/2) squared is e^(−τ): the opacity (cloud_opacity) and the escape term share it.
        let half_transmit = exp(-0.5 * tau);
        let opacity = 1.0 - half_transmit * half_transmit;
        let alpha = opacity * smoothstep(0.02, 0.2, view.y);
        // Sunlight through the cloud's edge with a forward lobe (silver lining), plus light
        // scattered many times inside it, plus the sky's light from above. The moon lights them
        // through its diffuse part only (its forward lobe is faint).
        let diffuse = opacity / (8.0 * PI);
        let cloud = air.sun_light * (air.cloud_phase * half_transmit + diffuse) + air.moon_light * diffuse
            + 0.8 * f.ambient.rgb;
        // The share of the air in front of the cloud: the cloud's height over HR (above the
        // horizon the air's radiance is its in-scattered light). Its extinction is that share of
        // the zenith's, along the slant 1/y to the plane the clouds are mapped on.
        let front = min(f.cloud_height / p.rayleigh_height, 1.0);
        let slant = front / max(view.y, 1e-6);
        let lit = cloud * exp(slant * f.ln_extinction_up.rgb) + air.radiance * front;
        total = mix(total, lit, alpha);
        star_gain *= 1.0 - alpha;
    }
    return Composed(total, star_gain);
}

// The display value, linear, dithered by ±1 step of its sRGB encoding: what an *Srgb target
// stores as given (it encodes on writing), and a plain unorm target gets encoded here. The dither
// is added in linear terms, scaled by srgb_step, so an *Srgb target costs no sRGB encoding and
// decoding per pixel.
fn display_linear(f: FrameParams, radiance: vec3f, pixel: vec2u) -> vec3f {
    let colour = to_colour(f.colour, radiance * f.exposure);
    if (!HAS_DISPLAY) {
        return colour;
    }
    let shown = tone_map(colour, TONE_MAP);
    return clamp(shown + dither(pixel, f.dither_seed) * srgb_step(shown), vec3f(0.0), vec3f(1.0));
}

// What the target is written for `radiance` at `pixel`, in the space it blends in.
fn target_value(f: FrameParams, radiance: vec3f, pixel: vec2u) -> vec3f {
    if (OUTPUT == OUTPUT_LINEAR) {
        // An HDR target gets the exposed colour (linear sRGB × exposure), the unit of everything
        // skydome hands a host (SkyLighting, the aerial volume): mid-grey near 0.18 by day and
        // by night alike, so a night sky keeps its 11 bits in a half float.
        // Clamped to what the target holds: the sun's disk would overflow a half float.
        return min(to_colour(f.colour, radiance * f.exposure), vec3f(f.linear_max));
    }
    let shown = display_linear(f, radiance, pixel);
    if (OUTPUT == OUTPUT_UNORM) {
        return linear_to_srgb(shown);
    }
    return shown;
}
