//! LUT files: round trip, every kind of bad file, and the freshness of the baked `luts/`.

mod common;

use std::path::Path;

use common::temp_dir;

use exr::prelude::*;
use skydome::atmosphere::Atmosphere;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutKind, LutSettings};
use skydome::lut_file::{read_lut, read_luts, write_luts};
use skydome::preset::Preset;

fn small() -> LutSettings {
    LutSettings {
        view_size: 16,
        sun_size: 8,
        ..LutSettings::default()
    }
}

fn write_reference(dir: &Path) -> Atmosphere {
    let atm = Atmosphere::default();
    write_luts(dir, &bake_reference(&atm, &small()), &atm, &small()).unwrap();
    atm
}

#[test]
fn round_trip_is_exact() {
    let dir = temp_dir("roundtrip");
    let atm = Atmosphere {
        turbidity: Some(3.0),
        viewer_altitude: 250.0,
        ..Atmosphere::default()
    };
    let data = bake_reference(&atm, &small());
    write_luts(&dir, &data, &atm, &small()).unwrap();
    let back = read_luts(&dir).unwrap();
    // f32 in, f32 out, lossless compression: bit for bit.
    assert_eq!(back.data, data);
    assert_eq!(back.atmosphere, atm);
    assert_eq!(back.settings, small());
    for kind in LutKind::ALL {
        assert!(dir.join(format!("{}.png", kind.name())).is_file());
    }
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2 * LutKind::ALL.len(), "{names:?}");
}

fn error_of(path: &Path, kind: LutKind) -> String {
    read_lut(path, kind)
        .map(|_| panic!("accepted {}", path.display()))
        .unwrap_err()
        .to_string()
}

