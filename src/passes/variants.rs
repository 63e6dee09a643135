//! Pipelines compiled per set of shader terms: each scene compiles in only the terms it shows
//! (software rasterisers run both sides of every branch), one pipeline per combination, kept.

use std::collections::HashMap;

use crate::gpu::GpuContext;
use crate::Error;

use crate::colour::ToneMap;
use crate::frame::uniforms::ShaderFeatures;

/// The pipeline-overridable constants of the terms `features` asks for (`HAS_*`,
/// `SKY_METHOD`, … in `shaders/common/shading.wgsl`), shared by the dome and its compute passes.
pub(crate) fn feature_constants(features: ShaderFeatures) -> Vec<(&'static str, f64)> {
    let flag = |on: bool| if on { 1.0 } else { 0.0 };
    vec![
        ("HAS_SUN", flag(features.sun)),
        ("HAS_MOON", flag(features.moon)),
        ("HAS_DISKS", flag(features.disks)),
        ("HAS_CLOUDS", flag(features.clouds)),
        ("HAS_AIR", flag(features.air)),
        ("HAS_DISPLAY", flag(features.display)),
        ("PANORAMA", flag(features.panorama)),
        ("PREMIXED_CLOUDS", flag(features.premixed_clouds)),
        ("VERTEX_AIR", flag(features.vertex_air)),
        ("SKY_METHOD", f64::from(features.method.shader_code())),
        ("PHYSICAL_LUT", flag(features.method.is_physical())),
        ("MARCH_STEPS", f64::from(features.march_steps.max(1))),
        ("TONE_MAP", f64::from(features.tone_map.code())),
    ]
}

/// A shader module assembled from `shaders/` (with `defines`) and a pipeline layout of its bind
/// groups.
pub(crate) fn shader_module(
    ctx: &GpuContext,
    shader: &str,
    defines: &[(&str, &str)],
    layouts: &[&wgpu::BindGroupLayout],
) -> Result<(wgpu::ShaderModule, wgpu::PipelineLayout), Error> {
    let source = crate::shaders::assemble(shader, defines).map_err(|e| Error::Operation {
        during: format!("assembling {shader}"),
        message: e.to_string(),
    })?;
    let device = &ctx.device;
    ctx.checked(&format!("compiling {shader}"), || {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(shader),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(shader),
            bind_group_layouts: &layouts.iter().map(|&l| Some(l)).collect::<Vec<_>>(),
            immediate_size: 0,
        });
        (module, pipeline_layout)
    })
}

/// A pass of the sky's (the meter, the panorama bake) with one pipeline per set of terms it
/// reads: the keys drop the per-pixel terms (stars, clouds, the display) and the measurement
/// switches, so these passes always see the scene's real air.
pub(crate) struct Variants<P> {
    shader: &'static str,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    extra: Vec<(&'static str, f64)>,
    key: fn(ShaderFeatures) -> ShaderFeatures,
    pipelines: HashMap<ShaderFeatures, P>,
}

/// What builds one pipeline of a [`Variants`]: the module, its layout, the constants.
pub(crate) type Build<'a, P> = &'a dyn Fn(
    &wgpu::ShaderModule,
    &wgpu::PipelineLayout,
    wgpu::PipelineCompilationOptions<'_>,
) -> P;

impl<P> Variants<P> {
    /// `shader` over `layout`, with `extra` constants beside the terms'.
    pub(crate) fn new(
        ctx: &GpuContext,
        shader: &'static str,
        layout: &wgpu::BindGroupLayout,
        extra: Vec<(&'static str, f64)>,
    ) -> Result<Self, Error> {
        Self::with_key(ctx, (shader, &[]), &[layout], extra, Self::air_key)
    }

    /// [`Self::new`] over several bind group layouts, with the pipelines told apart by `key` of
    /// the features (the terms the shader reads; the others are set to fixed values).
    pub(crate) fn with_key(
        ctx: &GpuContext,
        (shader, defines): (&'static str, &[(&str, &str)]),
        layouts: &[&wgpu::BindGroupLayout],
        extra: Vec<(&'static str, f64)>,
        key: fn(ShaderFeatures) -> ShaderFeatures,
    ) -> Result<Self, Error> {
        let (module, layout) = shader_module(ctx, shader, defines, layouts)?;
        Ok(Self {
            shader,
            module,
            layout,
            extra,
            key,
            pipelines: HashMap::new(),
        })
    }

    /// The terms of a pass that reads the air alone (the meter, the panorama).
    fn air_key(features: ShaderFeatures) -> ShaderFeatures {
        ShaderFeatures {
            stars: false,
            disks: true,
            clouds: false,
            air: true,
            display: true,
            panorama: false,
            premixed_clouds: false,
            vertex_air: false,
            sun: true,
            tone_map: ToneMap::default(),
            ..features
        }
    }

    /// Builds the pipeline for `features` with `build` if it is new.
    pub(crate) fn prepare(
        &mut self,
        ctx: &GpuContext,
        features: ShaderFeatures,
        build: Build<'_, P>,
    ) -> Result<(), Error> {
        let key = (self.key)(features);
        if self.pipelines.contains_key(&key) {
            return Ok(());
        }
        let mut constants = feature_constants(key);
        constants.extend(self.extra.iter().copied());
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        let pipeline = ctx.checked(&format!("creating the {} pipeline", self.shader), || {
            build(&self.module, &self.layout, options)
        })?;
        self.pipelines.insert(key, pipeline);
        Ok(())
    }

    /// The pipeline for `features`, once prepared.
    pub(crate) fn get(&self, features: ShaderFeatures) -> Option<&P> {
        self.pipelines.get(&(self.key)(features))
    }
}

/// A compute pipeline of entry `main` ([`Variants::prepare`]'s `build` for compute passes).
pub(crate) fn compute_main<'a>(
    ctx: &'a GpuContext,
    label: &'static str,
) -> impl Fn(
    &wgpu::ShaderModule,
    &wgpu::PipelineLayout,
    wgpu::PipelineCompilationOptions<'_>,
) -> wgpu::ComputePipeline
       + 'a {
    move |module, layout, compilation_options| {
        ctx.device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                module,
                entry_point: Some("main"),
                compilation_options,
                cache: None,
            })
    }
}

/// A pipeline of `module`'s `vs_main` (`shaders/common/fullscreen.wgsl`: one triangle over the
/// target) and `fs_main` into `targets` ([`Variants::prepare`]'s `build` for texel-by-texel
/// render passes, which a software GPU writes far faster than storage textures).
pub(crate) fn fullscreen_pipeline(
    ctx: &GpuContext,
    label: &str,
    (module, layout): (&wgpu::ShaderModule, &wgpu::PipelineLayout),
    options: wgpu::PipelineCompilationOptions<'_>,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("vs_main"),
                compilation_options: options.clone(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some("fs_main"),
                compilation_options: options,
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
}

/// A colour attachment that `view` is cleared and written through.
pub(crate) fn cleared(view: &wgpu::TextureView) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            store: wgpu::StoreOp::Store,
        },
    })
}
