//! `shaders/clouds/mix.wgsl`: the scrolled layers mixed at every texel of the cloud texture, so
//! the dome fetches one mixed value per pixel instead of one per layer. A new scene or a jump in
//! time mixes it whole; while the layers drift slowly a frame re-mixes a band of its rows in
//! turn, and a still sky costs nothing. Each texel holds what the per-pixel mix
//! (`cloud_noise_filtered`) gives at its centre.
//!
//! CPU mirror: [`cloud_noise_at`](crate::clouds::cloud_noise_at).

use crate::gpu::bindings::{render_texture, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;
use std::ops::Range;

use super::super::variants::{cleared, fullscreen_pipeline, shader_module};

/// The mix's texture format: one channel, filterable everywhere, a render target.
pub(crate) const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// The bindings of `shaders/clouds/mix.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "clouds/mix.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("layers", Kind::FilterableTexture),
        ("layer_sampler", Kind::Sampler),
    ],
};

/// The pass, its texture (the mixed noise) and what it reads.
pub(crate) struct CloudMix {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    pub(crate) texture: wgpu::Texture,
    view: wgpu::TextureView,
    group: wgpu::BindGroup,
}

impl CloudMix {
    /// The mix of `layers`, scrolled and weighted by `uniforms` (`CloudParams`).
    pub(crate) fn new(
        ctx: &GpuContext,
        layers: &wgpu::Texture,
        uniforms: &wgpu::Buffer,
        sampler: &wgpu::Sampler,
    ) -> Result<Self, Error> {
        let layout = BINDINGS.layout(&ctx.device, FORMAT);
        let (module, pipeline_layout) = shader_module(ctx, BINDINGS.shader, &[], &[&layout])?;
        let pipeline = ctx.checked("creating the cloud mix pipeline", || {
            let targets = [Some(FORMAT.into())];
            let parts = (&module, &pipeline_layout);
            fullscreen_pipeline(ctx, "cloud mix", parts, Default::default(), &targets)
        })?;
        let (texture, view, group) = Self::target(ctx, &layout, layers, (uniforms, sampler));
        Ok(Self {
            layout,
            pipeline,
            texture,
            view,
            group,
        })
    }

    fn target(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        layers: &wgpu::Texture,
        (uniforms, sampler): (&wgpu::Buffer, &wgpu::Sampler),
    ) -> (wgpu::Texture, wgpu::TextureView, wgpu::BindGroup) {
        let size = (layers.width(), layers.height());
        let texture = render_texture(&ctx.device, "cloud mix", size, FORMAT);
        let input = layers.create_view(&Default::default());
        let resources = [
            ("params", uniforms.as_entire_binding()),
            ("layers", wgpu::BindingResource::TextureView(&input)),
            ("layer_sampler", wgpu::BindingResource::Sampler(sampler)),
        ];
        let group = BINDINGS.group(&ctx.device, layout, &resources);
        let view = texture.create_view(&Default::default());
        (texture, view, group)
    }

    /// Follows new layers (a re-bake that reallocated them).
    pub(crate) fn rebind(
        &mut self,
        ctx: &GpuContext,
        layers: &wgpu::Texture,
        bound: (&wgpu::Buffer, &wgpu::Sampler),
    ) {
        (self.texture, self.view, self.group) = Self::target(ctx, &self.layout, layers, bound);
    }

    /// Records this frame's mix (the uniforms already written for the frame's time): of every
    /// texel, or of the rows `band` alone, the others kept as they are.
    pub(crate) fn record(&self, encoder: &mut wgpu::CommandEncoder, band: Option<Range<u32>>) {
        let attachment = match band {
            None => cleared(&self.view),
            Some(_) => Some(wgpu::RenderPassColorAttachment {
                view: &self.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            }),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("cloud mix"),
            color_attachments: &[attachment],
            ..Default::default()
        });
        if let Some(rows) = band {
            pass.set_scissor_rect(0, rows.start, self.texture.width(), rows.len() as u32);
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// The share of the mix's rows a frame re-mixes while the layers only drift ([`drift`] below
/// [`BANDED_DRIFT`] since the last frame): every row is then at most this many frames old.
pub const MIX_BANDS: u32 = 4;

/// The largest drift between two frames, in texels, that a banded re-mix follows: a row is at
/// most `(MIX_BANDS − 1) × BANDED_DRIFT` = 0.19 texel behind the layers (at 60 frames a second
/// the default wind moves them 0.02–0.05 texel a frame); beyond it the whole mix is redone.
pub const BANDED_DRIFT: f64 = 1.0 / 16.0;

/// How far, in texels of a `size`-texel texture, the layers moved between two sets of offsets
/// (texture widths, wrapped: `layer_offsets`).
#[must_use]
pub fn drift(a: &[[f32; 2]], b: &[[f32; 2]], size: u32) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| (0..2).map(move |c| f64::from(p[c] - q[c]).rem_euclid(1.0)))
        .map(|d| d.min(1.0 - d) * f64::from(size))
        .fold(0.0, f64::max)
}
