//! Colour as it is shown: a white surface under the noon sun is grey in the light skydome hands
//! a host (the GPU's `SkyLighting`, white-balanced to the sun), and a sunset keeps its hues
//! through the display transform: blue overhead, red through orange to yellow up from the
//! horizon towards the sun. Against real skies' spectra: `skydome measured` (tools/tests/cli.rs).
mod common;

use common::gpu;
use glam::DVec3;
use skydome::colour::{hue_degrees, lab, D65_WHITE, SRGB_TO_XYZ};
use skydome::gpu::readback::read_buffer_copy;
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::preset::Preset;
use skydome::render::display::{to_colour, Display};
use skydome::render::headless::update;
use skydome::render::lighting::SkyLighting;
use skydome::render::uniforms::SceneLight;
use skydome::{SkyParams, SkyRenderer, SkyTarget};

fn scene(name: &str, method: Method, sun_zenith: f64) -> SkyParams {
    let mut preset = Preset::builtin(name).unwrap();
    preset.render.lut.method = method;
    preset.render.quality = skydome::quality::Quality::Fixed;
    preset.sun.date = None;
    preset.sun.zenith = sun_zenith;
    SkyParams::from_preset(&preset).unwrap()
}

/// CIELAB of a linear sRGB colour, against a white of its own luminance's scale.
fn lab_of(rgb: [f64; 3], white_y: f64) -> [f64; 3] {
    lab(SRGB_TO_XYZ * DVec3::from_array(rgb), D65_WHITE * white_y)
}

#[test]
fn a_white_surface_under_the_noon_sun_is_grey() {
    let Some(ctx) = gpu() else { return };
    for name in ["clear", "hazy"] {
        for method in [Method::Hoffman, Method::Physical] {
            // Noon at mid-latitude: the sun 30° from the zenith.
            let p = scene(name, method, 30.0);
            let target = SkyTarget::color(wgpu::TextureFormat::Rgba16Float);
            let mut sky = SkyRenderer::new(ctx, target, &p).unwrap();
            update(ctx, &mut sky, &p).unwrap();
            let bytes = read_buffer_copy(ctx, sky.lighting_buffer()).unwrap();
            let light = SkyLighting::from_bytes(&bytes).unwrap();
            // A white Lambert patch facing the sun shows sun / π; judged against a white of
            // twice its level (L* ≈ 76), where ΔE units mean what they do for a grey card.
            let patch = [light.sun[0], light.sun[1], light.sun[2]]
                .map(|v| f64::from(v) / std::f64::consts::PI);
            let y = SRGB_TO_XYZ.row(1).dot(DVec3::from_array(patch));
            let [l, a, b] = lab_of(patch, 2.0 * y);
            eprintln!(
                "{name} ({}): a white patch under the sun at 30°: L* {l:.1}, a* {a:+.2}, b* \
                 {b:+.2}",
                method.name()
            );
            // The balance is to the sun overhead; at 30° the path is 15 % longer, which yellows
            // it a little (measured |b*| 0.1-0.6). The bound: ±2.
            assert!(a.abs() <= 2.0 && b.abs() <= 2.0, "{name}: a* {a}, b* {b}");
        }
    }
}

#[test]
fn a_sunset_is_blue_overhead_and_warm_towards_the_sun() {
    // The sunset's sun half a degree up, on the physical tier (its own preset's choice), through
    // the display transform the dome applies (colour, exposure, tone map).
    let p = scene("sunset", Method::Physical, 89.5);
    let model = skydome::model::for_method(&p.atmosphere, &p.render.lut);
    let light = SceneLight::new(&p, model.as_ref());
    let display = Display::for_scene(&p);
    let shown = |zenith: f64, azimuth: f64| {
        let view = direction(zenith.to_radians(), azimuth.to_radians());
        let l = model.sample(view, light.sun).inscatter;
        let c = display
            .tone_map
            .apply(to_colour(&display.colour, l).map(|v| v * light.exposure));
        let [l, a, b] = lab_of(c, 1.0);
        (l, a.hypot(b), hue_degrees([l, a, b]))
    };
    let overhead = shown(0.0, 0.0);
    eprintln!(
        "overhead: L* {:.1}, C* {:.1}, h {:.0}°",
        overhead.0, overhead.1, overhead.2
    );
    // Blue to violet: CIELAB hue 220-320° (sRGB blue is 306°), with some colour in it.
    assert!(
        (220.0..=320.0).contains(&overhead.2) && overhead.1 > 5.0,
        "{overhead:?}"
    );
    // Towards the sun (azimuth 265°), rising from the horizon: warm, and the hue climbing from
    // red-orange towards yellow as the light the air has reddened thins out.
    let mut last = 0.0;
    for elevation in [1.0, 4.0, 10.0] {
        let (l, c, h) = shown(90.0 - elevation, 265.0);
        eprintln!("towards the sun, {elevation}° up: L* {l:.1}, C* {c:.1}, h {h:.0}°");
        assert!(
            (20.0..=110.0).contains(&h) && c > 10.0,
            "{elevation}°: h {h}, C* {c}"
        );
        assert!(h >= last, "{elevation}°: the hue fell from {last} to {h}");
        last = h;
    }
}
