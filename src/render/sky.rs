//! [`SkyRenderer`]: the sky as a drop-in for any wgpu renderer. It owns the LUTs and the cloud
//! texture, re-bakes each only when what it depends on changes, and draws the dome into the
//! caller's render pass.

use wgpu::util::DeviceExt;

use crate::atmosphere::Atmosphere;
use crate::error::GpuError;
use crate::gpu::bindings::{
    bind_group, filterable_texture_entry, sampler_entry, storage_texture, storage_texture_entry,
    texture_entry, uniform_buffer, uniform_entry,
};
use crate::gpu::uniforms::CloudShadeUniforms;
use crate::gpu::{CloudBaker, GpuContext, LutBaker};
use crate::lut::{LutKind, LutSettings};
use crate::model::SkyModel;
use crate::quality::{BenchTable, Choice, Quality};
use crate::scene::SkyParams;
use std::sync::OnceLock;

use super::dome::DomeMesh;
use std::collections::HashMap;

use super::uniforms::{
    FrameUniforms, Output, SceneLight, ShaderFeatures, SliceUniforms, FRAME_UNIFORMS_SIZE,
};
use super::Camera;

/// The pass the sky is drawn into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyTarget {
    /// Colour format: `*Srgb` gets a tone-mapped, dithered sky; `Rgba16Float` radiance.
    pub format: wgpu::TextureFormat,
    /// Depth format of the pass, if it has one (the sky is drawn at the far plane, no writes).
    pub depth_format: Option<wgpu::TextureFormat>,
    /// MSAA sample count of the pass.
    pub sample_count: u32,
}

impl SkyTarget {
    /// A plain colour target.
    #[must_use]
    pub fn color(format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            depth_format: None,
            sample_count: 1,
        }
    }
}

/// What an [`SkyRenderer::update`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UpdateReport {
    /// The scattering LUTs were re-baked.
    pub luts_baked: bool,
    /// The cloud texture was re-baked.
    pub clouds_baked: bool,
    /// GPU time of what was baked, ms.
    pub bake_ms: f64,
}

/// Size of the sky slice (`shaders/bake_sky_slice.wgsl`): a view-axis row per scattered part
/// (three) per azimuth slice per light (two), then the transmittances and the extinction.
fn slice_size(luts: &LutBaker) -> (u32, u32) {
    let s = luts.settings();
    (s.view_size, 6 * s.azimuths() + 2)
}

/// The per-frame resolution of the LUTs for the current sun and moon.
struct Slice {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
    lights: wgpu::Buffer,
}

impl Slice {
    fn new(ctx: &GpuContext, luts: &LutBaker) -> Result<Self, GpuError> {
        let format = wgpu::TextureFormat::Rgba32Float;
        let mut entries = vec![uniform_entry(0)];
        entries.extend((1..=5).map(texture_entry));
        entries.push(uniform_entry(6));
        entries.push(storage_texture_entry(7, format));
        let layout = ctx
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("sky slice"),
                entries: &entries,
            });
        let pipeline = ctx.compute_pipeline("bake_sky_slice.wgsl", &[], &layout)?;
        let lights = uniform_buffer(
            &ctx.device,
            "slice lights",
            std::mem::size_of::<SliceUniforms>(),
        );
        let texture = storage_texture(&ctx.device, "sky slice", slice_size(luts), format);
        let group = Self::group(ctx, &layout, luts, &lights, &texture);
        Ok(Self {
            layout,
            pipeline,
            texture,
            group,
            lights,
        })
    }

    fn group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        luts: &LutBaker,
        lights: &wgpu::Buffer,
        texture: &wgpu::Texture,
    ) -> wgpu::BindGroup {
        let views: Vec<wgpu::TextureView> = LutKind::ALL
            .iter()
            .map(|&k| luts.texture(k).create_view(&Default::default()))
            .collect();
        let out = texture.create_view(&Default::default());
        let mut resources = vec![luts.uniforms().as_entire_binding()];
        resources.extend(views.iter().map(wgpu::BindingResource::TextureView));
        resources.push(lights.as_entire_binding());
        resources.push(wgpu::BindingResource::TextureView(&out));
        bind_group(&ctx.device, "sky slice", layout, &resources)
    }

    /// Re-targets the slice at new LUT textures.
    fn rebind(&mut self, ctx: &GpuContext, luts: &LutBaker) {
        let size = slice_size(luts);
        if (self.texture.width(), self.texture.height()) != size {
            self.texture = storage_texture(
                &ctx.device,
                "sky slice",
                size,
                wgpu::TextureFormat::Rgba32Float,
            );
        }
        self.group = Self::group(ctx, &self.layout, luts, &self.lights, &self.texture);
    }

    /// Resolves the LUTs for `light`'s sun and moon.
    fn run(&self, ctx: &GpuContext, light: &SceneLight, view_size: u32) -> Result<(), GpuError> {
        let v4 = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0];
        let u = SliceUniforms {
            sun: v4(light.sun),
            moon: v4(light.moon.0),
        };
        ctx.queue
            .write_buffer(&self.lights, 0, bytemuck::bytes_of(&u));
        ctx.checked("resolving the sky slice", || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &self.group, &[]);
                pass.dispatch_workgroups(view_size.div_ceil(64), 1, 1);
            }
            ctx.queue.submit([encoder.finish()]);
        })
    }
}

