//! The LUT set: the textures the LUT passes fill, the passes of a method in the order they
//! run, and the key that decides which of them re-run.
//! - Hoffman tier: `hoffman::extinction`, `hoffman::inscatter`;
//! - physical tier: `physical::optical_depth` (τ table), `physical::multiple` (Ψ table),
//!   `physical::multiple_bands` (the light field's bands, `lut.band_passes` times),
//!   `physical::inscatter` (the sky LUTs), `physical::extinction`;
//! - per-pixel methods: nothing (1×1 placeholders keep the bindings valid).

use crate::atmosphere::Atmosphere;
use crate::lut::{LutData, LutImage, LutKind, LutSettings, Method};
use crate::model::bands;
use crate::model::quadrature::MultipleRule;
use crate::Error;

use crate::gpu::bindings::{storage_texture, uniform_buffer};
use crate::gpu::blocking::read_texture_rgba;
use crate::gpu::timing::{GpuTiming, PassTimer};
use crate::gpu::GpuContext;

use super::compute::{ComputePass, Rebake, Slot};
use super::params::AtmosphereParams;
use super::{hoffman, physical};

/// Owns the LUT textures and bakes them.
pub struct LutBaker {
    ctx: GpuContext,
    settings: LutSettings,
    textures: [wgpu::Texture; 5],
    /// The physical tier's τ, Ψ and band tables (empty for the other methods).
    tables: Vec<wgpu::Texture>,
    uniforms: wgpu::Buffer,
    passes: Vec<ComputePass>,
    baked: Option<Atmosphere>,
    generation: u64,
    medium_generation: u64,
    last_bake: Option<GpuTiming>,
}

