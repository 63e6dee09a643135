//! The catalogue's stars as the GPU draws them, against the catalogue itself: the light of every
//! star in view arrives (each star's irradiance, dimmed by the air along its line of sight), and
//! a star keeps its light as the camera turns and as the resolution changes (no popping).
mod common;

use std::sync::{Mutex, MutexGuard, OnceLock};

use common::gpu;
use glam::{DVec3, Vec4Swizzles};
use skydome::model::SkyModel;
use skydome::preset::Preset;
use skydome::stars::field::PSF_WIDTH;
use skydome::stars::{apparent, catalogue};
use skydome::{Camera, SkyParams, SkyRenderer, SkyTarget};
use skydome_harness::headless::render_frame;

/// A moonless January evening in northern Italy, Orion in the south-east, no clouds.
fn scene(star_brightness: f32) -> SkyParams {
    let mut preset = Preset::builtin("night").unwrap();
    preset.sun.date = Some("2024-01-11T20:00:00Z".into());
    preset.clouds.cover = 0.0;
    preset.render.star_brightness = star_brightness;
    SkyParams::from_preset(&preset).unwrap()
}

/// The January scene drawn with its stars and without, on Rgba16Float targets: one renderer
/// each for every camera of this file (each builds its pipelines and bakes its LUTs once).
fn renderers() -> MutexGuard<'static, [SkyRenderer; 2]> {
    static RENDERERS: OnceLock<Mutex<[SkyRenderer; 2]>> = OnceLock::new();
    let ctx = gpu().expect("a GPU adapter");
    RENDERERS
        .get_or_init(|| {
            Mutex::new([1.0, 0.0].map(|brightness| {
                SkyRenderer::new(
                    ctx,
                    SkyTarget::color(wgpu::TextureFormat::Rgba16Float),
                    &scene(brightness),
                )
                .unwrap()
            }))
        })
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The January scene as drawn, and the f64 model of what it draws (seconds to build): built
/// once for every window of this file.
fn drawn() -> &'static (SkyParams, Box<dyn SkyModel>) {
    static DRAWN: OnceLock<(SkyParams, Box<dyn SkyModel>)> = OnceLock::new();
    DRAWN.get_or_init(|| skydome::frame::quality::drawn_model(&scene(1.0)))
}

/// The stars' radiance in each pixel: the frame with stars less the frame without (linear, from
/// an Rgba16Float target: both carry the sky's f16 rounding, 2⁻¹¹ of a sky much fainter than
/// the brighter stars' pixels).
fn star_radiance(camera: &Camera) -> Vec<[f64; 3]> {
    let ctx = gpu().expect("a GPU adapter");
    let [on, off] = &mut *renderers();
    let on = render_frame(ctx, on, camera, 0.0).unwrap().radiance;
    let off = render_frame(ctx, off, camera, 0.0).unwrap().radiance;
    on.iter()
        .zip(&off)
        .map(|(a, b)| std::array::from_fn(|c| f64::from(a[c]) - f64::from(b[c])))
        .collect()
}

/// Where a direction lands on the image, in pixels from the top left corner (x right, y down).
fn pixel_of(camera: &Camera, v: DVec3) -> Option<(f64, f64)> {
    let clip = camera.view_proj().as_dmat4() * v.extend(0.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xy() / clip.w;
    Some((
        (ndc.x + 1.0) * 0.5 * f64::from(camera.width),
        (1.0 - ndc.y) * 0.5 * f64::from(camera.height),
    ))
}

/// The direction through a point of the image (pixels from the top left corner).
fn ray(camera: &Camera, x: f64, y: f64) -> DVec3 {
    let ndc = DVec3::new(
        x / f64::from(camera.width) * 2.0 - 1.0,
        1.0 - y / f64::from(camera.height) * 2.0,
        0.5,
    );
    let inverse = camera.view_proj().as_dmat4().inverse();
    inverse.project_point3(ndc).normalize()
}

/// A window of the image, pixels [x0, x1) × [y0, y1).
type Window = (f64, f64, f64, f64);

/// The measured stars' irradiance in `window`: Σ radiance × the pixel's solid angle.
fn measured(camera: &Camera, radiance: &[[f64; 3]], (x0, x1, y0, y1): Window) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for y in y0 as u32..y1 as u32 {
        for x in x0 as u32..x1 as u32 {
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let dx = ray(camera, cx + 0.5, cy) - ray(camera, cx - 0.5, cy);
            let dy = ray(camera, cx, cy + 0.5) - ray(camera, cx, cy - 0.5);
            let omega = dx.cross(dy).length();
            let l = radiance[(y * camera.width + x) as usize];
            for c in 0..3 {
                sum[c] += l[c] * omega;
            }
        }
    }
    sum
}

