//! Evaluates the renderer's per-pixel sky (`sky_sample` in `shaders/common/sky.wgsl`) for a
//! list of directions on the GPU: `skydome probe` and the accuracy tests use it.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::lut::LutKind;
use crate::Error;

use super::bindings::{
    bind_group, bind_group_layout, storage_buffer_entry, texture_entry, uniform_entry,
};
use super::readback::read_buffer;
use super::{GpuContext, LutBaker};

/// Keep in sync with `ProbeInput` in `shaders/probe.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ProbeInput {
    view: [f32; 4],
    sun: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeInput>() == 32);

/// What the GPU gives for one direction pair (see `SkySample` in `shaders/common/sky.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ProbeResult {
    /// `fEx` along the view ray (rgb, a unused).
    pub extinction: [f32; 4],
    /// `Lin` with phases and sun visibility.
    pub inscatter: [f32; 4],
    /// `L0·fEx + Lin`.
    pub radiance: [f32; 4],
    /// `fEx` towards the sun times its visibility.
    pub sun_transmittance: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeResult>() == 64);

/// The probe pipeline.
pub struct Prober {
    ctx: GpuContext,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl Prober {
    /// Builds the pipeline.
    pub fn new(ctx: &GpuContext) -> Result<Self, Error> {
        let layout = bind_group_layout(
            &ctx.device,
            "probe",
            &[
                uniform_entry(0),
                texture_entry(1),
                texture_entry(2),
                texture_entry(3),
                texture_entry(4),
                storage_buffer_entry(5, true),
                storage_buffer_entry(6, false),
            ],
        );
        let pipeline = ctx.compute_pipeline("probe.wgsl", &[], &layout)?;
        Ok(Self {
            ctx: ctx.clone(),
            layout,
            pipeline,
        })
    }

    /// Evaluates the sky from `baker`'s LUTs for each `(view, sun)` pair of unit vectors in the
    /// (east, up, north) frame.
    pub fn probe(
        &self,
        baker: &LutBaker,
        directions: &[([f32; 3], [f32; 3])],
    ) -> Result<Vec<ProbeResult>, Error> {
        if directions.is_empty() {
            return Ok(Vec::new());
        }
        let ctx = &self.ctx;
        let inputs: Vec<ProbeInput> = directions
            .iter()
            .map(|(v, s)| ProbeInput {
                view: [v[0], v[1], v[2], 0.0],
                sun: [s[0], s[1], s[2], 0.0],
            })
            .collect();
        let out_size = (inputs.len() * std::mem::size_of::<ProbeResult>()) as u64;
        let read = ctx.checked("probing the sky", || {
            let device = &ctx.device;
            let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("probe input"),
                contents: bytemuck::cast_slice(&inputs),
                usage: wgpu::BufferUsages::STORAGE,
            });
            let buffer = |usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("probe output"),
                    size: out_size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let output = buffer(wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
            let read = buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ);
            // The Hoffman tier's four LUTs (sky.wgsl's sky_sample); the physical tier is probed
            // through the renderer (`skydome probe --method`).
            let views = LutKind::ALL[..4]
                .iter()
                .map(|&k| baker.texture(k).create_view(&Default::default()))
                .collect::<Vec<_>>();
            let mut resources = vec![baker.uniforms().as_entire_binding()];
            resources.extend(views.iter().map(wgpu::BindingResource::TextureView));
            resources.push(input.as_entire_binding());
            resources.push(output.as_entire_binding());
            let group = bind_group(device, "probe", &self.layout, &resources);
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups((inputs.len() as u32).div_ceil(64), 1, 1);
            }
            encoder.copy_buffer_to_buffer(&output, 0, &read, 0, out_size);
            ctx.queue.submit([encoder.finish()]);
            read
        })?;
        let bytes = read_buffer(ctx, &read, out_size)?;
        Ok(bytemuck::cast_slice(&bytes).to_vec())
    }
}
