//! Atmosphere parameters of the Hoffman–Preetham model, their validation and their TOML form.
//!
//! Units: metres, radians, and per-metre coefficients. Colour quantities are RGB triples sampled
//! at 680, 550 and 440 nm (the order of every `[f64; 3]` here).

use serde::{Deserialize, Deserializer, Serialize};

use crate::error::ParamError;

/// Wavelengths (m) of the three RGB channels every coefficient is sampled at.
pub const WAVELENGTHS: [f64; 3] = [680e-9, 550e-9, 440e-9];

/// Largest accepted `|g|`: beyond it the Henyey–Greenstein peak `(1+g)/(4π(1−g)²)` no longer fits
/// an f32 with any headroom (at `g = 0.9999` it is 1.6e7, and `1 − g` still has 10 good bits).
pub const MAX_ABS_G: f64 = 0.9999;

/// Largest accepted scattering or absorption coefficient, 1/m: 0.01 /m is a fog with 300 m
/// visibility, well past the haze this model describes.
pub const MAX_COEFFICIENT: f64 = 0.01;

/// Earth's ozone absorption at its peak, 1/m (rgb): on in every benchmark scene, so that the
/// reference sky is the real one.
pub const EARTH_OZONE: [f64; 3] = [0.650e-6, 1.881e-6, 0.085e-6];

/// Which phase-function constants to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseMode {
    /// Phase functions normalised to integrate to 1 over the sphere:
    /// `φR = 3/(16π)(1+cos²γ)`, `φHG = (1−g²)/(4π(1+g²−2g cosγ)^{3/2})`.
    #[default]
    Normalized,
    /// The constants printed in the paper (eq. 6–7, from Hoffman's notes): `3/π` for Rayleigh
    /// (16× the normalised value) and `(1−g)²` for Henyey–Greenstein (`(1−g)/(1+g)` times it).
    Paper,
}

/// Everything the scattering model needs to know about the air, the planet and the sun.
///
/// The defaults are a clear day on Earth (`luts/presets/clear.toml` holds the same values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Atmosphere {
    /// Rayleigh scattering coefficient βR, 1/m, per channel.
    pub rayleigh_scattering: [f64; 3],
    /// Thickness of the homogeneous Rayleigh layer HR, m (the scale height of the air).
    pub rayleigh_scale_height: f64,
    /// Mie scattering coefficient βM, 1/m: one number for all channels or an RGB triple.
    /// Replaced by the turbidity formula when `turbidity` is set.
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub mie_scattering: [f64; 3],
    /// Mie absorption coefficient βMa, 1/m: one number or an RGB triple.
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub mie_absorption: [f64; 3],
    /// Thickness of the homogeneous Mie (haze) layer HM, m.
    pub mie_scale_height: f64,
    /// Ozone absorption at the peak of its layer (a tent 25 ± 15 km up), 1/m: one number or an
    /// RGB triple. Earth's is about `[0.650e-6, 1.881e-6, 0.085e-6]`; it turns the twilight sky
    /// blue. Only the physical tier models it (default 0: off).
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub ozone_absorption: [f64; 3],
    /// Henyey–Greenstein asymmetry g of the haze, dimensionless, `|g| ≤ 0.9999`.
    pub mie_g: f64,
    /// Preetham's turbidity T (ratio of the vertical optical thickness of haze plus air to that of
    /// air alone, at 550 nm), dimensionless, 1 to 32. When set it replaces `mie_scattering`.
    pub turbidity: Option<f64>,
    /// Solar spectral irradiance at the top of the atmosphere, W·m⁻²·nm⁻¹, per channel. Radiance
    /// comes out in W·m⁻²·sr⁻¹·nm⁻¹.
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub sun_irradiance: [f64; 3],
    /// Angular radius of the sun disk, rad (0.2666° for the Sun seen from Earth).
    pub sun_angular_radius: f64,
    /// Height of the viewer above the planet's surface, m.
    pub viewer_altitude: f64,
    /// Radius of the planet, m.
    pub planet_radius: f64,
    /// Radius of the top of the atmosphere, m. The homogeneous layers must fit below it.
    pub atmosphere_radius: f64,
    /// Phase-function constants: `"normalized"` (default) or the paper's `"paper"`.
    pub phase: PhaseMode,
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            rayleigh_scattering: [5.802e-6, 13.558e-6, 33.1e-6],
            rayleigh_scale_height: 8_000.0,
            mie_scattering: [3.996e-6; 3],
            mie_absorption: [4.40e-7; 3],
            mie_scale_height: 1_200.0,
            ozone_absorption: [0.0; 3],
            mie_g: 0.8,
            turbidity: None,
            sun_irradiance: [1.474, 1.8504, 1.91198],
            sun_angular_radius: 0.004653,
            viewer_altitude: 0.0,
            planet_radius: 6_360_000.0,
            atmosphere_radius: 6_420_000.0,
            phase: PhaseMode::Normalized,
        }
    }
}

