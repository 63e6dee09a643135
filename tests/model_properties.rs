//! Property tests over the parameter space (proptest) of every method's f64 mirror, with no GPU
//! (so CI runs them once, not again on GL): they stay finite and non-negative, transmit less
//! through more haze and along longer paths, and are symmetric about the sun's vertical plane,
//! for atmospheres drawn from the whole valid range (clear to turbidity 10, ground to 20 km, any
//! asymmetry, ozone on or off). The GPU bakes' properties: tests/properties.rs. proptest shrinks
//! a failure to a minimal atmosphere and stores it in `model_properties.proptest-regressions`
//! (made on the first failure) to be replayed first.

mod properties_common;

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use properties_common::{at_most, atmosphere, hazier};
use proptest::prelude::*;
use skydome::atmosphere::Atmosphere;
use skydome::lut::for_method;
use skydome::lut::{LutSettings, Method};
use skydome::model::geometry::{direction, viewer_horizon};
use skydome::model::{SkyModel, SkySample};

/// A unit direction, uniform in zenith over [0, π] (the ground half included) and in azimuth.
fn any_direction() -> impl Strategy<Value = [f64; 3]> {
    (0.0..PI, 0.0..TAU).prop_map(|(z, a)| direction(z, a))
}

/// The sun from the zenith to 20° below the horizon (the twilight tail and beyond).
fn any_sun() -> impl Strategy<Value = [f64; 3]> {
    (0.0..(FRAC_PI_2 + 20f64.to_radians()), 0.0..TAU).prop_map(|(z, a)| direction(z, a))
}

/// The methods whose mirrors cost nothing to build, and the physical tier's, which builds its
/// transmittance and multiple-scattering tables (~3 s per atmosphere in a debug build).
const CHEAP: &[Method] = &[
    Method::Hoffman,
    Method::Raymarch,
    Method::Preetham,
    Method::HosekWilkie,
];
const TABLES: &[Method] = &[Method::Physical];

/// The mirrors of `methods`; the ray-marches at 8 steps (their cheapest setting, where their
/// discretisation is coarsest).
fn models(atm: &Atmosphere, methods: &[Method]) -> Vec<(Method, Box<dyn SkyModel>)> {
    methods
        .iter()
        .map(|&method| {
            let lut = LutSettings {
                method,
                samples: 8,
                ..LutSettings::default()
            };
            (method, for_method(atm, &lut))
        })
        .collect()
}

fn values(s: &SkySample) -> impl Iterator<Item = f64> + '_ {
    [s.extinction, s.inscatter, s.radiance, s.sun_transmittance]
        .into_iter()
        .flatten()
}

type Checked = Result<(), TestCaseError>;
type Rays = [([f64; 3], [f64; 3])];
type Models = [(Method, Box<dyn SkyModel>)];

fn finite_and_non_negative(models: &Models, dirs: &Rays) -> Checked {
    for (method, model) in models {
        for &(view, sun) in dirs {
            let s = model.sample(view, sun);
            prop_assert!(
                values(&s).all(|v| v.is_finite() && v >= 0.0),
                "{}: view {view:?} sun {sun:?}: {s:?}",
                method.name()
            );
            // Transmittance is a fraction (1e-12: f64 rounding of exp(−0)).
            let fractions = s.extinction.iter().chain(&s.sun_transmittance);
            prop_assert!(fractions.into_iter().all(|t| *t <= 1.0 + 1e-12));
        }
    }
    Ok(())
}

