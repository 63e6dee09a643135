//! The GPU bake and the GPU sampling path against the f64 CPU model.

mod common;

use common::{f32x3, gpu, rel_err, small_luts, Rng};
use skydome::atmosphere::{Atmosphere, PhaseMode};
use skydome::format::StorageFormat;
use skydome::lut::mapping::LutAxes;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutKind, LutSettings, Method};
use skydome::model::geometry::{direction, viewer_horizon};
use skydome::model::hoffman::Hoffman;
use skydome::passes::{LutBaker, Prober};

/// Max relative error of GPU texels against the f64 reference at the same texel centres, over
/// texels whose reference value is at least `floor`.
fn texel_error(atm: &Atmosphere, settings: LutSettings, floor: f64) -> Option<Vec<(LutKind, f64)>> {
    let ctx = gpu()?;
    let mut baker = LutBaker::new(ctx, settings).unwrap();
    baker.update(atm).unwrap();
    let got = baker.read_back().unwrap();
    let want = bake_reference(atm, &settings);
    Some(
        LutKind::ALL
            .iter()
            .map(|&kind| {
                let (g, w) = (got.get(kind), want.get(kind));
                assert_eq!((g.width, g.height), (w.width, w.height));
                let worst = g
                    .texels
                    .iter()
                    .zip(&w.texels)
                    .flat_map(|(a, b)| (0..3).map(move |c| (f64::from(a[c]), f64::from(b[c]))))
                    .filter(|(_, b)| *b >= floor)
                    .map(|(a, b)| rel_err(a, b, floor))
                    .fold(0.0, f64::max);
                (kind, worst)
            })
            .collect(),
    )
}

#[test]
fn f32_texels_match_the_reference() {
    // Budget: f32 arithmetic, not storage (half an ulp, 6e-8). The GPU evaluates exp(−τ) with
    // τ up to ~25 (the blue sun near the horizon): Vulkan allows exp an error of 3 + 2|x| ulp,
    // ~50 ulp = 3e-6, and τ itself carries ~1e-7·τ = 2.5e-6 of absolute error from the f32 path
    // lengths, which exp turns into the same relative error. 2e-5 is that budget with margin
    // for the sqrt/division chain of the mapping. Texels under 1e-30 are f32 denormal noise.
    let Some(errors) = texel_error(&Atmosphere::default(), LutSettings::default(), 1e-30) else {
        return;
    };
    for (kind, e) in errors {
        eprintln!("{:>20}: max relative texel error {e:.2e}", kind.name());
        assert!(e < 2e-5, "{}: {e:.3e}", kind.name());
    }
}

#[test]
fn f16_texels_match_the_reference_within_half_precision() {
    // f16 keeps 11 significant bits: one ulp is 2^-10 = 9.8e-4 relative in the normal range
    // (>= 6.1e-5). A whole ulp, not half: Vulkan lets the f32 → f16 store round toward zero,
    // and lavapipe does. Below 6.1e-5 f16 is denormal and only absolute precision is left, so
    // those texels are compared against that floor. The f32 arithmetic (2e-5) is added.
    let settings = LutSettings {
        format: StorageFormat::Rgba16Float,
        ..LutSettings::default()
    };
    let Some(errors) = texel_error(&Atmosphere::default(), settings, 6.1e-5) else {
        return;
    };
    for (kind, e) in errors {
        eprintln!(
            "{:>20}: max relative texel error {e:.2e} (f16)",
            kind.name()
        );
        assert!(e < 9.8e-4 + 2e-5, "{}: {e:.3e}", kind.name());
    }
}

