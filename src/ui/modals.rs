//! The editor's dialogs: unsaved changes, crash recovery, renaming, picking a shape, making a region
//! or a DOF, mirroring.

use super::app::{EditorApp, Pending};
use super::autosave::Sidecar;
use crate::rig::mirror::{mirror_region, parse_patterns};
use crate::rig::{Channel, Dof, Pose, Region, RegionSettings, RotationOrder};
use std::path::PathBuf;

/// A DOF being made in a dialog.
#[derive(Clone, Debug, PartialEq)]
pub struct DofForm {
    /// Its name.
    pub name: String,
    /// The skeleton node it reads.
    pub joint: String,
    /// The channel of that node.
    pub channel: Channel,
    /// Slider range.
    pub min: f64,
    /// Slider range.
    pub max: f64,
}

impl Default for DofForm {
    fn default() -> Self {
        Self {
            name: String::new(),
            joint: String::new(),
            channel: Channel::RotateZ,
            min: -90.0,
            max: 90.0,
        }
    }
}

/// The open dialog.
#[derive(Clone, Debug)]
pub enum Modal {
    /// Save, discard or cancel before doing `Pending`.
    Unsaved(Pending),
    /// An autosave was found at start.
    Recover(PathBuf, Box<Sidecar>),
    /// Rename a pose.
    RenamePose(usize, usize, String),
    /// Rename a region.
    RenameRegion(usize, String),
    /// Pick the shape a pose carries, with a search filter.
    PickShape(usize, usize, String),
    /// A new region with its first DOF.
    NewRegion(String, DofForm),
    /// A new DOF in a region.
    AddDof(usize, DofForm),
    /// Mirror a region: new name and name mapping.
    Mirror(usize, String, String),
}

/// Shows the open dialog and applies what the user chose.
pub fn modal_ui(app: &mut EditorApp, ctx: &egui::Context) {
    let Some(modal) = app.modal.take() else {
        return;
    };
    let keep = match modal {
        Modal::Unsaved(pending) => unsaved_ui(app, ctx, pending),
        Modal::Recover(file, sidecar) => recover_ui(app, ctx, file, sidecar),
        Modal::RenamePose(r, p, text) => rename_pose_ui(app, ctx, r, p, text),
        Modal::RenameRegion(r, text) => rename_region_ui(app, ctx, r, text),
        Modal::PickShape(r, p, filter) => pick_shape_ui(app, ctx, r, p, filter),
        Modal::NewRegion(name, form) => new_region_ui(app, ctx, name, form),
        Modal::AddDof(r, form) => add_dof_ui(app, ctx, r, form),
        Modal::Mirror(r, name, map) => mirror_ui(app, ctx, r, name, map),
    };
    if app.modal.is_none() {
        app.modal = keep;
    }
}

fn dialog<R>(ctx: &egui::Context, id: &str, content: impl FnOnce(&mut egui::Ui) -> R) -> (R, bool) {
    let response = egui::Modal::new(egui::Id::unique(id)).show(ctx, content);
    let escape = response.should_close();
    (response.inner, escape)
}

fn unsaved_ui(app: &mut EditorApp, ctx: &egui::Context, pending: Pending) -> Option<Modal> {
    let ((save, discard, cancel), escape) = dialog(ctx, "unsaved", |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "{} has changes that are not saved.",
            app.doc.display_name()
        ));
        ui.horizontal(|ui| {
            (
                ui.button("Save").clicked(),
                ui.button("Discard").clicked(),
                ui.button("Cancel").clicked(),
            )
        })
        .inner
    });
    if save {
        if app.doc.path.is_some() {
            app.save(ctx);
            if !app.doc.is_dirty() {
                app.resume(ctx, pending);
            }
        } else {
            app.note("choose where to save, then repeat what you were doing");
            app.save_as(ctx);
        }
        None
    } else if discard {
        app.resume(ctx, pending);
        None
    } else if cancel || escape {
        None
    } else {
        Some(Modal::Unsaved(pending))
    }
}

