//! Scene presets: TOML files under `presets/`, built into the binary so `--preset NAME`
//! works from any directory.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::astro::{enu_from_icrs, moon_position, sun_position, Planet, SkyPosition, UtcTime};

/// The stars' instant for a preset without a date: J2000.0, 2000-01-01 12:00 (UT).
const J2000: UtcTime = UtcTime {
    year: 2000,
    month: 1,
    day: 1,
    hours: 12.0,
};
use crate::atmosphere::Atmosphere;
use crate::clouds::Clouds;
use crate::error::ParamError;
use crate::quality::Quality;
use crate::scene::{parse_date, MoonSettings, MoonState, RenderSettings, SkyParams, SunSettings};

/// The built-in presets: name and TOML text.
pub const BUILTIN: &[(&str, &str)] = &[
    ("clear", include_str!("../presets/clear.toml")),
    ("hazy", include_str!("../presets/hazy.toml")),
    ("light-clouds", include_str!("../presets/light-clouds.toml")),
    ("overcast", include_str!("../presets/overcast.toml")),
    ("sunset", include_str!("../presets/sunset.toml")),
    ("night", include_str!("../presets/night.toml")),
    ("moonless", include_str!("../presets/moonless.toml")),
];

/// The name of the preset used when none is given.
pub const DEFAULT_PRESET: &str = "clear";

/// A scene description as stored in a preset file. Every table is optional and defaults to the
/// clear-day values; unknown tables and keys are errors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Preset {
    /// The `[atmosphere]` table.
    pub atmosphere: Atmosphere,
    /// The `[clouds]` table (and `[clouds.noise]`).
    pub clouds: Clouds,
    /// The `[sun]` table.
    pub sun: SunSettings,
    /// The `[moon]` table.
    pub moon: MoonSettings,
    /// The `[render]` table (and `[render.lut]`).
    pub render: RenderSettings,
}

impl Preset {
    /// Parses and validates a preset. `source_name` (a path or preset name) starts every error.
    /// A preset that names `render.lut.method` and no `render.quality` is drawn with that
    /// method ([`Quality::Fixed`]); without either, the default budget chooses
    /// ([`Quality::Auto`]).
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ParamError> {
        let mut preset: Preset = toml::from_str(text).map_err(|e| {
            let mut message = e.to_string().trim_end().to_string();
            if message.contains("unknown field `ground_albedo`") {
                // Presets written before the ground lit the air kept it under [render].
                message.push_str(
                    "\n(the ground's albedo is `ground_albedo` in [atmosphere]: the physical \
                     tier bounces its light into the sky)",
                );
            }
            ParamError::Parse {
                source_name: source_name.to_string(),
                message,
            }
        })?;
        // It parsed as a preset, so it parses as a table.
        let table: toml::Table = text.parse().unwrap_or_default();
        let render = table.get("render");
        let names_method = render
            .and_then(|r| r.get("lut"))
            .and_then(|l| l.get("method"))
            .is_some();
        if names_method && render.and_then(|r| r.get("quality")).is_none() {
            preset.render.quality = Quality::Fixed;
        }
        preset.validate().map_err(|e| ParamError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        Ok(preset)
    }

    /// Checks every table; the error names the field (`atmosphere.turbidity`, `sun.zenith`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.atmosphere
            .validate()
            .map_err(|e| e.within("atmosphere"))?;
        self.clouds.validate(crate::gpu::PORTABLE_TEXTURE_SIZE)?;
        self.sun.validate()?;
        self.moon.validate()?;
        self.render.validate()
    }

    /// Reads and validates a preset file.
    pub fn load(path: &Path) -> Result<Self, ParamError> {
        let text = std::fs::read_to_string(path).map_err(|cause| ParamError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// One of the built-in presets, by name.
    pub fn builtin(name: &str) -> Result<Self, ParamError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| ParamError::UnknownPreset {
                    name: name.to_string(),
                    available: BUILTIN
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
        Self::from_toml(text, &format!("preset `{name}`"))
    }

    /// The scene to use: the file if given, else the named preset, else the default preset.
    pub fn resolve(preset: Option<&str>, file: Option<&Path>) -> Result<Self, ParamError> {
        match file {
            Some(path) => Self::load(path),
            None => Self::builtin(preset.unwrap_or(DEFAULT_PRESET)),
        }
    }
}

impl Default for SkyParams {
    fn default() -> Self {
        Self::fixed(&Preset::default())
    }
}

impl SkyParams {
    /// A preset with its sun and moon where its fields put them (its date ignored).
    fn fixed(preset: &Preset) -> Self {
        let (s, m) = (&preset.sun, &preset.moon);
        Self {
            atmosphere: preset.atmosphere.clone(),
            clouds: preset.clouds,
            sun: SkyPosition {
                zenith: s.zenith,
                azimuth: s.azimuth,
            },
            moon: m.visible.then_some(MoonState {
                position: SkyPosition {
                    zenith: m.zenith,
                    azimuth: m.azimuth,
                },
            }),
            enu_from_icrs: enu_from_icrs(&J2000, s.latitude, s.longitude),
            planets: Planet::ALL.map(|p| p.at(&J2000)),
            render: preset.render.clone(),
        }
    }

    /// Resolves a preset: the sun (and moon) from the date if it has one.
    pub fn from_preset(preset: &Preset) -> Result<Self, ParamError> {
        let s = &preset.sun;
        let Some(d) = &s.date else {
            return Ok(Self::fixed(preset));
        };
        let mut params = Self::fixed(preset);
        params.set_date(&parse_date(d)?, s.latitude, s.longitude);
        Ok(params)
    }

    /// Puts the sun, the moon and the stars where they stand at `time` seen from `latitude`
    /// and `longitude` (degrees north and east): what a clock running over a scene changes.
    /// `time.hours` may run past 24 (the Julian day counts on).
    pub fn set_date(&mut self, time: &UtcTime, latitude: f64, longitude: f64) {
        let (moon, _) = moon_position(time, latitude, longitude);
        self.sun = sun_position(time, latitude, longitude);
        self.moon = Some(MoonState { position: moon });
        self.enu_from_icrs = enu_from_icrs(time, latitude, longitude);
        self.planets = Planet::ALL.map(|p| p.at(time));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_and_clear_is_the_default() {
        for (name, _) in BUILTIN {
            Preset::builtin(name).unwrap();
        }
        assert_eq!(
            Preset::builtin("clear").unwrap().atmosphere,
            Atmosphere::default()
        );
    }

    #[test]
    fn an_unshown_moon_is_checked_too() {
        for (table, field) in [
            ("[moon]\nvisible = false\nzenith = nan\n", "moon.zenith"),
            ("[moon]\nvisible = false\nazimuth = inf\n", "moon.azimuth"),
            ("[moon]\nvisible = true\nzenith = 181.0\n", "moon.zenith"),
        ] {
            let e = Preset::from_toml(table, "p.toml").unwrap_err().to_string();
            assert!(e.contains(field) && e.contains("p.toml"), "{table}: {e}");
        }
    }
}
