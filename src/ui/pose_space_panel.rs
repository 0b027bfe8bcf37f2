//! The right panel: the pose-space view, the coverage panel and the weight curves of the selected
//! region. The view writes a copy of the DOF values; what changed becomes commands.

use super::command::{Command, Commands};
use super::coverage_panel::coverage_ui;
use super::derived::Derived;
use super::document::Document;
use super::pose_space::{
    PoseSpaceAction, PoseSpaceInput, PoseSpaceView, pose_space_view_ui, weight_curves_ui,
};

/// The pose-space view, coverage and weight curves.
pub fn pose_space_panel_ui(
    ui: &mut egui::Ui,
    view: &mut PoseSpaceView,
    doc: &Document,
    derived: &Derived,
    commands: &mut Commands,
) {
    let r = doc.region;
    let (Some(region), Some(space), Some(values)) = (
        doc.project.regions.get(r),
        derived.space(r),
        doc.values.get(r),
    ) else {
        ui.label("No pose space yet: add a region with poses.");
        view.hide_slice();
        return;
    };
    let shape_names = derived.shape_names();
    let input = PoseSpaceInput {
        region,
        space,
        evaluation: derived.evaluation(r),
        shape_names: &shape_names,
    };
    let mut edited = values.clone();
    match pose_space_view_ui(ui, view, &input, &mut edited) {
        PoseSpaceAction::GoToPose(pose) => commands.push(Command::GoToPose { region: r, pose }),
        _ => {
            for (dof, (new, old)) in edited.iter().zip(values).enumerate() {
                if new != old && new.is_finite() {
                    commands.push(Command::SetValue {
                        region: r,
                        dof,
                        value: *new,
                    });
                }
            }
        }
    }
    ui.separator();
    coverage_ui(ui, doc, derived, commands);
    ui.separator();
    weight_curves_ui(ui, view, &input, values);
}