fn recover_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    file: PathBuf,
    sidecar: Box<Sidecar>,
) -> Option<Modal> {
    let ((recover, discard), escape) = dialog(ctx, "recover", |ui| {
        ui.heading("Recover unsaved changes?");
        let what = sidecar
            .project_path
            .as_ref()
            .map_or("an unsaved project".into(), |p| p.display().to_string());
        ui.label(format!(
            "posespace did not close cleanly; changes to {what} were autosaved."
        ));
        ui.horizontal(|ui| {
            (
                ui.button("Recover").clicked(),
                ui.button("Discard").clicked(),
            )
        })
        .inner
    });
    if recover {
        app.recover(&sidecar);
        let _ = std::fs::remove_file(&file);
        None
    } else if discard || escape {
        let _ = std::fs::remove_file(&file);
        None
    } else {
        Some(Modal::Recover(file, sidecar))
    }
}

/// A one-line text dialog; returns `Some(text)` on OK, `None` while open, and whether it was cancelled.
fn text_dialog(ctx: &egui::Context, id: &str, title: &str, text: &mut String) -> (bool, bool) {
    let ((ok, cancel), escape) = dialog(ctx, id, |ui| {
        ui.heading(title);
        let edit = ui.text_edit_singleline(text);
        edit.request_focus();
        let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        ui.horizontal(|ui| {
            (
                ui.button("OK").clicked() || enter,
                ui.button("Cancel").clicked(),
            )
        })
        .inner
    });
    (ok, cancel || escape)
}

fn rename_pose_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    r: usize,
    p: usize,
    mut text: String,
) -> Option<Modal> {
    let (ok, cancel) = text_dialog(ctx, "rename pose", "Rename pose", &mut text);
    if ok {
        let name = text.trim().to_owned();
        let taken = app.doc.project.regions.get(r).is_some_and(|reg| {
            reg.poses
                .iter()
                .enumerate()
                .any(|(i, x)| i != p && x.name == name)
        });
        if name.is_empty() || taken {
            app.error(format!(
                "a pose needs a name no other pose of the region has (\"{name}\")"
            ));
            return Some(Modal::RenamePose(r, p, text));
        }
        app.edit(ctx, "rename pose", |project| {
            let region = &mut project.regions[r];
            let old = std::mem::replace(&mut region.poses[p].name, name.clone());
            if region.settings.rest_pose.as_deref() == Some(old.as_str()) {
                region.settings.rest_pose = Some(name);
            }
        });
        None
    } else if cancel {
        None
    } else {
        Some(Modal::RenamePose(r, p, text))
    }
}

fn rename_region_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    r: usize,
    mut text: String,
) -> Option<Modal> {
    let (ok, cancel) = text_dialog(ctx, "rename region", "Rename region", &mut text);
    if ok {
        let name = text.trim().to_owned();
        if name.is_empty()
            || app
                .doc
                .project
                .regions
                .iter()
                .enumerate()
                .any(|(i, x)| i != r && x.name == name)
        {
            app.error(format!(
                "a region needs a name no other region has (\"{name}\")"
            ));
            return Some(Modal::RenameRegion(r, text));
        }
        app.edit(ctx, "rename region", |project| {
            project.regions[r].name = name
        });
        None
    } else if cancel {
        None
    } else {
        Some(Modal::RenameRegion(r, text))
    }
}

