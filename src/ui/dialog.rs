//! What every dialog shares: a modal window that a click outside does not close, Enter to confirm and
//! Escape to cancel.

/// What a dialog wants after this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Stay open.
    Keep,
    /// Close.
    Close,
}

/// What the user chose in a dialog this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// Nothing yet.
    None,
    /// OK (or Enter).
    Ok,
    /// Cancel (or Escape).
    Cancel,
}

/// Shows a modal dialog; a click on the backdrop does not close it (what was typed stays).
pub fn dialog<R>(
    ctx: &egui::Context,
    id: &str,
    content: impl FnOnce(&mut egui::Ui) -> R,
) -> (R, bool) {
    let response = egui::Modal::new(egui::Id::unique(id)).show(ctx, content);
    let escape = response.is_top_modal
        && !response.any_popup_open
        && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape));
    (response.inner, escape)
}

/// Whether Enter was pressed this frame (confirms a dialog).
pub fn enter_pressed(ctx: &egui::Context) -> bool {
    ctx.input(|i| i.key_pressed(egui::Key::Enter))
}
