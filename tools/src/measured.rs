//! `skydome measured`: skydome against real skies. Each capture (a JSON file of the format of
//! `tests/data/measured-skies/README.md`: the spectral radiance of a clear sky in 81 directions,
//! measured by a spectroradiometer) is drawn by the renderer in those directions, with the
//! capture's sun, through the path the dome's pixels take (a 1×1 HDR render looking exactly
//! there); the tool prints, per capture and method, how far the radiance and the colour are
//! from what was measured.
//!
//! Radiance: the mean and max |relative error| over directions and channels, the mean signed
//! error and the RMSE per channel, and the split into level (the one factor that best scales the
//! model onto the sky) and shape (what remains once it is divided out).
//!
//! Colour: each direction's CIE XYZ, the model's from its three samples through the spectrum
//! they stand for (`colour::samples_to_xyz`) and the sky's from its whole 10 nm spectrum, both
//! taken to the same luminance (so colour and brightness are judged apart) and compared in
//! CIELAB (D65 white) by ΔE2000. Two rows measure the conversion alone on the sky's own
//! samples: `samples` (skydome's conversion) and `samples as sRGB` (the samples written straight
//! into linear sRGB, as skydome did before it had one).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use glam::DVec3;
use serde_json::json;
use skydome::colour::{ciede2000, lab, samples_to_xyz, spectrum_to_xyz, D65_WHITE, SRGB_TO_XYZ};
use skydome::gpu::GpuContext;
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::model::Rgb;
use skydome::scene::SkyParams;
use skydome_harness::bench::radiance_format;
use skydome_harness::headless::render_directions;

use crate::{LutArgs, SceneArgs};

#[derive(Args, Debug)]
pub struct MeasuredArgs {
    /// Captures: JSON files as in tests/data/measured-skies.
    #[arg(required = true, value_name = "CAPTURE.json")]
    captures: Vec<PathBuf>,
    #[command(flatten)]
    scene: SceneArgs,
    /// LUT sizes; `--method NAME` draws one method (default: physical, hoffman, preetham).
    #[command(flatten)]
    lut: LutArgs,
    /// One JSON object per capture and method instead of tables.
    #[arg(long)]
    json: bool,
}

/// One measured direction.
struct Sample {
    view: [f64; 3],
    /// Radiance at 680, 550, 440 nm (the model's channels), W·m⁻²·sr⁻¹·nm⁻¹.
    rgb: Rgb,
    /// CIE XYZ of the whole spectrum.
    xyz: DVec3,
}

/// One capture: the sun, and the directions.
struct Capture {
    id: String,
    sun_zenith: f64,
    sun_azimuth: f64,
    samples: Vec<Sample>,
}

fn number(v: &serde_json::Value, key: &str, file: &Path) -> anyhow::Result<f64> {
    v.get(key)
        .and_then(serde_json::Value::as_f64)
        .with_context(|| format!("{}: `{key}` is missing or not a number", file.display()))
}

/// The array of numbers under `key` of `v`, refused whole if any entry is not a number.
fn numbers(v: &serde_json::Value, key: &str, file: &Path, at: &str) -> anyhow::Result<Vec<f64>> {
    v.get(key)
        .and_then(serde_json::Value::as_array)
        .and_then(|a| a.iter().map(serde_json::Value::as_f64).collect())
        .with_context(|| {
            format!(
                "{}: {at}`{key}` is missing or not an array of numbers",
                file.display()
            )
        })
}

