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

/// The sun's mean anomaly and its equation of the centre (rad), Julian centuries `t` from
/// J2000 (Meeus, *Astronomical Algorithms*, ch. 25).
fn sun_anomaly(t: f64) -> (f64, f64) {
    let m = rad(357.52911 + t * (35999.05029 - 0.0001537 * t));
    let c = m.sin() * (1.914602 - t * (0.004817 + 0.000014 * t))
        + (2.0 * m).sin() * (0.019993 - 0.000101 * t)
        + (3.0 * m).sin() * 0.000289;
    (m, rad(c))
}

/// The sun's apparent right ascension and declination (rad), NOAA/Meeus low accuracy.
fn sun_equatorial(jd: f64) -> (f64, f64) {
    let t = (jd - 2_451_545.0) / 36_525.0;
    let l0 = (280.46646 + t * (36000.76983 + 0.0003032 * t)).rem_euclid(360.0);
    let (_, c) = sun_anomaly(t);
    let c = c.to_degrees();
    let omega = rad(125.04 - 1934.136 * t);
    let lambda = rad(l0 + c - 0.00569 - 0.00478 * omega.sin());
    let eps = obliquity(t);
    let ra = (eps.cos() * lambda.sin()).atan2(lambda.cos());
    let dec = (eps.sin() * lambda.sin()).asin();
    (ra, dec)
}

/// The Earth's distance from the sun at `time`, au (Meeus ch. 25, to about 1e-5 au): 0.983
/// in early January, 1.017 in early July. The sunlight at the top of the atmosphere is the
/// mean distance's times `1 / distance²`, ±3.4 % through the year.
#[must_use]
pub fn sun_distance(time: &UtcTime) -> f64 {
    let t = (time.julian_day() - 2_451_545.0) / 36_525.0;
    let e = 0.016_708_634 - t * (0.000_042_037 + 0.000_000_126_7 * t);
    let (m, c) = sun_anomaly(t);
    1.000_001_018 * (1.0 - e * e) / (1.0 + e * (m + c).cos())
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

/// A planet bright enough to outshine the stars.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planet {
    /// Venus.
    Venus,
    /// Mars.
    Mars,
    /// Jupiter.
    Jupiter,
    /// Saturn (with its rings).
    Saturn,
}

/// Where a planet is and how bright it looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanetView {
    /// Geocentric direction, ICRS (J2000) unit vector, as the star catalogue's.
    pub direction: DVec3,
    /// Visual magnitude V.
    pub magnitude: f64,
    /// Disk-integrated B−V: the planet's colour.
    pub bv: f64,
}

impl Planet {
    /// The four, brightest first at their best.
    pub const ALL: [Self; 4] = [Self::Venus, Self::Jupiter, Self::Mars, Self::Saturn];

    /// Keplerian elements of Standish's table for 1800–2050 (JPL, "Approximate Positions of the
    /// Planets"): a (au), e, I, L, ϖ, Ω (degrees) at J2000 and their rates per century, in the
    /// J2000 ecliptic. Against skyfield's DE421 places (`tests/astro.rs`): Venus and Mars within
    /// 0.013°, Jupiter 0.1°, Saturn 0.16°.
    fn elements(self) -> [[f64; 2]; 6] {
        match self {
            Self::Venus => [
                [0.723_335_66, 0.000_003_90],
                [0.006_776_72, -0.000_041_07],
                [3.394_676_05, -0.000_788_90],
                [181.979_099_50, 58_517.815_387_29],
                [131.602_467_18, 0.002_683_29],
                [76.679_842_55, -0.277_694_18],
            ],
            Self::Mars => [
                [1.523_710_34, 0.000_018_47],
                [0.093_394_10, 0.000_078_82],
                [1.849_691_42, -0.008_131_31],
                [-4.553_432_05, 19_140.302_684_99],
                [-23.943_629_59, 0.444_410_88],
                [49.559_538_91, -0.292_573_43],
            ],
            Self::Jupiter => [
                [5.202_887_00, -0.000_116_07],
                [0.048_386_24, -0.000_132_53],
                [1.304_396_95, -0.001_837_14],
                [34.396_440_51, 3_034.746_127_75],
                [14.728_479_83, 0.212_526_68],
                [100.473_909_09, 0.204_691_06],
            ],
            Self::Saturn => [
                [9.536_675_94, -0.001_250_60],
                [0.053_861_79, -0.000_509_91],
                [2.485_991_87, 0.001_936_09],
                [49.954_244_23, 1_222.493_622_01],
                [92.598_878_31, -0.418_972_16],
                [113.662_424_48, -0.288_677_94],
            ],
        }
    }

