//! The left panel: regions, the selected region's DOF sliders, and its poses.

use super::app::EditorApp;
use super::modals::{DofForm, Modal};
use crate::rig::Pose;
use egui::RichText;

/// The regions, DOF sliders and pose list.
pub fn regions_ui(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    ui.heading("Regions");
    ui.horizontal_wrapped(|ui| {
        for (i, region) in app.doc.project.regions.iter().enumerate() {
            if ui.selectable_label(app.region == i, &region.name).clicked() {
                app.region = i;
                app.selected_pose = None;
            }
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("+ Region")
            .on_hover_text("New region with a first DOF")
            .clicked()
        {
            app.modal = Some(Modal::NewRegion(
                format!("region{}", app.doc.project.regions.len() + 1),
                DofForm::default(),
            ));
        }
        let Some(region) = app.doc.project.regions.get(app.region) else {
            return;
        };
        let r = app.region;
        if ui.button("Rename").clicked() {
            app.modal = Some(Modal::RenameRegion(r, region.name.clone()));
        }
        if ui
            .button("Mirror…")
            .on_hover_text("Make the other side's region")
            .clicked()
        {
            app.modal = Some(Modal::Mirror(
                r,
                format!("{}_mirrored", region.name),
                String::new(),
            ));
        }
        if ui.button("Delete").clicked() {
            app.edit(&ctx, "delete region", |p| {
                p.regions.remove(r);
            });
        }
    });
    if app.doc.project.regions.is_empty() {
        ui.label("No region yet: add one to drive the mesh's shapes.");
        return;
    }
    if let Some(error) = &app.build_error {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
    ui.separator();
    dofs_ui(app, ui);
    ui.separator();
    poses_ui(app, ui);
}

/// The selected region's DOFs as sliders with numeric entry; double-click a slider to reset it.
fn dofs_ui(app: &mut EditorApp, ui: &mut egui::Ui) {
    let r = app.region;
    let Some(region) = app.doc.project.regions.get(r).cloned() else {
        return;
    };
    ui.horizontal(|ui| {
        ui.strong("DOFs");
        if ui.small_button("Reset all").clicked() {
            for (d, dof) in region.dofs.iter().enumerate() {
                app.set_value(r, d, dof.default);
            }
        }
        if ui.small_button("+ DOF").clicked() {
            app.modal = Some(Modal::AddDof(r, DofForm::default()));
        }
    });
    let mut remove = None;
    for (d, dof) in region.dofs.iter().enumerate() {
        let mut value = app
            .values
            .get(r)
            .and_then(|v| v.get(d))
            .copied()
            .unwrap_or(dof.default);
        ui.horizontal(|ui| {
            let label = ui.label(&dof.name).on_hover_text(format!(
                "{} {} ({}..{})",
                dof.joint,
                dof.channel.name(),
                dof.min,
                dof.max
            ));
            let slider = egui::Slider::new(&mut value, dof.min..=dof.max)
                .clamping(egui::SliderClamping::Never)
                .suffix("°")
                .max_decimals(2);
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
                    remove = Some(d);
                    ui.close();
                }
            });
        });
        if value.is_finite() && Some(value) != app.values.get(r).and_then(|v| v.get(d)).copied() {
            app.set_value(r, d, value);
        }
    }
    if let Some(d) = remove {
        let ctx = ui.ctx().clone();
        app.edit(&ctx, "remove DOF", |project| {
            let region = &mut project.regions[r];
            region.dofs.remove(d);
            for pose in &mut region.poses {
                if d < pose.values.len() {
                    pose.values.remove(d);
                }
            }
            if let Some(ranges) = &mut region.settings.ranges
                && d < ranges.len()
            {
                ranges.remove(d);
            }
        });
    }
}

/// A name no pose of the region has yet.
fn fresh_pose_name(poses: &[Pose]) -> String {
    (1..)
        .map(|i| format!("pose{i}"))
        .find(|n| !poses.iter().any(|p| &p.name == n))
        .unwrap_or_else(|| "pose".into())
}