/// A view/sun pair set: uniform over the sphere, plus views and suns within 0.5° of the horizon.
fn directions(atm: &Atmosphere, n: usize) -> Vec<([f64; 3], [f64; 3])> {
    let mu_h = viewer_horizon(atm);
    let zenith_h = mu_h.acos();
    let near_horizon = |rng: &mut Rng| zenith_h + rng.range(-0.5, 0.5).to_radians();
    let mut rng = Rng::new(0x5eed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let k = out.len() % 4;
        let view_zenith = if k == 1 || k == 3 {
            near_horizon(&mut rng)
        } else {
            rng.range(-1.0, 1.0).acos()
        };
        let sun_zenith = if k >= 2 {
            near_horizon(&mut rng)
        } else {
            rng.range(0.0, 180.0).to_radians()
        };
        let view = direction(view_zenith, rng.range(0.0, std::f64::consts::TAU));
        let sun = direction(sun_zenith, rng.range(0.0, std::f64::consts::TAU));
        // The horizon itself is a discontinuity of the model (sky ray vs ground ray); a
        // direction within 1e-5 of it (2 arc seconds) is on neither side in f32.
        if (view[1] - mu_h).abs() > 1e-5 {
            out.push((view, sun));
        }
    }
    out
}

struct Stats {
    mean: f64,
    max: f64,
    max_horizon: f64,
}

/// The GPU's sampled sky (the renderer's code path) against the analytic model.
fn sampled_error(atm: &Atmosphere, settings: LutSettings) -> Option<Stats> {
    let ctx = gpu()?;
    let mut baker = LutBaker::new(ctx, settings).unwrap();
    baker.update(atm).unwrap();
    let dirs = directions(atm, 4000);
    let input: Vec<_> = dirs.iter().map(|(v, s)| (f32x3(*v), f32x3(*s))).collect();
    let got = Prober::new(ctx).unwrap().probe(&baker, &input).unwrap();
    let model = Hoffman::new(atm);
    let mu_h = viewer_horizon(atm);
    // Floor: 1e-6 W/m²/sr/nm, 1e-5 of the noon zenith sky (0.1), reached only while the last
    // sliver of the sun disk sets. There the visibility is a smoothstep tail ≈ 3x², and the f32
    // angle of the sun (1e-7 rad, worse through GL's asin) against a 4.7e-3 rad disk limits its
    // relative precision to a few percent of a value nobody can see next to the rest of the sky.
    let floor = 1e-6;
    let (mut sum, mut count, mut max, mut max_horizon) = (0.0, 0usize, 0.0f64, 0.0f64);
    for ((view, sun), g) in dirs.iter().zip(&got) {
        let want = model.sample(*view, *sun);
        let pairs = [
            (g.extinction, want.extinction),
            (g.inscatter, want.inscatter),
        ];
        for (gv, wv) in pairs {
            for c in 0..3 {
                let e = rel_err(f64::from(gv[c]), wv[c], floor);
                assert!(
                    gv[c].is_finite() && gv[c] >= 0.0,
                    "{view:?} {sun:?}: {gv:?}"
                );
                sum += e;
                count += 1;
                max = max.max(e);
                if (view[1] - mu_h).abs() < 0.5f64.to_radians().sin() {
                    max_horizon = max_horizon.max(e);
                }
            }
        }
    }
    Some(Stats {
        mean: sum / count as f64,
        max,
        max_horizon,
    })
}

#[test]
fn sampled_sky_matches_the_analytic_model() {
    // The axes are uniform in a reference path s and the sampling interpolates transmittances
    // in log space (exact for exp(−βs)) and the view axis of in-scattering linearly (exact
    // while it is ∝ s). What is left is the curvature of the optical depth in s (the haze
    // layer's path is not proportional to the reference path, most at the horizon) and f32
    // log/exp (|ln v| up to 85 has an ulp of 8e-6). Aim of the issue: max < 1 %.
    for (name, atm) in [
        ("clear", Atmosphere::default()),
        (
            "hazy",
            skydome::preset::Preset::builtin("hazy").unwrap().atmosphere,
        ),
        (
            // Inside both layers (HM = 1.2 km). Above a layer's top the view axis meets the
            // chord's square-root edge, which the mapping does not straighten: see
            // `above_the_layers_the_error_is_measured`.
            "hill at 1 km",
            Atmosphere {
                viewer_altitude: 1_000.0,
                ..Atmosphere::default()
            },
        ),
    ] {
        let Some(s) = sampled_error(&atm, LutSettings::default()) else {
            return;
        };
        eprintln!(
            "{name}: relative error mean {:.2e}, max {:.2e}, max within 0.5° of the horizon {:.2e}",
            s.mean, s.max, s.max_horizon
        );
        assert!(s.max < 0.01, "{name}: max {:.3e}", s.max);
        assert!(s.mean < 1e-3, "{name}: mean {:.3e}", s.mean);
    }
}

