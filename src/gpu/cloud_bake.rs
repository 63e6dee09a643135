//! The cloud bake (`shaders/clouds/bake.wgsl`): the noise layers into one RGBA texture, re-run
//! only when the noise settings change; and the flat preview of the shaped mix
//! (`shaders/clouds/shade.wgsl`).

use crate::clouds::{CloudImage, CloudNoise, Clouds};
use crate::Error;

use super::bindings::{storage_texture, uniform_buffer, Bindings, Kind};
use super::readback::read_texture_rgba;
use super::timing::{GpuTiming, PassTimer};
use super::uniforms::{CloudBakeUniforms, CloudShadeUniforms};
use super::GpuContext;

/// The bindings of `shaders/clouds/bake.wgsl`.
pub(crate) const BAKE_BINDINGS: Bindings = Bindings {
    shader: "clouds/bake.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("out_layers", Kind::StorageTexture),
    ],
};

/// The bindings of `shaders/clouds/shade.wgsl`.
pub(crate) const SHADE_BINDINGS: Bindings = Bindings {
    shader: "clouds/shade.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("layers", Kind::Texture),
        ("out_clouds", Kind::StorageTexture),
    ],
};

/// Owns the cloud texture and bakes it.
pub struct CloudBaker {
    ctx: GpuContext,
    noise: CloudNoise,
    texture: wgpu::Texture,
    uniforms: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    baked: bool,
    generation: u64,
    last_bake: Option<GpuTiming>,
}

impl CloudBaker {
    /// Allocates the texture and pipeline for `noise`; bakes nothing yet.
    pub fn new(ctx: &GpuContext, noise: CloudNoise) -> Result<Self, Error> {
        noise.validate(ctx.max_texture_dimension())?;
        let format = noise.format.texture_format();
        let texture = storage_texture(
            &ctx.device,
            "cloud layers",
            (noise.size, noise.size),
            format,
        );
        let uniforms = uniform_buffer(
            &ctx.device,
            "cloud bake",
            std::mem::size_of::<CloudBakeUniforms>(),
        );
        let layout = BAKE_BINDINGS.layout(&ctx.device, format);
        let defines = [("CLOUD_FORMAT", noise.format.wgsl_name())];
        let pipeline = ctx.compute_pipeline(BAKE_BINDINGS.shader, &defines, &layout)?;
        let view = texture.create_view(&Default::default());
        let group = BAKE_BINDINGS.group(
            &ctx.device,
            &layout,
            &[
                ("params", uniforms.as_entire_binding()),
                ("out_layers", wgpu::BindingResource::TextureView(&view)),
            ],
        );
        Ok(Self {
            ctx: ctx.clone(),
            noise,
            texture,
            uniforms,
            pipeline,
            group,
            baked: false,
            generation: 0,
            last_bake: None,
        })
    }

    /// Records into `encoder` the bake that makes the texture match `noise`, if it changed (a
    /// new size or format also reallocates: the caller re-binds the new [`Self::texture`]).
    /// Returns whether it recorded a bake. Never submits or waits.
    pub fn record(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        noise: &CloudNoise,
    ) -> Result<bool, Error> {
        if self.baked && *noise == self.noise {
            return Ok(false);
        }
        noise.validate(self.ctx.max_texture_dimension())?;
        self.ctx.alive("baking the clouds")?;
        if (noise.size, noise.format) != (self.noise.size, self.noise.format) {
            let generation = self.generation;
            *self = Self::new(&self.ctx, *noise)?;
            self.generation = generation;
        }
        self.noise = *noise;
        self.encode(encoder, None);
        self.baked = true;
        self.generation += 1;
        Ok(true)
    }

    /// Makes the next [`Self::record`] bake, whatever it is given (the texture may not hold
    /// the last bake: the frame that carried it was rejected).
    pub fn invalidate(&mut self) {
        self.baked = false;
    }

