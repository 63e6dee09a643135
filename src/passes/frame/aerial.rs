//! `shaders/frame/aerial.wgsl`: the aerial-perspective volume, baked with the air into
//! directions × distances, and the bind group a host reads it through.
//!
//! CPU mirror: [`AerialReference`](crate::frame::aerial::AerialReference).

use crate::frame::aerial::{AerialParams, FORMAT, HOST_BINDINGS};
use crate::frame::uniforms::SceneLight;
use crate::gpu::bindings::{storage_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::lut::{LutSettings, Method};
use crate::scene::{AerialSettings, SkyParams};
use crate::Error;

use super::super::luts::LutBaker;

/// The bindings of `shaders/frame/aerial.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/aerial.wgsl",
    group: 0,
    entries: &[
        ("atmosphere", Kind::Uniform),
        ("optical_depth_table", Kind::Texture),
        ("multiple_table", Kind::Texture),
        ("bands_table", Kind::Texture),
        ("light", Kind::Uniform),
        ("aerial", Kind::Uniform),
        ("out_inscatter", Kind::StorageTexture),
        ("out_transmittance", Kind::StorageTexture),
    ],
};

/// The bake (`shaders/frame/aerial.wgsl`), its two textures, and the bind group a host reads
/// them through.
pub(crate) struct AerialPass {
    layout: wgpu::BindGroupLayout,
    /// One pipeline per `AERIAL_METHOD` and field band, compiled on first use.
    pipelines: Vec<((usize, u32), wgpu::ComputePipeline)>,
    uniforms: wgpu::Buffer,
    pub(crate) inscatter: wgpu::Texture,
    pub(crate) transmittance: wgpu::Texture,
    placeholder: wgpu::Texture,
    group: Option<wgpu::BindGroup>,
    host_layout: wgpu::BindGroupLayout,
    host_group: wgpu::BindGroup,
    sampler: wgpu::Sampler,
}

/// The shader's `AERIAL_METHOD` and `FIELD_BAND` for a scene's LUTs.
fn pipeline_key(lut: &LutSettings) -> (usize, u32) {
    let method = match lut.method {
        Method::Physical if lut.has_band_passes() => 3,
        Method::Physical => 1,
        Method::Raymarch => 2,
        _ => 0,
    };
    (method, lut.field_band)
}

impl AerialPass {
    pub(crate) fn new(ctx: &GpuContext, settings: AerialSettings) -> Self {
        let device = &ctx.device;
        let layout = BINDINGS.layout(device, FORMAT);
        let host_layout = HOST_BINDINGS.layout(device, FORMAT);
        let uniforms = uniform_buffer(device, "aerial", std::mem::size_of::<AerialParams>());
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("aerial"),
            address_mode_u: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let [inscatter, transmittance] = Self::textures(ctx, settings);
        let placeholder = storage_texture(
            device,
            "aerial placeholder",
            (2, 2),
            wgpu::TextureFormat::Rgba32Float,
        );
        let host_group = Self::host_group(
            ctx,
            &host_layout,
            &uniforms,
            [&inscatter, &transmittance],
            &sampler,
        );
        Self {
            layout,
            pipelines: Vec::new(),
            uniforms,
            inscatter,
            transmittance,
            placeholder,
            group: None,
            host_layout,
            host_group,
            sampler,
        }
    }

    fn textures(ctx: &GpuContext, s: AerialSettings) -> [wgpu::Texture; 2] {
        let size = (s.size, s.size * s.slices);
        ["aerial in-scattering", "aerial transmittance"]
            .map(|label| storage_texture(&ctx.device, label, size, FORMAT))
    }

    fn host_group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        textures: [&wgpu::Texture; 2],
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        let [a, b] = textures.map(|t| t.create_view(&Default::default()));
        let resources = [
            ("aerial", uniforms.as_entire_binding()),
            ("aerial_inscatter", wgpu::BindingResource::TextureView(&a)),
            (
                "aerial_transmittance",
                wgpu::BindingResource::TextureView(&b),
            ),
            ("aerial_sampler", wgpu::BindingResource::Sampler(sampler)),
        ];
        HOST_BINDINGS.group(&ctx.device, layout, &resources)
    }

    /// Re-targets the bake at new LUTs and meter output, and the textures at new settings.
    pub(crate) fn rebind(
        &mut self,
        ctx: &GpuContext,
        settings: AerialSettings,
        luts: &LutBaker,
        light: &wgpu::Buffer,
    ) {
        let size = (settings.size, settings.size * settings.slices);
        if (self.inscatter.width(), self.inscatter.height()) != size {
            [self.inscatter, self.transmittance] = Self::textures(ctx, settings);
            self.host_group = Self::host_group(
                ctx,
                &self.host_layout,
                &self.uniforms,
                [&self.inscatter, &self.transmittance],
                &self.sampler,
            );
        }
        let [tau, psi, bands] = luts.tables().unwrap_or([&self.placeholder; 3]);
        let views = [tau, psi, bands, &self.inscatter, &self.transmittance]
            .map(|t| t.create_view(&Default::default()));
        let resources = [
            ("atmosphere", luts.uniforms().as_entire_binding()),
            (
                "optical_depth_table",
                wgpu::BindingResource::TextureView(&views[0]),
            ),
            (
                "multiple_table",
                wgpu::BindingResource::TextureView(&views[1]),
            ),
            ("bands_table", wgpu::BindingResource::TextureView(&views[2])),
            ("light", light.as_entire_binding()),
            ("aerial", self.uniforms.as_entire_binding()),
            (
                "out_inscatter",
                wgpu::BindingResource::TextureView(&views[3]),
            ),
            (
                "out_transmittance",
                wgpu::BindingResource::TextureView(&views[4]),
            ),
        ];
        self.group = Some(BINDINGS.group(&ctx.device, &self.layout, &resources));
    }

    /// Compiles the bake for the LUTs `lut` if it is new.
    pub(crate) fn prepare(&mut self, ctx: &GpuContext, lut: &LutSettings) -> Result<(), Error> {
        let key = pipeline_key(lut);
        if self.pipeline(lut).is_none() {
            let pipeline = ctx.compute_pipeline_with(
                BINDINGS.shader,
                &[],
                &self.layout,
                &[
                    ("AERIAL_METHOD", key.0 as f64),
                    ("FIELD_BAND", f64::from(key.1)),
                ],
            )?;
            self.pipelines.push((key, pipeline));
        }
        Ok(())
    }

    fn pipeline(&self, lut: &LutSettings) -> Option<&wgpu::ComputePipeline> {
        let key = pipeline_key(lut);
        self.pipelines.iter().find(|(k, _)| *k == key).map(|(_, p)| p)
    }

    /// Records the bake for the scene `params` (resolved) lit as `light` says.
    pub(crate) fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        params: &SkyParams,
        light: &SceneLight,
    ) {
        let (Some(pipeline), Some(group)) = (self.pipeline(&params.render.lut), &self.group) else {
            return;
        };
        let u = AerialParams::new(params, light);
        ctx.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("aerial perspective"),
            timestamp_writes: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        let n = params.render.aerial.size.div_ceil(8);
        pass.dispatch_workgroups(n, n, 1);
    }

    /// The host's bind group layout and group: the uniforms, the two textures, the sampler.
    pub(crate) fn host(&self) -> (&wgpu::BindGroupLayout, &wgpu::BindGroup) {
        (&self.host_layout, &self.host_group)
    }
}
