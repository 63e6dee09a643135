//! `skydome bench`: methods × LUT sizes × sample counts, each measured in one run for GPU bake
//! time, frame time, LUT memory and error against the full multiple-scattering reference over the scene set; the CPU
//! bakes and the `noise` crate as peers; CSV, JSON and charts.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use noise::{Fbm, MultiFractal, NoiseFn, Perlin};
use rayon::prelude::*;
use skydome::clouds::CloudNoise;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutSettings, Method};
use skydome::metrics::ImageError;
use skydome::passes::{CloudBaker, LutBaker};
use skydome::quality::BenchScene;
use skydome::quality::{BenchRow, BenchTable, Peer, SceneError};
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::GpuContext;
use skydome_harness::bench::{measure, measuring_renderer, scene_params, scenes, References};
use skydome_harness::headless::{time_frames, time_frames_of};

use crate::chart::{Chart, Series};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// A short run (about two minutes on two cores of a software GPU once its reference images
    /// are cached): one size of each method, three clear scenes,
    /// smaller error images and frames (640×360), one sample of each time, 1000 traced paths.
    #[arg(long)]
    quick: bool,
    /// Output folder for bench.csv, bench.json and the charts (created if missing).
    #[arg(long, value_name = "DIR", default_value = "bench")]
    out: PathBuf,
    /// Folder caching the f64 reference images (by a hash of what they depend on).
    #[arg(long, value_name = "DIR")]
    cache: Option<PathBuf>,
    /// Paths per channel of the full multiple-scattering reference at each of its traced
    /// directions (`bench::reference_grid`); 0: the f64 reference model alone. Default 4000,
    /// 1000 with `--quick`.
    #[arg(long, value_name = "N")]
    paths: Option<u32>,
    /// Measure nothing: print and chart the table of an earlier run (its bench.json).
    #[arg(long, value_name = "FILE")]
    from: Option<PathBuf>,
}

/// The sweep: every method, with LUT sizes and sample counts where it has them.
fn configurations(quick: bool) -> Vec<LutSettings> {
    let base = LutSettings::default();
    // `quick` keeps one size of each family (and the physical tier's two sample counts): a
    // sketch of every axis of the full sweep, each row a few seconds on a software GPU.
    let hoffman: &[(u32, u32)] = if quick {
        &[(256, 128)]
    } else {
        &[(64, 32), (128, 64), (256, 128)]
    };
    let physical: &[(u32, u32, u32, u32)] = if quick {
        &[(64, 32, 16, 8)]
    } else {
        &[(64, 32, 16, 8), (128, 64, 32, 16), (256, 128, 64, 16)]
    };
    let samples: &[u32] = if quick { &[8, 32] } else { &[8, 16, 32] };
    let march: &[u32] = if quick { &[4] } else { &[4, 8, 16] };
    let mut out = Vec::new();
    for &(view_size, sun_size) in hoffman {
        out.push(LutSettings {
            view_size,
            sun_size,
            ..base
        });
    }
    // The panorama's size at the default LUTs (0: the air per pixel, the composition the
    // panorama replaces).
    let panoramas: &[u32] = if quick { &[0] } else { &[0, 64, 128, 512] };
    for &panorama in panoramas {
        out.push(LutSettings { panorama, ..base });
    }
    // The paper's own composition: the air per vertex of the 15° dome.
    out.push(LutSettings {
        per_vertex: true,
        ..base
    });
    for &(view_size, sun_size, twilight_size, azimuth_size) in physical {
        for &s in samples {
            out.push(LutSettings {
                method: Method::Physical,
                view_size,
                sun_size,
                twilight_size,
                azimuth_size,
                samples: s,
                ..base
            });
        }
    }
    // Multiple scattering's band passes (0: Hillaire's isotropic Ψ) at the smallest and the
    // middle physical size: what the real phases cost and buy.
    let smallest = LutSettings {
        method: Method::Physical,
        view_size: 64,
        sun_size: 32,
        twilight_size: 16,
        azimuth_size: 8,
        samples: 8,
        ..base
    };
    let sizes: &[LutSettings] = if quick {
        &[smallest]
    } else {
        &[smallest, LutSettings::physical()]
    };
    for &size in sizes {
        for band_passes in [0, 1] {
            out.push(LutSettings {
                band_passes,
                ..size
            });
        }
        // The light field a haze gets (band 8, six passes of 32 steps): what it costs in the
        // bake and buys in the hazy scenes (the quick run's scenes are clear).
        if !quick {
            out.push(size.haze_field());
        }
    }
    if !quick {
        for panorama in [0, 128] {
            out.push(LutSettings {
                panorama,
                ..LutSettings::physical()
            });
        }
        out.push(LutSettings {
            per_vertex: true,
            ..LutSettings::physical()
        });
    }
    out.push(LutSettings {
        method: Method::HoffmanPixel,
        ..base
    });
    for &s in march {
        out.push(LutSettings {
            method: Method::Raymarch,
            samples: s,
            ..base
        });
    }
    for method in [Method::Preetham, Method::HosekWilkie] {
        out.push(LutSettings { method, ..base });
    }
    out
}

