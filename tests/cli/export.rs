//! `posespace export` end to end: the real binary, real files, what it writes and how it fails.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::demo::demo_project;
use posespace::rig::{export_region, read_project};
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::cli_support;
use cli_support::{assert_input_error, assert_success};

fn demo_project_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo_arm.project.json")
}

fn export(args: &[&str]) -> Output {
    cli_support::posespace("export", args)
}

/// Files in `dir` other than `keep`: no temporary file is left behind.
fn others(dir: &Path, keep: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !keep.contains(&n.as_str()))
        .collect()
}

#[test]
fn one_region_is_one_setup_object() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("arm.json");
    let project = demo_project_file();
    let out = export(&[
        project.to_str().unwrap(),
        "--region",
        "arm",
        "--out",
        out_path.to_str().unwrap(),
    ]);
    assert_success(&out);
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&out_path).unwrap();
    let expected = export_region(&read_project(&project).unwrap(), 0).unwrap();
    assert_eq!(
        text,
        expected.to_json(),
        "the library's setup, byte for byte"
    );
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(value["format"], "posespace-region-setup");
    assert_eq!(value["version"], 1);
    assert_eq!(value["region"], "arm");
    let keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "format",
            "version",
            "region",
            "dofs",
            "working_frame",
            "samples",
            "vertices",
            "simplices",
            "hull_facets",
            "shapes",
            "extrapolation"
        ],
        "stable key order"
    );
    assert_eq!(value["extrapolation"]["mode"], "clamp");
    assert_eq!(value["extrapolation"]["rest"], 0);
    assert!(value["extrapolation"]["radius"].is_null());
    assert!(value["samples"][0]["shape"].is_null());
    assert_eq!(others(dir.path(), &["arm.json"]), Vec::<String>::new());
}

#[test]
fn without_region_every_region_goes_into_an_array_and_the_output_is_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("all.json");
    std::fs::write(&out_path, "old").unwrap();
    let out = export(&[
        demo_project_file().to_str().unwrap(),
        "--out",
        out_path.to_str().unwrap(),
    ]);
    assert_success(&out);
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();
    let setups = value.as_array().unwrap();
    assert_eq!(setups.len(), demo_project().unwrap().project.regions.len());
    assert_eq!(setups[0]["region"], "arm");
    assert_eq!(others(dir.path(), &["all.json"]), Vec::<String>::new());
}

#[test]
fn bad_input_names_the_file_and_keeps_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out_path = d.join("keep.json");
    std::fs::write(&out_path, "old").unwrap();
    let out_arg = out_path.to_str().unwrap();
    let project = demo_project_file();
    let project_arg = project.to_str().unwrap();

    let out = export(&[project_arg, "--region", "leg", "--out", out_arg]);
    assert_input_error(
        &out,
        &[
            "demo_arm.project.json",
            "no region \"leg\"",
            "the project has arm",
        ],
    );

    let missing = d.join("missing.json");
    let out = export(&[missing.to_str().unwrap(), "--out", out_arg]);
    assert_input_error(&out, &["missing.json", "cannot read the project"]);

    let broken = d.join("broken.json");
    std::fs::write(
        &broken,
        "{\n  \"format\": \"posespace-project\",\n  oops\n}\n",
    )
    .unwrap();
    let out = export(&[broken.to_str().unwrap(), "--out", out_arg]);
    assert_input_error(&out, &["broken.json:3:3"]);

    // A region whose poses cannot be triangulated (two poses at the same values).
    let mut duplicate = read_project(&project).unwrap();
    let copy = duplicate.regions[0].poses[1].clone();
    duplicate.regions[0].poses.push(posespace::rig::Pose {
        name: "copy".into(),
        shape: None,
        ..copy
    });
    let duplicate_path = d.join("duplicate.json");
    std::fs::write(&duplicate_path, duplicate.to_json()).unwrap();
    let out = export(&[duplicate_path.to_str().unwrap(), "--out", out_arg]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("duplicate.json"));

    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "old");

    let nowhere = d.join("no/such/dir/out.json");
    let out = export(&[project_arg, "--out", nowhere.to_str().unwrap()]);
    assert_input_error(&out, &["out.json", "cannot write"]);
}
