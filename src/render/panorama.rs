//! The panorama (`shaders/frame/panorama.wgsl`): the air around the viewer on a
//! latitude-longitude map, baked in the frame's encoder when the scene changes, fetched by the
//! dome instead of evaluating the air per pixel. Here: the pass, and the CPU mirror of the
//! map's texel directions and lookup (`panorama_direction`, `panorama_uv` in
//! `shaders/common/shading.wgsl`).

use crate::gpu::bindings::{render_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;

use super::uniforms::{FrameUniforms, ShaderFeatures};
use super::variants::{cleared, fullscreen_pipeline, Variants};

/// The panorama's textures' format.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// The pseudo-elevation `y/(|y| + √(1 − y²))` of a direction with up component `y`: monotonic,
/// −1 at the nadir, 1 at the zenith, the elevation's tangent-like measure without a call.
#[must_use]
pub fn pseudo_elevation(y: f64) -> f64 {
    y / (y.abs() + (1.0 - y * y).max(0.0).sqrt())
}

/// The unit direction (east, up, north) of texel `(x, y)` of the radiance rows of a panorama
/// `width` texels around (and as many rows), for a viewer whose horizon is at `mu_horizon`.
#[must_use]
pub fn direction(mu_horizon: f64, (x, y): (u32, u32), width: u32) -> [f64; 3] {
    let n = f64::from(width / 2);
    let qh = pseudo_elevation(mu_horizon);
    let k = f64::from(y);
    let sky = k < n;
    // The last row of each half on its pole (shaders/common/panorama.wgsl).
    let t = (if sky { k } else { k - n } + 0.5) / (n - 0.5);
    let q = if sky {
        qh + (1.0 - qh) * t * t
    } else {
        qh - (qh + 1.0) * t * t
    };
    let r = q / (1.0 - q.abs()).max(1e-12);
    let up = r / (1.0 + r * r).sqrt();
    let a = (f64::from(x) + 0.5) / f64::from(width) * 4.0;
    let (east, north) = match a {
        a if a < 1.0 => (a, 1.0 - a),
        a if a < 2.0 => (2.0 - a, 1.0 - a),
        a if a < 3.0 => (2.0 - a, a - 3.0),
        a => (a - 4.0, a - 3.0),
    };
    let h = (1.0 - up * up).max(0.0).sqrt() / east.hypot(north);
    [east * h, up, north * h]
}

/// Where `view` is looked up: the fractional texel coordinates (texel centres at integers) of
/// the radiance rows, the row clamped to the centres of its half (sky or ground).
#[must_use]
pub fn texel_coord(mu_horizon: f64, view: [f64; 3], width: u32) -> [f64; 2] {
    let n = f64::from(width / 2);
    let q = pseudo_elevation(view[1].clamp(-1.0, 1.0));
    let qh = pseudo_elevation(mu_horizon);
    let sky = view[1] >= mu_horizon;
    let (d, span) = if sky {
        (q - qh, 1.0 - qh)
    } else {
        (qh - q, qh + 1.0)
    };
    let t = (d.max(0.0) / span).sqrt();
    let row = (t * (n - 0.5) - 0.5).clamp(0.0, n - 1.0) + if sky { 0.0 } else { n };
    let s = (view[0].abs() + view[2].abs()).max(1e-300);
    let (east, north) = (view[0] / s, view[2] / s);
    let a = match (east >= 0.0, north >= 0.0) {
        (true, true) => east,
        (_, false) => 2.0 - east,
        (false, true) => 4.0 + east,
    };
    [a / 4.0 * f64::from(width) - 0.5, row]
}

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
            std::mem::size_of::<FrameUniforms>(),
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
        scene: &FrameUniforms,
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
