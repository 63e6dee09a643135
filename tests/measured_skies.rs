//! The physical tier against real skies: two captures of Kider et al. 2014
//! (`tests/data/measured-skies`, spectroradiometer scans of clear skies over Ithaca, 81
//! directions each), drawn through the dome's own path on the GPU (a 1×1 float render looking
//! exactly along each scanned direction), with the aerosol `skydome measured --fit` found for
//! each under a two-lobe haze phase (the fit takes minutes on a software GPU; the check of what
//! it found takes seconds).

mod common;

use std::path::Path;

use skydome::atmosphere::Aerosol;
use skydome::lut::Method;
use skydome::preset::Preset;
use skydome::{SkyRenderer, SkyTarget};
use skydome_harness::bench::radiance_format;
use skydome_harness::measured::{capture_params, drawn, figures, load, Figures};

/// The air the fits assume (`tests/data/measured-skies/two-lobe-haze.toml`): the site's air
/// as measured (its pressure, an ozone column, the sun in the instrument's bands) and a
/// two-lobe haze phase; the fitted aerosol replaces its starting one.
fn measured_air() -> Preset {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/measured-skies/two-lobe-haze.toml"
    );
    Preset::load(Path::new(file)).expect("the committed measured-sky scene")
}

/// What a capture's fit measured on lavapipe: mean |relative error|, max, and the mean signed
/// error at 680, 550 and 440 nm.
struct Measured {
    mean: f64,
    max: f64,
    signed: [f64; 3],
}

/// Each capture, the aerosol fitted to it (optical depth at 550 nm, Ångström exponent,
/// single-scattering albedo), what it measured, and whether it meets every goal.
/// `cargo run --release -- measured --fit --method physical --atmosphere
/// tests/data/measured-skies/two-lobe-haze.toml
/// tests/data/measured-skies/{2013-05-27_0930,2013-05-27_1200}.json`
const FITTED: &[(&str, Aerosol, Measured, bool)] = &[
    (
        "2013-05-27_0930",
        Aerosol {
            optical_depth: 0.1131,
            angstrom: 1.225,
            single_scattering_albedo: 0.758,
        },
        Measured {
            mean: 0.0654,
            max: 0.197,
            signed: [0.0194, -0.0277, -0.0018],
        },
        true,
    ),
    // Noon misses two goals: the direction 6.9° from the sun is 43 % too bright (the sharp
    // lobe, g 0.95, is the aureole's shape 7-12° out but not its level at 7°), and green is
    // 3.6 % low (with no ozone it is 2 % low, and the colour worse: ΔE 1.97 against 1.74).
    (
        "2013-05-27_1200",
        Aerosol {
            optical_depth: 0.1099,
            angstrom: 1.157,
            single_scattering_albedo: 0.748,
        },
        Measured {
            mean: 0.0656,
            max: 0.429,
            signed: [0.0108, -0.0365, 0.0034],
        },
        false,
    ),
];

fn draw(preset: &Preset, name: &str) -> Figures {
    let ctx = common::gpu().expect("checked by the caller");
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/measured-skies")
        .join(format!("{name}.json"));
    let capture = load(&file).unwrap();
    let params = capture_params(preset, &capture, Method::Physical).unwrap();
    let target = SkyTarget::color(radiance_format(ctx));
    let mut sky = SkyRenderer::new(ctx, target, &params).unwrap();
    let model = drawn(ctx, &mut sky, &params, &capture).unwrap();
    figures(&capture, &model)
}

#[test]
fn the_fitted_aerosol_brings_the_physical_tier_to_the_measured_sky() {
    if common::gpu().is_none() {
        return;
    }
    let clear = Preset::builtin("clear").unwrap();
    for (name, aerosol, measured, meets_every_goal) in FITTED {
        let before = draw(&clear, name);
        let mut fitted = measured_air();
        fitted.atmosphere.aerosol = Some(*aerosol);
        let after = draw(&fitted, name);
        eprintln!(
            "{name}: clear preset mean |rel| {:.1} %, fitted aerosol {:.1} % (max {:.0} %, \
             signed {:+.1} / {:+.1} / {:+.1} %, mean ΔE2000 {:.2} from {:.2})",
            100.0 * before.mean_abs_rel,
            100.0 * after.mean_abs_rel,
            100.0 * after.max_abs_rel,
            100.0 * after.mean_signed[0],
            100.0 * after.mean_signed[1],
            100.0 * after.mean_signed[2],
            after.delta_e_mean,
            before.delta_e_mean
        );
        // The aerosol and the air as measured, not the turbidity, are what was wrong: the fit
        // takes the error well under half of the clear preset's (measured 25.6 % → 6.5 % at
        // 09:30).
        assert!(
            after.mean_abs_rel < 0.5 * before.mean_abs_rel,
            "{name}: {after:?}"
        );
        // The goal of a mean |rel| of at most 10 % (6.5 and 6.6 %; 8.4 and 7.5 % under the
        // clear preset's air and sun) and of a colour, brightness divided out, within a mean
        // ΔE2000 of 3 (2.02 and 1.74; 2.99 and 3.59 with the clear preset's turbidity).
        assert!(after.mean_abs_rel <= 0.10, "{name}: {after:?}");
        assert!(after.delta_e_mean < 3.0, "{name}: {after:?}");
        // The goals of no direction past 30 % and a mean signed error within ±3 % in every
        // channel, where the capture meets them.
        if *meets_every_goal {
            assert!(after.max_abs_rel <= 0.30, "{name}: {after:?}");
            assert!(
                after.mean_signed.iter().all(|e| e.abs() <= 0.03),
                "{name}: {after:?}"
            );
        }
        // The figures the fit was found with, through the drawn path again. The bounds are
        // the f16 target's rounding (4.9e-4 on GL, where radiance reads back in Rgba16Float),
        // the LUTs' interpolation between the two backends (under 0.2 %), and the figures'
        // printed precision: 0.5 % on the means, 2 % on the maximum.
        assert!(
            (after.mean_abs_rel - measured.mean).abs() < 0.005,
            "{name}: {after:?}"
        );
        assert!(
            (after.max_abs_rel - measured.max).abs() < 0.02,
            "{name}: {after:?}"
        );
        for (c, (got, want)) in after.mean_signed.iter().zip(measured.signed).enumerate() {
            assert!((got - want).abs() < 0.005, "{name}: channel {c}: {after:?}");
        }
    }
}
