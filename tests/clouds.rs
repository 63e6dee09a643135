//! The cloud bake on the GPU against its CPU mirror, and the properties the paper's noise must
//! have: range, tiling, continuity, persistence, the octave cap, bad settings.

mod common;

use common::{gpu, Rng};
use skydome::clouds::{
    bake_reference, octave_cap, shade_reference, CloudImage, CloudNoise, Clouds,
};
use skydome::format::{HalfRounding, StorageFormat};
use skydome::noise::{fbm, noise, Interpolation};
use skydome::passes::probe::half_rounding::half_rounding;
use skydome::passes::CloudBaker;

fn settings(size: u32, interpolation: Interpolation) -> CloudNoise {
    CloudNoise {
        size,
        format: StorageFormat::Rgba32Float,
        interpolation,
        ..CloudNoise::default()
    }
}

fn gpu_bake(noise: &CloudNoise) -> Option<CloudImage> {
    let ctx = gpu()?;
    let mut baker = CloudBaker::new(ctx, *noise).unwrap();
    baker.update(noise).unwrap();
    Some(baker.read_back().unwrap())
}

fn max_abs_diff(a: &CloudImage, b: &CloudImage, layers: usize) -> f32 {
    a.texels
        .iter()
        .zip(&b.texels)
        .flat_map(|(x, y)| (0..layers).map(move |k| (x[k] - y[k]).abs()))
        .fold(0.0, f32::max)
}

#[test]
fn gpu_texture_equals_the_cpu_mirror_in_every_mode() {
    for mode in Interpolation::ALL {
        let noise = settings(128, mode);
        let Some(got) = gpu_bake(&noise) else { return };
        let want = bake_reference(&noise, HalfRounding::default());
        let d = max_abs_diff(&got, &want, 4);
        eprintln!("{mode:?}: max |GPU − CPU| = {d:.2e} (texels in [0, 1])");
        // Same f32 operations in the same order; what may differ is the GPU's fused multiply-adds
        // (an ulp per operation, ~40 operations per octave) and cos in the cosine mode (a few
        // ulps). 2e-6 of the unit range is that, with room for 7 octaves.
        assert!(d < 2e-6, "{mode:?}: {d:.3e}");
    }
}

#[test]
fn f16_texture_is_the_mirror_within_half_precision() {
    let noise = CloudNoise {
        size: 128,
        ..CloudNoise::default()
    };
    assert_eq!(noise.format, StorageFormat::Rgba16Float);
    let Some(got) = gpu_bake(&noise) else { return };
    let rounding = half_rounding(gpu().unwrap()).unwrap();
    let want = bake_reference(&noise, rounding);
    let d = max_abs_diff(&got, &want, 4);
    let differ = got
        .texels
        .iter()
        .zip(&want.texels)
        .filter(|(a, b)| a != b)
        .count();
    eprintln!(
        "rgba16float, f16 stores {rounding:?}: max |GPU − CPU| = {d:.2e}, {differ} of {} texels differ",
        got.texels.len()
    );
    // Rounded as the device rounds, a texel differs only where the GPU's f32 value (within
    // 2e-6 of the mirror's, above) and the mirror's straddle an f16 boundary: one step (2^-11
    // = 4.9e-4 just below 1) at most, and rarely: the chance is 2e-6 over the step, 0.4 %.
    assert!(d <= 4.9e-4, "{d:.3e}");
    assert!(differ * 100 < got.texels.len(), "{differ} texels differ");
}

#[test]
fn seeds_are_deterministic_and_distinct() {
    let a = settings(64, Interpolation::Gradient);
    let Some(first) = gpu_bake(&a) else { return };
    assert_eq!(
        first,
        gpu_bake(&a).unwrap(),
        "same seed, same texture, bit for bit"
    );
    let b = CloudNoise { seed: 2, ..a };
    let other = gpu_bake(&b).unwrap();
    let mean: f32 = first
        .texels
        .iter()
        .zip(&other.texels)
        .map(|(x, y)| (x[0] - y[0]).abs())
        .sum::<f32>()
        / first.texels.len() as f32;
    // Independent fBm fields with σ ≈ 0.1 differ by ~0.1 on average; 0.02 is far from equal.
    assert!(
        mean > 0.02,
        "seeds 1 and 2 give nearly the same texture: {mean}"
    );
}

