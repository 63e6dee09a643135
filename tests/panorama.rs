//! The precomputed composition: the panorama (the air for every direction, baked when the scene
//! changes) and the cloud mix (the layers mixed once per frame), each against its CPU mirror, and
//! the image they give against the per-pixel composition they replace.

mod common;

use common::gpu;
use skydome::clouds::{cloud_edge, cloud_noise_at, layer_offsets, mix_weights};
use skydome::format::StorageFormat;
use skydome::frame::panorama::{panorama_direction, panorama_texel};
use skydome::frame::shading::{air, CLOUD_G};
use skydome::frame::uniforms::{FrameParams, Output, SceneLight, ShaderFeatures, SkyLight};
use skydome::gpu::blocking::{read_buffer_copy, read_texture_bytes, read_texture_rgba};
use skydome::lut::{LutSettings, Method};
use skydome::metrics::psnr;
use skydome::model::geometry::{horizon_mu, viewer_horizon};
use skydome::model::phase::phase_henyey_greenstein;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::render::{Camera, SkyRenderer, SkyTarget, SkyView};
use skydome::scene::SkyParams;
use skydome_harness::bench::radiance_format;
use skydome_harness::headless::{render_frame, update};

/// A preset drawn with its own `render.lut` (the tests name each method they check; the sunset's
/// quality budget would otherwise choose for them).
fn params(name: &str) -> SkyParams {
    let mut p = SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap();
    p.render.quality = skydome::quality::Quality::Fixed;
    p
}

/// The per-pixel composition the precomputed one replaces: the air from the LUT slice and the
/// cloud layers mixed at every pixel.
fn per_pixel(p: &SkyParams) -> SkyParams {
    let mut q = p.clone();
    q.render.lut.panorama = 0;
    q.render.premix_clouds = false;
    q
}

fn radiance(ctx: &skydome::gpu::GpuContext, p: &SkyParams, camera: &Camera) -> (Vec<Rgb>, f64) {
    // Rgba32Float, or Rgba16Float where the backend cannot render to it (GL): f16 keeps 2^-11
    // of a value, far under the bar below.
    let target = SkyTarget::color(radiance_format(ctx));
    let mut sky = SkyRenderer::new(ctx, target, p).unwrap();
    let frame = render_frame(ctx, &mut sky, camera, 12.5).unwrap();
    let light: SkyLight =
        bytemuck::pod_read_unaligned(&read_buffer_copy(ctx, sky.meter_buffer()).unwrap());
    let image = frame
        .radiance
        .iter()
        .map(|t| [t[0], t[1], t[2]].map(f64::from))
        .collect();
    (image, f64::from(light.exposure))
}

#[test]
fn the_precomputed_composition_matches_the_per_pixel_one() {
    let Some(ctx) = gpu() else { return };
    let scenes: &[(&str, f32, f32, Method)] = &[
        ("clear", 180.0, 20.0, Method::Hoffman),
        ("light-clouds", 200.0, 35.0, Method::Hoffman),
        ("sunset", 265.0, 8.0, Method::Hoffman),
        ("night", 180.0, 30.0, Method::Hoffman),
        ("overcast", 180.0, 20.0, Method::Hoffman),
        ("hazy", 150.0, 10.0, Method::Hoffman),
        ("clear", 200.0, 40.0, Method::Physical),
        ("sunset", 265.0, 8.0, Method::Physical),
    ];
    for &(name, azimuth, elevation, method) in scenes {
        let mut p = params(name);
        if method == Method::Physical {
            p.render.lut = LutSettings {
                panorama: p.render.lut.panorama,
                ..LutSettings::physical()
            };
        }
        let camera = Camera {
            azimuth,
            elevation,
            fov_y: 70.0,
            width: 240,
            height: 135,
        };
        let (got, exposure) = radiance(ctx, &p, &camera);
        let (want, _) = radiance(ctx, &per_pixel(&p), &camera);
        let db = psnr(&got, &want, exposure);
        eprintln!(
            "{name} ({}): precomputed vs per pixel {db:.1} dB",
            method.name()
        );
        // Radiance rendered both ways, compared as displayed (the scene's exposure, tone map,
        // sRGB). What separates them: the panorama's bilinear interpolation between texels
        // 1.4° apart (the Mie peak's curvature, ~0.4 % at its top), its f16 storage (2^-11),
        // and the cloud mix resampled once more at the texels (its top octave, 2 texels a
        // period, is where a second bilinear pass loses most). The frame-rate issue's bar is
        // 45 dB, an RMS error of 0.56 % of the display range.
        assert!(db >= 45.0, "{name} ({}): {db:.1} dB", method.name());
    }
}

