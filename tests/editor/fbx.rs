//! The editor (egui_kittest, wgpu on the software GPU) opens FBX: a project on a Blender FBX
//! character shows the FBX's blend shapes in the pose list's shape picker, and the FBX file
//! itself opens as a project without regions.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::support::settle;
use std::path::{Path, PathBuf};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::{EditorApp, EditorOptions};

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

fn editor(file: &Path) -> Harness<'static, EditorApp> {
    let config = tempfile::tempdir().unwrap().keep();
    let options = EditorOptions {
        config_dir: Some(config),
        file: Some(file.to_owned()),
        ..EditorOptions::default()
    };
    Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .wgpu()
        .build_eframe(|cc| EditorApp::new(cc, options))
}

fn errors(app: &EditorApp) -> Vec<String> {
    app.views
        .messages
        .iter()
        .filter(|m| m.error)
        .map(|m| m.text.clone())
        .collect()
}

#[test]
fn an_fbx_project_shows_its_blend_shapes_in_the_shape_picker() {
    let Some(fbx) = shared_fbx("blender_293_barbarian_7400_binary.fbx") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let project = serde_json::json!({
        "format": "posespace-project",
        "version": 1,
        "mesh": fbx.to_str().unwrap(),
        "regions": [{
            "name": "head",
            "dofs": [{"name": "nod", "joint": "tête", "channel": "rotate_x", "min": -30.0, "max": 30.0, "default": 0.0}],
            "poses": [
                {"name": "rest", "values": [0.0]},
                {"name": "down", "values": [20.0]}
            ],
            "settings": {"extrapolation": {"mode": "clamp"}, "rest_pose": "rest"}
        }]
    });
    let path = dir.path().join("barbarian.project.json");
    std::fs::write(&path, serde_json::to_string_pretty(&project).unwrap()).unwrap();
    let mut harness = editor(&path);
    settle(&mut harness);
    assert!(
        errors(harness.state()).is_empty(),
        "{:?}",
        errors(harness.state())
    );
    assert_eq!(harness.state().doc.project.regions.len(), 1);
    harness.get_by_label("no shape").click();
    harness.run_steps(3);
    for shape in ["Sphere/Left", "Sphere/Right", "Cube/Mouth"] {
        harness.get_by_label(shape);
    }
    // Picking one assigns it to the pose.
    harness.get_by_label("Sphere/Left").click();
    harness.run_steps(3);
    let poses = &harness.state().doc.project.regions[0].poses;
    assert_eq!(poses[1].shape.as_deref(), Some("Sphere/Left"));

    // File ▸ Export rig as glTF… writes the rig with the corrective just assigned as a named target.
    let rig = dir.path().join("barbarian.rig.glb");
    assert!(
        harness.state_mut().export_rig(&rig),
        "{:?}",
        errors(harness.state())
    );
    let exported = posespace::mesh::import_gltf(&rig).unwrap();
    let names: Vec<String> = exported.shapes().into_iter().map(|s| s.name).collect();
    assert!(
        names
            .iter()
            .any(|n| n.ends_with("Sphere/Left") || n == "Sphere/Left"),
        "{names:?}"
    );
    assert_eq!(
        exported
            .meshes
            .iter()
            .filter(|m| !m.primitives.is_empty())
            .count(),
        harness
            .state()
            .doc
            .asset()
            .meshes
            .iter()
            .filter(|m| m.primitives.iter().any(|p| !p.indices.is_empty()))
            .count(),
        "every mesh with triangles is in the rig"
    );
}

#[test]
fn an_fbx_file_opens_as_a_project_without_regions() {
    let Some(fbx) = shared_fbx("maya_blend_inbetween_7500_binary.fbx") else {
        return;
    };
    let mut harness = editor(&fbx);
    settle(&mut harness);
    let app = harness.state();
    assert!(errors(app).is_empty(), "{:?}", errors(app));
    assert!(app.doc.project.regions.is_empty());
    let shapes: Vec<String> = app
        .doc
        .asset()
        .shapes()
        .into_iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(
        shapes.len(),
        2,
        "{shapes:?}: two channels, in-betweens not listed"
    );
    assert!(
        shapes.iter().any(|s| s.ends_with("/KeyBlend.MoveToSide")),
        "{shapes:?}"
    );
}
