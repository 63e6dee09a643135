//! Colour as it is shown: a white surface under the noon sun is grey in the light skydome hands
//! a host (the GPU's `SkyLighting`, white-balanced to the sun). The f64 model's own colours
//! through the display transform: tests/colour_model.rs. Against real skies' spectra:
//! `skydome measured` (tools/tests/cli.rs).
mod colour_common;
mod common;

use colour_common::{colour_scene as scene, lab_of};
use common::gpu;
use glam::DVec3;
use skydome::colour::SRGB_TO_XYZ;
use skydome::frame::lighting::SkyLighting;
use skydome::gpu::blocking::read_buffer_copy;
use skydome::lut::Method;
use skydome::{SkyRenderer, SkyTarget};
use skydome_harness::headless::update;

#[test]
fn a_white_surface_under_the_noon_sun_is_grey() {
    let Some(ctx) = gpu() else { return };
    for name in ["clear", "hazy"] {
        for method in [Method::Hoffman, Method::Physical] {
            for sun_zenith in [30.0, 55.0] {
                let p = scene(name, method, sun_zenith);
                let target = SkyTarget::color(wgpu::TextureFormat::Rgba16Float);
                let mut sky = SkyRenderer::new(ctx, target, &p).unwrap();
                update(ctx, &mut sky, &p).unwrap();
                let bytes = read_buffer_copy(ctx, sky.lighting_buffer()).unwrap();
                let light = SkyLighting::from_bytes(&bytes).unwrap();
                // A white Lambert patch facing the sun shows sun / π (the host's light, as the
                // GPU hands it out); judged against a white of twice its level (L* ≈ 76).
                let patch = [light.sun[0], light.sun[1], light.sun[2]]
                    .map(|v| f64::from(v) / std::f64::consts::PI);
                let y = SRGB_TO_XYZ.row(1).dot(DVec3::from_array(patch));
                let [l, a, b] = lab_of(patch, 2.0 * y);
                eprintln!(
                    "{name} ({}): a white patch under the sun at {sun_zenith}°: L* {l:.1}, a* \
                     {a:+.2}, b* {b:+.2}",
                    method.name()
                );
                // At noon (the white's own 30°) only the tiers' curved, layered air against
                // the white's flat homogeneous layers (frame::display::white_sun) is left:
                // measured |a*|, |b*| ≤ 0.02, the bound 2. By mid-afternoon (55°) the
                // longer path yellows the light, as a camera set to daylight shows it: measured
                // b* +3.7 clear, +9.5 hazy (turbidity 5), a* within ±0.8.
                if sun_zenith == 30.0 {
                    assert!(a.abs() <= 2.0 && b.abs() <= 2.0, "{name}: a* {a}, b* {b}");
                } else {
                    assert!(
                        a.abs() <= 2.0 && b > 2.0,
                        "{name}, {sun_zenith}°: a* {a}, b* {b}"
                    );
                }
            }
        }
    }
}
