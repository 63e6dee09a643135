//! The demo's scene: a procedural ring of hills and mountains around the viewer, out to 60 km,
//! lit by the sky's own light (`SkyRenderer::lighting_buffer`: the sun, the moon and the sky's
//! irradiance harmonics) and seen through its aerial perspective
//! (`SkyRenderer::aerial_bind_group`) — or, each switched off, by a fixed white light and
//! without haze, as a host that guesses would draw it.

use glam::{Mat4, Vec3};
use skydome::noise::{fbm, Interpolation};
use skydome::render::Camera;
use skydome::SkyRenderer;
use wgpu::util::DeviceExt;

/// The depth buffer's format.
pub const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Rings of the mesh (log-spaced from 50 m to 60 km) and vertices around each.
const RINGS: u32 = 120;
const AROUND: u32 = 256;
const NEAR: f32 = 50.0;
const FAR: f32 = 60_000.0;
const PLANET_RADIUS: f32 = 6_360_000.0;

/// The ground's height at (east, north), m relative to the viewer's eye: a plain 20 m below it
/// that rises into hills past 300 m and ridged mountains past 5 km, dropping away with the
/// planet's curvature.
fn height(x: f32, z: f32) -> f32 {
    let r = x.hypot(z);
    let s = |a: f32, b: f32, t: f32| {
        let u = ((t - a) / (b - a)).clamp(0.0, 1.0);
        u * u * (3.0 - 2.0 * u)
    };
    // Periodic noise tiles 160 km across; the ring sits in their middle.
    let (u, v) = (x / 160_000.0 + 0.5, z / 160_000.0 + 0.5);
    let broad = fbm(u, v, 8, 8, 0.5, 11, Interpolation::Gradient);
    let detail = fbm(u, v, 64, 6, 0.5, 5, Interpolation::Gradient);
    let ridges = (1.0 - broad.abs() * 2.0).max(0.0);
    let hills = 90.0 * s(300.0, 3_000.0, r) * (0.6 + detail);
    let mountains = 1_700.0 * s(5_000.0, 20_000.0, r) * ridges.powf(1.5) * (1.0 + 0.3 * detail);
    -20.0 + hills + mountains - r * r / (2.0 * PLANET_RADIUS)
}

/// Keep in sync with `Scene` in `TERRAIN_WGSL`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SceneUniforms {
    view_proj: [[f32; 4]; 4],
    albedo: [f32; 4],
    /// x: lit by the sky (1) or by a fixed light (0); y: aerial perspective on (1); z: the
    /// sky's tone map (`ToneMap::code`).
    switches: [u32; 4],
}

const TERRAIN_WGSL: &str = "
#include \"common/shading.wgsl\"
#include \"common/lighting.wgsl\"
#include \"common/aerial.wgsl\"

struct Scene {
    view_proj: mat4x4f,
    albedo: vec4f,
    switches: vec4u,
}
@group(0) @binding(0) var<uniform> scene: Scene;
@group(0) @binding(1) var<uniform> lighting: SkyLighting;
@group(1) @binding(0) var<uniform> aerial: AerialParams;
@group(1) @binding(1) var aerial_inscatter: texture_2d<f32>;
@group(1) @binding(2) var aerial_transmittance: texture_2d<f32>;
@group(1) @binding(3) var aerial_sampler: sampler;

struct Out {
    @builtin(position) clip: vec4f,
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
}

@vertex
fn vs(@location(0) position: vec3f, @location(1) normal: vec3f) -> Out {
    return Out(scene.view_proj * vec4f(position, 1.0), position, normal);
}

@fragment
fn fs(in: Out) -> @location(0) vec4f {
    let n = normalize(in.normal);
    // Rock above 900 m, grass below, by the slope too.
    let rock = smoothstep(600.0, 1200.0, in.position.y) * 0.7 + (1.0 - n.y) * 0.6;
    let albedo = mix(scene.albedo.rgb, vec3f(0.22, 0.21, 0.2), clamp(rock, 0.0, 1.0));
    var color: vec3f;
    if (scene.switches.x == 1u) {
        // The sky's light, exposed as the dome's pixels are: the sun and the moon along their
        // directions, the sky (clouds in) from its harmonics.
        let direct = lighting.sun.rgb * max(dot(n, lighting.sun_direction.xyz), 0.0)
            + lighting.moon.rgb * max(dot(n, lighting.moon_direction.xyz), 0.0);
        color = albedo / PI * (direct + sky_irradiance(lighting, n));
    } else {
        // A guess: white light from the sun's direction and a grey ambient.
        color = albedo * (0.8 * max(dot(n, aerial.sun.xyz), 0.0) + 0.25);
    }
    let view = normalize(in.position);
    if (scene.switches.y == 1u) {
        color = apply_aerial_perspective(aerial, aerial_inscatter, aerial_transmittance, aerial_sampler, color, view, length(in.position));
    }
    // The dome's display transform, less its dither.
    return vec4f(linear_to_srgb(tone_map(color, scene.switches.z)), 1.0);
}
";

