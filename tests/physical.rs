//! The physical tier: the GPU bake against its f64 mirror and against closed forms, the f64
//! reference's convergence, and where the Hoffman tier agrees with it and where it fails.

mod common;

use std::sync::{Mutex, OnceLock};

use common::{gpu, rel_err, small_luts};
use skydome::atmosphere::Atmosphere;
use skydome::frame::cpu::render_radiance;
use skydome::lut::mapping::LutAxes;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutData, LutKind, LutSettings, Method};
use skydome::metrics::{compare, psnr};
use skydome::model::hoffman::Hoffman;
use skydome::passes::LutBaker;
use skydome::quality::BenchTable;
use skydome::quality::{BenchScene, Haze};
use skydome_harness::bench::{cameras, measure, measuring_renderer, scene_params, References};
use skydome_harness::headless::render_frame;

/// The reference images, shared by the tests of this binary and cached between runs.
fn references() -> &'static Mutex<References> {
    static REFS: OnceLock<Mutex<References>> = OnceLock::new();
    REFS.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("reference-cache");
        Mutex::new(References::new(Some(&dir), 0))
    })
}

fn scene(sun_elevation: f64) -> BenchScene {
    BenchScene {
        sun_elevation,
        haze: Haze::Clear,
    }
}

fn gpu_bake(atm: &Atmosphere, settings: LutSettings) -> Option<LutData> {
    let ctx = gpu()?;
    let mut baker = LutBaker::new(ctx, settings).unwrap();
    baker.update(atm).unwrap();
    Some(baker.read_back().unwrap())
}

/// Max relative error per LUT of `got` against `want` over values of at least `floor` times the
/// LUT's largest.
fn lut_errors(got: &LutData, want: &LutData, floor: f64) -> Vec<(LutKind, f64)> {
    LutKind::ALL
        .iter()
        .map(|&kind| {
            let (g, w) = (got.get(kind), want.get(kind));
            assert_eq!((g.width, g.height), (w.width, w.height), "{}", kind.name());
            let peak = w
                .texels
                .iter()
                .flatten()
                .fold(0.0f64, |m, v| m.max(f64::from(*v)));
            let floor = (peak * floor).max(1e-30);
            let worst = g
                .texels
                .iter()
                .zip(&w.texels)
                .flat_map(|(a, b)| (0..3).map(move |c| (f64::from(a[c]), f64::from(b[c]))))
                .map(|(a, b)| rel_err(a, b, floor))
                .fold(0.0, f64::max);
            (kind, worst)
        })
        .collect()
}

#[test]
fn gpu_bake_matches_its_f64_mirror() {
    // With a haze of two phase lobes, which the band passes take.
    let atm = Atmosphere {
        ozone_absorption: [0.650e-6, 1.881e-6, 0.085e-6],
        mie_g: 0.9,
        mie_g2: -0.3,
        mie_g2_share: 0.2,
        ..Atmosphere::default()
    };
    let Some(got) = gpu_bake(&atm, small_luts(Method::Physical)) else {
        return;
    };
    let want = bake_reference(&atm, &small_luts(Method::Physical));
    // Budget: the same sums in f32. Each texel adds 16 steps of exp(−τ)·σ·sunlight, with τ and
    // the table coordinates in f32. The least precise term is the sun's visibility at a point
    // near its own horizon: a smoothstep over the disk's 0.53° (slope 1.5/(2α) = 160 per rad)
    // of an angle that f32 gets to ~2e-6 rad, 3e-4 of that point's light; 1e-3 of a texel
    // allows it with margin. Texels under 1e-6 of the LUT's peak (deep twilight) are compared
    // against that floor.
    for (kind, e) in lut_errors(&got, &want, 1e-6) {
        eprintln!("{:>20}: max relative texel error {e:.2e}", kind.name());
        assert!(e < 1e-3, "{}: {e:.3e}", kind.name());
    }
}

