//! `shaders/frame/lighting.wgsl`: the sky's light for the host's scene, measured once a frame
//! from the dome's own bind group (its output in a group of its own, copied into the buffer the
//! host binds).
//!
//! CPU mirror: [`lighting_reference`](crate::frame::lighting::lighting_reference).

use std::mem::size_of;

use bytemuck::{Pod, Zeroable};

use crate::frame::lighting::{lighting_features, lighting_rule_define, SkyLighting, LIGHTING_ROWS};
use crate::frame::uniforms::ShaderFeatures;
use crate::gpu::bindings::{uniform_buffer, written_uniform, Bindings, Kind};
use crate::gpu::GpuContext;
use crate::Error;

use super::super::variants::Variants;

/// The light probe's own bindings in `shaders/frame/lighting.wgsl` (group 0 is the dome's).
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/lighting.wgsl",
    group: 1,
    entries: &[
        ("lighting", Kind::Storage { read_only: false }),
        ("rows", Kind::Storage { read_only: false }),
        ("lighting_rows", Kind::Uniform),
    ],
};

/// Keep in sync with `LightingRows` in `shaders/frame/lighting.wgsl`: the first row a frame's
/// workgroups measure.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LightingRows {
    /// The first of the rows measured.
    pub first_row: u32,
    /// Padding to a uniform's 16 bytes.
    pub _pad: [u32; 3],
}

/// The pass (`shaders/frame/lighting.wgsl`): the dome's bind group, its output in a group of its
/// own, copied into the buffer the host binds.
pub(crate) struct LightingPass {
    /// `main` (a workgroup per row) and `finish` (the rows summed), per set of terms.
    variants: Variants<[wgpu::ComputePipeline; 2]>,
    output: wgpu::Buffer,
    lighting: wgpu::Buffer,
    first_row: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl LightingPass {
    pub(crate) fn new(ctx: &GpuContext, dome: &wgpu::BindGroupLayout) -> Result<Self, Error> {
        let device = &ctx.device;
        let layout = BINDINGS.layout(device, wgpu::TextureFormat::Rgba32Float);
        let (rule, nodes) = lighting_rule_define();
        let variants = Variants::with_key(
            ctx,
            (BINDINGS.shader, &[(rule, nodes.as_str())]),
            &[dome, &layout],
            Vec::new(),
            lighting_features,
        )?;
        // The host binds the copy, in passes beside the dome's.
        let [output, lighting] =
            written_uniform(device, "sky lighting", size_of::<SkyLighting>() as u64);
        let rows = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("light probe rows"),
            size: u64::from(LIGHTING_ROWS) * 9 * 16,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let first_row = uniform_buffer(device, "light probe first row", size_of::<LightingRows>());
        let resources = [
            ("lighting", output.as_entire_binding()),
            ("rows", rows.as_entire_binding()),
            ("lighting_rows", first_row.as_entire_binding()),
        ];
        let group = BINDINGS.group(device, &layout, &resources);
        Ok(Self {
            variants,
            output,
            lighting,
            first_row,
            group,
        })
    }

    /// Compiles the pipeline for the dome's `features` if it is new.
    pub(crate) fn prepare(
        &mut self,
        ctx: &GpuContext,
        features: ShaderFeatures,
    ) -> Result<(), Error> {
        let build = |module: &wgpu::ShaderModule,
                     layout: &wgpu::PipelineLayout,
                     options: wgpu::PipelineCompilationOptions<'_>| {
            [("main", "light probe rows"), ("finish", "light probe")].map(|(entry, label)| {
                ctx.device
                    .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(label),
                        layout: Some(layout),
                        module,
                        entry_point: Some(entry),
                        compilation_options: options.clone(),
                        cache: None,
                    })
            })
        };
        self.variants.prepare(ctx, features, &build)
    }

    /// Records the pass over the dome's `group` (its frame at `offset`) for `rows` of the
    /// probe's rows (the others keep their last sums), and the copy out.
    pub(crate) fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        (dome, offset): (&wgpu::BindGroup, u32),
        features: ShaderFeatures,
        measured: std::ops::Range<u32>,
    ) {
        let Some([rows, finish]) = self.variants.get(features) else {
            return;
        };
        let first = LightingRows {
            first_row: measured.start,
            _pad: [0; 3],
        };
        ctx.queue
            .write_buffer(&self.first_row, 0, bytemuck::bytes_of(&first));
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("light probe"),
                timestamp_writes: None,
            });
            pass.set_bind_group(0, dome, &[offset]);
            pass.set_bind_group(1, &self.group, &[]);
            pass.set_pipeline(rows);
            pass.dispatch_workgroups(measured.len() as u32, 1, 1);
            pass.set_pipeline(finish);
            pass.dispatch_workgroups(1, 1, 1);
        }
        let size = size_of::<SkyLighting>() as u64;
        encoder.copy_buffer_to_buffer(&self.output, 0, &self.lighting, 0, size);
    }

    /// The buffer the host binds.
    pub(crate) fn buffer(&self) -> &wgpu::Buffer {
        &self.lighting
    }
}