/// Builds the dome pipeline with the terms `features` asks for compiled in.
fn dome_pipeline(
    ctx: &GpuContext,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    target: &SkyTarget,
    features: ShaderFeatures,
) -> Result<wgpu::RenderPipeline, GpuError> {
    let flag = |on: bool| if on { 1.0 } else { 0.0 };
    let constants = [
        ("HAS_MOON", flag(features.moon)),
        ("HAS_STARS", flag(features.stars)),
        ("HAS_CLOUDS", flag(features.clouds)),
        ("SKY_METHOD", f64::from(features.method.shader_code())),
        ("PHYSICAL_LUT", flag(features.method.is_physical())),
        ("MARCH_STEPS", f64::from(features.march_steps.max(1))),
    ];
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    ctx.checked("creating the sky dome pipeline", || {
        ctx.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("sky dome"),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 12,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    // Seen from inside; no culling, so any winding a host prefers works.
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: target.depth_format.map(|format| wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: target.sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: options.clone(),
                    targets: &[Some(target.format.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
    })
}

/// The sky renderer.
pub struct SkyRenderer {
    ctx: GpuContext,
    target: SkyTarget,
    luts: LutBaker,
    clouds: CloudBaker,
    layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    /// One pipeline per set of terms a scene has needed so far.
    pipelines: HashMap<ShaderFeatures, wgpu::RenderPipeline>,
    features: ShaderFeatures,
    group: wgpu::BindGroup,
    slice: Slice,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    frame_uniforms: wgpu::Buffer,
    cloud_uniforms: wgpu::Buffer,
    cloud_sampler: wgpu::Sampler,
    params: SkyParams,
    light: SceneLight,
    /// The f64 mirror of the method (for the lights and the exposure), and what it was built
    /// from.
    model: (Box<dyn SkyModel>, Atmosphere, LutSettings),
    choice: Option<Choice>,
}

/// An automatic choice and what it replaced.
struct Resolved {
    choice: Choice,
    asked: LutSettings,
    quality: Quality,
}

/// `render.quality = auto` without a usable benchmark table to choose from.
fn unusable_table(reason: String) -> GpuError {
    GpuError::Param(crate::error::ParamError::Invalid {
        field: "render.quality".into(),
        value: "auto".into(),
        reason,
    })
}

/// `params` with [`Quality::Auto`] resolved to the benchmark table's choice for this scene.
fn resolve_quality(params: &SkyParams) -> Result<(SkyParams, Option<Resolved>), GpuError> {
    let Quality::Auto { max_error } = params.render.quality else {
        return Ok((params.clone(), None));
    };
    static TABLE: OnceLock<Result<BenchTable, String>> = OnceLock::new();
    let table = TABLE
        .get_or_init(|| BenchTable::shipped().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| unusable_table(e.clone()))?;
    let sun_elevation = 90.0 - params.sun.zenith;
    let turbidity = params.atmosphere.turbidity_effective();
    let choice = table
        .choose(max_error, sun_elevation, turbidity)
        .ok_or_else(|| {
            unusable_table("the benchmark table luts/bench/bench.json has no rows".into())
        })?;
    let mut resolved = params.clone();
    resolved.render.lut = LutSettings {
        format: params.render.lut.format,
        ..choice.row.lut
    };
    Ok((
        resolved,
        Some(Resolved {
            choice,
            asked: params.render.lut,
            quality: params.render.quality,
        }),
    ))
}

impl SkyRenderer {
    /// Creates the renderer for `target` and bakes everything for `params`.
    pub fn new(ctx: &GpuContext, target: SkyTarget, params: &SkyParams) -> Result<Self, GpuError> {
        let device = &ctx.device;
        let luts = LutBaker::new(ctx, params.render.lut)?;
        let clouds = CloudBaker::new(ctx, params.clouds.noise)?;
        let entries = [
            uniform_entry(0),
            texture_entry(1),
            filterable_texture_entry(2),
            uniform_entry(3),
            uniform_entry(4),
            sampler_entry(5),
        ];
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("sky dome"),
            entries: &entries,
        });
        let source =
            crate::shaders::assemble("sky_dome.wgsl", &[]).map_err(|e| GpuError::Operation {
                during: "assembling sky_dome.wgsl".into(),
                message: e.to_string(),
            })?;
        let (module, pipeline_layout) = ctx.checked("compiling sky_dome.wgsl", || {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("sky_dome.wgsl"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("sky dome"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            (module, pipeline_layout)
        })?;
        let mesh = DomeMesh::new(15.0, 15.0, true).map_err(|e| GpuError::Operation {
            during: "building the dome".into(),
            message: e.to_string(),
        })?;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("dome vertices"),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("dome indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let frame_uniforms = uniform_buffer(device, "frame", FRAME_UNIFORMS_SIZE);
        let cloud_uniforms =
            uniform_buffer(device, "clouds", std::mem::size_of::<CloudShadeUniforms>());
        let slice = Slice::new(ctx, &luts)?;
        let model = crate::model::for_method(&params.atmosphere, &params.render.lut);
        let repeat = wgpu::AddressMode::Repeat;
        let cloud_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clouds"),
            address_mode_u: repeat,
            address_mode_v: repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let group = Self::make_group(
            ctx,
            &layout,
            &luts,
            &slice,
            &clouds,
            &[&cloud_uniforms, &frame_uniforms],
            &cloud_sampler,
        );
        let mut renderer = Self {
            ctx: ctx.clone(),
            target,
            luts,
            clouds,
            layout,
            module,
            pipeline_layout,
            pipelines: HashMap::new(),
            features: ShaderFeatures::ALL,
            group,
            slice,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            frame_uniforms,
            cloud_uniforms,
            cloud_sampler,
            params: params.clone(),
            light: SceneLight::new(params, model.as_ref()),
            model: (model, params.atmosphere.phase_free(), params.render.lut),
            choice: None,
        };
        renderer.update(params)?;
        Ok(renderer)
    }

    fn make_group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        luts: &LutBaker,
        slice: &Slice,
        clouds: &CloudBaker,
        [cloud_uniforms, frame_uniforms]: &[&wgpu::Buffer; 2],
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        let slice_view = slice.texture.create_view(&Default::default());
        let cloud_view = clouds.texture().create_view(&Default::default());
        let resources = vec![
            luts.uniforms().as_entire_binding(),
            wgpu::BindingResource::TextureView(&slice_view),
            wgpu::BindingResource::TextureView(&cloud_view),
            cloud_uniforms.as_entire_binding(),
            frame_uniforms.as_entire_binding(),
            wgpu::BindingResource::Sampler(sampler),
        ];
        bind_group(&ctx.device, "sky dome", layout, &resources)
    }

    /// Makes the renderer match `params`: re-bakes the LUTs only if the atmosphere (or the LUT
    /// settings) changed, the clouds only if their noise settings changed; anything else (sun,
    /// moon, cover, wind, exposure) changes uniforms and the sky slice, a one-row pass that
    /// resolves the LUTs' sun axis for this sun and moon.
    pub fn update(&mut self, params: &SkyParams) -> Result<UpdateReport, GpuError> {
        // A window calls this every frame: the same parameters cost nothing.
        if *params == self.params && self.pipelines.contains_key(&self.features) {
            return Ok(UpdateReport::default());
        }
        let (params, choice) = resolve_quality(params)?;
        let params = &params;
        params
            .atmosphere
            .validate()
            .map_err(|e| e.within("atmosphere"))?;
        params.render.validate()?;
        params.clouds.validate(self.ctx.max_texture_dimension())?;
        let filterable = params.clouds.noise.format != crate::format::StorageFormat::Rgba32Float
            || self
                .ctx
                .device
                .features()
                .contains(wgpu::Features::FLOAT32_FILTERABLE);
        if !filterable {
            return Err(GpuError::Unsupported {
                adapter: self.ctx.describe(),
                missing: "filtering of rgba32float textures, which clouds.noise.format = \"rgba32float\" \
                          needs in the renderer: use \"rgba16float\""
                    .into(),
            });
        }
        let mut report = UpdateReport::default();
        if *self.luts.settings() != params.render.lut {
            self.luts = LutBaker::new(&self.ctx, params.render.lut)?;
        }
        report.luts_baked = self.luts.update(&params.atmosphere)?;
        if report.luts_baked {
            report.bake_ms += self.luts.last_bake().map_or(0.0, |t| t.ms);
        }
        report.clouds_baked = self.clouds.update(&params.clouds.noise)?;
        if report.clouds_baked {
            report.bake_ms += self.clouds.last_bake().map_or(0.0, |t| t.ms);
        }
        if report.luts_baked {
            self.slice.rebind(&self.ctx, &self.luts);
        }
        if report.luts_baked || report.clouds_baked {
            self.group = Self::make_group(
                &self.ctx,
                &self.layout,
                &self.luts,
                &self.slice,
                &self.clouds,
                &[&self.cloud_uniforms, &self.frame_uniforms],
                &self.cloud_sampler,
            );
        }
        let (atm, lut) = (&params.atmosphere, &params.render.lut);
        // The CPU mirror meters the exposure: rebuilt (tables and all) only when what its tables
        // depend on changes; a new phase function is just set.
        let key = atm.phase_free();
        if (&self.model.1, &self.model.2) != (&key, lut) {
            self.model = (crate::model::for_method(atm, lut), key, *lut);
        }
        self.model.0.set_phase(atm.mie_g, atm.phase);
        self.light = SceneLight::new(params, self.model.0.as_ref());
        self.features = ShaderFeatures::for_scene(params, &self.light);
        if !self.pipelines.contains_key(&self.features) {
            let pipeline = dome_pipeline(
                &self.ctx,
                &self.module,
                &self.pipeline_layout,
                &self.target,
                self.features,
            )?;
            self.pipelines.insert(self.features, pipeline);
        }
        // The sun and the moon may have moved: a 1-row pass, not a re-bake.
        self.slice
            .run(&self.ctx, &self.light, self.luts.settings().view_size)?;
        self.params = params.clone();
        if let Some(c) = &choice {
            // What the caller asked for, so the next identical call returns at once.
            self.params.render.lut = c.asked;
            self.params.render.quality = c.quality;
        }
        self.choice = choice.map(|c| c.choice);
        Ok(report)
    }

    /// What [`Quality::Auto`] chose for the last update, and why (`None` for a fixed quality).
    #[must_use]
    pub fn quality_choice(&self) -> Option<&Choice> {
        self.choice.as_ref()
    }

    /// Writes this frame's uniforms and draws the dome into `pass`. `time` (s) scrolls the
    /// clouds and picks the dither pattern.
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>, camera: &Camera, time: f64) {
        let output = Output::for_format(self.target.format);
        let frame = (time * 60.0).rem_euclid(f64::from(u32::MAX)) as u32;
        let f = FrameUniforms::new(&self.params, &self.light, camera, output, frame);
        let q = &self.ctx.queue;
        q.write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&f));
        let c = CloudShadeUniforms::new(&self.params.clouds, time);
        q.write_buffer(&self.cloud_uniforms, 0, bytemuck::bytes_of(&c));
        // update() made the pipeline for the current features.
        let Some(pipeline) = self.pipelines.get(&self.features) else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }

    /// The parameters last given to [`Self::update`].
    #[must_use]
    pub fn params(&self) -> &SkyParams {
        &self.params
    }

    /// The lights and exposure derived from them.
    #[must_use]
    pub fn light(&self) -> &SceneLight {
        &self.light
    }

    /// The LUT baker (textures, generation).
    #[must_use]
    pub fn luts(&self) -> &LutBaker {
        &self.luts
    }

    /// The cloud baker (texture, generation).
    #[must_use]
    pub fn clouds(&self) -> &CloudBaker {
        &self.clouds
    }

    /// How many dome pipelines it has compiled (one per combination of shader features met,
    /// kept for the renderer's life: at most 2·2·2 per method and step count).
    #[must_use]
    pub fn pipelines_compiled(&self) -> usize {
        self.pipelines.len()
    }

    /// The target it draws into.
    #[must_use]
    pub fn target(&self) -> SkyTarget {
        self.target
    }
}
