//! Timing of GPU work: timestamp queries around a sequence of passes where the adapter has
//! them, wall time around submit-and-wait otherwise.

// std's clock on native targets; the page's `performance.now()` in a browser, where std has none.
use web_time::Instant;

use crate::Error;

use super::blocking::read_buffer;
use super::readback::{map_buffer, work_done};
use super::GpuContext;

/// How a duration was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimingSource {
    /// GPU timestamp queries at the start of the first pass and the end of the last.
    Timestamps,
    /// Host wall time from submit to completion (includes submission overhead).
    WallClock,
}

/// A measured GPU duration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpuTiming {
    /// Milliseconds.
    pub ms: f64,
    /// How it was measured.
    pub source: TimingSource,
    /// Host wall time from submit to completion, ms: an upper bound that includes submission.
    /// lavapipe's timestamps bracket compute passes before their work is done (a 164k-texel
    /// ray-marched bake reads 2 ms), so compute timings on it are reported from this.
    pub wall_ms: f64,
}

impl std::fmt::Display for GpuTiming {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let how = match self.source {
            TimingSource::Timestamps => "GPU timestamps",
            TimingSource::WallClock => "wall time, no timestamp queries",
        };
        write!(f, "{:.3} ms ({how})", self.ms)
    }
}

/// Two timestamps bracketing the passes of one submission.
pub struct PassTimer {
    queries: Option<(wgpu::QuerySet, wgpu::Buffer, wgpu::Buffer)>,
    started: Instant,
}

impl PassTimer {
    /// A timer; it uses timestamps if the context has them.
    #[must_use]
    pub fn new(ctx: &GpuContext) -> Self {
        let queries = ctx.timestamps.then(|| {
            let set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timer"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            });
            let buffer = |usage| {
                ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("pass timer"),
                    size: 16,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let resolve = buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC);
            let read = buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ);
            (set, resolve, read)
        });
        Self {
            queries,
            started: Instant::now(),
        }
    }

    /// A timer on the host's wall clock alone.
    #[must_use]
    pub fn wall() -> Self {
        Self {
            queries: None,
            started: Instant::now(),
        }
    }

    /// Timestamp writes for a pass: `first` and `last` say whether it opens or closes the span.
    #[must_use]
    pub fn writes(&self, first: bool, last: bool) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        // A pass in the middle writes nothing (wgpu refuses writes with neither index).
        self.queries
            .as_ref()
            .filter(|_| first || last)
            .map(|(set, _, _)| wgpu::ComputePassTimestampWrites {
                query_set: set,
                beginning_of_pass_write_index: first.then_some(0),
                end_of_pass_write_index: last.then_some(1),
            })
    }

    /// Timestamp writes for a render pass, as [`Self::writes`].
    #[must_use]
    pub fn render_writes(
        &self,
        first: bool,
        last: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        self.queries
            .as_ref()
            .filter(|_| first || last)
            .map(|(set, _, _)| wgpu::RenderPassTimestampWrites {
                query_set: set,
                beginning_of_pass_write_index: first.then_some(0),
                end_of_pass_write_index: last.then_some(1),
            })
    }

    /// Call after the last pass, before `finish()`; starts the wall clock for the fallback.
    pub fn resolve(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if let Some((set, resolve, read)) = &self.queries {
            encoder.resolve_query_set(set, 0..2, resolve, 0);
            encoder.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
        }
        self.started = Instant::now();
    }

    /// Records `record` (its passes take their timestamps from the timer it is given) into an
    /// encoder of its own, submits it, waits and returns the span: a bake run by itself, timed,
    /// for tools and tests. `during` names it in errors.
    pub fn run(
        mut self,
        ctx: &GpuContext,
        during: &str,
        record: impl FnOnce(&mut wgpu::CommandEncoder, &PassTimer),
    ) -> Result<GpuTiming, Error> {
        ctx.checked(during, || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            record(&mut encoder, &self);
            self.resolve(&mut encoder);
            ctx.queue.submit([encoder.finish()]);
        })?;
        self.finish(ctx)
    }

    /// Call after submitting; waits for the GPU and returns the span: for tools and tests.
    pub fn finish(self, ctx: &GpuContext) -> Result<GpuTiming, Error> {
        ctx.wait("timing a pass")?;
        let wall_ms = self.started.elapsed().as_secs_f64() * 1e3;
        let ticks = match &self.queries {
            Some((_, _, read)) => Some(read_buffer(ctx, read, 16)?),
            None => None,
        };
        Ok(span(ctx, wall_ms, ticks.as_deref()))
    }

    /// [`Self::finish`] without waiting: call right after submitting; it resolves once the GPU
    /// is done (in a browser; natively when the host polls the device).
    pub async fn finish_async(self, ctx: &GpuContext) -> Result<GpuTiming, Error> {
        let mapped = self
            .queries
            .as_ref()
            .map(|(_, _, read)| map_buffer(read, 16));
        work_done(&ctx.queue).await;
        let wall_ms = self.started.elapsed().as_secs_f64() * 1e3;
        let ticks = match mapped {
            Some(m) => Some(m.await?),
            None => None,
        };
        Ok(span(ctx, wall_ms, ticks.as_deref()))
    }
}

/// The span from the two resolved timestamps (`ticks`, 16 bytes) if there are any, else from
/// the wall clock.
fn span(ctx: &GpuContext, wall_ms: f64, ticks: Option<&[u8]>) -> GpuTiming {
    let Some(bytes) = ticks else {
        return GpuTiming {
            ms: wall_ms,
            source: TimingSource::WallClock,
            wall_ms,
        };
    };
    let ticks: &[u64] = bytemuck::cast_slice(bytes);
    let period_ns = f64::from(ctx.queue.get_timestamp_period());
    GpuTiming {
        ms: ticks[1].saturating_sub(ticks[0]) as f64 * period_ns * 1e-6,
        source: TimingSource::Timestamps,
        wall_ms,
    }
}
