//! `skydome stability`: every method over the whole domain against the f64 reference model, or
//! with `--paths` the full multiple-scattering reference (`model::full_reference`) — sun
//! zenith 0–110°, view zenith 0–90° at three azimuths from the sun, clear to heavy haze, ground
//! to 10 km — as heat maps of relative error and a table of where each method exceeds 1 %, 10 %
//! and 50 % and where it gives NaN, infinite or negative values.
//!
//! Methods are evaluated by their f64 mirrors (`skydome::lut::for_method`, the LUT methods
//! without their tables' interpolation): the map is about where a *model* fails; the GPU's
//! agreement with each mirror is what the GPU tests hold (1 % for the LUT methods, f32 rounding
//! for the per-pixel ones). Values are checked before any clamp the renderer applies; Preetham's
//! own clamping into its fit is counted separately.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use rayon::prelude::*;
use skydome::atmosphere::Atmosphere;
use skydome::atmosphere::EARTH_OZONE;
use skydome::lut::for_method;
use skydome::lut::{LutSettings, Method};
use skydome::model::full_reference::{DirectionGrid, FullReference};
use skydome::model::geometry::direction;
use skydome::model::SkyModel;
use skydome_harness::bench::reference_model;

use crate::chart::draw_text;

#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// Output folder for the heat maps and the table (created if missing).
    #[arg(long, value_name = "DIR", default_value = "stability")]
    out: PathBuf,
    /// Two atmospheres (clear and hazy, on the ground) and a coarser grid.
    #[arg(long)]
    quick: bool,
    /// Paths per channel of the full multiple-scattering reference at each traced direction
    /// (every sun of the grid × `TRACED_ZENITH` × the azimuths); 0: the f64 reference model
    /// alone (the default: the map's 1 % line needs the tracer's noise well under 1 % of the
    /// sky, about 20 000 paths, over an hour for the full map on two cores; at 1000 the noise,
    /// 1.3 % by day, marks most of the grid).
    #[arg(long, value_name = "N", default_value_t = 0)]
    paths: u32,
}

/// The view zenith angles the reference's multiple scattering is traced at (interpolated
/// between), crowded at the horizon.
const TRACED_ZENITH: [f64; 8] = [0.0, 30.0, 60.0, 75.0, 85.0, 88.0, 89.5, 90.0];

/// Relative errors are taken against at least this radiance, W/m²/sr/nm (1e-5 of the noon
/// zenith sky): below it the sky is night and only absolute error means anything.
const FLOOR: f64 = 1e-6;

/// One atmosphere of the domain.
struct Case {
    name: String,
    atmosphere: Atmosphere,
}

fn cases(quick: bool) -> Vec<Case> {
    let hazes: &[(&str, Option<f64>)] = if quick {
        &[("clear", None), ("hazy", Some(5.0))]
    } else {
        &[("clear", None), ("hazy", Some(5.0)), ("heavy", Some(10.0))]
    };
    let altitudes: &[f64] = if quick {
        &[0.0]
    } else {
        &[0.0, 2000.0, 10000.0]
    };
    hazes
        .iter()
        .flat_map(|&(haze, turbidity)| {
            altitudes.iter().map(move |&h| Case {
                name: format!("{haze} h={}km", h / 1000.0),
                atmosphere: Atmosphere {
                    turbidity,
                    viewer_altitude: h,
                    ozone_absorption: EARTH_OZONE,
                    ..Atmosphere::default()
                },
            })
        })
        .collect()
}

/// What one method did in one cell: the worst relative error over the azimuths, and flags.
#[derive(Clone, Copy, Default)]
struct Cell {
    error: f64,
    invalid: bool,
    clamped: bool,
}

/// The grid: sun zeniths (x), view zeniths (y), azimuths from the sun.
struct Grid {
    sun: Vec<f64>,
    view: Vec<f64>,
    azimuths: Vec<f64>,
}

impl Grid {
    fn new(quick: bool) -> Self {
        let step = if quick { 10.0 } else { 5.0 };
        let range = |end: f64, step: f64| {
            (0..=(end / step) as u32)
                .map(|i| f64::from(i) * step)
                .collect::<Vec<_>>()
        };
        Self {
            sun: range(110.0, step),
            view: range(90.0, step / 2.0),
            azimuths: vec![0.0, 90.0, 180.0],
        }
    }
}

fn evaluate(model: &dyn SkyModel, reference: &[[f64; 3]], grid: &Grid) -> Vec<Cell> {
    let n = grid.azimuths.len();
    (0..grid.sun.len() * grid.view.len())
        .into_par_iter()
        .map(|i| {
            let (s, v) = (i % grid.sun.len(), i / grid.sun.len());
            let sun = direction(grid.sun[s].to_radians(), 0.0);
            let mut cell = Cell::default();
            for (k, az) in grid.azimuths.iter().enumerate() {
                let view = direction(grid.view[v].to_radians(), az.to_radians());
                let got = model.sample(view, sun).inscatter;
                let want = reference[i * n + k];
                for c in 0..3 {
                    if !got[c].is_finite() || got[c] < 0.0 {
                        cell.invalid = true;
                        continue;
                    }
                    let e = (got[c] - want[c]).abs() / want[c].max(FLOOR);
                    cell.error = cell.error.max(e);
                }
                cell.clamped |= model.clamped(view, sun);
            }
            cell
        })
        .collect()
}