/// The catalogue's irradiance in `window`: each star's and planet's, through the air along its line of sight
/// (the f64 model's transmittance), times the share of its box of PSF_WIDTH pixels that lies
/// inside the window, from where the projection puts it.
fn expected(camera: &Camera, (x0, x1, y0, y1): Window) -> [f64; 3] {
    let (params, model) = drawn();
    let sun = skydome::model::geometry::direction(
        params.sun.zenith.to_radians(),
        params.sun.azimuth.to_radians(),
    );
    let w = 0.5 * PSF_WIDTH;
    let inside =
        |c: f64, lo: f64, hi: f64| ((c + w).min(hi) - (c - w).max(lo)).max(0.0) / PSF_WIDTH;
    let mut sum = [0.0; 3];
    let planets = params
        .planets
        .map(|p| (p.direction, skydome::stars::irradiance(p.magnitude, p.bv)));
    let stars = catalogue().iter().map(|s| (s.direction(), s.irradiance()));
    for (direction, e) in stars.chain(planets) {
        let v = apparent(params.enu_from_icrs * direction);
        let Some((px, py)) = pixel_of(camera, v) else {
            continue;
        };
        let share = inside(px, x0, x1) * inside(py, y0, y1);
        if share == 0.0 || v.y <= 0.0 {
            continue;
        }
        let t = model.sample(v.to_array(), sun).extinction;
        for c in 0..3 {
            sum[c] += e[c] * t[c] * share;
        }
    }
    sum
}

/// The drawn light and the catalogue's in a 9-pixel window around where `v` lands.
fn light_around(cam: &Camera, v: DVec3) -> ([f64; 3], [f64; 3]) {
    let (px, py) = pixel_of(cam, v).unwrap();
    let (x, y) = (px.floor(), py.floor());
    let window = (x - 4.0, x + 5.0, y - 4.0, y + 5.0);
    (
        measured(cam, &star_radiance(cam), window),
        expected(cam, window),
    )
}

fn camera(azimuth: f32, height: u32) -> Camera {
    Camera {
        azimuth,
        elevation: 35.0,
        fov_y: 60.0,
        width: height * 4 / 3,
        height,
    }
}

#[test]
fn every_star_in_view_arrives_with_its_light() {
    if gpu().is_none() {
        return;
    }
    // 480×360 at 60°: pixels of 0.17°. The whole image but a 3-pixel border, where a box
    // straddles the edge of what was drawn.
    let cam = camera(150.0, 360);
    let window = (3.0, 477.0, 3.0, 357.0);
    let got = measured(&cam, &star_radiance(&cam), window);
    let want = expected(&cam, window);
    // Measured on lavapipe: −0.13 to −0.24 % per channel. 2 % (the issue asks 5): the sky's f16
    // rounding in the difference, and the LUT's extinction against the f64 model's
    // (interpolation, < 1 %); each sprite's box is placed where the projection puts the star,
    // as here.
    for c in 0..3 {
        let rel = got[c] / want[c] - 1.0;
        eprintln!(
            "channel {c}: drawn {:.4e}, catalogue {:.4e} ({:+.2} %)",
            got[c],
            want[c],
            100.0 * rel
        );
        assert!(
            rel.abs() < 0.02,
            "channel {c}: drawn {:.4e} W/m²/nm, catalogue {:.4e} ({:+.2} %)",
            got[c],
            want[c],
            100.0 * rel
        );
    }
}

