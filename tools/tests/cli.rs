//! The `skydome` binary as a user runs it.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::process::{Command, Output};

fn skydome(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skydome"))
        .args(args)
        .output()
        .expect("run skydome")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn help_explains_every_flag() {
    let (out, _) = text(&skydome(&["bake", "--help"]));
    for flag in [
        "--preset",
        "--atmosphere",
        "--view-size",
        "--sun-size",
        "--format",
        "--out",
        "--repeat",
    ] {
        assert!(out.contains(flag), "bake --help lacks {flag}:\n{out}");
    }
    let (out, _) = text(&skydome(&["probe", "--help"]));
    for flag in [
        "--view-zenith",
        "--view-azimuth",
        "--sun-zenith",
        "--sun-azimuth",
        "--json",
        "--directions",
        "--no-reference",
        "--cache",
    ] {
        assert!(out.contains(flag), "probe --help lacks {flag}:\n{out}");
    }
}

#[test]
fn bad_arguments_fail_with_a_message_and_no_panic() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["bake", "--preset", "sunny", "--out", "x"],
            "unknown preset `sunny`",
        ),
        (&["bake", "--view-size", "3", "--out", "x"], "lut.view_size"),
        (&["bake", "--sun-size", "0", "--out", "x"], "lut.sun_size"),
        (
            &["bake", "--atmosphere", "/nonexistent.toml", "--out", "x"],
            "/nonexistent.toml",
        ),
        (
            &[
                "probe",
                "--view-zenith",
                "200",
                "--view-azimuth",
                "0",
                "--sun-zenith",
                "30",
            ],
            "--view-zenith 200",
        ),
        (
            &[
                "probe",
                "--view-zenith",
                "NaN",
                "--view-azimuth",
                "0",
                "--sun-zenith",
                "30",
            ],
            "--view-zenith NaN",
        ),
    ];
    for (args, want) in cases {
        let o = skydome(args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: `{err}` lacks `{want}`");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// Every kind of bad input a user can hand the binary, one run each: scene files (syntax, unknown
/// keys, wrong types, NaN and Inf, out of range, unreadable dates, invalid UTF-8, a folder, a
/// missing file) and arguments (sizes of 0, beyond the limit or malformed, angles, dates,
/// times, methods, counts, output paths that cannot be written). Each must fail with a non-zero
/// exit (1, or clap's 2 for malformed arguments), a message naming the input, no panic, and no
/// output file, not even a partial one.
#[test]
fn every_bad_input_fails_cleanly_and_writes_nothing() {
    let dir = common::temp_dir("bad-inputs");
    let scene = |name: &str, text: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let files = [
        (
            scene("syntax.toml", b"[atmosphere]\nmie_g = = 3\n"),
            "line 2",
        ),
        (
            scene("key.toml", b"[atmosphere]\nmie_gee = 0.8\n"),
            "mie_gee",
        ),
        (scene("table.toml", b"[atmosfere]\n"), "atmosfere"),
        (
            scene("type.toml", b"[atmosphere]\nmie_g = \"high\"\n"),
            "mie_g",
        ),
        (
            scene("nan.toml", b"[atmosphere]\nmie_g = nan\n"),
            "atmosphere.mie_g = NaN",
        ),
        (
            scene("inf.toml", b"[atmosphere]\nturbidity = inf\n"),
            "atmosphere.turbidity = inf",
        ),
        (
            scene("range.toml", b"[render.lut]\nview_size = 0\n"),
            "lut.view_size = 0",
        ),
        (
            scene("clouds.toml", b"[clouds.noise]\nsize = 3\n"),
            "clouds.noise.size = 3",
        ),
        (
            scene("date.toml", b"[sun]\ndate = \"yesterday\"\n"),
            "sun.date = yesterday",
        ),
        (scene("utf8.toml", b"\xff\xfe[atmosphere]\n"), "valid UTF-8"),
        (dir.display().to_string(), "cannot read parameter file"),
        ("/nonexistent.toml".into(), "/nonexistent.toml"),
    ];
    let out = dir.join("out.png").display().to_string();
    let out_dir = dir.join("luts").display().to_string();
    let mut cases: Vec<(Vec<String>, String)> = files
        .iter()
        .map(|(file, want)| {
            let args = ["render", "--atmosphere", file, "--out", &out];
            (args.map(String::from).to_vec(), want.to_string())
        })
        .collect();
    let args: &[(&[&str], &str)] = &[
        (&["render", "--size", "0x10"], "--size 0x10"),
        (&["render", "--size", "100000x10"], "--size 100000x10"),
        (&["render", "--size", "64"], "--size 64"),
        (&["render", "--size", "-4x4"], "-4"),
        (&["render", "--fov", "0"], "camera.fov = 0.0"),
        (&["render", "--look", "0,95"], "camera.elevation"),
        (&["render", "--look", "north"], "--look north"),
        (&["render", "--date", "tomorrow"], "sun.date = tomorrow"),
        (
            &["render", "--date", "2024-13-01T00:00:00Z"],
            "the month must be 1 to 12",
        ),
        (&["render", "--date", "2023-02-29T00:00:00Z"], "no such day"),
        (&["render", "--lat", "91"], "sun.latitude = 91.0"),
        (&["render", "--sun-zenith", "200"], "sun.zenith = 200.0"),
        (&["render", "--time", "NaN"], "--time NaN"),
        (&["render", "--method", "fast"], "method = fast"),
        (&["render", "--samples", "0"], "lut.samples = 0"),
        (&["render", "--format", "rgb8"], "rgb8"),
        (&["clouds", "--size", "0"], "clouds.noise.size = 0"),
        (&["clouds", "--octaves", "0"], "clouds.noise.octaves = 0"),
        (
            &["clouds", "--persistence", "0"],
            "clouds.noise.persistence = 0.0",
        ),
        (&["clouds", "--layer", "9"], "--layer 9"),
        (&["frametime", "--sizes", "0x0"], "--size 0x0"),
        (&["aerial", "--volumes", "7x3"], "render.aerial.size"),
        (&["aerial", "--volumes", "64"], "DIRECTIONSxSLICES"),
        (&["aerial", "--distance", "NaN"], "render.aerial.distance"),
        (&["soak", "--frames", "0"], "--frames"),
        (&["soak", "--size", "1x0"], "--size 1x0"),
        (
            &["bench", "--from", "/nonexistent.json"],
            "/nonexistent.json",
        ),
        (
            &["sun", "--date", "noon", "--lat", "0", "--lon", "0"],
            "noon",
        ),
        (
            &[
                "sun",
                "--date",
                "2024-06-21T12:00:00Z",
                "--lat",
                "0",
                "--lon",
                "200",
            ],
            "--lon 200",
        ),
    ];
    for (a, want) in args {
        let mut v: Vec<String> = a.iter().map(|s| s.to_string()).collect();
        if matches!(a[0], "render" | "clouds") {
            v.extend(["--out".into(), out.clone()]);
        }
        cases.push((v, want.to_string()));
    }
    for (a, want) in [
        (&["bake", "--view-size", "3"][..], "lut.view_size = 3"),
        (&["bake", "--twilight-size", "100000"], "twilight_size"),
        (&["bake", "--band-passes", "9"], "band_passes"),
        (&["bake", "--field-band", "9"], "field_band"),
        (&["bake", "--multiple-steps", "2"], "multiple_steps"),
        (&["bake", "--preset", "sunny"], "unknown preset `sunny`"),
    ] {
        let mut v: Vec<String> = a.iter().map(|s| s.to_string()).collect();
        v.extend(["--out".into(), out_dir.clone()]);
        cases.push((v, want.to_string()));
    }
    if common::gpu().is_some() {
        // Output paths that cannot be written: found only once the image is made.
        let no_dir = "/nonexistent-dir/x.png".to_string();
        cases.push((
            ["render", "--size", "8x8", "--out", &no_dir]
                .map(String::from)
                .to_vec(),
            format!("cannot write {no_dir}"),
        ));
        let exr = dir.display().to_string();
        cases.push((
            ["render", "--size", "8x8", "--out", &out, "--exr", &exr]
                .map(String::from)
                .to_vec(),
            format!("cannot write {exr}"),
        ));
    }
    for (args, want) in &cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = skydome(&a);
        let (_, err) = text(&o);
        assert!(
            matches!(o.status.code(), Some(1 | 2)),
            "{a:?}: {:?} {err}",
            o.status
        );
        assert!(err.contains(want.as_str()), "{a:?}: `{err}` lacks `{want}`");
        assert!(!err.contains("panicked"), "{a:?}: {err}");
        let partial = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| e.file_name().to_string_lossy().contains(".partial"));
        assert!(!partial, "{a:?} left a partial file in {}", dir.display());
        if !a.contains(&"--exr") {
            assert!(!Path::new(&out).exists(), "{a:?} wrote {out}");
        }
        assert!(!Path::new(&out_dir).exists(), "{a:?} wrote {out_dir}");
    }
    eprintln!(
        "{} bad inputs, each refused with a message naming it",
        cases.len()
    );
}

