//! `posespace inspect` end to end: the real binary on the shared models, the built-in demo, a project
//! on disk, and broken files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::cli_support;

/// The folder with the real test models: `$POSESPACE_SHARED/gltf`, else `<crate>/../shared/gltf`.
fn models_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared).join("gltf"),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf"),
    }
}

/// The path of model `relative`, or `None` with a note when it is missing outside CI (under
/// `CI=true` a missing model fails the test).
#[allow(clippy::print_stderr)] // The skip note is for whoever runs the tests.
fn model(relative: &str) -> Option<PathBuf> {
    let path = models_dir().join(relative);
    if path.is_file() {
        return Some(path);
    }
    let message = format!("test model {} is missing", path.display());
    assert!(
        !std::env::var("CI").is_ok_and(|ci| ci == "true"),
        "{message} (CI=true: shared/gltf must be present)"
    );
    eprintln!("note: {message}; skipping");
    None
}

fn inspect(args: &[&str]) -> Output {
    cli_support::posespace("inspect", args)
}

fn succeed(args: &[&str]) -> String {
    let out = inspect(args);
    assert!(
        out.status.success(),
        "inspect {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    serde_json::from_str(&succeed(&all)).unwrap()
}

fn close(got: &Value, want: &Value) -> bool {
    let (g, w) = (got.as_f64().unwrap(), want.as_f64().unwrap());
    // expected.json rounds to 6 decimals.
    (g - w).abs() <= 1e-5 + 1e-6 * w.abs()
}

fn usize_of(v: &Value) -> usize {
    v.as_u64().unwrap() as usize
}

/// The mismatches between an inspect report's mesh and an `expected.json` entry.
fn compare(mesh: &Value, want: &Value) -> Vec<String> {
    let mut bad = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            bad.push(what);
        }
    };
    check(
        mesh["nodes"] == want["nodes"],
        format!("nodes {}", mesh["nodes"]),
    );
    let joints: Vec<&Value> = mesh["skins"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| &s["joints"])
        .collect();
    let want_joints: Vec<&Value> = want["skins"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| &s["joints"])
        .collect();
    check(joints == want_joints, format!("skin joints {joints:?}"));
    let clips: Vec<&Value> = mesh["animations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| &a["name"])
        .collect();
    check(
        clips.len() == want["animations"].as_array().unwrap().len(),
        format!("animations {clips:?}"),
    );
    let meshes = mesh["meshes"].as_array().unwrap();
    let want_meshes = want["meshes"].as_array().unwrap();
    check(
        meshes.len() == want_meshes.len(),
        format!("{} meshes", meshes.len()),
    );
    for (m, (mesh, want)) in meshes.iter().zip(want_meshes).enumerate() {
        if let Some(names) = want["target_names"].as_array() {
            let got: Vec<&Value> = mesh["targets"]
                .as_array()
                .unwrap()
                .iter()
                .map(|t| &t["name"])
                .collect();
            check(
                got == names.iter().collect::<Vec<_>>(),
                format!("mesh {m} target names {got:?}"),
            );
        }
        let prims = mesh["primitives"].as_array().unwrap();
        let want_prims = want["primitives"].as_array().unwrap();
        check(
            prims.len() == want_prims.len(),
            format!("mesh {m}: {} primitives", prims.len()),
        );
        for (p, (prim, want)) in prims.iter().zip(want_prims).enumerate() {
            let at = format!("mesh {m} primitive {p}");
            check(
                prim["vertices"] == want["vertices"],
                format!("{at} vertices"),
            );
            check(prim["indices"] == want["indices"], format!("{at} indices"));
            check(
                usize_of(&prim["triangles"]) * 3 == usize_of(&want["indices"]),
                format!("{at} triangles"),
            );
            check(prim["skinned"] == want["skinned"], format!("{at} skinned"));
            let from_file = prim["normals"] == "file";
            check(
                Value::Bool(from_file) == want["has_normals"],
                format!("{at} normals {}", prim["normals"]),
            );
            let targets = prim["targets"].as_array().unwrap();
            let want_targets = want["targets"].as_array().unwrap();
            check(
                targets.len() == want_targets.len(),
                format!("{at}: {} targets", targets.len()),
            );
            for (t, (target, want)) in targets.iter().zip(want_targets).enumerate() {
                let at = format!("{at} target {t}");
                check(
                    close(&target["position_l1"], &want["POSITION_l1"]),
                    format!("{at} position L1 {}", target["position_l1"]),
                );
                check(
                    target["nonzero_vertices"] == want["POSITION_nonzero_vertices"],
                    format!("{at} moved vertices {}", target["nonzero_vertices"]),
                );
                if want.get("NORMAL_l1").is_some() {
                    check(
                        target["normal_l1"].is_number()
                            && close(&target["normal_l1"], &want["NORMAL_l1"]),
                        format!("{at} normal L1 {}", target["normal_l1"]),
                    );
                    check(
                        target["normal_nonzero_vertices"] == want["NORMAL_nonzero_vertices"],
                        format!("{at} normal vertices"),
                    );
                }
            }
        }
    }
    bad
}