#[test]
fn a_star_keeps_its_light_as_the_camera_turns_and_the_image_grows() {
    if gpu().is_none() {
        return;
    }
    // Rigel (HIP 24436), about 20° up in the south-east, seen in 1° steps of the camera and at
    // two resolutions: the light in a 9-pixel window around it against the catalogue's for
    // that window (the stars in it and the shares of their boxes).
    let params = scene(1.0);
    let rigel = catalogue().iter().find(|s| s.hip == 24436).unwrap();
    let v = apparent(params.enu_from_icrs * rigel.direction());
    for (azimuth, height) in [
        (140.0, 360),
        (141.0, 360),
        (142.0, 360),
        (143.0, 360),
        (140.0, 480),
    ] {
        let (got, want) = light_around(&camera(azimuth, height), v);
        // Measured on lavapipe: within 0.2 %. 2 % (the issue asks 10): what remains is as
        // above, for one bright star.
        let rel = got[1] / want[1] - 1.0;
        eprintln!("camera {azimuth}° at {height} lines: {:+.2} %", 100.0 * rel);
        assert!(
            rel.abs() < 0.02,
            "camera {azimuth}° at {height} lines: {:.4e} against {:.4e} ({:+.2} %)",
            got[1],
            want[1],
            100.0 * rel
        );
    }
}

#[test]
fn jupiter_shines_where_and_as_bright_as_it_is() {
    if gpu().is_none() {
        return;
    }
    // Jupiter, V −2.5, 50° up in the south-west of the January evening (skyfield: 50.1°, 223.6°):
    // its light in a 9-pixel window against its own and the stars' in that window, as for Rigel.
    let params = scene(1.0);
    let jupiter = params.planets[1];
    assert!(jupiter.magnitude < -2.0, "{jupiter:?}");
    let v = apparent(params.enu_from_icrs * jupiter.direction);
    let (got, want) = light_around(&camera(224.0, 360), v);
    eprintln!("Jupiter: {:+.2} %", 100.0 * (got[1] / want[1] - 1.0));
    for c in 0..3 {
        // As for the stars: 2 %.
        assert!(
            (got[c] / want[c] - 1.0).abs() < 0.02,
            "channel {c}: {got:?} against {want:?}"
        );
    }
}

#[test]
fn a_moonless_night_glows_brighter_towards_the_horizon() {
    let Some(ctx) = gpu() else { return };
    // The January scene without its stars: what is left is the night sky's own light (the sun
    // is 60° down, the moon below the horizon). Drawn through the dome at the zenith and 10°
    // up, against night_glow's formula through the f64 model's extinction there.
    let (params, model) = skydome::frame::quality::drawn_model(&scene(0.0));
    assert!(params.moon.is_none_or(|m| m.position.zenith > 90.0));
    let sun = skydome::model::geometry::direction(
        params.sun.zenith.to_radians(),
        params.sun.azimuth.to_radians(),
    );
    let mut r = SkyRenderer::new(
        ctx,
        SkyTarget::color(wgpu::TextureFormat::Rgba16Float),
        &params,
    )
    .unwrap();
    let mut level = Vec::new();
    for elevation in [90.0f32, 10.0] {
        let cam = Camera {
            azimuth: 150.0,
            elevation,
            fov_y: 2.0,
            width: 3,
            height: 3,
        };
        let got = render_frame(ctx, &mut r, &cam, 0.0).unwrap().radiance[4];
        let view = cam.forward().as_dvec3().to_array();
        let s = model.sample(view, sun);
        let glow = skydome::frame::night_glow::seen(&params, view, s.extinction);
        for c in 0..3 {
            let want = glow[c] + s.inscatter[c];
            // f16 storage (2⁻¹¹), the panorama's interpolation of ln fEx (< 0.1 %), the LUT's
            // extinction against the f64 model's (< 1 %): 2 %.
            let rel = f64::from(got[c]) / want - 1.0;
            assert!(
                rel.abs() < 0.02,
                "{elevation}° up, channel {c}: drawn {:.4e}, the glow {want:.4e} ({:+.2} %)",
                got[c],
                100.0 * rel
            );
        }
        level.push(f64::from(got[1]));
    }
    // The zenith of a dark site is 21.9 mag/arcsec², 2.7·10⁻⁹ W/m²/sr/nm at 550 nm before the
    // air dims it (by about 12 % straight up); 10° up, van Rhijn's factor (3.9 there) wins over
    // the longer path's extinction.
    assert!(
        level[0] > 2.0e-9 && level[0] < 2.7e-9,
        "zenith {:.3e}",
        level[0]
    );
    assert!(level[1] > 1.5 * level[0], "10° up {:.3e}", level[1]);
}

