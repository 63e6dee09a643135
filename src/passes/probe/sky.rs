//! `shaders/probe/sky.wgsl`: the sky the LUTs give for a list of directions, evaluated on the
//! GPU by `sky_sample` (`shaders/common/sky.wgsl`) for any suns; [`super::sky_slice`] adds the
//! dome's own path. `skydome probe` and the accuracy tests use it.
//!
//! CPU mirror: [`SkyModel::sample`](crate::model::SkyModel::sample) of the LUTs' model.

use bytemuck::{Pod, Zeroable};

use crate::Error;

use crate::gpu::bindings::{after_luts, Bindings, Kind};
use crate::gpu::GpuContext;

use super::super::luts::LutBaker;
use super::sky_slice::DrawnProbe;
use super::{run, ProbeOutput};

/// Keep in sync with `ProbeInput` in `shaders/probe/sky.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ProbeInput {
    /// The view direction (w unused).
    pub view: [f32; 4],
    /// The sun direction (w unused).
    pub sun: [f32; 4],
}
const _: () = assert!(std::mem::size_of::<ProbeInput>() == 32);

const SKY_ENTRIES: [(&str, Kind); 8] = after_luts([
    ("probes", Kind::Storage { read_only: true }),
    ("results", Kind::Storage { read_only: false }),
]);

/// The bindings of `shaders/probe/sky.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "probe/sky.wgsl",
    group: 0,
    entries: &SKY_ENTRIES,
};

/// The probe pipelines: [`Self::probe`] evaluates `sky_sample` for any (view, sun) pairs;
/// [`Self::probe_drawn`] the dome's own path, through the slice, for one sun.
pub struct Prober {
    pub(super) ctx: GpuContext,
    layout: wgpu::BindGroupLayout,
    /// `probe/sky.wgsl` for the Hoffman tier's LUTs, then the physical tier's (`PHYSICAL_LUT`).
    pipelines: [wgpu::ComputePipeline; 2],
    /// The dome's own path ([`Self::probe_drawn`]).
    drawn: DrawnProbe,
}

impl Prober {
    /// Builds the pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self, Error> {
        let format = wgpu::TextureFormat::Rgba32Float; // no storage textures
        let layout = BINDINGS.layout(&ctx.device, format);
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        let pipelines = [false, true].map(|physical| {
            let constants = [("PHYSICAL_LUT", flag(physical))];
            ctx.compute_pipeline_with(BINDINGS.shader, &[], &layout, &constants)
        });
        let [p0, p1] = pipelines;
        Ok(Self {
            ctx: ctx.clone(),
            layout,
            pipelines: [p0?, p1?],
            drawn: DrawnProbe::new(ctx)?,
        })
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
    ) -> Result<Vec<ProbeOutput>, Error> {
        self.drawn.probe(&self.ctx, baker, (sun, moon), views)
    }

    /// Evaluates the sky from `baker`'s LUTs (either tier) for each `(view, sun)` pair of unit
    /// vectors in the (east, up, north) frame.
    pub fn probe(
        &self,
        baker: &LutBaker,
        directions: &[([f32; 3], [f32; 3])],
    ) -> Result<Vec<ProbeOutput>, Error> {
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
            BINDINGS.group(&self.ctx.device, &self.layout, &resources)
        };
        let pipeline = &self.pipelines[physical];
        let input = (bytemuck::cast_slice(&inputs), inputs.len());
        run(&self.ctx, "probing the sky", input, pipeline, bind, |_| {})
    }
}
