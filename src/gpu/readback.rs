//! Copies from the GPU to host memory. Texture rows are padded to
//! `COPY_BYTES_PER_ROW_ALIGNMENT` (256 bytes) in the staging buffer and unpadded here.

use crate::format::StorageFormat;
use crate::Error;

/// Bytes per row of a copy, padded to wgpu's 256-byte alignment.
#[must_use]
pub fn padded_bytes_per_row(width: u32, bytes_per_texel: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * bytes_per_texel).div_ceil(align) * align
}

/// Maps a `MAP_READ` buffer without waiting: the future resolves once the GPU is done with the
/// work that writes it (in a browser when the page yields to its event loop; natively when the
/// host polls the device, as its frame loop does) and returns its first `size` bytes.
pub fn map_buffer(
    buffer: &wgpu::Buffer,
    size: u64,
) -> impl std::future::Future<Output = Result<Vec<u8>, Error>> {
    let slice = buffer.slice(..size);
    let done = Oneshot::default();
    let sender = done.clone();
    slice.map_async(wgpu::MapMode::Read, move |r| sender.send(r));
    let buffer = buffer.clone();
    async move {
        let fail = |message: String| Error::Operation {
            during: "reading back a buffer".into(),
            message,
        };
        done.await.map_err(|e| fail(e.to_string()))?;
        let bytes = buffer
            .slice(..size)
            .get_mapped_range()
            .map_err(|e| fail(e.to_string()))?
            .to_vec();
        buffer.unmap();
        Ok(bytes)
    }
}

/// Resolves once the GPU has finished the work submitted to `queue` so far (in a browser when
/// the page yields to its event loop; natively when the host polls the device).
pub fn work_done(queue: &wgpu::Queue) -> impl std::future::Future<Output = ()> {
    let done = Oneshot::default();
    let sender = done.clone();
    queue.on_submitted_work_done(move || sender.send(()));
    done
}

/// The value of one callback, as a future (wgpu's `map_async` takes a callback).
struct Oneshot<T>(std::sync::Arc<std::sync::Mutex<(Option<T>, Option<std::task::Waker>)>>);

impl<T> Default for Oneshot<T> {
    fn default() -> Self {
        Self(Default::default())
    }
}

impl<T> Clone for Oneshot<T> {
    fn clone(&self) -> Self {
        Self(self.0.clone())
    }
}

impl<T> Oneshot<T> {
    fn send(&self, value: T) {
        if let Ok(mut state) = self.0.lock() {
            state.0 = Some(value);
            if let Some(waker) = state.1.take() {
                waker.wake();
            }
        }
    }
}

impl<T> std::future::Future for Oneshot<T> {
    type Output = T;
    fn poll(self: std::pin::Pin<&mut Self>, cx: &mut std::task::Context<'_>) -> std::task::Poll<T> {
        // A poisoned lock means the callback's thread panicked: the value never comes.
        let Ok(mut state) = self.0.lock() else {
            return std::task::Poll::Pending;
        };
        match state.0.take() {
            Some(value) => std::task::Poll::Ready(value),
            None => {
                state.1 = Some(cx.waker().clone());
                std::task::Poll::Pending
            }
        }
    }
}

/// A copy of a whole texture into a new `MAP_READ` buffer, recorded into `encoder`: map it with
/// [`map_buffer`] after the submit, and [`TextureCopy::unpad`] what comes back.
pub struct TextureCopy {
    /// The staging buffer.
    pub buffer: wgpu::Buffer,
    /// Its size, bytes.
    pub size: u64,
    /// Padded bytes per row in it.
    pub row: u32,
    /// Unpadded bytes per row (the texture's).
    pub line: u32,
}

impl TextureCopy {
    /// Records the copy of `texture` (`bytes_per_texel` bytes a texel; its usage has
    /// `COPY_SRC`).
    pub fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        bytes_per_texel: u32,
    ) -> Self {
        let (width, height) = (texture.width(), texture.height());
        let row = padded_bytes_per_row(width, bytes_per_texel);
        let size = u64::from(row) * u64::from(height);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("texture readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        Self {
            buffer,
            size,
            row,
            line: width * bytes_per_texel,
        }
    }

    /// The texture's bytes, rows unpadded, from the mapped staging buffer's `bytes`.
    #[must_use]
    pub fn unpad(&self, bytes: &[u8]) -> Vec<u8> {
        unpad(bytes, self.row, self.line)
    }

    /// Maps the staging buffer without waiting (call it after the submit that ran the copy):
    /// the future resolves as [`map_buffer`]'s does, to the texture's bytes, rows unpadded.
    pub fn read(&self) -> impl std::future::Future<Output = Result<Vec<u8>, Error>> {
        let (mapped, row, line) = (map_buffer(&self.buffer, self.size), self.row, self.line);
        async move { Ok(unpad(&mapped.await?, row, line)) }
    }
}

fn unpad(bytes: &[u8], row: u32, line: u32) -> Vec<u8> {
    bytes
        .chunks_exact(row as usize)
        .flat_map(|r| &r[..line as usize])
        .copied()
        .collect()
}

/// The texels of an `Rgba32Float` or `Rgba16Float` texture's bytes (rows unpadded, as
/// [`TextureCopy::read`] gives them) as f32 RGBA, row-major.
pub fn float_texels(bytes: &[u8], format: wgpu::TextureFormat) -> Result<Vec<[f32; 4]>, Error> {
    let storage = StorageFormat::of_texture(format).ok_or_else(|| Error::Usage {
        what: "float_texels".into(),
        detail: format!("{format:?} is not a float RGBA format (Rgba32Float, Rgba16Float)"),
    })?;
    let half = storage == StorageFormat::Rgba16Float;
    Ok(bytes
        .chunks_exact(storage.bytes_per_texel() as usize)
        .map(|t| {
            let channel = |i: usize| {
                if half {
                    half::f16::from_le_bytes([t[2 * i], t[2 * i + 1]]).to_f32()
                } else {
                    f32::from_le_bytes([t[4 * i], t[4 * i + 1], t[4 * i + 2], t[4 * i + 3]])
                }
            };
            [channel(0), channel(1), channel(2), channel(3)]
        })
        .collect())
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
