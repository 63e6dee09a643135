//! The path the dome draws: the sky slice (`frame/sky_slice.wgsl`) and its per-pixel reading
//! (`slice_sky` in `shading.wgsl`), on both tiers, against their f64 mirror
//! (`skydome::passes::SkySlice`) and against the tier's model; and `sky_sample`, the same sky for
//! any sun, against the drawn path.

mod common;

use common::{f32x3, gpu, rel_err, Rng};
use skydome::atmosphere::Atmosphere;
use skydome::gpu::blocking::read_texture_rgba;
use skydome::lut::for_method;
use skydome::lut::mapping::LutAxes;
use skydome::lut::{LutData, LutSettings, Method};
use skydome::model::geometry::{direction, viewer_horizon};
use skydome::model::Rgb;
use skydome::passes::{LutBaker, ProbeOutput, Prober, SkySlice, SkySlicePass};

fn settings(method: Method) -> LutSettings {
    match method {
        Method::Physical => LutSettings::physical(),
        _ => LutSettings::default(),
    }
}

/// A direction rounded to f32, as the GPU receives it (so the mirror sees the same one).
fn rounded(v: [f64; 3]) -> [f64; 3] {
    f32x3(v).map(f64::from)
}

/// Sun zeniths by day, at the horizon (±0.3°) and in twilight (the physical tier's tail), each
/// at an arbitrary azimuth.
fn suns(atm: &Atmosphere, rng: &mut Rng) -> Vec<[f64; 3]> {
    let zenith_h = viewer_horizon(atm).acos().to_degrees();
    let mut zeniths = vec![0.0, 20.0, 45.0, 60.0, 75.0, 85.0, 89.0, 93.0, 96.0, 100.0];
    zeniths.extend([-0.3, -0.1, 0.1, 0.3].map(|d| zenith_h + d));
    zeniths
        .into_iter()
        .map(|z: f64| {
            rounded(direction(
                z.to_radians(),
                rng.range(0.0, 360.0).to_radians(),
            ))
        })
        .collect()
}

/// Views over the whole sphere, a quarter of them within 0.5° of the horizon; none within 1e-5
/// of it (the model's discontinuity, on neither side in f32).
fn views(atm: &Atmosphere, n: usize, rng: &mut Rng) -> Vec<[f64; 3]> {
    let mu_h = viewer_horizon(atm);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let zenith = if out.len() % 4 == 0 {
            mu_h.acos() + rng.range(-0.5, 0.5).to_radians()
        } else {
            rng.range(-1.0, 1.0).acos()
        };
        let v = rounded(direction(zenith, rng.range(0.0, std::f64::consts::TAU)));
        if (v[1] - mu_h).abs() > 1e-5 {
            out.push(v);
        }
    }
    out
}

fn baked(atm: &Atmosphere, settings: LutSettings) -> Option<(LutBaker, LutData)> {
    let mut baker = LutBaker::new(gpu()?, settings).unwrap();
    baker.update(atm).unwrap();
    let luts = baker.read_back().unwrap();
    Some((baker, luts))
}

/// One prober for the test binary: its pipelines compile once.
fn prober() -> &'static Prober {
    static PROBER: std::sync::OnceLock<Prober> = std::sync::OnceLock::new();
    PROBER.get_or_init(|| Prober::new(gpu().unwrap()).unwrap())
}

fn probe_drawn(
    baker: &LutBaker,
    sun: [f64; 3],
    moon: Option<([f64; 3], f64)>,
    views: &[[f64; 3]],
) -> Vec<ProbeOutput> {
    let input: Vec<_> = views.iter().map(|v| f32x3(*v)).collect();
    prober().probe_drawn(baker, sun, moon, &input).unwrap()
}

fn rgb(v: [f32; 4]) -> Rgb {
    [v[0], v[1], v[2]].map(f64::from)
}

/// Mean and max relative error, and the max within 0.5° of the horizon.
#[derive(Default)]
struct Stats {
    sum: f64,
    count: usize,
    max: f64,
    max_horizon: f64,
    worst: String,
}

impl Stats {
    fn add(&mut self, got: Rgb, want: Rgb, floor: f64, horizon: bool, at: &dyn Fn() -> String) {
        for c in 0..3 {
            assert!(got[c].is_finite() && got[c] >= 0.0, "{got:?}");
            let e = rel_err(got[c], want[c], floor);
            self.sum += e;
            self.count += 1;
            if e > self.max {
                self.worst = format!("{} channel {c}: {got:?} vs {want:?}", at());
            }
            self.max = self.max.max(e);
            if horizon {
                self.max_horizon = self.max_horizon.max(e);
            }
        }
    }

    fn mean(&self) -> f64 {
        self.sum / self.count as f64
    }
}

