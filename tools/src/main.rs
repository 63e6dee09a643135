//! `skydome`: bake the sky LUTs, and probe them against the CPU reference.

mod aerial;
mod bake;
mod bench;
mod chart;
mod clouds;
mod demo;
mod measured;
mod probe;
mod render;
mod soak;
mod spectral;
mod stability;
mod terrain;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use skydome::atmosphere::Aerosol;
use skydome::format::StorageFormat;
use skydome::lut::{LutSettings, Method};
use skydome::preset::Preset;
use skydome::scene::SkyParams;

#[derive(Parser)]
#[command(
    name = "skydome",
    version,
    about = "GPU sky dome: Hoffman-Preetham scattering LUTs baked by WGSL compute passes",
    long_about = "GPU sky dome: Hoffman-Preetham scattering LUTs baked by WGSL compute passes.\n\n\
        Angles everywhere: zenith from straight up, azimuth from north through east (as \
        solar-position tables give them), in degrees on the command line.\n\
        The GPU adapter follows WGPU_BACKEND (vulkan, gl, ...): hardware first, then a software \
        adapter such as Mesa lavapipe."
)]
struct Cli {
    /// Without a subcommand: the demo window on the default preset, or, where there is no
    /// display, the default preset rendered headless to sky.png.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Bake the extinction and in-scattering LUTs on the GPU and write them as EXR (+ PNG
    /// previews); prints the GPU bake time beside the CPU reference's time for the same LUTs.
    Bake(bake::BakeArgs),
    /// Print the sky in one direction, sampled from the GPU LUTs exactly as the renderer does,
    /// beside the CPU f64 reference and their relative difference.
    Probe(probe::ProbeArgs),
    /// Bake the Perlin cloud layers on the GPU and write a layer, or the shaped and mixed
    /// clouds, as a PNG; prints the GPU bake time beside the CPU mirror's for the same texture.
    Clouds(clouds::CloudsArgs),
    /// Render the sky dome headless to a PNG (and optionally the radiance to EXR), on the GPU
    /// or with the CPU reference (--cpu).
    Render(render::RenderArgs),
    /// Print the sun's (and the moon's) zenith and azimuth for a date and a place.
    Sun(render::SunArgs),
    /// Draw real skies' measured directions (spectroradiometer captures) and print how far the
    /// radiance and the colour of each method are from what was measured.
    Measured(measured::MeasuredArgs),
    /// The colour of the model's three samples (680, 550, 440 nm) through skydome's conversion
    /// against the same model evaluated every 5 nm, per preset: ΔE2000 over the sky (CPU).
    Spectral(spectral::SpectralArgs),
    /// Time the sky's render pass (GPU timestamps) at one or more image sizes.
    Frametime(render::FrameTimeArgs),
    /// The aerial-perspective volume's size against its error (the lookup against the f64
    /// integral) and the cost of its re-bake.
    Aerial(aerial::AerialArgs),
    /// The sky in a window with a control panel (winit + wgpu + egui).
    Demo(demo::DemoArgs),
    /// Sweep methods x LUT sizes x sample counts: bake time, frame time at 1280x720, memory and
    /// error against the full multiple-scattering reference over a scene set; CSV, JSON, charts (PNG and SVG).
    Bench(bench::BenchArgs),
    /// Every method over the whole domain (sun 0-110 deg, view 0-90 deg, haze, altitude) against
    /// the f64 reference: heat maps and a table of where each exceeds 1, 10 and 50 %.
    Stability(stability::StabilityArgs),
    /// Render N frames while every parameter changes (re-bakes included); report validation
    /// errors and host/GPU memory at start and end.
    Soak(soak::SoakArgs),
}

/// Where the scene comes from.
#[derive(Args, Clone, Debug)]
#[group(multiple = false)]
pub struct SceneArgs {
    /// Built-in preset (`presets/NAME.toml`): clear, hazy, light-clouds, overcast, sunset,
    /// night, moonless.
    /// Default: clear.
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// A preset file of your own (TOML with [atmosphere] and [clouds] tables; see
    /// presets/clear.toml).
    #[arg(long, value_name = "FILE", visible_alias = "params")]
    pub atmosphere: Option<PathBuf>,
    /// The haze as measured, in place of the preset's: an aerosol type (continental-clean,
    /// continental-average, continental-polluted, urban, desert, maritime-clean,
    /// maritime-polluted; it sets mie_g too) or AOD,ANGSTROM,SSA (optical depth at 550 nm,
    /// Ångström exponent, single-scattering albedo).
    #[arg(long, value_name = "TYPE|AOD,ANGSTROM,SSA")]
    pub aerosol: Option<String>,
}

