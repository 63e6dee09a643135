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
    capture_params, colour_figures, drawn, figures, fit_aerosol, load,
};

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
    let methods = if one {
        vec![preset.render.lut.method]
    } else {
        vec![Method::Physical, Method::Hoffman, Method::Preetham]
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
        }
    }
    Ok(())
}
