//! From spectra to CIE XYZ: the CIE 1931 2° observer, and what the model's three samples stand
//! for.
//!
//! The model computes radiance at three wavelengths only (680, 550 and 440 nm,
//! [`crate::atmosphere::WAVELENGTHS`]). Every light in the sky is sunlight times what the air,
//! the clouds and the ground did to it, and that factor is smooth in wavelength where the
//! sunlight is not: so the samples stand for the sun's spectrum — a blackbody at the Sun's
//! effective temperature, 5772 K (IAU 2015 Resolution B3), no fitted constant — times a factor
//! that runs linearly from sample to sample and is flat beyond the outer two.
//! [`samples_to_xyz`] is the matrix that takes the samples to that spectrum's XYZ (it is
//! linear in the samples). Interpolating the samples themselves instead (a flat spectrum
//! between them) leaves mean ΔE2000 2.5–2.8 against the ten clear May skies of `tests/data/measured-skies` where this leaves 1.8–2.0,
//! and it overstates the violet below 440 nm, where sunlight falls away.
//! Against the 10 nm spectra of real clear skies (`tests/data/measured-skies`), the colour it
//! gives from a sky's own three samples is what `skydome measured` prints as its `samples` row
//! (tools/tests/cli.rs holds it to a bound).

use std::sync::OnceLock;

use glam::{DMat3, DVec3};

use crate::atmosphere::WAVELENGTHS;

/// One row of the observer's table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverRow {
    /// Wavelength, nm.
    pub nm: f64,
    /// x̄, ȳ, z̄.
    pub xyz: [f64; 3],
    /// CIE standard illuminant D65's relative spectral power.
    pub d65: f64,
}

/// The CIE 1931 2° colour-matching functions and D65 at 5 nm, 360–830 nm
/// (`src/colour/cie1931_2deg_d65.csv`, where its source is given).
#[must_use]
pub fn observer() -> &'static [ObserverRow] {
    static TABLE: OnceLock<Vec<ObserverRow>> = OnceLock::new();
    TABLE.get_or_init(|| {
        include_str!("cie1931_2deg_d65.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l
                    .split(',')
                    .map(|x| x.trim().parse().expect("the shipped CIE table is numeric"))
                    .collect();
                ObserverRow {
                    nm: v[0],
                    xyz: [v[1], v[2], v[3]],
                    d65: v[4],
                }
            })
            .collect()
    })
}

/// XYZ of a spectral radiance (or irradiance) given as a function of the wavelength in nm,
/// integrated over the observer's table. Normalised so that a flat spectrum of 1 has Y = 1:
/// the unit of Y is then the spectrum's own (W·m⁻²·sr⁻¹·nm⁻¹ for the model's radiance), and
/// luminance in cd/m² is `683 × 106.857 × Y`.
#[must_use]
pub fn spectrum_to_xyz(spectrum: impl Fn(f64) -> f64) -> DVec3 {
    let table = observer();
    let norm: f64 = table.iter().map(|r| r.xyz[1]).sum::<f64>();
    let sum = table.iter().fold(DVec3::ZERO, |acc, r| {
        acc + DVec3::from_array(r.xyz) * spectrum(r.nm)
    });
    sum / norm
}

/// A tabulated spectrum at `nm` (ascending wavelengths, values there), linearly interpolated
/// and flat beyond its ends.
#[must_use]
pub fn interpolate(nm: &[f64], values: &[f64], at: f64) -> f64 {
    let n = nm.len().min(values.len());
    if n == 0 {
        return 0.0;
    }
    if at <= nm[0] {
        return values[0];
    }
    for i in 1..n {
        if at <= nm[i] {
            let t = (at - nm[i - 1]) / (nm[i] - nm[i - 1]);
            return values[i - 1] + t * (values[i] - values[i - 1]);
        }
    }
    values[n - 1]
}

/// The Sun's effective temperature, K (IAU 2015 Resolution B3's nominal value).
pub const SUN_TEMPERATURE: f64 = 5772.0;

/// Planck's law at `nm` for `kelvin`, relative (the constant factor cancels in every use).
fn planck(nm: f64, kelvin: f64) -> f64 {
    // The second radiation constant hc/k, m·K (CODATA 2018).
    const C2: f64 = 1.438_776_877e-2;
    let l = nm * 1e-9;
    1.0 / (l.powi(5) * ((C2 / (l * kelvin)).exp() - 1.0))
}

/// The sunlight's shape the samples are read against ([`SUN_TEMPERATURE`]).
fn sun_shape(nm: f64) -> f64 {
    planck(nm, SUN_TEMPERATURE) / planck(550.0, SUN_TEMPERATURE)
}

/// The model's sample wavelengths in nm, ascending (440, 550, 680), and the channel each is.
fn samples_ascending() -> ([f64; 3], [usize; 3]) {
    let nm = WAVELENGTHS.map(|l| l * 1e9);
    ([nm[2], nm[1], nm[0]], [2, 1, 0])
}

