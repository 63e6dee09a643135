//! A scene as a preset describes it: where the sun (and the moon) are, and how the sky is
//! looked at. [`SkyParams`] is the resolved form the renderer takes.

use serde::{Deserialize, Serialize};

use crate::astro::{SkyPosition, UtcTime};
use crate::atmosphere::Atmosphere;
use crate::clouds::Clouds;
use crate::colour::{ToneMap, WhiteBalance};
use crate::error::ParamError;
use crate::lut::LutSettings;
use crate::quality::Quality;

/// The `[sun]` table: angles, or a date and a place (which also place the moon).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SunSettings {
    /// Zenith angle, degrees (0 to 180), when no date is given.
    pub zenith: f64,
    /// Azimuth, degrees from north through east, when no date is given.
    pub azimuth: f64,
    /// ISO 8601 date and time, e.g. `2024-06-21T19:30:00Z`; replaces the angles.
    pub date: Option<String>,
    /// Latitude, degrees north (−90 to 90), with `date`.
    pub latitude: f64,
    /// Longitude, degrees east (−180 to 180), with `date`.
    pub longitude: f64,
}

impl Default for SunSettings {
    fn default() -> Self {
        Self {
            zenith: 40.0,
            azimuth: 200.0,
            date: None,
            latitude: 48.85,
            longitude: 2.35,
        }
    }
}

/// The `[moon]` table, used when the sun has no date (with a date the moon follows it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoonSettings {
    /// Whether there is a moon.
    pub visible: bool,
    /// Zenith angle, degrees.
    pub zenith: f64,
    /// Azimuth, degrees.
    pub azimuth: f64,
}

impl Default for MoonSettings {
    fn default() -> Self {
        Self {
            visible: false,
            zenith: 60.0,
            azimuth: 120.0,
        }
    }
}

/// The `[render]` table: how the sky is looked at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderSettings {
    /// Exposure compensation, EV (stops), −20 to 20.
    pub exposure_ev: f32,
    /// Whether the exposure follows the sky's brightness (on: day and night both readable).
    pub auto_exposure: bool,
    /// Height of the cloud plane above the viewer, m (100 to 20 000).
    pub cloud_height: f32,
    /// Ground distance one cloud texture spans, m (100 to 1e6).
    pub cloud_tile: f32,
    /// Star brightness multiplier, 0 to 100.
    pub star_brightness: f32,
    /// The moonless night sky's own light at the zenith (airglow and faint starlight), V
    /// mag/arcsec², 15 to 30: 21.9 at a dark site (the default), about 19 under a suburb's
    /// light, 30 for none to speak of (its colour and its rise towards the horizon: the README).
    pub night_glow: f32,
    /// Whether the cloud layers are mixed once per frame into one texture (one fetch per pixel
    /// instead of one per layer; the layers are resampled once more, at the texels). Default on.
    pub premix_clouds: bool,
    /// The LUT sizes and format.
    pub lut: LutSettings,
    /// The aerial-perspective volume (`[render.aerial]`).
    pub aerial: AerialSettings,
    /// `{ auto = { max_error = 0.05 } }` (the default: the cheapest method and LUT
    /// configuration of the benchmark table within that error, in place of `lut`'s) or
    /// `"fixed"` (`lut` as it is). A host that sets `lut` to draw a method of its own sets this
    /// to [`Quality::Fixed`] too.
    pub quality: Quality,
    /// What displays as white: `"sun"` (the sun 30° from the zenith through this atmosphere,
    /// the default) or `"d65"` (no adaptation). It applies to every colour handed out, `SkyLighting` too.
    pub white_balance: WhiteBalance,
    /// The display's curve: `"filmic"` (the ACES curve on the largest channel, the default:
    /// hues hold), `"neutral"` (Khronos PBR Neutral) or `"aces-fit"` (Narkowicz's per-channel
    /// fit, the earlier look).
    pub tone_map: ToneMap,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            exposure_ev: 0.0,
            auto_exposure: true,
            cloud_height: 2_000.0,
            cloud_tile: 16_000.0,
            star_brightness: 1.0,
            night_glow: 21.9,
            premix_clouds: true,
            lut: LutSettings::default(),
            aerial: Default::default(),
            quality: Quality::default(),
            white_balance: WhiteBalance::Sun,
            tone_map: ToneMap::Filmic,
        }
    }
}

fn range(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ParamError::Range {
            field: field.into(),
            value: format!("{v:?}"),
            allowed: format!("{lo} <= x <= {hi}"),
        })
    }
}