#[test]
fn a_haze_field_of_band_8_matches_its_f64_mirror() {
    // The light field past band 2 (its 45 coefficients written out in bands.wgsl, the δ-M peak
    // of band 9, the aureole's remainder past band 8, the ground's irradiance of bands 4, 6
    // and 8) in haze of optical depth 0.5 with a backward lobe, its ground reflecting: two band
    // passes (the ground row, a first pass and a later one: the shader's three stages) of
    // 8 steps a direction, which keep the mirror's bake to seconds.
    let atm = Atmosphere {
        aerosol: Some(skydome::atmosphere::Aerosol {
            optical_depth: 0.5,
            angstrom: 1.3,
            single_scattering_albedo: 0.92,
        }),
        mie_g: 0.76,
        mie_g2: -0.3,
        mie_g2_share: 0.1,
        ground_albedo: [0.3, 0.2, 0.1],
        ..Atmosphere::default()
    };
    let lut = LutSettings {
        field_band: 8,
        band_passes: 2,
        multiple_steps: 8,
        ..small_luts(Method::Physical)
    };
    let Some(got) = gpu_bake(&atm, lut) else {
        return;
    };
    let want = bake_reference(&atm, &lut);
    // Budget: as gpu_bake_matches_its_f64_mirror's (the same sums in f32, 1e-3 of a texel);
    // the field's higher bands are small corrections of its lower ones and add no f32 error of
    // their own above 1e-5 (the basis's recurrence to band 8 in f32: 9 terms, each within
    // 1e-6 of its f64 value relative to the band-0 coefficient).
    for (kind, e) in lut_errors(&got, &want, 1e-6) {
        eprintln!("{:>20}: max relative texel error {e:.2e}", kind.name());
        assert!(e < 1e-3, "{}: {e:.3e}", kind.name());
    }
}

#[test]
fn constant_density_transmittance_and_pure_rayleigh_are_closed_forms() {
    // Scale heights far beyond the atmosphere make the density constant (e^(−60 km/1e12 m)
    // differs from 1 by 6e-8); Mie off leaves pure Rayleigh.
    let beta = 13.558e-6;
    let atm = Atmosphere {
        rayleigh_scattering: [beta; 3],
        rayleigh_scale_height: 1e12,
        mie_scattering: [0.0; 3],
        mie_absorption: [0.0; 3],
        mie_scale_height: 1e12,
        ..Atmosphere::default()
    };
    let Some(got) = gpu_bake(&atm, small_luts(Method::Physical)) else {
        return;
    };
    let depth = atm.atmosphere_radius - atm.planet_radius;
    let axes = LutAxes::new(&atm, &small_luts(Method::Physical));
    let half = small_luts(Method::Physical).view_size / 2;
    let horizon = {
        let (top, r) = (atm.atmosphere_radius, atm.planet_radius);
        ((top - r) * (top + r)).sqrt()
    };
    let ext = |k: LutKind, x: u32| f64::from(got.get(k).texel(x, 0)[1]);
    // The view ray's transmittance: constant integrand, the midpoint sum is exact; f32 exp of
    // τ ≤ 12 keeps 2e-6.
    approx::assert_relative_eq!(
        ext(LutKind::ExtinctionView, 0),
        (-beta * depth).exp(),
        max_relative = 1e-5
    );
    approx::assert_relative_eq!(
        ext(LutKind::ExtinctionView, half - 1),
        (-beta * horizon).exp(),
        max_relative = 1e-5
    );
    assert!((axes.mu_from_view_coord(f64::from(half - 1)) - axes.mu_horizon).abs() < 1e-12);
    // Towards the sun, from the τ table: bilinear in its x_r axis errs by σ·Δρ²/(16R) ≈ 6e-5
    // of τ (Δρ = 14 km between rows); 2e-4 leaves room for f32.
    approx::assert_relative_eq!(
        ext(LutKind::ExtinctionSun, 0),
        (-beta * depth).exp(),
        max_relative = 2e-4
    );
    // Sun and view at the zenith: Esun·β∫e^(−βt)e^(−β(d−t))dt = Esun·β·d·e^(−βd). Each step
    // weighs its light by (1 − e^(−β·dt))/β from its start and reads the sun at its middle:
    // sinh(x/2)/(x/2) ≈ 1 + x²/24 of the exact value, x = β·dt ≤ 0.1 for the last, longest of
    // 16 quadratically growing steps (7.3 km): 4.2e-4 at most.
    let want = atm.sun_irradiance[1] * beta * depth * (-beta * depth).exp();
    let r = f64::from(got.get(LutKind::InscatterRayleigh).texel(0, 0)[1]);
    approx::assert_relative_eq!(r, want, max_relative = 5e-4);
    assert!(got
        .get(LutKind::InscatterMie)
        .texels
        .iter()
        .all(|t| *t == [0.0; 3]));
    // Scattering air scatters again.
    assert!(got.get(LutKind::InscatterMultiple).texel(0, 0)[1] > 0.0);
}