fn rgb_or_scalar<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum RgbOrScalar {
        Scalar(f64),
        Rgb([f64; 3]),
    }
    match RgbOrScalar::deserialize(d) {
        Ok(RgbOrScalar::Scalar(v)) => Ok([v; 3]),
        Ok(RgbOrScalar::Rgb(v)) => Ok(v),
        Err(_) => Err(serde::de::Error::custom(
            "expected a number or an array of three numbers [r, g, b]",
        )),
    }
}

impl Atmosphere {
    /// The Mie scattering coefficient actually used: `mie_scattering`, or Preetham's turbidity
    /// when `turbidity` is set.
    ///
    /// Turbidity is Preetham's definition, `T = (τR + τM)/τR` for the vertical optical thickness
    /// at 550 nm, with his Junge exponent `v = 4`, so haze scales with wavelength as `λ^(2−v)`:
    /// `βM(λ) = (T − 1) · βR(550) · HR/HM · (550 nm/λ)²`.
    #[must_use]
    pub fn mie_scattering_effective(&self) -> [f64; 3] {
        match self.turbidity {
            None => self.mie_scattering,
            Some(t) => {
                let tau_rayleigh = self.rayleigh_scattering[1] * self.rayleigh_scale_height;
                let beta_550 = (t - 1.0) * tau_rayleigh / self.mie_scale_height;
                WAVELENGTHS.map(|l| beta_550 * (WAVELENGTHS[1] / l).powi(2))
            }
        }
    }

    /// Preetham's turbidity of this atmosphere: `turbidity` if set, else `(τR + τM)/τR` of the
    /// vertical column at 550 nm.
    #[must_use]
    pub fn turbidity_effective(&self) -> f64 {
        self.turbidity.unwrap_or_else(|| {
            let tau_r = self.rayleigh_scattering[1] * self.rayleigh_scale_height;
            let tau_m = self.mie_scattering[1] * self.mie_scale_height;
            if tau_r > 0.0 {
                (tau_r + tau_m) / tau_r
            } else {
                1.0
            }
        })
    }

    /// The medium alone: [`Self::phase_free`] without the viewer's altitude (what the physical
    /// tier's τ and Ψ tables depend on).
    #[must_use]
    pub fn medium(&self) -> Atmosphere {
        Atmosphere {
            viewer_altitude: 0.0,
            ..self.phase_free()
        }
    }

    /// The part of the atmosphere tables depend on: everything but the phase function
    /// (`mie_g`, `phase`), which is applied per pixel, with the turbidity resolved. Written as
    /// an [`Atmosphere`] with those fields neutralised, so a field added later counts as a
    /// dependency unless it is excluded here.
    #[must_use]
    pub fn phase_free(&self) -> Atmosphere {
        Atmosphere {
            mie_g: 0.0,
            phase: PhaseMode::Normalized,
            mie_scattering: self.mie_scattering_effective(),
            turbidity: None,
            ..self.clone()
        }
    }

    /// Radius of the viewer's position, m.
    #[must_use]
    pub fn viewer_radius(&self) -> f64 {
        self.planet_radius + self.viewer_altitude
    }

