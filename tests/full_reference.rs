//! The physical tier against the full multiple-scattering reference: the path-traced values of
//! `luts/full-reference/physical-20000.jsonl` (`skydome probe --method physical --directions
//! luts/full-reference/directions.txt --paths 20000`: the reference model's single scattering
//! plus every higher order traced, 20 000 paths per channel, with their standard errors),
//! against the f64 mirror of the physical tier at the GPU's settings (the GPU is within 1e-3
//! of its mirror, `tests/physical.rs`).

use std::collections::BTreeMap;

use skydome::lut::for_method;
use skydome::lut::{LutSettings, Method};
use skydome::model::geometry::direction;
use skydome::model::Rgb;
use skydome::Atmosphere;

struct Traced {
    view: [f64; 3],
    sun: [f64; 3],
    sun_zenith: f64,
    full: Rgb,
    std_error: Rgb,
}

fn traced() -> Vec<Traced> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/luts/full-reference/physical-20000.jsonl"
    );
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
fn errors(band_passes: u32, rows: &[Traced]) -> BTreeMap<u64, Vec<(f64, f64)>> {
    let lut = LutSettings {
        method: Method::Physical,
        band_passes,
        ..LutSettings::default()
    };
    let model = for_method(&Atmosphere::default(), &lut);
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

#[test]
fn the_physical_tier_meets_the_full_reference() {
    let rows = traced();
    assert!(rows.len() >= 100, "{} traced directions", rows.len());
    for passes in [0, LutSettings::default().band_passes] {
        println!(
            "band passes {passes}: mean / max relative error (the reference's mean standard error)"
        );
        for (k, e) in errors(passes, &rows) {
            let zenith = k as f64 / 10.0;
            let n = e.len() as f64;
            let mean = e.iter().map(|x| x.0).sum::<f64>() / n;
            let max = e.iter().map(|x| x.0).fold(0.0, f64::max);
            let noise = e.iter().map(|x| x.1).sum::<f64>() / n;
            println!(
                "  sun zenith {zenith:>5.1}°: {:5.2} % / {:5.2} %  (± {:.2} %)",
                100.0 * mean,
                100.0 * max,
                100.0 * noise
            );
            if passes == 0 {
                continue;
            }
            // The goals: by day 1 % mean and 3 % max, in twilight 3 % and 10 %. The reference's
            // own noise adds to what is measured: the mean by at most its mean standard error,
            // each direction by three of its own (0.3 % of a chance each; deep twilight is
            // noisy: the few paths that reach the thin lit limb).
            let (mean_goal, max_goal) = if zenith <= 80.0 {
                (0.01, 0.03)
            } else {
                (0.03, 0.10)
            };
            assert!(
                mean <= mean_goal + noise,
                "sun {zenith}°: mean {mean} ± {noise}"
            );
            for (error, se) in e {
                assert!(
                    error <= max_goal + 3.0 * se,
                    "sun {zenith}°: {error} ± {se}"
                );
            }
        }
    }
}