#[test]
fn zero_albedo_scatters_nothing() {
    // Absorbing haze, no scatterers: no single and no multiple scattering, exactly.
    let atm = Atmosphere {
        rayleigh_scattering: [0.0; 3],
        mie_scattering: [0.0; 3],
        mie_absorption: [2e-5; 3],
        ..Atmosphere::default()
    };
    let Some(got) = gpu_bake(&atm, small_luts(Method::Physical)) else {
        return;
    };
    for kind in [
        LutKind::InscatterRayleigh,
        LutKind::InscatterMie,
        LutKind::InscatterMultiple,
    ] {
        assert!(
            got.get(kind).texels.iter().all(|t| *t == [0.0; 3]),
            "{}",
            kind.name()
        );
    }
    // The light is still absorbed: the zenith column βMa·HM(1 − e^(−50)) = 0.024. 16 steps
    // growing quadratically over 60 km sample e^(−h/1.2 km) 3.2 % short (the first spans
    // 234 m), which is 7.7e-4 of the transmittance: 1e-3 allowed.
    let t = f64::from(got.get(LutKind::ExtinctionView).texel(0, 0)[0]);
    approx::assert_relative_eq!(t, (-2e-5f64 * 1200.0).exp(), max_relative = 1e-3);
}

#[test]
fn hoffman_agrees_with_the_physical_reference_by_day_and_fails_at_twilight() {
    // The CPU models side by side (no GPU): the homogeneous layers against exponential
    // profiles with ozone and multiple scattering.
    let mut refs = references().lock().unwrap_or_else(|e| e.into_inner());
    let mut error = |elevation: f64| {
        let s = scene(elevation);
        let want = refs.get(&s, 48, 27);
        let params = scene_params(&s, LutSettings::default());
        let hoffman = Hoffman::new(&params.atmosphere);
        let got: Vec<_> = cameras(48, 27)
            .iter()
            .flat_map(|c| render_radiance(&params, c, 0.0, None, &hoffman))
            .collect();
        let all: Vec<_> = want.images.concat();
        compare(
            &got,
            &all,
            want.exposure,
            skydome_harness::bench::ERROR_FLOOR,
        )
    };
    let (noon, twilight) = (error(60.0), error(-4.0));
    eprintln!("Hoffman vs reference: sun 60° {noon:?}, sun −4° {twilight:?}");
    // Measured: a third by day (no multiple scattering, a homogeneous column), and everything
    // at twilight (the homogeneous model is black once the sun has set).
    assert!(noon.rel_rmse < 0.45, "{noon:?}");
    assert!(twilight.rel_rmse > 0.95, "{twilight:?}");
}

#[test]
fn gpu_physical_image_matches_the_reference() {
    let Some(ctx) = gpu() else {
        return;
    };
    let mut refs = references().lock().unwrap_or_else(|e| e.into_inner());
    // Measured on lavapipe: 49.4 dB by day, 40.1 dB at twilight.
    for (elevation, min_db) in [(20.0, 45.0), (-4.0, 38.0)] {
        let s = scene(elevation);
        let want = refs.get(&s, 96, 54);
        let mut renderer = measuring_renderer(ctx, &s, LutSettings::physical()).unwrap();
        let got: Vec<_> = cameras(96, 54)
            .iter()
            .flat_map(|c| render_frame(ctx, &mut renderer, c, 0.0).unwrap().radiance)
            .map(|p| [p[0], p[1], p[2]].map(f64::from))
            .collect();
        let db = psnr(&got, &want.images.concat(), want.exposure);
        eprintln!("physical tier, sun {elevation}°: PSNR {db:.1} dB against the f64 reference");
        // Bruneton's tests accept 40–47 dB against their double-precision reference. By day
        // ours is above that range; at twilight (sun 4° down) the 32 texels of the sun axis
        // below the horizon (0.56° apart) and 32 ray-march steps limit it to about 40 dB.
        assert!(db > min_db, "sun {elevation}°: {db:.1} dB");
    }
}

