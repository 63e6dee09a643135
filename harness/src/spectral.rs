//! The colour of the model's three samples against the same model evaluated every 5 nm: what
//! `skydome spectral` prints per preset, and what `tests/spectral.rs` holds.
//!
//! The model computes radiance at 680, 550 and 440 nm, and [`samples_to_xyz`] reads the three
//! as sunlight times a factor that runs linearly between them. Here the f64 mirror of the
//! method a preset draws ([`as_drawn`], [`for_method`]) runs at every wavelength of the CIE
//! observer's table (360–830 nm in 5 nm steps, three wavelengths to a run), each per-channel
//! quantity of the atmosphere carried there by the law it follows between the samples
//! ([`at_wavelengths`]):
//! - coefficients (Rayleigh's, the haze's scattering and absorption, ozone's) as power laws
//!   between neighbouring samples, and past the outer two with the outer segment's exponent:
//!   exact for Rayleigh's λ⁻⁴, Preetham's turbidity (λ⁻²) and an Ångström aerosol. One that is
//!   zero at a sample is interpolated linearly instead (so zero stays zero).
//! - the ground's albedo linearly, flat beyond the outer samples (a reflectance has no law).
//! - the sun's irradiance as the conversion itself reads it: the Sun's blackbody shape times a
//!   factor linear between the samples ([`samples_spectrum`]), so what is measured is what the
//!   air does between the samples, not the sun's own spectrum.
//!
//! Ozone's Chappuis band peaks at 603 nm, between two samples, and the model knows ozone only
//! at its three samples: the reference carries a power law from 550 to 680 nm there, not the
//! band. It does not measure what that peak takes from a sunset's orange (the dawn capture of
//! `skydome measured` does).
//!
//! The light is the sky's own: the sun's light scattered by the air plus the moon's (a grey
//! reflector of sunlight), in each direction of a grid over the sky. The clouds (grey), the
//! airglow, the disks and the ground are left out. Both colours are compared at the same
//! luminance in CIELAB (D65 white, as `skydome measured` does) by ΔE2000.

use anyhow::bail;
use glam::DVec3;
use skydome::atmosphere::{Atmosphere, WAVELENGTHS};
use skydome::colour::spectrum::observer;
use skydome::colour::{ciede2000, samples_spectrum, samples_to_xyz, SRGB_TO_XYZ};
use skydome::frame::exposure::lights;
use skydome::frame::quality::as_drawn;
use skydome::lut::{for_method, Method};
use skydome::model::geometry::direction;
use skydome::model::Rgb;
use skydome::SkyParams;

use crate::measured::chromatic_lab;

/// How one per-channel quantity is carried between wavelengths.
#[derive(Clone, Copy)]
enum Law {
    /// A power law between neighbouring samples, the outer segments' beyond.
    Power,
    /// Linear between the samples, flat beyond.
    Linear,
}

/// `samples` (at 680, 550, 440 nm) at `nm` by `law`.
fn carry(samples: Rgb, nm: f64, law: Law) -> f64 {
    let at = WAVELENGTHS.map(|l| l * 1e9);
    // The segment holding nm, or the outer one beyond the ends: (680, 550) or (550, 440).
    let (a, b) = if nm >= at[1] { (0, 1) } else { (1, 2) };
    let (va, vb) = (samples[a], samples[b]);
    let t = (nm - at[a]) / (at[b] - at[a]);
    match law {
        Law::Power if va > 0.0 && vb > 0.0 => {
            let k = (vb / va).ln() / (at[b] / at[a]).ln();
            va * (nm / at[a]).powf(k)
        }
        // Zero at a sample: linear, on beyond the ends as the segment runs (zero stays zero).
        Law::Power => (va + t * (vb - va)).max(0.0),
        Law::Linear => va + t.clamp(0.0, 1.0) * (vb - va),
    }
}