fn pick_shape_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    r: usize,
    p: usize,
    mut filter: String,
) -> Option<Modal> {
    let shapes: Vec<String> = app.doc.asset.shapes().into_iter().map(|s| s.name).collect();
    let mut chosen: Option<Option<String>> = None;
    let (cancel, escape) = dialog(ctx, "pick shape", |ui| {
        ui.heading("Shape for this pose");
        ui.horizontal(|ui| {
            ui.label("Search");
            ui.text_edit_singleline(&mut filter).request_focus();
        });
        let needle = filter.to_lowercase();
        egui::ScrollArea::vertical()
            .max_height(320.0)
            .show(ui, |ui| {
                if ui.button("(no shape)").clicked() {
                    chosen = Some(None);
                }
                for shape in shapes.iter().filter(|s| s.to_lowercase().contains(&needle)) {
                    if ui.button(shape).clicked() {
                        chosen = Some(Some(shape.clone()));
                    }
                }
                if shapes.is_empty() {
                    ui.label("The mesh has no morph targets.");
                }
            });
        ui.button("Cancel").clicked()
    });
    if let Some(shape) = chosen {
        app.edit(ctx, "assign shape", |project| {
            project.regions[r].poses[p].shape = shape
        });
        None
    } else if cancel || escape {
        None
    } else {
        Some(Modal::PickShape(r, p, filter))
    }
}

/// The fields of a DOF, with the skeleton's joints to pick from.
fn dof_form_ui(ui: &mut egui::Ui, form: &mut DofForm, joints: &[String]) {
    egui::Grid::new("dof form").num_columns(2).show(ui, |ui| {
        ui.label("DOF name");
        ui.text_edit_singleline(&mut form.name);
        ui.end_row();
        ui.label("Joint");
        egui::ComboBox::from_id_salt("joint")
            .selected_text(form.joint.as_str())
            .show_ui(ui, |ui| {
                for j in joints {
                    ui.selectable_value(&mut form.joint, j.clone(), j);
                }
            });
        ui.end_row();
        ui.label("Channel");
        egui::ComboBox::from_id_salt("channel")
            .selected_text(form.channel.name())
            .show_ui(ui, |ui| {
                for c in Channel::ALL {
                    ui.selectable_value(&mut form.channel, c, c.name());
                }
            });
        ui.end_row();
        ui.label("Range (degrees)");
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut form.min).speed(1.0));
            ui.label("to");
            ui.add(egui::DragValue::new(&mut form.max).speed(1.0));
        });
        ui.end_row();
    });
}

fn check_dof(form: &DofForm, region: Option<&Region>) -> Result<Dof, String> {
    let name = form.name.trim();
    if name.is_empty() {
        return Err("the DOF needs a name".into());
    }
    if form.joint.is_empty() {
        return Err("pick the joint the DOF reads".into());
    }
    if !(form.min.is_finite() && form.max.is_finite()) || form.min >= form.max {
        return Err("the range needs min below max".into());
    }
    if let Some(region) = region {
        if region.dofs.iter().any(|d| d.name == name) {
            return Err(format!("the region already has a DOF \"{name}\""));
        }
        if region
            .dofs
            .iter()
            .any(|d| d.joint == form.joint && d.channel == form.channel)
        {
            return Err(format!(
                "the region already reads {} of \"{}\"",
                form.channel.name(),
                form.joint
            ));
        }
    }
    Ok(Dof {
        name: name.to_owned(),
        joint: form.joint.clone(),
        channel: form.channel,
        rotation_order: RotationOrder::default(),
        min: form.min,
        max: form.max,
        default: 0f64.clamp(form.min, form.max),
    })
}

