//! The f64 model's colours as they are shown, with no GPU (so CI runs them once, not again on
//! GL): a sunset keeps its hues through the display transform, blue overhead, red through
//! orange to yellow up from the horizon towards the sun; and the three samples the model
//! carries hold the colour of its 5 nm spectrum. The GPU's light: tests/colour.rs.
mod colour_common;

use colour_common::{colour_scene as scene, lab_of};
use skydome::colour::hue_degrees;
use skydome::frame::display::{to_colour, Display};
use skydome::frame::uniforms::SceneLight;
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::preset::Preset;
use skydome::SkyParams;

#[test]
fn a_sunset_is_blue_overhead_and_warm_towards_the_sun() {
    // The sunset preset's air and clouds on the physical tier (its own quality budget's
    // choice), through the display transform the dome applies (colour, exposure, tone map), as
    // the sun goes down from 6° to 1° below the horizon.
    let mut last_hue = f64::INFINITY;
    for elevation in [6.0, 2.0, 0.5, -1.0] {
        let p = scene("sunset", Method::Physical, 90.0 - elevation);
        let model = skydome::lut::for_method(&p.atmosphere, &p.render.lut);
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
        let horizon = shown(89.0, 265.0);
        eprintln!(
            "sun {elevation:+}°: overhead L* {:.1} C* {:.1} h {:.0}°; 1° up towards the sun L* \
             {:.1} C* {:.1} h {:.0}°",
            overhead.0, overhead.1, overhead.2, horizon.0, horizon.1, horizon.2
        );
        // Overhead blue to violet: CIELAB hue 220-320° (sRGB's blue is 306°), with colour in it.
        assert!(
            (220.0..=320.0).contains(&overhead.2) && overhead.1 > 5.0,
            "sun {elevation}°: overhead {overhead:?}"
        );
        // Towards the sun, at the horizon: warm (red 20-40°, orange, yellow to 100°), and
        // redder as the sun sinks and its light's path through the air grows.
        assert!(
            (15.0..=100.0).contains(&horizon.2) && horizon.1 > 10.0,
            "sun {elevation}°: horizon {horizon:?}"
        );
        assert!(
            horizon.2 < last_hue,
            "sun {elevation}°: the horizon's hue rose from {last_hue} to {}",
            horizon.2
        );
        last_hue = horizon.2;
    }
}

/// The three samples through skydome's conversion against the same model evaluated every 5 nm
/// (`skydome_harness::spectral`; `skydome spectral` prints every preset): the clear day (the
/// paper's tier) and the sunset (the physical tier its budget picks), each over 61 directions.
/// Measured: clear 0.59 mean, 1.19 max; sunset 1.60 / 3.27, where the long paths' λ⁻⁴
/// transmittance bends between the samples more than a linear factor follows. The bounds are
/// perceptual, not fitted: by day a mean under 1 (a just-noticeable difference) and no direction
/// past 2; at sunset twice that. The samples written straight into sRGB's primaries, the path
/// the conversion replaced, measure 3.4 and 3.6 there: they must stay at least twice as far, or
/// the reference has lost its power to tell the two apart.
#[test]
fn three_samples_hold_the_colour_of_the_5_nm_spectrum() {
    use skydome_harness::spectral::Colours;
    for (name, mean, max) in [("clear", 1.0, 2.0), ("sunset", 2.0, 4.0)] {
        let params = SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap();
        let colours = Colours::of(&params).unwrap().expect("a lit sky");
        let (ours, srgb) = (colours.conversion(), colours.as_srgb());
        eprintln!("{name}: {ours:?}, as sRGB {srgb:?}");
        assert!(ours.mean <= mean && ours.max <= max, "{name}: {ours:?}");
        assert!(srgb.mean >= 2.0 * ours.mean, "{name}: {srgb:?} vs {ours:?}");
    }
}