/// `atm` with its three channels at the wavelengths `nm` (in nm, one per channel, in any
/// order) instead of 680, 550 and 440 nm, each quantity carried there by its law (the module's
/// notes). The haze given as turbidity or aerosol and the ozone as a column are resolved
/// first; the phase and the geometry do not depend on the wavelength.
#[must_use]
pub fn at_wavelengths(atm: &Atmosphere, nm: [f64; 3]) -> Atmosphere {
    let resolved = Atmosphere {
        mie_g: atm.mie_g,
        mie_g2: atm.mie_g2,
        mie_g2_share: atm.mie_g2_share,
        phase: atm.phase,
        ..atm.phase_free()
    };
    let power = |v: Rgb| nm.map(|l| carry(v, l, Law::Power));
    Atmosphere {
        // The air of a pressure is known at every wavelength; coefficients given as three
        // samples are carried by their power law.
        rayleigh_scattering: match atm.surface_pressure {
            Some(_) => nm.map(|l| atm.rayleigh_of_pressure(l * 1e-9).unwrap_or_default()),
            None => power(resolved.rayleigh_scattering),
        },
        mie_scattering: power(resolved.mie_scattering),
        mie_absorption: power(resolved.mie_absorption),
        ozone_absorption: power(resolved.ozone_absorption),
        ground_albedo: nm.map(|l| carry(resolved.ground_albedo, l, Law::Linear)),
        sun_irradiance: nm.map(|l| samples_spectrum(resolved.sun_irradiance, l)),
        ..resolved
    }
}

/// The directions the colours are compared in: the zenith and rings at 3, 10, 25, 45 and 70°
/// of elevation, every 30° of azimuth.
#[must_use]
pub fn directions() -> Vec<[f64; 3]> {
    let mut views = vec![[0.0, 1.0, 0.0]];
    for elevation in [3.0f64, 10.0, 25.0, 45.0, 70.0] {
        for k in 0..12 {
            views.push(direction(90.0 - elevation, f64::from(k) * 30.0));
        }
    }
    views
}

/// A preset's colours: the 5 nm reference's and the three samples', in each direction.
pub struct Colours {
    /// The method drawn (after `Quality::Auto`).
    pub method: Method,
    /// Per direction: XYZ of the spectrum evaluated every 5 nm.
    pub reference: Vec<DVec3>,
    /// Per direction: the radiance at the model's three samples.
    pub samples: Vec<Rgb>,
}

/// ΔE2000 over the directions, mean and max.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaE {
    /// Mean.
    pub mean: f64,
    /// Largest.
    pub max: f64,
}

impl Colours {
    /// The sky of `params` as drawn, every 5 nm and at the three samples; None where the sky
    /// is dark (no sun or moon above the horizon lights the air). Preetham's and
    /// Hosek–Wilkie's fits carry spectra of their own and are refused.
    pub fn of(params: &SkyParams) -> anyhow::Result<Option<Self>> {
        let drawn = as_drawn(params);
        let lut = drawn.render.lut;
        if matches!(lut.method, Method::Preetham | Method::HosekWilkie) {
            bail!(
                "{:?} is a fit with its own spectral conversion: only the methods that \
                 integrate the air (hoffman, physical, raymarch) can be evaluated at other \
                 wavelengths",
                lut.method
            );
        }
        let (sun, moon) = lights(&drawn);
        let views = directions();
        let sky = |atm: &Atmosphere| -> Vec<Rgb> {
            let model = for_method(atm, &lut);
            views
                .iter()
                .map(|&v| {
                    let day = model.sample(v, sun).inscatter;
                    let night = moon.map_or([0.0; 3], |(m, k)| {
                        model.sample(v, m).inscatter.map(|x| k * x)
                    });
                    std::array::from_fn(|c| day[c] + night[c])
                })
                .collect()
        };
        let samples = sky(&drawn.atmosphere);
        if samples.iter().all(|s| s[1] <= 0.0) {
            return Ok(None);
        }
        let table = observer();
        let mut spectra = vec![vec![0.0; table.len()]; views.len()];
        for (run, rows) in table.chunks(3).enumerate() {
            let mut nm = [rows[0].nm; 3];
            for (slot, row) in rows.iter().enumerate() {
                nm[slot] = row.nm;
            }
            let radiance = sky(&at_wavelengths(&drawn.atmosphere, nm));
            for (spectrum, r) in spectra.iter_mut().zip(&radiance) {
                for slot in 0..rows.len() {
                    spectrum[3 * run + slot] = r[slot];
                }
            }
        }
        let norm: f64 = table.iter().map(|r| r.xyz[1]).sum();
        let reference = spectra
            .iter()
            .map(|s| {
                table.iter().zip(s).fold(DVec3::ZERO, |acc, (r, l)| {
                    acc + DVec3::from_array(r.xyz) * *l
                }) / norm
            })
            .collect();
        Ok(Some(Self {
            method: lut.method,
            reference,
            samples,
        }))
    }

