//! How long the GPU took to draw a frame, measured without ever waiting for it.
//!
//! The editor's frame must not block on the GPU (a software rasteriser takes tens of milliseconds per
//! draw, and a blocking wait stalls the whole UI for it). Timestamp queries would measure the GPU's own
//! time, but they need `Features::TIMESTAMP_QUERY` on the device, and eframe opens its device with no
//! optional features. So the time is taken from completion callbacks instead
//! (`Queue::on_submitted_work_done`, which wgpu runs from a later submit or poll, never by blocking):
//! [`FrameTiming::begin`], before the frame's first submit, notes when the GPU is free of the work
//! queued before it, [`FrameTiming::submitted`], after its last, when the frame is done; the
//! difference is stored, and [`FrameTiming::last_ms`] reads the latest completed result.
//!
//! wgpu runs such callbacks only when the device is maintained (a submit or a poll). Left to the UI's
//! own submits, a frame would be timed up to one UI frame late (seconds on a loaded software
//! rasteriser). [`FrameTiming::with_poller`] adds a thread that, only while tracked work is in flight,
//! polls the device without waiting (`PollType::Poll`) every millisecond, so the figure is the GPU's
//! to within about a millisecond; the thread sleeps otherwise and ends with the timing.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Frames whose completion is still awaited before a new one is no longer tracked (so a stalled GPU
/// cannot pile up callbacks).
pub const MAX_IN_FLIGHT: usize = 4;

/// The latest completed frame time and the frames still in flight; shared with the callbacks.
#[derive(Debug, Default)]
struct Shared {
    last_ms: Mutex<Option<f64>>,
    completed: AtomicUsize,
    in_flight: AtomicUsize,
    stop: AtomicBool,
}

/// A frame being timed, from [`FrameTiming::begin`] to [`FrameTiming::submitted`].
#[derive(Debug)]
pub struct FrameMark {
    cpu_start: Instant,
    gpu_free: Arc<Mutex<Option<Instant>>>,
}

/// Non-blocking timing of submitted GPU work (see the module documentation).
#[derive(Debug, Default)]
pub struct FrameTiming {
    shared: Arc<Shared>,
    poller: Option<JoinHandle<()>>,
}

impl FrameTiming {
    /// A timing with no frame measured yet, whose callbacks run when someone maintains the device.
    pub fn new() -> Self {
        Self::default()
    }

    /// A timing with its own polling thread for `device` (see the module documentation). Falls back
    /// to [`FrameTiming::new`]'s behaviour if the thread cannot be started.
    pub fn with_poller(device: wgpu::Device) -> Self {
        let shared = Arc::new(Shared::default());
        let watched = Arc::clone(&shared);
        let poller = std::thread::Builder::new()
            .name("posespace gpu timing".into())
            .spawn(move || {
                while !watched.stop.load(Ordering::Acquire) {
                    if watched.in_flight.load(Ordering::Acquire) > 0 {
                        // Never waits: only runs the callbacks of work the GPU has finished.
                        let _ = device.poll(wgpu::PollType::Poll);
                        std::thread::sleep(Duration::from_millis(1));
                    } else {
                        std::thread::park_timeout(Duration::from_millis(100));
                    }
                }
            })
            .ok();
        Self { shared, poller }
    }

    /// Marks the start of a frame's GPU work, before its first submit: `started` is when its CPU
    /// side began. A callback notes when the GPU has finished everything queued before it (egui's
    /// earlier frames), which is when the GPU can start on this frame. Returns `None` (and tracks
    /// nothing) while [`MAX_IN_FLIGHT`] frames are awaited. Never blocks.
    pub fn begin(&self, queue: &wgpu::Queue, started: Instant) -> Option<FrameMark> {
        let shared = &self.shared;
        if shared.in_flight.load(Ordering::Acquire) >= MAX_IN_FLIGHT {
            return None;
        }
        shared.in_flight.fetch_add(1, Ordering::AcqRel);
        if let Some(poller) = &self.poller {
            poller.thread().unpark();
        }
        let mark = FrameMark {
            cpu_start: started,
            gpu_free: Arc::new(Mutex::new(None)),
        };
        let free = Arc::clone(&mark.gpu_free);
        queue.on_submitted_work_done(move || {
            *free.lock().unwrap_or_else(PoisonError::into_inner) = Some(Instant::now());
        });
        Some(mark)
    }

    /// Marks the end of the frame begun with `mark`, after its last submit: when the GPU has finished
    /// it, its time becomes [`FrameTiming::last_ms`]: from the later of its CPU start and the GPU
    /// being free of earlier work, to the GPU finishing it. So the figure is this frame's upload and
    /// draw, not the queueing behind egui's own rendering. Never blocks.
    pub fn submitted(&self, queue: &wgpu::Queue, mark: FrameMark) {
        let sink = Arc::clone(&self.shared);
        queue.on_submitted_work_done(move || {
            let done = Instant::now();
            // Callbacks run in submission order: the begin callback has run by now.
            let free = *mark.gpu_free.lock().unwrap_or_else(PoisonError::into_inner);
            let start = free.map_or(mark.cpu_start, |f| f.max(mark.cpu_start));
            let ms = done.saturating_duration_since(start).as_secs_f64() * 1e3;
            *sink.last_ms.lock().unwrap_or_else(PoisonError::into_inner) = Some(ms);
            sink.completed.fetch_add(1, Ordering::AcqRel);
            // Saturating: the callback of a frame counted before cannot underflow the count.
            let _ = sink
                .in_flight
                .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| n.checked_sub(1));
        });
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

impl Drop for FrameTiming {
    /// Stops the polling thread (it notices within a millisecond, or at once when parked).
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        if let Some(poller) = self.poller.take() {
            poller.thread().unpark();
            let _ = poller.join();
        }
    }
}