fn load(file: &Path) -> anyhow::Result<Capture> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", file.display()))?;
    let sun = v
        .get("sun")
        .with_context(|| format!("{}: no `sun`", file.display()))?;
    let nm = numbers(&v, "spectrum_nm", file, "")?;
    let directions = v
        .get("directions")
        .and_then(serde_json::Value::as_array)
        .with_context(|| format!("{}: no `directions` array", file.display()))?;
    let mut samples = Vec::new();
    for (i, d) in directions.iter().enumerate() {
        let at = |key: &str| number(d, key, file).with_context(|| format!("direction {i}"));
        let spectrum = numbers(d, "spectrum", file, &format!("direction {i}: "))?;
        if spectrum.len() != nm.len() || nm.len() < 2 {
            bail!(
                "{}: direction {i}: {} spectrum values for {} wavelengths",
                file.display(),
                spectrum.len(),
                nm.len()
            );
        }
        let (zenith, azimuth) = (at("view_zenith")?, at("view_azimuth")?);
        samples.push(Sample {
            view: direction(zenith.to_radians(), azimuth.to_radians()),
            rgb: [
                at("radiance_680")?,
                at("radiance_550")?,
                at("radiance_440")?,
            ],
            xyz: spectrum_to_xyz(|l| skydome::colour::spectrum::interpolate(&nm, &spectrum, l)),
        });
    }
    if samples.is_empty() {
        bail!("{}: no directions", file.display());
    }
    let id = v
        .pointer("/capture/id")
        .and_then(serde_json::Value::as_str)
        .map_or_else(|| file.display().to_string(), str::to_owned);
    Ok(Capture {
        id,
        sun_zenith: number(sun, "zenith", file)?,
        sun_azimuth: number(sun, "azimuth", file)?,
        samples,
    })
}

/// The sky `params` draws in each of `views`: one 1×1 HDR render per view, looking exactly
/// there (the pixel's centre ray), in one submit; the model's samples back.
fn drawn(ctx: &GpuContext, params: &SkyParams, views: &[[f64; 3]]) -> anyhow::Result<Vec<Rgb>> {
    let views: Vec<_> = views.iter().map(|v| (*v, 0.0)).collect();
    let (pixels, light) = render_directions(ctx, params, radiance_format(ctx), &views)?;
    let physical = light.physical();
    Ok(pixels
        .iter()
        .map(|px| (physical * DVec3::from_array(px.map(f64::from))).to_array())
        .collect())
}

/// How far one method's sky is from a capture.
#[derive(Debug, serde::Serialize)]
struct Figures {
    mean_abs_rel: f64,
    max_abs_rel: f64,
    /// Per channel (680, 550, 440 nm).
    mean_signed: Rgb,
    rmse: Rgb,
    /// The factor that best scales the model onto the sky, and the mean |relative error|
    /// after it.
    level: f64,
    shape: f64,
    delta_e_mean: f64,
    delta_e_max: f64,
}

/// Colour at a fixed luminance (Y = 0.4 of the white's 1: L* 69.5), in CIELAB.
fn chromatic_lab(xyz: DVec3) -> [f64; 3] {
    lab(xyz * (0.4 / xyz.y.max(1e-30)), D65_WHITE)
}

fn colour_figures(capture: &Capture, xyz: impl Fn(usize) -> DVec3) -> (f64, f64) {
    let de: Vec<f64> = capture
        .samples
        .iter()
        .enumerate()
        .map(|(i, s)| ciede2000(chromatic_lab(xyz(i)), chromatic_lab(s.xyz)))
        .collect();
    let mean = de.iter().sum::<f64>() / de.len() as f64;
    (mean, de.iter().copied().fold(0.0, f64::max))
}

fn figures(capture: &Capture, model: &[Rgb]) -> Figures {
    let n = capture.samples.len() as f64;
    let mut rel = Vec::new();
    let (mut signed, mut square) = ([0.0; 3], [0.0; 3]);
    for (s, m) in capture.samples.iter().zip(model) {
        for c in 0..3 {
            let e = (m[c] - s.rgb[c]) / s.rgb[c];
            rel.push(e);
            signed[c] += e / n;
            square[c] += (m[c] - s.rgb[c]).powi(2) / n;
        }
    }
    // Least squares of k·m/s against 1: k = Σ r / Σ r².
    let ratios: Vec<f64> = rel.iter().map(|e| 1.0 + e).collect();
    let level = ratios.iter().sum::<f64>() / ratios.iter().map(|r| r * r).sum::<f64>();
    let shape = ratios.iter().map(|r| (level * r - 1.0).abs()).sum::<f64>() / ratios.len() as f64;
    let to_xyz = samples_to_xyz();
    let (delta_e_mean, delta_e_max) =
        colour_figures(capture, |i| to_xyz * DVec3::from_array(model[i]));
    Figures {
        mean_abs_rel: rel.iter().map(|e| e.abs()).sum::<f64>() / rel.len() as f64,
        max_abs_rel: rel.iter().copied().fold(0.0, |m, e| e.abs().max(m)),
        mean_signed: signed,
        rmse: square.map(f64::sqrt),
        level,
        shape,
        delta_e_mean,
        delta_e_max,
    }
}

