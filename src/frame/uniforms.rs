//! The dome pass's per-frame uniforms.

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};

use crate::colour::ToneMap;
use crate::lut::Method;
use crate::model::geometry::direction;
use crate::model::hosek_wilkie;
use crate::model::SkyModel;
use crate::scene::SkyParams;

use super::display::{columns, physical_from_exposed, Display};
use super::exposure::{exposure, lights, METER_PROBES, MOON_ANGULAR_RADIUS};
use super::SkyView;

/// What the fragment shader hands the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Tone-mapped and dithered, for a `*Srgb` target.
    Srgb = 0,
    /// Radiance × exposure, for an HDR (float) target.
    Linear = 1,
    /// Tone-mapped, dithered and sRGB-encoded, for a plain `*Unorm` target.
    Unorm = 2,
}

impl Output {
    /// The output a target format needs.
    #[must_use]
    pub fn for_format(format: wgpu::TextureFormat) -> Self {
        if format.is_srgb() {
            Self::Srgb
        } else if matches!(
            format,
            wgpu::TextureFormat::Rgba16Float
                | wgpu::TextureFormat::Rgba32Float
                | wgpu::TextureFormat::Rg11b10Ufloat
        ) {
            Self::Linear
        } else {
            Self::Unorm
        }
    }
}

/// Keep in sync with `FrameParams` in `shaders/common/shading.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameParams {
    /// (east, up, north) directions → clip space ([`SkyView::clip_from_enu`]).
    pub view_proj: [[f32; 4]; 4],
    /// Sun direction (w unused).
    pub sun: [f32; 4],
    /// Moon direction, w = its irradiance over the sun's (0: none).
    pub moon: [f32; 4],
    /// The ambient light (the sky's horizontal irradiance over π, from the meter's probes). The
    /// GPU renderer's dome reads it,
    /// and the exposure, from the meter pass instead (`SkyLight`, `shaders/frame/meter.wgsl`);
    /// the CPU mirror fills both here from its f64 model.
    pub ambient: [f32; 4],
    /// Ground albedo.
    pub ground_albedo: [f32; 4],
    /// The model's samples → white-balanced linear sRGB, by columns (w unused):
    /// [`super::display::Display::colour`].
    pub colour: [[f32; 4]; 3],
    /// Radiance multiplier before the tone map.
    pub exposure: f32,
    /// Cloud plane height, m.
    pub cloud_height: f32,
    /// Cloud texture span, m.
    pub cloud_tile: f32,
    /// Star brightness multiplier.
    pub star_brightness: f32,
    /// A pixel's width and height in NDC, `2/W` and `2/H` ([`SkyView::viewport`]): what the
    /// stars' sprites are sized by.
    pub pixel_size: [f32; 2],
    /// Moon angular radius, rad.
    pub moon_angular_radius: f32,
    /// `pcg_hash` of the frame counter: the dither pattern's seed.
    pub dither_seed: u32,
    /// Clip-space depth the sky is drawn at, over w: 1 (the far plane) for a standard depth
    /// range, 0 under reverse Z.
    pub far_depth: f32,
    /// Texels around the horizon of the panorama (`lut.panorama`).
    pub panorama_size: u32,
    /// The largest value the target holds ([`largest_value`]): an HDR target's exposed colour is
    /// clamped to it, so the sun's disk stays finite in half floats.
    pub linear_max: f32,
    /// The panorama's row map for the viewer's horizon ([`super::panorama::row_constants`]):
    /// the horizon's pseudo-elevation, and the sky's and the ground's scales.
    pub panorama_horizon: f32,
    /// See `panorama_horizon`.
    pub panorama_sky: f32,
    /// See `panorama_horizon`.
    pub panorama_ground: f32,
    /// Padding to the matrix's 16-byte alignment.
    pub _pad: [f32; 2],
    /// The sky's (east, up, north) axes → ICRS, by columns (w unused): where the star catalogue
    /// lies ([`crate::astro::enu_from_icrs`], transposed).
    pub icrs_from_enu: [[f32; 4]; 3],
    /// The night sky's own light at the zenith, W·m⁻²·sr⁻¹·nm⁻¹, and w = `(R/(R + h))²` of its
    /// layer ([`super::night_glow`]).
    pub night_glow: [f32; 4],
    /// The planets ([`SkyParams::planets`]): ICRS direction, w = irradiance at 550 nm
    /// (W·m⁻²·nm⁻¹ above the air).
    pub planets: [[f32; 4]; 4],
    /// Their 680 and 440 nm irradiance over the 550 nm one, two planets to a vector.
    pub planet_colours: [[f32; 4]; 2],
    /// [`Method::HosekWilkie`](crate::lut::Method::HosekWilkie): its bands for the frame's
    /// sun ([`crate::model::hosek_wilkie::packed`]); zeros for the other methods.
    pub hosek_wilkie: [[f32; 4]; 12],
    /// ln fEx straight up, from the viewer to space (w unused): the air in front of the clouds
    /// is scaled from it. The GPU renderer's dome reads it from the meter pass, as the ambient.
    pub ln_extinction_up: [f32; 4],
}

