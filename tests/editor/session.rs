//! The editor driven without a window (egui_kittest, rendering with wgpu on the software GPU): sliders,
//! pose authoring, undo, saving and reloading, a broken file, a snapshot.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::support::settle;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::{EditorApp, EditorOptions};
use std::time::{Duration, Instant};

fn editor() -> Harness<'static, EditorApp> {
    // Keep the editor's own files (recent list, autosaves) out of the real home.
    let config = tempfile::tempdir().unwrap().keep();
    let options = EditorOptions {
        config_dir: Some(config),
        ..EditorOptions::default()
    };
    Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .wgpu()
        .build_eframe(|cc| EditorApp::new(cc, options))
}

/// Runs frames until the editor's background work is done.
/// Moves the slider of DOF `name` to `value`, as a screen reader would.
fn set_slider(harness: &mut Harness<'static, EditorApp>, name: &str, value: f64) {
    harness
        .get_by_role_and_label(Role::Slider, name)
        .set_value_accesskit(value);
}

fn weight_of_pose(app: &EditorApp, pose: &str) -> f64 {
    let region = &app.doc.project.regions[0];
    let p = region.poses.iter().position(|x| x.name == pose).unwrap();
    let space = &app.driver().unwrap().evaluator().regions[0];
    let sample = space.sample_pose.iter().position(|&x| x == p).unwrap();
    app.derived.evaluations[0]
        .as_ref()
        .unwrap()
        .weights
        .get(sample)
}

#[test]
fn moving_a_slider_changes_the_weights() {
    let mut harness = editor();
    settle(&mut harness);
    assert!((weight_of_pose(harness.state(), "rest") - 1.0).abs() < 1e-12);
    set_slider(&mut harness, "elbow_flex", 90.0);
    harness.run_steps(3);
    assert_eq!(harness.state().doc.values[0][2], 90.0);
    assert!((weight_of_pose(harness.state(), "elbow_90") - 1.0).abs() < 1e-12);
    set_slider(&mut harness, "elbow_flex", 45.0);
    harness.run_steps(3);
    assert!((weight_of_pose(harness.state(), "elbow_90") - 0.5).abs() < 1e-12);
    assert!((weight_of_pose(harness.state(), "rest") - 0.5).abs() < 1e-12);
    // The weight bars show it.
    harness.get_by_label_contains("elbow_90 (arm/elbow_90)");
}

#[test]
fn the_pose_option_opens_the_editor_posed_and_names_a_bad_setting() {
    let config = tempfile::tempdir().unwrap().keep();
    let options = EditorOptions {
        config_dir: Some(config),
        pose: vec!["arm/elbow_flex=90".into(), "arm/wrist=10".into()],
        ..EditorOptions::default()
    };
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .wgpu()
        .build_eframe(|cc| EditorApp::new(cc, options));
    settle(&mut harness);
    assert_eq!(harness.state().doc.values[0][2], 90.0);
    assert!((weight_of_pose(harness.state(), "elbow_90") - 1.0).abs() < 1e-12);
    let messages = &harness.state().views.messages;
    assert!(
        messages.iter().any(|m| m.error
            && m.text.contains("arm/wrist=10")
            && m.text.contains("no DOF 'wrist'")),
        "{messages:?}"
    );
}

#[test]
fn adding_a_pose_shows_it_and_undo_takes_it_back() {
    let mut harness = editor();
    settle(&mut harness);
    set_slider(&mut harness, "shoulder_abduct", 30.0);
    set_slider(&mut harness, "elbow_flex", 60.0);
    harness.run_steps(3);
    harness.get_by_label("+ Pose").click();
    harness.run_steps(3);
    let poses = &harness.state().doc.project.regions[0].poses;
    assert_eq!(poses.len(), 11);
    assert_eq!(poses[10].values, [30.0, 0.0, 60.0]);
    assert!(harness.get_all_by_label("pose1").count() >= 1);
    // The new pose takes part at once: at its own values it has all the weight.
    assert!((weight_of_pose(harness.state(), "pose1") - 1.0).abs() < 1e-12);
    assert!(harness.state().doc.is_dirty());
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(3);
    assert_eq!(harness.state().doc.project.regions[0].poses.len(), 10);
    assert_eq!(harness.query_all_by_label("pose1").count(), 0);
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run_steps(3);
    assert_eq!(harness.state().doc.project.regions[0].poses.len(), 11);
}

#[test]
fn a_project_saves_and_loads_back_in_a_temporary_folder() {
    let mut harness = editor();
    settle(&mut harness);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.json");
    set_slider(&mut harness, "elbow_flex", 120.0);
    harness.run_steps(2);
    harness.get_by_label("+ Pose").click();
    harness.run_steps(2);
    assert!(harness.state_mut().save_to(&path));
    assert!(
        dir.path().join("demo_arm.glb").exists(),
        "the demo mesh is written beside the project"
    );
    assert!(!harness.state().doc.is_dirty());
    let saved = harness.state().doc.project.clone();
    // Change something, then open the saved file (the change must be discarded by the prompt first).
    set_slider(&mut harness, "elbow_flex", 100.0);
    harness.run_steps(2);
    harness.get_by_label("+ Pose").click();
    harness.run_steps(2);
    let ctx = harness.ctx.clone();
    harness.state_mut().open(&ctx, path.clone());
    harness.run_steps(2);
    assert!(harness.state().doc.is_dirty());
    harness.get_by_label("Unsaved changes");
    harness.get_by_label("Discard").click();
    settle(&mut harness);
    assert_eq!(harness.state().doc.project, saved);
    assert_eq!(harness.state().doc.path.as_deref(), Some(path.as_path()));
    assert!(!harness.state().doc.is_dirty());
}

