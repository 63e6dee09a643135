//! The browser build in a real browser: `web/dist` (built by `web/build.sh`) served on
//! 127.0.0.1, loaded in headless Chromium with WebGPU on SwiftShader (`web/test/drive.mjs`
//! drives it). From the page: the adapter is WebGPU, the bakes ran, the canvas agrees with the
//! native CPU reference of the same scene, and bad values typed into the controls are refused by
//! name while the sky keeps drawing. It prints the browser's bake and frame times beside the
//! native adapter's for the same scene, size and protocol (figures, not assertions).
//!
//! It needs `web/dist`, Node.js with `web/test/node_modules` (`npm ci` there) and Chromium; when
//! one is missing it skips loudly, unless `SKYDOME_REQUIRE_BROWSER` is set (as `.ci/run` sets
//! it), which makes it a failure.
//!
//! `SKYDOME_REQUIRE_BROWSER=1 cargo test -p skydome-web --test browser -- --nocapture`

#[path = "../../tests/common/mod.rs"]
mod common;

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde_json::Value;
use skydome::cpu::render_cpu;
use skydome::metrics::psnr_rgba8;
use skydome::preset::Preset;
use skydome::{Camera, SkyParams, SkyRenderer, SkyTarget};
use skydome_harness::headless::{time_frames, update};

/// The scene both sides render: the clear preset, the camera and time of tests/render.rs.
const CAMERA: Camera = Camera {
    azimuth: 180.0,
    elevation: 20.0,
    fov_y: 70.0,
    width: 160,
    height: 90,
};
const TIME: f64 = 12.5;
/// The sizes the figures are measured at: the test's, and the paper's 640×480.
const SIZES: &str = "160x90,640x480";

/// Bad values typed into the page's controls, and the field each message must name.
const BAD_INPUT: &[(&[(&str, &str)], &str)] = &[
    (&[("sun-zenith", "NaN")], "sun.zenith"),
    (&[("turbidity", "")], "atmosphere.turbidity"),
    (&[("cover", "1e9")], "clouds.cover"),
    (&[("exposure", "-Infinity")], "render.exposure_ev"),
    (&[("sun-azimuth", "east")], "sun.azimuth"),
    (&[("turbidity", "0.5")], "atmosphere.turbidity"),
    (
        &[("date", "2024-02-30T12:00:00Z"), ("sun-mode", "date")],
        "sun.date",
    ),
    // Zone offsets that are not digits: once NaN passed and was refused as `sun.zenith`.
    (
        &[("date", "2024-06-21T10:00:00+NaN"), ("sun-mode", "date")],
        "sun.date",
    ),
    (
        &[("date", "2024-06-21T10:00:00+-5"), ("sun-mode", "date")],
        "sun.date",
    ),
    (
        &[("date", "2024-06-21T10:00:00+05:-30"), ("sun-mode", "date")],
        "sun.date",
    ),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// What is missing to run the test, if anything.
fn missing(root: &Path) -> Option<String> {
    let chromium =
        std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/lib/chromium/chromium".into());
    if !root.join("web/dist/skydome_web_bg.wasm").exists() {
        return Some("web/dist is not built: run web/build.sh".into());
    }
    if !root.join("web/test/node_modules/playwright-core").exists() {
        return Some("web/test/node_modules is missing: run `npm ci` in web/test".into());
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Some("Node.js is not installed".into());
    }
    if !Path::new(&chromium).exists() {
        return Some(format!(
            "no Chromium at {chromium} (apt-get install chromium)"
        ));
    }
    None
}

/// Whether the browser test can run; if not, a loud skip, or a failure when
/// `SKYDOME_REQUIRE_BROWSER` is set.
fn ready(root: &Path) -> bool {
    let Some(why) = missing(root) else {
        return true;
    };
    if std::env::var_os("SKYDOME_REQUIRE_BROWSER").is_some() {
        panic!("SKYDOME_REQUIRE_BROWSER is set but {why}");
    }
    eprintln!(
        "\n!!! SKIPPING BROWSER TEST: {why}\n!!! set SKYDOME_REQUIRE_BROWSER=1 to fail instead\n"
    );
    false
}

/// Serves `dir` on 127.0.0.1 (a free port) from a thread; returns the address.
fn serve(dir: PathBuf) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = format!("http://{}", listener.local_addr().unwrap());
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dir = dir.clone();
            std::thread::spawn(move || respond(&dir, stream));
        }
    });
    address
}

