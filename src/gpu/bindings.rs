//! Bind groups as the shaders declare them, and the textures the passes share.
//!
//! Each pass names its bindings once, in a [`Bindings`] table: the WGSL variables of its bind
//! group in binding order, each with its [`Kind`]. The layout is built from the table and the
//! resources are bound by name, so no list of entries or resources is positional by hand; and
//! `tests/shader_validation.rs` holds every table ([`crate::passes::ALL`]) to its shader as naga
//! reads it (names, order, kinds, which textures a sampler filters).

/// What a binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A uniform buffer.
    Uniform,
    /// A uniform buffer bound at a dynamic offset, of at least this many bytes.
    DynamicUniform(u64),
    /// A storage buffer.
    Storage {
        /// `var<storage, read>` rather than `read_write`.
        read_only: bool,
    },
    /// A 2D float texture read with `textureLoad`.
    Texture,
    /// A 2D float texture a sampler filters.
    FilterableTexture,
    /// A 2D unsigned-integer texture read with `textureLoad`.
    UintTexture,
    /// A write-only 2D storage texture (its format given when the layout is made).
    StorageTexture,
    /// A filtering sampler.
    Sampler,
}

impl Kind {
    fn entry(
        self,
        binding: u32,
        storage_format: wgpu::TextureFormat,
    ) -> wgpu::BindGroupLayoutEntry {
        match self {
            Self::Uniform => uniform_entry(binding),
            Self::DynamicUniform(size) => wgpu::BindGroupLayoutEntry {
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(size),
                },
                ..uniform_entry(binding)
            },
            Self::Storage { read_only } => storage_buffer_entry(binding, read_only),
            Self::Texture => texture_entry(binding),
            Self::FilterableTexture => filterable_texture_entry(binding),
            Self::UintTexture => wgpu::BindGroupLayoutEntry {
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                ..texture_entry(binding)
            },
            Self::StorageTexture => storage_texture_entry(binding, storage_format),
            Self::Sampler => sampler_entry(binding),
        }
    }
}

/// A bind group as a shader declares it: `entries[i]` is `@group(group) @binding(i)`, by its
/// WGSL name and kind.
#[derive(Clone, Copy, Debug)]
pub struct Bindings {
    /// The shader (under `shaders/`) whose declarations these are.
    pub shader: &'static str,
    /// The bind group's index.
    pub group: u32,
    /// Name and kind of each binding, in binding order.
    pub entries: &'static [(&'static str, Kind)],
}

impl Bindings {
    /// The layout; storage textures take `storage_format` (unused without one).
    #[must_use]
    pub fn layout(
        &self,
        device: &wgpu::Device,
        storage_format: wgpu::TextureFormat,
    ) -> wgpu::BindGroupLayout {
        let entries: Vec<_> = (0u32..)
            .zip(self.entries)
            .map(|(i, (_, kind))| kind.entry(i, storage_format))
            .collect();
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(self.shader),
            entries: &entries,
        })
    }

    /// A bind group of `layout` (made by [`Self::layout`]) with each resource at the binding its
    /// name has in the shader.
    ///
    /// # Panics
    ///
    /// If a name is not one of the shader's, or a binding is given twice or not at all: a
    /// mistake in skydome's own code, which every test that builds the pass would show.
    #[must_use]
    pub fn group(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        resources: &[(&str, wgpu::BindingResource<'_>)],
    ) -> wgpu::BindGroup {
        let names: Vec<&str> = self.entries.iter().map(|(n, _)| *n).collect();
        let mut entries: Vec<wgpu::BindGroupEntry<'_>> = resources
            .iter()
            .map(|(name, resource)| {
                let binding = names.iter().position(|n| n == name).unwrap_or_else(|| {
                    panic!("{}: no binding `{name}` (it has {names:?})", self.shader)
                });
                wgpu::BindGroupEntry {
                    binding: binding as u32,
                    resource: resource.clone(),
                }
            })
            .collect();
        entries.sort_by_key(|e| e.binding);
        let bound: Vec<u32> = entries.iter().map(|e| e.binding).collect();
        assert!(
            bound.iter().copied().eq(0..names.len() as u32),
            "{}: resources for bindings {bound:?} of {names:?}",
            self.shader
        );
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(self.shader),
            layout,
            entries: &entries,
        })
    }
}

