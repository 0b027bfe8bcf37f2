//! How long the GPU took to draw a frame, measured without ever waiting for it.
//!
//! The editor's frame must not block on the GPU (a software rasteriser takes tens of milliseconds per
//! draw, and a blocking wait stalls the whole UI for it). Timestamp queries would measure the GPU's own
//! time, but they need `Features::TIMESTAMP_QUERY` on the device, and eframe opens its device with no
//! optional features. So the time is taken from the submission instead: when a frame's work is
//! submitted, [`FrameTiming::submitted`] asks the queue to call back once that work is done
//! (`Queue::on_submitted_work_done`, which wgpu runs from a later submit or poll, never by blocking);
//! the callback stores the time from the frame's start to then, and [`FrameTiming::last_ms`] reads the
//! latest completed result. The figure includes any queueing behind earlier work, which is what the
//! rigger waits for.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

/// Frames whose completion is still awaited before a new one is no longer tracked (so a stalled GPU
/// cannot pile up callbacks).
pub const MAX_IN_FLIGHT: usize = 4;

/// The latest completed frame time and the frames still in flight; shared with the callbacks.
#[derive(Debug, Default)]
struct Shared {
    last_ms: Mutex<Option<f64>>,
    completed: AtomicUsize,
    in_flight: AtomicUsize,
}

/// Non-blocking timing of submitted GPU work (see the module documentation).
#[derive(Clone, Debug, Default)]
pub struct FrameTiming {
    shared: Arc<Shared>,
}

impl FrameTiming {
    /// A timing with no frame measured yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records that everything submitted to `queue` so far belongs to a frame that started at
    /// `started`; when the GPU has finished it, its duration becomes [`FrameTiming::last_ms`]. Returns
    /// immediately. Returns `false` (and tracks nothing) while [`MAX_IN_FLIGHT`] frames are awaited.
    pub fn submitted(&self, queue: &wgpu::Queue, started: Instant) -> bool {
        let shared = &self.shared;
        if shared.in_flight.load(Ordering::Acquire) >= MAX_IN_FLIGHT {
            return false;
        }
        shared.in_flight.fetch_add(1, Ordering::AcqRel);
        let sink = Arc::clone(shared);
        queue.on_submitted_work_done(move || {
            let ms = started.elapsed().as_secs_f64() * 1e3;
            *sink.last_ms.lock().unwrap_or_else(PoisonError::into_inner) = Some(ms);
            sink.completed.fetch_add(1, Ordering::AcqRel);
            // Saturating: the callback of a frame counted before cannot underflow the count.
            let _ = sink
                .in_flight
                .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| n.checked_sub(1));
        });
        true
    }

    /// The duration of the latest frame the GPU has finished, in milliseconds (from its start on the
    /// CPU to the GPU completing it); `None` before any has. Only reads what a callback stored.
    pub fn last_ms(&self) -> Option<f64> {
        *self
            .shared
            .last_ms
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// How many tracked frames the GPU has finished.
    pub fn completed(&self) -> usize {
        self.shared.completed.load(Ordering::Acquire)
    }

    /// How many tracked frames are submitted and not yet finished.
    pub fn in_flight(&self) -> usize {
        self.shared.in_flight.load(Ordering::Acquire)
    }
}