    /// [`Self::record`] in an encoder of its own, submitted (not waited for): for tools and tests.
    pub fn update(&mut self, noise: &CloudNoise) -> Result<bool, Error> {
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let ctx = self.ctx.clone();
        let baked = ctx.checked("baking the clouds", || self.record(&mut encoder, noise))??;
        ctx.queue.submit([encoder.finish()]);
        Ok(baked)
    }

    /// Bakes unconditionally, submits and waits: a blocking, timed bake for tools;
    /// [`Self::record`] is the frame path's call.
    pub fn bake(&mut self) -> Result<GpuTiming, Error> {
        self.noise.validate(self.ctx.max_texture_dimension())?;
        let ctx = self.ctx.clone();
        let mut timer = PassTimer::new(&ctx);
        ctx.checked("baking the clouds", || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            self.encode(&mut encoder, Some(&timer));
            timer.resolve(&mut encoder);
            ctx.queue.submit([encoder.finish()]);
        })?;
        let timing = timer.finish(&ctx)?;
        self.baked = true;
        self.generation += 1;
        self.last_bake = Some(timing);
        Ok(timing)
    }

    /// The bake pass into `encoder`, its uniforms written for the next submit.
    fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: Option<&PassTimer>) {
        let u = CloudBakeUniforms::new(&self.noise);
        self.ctx
            .queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cloud bake"),
            timestamp_writes: timer.and_then(|t| t.writes(true, true)),
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        let groups = self.noise.size.div_ceil(8);
        pass.dispatch_workgroups(groups, groups, 1);
    }

    /// How many times the texture has been baked.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Duration of the last bake.
    #[must_use]
    pub fn last_bake(&self) -> Option<GpuTiming> {
        self.last_bake
    }

    /// The settings of the current texture.
    #[must_use]
    pub fn noise(&self) -> &CloudNoise {
        &self.noise
    }

    /// The texture: layer `k` in channel `k`.
    #[must_use]
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    /// Copies the layers to host memory.
    pub fn read_back(&self) -> Result<CloudImage, Error> {
        Ok(CloudImage {
            size: self.noise.size,
            texels: read_texture_rgba(&self.ctx, &self.texture, self.noise.format)?,
        })
    }

    /// The clouds as the renderer draws them, flat over the texture at `time` (s): per texel
    /// `[mixed noise, coverage, opacity, 1]`. `clouds.noise` must be the baked settings.
    pub fn shade(&self, clouds: &Clouds, time: f64) -> Result<CloudImage, Error> {
        let ctx = &self.ctx;
        let format = self.noise.format.texture_format();
        let size = self.noise.size;
        let out = storage_texture(&ctx.device, "cloud shade", (size, size), format);
        ctx.checked("shading the clouds", || {
            let uniforms = uniform_buffer(
                &ctx.device,
                "cloud shade",
                std::mem::size_of::<CloudShadeUniforms>(),
            );
            let u = CloudShadeUniforms::new(clouds, time);
            ctx.queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&u));
            let layout = SHADE_BINDINGS.layout(&ctx.device, format);
            let defines = [("CLOUD_FORMAT", self.noise.format.wgsl_name())];
            let pipeline = ctx.compute_pipeline(SHADE_BINDINGS.shader, &defines, &layout)?;
            let (input, output) = (
                self.texture.create_view(&Default::default()),
                out.create_view(&Default::default()),
            );
            let group = SHADE_BINDINGS.group(
                &ctx.device,
                &layout,
                &[
                    ("params", uniforms.as_entire_binding()),
                    ("layers", wgpu::BindingResource::TextureView(&input)),
                    ("out_clouds", wgpu::BindingResource::TextureView(&output)),
                ],
            );
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups(size.div_ceil(8), size.div_ceil(8), 1);
            }
            ctx.queue.submit([encoder.finish()]);
            Ok::<(), Error>(())
        })??;
        Ok(CloudImage {
            size,
            texels: read_texture_rgba(ctx, &out, self.noise.format)?,
        })
    }
}
