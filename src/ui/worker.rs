//! A background thread that runs only the latest job: while it computes, newer submissions replace the
//! queued one, so a slider drag costs at most one job behind and never stalls a frame. A job may send
//! several results (a coarse one first) and can ask whether it has been superseded, to stop early.
//! Dropping the worker supersedes the job it is running and ends its thread once that job returns.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};

/// What a job is given: a way to send a result, and whether a newer job is waiting.
pub(crate) struct Progress<'a, T> {
    emit: &'a mut dyn FnMut(T),
    superseded: &'a dyn Fn() -> bool,
}

impl<T> Progress<'_, T> {
    /// Sends a result back (the UI shows the newest).
    pub fn emit(&mut self, result: T) {
        (self.emit)(result);
    }

    /// Whether a newer job has been submitted: the rest of this one is wasted work.
    pub fn superseded(&self) -> bool {
        (self.superseded)()
    }
}

type Job<T> = Box<dyn FnOnce(&mut Progress<'_, T>) + Send>;

/// One worker thread (started on first use) and the results it sends back.
pub(crate) struct Worker<T> {
    name: &'static str,
    jobs: Option<Sender<(u64, Job<T>)>>,
    results: Option<Receiver<T>>,
    latest: Arc<AtomicU64>,
    /// Whether starting the thread failed: jobs then run on the caller's thread.
    inline: bool,
}

impl<T: Send + 'static> Worker<T> {
    /// A worker whose thread will be called `name`.
    pub fn new(name: &'static str) -> Self {
        Self {
            name,
            jobs: None,
            results: None,
            latest: Arc::new(AtomicU64::new(0)),
            inline: false,
        }
    }

    /// Queues `job`, dropping any job still queued. Returns its last result at once only where no
    /// thread could be started (then the job ran here); otherwise [`Worker::poll`] delivers its results
    /// and `ctx` is asked to repaint for each.
    pub fn submit(
        &mut self,
        ctx: &egui::Context,
        job: impl FnOnce(&mut Progress<'_, T>) + Send + 'static,
    ) -> Option<T> {
        let generation = self.latest.fetch_add(1, Ordering::SeqCst) + 1;
        if self.jobs.is_none() && !self.inline {
            self.start(ctx);
        }
        let boxed: Job<T> = Box::new(job);
        let boxed = match &self.jobs {
            Some(jobs) => match jobs.send((generation, boxed)) {
                Ok(()) => return None,
                // The thread is gone (a job panicked): run here from now on.
                Err(failed) => {
                    self.jobs = None;
                    self.results = None;
                    self.inline = true;
                    failed.0.1
                }
            },
            None => boxed,
        };
        let mut last = None;
        let mut emit = |r: T| last = Some(r);
        let never = || false;
        boxed(&mut Progress {
            emit: &mut emit,
            superseded: &never,
        });
        last
    }

    fn start(&mut self, ctx: &egui::Context) {
        let (job_tx, job_rx) = channel::<(u64, Job<T>)>();
        let (result_tx, result_rx) = channel::<T>();
        let ctx = ctx.clone();
        let latest = Arc::clone(&self.latest);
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
                    let mut emit = |r: T| {
                        if result_tx.send(r).is_ok() {
                            ctx.request_repaint();
                        }
                    };
                    let superseded = || latest.load(Ordering::SeqCst) > generation;
                    job(&mut Progress {
                        emit: &mut emit,
                        superseded: &superseded,
                    });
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

    /// The results that arrived since the last call, oldest first.
    pub fn poll(&mut self) -> Vec<T> {
        self.results
            .as_ref()
            .map(|r| r.try_iter().collect())
            .unwrap_or_default()
    }
}

impl<T> Drop for Worker<T> {
    /// The running job is told it is superseded (its results would reach no one); the thread ends
    /// when it returns, as its job channel is closed.
    fn drop(&mut self) {
        self.latest.fetch_add(1, Ordering::SeqCst);
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn the_latest_job_wins_and_older_ones_see_they_are_superseded() {
        let ctx = egui::Context::default();
        let mut worker = Worker::new("test worker");
        let started = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = Arc::clone(&started);
        let first = worker.submit(&ctx, move |p| {
            flag.store(true, Ordering::SeqCst);
            std::thread::sleep(Duration::from_millis(50));
            let stopped = p.superseded();
            p.emit((1, stopped));
        });
        assert!(first.is_none(), "a thread runs the job");
        while !started.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(1));
        }
        for i in 2..=5 {
            worker.submit(&ctx, move |p| p.emit((i, p.superseded())));
        }
        let start = Instant::now();
        let mut seen = Vec::new();
        while !seen.iter().any(|&(i, _)| i == 5) {
            seen.extend(worker.poll());
            assert!(start.elapsed() < Duration::from_secs(10), "no result");
            std::thread::sleep(Duration::from_millis(1));
        }
        // Job 1 ran (it had started), knew it was superseded; 2 to 4 were dropped unrun.
        assert_eq!(seen, vec![(1, true), (5, false)]);
    }

    #[test]
    fn dropping_the_worker_supersedes_its_running_job_and_ends_the_thread() {
        let ctx = egui::Context::default();
        let mut worker = Worker::<()>::new("test worker");
        let (started_tx, started_rx) = channel();
        let (stopped_tx, stopped_rx) = channel();
        worker.submit(&ctx, move |p| {
            let _ = started_tx.send(());
            let start = Instant::now();
            while !p.superseded() && start.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(1));
            }
            let _ = stopped_tx.send(p.superseded());
        });
        started_rx.recv_timeout(Duration::from_secs(10)).unwrap();
        drop(worker);
        // The job saw it was superseded well before its own ten-second limit.
        assert_eq!(stopped_rx.recv_timeout(Duration::from_secs(5)), Ok(true));
    }
}