#[test]
fn output_stays_in_the_documented_range() {
    let mut rng = Rng::new(7);
    for mode in Interpolation::ALL {
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for _ in 0..50_000 {
            let (x, y) = (rng.range(0.0, 8.0) as f32, rng.range(0.0, 8.0) as f32);
            let n = noise(x, y, 8, 3, mode);
            lo = lo.min(n);
            hi = hi.max(n);
        }
        eprintln!("{mode:?}: noise in [{lo:.3}, {hi:.3}]");
        assert!(lo >= -1.0 && hi <= 1.0, "{mode:?}: [{lo}, {hi}]");
        // …and it uses the range: not squeezed into a corner of it.
        assert!(hi - lo > 1.0, "{mode:?}: [{lo}, {hi}]");
    }
    let Some(img) = gpu_bake(&settings(128, Interpolation::Cubic)) else {
        return;
    };
    assert!(img.texels.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
}

#[test]
fn textures_tile_in_u_and_v() {
    let noise = settings(128, Interpolation::Gradient);
    let Some(img) = gpu_bake(&noise) else { return };
    let n = i64::from(img.size);
    for k in 0..4 {
        for axis in 0..2 {
            // Mean |difference| between neighbouring columns (axis 0) or rows (axis 1), for each
            // pair; the pair across the wrap seam is (n−1, 0).
            let pair = |a: i64| -> f64 {
                (0..n)
                    .map(|t| {
                        let (p, q) = if axis == 0 {
                            ((a, t), (a + 1, t))
                        } else {
                            ((t, a), (t, a + 1))
                        };
                        f64::from((img.texel(p.0, p.1)[k] - img.texel(q.0, q.1)[k]).abs())
                    })
                    .sum::<f64>()
                    / n as f64
            };
            let interior: Vec<f64> = (0..n - 1).map(pair).collect();
            let mean = interior.iter().sum::<f64>() / interior.len() as f64;
            let sd = (interior.iter().map(|v| (v - mean).powi(2)).sum::<f64>()
                / interior.len() as f64)
                .sqrt();
            let seam = pair(n - 1);
            // A seam would be a pair far outside the interior pairs' spread; 4σ.
            assert!(
                (seam - mean).abs() < 4.0 * sd,
                "layer {k} axis {axis}: seam {seam:.4} vs {mean:.4} ± {sd:.4}"
            );
        }
    }
}

#[test]
fn interpolations_are_as_continuous_as_their_order() {
    // Across many lattice-cell edges: the value never jumps, and the slope jumps only for linear
    // interpolation (C0); cosine, Catmull–Rom cubic and quintic gradient noise are C1.
    let eps = 1e-3f32;
    let mut rng = Rng::new(11);
    for mode in Interpolation::ALL {
        let (mut value_jump, mut slope_jump) = (0.0f32, 0.0f32);
        for _ in 0..500 {
            let edge = (rng.range(1.0, 7.0) as f32).floor();
            let y = rng.range(0.0, 8.0) as f32;
            let f = |x: f32| noise(x, y, 8, 5, mode);
            value_jump = value_jump.max((f(edge + eps) - f(edge - eps)).abs());
            let right = (f(edge + 2.0 * eps) - f(edge + eps)) / eps;
            let left = (f(edge - eps) - f(edge - 2.0 * eps)) / eps;
            slope_jump = slope_jump.max((right - left).abs());
        }
        eprintln!("{mode:?}: max value step {value_jump:.2e}, max slope step {slope_jump:.2e}");
        // A continuous function with slope ≤ ~4 per cell moves ≤ 8e-3 over 2ε.
        assert!(value_jump < 1e-2, "{mode:?}");
        if mode == Interpolation::Linear {
            assert!(slope_jump > 0.3, "linear should show creases");
        } else {
            // C1: the one-sided slopes, 1.5ε from the edge, differ by ~3ε·|f''| (|f''| ≲ 20).
            assert!(slope_jump < 0.1, "{mode:?}: slope jumps by {slope_jump}");
        }
    }
}

#[test]
fn energy_per_octave_falls_by_persistence_squared() {
    // Bake with 1..=5 octaves; the difference of consecutive bakes (undone normalisation) is
    // octave k alone, amplitude p^k: its variance ratio between octaves must be p².
    for p in [0.5f32, 0.7] {
        let base = CloudNoise {
            size: 512,
            layers: 1,
            base_cells: 16,
            persistence: p,
            format: StorageFormat::Rgba32Float,
            ..CloudNoise::default()
        };
        let mut sums = Vec::new();
        for octaves in 1..=5u32 {
            let Some(img) = gpu_bake(&CloudNoise { octaves, ..base }) else {
                return;
            };
            let norm: f64 = (0..octaves).map(|k| f64::from(p).powi(k as i32)).sum();
            sums.push(
                img.texels
                    .iter()
                    .map(|t| (2.0 * f64::from(t[0]) - 1.0) * norm)
                    .collect::<Vec<_>>(),
            );
        }
        let variance = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64
        };
        let octave = |k: usize| -> Vec<f64> {
            if k == 0 {
                sums[0].clone()
            } else {
                sums[k]
                    .iter()
                    .zip(&sums[k - 1])
                    .map(|(a, b)| a - b)
                    .collect()
            }
        };
        let energies: Vec<f64> = (0..5).map(|k| variance(&octave(k))).collect();
        // Geometric mean of the four ratios: octave 0 has 16² lattice points, so one variance
        // is good to ~9 %; the finer octaves to a few percent; 10 % on the mean ratio.
        let ratio = (energies[4] / energies[0]).powf(0.25);
        eprintln!(
            "persistence {p}: energy per octave {energies:?}, ratio {ratio:.4} (p² = {:.4})",
            p * p
        );
        assert!(
            (ratio / f64::from(p * p) - 1.0).abs() < 0.1,
            "p = {p}: ratio {ratio}"
        );
    }
}