/// The renderer's panorama texels (radiance times exposure, cloud phase; ln fEx), decoded.
struct Baked {
    width: u32,
    radiance: Vec<[f32; 4]>,
    extinction: Vec<[f32; 4]>,
    exposure: f64,
    ambient: [f64; 3],
}

fn bake(ctx: &skydome::gpu::GpuContext, p: &SkyParams) -> Baked {
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8UnormSrgb);
    let mut sky = SkyRenderer::new(ctx, target, p).unwrap();
    update(ctx, &mut sky, p).unwrap();
    let [radiance, extinction] = sky.panorama_textures();
    let read = |t| read_texture_rgba(ctx, t, StorageFormat::Rgba16Float).unwrap();
    let light: SkyLight =
        bytemuck::pod_read_unaligned(&read_buffer_copy(ctx, sky.meter_buffer()).unwrap());
    Baked {
        width: radiance.width(),
        radiance: read(radiance),
        extinction: read(extinction),
        exposure: f64::from(light.exposure),
        ambient: [0, 1, 2].map(|c| f64::from(light.ambient[c])),
    }
}

#[test]
fn panorama_texels_hold_the_air_of_their_direction() {
    let Some(ctx) = gpu() else { return };
    for name in ["clear", "sunset", "night", "hazy"] {
        let p = params(name);
        let b = bake(ctx, &p);
        let w = b.width;
        assert_eq!(w, p.render.lut.panorama);
        let model = skydome::lut::for_method(&p.atmosphere, &p.render.lut);
        let mut light = SceneLight::new(&p, model.as_ref());
        // The ground is lit by the GPU's metered zenith sky (its own test bounds it by 1 %).
        light.ambient = b.ambient;
        let view = SkyView {
            clip_from_enu: glam::Mat4::IDENTITY,
            viewport: [1, 1],
        };
        let f = FrameParams::new(&p, &light, &view, Output::Linear, 0);
        let features = ShaderFeatures::for_scene(&p);
        let mu_h = viewer_horizon(&p.atmosphere);
        let (mut worst, mut sum, mut count) = (0.0f64, 0.0, 0usize);
        let (mut worst_ext, mut worst_phase) = (0.0f64, 0.0f64);
        for y in (0..w).step_by(3) {
            for x in (0..w).step_by(5) {
                let v = panorama_direction(mu_h, (x, y), w);
                let want = air(model.as_ref(), &f, features, v);
                let top = b.radiance[(y * w + x) as usize];
                let bottom = b.extinction[(y * w + x) as usize];
                // Relative to the value or to 1e-3 of the zenith sky, whichever is larger: the
                // night's faint ground and twilight's anti-sun horizon count by their absolute
                // error against the scene's light.
                let floor = 1e-3 * b.ambient.iter().sum::<f64>() / 3.0;
                for c in 0..3 {
                    let got = f64::from(top[c]) / b.exposure;
                    let e = (got - want.radiance[c]).abs() / want.radiance[c].max(floor);
                    worst = worst.max(e);
                    sum += e;
                    count += 1;
                    if want.extinction[c] > 1e-6 {
                        let got = f64::from(bottom[c]).exp();
                        let e = (got - want.extinction[c]).abs() / want.extinction[c];
                        worst_ext = worst_ext.max(e);
                    }
                }
                let sun = [0, 1, 2].map(|c| f64::from(f.sun[c]));
                let chord = [0, 1, 2].map(|c| v[c] - sun[c]);
                let omc = 0.5 * (chord[0].powi(2) + chord[1].powi(2) + chord[2].powi(2));
                let phase = phase_henyey_greenstein(omc, CLOUD_G);
                worst_phase = worst_phase.max((f64::from(top[3]) - phase).abs() / phase);
            }
        }
        let mean = sum / count as f64;
        eprintln!(
            "{name}: panorama radiance vs f64 air mean {mean:.2e}, max {worst:.2e}; \
             extinction max {worst_ext:.2e}; cloud phase max {worst_phase:.2e}"
        );
        // Each texel is the air of its direction through the LUT slice: the sampled-sky budget
        // of tests/gpu_lut.rs (max 1 %, mean 0.1 %) plus f16 storage (2^-11 = 4.9e-4), and the
        // GPU's metered exposure multiplied in and divided out again in f32.
        assert!(worst < 0.011, "{name}: radiance max {worst:.3e}");
        assert!(mean < 1.5e-3, "{name}: radiance mean {mean:.3e}");
        // ln fEx in f16: an absolute error of 2^-11·|ln fEx|, ≤ 0.7 % down to fEx = 1e-6, on
        // top of the LUT's 1 %.
        assert!(worst_ext < 0.017, "{name}: extinction max {worst_ext:.3e}");
        // The phase in f32 then f16.
        assert!(
            worst_phase < 1e-3,
            "{name}: cloud phase max {worst_phase:.3e}"
        );
    }
}

