//! Bad parameter files give errors that name the file, the field and what is allowed.

use skydome::preset::Preset;

fn error_of(toml: &str) -> String {
    Preset::from_toml(toml, "test.toml")
        .map(|_| panic!("accepted:\n{toml}"))
        .unwrap_err()
        .to_string()
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "`{msg}` does not mention `{p}`");
    }
}

#[test]
fn syntax_errors_give_line_and_column() {
    let msg = error_of("[atmosphere]\nmie_g = 0.8\nrayleigh_scale_height = = 3\n");
    assert_mentions(&msg, &["test.toml", "line 3", "column"]);
}

#[test]
fn unknown_keys_and_tables_are_rejected_by_name() {
    assert_mentions(
        &error_of("[atmosphere]\nmie_gee = 0.8\n"),
        &["mie_gee", "mie_g"],
    );
    assert_mentions(&error_of("[atmosfere]\n"), &["atmosfere"]);
    // Where the ground's albedo was before it lit the air: the error says where it went.
    assert_mentions(
        &error_of("[render]\nground_albedo = [0.1, 0.1, 0.1]\n"),
        &["ground_albedo", "[atmosphere]"],
    );
}

#[test]
fn wrong_types_are_rejected() {
    assert_mentions(&error_of("[atmosphere]\nmie_g = \"high\"\n"), &["mie_g"]);
    assert_mentions(
        &error_of("[atmosphere]\nmie_scattering = [1e-6, 2e-6]\n"),
        &["mie_scattering", "three numbers"],
    );
}

#[test]
fn out_of_range_values_name_field_value_and_range() {
    let cases: &[(&str, &[&str])] = &[
        ("mie_g = 1.0", &["atmosphere.mie_g", "1.0", "0.9999"]),
        ("mie_g = -1.5", &["atmosphere.mie_g", "-1.5"]),
        ("mie_g = nan", &["atmosphere.mie_g", "NaN"]),
        ("mie_g2 = -1.2", &["atmosphere.mie_g2", "-1.2", "0.9999"]),
        (
            "mie_g2_share = 1.5",
            &["atmosphere.mie_g2_share", "1.5", "0 <= x <= 1"],
        ),
        (
            "rayleigh_scattering = [5e-6, -1e-6, 3e-5]",
            &["rayleigh_scattering[1]", "-1e-6"],
        ),
        ("mie_absorption = inf", &["mie_absorption[0]", "inf"]),
        ("ozone_column = 2000.0", &["ozone_column", "Dobson"]),
        (
            "surface_pressure = 101325.0",
            &["atmosphere.surface_pressure", "101325", "hPa"],
        ),
        (
            "ground_albedo = [0.1, 1.5, 0.1]",
            &["atmosphere.ground_albedo[1]", "1.5", "0 <= x <= 1"],
        ),
        (
            "rayleigh_scale_height = 0.0",
            &["rayleigh_scale_height", "1 <= x"],
        ),
        ("mie_scale_height = 90000.0", &["mie_scale_height", "60000"]),
        (
            "atmosphere_radius = 6000000.0",
            &["atmosphere_radius", "planet_radius <"],
        ),
        ("viewer_altitude = -5.0", &["viewer_altitude", "-5.0"]),
        ("turbidity = 0.5", &["turbidity", "1 <= T <= 32"]),
        ("sun_angular_radius = 0.0", &["sun_angular_radius"]),
        ("sun_irradiance = -1.0", &["sun_irradiance[0]"]),
        ("planet_radius = 10.0", &["planet_radius"]),
    ];
    for (line, parts) in cases {
        let msg = error_of(&format!("[atmosphere]\n{line}\n"));
        assert_mentions(&msg, parts);
        assert!(msg.starts_with("test.toml"), "{msg}");
    }
}

#[test]
fn phase_mode_names_its_choices() {
    assert_mentions(
        &error_of("[atmosphere]\nphase = \"exact\"\n"),
        &["phase", "normalized", "paper"],
    );
}

