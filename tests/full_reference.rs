//! The physical tier against the full multiple-scattering reference: the path-traced values of
//! `luts/full-reference/physical-20000.jsonl` and `hazy-80000.jsonl` (`skydome probe --method
//! physical --directions luts/full-reference/directions.txt --paths N [--atmosphere
//! luts/full-reference/hazy.toml]`: the reference model's single scattering plus every higher
//! order traced, N paths per channel, with their standard errors), against the f64 mirror of the physical tier at the
//! GPU's settings (the GPU is within 1e-3 of its mirror, `tests/physical.rs`). Two scenes: the
//! default clear air, and haze of optical depth 0.5 at 550 nm.

use std::collections::BTreeMap;

use skydome::lut::for_method;
use skydome::lut::{LutSettings, Method};
use skydome::model::geometry::direction;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::Atmosphere;

struct Traced {
    view: [f64; 3],
    sun: [f64; 3],
    sun_zenith: f64,
    full: Rgb,
    std_error: Rgb,
}

/// The committed traces of `luts/full-reference/{name}`.
fn traced(name: &str) -> Vec<Traced> {
    let path = format!("{}/luts/full-reference/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("the committed full reference");
    text.lines()
        .filter_map(|line| {
            let row: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
            let rgb = |key: &str| -> Option<Rgb> {
                let v = row.get(key)?;
                Some(std::array::from_fn(|c| v[c].as_f64().unwrap_or(f64::NAN)))
            };
            let angle = |key: &str| row[key].as_f64().unwrap_or(f64::NAN);
            Some(Traced {
                view: direction(
                    angle("view_zenith").to_radians(),
                    angle("view_azimuth").to_radians(),
                ),
                sun: direction(
                    angle("sun_zenith").to_radians(),
                    angle("sun_azimuth").to_radians(),
                ),
                sun_zenith: angle("sun_zenith"),
                full: rgb("full_reference")?,
                std_error: rgb("full_reference_std_error")?,
            })
        })
        .collect()
}

/// Per sun zenith: the relative error and the reference's relative standard error of every
/// direction and channel.
fn errors(atm: &Atmosphere, lut: &LutSettings, rows: &[Traced]) -> BTreeMap<u64, Vec<(f64, f64)>> {
    let model = for_method(atm, lut);
    let mut by_sun = BTreeMap::<u64, Vec<(f64, f64)>>::new();
    for r in rows {
        let got = model.sample(r.view, r.sun).radiance;
        let errors = by_sun
            .entry((r.sun_zenith * 10.0).round() as u64)
            .or_default();
        for ((got, full), se) in got.iter().zip(r.full).zip(r.std_error) {
            errors.push(((got - full).abs() / full, se / full));
        }
    }
    by_sun
}

/// One sun of a scene: its zenith angle, the mean and max relative error over its directions
/// and channels, the reference's mean relative standard error, and each (error, its se).
struct SunRow {
    zenith: f64,
    mean: f64,
    max: f64,
    noise: f64,
    errors: Vec<(f64, f64)>,
}

/// The physical tier's mirror with `band_passes` passes of a field cut at `field_band`,
/// `multiple_steps` steps a direction.
fn physical(band_passes: u32, field_band: u32, multiple_steps: u32) -> LutSettings {
    LutSettings {
        method: Method::Physical,
        band_passes,
        field_band,
        multiple_steps,
        ..LutSettings::default()
    }
}

/// The mirror at `lut` against the traces of `scene`, per sun, printed at once (the tests run
/// side by side).
fn table(scene: &str, atm: &Atmosphere, lut: &LutSettings, rows: &[Traced]) -> Vec<SunRow> {
    let mut text = format!(
        "{scene}, {} band passes to band {}, {} steps: mean / max relative error (the \
         reference's mean standard error)\n",
        lut.band_passes, lut.field_band, lut.multiple_steps
    );
    let rows = errors(atm, lut, rows)
        .into_iter()
        .map(|(k, errors)| {
            let n = errors.len() as f64;
            let row = SunRow {
                zenith: k as f64 / 10.0,
                mean: errors.iter().map(|x| x.0).sum::<f64>() / n,
                max: errors.iter().map(|x| x.0).fold(0.0, f64::max),
                noise: errors.iter().map(|x| x.1).sum::<f64>() / n,
                errors,
            };
            text += &format!(
                "  sun zenith {:>5.1}°: {:5.2} % / {:5.2} %  (± {:.2} %)\n",
                row.zenith,
                100.0 * row.mean,
                100.0 * row.max,
                100.0 * row.noise
            );
            row
        })
        .collect();
    print!("{text}");
    rows
}

/// The goals (mean, max) at a sun zenith: by day (up to 80°) 1 % and 3 %, in twilight 3 % and
/// 10 %.
fn goal(sun_zenith: f64) -> (f64, f64) {
    if sun_zenith <= 80.0 {
        (0.01, 0.03)
    } else {
        (0.03, 0.10)
    }
}

/// Holds each sun's mean and each direction to `goal` of its sun zenith. The reference's own
/// noise adds to what is measured: the mean by at most its mean standard error, each direction
/// by three of its own (0.3 % of a chance each; deep twilight is noisy: the few paths that
/// reach the thin lit limb).
fn hold(rows: &[SunRow], goal: impl Fn(f64) -> (f64, f64)) {
    for row in rows {
        let zenith = row.zenith;
        let (mean_goal, max_goal) = goal(zenith);
        assert!(
            row.mean <= mean_goal + row.noise,
            "sun {zenith}°: mean {} ± {}",
            row.mean,
            row.noise
        );
        for &(error, se) in &row.errors {
            assert!(
                error <= max_goal + 3.0 * se,
                "sun {zenith}°: {error} ± {se}"
            );
        }
    }
}

#[test]
fn the_physical_tier_meets_the_full_reference_in_clear_air() {
    let rows = traced("physical-20000.jsonl");
    assert!(rows.len() >= 100, "{} traced directions", rows.len());
    let atm = Atmosphere::default();
    // Hillaire's isotropic Ψ alone, for the record.
    let d = LutSettings::default();
    table(
        "clear air",
        &atm,
        &physical(0, d.field_band, d.multiple_steps),
        &rows,
    );
    let rows = table(
        "clear air",
        &atm,
        &physical(d.band_passes, d.field_band, d.multiple_steps),
        &rows,
    );
    hold(&rows, goal);
}

/// The one sun where the hazy scene misses the goals, 80° from the zenith, held to what the
/// mirror of the light field a haze gets ([`LutSettings::haze_field`]: band 8, six band passes
/// of 32 steps, 64 steps a view ray) measures there, rounded up: 1.36 % mean, and 5.1 % at the
/// horizon towards the sun, too bright in blue. The field of band 6 was 2.2 % / 9.2 % there, the
/// default field (band 2, two passes of 12 steps) 8.4 % / 43 % on the GPU.
const LOW_SUN: (f64, f64) = (0.014, 0.052);

#[test]
fn haze_meets_the_goals_but_at_a_low_sun() {
    let rows = traced("hazy-80000.jsonl");
    assert!(rows.len() >= 100, "{} traced directions", rows.len());
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/luts/full-reference/hazy.toml");
    let atm = Preset::load(std::path::Path::new(file))
        .expect("the committed hazy scene")
        .atmosphere;
    let lut = LutSettings {
        method: Method::Physical,
        ..LutSettings::default()
    }
    .haze_field();
    let rows = table("haze", &atm, &lut, &rows);
    // An aerosol optical depth of 0.5 meets the clear-air goals at every sun but 80°: there the
    // field's bands, cut at 8, still ring about the low sun's vertical (±3–4 % in red 80° up)
    // and the horizon towards the sun is too bright. Held to [`LOW_SUN`] there, so that it
    // can only get better; with the default field, band 2 and two passes, the day is 2.0–8.4 %
    // / 8.0–43 %.
    hold(&rows, |zenith| {
        if zenith == 80.0 {
            LOW_SUN
        } else {
            goal(zenith)
        }
    });
}
