//! A mutation fuzzer that lives in the repository and runs in `cargo test --test fuzz`.
//!
//! Seeds (the shared glTF models, the demo glb and project, sample and animation CSVs) are mutated
//! (bit flips, truncations, splices, repeated chunks, numbers like `1e308` or `4294967295` written
//! over numbers and little-endian counts) and read by each target in [`targets::TARGETS`]: the glTF/GLB
//! importer, the project loader (then a bake of the project), the `weights` CSV path (then every
//! extrapolation mode) and the `bake` CSV path. Every case runs in-process under `catch_unwind` on a
//! worker thread, with a time guard per case and the process's peak memory measured per case (Linux
//! `VmHWM`, reset before each case). A panic, a broken invariant, a case over the time or memory limit
//! is a find: the test fails and the input is saved under `target/fuzz-finds/TARGET/`. The inputs in
//! `tests/fixtures/fuzz/TARGET/` (earlier finds) are replayed first, every run.
//!
//! Budget: `POSESPACE_FUZZ_CASES` cases per target (default 150), stopping early after
//! `POSESPACE_FUZZ_SECONDS` per target (default 10). A campaign: `POSESPACE_FUZZ_SECONDS=600
//! POSESPACE_FUZZ_CASES=100000000 cargo test --release --test fuzz -- --nocapture`; also
//! `POSESPACE_FUZZ_SEED` (default 1) and `POSESPACE_FUZZ_TARGETS=gltf,project` (default all).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

mod mutate;
mod targets;

use mutate::{Rng, mutate};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};
use targets::{Outcome, TARGETS, Target};

/// Longest one case may take before it counts as a hang (a debug build on a loaded machine).
const CASE_LIMIT: Duration = Duration::from_secs(30);

/// Most the process's resident memory may grow during one case.
const MEMORY_LIMIT_BYTES: u64 = 1 << 30;

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// Peak resident memory of this process since the last [`reset_peak_memory`], in bytes (Linux only;
/// `None` elsewhere).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn current_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets the kernel's peak-memory mark (`VmHWM`) to the current size; best effort.
fn reset_peak_memory() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// What one case did.
enum CaseResult {
    Done(Outcome),
    Panicked(String),
}

/// One case for the worker: the target's reader and the input.
type Case = (fn(&[u8]) -> Outcome, Vec<u8>);

/// Runs cases on a worker thread so that a hang is noticed (the main thread waits with a timeout).
struct Worker {
    send: mpsc::Sender<Case>,
    receive: mpsc::Receiver<CaseResult>,
}

impl Worker {
    fn new() -> Self {
        let (send, cases) = mpsc::channel::<Case>();
        let (results, receive) = mpsc::channel();
        std::thread::spawn(move || {
            for (run, input) in cases {
                let result = match std::panic::catch_unwind(|| run(&input)) {
                    Ok(outcome) => CaseResult::Done(outcome),
                    Err(payload) => CaseResult::Panicked(
                        payload
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                            .unwrap_or_else(|| "a panic".into()),
                    ),
                };
                if results.send(result).is_err() {
                    return;
                }
            }
        });
        Self { send, receive }
    }

    fn run(&self, run: fn(&[u8]) -> Outcome, input: Vec<u8>) -> Result<CaseResult, String> {
        self.send.send((run, input)).map_err(|e| e.to_string())?;
        self.receive
            .recv_timeout(CASE_LIMIT)
            .map_err(|_| format!("no answer within {CASE_LIMIT:?} (a hang)"))
    }
}

/// Counts of one target's run.
#[derive(Default)]
struct Tally {
    cases: u64,
    accepted: u64,
    refused: u64,
    slowest: Duration,
    slowest_input: Vec<u8>,
    peak_growth: u64,
    finds: Vec<String>,
}

fn finds_dir(target: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/fuzz-finds")
        .join(target)
}

fn regression_inputs(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/fuzz")
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut inputs: Vec<(String, Vec<u8>)> = entries
        .flatten()
        .filter(|e| e.path().is_file())
        .filter_map(|e| {
            Some((
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).ok()?,
            ))
        })
        .collect();
    inputs.sort();
    inputs
}

fn save_find(target: &str, index: u64, input: &[u8], why: &str) -> String {
    let dir = finds_dir(target);
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("case-{index}.bin"));
    let _ = std::fs::write(&path, input);
    let _ = std::fs::write(dir.join(format!("case-{index}.txt")), why);
    format!(
        "{target} case {index}: {why} (input saved to {})",
        path.display()
    )
}

