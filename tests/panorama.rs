//! The precomputed composition: the panorama (the air for every direction, baked when the scene
//! changes) and the cloud mix (the layers mixed once per frame), each against its CPU mirror, and
//! the image they give against the per-pixel composition they replace.

mod common;

use common::gpu;
use skydome::bench::radiance_format;
use skydome::clouds::{cloud_edge, cloud_noise_at, layer_offsets, mix_weights};
use skydome::format::StorageFormat;
use skydome::gpu::readback::{read_buffer_copy, read_texture_bytes, read_texture_rgba};
use skydome::lut::{LutSettings, Method};
use skydome::metrics::psnr;
use skydome::model::geometry::horizon_mu;
use skydome::model::phase::phase_henyey_greenstein;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::render::headless::{render_frame, update};
use skydome::render::panorama::{direction, texel_coord};
use skydome::render::shading::{air, CLOUD_G};
use skydome::render::uniforms::{
    FrameUniforms, Output, SceneLight, ShaderFeatures, SkyLightUniforms,
};
use skydome::render::{Camera, SkyRenderer, SkyTarget, SkyView};
use skydome::scene::SkyParams;

fn params(name: &str) -> SkyParams {
    SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap()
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
    let light: SkyLightUniforms =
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
    let light: SkyLightUniforms =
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
        let model = skydome::model::for_method(&p.atmosphere, &p.render.lut);
        let mut light = SceneLight::new(&p, model.as_ref());
        // The ground is lit by the GPU's metered zenith sky (its own test bounds it by 1 %).
        light.ambient = b.ambient;
        let view = SkyView {
            clip_from_enu: glam::Mat4::IDENTITY,
            pixel_radius: 0.0,
        };
        let f = FrameUniforms::new(&p, &light, &view, Output::Linear, 0);
        let features = ShaderFeatures::for_scene(&p);
        let mu_h = horizon_mu(p.atmosphere.viewer_radius(), p.atmosphere.planet_radius);
        let (mut worst, mut sum, mut count) = (0.0f64, 0.0, 0usize);
        let (mut worst_ext, mut worst_phase) = (0.0f64, 0.0f64);
        for y in (0..w).step_by(3) {
            for x in (0..w).step_by(5) {
                let v = direction(mu_h, (x, y), w);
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
                let v = direction(mu_h, (x, y), w);
                let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                assert!((norm - 1.0).abs() < 1e-12, "{x},{y}: |v| = {norm}");
                assert_eq!(
                    v[1] >= mu_h,
                    y < w / 2,
                    "{x},{y}: sky rows above the horizon"
                );
                let [cx, cy] = texel_coord(mu_h, v, w);
                let cx = cx.rem_euclid(f64::from(w));
                assert!(
                    (cx - f64::from(x)).abs() < 1e-9 && (cy - f64::from(y)).abs() < 1e-9,
                    "altitude {altitude}: texel {x},{y} looks up at {cx},{cy}"
                );
            }
        }
    }
}

#[test]
fn the_cloud_mix_holds_the_layers_mixed_at_its_texels() {
    let Some(ctx) = gpu() else { return };
    let p = params("light-clouds");
    let time = 40.0;
    let mut sky =
        SkyRenderer::new(ctx, SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm), &p).unwrap();
    let camera = Camera {
        azimuth: 0.0,
        elevation: 30.0,
        fov_y: 70.0,
        width: 16,
        height: 16,
    };
    render_frame(ctx, &mut sky, &camera, time).unwrap();
    let mix = sky.cloud_mix_texture();
    let size = mix.width();
    let bytes = read_texture_bytes(ctx, mix, 2).unwrap();
    let got: Vec<f32> = bytes
        .chunks(2)
        .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
        .collect();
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
