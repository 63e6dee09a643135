//! `skydome clouds`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::bail;
use clap::Args;
use skydome::clouds::{bake_reference, shade_reference};
use skydome::format::HalfRounding;
use skydome::noise::Interpolation;
use skydome::{passes::CloudBaker, GpuContext};

use crate::SceneArgs;

#[derive(Args, Debug)]
pub struct CloudsArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Texture side in texels (overrides the preset's clouds.noise.size).
    #[arg(long, value_name = "N")]
    size: Option<u32>,
    /// Octaves asked for; those finer than 2 texels are not computed (the bake says how many).
    #[arg(long, value_name = "N")]
    octaves: Option<u32>,
    /// Amplitude factor per octave, in (0, 1].
    #[arg(long, value_name = "P", allow_hyphen_values = true)]
    persistence: Option<f32>,
    /// Interpolation between lattice points.
    #[arg(long, value_enum)]
    interp: Option<InterpArg>,
    /// Seed of the lattices and of the layers' scroll velocities.
    #[arg(long, value_name = "S")]
    seed: Option<u32>,
    /// Write raw noise layer K (0-based) instead of the shaped, mixed clouds.
    #[arg(long, value_name = "K")]
    layer: Option<u32>,
    /// Time in seconds at which the layers are scrolled and mixed (without --layer).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    time: f64,
    /// Output PNG (8-bit grey: the layer's noise, or the clouds' opacity).
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
    /// Make the picture with the CPU mirror instead of the GPU (both are timed; with no GPU
    /// adapter the CPU mirror runs alone).
    #[arg(long)]
    cpu: bool,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum InterpArg {
    Linear,
    Cosine,
    Cubic,
    Gradient,
}

pub fn run(args: &CloudsArgs) -> anyhow::Result<()> {
    let mut clouds = args.scene.load()?.clouds;
    let noise = &mut clouds.noise;
    noise.size = args.size.unwrap_or(noise.size);
    noise.octaves = args.octaves.unwrap_or(noise.octaves);
    noise.persistence = args.persistence.unwrap_or(noise.persistence);
    noise.seed = args.seed.unwrap_or(noise.seed);
    if let Some(i) = args.interp {
        noise.interpolation = match i {
            InterpArg::Linear => Interpolation::Linear,
            InterpArg::Cosine => Interpolation::Cosine,
            InterpArg::Cubic => Interpolation::Cubic,
            InterpArg::Gradient => Interpolation::Gradient,
        };
    }
    noise.validate(skydome::gpu::PORTABLE_TEXTURE_SIZE)?;
    if let Some(k) = args.layer {
        if k >= noise.layers {
            bail!(
                "--layer {k} is out of range: the clouds have {} layers (0 to {})",
                noise.layers,
                noise.layers - 1
            );
        }
    }
    if !args.time.is_finite() {
        bail!("--time {} is not a finite number of seconds", args.time);
    }
    let noise = *noise;

    // The GPU bake and its median time; with --cpu and no adapter the CPU mirror works alone.
    let baked = match GpuContext::new() {
        Ok(ctx) => {
            println!("adapter: {}", ctx.describe());
            let mut baker = CloudBaker::new(&ctx, noise)?;
            baker.update(&noise)?;
            let mut ms: Vec<f64> = (0..5)
                .map(|_| baker.bake().map(|t| t.ms))
                .collect::<Result<_, _>>()?;
            ms.sort_by(f64::total_cmp);
            // The mirror stores as this device does (f16 rounding is the implementation's).
            let rounding = skydome::passes::probe::half_rounding::half_rounding(&ctx)?;
            println!("f16 stores on this device round {rounding:?}");
            Some((baker, ms[2], rounding))
        }
        Err(e) if args.cpu => {
            println!("no GPU ({e}): the CPU mirror alone, not timed against the GPU");
            None
        }
        Err(e) => return Err(e.into()),
    };
    let start = Instant::now();
    let rounding = baked.as_ref().map_or(HalfRounding::default(), |b| b.2);
    let reference = bake_reference(&noise, rounding);
    let cpu_ms = start.elapsed().as_secs_f64() * 1e3;

    println!(
        "{}² texels, {} layers, {:?}, persistence {}, seed {}, {:?}",
        noise.size, noise.layers, noise.interpolation, noise.persistence, noise.seed, noise.format
    );
    for (k, l) in noise.layers().iter().enumerate() {
        let capped = if l.octaves < noise.octaves {
            " (capped: finer octaves are under 2 texels)"
        } else {
            ""
        };
        println!(
            "  layer {k}: {} cells, {} of {} octaves{capped}, velocity ({:+.2}, {:+.2}) x wind, weight {:.2}",
            l.base_cells, l.octaves, noise.octaves, l.velocity[0], l.velocity[1], l.weight
        );
    }
    if let Some((baker, gpu_ms, _)) = &baked {
        let how = match baker.last_bake().map(|t| t.source) {
            Some(skydome::gpu::timing::TimingSource::Timestamps) => "GPU timestamps, median of 5",
            _ => "wall time, median of 5",
        };
        println!("  GPU bake     {gpu_ms:10.3} ms  ({how})");
    }
    println!("  CPU mirror   {cpu_ms:10.3} ms  (f32, one thread)");
    if let Some((_, gpu_ms, _)) = &baked {
        println!("  CPU / GPU    {:10.1}x", cpu_ms / gpu_ms.max(1e-9));
    }

    let (image, channel) = match (&baked, args.layer) {
        (Some((baker, ..)), Some(k)) if !args.cpu => (baker.read_back()?, k as usize),
        (Some((baker, ..)), None) if !args.cpu => (baker.shade(&clouds, args.time)?, 2),
        (_, Some(k)) => (reference, k as usize),
        (_, None) => (
            shade_reference(&reference, &clouds, args.time).stored(noise.format, rounding),
            2,
        ),
    };
    let n = image.size;
    let png = image::GrayImage::from_fn(n, n, |x, y| {
        let v = image.texels[(y * n + x) as usize][channel];
        image::Luma([(v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8])
    });
    skydome::atomic_file::write_atomically(&args.out, |tmp| png.save(tmp))?;
    println!(
        "wrote {} ({})",
        args.out.display(),
        if args.cpu { "CPU mirror" } else { "GPU" }
    );
    Ok(())
}
