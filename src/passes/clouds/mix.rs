//! `shaders/clouds/mix.wgsl`: the scrolled layers mixed at every texel of the cloud texture, so
//! the dome fetches one mixed value per pixel instead of one per layer. A new scene or a jump in
//! time mixes it whole; while the layers drift slowly a frame re-mixes a band of its rows in
//! turn, as many as keep every row within [`MIX_LAG`] texel of the layers, and a still sky costs
//! nothing. Each texel holds what the per-pixel mix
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
    /// texel, or of the `rows` alone (`(first, count)`, wrapping past the last row to the
    /// first), the others kept as they are.
    pub(crate) fn record(&self, encoder: &mut wgpu::CommandEncoder, rows: Option<(u32, u32)>) {
        let attachment = match rows {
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
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        let (width, height) = (self.texture.width(), self.texture.height());
        let bands = match rows {
            None => [0..height, 0..0],
            Some((first, count)) => wrapped(first, count, height),
        };
        for band in bands.into_iter().filter(|b| !b.is_empty()) {
            pass.set_scissor_rect(0, band.start, width, band.len() as u32);
            pass.draw(0..3, 0..1);
        }
    }
}

/// Rows `first` … `first + count − 1` of `height`, wrapping past the last to the first: one
/// range and an empty one, or two.
fn wrapped(first: u32, count: u32, height: u32) -> [Range<u32>; 2] {
    let end = first + count.min(height);
    if end <= height {
        [first..end, 0..0]
    } else {
        [first..height, 0..end - height]
    }
}

/// How far behind the layers a row of the mix may fall while they drift, in texels: a frame
/// re-mixes as many rows, in turn, as keep every row within it ([`remixed_rows`]), and a drift
/// beyond it since the last frame (a jump in time) re-mixes the whole. At 60 frames a second
/// the default wind moves the layers 0.02–0.05 texel a frame: a tenth to a quarter of the rows.
pub const MIX_LAG: f64 = 3.0 / 16.0;

/// The rows of a `size`-row mix a frame re-mixes after the layers drifted `drift` texels since
/// the last frame: a row falls `drift` further behind each frame it waits for its turn, so it may
/// wait `k − 1 = ⌊MIX_LAG / drift⌋` frames, and `⌈size / k⌉` rows a frame bring every turn round
/// within `k` frames ([`MIX_LAG`]); none for a still sky; `None` (the whole mix) beyond `MIX_LAG`.
#[must_use]
pub fn remixed_rows(drift: f64, size: u32) -> Option<u32> {
    if drift > MIX_LAG {
        return None;
    }
    if drift <= 0.0 {
        return Some(0);
    }
    // Saturates for a drift too small to count: one row a frame.
    let frames = (MIX_LAG / drift).floor() as u32;
    Some(size.div_ceil(frames.saturating_add(1)))
}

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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row's turn comes before it falls more than MIX_LAG behind: with the rows a frame
    /// takes at a steady drift, a row waits at most MIX_LAG / drift frames after its re-mix.
    #[test]
    fn each_row_stays_within_the_lag_of_the_layers() {
        let size = 512;
        for drift in [1e-4, 0.003, 0.02, 0.05, 1.0 / 16.0, 0.15, MIX_LAG] {
            let rows = remixed_rows(drift, size).unwrap();
            let wait = f64::from(size.div_ceil(rows) - 1);
            assert!(wait * drift <= MIX_LAG + 1e-12, "drift {drift}: {rows} rows a frame");
        }
        assert_eq!(remixed_rows(0.0, size), Some(0));
        assert_eq!(remixed_rows(0.2, size), None);
        // The old fixed quarter at its largest drift is this rule's share there.
        assert_eq!(remixed_rows(1.0 / 16.0, size), Some(size / 4));
        assert_eq!(wrapped(500, 20, 512), [500..512, 0..8]);
        assert_eq!(wrapped(0, 600, 512), [0..512, 0..0]);
    }
}
