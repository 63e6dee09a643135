//! A host with its own HDR pipeline: an `Rgba16Float` target with a reverse-Z depth buffer, two
//! viewports with cameras of their own (one rolled), panels lit by the sky's light
//! (`SkyLighting`) and seen through its air (`apply_aerial_perspective`), at noon, at sunset and
//! at night, one submit a frame. Everything the sky hands over is in one exposed unit, so the
//! host shades its objects and tone-maps its target without knowing the scene's brightness.
//!
//! It checks itself as a host would: the panels' pixels are those of the same frame drawn
//! without the sky, each view's sky matches the CPU reference (`render_views_hdr`), and no pixel
//! is NaN or infinite. Then it writes the three frames, tone-mapped, into `hdr_host.png` (or
//! the path given).
//!
//! `cargo run --example hdr_host -- [out.png]`

use glam::{Mat3, Mat4, Quat, Vec3};
use skydome::cpu::render_views_hdr;
use skydome::gpu::readback::{float_texels, TextureCopy};
use skydome::metrics::psnr;
use skydome::preset::Preset;
use skydome::{GpuContext, SkyParams, SkyRenderer, SkyTarget, SkyView};
use wgpu::util::DeviceExt;

const VIEWPORT: (u32, u32) = (160, 120);
const SIZE: (u32, u32) = (2 * VIEWPORT.0, VIEWPORT.1);
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The sky against its CPU reference in a half-float target (tests/hdr.rs holds every preset
/// to the same figure).
const REFERENCE_DB: f64 = 45.0;

/// Three panels to the north, at 300 m, 3 km and 15 km, facing the camera: lit by the sky's
/// sun, moon and sky light, then hazed by the air in front of them. Alpha 1 marks them.
const SCENE: &str = r#"
#include "common/lighting.wgsl"
#include "common/aerial.wgsl"

struct Views {
    // World → clip for each viewport; the sky's (east, up, north) from the world's axes.
    clip_from_world: array<mat4x4f, 2>,
    enu_from_world: mat4x4f,
}
@group(0) @binding(0) var<uniform> views: Views;
@group(0) @binding(1) var<uniform> lighting: SkyLighting;
@group(1) @binding(0) var<uniform> aerial: AerialParams;
@group(1) @binding(1) var aerial_inscatter: texture_2d<f32>;
@group(1) @binding(2) var aerial_transmittance: texture_2d<f32>;
@group(1) @binding(3) var aerial_sampler: sampler;

struct Out {
    @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
}

@vertex
fn vs(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> Out {
    let panel = v / 6u;
    let corner = array(vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(-1.0, 1.0),
        vec2f(-1.0, 1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0))[v % 6u];
    let distance = array(300.0, 3000.0, 15000.0)[panel];
    let across = array(-0.25, 0.05, 0.3)[panel] * distance;
    let half = 0.08 * distance;
    let world = vec3f(across + half * corner.x, half * (corner.y + 1.0), -distance);
    return Out(views.clip_from_world[i] * vec4f(world, 1.0), world);
}

@fragment
fn fs(in: Out) -> @location(0) vec4f {
    // The panels face south, the world's +z: in the sky's axes, −north.
    let n = normalize((views.enu_from_world * vec4f(0.0, 0.0, 1.0, 0.0)).xyz);
    let albedo = vec3f(0.45, 0.4, 0.35);
    let direct = lighting.sun.rgb * max(dot(n, lighting.sun_direction.xyz), 0.0)
        + lighting.moon.rgb * max(dot(n, lighting.moon_direction.xyz), 0.0);
    let lit = albedo / 3.14159265 * (direct + sky_irradiance(lighting, n));
    let dir = normalize((views.enu_from_world * vec4f(in.world, 0.0)).xyz);
    let seen = apply_aerial_perspective(aerial, aerial_inscatter, aerial_transmittance,
        aerial_sampler, lit, dir, length(in.world));
    return vec4f(seen, 1.0);
}
"#;

/// The host's two cameras: a right-handed, y-up world with north at −z, looking north a little
/// above the horizon; the second turned west and rolled by 25°.
fn cameras() -> [(Mat4, Mat4); 2] {
    let aspect = VIEWPORT.0 as f32 / VIEWPORT.1 as f32;
    let projection = Mat4::perspective_infinite_reverse_rh(60f32.to_radians(), aspect, 0.5);
    let eye = Vec3::new(0.0, 2.0, 0.0);
    let straight = Mat4::look_to_rh(eye, Vec3::new(0.0, 0.12, -1.0), Vec3::Y);
    let turned = Vec3::new(-0.35, 0.2, -1.0);
    let rolled_up = Quat::from_axis_angle(turned.normalize(), 25f32.to_radians()) * Vec3::Y;
    let rolled = Mat4::look_to_rh(eye, turned, rolled_up);
    [(straight, projection), (rolled, projection)]
}

fn texture(device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("host target"),
        size: wgpu::Extent3d {
            width: SIZE.0,
            height: SIZE.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "hdr_host.png".into());
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;
    let ctx = GpuContext::from_device(device.clone(), queue.clone(), adapter.get_info());
    let target = SkyTarget::color(COLOR).with_depth(DEPTH, true);
    let noon = SkyParams::from_preset(&Preset::builtin("clear")?)?;
    let mut sky = SkyRenderer::new(&ctx, target, &noon)?;

    let world_from_enu = Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0));
    let views = cameras();
    let sky_views = views.map(|(view, projection)| {
        SkyView::from_host(view, projection, world_from_enu, [VIEWPORT.0, VIEWPORT.1])
    });
    let mut uniforms: Vec<f32> = Vec::new();
    for (view, projection) in views {
        uniforms.extend((projection * view).to_cols_array());
    }
    // The inverse of a rotation is its transpose.
    uniforms.extend(Mat4::from_mat3(world_from_enu.transpose()).to_cols_array());
    let views_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("host views"),
        contents: bytemuck::cast_slice(&uniforms),
        usage: wgpu::BufferUsages::UNIFORM,
    });

    // The scene's shader through skydome's includes; the sky's light and air bound as they are.
    let source = skydome::assemble_source("hdr host scene", SCENE, &[])?;
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("scene"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("scene"),
        entries: &[0, 1].map(|binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("scene"),
        bind_group_layouts: &[Some(&scene_layout), Some(sky.aerial_bind_group_layout())],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("scene"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: None,
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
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
    // The lighting buffer lives as long as the renderer: one bind group for every frame.
    let scene_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene"),
        layout: &scene_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: views_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: sky.lighting_buffer().as_entire_binding(),
            },
        ],
    });

    let (color, alone, depth) = (
        texture(&device, COLOR),
        texture(&device, COLOR),
        texture(&device, DEPTH),
    );
    let [cv, av, dv] = [&color, &alone, &depth].map(|t| t.create_view(&Default::default()));
    let mut strip = Vec::new();
    for name in ["clear", "sunset", "night"] {
        let params = SkyParams::from_preset(&Preset::builtin(name)?)?;
        // One frame: the sky's work, the scene and the sky in both viewports, and the same
        // scene alone (for the check), in one encoder and one submit.
        let mut encoder = device.create_command_encoder(&Default::default());
        let report = sky.prepare(&mut encoder, &params, 0.0)?;
        for (view, with_sky) in [(&cv, true), (&av, false)] {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("host frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &dv,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            for (i, sky_view) in sky_views.iter().enumerate() {
                let x = (i as u32 * VIEWPORT.0) as f32;
                let (w, h) = (VIEWPORT.0 as f32, VIEWPORT.1 as f32);
                pass.set_viewport(x, 0.0, w, h, 0.0, 1.0);
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &scene_group, &[]);
                pass.set_bind_group(1, sky.aerial_bind_group(), &[]);
                pass.draw(0..18, i as u32..i as u32 + 1);
                if with_sky {
                    let prepared = sky.prepare_view(sky_view)?;
                    sky.draw(&mut pass, &target, &prepared)?;
                }
            }
        }
        let copies = [&color, &alone].map(|t| TextureCopy::record(&device, &mut encoder, t, 8));
        queue.submit([encoder.finish()]);

        // Read back for the check, blocking (a frame loop would poll and take them later).
        let reads = copies.map(|c| c.read());
        device.poll(wgpu::PollType::wait_indefinitely())?;
        let [framed, objects] =
            reads.map(|r| float_texels(&pollster::block_on(r)?, wgpu::TextureFormat::Rgba16Float));
        let (framed, objects) = (framed?, objects?);
        if let Some(bad) = framed.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
            return Err(format!("{name}: pixel {bad} is {:?}", framed[bad]).into());
        }
        let mut panels = 0;
        for (i, (a, b)) in framed.iter().zip(&objects).enumerate() {
            if b[3] == 1.0 {
                panels += 1;
                if a != b {
                    return Err(format!("{name}: panel pixel {i} {a:?}, drawn alone {b:?}").into());
                }
            }
        }
        let mut figures = Vec::new();
        let wants = render_views_hdr(&params, &sky_views, 0.0, None);
        for (k, want) in wants.iter().enumerate() {
            let (mut got, mut reference) = (Vec::new(), Vec::new());
            for (j, w) in want.exposed.iter().enumerate() {
                let (x, y) = (j as u32 % VIEWPORT.0, j as u32 / VIEWPORT.0);
                let p = framed[(y * SIZE.0 + k as u32 * VIEWPORT.0 + x) as usize];
                if objects[(y * SIZE.0 + k as u32 * VIEWPORT.0 + x) as usize][3] == 0.0 {
                    got.push([p[0], p[1], p[2]].map(f64::from));
                    reference.push(*w);
                }
            }
            let db = psnr(&got, &reference, 1.0);
            if db < REFERENCE_DB {
                return Err(format!("{name}, view {k}: {db:.1} dB against the CPU").into());
            }
            figures.push(format!("{db:.1} dB"));
        }
        println!(
            "{name}: {report:?}; {panels} panel pixels as drawn alone; the sky's views against \
             the CPU reference {}",
            figures.join(", ")
        );
        strip.extend(framed);
    }

    // The target's values are exposed: a simple tone curve shows day and night alike.
    let srgb = |v: f32| (255.0 * (v.max(0.0) / (1.0 + v.max(0.0))).powf(1.0 / 2.2)) as u8;
    let pixels = strip
        .iter()
        .flat_map(|p| [srgb(p[0]), srgb(p[1]), srgb(p[2]), 255])
        .collect();
    image::RgbaImage::from_raw(SIZE.0, 3 * SIZE.1, pixels)
        .ok_or("image size")?
        .save(&out)?;
    println!("wrote {out}");
    Ok(())
}