#[test]
fn octaves_beyond_the_resolution_are_capped_and_reported() {
    // 64 texels, 4 cells: octaves of 4, 8, 16, 32 cells fit (32 cells = 2 texels each).
    assert_eq!(octave_cap(64, 4), 4);
    assert_eq!(octave_cap(64, 8), 3);
    assert_eq!(octave_cap(512, 4), 7);
    let asked = CloudNoise {
        size: 64,
        octaves: 12,
        format: StorageFormat::Rgba32Float,
        ..CloudNoise::default()
    };
    let layers = asked.layers();
    assert_eq!(
        layers.iter().map(|l| l.octaves).collect::<Vec<_>>(),
        vec![4, 3, 2, 2]
    );
    // The capped bake is the bake of the octaves that fit.
    let Some(capped) = gpu_bake(&asked) else {
        return;
    };
    let exact = gpu_bake(&CloudNoise {
        octaves: 4,
        ..asked
    })
    .unwrap();
    assert_eq!(
        capped.texels.iter().map(|t| t[0]).collect::<Vec<_>>(),
        exact.texels.iter().map(|t| t[0]).collect::<Vec<_>>()
    );
}

#[test]
fn bad_settings_are_rejected_by_name() {
    let check = |noise: CloudNoise, parts: &[&str]| {
        let msg = noise.validate(8192).unwrap_err().to_string();
        for p in parts {
            assert!(msg.contains(p), "`{msg}` lacks `{p}`");
        }
    };
    let d = CloudNoise::default();
    check(
        CloudNoise { size: 0, ..d },
        &["clouds.noise.size", "0", "8 <= n <= 8192"],
    );
    check(
        CloudNoise {
            persistence: f32::NAN,
            ..d
        },
        &["clouds.noise.persistence", "NaN"],
    );
    check(CloudNoise { octaves: 0, ..d }, &["clouds.noise.octaves"]);
    check(
        CloudNoise { layers: 5, ..d },
        &["clouds.noise.layers", "1 <= n <= 4"],
    );
    check(
        CloudNoise {
            base_cells: 100,
            ..d
        },
        &["clouds.noise.base_cells"],
    );
    let msg = skydome::preset::Preset::from_toml(
        "[clouds.noise]\ninterpolation = \"spline\"\n",
        "p.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("spline") && msg.contains("gradient") && msg.contains("cubic"),
        "{msg}"
    );
    let msg = skydome::preset::Preset::from_toml("[clouds]\ncover = 1.5\n", "p.toml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("clouds.cover") && msg.contains("1.5"), "{msg}");
    // Beyond the device: the GPU says so, with the limit.
    let Some(ctx) = gpu() else { return };
    let huge = CloudNoise {
        size: ctx.max_texture_dimension() + 1,
        ..d
    };
    let msg = CloudBaker::new(ctx, huge)
        .err()
        .expect("accepted a texture beyond the device")
        .to_string();
    assert!(
        msg.contains("clouds.noise.size") && msg.contains(&ctx.max_texture_dimension().to_string()),
        "{msg}"
    );
}

#[test]
fn rebakes_only_when_the_noise_changes() {
    let Some(ctx) = gpu() else { return };
    let noise = settings(64, Interpolation::Gradient);
    let mut baker = CloudBaker::new(ctx, noise).unwrap();
    assert!(baker.update(&noise).unwrap());
    assert!(!baker.update(&noise).unwrap());
    assert_eq!(baker.generation(), 1);
    assert!(baker.update(&CloudNoise { seed: 9, ..noise }).unwrap());
    assert!(
        baker.update(&CloudNoise { size: 32, ..noise }).unwrap(),
        "a new size reallocates"
    );
    assert_eq!(baker.read_back().unwrap().size, 32);
    assert_eq!(baker.generation(), 3);
}

#[test]
fn shaded_clouds_match_the_cpu_mirror() {
    let clouds = Clouds {
        noise: settings(64, Interpolation::Gradient),
        ..skydome::preset::Preset::builtin("overcast").unwrap().clouds
    };
    let Some(ctx) = gpu() else { return };
    let mut baker = CloudBaker::new(ctx, clouds.noise).unwrap();
    baker.update(&clouds.noise).unwrap();
    let layers = baker.read_back().unwrap();
    for time in [0.0, 37.5, 86_400.0] {
        let got = baker.shade(&clouds, time).unwrap();
        let want = shade_reference(&layers, &clouds, time);
        let d = max_abs_diff(&got, &want, 3);
        // Bilinear mixing rounds an ulp per step (WGSL mix vs a + (b−a)t), ~2e-7 on the mixed
        // noise after the weights (Σw = 1.75); the opacity 1 − exp(−thickness·coverage) has a
        // slope of up to thickness·sharpness = 12·4 on it: 1e-5.
        assert!(d < 1e-5, "time {time}: {d:.3e}");
        // The wind moves the clouds: a different time gives a different picture.
        if time > 0.0 {
            assert_ne!(got, baker.shade(&clouds, 0.0).unwrap());
        }
    }
}

#[test]
fn fbm_is_normalised() {
    let mut rng = Rng::new(3);
    for _ in 0..10_000 {
        let (u, v) = (rng.next_f64() as f32, rng.next_f64() as f32);
        let f = fbm(u, v, 4, 6, 0.9, 1, Interpolation::Gradient);
        assert!((-1.0..=1.0).contains(&f));
    }
}