#[test]
fn the_slice_pass_matches_its_mirror() {
    // The mirror resolves the GPU's own LUTs (read back), so this measures the pass alone: f32
    // log and exp of texels whose |ln| reaches 85 (ulp 8e-6) and the f32 sun coordinate (a
    // 1e-7 shift of a log-space weight): 2e-5 relative, the LUT texels' f32 budget. A light in
    // the twilight tail (physical) has its coordinate from f32 trigonometry, which software
    // GPUs approximate to ~2e-6 rad (2e-4 of a tail texel), and its single scattering falls
    // by up to e^5 per tail texel into the Earth's shadow: 3e-3 there. Floor 1e-9 W/m²/sr/nm
    // (1e-8 of the noon sky). The ln row is compared as absolute error of the logarithm.
    let atm = Atmosphere::default();
    for method in [Method::Hoffman, Method::Physical] {
        let settings = settings(method);
        let Some((baker, luts)) = baked(&atm, settings) else {
            return;
        };
        let ctx = gpu().unwrap();
        let pass = SkySlicePass::new(ctx, &baker).unwrap();
        let axes = LutAxes::new(&atm, &settings);
        let mut rng = Rng::new(7);
        let suns = suns(&atm, &mut rng);
        let (mut day, mut tail): (f64, f64) = (0.0, 0.0);
        for pair in suns.windows(2) {
            let (sun, moon) = (pair[0], pair[1]);
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            pass.record(ctx, &mut encoder, sun, moon, settings.view_size);
            ctx.queue.submit([encoder.finish()]);
            let format = skydome::format::StorageFormat::Rgba32Float;
            let got = read_texture_rgba(ctx, pass.texture(), format).unwrap();
            let want = SkySlice::bake(&atm, &settings, &luts, sun, moon);
            let light_rows = (6 * settings.azimuths()) as usize;
            let width = settings.view_size as usize;
            assert_eq!(got.len(), want.texels().len());
            for (i, (g, w)) in got.iter().zip(want.texels()).enumerate() {
                let (x, row) = (i % width, i / width);
                // The light a texel belongs to: rows by light, then the transmittances by texel.
                let light = match row {
                    r if r < light_rows => [sun, moon][r / (light_rows / 2)],
                    r if r == light_rows && x < 2 => [sun, moon][x],
                    _ => sun,
                };
                let in_tail = method == Method::Physical && light[1] < axes.mu_sun_min;
                let budget = if in_tail { 3e-3 } else { 2e-5 };
                for c in 0..4 {
                    let (g, w) = (f64::from(g[c]), w[c]);
                    let e = if row == light_rows + 1 {
                        (g - w).abs() / w.abs().max(1.0)
                    } else {
                        rel_err(g, w, 1e-9)
                    };
                    assert!(
                        e < budget,
                        "{}: texel ({x}, {row}) channel {c}: GPU {g} vs mirror {w} (sun {sun:?} moon {moon:?})",
                        method.name(),
                    );
                    if in_tail {
                        tail = tail.max(e);
                    } else {
                        day = day.max(e);
                    }
                }
            }
        }
        eprintln!(
            "{}: slice texels vs mirror, max error {day:.2e} (lights in the tail {tail:.2e})",
            method.name()
        );
    }
}

#[test]
fn the_drawn_sky_matches_its_mirror() {
    // slice_sky on the GPU against SkySlice::sample on the slice the mirror resolves from the
    // same LUTs, the moon included (its irradiance ratio raised to 0.5 so its rows count).
    // Budget: the per-pixel lookups' f32 weights (view coordinate from an f32 path length, 1e-6
    // of a texel; azimuth by atan2) on top of the slice's texels: 5e-5 where the lights are up
    // (measured 2.3e-6); with a light in the physical tail the slice's 3e-3 there, of which
    // the sky shows a part (measured 1.7e-4): 1e-3. Floor 1e-9 W/m²/sr/nm. The haze has two
    // phase lobes, a sharp forward one and a backward one: the per-pixel phase of both tiers
    // and the physical tier's band passes take the mixture (the default's one lobe is the
    // share-0 case of the same code, which the other tests here hold).
    let atm = Atmosphere {
        mie_g: 0.9,
        mie_g2: -0.3,
        mie_g2_share: 0.2,
        ..Atmosphere::default()
    };
    let mut rng = Rng::new(11);
    for (method, budget) in [(Method::Hoffman, 5e-5), (Method::Physical, 1e-3)] {
        let settings = settings(method);
        let Some((baker, luts)) = baked(&atm, settings) else {
            return;
        };
        let suns = suns(&atm, &mut rng);
        let mut stats = Stats::default();
        for pair in suns.windows(2) {
            let (sun, moon_dir) = (pair[0], pair[1]);
            let moon = Some((moon_dir, 0.5));
            let views = views(&atm, 120, &mut rng);
            let got = probe_drawn(&baker, sun, moon, &views);
            let mirror = SkySlice::bake(&atm, &settings, &luts, sun, moon_dir);
            for (view, g) in views.iter().zip(&got) {
                let w = mirror.slice_sky(*view, sun, moon);
                let at = || format!("view {view:?} sun {sun:?} moon {moon:?}");
                stats.add(rgb(g.extinction), w.extinction, 1e-9, false, &at);
                stats.add(rgb(g.inscatter), w.inscatter, 1e-9, false, &at);
                stats.add(
                    rgb(g.sun_transmittance),
                    w.sun_transmittance,
                    1e-9,
                    false,
                    &at,
                );
            }
        }
        eprintln!(
            "{}: drawn sky vs its mirror, mean {:.2e} max {:.2e}",
            method.name(),
            stats.mean(),
            stats.max
        );
        assert!(stats.max < budget, "{}: {}", method.name(), stats.worst);
    }
}

