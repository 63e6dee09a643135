//! `shaders/clouds/bake.wgsl`: the noise layers into one RGBA texture, re-run only when the
//! noise settings change.
//!
//! CPU mirror: [`bake_reference`](crate::clouds::bake_reference).

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};

use crate::clouds::{CloudImage, CloudNoise};
use crate::gpu::bindings::{storage_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::blocking::read_texture_rgba;
use crate::gpu::timing::{GpuTiming, PassTimer};
use crate::gpu::GpuContext;
use crate::Error;

/// The bindings of `shaders/clouds/bake.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "clouds/bake.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("out_layers", Kind::StorageTexture),
    ],
};

/// Keep in sync with `CloudBakeParams` in `shaders/clouds/bake.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CloudBakeParams {
    /// Lattice cells at the first octave, per layer.
    pub base_cells: [u32; 4],
    /// Octaves baked (after the cap), per layer.
    pub octaves: [u32; 4],
    /// Lattice seeds, per layer.
    pub seeds: [u32; 4],
    /// Texture side.
    pub size: u32,
    /// Layers.
    pub layers: u32,
    /// `Interpolation::code`.
    pub interpolation: u32,
    /// Amplitude factor per octave.
    pub persistence: f32,
}
const _: () = assert!(size_of::<CloudBakeParams>() == 64);
const _: () = assert!(offset_of!(CloudBakeParams, size) == 48);
const _: () = assert!(offset_of!(CloudBakeParams, persistence) == 60);

impl CloudBakeParams {
    /// The uniforms for a noise bake.
    #[must_use]
    pub fn new(noise: &CloudNoise) -> Self {
        let layers = noise.layers();
        let per_layer = |f: &dyn Fn(usize) -> u32| {
            std::array::from_fn(|k| if k < layers.len() { f(k) } else { 0 })
        };
        Self {
            base_cells: per_layer(&|k| layers[k].base_cells),
            octaves: per_layer(&|k| layers[k].octaves),
            seeds: per_layer(&|k| layers[k].seed),
            size: noise.size,
            layers: layers.len() as u32,
            interpolation: noise.interpolation.code(),
            persistence: noise.persistence,
        }
    }
}

/// Owns the cloud texture and bakes it.
pub struct CloudBaker {
    pub(super) ctx: GpuContext,
    pub(super) noise: CloudNoise,
    pub(super) texture: wgpu::Texture,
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
            std::mem::size_of::<CloudBakeParams>(),
        );
        let layout = BINDINGS.layout(&ctx.device, format);
        let defines = [("CLOUD_FORMAT", noise.format.wgsl_name())];
        let pipeline = ctx.compute_pipeline(BINDINGS.shader, &defines, &layout)?;
        let view = texture.create_view(&Default::default());
        let group = BINDINGS.group(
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
        let timing = PassTimer::new(&ctx).run(&ctx, "baking the clouds", |encoder, timer| {
            self.encode(encoder, Some(timer));
        })?;
        self.baked = true;
        self.generation += 1;
        self.last_bake = Some(timing);
        Ok(timing)
    }

    /// The bake pass into `encoder`, its uniforms written for the next submit.
    fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: Option<&PassTimer>) {
        let u = CloudBakeParams::new(&self.noise);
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
}