/// Byte size of [`FrameParams`].
pub const FRAME_PARAMS_SIZE: usize = 608;
const _: () = assert!(size_of::<FrameParams>() == FRAME_PARAMS_SIZE);
const _: () = assert!(offset_of!(FrameParams, sun) == 64);
const _: () = assert!(offset_of!(FrameParams, colour) == 128);
const _: () = assert!(offset_of!(FrameParams, exposure) == 176);
const _: () = assert!(offset_of!(FrameParams, pixel_size) == 192);
const _: () = assert!(offset_of!(FrameParams, dither_seed) == 204);
const _: () = assert!(offset_of!(FrameParams, far_depth) == 208);
const _: () = assert!(offset_of!(FrameParams, icrs_from_enu) == 240);

/// Keep in sync with `SkyLight` in `shaders/frame/meter.wgsl`: the meter pass's output, the light
/// the sky gives the scene. The dome reads it; a host may bind it too
/// ([`crate::SkyRenderer::meter_buffer`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SkyLight {
    /// The ambient light of clouds and ground, W·m⁻²·sr⁻¹·nm⁻¹: the sky's horizontal
    /// irradiance over π from the meter's probes (w unused).
    pub ambient: [f32; 4],
    /// Sunlight at the viewer after the atmosphere, Esun·fEx·visibility, W·m⁻²·nm⁻¹ (w unused).
    pub sun: [f32; 4],
    /// Moonlight at the viewer likewise (0 without a moon).
    pub moon: [f32; 4],
    /// ln fEx straight up, from the viewer to space (w unused): what the air in front of the
    /// clouds is scaled from.
    pub ln_extinction_up: [f32; 4],
    /// The colour matrix by columns (the model's samples → white-balanced linear sRGB).
    pub colour: [[f32; 4]; 3],
    /// The display exposure (radiance multiplier before the tone map).
    pub exposure: f32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad: [f32; 3],
}
const _: () = assert!(size_of::<SkyLight>() == 128);

impl SkyLight {
    /// The matrix from a colour this light exposed back to the model's samples in physical
    /// units ([`physical_from_exposed`]).
    #[must_use]
    pub fn physical(&self) -> glam::DMat3 {
        physical_from_exposed(&self.colour, self.exposure)
    }
}

/// The parts of the frame uniforms that depend only on the scene (not on camera or frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneLight {
    /// Sun direction.
    pub sun: [f64; 3],
    /// Moon direction and irradiance ratio, 0 if none.
    pub moon: ([f64; 3], f64),
    /// The ambient light: the sky's horizontal irradiance over π, from the meter's probes.
    pub ambient: [f64; 3],
    /// ln fEx straight up, from the viewer to space.
    pub ln_extinction_up: [f64; 3],
    /// Exposure multiplier.
    pub exposure: f64,
    /// The colour matrix (`render.white_balance`): the model's samples → linear sRGB.
    pub colour: glam::DMat3,
    /// Hosek–Wilkie's bands for the sun (the frame uniforms' `hosek_wilkie`), made once per scene.
    pub hosek_wilkie: [[f32; 4]; 12],
}

impl SceneLight {
    /// The sun and the moon of `params`, with no sky light yet (ambient, the air straight up
    /// and the exposure zero):
    /// what the GPU renderer knows on the CPU, where the meter pass measures the rest.
    #[must_use]
    pub fn geometry(params: &SkyParams) -> Self {
        let (sun, moon) = lights(params);
        // No moon: one below the horizon, with no light.
        let moon = moon.unwrap_or(([0.0, -1.0, 0.0], 0.0));
        Self {
            sun,
            moon,
            ambient: [0.0; 3],
            ln_extinction_up: [0.0; 3],
            exposure: 0.0,
            colour: Display::for_scene(params).colour,
            hosek_wilkie: hosek_wilkie_uniform(params, sun),
        }
    }