#[test]
fn above_the_layers_the_error_is_measured() {
    // An airliner at 10 km is above both homogeneous layers (8 km, 1.2 km): rays just above the
    // horizon cross each layer as a chord whose length has a square-root edge where the ray
    // grazes the layer top, between texels of an axis built for a viewer inside the layers.
    // Measured here (and in docs/measurements.md) rather than hidden: still finite,
    // non-negative and 2e-3-accurate on average, but 52 % off (the extinction, blue) in the
    // one direction that grazes the 8 km layer's top 1.4° below the horizontal, between two
    // texels of the view axis's root (8.3 % with the paper's path-uniform axis, which had twice
    // the texels there and more of the rest of the sky in none); 15–17 % within 0.5° of the
    // horizon. The bounds fence that in.
    let atm = Atmosphere {
        viewer_altitude: 10_000.0,
        ..Atmosphere::default()
    };
    let Some(s) = sampled_error(&atm, LutSettings::default()) else {
        return;
    };
    eprintln!(
        "10 km: relative error mean {:.2e}, max {:.2e}, max within 0.5° of the horizon {:.2e}",
        s.mean, s.max, s.max_horizon
    );
    assert!(
        s.max < 0.6 && s.max_horizon < 0.2 && s.mean < 2.5e-3,
        "max {:.3e} mean {:.3e}",
        s.max,
        s.mean
    );
}

#[test]
fn rebakes_only_when_the_luts_depend_on_the_change() {
    let Some(ctx) = gpu() else { return };
    let mut baker = LutBaker::new(ctx, LutSettings::default()).unwrap();
    let mut atm = Atmosphere::default();
    assert_eq!(baker.generation(), 0);
    assert!(baker.update(&atm).unwrap());
    assert_eq!(baker.generation(), 1);
    assert!(!baker.update(&atm).unwrap(), "same parameters");
    // The phase is applied per pixel: g and the paper switch change uniforms only.
    atm.mie_g = 0.6;
    atm.phase = PhaseMode::Paper;
    assert!(!baker.update(&atm).unwrap());
    assert_eq!(baker.generation(), 1);
    // …and they do reach the shader: the sampled sky follows the new phase constants.
    let view = f32x3(direction(1.2, 0.0));
    let sun = f32x3(direction(1.0, 0.5));
    let paper = Prober::new(ctx)
        .unwrap()
        .probe(&baker, &[(view, sun)])
        .unwrap()[0];
    let want = Hoffman::new(&atm).sample(view.map(f64::from), sun.map(f64::from));
    assert!(rel_err(f64::from(paper.inscatter[2]), want.inscatter[2], 1e-7) < 0.01);
    // Anything in the LUTs' inputs re-bakes.
    atm.rayleigh_scattering[2] *= 1.1;
    assert!(baker.update(&atm).unwrap());
    atm.viewer_altitude = 500.0;
    assert!(baker.update(&atm).unwrap());
    atm.turbidity = Some(3.0);
    assert!(baker.update(&atm).unwrap());
    assert_eq!(baker.generation(), 4);
    // The physical tier's band passes scatter with the real phases: there g re-bakes the
    // medium's tables too, but not without band passes, and a viewer's altitude never does.
    for (band_passes, rebakes) in [(2, true), (0, false)] {
        let lut = LutSettings {
            band_passes,
            ..small_luts(Method::Physical)
        };
        let mut baker = LutBaker::new(ctx, lut).unwrap();
        let mut atm = Atmosphere::default();
        assert!(baker.update(&atm).unwrap());
        atm.mie_g = 0.6;
        assert_eq!(baker.update(&atm).unwrap(), rebakes, "{band_passes} passes");
        assert_eq!(baker.medium_generation(), 1 + u64::from(rebakes));
        atm.viewer_altitude = 500.0;
        assert!(baker.update(&atm).unwrap());
        assert_eq!(baker.medium_generation(), 1 + u64::from(rebakes));
    }
}

