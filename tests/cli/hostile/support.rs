//! What the hostile-input tests share: a folder holding the demo project, running the binary under a
//! time guard (a regression that hangs fails instead), and FIFOs.

use posespace::demo::{DEMO_MESH_GLB, DEMO_PROJECT_JSON};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The binary under test (`POSESPACE_BIN_UNDER_TEST` overrides it, to show a test failing on an older
/// build).
pub fn binary() -> PathBuf {
    std::env::var_os("POSESPACE_BIN_UNDER_TEST")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_posespace")))
}

/// A temporary folder with the demo mesh and project (`arm.posespace.json`).
pub fn demo_dir() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("demo_arm.glb"), DEMO_MESH_GLB).unwrap();
    let path = dir.path().join("arm.posespace.json");
    std::fs::write(&path, DEMO_PROJECT_JSON).unwrap();
    (dir, path)
}

/// The demo project as JSON, to edit.
pub fn demo_json() -> serde_json::Value {
    serde_json::from_str(DEMO_PROJECT_JSON).unwrap()
}

/// Runs `posespace ARGS...` with nothing on stdin, killing it (and failing the test) after `limit`.
pub fn run_guarded(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(binary())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "posespace {args:?} still ran after {limit:?} (killed); stderr: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs with the default guard of 60 s (generous for a debug build on a loaded machine).
pub fn run(args: &[&str]) -> Output {
    run_guarded(args, Duration::from_secs(60))
}

/// The run ended with exit status 2 and a message containing each of `expected`.
pub fn assert_input_error(out: &Output, expected: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    for e in expected {
        assert!(err.contains(e), "stderr {err:?} lacks {e:?}");
    }
}

/// Makes a FIFO at `path` (with `mkfifo`, as the crate forbids `unsafe`).
pub fn make_fifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Path as text for the command line.
pub fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}
