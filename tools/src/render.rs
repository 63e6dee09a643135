//! `skydome render` and `skydome sun`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use skydome::astro::{moon_position, sun_position, UtcTime};
use skydome::frame::cpu::render_cpu;
use skydome::frame::uniforms::Terms;
use skydome::gpu::GpuContext;
use skydome::quality::Ablation;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;
use skydome_harness::headless::render_frame;

use crate::{LutArgs, SceneArgs};

/// Where the sun is, and how the camera looks: shared by `render` and `demo`.
#[derive(Args, Clone, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub lut: LutArgs,
    /// Date and time (ISO 8601, e.g. 2024-06-21T19:30:00Z): places sun and moon, with --lat/--lon.
    #[arg(long, value_name = "ISO8601")]
    pub date: Option<String>,
    /// Latitude, degrees north (with --date).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub lat: Option<f64>,
    /// Longitude, degrees east (with --date).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub lon: Option<f64>,
    /// Sun zenith angle, degrees (instead of a date).
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        conflicts_with = "date"
    )]
    pub sun_zenith: Option<f64>,
    /// Sun azimuth, degrees from north through east (instead of a date).
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        conflicts_with = "date"
    )]
    pub sun_azimuth: Option<f64>,
    /// Vertical field of view, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 70.0)]
    pub fov: f32,
    /// Camera azimuth (from north through east) and elevation above the horizon, degrees.
    #[arg(
        long,
        value_name = "AZ,EL",
        default_value = "180,20",
        allow_hyphen_values = true
    )]
    pub look: String,
    /// Mix the cloud layers once per frame (`on`) or per pixel (`off`), in place of the
    /// preset's `render.premix_clouds`.
    #[arg(long, value_name = "on|off", value_parser = parse_switch)]
    pub premix_clouds: Option<bool>,
}

fn parse_switch(s: &str) -> Result<bool, String> {
    match s {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("`{s}` is not on or off")),
    }
}

impl ViewArgs {
    /// The scene with the command line's overrides.
    pub fn params(&self) -> anyhow::Result<SkyParams> {
        let mut preset = self.scene.load()?;
        if let Some(on) = self.premix_clouds {
            preset.render.premix_clouds = on;
        }
        let sun = &mut preset.sun;
        if let Some(d) = &self.date {
            sun.date = Some(d.clone());
        }
        if self.sun_zenith.is_some() || self.sun_azimuth.is_some() {
            sun.date = None;
        }
        sun.zenith = self.sun_zenith.unwrap_or(sun.zenith);
        sun.azimuth = self.sun_azimuth.unwrap_or(sun.azimuth);
        sun.latitude = self.lat.unwrap_or(sun.latitude);
        sun.longitude = self.lon.unwrap_or(sun.longitude);
        sun.validate().map_err(|e| {
            anyhow::anyhow!("{e}").context("--date/--lat/--lon/--sun-zenith/--sun-azimuth")
        })?;
        let mut params = SkyParams::from_preset(&preset)?;
        self.lut.apply_to(&mut params)?;
        Ok(params)
    }

    /// The camera for an image of `width × height`.
    pub fn camera(&self, width: u32, height: u32) -> anyhow::Result<Camera> {
        let parts: Vec<&str> = self.look.split(',').collect();
        let parse = |s: &str| s.trim().parse::<f32>().ok();
        let (Some(azimuth), Some(elevation)) = (
            parts.first().and_then(|s| parse(s)),
            parts.get(1).and_then(|s| parse(s)),
        ) else {
            bail!(
                "--look {} is not AZ,EL in degrees (e.g. --look 180,20)",
                self.look
            );
        };
        if parts.len() != 2 {
            bail!(
                "--look {} is not AZ,EL in degrees (e.g. --look 180,20)",
                self.look
            );
        }
        let camera = Camera {
            azimuth,
            elevation,
            fov_y: self.fov,
            width,
            height,
        };
        camera
            .validate()
            .map_err(|e| anyhow::anyhow!("{e} (from --look/--fov/--size)"))?;
        Ok(camera)
    }
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    view: ViewArgs,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", default_value = "960x540")]
    size: String,
    /// Time in seconds (scrolls the clouds).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    time: f64,
    /// Output PNG (8-bit sRGB, tone-mapped).
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
    /// Also write the radiance (W/m²/sr/nm, linear, half float) as OpenEXR.
    #[arg(long, value_name = "FILE.exr")]
    exr: Option<PathBuf>,
    /// Render with the CPU reference (the f64 model, no LUTs) instead of the GPU; slow.
    #[arg(long)]
    cpu: bool,
}

