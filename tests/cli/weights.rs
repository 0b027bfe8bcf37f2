//! `posespace weights` end to end: the real binary, real files, its output and its errors.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Output;

use crate::cli_support;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn weights(args: &[&str]) -> Output {
    cli_support::posespace("weights", args)
}

fn rows(out: &Output) -> Vec<Vec<String>> {
    String::from_utf8(out.stdout.clone())
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

const SQUARE: &str = "name,abduct,flex\nrest,0,0\nup,90,0\nfwd,0,90\nboth,90,90\n";

#[test]
fn weights_of_queries_by_dof_name() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.csv", SQUARE);
    let q = write(dir.path(), "q.csv", "flex,abduct\n0,45\n45,45\n90,200\n");
    let out = weights(&["--samples", &s, "--queries", &q]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = rows(&out);
    assert_eq!(table[0], ["rest", "up", "fwd", "both"]);
    let num = |r: usize, c: usize| table[r][c].parse::<f64>().unwrap();
    assert!(
        (num(1, 0) - 0.5).abs() < 1e-12 && (num(1, 1) - 0.5).abs() < 1e-12,
        "halfway up"
    );
    for c in 0..4 {
        assert!(
            (num(2, c) - 0.25).abs() < 1e-12,
            "the centre of a co-spherical square uses all four"
        );
    }
    // Beyond the box: clamped onto the edge between "up" and "both".
    assert!((num(3, 1) - 0.0).abs() < 1e-12 && (num(3, 3) - 1.0).abs() < 1e-12);
}

#[test]
fn unnamed_samples_fade_and_ranges() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.csv", "a,b\n0,0\n90,0\n0,90\n");
    let q = write(dir.path(), "q.csv", "a,b\n300,0\n");
    let out = weights(&[
        "--samples",
        &s,
        "--queries",
        &q,
        "--extrapolation",
        "fade:0.5",
        "--range",
        "a=0:100",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = rows(&out);
    assert_eq!(table[0], ["s0", "s1", "s2"]);
    // 300 is 2 normalised units past the hull: fully faded to the all-zero rest sample.
    assert_eq!(table[1][0].parse::<f64>().unwrap(), 1.0);
}

fn assert_input_error(out: &Output, expected: &str) {
    cli_support::assert_input_error(out, &[expected]);
}

#[test]
fn bad_input_is_reported_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = write(d, "s.csv", SQUARE);
    let cases: Vec<(String, &str)> = vec![
        (
            write(d, "nan.csv", "abduct,flex\n1,2\n3,nan\n"),
            "nan.csv:3:3: 'nan' is not a finite number",
        ),
        (
            write(d, "word.csv", "abduct,flex\n1,two\n"),
            "word.csv:2:3: 'two' is not a number",
        ),
        (
            write(d, "wide.csv", "abduct,flex\n1,2,3\n"),
            "wide.csv:2:5: 3 fields, but the header has 2 columns",
        ),
        (
            write(d, "unknown.csv", "abduct,twist\n1,2\n"),
            "unknown.csv:1:8: unknown DOF 'twist'",
        ),
        (
            write(d, "missing.csv", "abduct\n1\n"),
            "missing.csv:1:1: missing DOF column 'flex'",
        ),
        (
            write(d, "empty.csv", ""),
            "empty.csv:1:1: the file is empty",
        ),
    ];
    for (q, expected) in cases {
        assert_input_error(&weights(&["--samples", &s, "--queries", &q]), expected);
    }
    let q = write(d, "q.csv", "abduct,flex\n1,2\n");
    let dup = write(
        d,
        "dup.csv",
        "name,abduct,flex\nrest,0,0\nup,90,0\nagain,90,0\n",
    );
    assert_input_error(
        &weights(&["--samples", &dup, "--queries", &q]),
        "dup.csv:4:1: sample 'again' is the same pose as sample 'up' (line 3)",
    );
    let nan = write(d, "snan.csv", "abduct,flex\n0,0\ninf,1\n");
    assert_input_error(
        &weights(&["--samples", &nan, "--queries", &q]),
        "snan.csv:3:1: 'inf' is not a finite number",
    );
    assert_input_error(
        &weights(&["--samples", &s, "--queries", &q, "--range", "elbow=0:90"]),
        "unknown DOF 'elbow'",
    );
    assert_input_error(
        &weights(&["--samples", &s, "--queries", &q, "--range", "flex=9:1"]),
        "MIN < MAX",
    );
    let nowhere = d.join("nowhere.csv").display().to_string();
    assert_input_error(
        &weights(&["--samples", &nowhere, "--queries", &q]),
        "nowhere.csv:1:1: cannot read the file",
    );
    let out = weights(&[
        "--samples",
        &s,
        "--queries",
        &q,
        "--extrapolation",
        "sideways",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
