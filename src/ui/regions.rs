//! The left panel: regions, the selected region's DOF sliders, and its poses with their actions.

use super::command::{Command, Commands, DialogRequest};
use super::derived::Derived;
use super::document::Document;
use crate::rig::Region;
use egui::RichText;

/// Width of a slider's track (points): fixed, so that the track never moves.
const SLIDER_WIDTH: f32 = 130.0;

/// Width of a slider's value field (points): fits `-180.0°`, so it never changes width.
const VALUE_WIDTH: f32 = 62.0;

/// The regions, DOF sliders and pose list.
pub fn regions_ui(ui: &mut egui::Ui, doc: &Document, derived: &Derived, commands: &mut Commands) {
    ui.heading("Regions");
    ui.horizontal_wrapped(|ui| {
        for (i, region) in doc.project.regions.iter().enumerate() {
            if ui.selectable_label(doc.region == i, &region.name).clicked() {
                commands.push(Command::SelectRegion(i));
            }
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("+ Region")
            .on_hover_text("New region with a first DOF")
            .clicked()
        {
            commands.push(Command::Dialog(DialogRequest::NewRegion));
        }
        let Some(region) = doc.project.regions.get(doc.region) else {
            return;
        };
        if ui.button("Rename").clicked() {
            commands.push(Command::Dialog(DialogRequest::RenameRegion(
                region.name.clone(),
            )));
        }
        if ui
            .button("Mirror…")
            .on_hover_text("Make the other side's region")
            .clicked()
        {
            commands.push(Command::Dialog(DialogRequest::Mirror(region.name.clone())));
        }
        if ui.button("Delete").clicked() {
            commands.push(Command::DeleteRegion(region.name.clone()));
        }
    });
    let Some(region) = doc.project.regions.get(doc.region) else {
        ui.label("No region yet: add one to drive the mesh's shapes.");
        return;
    };
    if let Some(error) = &derived.build_error {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
    ui.separator();
    dofs_ui(ui, doc, region, commands);
    ui.separator();
    poses_ui(ui, doc, derived, region, commands);
}

/// The selected region's DOFs as sliders with a fixed-width value field; double-click a slider to
/// reset it.
fn dofs_ui(ui: &mut egui::Ui, doc: &Document, region: &Region, commands: &mut Commands) {
    let r = doc.region;
    ui.horizontal(|ui| {
        ui.strong("DOFs");
        if ui.small_button("Reset all").clicked() {
            commands.push(Command::ResetDofs(r));
        }
        if ui.small_button("+ DOF").clicked() {
            commands.push(Command::Dialog(DialogRequest::AddDof(region.name.clone())));
        }
    });
    egui::Grid::new("dofs").num_columns(3).show(ui, |ui| {
        for (d, dof) in region.dofs.iter().enumerate() {
            let current = doc
                .values
                .get(r)
                .and_then(|v| v.get(d))
                .copied()
                .unwrap_or(dof.default);
            let mut value = current;
            let label = ui.label(&dof.name).on_hover_text(format!(
                "{} {} ({}..{})",
                dof.joint,
                dof.channel.name(),
                dof.min,
                dof.max
            ));
            ui.spacing_mut().slider_width = SLIDER_WIDTH;
            let slider = egui::Slider::new(&mut value, dof.min..=dof.max)
                .clamping(egui::SliderClamping::Never)
                .show_value(false);
            let response = ui.add(slider).labelled_by(label.id);
            if response.double_clicked() {
                value = dof.default;
            }
            response.context_menu(|ui| {
                if ui.button("Reset to default").clicked() {
                    value = dof.default;
                    ui.close();
                }
                if ui.button("Remove DOF").clicked() {
                    commands.push(Command::RemoveDof {
                        region: region.name.clone(),
                        dof: dof.name.clone(),
                    });
                    ui.close();
                }
            });
            ui.add_sized(
                [VALUE_WIDTH, ui.spacing().interact_size.y],
                egui::DragValue::new(&mut value)
                    .speed(0.5)
                    .fixed_decimals(1)
                    .suffix("°"),
            )
            .labelled_by(label.id);
            ui.end_row();
            if value.is_finite() && value != current {
                commands.push(Command::SetValue {
                    region: r,
                    dof: d,
                    value,
                });
            }
        }
    });
}

/// The selected region's poses: enable, name (click selects, double-click goes to it), shape, weight,
/// and every action in a visible menu button; the selected pose's actions also as buttons below.
fn poses_ui(
    ui: &mut egui::Ui,
    doc: &Document,
    derived: &Derived,
    region: &Region,
    commands: &mut Commands,
) {
    let r = doc.region;
    let rest = crate::rig::rest_pose(region);
    ui.horizontal(|ui| {
        ui.strong("Poses");
        if ui
            .button("+ Pose")
            .on_hover_text("Add a pose at the current slider values (Ctrl+P)")
            .clicked()
        {
            commands.push(Command::AddPoseHere);
        }
    });
    let evaluation = derived.evaluation(r);
    let sample_pose: &[usize] = derived.space(r).map_or(&[], |s| &s.sample_pose);
    let weight_of = |p: usize| {
        sample_pose
            .iter()
            .position(|&x| x == p)
            .and_then(|s| evaluation.map(|e| e.weights.get(s)))
            .unwrap_or(0.0)
    };
    egui::Grid::new("poses")
        .num_columns(5)
        .striped(true)
        .show(ui, |ui| {
            for (p, pose) in region.poses.iter().enumerate() {
                let names = || (region.name.clone(), pose.name.clone());
                let mut enabled = pose.enabled;
                if ui
                    .checkbox(&mut enabled, "")
                    .on_hover_text("Take part in the interpolation")
                    .changed()
                {
                    let (region, pose) = names();
                    commands.push(Command::SetPoseEnabled {
                        region,
                        pose,
                        enabled,
                    });
                }
                let weight = weight_of(p);
                let mut text = RichText::new(&pose.name);
                if weight > 0.0 {
                    text = text.strong();
                }
                if !pose.enabled {
                    text = text.weak();
                }
                let label = ui
                    .selectable_label(doc.selected_pose == Some(p), text)
                    .on_hover_text("Click to select, double-click to go to the pose");
                if label.clicked() {
                    commands.push(Command::SelectPose(Some(p)));
                }
                if label.double_clicked() {
                    commands.push(Command::GoToPose { region: r, pose: p });
                }
                label.context_menu(|ui| pose_actions_ui(ui, region, r, p, commands));
                let shape = pose.shape.clone().unwrap_or_else(|| {
                    if Some(p) == rest {
                        "rest".into()
                    } else {
                        "no shape".into()
                    }
                });
                if ui
                    .small_button(shape)
                    .on_hover_text("Assign the shape this pose turns on")
                    .clicked()
                {
                    let (region, pose) = names();
                    commands.push(Command::Dialog(DialogRequest::PickShape { region, pose }));
                }
                ui.label(if weight > 0.0 {
                    format!("{weight:.3}")
                } else {
                    String::new()
                });
                ui.menu_button("…", |ui| pose_actions_ui(ui, region, r, p, commands))
                    .response
                    .on_hover_text("Go to, rename, set as rest, delete…");
                ui.end_row();
            }
        });
    if let Some(p) = doc.selected_pose
        && let Some(pose) = region.poses.get(p)
    {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(&pose.name).strong());
            pose_buttons_ui(ui, region, r, p, commands);
        });
    }
}

