//! `shaders/clouds/shade.wgsl`: the clouds as the renderer draws them, flat over the cloud
//! texture: a preview and the check of the dome's cloud shading.
//!
//! CPU mirror: [`shade_reference`](crate::clouds::shade_reference).

use crate::clouds::{CloudImage, CloudParams, Clouds};
use crate::gpu::bindings::{storage_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::blocking::read_texture_rgba;
use crate::Error;

use super::bake::CloudBaker;

/// The bindings of `shaders/clouds/shade.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "clouds/shade.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("layers", Kind::Texture),
        ("out_clouds", Kind::StorageTexture),
    ],
};

impl CloudBaker {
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
                std::mem::size_of::<CloudParams>(),
            );
            let u = CloudParams::new(clouds, time);
            ctx.queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&u));
            let layout = BINDINGS.layout(&ctx.device, format);
            let defines = [("CLOUD_FORMAT", self.noise.format.wgsl_name())];
            let pipeline = ctx.compute_pipeline(BINDINGS.shader, &defines, &layout)?;
            let (input, output) = (
                self.texture.create_view(&Default::default()),
                out.create_view(&Default::default()),
            );
            let group = BINDINGS.group(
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