/// The physical tier's light field where it is not the default: ` b{passes}`, and
/// ` l{band} m{steps}` for its band and steps (`b0`: isotropic Ψ; `b6 l6 m32`: the haze's).
fn field_label(s: &LutSettings) -> String {
    let d = LutSettings::default();
    let mut out = match s.band_passes {
        b if b == d.band_passes => String::new(),
        b => format!(" b{b}"),
    };
    if (s.field_band, s.multiple_steps) != (d.field_band, d.multiple_steps) {
        out += &format!(" l{} m{}", s.field_band, s.multiple_steps);
    }
    out
}

/// A label: method, sizes where it has LUTs (the panorama's when it is not the default),
/// samples where it marches, the light field where it is not the default ([`field_label`]).
pub fn label(s: &LutSettings) -> String {
    let panorama = match s.panorama {
        _ if s.per_vertex => " per-vertex".into(),
        p if p == LutSettings::default().panorama => String::new(),
        0 => " per-pixel".into(),
        p => format!(" p{p}"),
    };
    match s.method {
        Method::Hoffman => format!("hoffman {}x{}{panorama}", s.view_size, s.sun_size),
        Method::Physical => {
            let bands = field_label(s);
            format!(
                "physical {}x{}+{}x{} s{}{bands}{panorama}",
                s.view_size, s.sun_size, s.twilight_size, s.azimuth_size, s.samples
            )
        }
        Method::Raymarch => format!("raymarch s{}", s.samples),
        m => m.name().to_string(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn mean_error(errors: &[SceneError]) -> ImageError {
    let n = errors.len().max(1) as f64;
    ImageError {
        rel_rmse: errors.iter().map(|e| e.error.rel_rmse).sum::<f64>() / n,
        max_rel: errors.iter().map(|e| e.error.max_rel).fold(0.0, f64::max),
        delta_e: errors.iter().map(|e| e.error.delta_e).sum::<f64>() / n,
        invalid: errors.iter().map(|e| e.error.invalid).sum(),
    }
}

/// One bake's wall time from submit to completion (`GpuTiming::wall_ms`: lavapipe's
/// compute timestamps cannot be trusted).
fn wall_bake(baker: &mut LutBaker, atm: &skydome::atmosphere::Atmosphere) -> anyhow::Result<f64> {
    Ok(baker.bake(atm)?.wall_ms)
}

/// The frame size of the timings: 1280×720; a quarter of its pixels with `--quick`.
fn frame_size(quick: bool) -> (u32, u32) {
    if quick {
        (640, 360)
    } else {
        (1280, 720)
    }
}

/// The camera frames are timed with, looking south 20° up.
fn frame_camera(quick: bool) -> Camera {
    let (width, height) = frame_size(quick);
    Camera {
        azimuth: 180.0,
        elevation: 20.0,
        fov_y: 70.0,
        width,
        height,
    }
}

/// Measures one configuration.
fn measure_row(
    ctx: &GpuContext,
    lut: LutSettings,
    set: &[BenchScene],
    refs: &mut References,
    quick: bool,
) -> anyhow::Result<BenchRow> {
    let error_size = if quick { (48, 27) } else { (96, 54) };
    let day = BenchScene {
        sun_elevation: 20.0,
        haze: skydome::quality::Haze::Clear,
    };
    // Bake time: the LUT passes alone, median of several.
    let mut baker = LutBaker::new(ctx, lut)?;
    let atm = scene_params(&day, lut).atmosphere;
    // `--quick` takes one of each sample: its table is a sketch of the full one, in about a
    // minute.
    let reps = if quick { 1 } else { 7 };
    let bake_ms = median(
        (0..reps)
            .map(|_| wall_bake(&mut baker, &atm))
            .collect::<Result<_, _>>()?,
    );
    // Frame time into an sRGB target, as an application draws it.
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8UnormSrgb);
    let mut renderer = SkyRenderer::new(ctx, target, &scene_params(&day, lut))?;
    let camera = frame_camera(quick);
    let slow = matches!(lut.method, Method::Raymarch);
    let frames = match (quick, slow) {
        (true, _) | (false, true) => 3,
        _ => 9,
    };
    let frame_ms = median(
        time_frames(ctx, &mut renderer, &camera, frames)?
            .iter()
            .map(|t| t.ms)
            .collect(),
    );
    // The whole composer: the same sky under the clear preset's clouds, by the same renderer
    // (the air's LUTs stay as they were baked).
    let mut composed = scene_params(&day, lut);
    composed.clouds = skydome::SkyParams::default().clouds;
    let composed_ms = median(
        time_frames_of(ctx, &mut renderer, &composed, &camera, frames)?
            .iter()
            .map(|t| t.ms)
            .collect(),
    );
    drop(renderer);
    let mut measuring = measuring_renderer(ctx, &set[0], lut)?;
    let mut errors = Vec::new();
    for scene in set {
        let reference = refs.get(scene, error_size.0, error_size.1);
        errors.push(SceneError {
            scene: *scene,
            error: measure(ctx, &mut measuring, scene, lut, &reference)?,
        });
    }
    Ok(BenchRow {
        label: label(&lut),
        lut,
        bake_ms,
        frame_ms,
        composed_ms,
        memory_bytes: lut.memory_bytes(),
        error: mean_error(&errors),
        scenes: errors,
    })
}

/// CPU bake (all cores) against the GPU bake of the same table.
fn bake_peer(ctx: &GpuContext, lut: LutSettings, reps: usize) -> anyhow::Result<Peer> {
    let day = BenchScene {
        sun_elevation: 20.0,
        haze: skydome::quality::Haze::Clear,
    };
    let atm = scene_params(&day, lut).atmosphere;
    let mut baker = LutBaker::new(ctx, lut)?;
    let (mut gpu, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        gpu.push(wall_bake(&mut baker, &atm)?);
        let start = Instant::now();
        std::hint::black_box(bake_reference(&atm, &lut));
        cpu.push(start.elapsed().as_secs_f64() * 1e3);
    }
    Ok(Peer {
        what: format!("LUT bake, {}", label(&lut)),
        ours_ms: median(gpu),
        theirs_ms: median(cpu),
        theirs: format!(
            "CPU f64 bake of the same table, {} threads",
            rayon::current_num_threads()
        ),
    })
}

/// Our GPU cloud bake against the `noise` crate's fBm of Perlin noise at the same size, layer
/// count and octaves (all cores).
fn noise_peer(ctx: &GpuContext, reps: usize) -> anyhow::Result<Peer> {
    let noise = CloudNoise::default();
    let layers = noise.layers();
    let mut baker = CloudBaker::new(ctx, noise)?;
    let (mut gpu, mut cpu) = (Vec::new(), Vec::new());
    let n = noise.size;
    for _ in 0..reps {
        gpu.push(baker.bake()?.wall_ms);
        let start = Instant::now();
        for layer in &layers {
            let fbm = Fbm::<Perlin>::new(layer.seed)
                .set_octaves(layer.octaves as usize)
                .set_persistence(f64::from(noise.persistence))
                .set_frequency(f64::from(layer.base_cells) / f64::from(n));
            let texels: Vec<f32> = (0..n * n)
                .into_par_iter()
                .map(|i| fbm.get([f64::from(i % n), f64::from(i / n)]) as f32)
                .collect();
            std::hint::black_box(texels);
        }
        cpu.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let octaves: Vec<String> = layers.iter().map(|l| l.octaves.to_string()).collect();
    Ok(Peer {
        what: format!(
            "cloud bake {n}x{n}, {} layers, octaves {}",
            layers.len(),
            octaves.join("/")
        ),
        ours_ms: median(gpu),
        theirs_ms: median(cpu),
        theirs: format!(
            "noise 0.9 Fbm<Perlin> on the CPU, {} threads",
            rayon::current_num_threads()
        ),
    })
}

/// For each per-pixel ray-march row, the cheapest physical-tier LUT row at least as accurate:
/// what precomputation buys at equal error.
pub fn equal_error(table: &BenchTable) -> Vec<(&BenchRow, &BenchRow)> {
    let of = |m: Method| table.rows.iter().filter(move |r| r.lut.method == m);
    of(Method::Raymarch)
        .filter_map(|r| {
            of(Method::Physical)
                .filter(|p| p.error.rel_rmse <= r.error.rel_rmse)
                .min_by(|a, b| {
                    table
                        .family_frame_ms(a)
                        .total_cmp(&table.family_frame_ms(b))
                })
                .map(|p| (r, p))
        })
        .collect()
}

/// The rows on the Pareto front of (frame time, error): no other row is both faster and more
/// accurate. Frame time is the row's family's (`BenchTable::family_frame_ms`): LUT sizes do not
/// change the fragment shader, so the machine's noise must not decide between them.
pub fn pareto(table: &BenchTable) -> Vec<&BenchRow> {
    let cost = |r: &BenchRow| table.family_frame_ms(r);
    let rows = &table.rows;
    let mut front: Vec<&BenchRow> = rows
        .iter()
        .filter(|r| {
            !rows.iter().any(|o| {
                cost(o) <= cost(r)
                    && o.error.rel_rmse <= r.error.rel_rmse
                    && (cost(o) < cost(r) || o.error.rel_rmse < r.error.rel_rmse)
            })
        })
        .collect();
    front.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
    front
}

fn color(m: Method) -> [u8; 3] {
    match m {
        Method::Hoffman => [31, 119, 180],
        Method::Physical => [214, 39, 40],
        Method::HoffmanPixel => [44, 160, 44],
        Method::Raymarch => [148, 103, 189],
        Method::Preetham => [255, 127, 14],
        Method::HosekWilkie => [140, 86, 75],
    }
}

fn series(
    rows: &[BenchRow],
    point: impl Fn(&BenchRow) -> Option<(f64, f64, String)>,
) -> Vec<Series> {
    Method::ALL
        .iter()
        .map(|&m| Series {
            name: m.name().into(),
            color: color(m),
            points: rows
                .iter()
                .filter(|r| r.lut.method == m)
                .filter_map(&point)
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect()
}

fn write_outputs(table: &BenchTable, dir: &std::path::Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut csv = String::from(
        "label,method,view_size,sun_size,twilight_size,azimuth_size,samples,panorama,\
         per_vertex,bake_ms,frame_ms,composed_ms,memory_bytes,rel_rmse,max_rel,delta_e,invalid,pareto\n",
    );
    let front: Vec<String> = pareto(table).iter().map(|r| r.label.clone()).collect();
    for r in &table.rows {
        let s = &r.lut;
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{},{:.6e},{:.6e},{:.4},{},{}\n",
            r.label,
            s.method.name(),
            s.view_size,
            s.sun_size,
            s.twilight_size,
            s.azimuth_size,
            s.samples,
            s.panorama,
            s.per_vertex,
            r.bake_ms,
            r.frame_ms,
            r.composed_ms,
            r.memory_bytes,
            r.error.rel_rmse,
            r.error.max_rel,
            r.error.delta_e,
            r.error.invalid,
            front.contains(&r.label)
        ));
    }
    let write = |name: &str, text: &str| -> anyhow::Result<PathBuf> {
        let path = dir.join(name);
        skydome::atomic_file::write_bytes(&path, text)?;
        Ok(path)
    };
    let mut files = vec![
        write("bench.csv", &csv)?,
        write("bench.json", &serde_json::to_string_pretty(table)?)?,
    ];
    let speed = Chart {
        title: format!(
            "Error against frame time at {}×{}",
            table.frame_size.0, table.frame_size.1
        ),
        x_label: format!(
            "frame ms, sky pass, {} (front at each method's median)",
            table.adapter.split(" (").next().unwrap_or("")
        ),
        y_label: "relative RMSE against the full reference (mean over scenes)".into(),
        // Labels on the front only: elsewhere they would pile up.
        series: series(&table.rows, |r| {
            let label = if front.contains(&r.label) {
                short(&r.label)
            } else {
                String::new()
            };
            Some((r.frame_ms, r.error.rel_rmse, label))
        }),
        front: pareto(table)
            .iter()
            .map(|r| (table.family_frame_ms(r), r.error.rel_rmse))
            .collect(),
        front_label: "Pareto front".into(),
    };
    let bake = Chart {
        title: "LUT bake time against LUT size".into(),
        x_label: "texels of the LUTs".into(),
        y_label: "GPU bake time, ms".into(),
        series: series(&table.rows, |r| {
            let texels = r.memory_bytes / u64::from(r.lut.format.bytes_per_texel());
            (r.lut.method.uses_luts()).then(|| {
                (
                    texels as f64,
                    r.bake_ms.max(1e-3),
                    // The light field where it is not the default (as in `label`).
                    if r.lut.method.is_physical() {
                        format!("s{}{}", r.lut.samples, field_label(&r.lut))
                    } else {
                        format!("s{}", r.lut.samples)
                    },
                )
            })
        }),
        front: Vec::new(),
        front_label: String::new(),
    };
    for (name, chart) in [("pareto", &speed), ("bake", &bake)] {
        let png = dir.join(format!("{name}.png"));
        chart.write_png(&png)?;
        files.push(png);
        files.push(write(&format!("{name}.svg"), &chart.svg()?)?);
    }
    Ok(files)
}

/// The label without the method (the colour says it).
fn short(label: &str) -> String {
    label
        .split_once(' ')
        .map_or(String::new(), |(_, rest)| rest.to_string())
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if let Some(file) = &args.from {
        let text =
            std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
        let table: BenchTable = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a bench.json table", file.display()))?;
        print_table(&table);
        for f in write_outputs(&table, &args.out)? {
            println!("wrote {}", f.display());
        }
        return Ok(());
    }
    let ctx = GpuContext::new()?;
    let set = scenes(args.quick);
    let configs = configurations(args.quick);
    let cache = args
        .cache
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join("skydome-reference-cache"));
    let paths = args.paths.unwrap_or(if args.quick { 1000 } else { 4000 });
    let mut refs = References::new(Some(&cache), paths);
    let bar = ProgressBar::new(configs.len() as u64 + 4);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    // Where the run's time goes, printed at the end.
    let mut stages: Vec<(String, f64)> = Vec::new();
    let mut lap = Instant::now();
    let mut stage = |name: String| {
        stages.push((name, lap.elapsed().as_secs_f64()));
        lap = Instant::now();
    };
    bar.set_message("f64 reference images");
    for scene in &set {
        let size = if args.quick { (48, 27) } else { (96, 54) };
        refs.get(scene, size.0, size.1);
    }
    stage("the reference images".into());
    bar.inc(1);
    let mut rows = Vec::new();
    for lut in configs {
        bar.set_message(label(&lut));
        rows.push(measure_row(&ctx, lut, &set, &mut refs, args.quick)?);
        stage(label(&lut));
        bar.inc(1);
    }
    bar.set_message("ablation");
    let ablation = {
        let camera = frame_camera(args.quick);
        let target = SkyTarget::color(wgpu::TextureFormat::Rgba8UnormSrgb);
        let params = skydome::SkyParams::default();
        let mut renderer = SkyRenderer::new(&ctx, target, &params)?;
        crate::render::ablation(
            &ctx,
            &mut renderer,
            &camera,
            if args.quick { 5 } else { 15 },
        )?
    };
    stage("the ablation".into());
    bar.set_message("peers: CPU bakes");
    let reps = if args.quick { 1 } else { 5 };
    let mut peers = vec![
        bake_peer(&ctx, LutSettings::default(), reps)?,
        bake_peer(&ctx, LutSettings::physical(), reps)?,
    ];
    bar.inc(1);
    bar.set_message("peers: noise crate");
    peers.push(noise_peer(&ctx, reps)?);
    stage("the peers".into());
    bar.inc(1);
    bar.finish_and_clear();
    let table = BenchTable {
        adapter: ctx.describe(),
        frame_size: frame_size(args.quick),
        error_size: if args.quick { (48, 27) } else { (96, 54) },
        quick: args.quick,
        rows,
        peers,
        ablation,
    };
    print_table(&table);
    let total: f64 = stages.iter().map(|s| s.1).sum();
    println!("time: {total:.0} s");
    for (name, s) in &stages {
        println!("  {name:<48} {s:>6.1} s");
    }
    for f in write_outputs(&table, &args.out)? {
        println!("wrote {}", f.display());
    }
    Ok(())
}

fn print_table(t: &BenchTable) {
    println!("adapter: {}", t.adapter);
    println!(
        "{:<40} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>7}  pareto",
        "configuration", "bake ms", "sky ms", "+clouds", "memory", "rel rmse", "max rel", "dE00"
    );
    let front: Vec<&str> = pareto(t).iter().map(|r| r.label.as_str()).collect();
    for r in &t.rows {
        println!(
            "{:<40} {:>9.3} {:>9.2} {:>9.2} {:>9.1}K {:>10.2e} {:>10.2e} {:>7.3}  {}",
            r.label,
            r.bake_ms,
            r.frame_ms,
            r.composed_ms,
            r.memory_bytes as f64 / 1024.0,
            r.error.rel_rmse,
            r.error.max_rel,
            r.error.delta_e,
            if front.contains(&r.label.as_str()) {
                "*"
            } else {
                ""
            }
        );
    }
    for (raymarch, physical) in equal_error(t) {
        println!(
            "equal error: {} ({:.2} ms, rel rmse {:.2e}) against {} ({:.2} ms, {:.2e}): \
             the LUT is {:.1}x faster",
            raymarch.label,
            t.family_frame_ms(raymarch),
            raymarch.error.rel_rmse,
            physical.label,
            t.family_frame_ms(physical),
            physical.error.rel_rmse,
            t.family_frame_ms(raymarch) / t.family_frame_ms(physical).max(1e-9)
        );
    }
    if !t.ablation.is_empty() {
        println!(
            "\nwhere the frame goes ({}x{}, clear preset with clouds, default LUTs):",
            t.frame_size.0, t.frame_size.1
        );
        crate::render::print_ablation(&t.ablation);
    }
    println!("\npeers (same run):");
    for p in &t.peers {
        println!(
            "  {}: ours (GPU) {:.3} ms, {} {:.3} ms, ratio theirs/ours {:.2}x",
            p.what,
            p.ours_ms,
            p.theirs,
            p.theirs_ms,
            p.theirs_ms / p.ours_ms.max(1e-9)
        );
    }
}
