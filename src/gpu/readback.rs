//! Copies from the GPU to host memory. Texture rows are padded to
//! `COPY_BYTES_PER_ROW_ALIGNMENT` (256 bytes) in the staging buffer and unpadded here.

use crate::format::StorageFormat;
use crate::Error;

use super::GpuContext;

/// Bytes per row of a copy, padded to wgpu's 256-byte alignment.
#[must_use]
pub fn padded_bytes_per_row(width: u32, bytes_per_texel: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * bytes_per_texel).div_ceil(align) * align
}

/// Maps a `MAP_READ` buffer and returns its first `size` bytes.
pub fn read_buffer(ctx: &GpuContext, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, Error> {
    let fail = |message: String| Error::Operation {
        during: "reading back a buffer".into(),
        message,
    };
    let slice = buffer.slice(..size);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.wait("reading back a buffer")?;
    rx.recv()
        .map_err(|e| fail(e.to_string()))?
        .map_err(|e| fail(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| fail(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Copies a whole texture to host memory, rows unpadded: `width × height × bytes_per_texel` bytes.
pub fn read_texture_bytes(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
) -> Result<Vec<u8>, Error> {
    let (width, height) = (texture.width(), texture.height());
    let row = padded_bytes_per_row(width, bytes_per_texel);
    let size = u64::from(row) * u64::from(height);
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("texture readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    ctx.checked("copying a texture for readback", || {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        ctx.queue.submit([encoder.finish()]);
    })?;
    let bytes = read_buffer(ctx, &staging, size)?;
    let line = (width * bytes_per_texel) as usize;
    Ok(bytes
        .chunks_exact(row as usize)
        .flat_map(|r| &r[..line])
        .copied()
        .collect())
}

/// Reads an RGBA float texture (f32 or f16) back as f32 texels, row-major.
pub fn read_texture_rgba(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    format: StorageFormat,
) -> Result<Vec<[f32; 4]>, Error> {
    let bytes_per_texel = match format {
        StorageFormat::Rgba32Float => 16,
        StorageFormat::Rgba16Float => 8,
    };
    let bytes = read_texture_bytes(ctx, texture, bytes_per_texel)?;
    Ok(bytes
        .chunks_exact(bytes_per_texel as usize)
        .map(|texel| match format {
            StorageFormat::Rgba32Float => {
                let v: &[f32] = bytemuck::cast_slice(texel);
                [v[0], v[1], v[2], v[3]]
            }
            StorageFormat::Rgba16Float => {
                let h = |i: usize| half::f16::from_le_bytes([texel[i], texel[i + 1]]).to_f32();
                [h(0), h(2), h(4), h(6)]
            }
        })
        .collect())
}

/// Copies a `COPY_SRC` buffer (a uniform or storage buffer the GPU wrote, such as
/// `SkyRenderer::light_buffer`) to host memory through a staging buffer: blocking, for tools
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

#[cfg(test)]
mod tests {
    #[test]
    fn rows_pad_to_256_bytes() {
        assert_eq!(super::padded_bytes_per_row(1, 16), 256);
        assert_eq!(super::padded_bytes_per_row(16, 16), 256);
        assert_eq!(super::padded_bytes_per_row(17, 16), 512);
        assert_eq!(super::padded_bytes_per_row(100, 8), 1024);
    }
}