/// Colour of an error: green under 1 %, yellow to 10 %, orange to 50 %, red above; magenta for
/// NaN, infinite or negative.
fn color(cell: &Cell) -> [u8; 3] {
    if cell.invalid {
        return [220, 0, 220];
    }
    let e = cell.error;
    match e {
        e if e < 0.01 => [40, 160, 70],
        e if e < 0.1 => [230, 210, 60],
        e if e < 0.5 => [240, 140, 40],
        _ => [200, 30, 30],
    }
}

pub fn run(args: &StabilityArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let grid = Grid::new(args.quick);
    let cache = std::env::temp_dir().join("skydome-reference-cache");
    let methods = Method::ALL;
    let (cw, ch) = if args.quick {
        (16u32, 8u32)
    } else {
        (8u32, 4u32)
    };
    let map_w = cw * grid.sun.len() as u32;
    let map_h = ch * grid.view.len() as u32;
    let mut table = String::from(
        "atmosphere,method,cells,over_1pct,over_10pct,over_50pct,invalid,clamped,worst\n",
    );
    println!(
        "{:<16} {:<14} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10}",
        "atmosphere", "method", ">1%", ">10%", ">50%", "invalid", "clamped", "worst"
    );
    for case in cases(args.quick) {
        let model = reference_model(&case.atmosphere, Some(&cache));
        let traced = DirectionGrid {
            zenith: TRACED_ZENITH.to_vec(),
            azimuth: grid.azimuths.clone(),
        };
        let references: Vec<FullReference> = grid
            .sun
            .iter()
            .map(|z| {
                let sun = direction(z.to_radians(), 0.0);
                FullReference::trace(model.clone(), sun, traced.clone(), args.paths)
            })
            .collect();
        let points: Vec<[f64; 3]> = (0..grid.sun.len() * grid.view.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let (s, v) = (i % grid.sun.len(), i / grid.sun.len());
                let sun = direction(grid.sun[s].to_radians(), 0.0);
                let (reference, zenith) = (&references[s], grid.view[v].to_radians());
                grid.azimuths.iter().map(move |az| {
                    let view = direction(zenith, az.to_radians());
                    reference.sample(view, sun).inscatter
                })
            })
            .collect();
        let margin = 50;
        let mut img = image::RgbImage::from_pixel(
            methods.len() as u32 * (map_w + margin) + margin,
            map_h + 3 * margin + 20,
            image::Rgb([255, 255, 255]),
        );
        draw_text(
            &mut img,
            margin as i32,
            8,
            &format!("{}: relative error against the reference", case.name),
            [20, 20, 20],
        )?;
        for (m, method) in methods.iter().enumerate() {
            let lut = LutSettings {
                method: *method,
                ..LutSettings::default()
            };
            let model = for_method(&case.atmosphere, &lut);
            let cells = evaluate(model.as_ref(), &points, &grid);
            let x0 = margin + m as u32 * (map_w + margin);
            for (i, cell) in cells.iter().enumerate() {
                let (s, v) = ((i % grid.sun.len()) as u32, (i / grid.sun.len()) as u32);
                for dy in 0..ch {
                    for dx in 0..cw {
                        img.put_pixel(
                            x0 + s * cw + dx,
                            2 * margin + v * ch + dy,
                            image::Rgb(color(cell)),
                        );
                    }
                }
            }
            draw_text(
                &mut img,
                x0 as i32,
                (margin + 10) as i32,
                method.name(),
                [20, 20, 20],
            )?;
            let count = |f: &dyn Fn(&Cell) -> bool| cells.iter().filter(|c| f(c)).count();
            let share = |n: usize| 100.0 * n as f64 / cells.len() as f64;
            let (o1, o10, o50) = (
                count(&|c| c.error > 0.01),
                count(&|c| c.error > 0.1),
                count(&|c| c.error > 0.5),
            );
            let (invalid, clamped) = (count(&|c| c.invalid), count(&|c| c.clamped));
            let worst = cells.iter().map(|c| c.error).fold(0.0, f64::max);
            println!(
                "{:<16} {:<14} {:>7.1}% {:>7.1}% {:>7.1}% {:>8} {:>8} {:>10.3e}",
                case.name,
                method.name(),
                share(o1),
                share(o10),
                share(o50),
                invalid,
                clamped,
                worst
            );
            table.push_str(&format!(
                "{},{},{},{o1},{o10},{o50},{invalid},{clamped},{worst:.4e}\n",
                case.name,
                method.name(),
                cells.len()
            ));
        }
        let axes = format!(
            "x: sun zenith 0-{} deg, y: view zenith 0 (top) - 90 deg, worst of 3 azimuths",
            grid.sun.last().copied().unwrap_or(0.0)
        );
        let y = (map_h + 2 * margin + 6) as i32;
        draw_text(&mut img, margin as i32, y, &axes, [20, 20, 20])?;
        let legend = "green <1%  yellow <10%  orange <50%  red >50%  magenta nan/inf/neg";
        draw_text(&mut img, margin as i32, y + 20, legend, [20, 20, 20])?;
        let file = args
            .out
            .join(format!("{}.png", case.name.replace([' ', '='], "_")));
        skydome::atomic_file::write_atomically(&file, |tmp| img.save(tmp))?;
        println!("wrote {}", file.display());
    }
    let file = args.out.join("stability.csv");
    skydome::atomic_file::write_bytes(&file, table)?;
    println!("wrote {}", file.display());
    Ok(())
}
