//! `posespace export PROJECT --gltf RIG.glb`: the rig as one glTF, read back by posespace's own
//! importer, its baked weights against `posespace bake`, and the Khronos validator.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::cli_support::{assert_success, parse_csv, posespace};
use posespace::mesh::{AnimatedProperty, MeshAsset, import_fbx, import_gltf};

fn demo_project_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo_arm.project.json")
}

/// `$POSESPACE_SHARED/fbx/NAME`, or `None` (failing under `CI=true`) when it is missing.
fn shared_fbx(name: &str) -> Option<PathBuf> {
    let base = match std::env::var_os("POSESPACE_SHARED") {
        Some(s) if !s.is_empty() => PathBuf::from(s),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"),
    };
    let path = base.join("fbx").join(name);
    if path.is_file() {
        return Some(path);
    }
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        panic!(
            "{} is missing (CI=true: shared/fbx must be present)",
            path.display()
        );
    }
    eprintln!("note: {} is missing; skipping", path.display());
    None
}

/// Runs the Khronos validator on `file` when `POSESPACE_GLTF_VALIDATOR` names it (required
/// under `CI=true`): the file must have no errors.
fn validate(file: &Path) {
    let Some(module) = std::env::var_os("POSESPACE_GLTF_VALIDATOR").filter(|m| !m.is_empty())
    else {
        if std::env::var("CI").is_ok_and(|ci| ci == "true") {
            panic!("CI=true: set POSESPACE_GLTF_VALIDATOR to the installed gltf-validator module");
        }
        eprintln!(
            "note: POSESPACE_GLTF_VALIDATOR is unset; not validating {}",
            file.display()
        );
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/validate_gltf.js");
    let out = Command::new("node")
        .arg(script)
        .arg(file)
        .env("POSESPACE_GLTF_VALIDATOR", module)
        .output()
        .expect("node runs");
    let summary = String::from_utf8_lossy(&out.stdout);
    eprintln!("validator on {}: {summary}", file.display());
    assert!(
        out.status.success(),
        "{} is not valid glTF: {summary}{}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(summary.trim()).unwrap();
    assert_eq!(report["errors"], 0);
}

/// The exported clip's morph weights of shape `shape` at each of its keys.
fn clip_weights(rig: &MeshAsset, shape: &str) -> Vec<f32> {
    let info = rig
        .find_shape(shape)
        .unwrap_or_else(|| panic!("no shape {shape}"));
    let instance = rig.instances.iter().find(|i| i.mesh == info.mesh).unwrap();
    let clip = &rig.animations[0];
    let channel = clip
        .channels
        .iter()
        .find(|c| c.node == instance.node && c.property() == AnimatedProperty::Weights)
        .expect("a morph-weights channel");
    channel
        .times
        .iter()
        .map(|&t| clip.sample_weights(instance.node, t).unwrap()[info.target])
        .collect()
}

/// Every column of `posespace bake`'s CSV equals the clip's weights for that shape.
fn assert_baked_weights_match(rig: &MeshAsset, bake_csv: &[u8]) {
    let (header, rows) = parse_csv(bake_csv);
    assert!(header.len() > 1, "the project drives shapes");
    for (c, shape) in header.iter().enumerate().skip(1) {
        let weights = clip_weights(rig, shape);
        assert_eq!(
            weights.len(),
            rows.len(),
            "{shape}: one key per baked frame"
        );
        for (f, (got, row)) in weights.iter().zip(&rows).enumerate() {
            let want = row[c];
            assert!(
                (f64::from(*got) - want).abs() < 1e-6,
                "{shape} frame {f}: clip {got} != bake {want}"
            );
        }
    }
}

fn demo_csv(dir: &Path) -> PathBuf {
    let mut csv = String::from("frame,arm/elbow_flex,arm/shoulder_abduct,arm/shoulder_flex\n");
    for i in 0..60 {
        let t = i as f64 / 30.0;
        let (a, f, e) = (
            50.0 + 55.0 * (2.0 * t).sin(),
            40.0 + 45.0 * (1.3 * t).cos(),
            75.0 + 72.0 * (0.9 * t).sin(),
        );
        csv.push_str(&format!("{i},{e},{a},{f}\n"));
    }
    let path = dir.join("anim.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

#[test]
fn the_demo_rig_with_a_csv_clip_round_trips_and_matches_bake() {
    let dir = tempfile::tempdir().unwrap();
    let project = demo_project_file();
    let anim = demo_csv(dir.path());
    let rig_path = dir.path().join("rig.glb");
    let out = posespace(
        "export",
        &[
            project.to_str().unwrap(),
            "--gltf",
            rig_path.to_str().unwrap(),
            "--animation",
            anim.to_str().unwrap(),
        ],
    );
    assert_success(&out);
    let baked = posespace(
        "bake",
        &[
            project.to_str().unwrap(),
            "--animation",
            anim.to_str().unwrap(),
        ],
    );
    assert_success(&baked);

    let rig = import_gltf(&rig_path).unwrap();
    let source = posespace::rig::load_project(&project).unwrap().asset;
    assert_eq!(rig.vertex_count(), source.vertex_count());
    assert_eq!(rig.skins.len(), source.skins.len());
    let names = |a: &MeshAsset| a.shapes().into_iter().map(|s| s.name).collect::<Vec<_>>();
    assert_eq!(names(&rig), names(&source), "every corrective, by name");
    for (a, b) in rig.meshes[0].primitives[0]
        .targets
        .iter()
        .zip(&source.meshes[0].primitives[0].targets)
    {
        assert_eq!(a.position_deltas, b.position_deltas);
    }
    assert_eq!(rig.animations.len(), 1);
    let clip = &rig.animations[0];
    assert!(
        clip.channels
            .iter()
            .any(|c| c.property() == AnimatedProperty::Rotation),
        "the joint animation is in the clip"
    );
    assert_baked_weights_match(&rig, &baked.stdout);
    // Nothing but the rig is left in the folder.
    let mut files: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, ["anim.csv", "rig.glb"]);
    validate(&rig_path);

    // Without a clip: the rig alone.
    let still = dir.path().join("still.glb");
    assert_success(&posespace(
        "export",
        &[project.to_str().unwrap(), "--gltf", still.to_str().unwrap()],
    ));
    assert!(import_gltf(&still).unwrap().animations.is_empty());
    validate(&still);
}

/// A project on the barbarian: one region on a joint the idle clip rotates, whose bent pose
/// has the shape `Sphere/Left`.
fn barbarian_project(dir: &Path, fbx: &Path) -> PathBuf {
    let asset = import_fbx(fbx).unwrap();
    let clip = &asset.animations[0];
    let joints: Vec<usize> = asset.skins.iter().flat_map(|s| s.joints.clone()).collect();
    let joint = clip
        .channels
        .iter()
        .find(|c| c.property() == AnimatedProperty::Rotation && joints.contains(&c.node))
        .map(|c| asset.nodes[c.node].name.clone())
        .expect("the idle clip rotates a joint");
    let project = serde_json::json!({
        "format": "posespace-project",
        "version": 1,
        "mesh": fbx.to_str().unwrap(),
        "regions": [{
            "name": "body",
            "dofs": [{"name": "bend", "joint": joint, "channel": "rotate_x", "min": -30.0, "max": 30.0, "default": 0.0}],
            "poses": [
                {"name": "rest", "values": [0.0]},
                {"name": "bent", "values": [10.0], "shape": "Sphere/Left"},
                {"name": "back", "values": [-10.0], "shape": "Sphere/Right"}
            ],
            "settings": {"extrapolation": {"mode": "clamp"}, "rest_pose": "rest"}
        }]
    });
    let path = dir.join("barbarian.project.json");
    std::fs::write(&path, serde_json::to_string_pretty(&project).unwrap()).unwrap();
    path
}

#[test]
fn an_fbx_rig_with_its_clip_round_trips_and_matches_bake() {
    let Some(fbx) = shared_fbx("blender_293_barbarian_7400_binary.fbx") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let project = barbarian_project(dir.path(), &fbx);
    let rig_path = dir.path().join("barbarian.glb");
    let out = posespace(
        "export",
        &[
            project.to_str().unwrap(),
            "--gltf",
            rig_path.to_str().unwrap(),
            "--animation",
            fbx.to_str().unwrap(),
        ],
    );
    assert_success(&out);
    let baked = posespace(
        "bake",
        &[
            project.to_str().unwrap(),
            "--animation",
            fbx.to_str().unwrap(),
        ],
    );
    assert_success(&baked);
    let rig = import_gltf(&rig_path).unwrap();
    let source = import_fbx(&fbx).unwrap();
    assert_eq!(rig.vertex_count(), source.vertex_count());
    let names = |a: &MeshAsset| a.shapes().into_iter().map(|s| s.name).collect::<Vec<_>>();
    assert_eq!(names(&rig), names(&source));
    assert_baked_weights_match(&rig, &baked.stdout);
    let (_, rows) = parse_csv(&baked.stdout);
    assert!(
        rows.iter().any(|r| r[1..].iter().any(|&w| w > 1e-3)),
        "the clip drives a corrective"
    );
    validate(&rig_path);
}

#[test]
fn an_fbx_with_inbetweens_exports_every_target() {
    let Some(fbx) = shared_fbx("maya_blend_inbetween_7500_binary.fbx") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let rig_path = dir.path().join("inbetween.glb");
    assert_success(&posespace(
        "export",
        &[fbx.to_str().unwrap(), "--gltf", rig_path.to_str().unwrap()],
    ));
    let rig = import_gltf(&rig_path).unwrap();
    let source = import_fbx(&fbx).unwrap();
    assert_eq!(rig.meshes[0].target_names, source.meshes[0].target_names);
    assert_eq!(rig.meshes[0].target_names.len(), 5, "2 + 3 targets");
    assert_eq!(rig.vertex_count(), source.vertex_count());
    validate(&rig_path);
}

#[test]
fn bad_export_arguments_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let project = demo_project_file();
    let rig = dir.path().join("rig.glb");
    let not_there = dir.path().join("none.fbx");
    let out = posespace(
        "export",
        &[
            project.to_str().unwrap(),
            "--gltf",
            rig.to_str().unwrap(),
            "--animation",
            not_there.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("none.fbx"));
    assert!(!rig.exists(), "nothing written on error");
    let fbx = dir.path().join("junk.fbx");
    std::fs::write(&fbx, b"not an fbx").unwrap();
    let out = posespace(
        "export",
        &[fbx.to_str().unwrap(), "--gltf", rig.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("junk.fbx"));
}