    /// Checks every field against its documented range; the error names the field, its value
    /// and what is allowed.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("rayleigh_scattering", self.rayleigh_scattering),
            ("mie_scattering", self.mie_scattering),
            ("mie_absorption", self.mie_absorption),
            ("ozone_absorption", self.ozone_absorption),
        ] {
            for (c, x) in v.iter().enumerate() {
                check(
                    &format!("{name}[{c}]"),
                    *x,
                    0.0,
                    MAX_COEFFICIENT,
                    "0 <= x <= 0.01 (1/m)",
                )?;
            }
        }
        for (c, x) in self.sun_irradiance.iter().enumerate() {
            check(
                &format!("sun_irradiance[{c}]"),
                *x,
                0.0,
                1e6,
                "0 <= x <= 1e6 (W/m²/nm)",
            )?;
        }
        check(
            "planet_radius",
            self.planet_radius,
            1e3,
            1e8,
            "1e3 <= x <= 1e8 (m)",
        )?;
        let (r0, r1) = (self.planet_radius, 2.0 * self.planet_radius);
        if !(self.atmosphere_radius > r0 && self.atmosphere_radius <= r1) {
            return Err(ParamError::range(
                "atmosphere_radius",
                self.atmosphere_radius,
                format!("planet_radius < x <= 2 * planet_radius, i.e. {r0} < x <= {r1} (m)"),
            ));
        }
        let depth = self.atmosphere_radius - self.planet_radius;
        let within = format!("1 <= x <= atmosphere_radius - planet_radius = {depth} (m)");
        check(
            "rayleigh_scale_height",
            self.rayleigh_scale_height,
            1.0,
            depth,
            &within,
        )?;
        check(
            "mie_scale_height",
            self.mie_scale_height,
            1.0,
            depth,
            &within,
        )?;
        let within = format!("0 <= x <= atmosphere_radius - planet_radius = {depth} (m)");
        check("viewer_altitude", self.viewer_altitude, 0.0, depth, &within)?;
        check(
            "mie_g",
            self.mie_g,
            -MAX_ABS_G,
            MAX_ABS_G,
            "-0.9999 <= g <= 0.9999",
        )?;
        check(
            "sun_angular_radius",
            self.sun_angular_radius,
            1e-5,
            0.1,
            "1e-5 <= x <= 0.1 (rad)",
        )?;
        if let Some(t) = self.turbidity {
            check("turbidity", t, 1.0, 32.0, "1 <= T <= 32")?;
            for (c, x) in self.mie_scattering_effective().iter().enumerate() {
                check(
                    &format!("turbidity (gives mie_scattering[{c}])"),
                    *x,
                    0.0,
                    MAX_COEFFICIENT,
                    "a Mie coefficient of at most 0.01 /m: lower the turbidity",
                )?;
            }
        }
        Ok(())
    }
}

fn check(field: &str, value: f64, lo: f64, hi: f64, allowed: &str) -> Result<(), ParamError> {
    // `contains` is false for NaN, so NaN is rejected with the same message.
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::range(field, value, allowed.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        Atmosphere::default().validate().unwrap();
    }

    #[test]
    fn turbidity_is_the_optical_thickness_ratio() {
        let atm = Atmosphere {
            turbidity: Some(3.0),
            ..Atmosphere::default()
        };
        let bm = atm.mie_scattering_effective();
        // (τR + τM)/τR at 550 nm must give back T.
        let tau_r = atm.rayleigh_scattering[1] * atm.rayleigh_scale_height;
        let tau_m = bm[1] * atm.mie_scale_height;
        approx::assert_relative_eq!((tau_r + tau_m) / tau_r, 3.0, max_relative = 1e-12);
        // λ^-2: the 440 nm channel has (550/440)² of the 550 nm value.
        approx::assert_relative_eq!(
            bm[2] / bm[1],
            (550.0f64 / 440.0).powi(2),
            max_relative = 1e-12
        );
    }

    #[test]
    fn nan_and_out_of_range_name_the_field() {
        let bad = Atmosphere {
            mie_g: f64::NAN,
            ..Atmosphere::default()
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(
            msg.contains("mie_g") && msg.contains("NaN") && msg.contains("0.9999"),
            "{msg}"
        );
        let bad = Atmosphere {
            atmosphere_radius: 6_000_000.0,
            ..Atmosphere::default()
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(
            msg.contains("atmosphere_radius") && msg.contains("6000000"),
            "{msg}"
        );
    }
}
