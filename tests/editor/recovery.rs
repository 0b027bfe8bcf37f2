//! The editor without a GPU, and its autosave: after a crash the next start offers the changes back.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::{Backend, EditorApp, EditorOptions};
use std::path::PathBuf;

fn editor(config: PathBuf, gpu: bool) -> Harness<'static, EditorApp> {
    let options = EditorOptions {
        config_dir: Some(config),
        ..EditorOptions::default()
    };
    let builder = Harness::builder().with_size(egui::vec2(1280.0, 800.0));
    let builder = if gpu { builder.wgpu() } else { builder };
    builder.build_eframe(|cc| EditorApp::new(cc, options))
}

#[test]
fn without_a_gpu_the_editor_draws_with_the_cpu_and_says_so() {
    let config = tempfile::tempdir().unwrap();
    let mut harness = editor(config.path().to_owned(), false);
    harness.run_steps(3);
    assert!(matches!(
        harness.state().views.viewport.backend(),
        Backend::Cpu(_)
    ));
    harness.get_by_label_contains("no GPU adapter");
    // It still interpolates and poses.
    harness
        .get_by_role_and_label(Role::Slider, "elbow_flex")
        .set_value_accesskit(90.0);
    harness.run_steps(3);
    assert_eq!(harness.state().doc.values[0][2], 90.0);
    assert!(
        !harness.state().derived.evaluations[0]
            .as_ref()
            .unwrap()
            .weights
            .is_empty()
    );
}

#[test]
fn unsaved_changes_are_autosaved_and_offered_back_at_the_next_start() {
    let config = tempfile::tempdir().unwrap();
    {
        let mut harness = editor(config.path().to_owned(), false);
        harness.run_steps(2);
        harness
            .get_by_role_and_label(Role::Slider, "shoulder_flex")
            .set_value_accesskit(30.0);
        harness.run_steps(2);
        harness.get_by_label("+ Pose").click();
        harness.run_steps(3);
        assert!(harness.state().doc.is_dirty());
        // The editor now "crashes": it is dropped without saving or discarding.
    }
    assert!(
        config.path().join("untitled.autosave").exists(),
        "the sidecar was written"
    );
    let mut harness = editor(config.path().to_owned(), false);
    harness.run_steps(2);
    harness.get_by_label("Recover unsaved changes?");
    harness.get_by_label("Recover").click();
    harness.run_steps(3);
    let poses = &harness.state().doc.project.regions[0].poses;
    assert_eq!(poses.len(), 11);
    assert_eq!(poses[10].values, [0.0, 30.0, 0.0]);
    assert!(
        harness.state().doc.is_dirty(),
        "recovered changes still need a save"
    );
    // The recovered, still unsaved changes keep being autosaved.
    let sidecar = std::fs::read_to_string(config.path().join("untitled.autosave")).unwrap();
    assert!(sidecar.contains("pose1"));
}

#[test]
fn a_sculpt_not_yet_saved_is_autosaved_and_recovered_with_its_shape() {
    use posespace::mesh::{deform, posed_file_meshes};
    use posespace::rig::PoseDriver;
    use posespace::rig::sculpt::pose_values;
    let config = tempfile::tempdir().unwrap();
    let (sculpted, meshes) = {
        let mut harness = editor(config.path().to_owned(), false);
        harness.run_steps(2);
        let app = harness.state_mut();
        let name = app.doc.project.regions[0].poses[1].name.clone();
        let project = app.doc.project.clone();
        let asset = app.doc.asset().clone();
        let mut driver = PoseDriver::new(&project, &asset).unwrap();
        let (scene, _) = driver.pose(&project, &asset, &pose_values(&project, 0, 1));
        let mut sculpt: Vec<glam::Vec3> = posed_file_meshes(&asset, &deform(&asset, &scene))
            .into_iter()
            .flat_map(|m| m.positions)
            .collect();
        for p in sculpt.iter_mut().step_by(5) {
            p.y += 0.01;
        }
        let note = posespace::ui::sculpt_pose::import_sculpt(
            &mut app.doc,
            "arm",
            &name,
            std::path::Path::new("sculpt.obj"),
            &sculpt,
        )
        .unwrap();
        assert!(note.contains("vertices sculpted"), "{note}");
        harness.run_steps(3);
        let doc = &harness.state().doc;
        assert!(doc.is_dirty());
        (
            doc.project.sculpted.meshes.clone(),
            doc.asset().meshes.clone(),
        )
        // The editor "crashes" here.
    };
    assert!(config.path().join("untitled.autosave.shapes.glb").is_file());
    let mut harness = editor(config.path().to_owned(), false);
    harness.run_steps(2);
    harness.get_by_label("Recover").click();
    harness.run_steps(3);
    let doc = &harness.state().doc;
    assert_eq!(doc.project.sculpted.meshes, sculpted, "the shape came back");
    assert!(doc.asset().meshes == meshes, "and the mesh shows it");
}
