//! What the command-line tests share: running the real binary and checking how it ended.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `posespace COMMAND ARGS...` and collects what it printed.
pub fn posespace(command: &str, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_posespace"))
        .arg(command)
        .args(args)
        .output()
        .unwrap()
}

/// The run succeeded (stderr shown otherwise).
pub fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The run failed on bad input: exit status 2, nothing on stdout, and stderr saying each of
/// `expected`.
pub fn assert_input_error(out: &Output, expected: &[&str]) {
    assert_eq!(
        out.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "nothing on stdout on error");
    let err = String::from_utf8_lossy(&out.stderr);
    for e in expected {
        assert!(err.contains(e), "stderr {err:?} lacks {e:?}");
    }
}

/// The header and the numbers of a CSV that `bake` writes (`frame,<shape>,...`, one row per frame).
pub fn parse_csv(bytes: &[u8]) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = String::from_utf8(bytes.to_vec()).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}