/// The selected region's poses: enable, rest, shape, go to, rename, delete, add at the current values.
fn poses_ui(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    let r = app.region;
    let Some(region) = app.doc.project.regions.get(r).cloned() else {
        return;
    };
    let rest = crate::rig::rest_pose(&region);
    ui.horizontal(|ui| {
        ui.strong("Poses");
        if ui
            .button("+ Pose")
            .on_hover_text("Add a pose at the current slider values (Ctrl+P)")
            .clicked()
        {
            add_pose_at_current(app, &ctx);
        }
    });
    let weights = app
        .evaluations
        .get(r)
        .and_then(|e| e.as_ref())
        .map(|e| e.weights.clone());
    let sample_pose: Vec<usize> = app
        .driver()
        .and_then(|d| d.evaluator().regions.get(r))
        .map(|s| s.sample_pose.clone())
        .unwrap_or_default();
    let sample_of_pose = |p: usize| sample_pose.iter().position(|&x| x == p);
    egui::Grid::new("poses")
        .num_columns(4)
        .striped(true)
        .show(ui, |ui| {
            for (p, pose) in region.poses.iter().enumerate() {
                let mut enabled = pose.enabled;
                if ui
                    .checkbox(&mut enabled, "")
                    .on_hover_text("Take part in the interpolation")
                    .changed()
                {
                    app.edit(
                        &ctx,
                        if enabled {
                            "enable pose"
                        } else {
                            "disable pose"
                        },
                        |project| {
                            project.regions[r].poses[p].enabled = enabled;
                        },
                    );
                }
                let weight = sample_of_pose(p)
                    .and_then(|s| weights.as_ref().map(|w| w.get(s)))
                    .unwrap_or(0.0);
                let mut text = RichText::new(&pose.name);
                if weight > 0.0 {
                    text = text.strong();
                }
                if !pose.enabled {
                    text = text.weak();
                }
                let label = ui.selectable_label(app.selected_pose == Some(p), text);
                if label.clicked() {
                    app.selected_pose = Some(p);
                }
                if label.double_clicked() {
                    go_to_pose(app, r, p);
                }
                label.context_menu(|ui| {
                    if ui.button("Go to pose").clicked() {
                        go_to_pose(app, r, p);
                        ui.close();
                    }
                    if ui.button("Move pose to the current values").clicked() {
                        let values = app.values.get(r).cloned().unwrap_or_default();
                        app.edit(&ctx, "update pose", |project| {
                            project.regions[r].poses[p].values = values
                        });
                        ui.close();
                    }
                    if ui
                        .button("Sculpt this pose…")
                        .on_hover_text(
                            "Write the mesh posed here as OBJ beside the project, to sculpt",
                        )
                        .clicked()
                    {
                        super::sculpt_pose::sculpt_this_pose(app, r, p);
                        ui.close();
                    }
                    if ui.button("Rename…").clicked() {
                        app.modal = Some(Modal::RenamePose(r, p, pose.name.clone()));
                        ui.close();
                    }
                    if ui.button("Set as rest pose").clicked() {
                        let name = pose.name.clone();
                        app.edit(&ctx, "set rest pose", |project| {
                            project.regions[r].settings.rest_pose = Some(name)
                        });
                        ui.close();
                    }
                    if ui.button("Delete").clicked() {
                        app.edit(&ctx, "delete pose", |project| {
                            project.regions[r].poses.remove(p);
                        });
                        ui.close();
                    }
                });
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
                    app.modal = Some(Modal::PickShape(r, p, String::new()));
                }
                ui.label(if weight > 0.0 {
                    format!("{weight:.3}")
                } else {
                    String::new()
                });
                ui.end_row();
            }
        });
}

/// Moves the sliders to a pose.
pub fn go_to_pose(app: &mut EditorApp, r: usize, p: usize) {
    let Some(values) = app
        .doc
        .project
        .regions
        .get(r)
        .and_then(|reg| reg.poses.get(p))
        .map(|x| x.values.clone())
    else {
        return;
    };
    for (d, v) in values.into_iter().enumerate() {
        app.set_value(r, d, v);
    }
    app.selected_pose = Some(p);
}

/// Adds a pose of the selected region at the current slider values (refused if one is already there).
pub fn add_pose_at_current(app: &mut EditorApp, ctx: &egui::Context) {
    let r = app.region;
    let Some(region) = app.doc.project.regions.get(r) else {
        return;
    };
    let values = app
        .values
        .get(r)
        .cloned()
        .unwrap_or_else(|| region.default_values());
    if let Some(same) = region.poses.iter().find(|p| p.values == values) {
        app.error(format!("pose \"{}\" is already at these values", same.name));
        return;
    }
    let pose = Pose {
        name: fresh_pose_name(&region.poses),
        values,
        shape: None,
        enabled: true,
    };
    app.edit(ctx, "add pose", |project| {
        project.regions[r].poses.push(pose)
    });
    app.selected_pose = app
        .doc
        .project
        .regions
        .get(r)
        .map(|reg| reg.poses.len() - 1);
}
