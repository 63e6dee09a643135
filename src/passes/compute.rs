//! One dispatch of one compute shader with one bind group: what each LUT pass builds from its
//! bindings table, the resources it binds by name and its grid.

use crate::gpu::bindings::{Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;

/// The uniform every LUT pass reads first (`AtmosphereParams`).
pub(crate) const PARAMS: (&str, Kind) = ("params", Kind::Uniform);
/// The physical tier's τ table, read.
pub(crate) const TAU: (&str, Kind) = ("optical_depth_table", Kind::Texture);
/// The physical tier's Ψ table, read.
pub(crate) const PSI: (&str, Kind) = ("multiple_table", Kind::Texture);
/// The physical tier's band table, read.
pub(crate) const BANDS: (&str, Kind) = ("bands_table", Kind::Texture);
/// A texture the pass writes.
pub(crate) const fn out(name: &'static str) -> (&'static str, Kind) {
    (name, Kind::StorageTexture)
}

/// What a pass binds: a uniform buffer, a texture it reads or one it writes.
pub(crate) enum Slot<'a> {
    Uniform(&'a wgpu::Buffer),
    Read(&'a wgpu::Texture),
    Write(&'a wgpu::Texture),
}

/// Which change of the atmosphere re-runs a LUT pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Rebake {
    /// Any change of what the LUTs depend on (the view from the viewer's altitude).
    Viewer,
    /// A change of the medium only (τ, Ψ, the bands: tables indexed by altitude, not seen
    /// from the viewer), so a new viewer altitude does not re-run it.
    Medium,
}

/// A LUT pass's declaration: its shader's bindings, and what re-runs it.
pub(crate) struct LutPass {
    pub(crate) bindings: Bindings,
    pub(crate) rebake: Rebake,
}

/// What a pass's shader is built with: the values of its `{{NAME}}` placeholders and of its
/// `override` constants.
pub(crate) type Specialisation<'a> = (&'a [(&'a str, &'a str)], &'a [(&'a str, f64)]);

/// One compute pass and its dispatch size.
pub(crate) struct ComputePass {
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    workgroups: (u32, u32),
    pub(crate) rebake: Rebake,
}

impl ComputePass {
    /// A pass of `bindings`' shader with each binding's resource given by its name, and values
    /// for its `override` constants.
    pub(crate) fn new(
        ctx: &GpuContext,
        LutPass { bindings, rebake }: LutPass,
        (defines, constants): Specialisation<'_>,
        slots: &[(&str, Slot<'_>)],
        workgroups: (u32, u32),
    ) -> Result<Self, Error> {
        let written = slots.iter().find_map(|(_, slot)| match slot {
            Slot::Write(t) => Some(t.format()),
            _ => None,
        });
        let layout = bindings.layout(
            &ctx.device,
            written.unwrap_or(wgpu::TextureFormat::Rgba32Float),
        );
        let pipeline = ctx.compute_pipeline_with(bindings.shader, defines, &layout, constants)?;
        let views: Vec<Option<wgpu::TextureView>> = slots
            .iter()
            .map(|(_, slot)| match slot {
                Slot::Uniform(_) => None,
                Slot::Read(t) | Slot::Write(t) => Some(t.create_view(&Default::default())),
            })
            .collect();
        let resources: Vec<(&str, wgpu::BindingResource<'_>)> = slots
            .iter()
            .zip(&views)
            .map(|((name, slot), view)| match (slot, view) {
                (Slot::Uniform(b), _) => (*name, b.as_entire_binding()),
                (_, Some(v)) => (*name, wgpu::BindingResource::TextureView(v)),
                (_, None) => unreachable!("every texture slot has a view"),
            })
            .collect();
        let group = bindings.group(&ctx.device, &layout, &resources);
        Ok(Self {
            pipeline,
            group,
            workgroups,
            rebake,
        })
    }

    /// Records the dispatch into `pass`.
    pub(crate) fn record(&self, pass: &mut wgpu::ComputePass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.dispatch_workgroups(self.workgroups.0, self.workgroups.1, 1);
    }
}
