//! The commands' shortcuts, the Help window and the menus come from one list: every command with a
//! shortcut is in the Help window (with its keys) and in its menu.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use posespace::ui::command::MENUS;
use posespace::ui::{EditorApp, EditorOptions};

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

#[test]
fn every_command_with_a_shortcut_is_in_the_help_window_and_its_menu() {
    let mut harness = editor();
    let ctx = harness.ctx.clone();
    let with_shortcut: Vec<_> = MENUS
        .iter()
        .flat_map(|(menu, commands)| commands.iter().map(move |c| (*menu, c)))
        .filter(|(_, c)| c.shortcut().is_some())
        .collect();
    assert!(with_shortcut.len() >= 10, "{}", with_shortcut.len());
    harness.key_press(egui::Key::F1);
    harness.run_steps(3);
    assert!(harness.query_all_by_label("Keyboard shortcuts").count() >= 1);
    for (_, command) in &with_shortcut {
        let keys = ctx.format_shortcut(&command.shortcut().unwrap());
        assert!(
            harness.query_all_by_label(command.label()).count() >= 1,
            "{} is not in the Help window",
            command.label()
        );
        assert!(
            harness.query_all_by_label_contains(&keys).count() >= 1,
            "the keys {keys} of {} are not in the Help window",
            command.label()
        );
    }
    harness.key_press(egui::Key::F1);
    harness.run_steps(3);
    for (menu, commands) in MENUS {
        harness.get_by_label(menu).click();
        harness.run_steps(3);
        for command in commands.iter().filter(|c| c.shortcut().is_some()) {
            assert!(
                harness.query_all_by_label_contains(command.label()).count() >= 1,
                "{} is not in the {menu} menu",
                command.label()
            );
        }
        harness.key_press(egui::Key::Escape);
        harness.run_steps(3);
    }
}

#[test]
fn a_shortcut_does_what_its_menu_entry_does() {
    let mut harness = editor();
    let before = harness.state().views.viewport.view.wireframe;
    harness.key_press(egui::Key::W);
    harness.run_steps(2);
    assert_ne!(harness.state().views.viewport.view.wireframe, before);
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label_contains("Wireframe").click();
    harness.run_steps(2);
    assert_eq!(harness.state().views.viewport.view.wireframe, before);
}
