//! The status bar: evaluation and GPU time, the adapter, background work, unsaved changes.

use super::app::EditorApp;
use super::viewport::Backend;

/// One line of facts about the last frame.
pub fn status_bar_ui(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        // Fixed widths, so that changing figures do not shift the rest of the line.
        let timing =
            |ui: &mut egui::Ui, text: String| ui.add_sized([150.0, 18.0], egui::Label::new(text));
        timing(ui, format!("interpolation {:.3} ms", app.eval_ms));
        ui.separator();
        timing(ui, format!("draw {:.1} ms", app.viewport.gpu_ms));
        ui.separator();
        match app.viewport.backend() {
            Backend::Gpu(adapter) => ui.label(format!("GPU: {adapter}")),
            Backend::Cpu(why) => ui.colored_label(ui.visuals().warn_fg_color, why.as_str()),
        };
        ui.separator();
        ui.label(format!(
            "{} vertices, {} shapes",
            app.doc.asset.vertex_count(),
            app.doc.asset.shapes().len()
        ));
        if app.is_busy() {
            ui.separator();
            ui.spinner();
            ui.label("working…");
        }
        if app.doc.is_dirty() {
            ui.separator();
            ui.label("unsaved changes");
        }
    });
}