#[test]
fn gpu_stays_finite_and_non_negative_at_the_extremes() {
    let Some(ctx) = gpu() else { return };
    let prober = Prober::new(ctx).unwrap();
    let base = Atmosphere::default();
    let cases = [
        Atmosphere {
            rayleigh_scattering: [0.0; 3],
            mie_scattering: [0.0; 3],
            mie_absorption: [0.0; 3],
            ..base.clone()
        },
        Atmosphere {
            rayleigh_scattering: [1e-12; 3],
            mie_scattering: [1e-13; 3],
            ..base.clone()
        },
        Atmosphere {
            mie_g: 0.9999,
            ..base.clone()
        },
        Atmosphere {
            mie_g: -0.9999,
            ..base.clone()
        },
        Atmosphere {
            viewer_altitude: 60_000.0,
            ..base.clone()
        },
        Atmosphere {
            viewer_altitude: 1.0,
            ..base.clone()
        },
        Atmosphere {
            rayleigh_scattering: [0.01; 3],
            mie_scattering: [0.01; 3],
            ..base.clone()
        },
    ];
    let mut dirs = Vec::new();
    for vz in [0.0, 45.0, 89.99, 90.0, 90.01, 120.0, 180.0] {
        for sz in [0.0, 60.0, 89.7, 90.0, 90.3, 95.0, 180.0] {
            let sun = f32x3(direction(f64::to_radians(sz), 0.3));
            dirs.push((f32x3(direction(f64::to_radians(vz), 0.0)), sun));
            dirs.push((sun, sun)); // looking straight at the sun
        }
    }
    for atm in cases {
        atm.validate().unwrap();
        let mut baker = LutBaker::new(ctx, LutSettings::default()).unwrap();
        baker.update(&atm).unwrap();
        for data in baker.read_back().unwrap().images {
            assert!(
                data.texels
                    .iter()
                    .flatten()
                    .all(|v| v.is_finite() && *v >= 0.0),
                "{atm:?}"
            );
        }
        for r in prober.probe(&baker, &dirs).unwrap() {
            let all = [r.extinction, r.inscatter, r.radiance, r.sun_transmittance];
            assert!(
                all.iter().flatten().all(|v| v.is_finite() && *v >= 0.0),
                "{atm:?}: {r:?}"
            );
        }
    }
}

#[test]
fn texel_centres_on_the_gpu_are_where_the_cpu_mapping_puts_them() {
    // The zenith texel of the view-extinction LUT holds exp(−τ(μ = 1)), the two horizon texels
    // hold the sky and the ground limits at μ_h, the last the nadir: the GPU's inverse mapping
    // hits the ends of both halves exactly.
    let Some(ctx) = gpu() else { return };
    let atm = Atmosphere {
        viewer_altitude: 2_000.0,
        ..Atmosphere::default()
    };
    let settings = LutSettings::default();
    let mut baker = LutBaker::new(ctx, settings).unwrap();
    baker.update(&atm).unwrap();
    let ext = baker.read_back().unwrap().images[LutKind::ExtinctionView.index()].clone();
    let model = Hoffman::new(&atm);
    let axes = LutAxes::new(&atm, &settings);
    let n = settings.view_size / 2;
    let ends = [
        (0, 1.0, false),
        (n - 1, axes.mu_horizon, false),
        (n, axes.mu_horizon, true),
        (2 * n - 1, -1.0, true),
    ];
    for (x, mu, ground) in ends {
        let want = model.extinction_view(mu, ground);
        for (c, w) in want.iter().enumerate() {
            let e = rel_err(f64::from(ext.texel(x, 0)[c]), *w, 1e-30);
            assert!(e < 2e-5, "texel {x} channel {c}: {e:.2e}");
        }
    }
    // Texel n holds the ground side of the horizon: a far shorter path than texel n−1.
    assert!(ext.texel(n, 0)[2] > 10.0 * ext.texel(n - 1, 0)[2]);
}