    /// ΔE2000 of the three samples read through `to_xyz` against the reference, both at the
    /// same luminance.
    #[must_use]
    pub fn delta_e(&self, to_xyz: glam::DMat3) -> DeltaE {
        let de: Vec<f64> = self
            .reference
            .iter()
            .zip(&self.samples)
            .map(|(r, s)| {
                let drawn = to_xyz * DVec3::from_array(*s);
                ciede2000(chromatic_lab(drawn), chromatic_lab(*r))
            })
            .collect();
        DeltaE {
            mean: de.iter().sum::<f64>() / de.len() as f64,
            max: de.iter().copied().fold(0.0, f64::max),
        }
    }

    /// skydome's conversion ([`samples_to_xyz`]) against the reference.
    #[must_use]
    pub fn conversion(&self) -> DeltaE {
        self.delta_e(samples_to_xyz())
    }

    /// The samples written straight into linear sRGB's primaries (no conversion) against the
    /// reference.
    #[must_use]
    pub fn as_srgb(&self) -> DeltaE {
        self.delta_e(SRGB_TO_XYZ)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(got: f64, want: f64, relative: f64) {
        assert!(
            (got - want).abs() <= relative * want.abs(),
            "{got} against {want}"
        );
    }

    #[test]
    fn the_samples_are_carried_to_themselves_and_power_laws_exactly() {
        let atm = Atmosphere {
            turbidity: Some(3.0),
            ozone_absorption: skydome::atmosphere::EARTH_OZONE,
            ..Atmosphere::default()
        };
        let nm = WAVELENGTHS.map(|l| l * 1e9);
        let same = at_wavelengths(&atm, nm);
        let want = atm.phase_free();
        for (a, b) in [
            (same.rayleigh_scattering, want.rayleigh_scattering),
            (same.mie_scattering, want.mie_scattering),
            (same.ozone_absorption, want.ozone_absorption),
            (same.ground_albedo, want.ground_albedo),
            (same.sun_irradiance, want.sun_irradiance),
        ] {
            for c in 0..3 {
                assert_close(a[c], b[c], 1e-12);
            }
        }
        assert_eq!(same.mie_g, atm.mie_g);
        // Rayleigh's defaults are λ⁻⁴ to their rounding (4 digits), the turbidity's haze λ⁻²
        // exactly: both carried so to 380 and 780 nm.
        let far = at_wavelengths(&atm, [780.0, 500.0, 380.0]);
        let r550 = want.rayleigh_scattering[1];
        assert_close(
            far.rayleigh_scattering[2],
            r550 * (550.0f64 / 380.0).powi(4),
            1e-3,
        );
        let m550 = want.mie_scattering[1];
        assert_close(
            far.mie_scattering[0],
            m550 * (550.0f64 / 780.0).powi(2),
            1e-9,
        );
        assert_close(
            far.mie_scattering[1],
            m550 * (550.0f64 / 500.0).powi(2),
            1e-9,
        );
        // The air of a pressure: the samples are its own, and 380 nm is Bodhaine's there (the
        // power law through 440 and 550 nm would carry it 0.7 % short).
        let air = Atmosphere {
            surface_pressure: Some(900.0),
            ..Atmosphere::default()
        };
        let same = at_wavelengths(&air, nm).rayleigh_scattering;
        let want = air.rayleigh_scattering_effective();
        for c in 0..3 {
            assert_close(same[c], want[c], 1e-12);
        }
        let far = at_wavelengths(&air, [780.0, 500.0, 380.0]).rayleigh_scattering[2];
        let bodhaine =
            skydome::atmosphere::rayleigh_optical_depth(380e-9, 900.0) / air.rayleigh_scale_height;
        assert_close(far, bodhaine, 1e-12);
    }

    #[test]
    fn a_zero_coefficient_stays_zero_and_albedo_is_flat_beyond_the_samples() {
        let atm = Atmosphere {
            ground_albedo: [0.3, 0.2, 0.1],
            ..Atmosphere::default()
        };
        let far = at_wavelengths(&atm, [800.0, 615.0, 400.0]);
        assert_eq!(far.ozone_absorption, [0.0; 3]);
        assert_eq!(far.ground_albedo[0], 0.3);
        assert_close(far.ground_albedo[1], 0.25, 1e-12);
        assert_eq!(far.ground_albedo[2], 0.1);
    }
}
