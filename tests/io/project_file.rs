//! The project file: byte-exact round trips, saves that never lose work, located errors for broken or
//! inconsistent files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::demo::{DEMO_MESH_GLB, DEMO_PROJECT_JSON, demo_project};
use posespace::rig::file::backup_path;
use posespace::rig::{ProjectError, load_project, parse_project, read_project, save_project};
use std::path::{Path, PathBuf};

fn demo_dir() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("demo_arm.glb"), DEMO_MESH_GLB).unwrap();
    let path = dir.path().join("arm.posespace.json");
    std::fs::write(&path, DEMO_PROJECT_JSON).unwrap();
    (dir, path)
}

#[test]
fn load_then_save_gives_the_same_bytes() {
    let (_dir, path) = demo_dir();
    let loaded = load_project(&path).unwrap();
    save_project(&loaded.project, &path).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), DEMO_PROJECT_JSON);
    assert_eq!(loaded.project.to_json(), DEMO_PROJECT_JSON);
    // The embedded demo agrees with the files.
    assert_eq!(demo_project().unwrap().project, loaded.project);
}

#[test]
fn saving_keeps_the_previous_file_and_an_interrupted_save_loses_nothing() {
    let (_dir, path) = demo_dir();
    let mut project = read_project(&path).unwrap();
    project.regions[0].poses[1].name = "elbow_ninety".into();
    save_project(&project, &path).unwrap();
    assert_eq!(
        std::fs::read_to_string(backup_path(&path)).unwrap(),
        DEMO_PROJECT_JSON,
        "previous kept as .bak"
    );
    assert_eq!(read_project(&path).unwrap(), project);
    let temporaries = |dir: &Path| -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".saving"))
            .collect()
    };
    let dir = path.parent().unwrap().to_owned();
    assert!(
        temporaries(&dir).is_empty(),
        "no temporary file left behind"
    );
    // Interrupted: a killed save leaves its temporary file (random name) and never renames it; the
    // project on disk is untouched and a later save completes normally beside it.
    let stale = dir.join(".arm.posespace.json.a1B2c3.saving");
    let mut changed = project.clone();
    changed.regions[0].poses.pop();
    std::fs::write(&stale, changed.to_json()).unwrap();
    assert_eq!(read_project(&path).unwrap(), project);
    save_project(&changed, &path).unwrap();
    assert_eq!(read_project(&path).unwrap(), changed);
    // A fresh leftover may belong to a save in progress elsewhere: it is kept.
    assert!(stale.exists());
}

fn parse(text: &str) -> Result<posespace::rig::Project, ProjectError> {
    parse_project(Path::new("broken.json"), text)
}

#[test]
fn two_hundred_corruptions_each_give_an_error_and_none_panics() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = DEMO_PROJECT_JSON.as_bytes();
    let mut state = 0x5EED_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for case in 0..200 {
        let mut corrupt = bytes.to_vec();
        if case % 2 == 0 {
            // Truncated anywhere before the closing brace.
            let at = (next() % (bytes.len() as u64 - 2)) as usize;
            corrupt.truncate(at);
        } else {
            // One to four bytes with their top bit flipped: never valid UTF-8 JSON.
            for _ in 0..=(next() % 4) {
                let at = (next() % bytes.len() as u64) as usize;
                corrupt[at] ^= 0x80;
            }
        }
        let path = dir.path().join("broken.json");
        std::fs::write(&path, &corrupt).unwrap();
        let err = read_project(&path).expect_err(&format!("corruption {case} was accepted"));
        assert!(
            err.to_string().starts_with(&path.display().to_string()),
            "{err}"
        );
    }
    // Random byte changes that may or may not keep the file valid: never a panic.
    for _ in 0..500 {
        let mut corrupt = bytes.to_vec();
        let at = (next() % bytes.len() as u64) as usize;
        corrupt[at] = (next() % 128) as u8;
        let _ = parse(&String::from_utf8_lossy(&corrupt));
    }
}

