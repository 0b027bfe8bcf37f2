//! Files always work: when the desktop's file dialog cannot open (rfd answers at once, as without an
//! XDG portal), the editor says so and offers its own browser, where Save as writes the file.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::support::settle;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::{EditorApp, EditorOptions, FilePurpose};
use std::path::PathBuf;

/// A desktop dialog that cannot open: it answers "nothing" at once.
fn no_portal(_: FilePurpose, _: Option<PathBuf>) -> Option<PathBuf> {
    None
}

fn editor(in_app: bool) -> Harness<'static, EditorApp> {
    let config = tempfile::tempdir().unwrap().keep();
    let options = EditorOptions {
        config_dir: Some(config),
        native_dialog: Some(no_portal),
        in_app_files: in_app,
        ..EditorOptions::default()
    };
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .build_eframe(|cc| EditorApp::new(cc, options));
    harness.run_steps(3);
    harness
}

/// Runs frames until the background dialog has answered.
/// Types `path` into the browser's path field (replacing what is there) and presses Enter.
fn type_path(harness: &mut Harness<'static, EditorApp>, path: &std::path::Path) {
    harness.get_by_role(Role::TextInput).focus();
    harness.run_steps(1);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness
        .get_by_role(Role::TextInput)
        .type_text(&path.display().to_string());
    harness.run_steps(2);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
}

#[test]
fn save_as_without_a_native_dialog_reaches_the_browser_and_writes_the_file() {
    let mut harness = editor(false);
    harness
        .get_by_role_and_label(Role::Slider, "elbow_flex")
        .set_value_accesskit(70.0);
    harness.run_steps(2);
    harness.get_by_label("+ Pose").click();
    harness.run_steps(2);
    // Ctrl+S on an untitled project asks where: the native dialog fails at once.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    settle(&mut harness);
    harness.get_by_label("Save the project as");
    harness.get_by_label_contains("did not open");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("saved.json");
    type_path(&mut harness, &path);
    assert!(path.is_file(), "the project was written");
    let app = harness.state();
    assert_eq!(app.doc.path.as_deref(), Some(path.as_path()));
    assert!(!app.doc.is_dirty());
    assert!(harness.query_by_label("Save the project as").is_none());
    // From now on the editor's browser opens at once.
    assert!(harness.state().views.in_app_files);
}

#[test]
fn the_browser_is_always_reachable_from_the_menu_and_opens_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("open me.json");
    {
        let mut harness = editor(true);
        assert!(harness.state_mut().save_to(&path));
    }
    let mut harness = editor(false);
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness
        .get_by_label_contains("Use the editor's own file browser")
        .click();
    harness.run_steps(2);
    assert!(harness.state().views.in_app_files);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(3);
    harness.get_by_label("Open a project or mesh");
    // A missing file is refused with a reason; the dialog stays.
    type_path(&mut harness, &dir.path().join("missing.json"));
    harness.get_by_label_contains("no such file");
    type_path(&mut harness, &path);
    settle(&mut harness);
    assert_eq!(harness.state().doc.path.as_deref(), Some(path.as_path()));
}