#[test]
fn a_broken_project_shows_an_error_naming_the_file() {
    let mut harness = editor();
    settle(&mut harness);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.json");
    std::fs::write(
        &path,
        "{ \"format\": \"posespace-project\", \"version\": 1, \"mesh\": ",
    )
    .unwrap();
    let ctx = harness.ctx.clone();
    harness.state_mut().open(&ctx, path);
    settle(&mut harness);
    let app = harness.state();
    assert_eq!(
        app.doc.project.regions[0].name, "arm",
        "the demo stays open"
    );
    let message = app
        .views
        .messages
        .iter()
        .find(|m| m.error)
        .expect("an error is shown");
    assert!(message.text.contains("broken.json:1:"), "{}", message.text);
    harness.get_by_label_contains("broken.json");
}

#[test]
fn the_editor_renders_the_demo_with_wgpu() {
    let mut harness = editor();
    settle(&mut harness);
    // A bent elbow outside the sculpted poses, so that the correctives, the slice's extrapolated
    // tint and the weight curves all show.
    set_slider(&mut harness, "shoulder_abduct", 40.0);
    set_slider(&mut harness, "elbow_flex", 115.0);
    settle(&mut harness);
    let image = harness.render().unwrap();
    assert_eq!(image.dimensions(), (1440, 880));
    // The viewport shows the mesh: many distinct colours in its middle.
    let mut colours = std::collections::HashSet::new();
    for y in (300..600).step_by(7) {
        for x in (600..1200).step_by(7) {
            colours.insert(image.get_pixel(x, y).0);
        }
    }
    assert!(
        colours.len() > 40,
        "only {} colours in the viewport",
        colours.len()
    );
    assert!(matches!(
        harness.state().views.viewport.backend(),
        posespace::ui::Backend::Gpu(_)
    ));
    // The status bar's timings change from run to run: allow that much text to differ. Regenerate the
    // snapshot with UPDATE_SNAPSHOTS=1 after a deliberate change to the editor's look.
    let options = egui_kittest::SnapshotOptions::new().max_failed_pixels(800);
    harness.snapshot_options("editor_demo", &options);
}

#[test]
fn the_selected_region_exports_for_a_runtime() {
    let mut harness = editor();
    settle(&mut harness);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.setup.json");
    assert!(harness.state_mut().export_region(&path));
    let setup: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(setup["format"], "posespace-region-setup");
    assert_eq!(setup["region"], "arm");
    // An unwritable place is an error in the app, not a panic.
    assert!(
        !harness
            .state_mut()
            .export_region(&dir.path().join("no/such/dir/x.json"))
    );
    assert!(
        harness
            .state()
            .views
            .messages
            .iter()
            .any(|m| m.error && m.text.contains("no/such/dir"))
    );
}

/// Runs frames until the coverage of the selected region has been measured.
fn coverage_fraction(harness: &mut Harness<'static, EditorApp>) -> f64 {
    let started = Instant::now();
    while harness.state().coverage_report().is_none() && started.elapsed() < Duration::from_secs(60)
    {
        harness.run_steps(2);
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.run_steps(2);
    harness
        .state()
        .coverage_report()
        .expect("coverage measured within a minute")
        .coverage
        .fraction
}

/// Scrolls the button `label` into view, then clicks it and lets the editor settle.
fn scroll_and_click(harness: &mut Harness<'static, EditorApp>, label: &str) {
    harness.get_by_label(label).scroll_to_me();
    // Scrolling is animated: let it come to rest before clicking where the button is.
    harness.run_steps(20);
    harness.get_by_label(label).click();
    settle(harness);
}

#[test]
fn the_widest_hull_corner_raises_the_coverage_and_sculpt_next_adds_its_pose() {
    let mut harness = editor();
    settle(&mut harness);
    let before = coverage_fraction(&mut harness);
    assert!(before > 0.0 && before < 1.0, "demo coverage {before}");
    harness.get_by_label_contains("Widest hull:");
    scroll_and_click(&mut harness, "Add this corner");
    let poses = &harness.state().doc.project.regions[0].poses;
    assert_eq!(poses.last().map(|p| p.name.as_str()), Some("corner"));
    let corner = poses.last().unwrap().values.clone();
    // The sliders went to the new pose, and it is a sample now: its weight is 1.
    assert_eq!(harness.state().doc.values[0], corner);
    assert!((weight_of_pose(harness.state(), "corner") - 1.0).abs() < 1e-12);
    let after = coverage_fraction(&mut harness);
    assert!(after > before + 0.01, "coverage {before} -> {after}");

    // Sculpt next: the pose the panel names is the one added.
    let next = harness
        .state()
        .coverage_report()
        .and_then(|r| r.sculpt_next.clone())
        .expect("a Sculpt next suggestion");
    harness.get_by_label_contains("Sculpt next:");
    scroll_and_click(&mut harness, "Add this pose");
    let poses = &harness.state().doc.project.regions[0].poses;
    assert_eq!(poses.last().map(|p| p.name.as_str()), Some("suggested"));
    assert_eq!(poses.last().unwrap().values, next.pose);
    assert!(
        next.rms_distance_after < next.rms_distance_before,
        "{next:?}"
    );
}
