//! Evaluates the sky the dome draws for a list of directions on the GPU: `sky_sample`
//! (`shaders/common/sky.wgsl`) for any suns, or the dome's own path through the sky slice for
//! one sun (`shaders/probe/sky_slice.wgsl`). `skydome probe` and the accuracy tests use it.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::Error;

use super::bindings::{after_luts, Bindings, Kind};
use super::readback::read_buffer;
use super::uniforms::SliceUniforms;
use super::{GpuContext, LutBaker, SkySlicePass};

/// Keep in sync with `ProbeInput` in `shaders/probe/sky.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ProbeInput {
    view: [f32; 4],
    sun: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeInput>() == 32);

/// What the GPU gives for one direction pair (see `SkySample` in `shaders/common/sky.wgsl`);
/// keep in sync with `ProbeOutput` in `shaders/common/probe_output.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ProbeResult {
    /// `fEx` along the view ray (rgb, a unused).
    pub extinction: [f32; 4],
    /// `Lin` with phases and sun visibility.
    pub inscatter: [f32; 4],
    /// `L0·fEx + Lin`.
    pub radiance: [f32; 4],
    /// `fEx` towards the sun times its visibility.
    pub sun_transmittance: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeResult>() == 64);

const SKY_ENTRIES: [(&str, Kind); 8] = after_luts([
    ("probes", Kind::Storage { read_only: true }),
    ("results", Kind::Storage { read_only: false }),
]);

/// The bindings of `shaders/probe/sky.wgsl`.
pub(crate) const SKY_BINDINGS: Bindings = Bindings {
    shader: "probe/sky.wgsl",
    group: 0,
    entries: &SKY_ENTRIES,
};

/// The bindings of `shaders/probe/sky_slice.wgsl`.
pub(crate) const SLICE_BINDINGS: Bindings = Bindings {
    shader: "probe/sky_slice.wgsl",
    group: 0,
    entries: &[
        ("params", Kind::Uniform),
        ("sky_slice", Kind::Texture),
        ("lights", Kind::Uniform),
        ("views", Kind::Storage { read_only: true }),
        ("results", Kind::Storage { read_only: false }),
    ],
};

/// The probe pipelines: [`Self::probe`] evaluates `sky_sample` for any (view, sun) pairs;
/// [`Self::probe_drawn`] the dome's own path, through the slice, for one sun.
pub struct Prober {
    ctx: GpuContext,
    layout: wgpu::BindGroupLayout,
    /// `probe/sky.wgsl` for the Hoffman tier's LUTs, then the physical tier's (`PHYSICAL_LUT`).
    pipelines: [wgpu::ComputePipeline; 2],
    drawn_layout: wgpu::BindGroupLayout,
    /// `probe/sky_slice.wgsl` by (physical, moon).
    drawn: [[wgpu::ComputePipeline; 2]; 2],
    /// The renderer's slice pass, compiled at the first [`Self::probe_drawn`] and re-targeted
    /// at each call's LUTs.
    slice: std::sync::Mutex<Option<SkySlicePass>>,
}

