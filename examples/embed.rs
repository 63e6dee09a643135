//! A host renderer that embeds the sky: its own device, its own depth buffer under reverse Z
//! (near 1, far 0) and a few objects, with the sky recorded into the same encoder and drawn in
//! the same render pass, behind them. Headless: it writes `embed.png` (or the path given).
//!
//! `cargo run --example embed -- [out.png]`

use glam::{Mat3, Mat4, Vec3};
use skydome::gpu::readback::TextureCopy;
use skydome::{GpuContext, SkyParams, SkyRenderer, SkyTarget, SkyView};

const SIZE: (u32, u32) = (480, 270);
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The host's scene: three dark panels, 4 m × 3 m, 12 m to the south of the camera.
const SCENE: &str = "
@group(0) @binding(0) var<uniform> view_proj: mat4x4f;
@vertex fn vs(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32(v & 1u), f32(v >> 1u));
    return view_proj * vec4f(-7.0 + 5.5 * f32(i) + 4.0 * corner.x, 3.0 * corner.y, 12.0, 1.0);
}
@fragment fn fs() -> @location(0) vec4f { return vec4f(0.05, 0.06, 0.08, 1.0); }";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "embed.png".into());
    // The host's device: skydome takes it as it is.
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;
    let ctx = GpuContext::from_device(device.clone(), queue.clone(), adapter.get_info());
    let target = SkyTarget::color(COLOR).with_depth(DEPTH, true);
    let params = SkyParams::default();
    let mut sky = SkyRenderer::new(&ctx, target, &params)?;

    // The host's camera: a right-handed, y-up world with north at −z, looking south and up.
    let view = Mat4::look_at_rh(Vec3::new(0.0, 1.7, 0.0), Vec3::new(0.0, 4.0, 12.0), Vec3::Y);
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let projection = Mat4::perspective_infinite_reverse_rh(75f32.to_radians(), aspect, 0.1);
    let world_from_enu = Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0));
    let sky_view = SkyView::from_host(view, projection, world_from_enu, [SIZE.0, SIZE.1]);

    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d {
                width: SIZE.0,
                height: SIZE.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let color = texture(
        COLOR,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let depth = texture(DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("scene"),
        source: wgpu::ShaderSource::Wgsl(SCENE.into()),
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("scene"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: None,
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: None,
            compilation_options: Default::default(),
            targets: &[Some(COLOR.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let matrix = wgpu::util::DeviceExt::create_buffer_init(
        &device,
        &wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&(projection * view).to_cols_array()),
            usage: wgpu::BufferUsages::UNIFORM,
        },
    );
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: matrix.as_entire_binding(),
        }],
    });

    // One frame: the sky's work recorded into the host's encoder, one submit.
    let mut encoder = device.create_command_encoder(&Default::default());
    sky.prepare(&mut encoder, &params, 0.0)?;
    {
        let (color_view, depth_view) = (
            color.create_view(&Default::default()),
            depth.create_view(&Default::default()),
        );
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..4, 0..3);
        let prepared = sky.prepare_view(&sky_view)?;
        sky.draw(&mut pass, &target, &prepared)?;
    }
    let copy = TextureCopy::record(&device, &mut encoder, &color, 4);
    queue.submit([encoder.finish()]);

    // A frame loop never waits: it polls and takes the bytes once the future resolves. A
    // one-shot program may block on it.
    let read = copy.read();
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let rgba = pollster::block_on(read)?;
    image::RgbaImage::from_raw(SIZE.0, SIZE.1, rgba)
        .ok_or("image size")?
        .save(&out)?;
    println!("wrote {out}");
    Ok(())
}
