//! `skydome probe`: the sky in given directions from each method as the renderer draws it (a
//! 1×1 radiance render looking exactly there), beside the method's own f64 mirror and the f64
//! physical reference. One direction from flags (a table or `--json`), or many from a file or
//! stdin (`--directions`, one JSON object per line out); the reference model is built once per
//! call and its tables cached on disk.

use std::io::BufRead;
use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;
use serde_json::json;
use skydome::frame::cpu::render_radiance;
use skydome::frame::display::{as_read_back, Display};
use skydome::gpu::GpuContext;
use skydome::lut::for_method;
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::model::path_trace::multiple_scattering;
use skydome::model::{Rgb, SkyModel};
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;
use skydome_harness::bench::{radiance_format, reference_model, ERROR_FLOOR};
use skydome_harness::headless::{render_frame, update};

use crate::{LutArgs, SceneArgs};

#[derive(Args, Debug)]
pub struct ProbeArgs {
    /// View zenith angle, degrees from straight up (0..=180; beyond 90 looks below the horizon).
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        required_unless_present = "directions"
    )]
    view_zenith: Option<f64>,
    /// View azimuth, degrees from north through east.
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        required_unless_present = "directions"
    )]
    view_azimuth: Option<f64>,
    /// Sun zenith angle, degrees (0..=180; beyond 90 the sun is below the horizon).
    #[arg(
        long,
        value_name = "DEG",
        allow_hyphen_values = true,
        required_unless_present = "directions"
    )]
    sun_zenith: Option<f64>,
    /// Sun azimuth, degrees from north through east.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 180.0,
        allow_hyphen_values = true
    )]
    sun_azimuth: f64,
    /// Many directions, from a file or `-` (stdin): one per line, `VIEW_ZENITH VIEW_AZIMUTH
    /// SUN_ZENITH [SUN_AZIMUTH]` in degrees (spaces or commas; `#` starts a comment) or a JSON
    /// object with those keys in snake case. Prints one JSON object per direction.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with_all = ["view_zenith", "view_azimuth", "sun_zenith", "json"]
    )]
    directions: Option<PathBuf>,
    /// Skip the f64 physical reference (its tables take a minute to build the first time).
    #[arg(long)]
    no_reference: bool,
    /// Folder caching the reference model's tables (by a hash of what they depend on).
    #[arg(long, value_name = "DIR")]
    cache: Option<PathBuf>,
    /// Also the full multiple-scattering reference, for directions above the horizon: the
    /// reference's single scattering plus every higher order by f64 path tracing
    /// (`model::path_trace`), N paths per channel (0: off). Adds `full_reference`, its
    /// `full_reference_std_error` and each method's `gpu_vs_full_reference`.
    /// With `--directions`, a summary follows on stderr: each method's mean and max relative
    /// error against it per sun zenith, over directions and channels.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        conflicts_with = "no_reference",
        requires = "directions"
    )]
    paths: u32,
    #[command(flatten)]
    scene: SceneArgs,
    /// LUT sizes and samples; `--method all` probes every method.
    #[command(flatten)]
    lut: LutArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// One probed direction, degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Direction {
    view_zenith: f64,
    view_azimuth: f64,
    sun_zenith: f64,
    #[serde(default = "south")]
    sun_azimuth: f64,
}

fn south() -> f64 {
    180.0
}

impl Direction {
    fn check(&self) -> anyhow::Result<()> {
        check_angle("view-zenith", self.view_zenith, 0.0, 180.0)?;
        check_angle("sun-zenith", self.sun_zenith, 0.0, 180.0)?;
        check_angle("view-azimuth", self.view_azimuth, -360.0, 720.0)?;
        check_angle("sun-azimuth", self.sun_azimuth, -360.0, 720.0)
    }

