//! `skydome bake`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use skydome::lut::reference::bake_reference;
use skydome::lut_file::write_luts;
use skydome::{passes::LutBaker, GpuContext};

use crate::{LutArgs, SceneArgs};

#[derive(Args, Debug)]
pub struct BakeArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    lut: LutArgs,
    /// Output folder for the EXR files and PNG previews (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Timed repetitions of the GPU bake and of the CPU reference; the median is reported.
    #[arg(long, value_name = "N", default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeat: u32,
    /// Time the GPU bake alone, without the f64 CPU reference of each repetition (which for the
    /// haze's light field takes minutes).
    #[arg(long)]
    no_reference: bool,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub fn run(args: &BakeArgs) -> anyhow::Result<()> {
    let preset = args.scene.load()?;
    let settings = args.lut.apply(preset.render.lut)?;
    let atm = &preset.atmosphere;
    let ctx = GpuContext::new()?;
    println!("adapter: {}", ctx.describe());
    let mut baker = LutBaker::new(&ctx, settings)?;
    baker.update(atm)?;
    let data = baker.read_back()?;
    let files = write_luts(&args.out, &data, atm, &settings)?;
    for f in &files {
        println!("wrote {} (+ .png preview)", f.display());
    }

    // Timing: the GPU bake (both passes) and the CPU reference for the same texels, alternated
    // in one run so machine noise hits both alike.
    let (mut gpu, mut wall, mut cpu) = (Vec::new(), Vec::new(), Vec::new());
    let mut source = None;
    for _ in 0..args.repeat {
        let t = baker.bake(atm).context("timing the GPU bake")?;
        source = Some(t.source);
        gpu.push(t.ms);
        wall.push(t.wall_ms);
        if !args.no_reference {
            let start = Instant::now();
            std::hint::black_box(bake_reference(atm, &settings));
            cpu.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    let (g, w) = (median(gpu), median(wall));
    let how = match source {
        Some(skydome::gpu::timing::TimingSource::Timestamps) => "GPU timestamp queries",
        _ => "wall time: this adapter has no timestamp queries",
    };
    println!(
        "LUTs {} ({}x{} view x sun), {:?}; median of {} runs:",
        settings.method.name(),
        settings.view_size,
        settings.sun_size,
        settings.format,
        args.repeat
    );
    println!("  GPU bake      {g:10.3} ms  ({how})");
    println!(
        "  GPU bake      {w:10.3} ms  (wall time, submit to completion; use this on lavapipe)"
    );
    if args.no_reference {
        return Ok(());
    }
    let c = median(cpu);
    println!(
        "  CPU reference {c:10.3} ms  (f64, {} threads)",
        rayon::current_num_threads()
    );
    println!(
        "  CPU / GPU     {:10.1}x  (against the wall time)",
        c / w.max(1e-9)
    );
    Ok(())
}
