//! Property tests over the parameter space (proptest) of the GPU bakes: they stay finite and
//! non-negative, transmit less along longer paths and through more haze, are symmetric about
//! the sun's vertical plane and match their f64 mirrors, for atmospheres drawn from the whole
//! valid range (clear to turbidity 10, ground to 20 km, any asymmetry, ozone on or off). The
//! f64 mirrors' own properties: tests/model_properties.rs. proptest shrinks a failure to a
//! minimal atmosphere and stores it in `properties.proptest-regressions` to be replayed first.

mod common;
mod properties_common;

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use common::{f32x3, gpu, small_luts};
use properties_common::{at_most, atmosphere, hazier};
use proptest::prelude::*;
use skydome::atmosphere::Atmosphere;
use skydome::lut::mapping::LutAxes;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutData, LutKind, LutSettings, Method};
use skydome::model::geometry::{c_top, direction, path_in_shell};
use skydome::passes::{LutBaker, Prober};

/// Each GPU case bakes on a software rasteriser (~10 ms Hoffman, ~0.5 s physical, more in a
/// debug build): 32 atmospheres for the Hoffman bake, 3 for the physical one.
fn gpu_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_shrink_iters: 16,
        ..ProptestConfig::default()
    }
}

/// The above-horizon half of the view-extinction LUT, zenith first: monotone along the path.
fn sky_half_is_monotone(texels: &[[f32; 3]], axes: &LutAxes) -> bool {
    let sky: Vec<_> = texels
        .iter()
        .enumerate()
        .filter(|(x, _)| !axes.view_coord_hits_ground(*x as f64))
        .map(|(_, t)| t.map(f64::from))
        .collect();
    // f32 texels: each is exp(−τ) to ~1e-6 relative (gpu_lut's budget), so neighbours may
    // swap by that much where the path barely grows (near the zenith).
    sky.windows(2).all(|w| at_most(w[1], w[0], 1e-5))
}