impl SceneArgs {
    pub fn load(&self) -> anyhow::Result<Preset> {
        let mut preset = Preset::resolve(self.preset.as_deref(), self.atmosphere.as_deref())?;
        if let Some(text) = &self.aerosol {
            let atm = &mut preset.atmosphere;
            let numbers: Option<Vec<f64>> =
                text.split(',').map(|v| v.trim().parse().ok()).collect();
            atm.aerosol = Some(match numbers.as_deref() {
                Some(&[optical_depth, angstrom, single_scattering_albedo]) => Aerosol {
                    optical_depth,
                    angstrom,
                    single_scattering_albedo,
                },
                _ => {
                    let (aerosol, g) = Aerosol::of_type(text)
                        .context("--aerosol takes a type or AOD,ANGSTROM,SSA")?;
                    atm.mie_g = g;
                    aerosol
                }
            });
            atm.turbidity = None;
            preset.validate().context("--aerosol")?;
        }
        Ok(preset)
    }
}

/// Method, LUT sizes and format: each given one replaces the preset's `[render.lut]` value.
#[derive(Args, Clone, Debug, Default)]
pub struct LutArgs {
    /// How the sky is computed: hoffman, physical (LUTs), hoffman-pixel, raymarch, preetham,
    /// hosek-wilkie (per pixel).
    #[arg(long, value_name = "NAME")]
    pub method: Option<String>,
    /// Texels along the view-zenith axis (sky and ground halves together; even, >= 4).
    #[arg(long, value_name = "N")]
    pub view_size: Option<u32>,
    /// Texels along the sun-zenith axis above the horizon (>= 2).
    #[arg(long, value_name = "N")]
    pub sun_size: Option<u32>,
    /// Physical tier: texels along the sun-zenith axis below the horizon (>= 2).
    #[arg(long, value_name = "N")]
    pub twilight_size: Option<u32>,
    /// Physical tier: texels along the azimuth from the sun (>= 2).
    #[arg(long, value_name = "N")]
    pub azimuth_size: Option<u32>,
    /// Ray-march steps (physical bake, per-pixel ray-march), 1 to 1024.
    #[arg(long, value_name = "N")]
    pub samples: Option<u32>,
    /// Storage format of the LUT textures.
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// LUT methods: texels around the horizon of the panorama the dome fetches the air from
    /// (even, >= 8; 0: the air per pixel).
    #[arg(long, value_name = "N")]
    pub panorama: Option<u32>,
    /// The paper's composition, for comparison: the air at the dome's 15° vertices,
    /// interpolated (the panorama is then not used).
    #[arg(long)]
    pub per_vertex: bool,
    /// Physical tier: passes of the multiple-scattering light field's bands, 0 (isotropic Ψ)
    /// to 8.
    #[arg(long, value_name = "N")]
    pub band_passes: Option<u32>,
    /// Physical tier: the highest band of that light field, 1 to 8.
    #[arg(long, value_name = "N")]
    pub field_band: Option<u32>,
    /// Physical tier: steps along each direction of the multiple scattering's sphere integral,
    /// 4 to 128.
    #[arg(long, value_name = "N")]
    pub multiple_steps: Option<u32>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FormatArg {
    /// 32-bit float per channel.
    Rgba32float,
    /// 16-bit float per channel.
    Rgba16float,
}

impl LutArgs {
    /// `base` with the given arguments in place of its values, validated.
    pub fn apply(&self, base: LutSettings) -> anyhow::Result<LutSettings> {
        let mut s = base;
        if let Some(m) = &self.method {
            s.method = Method::from_name(m)?;
        }
        let fields = [
            (self.view_size, &mut s.view_size),
            (self.sun_size, &mut s.sun_size),
            (self.twilight_size, &mut s.twilight_size),
            (self.azimuth_size, &mut s.azimuth_size),
            (self.samples, &mut s.samples),
            (self.panorama, &mut s.panorama),
            (self.band_passes, &mut s.band_passes),
            (self.field_band, &mut s.field_band),
            (self.multiple_steps, &mut s.multiple_steps),
        ];
        for (arg, field) in fields {
            if let Some(v) = arg {
                *field = v;
            }
        }
        s.per_vertex |= self.per_vertex;
        if let Some(f) = self.format {
            s.format = match f {
                FormatArg::Rgba32float => StorageFormat::Rgba32Float,
                FormatArg::Rgba16float => StorageFormat::Rgba16Float,
            };
        }
        s.validate(skydome::gpu::PORTABLE_TEXTURE_SIZE)?;
        Ok(s)
    }

