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
/// reference sky is the real one. It is a column of [`EARTH_OZONE_COLUMN`] in the tent of the
/// physical tier (25 ± 15 km: its vertical optical depth is the peak times 15 km), with the
/// cross sections at 293 K of Serdyuchenko et al. (2014) at 680, 550 and 440 nm, 1.21e-21,
/// 3.50e-21 and 1.58e-22 cm² (the pair Bruneton's 2017 model uses).
pub const EARTH_OZONE: [f64; 3] = [0.650e-6, 1.881e-6, 0.085e-6];

/// The ozone column of [`EARTH_OZONE`], Dobson units (a layer of 10 µm at 0 °C and 1 atm per
/// unit: 2.687e20 molecules/m²). Earth's ranges from about 250 in the tropics to 450 in a
/// spring at high latitudes.
pub const EARTH_OZONE_COLUMN: f64 = 300.0;

/// Standard sea-level pressure, hPa: the pressure [`rayleigh_optical_depth`] is scaled from.
pub const STANDARD_PRESSURE: f64 = 1013.25;

/// The Rayleigh optical depth of the vertical column of dry air at `wavelength` (m) and a
/// pressure at the ground of `pressure` (hPa): Bodhaine, Wood, Dutton & Slusser (1999), *On
/// Rayleigh Optical Depth Calculations*, J. Atmos. Oceanic Technol. 16, 1854–1861, their fit
/// (eq. 30) to the depth computed from air's refractive index and King factor at 360 ppm CO₂,
/// good to 0.01 % from 250 to 850 nm, scaled by `pressure / 1013.25` (the column's mass). At
/// sea level: 0.2426, 0.0971 and 0.0410 at 440, 550 and 680 nm.
#[must_use]
pub fn rayleigh_optical_depth(wavelength: f64, pressure: f64) -> f64 {
    let l2 = (wavelength * 1e6).powi(2);
    let tau = 0.002_152_0 * (1.045_599_6 - 341.290_61 / l2 - 0.902_308_50 * l2)
        / (1.0 + 0.002_705_988_9 / l2 - 85.968_563 * l2);
    tau * pressure / STANDARD_PRESSURE
}

/// The aerosol as sun photometers report it (AERONET's level-2 products): the vertical
/// column's optical depth at 550 nm, its spectral slope, and how much of its extinction is
/// scattering. It sets the haze's coefficients of every channel,
///
/// `βext(λ) = τ550 · (λ / 550 nm)^(−α) / HM`, `βM = ω₀ · βext`, `βMa = (1 − ω₀) · βext`,
///
/// where `HM` is [`Atmosphere::mie_scale_height`] (the layer's thickness, or the profile's
/// scale height: either way the column's depth is `β · HM`). The phase stays
/// [`Atmosphere::mie_g`]. Preetham's turbidity is the special case `τ550 = (T − 1) · τR(550)`,
/// `α = 2` (his Junge exponent 4), `ω₀ = 1` ([`Atmosphere::aerosol_effective`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aerosol {
    /// Aerosol optical depth of the vertical column at 550 nm, dimensionless, 0 to 5 (a clear
    /// continental day is about 0.05–0.15, a hazy one 0.3–0.5).
    pub optical_depth: f64,
    /// Ångström exponent α, `τ(λ) = τ550 · (λ / 550 nm)^(−α)`, −1 to 4: about 1.3–2 for fine
    /// (urban, smoke) particles, 0–0.5 for coarse ones (desert dust, sea salt).
    pub angstrom: f64,
    /// Single-scattering albedo ω₀ (scattering over extinction), 0.3 to 1, the same in every
    /// channel: 0.97–1 for sea salt and clean air, 0.8–0.9 with soot.
    pub single_scattering_albedo: f64,
}