    /// Disk-integrated B−V (Mallama 2018): Venus 0.82, Mars 1.36, Jupiter 0.83, Saturn 1.04.
    fn bv(self) -> f64 {
        match self {
            Self::Venus => 0.82,
            Self::Mars => 1.36,
            Self::Jupiter => 0.83,
            Self::Saturn => 1.04,
        }
    }

    /// V at distance `r` from the sun and `delta` from the Earth (au), phase angle `alpha`
    /// (degrees), and for Saturn the sine of its rings' tilt to the Earth: Mallama & Hilton
    /// (2018, Astronomy and Computing 25, 10), their main terms.
    fn magnitude(self, r: f64, delta: f64, alpha: f64, ring_sine: f64) -> f64 {
        let distance = 5.0 * (r * delta).log10();
        let a = alpha;
        distance
            + match self {
                // Near inferior conjunction (the thin crescent's forward scattering) its own fit.
                Self::Venus if a > 163.7 => 236.058_28 - 2.819_14 * a + 8.390_34e-3 * a * a,
                Self::Venus => {
                    -4.384 - 1.044e-3 * a + 3.687e-4 * a * a - 2.814e-6 * a.powi(3)
                        + 8.938e-9 * a.powi(4)
                }
                Self::Mars => -1.601 + 2.267e-2 * a - 1.302e-4 * a * a,
                Self::Jupiter => -9.395 - 3.7e-4 * a + 6.16e-4 * a * a,
                Self::Saturn => {
                    let s = ring_sine.abs();
                    -8.914 - 1.825 * s + 2.6e-2 * a - 0.378 * s * (-2.25 * a).exp()
                }
            }
    }

    /// Where the planet is at `time` and how bright: heliocentric positions from the elements,
    /// seen from the Earth–Moon barycentre (the Earth is within 4 700 km of it), turned from the
    /// J2000 ecliptic to ICRS. Light time and aberration are left out (under 0.01°).
    #[must_use]
    pub fn at(self, time: &UtcTime) -> PlanetView {
        let t = (time.julian_day() - 2_451_545.0) / 36_525.0;
        let heliocentric = |e: [[f64; 2]; 6]| -> DVec3 {
            let [a, ecc, inc, l, peri, node] = e.map(|[x, rate]| x + rate * t);
            let (inc, node) = (rad(inc), rad(node));
            let omega = rad(peri) - node;
            // Mean anomaly, and Kepler's equation by Newton's method.
            let m = rad(l - peri).rem_euclid(2.0 * PI);
            let mut big_e = m + ecc * m.sin();
            for _ in 0..8 {
                big_e -= (big_e - ecc * big_e.sin() - m) / (1.0 - ecc * big_e.cos());
            }
            let (x, y) = (
                a * (big_e.cos() - ecc),
                a * (1.0 - ecc * ecc).sqrt() * big_e.sin(),
            );
            let (co, so, cn, sn, ci, si) = (
                omega.cos(),
                omega.sin(),
                node.cos(),
                node.sin(),
                inc.cos(),
                inc.sin(),
            );
            DVec3::new(
                (co * cn - so * sn * ci) * x + (-so * cn - co * sn * ci) * y,
                (co * sn + so * cn * ci) * x + (-so * sn + co * cn * ci) * y,
                (so * si) * x + (co * si) * y,
            )
        };
        let earth = heliocentric([
            [1.000_002_61, 0.000_005_62],
            [0.016_711_23, -0.000_043_92],
            [-0.000_015_31, -0.012_946_68],
            [100.464_571_66, 35_999.372_449_81],
            [102.937_681_93, 0.323_273_64],
            [0.0, 0.0],
        ]);
        let planet = heliocentric(self.elements());
        let seen = planet - earth;
        // The J2000 ecliptic to the J2000 equator: the obliquity 23.43928°.
        let eps = rad(23.439_28);
        let to_icrs = DMat3::from_rotation_x(eps);
        let direction = (to_icrs * seen).normalize();
        let (r, delta) = (planet.length(), seen.length());
        let alpha = deg((planet.dot(seen) / (r * delta)).clamp(-1.0, 1.0).acos());
        // Saturn's rings lie in its equator; its pole at RA 40.589°, Dec 83.537° (IAU).
        let pole = {
            let (ra, dec) = (rad(40.589), rad(83.537));
            DVec3::new(dec.cos() * ra.cos(), dec.cos() * ra.sin(), dec.sin())
        };
        let ring_sine = pole.dot(direction);
        PlanetView {
            direction,
            magnitude: self.magnitude(r, delta, alpha, ring_sine),
            bv: self.bv(),
        }
    }
}
