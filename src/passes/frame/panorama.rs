//! `shaders/frame/panorama.wgsl`: the air around the viewer on a latitude-longitude map, baked
//! in the frame's encoder when the scene changes, fetched by the dome instead of evaluating the
//! air per pixel.
//!
//! CPU mirror: [`air`](crate::frame::shading::air) at each
//! [`panorama_direction`](crate::frame::panorama::panorama_direction).

use crate::gpu::bindings::{render_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;

use crate::frame::uniforms::{FrameParams, ShaderFeatures};

use super::super::variants::{cleared, fullscreen_pipeline, Variants};

/// The panorama's textures' format.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// The bindings of `shaders/frame/panorama.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/panorama.wgsl",
    group: 0,
    entries: &[
        ("atmosphere", Kind::Uniform),
        ("sky_slice", Kind::Texture),
        ("frame", Kind::Uniform),
        ("light", Kind::Uniform),
    ],
};

/// The bake pass and its two textures, `width` × `width` (2 × 2 while the panorama is off, so
/// the dome always has them to bind): the radiance times the exposure with the clouds' phase,
/// and ln fEx.
pub(crate) struct Panorama {
    layout: wgpu::BindGroupLayout,
    variants: Variants<wgpu::RenderPipeline>,
    pub(crate) radiance: wgpu::Texture,
    pub(crate) extinction: wgpu::Texture,
    scene: wgpu::Buffer,
    group: Option<wgpu::BindGroup>,
}

impl Panorama {
    pub(crate) fn new(ctx: &GpuContext, width: u32) -> Result<Self, Error> {
        let layout = BINDINGS.layout(&ctx.device, FORMAT);
        let variants = Variants::new(ctx, BINDINGS.shader, &layout, Vec::new())?;
        let scene = uniform_buffer(
            &ctx.device,
            "panorama scene",
            std::mem::size_of::<FrameParams>(),
        );
        Ok(Self {
            layout,
            variants,
            radiance: Self::make_texture(ctx, "panorama radiance", width),
            extinction: Self::make_texture(ctx, "panorama extinction", width),
            scene,
            group: None,
        })
    }

    fn make_texture(ctx: &GpuContext, label: &str, width: u32) -> wgpu::Texture {
        let w = width.max(2);
        render_texture(&ctx.device, label, (w, w), FORMAT)
    }

    /// Whether the textures are the size `width` asks for; if not, new ones (to be re-grouped).
    pub(crate) fn resize(&mut self, ctx: &GpuContext, width: u32) -> bool {
        if self.radiance.width() == width.max(2) {
            return false;
        }
        self.radiance = Self::make_texture(ctx, "panorama radiance", width);
        self.extinction = Self::make_texture(ctx, "panorama extinction", width);
        true
    }

    /// Binds the air's sources: the LUTs' uniforms, the slice and the meter's lights.
    pub(crate) fn rebind(
        &mut self,
        ctx: &GpuContext,
        atmosphere: &wgpu::Buffer,
        slice: &wgpu::Texture,
        light: &wgpu::Buffer,
    ) {
        let slice_view = slice.create_view(&Default::default());
        let resources = [
            ("atmosphere", atmosphere.as_entire_binding()),
            ("sky_slice", wgpu::BindingResource::TextureView(&slice_view)),
            ("frame", self.scene.as_entire_binding()),
            ("light", light.as_entire_binding()),
        ];
        self.group = Some(BINDINGS.group(&ctx.device, &self.layout, &resources));
    }

    pub(crate) fn prepare(
        &mut self,
        ctx: &GpuContext,
        features: ShaderFeatures,
    ) -> Result<(), Error> {
        let targets = [Some(FORMAT.into()), Some(FORMAT.into())];
        let build = |module: &wgpu::ShaderModule,
                     layout: &wgpu::PipelineLayout,
                     options: wgpu::PipelineCompilationOptions<'_>| {
            fullscreen_pipeline(ctx, "panorama", (module, layout), options, &targets)
        };
        self.variants.prepare(ctx, features, &build)
    }

    /// Records the bake for the scene in `scene` (its sun, moon, ground and panorama size).
    pub(crate) fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        scene: &FrameParams,
        features: ShaderFeatures,
    ) {
        let (Some(pipeline), Some(group)) = (self.variants.get(features), &self.group) else {
            return;
        };
        if !features.panorama {
            return;
        }
        ctx.queue
            .write_buffer(&self.scene, 0, bytemuck::bytes_of(scene));
        let views = [&self.radiance, &self.extinction].map(|t| t.create_view(&Default::default()));
        let attachments = views.each_ref().map(cleared);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("panorama"),
            color_attachments: &attachments,
            ..Default::default()
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}