#[test]
fn panorama_texel_centres_look_up_to_themselves() {
    // The bake's texel directions (panorama_direction) and the dome's lookup (panorama_uv) are
    // inverse maps; their CPU mirrors must be, to f64 rounding, on both sides of the horizon,
    // at every viewer altitude.
    for altitude in [0.0, 1_000.0, 30_000.0] {
        let mu_h = horizon_mu(6_360_000.0 + altitude, 6_360_000.0);
        let w = 64;
        for y in 0..w {
            for x in 0..w {
                let v = panorama_direction(mu_h, (x, y), w);
                let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                assert!((norm - 1.0).abs() < 1e-12, "{x},{y}: |v| = {norm}");
                assert_eq!(
                    v[1] >= mu_h,
                    y < w / 2,
                    "{x},{y}: sky rows above the horizon"
                );
                let [cx, cy] = panorama_texel(mu_h, v, w);
                let cx = cx.rem_euclid(f64::from(w));
                // The poles' rows (the last of each half) are one direction, whose column
                // does not matter: every texel there holds the pole's value.
                let pole = y == w / 2 - 1 || y == w - 1;
                if pole {
                    assert!(v[0].abs() < 1e-6 && v[2].abs() < 1e-6, "{x},{y}: {v:?}");
                }
                assert!(
                    (pole || (cx - f64::from(x)).abs() < 1e-9) && (cy - f64::from(y)).abs() < 1e-9,
                    "altitude {altitude}: texel {x},{y} looks up at {cx},{cy}"
                );
            }
        }
    }
}

/// A renderer of `p` after small frames at `times`, and its cloud mix's texels.
fn mixed_after(
    ctx: &skydome::gpu::GpuContext,
    p: &SkyParams,
    times: &[f64],
) -> (SkyRenderer, Vec<f32>) {
    let mut sky =
        SkyRenderer::new(ctx, SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm), p).unwrap();
    let camera = Camera {
        azimuth: 0.0,
        elevation: 30.0,
        fov_y: 70.0,
        width: 16,
        height: 16,
    };
    for &t in times {
        render_frame(ctx, &mut sky, &camera, t).unwrap();
    }
    let texels = read_texture_bytes(ctx, sky.cloud_mix_texture(), 2)
        .unwrap()
        .chunks(2)
        .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
        .collect();
    (sky, texels)
}

#[test]
fn the_cloud_mix_holds_the_layers_mixed_at_its_texels() {
    let Some(ctx) = gpu() else { return };
    let p = params("light-clouds");
    let time = 40.0;
    let (sky, got) = mixed_after(ctx, &p, &[time]);
    let size = sky.cloud_mix_texture().width();
    let image = sky.clouds().read_back().unwrap();
    let layers = p.clouds.noise.layers();
    let weights = mix_weights(&layers);
    let offsets = layer_offsets(&layers, p.clouds.wind_speed, time);
    let mut worst = 0.0f32;
    for y in 0..size {
        for x in 0..size {
            let uv = [
                (x as f32 + 0.5) / size as f32,
                (y as f32 + 0.5) / size as f32,
            ];
            let want = cloud_edge(
                cloud_noise_at(&image, &weights, &offsets, uv),
                p.clouds.cover,
            );
            worst = worst.max((got[(y * size + x) as usize] - want).abs());
        }
    }
    eprintln!("cloud mix vs CPU mix of the same layers: max {worst:.2e}");
    // The same f16 layer texels on both sides; the GPU filters them with the texture unit's
    // bilinear weights (8 bits on many GPUs: ≤ 1/256 of a neighbour difference, which the
    // layers keep below 0.1, times the unit-length weights' sum ≤ 2: 8e-4), the CPU in f32;
    // then the mix is stored in f16 as its distance from the cover threshold (|d| < 0.5:
    // ≤ 1.2e-4, finer towards the clouds' edges).
    assert!(worst < 1e-3, "max {worst:.3e}");
}

