//! `skydome probe`.

use anyhow::bail;
use clap::Args;
use serde_json::json;
use skydome::gpu::{GpuContext, LutBaker, Prober};
use skydome::model::hoffman::{direction, Hoffman};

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

/// |a − b| / |b| per channel, 0 where both are 0.
fn relative(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|c| {
        let d = (a[c] - b[c]).abs();
        if d == 0.0 {
            0.0
        } else {
            d / b[c].abs().max(f64::MIN_POSITIVE)
        }
    })
}

pub fn run(args: &ProbeArgs) -> anyhow::Result<()> {
    check_angle("view-zenith", args.view_zenith, 0.0, 180.0)?;
    check_angle("sun-zenith", args.sun_zenith, 0.0, 180.0)?;
    check_angle("view-azimuth", args.view_azimuth, -360.0, 720.0)?;
    check_angle("sun-azimuth", args.sun_azimuth, -360.0, 720.0)?;
    let preset = args.scene.load()?;
    let settings = args.lut.apply(preset.render.lut)?;
    let atm = &preset.atmosphere;
    let view = direction(
        args.view_zenith.to_radians(),
        args.view_azimuth.to_radians(),
    );
    let sun = direction(args.sun_zenith.to_radians(), args.sun_azimuth.to_radians());

    let ctx = GpuContext::new()?;
    let mut baker = LutBaker::new(&ctx, settings)?;
    baker.update(atm)?;
    let f32x3 = |v: [f64; 3]| v.map(|x| x as f32);
    let g = Prober::new(&ctx)?.probe(&baker, &[(f32x3(view), f32x3(sun))])?[0];
    let c = Hoffman::new(atm).sample(view, sun);
    let rgb = |v: [f32; 4]| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])];
    let rows = [
        ("extinction", rgb(g.extinction), c.extinction),
        ("inscatter", rgb(g.inscatter), c.inscatter),
        ("radiance", rgb(g.radiance), c.radiance),
        (
            "sun_transmittance",
            rgb(g.sun_transmittance),
            c.sun_transmittance,
        ),
    ];
    if args.json {
        let part = |i: usize| {
            let mut m = serde_json::Map::new();
            for (name, gv, cv) in &rows {
                m.insert((*name).into(), json!([*gv, *cv, relative(*gv, *cv)][i]));
            }
            serde_json::Value::Object(m)
        };
        let out = json!({
            "params": {
                "view_zenith_deg": args.view_zenith,
                "view_azimuth_deg": args.view_azimuth,
                "sun_zenith_deg": args.sun_zenith,
                "sun_azimuth_deg": args.sun_azimuth,
                "atmosphere": atm,
                "lut": settings,
                "adapter": ctx.describe(),
            },
            "gpu": part(0),
            "cpu": part(1),
            "relative_difference": part(2),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "view zenith {}°, azimuth {}°; sun zenith {}°, azimuth {}°",
        args.view_zenith, args.view_azimuth, args.sun_zenith, args.sun_azimuth
    );
    println!("adapter: {}", ctx.describe());
    println!(
        "LUT: {}x{} {:?}\n",
        settings.view_size, settings.sun_size, settings.format
    );
    println!(
        "{:<18} {:<40} {:<40} relative difference",
        "(r, g, b)", "GPU (LUT, as rendered)", "CPU (f64 model)"
    );
    let fmt = |v: [f64; 3]| format!("{:.5e} {:.5e} {:.5e}", v[0], v[1], v[2]);
    for (name, gv, cv) in &rows {
        let r = relative(*gv, *cv);
        println!(
            "{name:<18} {:<40} {:<40} {:.2e} {:.2e} {:.2e}",
            fmt(*gv),
            fmt(*cv),
            r[0],
            r[1],
            r[2]
        );
    }
    println!("\nparameters:\n{}", toml::to_string(&preset)?);
    Ok(())
}
