//! Every dialog of the editor under undo, redo, open and the demo: no panic, and the dialog either
//! closes or follows its pose (the crash sequences of issue 12).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::support::settle;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::{Command, DialogRequest, EditorApp, EditorOptions};
use std::path::Path;

fn editor() -> Harness<'static, EditorApp> {
    let config = tempfile::tempdir().unwrap().keep();
    let options = EditorOptions {
        config_dir: Some(config),
        ..EditorOptions::default()
    };
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 880.0))
        .build_eframe(|cc| EditorApp::new(cc, options));
    harness.run_steps(3);
    harness
}

/// Moves the elbow slider off every pose and adds a pose there (`pose1`, then `pose2`, ...).
fn add_pose(harness: &mut Harness<'static, EditorApp>, elbow: f64) {
    harness
        .get_by_role_and_label(Role::Slider, "elbow_flex")
        .set_value_accesskit(elbow);
    harness.run_steps(2);
    harness.get_by_label("+ Pose").click();
    harness.run_steps(3);
}

fn undo(harness: &mut Harness<'static, EditorApp>) {
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(3);
}

fn poses(harness: &Harness<'static, EditorApp>) -> Vec<String> {
    harness.state().doc.project.regions[0]
        .poses
        .iter()
        .map(|p| p.name.clone())
        .collect()
}

/// Waits for the background open to finish.
#[test]
fn picking_a_shape_after_undoing_the_new_pose_does_not_crash() {
    let mut harness = editor();
    add_pose(&mut harness, 60.0);
    assert!(poses(&harness).contains(&"pose1".to_owned()));
    // The new pose's shape button opens the picker for it.
    harness.get_by_label("no shape").click();
    harness.run_steps(3);
    harness.get_by_label("(no shape)");
    undo(&mut harness);
    assert!(!poses(&harness).contains(&"pose1".to_owned()));
    // The picker was for a pose that no longer exists: it has closed (or picking does nothing).
    if let Some(button) = harness.query_by_label("(no shape)") {
        button.click();
        harness.run_steps(3);
    }
    assert!(harness.query_by_label("(no shape)").is_none());
    assert_eq!(poses(&harness).len(), 10);
}

#[test]
fn renaming_after_undoing_the_new_pose_does_not_crash() {
    let mut harness = editor();
    add_pose(&mut harness, 60.0);
    // The new pose is selected, and its actions are on show (not only in a right-click menu).
    assert_eq!(harness.state().doc.selected_pose, Some(10));
    harness.get_by_label("Rename…").click();
    harness.run_steps(3);
    harness.get_by_label_contains("Rename pose \"pose1\"");
    undo(&mut harness);
    if let Some(ok) = harness.query_by_label("OK") {
        ok.click();
        harness.run_steps(3);
    }
    assert!(harness.query_by_label_contains("Rename pose").is_none());
    assert_eq!(poses(&harness).len(), 10);
}

#[test]
fn a_rename_dialog_follows_its_pose_through_other_edits_and_enter_confirms() {
    let mut harness = editor();
    add_pose(&mut harness, 60.0);
    add_pose(&mut harness, 100.0);
    let ctx = harness.ctx.clone();
    harness.state_mut().apply(
        &ctx,
        Command::Dialog(DialogRequest::RenamePose {
            region: "arm".into(),
            pose: "pose1".into(),
        }),
    );
    harness.run_steps(3);
    // Undo takes pose2 away; the dialog is about pose1, which is still there (at another index
    // if the poses moved): it stays open.
    undo(&mut harness);
    harness.get_by_label_contains("Rename pose \"pose1\"");
    let field = harness.get_by_role(Role::TextInput);
    field.focus();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.get_by_role(Role::TextInput).type_text("bent");
    harness.run_steps(2);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
    assert!(harness.query_by_label_contains("Rename pose").is_none());
    assert!(
        poses(&harness).contains(&"bent".to_owned()),
        "{:?}",
        poses(&harness)
    );
}

/// What happens under an open dialog.
#[derive(Clone, Copy, Debug)]
enum Happening {
    Undo,
    Redo,
    Open,
    Demo,
}