/// The radiance of the one pixel of each view (looking along `dirs[i]`, its up vector turned
/// by `spins[i]` about the direction), drawn in one frame by a renderer of `p`: the exposed
/// colour over the exposure.
fn pixels(ctx: &skydome::gpu::GpuContext, p: &SkyParams, views: &[([f64; 3], f64)]) -> Vec<Rgb> {
    let (pixels, light) =
        skydome_harness::headless::render_directions(ctx, p, radiance_format(ctx), views).unwrap();
    pixels
        .iter()
        .map(|px| px.map(|v| f64::from(v / light.exposure)))
        .collect()
}

#[test]
fn the_panorama_is_the_per_pixel_air_direction_by_direction() {
    let Some(ctx) = gpu() else { return };
    let direction_at = |zenith: f64, azimuth: f64| {
        let (z, a) = (zenith.to_radians(), azimuth.to_radians());
        [z.sin() * a.sin(), z.cos(), z.sin() * a.cos()]
    };
    for (name, method) in [
        ("clear", Method::Hoffman),
        ("clear", Method::Physical),
        ("sunset", Method::Hoffman),
    ] {
        let mut p = params(name);
        p.clouds.cover = 0.0;
        if method == Method::Physical {
            p.render.lut = LutSettings {
                panorama: p.render.lut.panorama,
                ..LutSettings::physical()
            };
        }
        let (sz, sa) = (p.sun.zenith, p.sun.azimuth);
        // (what, direction, camera spin about it, budget).
        let mut views: Vec<(String, [f64; 3], f64, f64)> = Vec::new();
        for spin in [0.0, 90.0, 180.0, 270.0] {
            // The zenith, whichever way the camera's up points: the pole row.
            views.push((format!("zenith, spin {spin}°"), [0.0, 1.0, 0.0], spin, 1e-3));
        }
        // (30° away at least: the sunset's sun sits on the horizon.)
        for da in [30.0, 90.0, 180.0] {
            views.push((
                format!("horizon +0.3°, {da}° from the sun"),
                direction_at(89.7, sa + da),
                0.0,
                1e-3,
            ));
        }
        views.push((
            "anti-sun".into(),
            direction_at((180.0 - sz).min(80.0), sa + 180.0),
            0.0,
            1e-3,
        ));
        // The aureole: the panorama holds the air with its phases, so it interpolates the
        // Mie peak's curvature between texels 0.9-1.4° apart (measured 0.26-0.40 % at 3° from
        // the sun, 0.01-0.17 % at 8°); a phase-free panorama, its phases applied per pixel,
        // would take it to the f16 floor.
        for off in [3.0, 8.0] {
            let zenith = (sz - off).max(0.5);
            views.push((
                format!("aureole, {off}° from the sun"),
                direction_at(zenith, sa),
                0.0,
                6e-3,
            ));
        }
        let request: Vec<([f64; 3], f64)> = views
            .iter()
            .map(|(_, d, spin, _)| (*d, f64::to_radians(*spin)))
            .collect();
        let got = pixels(ctx, &p, &request);
        let want = pixels(ctx, &per_pixel(&p), &request);
        let colour = skydome::frame::display::Display::for_scene(&p).colour;
        for ((what, _, _, budget), (g, w)) in views.iter().zip(got.iter().zip(&want)) {
            // The pixels are colour, the panorama stores the model's samples: a colour channel
            // that is a difference of samples (a sunset's blue) carries their rounding times
            // Σ|M·s| / |Σ M·s|, its cancellation.
            let samples = colour.inverse() * glam::DVec3::from_array(*w);
            let cancellation = |c: usize| {
                let row = colour.row(c);
                (row.abs() * samples.abs()).element_sum() / (row * samples).element_sum().abs()
            };
            let e = (0..3)
                .map(|c| (g[c] - w[c]).abs() / w[c].max(1e-12) / cancellation(c).max(1.0))
                .fold(0.0, f64::max);
            eprintln!(
                "{name} ({}), {what}: {:.2e} ({g:.5?} vs {w:.5?})",
                method.name(),
                e
            );
            // The pole is a texel centre (the sky half's last row), the horizon's rows crowd
            // within a few tenths of a degree, the anti-sun is smooth: what remains is the f16
            // storage (2^-11 = 4.9e-4, times the colour's cancellation, divided out above) and
            // the exposure multiplied in and divided out. Measured
            // 4.0-6.9e-4 at the zenith (at every spin alike: before the pole row it was ±2.4 %),
            // 4.3-8.6e-4 at the horizon, 4.9-6.7e-4 at the anti-sun.
            // Where the backend renders radiance into Rgba16Float (GL), the target rounds each
            // value once more: 2^-11 on top.
            let target = if radiance_format(ctx) == wgpu::TextureFormat::Rgba16Float {
                2f64.powi(-11)
            } else {
                0.0
            };
            assert!(
                e < budget + target,
                "{name} ({}), {what}: {e:.2e}",
                method.name()
            );
        }
    }
}