impl Prober {
    /// Builds the pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self, Error> {
        let format = wgpu::TextureFormat::Rgba32Float; // no storage textures
        let layout = SKY_BINDINGS.layout(&ctx.device, format);
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        let pipelines = [false, true].map(|physical| {
            let constants = [("PHYSICAL_LUT", flag(physical))];
            ctx.compute_pipeline_with(SKY_BINDINGS.shader, &[], &layout, &constants)
        });
        let drawn_layout = SLICE_BINDINGS.layout(&ctx.device, format);
        let drawn = [false, true].map(|physical| {
            [false, true].map(|moon| {
                let constants = [("PHYSICAL_LUT", flag(physical)), ("HAS_MOON", flag(moon))];
                ctx.compute_pipeline_with(SLICE_BINDINGS.shader, &[], &drawn_layout, &constants)
            })
        });
        let [p0, p1] = pipelines;
        let [[d00, d01], [d10, d11]] = drawn;
        Ok(Self {
            ctx: ctx.clone(),
            layout,
            pipelines: [p0?, p1?],
            drawn_layout,
            drawn: [[d00?, d01?], [d10?, d11?]],
            slice: std::sync::Mutex::new(None),
        })
    }

    /// Evaluates the sky from `baker`'s LUTs (either tier) for each `(view, sun)` pair of unit
    /// vectors in the (east, up, north) frame.
    pub fn probe(
        &self,
        baker: &LutBaker,
        directions: &[([f32; 3], [f32; 3])],
    ) -> Result<Vec<ProbeResult>, Error> {
        if directions.is_empty() {
            return Ok(Vec::new());
        }
        let inputs: Vec<ProbeInput> = directions
            .iter()
            .map(|(v, s)| ProbeInput {
                view: [v[0], v[1], v[2], 0.0],
                sun: [s[0], s[1], s[2], 0.0],
            })
            .collect();
        let physical = usize::from(baker.settings().method.is_physical());
        let bind = |input: &wgpu::Buffer, output: &wgpu::Buffer| {
            let views = baker.views();
            let mut resources = vec![("params", baker.uniforms().as_entire_binding())];
            resources.extend(
                views
                    .iter()
                    .map(|(name, v)| (*name, wgpu::BindingResource::TextureView(v))),
            );
            resources.extend([
                ("probes", input.as_entire_binding()),
                ("results", output.as_entire_binding()),
            ]);
            SKY_BINDINGS.group(&self.ctx.device, &self.layout, &resources)
        };
        let pipeline = &self.pipelines[physical];
        let input = (bytemuck::cast_slice(&inputs), inputs.len());
        self.run("probing the sky", input, pipeline, bind, |_| {})
    }

    /// Evaluates the dome's own path for `views` (unit vectors): `baker`'s LUTs resolved into
    /// the sky slice for `sun` and `moon` (its direction and irradiance over the sun's) by the
    /// renderer's slice pass, then read per view by `slice_sky`, as the dome's pixels are.
    /// `inscatter` holds the sun's and the moon's light.
    pub fn probe_drawn(
        &self,
        baker: &LutBaker,
        sun: [f64; 3],
        moon: Option<([f64; 3], f64)>,
        views: &[[f32; 3]],
    ) -> Result<Vec<ProbeResult>, Error> {
        if views.is_empty() {
            return Ok(Vec::new());
        }
        let ctx = &self.ctx;
        let mut cached = self
            .slice
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let slice = match cached.take() {
            Some(mut pass) => {
                pass.rebind(ctx, baker);
                pass
            }
            None => SkySlicePass::new(ctx, baker)?,
        };
        let slice = cached.insert(slice);
        let (moon_dir, ratio) = moon.unwrap_or(([0.0, -1.0, 0.0], 0.0));
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        let lights = SliceUniforms {
            sun: v4(sun, 0.0),
            moon: v4(moon_dir, ratio),
        };
        let lights = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("probe lights"),
                contents: bytemuck::bytes_of(&lights),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let texture = slice.texture().create_view(&Default::default());
        let bind = |input: &wgpu::Buffer, output: &wgpu::Buffer| {
            let resources = [
                ("params", baker.uniforms().as_entire_binding()),
                ("sky_slice", wgpu::BindingResource::TextureView(&texture)),
                ("lights", lights.as_entire_binding()),
                ("views", input.as_entire_binding()),
                ("results", output.as_entire_binding()),
            ];
            SLICE_BINDINGS.group(&ctx.device, &self.drawn_layout, &resources)
        };
        let inputs: Vec<[f32; 4]> = views.iter().map(|v| [v[0], v[1], v[2], 0.0]).collect();
        let physical = usize::from(baker.settings().method.is_physical());
        let pipeline = &self.drawn[physical][usize::from(moon.is_some())];
        let view_size = baker.settings().view_size;
        let slice_pass = |encoder: &mut wgpu::CommandEncoder| {
            slice.record(ctx, encoder, sun, moon_dir, view_size);
        };
        let input = (bytemuck::cast_slice(&inputs), inputs.len());
        self.run("probing the drawn sky", input, pipeline, bind, slice_pass)
    }

    /// Runs `pipeline` over the `count` records of `input`, one [`ProbeResult`] each, after
    /// what `before` records, with the bind group `bind` makes from the input and output
    /// buffers; reads the results back.
    fn run(
        &self,
        during: &str,
        (input, count): (&[u8], usize),
        pipeline: &wgpu::ComputePipeline,
        bind: impl FnOnce(&wgpu::Buffer, &wgpu::Buffer) -> wgpu::BindGroup,
        before: impl FnOnce(&mut wgpu::CommandEncoder),
    ) -> Result<Vec<ProbeResult>, Error> {
        let ctx = &self.ctx;
        let out_size = (count * std::mem::size_of::<ProbeResult>()) as u64;
        let read = ctx.checked(during, || {
            let device = &ctx.device;
            let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("probe input"),
                contents: input,
                usage: wgpu::BufferUsages::STORAGE,
            });
            let buffer = |usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("probe output"),
                    size: out_size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let output = buffer(wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
            let read = buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ);
            let group = bind(&input, &output);
            let mut encoder = device.create_command_encoder(&Default::default());
            before(&mut encoder);
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups((count as u32).div_ceil(64), 1, 1);
            }
            encoder.copy_buffer_to_buffer(&output, 0, &read, 0, out_size);
            ctx.queue.submit([encoder.finish()]);
            read
        })?;
        let bytes = read_buffer(ctx, &read, out_size)?;
        Ok(bytemuck::cast_slice(&bytes).to_vec())
    }
}