    /// A line of a directions list, `None` for a blank or comment line.
    fn parse(line: &str) -> anyhow::Result<Option<Self>> {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            return Ok(None);
        }
        if line.starts_with('{') {
            return Ok(Some(serde_json::from_str(line)?));
        }
        let values = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(|s| {
                s.parse::<f64>()
                    .with_context(|| format!("`{s}` is not a number"))
            })
            .collect::<anyhow::Result<Vec<f64>>>()?;
        match values[..] {
            [view_zenith, view_azimuth, sun_zenith] => Ok(Some(Self {
                view_zenith,
                view_azimuth,
                sun_zenith,
                sun_azimuth: south(),
            })),
            [view_zenith, view_azimuth, sun_zenith, sun_azimuth] => Ok(Some(Self {
                view_zenith,
                view_azimuth,
                sun_zenith,
                sun_azimuth,
            })),
            _ => bail!(
                "{} numbers: expected VIEW_ZENITH VIEW_AZIMUTH SUN_ZENITH [SUN_AZIMUTH]",
                values.len()
            ),
        }
    }

    /// A 1×1 image: its one pixel centre is the camera's axis, the probed direction.
    fn camera(&self) -> Camera {
        Camera {
            azimuth: self.view_azimuth as f32,
            elevation: (90.0 - self.view_zenith) as f32,
            fov_y: 1.0,
            width: 1,
            height: 1,
        }
    }
}

/// The directions of a list (a file, or stdin for `-`), each checked, errors naming the line.
fn read_directions(source: &std::path::Path) -> anyhow::Result<Vec<Direction>> {
    let name = source.display().to_string();
    let reader: Box<dyn BufRead> = if name == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(source).with_context(|| format!("reading {name}"))?;
        Box::new(std::io::BufReader::new(file))
    };
    let mut out = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        let line = line.with_context(|| format!("reading {name}"))?;
        let parsed = Direction::parse(&line).and_then(|d| {
            if let Some(d) = d {
                d.check()?;
            }
            Ok(d)
        });
        match parsed.with_context(|| format!("{name}, line {}", i + 1))? {
            Some(d) => out.push(d),
            None => continue,
        }
    }
    if out.is_empty() {
        bail!("{name} lists no directions");
    }
    Ok(out)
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

/// What a probe needs per method, made once per call: the renderer and the f64 mirror.
struct Probed {
    method: Method,
    params: SkyParams,
    renderer: SkyRenderer,
    mirror: Box<dyn SkyModel>,
}

/// An f64 radiance as the GPU's float target reads back: through the scene's colour matrix into
/// sRGB's gamut and back (`as_read_back`). A night horizon 1° up, its blue dimmed a thousandfold,
/// lies outside the gamut: compared raw, the GPU's blue read 123 % off its own mirror.
fn as_rendered(params: &SkyParams, radiance: [f64; 3]) -> [f64; 3] {
    as_read_back(&Display::for_scene(params).colour, radiance)
}

impl Probed {
    /// The method's line for direction `d`.
    fn probe(&mut self, ctx: &GpuContext, d: &Direction) -> anyhow::Result<Line> {
        self.params.sun.zenith = d.sun_zenith;
        self.params.sun.azimuth = d.sun_azimuth;
        update(ctx, &mut self.renderer, &self.params)?;
        let camera = d.camera();
        let p = render_frame(ctx, &mut self.renderer, &camera, 0.0)?.radiance[0];
        let view = direction(d.view_zenith.to_radians(), d.view_azimuth.to_radians());
        let sun = direction(d.sun_zenith.to_radians(), d.sun_azimuth.to_radians());
        let note = if self.mirror.clamped(view, sun) {
            format!("outside {}'s fit: clamped", self.method.name())
        } else {
            String::new()
        };
        Ok(Line {
            method: self.method,
            gpu: [p[0], p[1], p[2]].map(f64::from),
            mirror: as_rendered(
                &self.params,
                render_radiance(&self.params, &camera, 0.0, None, self.mirror.as_ref())[0],
            ),
            note,
        })
    }
}