    /// Computes the lights and the exposure from the f64 model of the scene's method
    /// ([`crate::lut::for_method`]).
    #[must_use]
    pub fn new(params: &SkyParams, model: &dyn SkyModel) -> Self {
        let Self {
            sun,
            moon,
            colour,
            hosek_wilkie,
            ..
        } = Self::geometry(params);
        let sky = |(z, a): (f64, f64)| {
            let view = direction(z.to_radians(), a.to_radians());
            let (day, night) = (model.sample(view, sun), model.sample(view, moon.0));
            let glow = super::night_glow::seen(params, view, day.extinction);
            let light = std::array::from_fn::<f64, 3, _>(|c| {
                day.inscatter[c] + moon.1 * night.inscatter[c] + glow[c]
            });
            (light, day.extinction)
        };
        // The sky's irradiance on a horizontal surface over π: the zenith's cap and the ring of
        // the meter's low probes each weigh half of the cosine (`meter.wgsl`). The first probe
        // is the zenith, whose extinction the clouds' air is scaled from.
        let [(zenith, up), ring @ ..] = METER_PROBES.map(sky);
        Self {
            sun,
            moon,
            ambient: std::array::from_fn(|c| {
                0.5 * zenith[c] + 0.5 * ring.iter().map(|(l, _)| l[c]).sum::<f64>() / 4.0
            }),
            ln_extinction_up: up.map(|e| e.max(1e-300).ln()),
            exposure: exposure(params, model),
            colour,
            hosek_wilkie,
        }
    }
}

/// The largest finite value a float target holds: 65504 in half floats, 65024 in
/// `Rg11b10Ufloat`. The sun's disk, exposed, reaches 10⁵ or more by day (its radiance is 10⁶
/// times the sky's), past which a half float turns to infinity, and a host's bloom or
/// average turns that into NaN.
#[must_use]
pub fn largest_value(format: wgpu::TextureFormat) -> f32 {
    match format {
        wgpu::TextureFormat::Rgba16Float => half::f16::MAX.to_f32(),
        wgpu::TextureFormat::Rg11b10Ufloat => 65024.0,
        _ => f32::MAX,
    }
}

impl FrameParams {
    /// The uniforms for a frame.
    #[must_use]
    pub fn new(
        params: &SkyParams,
        light: &SceneLight,
        view: &SkyView,
        output: Output,
        frame: u32,
    ) -> Self {
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        let r = &params.render;
        let planets = params
            .planets
            .map(|p| (p.direction, crate::stars::irradiance(p.magnitude, p.bv)));
        let rows = super::panorama::row_constants(crate::model::geometry::viewer_horizon(&params.atmosphere), r.lut.panorama);
        let exposure = match output {
            // HDR targets get radiance: the exposure is the caller's business there.
            Output::Linear => 1.0,
            _ => light.exposure as f32,
        };
        Self {
            view_proj: view.clip_from_enu.to_cols_array_2d(),
            sun: v4(light.sun, 0.0),
            moon: v4(light.moon.0, light.moon.1),
            ambient: v4(light.ambient, 0.0),
            ground_albedo: v4(params.atmosphere.ground_albedo, 0.0),
            colour: columns(&light.colour),
            exposure,
            cloud_height: r.cloud_height,
            cloud_tile: r.cloud_tile,
            pixel_size: view.viewport.map(|n| 2.0 / n.max(1) as f32),
            star_brightness: r.star_brightness,
            moon_angular_radius: MOON_ANGULAR_RADIUS as f32,
            dither_seed: crate::noise::pcg_hash(frame),
            far_depth: 1.0,
            panorama_size: r.lut.panorama,
            linear_max: f32::MAX,
            panorama_horizon: rows[0] as f32,
            panorama_sky: rows[1] as f32,
            panorama_ground: rows[2] as f32,
            _pad: [0.0; 2],
            icrs_from_enu: columns(&params.enu_from_icrs.transpose()),
            night_glow: night_glow_uniform(params),
            planets: planets.map(|(d, e)| [d.x as f32, d.y as f32, d.z as f32, e[1] as f32]),
            planet_colours: {
                let ratio = |k: usize| planets[k].1.map(|e| (e / planets[k].1[1]) as f32);
                let (a, b, c, d) = (ratio(0), ratio(1), ratio(2), ratio(3));
                [[a[0], a[2], b[0], b[2]], [c[0], c[2], d[0], d[2]]]
            },
            hosek_wilkie: light.hosek_wilkie,
            ln_extinction_up: v4(light.ln_extinction_up, 0.0),
        }
    }
}