/// Writes an RGB EXR with an arbitrary `skydome` header (or none).
fn write_exr(path: &Path, width: usize, height: usize, header: Option<&str>, value: f32) {
    let mut attributes = LayerAttributes::named("x");
    if let Some(h) = header {
        attributes.other.insert(
            Text::from("skydome"),
            exr::meta::attribute::AttributeValue::Text(Text::from(h)),
        );
    }
    let layer = Layer::new(
        (width, height),
        attributes,
        Encoding::SMALL_LOSSLESS,
        SpecificChannels::rgb(|_| (value, value, value)),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

fn header_json(dir: &Path, kind: LutKind) -> serde_json::Value {
    let (head, _) = read_lut(&dir.join(format!("{}.exr", kind.name())), kind).unwrap();
    serde_json::to_value(head).unwrap()
}

#[test]
fn bad_files_are_rejected_with_the_reason() {
    let dir = temp_dir("bad");
    write_reference(&dir);
    let kind = LutKind::InscatterMie;
    let good = dir.join("inscatter_mie.exr");
    let bad = dir.join("bad.exr");

    assert!(error_of(&dir.join("missing.exr"), kind).contains("no such file"));

    std::fs::write(&bad, "not an exr").unwrap();
    assert!(error_of(&bad, kind).contains("not a readable OpenEXR"));

    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&bad, &bytes[..bytes.len() / 2]).unwrap();
    assert!(error_of(&bad, kind).contains("not a readable OpenEXR"));

    write_exr(&bad, 16, 8, None, 1.0);
    assert!(error_of(&bad, kind).contains("not a LUT written by `skydome bake`"));

    write_exr(&bad, 16, 8, Some("{not json"), 1.0);
    assert!(error_of(&bad, kind).contains("header is malformed"));

    let mut head = header_json(&dir, kind);
    head["version"] = 99.into();
    write_exr(&bad, 16, 8, Some(&head.to_string()), 1.0);
    let msg = error_of(&bad, kind);
    assert!(
        msg.contains("version 99") && msg.contains("re-bake"),
        "{msg}"
    );

    let head = header_json(&dir, kind);
    write_exr(&bad, 16, 8, Some(&head.to_string()), 1.0);
    let msg = error_of(&bad, LutKind::InscatterRayleigh);
    assert!(
        msg.contains("holds the `inscatter_mie` LUT, expected `inscatter_rayleigh`"),
        "{msg}"
    );

    // Wrong channels: a luminance-only image with a valid header.
    let mut attributes = LayerAttributes::named("y");
    attributes.other.insert(
        Text::from("skydome"),
        exr::meta::attribute::AttributeValue::Text(Text::from(head.to_string().as_str())),
    );
    let y = SpecificChannels::build()
        .with_channel("Y")
        .with_pixel_fn(|_| (1.0f32,));
    Image::from_layer(Layer::new((16, 8), attributes, Encoding::SMALL_LOSSLESS, y))
        .write()
        .to_file(&bad)
        .unwrap();
    assert!(error_of(&bad, kind).contains("with R, G and B channels"));

    // A header whose settings are out of range, consistent with itself.
    let mut huge = head.clone();
    huge["settings"]["view_size"] = 1_000_000.into();
    write_exr(&bad, 16, 8, Some(&huge.to_string()), 1.0);
    assert!(error_of(&bad, kind).contains("settings are invalid: lut.view_size = 1000000"));

    write_exr(&bad, 15, 8, Some(&head.to_string()), 1.0);
    assert!(error_of(&bad, kind).contains("is 15x8 texels, its header says 16x8"));

    write_exr(&bad, 16, 8, Some(&head.to_string()), f32::NAN);
    assert!(error_of(&bad, kind).contains("finite and non-negative"));

    let mut head = header_json(&dir, kind);
    head["mapping"]["mu_horizon"] = 0.5.into();
    write_exr(&bad, 16, 8, Some(&head.to_string()), 1.0);
    assert!(error_of(&bad, kind).contains("do not follow from its settings"));

    let mut head = header_json(&dir, kind);
    head["atmosphere"]["mie_g"] = 2.0.into();
    write_exr(&bad, 16, 8, Some(&head.to_string()), 1.0);
    assert!(error_of(&bad, kind).contains("atmosphere.mie_g"));
}

#[test]
fn a_folder_mixing_two_bakes_is_rejected() {
    let a = temp_dir("mix-a");
    let b = temp_dir("mix-b");
    write_reference(&a);
    let other = Atmosphere {
        mie_g: 0.5,
        ..Atmosphere::default()
    };
    write_luts(&b, &bake_reference(&other, &small()), &other, &small()).unwrap();
    std::fs::copy(b.join("inscatter_mie.exr"), a.join("inscatter_mie.exr")).unwrap();
    let msg = read_luts(&a).unwrap_err().to_string();
    assert!(msg.contains("mixes two bakes"), "{msg}");
}

#[test]
fn baked_luts_in_the_repository_are_fresh() {
    let regenerate = "cargo run --release -- bake --preset clear --out luts/clear";
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("luts/clear");
    let luts = read_luts(&dir)
        .unwrap_or_else(|e| panic!("luts/clear cannot be read ({e}); regenerate: {regenerate}"));
    let preset = Preset::builtin("clear").unwrap();
    assert!(
        luts.atmosphere == preset.atmosphere && luts.settings == LutSettings::default(),
        "luts/clear was baked from other parameters or settings than presets/clear.toml \
         and LutSettings::default(); regenerate: {regenerate}"
    );
    // They were baked on a GPU: equal to the f64 reference within the f32 budget of
    // tests/gpu_lut.rs (2e-5; texels under 1e-30 are denormal noise).
    let want = bake_reference(&preset.atmosphere, &luts.settings);
    for (got, want) in luts.data.images.iter().zip(&want.images) {
        for (g, w) in got.texels.iter().zip(&want.texels) {
            for c in 0..3 {
                let (g, w) = (f64::from(g[c]), f64::from(w[c]));
                let e = (g - w).abs() / w.abs().max(1e-30);
                assert!(
                    e < 2e-5,
                    "luts/clear differs from the model by {e:.2e}; regenerate: {regenerate}"
                );
            }
        }
    }
}