impl LutBaker {
    /// Allocates the textures and pipelines for `settings`; bakes nothing yet.
    pub fn new(ctx: &GpuContext, settings: LutSettings) -> Result<Self, Error> {
        settings.validate(ctx.max_texture_dimension())?;
        let device = &ctx.device;
        let format = settings.format.texture_format();
        let textures = LutKind::ALL
            .map(|kind| storage_texture(device, kind.name(), kind.size(&settings), format));
        let uniforms = uniform_buffer(
            device,
            "atmosphere uniforms",
            std::mem::size_of::<AtmosphereParams>(),
        );
        let defines = [("LUT_FORMAT", settings.format.wgsl_name())];
        let t = |k: LutKind| &textures[k.index()];
        let s = &settings;
        let grid = (
            s.view_size.div_ceil(8),
            (s.sun_rows() * s.azimuths()).div_ceil(8),
        );
        let longest = s.view_size.max(s.sun_rows()).div_ceil(64);
        let mut tables = Vec::new();
        let passes = match settings.method {
            Method::Hoffman => {
                let extinction = [
                    ("params", Slot::Uniform(&uniforms)),
                    ("out_view", Slot::Write(t(LutKind::ExtinctionView))),
                    ("out_sun", Slot::Write(t(LutKind::ExtinctionSun))),
                ];
                let inscatter = [
                    ("params", Slot::Uniform(&uniforms)),
                    ("out_rayleigh", Slot::Write(t(LutKind::InscatterRayleigh))),
                    ("out_mie", Slot::Write(t(LutKind::InscatterMie))),
                ];
                vec![
                    ComputePass::new(
                        ctx,
                        hoffman::extinction::PASS,
                        (&defines, &[]),
                        &extinction,
                        (longest, 1),
                    )?,
                    ComputePass::new(
                        ctx,
                        hoffman::inscatter::PASS,
                        (&defines, &[]),
                        &inscatter,
                        grid,
                    )?,
                ]
            }
            Method::Physical => {
                let table = settings.physical_settings();
                let f32x4 = wgpu::TextureFormat::Rgba32Float;
                let tau = storage_texture(device, "optical depth", table.optical_depth_size, f32x4);
                let psi = storage_texture(device, "multiple", table.multiple_size, f32x4);
                let (mw, mh) = table.multiple_size;
                let tiles = bands::tiles(table.field_band as usize) as u32;
                // The shaders' FIELD_BAND, for the passes that read or write the bands.
                let field_band = [("FIELD_BAND", f64::from(table.field_band))];
                // Ping-pong: each band pass reads the one before.
                let bands = ["multiple bands a", "multiple bands b"]
                    .map(|name| storage_texture(device, name, (tiles * mw, mh), f32x4));
                let cells = |(w, h): (u32, u32)| (w.div_ceil(8), h.div_ceil(8));
                let (rule, nodes) = MultipleRule::new(table.multiple_directions).define();
                let multiple_defines = [defines[0], (rule, nodes.as_str())];
                // Stage 0, the ground row from Ψ alone, writes the texture the first pass reads
                // (`multiple_bands.wgsl`); then pass k reads what pass k − 1 wrote.
                let stages = (table.band_passes > 0)
                    .then_some((0, 0))
                    .into_iter()
                    .chain((0..table.band_passes).map(|k| (if k == 0 { 1 } else { 2 }, k)));
                let band_passes = stages.map(|(stage, k)| {
                    let write_index = (k as usize + usize::from(stage == 0)) % 2;
                    let (read, write) = (&bands[(write_index + 1) % 2], &bands[write_index]);
                    let defines = [
                        multiple_defines[0],
                        multiple_defines[1],
                        ("BAND_STAGE", ["0", "1", "2"][stage]),
                    ];
                    let slots = [
                        ("params", Slot::Uniform(&uniforms)),
                        ("optical_depth_table", Slot::Read(&tau)),
                        ("multiple_table", Slot::Read(&psi)),
                        ("bands_table", Slot::Read(read)),
                        ("out_bands", Slot::Write(write)),
                    ];
                    let rows = if stage == 0 { 1 } else { mh };
                    ComputePass::new(
                        ctx,
                        physical::multiple_bands::PASS,
                        (&defines, &field_band),
                        &slots,
                        cells((mw, rows)),
                    )
                });
                let band_passes = band_passes.collect::<Result<Vec<_>, _>>()?;
                // The last pass's output (the first texture, unused, without band passes).
                let last_index = (table.band_passes.max(1) as usize - 1) % 2;
                let last = &bands[last_index];
                let use_bands = if table.band_passes > 0 {
                    "true"
                } else {
                    "false"
                };
                let mut passes = vec![
                    ComputePass::new(
                        ctx,
                        physical::optical_depth::PASS,
                        (&defines, &[]),
                        &[
                            ("params", Slot::Uniform(&uniforms)),
                            ("out_tau", Slot::Write(&tau)),
                        ],
                        cells(table.optical_depth_size),
                    )?,
                    ComputePass::new(
                        ctx,
                        physical::multiple::PASS,
                        (&multiple_defines, &[]),
                        &[
                            ("params", Slot::Uniform(&uniforms)),
                            ("optical_depth_table", Slot::Read(&tau)),
                            ("out_multiple", Slot::Write(&psi)),
                        ],
                        cells(table.multiple_size),
                    )?,
                ];
                passes.extend(band_passes);
                passes.extend([
                    ComputePass::new(
                        ctx,
                        physical::inscatter::PASS,
                        (&[defines[0], ("USE_BANDS", use_bands)], &field_band),
                        &[
                            ("params", Slot::Uniform(&uniforms)),
                            ("optical_depth_table", Slot::Read(&tau)),
                            ("multiple_table", Slot::Read(&psi)),
                            ("bands_table", Slot::Read(last)),
                            ("out_rayleigh", Slot::Write(t(LutKind::InscatterRayleigh))),
                            ("out_mie", Slot::Write(t(LutKind::InscatterMie))),
                            ("out_multiple", Slot::Write(t(LutKind::InscatterMultiple))),
                        ],
                        grid,
                    )?,
                    ComputePass::new(
                        ctx,
                        physical::extinction::PASS,
                        (&defines, &[]),
                        &[
                            ("params", Slot::Uniform(&uniforms)),
                            ("optical_depth_table", Slot::Read(&tau)),
                            ("out_view", Slot::Write(t(LutKind::ExtinctionView))),
                            ("out_sun", Slot::Write(t(LutKind::ExtinctionSun))),
                        ],
                        (longest, 1),
                    )?,
                ]);
                let [a, b] = bands;
                tables = vec![tau, psi, if last_index == 0 { a } else { b }];
                passes
            }
            Method::HoffmanPixel | Method::Raymarch | Method::Preetham | Method::HosekWilkie => {
                Vec::new()
            }
        };
        Ok(Self {
            ctx: ctx.clone(),
            settings,
            textures,
            tables,
            uniforms,
            passes,
            baked: None,
            generation: 0,
            medium_generation: 0,
            last_bake: None,
        })
    }

