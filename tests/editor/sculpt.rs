//! "Sculpt this pose…" in the editor (egui_kittest): the current slider values become a pose, and the
//! mesh posed there is written as OBJ beside the project, in the mesh's vertex order.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::support::settle;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::sculpt_pose::sculpt_file;
use posespace::ui::{EditorApp, EditorOptions};

/// The demo saved in a fresh folder (`arm.json` beside `demo_arm.glb`), open in the editor.
pub fn demo_on_disk() -> (
    tempfile::TempDir,
    std::path::PathBuf,
    Harness<'static, EditorApp>,
) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("demo_arm.glb"),
        posespace::demo::DEMO_MESH_GLB,
    )
    .unwrap();
    let path = dir.path().join("arm.json");
    std::fs::write(&path, posespace::demo::DEMO_PROJECT_JSON).unwrap();
    let options = EditorOptions {
        config_dir: Some(tempfile::tempdir().unwrap().keep()),
        file: Some(path.clone()),
        ..EditorOptions::default()
    };
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .build_eframe(|cc| EditorApp::new(cc, options));
    settle(&mut harness);
    (dir, path, harness)
}

#[test]
fn sculpt_the_current_pose_adds_it_and_writes_the_posed_obj_beside_the_project() {
    // `_dir` keeps the folder until the test ends.
    let (_dir, path, mut harness) = demo_on_disk();
    assert_eq!(harness.state().doc.path.as_deref(), Some(path.as_path()));
    let poses_before = harness.state().doc.project.regions[0].poses.len();
    harness.state_mut().doc.set_value(0, 0, 45.0);
    harness.state_mut().doc.set_value(0, 2, 30.0);
    settle(&mut harness);
    harness.get_by_label("Edit").click();
    harness.run_steps(2);
    harness.get_by_label("Sculpt the current pose…").click();
    settle(&mut harness);
    let state = harness.state();
    let region = &state.doc.project.regions[0];
    assert_eq!(region.poses.len(), poses_before + 1, "a pose was added");
    let pose = region.poses.last().unwrap();
    assert_eq!(pose.values, [45.0, 0.0, 30.0]);
    let obj = sculpt_file(&path, "arm", &pose.name);
    let data = posespace::mesh::obj::read_obj(&obj).unwrap();
    assert_eq!(data.positions.len(), 3410);
    // The posed mesh: the arm moved from rest, in the mesh's own order.
    let rest = &state.doc.asset().meshes[0].primitives[0].positions;
    assert!(
        data.positions
            .iter()
            .zip(rest)
            .any(|(a, b)| a.distance(*b) > 0.05)
    );
    // The editor says where it went, and watches it (the live link).
    let shown = obj.display().to_string();
    assert!(
        state.views.messages.iter().any(|m| m.text.contains(&shown)),
        "{:?}",
        state.views.messages
    );
    assert_eq!(
        state.live_link.as_ref().map(|l| l.file.clone()),
        Some(obj.clone())
    );
}

#[test]
fn sculpt_on_the_selected_pose_writes_that_pose_and_an_unsaved_project_is_told_to_save() {
    // `_dir` keeps the folder until the test ends.
    let (_dir, path, mut harness) = demo_on_disk();
    let (name, poses) = {
        let region = &harness.state().doc.project.regions[0];
        (region.poses[1].name.clone(), region.poses.len())
    };
    harness.state_mut().doc.selected_pose = Some(1);
    settle(&mut harness);
    harness.get_by_label("Sculpt…").click();
    settle(&mut harness);
    assert_eq!(
        harness.state().doc.project.regions[0].poses.len(),
        poses,
        "sculpting a pose that exists adds none"
    );
    let obj = sculpt_file(&path, "arm", &name);
    assert_eq!(
        posespace::mesh::obj::read_obj(&obj)
            .unwrap()
            .positions
            .len(),
        3410
    );

    // The built-in demo has no file to write beside: the editor says so and writes nothing.
    let mut demo = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .build_eframe(|cc| {
            EditorApp::new(
                cc,
                EditorOptions {
                    config_dir: Some(tempfile::tempdir().unwrap().keep()),
                    ..EditorOptions::default()
                },
            )
        });
    settle(&mut demo);
    demo.state_mut().doc.selected_pose = Some(1);
    settle(&mut demo);
    demo.get_by_label("Sculpt…").click();
    settle(&mut demo);
    assert!(
        demo.state()
            .views
            .messages
            .iter()
            .any(|m| m.error && m.text.contains("Save the project first")),
        "{:?}",
        demo.state().views.messages
    );
}
