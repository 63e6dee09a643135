//! Sun and moon positions against published values.

use skydome::astro::{moon_position, sun_distance, sun_position, UtcTime};

#[test]
fn sun_matches_the_nrel_spa_example() {
    // Reda & Andreas, "Solar Position Algorithm for Solar Radiation Applications" (NREL, 2004),
    // Table A5: 2003-10-17 12:30:30 at UTC−7, 39.742476° N 105.1786° W: topocentric zenith
    // 50.11162° *with* refraction (820 mbar, 11 °C), azimuth 194.34024°. Without refraction
    // (Bennett's formula for those conditions: 0.0163°) the zenith is 50.1279°. NOAA's algorithm
    // states 1′ accuracy; 0.02° allows for that and SPA's parallax (0.002°).
    let t = UtcTime::parse_iso8601("2003-10-17T12:30:30-07:00").unwrap();
    let p = sun_position(&t, 39.742476, -105.1786);
    assert!((p.zenith - 50.1279).abs() < 0.02, "zenith {}", p.zenith);
    assert!(
        (p.azimuth - 194.34024).abs() < 0.02,
        "azimuth {}",
        p.azimuth
    );
}

#[test]
fn the_earths_distance_from_the_sun() {
    // Meeus, Astronomical Algorithms (1998), example 25.a: 1992-10-13 0h TD, R = 0.99766 au
    // by this low-accuracy method (the full theory's 0.99760); TD is UT + 59 s then, which
    // moves R by 1e-8. The apsides of 2024 (USNO): perihelion 3 January 00:39 UT at 0.983307
    // au, aphelion 5 July 05:06 UT at 1.016725 au. Meeus gives the method's error as 0.0001 au
    // at most; the apsides are the Earth's, not the Earth–Moon barycentre's the theory follows
    // (4 700 km: 3e-5 au).
    for (date, au, within) in [
        ("1992-10-13T00:00:00Z", 0.99766, 2e-5),
        ("2024-01-03T00:39:00Z", 0.983307, 1e-4),
        ("2024-07-05T05:06:00Z", 1.016725, 1e-4),
    ] {
        let r = sun_distance(&UtcTime::parse_iso8601(date).unwrap());
        assert!((r - au).abs() < within, "{date}: {r} au");
    }
}

#[test]
fn solstices_and_equinoxes() {
    // June solstice 2024 (20 June 20:51 UTC): at local noon on the Tropic of Cancer the sun is
    // overhead, so its zenith angle there is the difference of latitude and declination
    // (23.44°). Solar noon at 0° E is near 12:02 UTC on 20 June 2024 (equation of time −1.5 min).
    let noon = UtcTime::parse_iso8601("2024-06-20T12:01:40Z").unwrap();
    let p = sun_position(&noon, 23.44, 0.0);
    assert!(p.zenith < 0.1, "zenith {}", p.zenith);
    // At the equator the sun is 23.44° north at noon.
    let p = sun_position(&noon, 0.0, 0.0);
    assert!(
        (p.zenith - 23.44).abs() < 0.05 && (p.azimuth < 1.0 || p.azimuth > 359.0),
        "{p:?}"
    );
    // March equinox 2024 (20 March 03:06 UTC): at sunrise on the equator the sun rises due east.
    let sunrise = UtcTime::parse_iso8601("2024-03-20T06:07:00Z").unwrap();
    let p = sun_position(&sunrise, 0.0, 0.0);
    assert!(
        (p.zenith - 90.0).abs() < 0.5 && (p.azimuth - 90.0).abs() < 0.2,
        "{p:?}"
    );
}

#[test]
fn full_and_new_moon() {
    // Full moon of 2024-04-23 23:49 UTC: lit fraction ~1, the moon opposite the sun; new moon
    // of 2024-04-08 18:21 UTC (the total solar eclipse): lit fraction ~0, and seen from the
    // eclipse's greatest point (25.29° N, 104.14° W) moon and sun coincide within ~0.3°.
    let full = UtcTime::parse_iso8601("2024-04-23T23:49:00Z").unwrap();
    let (_, k) = moon_position(&full, 0.0, 0.0);
    assert!(k > 0.99, "lit fraction {k}");
    let new = UtcTime::parse_iso8601("2024-04-08T18:18:00Z").unwrap();
    let (moon, k) = moon_position(&new, 25.29, -104.14);
    assert!(k < 0.01, "lit fraction {k}");
    let sun = sun_position(&new, 25.29, -104.14);
    // The low-precision moon is geocentric: its topocentric parallax (~0.9° × sin z) is not in it.
    let dz = moon.zenith - sun.zenith;
    let da = (moon.azimuth - sun.azimuth) * sun.zenith.to_radians().sin();
    assert!(
        (dz * dz + da * da).sqrt() < 1.2,
        "moon {moon:?} sun {sun:?}"
    );
}

