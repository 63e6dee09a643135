//! Receipts for the work a prepare records: a bake counts as done only once the GPU has run it.
//!
//! A prepare that bakes anything ends its work with a copy of a number (the receipt's
//! generation) into a small buffer of its own, mapped when the host submits that encoder
//! (`map_buffer_on_submit`, which wgpu carries out after the submit even when it rejects it).
//! Once the mapping is done, the buffer holds the generation if the encoder's commands ran, and
//! still zero if the submission was rejected, so a later prepare knows — without polling or
//! waiting — whether the textures hold what the renderer believes they hold.

use std::sync::{Arc, Mutex};

use wgpu::util::DeviceExt;

/// The mapping's outcome, set by wgpu's callback.
type Outcome = Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

struct Receipt {
    generation: u64,
    buffer: wgpu::Buffer,
    outcome: Outcome,
}

/// What the receipts that came back say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Every receipt back so far ran (others may still be on their way).
    Fine,
    /// A recorded bake did not run: its frame was rejected (or its encoder never submitted).
    Missed,
    /// A mapping failed: the device is gone, or the buffer was lost with it.
    Failed,
}

/// The receipts in flight.
#[derive(Default)]
pub(crate) struct Receipts {
    issued: u64,
    in_flight: Vec<Receipt>,
}

/// More receipts in flight than this means encoders that were never submitted: the oldest is
/// taken as missed (its bake never ran).
const MAX_IN_FLIGHT: usize = 16;

impl Receipts {
    /// Records the receipt at the end of a prepare's work in `encoder`.
    pub(crate) fn record(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder) {
        self.issued += 1;
        let source = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("sky receipt source"),
            contents: &self.issued.to_le_bytes(),
            usage: wgpu::BufferUsages::COPY_SRC,
        });
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky receipt"),
            size: 8,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(&source, 0, &buffer, 0, 8);
        let outcome: Outcome = Arc::default();
        let set = outcome.clone();
        encoder.map_buffer_on_submit(&buffer, wgpu::MapMode::Read, .., move |result| {
            if let Ok(mut slot) = set.lock() {
                *slot = Some(result);
            }
        });
        self.in_flight.push(Receipt {
            generation: self.issued,
            buffer,
            outcome,
        });
    }

    /// Reads the receipts that have come back (never waits). After a missed or failed one the
    /// others in flight are dropped: the caller re-bakes everything.
    pub(crate) fn check(&mut self) -> Verdict {
        let mut verdict = Verdict::Fine;
        if self.in_flight.len() > MAX_IN_FLIGHT {
            verdict = Verdict::Missed;
        }
        self.in_flight.retain(|r| {
            let outcome = r.outcome.lock().ok().and_then(|mut o| o.take());
            match outcome {
                None => true,
                Some(Ok(())) => {
                    let ran = r.buffer.slice(..).get_mapped_range().is_ok_and(|bytes| {
                        let value = bytes.get(..8).and_then(|b| b.try_into().ok());
                        value.map(u64::from_le_bytes) == Some(r.generation)
                    });
                    r.buffer.unmap();
                    if !ran && verdict == Verdict::Fine {
                        verdict = Verdict::Missed;
                    }
                    false
                }
                Some(Err(_)) => {
                    verdict = Verdict::Failed;
                    false
                }
            }
        });
        if verdict != Verdict::Fine {
            self.in_flight.clear();
        }
        verdict
    }
}