/// The f32 budget of each GPU texel against the f64 bake `want` of `atm`, by LUT kind and texel
/// index.
fn texel_budget(
    atm: &Atmosphere,
    settings: &LutSettings,
    want: &LutData,
) -> impl Fn(LutKind, usize) -> f64 {
    // The f32 budget of a texel grows with the optical depth τ along its rays: exp adds
    // (3 + 2τ) ulp and τ itself, from f32 path lengths, carries a relative error measured
    // up to 2e-6 (a sun ray near the horizon at turbidity 11, τ = 54): 2e-5 + 5e-6·τ. Near
    // the horizon τ also moves fast with μ, and the GPU places a texel's μ in f32 (1e-6
    // covers the ~10 ulp of the inverse mapping's sqrt and divisions): + 1e-6·|dτ/dμ|, the
    // slope taken from the reference's neighbouring texels. τ is read off the reference's
    // transmittance texels of the same view column and sun row; under 1e-30 is denormal
    // noise. At the two horizon columns the slope is infinite (the grazing ray's distance
    // has a square-root edge): there f32 rounding of r²μ² (2^-24 of c_ground = h(2R + h))
    // moves the tangent root by up to sqrt(2·2^-24·c_ground) metres, and τ by β_max times
    // that (twice, for margin).
    let h = atm.viewer_altitude;
    let c_ground = h * (2.0 * atm.planet_radius + h);
    let max = |v: [f64; 3]| v.into_iter().fold(0.0, f64::max);
    let beta = max(atm.rayleigh_scattering)
        + max(atm.mie_scattering_effective())
        + max(atm.mie_absorption)
        + max(atm.ozone_absorption);
    let grazing = 2.0 * beta * (2.0 * f64::from(f32::EPSILON) * c_ground).sqrt();
    // A viewer just under a layer top: the layer still above it, H − h from two f32 altitudes,
    // keeps only ulp(H)/(H − h) of itself, and every path through that layer carries it.
    let gap = |top: f64| f64::from(f32::EPSILON) * top.max(h) / (top - h).abs().max(1e-3);
    let layers = gap(atm.rayleigh_scale_height) + gap(atm.mie_scale_height);
    let axes = LutAxes::new(atm, settings);
    // A viewer above a layer's top (the paper's layers are slabs with a hard top) sees a view
    // ray dip into it as a chord of 2√D, D = r²μ² + c_top: where the ray barely touches the top,
    // D is the small difference of r²μ² and −c_top, and f32 rounding of r, μ and their squares
    // (8·2^-24 of r²μ², twice the four roundings, for margin) moves it by δ. The chord then
    // moves by δ/√D, or by 2√δ where D is within δ of 0 (a ray through, or just past, the
    // tangent). A fresh seed drew a viewer 15.5 km up whose column 27 of 64 passed 0.14 m
    // inside the Rayleigh layer's top: a 2.7 km chord, 0.55 % off its f64 value. The depth a
    // texel holds, (1 − e^(−τ))/β, moves by at most Σ βᵢ·δsᵢ / τ relatively (e^(−τ)/(1 − e^(−τ))
    // ≤ 1/τ); the transmittance by Σ βᵢ·δsᵢ.
    let r = atm.viewer_radius();
    let extinction = [
        atm.rayleigh_scattering,
        std::array::from_fn(|c| atm.mie_scattering_effective()[c] + atm.mie_absorption[c]),
    ];
    let tops = [atm.rayleigh_scale_height, atm.mie_scale_height];
    let layer_grazing: Vec<(f64, f64)> = (0..settings.view_size as usize)
        .map(|x| {
            let mu = axes.mu_from_view_coord(x as f64);
            let ground = axes.view_coord_hits_ground(x as f64);
            let (mut moved, mut relative) = ([0.0f64; 3], 0.0f64);
            let mut tau = [0.0f64; 3];
            for (beta, top) in extinction.iter().zip(tops) {
                let path = path_in_shell(r, mu, atm.planet_radius, atm.planet_radius + top, ground);
                let disc = r * r * mu * mu + c_top(r, atm.planet_radius + top);
                let delta = 8.0 * f64::from(f32::EPSILON) / 2.0 * r * r * mu * mu;
                let shift = if top >= atm.viewer_altitude || mu >= 0.0 || disc < -delta {
                    0.0
                } else if disc.abs() <= delta {
                    2.0 * delta.sqrt()
                } else {
                    delta / disc.sqrt()
                };
                for c in 0..3 {
                    moved[c] += beta[c] * shift;
                    tau[c] += beta[c] * path;
                }
            }
            for c in 0..3 {
                if moved[c] > 0.0 {
                    relative = relative.max(moved[c] / tau[c].max(moved[c]));
                }
            }
            (relative, moved.into_iter().fold(0.0, f64::max))
        })
        .collect();
    let (width, half) = (settings.view_size as usize, settings.view_size as usize / 2);
    // (τ, |dτ/dμ|) along one transmittance LUT, its texel μ by `mu_at`, `split` the first
    // texel of a second half not to difference across (the ground half of the view axis).
    let along = |kind: LutKind, mu_at: &dyn Fn(f64) -> f64, split: usize| {
        let tau: Vec<f64> = want
            .get(kind)
            .texels
            .iter()
            .map(|t| -f64::from(t[0].min(t[1]).min(t[2])).max(1e-300).ln())
            .collect();
        let slope = |a: usize, b: usize| {
            let same_half = (a < split) == (b < split);
            let dmu = (mu_at(a as f64) - mu_at(b as f64)).abs();
            if same_half && dmu > 0.0 {
                (tau[a] - tau[b]).abs() / dmu
            } else {
                0.0
            }
        };
        (0..tau.len())
            .map(|x| {
                let left = if x > 0 { slope(x, x - 1) } else { 0.0 };
                let right = if x + 1 < tau.len() {
                    slope(x, x + 1)
                } else {
                    0.0
                };
                (tau[x], left.max(right))
            })
            .collect::<Vec<_>>()
    };
    let view = along(
        LutKind::ExtinctionView,
        &|c| axes.mu_from_view_coord(c),
        half,
    );
    let sun = along(
        LutKind::ExtinctionSun,
        &|c| axes.mu_from_sun_coord(c),
        usize::MAX,
    );
    move |kind, i| {
        let (x, y) = match kind {
            LutKind::ExtinctionSun | LutKind::ExtinctionView => (i, 0),
            _ => (i % width, i / width),
        };
        let ((tau, slope), column) = match kind {
            LutKind::ExtinctionSun => (sun[x], false),
            LutKind::ExtinctionView => (view[x], true),
            _ => ((view[x].0 + sun[y].0, view[x].1 + sun[y].1), true),
        };
        let chord = match kind {
            LutKind::ExtinctionSun => 0.0,
            LutKind::ExtinctionView => layer_grazing[x].1,
            _ => layer_grazing[x].0,
        };
        let tol = 2e-5 + 5e-6 * tau + 1e-6 * slope + layers + chord;
        if column && (x == half - 1 || x == half) {
            tol.max(grazing)
        } else {
            tol
        }
    }
}