fn symmetric(models: &Models, sun: (f64, f64), views: &[(f64, f64)]) -> Checked {
    let (sun_zenith, sun_azimuth) = sun;
    let sun = direction(sun_zenith, sun_azimuth);
    for (method, model) in models {
        for &(z, da) in views {
            let a = model.sample(direction(z, sun_azimuth + da), sun);
            let b = model.sample(direction(z, sun_azimuth - da), sun);
            // The two rays have the same (μ, μs, ν) up to the rounding of cos/sin of the
            // azimuths (~1e-16); a table lookup may turn that into a texel-weight change of the
            // same order, so 1e-9 relative is many orders above anything legitimate.
            for c in 0..3 {
                let (x, y) = (a.radiance[c], b.radiance[c]);
                prop_assert!(
                    (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-300,
                    "{}: zenith {z} ±{da} from the sun's plane: {x} vs {y}",
                    method.name()
                );
            }
        }
    }
    Ok(())
}

fn longer_paths_less(
    atm: &Atmosphere,
    models: &Models,
    pairs: &[(f64, f64)],
    sun: [f64; 3],
) -> Checked {
    // Above the horizon a lower ray is a longer path through the same air: its transmittance
    // is no larger. (Below it the path shortens towards the nadir.) The ray-marches integrate
    // a different set of points along each ray; 1e-9 relative allows only rounding, so their
    // sums must be monotone too.
    let mu_h = viewer_horizon(atm);
    let mu = |x: f64| mu_h + 1e-6 + x * (1.0 - mu_h - 1e-6);
    let ray = |x: f64| [(1.0 - mu(x) * mu(x)).max(0.0).sqrt(), mu(x), 0.0];
    for (method, model) in models {
        for &(a, b) in pairs {
            let (lo, hi) = (a.min(b), a.max(b));
            let long = model.sample(ray(lo), sun).extinction;
            let short = model.sample(ray(hi), sun).extinction;
            prop_assert!(
                at_most(long, short, 1e-9),
                "{}: mu {} transmits {long:?}, mu {} {short:?}",
                method.name(),
                mu(lo),
                mu(hi)
            );
        }
    }
    Ok(())
}

fn more_haze_less(clear: &Models, hazy: &Models, dirs: &Rays) -> Checked {
    // Turbidity only adds aerosol (Mie) to the air: along every ray, view and sun, the optical
    // depth grows and the transmittance falls.
    for ((method, clear), (_, hazy)) in clear.iter().zip(hazy) {
        for &(view, sun) in dirs {
            let (a, b) = (clear.sample(view, sun), hazy.sample(view, sun));
            prop_assert!(
                at_most(b.extinction, a.extinction, 1e-9)
                    && at_most(b.sun_transmittance, a.sun_transmittance, 1e-9),
                "{}: view {view:?} sun {sun:?}: {a:?} then {b:?}",
                method.name()
            );
        }
    }
    Ok(())
}

fn directions(n: usize) -> impl Strategy<Value = Vec<([f64; 3], [f64; 3])>> {
    prop::collection::vec((any_direction(), any_sun()), n)
}

fn sun_angles() -> impl Strategy<Value = (f64, f64)> {
    (0.0..(FRAC_PI_2 + 0.3), 0.0..TAU)
}

fn view_offsets(n: usize) -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec((0.0..PI, 0.0..PI), n)
}

fn path_pairs(n: usize) -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn cheap_mirrors_are_finite_and_non_negative(atm in atmosphere(), dirs in directions(64)) {
        prop_assume!(atm.validate().is_ok());
        finite_and_non_negative(&models(&atm, CHEAP), &dirs)?;
    }

    #[test]
    fn cheap_mirrors_are_symmetric_about_the_suns_vertical_plane(
        atm in atmosphere(), sun in sun_angles(), views in view_offsets(32),
    ) {
        prop_assume!(atm.validate().is_ok());
        symmetric(&models(&atm, CHEAP), sun, &views)?;
    }

    #[test]
    fn cheap_mirrors_transmit_less_along_longer_paths(
        atm in atmosphere(), pairs in path_pairs(32), sun in any_sun(),
    ) {
        prop_assume!(atm.validate().is_ok());
        longer_paths_less(&atm, &models(&atm, CHEAP), &pairs, sun)?;
    }

    #[test]
    fn cheap_mirrors_transmit_less_through_more_haze(
        atm in atmosphere(), extra in 0.1..5.0f64, dirs in directions(32),
    ) {
        let hazy = hazier(&atm, extra);
        prop_assume!(atm.validate().is_ok() && hazy.validate().is_ok());
        more_haze_less(&models(&atm, CHEAP), &models(&hazy, CHEAP), &dirs)?;
    }
}

proptest! {
    // Few atmospheres, many directions each, every property per pair of tables built: the
    // tables cost the time, the lookups nothing.
    #![proptest_config(ProptestConfig { cases: 4, max_shrink_iters: 8, ..ProptestConfig::default() })]

    #[test]
    fn the_physical_mirror_is_finite_monotone_and_symmetric(
        atm in atmosphere(),
        extra in 0.1..5.0f64,
        dirs in directions(256),
        sun in sun_angles(),
        views in view_offsets(128),
        pairs in path_pairs(128),
    ) {
        let hazy = hazier(&atm, extra);
        prop_assume!(atm.validate().is_ok() && hazy.validate().is_ok());
        let clear = models(&atm, TABLES);
        finite_and_non_negative(&clear, &dirs)?;
        symmetric(&clear, sun, &views)?;
        longer_paths_less(&atm, &clear, &pairs, dirs[0].1)?;
        more_haze_less(&clear, &models(&hazy, TABLES), &dirs)?;
    }
}
