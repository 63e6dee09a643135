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

/// The haze's phase the fits assume (`tests/data/measured-skies/two-lobe-haze.toml`): a
/// sharp forward lobe under a broad one, `(mie_g, mie_g2, mie_g2_share)`.
const PHASE: (f64, f64, f64) = (0.95, 0.6, 0.6);

/// Each capture, the aerosol fitted to it (optical depth at 550 nm, Ångström exponent,
/// single-scattering albedo), and the figures measured with it on lavapipe: mean |relative
/// error|, max, and the mean signed error at 680, 550 and 440 nm. Fitted again after the Ψ
/// grid's altitude axis became a root (the earlier fits, 0.1245 / 0.960 and 0.1094 / 0.862,
/// moved blue at 09:30 from +1.9 to +2.7 %; the new ones are 0.1 point better on the mean and
/// the same on the colour).
/// `cargo run --release -- measured --fit --method physical --atmosphere
/// tests/data/measured-skies/two-lobe-haze.toml
/// tests/data/measured-skies/{2013-05-27_0930,2013-05-27_1200}.json`
const FITTED: &[(&str, Aerosol, f64, f64, [f64; 3])] = &[
    (
        "2013-05-27_0930",
        Aerosol {
            optical_depth: 0.1258,
            angstrom: 1.024,
            single_scattering_albedo: 0.600,
        },
        0.0836,
        0.279,
        [0.0318, 0.0120, 0.0259],
    ),
    (
        "2013-05-27_1200",
        Aerosol {
            optical_depth: 0.1177,
            angstrom: 0.906,
            single_scattering_albedo: 0.600,
        },
        0.0750,
        0.274,
        [0.0126, -0.0102, 0.0424],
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
    for (name, aerosol, mean, max, signed) in FITTED {
        let before = draw(&clear, name);
        let mut fitted = clear.clone();
        fitted.atmosphere.aerosol = Some(*aerosol);
        fitted.atmosphere.turbidity = None;
        (
            fitted.atmosphere.mie_g,
            fitted.atmosphere.mie_g2,
            fitted.atmosphere.mie_g2_share,
        ) = PHASE;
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
        // The aerosol as measured, not the turbidity, is what was wrong: the fit takes the
        // error well under half of the clear preset's (measured 26.1 % → 7.5 % at noon).
        assert!(
            after.mean_abs_rel < 0.5 * before.mean_abs_rel,
            "{name}: {after:?}"
        );
        // The goals for a fitted aerosol: mean |rel| at most 10 % and no direction past 30 %
        // (measured 8.4 / 7.5 % and 28 / 27 %; with one Henyey–Greenstein lobe of g 0.8 it was
        // 10.5 % and 44-48 %). The third goal, a mean signed error within ±3 % per channel, is
        // missed by a point: red +3.2 % at 09:30, blue +4.2 % at noon (held to its measured
        // value below).
        assert!(after.mean_abs_rel <= 0.10, "{name}: {after:?}");
        assert!(after.max_abs_rel <= 0.30, "{name}: {after:?}");
        // Its colour, brightness divided out, meets the goal of a mean ΔE2000 of at most 3
        // (measured 2.02 and 1.40; 2.99 and 3.59 with the clear preset's turbidity).
        assert!(after.delta_e_mean < 3.0, "{name}: {after:?}");
        // The figures the fit was found with, through the drawn path again. The bounds are
        // the f16 target's rounding (4.9e-4 on GL, where radiance reads back in Rgba16Float),
        // the LUTs' interpolation between the two backends (under 0.2 %), and the figures'
        // printed precision: 0.5 % on the means, 2 % on the maximum.
        assert!(
            (after.mean_abs_rel - mean).abs() < 0.005,
            "{name}: {after:?}"
        );
        assert!((after.max_abs_rel - max).abs() < 0.02, "{name}: {after:?}");
        for (c, (got, want)) in after.mean_signed.iter().zip(signed).enumerate() {
            assert!((got - want).abs() < 0.005, "{name}: channel {c}: {after:?}");
        }
    }
}