proptest! {
    #![proptest_config(gpu_config(32))]

    #[test]
    fn the_hoffman_bake_is_finite_monotone_symmetric_and_matches_the_mirror(
        atm in atmosphere(),
        extra in 0.5..5.0f64,
        sun_zenith in 0.0..(FRAC_PI_2 + 0.1),
        sun_azimuth in 0.0..TAU,
        views in prop::collection::vec((0.0..PI, 0.0..PI), 8),
    ) {
        let Some(ctx) = gpu() else { return Ok(()) };
        let hazier = hazier(&atm, extra);
        prop_assume!(atm.validate().is_ok() && hazier.validate().is_ok());
        let settings = small_luts(Method::Hoffman);
        let mut baker = LutBaker::new(ctx, settings).unwrap();
        baker.update(&atm).unwrap();
        let got = baker.read_back().unwrap();
        let want = bake_reference(&atm, &settings);
        let budget = texel_budget(&atm, &settings, &want);
        for kind in LutKind::ALL {
            let (g, w) = (got.get(kind), want.get(kind));
            for (i, (a, b)) in g.texels.iter().zip(&w.texels).enumerate() {
                let tol = budget(kind, i);
                for c in 0..3 {
                    let (a, b) = (f64::from(a[c]), f64::from(b[c]));
                    prop_assert!(a.is_finite() && a >= 0.0, "{}: {a}", kind.name());
                    prop_assert!(
                        (a - b).abs() <= tol * b.max(1e-30),
                        "{} texel {i} ({}x{}): GPU {a} vs f64 {b}, tolerance {tol:.1e}",
                        kind.name(), g.width, g.height
                    );
                }
            }
        }
        let axes = LutAxes::new(&atm, &settings);
        prop_assert!(sky_half_is_monotone(&got.get(LutKind::ExtinctionView).texels, &axes));

        // More haze: every transmittance texel no larger (f32: 1e-5, as above).
        baker.update(&hazier).unwrap();
        let hazy = baker.read_back().unwrap();
        for kind in [LutKind::ExtinctionView, LutKind::ExtinctionSun] {
            for (b, a) in hazy.get(kind).texels.iter().zip(&got.get(kind).texels) {
                prop_assert!(at_most(b.map(f64::from), a.map(f64::from), 1e-5), "{}", kind.name());
            }
        }

        // Symmetry through the GPU's sampling path: views mirrored about the sun's vertical
        // plane, at any azimuth of the sun (so the two are not exact negations of each other),
        // read the same texels with the same weights, up to f32 rounding of the directions and
        // of cos γ (1e-7) times the phase's steepest relative slope, 3|g|/(1 − |g|)² at its
        // peak (60 at g = 0.8, 110 at g = −0.85, whose peak is the anti-sun): 1e-5 relative, or
        // 2e-7 times that slope for the steeper phases (a fresh seed drew g = −0.848, 1.35e-5);
        // plus 2e-5 since the sun axis takes the root of the path (a sun at the zenith, a view
        // 3° from it and g = 0 measured 1.46e-5). The two add: a fresh seed drew both, g =
        // −0.836 (1.9e-5 of slope) under a viewer 11.4 km up, and measured 2.6e-5.
        baker.update(&atm).unwrap();
        let sun = direction(sun_zenith, sun_azimuth);
        let dirs: Vec<_> = views
            .iter()
            .flat_map(|&(z, da)| [direction(z, sun_azimuth + da), direction(z, sun_azimuth - da)])
            .map(|v| (f32x3(v), f32x3(sun)))
            .collect();
        let probed = Prober::new(ctx).unwrap().probe(&baker, &dirs).unwrap();
        let g = atm.mie_g.abs();
        let symmetric = 2e-7 * 3.0 * g / (1.0 - g).powi(2) + 2e-5;
        for pair in probed.chunks(2) {
            for c in 0..3 {
                let (x, y) = (f64::from(pair[0].radiance[c]), f64::from(pair[1].radiance[c]));
                prop_assert!(x.is_finite() && x >= 0.0);
                prop_assert!((x - y).abs() <= symmetric * x.max(y) + 1e-30, "{x} vs {y}");
            }
        }
    }
}

proptest! {
    #![proptest_config(gpu_config(3))]

    #[test]
    fn the_physical_bake_is_finite_and_monotone(atm in atmosphere()) {
        let Some(ctx) = gpu() else { return Ok(()) };
        prop_assume!(atm.validate().is_ok());
        let settings = small_luts(Method::Physical);
        let mut baker = LutBaker::new(ctx, settings).unwrap();
        baker.update(&atm).unwrap();
        let got = baker.read_back().unwrap();
        for kind in LutKind::ALL {
            prop_assert!(
                got.get(kind).texels.iter().flatten().all(|v| v.is_finite() && *v >= 0.0),
                "{}", kind.name()
            );
        }
        let axes = LutAxes::new(&atm, &settings);
        prop_assert!(sky_half_is_monotone(&got.get(LutKind::ExtinctionView).texels, &axes));
    }
}