/// [`SceneLight::hosek_wilkie`]: the bands for the scene's `sun` where the sky is
/// [`Method::HosekWilkie`]'s, zeros otherwise.
fn hosek_wilkie_uniform(params: &SkyParams, sun: [f64; 3]) -> [[f32; 4]; 12] {
    if params.render.lut.method == Method::HosekWilkie {
        hosek_wilkie::packed(&params.atmosphere, sun[1].clamp(-1.0, 1.0).asin())
    } else {
        [[0.0; 4]; 12]
    }
}

/// `night_glow` of [`FrameParams`] and the meter's parameters: the zenith's radiance and the
/// layer's `(R/(R + h))²`.
#[must_use]
pub fn night_glow_uniform(params: &SkyParams) -> [f32; 4] {
    let z = super::night_glow::zenith_radiance(f64::from(params.render.night_glow));
    let ratio = super::night_glow::layer_ratio(params.atmosphere.planet_radius);
    [z[0] as f32, z[1] as f32, z[2] as f32, ratio as f32]
}

/// Terms of the shading that a renderer may compile in ([`crate::SkyRenderer::set_terms`]): all
/// of them by default, and a scene still drops those it does not show. Turning one off is for
/// measuring what it costs (`skydome frametime --ablate`), not for a picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Terms {
    /// The air's light and extinction (off: a constant air).
    pub air: bool,
    /// The sun disk.
    pub sun: bool,
    /// The moon's disk and its light on the air.
    pub moon: bool,
    /// The stars.
    pub stars: bool,
    /// The clouds.
    pub clouds: bool,
    /// Tone map, sRGB encoding and dither (off: radiance × exposure).
    pub display: bool,
    /// The light probe: the sky's light for the host's scene (`SkyRenderer::lighting_buffer`).
    pub lighting: bool,
}

impl Terms {
    /// Every term.
    pub const ALL: Self = Self {
        air: true,
        sun: true,
        moon: true,
        stars: true,
        clouds: true,
        display: true,
        lighting: true,
    };

    /// No term: the cost of drawing the dome at all (a trivial full-screen shader).
    pub const NONE: Self = Self {
        air: false,
        sun: false,
        moon: false,
        stars: false,
        clouds: false,
        display: false,
        lighting: false,
    };
}

impl Default for Terms {
    fn default() -> Self {
        Self::ALL
    }
}

/// Which terms of the shading a scene needs (the pipeline-overridable `HAS_*` constants of
/// `shaders/common/shading.wgsl`; the CPU reference follows the same choice).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderFeatures {
    /// The sun disk can be seen (the sun is not below the horizon).
    pub sun: bool,
    /// The moon is above the horizon.
    pub moon: bool,
    /// The exposure lifts a magnitude-0 star over half an 8-bit step (for a pixel of a 70°,
    /// 1080-line view: smaller pixels make stars brighter, so very large images may lose stars
    /// on the edge of visibility).
    pub stars: bool,
    /// The sun and moon disks and the stars are drawn (`HAS_DISKS`; off in the light probe,
    /// which hands the sun and the moon to the host as directional lights).
    pub disks: bool,
    /// There is cloud to draw (cover and thickness above zero).
    pub clouds: bool,
    /// The air is computed (always, but for measurements: [`Terms::air`]).
    pub air: bool,
    /// The display transform is applied (always, but for measurements: [`Terms::display`]).
    pub display: bool,
    /// The air comes from the panorama (`PANORAMA`: a LUT method with `lut.panorama` > 0).
    pub panorama: bool,
    /// The cloud layers are mixed once per frame (`PREMIXED_CLOUDS`: `render.premix_clouds`).
    pub premixed_clouds: bool,
    /// The air is evaluated per vertex of the dome and interpolated (`VERTEX_AIR`:
    /// `lut.per_vertex`).
    pub vertex_air: bool,
    /// Where the sky comes from (`SKY_METHOD`, `PHYSICAL_LUT`).
    pub method: Method,
    /// The per-pixel ray-march's steps (`MARCH_STEPS`; 0 for the other methods, so that a new
    /// sample count makes no new pipeline for them).
    pub march_steps: u32,
    /// The display's tone map (`TONE_MAP`: `render.tone_map`).
    pub tone_map: ToneMap,
}