/// One GET: the file under `dir`, or 404.
fn respond(dir: &Path, mut stream: TcpStream) {
    let mut line = String::new();
    if BufReader::new(&stream).read_line(&mut line).is_err() {
        return;
    }
    let path = line.split_whitespace().nth(1).unwrap_or("/");
    let path = path
        .split('?')
        .next()
        .unwrap_or("/")
        .trim_start_matches('/');
    let path = if path.is_empty() { "index.html" } else { path };
    let file = dir.join(path);
    let body = (!path.contains(".."))
        .then(|| std::fs::read(&file).ok())
        .flatten();
    let kind = match file.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript",
        // instantiateStreaming wants exactly this type.
        Some("wasm") => "application/wasm",
        _ => "application/octet-stream",
    };
    let (status, body) = match body {
        Some(b) => ("200 OK", b),
        None => ("404 Not Found", Vec::new()),
    };
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(&body);
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn millis(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// The native adapter's times for the page's protocol (`measure` in web/src/lib.rs): re-bakes of
/// the LUTs with the atmosphere nudged by a part in a million, then frames; medians, ms.
fn native_times(
    params: &SkyParams,
    camera: &Camera,
    bakes: u32,
    frames: u32,
) -> Option<(String, f64, f64)> {
    let ctx = common::gpu()?;
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm);
    let mut renderer = SkyRenderer::new(ctx, target, params).unwrap();
    // The first frame compiles and bakes everything: not timed.
    time_frames(ctx, &mut renderer, camera, 0).unwrap();
    let bake_ms: Vec<f64> = (0..bakes)
        .map(|i| {
            let mut p = params.clone();
            let nudge = if i % 2 == 0 { 1.0 + 1e-6 } else { 1.0 };
            p.atmosphere.rayleigh_scattering = p.atmosphere.rayleigh_scattering.map(|b| b * nudge);
            let started = Instant::now();
            assert!(update(ctx, &mut renderer, &p).unwrap().luts_baked);
            ctx.wait("timing a re-bake").unwrap();
            started.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let frame_ms: Vec<f64> = time_frames(ctx, &mut renderer, camera, frames)
        .unwrap()
        .iter()
        .map(|t| t.wall_ms)
        .collect();
    Some((ctx.describe(), median(&bake_ms), median(&frame_ms)))
}

#[test]
fn the_page_draws_the_cpu_reference_and_refuses_bad_input_by_name() {
    let root = root();
    if !ready(&root) {
        return;
    }
    let out = root.join("target/browser-test");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let address = serve(root.join("web/dist"));
    let c = CAMERA;
    let url = format!(
        "{address}/?test&w={}&h={}&az={}&el={}&fov={}&t={TIME}",
        c.width, c.height, c.azimuth, c.elevation, c.fov_y
    );
    let cases: Vec<Value> = BAD_INPUT
        .iter()
        .map(|(set, _)| serde_json::json!({ "set": set }))
        .collect();
    let (bakes, frames) = (3, 10);
    let status = Command::new("node")
        .arg(root.join("web/test/drive.mjs"))
        .arg("test")
        .args([&url, out.to_str().unwrap(), &Value::from(cases).to_string()])
        .args([bakes.to_string(), frames.to_string(), SIZES.into()])
        .status()
        .expect("node runs");
    let report: Value = serde_json::from_slice(
        &std::fs::read(out.join("report.json")).expect("drive.mjs wrote its report"),
    )
    .unwrap();
    assert!(status.success(), "drive.mjs failed: {report:#}");
    assert!(report["error"].is_null(), "the page failed: {report:#}");

    // The adapter is the browser's WebGPU, and the first frames baked the LUTs and the clouds.
    let before = &report["before"];
    assert_eq!(before["adapter"]["backend"], "BrowserWebGpu", "{report:#}");
    assert!(before["luts_baked"].as_u64() >= Some(1), "{report:#}");
    assert!(before["clouds_baked"].as_u64() >= Some(1), "{report:#}");
    assert_eq!(before["size"], serde_json::json!([c.width, c.height]));

    // The canvas against the native CPU reference (f64 model, CPU cloud mirror). Between them:
    // the LUTs' interpolation, the f16 cloud texture, f32 shading (Tint's WGSL on SwiftShader
    // instead of naga's on lavapipe) and dithered 8-bit output: the budget of tests/render.rs,
    // 50 dB (an RMS error of 0.8 levels; a 2 % colour shift alone is about 34 dB).
    let params = SkyParams::from_preset(&Preset::builtin("clear").unwrap()).unwrap();
    let reference = render_cpu(&params, &CAMERA, TIME, None);
    for name in ["canvas.rgba", "canvas-after.rgba"] {
        let canvas = std::fs::read(out.join(name)).unwrap();
        assert_eq!(canvas.len(), reference.len(), "{name}");
        let db = psnr_rgba8(&canvas, &reference);
        eprintln!("browser {name} vs the native CPU reference: PSNR {db:.1} dB");
        let png = image::RgbaImage::from_raw(c.width, c.height, canvas).unwrap();
        png.save(out.join(name.replace(".rgba", ".png"))).unwrap();
        assert!(db > 50.0, "{name}: {db:.1} dB");
    }

    // Each bad value: a message naming the field, the input marked, the sky still drawing,
    // and the message gone once the value is put back.
    let seen = report["cases"].as_array().unwrap();
    assert_eq!(seen.len(), BAD_INPUT.len(), "{report:#}");
    for ((set, field), case) in BAD_INPUT.iter().zip(seen) {
        let message = case["message"].as_str().unwrap_or_default();
        eprintln!("{set:?}: {message}");
        assert!(
            message.contains(field),
            "{set:?}: {message:?} does not name {field}"
        );
        assert!(
            case["frames_after"].as_u64() > case["frames_before"].as_u64(),
            "{set:?}: the sky stopped drawing: {case}"
        );
        // The field the message is about, and no other (a message may name other fields in
        // what it allows).
        let (id, _) = set[0];
        let invalid = case["invalid"].as_array().unwrap();
        assert!(
            invalid.len() == 1 && invalid[0] == id,
            "{set:?}: #{id} alone should be marked: {case}"
        );
        assert_eq!(case["message_restored"], "", "{set:?}: {case}");
    }

    // The page's frame rate is the frames the GPU finished (it was a mean of the animation
    // callbacks' instantaneous rates: 14 fps for 8.9 drawn): within a quarter of the frames it
    // drew over the same 4 s (its own window is the last 2 s).
    let rate = &report["rate"];
    let (drawn, fps) = (
        rate["drawn_per_s"].as_f64().unwrap_or(0.0),
        rate["fps"].as_f64().unwrap_or(0.0),
    );
    eprintln!("frame rate: the page says {fps:.1} fps, it drew {drawn:.1} frames a second");
    assert!(
        drawn > 0.0 && (fps / drawn - 1.0).abs() < 0.25,
        "the page says {fps} fps and drew {drawn}: {rate}"
    );

    // The figures: browser against the native adapter, same scene, sizes and protocol.
    eprintln!(
        "\n| clear preset | LUT re-bake (median of {bakes}) | frame (median of {frames}) |\n|---|---|---|"
    );
    for m in report["measure"].as_array().unwrap() {
        let size = (
            m["size"][0].as_u64().unwrap(),
            m["size"][1].as_u64().unwrap(),
        );
        let (bake, frame) = (
            median(&millis(&m["bake_ms"])),
            median(&millis(&m["frame_ms"])),
        );
        let adapter = &before["adapter"]["device_type"];
        eprintln!(
            "| {}×{} browser: Chromium WebGPU ({adapter}) | {bake:.1} ms | {frame:.1} ms |",
            size.0, size.1
        );
        let camera = Camera {
            width: size.0 as u32,
            height: size.1 as u32,
            ..CAMERA
        };
        if let Some((native, n_bake, n_frame)) = native_times(&params, &camera, bakes, frames) {
            eprintln!(
                "| {}×{} native: {native} | {n_bake:.1} ms | {n_frame:.1} ms |",
                size.0, size.1
            );
            eprintln!(
                "| {}×{} ratio browser / native | {:.1}× | {:.1}× |",
                size.0,
                size.1,
                bake / n_bake,
                frame / n_frame
            );
        }
    }
    eprintln!("\nbrowser page: {}", out.join("page.png").display());
}

#[test]
fn without_webgpu_the_page_says_so() {
    let root = root();
    if !ready(&root) {
        return;
    }
    let file = std::env::temp_dir().join(format!("skydome-fallback-{}.txt", std::process::id()));
    let address = serve(root.join("web/dist"));
    let status = Command::new("node")
        .arg(root.join("web/test/drive.mjs"))
        .args(["fallback", &format!("{address}/"), file.to_str().unwrap()])
        .status()
        .expect("node runs");
    assert!(status.success());
    let page: Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    let _ = std::fs::remove_file(&file);
    let said = page["status"].as_str().unwrap_or_default();
    eprintln!(
        "without WebGPU the page says: {said} ({} live controls)",
        page["live"]
    );
    // A Chromium without the WebGPU flags has `navigator.gpu` but no adapter: the page must say
    // what it needs and that it draws nothing, not leave a black canvas; in the page's words,
    // not wgpu's (its reason names the backends it did not request, for the console), and
    // with no control left that would seem to do something.
    assert!(
        said.contains("WebGPU") && said.contains("Nothing is drawn"),
        "{said}"
    );
    for internal in ["not requested", "noop", "vulkan", "Backends"] {
        assert!(
            !said.contains(internal),
            "wgpu's internals in the page: {said}"
        );
    }
    assert_eq!(page["live"], 0, "controls left live: {page}");
}
