//! Errors and notes, shown in a corner window until dismissed: a failed load or save is never silent.

use super::app::EditorApp;

/// The pending messages, newest last, each with a dismiss button.
pub fn messages_ui(app: &mut EditorApp, ctx: &egui::Context) {
    if app.messages.is_empty() {
        return;
    }
    let mut dismiss = None;
    egui::Window::new("Messages")
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 40.0))
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            ui.set_max_width(520.0);
            for (i, message) in app.messages.iter().enumerate() {
                ui.horizontal(|ui| {
                    if message.error {
                        ui.colored_label(ui.visuals().error_fg_color, "error");
                    } else {
                        ui.label("note");
                    }
                    ui.label(&message.text);
                    if ui.small_button("Dismiss").clicked() {
                        dismiss = Some(i);
                    }
                });
            }
            if app.messages.len() > 1 && ui.button("Dismiss all").clicked() {
                dismiss = Some(usize::MAX);
            }
        });
    match dismiss {
        Some(usize::MAX) => app.messages.clear(),
        Some(i) => {
            app.messages.remove(i);
        }
        None => {}
    }
}