/// `params` and the five LUTs at bindings 0–5 (`shaders/common/lut_bindings.wgsl`), then
/// `rest`: the entries of a pass that includes that file. `M` is the whole count (checked).
#[must_use]
pub const fn after_luts<const N: usize, const M: usize>(
    rest: [(&'static str, Kind); N],
) -> [(&'static str, Kind); M] {
    assert!(M == N + 6, "after_luts: M must be N + 6");
    let mut out = [("params", Kind::Uniform); M];
    let mut i = 0;
    while i < 5 {
        out[1 + i] = (crate::lut::LutKind::ALL[i].binding_name(), Kind::Texture);
        i += 1;
    }
    let mut j = 0;
    while j < N {
        out[6 + j] = rest[j];
        j += 1;
    }
    out
}

/// A uniform buffer, visible to every stage.
#[must_use]
fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE
            | wgpu::ShaderStages::VERTEX
            | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A write-only 2D storage texture for a compute pass.
#[must_use]
fn storage_texture_entry(binding: u32, format: wgpu::TextureFormat) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        count: None,
    }
}

/// A 2D float texture read with `textureLoad` (no sampler, so rgba32float needs no feature),
/// in any stage (the dome's vertices read the slice under `lut.per_vertex`).
#[must_use]
fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE
            | wgpu::ShaderStages::VERTEX
            | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filterable 2D float texture, sampled in a compute pass or the fragment stage.
#[must_use]
fn filterable_texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler for a compute pass or the fragment stage.
#[must_use]
fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// A storage buffer for a compute pass.
#[must_use]
pub fn storage_buffer_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A buffer a compute pass writes (`STORAGE | COPY_SRC`) and the copy the frame binds as a
/// uniform (`UNIFORM | COPY_DST | COPY_SRC`): a pass cannot bind as a uniform what another
/// pass of the same frame writes as storage, nor can a host's pass that draws beside the sky.
#[must_use]
pub fn written_uniform(device: &wgpu::Device, label: &str, size: u64) -> [wgpu::Buffer; 2] {
    let buffer = |label: &str, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    [
        buffer(
            &format!("{label} (written)"),
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        ),
        buffer(
            label,
            wgpu::BufferUsages::UNIFORM
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
        ),
    ]
}

/// A 2D texture a compute pass writes and later passes read or copy out.
#[must_use]
pub fn storage_texture(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    written_texture(
        device,
        label,
        size,
        format,
        wgpu::TextureUsages::STORAGE_BINDING,
    )
}

/// A 2D texture a render pass writes texel by texel and later passes sample (or copy back).
#[must_use]
pub fn render_texture(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    written_texture(
        device,
        label,
        size,
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    )
}

/// A 2D texture written through `written` (storage or attachment), then read and copied.
fn written_texture(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    written: wgpu::TextureUsages,
) -> wgpu::Texture {
    let usage = written | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC;
    device.create_texture(&texture_2d(label, size, format, usage))
}

/// A 2D texture of `texels` (`size` of them, row-major, padded with zeros), uploaded once and
/// read by the shaders.
#[must_use]
pub fn data_texture<T: bytemuck::Pod + Default>(
    ctx: &crate::gpu::GpuContext,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    texels: &[T],
) -> wgpu::Texture {
    use wgpu::util::DeviceExt;
    let mut data = texels.to_vec();
    data.resize((width * height) as usize, T::default());
    ctx.device.create_texture_with_data(
        &ctx.queue,
        &texture_2d(label, (width, height), format, wgpu::TextureUsages::TEXTURE_BINDING),
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&data),
    )
}

fn texture_2d<'a>(
    label: &'a str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::TextureDescriptor<'a> {
    wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    }
}

/// A uniform buffer of `size` bytes, written with `queue.write_buffer`.
#[must_use]
pub fn uniform_buffer(device: &wgpu::Device, label: &str, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
