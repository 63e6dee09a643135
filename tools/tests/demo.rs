//! The demo window under a real display (Xvfb in CI) and the main command without one.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::process::Command;

/// A display to open windows on, or None with a loud message (a failure when CI requires GPUs,
/// since `.ci/run` starts Xvfb).
fn display() -> Option<String> {
    match std::env::var("DISPLAY") {
        Ok(d) if !d.is_empty() => Some(d),
        _ => {
            if std::env::var_os("SKYDOME_REQUIRE_GPU").is_some() {
                panic!("SKYDOME_REQUIRE_GPU is set but DISPLAY is not: start Xvfb (see .ci/run)");
            }
            eprintln!("\n!!! SKIPPING DEMO TEST: no DISPLAY (run Xvfb :99 and set DISPLAY=:99)\n");
            None
        }
    }
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("skydome-demo-{}-{name}", std::process::id()))
}

/// Mean and standard deviation of each channel, over the top and the bottom half.
fn stats(path: &std::path::Path) -> ([f64; 3], f64, [f64; 3]) {
    let img = image::open(path).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    let mut top = [0.0; 3];
    let mut bottom = [0.0; 3];
    let mut all = Vec::new();
    for (_, y, p) in img.enumerate_pixels() {
        let half = if y < h / 2 { &mut top } else { &mut bottom };
        for c in 0..3 {
            half[c] += f64::from(p[c]) / f64::from(w * h / 2);
        }
        all.push(f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2]));
    }
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let sd = (all.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / all.len() as f64).sqrt();
    (top, sd, bottom)
}

#[test]
fn demo_window_runs_frames_and_saves_a_sky() {
    if common::gpu().is_none() {
        return;
    }
    let Some(display) = display() else { return };
    let shot = temp("shot.png");
    let out = Command::new(env!("CARGO_BIN_EXE_skydome"))
        .args([
            "demo",
            "--frames",
            "5",
            "--size",
            "320x180",
            "--look",
            "180,30",
            "--screenshot",
        ])
        .arg(&shot)
        .env("DISPLAY", display)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (top, sd, _) = stats(&shot);
    // A day sky looking up at 30°: not black, not one colour, and blue above.
    assert!(top.iter().sum::<f64>() > 150.0, "too dark: {top:?}");
    assert!(sd > 3.0, "uniform: σ = {sd}");
    assert!(top[2] > top[0] + 30.0, "not blue: {top:?}");
}

#[test]
fn without_a_display_the_main_command_renders_sky_png() {
    if common::gpu().is_none() {
        return;
    }
    let dir = temp("main");
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_skydome"))
        .current_dir(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("no display"), "{text}");
    let (top, sd, bottom) = stats(&dir.join("sky.png"));
    assert!(sd > 3.0 && top != bottom, "not a sky: {top:?} {bottom:?}");
}