#[test]
fn dates_parse_or_say_why_not() {
    let t = UtcTime::parse_iso8601("2024-06-21T14:30:00+02:00").unwrap();
    assert!((t.hours - 12.5).abs() < 1e-12);
    assert_eq!(UtcTime::parse_iso8601("2024-06-21").unwrap().hours, 0.0);
    // The three spellings of an offset: ±hh, ±hh:mm, ±hhmm.
    for zone in ["+02", "+02:00", "+0200"] {
        let t = UtcTime::parse_iso8601(&format!("2024-06-21T14:30:00{zone}")).unwrap();
        assert!((t.hours - 12.5).abs() < 1e-12, "{zone}");
    }
    let t = UtcTime::parse_iso8601("2024-06-21T14:30:00-05:30").unwrap();
    assert!((t.hours - 20.0).abs() < 1e-12);
    // J2000.0 is JD 2451545.0.
    let j2000 = UtcTime::parse_iso8601("2000-01-01T12:00:00Z").unwrap();
    assert_eq!(j2000.julian_day(), 2_451_545.0);
    for bad in [
        "2024-13-01",
        "2024-02-30T10:00",
        "yesterday",
        "2024-06-21T25:00",
        "2024-06-21T10:00+15:00",
        // Zone offsets that are not digits, or carry a second sign (NaN once passed the range
        // check and was refused later as the sun's zenith, naming the wrong field).
        "2024-06-21T10:00+NaN",
        "2024-06-21T10:00+-5",
        "2024-06-21T10:00+05:-30",
        "2024-06-21T10:00+inf",
        "2024-06-21T10:00+5:3",
        "2024-06-21T10:00+14:30",
        "2024-06-21T10:00+1é1",
    ] {
        let e = UtcTime::parse_iso8601(bad).unwrap_err().to_string();
        assert!(e.contains(bad) && e.contains("ISO 8601"), "{e}");
    }
}

#[test]
fn stars_stand_where_astropy_puts_them() {
    // tests/data/star-positions/astropy.csv (its make.py): 20 named stars of the catalogue in
    // three skies by astropy's full apparent places. skydome leaves out nutation (≤ 17″),
    // aberration (≤ 20.5″) and the equation of the equinoxes: together at most 0.012°, so the
    // unrefracted places must agree within 0.02°; refracted (astropy's model for 1010 hPa,
    // 10 °C against Sæmundsson's), within 0.03°, above 10° of altitude where the issue's
    // 0.05° applies.
    use skydome::astro::{enu_from_icrs, refraction};
    use skydome::stars::{apparent, catalogue};
    let text = include_str!("data/star-positions/astropy.csv");
    let (mut checked, mut worst, mut worst_refracted) = (0, 0f64, 0f64);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let hip: u32 = f[0].parse().unwrap();
        let (refracted, altitude, azimuth) = (num(5), num(6), num(7));
        if altitude < 10.0 {
            continue;
        }
        let star = catalogue().iter().find(|s| s.hip == hip).unwrap();
        let t = UtcTime::parse_iso8601(f[2]).unwrap();
        let v = enu_from_icrs(&t, num(3), num(4)) * star.direction();
        let ours_altitude = v.y.asin().to_degrees();
        let ours_azimuth = v.x.atan2(v.z).to_degrees().rem_euclid(360.0);
        // Azimuth differences shrink by cos(altitude) on the sky.
        let separation = ((ours_altitude - altitude).powi(2)
            + ((ours_azimuth - azimuth + 540.0).rem_euclid(360.0) - 180.0).powi(2)
                * altitude.to_radians().cos().powi(2))
        .sqrt();
        assert!(
            separation < 0.02,
            "{} {}: {separation}° from astropy",
            f[1],
            f[2]
        );
        let seen = apparent(v).y.asin().to_degrees();
        assert!(
            (seen - refracted).abs() < 0.03,
            "{} {}: refracted {seen} against astropy's {refracted}",
            f[1],
            f[2]
        );
        worst = worst.max(separation);
        worst_refracted = worst_refracted.max((seen - refracted).abs());
        checked += 1;
    }
    // Each sky has stars above 10°.
    assert!(checked >= 25, "{checked} places checked");
    eprintln!("{checked} places: {worst:.4}° from astropy, refracted {worst_refracted:.4}°");
    // Far above the horizon refraction is the standard 58.3″ cot h (Smart, Spherical
    // Astronomy, §57): 0.0136° at 50°.
    let at_50 = refraction(50f64.to_radians()).to_degrees();
    assert!((at_50 - 0.0136).abs() < 0.001, "{at_50}");
}

#[test]
fn planets_stand_and_shine_where_skyfield_puts_them() {
    // tests/data/planet-positions/skyfield.csv (its make.py): Venus, Mars, Jupiter and Saturn
    // at six instants 2000–2031 by skyfield (DE421, light time in) and its magnitudes (Mallama &
    // Hilton 2018, in full). Measured: Venus and Mars within 0.013°, Jupiter 0.1°, Saturn 0.16°
    // (Standish's elements for 1800–2050 are coarser for the giants), light time up to 0.01°:
    // 0.2°, under two pixels of a 70°, 1080-line view. The magnitudes keep Mallama's main terms
    // (no Mars orientation or season terms): measured within 0.03, bound 0.05.
    use skydome::astro::Planet;
    let text = include_str!("data/planet-positions/skyfield.csv");
    let (mut worst_place, mut worst_magnitude, mut checked) = (0f64, 0f64, 0);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let planet = match f[0] {
            "venus" => Planet::Venus,
            "mars" => Planet::Mars,
            "jupiter" => Planet::Jupiter,
            _ => Planet::Saturn,
        };
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let (ra, dec) = (num(2).to_radians(), num(3).to_radians());
        let want = glam::DVec3::new(dec.cos() * ra.cos(), dec.cos() * ra.sin(), dec.sin());
        let got = planet.at(&UtcTime::parse_iso8601(f[1]).unwrap());
        let separation = got.direction.angle_between(want).to_degrees();
        let dm = got.magnitude - num(4);
        assert!(
            separation < 0.2,
            "{} {}: {separation}° from skyfield",
            f[0],
            f[1]
        );
        assert!(
            dm.abs() < 0.05,
            "{} {}: V {} against {}",
            f[0],
            f[1],
            got.magnitude,
            num(4)
        );

        worst_place = worst_place.max(separation);
        worst_magnitude = worst_magnitude.max(dm.abs());
        checked += 1;
    }
    assert_eq!(checked, 24);
    eprintln!("planets: {worst_place:.4}° and {worst_magnitude:.3} mag from skyfield at worst");
}
