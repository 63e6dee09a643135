//! `skydome probe`: the sky in one direction from each method as the renderer draws it (a 1×1
//! radiance render looking exactly there), beside the method's own f64 mirror and the f64
//! physical reference.

use anyhow::bail;
use clap::Args;
use serde_json::json;
use skydome::bench::{radiance_format, ERROR_FLOOR};
use skydome::gpu::GpuContext;
use skydome::lut::Method;
use skydome::model::hoffman::direction;
use skydome::model::physical::Physical;
use skydome::model::preetham::Preetham;
use skydome::model::{for_method, Rgb};
use skydome::render::cpu::render_radiance;
use skydome::render::headless::render_frame;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;

use crate::{LutArgs, SceneArgs};

#[derive(Args, Debug)]
pub struct ProbeArgs {
    /// View zenith angle, degrees from straight up (0..=180; beyond 90 looks below the horizon).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    view_zenith: f64,
    /// View azimuth, degrees from north through east.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    view_azimuth: f64,
    /// Sun zenith angle, degrees (0..=180; beyond 90 the sun is below the horizon).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    sun_zenith: f64,
    /// Sun azimuth, degrees from north through east.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 180.0,
        allow_hyphen_values = true
    )]
    sun_azimuth: f64,
    #[command(flatten)]
    scene: SceneArgs,
    /// LUT sizes and samples; `--method all` probes every method.
    #[command(flatten)]
    lut: LutArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

fn check_angle(flag: &str, v: f64, lo: f64, hi: f64) -> anyhow::Result<()> {
    if !(lo..=hi).contains(&v) {
        bail!("--{flag} {v} is out of range: allowed {lo} to {hi} degrees");
    }
    Ok(())
}

/// |a − b| / |b| per channel, with the benchmark's floor (a share of the reference's mean).
fn relative(a: Rgb, b: Rgb) -> Rgb {
    let floor = (b.iter().sum::<f64>() / 3.0 * ERROR_FLOOR).max(1e-30);
    std::array::from_fn(|c| (a[c] - b[c]).abs() / b[c].abs().max(floor))
}

/// One method's line.
struct Line {
    method: Method,
    gpu: Rgb,
    mirror: Rgb,
    note: String,
}

pub fn run(args: &ProbeArgs) -> anyhow::Result<()> {
    check_angle("view-zenith", args.view_zenith, 0.0, 180.0)?;
    check_angle("sun-zenith", args.sun_zenith, 0.0, 180.0)?;
    check_angle("view-azimuth", args.view_azimuth, -360.0, 720.0)?;
    check_angle("sun-azimuth", args.sun_azimuth, -360.0, 720.0)?;
    let mut preset = args.scene.load()?;
    let all = args.lut.method.as_deref() == Some("all");
    let lut_args = LutArgs {
        method: if all { None } else { args.lut.method.clone() },
        ..args.lut.clone()
    };
    preset.render.lut = lut_args.apply(preset.render.lut)?;
    preset.sun.date = None;
    preset.sun.zenith = args.sun_zenith;
    preset.sun.azimuth = args.sun_azimuth;
    preset.moon.visible = false;
    preset.clouds.cover = 0.0;
    preset.render.star_brightness = 0.0;
    let base = SkyParams::from_preset(&preset)?;
    let methods: Vec<Method> = if all {
        Method::ALL.to_vec()
    } else {
        vec![base.render.lut.method]
    };
    // A 1×1 image: its one pixel centre is the camera's axis, the probed direction.
    let camera = Camera {
        azimuth: args.view_azimuth as f32,
        elevation: (90.0 - args.view_zenith) as f32,
        fov_y: 1.0,
        width: 1,
        height: 1,
    };
    let ctx = GpuContext::new()?;
    let target = SkyTarget::color(radiance_format(&ctx));
    let mut lines = Vec::new();
    for method in methods {
        let mut params = base.clone();
        params.render.lut.method = method;
        let mut renderer = SkyRenderer::new(&ctx, target, &params)?;
        let p = render_frame(&ctx, &mut renderer, &camera, 0.0)?.radiance[0];
        let mirror = for_method(&params.atmosphere, &params.render.lut);
        let note = match method {
            Method::Preetham => {
                let view = direction(
                    args.view_zenith.to_radians(),
                    args.view_azimuth.to_radians(),
                );
                let sun = direction(args.sun_zenith.to_radians(), args.sun_azimuth.to_radians());
                let (_, clamped) = Preetham::new(&params.atmosphere).sky(view, sun);
                if clamped {
                    "outside Preetham's fit: clamped".into()
                } else {
                    String::new()
                }
            }
            _ => String::new(),
        };
        lines.push(Line {
            method,
            gpu: [p[0], p[1], p[2]].map(f64::from),
            mirror: render_radiance(&params, &camera, 0.0, None, mirror.as_ref())[0],
            note,
        });
    }
    let reference = render_radiance(
        &base,
        &camera,
        0.0,
        None,
        &Physical::reference(&base.atmosphere),
    )[0];
    if args.json {
        let rows: Vec<_> = lines
            .iter()
            .map(|l| {
                json!({
                    "method": l.method.name(),
                    "gpu": l.gpu,
                    "cpu_mirror": l.mirror,
                    "gpu_vs_mirror": relative(l.gpu, l.mirror),
                    "gpu_vs_reference": relative(l.gpu, reference),
                    "note": l.note,
                })
            })
            .collect();
        let out = json!({
            "params": {
                "view_zenith_deg": args.view_zenith,
                "view_azimuth_deg": args.view_azimuth,
                "sun_zenith_deg": args.sun_zenith,
                "sun_azimuth_deg": args.sun_azimuth,
                "atmosphere": base.atmosphere,
                "lut": base.render.lut,
                "adapter": ctx.describe(),
            },
            "reference": reference,
            "methods": rows,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "view zenith {}°, azimuth {}°; sun zenith {}°, azimuth {}°; adapter: {}",
        args.view_zenith,
        args.view_azimuth,
        args.sun_zenith,
        args.sun_azimuth,
        ctx.describe()
    );
    let fmt = |v: Rgb| format!("{:.4e} {:.4e} {:.4e}", v[0], v[1], v[2]);
    let worst = |v: Rgb| v.iter().copied().fold(0.0, f64::max);
    println!("radiance (r, g, b) W/m²/sr/nm, as rendered (no clouds, moon or stars)\n");
    println!(
        "{:<14} {:<36} {:>12} {:>12}  note",
        "method", "GPU", "vs mirror", "vs reference"
    );
    println!("{:<14} {:<36}", "reference", fmt(reference));
    for l in &lines {
        println!(
            "{:<14} {:<36} {:>12.2e} {:>12.2e}  {}",
            l.method.name(),
            fmt(l.gpu),
            worst(relative(l.gpu, l.mirror)),
            worst(relative(l.gpu, reference)),
            l.note
        );
    }
    println!(
        "\nvs mirror: the GPU against the same method in f64 (implementation error); vs \
         reference: against the f64 physical reference (model error). Largest channel, relative."
    );
    Ok(())
}
