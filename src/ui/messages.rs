//! Errors and notes, shown in a corner window until dismissed: a failed load or save is never silent.

use super::views::Message;

/// The pending messages, newest last, each with a dismiss button.
pub fn messages_ui(ctx: &egui::Context, messages: &mut Vec<Message>) {
    if messages.is_empty() {
        return;
    }
    let mut dismiss = None;
    egui::Window::new("Messages")
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 40.0))
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            ui.set_max_width(520.0);
            for (i, message) in messages.iter().enumerate() {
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
            if messages.len() > 1 && ui.button("Dismiss all").clicked() {
                dismiss = Some(usize::MAX);
            }
        });
    match dismiss {
        Some(usize::MAX) => messages.clear(),
        Some(i) if i < messages.len() => {
            messages.remove(i);
        }
        _ => {}
    }
}