    /// Records into `encoder` what makes the LUTs match `atm`, and writes the uniforms (applied
    /// at the next submit). Re-bakes only the passes whose inputs changed since the last bake: a
    /// phase-only change just rewrites the uniforms (except for the band passes' phases), a new
    /// viewer altitude leaves the medium's tables (τ, Ψ, bands). Returns whether it recorded a bake. Never submits or waits; `atm` must be
    /// valid ([`Atmosphere::validate`]).
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        atm: &Atmosphere,
    ) -> Result<bool, Error> {
        self.ctx.alive("baking the LUTs")?;
        self.write_uniforms(atm);
        let key = self.key(atm);
        if self.baked.as_ref() == Some(&key) {
            return Ok(false);
        }
        let medium_of = |a: &Atmosphere| Atmosphere {
            viewer_altitude: 0.0,
            ..a.clone()
        };
        let medium = self.baked.as_ref().map(medium_of) != Some(medium_of(&key));
        self.encode(encoder, medium, None);
        self.baked = Some(key);
        self.generation += 1;
        self.medium_generation += u64::from(medium);
        Ok(true)
    }

    /// Makes the next [`Self::record`] bake every pass, whatever it is given (its textures may
    /// not hold the last bake: the frame that carried it was rejected).
    pub fn invalidate(&mut self) {
        self.baked = None;
    }

    /// [`Self::record`] in an encoder of its own, submitted (not waited for): for tools and tests.
    pub fn update(&mut self, atm: &Atmosphere) -> Result<bool, Error> {
        let ctx = self.ctx.clone();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let baked = ctx.checked("baking the LUTs", || self.record(&mut encoder, atm))??;
        ctx.queue.submit([encoder.finish()]);
        Ok(baked)
    }

    /// Bakes every pass for `atm`, submits and waits: a blocking, timed bake for tools (the
    /// benchmark); [`Self::record`] is the frame path's call.
    pub fn bake(&mut self, atm: &Atmosphere) -> Result<GpuTiming, Error> {
        let ctx = self.ctx.clone();
        self.write_uniforms(atm);
        // A per-pixel method has no pass to put timestamps on: its (empty) bake is wall time.
        let timer = if self.passes.is_empty() {
            PassTimer::wall()
        } else {
            PassTimer::new(&ctx)
        };
        let timing = timer.run(&ctx, "baking the LUTs", |encoder, timer| {
            self.encode(encoder, true, Some(timer));
        })?;
        self.last_bake = Some(timing);
        self.baked = Some(self.key(atm));
        self.generation += 1;
        self.medium_generation += 1;
        Ok(timing)
    }

    /// What the LUTs depend on: the atmosphere without its phase, which is applied per pixel —
    /// but with it where the physical tier's multiple scattering takes the real phases (band
    /// passes: then the two lobes and the paper switch reach the band tables and the sky LUTs).
    fn key(&self, atm: &Atmosphere) -> Atmosphere {
        let free = atm.phase_free();
        if self.settings.has_band_passes() {
            Atmosphere {
                mie_g: atm.mie_g,
                mie_g2: atm.mie_g2,
                mie_g2_share: atm.mie_g2_share,
                phase: atm.phase,
                ..free
            }
        } else {
            free
        }
    }

    fn write_uniforms(&self, atm: &Atmosphere) {
        let uniforms = AtmosphereParams::new(atm, &self.settings);
        self.ctx
            .queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
    }

    /// The passes into `encoder`: all of them, or those that depend on the viewer only.
    fn encode(&self, encoder: &mut wgpu::CommandEncoder, medium: bool, timer: Option<&PassTimer>) {
        let passes: Vec<&ComputePass> = self
            .passes
            .iter()
            .filter(|p| medium || p.rebake == Rebake::Viewer)
            .collect();
        let last = passes.len().saturating_sub(1);
        for (i, p) in passes.into_iter().enumerate() {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("LUT bake"),
                timestamp_writes: timer.and_then(|t| t.writes(i == 0, i == last)),
            });
            p.record(&mut pass);
        }
    }

    /// How many times the medium's tables (τ, Ψ; the physical tier) have been baked.
    #[must_use]
    pub fn medium_generation(&self) -> u64 {
        self.medium_generation
    }

    /// How many times the LUTs have been baked.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Duration of the last bake, if any.
    #[must_use]
    pub fn last_bake(&self) -> Option<GpuTiming> {
        self.last_bake
    }

    /// The settings the textures were made for.
    #[must_use]
    pub fn settings(&self) -> &LutSettings {
        &self.settings
    }

    /// One LUT texture.
    #[must_use]
    pub fn texture(&self, kind: LutKind) -> &wgpu::Texture {
        &self.textures[kind.index()]
    }

    /// A view of every LUT with the name the shaders bind it by ([`LutKind::binding_name`]).
    #[must_use]
    pub fn views(&self) -> Vec<(&'static str, wgpu::TextureView)> {
        LutKind::ALL
            .iter()
            .map(|&k| {
                (
                    k.binding_name(),
                    self.texture(k).create_view(&Default::default()),
                )
            })
            .collect()
    }

    /// The physical tier's optical-depth (τ) and multiple-scattering (Ψ) tables, rgba32float;
    /// None for the other methods.
    #[must_use]
    pub fn tables(&self) -> Option<[&wgpu::Texture; 3]> {
        match self.tables.as_slice() {
            [tau, psi, bands] => Some([tau, psi, bands]),
            _ => None,
        }
    }

    /// The uniform buffer (`AtmosphereParams` in WGSL) that matches the LUTs.
    #[must_use]
    pub fn uniforms(&self) -> &wgpu::Buffer {
        &self.uniforms
    }

    /// Copies the LUTs to host memory.
    pub fn read_back(&self) -> Result<LutData, Error> {
        let read = |kind: LutKind| -> Result<LutImage, Error> {
            let (width, height) = kind.size(&self.settings);
            Ok(LutImage {
                width,
                height,
                texels: read_texture_rgba(&self.ctx, self.texture(kind), self.settings.format)?
                    .into_iter()
                    .map(|t| [t[0], t[1], t[2]])
                    .collect(),
            })
        };
        Ok(LutData {
            images: [
                read(LutKind::ExtinctionView)?,
                read(LutKind::ExtinctionSun)?,
                read(LutKind::InscatterRayleigh)?,
                read(LutKind::InscatterMie)?,
                read(LutKind::InscatterMultiple)?,
            ],
        })
    }
}