fn new_region_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    mut name: String,
    mut form: DofForm,
) -> Option<Modal> {
    let joints: Vec<String> = app.doc.asset.nodes.iter().map(|n| n.name.clone()).collect();
    let ((ok, cancel), escape) = dialog(ctx, "new region", |ui| {
        ui.heading("New region");
        ui.horizontal(|ui| {
            ui.label("Region name");
            ui.text_edit_singleline(&mut name);
        });
        ui.label("Its first DOF (add more later):");
        dof_form_ui(ui, &mut form, &joints);
        ui.horizontal(|ui| (ui.button("Create").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    if ok {
        let region_name = name.trim().to_owned();
        if region_name.is_empty()
            || app
                .doc
                .project
                .regions
                .iter()
                .any(|r| r.name == region_name)
        {
            app.error(format!(
                "a region needs a name no other region has (\"{region_name}\")"
            ));
            return Some(Modal::NewRegion(name, form));
        }
        match check_dof(&form, None) {
            Ok(dof) => {
                let rest = Pose {
                    name: "rest".into(),
                    values: vec![dof.default],
                    shape: None,
                    enabled: true,
                };
                let region = Region {
                    name: region_name,
                    dofs: vec![dof],
                    poses: vec![rest],
                    settings: RegionSettings::default(),
                };
                app.edit(ctx, "add region", |project| project.regions.push(region));
                app.region = app.doc.project.regions.len().saturating_sub(1);
                None
            }
            Err(e) => {
                app.error(e);
                Some(Modal::NewRegion(name, form))
            }
        }
    } else if cancel || escape {
        None
    } else {
        Some(Modal::NewRegion(name, form))
    }
}

fn add_dof_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    r: usize,
    mut form: DofForm,
) -> Option<Modal> {
    let joints: Vec<String> = app.doc.asset.nodes.iter().map(|n| n.name.clone()).collect();
    let ((ok, cancel), escape) = dialog(ctx, "add dof", |ui| {
        ui.heading("Add a DOF");
        dof_form_ui(ui, &mut form, &joints);
        ui.horizontal(|ui| (ui.button("Add").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    if ok {
        match check_dof(&form, app.doc.project.regions.get(r)) {
            Ok(dof) => {
                app.edit(ctx, "add DOF", |project| {
                    let region = &mut project.regions[r];
                    for pose in &mut region.poses {
                        pose.values.push(dof.default);
                    }
                    if let Some(ranges) = &mut region.settings.ranges {
                        ranges.push([dof.min, dof.max]);
                    }
                    region.dofs.push(dof);
                });
                None
            }
            Err(e) => {
                app.error(e);
                Some(Modal::AddDof(r, form))
            }
        }
    } else if cancel || escape {
        None
    } else {
        Some(Modal::AddDof(r, form))
    }
}

fn mirror_ui(
    app: &mut EditorApp,
    ctx: &egui::Context,
    r: usize,
    mut name: String,
    mut map: String,
) -> Option<Modal> {
    let ((ok, cancel), escape) = dialog(ctx, "mirror", |ui| {
        ui.heading("Mirror region");
        egui::Grid::new("mirror form")
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("New region");
                ui.text_edit_singleline(&mut name);
                ui.end_row();
                ui.label("Names (LEFT=RIGHT)");
                ui.text_edit_singleline(&mut map)
                    .on_hover_text("empty: the first of _L=_R, _l=_r, .L=.R, Left=Right ... found");
                ui.end_row();
            });
        ui.horizontal(|ui| (ui.button("Mirror").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    if ok {
        let args: Vec<String> = map.split_whitespace().map(str::to_owned).collect();
        let result = parse_patterns(&args).and_then(|patterns| {
            let source = app
                .doc
                .project
                .regions
                .get(r)
                .map(|x| x.name.clone())
                .unwrap_or_default();
            mirror_region(
                &app.doc.project,
                &source,
                name.trim(),
                &patterns,
                Some(&app.doc.asset),
            )
            .map_err(|e| e.to_string())
        });
        match result {
            Ok(region) => {
                let missing: Vec<String> = region
                    .poses
                    .iter()
                    .filter_map(|p| p.shape.clone())
                    .filter(|s| !app.doc.asset.shapes().iter().any(|x| &x.name == s))
                    .collect();
                app.edit(ctx, "mirror region", |project| project.regions.push(region));
                app.region = app.doc.project.regions.len().saturating_sub(1);
                if !missing.is_empty() {
                    app.error(format!(
                        "the mesh lacks the mirrored shapes {}; assign them before saving",
                        missing.join(", ")
                    ));
                }
                None
            }
            Err(e) => {
                app.error(e);
                Some(Modal::Mirror(r, name, map))
            }
        }
    } else if cancel || escape {
        None
    } else {
        Some(Modal::Mirror(r, name, map))
    }
}