/// Aerosol types with their optical properties at 550 nm, 80 % relative humidity, from OPAC
/// (Hess, Koepke & Schult 1998, *Optical Properties of Aerosols and Clouds: The Software Package
/// OPAC*, BAMS 79(5), 831–844, Table 4): the optical depth of the column, the Ångström
/// exponent (the mean of OPAC's 350–500 nm and 500–800 nm exponents, for a slope across 440–680
/// nm), the single-scattering albedo and the asymmetry g that goes to
/// [`Atmosphere::mie_g`]. The scale height is the atmosphere's own (OPAC's profiles are a
/// mixing layer under a free troposphere, which one exponential does not carry).
pub const AEROSOL_TYPES: &[(&str, Aerosol, f64)] = &[
    ("continental-clean", aerosol(0.064, 1.26, 0.972), 0.709),
    ("continental-average", aerosol(0.151, 1.265, 0.925), 0.703),
    ("continental-polluted", aerosol(0.327, 1.29, 0.892), 0.698),
    ("urban", aerosol(0.643, 1.285, 0.817), 0.689),
    ("desert", aerosol(0.286, 0.185, 0.888), 0.729),
    ("maritime-clean", aerosol(0.090, 0.10, 0.997), 0.772),
    ("maritime-polluted", aerosol(0.117, 0.38, 0.975), 0.756),
];

const fn aerosol(optical_depth: f64, angstrom: f64, single_scattering_albedo: f64) -> Aerosol {
    Aerosol {
        optical_depth,
        angstrom,
        single_scattering_albedo,
    }
}

