//! Where the sun, the moon and the stars are: from a UTC date and time and a place on Earth to
//! zenith and azimuth angles (zenith from straight up, azimuth from north through east), through
//! one local frame for all three (the sidereal time and the latitude). The sun and the moon are
//! placed without atmospheric refraction (the sky model has none to match their light); the
//! stars, points of light only, are refracted where they are drawn ([`refraction`]).
//!
//! - Sun: the NOAA solar calculator's algorithm (Meeus, *Astronomical Algorithms*, ch. 25, low
//!   accuracy series, with the equation of time), stated accurate to about 1′ (0.017°) for
//!   1800–2100; `tests/astro.rs` checks it against the published NREL SPA example.
//! - Moon: the Astronomical Almanac's low-precision series (main terms of longitude, latitude
//!   and distance), good to about 0.3° in position — enough for a picture, not for occultations.
//! - Stars: ICRS (J2000) catalogue directions precessed to the date (IAU 1976) and turned by the
//!   local sidereal time, [`enu_from_icrs`]; within 0.012° of astropy's apparent places before
//!   refraction (`tests/astro.rs`).

use std::f64::consts::PI;

use glam::{DMat3, DVec3};

/// A date and time in UTC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UtcTime {
    /// Year (Gregorian).
    pub year: i32,
    /// 1–12.
    pub month: u32,
    /// 1–31.
    pub day: u32,
    /// Hours, minutes and seconds as fractional hours, 0 to < 24.
    pub hours: f64,
}

/// Why a date could not be read.
#[derive(Debug, thiserror::Error)]
#[error("cannot read the date `{text}`: {why} (expected ISO 8601 like 2024-06-21T12:00:00Z or 2024-06-21T14:00:00+02:00)")]
pub struct DateError {
    text: String,
    why: String,
}

impl UtcTime {
    /// Parses `YYYY-MM-DD[THH:MM[:SS[.fff]]][Z|±HH:MM]` (a missing time is midnight, a missing
    /// zone is UTC).
    pub fn parse_iso8601(text: &str) -> Result<Self, DateError> {
        let fail = |why: &str| DateError {
            text: text.to_string(),
            why: why.to_string(),
        };
        let t = text.trim();
        let (date, rest) = t.split_at(t.find(['T', ' ']).unwrap_or(t.len()));
        let parts: Vec<&str> = date.split('-').collect();
        let [y, m, d] = parts.as_slice() else {
            return Err(fail("the date must be YYYY-MM-DD"));
        };
        let year: i32 = y.parse().map_err(|_| fail("bad year"))?;
        let month: u32 = m.parse().map_err(|_| fail("bad month"))?;
        let day: u32 = d.parse().map_err(|_| fail("bad day"))?;
        if !(1..=12).contains(&month) {
            return Err(fail("the month must be 1 to 12"));
        }
        if day < 1 || day > days_in_month(year, month) {
            return Err(fail("no such day in that month"));
        }
        let rest = rest.get(1..).unwrap_or("");
        let (clock, offset_hours) = if let Some(c) = rest.strip_suffix('Z') {
            (c, 0.0)
        } else if let Some(i) = rest.rfind(['+', '-']) {
            let (c, zone) = rest.split_at(i);
            let sign = if zone.starts_with('-') { -1.0 } else { 1.0 };
            // ±hh, ±hh:mm or ±hhmm in digits only: no NaN, no second sign, no negative minutes.
            let digits = |s: &str, widths: std::ops::RangeInclusive<usize>| {
                (widths.contains(&s.len()) && s.bytes().all(|b| b.is_ascii_digit()))
                    .then(|| s.parse::<u32>().ok())
                    .flatten()
            };
            let zone = &zone[1..];
            let (h, mi) = match zone.split_once(':') {
                Some((h, m)) => (digits(h, 1..=2), digits(m, 2..=2)),
                None if zone.len() == 4 => (
                    zone.get(..2).and_then(|h| digits(h, 2..=2)),
                    zone.get(2..).and_then(|m| digits(m, 2..=2)),
                ),
                None => (digits(zone, 1..=2), Some(0)),
            };
            let (Some(h), Some(mi)) = (h, mi) else {
                return Err(fail(
                    "the zone offset must be ±hh, ±hh:mm or ±hhmm in digits",
                ));
            };
            if h * 60 + mi > 14 * 60 || mi >= 60 {
                return Err(fail("zone offsets lie within ±14:00"));
            }
            (c, sign * (f64::from(h) + f64::from(mi) / 60.0))
        } else {
            (rest, 0.0)
        };
        let mut hours = 0.0;
        if !clock.is_empty() {
            let hms: Vec<&str> = clock.split(':').collect();
            if hms.len() < 2 || hms.len() > 3 {
                return Err(fail("the time must be HH:MM or HH:MM:SS"));
            }
            let h: f64 = hms[0].parse().map_err(|_| fail("bad hour"))?;
            let mi: f64 = hms[1].parse().map_err(|_| fail("bad minute"))?;
            let s: f64 = hms
                .get(2)
                .map_or(Ok(0.0), |s| s.parse())
                .map_err(|_| fail("bad second"))?;
            if !(0.0..24.0).contains(&h) || !(0.0..60.0).contains(&mi) || !(0.0..61.0).contains(&s)
            {
                return Err(fail("hours 0-23, minutes 0-59, seconds 0-60"));
            }
            hours = h + mi / 60.0 + s / 3600.0;
        }
        // Julian day arithmetic absorbs the day roll-over of the zone shift.
        Ok(Self {
            year,
            month,
            day,
            hours: hours - offset_hours,
        })
    }