    /// Applies the arguments to a scene: a configuration the user names (a method, a size,
    /// steps; not only the storage format) is drawn as named, whatever budget the preset
    /// gives. Sizes or steps named without a method change the configuration the scene would
    /// be drawn with otherwise (a budget's choice for its sun and air, with its method), not
    /// the preset's `[render.lut]`, whose method a budget does not draw.
    pub fn apply_to(&self, params: &mut SkyParams) -> anyhow::Result<()> {
        let sizes = [
            self.view_size,
            self.sun_size,
            self.twilight_size,
            self.azimuth_size,
            self.samples,
            self.panorama,
            self.band_passes,
            self.field_band,
            self.multiple_steps,
        ];
        let named = self.method.is_some() || self.per_vertex || sizes.iter().any(Option::is_some);
        let base = if named && self.method.is_none() {
            skydome::frame::quality::as_drawn(params).render.lut
        } else {
            params.render.lut
        };
        params.render.lut = self.apply(base)?;
        if named {
            params.render.quality = skydome::quality::Quality::Fixed;
        }
        Ok(())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => default_job(),
        Some(command) => run(command),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// `skydome` alone: the demo where a display is, the default preset to sky.png where not.
fn default_job() -> anyhow::Result<()> {
    let args: &[&str] = if demo::display_available() {
        &["skydome", "demo"]
    } else {
        println!("no display (DISPLAY and WAYLAND_DISPLAY are unset): rendering the default preset to sky.png");
        &["skydome", "render", "--out", "sky.png"]
    };
    match Cli::parse_from(args).command {
        Some(command) => run(command),
        None => Ok(()),
    }
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Bake(args) => bake::run(&args),
        Command::Probe(args) => probe::run(&args),
        Command::Clouds(args) => clouds::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Sun(args) => render::run_sun(&args),
        Command::Frametime(args) => render::run_frametime(&args),
        Command::Aerial(args) => aerial::run(&args),
        Command::Measured(args) => measured::run(&args),
        Command::Spectral(args) => spectral::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Stability(args) => stability::run(&args),
        Command::Soak(args) => soak::run(&args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hazy preset at noon, drawn within the default budget.
    fn hazy() -> SkyParams {
        SkyParams::from_preset(&Preset::builtin("hazy").unwrap()).unwrap()
    }

    #[test]
    fn sizes_without_a_method_keep_the_method_a_budget_draws() {
        let drawn = skydome::frame::quality::as_drawn(&hazy()).render.lut;
        // The trap this guards: the preset's `[render.lut]` names the paper's tier, which the
        // budget does not draw, and a size alone once switched the sky to it.
        assert_ne!(drawn.method, hazy().render.lut.method);
        let mut params = hazy();
        let args = LutArgs {
            field_band: Some(8),
            ..LutArgs::default()
        };
        args.apply_to(&mut params).unwrap();
        assert_eq!(params.render.quality, skydome::Quality::Fixed);
        assert_eq!(
            params.render.lut,
            LutSettings {
                field_band: 8,
                ..drawn
            }
        );
        // A method named is drawn with the preset's sizes, and the format alone leaves the
        // budget to choose.
        let mut params = hazy();
        let args = LutArgs {
            method: Some("physical".into()),
            ..LutArgs::default()
        };
        args.apply_to(&mut params).unwrap();
        assert_eq!(params.render.lut.method, Method::Physical);
        assert_eq!(params.render.lut.view_size, hazy().render.lut.view_size);
        let mut params = hazy();
        let args = LutArgs {
            format: Some(FormatArg::Rgba32float),
            ..LutArgs::default()
        };
        args.apply_to(&mut params).unwrap();
        assert_eq!(params.render.quality, hazy().render.quality);
    }
}
