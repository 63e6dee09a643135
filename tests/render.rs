//! The dome renderer: GPU image against the CPU reference, golden images per preset, and what
//! each kind of change re-bakes.

mod common;

use std::path::{Path, PathBuf};

use common::gpu;
use skydome::clouds::CloudNoise;
use skydome::frame::cpu::render_cpu;
use skydome::metrics::psnr_rgba8 as psnr;
use skydome::preset::Preset;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;
use skydome_harness::headless::{render_frame, update};

const TARGET: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The scenes: preset, camera azimuth and elevation.
const SCENES: &[(&str, f32, f32)] = &[
    ("clear", 180.0, 20.0),
    ("light-clouds", 200.0, 35.0),
    ("sunset", 265.0, 8.0),
    ("night", 180.0, 30.0),
    ("overcast", 180.0, 20.0),
    ("hazy", 150.0, 10.0),
];

fn params(name: &str) -> SkyParams {
    SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap()
}

fn camera(azimuth: f32, elevation: f32, width: u32, height: u32) -> Camera {
    Camera {
        azimuth,
        elevation,
        fov_y: 70.0,
        width,
        height,
    }
}

#[test]
fn gpu_render_matches_the_cpu_reference() {
    let Some(ctx) = gpu() else { return };
    for &(name, az, el) in SCENES {
        let p = params(name);
        let cam = camera(az, el, 160, 90);
        let mut renderer = SkyRenderer::new(ctx, SkyTarget::color(TARGET), &p).unwrap();
        let gpu_image = render_frame(ctx, &mut renderer, &cam, 12.5).unwrap().rgba8;
        let cpu_image = render_cpu(&p, &cam, 12.5, None);
        let db = psnr(&gpu_image, &cpu_image);
        eprintln!("{name}: GPU vs CPU reference PSNR {db:.1} dB");
        // What separates them: the LUTs' interpolation (≤ 0.5 % in radiance, tests/gpu_lut.rs),
        // the f16 cloud texture against the CPU's f32 mirror (2.4e-4) through the texture unit's
        // bilinear weights, f32 against f64 in the shading, and 8-bit rounding with dither
        // (±1 level on either side). Each of these is below one 8-bit level on most pixels; a
        // pixel on a cloud's hard edge or a star's rim can flip by more. 50 dB is an RMS error
        // of 0.8 levels, above that and far below a wrong sky (a 2 % colour shift alone
        // gives about 34 dB). Measured on lavapipe: 55 to 66 dB; 50 dB is the threshold.
        assert!(db > 50.0, "{name}: {db:.1} dB");
    }
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

#[test]
fn golden_images_per_preset() {
    let Some(ctx) = gpu() else { return };
    let update = std::env::var_os("SKYDOME_UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    for &(name, az, el) in SCENES {
        let p = params(name);
        let cam = camera(az, el, 128, 72);
        let mut renderer = SkyRenderer::new(ctx, SkyTarget::color(TARGET), &p).unwrap();
        let got = render_frame(ctx, &mut renderer, &cam, 0.0).unwrap();
        let image = image::RgbaImage::from_raw(got.width, got.height, got.rgba8).unwrap();
        let reference = golden_dir().join(format!("{name}.png"));
        if update {
            std::fs::create_dir_all(golden_dir()).unwrap();
            image.save(&reference).unwrap();
            eprintln!("updated {}", reference.display());
            continue;
        }
        let want = image::open(&reference)
            .unwrap_or_else(|e| {
                panic!(
                    "{}: {e}; create it with SKYDOME_UPDATE_GOLDEN=1",
                    reference.display()
                )
            })
            .to_rgba8();
        let db = psnr(image.as_raw(), want.as_raw());
        eprintln!("{name}: PSNR against the golden image {db:.1} dB");
        // The references come from lavapipe; llvmpipe over GL, or a hardware GPU, differs in
        // f32 rounding of transcendental functions and in filtering weights: a level here and
        // there. 45 dB (a mean error under 1.5 levels) passes those and fails any change of
        // the model, the shading or the presets.
        if db < 45.0 {
            let actual = reference.with_extension("actual.png");
            let diff = reference.with_extension("diff.png");
            image.save(&actual).unwrap();
            let d = image::RgbaImage::from_fn(image.width(), image.height(), |x, y| {
                let (a, b) = (image.get_pixel(x, y), want.get_pixel(x, y));
                let e =
                    |c: usize| (i16::from(a[c]) - i16::from(b[c])).unsigned_abs().min(63) as u8 * 4;
                image::Rgba([e(0), e(1), e(2), 255])
            });
            d.save(&diff).unwrap();
            failures.push(format!(
                "{name}: {db:.1} dB (see {} and {})",
                actual.display(),
                diff.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "golden images differ; if intended, accept with SKYDOME_UPDATE_GOLDEN=1:\n{}",
        failures.join("\n")
    );
}

#[test]
fn each_change_rebakes_only_what_depends_on_it() {
    let Some(ctx) = gpu() else { return };
    let mut p = params("clear");
    p.clouds.noise = CloudNoise {
        size: 64,
        ..p.clouds.noise
    };
    let mut r = SkyRenderer::new(ctx, SkyTarget::color(TARGET), &p).unwrap();
    assert_eq!((r.luts().generation(), r.clouds().generation()), (0, 0));
    let report = update(ctx, &mut r, &p).unwrap();
    assert!(report.luts_baked && report.clouds_baked, "{report:?}");
    let (luts, clouds) = (r.luts().generation(), r.clouds().generation());
    assert_eq!((luts, clouds), (1, 1), "the first prepare bakes both");
    // Time and view are arguments of prepare() and draw(): nothing to re-bake, by construction. The sun,
    // cover, wind and exposure are uniforms:
    p.sun.zenith = 70.0;
    p.clouds.cover = 0.8;
    p.clouds.wind_speed = 0.02;
    p.render.exposure_ev = 2.0;
    let report = update(ctx, &mut r, &p).unwrap();
    assert!(!report.luts_baked && !report.clouds_baked, "{report:?}");
    // The atmosphere re-bakes the LUTs only.
    p.atmosphere.turbidity = Some(3.0);
    let report = update(ctx, &mut r, &p).unwrap();
    assert!(report.luts_baked && !report.clouds_baked, "{report:?}");
    // The phase function re-bakes nothing (it is applied per pixel).
    p.atmosphere.mie_g = 0.7;
    assert!(!update(ctx, &mut r, &p).unwrap().luts_baked);
    // The noise re-bakes the clouds only.
    p.clouds.noise.seed = 7;
    let report = update(ctx, &mut r, &p).unwrap();
    assert!(!report.luts_baked && report.clouds_baked, "{report:?}");
    assert_eq!((r.luts().generation(), r.clouds().generation()), (2, 2));
    // …and the picture follows each change: a different sun is a different image.
    let cam = camera(180.0, 20.0, 64, 36);
    let before = render_frame(ctx, &mut r, &cam, 0.0).unwrap().rgba8;
    p.sun.zenith = 30.0;
    update(ctx, &mut r, &p).unwrap();
    assert_ne!(before, render_frame(ctx, &mut r, &cam, 0.0).unwrap().rgba8);
}

#[test]
fn the_sky_is_a_sky() {
    // Blue above, brighter towards the horizon at noon; red at sunset; dark at night.
    let Some(ctx) = gpu() else { return };
    // The mean colour of rows `rows` of a 32×32 view (70° high) looking at (az, el).
    let mean_of = |name: &str, az: f32, el: f32, rows: std::ops::Range<usize>| -> [f64; 3] {
        let mut p = params(name);
        p.clouds.cover = 0.0;
        let mut r = SkyRenderer::new(ctx, SkyTarget::color(TARGET), &p).unwrap();
        let f = render_frame(ctx, &mut r, &camera(az, el, 32, 32), 0.0).unwrap();
        let n = (rows.len() * 32) as f64;
        let mut m = [0.0; 3];
        for px in f.rgba8[rows.start * 32 * 4..rows.end * 32 * 4].chunks(4) {
            for c in 0..3 {
                m[c] += f64::from(px[c]) / n;
            }
        }
        m
    };
    let mean = |name: &str, az: f32, el: f32| mean_of(name, az, el, 0..32);
    let zenith = mean("clear", 0.0, 80.0);
    assert!(
        zenith[2] > zenith[0] + 40.0,
        "noon zenith should be blue: {zenith:?}"
    );
    // Towards the setting sun (azimuth 265°) the band just above the horizon glows orange (the
    // four rows above the view's centre, 0-9° up); above it and away from the sun the sky is
    // blue to lavender, no longer the red the paper's homogeneous layers made of the whole sky.
    let horizon = mean_of("sunset", 265.0, 0.0, 12..16);
    eprintln!("clear zenith {zenith:?}, sunset horizon (facing the sun) {horizon:?}");
    // Orange: red over green over blue, red well above blue (measured 217 / 175 / 136).
    assert!(
        horizon[0] > horizon[1] && horizon[1] > horizon[2] && horizon[0] > horizon[2] + 60.0,
        "the sunset sky should be orange towards the sun: {horizon:?}"
    );
    let night = mean("night", 0.0, 60.0);
    assert!(
        night.iter().all(|c| *c < 60.0),
        "night should be dark: {night:?}"
    );
}

#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    // A context of its own: the shared one must outlive this test.
    if gpu().is_none() {
        return;
    }
    let ctx = skydome::gpu::GpuContext::new().unwrap();
    let p = params("clear");
    let mut renderer = SkyRenderer::new(&ctx, SkyTarget::color(TARGET), &p).unwrap();
    assert_eq!(ctx.lost(), None);
    ctx.device.destroy();
    ctx.wait("destroying the device").unwrap_err();
    let reason = ctx.lost().expect("the device-lost callback ran");
    assert!(reason.contains("Destroyed"), "{reason}");
    let cam = camera(180.0, 20.0, 32, 16);
    let msg = render_frame(&ctx, &mut renderer, &cam, 0.0)
        .err()
        .unwrap()
        .to_string();
    assert!(msg.contains("the GPU device was lost"), "{msg}");
    let hazy = params("hazy");
    let msg = update(&ctx, &mut renderer, &hazy).unwrap_err().to_string();
    assert!(msg.contains("the GPU device was lost"), "{msg}");
}

#[test]
fn images_beyond_the_device_or_of_extreme_shape_are_refused_by_name() {
    let Some(ctx) = gpu() else { return };
    let p = params("clear");
    let mut renderer = SkyRenderer::new(ctx, SkyTarget::color(TARGET), &p).unwrap();
    let max = ctx.max_texture_dimension();
    for (w, h, want) in [
        (
            max + 1,
            max / 4,
            format!("the device allows up to {max} per side"),
        ),
        (0, 8, "camera.size".to_string()),
        (4096, 8, "camera.size".to_string()),
    ] {
        let msg = render_frame(ctx, &mut renderer, &camera(180.0, 20.0, w, h), 0.0)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(msg.contains(&want), "{w}x{h}: `{msg}`");
    }
    // A sun or moon the host sets out of range is refused by name, and the renderer keeps
    // drawing the last good scene.
    for (sun, moon, want) in [
        (f64::NAN, None, "sun.zenith"),
        (40.0, Some((30.0, f64::INFINITY)), "moon.azimuth"),
        (190.0, None, "sun.zenith"),
    ] {
        let mut bad = p.clone();
        bad.sun.zenith = sun;
        bad.moon = moon.map(|(zenith, azimuth)| skydome::scene::MoonState {
            position: skydome::astro::SkyPosition { zenith, azimuth },
        });
        let msg = update(ctx, &mut renderer, &bad).unwrap_err().to_string();
        assert!(msg.contains(want), "{sun} {moon:?}: `{msg}`");
    }
    update(ctx, &mut renderer, &p).unwrap();
    // The most extreme shapes allowed render the same sky as the CPU (threshold as in
    // gpu_render_matches_the_cpu_reference).
    for (w, h) in [(800, 8), (8, 800), (1, 1)] {
        let cam = camera(180.0, 20.0, w, h);
        let gpu_image = render_frame(ctx, &mut renderer, &cam, 0.0).unwrap().rgba8;
        let db = psnr(&gpu_image, &render_cpu(&p, &cam, 0.0, None));
        assert!(db > 50.0, "{w}x{h}: {db:.1} dB");
    }
}