#[test]
fn auto_quality_meets_the_budget_and_the_next_cheaper_does_not() {
    let Some(ctx) = gpu() else {
        return;
    };
    let table = BenchTable::shipped().unwrap();
    assert!(
        !table.quick && !table.rows.is_empty(),
        "src/quality/bench.json is a full run"
    );
    let mut refs = references().lock().unwrap_or_else(|e| e.into_inner());
    for (elevation, budget) in [(20.0, 0.05), (-3.0, 0.1)] {
        let s = scene(elevation);
        let choice = table.choose(budget, elevation, 1.0).unwrap();
        assert!(choice.meets_budget, "{}", choice.explain(budget));
        let rows = table.by_cost();
        let at = rows
            .iter()
            .position(|r| r.label == choice.row.label)
            .unwrap();
        let reference = refs.get(&s, table.error_size.0, table.error_size.1);
        let error = |lut: LutSettings| {
            let mut renderer = measuring_renderer(ctx, &s, lut).unwrap();
            measure(ctx, &mut renderer, &s, lut, &reference)
                .unwrap()
                .rel_rmse
        };
        // Re-measured here, not read from the table.
        let chosen = error(choice.row.lut);
        eprintln!("{}: measured {chosen:.4}", choice.explain(budget));
        assert!(chosen <= budget, "{}: {chosen}", choice.row.label);
        if at > 0 {
            let cheaper = rows[at - 1];
            let e = error(cheaper.lut);
            eprintln!("next cheaper {}: measured {e:.4}", cheaper.label);
            assert!(e > budget, "{} meets {budget} too: {e}", cheaper.label);
        }
    }
}

#[test]
fn auto_quality_holds_its_choice_near_a_boundary() {
    // The sun swept up and down through the table's scene elevations: without hysteresis the
    // choice flips at every boundary crossing; with it, a choice holds while its error stays
    // within HOLD× the budget, and never beyond.
    let table = BenchTable::shipped().unwrap();
    let budget = 0.05;
    let sweep: Vec<f64> = (0..=120)
        .map(|i| -10.0 + 0.5 * f64::from(i))
        .chain((0..=120).rev().map(|i| -10.0 + 0.5 * f64::from(i)))
        .collect();
    let (mut plain, mut held) = (0, 0);
    let (mut last_plain, mut current) = (None, None::<LutSettings>);
    for &elevation in &sweep {
        let p = table.choose(budget, elevation, 1.0).unwrap().row.lut;
        plain += usize::from(last_plain.is_some_and(|l| l != p));
        last_plain = Some(p);
        let c = table
            .choose_holding(budget, elevation, 1.0, current.as_ref())
            .unwrap();
        if c.meets_budget || current.is_none() {
            let scenes = table.nearest_scenes(elevation, 1.0);
            let best = table.choose(budget, elevation, 1.0).unwrap();
            if best.meets_budget {
                assert!(
                    c.error <= budget * skydome::quality::HOLD,
                    "{elevation}°: held {} at {:.4}",
                    c.row.label,
                    BenchTable::error_in(&c.row, &scenes)
                );
            }
        }
        held += usize::from(current.is_some_and(|l| l != c.row.lut));
        current = Some(c.row.lut);
    }
    eprintln!("choice changes over the sweep: {plain} without hysteresis, {held} with");
    assert!(held <= plain, "{held} > {plain}");
    assert!(plain > 0, "the sweep crosses a boundary");
}