fn dialog_requests() -> Vec<DialogRequest> {
    vec![
        DialogRequest::RenamePose {
            region: "arm".into(),
            pose: "pose1".into(),
        },
        DialogRequest::PickShape {
            region: "arm".into(),
            pose: "pose1".into(),
        },
        DialogRequest::RenameRegion("arm".into()),
        DialogRequest::Mirror("arm".into()),
        DialogRequest::AddDof("arm".into()),
        DialogRequest::NewRegion,
    ]
}

fn run_dialog_under(happening: Happening, request: DialogRequest, saved: &Path) {
    let mut harness = editor();
    add_pose(&mut harness, 60.0);
    add_pose(&mut harness, 100.0);
    undo(&mut harness);
    let ctx = harness.ctx.clone();
    if matches!(happening, Happening::Open | Happening::Demo) {
        // A clean document, so that the other document replaces it at once.
        assert!(
            harness
                .state_mut()
                .save_to(&saved.with_file_name("here.json"))
        );
    }
    harness
        .state_mut()
        .apply(&ctx, Command::Dialog(request.clone()));
    harness.run_steps(3);
    assert!(harness.state().views.modal.is_some(), "{request:?} opened");
    match happening {
        Happening::Undo => undo(&mut harness),
        Happening::Redo => {
            harness.key_press_modifiers(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            );
            harness.run_steps(3);
        }
        Happening::Open => {
            harness
                .state_mut()
                .apply(&ctx, Command::OpenPath(saved.to_owned()));
            settle(&mut harness);
        }
        Happening::Demo => {
            harness.state_mut().apply(&ctx, Command::OpenDemo);
            harness.run_steps(3);
        }
    }
    let app = harness.state();
    if let Some(modal) = &app.views.modal {
        assert!(
            modal.still_valid(&app.doc),
            "{request:?} under {happening:?} refers to something gone"
        );
        assert!(
            matches!(happening, Happening::Undo | Happening::Redo),
            "{request:?} stayed open over another document"
        );
    }
    let pose1_gone = app.doc.pose_index("arm", "pose1").is_none();
    if pose1_gone {
        assert!(
            !matches!(
                app.views.modal,
                Some(
                    posespace::ui::Modal::RenamePose { .. }
                        | posespace::ui::Modal::PickShape { .. }
                )
            ),
            "a dialog about a deleted pose stayed open"
        );
    }
    // Confirming and cancelling whatever is open never panics.
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
    harness.key_press(egui::Key::Escape);
    harness.run_steps(3);
    undo(&mut harness);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
}

#[test]
fn every_dialog_survives_undo_redo_open_and_the_demo() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("other.json");
    {
        let mut harness = editor();
        add_pose(&mut harness, 30.0);
        assert!(harness.state_mut().save_to(&saved));
    }
    for happening in [
        Happening::Undo,
        Happening::Redo,
        Happening::Open,
        Happening::Demo,
    ] {
        for request in dialog_requests() {
            run_dialog_under(happening, request, &saved);
        }
    }
}

#[test]
fn clicking_outside_the_new_region_form_keeps_what_was_typed_and_escape_cancels() {
    let mut harness = editor();
    harness.get_by_label("+ Region").click();
    harness.run_steps(3);
    harness.get_by_label("New region");
    // A joint list inside the dialog: each node once, `_end` bones and mesh nodes last.
    let joints = posespace::ui::joint_choices(harness.state().doc.asset());
    let mut unique = joints.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), joints.len());
    harness.get_by_label(joints[0].as_str()).click();
    harness.run_steps(2);
    harness.hover_at(egui::pos2(5.0, 870.0));
    harness.drag_at(egui::pos2(5.0, 870.0));
    harness.drop_at(egui::pos2(5.0, 870.0));
    harness.run_steps(3);
    harness.get_by_label("New region");
    harness.get_by_label_contains(&format!("Chosen: {}", joints[0]));
    harness.key_press(egui::Key::Escape);
    harness.run_steps(3);
    assert!(harness.query_by_label("New region").is_none());
}