#[test]
fn stars_on_a_tone_mapped_srgb_target_are_the_references_pixels() {
    let Some(ctx) = gpu() else { return };
    // Each sprite writes the target's own value (tone-mapped, dithered, sRGB-encoded) with its
    // star and their companions in: each star pixel must end where the CPU reference's one pass
    // of sky and stars puts it, the Hyades' close pairs included. The pixels compared: those the
    // reference's stars change by 3 steps or more.
    let cam = camera(140.0, 360);
    let draw = |brightness| {
        let params = scene(brightness);
        let format = wgpu::TextureFormat::Rgba8UnormSrgb;
        let mut r = SkyRenderer::new(ctx, SkyTarget::color(format), &params).unwrap();
        let got = render_frame(ctx, &mut r, &cam, 0.0).unwrap().rgba8;
        (
            got,
            skydome::frame::cpu::render_cpu(&params, &cam, 0.0, None),
        )
    };
    let (got, want) = draw(1.0);
    let (_, dark) = draw(0.0);
    let (mut compared, mut worst) = (0, 0u8);
    for i in 0..want.len() {
        if i % 4 == 3 || want[i].abs_diff(dark[i]) < 3 {
            continue;
        }
        compared += 1;
        worst = worst.max(got[i].abs_diff(want[i]));
    }
    eprintln!("{compared} star channels, worst {worst} steps");
    assert!(compared > 300, "only {compared} star channels");
    // Measured on lavapipe: 1 step. 2: the 8-bit rounding of values computed in f32 against
    // f64, and the sky's LUT against the f64 model underneath (well under a step at night).
    assert!(worst <= 2, "a star pixel {worst} steps from the reference");
}

#[test]
fn the_sun_and_the_moon_drawn_as_sprites_are_the_references_pixels() {
    use skydome::frame::exposure::MOON_ANGULAR_RADIUS;
    use skydome::frame::uniforms::SceneLight;
    let Some(ctx) = gpu() else { return };
    // The disks are sprites over the dome: a quad each whose pixels write the dome's value with
    // the disk in (blend max). Close up (a 2° view, 0.03° pixels), every pixel of the disk, its
    // limb and the sky around it must end where the CPU reference's one pass puts it, on an
    // 8-bit sRGB target (tone map, dither): the setting sun, and the full moon at night.
    let sunset = SkyParams::from_preset(&Preset::builtin("sunset").unwrap()).unwrap();
    let night = SkyParams::from_preset(&Preset::builtin("night").unwrap()).unwrap();
    let sun_radius = sunset.atmosphere.sun_angular_radius;
    for (name, params, body, radius) in [
        (
            "sun",
            sunset.clone(),
            SceneLight::geometry(&sunset).sun,
            sun_radius,
        ),
        (
            "moon",
            night.clone(),
            SceneLight::geometry(&night).moon.0,
            MOON_ANGULAR_RADIUS,
        ),
    ] {
        let b = DVec3::from_array(body);
        let cam = Camera {
            azimuth: b.x.atan2(b.z).to_degrees() as f32,
            elevation: b.y.asin().to_degrees() as f32,
            fov_y: 2.0,
            width: 96,
            height: 72,
        };
        let format = wgpu::TextureFormat::Rgba8UnormSrgb;
        let mut r = SkyRenderer::new(ctx, SkyTarget::color(format), &params).unwrap();
        let got = render_frame(ctx, &mut r, &cam, 0.0).unwrap().rgba8;
        let want = skydome::frame::cpu::render_cpu(&params, &cam, 0.0, None);
        let (mut inside, mut worst) = (0, 0u8);
        for y in 0..cam.height {
            for x in 0..cam.width {
                let v = ray(&cam, f64::from(x) + 0.5, f64::from(y) + 0.5);
                inside += usize::from(v.angle_between(b) < radius);
                let i = 4 * (y * cam.width + x) as usize;
                for c in i..i + 3 {
                    worst = worst.max(got[c].abs_diff(want[c]));
                }
            }
        }
        eprintln!("{name}: {inside} pixels of the disk, worst {worst} steps over the image");
        // A disk 0.52–0.53° across covers some 280 pixels of 0.028° (measured 284 and 276).
        assert!(inside > 150, "{name}: only {inside} pixels in the disk");
        // 2 steps, as for the stars: 8-bit rounding of f32 against f64 and the sky's LUT
        // against the f64 model. A pixel whose centre lay within f32's 1e-7 rad of the limb
        // could flip; none does in these two views.
        assert!(
            worst <= 2,
            "{name}: a pixel {worst} steps from the reference"
        );
    }
}
