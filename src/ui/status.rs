//! The status bar: evaluation and GPU time, the adapter, background work, unsaved changes.

use super::derived::Derived;
use super::document::Document;
use super::viewport::Backend;

/// What the status bar shows besides the document.
pub struct StatusInfo<'a> {
    /// The viewport's renderer.
    pub backend: &'a Backend,
    /// The last draw's time (milliseconds).
    pub gpu_ms: f64,
    /// Whether background work is in flight.
    pub busy: bool,
}

/// One line of facts about the last frame.
pub fn status_bar_ui(ui: &mut egui::Ui, doc: &Document, derived: &Derived, info: &StatusInfo<'_>) {
    ui.horizontal(|ui| {
        // Fixed widths, so that changing figures do not shift the rest of the line.
        let timing =
            |ui: &mut egui::Ui, text: String| ui.add_sized([150.0, 18.0], egui::Label::new(text));
        timing(ui, format!("interpolation {:.3} ms", derived.eval_ms));
        ui.separator();
        timing(ui, format!("draw {:.1} ms", info.gpu_ms));
        ui.separator();
        match info.backend {
            Backend::Gpu(adapter) => ui.label(format!("GPU: {adapter}")),
            Backend::Cpu(why) => ui.colored_label(ui.visuals().warn_fg_color, why.as_str()),
        };
        ui.separator();
        ui.label(format!(
            "{} vertices, {} shapes",
            doc.asset().vertex_count(),
            doc.asset().shapes().len()
        ));
        if info.busy {
            ui.separator();
            ui.spinner();
            ui.label("working…");
        }
        if doc.is_dirty() {
            ui.separator();
            ui.label("unsaved changes");
        }
    });
}