#[test]
fn a_drifting_cloud_mix_is_remixed_a_band_a_frame() {
    use skydome::passes::clouds::mix::{drift, remixed_rows, MIX_LAG};
    let Some(ctx) = gpu() else { return };
    let p = params("light-clouds");
    let layers = p.clouds.noise.layers();
    let size = p.clouds.noise.size;
    let offsets = |t: f64| layer_offsets(&layers, p.clouds.wind_speed, t);
    // Frames MIX_LAG / 4.5 of drift apart: a row may wait 4 frames, so each re-mixes a fifth of
    // the rows.
    let per_second = drift(&offsets(0.0), &offsets(1.0), size);
    let step = MIX_LAG / 4.5 / per_second;
    let times: Vec<f64> = (0..3).map(|i| 40.0 + step * f64::from(i)).collect();
    let (sky, got) = mixed_after(ctx, &p, &times);
    let image = sky.clouds().read_back().unwrap();
    let weights = mix_weights(&layers);
    let cpu = |time: f64, x: u32, y: u32| {
        let uv = [
            (x as f32 + 0.5) / size as f32,
            (y as f32 + 0.5) / size as f32,
        ];
        cloud_edge(
            cloud_noise_at(&image, &weights, &offsets(time), uv),
            p.clouds.cover,
        )
    };
    // The first frame mixed every row; the next two re-mixed the rows the drift since the frame
    // before asks for, from row 0 on.
    let rows = |a: f64, b: f64| remixed_rows(drift(&offsets(a), &offsets(b), size), size).unwrap();
    let first = rows(times[0], times[1]);
    let second = first + rows(times[1], times[2]);
    assert!(
        first > 0 && second < size,
        "{first}, {second} of {size} rows"
    );
    let (mut worst, mut apart) = (0.0f32, 0.0f32);
    for y in (0..size).step_by(3) {
        let frame = match y {
            y if y < first => 1,
            y if y < second => 2,
            _ => 0,
        };
        for x in (0..size).step_by(3) {
            let want = cpu(times[frame], x, y);
            worst = worst.max((got[(y * size + x) as usize] - want).abs());
            apart = apart.max((cpu(times[2], x, y) - want).abs());
        }
    }
    eprintln!(
        "banded cloud mix ({first} and {} rows) vs the CPU mix of each band's own frame: max \
         {worst:.2e}; the frames differ by up to {apart:.2e}",
        second - first
    );
    // The budget of the whole mix above (the texture unit's bilinear weights, f16 storage).
    assert!(worst < 1e-3, "max {worst:.3e}");
    // The rows are not all of one frame: the layers moved enough to tell.
    assert!(apart > 2.0 * worst, "{apart} vs {worst}");
}
