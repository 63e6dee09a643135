//! Blocking readback for the library's bakes, its tools and its tests: each submits and waits.
//! A host's frame never waits; it uses [`super::readback`]'s futures.

use crate::format::StorageFormat;
use crate::Error;

use super::readback::{float_texels, map_buffer, TextureCopy};
use super::GpuContext;

/// Maps a `MAP_READ` buffer and returns its first `size` bytes: waits for the device and then
/// for the mapping's callback, for tools and tests (a host's frame awaits [`map_buffer`]). The
/// second wait is short but real: with several threads on one device, another thread's poll
/// may be the one that runs the callback, after this thread's poll has returned.
pub fn read_buffer(ctx: &GpuContext, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, Error> {
    let mapped = map_buffer(buffer, size);
    ctx.wait("reading back a buffer")?;
    pollster::block_on(mapped)
}

/// Copies a whole texture to host memory, rows unpadded: `width × height × bytes_per_texel` bytes.
pub fn read_texture_bytes(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
) -> Result<Vec<u8>, Error> {
    let copy = ctx.checked("copying a texture for readback", || {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let copy = TextureCopy::record(&ctx.device, &mut encoder, texture, bytes_per_texel);
        ctx.queue.submit([encoder.finish()]);
        copy
    })?;
    let bytes = read_buffer(ctx, &copy.buffer, copy.size)?;
    Ok(copy.unpad(&bytes))
}

/// Reads an RGBA float texture (f32 or f16) back as f32 texels, row-major.
pub fn read_texture_rgba(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    format: StorageFormat,
) -> Result<Vec<[f32; 4]>, Error> {
    let bytes = read_texture_bytes(ctx, texture, format.bytes_per_texel())?;
    float_texels(&bytes, format.texture_format())
}

/// Copies a `COPY_SRC` buffer (a uniform or storage buffer the GPU wrote, such as
/// `SkyRenderer::meter_buffer`) to host memory through a staging buffer: blocking, for tools
/// and tests.
pub fn read_buffer_copy(ctx: &GpuContext, buffer: &wgpu::Buffer) -> Result<Vec<u8>, Error> {
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: buffer.size(),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, buffer.size());
    ctx.queue.submit([encoder.finish()]);
    read_buffer(ctx, &staging, buffer.size())
}

