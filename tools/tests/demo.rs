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
fn the_scene_is_lit_by_the_sky_and_fades_into_its_haze() {
    if common::gpu().is_none() {
        return;
    }
    let Some(display) = display() else { return };
    // Looking 1° down across the plain at the hills and mountains on the horizon.
    let shot = |scene: &str| {
        let path = temp(&format!("scene-{scene}.png"));
        let out = Command::new(env!("CARGO_BIN_EXE_skydome"))
            .args([
                "demo", "--frames", "3", "--size", "240x120", "--look", "120,-1",
            ])
            .args(["--fov", "50", "--scene", scene, "--screenshot"])
            .arg(&path)
            .env("DISPLAY", &display)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        image::open(&path).unwrap().to_rgb8()
    };
    let (off, sky, guess) = (shot("off"), shot("sky"), shot("guess"));
    // The mean colour of the rows `from` to `to` % of the height.
    let band = |img: &image::RgbImage, from: u32, to: u32| -> [f64; 3] {
        let (w, h) = img.dimensions();
        let rows = (h * from / 100)..(h * to / 100);
        let n = f64::from(w * (rows.end - rows.start));
        let mut mean = [0.0; 3];
        for y in rows {
            for x in 0..w {
                let p = img.get_pixel(x, y);
                for (m, v) in mean.iter_mut().zip(p.0) {
                    *m += f64::from(v) / n;
                }
            }
        }
        mean
    };
    let distance =
        |a: [f64; 3], b: [f64; 3]| (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt();
    // Rows 42-47 %: the mountains, 5 to 60 km away, 0-3° above the horizon (at 47.6 %); without
    // the scene, the sky just above the horizon behind them.
    let (far_sky, far_guess, behind) =
        (band(&sky, 42, 47), band(&guess, 42, 47), band(&off, 42, 47));
    eprintln!("mountains: sky-lit {far_sky:?}, guessed {far_guess:?}; the sky behind {behind:?}");
    // Drawn at all: the terrain replaces the dome's own ground below.
    assert!(
        distance(band(&off, 80, 95), band(&guess, 80, 95)) > 10.0,
        "no terrain drawn"
    );
    // Through the air the far land takes the colour of the sky behind it; without the air it
    // keeps its own.
    assert!(
        distance(far_sky, behind) < 0.5 * distance(far_guess, behind),
        "no haze: {far_sky:?} {far_guess:?} {behind:?}"
    );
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
