//! The sky's light for the host's scene (`shaders/frame/lighting.wgsl`): the GPU's harmonics, sun
//! and moon against the f64 reference over the same directions (`frame::lighting`).

mod common;

use common::gpu;
use skydome::frame::lighting::{irradiance, lighting_reference, SkyLighting, LIGHTING_STEP};
use skydome::lut::Method;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::{SkyParams, SkyRenderer, SkyTarget};

fn params(name: &str) -> SkyParams {
    SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap()
}

/// The probe's output after one frame of `p` at `time`, as a host reads it: the copy recorded
/// into its frame's encoder, read after the submit.
fn probe(p: &SkyParams, time: f64) -> Option<SkyLighting> {
    let ctx = gpu()?;
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm);
    let mut renderer = SkyRenderer::new(ctx, target, p).unwrap();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.prepare(&mut encoder, p, time).unwrap();
    let readback = renderer.copy_lighting(&mut encoder);
    ctx.queue.submit([encoder.finish()]);
    let lighting = readback.read();
    // A test may wait; a host's loop polls the device instead.
    ctx.wait("the probe").unwrap();
    Some(pollster::block_on(lighting).unwrap())
}

fn relative(got: f64, want: f64, scale: f64) -> f64 {
    (got - want).abs() / scale.max(1e-30)
}

#[test]
fn the_probe_matches_its_f64_reference() {
    // The presets (the Hoffman LUTs, from the panorama), and the other ways the air is made:
    // the physical LUTs, a per-pixel ray-march and Preetham's model per direction.
    let scenes = [
        ("clear", None),
        ("light-clouds", None),
        ("sunset", None),
        ("night", None),
        ("overcast", None),
        ("hazy", None),
        ("clear", Some(Method::Physical)),
        ("sunset", Some(Method::Raymarch)),
        ("light-clouds", Some(Method::Preetham)),
    ];
    for (name, method) in scenes {
        let mut p = params(name);
        // The presets' own LUTs (the Hoffman tier), or the method named: not the sunset's
        // quality budget's choice.
        p.render.quality = skydome::quality::Quality::Fixed;
        if let Some(m) = method {
            p.render.lut.method = m;
        }
        let name = format!("{name} ({})", p.render.lut.method.name());
        let time = 12.5;
        let Some(lighting) = probe(&p, time) else {
            return;
        };
        let want = lighting_reference(&p, time, None);
        // The buffer's exposed values in physical units, as the reference gives them.
        let got = lighting.physical();
        let sh = got.sh;
        // Every coefficient against the band-0 one (the mean irradiance), channel by channel.
        let worst = sh
            .iter()
            .zip(&want.sh)
            .flat_map(|(g, w)| (0..3).map(move |c| relative(g[c], w[c], want.sh[0][c].abs())))
            .fold(0.0, f64::max);
        let up = [0.0, 1.0, 0.0];
        let (e_got, e_want) = (irradiance(&sh, up), irradiance(&want.sh, up));
        let horizontal = (0..3)
            .map(|c| relative(e_got[c], e_want[c], e_want[c]))
            .fold(0.0, f64::max);
        // The sun and the moon are colours, brought into the gamut (a sunset's sun is redder
        // than sRGB's red): the reference takes the same way back.
        let colour = skydome::frame::display::from_columns(&lighting.colour);
        let read_back = |v: Rgb| skydome::frame::display::as_read_back(&colour, v);
        let (want_sun, want_moon) = (read_back(want.sun), read_back(want.moon));
        let sun = (0..3)
            .map(|c| relative(got.sun[c], want_sun[c], want_sun[c]))
            .fold(0.0, f64::max);
        let moon = (0..3)
            .map(|c| relative(got.moon[c], want_moon[c], want_moon[c]))
            .fold(0.0, f64::max);
        eprintln!(
            "{name}: harmonics {worst:.2e} of band 0, horizontal irradiance {horizontal:.2e}, \
             sun {sun:.2e}, moon {moon:.2e} (GPU {:?} against f64 {:?} W/m²/nm)",
            e_got, e_want
        );
        // The probe's buffer is self-consistent: `horizontal` is the harmonics at the zenith.
        let physical =
            skydome::frame::display::physical_from_exposed(&lighting.colour, lighting.exposure);
        let [x, y, z, _] = lighting.horizontal.map(f64::from);
        let buffered = physical * glam::DVec3::new(x, y, z);
        for (h, e) in buffered.to_array().into_iter().zip(e_got) {
            assert!(relative(h, e, e) < 1e-5, "{name}: {h} vs {e}");
        }
        // Between them: the LUTs' interpolation (≤ 0.5 % in radiance, tests/gpu_lut.rs), the
        // panorama's rgba16float texels (5e-4) and its bilinear fetch, the f16 cloud texture,
        // and f32 sums over 2048 directions. Measured: 3e-4 to 2e-3 of band 0 for the
        // harmonics, 4e-4 to 4.5e-3 for the horizontal irradiance (the clouds' edges weigh in
        // most); 1 % is the budget. The sun's and moon's light are one transmittance each,
        // interpolated from a LUT row: measured below 4e-5, budget 1e-3.
        assert!(worst < 0.01, "{name}: harmonics {worst}");
        assert!(horizontal < 0.01, "{name}: horizontal {horizontal}");
        if want.sun[1] > 1e-6 {
            assert!(sun < 1e-3, "{name}: sun {sun}");
        }
        if want.moon[1] > 1e-9 {
            assert!(moon < 1e-3, "{name}: moon {moon}");
        }
    }
}