impl Aerosol {
    /// An aerosol type of [`AEROSOL_TYPES`] by name, with its asymmetry g.
    pub fn of_type(name: &str) -> Result<(Aerosol, f64), ParamError> {
        AEROSOL_TYPES
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|&(_, a, g)| (a, g))
            .ok_or_else(|| ParamError::Range {
                field: "aerosol type".into(),
                value: name.into(),
                allowed: AEROSOL_TYPES
                    .iter()
                    .map(|(n, _, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The column's extinction optical depth in each channel, `τ550 · (λ / 550 nm)^(−α)`.
    #[must_use]
    pub fn optical_depths(&self) -> [f64; 3] {
        WAVELENGTHS.map(|l| self.optical_depth * (l / WAVELENGTHS[1]).powf(-self.angstrom))
    }

    /// Checks each field against its documented range (named `{prefix}.field`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        check(
            &format!("{prefix}.optical_depth"),
            self.optical_depth,
            0.0,
            5.0,
            "0 <= x <= 5",
        )?;
        check(
            &format!("{prefix}.angstrom"),
            self.angstrom,
            -1.0,
            4.0,
            "-1 <= x <= 4",
        )?;
        check(
            &format!("{prefix}.single_scattering_albedo"),
            self.single_scattering_albedo,
            0.3,
            1.0,
            "0.3 <= x <= 1",
        )
    }
}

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
/// The defaults are a clear day on Earth (`presets/clear.toml` holds the same values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Atmosphere {
    /// Rayleigh scattering coefficient βR, 1/m, per channel. Replaced by the air's at
    /// `surface_pressure` when that is set. The default (Bruneton's and Hillaire's, a λ⁻⁴
    /// triple) gives the column 9–13 % more depth than dry air at sea level has (Bodhaine's
    /// 0.0410 / 0.0971 / 0.2426 at 680 / 550 / 440 nm): every reference table of skydome was
    /// measured on it.
    pub rayleigh_scattering: [f64; 3],
    /// The air's pressure at the ground, hPa, 300 to 1100, as a barometer reports it (not
    /// reduced to sea level): when set it replaces `rayleigh_scattering` with the column of
    /// dry air that pressure weighs, Bodhaine's optical depth ([`rayleigh_optical_depth`])
    /// over `rayleigh_scale_height`. 1013.25 at sea level, about 980 at 280 m, 900 at 1 km.
    pub surface_pressure: Option<f64>,
    /// Thickness of the homogeneous Rayleigh layer HR, m (the scale height of the air).
    pub rayleigh_scale_height: f64,
    /// Mie scattering coefficient βM, 1/m: one number for all channels or an RGB triple.
    /// Replaced by the turbidity formula when `turbidity` is set, and by the aerosol's when
    /// `aerosol` is.
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub mie_scattering: [f64; 3],
    /// Mie absorption coefficient βMa, 1/m: one number or an RGB triple. Replaced by the
    /// aerosol's when `aerosol` is set.
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub mie_absorption: [f64; 3],
    /// Thickness of the homogeneous Mie (haze) layer HM, m.
    pub mie_scale_height: f64,
    /// Ozone absorption at the peak of its layer (a tent 25 ± 15 km up), 1/m: one number or an
    /// RGB triple. Earth's is about `[0.650e-6, 1.881e-6, 0.085e-6]`; it turns the twilight sky
    /// blue. Only the physical tier models it (default 0: off).
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub ozone_absorption: [f64; 3],
    /// The ozone column as ozone spectrometers and satellites report it, Dobson units, 0 to
    /// 1000: when set it replaces `ozone_absorption` (Earth's cross sections, [`EARTH_OZONE`]
    /// at [`EARTH_OZONE_COLUMN`]).
    pub ozone_column: Option<f64>,
    /// Henyey–Greenstein asymmetry g of the haze, dimensionless, `|g| ≤ 0.9999`.
    pub mie_g: f64,
    /// A second Henyey–Greenstein lobe of the haze's phase (a two-term Henyey–Greenstein
    /// phase, `(1 − w)·φHG(mie_g) + w·φHG(mie_g2)`): its asymmetry, `|g| ≤ 0.9999` (about
    /// −0.2 to −0.5 for the backward scattering of real aerosol, 0.3–0.6 for the broad part
    /// under a sharper forward peak). Default 0.
    pub mie_g2: f64,
    /// The share `w` of the haze's scattering in the second lobe, 0 to 1. Default 0: one lobe.
    pub mie_g2_share: f64,
    /// Preetham's turbidity T (ratio of the vertical optical thickness of haze plus air to that of
    /// air alone, at 550 nm), dimensionless, 1 to 32. When set it replaces `mie_scattering`.
    pub turbidity: Option<f64>,
    /// The aerosol as measured (optical depth at 550 nm, Ångström exponent, single-scattering
    /// albedo): when set it replaces `mie_scattering` and `mie_absorption` (TOML: an
    /// `[atmosphere.aerosol]` table). Not together with `turbidity`.
    pub aerosol: Option<Aerosol>,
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
    /// Reflectance of the ground, a Lambert surface, 0 to 1 per channel (one number or an RGB
    /// triple; default `[0.12, 0.11, 0.09]`, soil and grass). It is the ground the dome draws,
    /// and the physical tier bounces the sunlight and skylight it reflects back into the air's
    /// multiple scattering (the paper's tier has no multiple scattering to carry it).
    #[serde(deserialize_with = "rgb_or_scalar")]
    pub ground_albedo: [f64; 3],
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            rayleigh_scattering: [5.802e-6, 13.558e-6, 33.1e-6],
            rayleigh_scale_height: 8_000.0,
            surface_pressure: None,
            mie_scattering: [3.996e-6; 3],
            mie_absorption: [4.40e-7; 3],
            mie_scale_height: 1_200.0,
            ozone_absorption: [0.0; 3],
            ozone_column: None,
            mie_g: 0.8,
            mie_g2: 0.0,
            mie_g2_share: 0.0,
            turbidity: None,
            aerosol: None,
            sun_irradiance: [1.474, 1.8504, 1.91198],
            sun_angular_radius: 0.004653,
            viewer_altitude: 0.0,
            planet_radius: 6_360_000.0,
            atmosphere_radius: 6_420_000.0,
            phase: PhaseMode::Normalized,
            ground_albedo: [0.12, 0.11, 0.09],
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
    /// The Rayleigh scattering coefficient actually used: `rayleigh_scattering`, or the air's
    /// at `surface_pressure` when that is set.
    #[must_use]
    pub fn rayleigh_scattering_effective(&self) -> [f64; 3] {
        match self.surface_pressure {
            Some(_) => WAVELENGTHS.map(|l| self.rayleigh_of_pressure(l).unwrap_or_default()),
            None => self.rayleigh_scattering,
        }
    }

    /// βR (1/m) at any `wavelength` (m) of the air `surface_pressure` weighs, Bodhaine's
    /// column over `rayleigh_scale_height`; None where no pressure is set (the coefficients
    /// are then known at the three samples only).
    #[must_use]
    pub fn rayleigh_of_pressure(&self, wavelength: f64) -> Option<f64> {
        self.surface_pressure
            .map(|p| rayleigh_optical_depth(wavelength, p) / self.rayleigh_scale_height)
    }

    /// The Mie scattering coefficient actually used: `mie_scattering`, or the aerosol's
    /// ([`Aerosol`]) when `aerosol` is set, or Preetham's turbidity when `turbidity` is.
    ///
    /// Turbidity is Preetham's definition, `T = (τR + τM)/τR` for the vertical optical thickness
    /// at 550 nm, with his Junge exponent `v = 4`, so haze scales with wavelength as `λ^(2−v)`:
    /// `βM(λ) = (T − 1) · βR(550) · HR/HM · (550 nm/λ)²`.
    #[must_use]
    pub fn mie_scattering_effective(&self) -> [f64; 3] {
        match (self.aerosol, self.turbidity) {
            (Some(a), _) => self.aerosol_coefficients(&a, a.single_scattering_albedo),
            (None, Some(t)) => {
                let tau_rayleigh =
                    self.rayleigh_scattering_effective()[1] * self.rayleigh_scale_height;
                let beta_550 = (t - 1.0) * tau_rayleigh / self.mie_scale_height;
                WAVELENGTHS.map(|l| beta_550 * (WAVELENGTHS[1] / l).powi(2))
            }
            (None, None) => self.mie_scattering,
        }
    }

    /// The ozone absorption at the tent's peak actually used: `ozone_absorption`, or the
    /// column's when `ozone_column` is set.
    #[must_use]
    pub fn ozone_absorption_effective(&self) -> [f64; 3] {
        self.ozone_column.map_or(self.ozone_absorption, |du| {
            EARTH_OZONE.map(|b| b * du / EARTH_OZONE_COLUMN)
        })
    }

    /// The Mie absorption coefficient actually used: `mie_absorption`, or the aerosol's when
    /// `aerosol` is set.
    #[must_use]
    pub fn mie_absorption_effective(&self) -> [f64; 3] {
        match self.aerosol {
            Some(a) => self.aerosol_coefficients(&a, 1.0 - a.single_scattering_albedo),
            None => self.mie_absorption,
        }
    }

    /// `share` of the aerosol's extinction coefficient in each channel, 1/m.
    fn aerosol_coefficients(&self, a: &Aerosol, share: f64) -> [f64; 3] {
        a.optical_depths()
            .map(|tau| share * tau / self.mie_scale_height)
    }

    /// The haze as a photometer would report it, whichever way it was given: `aerosol` if
    /// set; for a turbidity T, `τ550 = (T − 1) · τR(550)`, `α = 2`, `ω₀ = 1` (Preetham's haze
    /// scatters only); for plain coefficients, the 550 nm column and albedo and the slope
    /// fitted through the 440 and 680 nm channels (0 when one of them is empty).
    #[must_use]
    pub fn aerosol_effective(&self) -> Aerosol {
        if let Some(a) = self.aerosol {
            return a;
        }
        let (s, k) = (
            self.mie_scattering_effective(),
            self.mie_absorption_effective(),
        );
        let ext: [f64; 3] = std::array::from_fn(|c| s[c] + k[c]);
        let tau = ext.map(|b| b * self.mie_scale_height);
        let angstrom = if tau[0] > 0.0 && tau[2] > 0.0 {
            -(tau[2] / tau[0]).ln() / (WAVELENGTHS[2] / WAVELENGTHS[0]).ln()
        } else {
            0.0
        };
        Aerosol {
            optical_depth: tau[1],
            angstrom,
            single_scattering_albedo: if ext[1] > 0.0 { s[1] / ext[1] } else { 1.0 },
        }
    }

    /// Preetham's turbidity of this atmosphere: `turbidity` if set, else `(τR + τM)/τR` of the
    /// vertical column at 550 nm, with the haze's scattering as set (by `aerosol`, or by
    /// `mie_scattering`).
    #[must_use]
    pub fn turbidity_effective(&self) -> f64 {
        self.turbidity.unwrap_or_else(|| {
            let tau_r = self.rayleigh_scattering_effective()[1] * self.rayleigh_scale_height;
            let tau_m = self.mie_scattering_effective()[1] * self.mie_scale_height;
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
    /// (`mie_g`, `mie_g2`, `mie_g2_share`, `phase`), which is applied per pixel, with the
    /// turbidity resolved. Written as an [`Atmosphere`] with those fields neutralised, so a
    /// field added later counts as a dependency unless it is excluded here.
    #[must_use]
    pub fn phase_free(&self) -> Atmosphere {
        Atmosphere {
            mie_g: 0.0,
            mie_g2: 0.0,
            mie_g2_share: 0.0,
            phase: PhaseMode::Normalized,
            rayleigh_scattering: self.rayleigh_scattering_effective(),
            surface_pressure: None,
            mie_scattering: self.mie_scattering_effective(),
            mie_absorption: self.mie_absorption_effective(),
            ozone_absorption: self.ozone_absorption_effective(),
            ozone_column: None,
            turbidity: None,
            aerosol: None,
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
        for (c, x) in self.ground_albedo.iter().enumerate() {
            check(&format!("ground_albedo[{c}]"), *x, 0.0, 1.0, "0 <= x <= 1")?;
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
            "mie_g2",
            self.mie_g2,
            -MAX_ABS_G,
            MAX_ABS_G,
            "-0.9999 <= g <= 0.9999",
        )?;
        check("mie_g2_share", self.mie_g2_share, 0.0, 1.0, "0 <= x <= 1")?;
        check(
            "sun_angular_radius",
            self.sun_angular_radius,
            1e-5,
            0.1,
            "1e-5 <= x <= 0.1 (rad)",
        )?;
        if let Some(a) = &self.aerosol {
            if let Some(t) = self.turbidity {
                return Err(ParamError::Range {
                    field: "turbidity".into(),
                    value: format!("{t} beside an aerosol table"),
                    allowed: "no turbidity where the aerosol is given: one of the two".into(),
                });
            }
            a.validate("aerosol")?;
            for (name, v) in [
                ("mie_scattering", self.mie_scattering_effective()),
                ("mie_absorption", self.mie_absorption_effective()),
            ] {
                for (c, x) in v.iter().enumerate() {
                    check(
                        &format!("aerosol (gives {name}[{c}])"),
                        *x,
                        0.0,
                        MAX_COEFFICIENT,
                        "a Mie coefficient of at most 0.01 /m: lower the optical depth",
                    )?;
                }
            }
        }
        if let Some(p) = self.surface_pressure {
            check(
                "surface_pressure",
                p,
                300.0,
                1100.0,
                "300 <= x <= 1100 (hPa at the ground; 1013.25 at sea level)",
            )?;
        }
        if let Some(du) = self.ozone_column {
            check(
                "ozone_column",
                du,
                0.0,
                1000.0,
                "0 <= x <= 1000 (Dobson units; Earth's is 250 to 450)",
            )?;
        }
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
    use approx::assert_relative_eq;

    #[test]
    fn defaults_validate() {
        Atmosphere::default().validate().unwrap();
    }

    #[test]
    fn an_ozone_column_is_earths_absorption_in_proportion() {
        let atm = |du| Atmosphere {
            ozone_absorption: [1.0e-6; 3],
            ozone_column: Some(du),
            ..Atmosphere::default()
        };
        assert_eq!(
            atm(EARTH_OZONE_COLUMN).ozone_absorption_effective(),
            EARTH_OZONE
        );
        let half = atm(150.0).ozone_absorption_effective();
        for c in 0..3 {
            assert_relative_eq!(half[c], 0.5 * EARTH_OZONE[c], max_relative = 1e-12);
        }
        // 300 DU is 8.06e22 molecules/m²; at 550 nm, 3.50e-25 m² each: τ = 0.0282, the tent's
        // peak times 15 km.
        let tau = EARTH_OZONE_COLUMN * 2.687e20 * 3.50e-25;
        assert_relative_eq!(EARTH_OZONE[1] * 15_000.0, tau, max_relative = 2e-3);
        assert_eq!(atm(300.0).phase_free().ozone_column, None);
    }

    /// Bodhaine's fit against the depth it fits, computed here from first principles: the
    /// cross section of a molecule from dry air's refractive index (Peck & Reeder 1972, at
    /// 360 ppm CO₂) and King factor (Bates 1984), times the molecules the column of 1013.25
    /// hPa weighs under sea-level gravity at 45°. Within 0.3 %: Bodhaine weighs the column
    /// under the gravity at its centre of mass, a few km up, which is 0.2 % less.
    #[test]
    fn the_rayleigh_depth_is_the_columns_scattering() {
        for nm in [380.0f64, 440.0, 550.0, 680.0, 780.0] {
            let (l, li2) = (nm * 1e-9, (1e3 / nm) * (1e3 / nm));
            let co2 = 360e-6;
            let n300 =
                (8_060.51 + 2_480_990.0 / (132.274 - li2) + 17_455.7 / (39.329_57 - li2)) * 1e-8;
            let n = 1.0 + n300 * (1.0 + 0.54 * (co2 - 0.0003));
            let king_n2 = 1.034 + 3.17e-4 * li2;
            let king_o2 = 1.096 + 1.385e-3 * li2 + 1.448e-4 * li2 * li2;
            let c = co2 * 100.0;
            let king = (78.084 * king_n2 + 20.946 * king_o2 + 0.934 + 1.15 * c)
                / (78.084 + 20.946 + 0.934 + c);
            let molecules_per_m3 = 2.546_899e25f64;
            let n2 = n * n;
            let cross_section = 24.0 * std::f64::consts::PI.powi(3) * (n2 - 1.0).powi(2)
                / (l.powi(4) * molecules_per_m3.powi(2) * (n2 + 2.0).powi(2))
                * king;
            let molar_mass = (15.0556 * co2 + 28.9595) * 1e-3;
            let column = 101_325.0 * 6.022_136_7e23 / (molar_mass * 9.806_16);
            assert_relative_eq!(
                rayleigh_optical_depth(l, STANDARD_PRESSURE),
                cross_section * column,
                max_relative = 3e-3
            );
        }
        // The pressure weighs the column; the coefficient is the depth over HR.
        let atm = Atmosphere {
            surface_pressure: Some(506.625),
            ..Atmosphere::default()
        };
        let beta = atm.rayleigh_scattering_effective();
        for (c, l) in WAVELENGTHS.iter().enumerate() {
            assert_relative_eq!(
                beta[c] * atm.rayleigh_scale_height,
                0.5 * rayleigh_optical_depth(*l, STANDARD_PRESSURE),
                max_relative = 1e-12
            );
        }
        assert_eq!(atm.phase_free().surface_pressure, None);
        assert_eq!(atm.phase_free().rayleigh_scattering, beta);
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

    #[test]
    fn an_aerosol_sets_the_columns_slope_and_albedo() {
        let aerosol = Aerosol {
            optical_depth: 0.2,
            angstrom: 1.4,
            single_scattering_albedo: 0.9,
        };
        let atm = Atmosphere {
            aerosol: Some(aerosol),
            ..Atmosphere::default()
        };
        atm.validate().unwrap();
        let (s, k) = (
            atm.mie_scattering_effective(),
            atm.mie_absorption_effective(),
        );
        let tau: [f64; 3] = std::array::from_fn(|c| (s[c] + k[c]) * atm.mie_scale_height);
        // The column at 550 nm, the power law across the channels, the albedo in each.
        assert_relative_eq!(tau[1], 0.2, max_relative = 1e-12);
        assert_relative_eq!(
            tau[2] / tau[1],
            (440.0f64 / 550.0).powf(-1.4),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            tau[0] / tau[1],
            (680.0f64 / 550.0).powf(-1.4),
            max_relative = 1e-12
        );
        for c in 0..3 {
            assert_relative_eq!(s[c] / (s[c] + k[c]), 0.9, max_relative = 1e-12);
        }
        // Preetham's turbidity sees the aerosol's scattering.
        let tau_r = atm.rayleigh_scattering[1] * atm.rayleigh_scale_height;
        assert_relative_eq!(
            atm.turbidity_effective(),
            1.0 + 0.9 * 0.2 / tau_r,
            max_relative = 1e-12
        );
        // What a photometer reports comes back as given, and through plain coefficients.
        assert_eq!(atm.aerosol_effective(), aerosol);
        let plain = atm.phase_free();
        assert_eq!(plain.aerosol, None);
        let back = plain.aerosol_effective();
        assert_relative_eq!(back.optical_depth, 0.2, max_relative = 1e-12);
        assert_relative_eq!(back.angstrom, 1.4, max_relative = 1e-12);
        assert_relative_eq!(back.single_scattering_albedo, 0.9, max_relative = 1e-12);
    }

    #[test]
    fn turbidity_is_an_aerosol_of_slope_two_that_only_scatters() {
        let hazy = Atmosphere {
            turbidity: Some(3.0),
            mie_absorption: [0.0; 3],
            ..Atmosphere::default()
        };
        let a = hazy.aerosol_effective();
        let tau_r = hazy.rayleigh_scattering[1] * hazy.rayleigh_scale_height;
        assert_relative_eq!(a.optical_depth, 2.0 * tau_r, max_relative = 1e-12);
        assert_relative_eq!(a.angstrom, 2.0, max_relative = 1e-12);
        assert_relative_eq!(a.single_scattering_albedo, 1.0);
        let same = Atmosphere {
            turbidity: None,
            aerosol: Some(a),
            ..hazy.clone()
        };
        for (x, y) in same
            .mie_scattering_effective()
            .iter()
            .zip(hazy.mie_scattering_effective())
        {
            assert_relative_eq!(*x, y, max_relative = 1e-12);
        }
    }

    #[test]
    fn aerosols_are_refused_by_name() {
        let both = Atmosphere {
            turbidity: Some(2.0),
            aerosol: Some(AEROSOL_TYPES[0].1),
            ..Atmosphere::default()
        };
        let msg = both.validate().unwrap_err().to_string();
        assert!(
            msg.contains("turbidity") && msg.contains("aerosol"),
            "{msg}"
        );
        let thick = Atmosphere {
            aerosol: Some(Aerosol {
                single_scattering_albedo: f64::NAN,
                ..AEROSOL_TYPES[0].1
            }),
            ..Atmosphere::default()
        };
        let msg = thick.validate().unwrap_err().to_string();
        assert!(msg.contains("aerosol.single_scattering_albedo"), "{msg}");
        let msg = Aerosol::of_type("volcanic").unwrap_err().to_string();
        assert!(
            msg.contains("volcanic") && msg.contains("maritime-clean"),
            "{msg}"
        );
        for (name, aerosol, g) in AEROSOL_TYPES {
            let atm = Atmosphere {
                aerosol: Some(*aerosol),
                mie_g: *g,
                ..Atmosphere::default()
            };
            atm.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(Aerosol::of_type(name).unwrap(), (*aerosol, *g));
        }
        let toml = "[atmosphere.aerosol]\noptical_depth = 0.1\nangstrom = 1.3\nsingle_scattering_albedo = 0.95\n";
        let p = crate::preset::Preset::from_toml(toml, "test").unwrap();
        assert_eq!(p.atmosphere.aerosol.unwrap().angstrom, 1.3);
    }
}
