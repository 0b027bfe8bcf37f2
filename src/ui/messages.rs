//! Errors and notes, shown in a corner window until dismissed: a failed load or save is never silent.

use super::views::Message;

/// The pending messages, newest last, each with a dismiss button, in a window whose top is `top`
/// points below the top of the screen (under the menu and any strip below it).
pub fn messages_ui(ctx: &egui::Context, messages: &mut Vec<Message>, top: f32) {
    if messages.is_empty() {
        return;
    }
    let mut dismiss = None;
    egui::Window::new("Messages")
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-12.0, top))
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            ui.set_max_width(520.0);
            for (i, message) in messages.iter().enumerate() {
                ui.horizontal_top(|ui| {
                    if message.error {
                        ui.colored_label(ui.visuals().error_fg_color, "error");
                    } else {
                        ui.label("note");
                    }
                    // Long messages (paths, commands) wrap inside the window.
                    ui.allocate_ui(egui::vec2(400.0, 0.0), |ui| {
                        ui.add(egui::Label::new(&message.text).wrap());
                    });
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
