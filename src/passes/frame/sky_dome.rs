//! `shaders/frame/sky_dome.wgsl`: the dome drawn into the host's render pass, its bind group's
//! table (`shaders/common/dome_bindings.wgsl`, shared with the lighting pass), the per-view ring
//! of its frame uniforms, and its pipelines.
//!
//! CPU mirror: [`render_view_cpu`](crate::frame::cpu::render_view_cpu).

use std::ops::Range;

use crate::frame::uniforms::{FrameParams, Output, ShaderFeatures, FRAME_PARAMS_SIZE};
use crate::gpu::bindings::{Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;

use super::super::variants::feature_constants;

/// The pass the sky is drawn into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyTarget {
    /// Colour format: `*Srgb` gets a tone-mapped, dithered sky; `Rgba16Float` radiance.
    pub format: wgpu::TextureFormat,
    /// Depth format of the pass, if it has one (the sky is drawn at the far plane, no writes).
    pub depth_format: Option<wgpu::TextureFormat>,
    /// Whether the host's depth is reversed (near 1, far 0, cleared to 0): the sky is then drawn
    /// at depth 0 and tested `GreaterEqual`, else at 1 and tested `LessEqual`.
    pub reverse_z: bool,
    /// MSAA sample count of the pass.
    pub sample_count: u32,
}

impl SkyTarget {
    /// A plain colour target.
    #[must_use]
    pub fn color(format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            depth_format: None,
            reverse_z: false,
            sample_count: 1,
        }
    }

    /// With the host's depth buffer (`reverse_z`: its far plane is at depth 0).
    #[must_use]
    pub fn with_depth(self, format: wgpu::TextureFormat, reverse_z: bool) -> Self {
        Self {
            depth_format: Some(format),
            reverse_z,
            ..self
        }
    }

    /// With `count` MSAA samples.
    #[must_use]
    pub fn with_samples(self, count: u32) -> Self {
        Self {
            sample_count: count,
            ..self
        }
    }
}

/// The dome's bindings (`shaders/common/dome_bindings.wgsl`), which the light probe shares.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/sky_dome.wgsl",
    group: 0,
    entries: &[
        ("atmosphere", Kind::Uniform),
        ("sky_slice", Kind::Texture),
        ("cloud_layers", Kind::FilterableTexture),
        ("cloud", Kind::Uniform),
        ("frame", Kind::DynamicUniform(FRAME_PARAMS_SIZE as u64)),
        ("cloud_sampler", Kind::Sampler),
        ("light", Kind::Uniform),
        ("panorama_radiance", Kind::FilterableTexture),
        ("cloud_mix", Kind::FilterableTexture),
        ("panorama_extinction", Kind::FilterableTexture),
        ("star_table", Kind::UintTexture),
    ],
};

/// Per-view frame uniforms: one slot per view drawn in a frame, bound at a dynamic offset, so
/// any number of cameras (split screen, probes, cube faces) share a frame. It doubles when a
/// frame draws more views than it has slots.
pub(crate) struct ViewRing {
    pub(crate) buffer: wgpu::Buffer,
    stride: u64,
    capacity: u32,
    /// This frame's slots, kept to be written again into a grown buffer, with the sprites'
    /// index ranges each view draws ([`super::stars::visible`]).
    slots: Vec<(FrameParams, Vec<Range<u32>>)>,
}

