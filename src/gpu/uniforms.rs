//! Uniform blocks shared with WGSL. Each struct's layout is asserted here and, against naga's
//! view of the WGSL struct, in `tests/shader_validation.rs`.

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};

use crate::atmosphere::{Atmosphere, PhaseMode};
use crate::clouds::{layer_offsets, mix_weights, CloudNoise, Clouds};
use crate::lut::mapping::LutAxes;
use crate::lut::LutSettings;
use crate::model::physical::PhysicalSettings;
use crate::model::preetham::TURBIDITY_RANGE;

/// Keep in sync with `AtmosphereParams` in `shaders/common/params.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct AtmosphereUniforms {
    /// βR, 1/m (rgb, a = 0).
    pub rayleigh_scattering: [f32; 4],
    /// βM after turbidity, 1/m.
    pub mie_scattering: [f32; 4],
    /// βM + βMa, 1/m.
    pub mie_extinction: [f32; 4],
    /// Esun, W·m⁻²·nm⁻¹.
    pub sun_irradiance: [f32; 4],
    /// βO at the ozone peak, 1/m.
    pub ozone_absorption: [f32; 4],
    /// R, m.
    pub planet_radius: f32,
    /// r = R + h, m.
    pub viewer_radius: f32,
    /// h, m.
    pub viewer_altitude: f32,
    /// HR, m.
    pub rayleigh_height: f32,
    /// HM, m.
    pub mie_height: f32,
    /// Reference layer thickness of the LUT mapping, m.
    pub mapping_height: f32,
    /// Horizon zenith cosine (computed in f64).
    pub mu_horizon: f32,
    /// Last sun zenith cosine on the sun axis.
    pub mu_sun_min: f32,
    /// Henyey–Greenstein g.
    pub mie_g: f32,
    /// Sun disk angular radius, rad.
    pub sun_angular_radius: f32,
    /// 0 normalised, 1 paper.
    pub phase_mode: u32,
    /// Texels per half of the view axis.
    pub view_half: u32,
    /// Texels along the sun axis above the horizon.
    pub sun_size: u32,
    /// Top of the atmosphere above the ground, m.
    pub atmosphere_height: f32,
    /// Sun zenith angle of the last texel above the horizon, rad.
    pub sun_theta_last: f32,
    /// Texels of the sun axis below the horizon (0: none).
    pub twilight_size: u32,
    /// Texels of the azimuth axis (1: none).
    pub azimuth_size: u32,
    /// Ray-march steps.
    pub steps: u32,
    /// Steps along each direction of the multiple-scattering integral (whose directions are
    /// constants of its shader, [`crate::model::quadrature::MultipleRule::define`]).
    pub multiple_steps: u32,
    /// 1 when the in-scattering LUTs hold the sun's visibility already.
    pub physical: u32,
    /// Preetham's turbidity, clamped into the range of his fit.
    pub turbidity: f32,
    /// WGSL's 16-byte struct alignment.
    pub _pad: [u32; 3],
}

/// Byte size of [`AtmosphereUniforms`] (and of the WGSL struct).
pub const ATMOSPHERE_UNIFORMS_SIZE: usize = 176;
const _: () = assert!(size_of::<AtmosphereUniforms>() == ATMOSPHERE_UNIFORMS_SIZE);
const _: () = assert!(offset_of!(AtmosphereUniforms, sun_irradiance) == 48);
const _: () = assert!(offset_of!(AtmosphereUniforms, planet_radius) == 80);
const _: () = assert!(offset_of!(AtmosphereUniforms, mie_g) == 112);
const _: () = assert!(offset_of!(AtmosphereUniforms, phase_mode) == 120);
const _: () = assert!(offset_of!(AtmosphereUniforms, sun_size) == 128);
const _: () = assert!(offset_of!(AtmosphereUniforms, steps) == 148);

