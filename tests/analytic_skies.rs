//! The analytic baselines, Preetham's and Hosek–Wilkie's skies, drawn on the GPU against their
//! f64 mirrors pixel by pixel: the whole drawn path (the frame's uniforms, the fragment shader,
//! the exposure multiplied in and divided out) against `frame::cpu` with the mirror model.

mod common;

use common::gpu;
use skydome::atmosphere::Atmosphere;
use skydome::frame::cpu::render_radiance;
use skydome::lut::{for_method, Method};
use skydome::preset::Preset;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;
use skydome_harness::bench::radiance_format;
use skydome_harness::headless::{render_frame, update};

/// A clear day's scene with nothing in the sky but the air: no clouds, moon or stars.
fn scene(method: Method, atmosphere: Atmosphere) -> SkyParams {
    let mut preset = Preset::builtin("clear").unwrap();
    preset.atmosphere = atmosphere;
    preset.render.lut.method = method;
    preset.render.quality = skydome::quality::Quality::Fixed;
    preset.render.star_brightness = 0.0;
    preset.sun.date = None;
    preset.moon.visible = false;
    preset.clouds.cover = 0.0;
    SkyParams::from_preset(&preset).unwrap()
}

#[test]
fn the_analytic_skies_are_their_mirrors_pixel_by_pixel() {
    let Some(ctx) = gpu() else { return };
    let target = radiance_format(ctx);
    let atmospheres = [
        // The clear preset's air (turbidity 1.04), a hazy day, and one outside both fits
        // (turbidity 12, clamped) over a coloured ground.
        Atmosphere::default(),
        Atmosphere {
            turbidity: Some(4.5),
            ..Atmosphere::default()
        },
        Atmosphere {
            turbidity: Some(12.0),
            ground_albedo: [0.05, 0.3, 0.6],
            ..Atmosphere::default()
        },
    ];
    // The same formulas in f32 on the GPU and f64 here. The pixel's direction comes back from
    // the view matrix in f32 (δ ≈ 6e-8 in cos θ), and each fit's horizon factor
    // 1 + A·exp(B/c) amplifies it by |A·B|·e^(B/c)·δ/c² over the factor: Preetham's c = cos θ
    // is 0.0052 at 89.7° (|B| ≤ 1.1: 2.4e-3), Hosek–Wilkie's c = cos θ + 0.01, but its A goes
    // down to −6.6, so the factor nearly cancels at the horizon under a low sun. Elsewhere the
    // coefficients' rounding to f32 and the exposure in and out give 1e-6 to 1e-4. Measured on
    // lavapipe: Preetham up to 7.6e-4, Hosek–Wilkie 2.6e-3, both at the horizon. The budgets
    // hold those with room, hundreds of times below the models' difference from each other or
    // from the physical tier (20-50 %).
    for (method, budget) in [(Method::Preetham, 3e-3), (Method::HosekWilkie, 5e-3)] {
        let (mut worst, mut excess): (f64, f64) = (0.0, 0.0);
        for atm in &atmospheres {
            let mut p = scene(method, atm.clone());
            let mirror = for_method(&p.atmosphere, &p.render.lut);
            let colour = skydome::frame::display::Display::for_scene(&p).colour;
            let mut renderer = SkyRenderer::new(ctx, SkyTarget::color(target), &p).unwrap();
            // The sun high, low, on the horizon and below it (clamped onto it by both fits).
            for sun_zenith in [10.0, 55.0, 84.0, 89.9, 95.0] {
                p.sun.zenith = sun_zenith;
                p.sun.azimuth = 120.0;
                update(ctx, &mut renderer, &p).unwrap();
                let mut err: f64 = 0.0;
                for view_zenith in [0.0, 30.0, 60.0, 80.0, 88.0, 89.7] {
                    for da in [15.0, 60.0, 120.0, 180.0] {
                        let camera = Camera {
                            azimuth: (120.0 + da) as f32,
                            elevation: (90.0 - view_zenith) as f32,
                            fov_y: 1.0,
                            width: 1,
                            height: 1,
                        };
                        let got = render_frame(ctx, &mut renderer, &camera, 0.0)
                            .unwrap()
                            .radiance[0];
                        let want = render_radiance(&p, &camera, 0.0, None, mirror.as_ref())[0];
                        // The pixel is colour (`colour` × samples), read back to samples
                        // through its inverse, which mixes the channels: a channel near zero
                        // (Hosek–Wilkie's 440 nm at the horizon under a setting sun) carries
                        // the others' rounding. So each channel is judged against itself or
                        // 1e-3 of the pixel's brightest, and where the backend renders into
                        // Rgba16Float (GL) each colour channel's rounding, 2^-11 of it, is
                        // allowed as it comes back through the inverse.
                        let w = glam::DVec3::from_array(want);
                        let floor = 1e-3 * w.max_element();
                        let f16 = if target == wgpu::TextureFormat::Rgba16Float {
                            let inverse = colour.inverse();
                            let c = (colour * w).abs() * 2f64.powi(-11);
                            glam::DMat3::from_cols(
                                inverse.x_axis.abs(),
                                inverse.y_axis.abs(),
                                inverse.z_axis.abs(),
                            ) * c
                        } else {
                            glam::DVec3::ZERO
                        };
                        for c in 0..3 {
                            let d = (f64::from(got[c]) - want[c]).abs();
                            let scale = want[c].max(floor);
                            err = err.max(d / scale);
                            excess = excess.max(d / (budget * scale + f16[c]));
                        }
                    }
                }
                eprintln!(
                    "{} T {:.2} sun {sun_zenith}°: max {err:.2e}",
                    method.name(),
                    atm.turbidity_effective()
                );
                worst = worst.max(err);
            }
        }
        eprintln!(
            "{}: max {worst:.2e}, {excess:.2} of the budget",
            method.name()
        );
        assert!(
            excess < 1.0,
            "{}: max relative error {worst:.2e}, {excess:.2} of the budget",
            method.name()
        );
    }
}