pub fn run(args: &MeasuredArgs) -> anyhow::Result<()> {
    let captures = args
        .captures
        .iter()
        .map(|f| load(f))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let mut preset = args.scene.load()?;
    let one = args.lut.method.is_some();
    preset.render.lut = args.lut.apply(preset.render.lut)?;
    // Each method is drawn as named.
    preset.render.quality = skydome::quality::Quality::Fixed;
    preset.sun.date = None;
    preset.moon.visible = false;
    preset.clouds.cover = 0.0;
    preset.render.star_brightness = 0.0;
    let methods = if one {
        vec![preset.render.lut.method]
    } else {
        vec![Method::Physical, Method::Hoffman, Method::Preetham]
    };
    let ctx = GpuContext::new()?;
    let to_xyz = samples_to_xyz();
    for capture in &captures {
        preset.sun.zenith = capture.sun_zenith;
        preset.sun.azimuth = capture.sun_azimuth;
        let views: Vec<[f64; 3]> = capture.samples.iter().map(|s| s.view).collect();
        // The conversion alone, on the sky's own three samples.
        let own = |f: &dyn Fn(Rgb) -> DVec3| colour_figures(capture, |i| f(capture.samples[i].rgb));
        let conversion = own(&|rgb| to_xyz * DVec3::from_array(rgb));
        let as_srgb = own(&|rgb| SRGB_TO_XYZ * DVec3::from_array(rgb));
        if args.json {
            println!(
                "{}",
                json!({"capture": capture.id, "row": "samples", "delta_e_mean": conversion.0,
                       "delta_e_max": conversion.1})
            );
            println!(
                "{}",
                json!({"capture": capture.id, "row": "samples as sRGB", "delta_e_mean": as_srgb.0,
                       "delta_e_max": as_srgb.1})
            );
        } else {
            println!(
                "{}: sun zenith {:.2}°, azimuth {:.2}°, {} directions",
                capture.id,
                capture.sun_zenith,
                capture.sun_azimuth,
                views.len()
            );
            println!(
                "  {:<16} {:>8} {:>7} {:>22} {:>6} {:>7} {:>8} {:>7}",
                "row",
                "mean|rel|",
                "max",
                "signed 680/550/440",
                "level",
                "shape",
                "ΔE mean",
                "ΔE max"
            );
            for (row, (mean, max)) in [("samples", conversion), ("samples as sRGB", as_srgb)] {
                println!(
                    "  {row:<16} {:>8} {:>7} {:>22} {:>6} {:>7} {mean:>8.2} {max:>7.2}",
                    "", "", "", "", ""
                );
            }
        }
        for &method in &methods {
            let mut p = preset.clone();
            p.render.lut.method = method;
            let params = SkyParams::from_preset(&p)?;
            let model = drawn(&ctx, &params, &views)?;
            let f = figures(capture, &model);
            if args.json {
                println!(
                    "{}",
                    json!({"capture": capture.id, "row": method.name(), "figures": f})
                );
            } else {
                let pc = |v: f64| format!("{:+.0}", 100.0 * v);
                println!(
                    "  {:<16} {:>7.1}% {:>6.0}% {:>22} {:>6.3} {:>6.1}% {:>8.2} {:>7.2}",
                    method.name(),
                    100.0 * f.mean_abs_rel,
                    100.0 * f.max_abs_rel,
                    format!(
                        "{} / {} / {} %",
                        pc(f.mean_signed[0]),
                        pc(f.mean_signed[1]),
                        pc(f.mean_signed[2])
                    ),
                    f.level,
                    100.0 * f.shape,
                    f.delta_e_mean,
                    f.delta_e_max
                );
            }
        }
    }
    Ok(())
}