#[test]
fn every_shared_model_matches_expected_json() {
    let Some(expected) = model("expected.json") else {
        return;
    };
    let expected: Value =
        serde_json::from_str(&std::fs::read_to_string(expected).unwrap()).unwrap();
    let entries = expected.as_object().unwrap();
    assert!(entries.len() >= 8, "expected.json lists {}", entries.len());
    let mut failures = Vec::new();
    for (relative, want) in entries {
        let Some(path) = model(relative) else {
            continue;
        };
        let report = json(&[path.to_str().unwrap()]);
        assert_eq!(report["kind"], "mesh");
        assert_eq!(report["project"], Value::Null);
        let bad = compare(&report["mesh"], want);
        if !bad.is_empty() {
            failures.push(format!("{relative}: {}", bad.join("; ")));
        }
        let totals = &report["mesh"]["totals"];
        let vertices: usize = want["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|m| m["primitives"].as_array().unwrap())
            .map(|p| usize_of(&p["vertices"]))
            .sum();
        assert_eq!(usize_of(&totals["vertices"]), vertices, "{relative} totals");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn robot_expressive_lists_its_expressions_and_fixed_weights() {
    let Some(path) = model("RobotExpressive/RobotExpressive.glb") else {
        return;
    };
    let path = path.to_str().unwrap();
    let report = json(&[path]);
    let mesh = &report["mesh"];
    let head = mesh["meshes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "Head")
        .unwrap();
    let shapes: Vec<&str> = head["targets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["shape"].as_str().unwrap())
        .collect();
    assert_eq!(shapes, ["Head/Angry", "Head/Surprised", "Head/Sad"]);
    assert_eq!(mesh["totals"]["shapes"], 3);
    assert_eq!(mesh["import"]["normalized_skin_weights"], 752);
    assert_eq!(mesh["animations"].as_array().unwrap().len(), 14);
    let text = succeed(&[path]);
    for line in [
        "Head/Angry",
        "Head/Surprised",
        "Head/Sad",
        "752 skin weights normalized",
    ] {
        assert!(text.contains(line), "text lacks {line:?}:\n{text}");
    }
}

#[test]
fn fox_shows_24_joints_and_3_clips() {
    let Some(path) = model("Fox/Fox.glb") else {
        return;
    };
    let path = path.to_str().unwrap();
    let report = json(&[path]);
    assert_eq!(report["mesh"]["skins"][0]["joints"], 24);
    let clips: Vec<&str> = report["mesh"]["animations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert_eq!(clips, ["Survey", "Walk", "Run"]);
    let prim = &report["mesh"]["meshes"][0]["primitives"][0];
    assert_eq!(prim["normals"], "generated");
    assert_eq!(prim["skinned"], true);
    let text = succeed(&[path]);
    assert!(text.contains("24 joints"), "{text}");
    assert!(text.contains("Survey"), "{text}");
}

#[test]
fn the_demo_is_inspected_without_a_file() {
    let report = json(&[]);
    assert_eq!(report["schema"], 1);
    assert_eq!(report["kind"], "project");
    assert_eq!(report["builtin"], true);
    assert_eq!(report["mesh"]["totals"]["shapes"], 9);
    let regions = report["project"]["regions"].as_array().unwrap();
    assert_eq!(regions.len(), 1);
    let arm = &regions[0];
    assert_eq!(arm["name"], "arm");
    let dofs: Vec<&str> = arm["dofs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(dofs, ["shoulder_abduct", "shoulder_flex", "elbow_flex"]);
    assert_eq!(arm["rest_pose"], "rest");
    assert_eq!(arm["error"], Value::Null);
    assert_eq!(arm["space"]["samples"], 10);
    assert_eq!(arm["space"]["rank"], 3);
    assert_eq!(arm["space"]["cospherical_cells"], 3);
    assert_eq!(arm["space"]["symmetric"], true);
    let coverage = &arm["coverage"];
    let fraction = coverage["fraction"].as_f64().unwrap();
    assert!(fraction > 0.0 && fraction < 1.0, "{fraction}");
    let (lo, hi) = (
        coverage["ci95"][0].as_f64().unwrap(),
        coverage["ci95"][1].as_f64().unwrap(),
    );
    assert!(lo <= fraction && fraction <= hi);
    // The demo's poses span the prism over the triangle abduct + flex <= 90 times the whole elbow
    // range: exactly half the box.
    assert!(lo <= 0.5 && 0.5 <= hi, "[{lo}, {hi}]");
    assert_eq!(coverage["samples"], 20_000);
    // Worst: abduct 90, flex 90 (at either elbow end), √½ from the hypotenuse's midpoint.
    let worst = &coverage["worst"];
    assert_eq!(worst["values"].as_array().unwrap().len(), 3);
    assert_eq!(worst["values"][0], 90.0);
    assert_eq!(worst["values"][1], 90.0);
    assert!((worst["distance"].as_f64().unwrap() - 0.5f64.sqrt()).abs() < 1e-9);
    // Sculpting abduct 90 + flex 90 adds the pyramid over the hypotenuse face: a third of the box.
    let next = &arm["next_pose"];
    assert_eq!(next["values"][0], 90.0);
    assert_eq!(next["values"][1], 90.0);
    assert!((next["added_coverage"].as_f64().unwrap() - 1.0 / 3.0).abs() < 1e-9);
    // Seeded: the same figures every time; --samples and --seed are honoured.
    assert_eq!(succeed(&["--json"]), succeed(&["--json"]));
    let small = json(&["--samples", "500", "--seed", "9"]);
    assert_eq!(small["project"]["regions"][0]["coverage"]["samples"], 500);
    assert_eq!(small["project"]["regions"][0]["coverage"]["seed"], 9);
}

#[test]
fn text_mode_prints_the_key_lines() {
    let text = succeed(&[]);
    for line in [
        "file        assets/demo_arm.project.json (built in)",
        "kind        project",
        "mesh        demo_arm.glb",
        "shapes      9",
        "regions     1",
        "region arm",
        "shoulder_abduct  shoulder  swing_z",
        "elbow_flex       elbow     rotate_y",
        "abduct_45_flex_45",
        "(rest)",
        "  extrapolation  clamp",
        "  space          10 samples, rank 3,",
        "  coverage       ",
        "of the DOF box (95 % CI ",
        "  worst          shoulder_abduct 90, shoulder_flex 90, elbow_flex ",
        "distance 0.7071",
        "  next pose      shoulder_abduct 90, shoulder_flex 90,",
        "adds 33.33 % coverage",
    ] {
        assert!(text.contains(line), "text lacks {line:?}:\n{text}");
    }
    let Some(path) = model("SimpleSkin/SimpleSkin.gltf") else {
        return;
    };
    let text = succeed(&[path.to_str().unwrap()]);
    for line in [
        "kind        mesh",
        "nodes       3",
        "meshes      1 (1 primitive, 10 vertices, 8 triangles)",
        "skins       1: skin0 (2 joints)",
        "import      0 warnings, 0 skin weights normalized, 1 primitive with generated normals",
        "  primitive  vertices  triangles  normals    skinned",
        "  0                10          8  generated  yes",
    ] {
        assert!(text.contains(line), "text lacks {line:?}:\n{text}");
    }
}

/// The demo project and mesh written to `dir`, with `edit` applied to the project JSON.
fn demo_on_disk(dir: &Path, edit: impl FnOnce(&mut Value)) -> PathBuf {
    std::fs::write(dir.join("demo_arm.glb"), posespace::demo::DEMO_MESH_GLB).unwrap();
    let mut project: Value = serde_json::from_str(posespace::demo::DEMO_PROJECT_JSON).unwrap();
    edit(&mut project);
    let path = dir.join("arm.json");
    std::fs::write(&path, serde_json::to_string_pretty(&project).unwrap()).unwrap();
    path
}

#[test]
fn a_project_on_disk_shows_disabled_poses_fade_and_a_flat_region() {
    let dir = tempfile::tempdir().unwrap();
    let path = demo_on_disk(dir.path(), |p| {
        let region = &mut p["regions"][0];
        // Keep only the poses at elbow 0: a flat (rank 2) pose set.
        for pose in region["poses"].as_array_mut().unwrap() {
            if pose["values"][2] != 0.0 {
                pose["enabled"] = Value::Bool(false);
            }
        }
        region["settings"]["extrapolation"] = serde_json::json!({"mode": "fade", "radius": 0.5});
    });
    let report = json(&[path.to_str().unwrap()]);
    assert_eq!(report["builtin"], false);
    assert_eq!(report["file"], path.display().to_string());
    assert_eq!(
        report["mesh"]["file"],
        dir.path().join("demo_arm.glb").display().to_string()
    );
    assert_eq!(report["project"]["mesh"], "demo_arm.glb");
    let arm = &report["project"]["regions"][0];
    assert_eq!(arm["poses"][1]["enabled"], false);
    assert_eq!(arm["poses"][3]["enabled"], true);
    assert_eq!(
        arm["extrapolation"],
        serde_json::json!({"mode": "fade", "radius": 0.5})
    );
    assert_eq!(arm["space"]["samples"], 4);
    assert_eq!(arm["space"]["rank"], 2);
    assert_eq!(arm["coverage"]["fraction"], 0.0);
    // The farthest corner: abduct 90, flex 90, elbow 145: √½ within the plane, 1 off it.
    let worst = &arm["coverage"]["worst"];
    assert_eq!(worst["values"], serde_json::json!([90.0, 90.0, 145.0]));
    assert!((worst["distance"].as_f64().unwrap() - 1.5f64.sqrt()).abs() < 1e-9);
    // Lifting the triangle (area ½) by a full elbow range gives a pyramid of a sixth of the box.
    let next = &arm["next_pose"];
    assert_eq!(next["values"][2], 145.0);
    assert!((next["added_coverage"].as_f64().unwrap() - 1.0 / 6.0).abs() < 1e-9);
    let text = succeed(&[path.to_str().unwrap()]);
    assert!(text.contains("(disabled)"), "{text}");
    assert!(text.contains("extrapolation  fade, radius 0.5"), "{text}");
    assert!(text.contains("coverage       0 % of the DOF box"), "{text}");
}

fn assert_input_error(out: &Output, expected: &str) {
    cli_support::assert_input_error(out, &[expected]);
}

#[test]
fn broken_files_exit_2_naming_the_file_with_nothing_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let glb = posespace::demo::DEMO_MESH_GLB;
    let truncated = d.join("truncated.glb");
    std::fs::write(&truncated, &glb[..glb.len() / 2]).unwrap();
    let truncated = truncated.to_str().unwrap();
    for args in [vec![truncated], vec![truncated, "--json"]] {
        assert_input_error(
            &inspect(&args),
            &format!("{truncated}: broken GLB container"),
        );
    }
    let broken = d.join("broken.json");
    std::fs::write(
        &broken,
        "{\"format\": \"posespace-project\", \"version\": 1,\n  \"mesh\": [",
    )
    .unwrap();
    let broken = broken.to_str().unwrap();
    assert_input_error(&inspect(&[broken, "--json"]), &format!("{broken}:2:"));
    let gltf = d.join("garbage.gltf");
    std::fs::write(&gltf, "not json at all").unwrap();
    let gltf = gltf.to_str().unwrap();
    assert_input_error(&inspect(&[gltf]), &format!("{gltf}: malformed glTF JSON"));
    let nowhere = d.join("nowhere.glb");
    let nowhere = nowhere.to_str().unwrap();
    assert_input_error(&inspect(&[nowhere]), &format!("{nowhere}: cannot read"));
    let other = d.join("notes.txt");
    std::fs::write(&other, "hello").unwrap();
    let other = other.to_str().unwrap();
    assert_input_error(&inspect(&[other]), &format!("{other}: not a mesh"));
    // A good project whose mesh is broken names both files.
    let sub = d.join("project");
    std::fs::create_dir(&sub).unwrap();
    let project = demo_on_disk(&sub, |_| {});
    std::fs::write(sub.join("demo_arm.glb"), &glb[..100]).unwrap();
    let project = project.to_str().unwrap();
    let out = inspect(&[project, "--json"]);
    assert_input_error(&out, &format!("{project}: mesh: "));
    assert_input_error(&out, "demo_arm.glb: broken GLB container");
    let out = inspect(&["--samples", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}