#[test]
fn files_and_presets_that_do_not_exist() {
    let msg = Preset::load(std::path::Path::new("/nonexistent/x.toml"))
        .unwrap_err()
        .to_string();
    assert_mentions(&msg, &["/nonexistent/x.toml"]);
    let msg = Preset::builtin("sunny").unwrap_err().to_string();
    assert_mentions(&msg, &["sunny", "clear", "hazy"]);
}

#[test]
fn a_partial_file_takes_the_defaults() {
    let p = Preset::from_toml("[atmosphere]\nmie_g = 0.7\n", "t").unwrap();
    assert_eq!(p.atmosphere.mie_g, 0.7);
    assert_eq!(p.atmosphere.planet_radius, 6_360_000.0);
    assert_eq!(Preset::from_toml("", "t").unwrap(), Preset::default());
}

#[test]
fn method_and_quality_parse_as_documented() {
    use skydome::lut::Method;
    use skydome::quality::Quality;
    let text = "[render]\nquality = { auto = { max_error = 0.05 } }\n\n\
                [render.lut]\nmethod = \"physical\"\ntwilight_size = 24\n";
    let p = Preset::from_toml(text, "t").unwrap();
    assert_eq!(p.render.quality, Quality::Auto { max_error: 0.05 });
    assert_eq!(p.render.lut.method, Method::Physical);
    assert_eq!(p.render.lut.twilight_size, 24);
    let fixed = Preset::from_toml("[render]\nquality = \"fixed\"\n", "t").unwrap();
    assert_eq!(fixed.render.quality, Quality::Fixed);
    // The default is the budget; a file that names a method and no quality draws that method,
    // as it did before the budget was the default.
    let default = Preset::from_toml("[render]\nexposure_ev = 0.0\n", "t").unwrap();
    assert_eq!(
        default.render.quality,
        Quality::Auto {
            max_error: Quality::DEFAULT_BUDGET
        }
    );
    let named = Preset::from_toml("[render.lut]\nmethod = \"preetham\"\n", "t").unwrap();
    assert_eq!(named.render.quality, Quality::Fixed);
    assert_eq!(named.render.lut.method, Method::Preetham);
    // A budget out of range and an unknown method name the field and what is allowed.
    let bad = Preset::from_toml("[render]\nquality = { auto = { max_error = -1.0 } }\n", "t");
    let msg = bad.unwrap_err().to_string();
    assert!(msg.contains("max_error") && msg.contains("1e-6"), "{msg}");
    let bad = Preset::from_toml("[render.lut]\nmethod = \"bruneton\"\n", "t");
    let msg = bad.unwrap_err().to_string();
    assert!(msg.contains("method") && msg.contains("physical"), "{msg}");
}

#[test]
fn a_light_field_wider_than_the_device_is_refused_by_its_field() {
    // The haze's field (band 8): 46 tiles of the Ψ table's 64 texels, 2944 wide. A device of
    // 8192 takes it, one of 2048 does not; band 6 (29 tiles, 1856) fits both, and a field no
    // band pass writes needs no table. (8 azimuth slices keep the sky LUTs' 160 × 8 rows within
    // 2048.)
    use skydome::lut::{LutSettings, Method};
    let haze = LutSettings {
        method: Method::Physical,
        azimuth_size: 8,
        ..LutSettings::default()
    }
    .haze_field();
    assert!(haze.validate(8192).is_ok());
    let msg = haze.validate(2048).unwrap_err().to_string();
    assert_mentions(&msg, &["lut.field_band", "8", "2048"]);
    let band_6 = LutSettings {
        field_band: 6,
        ..haze
    };
    assert!(band_6.validate(2048).is_ok());
    let no_passes = LutSettings {
        band_passes: 0,
        ..haze
    };
    assert!(no_passes.validate(2048).is_ok());
}