/// What a pixel gets against the tier's f64 model for the same directions (fEx and Lin, the
/// horizon included), per sun: `budgets` (max, mean) by day (sun up to 90°) and in twilight.
/// Floor 1e-6 W/m²/sr/nm, 1e-5 of the noon zenith sky (tests/gpu_lut.rs).
fn drawn_sky_against_the_model(atm: &Atmosphere, method: Method, budgets: [(f64, f64); 2]) {
    let mu_h = viewer_horizon(atm);
    let mut rng = Rng::new(13);
    let settings = settings(method);
    let Some((baker, _)) = baked(atm, settings) else {
        return;
    };
    let model = for_method(atm, &settings);
    let mut all = Stats::default();
    for sun in suns(atm, &mut rng) {
        let mut stats = Stats::default();
        let views = views(atm, 200, &mut rng);
        let got = probe_drawn(&baker, sun, None, &views);
        for (view, g) in views.iter().zip(&got) {
            let w = model.sample(*view, sun);
            let at = || format!("view {view:?} sun {sun:?}");
            let horizon = (view[1] - mu_h).abs() < 0.5f64.to_radians().sin();
            for s in [&mut stats, &mut all] {
                s.add(rgb(g.extinction), w.extinction, 1e-6, horizon, &at);
                s.add(rgb(g.inscatter), w.inscatter, 1e-6, horizon, &at);
            }
        }
        let zenith = sun[1].acos().to_degrees();
        eprintln!(
            "{} | sun {zenith:6.2}° | mean {:.2e} | max {:.2e} | horizon max {:.2e}",
            method.name(),
            stats.mean(),
            stats.max,
            stats.max_horizon,
        );
        let (max, mean) = budgets[usize::from(zenith > 90.0)];
        let name = method.name();
        assert!(stats.max < max, "{name}, sun {zenith}°: {}", stats.worst);
        assert!(
            stats.mean() < mean,
            "{name}, sun {zenith}°: mean {}",
            stats.mean()
        );
    }
    eprintln!(
        "{}: drawn sky vs the model, mean {:.2e} max {:.2e}, max within 0.5° of the horizon {:.2e}",
        method.name(),
        all.mean(),
        all.max,
        all.max_horizon
    );
}

#[test]
fn the_drawn_sky_matches_the_model() {
    // The Hoffman tier has its sampled-sky test's budget (tests/gpu_lut.rs: max 1 %, mean 1e-3;
    // measured 0.24 % at 60° elevation, 1e-4 mean). The physical tier interpolates a marched,
    // azimuth-dependent light on 128×64+32 texels × 16 azimuths: measured by day 1–2.3 % max
    // (views 35–40° up, every sun) and 0.05–0.15 % mean, held at 3 % and 0.25 %; in twilight the
    // Earth's shadow is an edge at the antisolar horizon that the tail's 0.56° texels blur:
    // measured 5–29 % max within 0.5° of the horizon, 0.5 % mean, held at 35 % and 0.8 %.
    let atm = Atmosphere::default();
    drawn_sky_against_the_model(&atm, Method::Hoffman, [(0.01, 1e-3), (0.01, 1e-3)]);
    drawn_sky_against_the_model(&atm, Method::Physical, [(0.03, 2.5e-3), (0.35, 8e-3)]);
}