#[test]
fn the_probe_runs_only_when_what_it_measures_changed() {
    let Some(ctx) = gpu() else { return };
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm);
    // A frame of `p` at `time` after the host wiped the lighting buffer: whether the probe
    // wrote it again.
    let probed = |sky: &mut SkyRenderer, p: &SkyParams, time: f64| {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(sky.lighting_buffer(), 0, None);
        sky.prepare(&mut encoder, p, time).unwrap();
        let readback = sky.copy_lighting(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        let lighting = readback.read();
        ctx.wait("the probe").unwrap();
        pollster::block_on(lighting).unwrap().exposure != 0.0
    };
    // Clear air: the sky it measures changes only with the scene.
    let mut clear = params("clear");
    clear.clouds.cover = 0.0;
    let mut sky = SkyRenderer::new(ctx, target, &clear).unwrap();
    assert!(probed(&mut sky, &clear, 0.0), "the first frame measures");
    assert!(!probed(&mut sky, &clear, 1.0), "nothing changed: no probe");
    let mut later = clear.clone();
    later.sun.zenith += 5.0;
    assert!(probed(&mut sky, &later, 2.0), "the sun moved");
    assert!(!probed(&mut sky, &later, 3.0));
    sky.invalidate();
    assert!(probed(&mut sky, &later, 4.0), "invalidated");
    // Drifting clouds change the sky as they move: the probe takes a turn once they moved
    // LIGHTING_STEP texels since the last; still ones change it only with the scene.
    let cloudy = params("light-clouds");
    assert!(cloudy.clouds.wind_speed > 0.0);
    let mut sky = SkyRenderer::new(ctx, target, &cloudy).unwrap();
    // The time the fastest layer takes to drift one texel.
    let layers = cloudy.clouds.noise.layers();
    let fastest = layers
        .iter()
        .flat_map(|l| l.velocity)
        .fold(0.0f32, |m, v| m.max(v.abs()));
    let texel =
        1.0 / f64::from(fastest * cloudy.clouds.wind_speed * cloudy.clouds.noise.size as f32);
    for time in [0.0, 0.5, 1.0] {
        assert!(
            probed(&mut sky, &cloudy, time),
            "drifting clouds at {time} s"
        );
    }
    let step = LIGHTING_STEP * texel;
    assert!(
        !probed(&mut sky, &cloudy, 1.0 + 0.9 * step),
        "short of a step"
    );
    assert!(
        probed(&mut sky, &cloudy, 1.0 + 1.1 * step),
        "a step from the last turn"
    );
    let mut still = cloudy.clone();
    still.clouds.wind_speed = 0.0;
    assert!(probed(&mut sky, &still, 2.0));
    assert!(!probed(&mut sky, &still, 3.0), "still clouds");
}

