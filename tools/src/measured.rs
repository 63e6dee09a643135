//! `skydome measured`: skydome against real skies. Each capture (a JSON file of the format of
//! `tests/data/measured-skies/README.md`: the spectral radiance of a clear sky in 81 directions,
//! measured by a spectroradiometer) is drawn by the renderer in those directions, with the
//! capture's sun (its light at the Earth's distance from it on the capture's date), through the
//! path the dome's pixels take (a 1×1 HDR render looking exactly there); the tool prints, per
//! capture and method, how far the radiance and the colour are from what was measured.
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

use std::path::PathBuf;

use clap::Args;
use glam::DVec3;
use serde_json::json;
use skydome::colour::{samples_to_xyz, SRGB_TO_XYZ};
use skydome::gpu::GpuContext;
use skydome::lut::Method;
use skydome::model::Rgb;
use skydome::scene::SkyParams;
use skydome::{SkyRenderer, SkyTarget};
use skydome_harness::bench::radiance_format;
use skydome_harness::measured::{
    capture_params, colour_figures, drawn, figures, fit_aerosol, load, Capture,
};

use crate::chart::{Curve, Panel, Panels};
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
    /// Fit the aerosol to each capture first (its optical depth at 550 nm, Ångström exponent
    /// and single-scattering albedo, through the drawn path of the first method), print it, and
    /// draw every method with it.
    #[arg(long)]
    fit: bool,
    /// Also chart each capture: measured against every method along each ring of the scan, one
    /// panel per ring and channel (`DIR/<capture>.png` and `.svg`).
    #[arg(long, value_name = "DIR")]
    chart: Option<PathBuf>,
}

pub fn run(args: &MeasuredArgs) -> anyhow::Result<()> {
    let captures = args
        .captures
        .iter()
        .map(|f| load(f))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let mut preset = args.scene.load()?;
    let one = args.lut.method.is_some();
    // Each method is drawn as named (capture_params): the arguments change its LUTs.
    preset.render.lut = args.lut.apply(preset.render.lut)?;
    let methods = if one {
        vec![preset.render.lut.method]
    } else {
        vec![
            Method::Physical,
            Method::Hoffman,
            Method::Preetham,
            Method::HosekWilkie,
        ]
    };
    let ctx = GpuContext::new()?;
    let to_xyz = samples_to_xyz();
    // One renderer for every scene: its pipelines compile once, and each scene re-bakes the
    // LUTs it changes.
    let target = SkyTarget::color(radiance_format(&ctx));
    let mut sky = SkyRenderer::new(&ctx, target, &SkyParams::from_preset(&preset)?)?;
    for capture in &captures {
        let mut preset = preset.clone();
        if args.fit {
            let params = capture_params(&preset, capture, methods[0])?;
            let fit = fit_aerosol(&ctx, &mut sky, &params, capture)?;
            let a = fit.aerosol;
            if args.json {
                println!(
                    "{}",
                    json!({"capture": capture.id, "row": "fit", "fit": fit})
                );
            } else {
                println!(
                    "{}: fitted aerosol ({}, {} scenes): --aerosol {:.4},{:.3},{:.3} \
                     (optical depth at 550 nm, Ångström exponent, single-scattering albedo), \
                     rms relative error {:.1} %",
                    capture.id,
                    methods[0].name(),
                    fit.evaluations,
                    a.optical_depth,
                    a.angstrom,
                    a.single_scattering_albedo,
                    100.0 * fit.mean_square_rel.sqrt()
                );
            }
            preset.atmosphere.aerosol = Some(a);
            preset.atmosphere.turbidity = None;
        }
        let views = capture.samples.len();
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
                capture.id, capture.sun_zenith, capture.sun_azimuth, views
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
        let mut drawn_by = Vec::new();
        for &method in &methods {
            let params = capture_params(&preset, capture, method)?;
            let model = drawn(&ctx, &mut sky, &params, capture)?;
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
            drawn_by.push((method, model));
        }
        if let Some(dir) = &args.chart {
            std::fs::create_dir_all(dir)?;
            let file = dir.join(format!("{}.png", capture.id));
            ring_chart(capture, &drawn_by).write(&file)?;
            eprintln!("wrote {} (and .svg)", file.display());
        }
    }
    Ok(())
}

/// The capture's rings (its directions by view zenith, the zenith's lone one left out), each
/// channel a panel: the measured radiance as dots and every method's as a line, against the
/// azimuth from the sun.
fn ring_chart(capture: &Capture, drawn_by: &[(Method, Vec<Rgb>)]) -> Panels {
    let angles: Vec<(f64, f64)> = capture
        .samples
        .iter()
        .map(|s| {
            let zenith = s.view[1].clamp(-1.0, 1.0).acos().to_degrees();
            let azimuth = s.view[0].atan2(s.view[2]).to_degrees() - capture.sun_azimuth;
            (zenith, (azimuth + 540.0).rem_euclid(360.0) - 180.0)
        })
        .collect();
    let mut rings: Vec<f64> = Vec::new();
    for &(zenith, _) in &angles {
        if zenith > 1.0 && !rings.iter().any(|r| (r - zenith).abs() < 1.0) {
            rings.push(zenith);
        }
    }
    rings.sort_by(f64::total_cmp);
    const CHANNELS: [&str; 3] = ["680 nm", "550 nm", "440 nm"];
    const METHODS: [[u8; 3]; 4] = [[40, 90, 200], [230, 120, 20], [40, 160, 90], [150, 60, 170]];
    let mut panels = Vec::new();
    for ring in &rings {
        let on_ring: Vec<usize> = {
            let mut v: Vec<usize> = (0..angles.len())
                .filter(|&i| (angles[i].0 - ring).abs() < 1.0)
                .collect();
            v.sort_by(|&a, &b| angles[a].1.total_cmp(&angles[b].1));
            v
        };
        for (c, channel) in CHANNELS.iter().enumerate() {
            let along = |value: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
                on_ring.iter().map(|&i| (angles[i].1, value(i))).collect()
            };
            let mut curves = vec![Curve {
                name: "measured".into(),
                color: [0, 0, 0],
                points: along(&|i| capture.samples[i].rgb[c]),
                dots: true,
            }];
            for (k, (method, model)) in drawn_by.iter().enumerate() {
                curves.push(Curve {
                    name: method.name().to_string(),
                    color: METHODS[k % METHODS.len()],
                    points: along(&|i| model[i][c]),
                    dots: false,
                });
            }
            panels.push(Panel {
                title: format!("zenith {ring:.1}°, {channel}"),
                curves,
            });
        }
    }
    Panels {
        title: format!(
            "{}: the sky along the scan's rings (sun zenith {:.1}°)",
            capture.id, capture.sun_zenith
        ),
        x_label: "azimuth from the sun, °".into(),
        y_label: "W/m²/sr/nm".into(),
        columns: CHANNELS.len(),
        panels,
    }
}
