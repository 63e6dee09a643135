//! `AtmosphereParams` (`shaders/common/params.wgsl`): the atmosphere and the LUT layout as every
//! LUT pass and every frame pass reads them (binding `params` or `atmosphere`). Its layout is
//! asserted here and, against naga's view of the WGSL struct, in `tests/shader_validation.rs`.

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};

use crate::atmosphere::{Atmosphere, PhaseMode};
use crate::lut::mapping::LutAxes;
use crate::lut::LutSettings;
use crate::model::phase::SecondLobe;
use crate::model::preetham::TURBIDITY_RANGE;

/// Keep in sync with `AtmosphereParams` in `shaders/common/params.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct AtmosphereParams {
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
    /// The haze's second phase lobe: its asymmetry and its share of the scattering.
    pub mie_g2: f32,
    /// See [`Self::mie_g2`].
    pub mie_g2_share: f32,
    /// The haze phase's δ-M forward peak of the physical tier's band passes
    /// ([`crate::model::bands::forward_peak`]), else 0.
    pub mie_forward: f32,
    /// The ground's Lambert albedo (physical tier: its light enters the multiple scattering).
    pub ground_albedo: [f32; 4],
}

/// Byte size of [`AtmosphereParams`] (and of the WGSL struct).
pub const ATMOSPHERE_PARAMS_SIZE: usize = 192;
const _: () = assert!(size_of::<AtmosphereParams>() == ATMOSPHERE_PARAMS_SIZE);
const _: () = assert!(offset_of!(AtmosphereParams, sun_irradiance) == 48);
const _: () = assert!(offset_of!(AtmosphereParams, planet_radius) == 80);
const _: () = assert!(offset_of!(AtmosphereParams, mie_g) == 112);
const _: () = assert!(offset_of!(AtmosphereParams, phase_mode) == 120);
const _: () = assert!(offset_of!(AtmosphereParams, sun_size) == 128);
const _: () = assert!(offset_of!(AtmosphereParams, steps) == 148);
const _: () = assert!(offset_of!(AtmosphereParams, ground_albedo) == 176);

impl AtmosphereParams {
    /// The uniforms for an atmosphere and LUT settings.
    #[must_use]
    pub fn new(atm: &Atmosphere, settings: &LutSettings) -> Self {
        let axes = LutAxes::new(atm, settings);
        let physical = settings.physical_settings();
        let v4 = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0];
        let mie = atm.mie_scattering_effective();
        let absorption = atm.mie_absorption_effective();
        let mie_ext: [f64; 3] = std::array::from_fn(|c| mie[c] + absorption[c]);
        Self {
            rayleigh_scattering: v4(atm.rayleigh_scattering_effective()),
            mie_scattering: v4(mie),
            mie_extinction: v4(mie_ext),
            sun_irradiance: v4(atm.sun_irradiance),
            ozone_absorption: v4(atm.ozone_absorption_effective()),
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
            mie_g2: atm.mie_g2 as f32,
            mie_g2_share: atm.mie_g2_share as f32,
            mie_forward: if settings.has_band_passes() {
                let band = settings.field_band as usize;
                crate::model::bands::forward_peak(atm.mie_g, SecondLobe::of(atm), atm.phase, band)
                    as f32
            } else {
                0.0
            },
            ground_albedo: v4(atm.ground_albedo),
        }
    }
}

/// Field offsets by WGSL member name, for the layout test against naga.
#[must_use]
pub fn atmosphere_params_offsets() -> Vec<(&'static str, usize)> {
    vec![
        (
            "rayleigh_scattering",
            offset_of!(AtmosphereParams, rayleigh_scattering),
        ),
        (
            "mie_scattering",
            offset_of!(AtmosphereParams, mie_scattering),
        ),
        (
            "mie_extinction",
            offset_of!(AtmosphereParams, mie_extinction),
        ),
        (
            "sun_irradiance",
            offset_of!(AtmosphereParams, sun_irradiance),
        ),
        ("planet_radius", offset_of!(AtmosphereParams, planet_radius)),
        ("viewer_radius", offset_of!(AtmosphereParams, viewer_radius)),
        (
            "viewer_altitude",
            offset_of!(AtmosphereParams, viewer_altitude),
        ),
        (
            "rayleigh_height",
            offset_of!(AtmosphereParams, rayleigh_height),
        ),
        ("mie_height", offset_of!(AtmosphereParams, mie_height)),
        (
            "mapping_height",
            offset_of!(AtmosphereParams, mapping_height),
        ),
        ("mu_horizon", offset_of!(AtmosphereParams, mu_horizon)),
        ("mu_sun_min", offset_of!(AtmosphereParams, mu_sun_min)),
        ("mie_g", offset_of!(AtmosphereParams, mie_g)),
        (
            "sun_angular_radius",
            offset_of!(AtmosphereParams, sun_angular_radius),
        ),
        ("phase_mode", offset_of!(AtmosphereParams, phase_mode)),
        ("view_half", offset_of!(AtmosphereParams, view_half)),
        ("sun_size", offset_of!(AtmosphereParams, sun_size)),
        (
            "ozone_absorption",
            offset_of!(AtmosphereParams, ozone_absorption),
        ),
        (
            "atmosphere_height",
            offset_of!(AtmosphereParams, atmosphere_height),
        ),
        (
            "sun_theta_last",
            offset_of!(AtmosphereParams, sun_theta_last),
        ),
        ("twilight_size", offset_of!(AtmosphereParams, twilight_size)),
        ("azimuth_size", offset_of!(AtmosphereParams, azimuth_size)),
        ("steps", offset_of!(AtmosphereParams, steps)),
        (
            "multiple_steps",
            offset_of!(AtmosphereParams, multiple_steps),
        ),
        ("physical", offset_of!(AtmosphereParams, physical)),
        ("turbidity", offset_of!(AtmosphereParams, turbidity)),
        ("mie_g2", offset_of!(AtmosphereParams, mie_g2)),
        ("mie_g2_share", offset_of!(AtmosphereParams, mie_g2_share)),
        ("mie_forward", offset_of!(AtmosphereParams, mie_forward)),
        ("ground_albedo", offset_of!(AtmosphereParams, ground_albedo)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shaders get the air a pressure weighs, not the coefficients it replaces (the CPU
    /// mirrors read the same `rayleigh_scattering_effective`).
    #[test]
    fn the_air_of_a_pressure_reaches_the_shaders() {
        let atm = Atmosphere {
            surface_pressure: Some(850.0),
            ..Atmosphere::default()
        };
        let uploaded = AtmosphereParams::new(&atm, &LutSettings::default()).rayleigh_scattering;
        let want = atm.rayleigh_scattering_effective();
        for c in 0..3 {
            assert_eq!(uploaded[c], want[c] as f32);
            assert!(want[c] < 0.8 * atm.rayleigh_scattering[c]);
        }
    }
}
