//! `shaders/probe/sky_slice.wgsl`: the dome's own path for a list of directions, the LUTs
//! resolved into the sky slice by the renderer's slice pass, then read by `slice_sky` as the
//! dome's pixels are.
//!
//! CPU mirror: [`SkySlice::slice_sky`](crate::passes::frame::sky_slice::SkySlice::slice_sky).

use wgpu::util::DeviceExt;

use crate::gpu::bindings::{Bindings, Kind};
use crate::Error;

use super::super::frame::sky_slice::{SkySlicePass, SliceLights};
use super::super::luts::LutBaker;
use crate::gpu::GpuContext;

use super::{run, ProbeOutput};

/// The bindings of `shaders/probe/sky_slice.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "probe/sky_slice.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("sky_slice", Kind::Texture),
        ("lights", Kind::Uniform),
        ("views", Kind::Storage { read_only: true }),
        ("results", Kind::Storage { read_only: false }),
    ],
};

/// The drawn path's pipelines, by (physical, moon), and the renderer's slice pass, compiled at
/// the first probe and re-targeted at each call's LUTs.
pub(crate) struct DrawnProbe {
    layout: wgpu::BindGroupLayout,
    pipelines: [[wgpu::ComputePipeline; 2]; 2],
    slice: std::sync::Mutex<Option<SkySlicePass>>,
}

impl DrawnProbe {
    pub(crate) fn new(ctx: &GpuContext) -> Result<Self, Error> {
        let layout = BINDINGS.layout(&ctx.device, wgpu::TextureFormat::Rgba32Float);
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        let [[a, b], [c, d]] = [false, true].map(|physical| {
            [false, true].map(|moon| {
                let constants = [("PHYSICAL_LUT", flag(physical)), ("HAS_MOON", flag(moon))];
                ctx.compute_pipeline_with(BINDINGS.shader, &[], &layout, &constants)
            })
        });
        Ok(Self {
            layout,
            pipelines: [[a?, b?], [c?, d?]],
            slice: std::sync::Mutex::new(None),
        })
    }

    /// [`Prober::probe_drawn`](super::sky::Prober::probe_drawn).
    pub(crate) fn probe(
        &self,
        ctx: &GpuContext,
        baker: &LutBaker,
        (sun, moon): ([f64; 3], Option<([f64; 3], f64)>),
        views: &[[f32; 3]],
    ) -> Result<Vec<ProbeOutput>, Error> {
        if views.is_empty() {
            return Ok(Vec::new());
        }
        let mut cached = self
            .slice
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let slice = match cached.take() {
            Some(mut pass) => {
                pass.rebind(ctx, baker);
                pass
            }
            None => SkySlicePass::new(ctx, baker)?,
        };
        let slice = cached.insert(slice);
        let (moon_dir, ratio) = moon.unwrap_or(([0.0, -1.0, 0.0], 0.0));
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        let lights = SliceLights {
            sun: v4(sun, 0.0),
            moon: v4(moon_dir, ratio),
        };
        let lights = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("probe lights"),
                contents: bytemuck::bytes_of(&lights),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let texture = slice.texture().create_view(&Default::default());
        let bind = |input: &wgpu::Buffer, output: &wgpu::Buffer| {
            let resources = [
                ("params", baker.uniforms().as_entire_binding()),
                ("sky_slice", wgpu::BindingResource::TextureView(&texture)),
                ("lights", lights.as_entire_binding()),
                ("views", input.as_entire_binding()),
                ("results", output.as_entire_binding()),
            ];
            BINDINGS.group(&ctx.device, &self.layout, &resources)
        };
        let inputs: Vec<[f32; 4]> = views.iter().map(|v| [v[0], v[1], v[2], 0.0]).collect();
        let physical = usize::from(baker.settings().method.is_physical());
        let pipeline = &self.pipelines[physical][usize::from(moon.is_some())];
        let view_size = baker.settings().view_size;
        let slice_pass = |encoder: &mut wgpu::CommandEncoder| {
            slice.record(ctx, encoder, sun, moon_dir, view_size);
        };
        let input = (bytemuck::cast_slice(&inputs), inputs.len());
        run(
            ctx,
            "probing the drawn sky",
            input,
            pipeline,
            bind,
            slice_pass,
        )
    }
}