pub fn run(args: &ProbeArgs) -> anyhow::Result<()> {
    let directions = match &args.directions {
        Some(source) => read_directions(source)?,
        None => {
            // clap requires the three without --directions.
            let d = Direction {
                view_zenith: args.view_zenith.unwrap_or(f64::NAN),
                view_azimuth: args.view_azimuth.unwrap_or(f64::NAN),
                sun_zenith: args.sun_zenith.unwrap_or(f64::NAN),
                sun_azimuth: args.sun_azimuth,
            };
            d.check()?;
            vec![d]
        }
    };
    let mut preset = args.scene.load()?;
    let all = args.lut.method.as_deref() == Some("all");
    let lut_args = LutArgs {
        method: if all { None } else { args.lut.method.clone() },
        ..args.lut.clone()
    };
    preset.render.lut = lut_args.apply(preset.render.lut)?;
    // Each method probed is drawn as named.
    preset.render.quality = skydome::quality::Quality::Fixed;
    preset.sun.date = None;
    preset.sun.zenith = directions[0].sun_zenith;
    preset.sun.azimuth = directions[0].sun_azimuth;
    preset.moon.visible = false;
    preset.clouds.cover = 0.0;
    preset.render.star_brightness = 0.0;
    let base = SkyParams::from_preset(&preset)?;
    let methods: Vec<Method> = if all {
        Method::ALL.to_vec()
    } else {
        vec![base.render.lut.method]
    };
    let ctx = GpuContext::new()?;
    let target = SkyTarget::color(radiance_format(&ctx));
    let mut probed = methods
        .into_iter()
        .map(|method| {
            let mut params = base.clone();
            params.render.lut.method = method;
            Ok(Probed {
                method,
                renderer: SkyRenderer::new(&ctx, target, &params)?,
                mirror: for_method(&params.atmosphere, &params.render.lut),
                params,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let cache = args
        .cache
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join("skydome-reference-cache"));
    let reference_model =
        (!args.no_reference).then(|| reference_model(&base.atmosphere, Some(&cache)));
    let reference = |d: &Direction| {
        reference_model.as_ref().map(|m| {
            let mut params = base.clone();
            params.sun.zenith = d.sun_zenith;
            params.sun.azimuth = d.sun_azimuth;
            as_rendered(
                &params,
                render_radiance(&params, &d.camera(), 0.0, None, m)[0],
            )
        })
    };
    // The reference with its multiple scattering (Hillaire's Ψ) replaced by every order traced.
    let full_reference = |d: &Direction, reference: Option<Rgb>| {
        let (m, r) = (reference_model.as_ref()?, reference?);
        if args.paths == 0 || d.view_zenith >= 90.0 {
            return None;
        }
        let view = direction(d.view_zenith.to_radians(), d.view_azimuth.to_radians());
        let sun = direction(d.sun_zenith.to_radians(), d.sun_azimuth.to_radians());
        let nu = (0..3).map(|c| view[c] * sun[c]).sum::<f64>();
        let isotropic = m.inscatter_parts(view[1], false, sun[1], nu).multiple;
        let traced = multiple_scattering(m, view[1], sun[1], nu, args.paths, 1);
        let mean = std::array::from_fn(|c| r[c] - isotropic[c] + traced.mean[c]);
        Some((mean, traced.std_error))
    };
    if args.directions.is_some() {
        // (method, sun zenith) → relative errors against the full reference.
        let mut summary = std::collections::BTreeMap::<(&str, u64), Vec<f64>>::new();
        for d in &directions {
            let lines = probed
                .iter_mut()
                .map(|p| p.probe(&ctx, d))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let reference = reference(d);
            let full = full_reference(d, reference);
            let mut out = json!({
                "view_zenith": d.view_zenith,
                "view_azimuth": d.view_azimuth,
                "sun_zenith": d.sun_zenith,
                "sun_azimuth": d.sun_azimuth,
                "reference": reference,
                "methods": method_rows(&lines, reference, full.map(|f| f.0)),
            });
            if let Some((mean, std_error)) = full {
                out["full_reference"] = json!(mean);
                out["full_reference_std_error"] = json!(std_error);
                for l in &lines {
                    let errors = summary
                        .entry((l.method.name(), d.sun_zenith.to_bits()))
                        .or_default();
                    errors.extend(relative(l.gpu, mean));
                }
            }
            println!("{}", serde_json::to_string(&out)?);
        }
        if !summary.is_empty() {
            eprintln!("against the full multiple-scattering reference ({} paths per channel): mean / max relative error", args.paths);
            for ((method, zenith), errors) in &summary {
                let mean = errors.iter().sum::<f64>() / errors.len() as f64;
                let max = errors.iter().copied().fold(0.0, f64::max);
                eprintln!(
                    "  {method:<14} sun zenith {:>5.1}°: {:>6.2} % / {:>6.2} %  ({} directions)",
                    f64::from_bits(*zenith),
                    100.0 * mean,
                    100.0 * max,
                    errors.len() / 3
                );
            }
        }
        return Ok(());
    }
    let d = directions[0];
    let lines = probed
        .iter_mut()
        .map(|p| p.probe(&ctx, &d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let reference = reference(&d);
    if args.json {
        let out = json!({
            "params": {
                "view_zenith_deg": d.view_zenith,
                "view_azimuth_deg": d.view_azimuth,
                "sun_zenith_deg": d.sun_zenith,
                "sun_azimuth_deg": d.sun_azimuth,
                "atmosphere": base.atmosphere,
                "lut": base.render.lut,
                "adapter": ctx.describe(),
            },
            "reference": reference,
            "methods": method_rows(&lines, reference, None),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "view zenith {}°, azimuth {}°; sun zenith {}°, azimuth {}°; adapter: {}",
        d.view_zenith,
        d.view_azimuth,
        d.sun_zenith,
        d.sun_azimuth,
        ctx.describe()
    );
    let fmt = |v: Rgb| format!("{:.4e} {:.4e} {:.4e}", v[0], v[1], v[2]);
    let worst = |v: Rgb| v.iter().copied().fold(0.0, f64::max);
    println!(
        "radiance (r, g, b) W/m²/sr/nm, as rendered (no clouds, moon or stars; the f64 values \
         through the target's colour and back, as the GPU's are read)\n"
    );
    println!(
        "{:<14} {:<36} {:>12} {:>12}  note",
        "method", "GPU", "vs mirror", "vs reference"
    );
    if let Some(r) = reference {
        println!("{:<14} {:<36}", "reference", fmt(r));
    }
    for l in &lines {
        let vs_reference = reference.map_or("-".to_string(), |r| {
            format!("{:.2e}", worst(relative(l.gpu, r)))
        });
        println!(
            "{:<14} {:<36} {:>12.2e} {:>12}  {}",
            l.method.name(),
            fmt(l.gpu),
            worst(relative(l.gpu, l.mirror)),
            vs_reference,
            l.note
        );
    }
    println!(
        "\nvs mirror: the GPU against the same method in f64 (implementation error); vs \
         reference: against the f64 physical reference (model error). Largest channel, relative."
    );
    Ok(())
}

/// The methods' JSON rows: GPU, mirror and their differences (`null` against no reference;
/// against the full reference only where there is one).
fn method_rows(
    lines: &[Line],
    reference: Option<Rgb>,
    full: Option<Rgb>,
) -> Vec<serde_json::Value> {
    lines
        .iter()
        .map(|l| {
            let mut row = json!({
                "method": l.method.name(),
                "gpu": l.gpu,
                "cpu_mirror": l.mirror,
                "gpu_vs_mirror": relative(l.gpu, l.mirror),
                "gpu_vs_reference": reference.map(|r| relative(l.gpu, r)),
                "note": l.note,
            });
            if let Some(f) = full {
                row["gpu_vs_full_reference"] = json!(relative(l.gpu, f));
            }
            row
        })
        .collect()
}
