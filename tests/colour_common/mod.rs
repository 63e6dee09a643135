//! What tests/colour.rs (the GPU's light) and tests/colour_model.rs (the f64 model's colours)
//! share: the scene and the CIELAB they judge in.
#![allow(dead_code)] // each of the two uses a different part of this module

/// A preset with its method fixed and the sun at `sun_zenith`° (no date), for the colour tests.
pub fn colour_scene(
    name: &str,
    method: skydome::lut::Method,
    sun_zenith: f64,
) -> skydome::SkyParams {
    let mut preset = skydome::preset::Preset::builtin(name).unwrap();
    preset.render.lut.method = method;
    preset.render.quality = skydome::quality::Quality::Fixed;
    preset.sun.date = None;
    preset.sun.zenith = sun_zenith;
    skydome::SkyParams::from_preset(&preset).unwrap()
}

/// CIELAB of a linear sRGB colour, against a white of its own luminance's scale.
pub fn lab_of(rgb: [f64; 3], white_y: f64) -> [f64; 3] {
    use skydome::colour::{lab, D65_WHITE, SRGB_TO_XYZ};
    lab(
        SRGB_TO_XYZ * glam::DVec3::from_array(rgb),
        D65_WHITE * white_y,
    )
}