impl ShaderFeatures {
    /// The terms `params` shows. Whether stars show is judged on the exposure of the closed-form
    /// Hoffman sky (microseconds on the CPU, whatever the method: a star is either well above
    /// or well below half a step); the light itself is metered on the GPU.
    #[must_use]
    pub fn for_scene(params: &SkyParams) -> Self {
        let light = SceneLight::geometry(params);
        let estimate = exposure(
            params,
            &crate::model::hoffman::Hoffman::new(&params.atmosphere),
        );
        // A magnitude-0 star's box over a pixel of a 70°, 1080-line view.
        let pixel = 70f64.to_radians() / 1080.0;
        let box_side = pixel * crate::stars::field::PSF_WIDTH;
        let star = estimate * crate::stars::V_ZERO_POINT * f64::from(params.render.star_brightness)
            / (box_side * box_side);
        let lut = &params.render.lut;
        // The disk's lowest point against the horizon seen from the viewer's altitude.
        let atm = &params.atmosphere;
        let horizon = crate::model::geometry::viewer_horizon(atm).acos();
        let disk_top = params.sun.zenith.to_radians() - atm.sun_angular_radius;
        Self {
            sun: disk_top <= horizon,
            moon: light.moon.1 > 0.0 && params.moon.is_some_and(|m| m.position.zenith < 91.0),
            stars: star > 0.5 / 255.0,
            disks: true,
            clouds: params.clouds.cover > 0.0 && params.clouds.thickness > 0.0,
            air: true,
            display: true,
            panorama: lut.panorama > 0
                && !lut.per_vertex
                && matches!(lut.method, Method::Hoffman | Method::Physical),
            premixed_clouds: params.render.premix_clouds,
            vertex_air: lut.per_vertex,
            method: lut.method,
            march_steps: match lut.method {
                Method::Raymarch => lut.samples,
                _ => 0,
            },
            tone_map: params.render.tone_map,
        }
    }

    /// Whether the sun's and the moon's disks are sprites over the dome (`frame/sprites.wgsl`)
    /// rather than terms of its every pixel: wherever the scene shows one, but under per-vertex
    /// air, whose interpolation the sprites' pixels (each with its own air) would not match.
    #[must_use]
    pub(crate) fn disk_sprites(self) -> bool {
        self.disks && !self.vertex_air && (self.sun || self.moon)
    }

    /// Whether sprites are drawn over the dome: the stars or the disks.
    #[must_use]
    pub(crate) fn sprites(self) -> bool {
        self.stars || self.disk_sprites()
    }

    /// The terms of the dome's own pipeline, its upper half: the scene's, less what the sprites
    /// draw over it (the stars, and the disks where [`Self::disk_sprites`]). The sprites take
    /// the scene's whole terms: each of their pixels is the dome's with the body in.
    #[must_use]
    pub(crate) fn dome(self) -> Self {
        let sprites = self.disk_sprites();
        Self {
            stars: false,
            disks: self.disks && !sprites,
            sun: self.sun && !sprites,
            ..self
        }
    }

    /// The terms of the dome's pipelines for the scene `params`: its upper half ([`Self::dome`])
    /// and its lower half ([`Self::below_horizon`]).
    #[must_use]
    pub(crate) fn dome_halves(self, params: &SkyParams) -> [Self; 2] {
        let upper = self.dome();
        [upper, upper.below_horizon(params)]
    }

    /// The terms of the dome's lower half (directions below the mathematical horizon, y ≤ 0):
    /// no clouds (they lie above), and the sun disk, where the dome draws it, only if it dips
    /// below y = 0.
    #[must_use]
    pub fn below_horizon(self, params: &SkyParams) -> Self {
        let lowest = params.sun.zenith.to_radians() + params.atmosphere.sun_angular_radius;
        Self {
            clouds: false,
            sun: self.sun && lowest > std::f64::consts::FRAC_PI_2,
            ..self
        }
    }

    /// These features with only the `terms` allowed.
    #[must_use]
    pub fn with_terms(self, terms: Terms) -> Self {
        Self {
            sun: self.sun && terms.sun,
            moon: self.moon && terms.moon,
            stars: self.stars && terms.stars,
            clouds: self.clouds && terms.clouds,
            air: self.air && terms.air,
            display: self.display && terms.display,
            ..self
        }
    }
}
