//! The cloud mix (`shaders/clouds/mix.wgsl`): once per frame the scrolled layers are mixed at
//! every texel of the cloud texture, so the dome fetches one mixed value per pixel instead of
//! one per layer. Each texel holds what the per-pixel mix (`cloud_noise_filtered`) gives at its
//! centre; its CPU mirror is `cloud_noise_at` in `src/clouds.rs`.

use super::variants::{cleared, fullscreen_pipeline, shader_module};
use crate::gpu::bindings::{
    bind_group, bind_group_layout, filterable_texture_entry, render_texture, sampler_entry,
    uniform_entry,
};
use crate::gpu::GpuContext;
use crate::Error;

/// The mix's texture format: one channel, filterable everywhere, a render target.
pub(crate) const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// The pass, its texture (the mixed noise) and what it reads.
pub(crate) struct CloudMix {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    pub(crate) texture: wgpu::Texture,
    view: wgpu::TextureView,
    group: wgpu::BindGroup,
}

impl CloudMix {
    /// The mix of `layers`, scrolled and weighted by `uniforms` (`CloudShadeUniforms`).
    pub(crate) fn new(
        ctx: &GpuContext,
        layers: &wgpu::Texture,
        uniforms: &wgpu::Buffer,
        sampler: &wgpu::Sampler,
    ) -> Result<Self, Error> {
        let entries = [
            uniform_entry(0),
            filterable_texture_entry(1),
            sampler_entry(2),
        ];
        let layout = bind_group_layout(&ctx.device, "cloud mix", &entries);
        let (module, pipeline_layout) = shader_module(ctx, "clouds/mix.wgsl", &[], &[&layout])?;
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
            uniforms.as_entire_binding(),
            wgpu::BindingResource::TextureView(&input),
            wgpu::BindingResource::Sampler(sampler),
        ];
        let group = bind_group(&ctx.device, "cloud mix", layout, &resources);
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

    /// Records this frame's mix (the uniforms already written for the frame's time).
    pub(crate) fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("cloud mix"),
            color_attachments: &[cleared(&self.view)],
            ..Default::default()
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..3, 0..1);
    }
}