impl AtmosphereUniforms {
    /// The uniforms for an atmosphere and LUT settings.
    #[must_use]
    pub fn new(atm: &Atmosphere, settings: &LutSettings) -> Self {
        let axes = LutAxes::new(atm, settings);
        let physical = PhysicalSettings::for_lut(settings);
        let v4 = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0];
        let mie = atm.mie_scattering_effective();
        let mie_ext: [f64; 3] = std::array::from_fn(|c| mie[c] + atm.mie_absorption[c]);
        Self {
            rayleigh_scattering: v4(atm.rayleigh_scattering),
            mie_scattering: v4(mie),
            mie_extinction: v4(mie_ext),
            sun_irradiance: v4(atm.sun_irradiance),
            ozone_absorption: v4(atm.ozone_absorption),
            planet_radius: atm.planet_radius as f32,
            viewer_radius: atm.viewer_radius() as f32,
            viewer_altitude: atm.viewer_altitude as f32,
            rayleigh_height: atm.rayleigh_scale_height as f32,
            mie_height: atm.mie_scale_height as f32,
            mapping_height: axes.mapping_height as f32,
            mu_horizon: axes.mu_horizon as f32,
            mu_sun_min: axes.mu_sun_min as f32,
            mie_g: atm.mie_g as f32,
            sun_angular_radius: atm.sun_angular_radius as f32,
            phase_mode: match atm.phase {
                PhaseMode::Normalized => 0,
                PhaseMode::Paper => 1,
            },
            view_half: settings.view_size / 2,
            sun_size: settings.sun_size,
            atmosphere_height: (atm.atmosphere_radius - atm.planet_radius) as f32,
            sun_theta_last: axes.mu_sun_min.acos() as f32,
            twilight_size: axes.twilight_size,
            azimuth_size: axes.azimuth_size,
            steps: settings.samples,
            multiple_steps: physical.multiple_steps,
            physical: u32::from(settings.method.is_physical()),
            turbidity: atm
                .turbidity_effective()
                .clamp(TURBIDITY_RANGE.0, TURBIDITY_RANGE.1) as f32,
            _pad: [0; 3],
        }
    }
}

/// Field offsets by WGSL member name, for the layout test against naga.
#[must_use]
pub fn atmosphere_uniform_offsets() -> Vec<(&'static str, usize)> {
    vec![
        (
            "rayleigh_scattering",
            offset_of!(AtmosphereUniforms, rayleigh_scattering),
        ),
        (
            "mie_scattering",
            offset_of!(AtmosphereUniforms, mie_scattering),
        ),
        (
            "mie_extinction",
            offset_of!(AtmosphereUniforms, mie_extinction),
        ),
        (
            "sun_irradiance",
            offset_of!(AtmosphereUniforms, sun_irradiance),
        ),
        (
            "planet_radius",
            offset_of!(AtmosphereUniforms, planet_radius),
        ),
        (
            "viewer_radius",
            offset_of!(AtmosphereUniforms, viewer_radius),
        ),
        (
            "viewer_altitude",
            offset_of!(AtmosphereUniforms, viewer_altitude),
        ),
        (
            "rayleigh_height",
            offset_of!(AtmosphereUniforms, rayleigh_height),
        ),
        ("mie_height", offset_of!(AtmosphereUniforms, mie_height)),
        (
            "mapping_height",
            offset_of!(AtmosphereUniforms, mapping_height),
        ),
        ("mu_horizon", offset_of!(AtmosphereUniforms, mu_horizon)),
        ("mu_sun_min", offset_of!(AtmosphereUniforms, mu_sun_min)),
        ("mie_g", offset_of!(AtmosphereUniforms, mie_g)),
        (
            "sun_angular_radius",
            offset_of!(AtmosphereUniforms, sun_angular_radius),
        ),
        ("phase_mode", offset_of!(AtmosphereUniforms, phase_mode)),
        ("view_half", offset_of!(AtmosphereUniforms, view_half)),
        ("sun_size", offset_of!(AtmosphereUniforms, sun_size)),
        (
            "ozone_absorption",
            offset_of!(AtmosphereUniforms, ozone_absorption),
        ),
        (
            "atmosphere_height",
            offset_of!(AtmosphereUniforms, atmosphere_height),
        ),
        (
            "sun_theta_last",
            offset_of!(AtmosphereUniforms, sun_theta_last),
        ),
        (
            "twilight_size",
            offset_of!(AtmosphereUniforms, twilight_size),
        ),
        ("azimuth_size", offset_of!(AtmosphereUniforms, azimuth_size)),
        ("steps", offset_of!(AtmosphereUniforms, steps)),
        (
            "multiple_steps",
            offset_of!(AtmosphereUniforms, multiple_steps),
        ),
        ("physical", offset_of!(AtmosphereUniforms, physical)),
        ("turbidity", offset_of!(AtmosphereUniforms, turbidity)),
    ]
}

