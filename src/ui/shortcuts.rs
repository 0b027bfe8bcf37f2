//! Keyboard shortcuts and the help window that lists them.

use super::app::EditorApp;
use super::jobs::DialogPurpose;
use egui::{Key, KeyboardShortcut, Modifiers};

/// Every shortcut, as shown in the help window.
pub const SHORTCUTS: [(&str, &str); 14] = [
    ("Ctrl+O", "Open a project or mesh"),
    ("Ctrl+S", "Save"),
    ("Ctrl+Shift+S", "Save as"),
    ("Ctrl+Z", "Undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "Redo"),
    ("Ctrl+P", "Add a pose at the current values"),
    ("F", "Frame the mesh"),
    ("Home", "Reset the view"),
    ("W", "Wireframe"),
    ("H", "Heat map of the correctives"),
    ("K", "Skeleton"),
    (
        "Left drag / right drag / wheel",
        "Orbit / pan / zoom the viewport",
    ),
    ("Double-click a slider", "Reset the DOF"),
    ("F1", "This help"),
];

/// Applies the shortcuts pressed this frame (single keys only when no text field has focus).
pub fn handle(app: &mut EditorApp, ctx: &egui::Context) {
    let shortcut = |modifiers, key| {
        ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(modifiers, key)))
    };
    let shift_command = Modifiers::COMMAND | Modifiers::SHIFT;
    if shortcut(shift_command, Key::Z) || shortcut(Modifiers::COMMAND, Key::Y) {
        app.redo(ctx);
    }
    if shortcut(Modifiers::COMMAND, Key::Z) {
        app.undo(ctx);
    }
    if shortcut(shift_command, Key::S) {
        app.save_as(ctx);
    }
    if shortcut(Modifiers::COMMAND, Key::S) {
        app.save(ctx);
    }
    if shortcut(Modifiers::COMMAND, Key::O) {
        app.file_dialog(ctx, DialogPurpose::Open);
    }
    if shortcut(Modifiers::COMMAND, Key::P) {
        super::regions::add_pose_at_current(app, ctx);
    }
    if shortcut(Modifiers::NONE, Key::F1) {
        app.show_help = !app.show_help;
    }
    if ctx.egui_wants_keyboard_input() || app.modal.is_some() {
        return;
    }
    if shortcut(Modifiers::NONE, Key::F) {
        app.viewport.frame_all();
    }
    if shortcut(Modifiers::NONE, Key::Home) {
        app.viewport.reset_view();
    }
    if shortcut(Modifiers::NONE, Key::W) {
        app.viewport.view.wireframe = !app.viewport.view.wireframe;
    }
    if shortcut(Modifiers::NONE, Key::H) {
        app.viewport.view.heatmap = !app.viewport.view.heatmap;
    }
    if shortcut(Modifiers::NONE, Key::K) {
        app.viewport.view.skeleton = !app.viewport.view.skeleton;
    }
}

/// The list of shortcuts.
pub fn help_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard shortcuts")
        .open(open)
        .resizable(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for (keys, what) in SHORTCUTS {
                        ui.monospace(keys);
                        ui.label(what);
                        ui.end_row();
                    }
                });
        });
}