/// The matrix from the model's three samples (r, g, b at 680, 550, 440 nm) to the XYZ of the
/// spectrum they stand for (the module's notes): column `c` is the XYZ of channel `c` alone.
#[must_use]
pub fn samples_to_xyz() -> DMat3 {
    // A constant: integrated once (every draw builds its scene's matrix from it).
    static MATRIX: OnceLock<DMat3> = OnceLock::new();
    *MATRIX.get_or_init(|| {
        let column = |c: usize| {
            let mut unit = [0.0; 3];
            unit[c] = 1.0;
            spectrum_to_xyz(|l| samples_spectrum(unit, l))
        };
        DMat3::from_cols(column(0), column(1), column(2))
    })
}

/// The spectrum the samples (r, g, b at 680, 550, 440 nm) stand for, at `nm`: the sun's shape
/// times the factor interpolated between the samples' own.
#[must_use]
pub fn samples_spectrum(samples: [f64; 3], nm: f64) -> f64 {
    let (at, channel) = samples_ascending();
    let factor = channel.map(|c| samples[c]);
    let factor: Vec<f64> = at
        .iter()
        .zip(factor)
        .map(|(l, s)| s / sun_shape(*l))
        .collect();
    sun_shape(nm) * interpolate(&at, &factor, nm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chromaticity(xyz: DVec3) -> (f64, f64) {
        let s = xyz.x + xyz.y + xyz.z;
        (xyz.x / s, xyz.y / s)
    }

    #[test]
    fn the_table_is_the_cie_observer() {
        let t = observer();
        assert_eq!(t.len(), 95);
        assert!(t
            .iter()
            .enumerate()
            .all(|(i, r)| r.nm == 360.0 + 5.0 * i as f64));
        // ȳ peaks at 1 at 555 nm, by definition.
        assert_eq!(t[39].nm, 555.0);
        assert_eq!(t[39].xyz[1], 1.0);
        // Illuminant E is the white of the observer: the three sums agree to the table's
        // rounding (7 digits, 95 rows: 4e-4 of 21.37).
        let sums: Vec<f64> = (0..3).map(|k| t.iter().map(|r| r.xyz[k]).sum()).collect();
        for s in &sums {
            approx::assert_relative_eq!(*s, sums[1], max_relative = 4e-4);
        }
        // D65 through the table lands on its published chromaticity (CIE 015:2018 table T.3:
        // 0.31272, 0.32903, from 1 nm data; summing at 5 nm moves the fifth digit by up to 3).
        let (x, y) = chromaticity(spectrum_to_xyz(|nm| {
            interpolate(
                &t.iter().map(|r| r.nm).collect::<Vec<_>>(),
                &t.iter().map(|r| r.d65).collect::<Vec<_>>(),
                nm,
            )
        }));
        approx::assert_abs_diff_eq!(x, 0.31272, epsilon = 3e-5);
        approx::assert_abs_diff_eq!(y, 0.32903, epsilon = 3e-5);
    }

    #[test]
    fn sunlight_is_reconstructed_exactly_and_a_flat_spectrum_nearly() {
        // Samples of the sun's own shape stand for exactly that spectrum (times 3).
        let sun = WAVELENGTHS.map(|l| 3.0 * sun_shape(l * 1e9));
        let want = spectrum_to_xyz(|nm| 3.0 * sun_shape(nm));
        let got = samples_to_xyz() * DVec3::from_array(sun);
        assert!(got.abs_diff_eq(want, 1e-12 * want.y), "{got} vs {want}");
        // A flat spectrum is read as sunlight times a flat factor: its level within 2 % and
        // its chromaticity within 0.01 of illuminant E's (1/3, 1/3).
        let xyz = samples_to_xyz() * DVec3::splat(2.0);
        approx::assert_relative_eq!(xyz.y, 2.0, max_relative = 0.02);
        let (x, y) = chromaticity(xyz);
        approx::assert_abs_diff_eq!(x, 1.0 / 3.0, epsilon = 0.01);
        approx::assert_abs_diff_eq!(y, 1.0 / 3.0, epsilon = 0.01);
    }

    #[test]
    fn the_matrix_is_the_reconstructed_spectrum_integrated() {
        let s = [0.02, 0.035, 0.06];
        let direct = spectrum_to_xyz(|nm| samples_spectrum(s, nm));
        let matrix = samples_to_xyz() * DVec3::from_array(s);
        approx::assert_relative_eq!(direct.x, matrix.x, max_relative = 1e-12);
        approx::assert_relative_eq!(direct.z, matrix.z, max_relative = 1e-12);
        // The samples are the spectrum's values at their wavelengths.
        approx::assert_relative_eq!(samples_spectrum(s, 550.0), 0.035);
        approx::assert_relative_eq!(samples_spectrum(s, 680.0), 0.02);
        approx::assert_relative_eq!(samples_spectrum(s, 440.0), 0.06);
    }
}