impl RenderSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        range(
            "render.exposure_ev",
            f64::from(self.exposure_ev),
            -20.0,
            20.0,
        )?;
        range(
            "render.cloud_height",
            f64::from(self.cloud_height),
            100.0,
            20_000.0,
        )?;
        range("render.cloud_tile", f64::from(self.cloud_tile), 100.0, 1e6)?;
        range(
            "render.star_brightness",
            f64::from(self.star_brightness),
            0.0,
            100.0,
        )?;
        range("render.night_glow", f64::from(self.night_glow), 15.0, 30.0)?;
        self.quality.validate()?;
        self.aerial.validate()?;
        self.lut.validate(crate::gpu::PORTABLE_TEXTURE_SIZE)
    }
}

/// Checks a position in the sky: zenith 0 to 180°, azimuth −360 to 720° (`name` is the table).
fn position(name: &str, zenith: f64, azimuth: f64) -> Result<(), ParamError> {
    range(&format!("{name}.zenith"), zenith, 0.0, 180.0)?;
    range(&format!("{name}.azimuth"), azimuth, -360.0, 720.0)
}

impl MoonSettings {
    /// Checks every field, whether the moon is shown or not (a bad value is an error before it
    /// is used).
    pub fn validate(&self) -> Result<(), ParamError> {
        position("moon", self.zenith, self.azimuth)
    }
}

impl SunSettings {
    /// Checks every field (and parses the date).
    pub fn validate(&self) -> Result<(), ParamError> {
        position("sun", self.zenith, self.azimuth)?;
        range("sun.latitude", self.latitude, -90.0, 90.0)?;
        range("sun.longitude", self.longitude, -180.0, 180.0)?;
        if let Some(d) = &self.date {
            parse_date(d)?;
        }
        Ok(())
    }
}

/// `sun.date`, read.
pub(crate) fn parse_date(d: &str) -> Result<UtcTime, ParamError> {
    UtcTime::parse_iso8601(d).map_err(|e| ParamError::Invalid {
        field: "sun.date".into(),
        value: d.to_string(),
        reason: e.to_string(),
    })
}

/// The moon as the renderer needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoonState {
    /// Where it is.
    pub position: SkyPosition,
}

/// The `[render.aerial]` table: the aerial-perspective volume.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AerialSettings {
    /// Directions per side of a slice (the panorama's map: columns around, rows from the
    /// zenith to the nadir), even, 8 to 512.
    pub size: u32,
    /// Distance slices, 2 to 256 (`size × slices` ≤ 8192 rows).
    pub slices: u32,
    /// The farthest slice's distance, m (100 to 1e7); beyond it the farthest slice is used.
    pub distance: f32,
}

impl Default for AerialSettings {
    fn default() -> Self {
        Self {
            size: 64,
            slices: 32,
            distance: 100_000.0,
        }
    }
}

impl AerialSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        let range = |field: &str, v: String, allowed: &str, ok: bool| {
            if ok {
                Ok(())
            } else {
                Err(ParamError::Range {
                    field: format!("render.aerial.{field}"),
                    value: v,
                    allowed: allowed.into(),
                })
            }
        };
        let s = self.size;
        range(
            "size",
            s.to_string(),
            "an even number, 8 <= x <= 512",
            (8..=512).contains(&s) && s.is_multiple_of(2),
        )?;
        range(
            "slices",
            self.slices.to_string(),
            "2 <= x <= 256, size × slices <= 8192",
            (2..=256).contains(&self.slices) && s * self.slices <= 8192,
        )?;
        let d = f64::from(self.distance);
        range(
            "distance",
            format!("{d:?}"),
            "100 <= x <= 1e7 (m)",
            (100.0..=1e7).contains(&d),
        )
    }
}

/// Everything [`crate::render::SkyRenderer::prepare`] needs, resolved from a
/// [`crate::preset::Preset`] ([`SkyParams::from_preset`]). The default is the default preset:
/// the sun at zenith 40°, azimuth 200°, no date.
#[derive(Clone, Debug, PartialEq)]
pub struct SkyParams {
    /// The air.
    pub atmosphere: Atmosphere,
    /// The clouds.
    pub clouds: Clouds,
    /// The sun.
    pub sun: SkyPosition,
    /// The moon, if up or asked for.
    pub moon: Option<MoonState>,
    /// Where the stars stand: the rotation from ICRS to the sky's (east, up, north) axes at the
    /// preset's date and place ([`crate::astro::enu_from_icrs`]; without a date, J2000.0's noon
    /// at its place).
    pub enu_from_icrs: glam::DMat3,
    /// Venus, Jupiter, Mars and Saturn at the same instant ([`crate::astro::Planet::ALL`]).
    pub planets: [crate::astro::PlanetView; 4],
    /// Exposure, ground, cloud plane, stars, LUT settings.
    pub render: RenderSettings,
}

impl SkyParams {
    /// Checks the sun's and the moon's positions (the other parts have their own `validate`).
    pub fn validate_positions(&self) -> Result<(), ParamError> {
        position("sun", self.sun.zenith, self.sun.azimuth)?;
        match &self.moon {
            Some(m) => position("moon", m.position.zenith, m.position.azimuth),
            None => Ok(()),
        }
    }
}
