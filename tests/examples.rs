//! The examples run as a user runs them (`cargo test` builds them beside the tests), and what
//! they write is checked against the CPU reference.
mod common;

use std::path::PathBuf;
use std::process::Command;

use glam::{Mat3, Mat4, Vec3};
use skydome::frame::cpu::render_view_radiance;
use skydome::frame::uniforms::SceneLight;
use skydome::{SkyParams, SkyView};

/// The example binary `name`, built by `cargo test` next to this test's own binary.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap().join("examples");
    dir.join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// Runs an example writing into a fresh folder; `None` (loudly) without a GPU, as every GPU test.
fn run(name: &str) -> Option<image::RgbaImage> {
    common::gpu()?;
    let dir = std::env::temp_dir().join(format!("skydome-example-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(format!("{name}.png"));
    let status = Command::new(example(name)).arg(&out).output().unwrap();
    assert!(
        status.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let image = image::open(&out).unwrap().to_rgba8();
    std::fs::remove_dir_all(&dir).ok();
    Some(image)
}

fn srgb(v: f64) -> f64 {
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn embed_draws_the_sky_behind_the_hosts_objects() {
    let Some(image) = run("embed") else { return };
    assert_eq!(image.dimensions(), (480, 270));
    // The example's camera and one of its panels (the middle one, centre (0.5, 1.5, 12) m).
    let view = Mat4::look_at_rh(Vec3::new(0.0, 1.7, 0.0), Vec3::new(0.0, 4.0, 12.0), Vec3::Y);
    let projection = Mat4::perspective_infinite_reverse_rh(75f32.to_radians(), 480.0 / 270.0, 0.1);
    let ndc = (projection * view).project_point3(Vec3::new(0.5, 1.5, 12.0));
    let (x, y) = ((ndc.x + 1.0) * 240.0, (1.0 - ndc.y) * 135.0);
    let panel = image.get_pixel(x as u32, y as u32);
    let want = [0.05, 0.06, 0.08].map(|v| (srgb(v) * 255.0).round() as u8);
    for c in 0..3 {
        // The object's own colour through an sRGB target: exact up to the 8-bit rounding.
        assert!(
            panel[c].abs_diff(want[c]) <= 1,
            "panel pixel {panel:?}, want {want:?}"
        );
    }
    // Above the panels, the sky, as the CPU reference draws it for the same host camera.
    let world_from_enu = Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0));
    let sky_view = SkyView::from_host(view, projection, world_from_enu, [480, 270]);
    let want = skydome::frame::cpu::render_view_cpu(&SkyParams::default(), &sky_view, 0.0, None);
    let rows = 80 * 480 * 4;
    let (got, want) = (&image.as_raw()[..rows], &want[..rows]);
    let se: f64 = got
        .iter()
        .zip(want)
        .enumerate()
        .filter(|(i, _)| i % 4 != 3)
        .map(|(_, (a, b))| (f64::from(*a) - f64::from(*b)).powi(2))
        .sum();
    let db = 10.0 * (255.0f64.powi(2) / (se / (rows as f64 * 0.75))).log10();
    eprintln!("embed sky vs CPU reference: {db:.1} dB");
    // tests/render.rs's budget for GPU against CPU reference images.
    assert!(db > 50.0, "{db:.1} dB");
}

#[test]
fn cubemap_faces_match_the_cpu_reference() {
    let Some(image) = run("cubemap") else { return };
    const FACE: u32 = 64;
    assert_eq!(image.dimensions(), (6 * FACE, FACE));
    // As drawn: the default quality's budget chooses the method, the mirror follows.
    let (p, model) = skydome::frame::quality::drawn_model(&SkyParams::default());
    let exposure = SceneLight::new(&p, model.as_ref()).exposure;
    // The faces as the example renders them; the example samples its cube map by direction
    // (the cube-map convention) to lay them out, so a face rendered with the wrong orientation
    // would not come back where this reference puts it.
    let faces = [
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::Y),
        (Vec3::Y, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::Z),
        (Vec3::Z, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y),
    ];
    let projection = Mat4::perspective_lh(90f32.to_radians(), 1.0, 0.1, 10.0);
    let mut worst = f64::INFINITY;
    for (k, (forward, up)) in faces.into_iter().enumerate() {
        let view = SkyView::from_host(
            Mat4::look_to_lh(Vec3::ZERO, forward, up),
            projection,
            Mat3::IDENTITY,
            [FACE, FACE],
        );
        let radiance = render_view_radiance(&p, &view, 0.0, None, model.as_ref());
        // The faces hold colour: the scene's matrix applied to the radiance.
        let colour = skydome::frame::display::Display::for_scene(&p).colour;
        let (mut se, mut n) = (0.0, 0.0);
        for (i, l) in radiance.iter().enumerate() {
            let l = skydome::frame::display::to_colour(&colour, *l);
            let px = image.get_pixel(k as u32 * FACE + i as u32 % FACE, i as u32 / FACE);
            for c in 0..3 {
                let x = l[c] * exposure;
                let want = 255.0 * (x / (1.0 + x)).powf(1.0 / 2.2);
                se += (f64::from(px[c]) - want).powi(2);
                n += 1.0;
            }
        }
        let db = 10.0 * (255.0f64.powi(2) / (se / n).max(1e-12)).log10();
        eprintln!("cube face {k}: {db:.1} dB against the CPU reference");
        worst = worst.min(db);
    }
    // Radiance through f16 storage (4.9e-4 relative), the GPU-metered exposure against the f64
    // one (1 %, tests/embed.rs) and the 8-bit truncation of the example's display curve
    // (up to 1 level, 0.5 on average): 40 dB is an RMS error of 2.6 levels; a face that looks
    // the wrong way is far below (the sky changes by tens of levels from face to face).
    assert!(worst > 40.0, "worst face {worst:.1} dB");
}

#[test]
fn hdr_host_checks_its_own_frames() {
    // The example holds itself to what a host checks (the panels' pixels as drawn without the
    // sky, each view's sky against the CPU reference at 45 dB, no NaN or infinity) and fails
    // otherwise; here its picture is the three scenes of two viewports each.
    let Some(image) = run("hdr_host") else { return };
    assert_eq!(image.dimensions(), (320, 360));
    // Tone-mapped exposed values: noon, sunset and night all lie well inside the curve (the
    // sky above each scene's horizon neither black nor white).
    for scene in 0..3 {
        let p = image.get_pixel(80, scene * 120 + 10);
        let mean = (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) / 3;
        assert!((20..235).contains(&mean), "scene {scene}: sky pixel {p:?}");
    }
}

#[test]
fn the_readme_shows_the_embed_example_verbatim() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example = std::fs::read_to_string(root.join("examples/embed.rs")).unwrap();
    assert!(
        readme.contains(&format!("```rust\n{example}```")),
        "README.md's library section must quote examples/embed.rs whole"
    );
}
