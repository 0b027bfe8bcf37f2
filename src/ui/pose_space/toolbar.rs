//! The view's toolbar: the mode and the DOFs on each axis.

use super::{PoseSpaceView, ViewMode};
use crate::rig::Region;
use egui::Ui;

pub(super) fn toolbar_ui(ui: &mut Ui, view: &mut PoseSpaceView, region: &Region, d: usize) {
    ui.horizontal_wrapped(|ui| {
        if d == 2 {
            ui.label("2-D: the plane is the whole space");
        } else if d >= 3 {
            ui.selectable_value(&mut view.mode, ViewMode::Projection, "Projection")
                .on_hover_text("every simplex projected onto the two DOFs (they overlap past 2-D)");
            ui.selectable_value(&mut view.mode, ViewMode::Slice, "Slice")
                .on_hover_text("the plane through the current pose; the other DOFs held");
            ui.selectable_value(&mut view.mode, ViewMode::ThreeD, "3-D")
                .on_hover_text("three DOFs; drag to orbit");
        }
        let shown = match (d, view.mode) {
            (1, _) => 1,
            (3.., ViewMode::ThreeD) => 3,
            _ => 2,
        };
        for (k, label) in ["x", "y", "z"].into_iter().enumerate().take(shown) {
            ui.add_space(4.0);
            axis_combo_ui(ui, view, region, k, label);
        }
        if ui.button("Reset view").clicked() {
            view.reset_view();
        }
    });
}

/// A DOF picker for axis `k`; picking a DOF shown on another axis swaps the two.
fn axis_combo_ui(ui: &mut Ui, view: &mut PoseSpaceView, region: &Region, k: usize, label: &str) {
    let before = view.axes[k];
    let mut chosen = before;
    let name = |a: usize| {
        region
            .dofs
            .get(a)
            .map_or("?", |d| d.name.as_str())
            .to_owned()
    };
    let caption = ui.label(format!("{label}:"));
    egui::ComboBox::from_id_salt(("pose space axis", k))
        .selected_text(name(before))
        .show_ui(ui, |ui| {
            for (i, dof) in region.dofs.iter().enumerate() {
                ui.selectable_value(&mut chosen, i, &dof.name);
            }
        })
        .response
        .labelled_by(caption.id);
    if chosen != before {
        if let Some(other) = view.axes.iter().position(|&a| a == chosen) {
            view.axes[other] = before;
        }
        view.axes[k] = chosen;
    }
}