impl ViewRing {
    pub(crate) fn new(ctx: &GpuContext, capacity: u32) -> Self {
        let align = u64::from(ctx.device.limits().min_uniform_buffer_offset_alignment);
        let stride = (FRAME_PARAMS_SIZE as u64).div_ceil(align) * align;
        let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky views"),
            size: stride * u64::from(capacity),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            stride,
            capacity,
            slots: Vec::new(),
        }
    }

    /// Empties the ring for a new frame.
    pub(crate) fn clear(&mut self) {
        self.slots.clear();
    }

    /// Whether every slot holds a view of this frame.
    pub(crate) fn is_full(&self) -> bool {
        self.slots.len() as u64 == u64::from(self.capacity)
    }

    /// Doubles the buffer and writes this frame's slots into it again: views drawn so far keep
    /// the old buffer (their passes hold its group), those not drawn yet read the new one.
    pub(crate) fn grow(&mut self, ctx: &GpuContext) {
        let slots = std::mem::take(&mut self.slots);
        *self = Self::new(ctx, 2 * self.capacity);
        for (f, sprites) in slots {
            self.push(ctx, f, sprites);
        }
    }

    /// Writes `f` into the next slot (applied at the next submit), with the sprites the view
    /// draws, and returns its offset.
    pub(crate) fn push(&mut self, ctx: &GpuContext, f: FrameParams, sprites: Vec<Range<u32>>) -> u64 {
        let offset = self.filled();
        ctx.queue
            .write_buffer(&self.buffer, offset, bytemuck::bytes_of(&f));
        self.slots.push((f, sprites));
        offset
    }

    /// The sprites' index ranges of the view at `offset`.
    pub(crate) fn sprites(&self, offset: u64) -> &[Range<u32>] {
        self.slots
            .get((offset / self.stride) as usize)
            .map_or(&[], |s| &s.1)
    }

    /// Bytes of the buffer this frame's slots fill.
    pub(crate) fn filled(&self) -> u64 {
        self.slots.len() as u64 * self.stride
    }

    /// The binding of one slot (its offset is dynamic).
    pub(crate) fn binding(&self) -> wgpu::BindingResource<'_> {
        wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &self.buffer,
            offset: 0,
            size: wgpu::BufferSize::new(FRAME_PARAMS_SIZE as u64),
        })
    }
}

/// How the sky meets the host's depth buffer: at the far plane, tested, never written.
fn depth_state(target: &SkyTarget) -> Option<wgpu::DepthStencilState> {
    let depth_compare = if target.reverse_z {
        wgpu::CompareFunction::GreaterEqual
    } else {
        wgpu::CompareFunction::LessEqual
    };
    target.depth_format.map(|format| wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(false),
        depth_compare: Some(depth_compare),
        stencil: Default::default(),
        bias: Default::default(),
    })
}

/// Builds the dome pipeline with the terms `features` asks for compiled in.
pub(crate) fn pipeline(
    ctx: &GpuContext,
    shader: (&wgpu::ShaderModule, &wgpu::PipelineLayout),
    target: &SkyTarget,
    features: ShaderFeatures,
) -> Result<wgpu::RenderPipeline, Error> {
    let vertices = [Some(wgpu::VertexBufferLayout {
        array_stride: 12,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
    })];
    host_pipeline(ctx, ("sky dome", shader), target, features, (&vertices, None))
}

/// A pipeline of what the sky draws into the host's pass (the dome, the sprites): the
/// `vs_main` (reading `buffers`) and `fs_main` of a shader module, the terms `features` compiled
/// in, triangles seen from inside (no culling, so any winding a host prefers works) at the far
/// plane of the host's depth, written through `blend`.
pub(crate) fn host_pipeline(
    ctx: &GpuContext,
    (label, (module, layout)): (&str, (&wgpu::ShaderModule, &wgpu::PipelineLayout)),
    target: &SkyTarget,
    features: ShaderFeatures,
    (buffers, blend): (&[Option<wgpu::VertexBufferLayout<'_>>], Option<wgpu::BlendState>),
) -> Result<wgpu::RenderPipeline, Error> {
    let mut constants = feature_constants(features);
    constants.push(("OUTPUT", f64::from(Output::for_format(target.format) as u32)));
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    ctx.checked(&format!("creating the {label} pipeline"), || {
        ctx.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: depth_state(target),
                multisample: wgpu::MultisampleState {
                    count: target.sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: options.clone(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target.format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    })
}
