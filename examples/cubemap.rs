//! Six views in one frame: the sky rendered into the six faces of an HDR cube map (exposed
//! colour, `Rgba16Float`), an environment map for image-based lighting, with one prepare and six
//! draws recorded into one encoder. Then the cube map is used as one is, sampled by direction,
//! to lay its faces (+x −x +y −y +z −z, exposed by the sky's own meter) side by side in
//! `cubemap.png` (or the path given).
//!
//! `cargo run --example cubemap -- [out.png]`

use glam::{Mat3, Mat4, Vec3};
use skydome::gpu::readback::{float_texels, TextureCopy};
use skydome::{GpuContext, SkyParams, SkyRenderer, SkyTarget, SkyView};

const FACE: u32 = 64;

/// Lays the cube map's faces out in a strip, 64 pixels each: every pixel samples the direction
/// through its face's texel centre by the cube-map convention (s right, t down; the +x face
/// spans −z to +z … as Vulkan, D3D, Metal and WebGPU address cubes).
const STRIP: &str = "
@group(0) @binding(0) var cube: texture_cube<f32>;
@group(0) @binding(1) var nearest: sampler;
@vertex fn vs(@builtin(vertex_index) v: u32) -> @builtin(position) vec4f {
    return vec4f(vec2f(f32((v << 1u) & 2u), f32(v & 2u)) * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fs(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let st = vec2f(p.x % 64.0, p.y) / 32.0 - 1.0;
    var d = array(vec3f(1.0, -st.y, -st.x), vec3f(-1.0, -st.y, st.x), vec3f(st.x, 1.0, st.y),
        vec3f(st.x, -1.0, -st.y), vec3f(st.x, -st.y, 1.0), vec3f(-st.x, -st.y, -1.0));
    return textureSampleLevel(cube, nearest, d[u32(p.x / 64.0)], 0.0);
}";
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "cubemap.png".into());
    let ctx = GpuContext::new()?;
    let params = SkyParams::default();
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &params)?;
    let size = |layers| wgpu::Extent3d {
        width: FACE,
        height: FACE,
        depth_or_array_layers: layers,
    };
    let texture = |size, usage| {
        ctx.device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage,
            view_formats: &[],
        })
    };
    use wgpu::TextureUsages as U;
    let cube = texture(size(6), U::RENDER_ATTACHMENT | U::TEXTURE_BINDING);
    let strip = texture(
        wgpu::Extent3d {
            width: 6 * FACE,
            ..size(1)
        },
        U::RENDER_ATTACHMENT | U::COPY_SRC,
    );
    // The cube map's faces, in the sky's own (east, up, north) frame: a world with +x east,
    // +y up and +z north needs no further rotation. Each face looks along ±x, ±y, ±z with the
    // image axes of the cube-map convention (+x face: right −z, up +y; +y face: right +x, up −z).
    let faces = [
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::Y),
        (Vec3::Y, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::Z),
        (Vec3::Z, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y),
    ];
    let projection = Mat4::perspective_lh(90f32.to_radians(), 1.0, 0.1, 10.0);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    sky.prepare(&mut encoder, &params, 0.0)?;
    for (layer, (forward, up)) in faces.into_iter().enumerate() {
        let view = cube.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2),
            base_array_layer: layer as u32,
            array_layer_count: Some(1),
            ..Default::default()
        });
        // Cube maps are addressed in a left-handed frame: a left-handed look-to.
        let look = Mat4::look_to_lh(Vec3::ZERO, forward, up);
        let sky_view = SkyView::from_host(look, projection, Mat3::IDENTITY, [FACE, FACE]);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        let prepared = sky.prepare_view(&sky_view)?;
        sky.draw(&mut pass, &SkyTarget::color(FORMAT), &prepared)?;
    }
    // The environment map in use: sampled by direction into the strip.
    let shader = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("strip"),
            source: wgpu::ShaderSource::Wgsl(STRIP.into()),
        });
    let strip_pipeline = ctx
        .device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("strip"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: None,
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: None,
                compilation_options: Default::default(),
                targets: &[Some(FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
    let cube_view = cube.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    });
    let sampler = ctx.device.create_sampler(&Default::default());
    let group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("strip"),
        layout: &strip_pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&cube_view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    });
    {
        let strip_view = strip.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &strip_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&strip_pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
    }
    let copy = TextureCopy::record(&ctx.device, &mut encoder, &strip, 8);
    ctx.queue.submit([encoder.finish()]);

    // The faces hold the exposed colour (linear sRGB times the exposure the sky metered on the
    // GPU: mid-grey near 0.18, by day and by night): a simple tone curve displays them.
    let read = copy.read();
    ctx.wait("reading the faces back")?;
    let exposed = float_texels(&pollster::block_on(read)?, wgpu::TextureFormat::Rgba16Float)?;
    let srgb = |v: f32| (255.0 * (v / (1.0 + v)).powf(1.0 / 2.2)) as u8;
    let pixels = exposed
        .iter()
        .flat_map(|p| [srgb(p[0]), srgb(p[1]), srgb(p[2]), 255])
        .collect();
    image::RgbaImage::from_raw(6 * FACE, FACE, pixels)
        .ok_or("image size")?
        .save(&out)?;
    println!("wrote {out}");
    Ok(())
}
