//! `shaders/probe/half_rounding.wgsl`: how a device rounds f32 to f16 in an rgba16float store,
//! for the CPU mirrors that store as the GPU does.
//!
//! CPU mirror: [`crate::format::HalfRounding`].

use crate::format::{HalfRounding, StorageFormat};
use crate::gpu::bindings::{storage_texture, Bindings, Kind};
use crate::gpu::blocking::read_texture_rgba;
use crate::gpu::GpuContext;
use crate::Error;

/// The bindings of `shaders/probe/half_rounding.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "probe/half_rounding.wgsl",
    group: 0,
    entries: &[("value", Kind::Uniform), ("out", Kind::StorageTexture)],
};

/// How `ctx`'s device rounds f32 to f16 in an rgba16float store, found by storing a value
/// between two f16s and reading it back: for mirrors that store as the GPU does (blocking, for
/// tools and tests).
pub fn half_rounding(ctx: &GpuContext) -> Result<HalfRounding, Error> {
    use wgpu::util::DeviceExt;
    let step = 2f32.powi(-10); // f16's step in [1, 2)
    let value = [1.0 + 0.75 * step; 4];
    let format = StorageFormat::Rgba16Float;
    let device = &ctx.device;
    let layout = BINDINGS.layout(device, format.texture_format());
    let pipeline = ctx.compute_pipeline(BINDINGS.shader, &[], &layout)?;
    let texture = storage_texture(device, "f16 rounding", (1, 1), format.texture_format());
    ctx.checked("finding the device's f16 rounding", || {
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("f16 rounding"),
            contents: bytemuck::cast_slice(&value),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let view = texture.create_view(&Default::default());
        let resources = [
            ("value", uniform.as_entire_binding()),
            ("out", wgpu::BindingResource::TextureView(&view)),
        ];
        let group = BINDINGS.group(device, &layout, &resources);
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        ctx.queue.submit([encoder.finish()]);
    })?;
    let stored = read_texture_rgba(ctx, &texture, format)?[0][0];
    Ok(if stored == 1.0 {
        HalfRounding::TowardZero
    } else {
        HalfRounding::NearestEven
    })
}