#[test]
fn syntax_and_field_errors_are_located() {
    let err = parse("{\n  \"format\": \"posespace-project\",\n  \"version\": 1,\n  \"mesh\": \n}")
        .unwrap_err();
    assert!(matches!(err, ProjectError::Syntax { line: 5, .. }), "{err}");
    let bad_min = DEMO_PROJECT_JSON.replacen("\"min\": 0.0", "\"min\": \"zero\"", 1);
    let err = parse(&bad_min).unwrap_err().to_string();
    assert!(err.contains("regions[0].dofs[0].min"), "{err}");
    let unknown = DEMO_PROJECT_JSON.replacen(
        "\"joint\": \"shoulder\"",
        "\"joint\": \"shoulder\", \"jiont\": 1",
        1,
    );
    let err = parse(&unknown).unwrap_err().to_string();
    assert!(
        err.contains("regions[0].dofs[0]") && err.contains("jiont"),
        "{err}"
    );
    let newer = DEMO_PROJECT_JSON.replacen("\"version\": 2", "\"version\": 7", 1);
    let err = parse(&newer).unwrap_err().to_string();
    assert!(err.contains("newer posespace"), "{err}");
    let other = DEMO_PROJECT_JSON.replacen("posespace-project", "blender-scene", 1);
    assert!(
        parse(&other)
            .unwrap_err()
            .to_string()
            .contains("not a posespace project")
    );
}

#[test]
fn every_validation_problem_is_reported_at_once() {
    let mut project = parse(DEMO_PROJECT_JSON).unwrap();
    let region = &mut project.regions[0];
    region.dofs[1].name = "shoulder_abduct".into(); // duplicate DOF name
    region.dofs[2].min = 200.0; // min above max
    region.poses[2].values.pop(); // wrong value count
    region.poses[3].name = "rest".into(); // duplicate pose name
    region.poses[4].values = region.poses[1].values.clone(); // duplicate pose
    let mut second = region.clone();
    second.name = "arm".into(); // duplicate region name, and its shapes are the first region's
    project.regions.push(second);
    let err = parse(&project.to_json()).unwrap_err();
    let ProjectError::Invalid { problems, .. } = &err else {
        panic!("{err}")
    };
    let text = err.to_string();
    for expected in [
        "regions[0].dofs[1].name: DOF \"shoulder_abduct\" repeats dofs[0]",
        "regions[0].dofs[2]: min 200 must be below max 145",
        "regions[0].poses[2].values: 2 values for 3 DOFs",
        "regions[0].poses[3].name: pose \"rest\" repeats poses[0]",
        "regions[0].poses[4].values: pose \"flex_90\" is the same pose as \"elbow_90\"",
        "regions[1].name: region \"arm\" repeats regions[0]",
        "is already driven by region",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }
    assert!(problems.len() >= 7);
}

#[test]
fn unknown_joints_and_shapes_and_a_missing_mesh_are_reported_against_the_mesh() {
    let (dir, path) = demo_dir();
    let mut project = read_project(&path).unwrap();
    project.regions[0].dofs[2].joint = "elbw".into();
    project.regions[0].poses[1].shape = Some("arm/elbow_99".into());
    save_project(&project, &path).unwrap();
    let text = load_project(&path).unwrap_err().to_string();
    assert!(
        text.contains("regions[0].dofs[2].joint: the mesh has no joint \"elbw\""),
        "{text}"
    );
    assert!(
        text.contains("regions[0].poses[1].shape: the mesh has no shape \"arm/elbow_99\""),
        "{text}"
    );
    std::fs::remove_file(dir.path().join("demo_arm.glb")).unwrap();
    let err = load_project(&path).unwrap_err();
    assert!(matches!(err, ProjectError::Mesh { .. }), "{err}");
    assert!(err.to_string().contains("demo_arm.glb"), "{err}");
}

#[test]
fn problems_of_the_project_and_against_its_mesh_come_in_one_report() {
    let (_dir, path) = demo_dir();
    let text = std::fs::read_to_string(&path).unwrap();
    // A pose with too few values (the project on its own) and an unknown joint (against the mesh).
    let broken = text
        .replacen("\"values\": [0.0, 0.0, 90.0]", "\"values\": [0.0, 90.0]", 1)
        .replacen("\"joint\": \"elbow\"", "\"joint\": \"elbw\"", 1);
    assert_ne!(broken, text);
    std::fs::write(&path, broken).unwrap();
    let text = load_project(&path).unwrap_err().to_string();
    assert!(text.contains("2 problems"), "{text}");
    assert!(text.contains("values: 2 values for 3 DOFs"), "{text}");
    assert!(text.contains("the mesh has no joint \"elbw\""), "{text}");
}
