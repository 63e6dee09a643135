//! `shaders/frame/meter.wgsl`: the sky's ambient light, the sunlight and moonlight at the
//! viewer and the auto exposure, measured on the GPU from the slice the dome draws, copied into
//! the dome's `light` uniform ([`SkyLight`]).
//!
//! CPU mirror: [`SceneLight::new`](crate::frame::uniforms::SceneLight::new).

use std::mem::size_of;

use bytemuck::{Pod, Zeroable};

use crate::frame::display::columns;
use crate::frame::exposure::{FIXED_EXPOSURE, KEY, METER_PROBES, NIGHT_FLOOR};
use crate::frame::uniforms::{night_glow_uniform, SceneLight, ShaderFeatures, SkyLight};
use crate::gpu::bindings::{uniform_buffer, written_uniform, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::model::geometry::direction;
use crate::scene::SkyParams;
use crate::Error;

use super::super::luts::LutBaker;
use super::super::variants::Variants;
use super::sky_slice::SkySlicePass;

/// Keep in sync with `MeterParams` in `shaders/frame/meter.wgsl`: what the meter pass needs to
/// light the scene from the sky it meters ([`SceneLight::new`] is its f64 mirror).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeterParams {
    /// Sun direction (w unused).
    pub sun: [f32; 4],
    /// Moon direction, w = its irradiance over the sun's.
    pub moon: [f32; 4],
    /// The directions auto exposure meters ([`METER_PROBES`]).
    pub probes: [[f32; 4]; 5],
    /// The colour matrix by columns, handed on in `SkyLight`.
    pub colour: [[f32; 4]; 3],
    /// `2^exposure_ev`.
    pub compensation: f32,
    /// 1 if the exposure follows the sky, 0 for the fixed one.
    pub auto_exposure: u32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad: [u32; 2],
    /// The night sky's own light (`FrameParams::night_glow`).
    pub night_glow: [f32; 4],
    /// Hosek–Wilkie's bands for the sun (`FrameParams::hosek_wilkie`).
    pub hosek_wilkie: [[f32; 4]; 12],
}
const _: () = assert!(size_of::<MeterParams>() == 384);

impl MeterParams {
    /// The meter's inputs for a scene.
    #[must_use]
    pub fn new(params: &SkyParams, light: &SceneLight) -> Self {
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        Self {
            sun: v4(light.sun, 0.0),
            moon: v4(light.moon.0, light.moon.1),
            probes: METER_PROBES
                .map(|(z, a)| v4(direction(f64::to_radians(z), f64::to_radians(a)), 0.0)),
            colour: columns(&light.colour),
            compensation: 2f32.powf(params.render.exposure_ev),
            auto_exposure: u32::from(params.render.auto_exposure),
            _pad: [0; 2],
            night_glow: night_glow_uniform(params),
            hosek_wilkie: light.hosek_wilkie,
        }
    }
}

/// The bindings of `shaders/frame/meter.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/meter.wgsl",
    group: 0,
    entries: &[
        ("atmosphere", Kind::Uniform),
        ("sky_slice", Kind::Texture),
        ("meter", Kind::Uniform),
        ("light", Kind::Storage { read_only: false }),
    ],
};

/// The meter pass (`shaders/frame/meter.wgsl`): the sky's ambient light, the sunlight and
/// moonlight at the viewer and the auto exposure, measured on the GPU from the slice the dome
/// draws, copied into the dome's `light` uniform.
pub(crate) struct Meter {
    layout: wgpu::BindGroupLayout,
    /// One pipeline per sky the meter reads (method, moon, march steps).
    pub(crate) variants: Variants<wgpu::ComputePipeline>,
    params: wgpu::Buffer,
    output: wgpu::Buffer,
    /// The dome's copy of the output (`UNIFORM`; `COPY_SRC` so a host or a test can read it).
    pub(crate) light: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl Meter {
    pub(crate) fn new(
        ctx: &GpuContext,
        luts: &LutBaker,
        slice: &SkySlicePass,
    ) -> Result<Self, Error> {
        let device = &ctx.device;
        let layout = BINDINGS.layout(device, wgpu::TextureFormat::Rgba32Float);
        let constants = vec![
            ("KEY", KEY),
            ("NIGHT_FLOOR", NIGHT_FLOOR),
            ("FIXED_EXPOSURE", FIXED_EXPOSURE),
        ];
        let variants = Variants::new(ctx, BINDINGS.shader, &layout, constants)?;
        let params = uniform_buffer(device, "meter", std::mem::size_of::<MeterParams>());
        let size = std::mem::size_of::<SkyLight>() as u64;
        let [output, light] = written_uniform(device, "sky light", size);
        let group = Self::group(ctx, &layout, luts, slice, &params, &output);
        Ok(Self {
            layout,
            variants,
            params,
            output,
            light,
            group,
        })
    }

    fn group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        luts: &LutBaker,
        slice: &SkySlicePass,
        params: &wgpu::Buffer,
        output: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let view = slice.texture().create_view(&Default::default());
        let resources = [
            ("atmosphere", luts.uniforms().as_entire_binding()),
            ("sky_slice", wgpu::BindingResource::TextureView(&view)),
            ("meter", params.as_entire_binding()),
            ("light", output.as_entire_binding()),
        ];
        BINDINGS.group(&ctx.device, layout, &resources)
    }

    pub(crate) fn rebind(&mut self, ctx: &GpuContext, luts: &LutBaker, slice: &SkySlicePass) {
        self.group = Self::group(ctx, &self.layout, luts, slice, &self.params, &self.output);
    }

    /// Records the meter pass and the copy of its result into the dome's uniform.
    pub(crate) fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &MeterParams,
        features: ShaderFeatures,
    ) {
        let Some(pipeline) = self.variants.get(features) else {
            return;
        };
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(uniforms));
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sky meter"),
                timestamp_writes: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.group, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&self.output, 0, &self.light, 0, self.output.size());
    }
}