#[test]
fn bake_writes_luts_and_reports_both_timings() {
    if common::gpu().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("skydome-cli-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let o = skydome(&[
        "bake",
        "--preset",
        "hazy",
        "--view-size",
        "32",
        "--sun-size",
        "16",
        "--repeat",
        "2",
        "--out",
        d,
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(
        out.contains("GPU bake") && out.contains("CPU reference") && out.contains("CPU / GPU"),
        "{out}"
    );
    let luts = skydome::lut_file::read_luts(&dir).unwrap();
    assert_eq!(
        luts.atmosphere,
        skydome::preset::Preset::builtin("hazy").unwrap().atmosphere
    );
    assert_eq!((luts.settings.view_size, luts.settings.sun_size), (32, 16));
    // --no-reference times the GPU alone.
    let o = skydome(&[
        "bake",
        "--view-size",
        "32",
        "--sun-size",
        "16",
        "--repeat",
        "1",
        "--no-reference",
        "--out",
        d,
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(
        out.contains("GPU bake") && !out.contains("CPU reference"),
        "{out}"
    );
}

#[test]
fn probe_json_has_the_documented_shape_and_agrees() {
    if common::gpu().is_none() {
        return;
    }
    let o = skydome(&[
        "probe",
        "--method",
        "all",
        "--view-zenith",
        "70",
        "--view-azimuth",
        "90",
        "--sun-zenith",
        "50",
        "--sun-azimuth",
        "120",
        "--samples",
        "8",
        "--json",
        "--cache",
        &probe_cache(),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["params"]["atmosphere"]["mie_g"], 0.8);
    assert_eq!(v["reference"].as_array().map(Vec::len), Some(3));
    let methods = v["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["method"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "hoffman",
            "physical",
            "hoffman-pixel",
            "raymarch",
            "preetham",
            "hosek-wilkie"
        ]
    );
    for m in methods {
        for key in ["gpu", "cpu_mirror", "gpu_vs_mirror", "gpu_vs_reference"] {
            assert_eq!(
                m[key].as_array().map(Vec::len),
                Some(3),
                "{}.{key}",
                m["method"]
            );
        }
        // Every method on the GPU agrees with its own f64 mirror: the LUT methods to the
        // sampled-sky budget of tests/gpu_lut.rs (1 %), the per-pixel ones to f32 rounding.
        for c in 0..3 {
            let d = m["gpu_vs_mirror"][c].as_f64().unwrap();
            assert!(d < 0.01, "{} channel {c}: {d}", m["method"]);
        }
    }
    // By day the physical tier lies within 5 % of the reference, the Hoffman tier does not
    // (no multiple scattering, homogeneous layers): the tiers differ by a measured amount.
    let vs_ref = |i: usize| methods[i]["gpu_vs_reference"][1].as_f64().unwrap();
    assert!(vs_ref(1) < 0.05, "physical: {}", vs_ref(1));
    assert!(vs_ref(0) > 0.1, "hoffman: {}", vs_ref(0));
    // The same direction computed here from the library gives the Hoffman mirror's radiance
    // (to 1e-6: the probe's ray comes from an f32 camera matrix, 1e-7 rad off).
    let want = skydome::model::hoffman::Hoffman::new(&Default::default()).sample(
        skydome::model::geometry::direction(70f64.to_radians(), 90f64.to_radians()),
        skydome::model::geometry::direction(50f64.to_radians(), 120f64.to_radians()),
    );
    approx::assert_relative_eq!(
        methods[0]["cpu_mirror"][2].as_f64().unwrap(),
        want.radiance[2],
        max_relative = 1e-6
    );
}

/// The probe tests' reference cache: kept between runs and backends (the model takes a minute).
fn probe_cache() -> String {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("probe-reference-cache")
        .display()
        .to_string()
}

#[test]
fn probe_answers_many_directions_per_call_from_a_cached_reference() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("probe-many");
    // Both line forms, a comment and a blank line; 24 directions on both sides of the horizon.
    let mut list = String::from("# view zenith, view azimuth, sun zenith, sun azimuth\n\n");
    for i in 0..24 {
        let (vz, va, sz) = (
            5.0 + 7.0 * f64::from(i),
            15.0 * f64::from(i),
            10.0 + 3.5 * f64::from(i),
        );
        if i % 2 == 0 {
            list.push_str(&format!("{vz} {va} {sz} 120\n"));
        } else {
            list.push_str(&format!(
                "{{\"view_zenith\": {vz}, \"view_azimuth\": {va}, \"sun_zenith\": {sz}}}\n"
            ));
        }
    }
    let file = dir.join("directions.txt");
    std::fs::write(&file, &list).unwrap();
    let path = file.display().to_string();
    let cache = probe_cache();
    let run = |extra: &[&str]| {
        let mut args = vec!["probe", "--directions", &path, "--cache", &cache];
        args.extend_from_slice(extra);
        let o = skydome(&args);
        let (out, err) = text(&o);
        assert!(o.status.success(), "{err}");
        out.lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
            .collect::<Vec<_>>()
    };
    let bare = run(&["--no-reference"]);
    assert_eq!(bare.len(), 24);
    assert!(bare.iter().all(|v| v["reference"].is_null()));
    let first = run(&[]);
    let models = std::fs::read_dir(&cache)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().starts_with("reference-model-")
        })
        .count();
    assert!(models >= 1, "the reference model is cached in {cache}");
    let second = run(&[]);
    assert_eq!(first, second, "the cached reference gives the same answers");
    for (i, (v, b)) in first.iter().zip(&bare).enumerate() {
        assert_eq!(v["view_zenith"].as_f64(), Some(5.0 + 7.0 * i as f64));
        let sun_azimuth = if i % 2 == 0 { 120.0 } else { 180.0 };
        assert_eq!(v["sun_azimuth"].as_f64(), Some(sun_azimuth));
        // The same GPU and mirror values with or without the reference beside them.
        assert_eq!(v["methods"][0]["gpu"], b["methods"][0]["gpu"]);
        for c in 0..3 {
            // The Hoffman LUTs against their f64 mirror: the sampled-sky budget of
            // tests/gpu_lut.rs (1 %).
            let d = v["methods"][0]["gpu_vs_mirror"][c].as_f64().unwrap();
            assert!(d < 0.01, "direction {i} channel {c}: {d}");
            assert!(v["reference"][c].as_f64().unwrap() > 0.0);
        }
    }
    // The full multiple-scattering reference beside it: the same reference but for its
    // multiple scattering, which by day is a few to 30 % of the sky; 400 paths per channel
    // leave a standard error of a few percent of that part.
    std::fs::write(&file, "60 150 30 180\n80 0 70 180\n").unwrap();
    for v in run(&["--paths", "400"]) {
        for c in 0..3 {
            let full = v["full_reference"][c].as_f64().unwrap();
            let reference = v["reference"][c].as_f64().unwrap();
            let se = v["full_reference_std_error"][c].as_f64().unwrap();
            assert!((full / reference - 1.0).abs() < 0.3, "{v}");
            assert!(se > 0.0 && se < 0.05 * full, "{v}");
            let e = v["methods"][0]["gpu_vs_full_reference"][c]
                .as_f64()
                .unwrap();
            assert!(e.is_finite(), "{v}");
        }
    }
    // A bad line names the file and the line.
    std::fs::write(&file, "10 20 30\n10 20\n").unwrap();
    let o = skydome(&["probe", "--directions", &path, "--no-reference"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("line 2") && err.contains("directions.txt"),
        "{err}"
    );
}

#[test]
fn no_adapter_gives_the_install_hint() {
    // No Metal on Linux (and not compiled in): an empty adapter list, as on a bare machine.
    let o = Command::new(env!("CARGO_BIN_EXE_skydome"))
        .args(["bake", "--out", "unused"])
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap();
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no GPU adapter found") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!std::path::Path::new("unused").exists());
    // The CPU paths need no adapter.
    let dir = common::temp_dir("no-adapter");
    let (sky, clouds) = (dir.join("sky.png"), dir.join("clouds.png"));
    for args in [
        &[
            "render",
            "--cpu",
            "--size",
            "16x8",
            "--out",
            sky.to_str().unwrap(),
        ][..],
        &[
            "clouds",
            "--cpu",
            "--size",
            "64",
            "--out",
            clouds.to_str().unwrap(),
        ],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_skydome"))
            .args(args)
            .env("WGPU_BACKEND", "metal")
            .output()
            .unwrap();
        let (out, err) = text(&o);
        assert!(o.status.success(), "{args:?}: {out}{err}");
    }
    assert_eq!(image::open(&sky).unwrap().to_rgb8().dimensions(), (16, 8));
    assert_eq!(
        image::open(&clouds).unwrap().to_luma8().dimensions(),
        (64, 64)
    );
}

#[test]
fn clouds_writes_a_png_and_reports_both_timings() {
    if common::gpu().is_none() {
        return;
    }
    let out = std::env::temp_dir().join(format!("skydome-clouds-{}.png", std::process::id()));
    let o = skydome(&[
        "clouds",
        "--size",
        "64",
        "--octaves",
        "12",
        "--interp",
        "cubic",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (text_out, err) = text(&o);
    assert!(o.status.success(), "{text_out}{err}");
    for want in [
        "GPU bake",
        "CPU mirror",
        "CPU / GPU",
        "4 of 12 octaves (capped",
    ] {
        assert!(text_out.contains(want), "lacks `{want}`:\n{text_out}");
    }
    let png = image::open(&out).unwrap().to_luma8();
    assert_eq!(png.dimensions(), (64, 64));
    let o = skydome(&["clouds", "--layer", "4", "--out", out.to_str().unwrap()]);
    assert!(
        text(&o).1.contains("--layer 4 is out of range"),
        "{}",
        text(&o).1
    );
    let o = skydome(&[
        "clouds",
        "--persistence",
        "NaN",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        text(&o).1.contains("clouds.noise.persistence"),
        "{}",
        text(&o).1
    );
}

#[test]
fn clouds_match_their_cpu_twin_within_one_step() {
    // The shaped, mixed layers at the default rgba16float storage: the CPU mirror stores its
    // layers rounded as the device rounds f16 (found by the tool), so the two PNGs differ only
    // where the GPU's f32 noise and the mirror's straddle an f16 boundary: 1/255 at most.
    if common::gpu().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("skydome-twins-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = |cpu: bool| {
        let out = dir.join(if cpu { "cpu.png" } else { "gpu.png" });
        let mut args = vec!["clouds", "--size", "256", "--seed", "3", "--out"];
        args.push(out.to_str().unwrap());
        if cpu {
            args.push("--cpu");
        }
        let o = skydome(&args);
        assert!(o.status.success(), "{}", text(&o).1);
        image::open(&out).unwrap().to_luma8()
    };
    let (gpu, cpu) = (png(false), png(true));
    let worst = gpu
        .pixels()
        .zip(cpu.pixels())
        .map(|(a, b)| a.0[0].abs_diff(b.0[0]))
        .max()
        .unwrap();
    assert!(worst <= 1, "GPU and --cpu clouds differ by {worst}/255");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sun_prints_published_positions_as_json() {
    let o = skydome(&[
        "sun",
        "--date",
        "2003-10-17T12:30:30-07:00",
        "--lat",
        "39.742476",
        "--lon",
        "-105.1786",
        "--json",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // NREL SPA's example without refraction (tests/astro.rs): 50.1279°, 194.34°.
    assert!(
        (v["sun"]["zenith"].as_f64().unwrap() - 50.1279).abs() < 0.02,
        "{out}"
    );
    assert!(
        (v["sun"]["azimuth"].as_f64().unwrap() - 194.34024).abs() < 0.02,
        "{out}"
    );
    let o = skydome(&[
        "sun",
        "--date",
        "2024-02-30T10:00",
        "--lat",
        "0",
        "--lon",
        "0",
    ]);
    assert!(text(&o).1.contains("no such day"), "{}", text(&o).1);
}

#[test]
fn render_writes_png_and_exr_and_rejects_bad_views() {
    if common::gpu().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("skydome-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (png, exr) = (dir.join("s.png"), dir.join("s.exr"));
    let o = skydome(&[
        "render",
        "--preset",
        "sunset",
        "--size",
        "64x32",
        "--look",
        "265,5",
        "--out",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert_eq!(image::open(&png).unwrap().to_rgb8().dimensions(), (64, 32));
    assert!(std::fs::metadata(&exr).unwrap().len() > 1000);
    for (args, want) in [
        (
            &["render", "--size", "0x10", "--out", "x.png"][..],
            "--size 0x10",
        ),
        (
            &["render", "--look", "north", "--out", "x.png"][..],
            "--look north",
        ),
        (
            &["render", "--look", "0,95", "--out", "x.png"][..],
            "camera.elevation",
        ),
        (
            &["render", "--date", "tomorrow", "--out", "x.png"][..],
            "tomorrow",
        ),
    ] {
        let o = skydome(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert!(text(&o).1.contains(want), "{args:?}: {}", text(&o).1);
    }
}

#[test]
fn bench_quick_writes_well_formed_tables_and_charts() {
    if common::gpu().is_none() {
        return;
    }
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench-quick");
    let cache = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("reference-cache");
    let o = skydome(&[
        "bench",
        "--quick",
        "--out",
        dir.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("pareto") && out.contains("noise 0.9"), "{out}");
    // JSON: the table Quality::Auto reads, every row measured on every scene.
    let json = std::fs::read_to_string(dir.join("bench.json")).unwrap();
    let table: skydome::quality::BenchTable = serde_json::from_str(&json).unwrap();
    assert!(
        table.quick && table.rows.len() >= 10,
        "{} rows",
        table.rows.len()
    );
    for row in &table.rows {
        assert_eq!(row.scenes.len(), 3, "{}", row.label);
        assert!(
            row.frame_ms > 0.0 && row.error.rel_rmse.is_finite(),
            "{row:?}"
        );
        assert_eq!(row.error.invalid, 0, "{}", row.label);
    }
    assert_eq!(table.peers.len(), 3);
    // CSV: a header and one line per row, each with the header's field count.
    let csv = std::fs::read_to_string(dir.join("bench.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    let fields = lines[0].split(',').count();
    assert_eq!(lines.len(), table.rows.len() + 1);
    assert!(
        lines.iter().all(|l| l.split(',').count() == fields),
        "{csv}"
    );
    assert!(
        lines[1..].iter().any(|l| l.ends_with(",true")),
        "a Pareto front"
    );
    // Charts: PNGs that decode and are not blank, SVGs with drawn points and real text.
    for name in ["pareto", "bake"] {
        let img = image::open(dir.join(format!("{name}.png")))
            .unwrap()
            .to_rgb8();
        assert_eq!(img.dimensions(), (960, 600));
        let inked = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
        assert!(inked > 5000, "{name}.png has {inked} non-white pixels");
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(
            svg.matches("<circle").count() >= 5 && svg.contains("<text"),
            "{name}.svg"
        );
    }
}

#[test]
fn soak_reports_no_validation_errors() {
    if common::gpu().is_none() {
        return;
    }
    // 130 frames: two atmospheres, a cloud seed, two methods (hoffman, physical), the moon.
    let o = skydome(&["soak", "--frames", "130", "--size", "64x36"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}\n{out}");
    assert!(
        out.contains("validation errors: 0 uncaptured, 0 failed frames"),
        "{out}"
    );
    assert!(
        out.contains("LUT re-bakes") && out.contains("host memory"),
        "{out}"
    );
}

#[test]
fn frametime_rebake_times_host_frames_with_and_without_a_change() {
    if common::gpu().is_none() {
        return;
    }
    let o = skydome(&["frametime", "--sizes", "64x32", "--frames", "2", "--rebake"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let line = |what: &str| {
        out.lines()
            .find(|l| l.contains("host frame") && l.contains(what))
            .unwrap_or_else(|| panic!("no host-frame line for {what}: {out}"))
            .to_string()
    };
    for what in ["no change", "LUTs re-baked"] {
        let l = line(what);
        // "render thread X ms, done after Y ms": the GPU finishes after the thread submits.
        let ms = |key: &str| -> f64 {
            let rest = &l[l.find(key).unwrap() + key.len()..];
            rest.split_whitespace().next().unwrap().parse().unwrap()
        };
        let (thread, done) = (ms("render thread "), ms("done after "));
        assert!(thread > 0.0 && done >= thread, "{l}");
    }
}

#[test]
fn measured_draws_real_skies_and_prints_their_colour_and_radiance_errors() {
    if common::gpu().is_none() {
        return;
    }
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/measured-skies");
    let noon = data.join("2013-05-27_1200.json");
    let dawn = data.join("2013-09-24_0750.json");
    let o = skydome(&[
        "measured",
        "--json",
        noon.to_str().unwrap(),
        dawn.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let rows: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let row = |capture: &str, name: &str| -> &serde_json::Value {
        rows.iter()
            .find(|r| r["capture"] == capture && r["row"] == name)
            .unwrap_or_else(|| panic!("no {name} row for {capture}:\n{out}"))
    };
    let de = |v: &serde_json::Value| {
        v.get("figures")
            .unwrap_or(v)
            .get("delta_e_mean")
            .and_then(serde_json::Value::as_f64)
            .unwrap()
    };
    for capture in ["2013-05-27_1200", "2013-09-24_0750"] {
        for name in [
            "samples",
            "samples as sRGB",
            "physical",
            "hoffman",
            "preetham",
            "hosek-wilkie",
        ] {
            eprintln!(
                "{capture} {name}: mean ΔE2000 {:.2}",
                de(row(capture, name))
            );
        }
    }
    // The conversion alone, on the sky's own samples against its whole spectrum (f64, no GPU:
    // these figures are exact, the bounds leave their last digit). At noon it is a third of
    // the error of writing the samples into sRGB (measured 1.83 against 6.09); at dawn, with
    // the Chappuis band's dip at 600 nm between two samples, measured 4.09 against 2.98.
    let noon_samples = de(row("2013-05-27_1200", "samples"));
    assert!(noon_samples < 1.9, "{noon_samples}");
    assert!(noon_samples < de(row("2013-05-27_1200", "samples as sRGB")) / 3.0);
    assert!(de(row("2013-09-24_0750", "samples")) < 4.2);
    // The physical tier through the drawn path, with the clear preset's aerosol (turbidity
    // 1.04, which makes the noon sky too blue: 680 nm is 35 % low) and ground. Measured 3.59
    // at noon and 3.01 at dawn; the bounds hold those within the f16 target's and the LUTs'
    // noise (ΔE 0.05); with the air as measured and the aerosol fitted to each capture it
    // meets the goal of 3 (tests/measured_skies.rs).
    let physical = row("2013-05-27_1200", "physical");
    assert!(de(physical) < 3.7, "{physical}");
    assert!(de(row("2013-09-24_0750", "physical")) < 3.1);
    // Its radiance: measured 26.5 % mean |relative error| at noon, its level 1.092 (the model is
    // 8 % too dark under May's sun, 2.6 % under the mean distance's), the shape error after
    // it 26 %.
    let f = &physical["figures"];
    let mean = f["mean_abs_rel"].as_f64().unwrap();
    assert!((0.22..0.30).contains(&mean), "{f}");
    assert!((1.0..1.15).contains(&f["level"].as_f64().unwrap()), "{f}");
    // An aerosol that is neither a type nor three numbers is refused with the types listed,
    // and one out of range by its field.
    let o = skydome(&["measured", "--aerosol", "volcanic", noon.to_str().unwrap()]);
    let (_, err) = text(&o);
    assert!(
        !o.status.success() && err.contains("volcanic") && err.contains("maritime-clean"),
        "{err}"
    );
    let o = skydome(&[
        "measured",
        "--aerosol",
        "0.1,1.3,1.5",
        noon.to_str().unwrap(),
    ]);
    let (_, err) = text(&o);
    assert!(
        !o.status.success() && err.contains("aerosol.single_scattering_albedo"),
        "{err}"
    );
    // A missing file is refused by name.
    let o = skydome(&["measured", "no-such-capture.json"]);
    let (_, err) = text(&o);
    assert!(
        !o.status.success() && err.contains("no-such-capture.json"),
        "{err}"
    );
}