/// Keep in sync with `CloudBakeParams` in `shaders/clouds/bake.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CloudBakeUniforms {
    /// Lattice cells at the first octave, per layer.
    pub base_cells: [u32; 4],
    /// Octaves baked (after the cap), per layer.
    pub octaves: [u32; 4],
    /// Lattice seeds, per layer.
    pub seeds: [u32; 4],
    /// Texture side.
    pub size: u32,
    /// Layers.
    pub layers: u32,
    /// `Interpolation::code`.
    pub interpolation: u32,
    /// Amplitude factor per octave.
    pub persistence: f32,
}
const _: () = assert!(size_of::<CloudBakeUniforms>() == 64);
const _: () = assert!(offset_of!(CloudBakeUniforms, size) == 48);
const _: () = assert!(offset_of!(CloudBakeUniforms, persistence) == 60);

impl CloudBakeUniforms {
    /// The uniforms for a noise bake.
    #[must_use]
    pub fn new(noise: &CloudNoise) -> Self {
        let layers = noise.layers();
        let per_layer = |f: &dyn Fn(usize) -> u32| {
            std::array::from_fn(|k| if k < layers.len() { f(k) } else { 0 })
        };
        Self {
            base_cells: per_layer(&|k| layers[k].base_cells),
            octaves: per_layer(&|k| layers[k].octaves),
            seeds: per_layer(&|k| layers[k].seed),
            size: noise.size,
            layers: layers.len() as u32,
            interpolation: noise.interpolation.code(),
            persistence: noise.persistence,
        }
    }
}

/// Keep in sync with `CloudParams` in `shaders/common/clouds.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CloudShadeUniforms {
    /// Scroll offsets of layers 0 and 1 (xy, zw), texture widths.
    pub offsets01: [f32; 4],
    /// Scroll offsets of layers 2 and 3.
    pub offsets23: [f32; 4],
    /// Mix weights (unit length), 0 for absent layers.
    pub weights: [f32; 4],
    /// Texture side.
    pub size: u32,
    /// Layers.
    pub layers: u32,
    /// Cover.
    pub cover: f32,
    /// Sharpness.
    pub sharpness: f32,
    /// Optical thickness.
    pub thickness: f32,
    /// WGSL's 16-byte struct alignment.
    pub _pad: [f32; 3],
}
const _: () = assert!(size_of::<CloudShadeUniforms>() == 80);
const _: () = assert!(offset_of!(CloudShadeUniforms, size) == 48);
const _: () = assert!(offset_of!(CloudShadeUniforms, thickness) == 64);

impl CloudShadeUniforms {
    /// The uniforms for drawing `clouds` at `time` (s).
    #[must_use]
    pub fn new(clouds: &Clouds, time: f64) -> Self {
        let layers = clouds.noise.layers();
        let offsets = layer_offsets(&layers, clouds.wind_speed, time);
        let o = |k: usize| offsets.get(k).copied().unwrap_or([0.0; 2]);
        let weights = mix_weights(&layers);
        Self {
            offsets01: [o(0)[0], o(0)[1], o(1)[0], o(1)[1]],
            offsets23: [o(2)[0], o(2)[1], o(3)[0], o(3)[1]],
            weights: std::array::from_fn(|k| weights.get(k).copied().unwrap_or(0.0)),
            size: clouds.noise.size,
            layers: layers.len() as u32,
            cover: clouds.cover,
            sharpness: clouds.sharpness,
            thickness: clouds.thickness,
            _pad: [0.0; 3],
        }
    }
}

/// Keep in sync with `SliceLights` in `shaders/frame/sky_slice.wgsl` and `ProbeLights` in
/// `shaders/probe/sky_slice.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SliceUniforms {
    /// Sun direction.
    pub sun: [f32; 4],
    /// Moon direction; w its irradiance over the sun's (read by the probe, not the slice).
    pub moon: [f32; 4],
}
const _: () = assert!(size_of::<SliceUniforms>() == 32);
