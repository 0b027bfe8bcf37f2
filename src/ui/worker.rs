//! A background thread that runs only the latest job: while it computes, newer submissions replace the
//! queued one, so a slider drag costs at most one job behind and never stalls a frame. A job may send
//! several results (a coarse one first) and can ask whether it has been superseded, to stop early.
//! Dropping the worker supersedes the job it is running and ends its thread once that job returns.
//! A job that panics is caught: the thread goes on with the next job, and [`Worker::poll`] says
//! when every job submitted has ended and why a result is missing, so that no view waits forever for
//! a result that will not come.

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

/// What the thread sends back: a job's result, or the message of a job that panicked.
enum Outcome<T> {
    Result(T),
    Panicked(String),
}

/// What [`Worker::poll`] found.
pub(crate) struct Polled<T> {
    /// The results that arrived since the last poll, oldest first.
    pub results: Vec<T>,
    /// Whether every job submitted had ended (returned or panicked) before these results were
    /// taken: then they are all the results there will be.
    all_done: bool,
    /// The message of a job that panicked, given with the first poll that finds every job ended.
    panic: Option<String>,
}

impl<T> Polled<T> {
    /// Why a result still awaited once [`Self::results`] are taken in will never come (the panic's
    /// message, else `otherwise`); `None` while a job is still running.
    pub fn missing(&self, otherwise: &str) -> Option<String> {
        self.all_done
            .then(|| self.panic.clone().unwrap_or_else(|| otherwise.to_owned()))
    }
}

/// One worker thread (started on first use) and the results it sends back.
pub(crate) struct Worker<T> {
    name: &'static str,
    jobs: Option<Sender<(u64, Job<T>)>>,
    results: Option<Receiver<Outcome<T>>>,
    /// The generation of the newest job submitted.
    latest: Arc<AtomicU64>,
    /// The generation of the last job the thread finished (returned or panicked).
    finished: Arc<AtomicU64>,
    /// The message of the last job that panicked, until a poll finds every job ended.
    panicked: Option<String>,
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
            finished: Arc::new(AtomicU64::new(0)),
            panicked: None,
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
                // The thread is gone (it cannot go on): run here from now on.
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
        let panicked = run_caught(boxed, &mut emit, &never);
        self.finished.store(generation, Ordering::SeqCst);
        if panicked.is_some() {
            self.panicked = panicked;
            return None;
        }
        last
    }

    fn start(&mut self, ctx: &egui::Context) {
        let (job_tx, job_rx) = channel::<(u64, Job<T>)>();
        let (result_tx, result_rx) = channel::<Outcome<T>>();
        let ctx = ctx.clone();
        let latest = Arc::clone(&self.latest);
        let finished = Arc::clone(&self.finished);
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
                        if result_tx.send(Outcome::Result(r)).is_ok() {
                            ctx.request_repaint();
                        }
                    };
                    let superseded = || latest.load(Ordering::SeqCst) > generation;
                    if let Some(message) = run_caught(job, &mut emit, &superseded) {
                        let _ = result_tx.send(Outcome::Panicked(message));
                    }
                    // After its results are sent: whoever sees the worker idle and then polls has
                    // every result of this job.
                    finished.store(generation, Ordering::SeqCst);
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

    /// The results (and panics) that arrived since the last call, and whether the jobs have all
    /// ended. Whether they have is read before the results are taken: the thread marks a job ended
    /// only after sending everything it sent, so a job seen ended has no result left to come.
    pub fn poll(&mut self) -> Polled<T> {
        let all_done = self.finished.load(Ordering::SeqCst) >= self.latest.load(Ordering::SeqCst);
        let mut results = Vec::new();
        for outcome in self.results.iter().flat_map(|r| r.try_iter()) {
            match outcome {
                Outcome::Result(r) => results.push(r),
                Outcome::Panicked(message) => self.panicked = Some(message),
            }
        }
        // A panic is kept until its job is seen ended, so the poll that can tell a result is
        // missing also has the reason.
        let panic = if all_done { self.panicked.take() } else { None };
        Polled {
            results,
            all_done,
            panic,
        }
    }
}

/// Runs `job`, catching a panic: its message, or `None` when the job returned.
fn run_caught<T>(
    job: Job<T>,
    emit: &mut dyn FnMut(T),
    superseded: &dyn Fn() -> bool,
) -> Option<String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        job(&mut Progress { emit, superseded })
    }))
    .err()
    .map(|payload| panic_message(payload.as_ref()))
}

/// The text a panic was raised with, where it is a string.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_owned())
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
            seen.extend(worker.poll().results);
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

    #[test]
    fn a_panicking_job_is_reported_the_worker_falls_idle_and_runs_the_next_job() {
        let ctx = egui::Context::default();
        let mut worker = Worker::<u32>::new("test worker");
        assert_eq!(
            worker.poll().missing("none"),
            Some("none".to_owned()),
            "nothing submitted: nothing to come"
        );
        let first = worker.submit(&ctx, |_| panic!("a bug in a job"));
        assert!(first.is_none(), "a thread runs the job");
        let start = Instant::now();
        // Once the job has ended, the poll that says so has its panic too.
        let polled = loop {
            let polled = worker.poll();
            if polled.all_done {
                break polled;
            }
            assert!(polled.panic.is_none(), "a panic seen before its job ended");
            assert!(start.elapsed() < Duration::from_secs(10), "never done");
            std::thread::sleep(Duration::from_millis(1));
        };
        assert!(polled.results.is_empty(), "no result");
        assert_eq!(polled.missing("none").as_deref(), Some("a bug in a job"));
        assert_eq!(worker.poll().panic, None, "reported once");
        // The same thread goes on: the next job's result arrives from it, not inline.
        assert!(worker.submit(&ctx, |p| p.emit(7)).is_none());
        assert!(!worker.inline);
        let mut seen = Vec::new();
        while seen.is_empty() {
            seen = worker.poll().results;
            assert!(start.elapsed() < Duration::from_secs(10), "no result");
            std::thread::sleep(Duration::from_millis(1));
        }
        assert_eq!(seen, vec![7]);
    }
}