/// Parses `WxH`.
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let fail = || {
        anyhow::anyhow!(
            "--size {text} is not WIDTHxHEIGHT with both from 1 to 16384 (e.g. --size 640x480)"
        )
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(fail)?;
    let (w, h): (u32, u32) = (
        w.parse().map_err(|_| fail())?,
        h.parse().map_err(|_| fail())?,
    );
    if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
        return Err(fail());
    }
    Ok((w, h))
}

pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let (w, h) = parse_size(&args.size)?;
    let params = args.view.params()?;
    let camera = args.view.camera(w, h)?;
    if !args.time.is_finite() {
        bail!("--time {} is not a finite number of seconds", args.time);
    }
    println!(
        "sun zenith {:.2}°, azimuth {:.2}°{}",
        params.sun.zenith,
        params.sun.azimuth,
        params.moon.map_or(String::new(), |m| format!(
            "; moon zenith {:.2}°, azimuth {:.2}°",
            m.position.zenith, m.position.azimuth
        ))
    );
    let rgba = if args.cpu {
        let start = Instant::now();
        let rgba = render_cpu(&params, &camera, args.time, None);
        println!(
            "CPU reference render {w}x{h}: {:.1} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
        rgba
    } else {
        let ctx = GpuContext::new()?;
        println!("adapter: {}", ctx.describe());
        let mut renderer = SkyRenderer::new(
            &ctx,
            SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm),
            &params,
        )?;
        let frame = render_frame(&ctx, &mut renderer, &camera, args.time)?;
        println!("GPU render {w}x{h}: {}", frame.timing);
        frame.rgba8
    };
    let image = image::RgbaImage::from_raw(w, h, rgba).context("image size")?;
    skydome::atomic_file::write_atomically(&args.out, |tmp| image.save(tmp))?;
    println!("wrote {}", args.out.display());
    if let Some(path) = &args.exr {
        let ctx = GpuContext::new()?;
        let mut renderer = SkyRenderer::new(
            &ctx,
            SkyTarget::color(wgpu::TextureFormat::Rgba16Float),
            &params,
        )?;
        let frame = render_frame(&ctx, &mut renderer, &camera, args.time)?;
        let pixels = exr::prelude::SpecificChannels::rgb(|p: exr::prelude::Vec2<usize>| {
            let t = frame.radiance[p.y() * w as usize + p.x()];
            (t[0], t[1], t[2])
        });
        use exr::prelude::WritableImage;
        skydome::atomic_file::write_atomically(path, |tmp| {
            exr::prelude::Image::from_channels((w as usize, h as usize), pixels)
                .write()
                .to_file(tmp)
        })?;
        println!("wrote {} (radiance, W/m²/sr/nm)", path.display());
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct SunArgs {
    /// Date and time, ISO 8601 (e.g. 2024-06-21T12:00:00Z or 2024-06-21T14:00:00+02:00).
    #[arg(long, value_name = "ISO8601")]
    date: String,
    /// Latitude, degrees north.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    lat: f64,
    /// Longitude, degrees east.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    lon: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run_sun(args: &SunArgs) -> anyhow::Result<()> {
    if !(-90.0..=90.0).contains(&args.lat) {
        bail!(
            "--lat {} is out of range: allowed -90 to 90 degrees",
            args.lat
        );
    }
    if !(-180.0..=180.0).contains(&args.lon) {
        bail!(
            "--lon {} is out of range: allowed -180 to 180 degrees",
            args.lon
        );
    }
    let t = UtcTime::parse_iso8601(&args.date)?;
    let sun = sun_position(&t, args.lat, args.lon);
    let (moon, lit) = moon_position(&t, args.lat, args.lon);
    if args.json {
        let v = serde_json::json!({
            "date": args.date, "latitude": args.lat, "longitude": args.lon,
            "sun": sun, "moon": { "zenith": moon.zenith, "azimuth": moon.azimuth, "lit_fraction": lit },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "sun:  zenith {:8.4}°  azimuth {:8.4}°  (NOAA/Meeus, ±0.02°)",
            sun.zenith, sun.azimuth
        );
        println!(
            "moon: zenith {:8.4}°  azimuth {:8.4}°  lit {:.0} %  (low precision, ±0.3°)",
            moon.zenith,
            moon.azimuth,
            100.0 * lit
        );
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct FrameTimeArgs {
    #[command(flatten)]
    view: ViewArgs,
    /// Image sizes to time, WIDTHxHEIGHT, comma-separated.
    #[arg(long, value_name = "WxH,...", default_value = "640x480,1920x1080")]
    sizes: String,
    /// Frames per size (after one warm-up frame); the median is reported.
    #[arg(long, value_name = "N", default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=10000))]
    frames: u32,
    /// Also time host frames at the first size in which the atmosphere changes (the turbidity
    /// alternates, so every frame re-bakes the LUTs) beside frames without a change: the time
    /// the render thread spends recording and submitting, and the time until the frame is done.
    #[arg(long)]
    rebake: bool,
    /// Also time the sky pass at each size with one term of the frame compiled out at a time
    /// (the air, the sun disk, the moon, the stars, the clouds, the display transform) and with
    /// all of them out (the cost of drawing the dome at all): where the time goes.
    #[arg(long)]
    ablate: bool,
}

pub fn run_frametime(args: &FrameTimeArgs) -> anyhow::Result<()> {
    let params = args.view.params()?;
    let ctx = GpuContext::new()?;
    println!("adapter: {}", ctx.describe());
    let mut renderer = SkyRenderer::new(
        &ctx,
        SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm),
        &params,
    )?;
    for size in args.sizes.split(',') {
        let (w, h) = parse_size(size)?;
        let camera = args.view.camera(w, h)?;
        let (ms, source) = median_frame(&ctx, &mut renderer, &camera, args.frames)?;
        println!(
            "{w}x{h}: median {:.3} ms ({:.0} fps), min {:.3} ms, max {:.3} ms over {} frames ({source})",
            ms[ms.len() / 2],
            1e3 / ms[ms.len() / 2],
            ms[0],
            ms[ms.len() - 1],
            ms.len()
        );
        if args.ablate {
            print_ablation(&ablation(&ctx, &mut renderer, &camera, args.frames)?);
        }
    }
    if args.rebake {
        let (w, h) = parse_size(args.sizes.split(',').next().unwrap_or("640x480"))?;
        let camera = args.view.camera(w, h)?;
        for change in [false, true] {
            let (thread, done) =
                host_frames(&ctx, &mut renderer, &params, &camera, args.frames, change)?;
            let what = if change {
                "atmosphere changed (LUTs re-baked)"
            } else {
                "no change"
            };
            println!(
                "{w}x{h} host frame, {what}: render thread {thread:.2} ms, done after {done:.1} ms \
                 (medians of {} frames, wall time)",
                args.frames
            );
        }
    }
    Ok(())
}

/// The sorted frame times of `frames` frames, and where they come from.
fn median_frame(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    camera: &Camera,
    frames: u32,
) -> anyhow::Result<(Vec<f64>, &'static str)> {
    let times = skydome_harness::headless::time_frames(ctx, renderer, camera, frames)?;
    let mut ms: Vec<f64> = times.iter().map(|t| t.ms).collect();
    ms.sort_by(f64::total_cmp);
    let source = times.first().map_or("", |t| match t.source {
        skydome::gpu::timing::TimingSource::Timestamps => "GPU timestamps",
        skydome::gpu::timing::TimingSource::WallClock => "wall time",
    });
    Ok((ms, source))
}

/// The ablation table: the frame with every term, without each, and with none, median ms, the
/// rows interleaved over rounds of 5 frames so that a slow spell of a noisy machine hits them
/// alike.
pub fn ablation(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    camera: &Camera,
    frames: u32,
) -> anyhow::Result<Vec<Ablation>> {
    let all = Terms::ALL;
    let rows: [(&str, Terms); 9] = [
        ("every term", all),
        ("without the air", Terms { air: false, ..all }),
        ("without the sun disk", Terms { sun: false, ..all }),
        ("without the moon", Terms { moon: false, ..all }),
        (
            "without the stars",
            Terms {
                stars: false,
                ..all
            },
        ),
        (
            "without the clouds",
            Terms {
                clouds: false,
                ..all
            },
        ),
        (
            "without the display transform",
            Terms {
                display: false,
                ..all
            },
        ),
        (
            "without the light probe",
            Terms {
                lighting: false,
                ..all
            },
        ),
        ("no term (the dome alone)", Terms::NONE),
    ];
    let mut times = vec![Vec::new(); rows.len()];
    for _ in 0..frames.div_ceil(5) {
        for (i, (_, terms)) in rows.iter().enumerate() {
            renderer.set_terms(*terms);
            times[i].extend(median_frame(ctx, renderer, camera, 5)?.0);
        }
    }
    renderer.set_terms(all);
    Ok(rows
        .iter()
        .zip(times)
        .map(|((name, _), mut v)| {
            v.sort_by(f64::total_cmp);
            Ablation {
                terms: (*name).to_string(),
                ms: v[v.len() / 2],
            }
        })
        .collect())
}

/// Prints an ablation table: each row's time, what leaving its term out saves, and its ratio to
/// the dome alone.
pub fn print_ablation(rows: &[Ablation]) {
    let (Some(full), Some(none)) = (rows.first(), rows.last()) else {
        return;
    };
    println!(
        "  {:<32} {:>9} {:>9} {:>10}",
        "terms", "ms", "saves", "× no term"
    );
    for r in rows {
        println!(
            "  {:<32} {:>9.3} {:>9.3} {:>10.2}",
            r.terms,
            r.ms,
            full.ms - r.ms,
            r.ms / none.ms.max(1e-9)
        );
    }
}

/// Times `frames` host frames (prepare, draw, one submit): the median render-thread time to
/// record and submit, and the median time until the GPU has finished. With `change` the
/// turbidity alternates, so each frame re-bakes the LUTs.
fn host_frames(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    params: &SkyParams,
    camera: &Camera,
    frames: u32,
    change: bool,
) -> anyhow::Result<(f64, f64)> {
    let target = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("host frame"),
        size: wgpu::Extent3d {
            width: camera.width,
            height: camera.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: renderer.target().format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let base = params.atmosphere.turbidity_effective();
    let (mut thread, mut done) = (Vec::new(), Vec::new());
    for i in 0..=frames {
        let mut p = params.clone();
        if change {
            p.atmosphere.turbidity = Some(base + 0.5 + f64::from(i % 2));
        }
        let start = Instant::now();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.prepare(&mut encoder, &p, f64::from(i) / 60.0)?;
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            let target = renderer.target();
            let prepared = renderer.prepare_view(&camera.into())?;
            renderer.draw(&mut pass, &target, &prepared)?;
        }
        ctx.queue.submit([encoder.finish()]);
        let recorded = start.elapsed().as_secs_f64() * 1e3;
        ctx.wait("timing a host frame")?;
        // The first frame warms up (pipelines, the first bake).
        if i > 0 {
            thread.push(recorded);
            done.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    Ok((median(thread), median(done)))
}