/// The mesh, its pipeline and its uniforms.
pub struct Terrain {
    pipeline: wgpu::RenderPipeline,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    uniforms: wgpu::Buffer,
    group: wgpu::BindGroup,
}

/// What lights the terrain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TerrainLight {
    /// The sky's sun, moon and ambient (off: a fixed white light).
    pub sky: bool,
    /// The aerial perspective.
    pub aerial: bool,
}

impl Terrain {
    /// The terrain for a pass of `format` with [`DEPTH`], lit from `sky`'s buffers.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        sky: &SkyRenderer,
    ) -> anyhow::Result<Self> {
        let source = skydome::assemble_source("terrain", TERRAIN_WGSL, &[])?;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("terrain"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let (vertices, indices) = mesh();
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("terrain"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("terrain"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("terrain"),
            size: std::mem::size_of::<SceneUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let uniform = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("terrain"),
            entries: &[uniform(0), uniform(1)],
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("terrain"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: sky.lighting_buffer().as_entire_binding(),
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("terrain"),
            bind_group_layouts: &[Some(&layout), Some(sky.aerial_bind_group_layout())],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("terrain"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 24,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                })],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self {
            pipeline,
            vertices: vertex_buffer,
            indices: index_buffer,
            index_count: indices.len() as u32,
            uniforms,
            group,
        })
    }

    /// Draws the terrain seen by `camera` into `pass` (after the sky's `prepare` of this frame,
    /// which wrote the light and the aerial perspective it reads).
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        pass: &mut wgpu::RenderPass<'_>,
        sky: &SkyRenderer,
        camera: &Camera,
        light: TerrainLight,
    ) {
        let f = camera.forward();
        let up = if f.y.abs() > 0.999 { Vec3::Z } else { Vec3::Y };
        // The sky's camera convention (left-handed east-up-north), with a near and far plane
        // for the ground's depth.
        let view = Mat4::look_to_lh(Vec3::ZERO, f, up);
        let projection =
            Mat4::perspective_lh(camera.fov_y.to_radians(), camera.aspect(), 1.0, 2.0 * FAR);
        let u = SceneUniforms {
            view_proj: (projection * view).to_cols_array_2d(),
            albedo: [0.11, 0.13, 0.07, 0.0],
            switches: [
                u32::from(light.sky),
                u32::from(light.aerial),
                sky.params().render.tone_map.code(),
                0,
            ],
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.set_bind_group(1, sky.aerial_bind_group(), &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }
}

/// The polar mesh: positions and normals (finite differences of [`height`]), triangle list.
fn mesh() -> (Vec<[f32; 6]>, Vec<u32>) {
    let mut vertices = Vec::with_capacity(((RINGS + 1) * AROUND) as usize);
    let point = |x: f32, z: f32| Vec3::new(x, height(x, z), z);
    // The centre disc under the viewer, then the rings.
    for i in 0..=RINGS {
        let r = if i == 0 {
            0.0
        } else {
            NEAR * (FAR / NEAR).powf((i - 1) as f32 / (RINGS - 1) as f32)
        };
        for j in 0..AROUND {
            let a = j as f32 / AROUND as f32 * std::f32::consts::TAU;
            let (x, z) = (r * a.sin(), r * a.cos());
            // The normal from the slope over a step that grows with the ring's spacing.
            let e = (r * 0.02).max(5.0);
            let dx = point(x + e, z) - point(x - e, z);
            let dz = point(x, z + e) - point(x, z - e);
            let n = dz.cross(dx).normalize();
            let p = point(x, z);
            vertices.push([p.x, p.y, p.z, n.x, n.y, n.z]);
        }
    }
    let mut indices = Vec::with_capacity((RINGS * AROUND * 6) as usize);
    for i in 0..RINGS {
        for j in 0..AROUND {
            let a = i * AROUND + j;
            let b = i * AROUND + (j + 1) % AROUND;
            let (c, d) = (a + AROUND, b + AROUND);
            indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    (vertices, indices)
}