/// Runs one case and records it in `tally`. Returns false when the worker is lost (a hang).
fn one_case(
    worker: &Worker,
    target: &Target,
    index: u64,
    input: Vec<u8>,
    tally: &mut Tally,
) -> bool {
    let kept = input.clone();
    let before = current_memory().unwrap_or(0);
    let measured = reset_peak_memory();
    let start = Instant::now();
    let result = worker.run(target.run, input);
    let took = start.elapsed();
    tally.cases += 1;
    if took > tally.slowest {
        tally.slowest = took;
        tally.slowest_input.clone_from(&kept);
    }
    let growth = if measured {
        peak_memory().unwrap_or(0).saturating_sub(before)
    } else {
        0
    };
    tally.peak_growth = tally.peak_growth.max(growth);
    match result {
        Ok(CaseResult::Done(Outcome::Accepted)) => tally.accepted += 1,
        Ok(CaseResult::Done(Outcome::Refused)) => tally.refused += 1,
        Ok(CaseResult::Panicked(message)) => {
            tally.finds.push(save_find(
                target.name,
                index,
                &kept,
                &format!("panic: {message}"),
            ));
        }
        Err(why) => {
            tally.finds.push(save_find(target.name, index, &kept, &why));
            return false;
        }
    }
    if growth > MEMORY_LIMIT_BYTES {
        tally.finds.push(save_find(
            target.name,
            index,
            &kept,
            &format!("resident memory grew by {growth} bytes"),
        ));
    }
    true
}

fn fuzz_target(target: &Target, cases: u64, seconds: u64, seed: u64) -> Tally {
    let mut tally = Tally::default();
    let mut worker = Worker::new();
    for (name, input) in regression_inputs(target.name) {
        let before = tally.finds.len();
        if !one_case(&worker, target, u64::MAX, input, &mut tally) {
            worker = Worker::new();
        }
        if tally.finds.len() > before
            && let Some(last) = tally.finds.last_mut()
        {
            last.push_str(&format!(" [regression input {name}]"));
        }
    }
    let seeds = (target.seeds)();
    for seed_input in &seeds {
        if !one_case(
            &worker,
            target,
            u64::MAX - 1,
            seed_input.clone(),
            &mut tally,
        ) {
            worker = Worker::new();
        }
    }
    let mut rng = Rng::new(seed ^ target.name.len() as u64 ^ 0x5EED);
    let start = Instant::now();
    let budget = Duration::from_secs(seconds);
    for index in 0..cases {
        if start.elapsed() > budget || tally.finds.len() >= 20 {
            break;
        }
        let a = &seeds[rng.below(seeds.len())];
        let b = &seeds[rng.below(seeds.len())];
        let input = mutate(a, b, &mut rng);
        if !one_case(&worker, target, index, input, &mut tally) {
            worker = Worker::new();
        }
    }
    tally
}

#[test]
fn fuzz_every_target() {
    let cases = env_number("POSESPACE_FUZZ_CASES", 150);
    let seconds = env_number("POSESPACE_FUZZ_SECONDS", 10);
    let seed = env_number("POSESPACE_FUZZ_SEED", 1);
    let only = std::env::var("POSESPACE_FUZZ_TARGETS").unwrap_or_default();
    let mut finds = Vec::new();
    for target in TARGETS {
        if !only.is_empty() && !only.split(',').any(|t| t.trim() == target.name) {
            continue;
        }
        let start = Instant::now();
        let tally = fuzz_target(target, cases, seconds, seed);
        eprintln!(
            "fuzz {}: {} cases in {:.1} s ({} accepted, {} refused), slowest {:.1} ms, peak memory growth {} KiB, {} finds",
            target.name,
            tally.cases,
            start.elapsed().as_secs_f64(),
            tally.accepted,
            tally.refused,
            tally.slowest.as_secs_f64() * 1e3,
            tally.peak_growth / 1024,
            tally.finds.len()
        );
        assert!(tally.cases > 0);
        // The slowest input, to look at (not a find unless over the case limit).
        let dir = finds_dir(target.name);
        if std::fs::create_dir_all(&dir).is_ok() {
            let _ = std::fs::write(dir.join("slowest.bin"), &tally.slowest_input);
        }
        finds.extend(tally.finds);
    }
    assert!(finds.is_empty(), "fuzz finds:\n{}", finds.join("\n"));
}

#[test]
fn the_mutations_change_inputs_and_stay_reproducible() {
    let seed = b"{\"count\": 12, \"name\": \"a\"}".to_vec();
    let mut a = Rng::new(7);
    let mut b = Rng::new(7);
    let mut changed = 0;
    for _ in 0..100 {
        let x = mutate(&seed, b"xyz", &mut a);
        let y = mutate(&seed, b"xyz", &mut b);
        assert_eq!(x, y, "the same seed gives the same cases");
        changed += usize::from(x != seed);
    }
    assert!(changed > 80, "{changed} of 100 mutations changed the input");
}