    /// Julian day (UT) of this instant (Meeus, ch. 7).
    #[must_use]
    pub fn julian_day(&self) -> f64 {
        let (mut y, mut m) = (f64::from(self.year), f64::from(self.month));
        if m <= 2.0 {
            y -= 1.0;
            m += 12.0;
        }
        let a = (y / 100.0).floor();
        let b = 2.0 - a + (a / 4.0).floor();
        (365.25 * (y + 4716.0)).floor() + (30.6001 * (m + 1.0)).floor() + f64::from(self.day) + b
            - 1524.5
            + self.hours / 24.0
    }
}

fn days_in_month(year: i32, month: u32) -> u32 {
    match month {
        2 if (year % 4 == 0 && year % 100 != 0) || year % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// A direction in the local sky, degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SkyPosition {
    /// Zenith angle, degrees from straight up (beyond 90 below the horizon).
    pub zenith: f64,
    /// Azimuth, degrees from north through east, in [0, 360).
    pub azimuth: f64,
}

fn rad(d: f64) -> f64 {
    d * PI / 180.0
}

fn deg(r: f64) -> f64 {
    r * 180.0 / PI
}

/// The unit vector of right ascension `ra` and declination `dec` (rad): x towards the equinox,
/// z towards the pole.
fn equatorial_vector(ra: f64, dec: f64) -> DVec3 {
    DVec3::new(dec.cos() * ra.cos(), dec.cos() * ra.sin(), dec.sin())
}

/// The local sky's (east, up, north) axes from the equator and equinox of date at Julian day
/// `jd` (UT), seen from latitude `lat` and longitude `lon` (rad, east positive): the rotation by
/// the local mean sidereal time θ and the colatitude. (The equation of the equinoxes, ≤ 1.2″, is
/// left out.)
fn enu_from_equatorial(jd: f64, lat: f64, lon: f64) -> DMat3 {
    let theta = gmst(jd) + lon;
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = lat.sin_cos();
    // Rows east, up, north; the hour angle is H = θ − α.
    DMat3::from_cols(
        DVec3::new(-st, cp * ct, -sp * ct),
        DVec3::new(ct, cp * st, -sp * st),
        DVec3::new(0.0, sp, cp),
    )
}

/// Zenith and azimuth of a unit vector in the (east, up, north) frame.
fn sky_position(v: DVec3) -> SkyPosition {
    SkyPosition {
        zenith: deg(v.y.clamp(-1.0, 1.0).acos()),
        azimuth: deg(v.x.atan2(v.z)).rem_euclid(360.0),
    }
}

/// Where a body at right ascension `ra` and declination `dec` of date (rad) stands in the sky of
/// latitude `lat`, longitude `lon` (degrees) at Julian day `jd`.
fn local(jd: f64, lat: f64, lon: f64, ra: f64, dec: f64) -> SkyPosition {
    sky_position(enu_from_equatorial(jd, rad(lat), rad(lon)) * equatorial_vector(ra, dec))
}

/// Precession from the mean equator and equinox of J2000 (the ICRS, to 0.02″) to those of Julian
/// day `jd`: IAU 1976 (Lieske et al. 1977, A&A 58, 1), the angles ζ, z, θ of the Explanatory
/// Supplement to the Astronomical Almanac (1992), eq. 3.211-2.
fn precession(jd: f64) -> DMat3 {
    let t = (jd - 2_451_545.0) / 36_525.0;
    let arcsec = |x: f64| rad(x / 3600.0);
    let zeta = arcsec(t * (2306.2181 + t * (0.30188 + t * 0.017998)));
    let z = arcsec(t * (2306.2181 + t * (1.09468 + t * 0.018203)));
    let theta = arcsec(t * (2004.3109 - t * (0.42665 + t * 0.041833)));
    // Rotations of the frame: R3(−z) R2(θ) R3(−ζ).
    let r3 = |a: f64| DMat3::from_rotation_z(a);
    let r2 = |a: f64| DMat3::from_rotation_y(-a);
    r3(z) * r2(theta) * r3(zeta)
}

/// The rotation from ICRS (J2000) directions, as the star catalogue gives them, to the local sky's
/// (east, up, north) frame at `time`, latitude `lat` and longitude `lon` (degrees): precession to
/// the date and the local sidereal time. Nutation (≤ 17″), annual aberration (≤ 20.5″) and the
/// stars' proper motion since J2000 are left out: together at most 0.012°, where a pixel of a
/// 70°, 1080-line view is 0.065°. `tests/astro.rs` holds it to astropy's positions.
#[must_use]
pub fn enu_from_icrs(time: &UtcTime, lat: f64, lon: f64) -> DMat3 {
    let jd = time.julian_day();
    enu_from_equatorial(jd, rad(lat), rad(lon)) * precession(jd)
}

/// Atmospheric refraction (rad) of a body at true altitude `altitude` (rad) for the standard
/// atmosphere (1010 hPa, 10 °C): Sæmundsson (1986, Sky & Telescope 72, 70), R = 1.02′ /
/// tan(h + 10.3°/(h + 5.11°)), h in degrees; within 0.1′ of the tables of the Astronomical Almanac
/// above 15° altitude, 1′ near the horizon. Held at its value for −1° below that (no stars are
/// drawn there).
#[must_use]
pub fn refraction(altitude: f64) -> f64 {
    let h = deg(altitude).max(-1.0);
    rad(1.02 / 60.0) / rad(h + 10.3 / (h + 5.11)).tan()
}

/// Obliquity of the ecliptic (rad), Julian centuries `t` from J2000.
fn obliquity(t: f64) -> f64 {
    let omega = rad(125.04 - 1934.136 * t);
    let e0 = 23.0 + (26.0 + (21.448 - t * (46.815 + t * (0.00059 - t * 0.001813))) / 60.0) / 60.0;
    rad(e0 + 0.00256 * omega.cos())
}

/// Greenwich mean sidereal time (rad) at Julian day `jd` (UT).
fn gmst(jd: f64) -> f64 {
    let d = jd - 2_451_545.0;
    let t = d / 36_525.0;
    rad(
        (280.460_618_37 + 360.985_647_366_29 * d + t * t * (0.000_387_933 - t / 38_710_000.0))
            .rem_euclid(360.0),
    )
}

/// The sun's apparent right ascension and declination (rad), NOAA/Meeus low accuracy.
fn sun_equatorial(jd: f64) -> (f64, f64) {
    let t = (jd - 2_451_545.0) / 36_525.0;
    let l0 = (280.46646 + t * (36000.76983 + 0.0003032 * t)).rem_euclid(360.0);
    let m = rad(357.52911 + t * (35999.05029 - 0.0001537 * t));
    let c = m.sin() * (1.914602 - t * (0.004817 + 0.000014 * t))
        + (2.0 * m).sin() * (0.019993 - 0.000101 * t)
        + (3.0 * m).sin() * 0.000289;
    let omega = rad(125.04 - 1934.136 * t);
    let lambda = rad(l0 + c - 0.00569 - 0.00478 * omega.sin());
    let eps = obliquity(t);
    let ra = (eps.cos() * lambda.sin()).atan2(lambda.cos());
    let dec = (eps.sin() * lambda.sin()).asin();
    (ra, dec)
}

/// The sun seen from latitude `lat` and longitude `lon` (degrees, east positive) at `time`.
#[must_use]
pub fn sun_position(time: &UtcTime, lat: f64, lon: f64) -> SkyPosition {
    let jd = time.julian_day();
    let (ra, dec) = sun_equatorial(jd);
    local(jd, lat, lon, ra, dec)
}

/// The moon's right ascension, declination (rad) and distance (km), low precision.
fn moon_equatorial(jd: f64) -> (f64, f64, f64) {
    let t = (jd - 2_451_545.0) / 36_525.0;
    let lp = 218.32 + 481_267.881 * t;
    let mp = rad(134.9 + 477_198.85 * t);
    let m = rad(357.5 + 35_999.05 * t);
    let d = rad(297.85 + 445_267.11 * t);
    let f = rad(93.3 + 483_202.03 * t);
    let lambda = rad(lp + 6.29 * mp.sin() - 1.27 * (mp - 2.0 * d).sin()
        + 0.66 * (2.0 * d).sin()
        + 0.21 * (2.0 * mp).sin()
        - 0.19 * m.sin()
        - 0.11 * (2.0 * f).sin());
    let beta = rad(5.13 * f.sin() + 0.28 * (mp + f).sin()
        - 0.28 * (f - mp).sin()
        - 0.17 * (f - 2.0 * d).sin());
    let parallax = rad(0.9508
        + 0.0518 * mp.cos()
        + 0.0095 * (mp - 2.0 * d).cos()
        + 0.0078 * (2.0 * d).cos()
        + 0.0028 * (2.0 * mp).cos());
    let distance = 6378.14 / parallax.sin();
    let eps = obliquity(t);
    let (x, y, z) = (
        beta.cos() * lambda.cos(),
        eps.cos() * beta.cos() * lambda.sin() - eps.sin() * beta.sin(),
        eps.sin() * beta.cos() * lambda.sin() + eps.cos() * beta.sin(),
    );
    (y.atan2(x), z.asin(), distance)
}

/// The moon seen from latitude `lat`, longitude `lon` (degrees) at `time`, and the fraction of
/// its disk that is lit (0 new, 1 full).
#[must_use]
pub fn moon_position(time: &UtcTime, lat: f64, lon: f64) -> (SkyPosition, f64) {
    let jd = time.julian_day();
    let (ra, dec, _) = moon_equatorial(jd);
    let (sra, sdec) = sun_equatorial(jd);
    // Elongation ψ between sun and moon; the lit fraction is (1 − cos ψ)/2 (phase angle ≈ π − ψ).
    let cos_psi = sdec.sin() * dec.sin() + sdec.cos() * dec.cos() * (sra - ra).cos();
    let position = local(jd, lat, lon, ra, dec);
    (position, 0.5 * (1.0 - cos_psi))
}
