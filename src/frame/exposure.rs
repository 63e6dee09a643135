//! Exposure: fixed, or following the sky. Auto exposure meters the f64 model at a few directions
//! (cheap, on the CPU) so that day and night skies both land in the tone curve's range.

use crate::model::geometry::direction;
use crate::model::SkyModel;
use crate::scene::SkyParams;

/// Radiance (W/m²/sr/nm, mean of the channels) that maps to mid-grey at 0 EV (the meter shader
/// gets it, and the next two, as pipeline constants).
pub const KEY: f64 = 0.18;
/// The darkest sky auto exposure adapts to: about a moonlit sky's, so that a night looks like
/// one. A clear moonless night's own light ([`super::night_glow`]: 3·10⁻⁹ at the zenith, 10⁻⁸
/// low down) then shows dark, as it does to the eye; `render.exposure_ev` lifts it.
pub const NIGHT_FLOOR: f64 = 5e-7;
/// The fixed exposure at 0 EV, tuned for a day sky (noon zenith ≈ 0.05 W/m²/sr/nm → 0.5).
pub const FIXED_EXPOSURE: f64 = 10.0;

/// Mean radiance of the sky the camera meters: the zenith and four directions 20° above the
/// horizon, sun and moon (at their irradiance) included as light sources of the sky, and the
/// night sky's own glow.
#[must_use]
pub fn metered_radiance(params: &SkyParams, model: &dyn SkyModel) -> f64 {
    let (sun, moon) = lights(params);
    let mut sum = 0.0;
    for (z, a) in METER_PROBES {
        let view = direction(f64::to_radians(z), f64::to_radians(a));
        let s = model.sample(view, sun);
        let glow = super::night_glow::seen(params, view, s.extinction);
        let mut l: [f64; 3] = std::array::from_fn(|c| s.inscatter[c] + glow[c]);
        if let Some((m, k)) = moon {
            let lm = model.sample(view, m).inscatter;
            l = std::array::from_fn(|c| l[c] + k * lm[c]);
        }
        sum += l.iter().sum::<f64>() / 3.0;
    }
    sum / METER_PROBES.len() as f64
}

/// The sun's direction and, if the scene has a moon, the moon's with its irradiance over the
/// sun's ([`moon_irradiance_ratio`]): unit vectors in the (east, up, north) frame.
#[must_use]
pub fn lights(params: &SkyParams) -> ([f64; 3], Option<([f64; 3], f64)>) {
    let toward = |zenith: f64, azimuth: f64| direction(zenith.to_radians(), azimuth.to_radians());
    let sun = toward(params.sun.zenith, params.sun.azimuth);
    let moon = params.moon.map(|m| {
        let d = toward(m.position.zenith, m.position.azimuth);
        (d, moon_irradiance_ratio(sun, d))
    });
    (sun, moon)
}

/// The directions auto exposure meters, (zenith, azimuth) in degrees: the zenith and four
/// directions 20° above the horizon. The GPU meter gets them as uniforms (`MeterParams`).
pub const METER_PROBES: [(f64, f64); 5] = [
    (0.0, 0.0),
    (70.0, 0.0),
    (70.0, 90.0),
    (70.0, 180.0),
    (70.0, 270.0),
];

/// Multiplier from radiance to the tone curve's input, metering `model`'s sky.
#[must_use]
pub fn exposure(params: &SkyParams, model: &dyn SkyModel) -> f64 {
    let compensation = 2f64.powf(f64::from(params.render.exposure_ev));
    if params.render.auto_exposure {
        compensation * KEY / metered_radiance(params, model).max(NIGHT_FLOOR)
    } else {
        compensation * FIXED_EXPOSURE
    }
}

/// The moon's irradiance over the sun's, for a moon at `moon` with the sun at `sun` (unit
/// vectors): a Lambert sphere of albedo [`MOON_ALBEDO`] and angular radius 0.2595°,
/// `(2/3)·a·α²·(sin i + (π − i) cos i)/π` at phase angle `i` (π minus the elongation).
#[must_use]
pub fn moon_irradiance_ratio(sun: [f64; 3], moon: [f64; 3]) -> f64 {
    let elongation = (sun[0] * moon[0] + sun[1] * moon[1] + sun[2] * moon[2])
        .clamp(-1.0, 1.0)
        .acos();
    let i = std::f64::consts::PI - elongation;
    let alpha = MOON_ANGULAR_RADIUS;
    (2.0 / 3.0) * MOON_ALBEDO * alpha * alpha * (i.sin() + (std::f64::consts::PI - i) * i.cos())
        / std::f64::consts::PI
}

/// The moon's albedo (a Lambert sphere's).
pub const MOON_ALBEDO: f64 = 0.12;

/// Angular radius of the moon, rad (mean, 0.2595°).
pub const MOON_ANGULAR_RADIUS: f64 = 0.004529;
