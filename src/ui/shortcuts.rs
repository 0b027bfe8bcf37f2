//! Keyboard shortcuts, read from [`Command::shortcut`], and the Help window that lists them with the
//! mouse gestures.

use super::command::{Command, Commands, GESTURES};

/// Turns the shortcuts pressed this frame into commands (single keys only when no text field has the
/// keyboard and no dialog is open).
pub fn collect_shortcuts(ctx: &egui::Context, dialog_open: bool, commands: &mut Commands) {
    let plain_keys_allowed = !ctx.egui_wants_keyboard_input() && !dialog_open;
    // With more modifiers first, so that Ctrl+Shift+Z is not taken for Ctrl+Z.
    let mut listed: Vec<&Command> = Command::listed()
        .filter(|c| c.shortcut().is_some())
        .collect();
    listed.sort_by_key(|c| {
        std::cmp::Reverse(c.shortcut().map_or(0, |s| {
            u8::from(s.modifiers.shift) + u8::from(s.modifiers.command || s.modifiers.ctrl)
        }))
    });
    for command in listed {
        if command.is_plain_key() && !plain_keys_allowed {
            continue;
        }
        let pressed = [command.shortcut(), command.alternative_shortcut()]
            .into_iter()
            .flatten()
            .any(|s| ctx.input_mut(|i| i.consume_shortcut(&s)));
        if pressed {
            commands.push(command.clone());
        }
    }
}

/// The help window: every command with a shortcut, then the mouse gestures.
pub fn help_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard shortcuts")
        .open(open)
        .resizable(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for command in Command::listed() {
                        let Some(shortcut) = command.shortcut() else {
                            continue;
                        };
                        let mut keys = ctx.format_shortcut(&shortcut);
                        if let Some(other) = command.alternative_shortcut() {
                            keys = format!("{keys}, {}", ctx.format_shortcut(&other));
                        }
                        ui.monospace(keys);
                        ui.label(command.label());
                        ui.end_row();
                    }
                    for (keys, what) in GESTURES {
                        ui.monospace(keys);
                        ui.label(what);
                        ui.end_row();
                    }
                });
        });
}
