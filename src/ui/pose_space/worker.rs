//! A background thread that runs only the latest job: while it computes, newer submissions replace the
//! queued one, so a slider drag costs at most one job behind and never stalls a frame.

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};

type Job<T> = Box<dyn FnOnce() -> T + Send>;

/// One worker thread (started on first use) and the newest result it sent back.
pub(crate) struct Worker<T> {
    name: &'static str,
    jobs: Option<Sender<(u64, Job<T>)>>,
    results: Option<Receiver<(u64, T)>>,
    /// Whether starting the thread failed: jobs then run on the caller's thread.
    inline: bool,
    submitted: u64,
    received: u64,
}

impl<T: Send + 'static> Worker<T> {
    /// A worker whose thread will be called `name`.
    pub fn new(name: &'static str) -> Self {
        Self {
            name,
            jobs: None,
            results: None,
            inline: false,
            submitted: 0,
            received: 0,
        }
    }

    /// Queues `job`, dropping any job still queued. Returns its result at once only where no thread
    /// could be started (then the job ran here); otherwise [`Worker::poll`] delivers it and `ctx` is
    /// asked to repaint.
    pub fn submit(
        &mut self,
        ctx: &egui::Context,
        job: impl FnOnce() -> T + Send + 'static,
    ) -> Option<T> {
        self.submitted += 1;
        if self.jobs.is_none() && !self.inline {
            self.start(ctx);
        }
        let boxed: Job<T> = Box::new(job);
        if let Some(jobs) = &self.jobs {
            match jobs.send((self.submitted, boxed)) {
                Ok(()) => return None,
                Err(failed) => {
                    // The thread is gone (a job panicked): run here from now on.
                    self.jobs = None;
                    self.results = None;
                    self.inline = true;
                    let (_, job) = failed.0;
                    self.received = self.submitted;
                    return Some(job());
                }
            }
        }
        self.received = self.submitted;
        Some(boxed())
    }

    fn start(&mut self, ctx: &egui::Context) {
        let (job_tx, job_rx) = channel::<(u64, Job<T>)>();
        let (result_tx, result_rx) = channel::<(u64, T)>();
        let ctx = ctx.clone();
        let spawned = std::thread::Builder::new()
            .name(self.name.to_owned())
            .spawn(move || {
                while let Ok(mut next) = job_rx.recv() {
                    // Only the newest queued job matters.
                    loop {
                        match job_rx.try_recv() {
                            Ok(newer) => next = newer,
                            Err(TryRecvError::Empty) => break,
                            Err(TryRecvError::Disconnected) => return,
                        }
                    }
                    let (generation, job) = next;
                    if result_tx.send((generation, job())).is_err() {
                        return;
                    }
                    ctx.request_repaint();
                }
            });
        match spawned {
            Ok(_) => {
                self.jobs = Some(job_tx);
                self.results = Some(result_rx);
            }
            Err(_) => self.inline = true,
        }
    }

    /// The newest result that arrived since the last call, if any.
    pub fn poll(&mut self) -> Option<T> {
        let results = self.results.as_ref()?;
        let mut newest = None;
        while let Ok((generation, result)) = results.try_recv() {
            self.received = generation;
            newest = Some(result);
        }
        newest
    }

    /// Whether a submitted job's result has not arrived yet.
    pub fn is_busy(&self) -> bool {
        self.received < self.submitted
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn wait<T: Send + 'static>(worker: &mut Worker<T>) -> T {
        let start = Instant::now();
        loop {
            if let Some(r) = worker.poll() {
                return r;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "no result");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn the_latest_job_wins() {
        let ctx = egui::Context::default();
        let mut worker = Worker::new("test worker");
        assert!(
            worker
                .submit(&ctx, || {
                    std::thread::sleep(Duration::from_millis(50));
                    1
                })
                .is_none()
        );
        for i in 2..=5 {
            worker.submit(&ctx, move || i);
        }
        assert!(worker.is_busy());
        let mut last = wait(&mut worker);
        while worker.is_busy() {
            last = wait(&mut worker);
        }
        assert_eq!(last, 5);
    }
}