#[test]
fn drifting_clouds_are_measured_a_quarter_of_the_rows_a_frame() {
    use skydome::frame::lighting::{
        lighting_direction, lighting_rows, project, LIGHTING_COLUMNS, LIGHTING_ROWS,
        LIGHTING_SPREAD,
    };
    use skydome::frame::shading::shade_directions;
    use skydome::frame::uniforms::ShaderFeatures;
    let Some(ctx) = gpu() else { return };
    // The strongest wind and frames half a second apart: the clouds move a good part of the
    // texture between frames, so a row measured at the wrong frame, or summed into the wrong
    // slot, shows.
    let mut p = params("light-clouds");
    p.clouds.wind_speed = 1.0;
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm);
    let mut sky = SkyRenderer::new(ctx, target, &p).unwrap();
    let times: Vec<f64> = (0..=LIGHTING_SPREAD)
        .map(|i| 3.0 + f64::from(i) / 60.0)
        .collect();
    let mut last = None;
    for &t in &times {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        sky.prepare(&mut encoder, &p, t).unwrap();
        let readback = sky.copy_lighting(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        let lighting = readback.read();
        ctx.wait("the probe").unwrap();
        last = Some(pollster::block_on(lighting).unwrap());
    }
    let got = last.unwrap().physical();
    // As drawn: the default quality's budget chooses the method, the mirror follows.
    let (p, model) = skydome::frame::quality::drawn_model(&p);
    // The f64 mirror of what the probe holds: the first frame measured every row, then each
    // frame a quarter in turn, so after LIGHTING_SPREAD more frames row block k is from frame k+1.
    let features = ShaderFeatures {
        disks: false,
        stars: false,
        vertex_air: false,
        ..ShaderFeatures::for_scene(&p)
    };
    let rows = lighting_rows();
    let directions: Vec<[f64; 3]> = (0..LIGHTING_ROWS * LIGHTING_COLUMNS)
        .map(|k| lighting_direction(&rows, k).0)
        .collect();
    let at: Vec<Vec<[f64; 3]>> = times
        .iter()
        .map(|&t| shade_directions(&p, t, None, model.as_ref(), features, &directions))
        .collect();
    let share = LIGHTING_ROWS / LIGHTING_SPREAD;
    let mixed: Vec<[f64; 3]> = (0..directions.len())
        .map(|k| {
            let block = k as u32 / LIGHTING_COLUMNS / share;
            at[1 + block as usize][k]
        })
        .collect();
    let want = project(&mixed);
    let stale = project(&at[LIGHTING_SPREAD as usize]);
    let off = |sh: &[[f64; 3]; 9]| {
        sh.iter()
            .zip(&got.sh)
            .flat_map(|(w, g)| (0..3).map(move |c| relative(g[c], w[c], sh[0][c].abs())))
            .fold(0.0, f64::max)
    };
    let (mirror, whole) = (off(&want), off(&stale));
    eprintln!("drifting: {mirror:.2e} of band 0 against the rows' own frames, {whole:.2e} against the last frame alone");
    // The probe's budget against its f64 twin (the test above: 1 %).
    assert!(mirror < 0.01, "{mirror}");
    // And the rows are not all of one frame: the clouds moved enough to tell.
    assert!(whole > 2.0 * mirror, "{whole} vs {mirror}");
}
