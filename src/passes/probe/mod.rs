//! The probe passes (`shaders/probe/`): the sky the LUTs give for chosen directions, and the
//! device's f16 rounding, for the tools and the tests that hold the GPU to its mirrors. Both sky
//! probes write [`ProbeOutput`] (`shaders/common/probe_output.wgsl`) through `run`.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::gpu::blocking::read_buffer;
use crate::gpu::GpuContext;
use crate::Error;

pub mod half_rounding;
pub mod sky;
pub mod sky_slice;

/// What the GPU gives for one direction pair (see `SkySample` in `shaders/common/sky.wgsl`);
/// keep in sync with `ProbeOutput` in `shaders/common/probe_output.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ProbeOutput {
    /// `fEx` along the view ray (rgb, a unused).
    pub extinction: [f32; 4],
    /// `Lin` with phases and sun visibility.
    pub inscatter: [f32; 4],
    /// `L0·fEx + Lin`.
    pub radiance: [f32; 4],
    /// `fEx` towards the sun times its visibility.
    pub sun_transmittance: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeOutput>() == 64);

/// Runs `pipeline` over the `count` records of `input`, one [`ProbeOutput`] each, after
/// what `before` records, with the bind group `bind` makes from the input and output
/// buffers; reads the results back.
pub(crate) fn run(
    ctx: &GpuContext,
    during: &str,
    (input, count): (&[u8], usize),
    pipeline: &wgpu::ComputePipeline,
    bind: impl FnOnce(&wgpu::Buffer, &wgpu::Buffer) -> wgpu::BindGroup,
    before: impl FnOnce(&mut wgpu::CommandEncoder),
) -> Result<Vec<ProbeOutput>, Error> {
    let out_size = (count * std::mem::size_of::<ProbeOutput>()) as u64;
    let read = ctx.checked(during, || {
        let device = &ctx.device;
        let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("probe input"),
            contents: input,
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
        let group = bind(&input, &output);
        let mut encoder = device.create_command_encoder(&Default::default());
        before(&mut encoder);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups((count as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &read, 0, out_size);
        ctx.queue.submit([encoder.finish()]);
        read
    })?;
    let bytes = read_buffer(ctx, &read, out_size)?;
    Ok(bytemuck::cast_slice(&bytes).to_vec())
}