/// The actions on pose `p` as buttons (the row's menu and the selected pose's bar).
fn pose_buttons_ui(
    ui: &mut egui::Ui,
    region: &Region,
    r: usize,
    p: usize,
    commands: &mut Commands,
) {
    let Some(pose) = region.poses.get(p) else {
        return;
    };
    let names = || (region.name.clone(), pose.name.clone());
    if ui
        .button("Go to")
        .on_hover_text("Move the sliders to this pose")
        .clicked()
    {
        commands.push(Command::GoToPose { region: r, pose: p });
    }
    if ui
        .button("Move here")
        .on_hover_text("Move this pose to the current slider values")
        .clicked()
    {
        let (region, pose) = names();
        commands.push(Command::MovePoseHere { region, pose });
    }
    if ui.button("Rename…").clicked() {
        let (region, pose) = names();
        commands.push(Command::Dialog(DialogRequest::RenamePose { region, pose }));
    }
    if ui
        .button("Set rest")
        .on_hover_text("Make this the rest pose: the pose the shapes are measured from")
        .clicked()
    {
        let (region, pose) = names();
        commands.push(Command::SetRestPose { region, pose });
    }
    if ui
        .button("Sculpt…")
        .on_hover_text("Write the mesh posed here as OBJ beside the project, to sculpt it in another application; `posespace sculpt` brings the sculpt back as this pose's corrective")
        .clicked()
    {
        let (region, pose) = names();
        commands.push(Command::SculptPose { region, pose });
    }
    if ui.button("Delete").clicked() {
        let (region, pose) = names();
        commands.push(Command::DeletePose { region, pose });
    }
}

/// The actions on pose `p` in a menu; each closes the menu.
fn pose_actions_ui(
    ui: &mut egui::Ui,
    region: &Region,
    r: usize,
    p: usize,
    commands: &mut Commands,
) {
    let before = commands.len();
    pose_buttons_ui(ui, region, r, p, commands);
    if commands.len() > before {
        ui.close();
    }
}