#[test]
fn the_drawn_sky_matches_the_model_in_haze() {
    // The hazy preset's air (turbidity 5, g 0.76) on the physical tier: its band passes carry
    // the haze's phase, which changes as fast as the angle to the sun; drawn on a view axis
    // uniform in path length, they were 6–16 % off the model high in the sun's vertical. On
    // the root axis, measured by day 0.03–0.3 % mean and 0.7–6.1 % max (the largest within 0.5°
    // of the horizon, where the haze's optical depth climbs fastest between texels), in
    // twilight 0.05–0.18 % mean and up to 6.7 % max; held at 8 % / 0.4 % by day and 10 % /
    // 0.4 % in twilight.
    let atm = skydome::preset::Preset::builtin("hazy").unwrap().atmosphere;
    drawn_sky_against_the_model(&atm, Method::Physical, [(0.08, 4e-3), (0.1, 4e-3)]);
}

#[test]
fn sky_sample_is_the_drawn_sky() {
    // sky_sample reads the LUTs where slice_sky reads the slice, through the same functions;
    // the slice stores f32 exactly, so only the compiler's reassociation may differ: 1e-6.
    let atm = Atmosphere::default();
    let mut rng = Rng::new(17);
    for method in [Method::Hoffman, Method::Physical] {
        let Some((baker, _)) = baked(&atm, settings(method)) else {
            return;
        };
        let prober = prober();
        let mut worst: f64 = 0.0;
        for sun in suns(&atm, &mut rng) {
            let views = views(&atm, 100, &mut rng);
            let drawn = probe_drawn(&baker, sun, None, &views);
            let pairs: Vec<_> = views.iter().map(|v| (f32x3(*v), f32x3(sun))).collect();
            let sampled = prober.probe(&baker, &pairs).unwrap();
            for (d, s) in drawn.iter().zip(&sampled) {
                for (a, b) in [
                    (d.extinction, s.extinction),
                    (d.inscatter, s.inscatter),
                    (d.radiance, s.radiance),
                    (d.sun_transmittance, s.sun_transmittance),
                ] {
                    for c in 0..3 {
                        let e = rel_err(f64::from(a[c]), f64::from(b[c]), 1e-30);
                        assert!(e < 1e-6, "{}: {a:?} vs {b:?}", method.name());
                        worst = worst.max(e);
                    }
                }
            }
        }
        eprintln!("{}: sky_sample vs drawn, max {worst:.2e}", method.name());
    }
}

#[test]
fn a_sun_below_the_twilight_rows_leaves_the_night_to_its_own_glow() {
    // The physical tier's sun axis ends 18° below the horizon (astronomical twilight), where
    // the sky still holds 3 % of the airglow at the zenith and twice it low towards the sun. A
    // deeper sun carries on the last rows' fall in log space (sample_column). Clamped to the
    // last row, that light stayed all night: 1.0-1.6× the glow from 2° past the end to the
    // nadir. Against the model, in units of the night's own glow in each view (what a moonless
    // night is seen at): measured 1.5 % at the end, 2-6 % within 5° past it (low towards the
    // sun, where the fall steepens as the Earth's shadow rises, faster than the last texel's
    // slope), 4e-8 from 130° on; held at 8 %.
    let atm = Atmosphere::default();
    let settings = settings(Method::Physical);
    let Some((baker, _)) = baked(&atm, settings) else {
        return;
    };
    let model = for_method(&atm, &settings);
    let axes = LutAxes::new(&atm, &settings);
    let end = axes
        .mu_from_sun_coord(f64::from(settings.sun_rows() - 1))
        .acos()
        .to_degrees();
    let glow_zenith = skydome::frame::night_glow::zenith_radiance(21.9);
    let ratio = skydome::frame::night_glow::layer_ratio(atm.planet_radius);
    let mut rng = Rng::new(29);
    for zenith in [
        end,
        end + 0.3,
        end + 1.0,
        end + 2.0,
        end + 3.0,
        end + 5.0,
        130.0,
        180.0,
    ] {
        let mut worst: (f64, String) = (0.0, String::new());
        let sun = rounded(direction(zenith.to_radians(), 0.7));
        // The sky above the horizon, a quarter of it within 0.5° of it.
        let views: Vec<[f64; 3]> = views(&atm, 200, &mut rng)
            .into_iter()
            .filter(|v| v[1] > 0.0)
            .collect();
        let got = probe_drawn(&baker, sun, None, &views);
        for (view, g) in views.iter().zip(&got) {
            let want = model.sample(*view, sun).inscatter;
            let glow = skydome::frame::night_glow::glow(glow_zenith, ratio, *view);
            for c in 0..3 {
                let e = (f64::from(g.inscatter[c]) - want[c]).abs() / glow[c];
                if e > worst.0 {
                    worst = (
                        e,
                        format!(
                            "sun {zenith:.2}°, view {view:?}, channel {c}: {} vs {}",
                            g.inscatter[c], want[c]
                        ),
                    );
                }
            }
        }
        eprintln!(
            "sun {zenith:.2}°: worst {:.2e} of the glow ({})",
            worst.0, worst.1
        );
        assert!(worst.0 < 0.08, "{}", worst.1);
    }
}
