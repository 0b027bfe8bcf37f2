//! The editor's dialogs: unsaved changes, crash recovery, renaming, picking a shape, making a region
//! or a DOF, mirroring, and the editor's own file browser.
//!
//! A dialog names its region and pose (never holds an index), reads the document and pushes
//! [`Command`]s; after every edit, undo, redo or open the app asks [`Modal::still_valid`] and closes
//! a dialog whose pose or region is gone. Enter confirms and Escape cancels every dialog; a click
//! outside does nothing, so what was typed is never lost.

use super::autosave::Sidecar;
use super::command::{Command, Commands, Pending};
use super::dialog::{Choice, Outcome, dialog, enter_pressed};
use super::document::Document;
use super::file_browser::{FileBrowser, file_browser_ui};
use crate::mesh::MeshAsset;
use crate::rig::mirror::{mirror_region, parse_patterns};
use crate::rig::{Channel, Dof, Pose, Region, RegionSettings, RotationOrder};
use std::path::PathBuf;
use std::time::SystemTime;

/// A DOF being made in a dialog.
#[derive(Clone, Debug, PartialEq)]
pub struct DofForm {
    /// Its name.
    pub name: String,
    /// The skeleton node it reads.
    pub joint: String,
    /// The filter typed above the joint list.
    pub joint_filter: String,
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
            joint_filter: String::new(),
            channel: Channel::RotateZ,
            min: -90.0,
            max: 90.0,
        }
    }
}

/// The open dialog, with what the user typed so far.
#[derive(Clone, Debug)]
pub enum Modal {
    /// Save, discard or cancel before doing `Pending`.
    Unsaved(Pending),
    /// An autosave was found: its file, when it was written, and what it holds.
    Recover(PathBuf, Option<SystemTime>, Box<Sidecar>),
    /// Rename a pose.
    RenamePose {
        /// The region's name.
        region: String,
        /// The pose's name.
        pose: String,
        /// The new name so far.
        text: String,
    },
    /// Rename a region.
    RenameRegion {
        /// The region's name.
        region: String,
        /// The new name so far.
        text: String,
    },
    /// Pick the shape a pose carries, with a search filter.
    PickShape {
        /// The region's name.
        region: String,
        /// The pose's name.
        pose: String,
        /// The search text.
        filter: String,
    },
    /// A new region with its first DOF.
    NewRegion(String, DofForm),
    /// A new DOF in a region.
    AddDof(String, DofForm),
    /// Mirror a region: its name, the new name and the name mapping.
    Mirror(String, String, String),
    /// The editor's own file browser.
    Files(Box<FileBrowser>),
}

impl Modal {
    /// Whether the region and pose the dialog is about still exist in `doc`.
    pub fn still_valid(&self, doc: &Document) -> bool {
        match self {
            Self::RenamePose { region, pose, .. } | Self::PickShape { region, pose, .. } => {
                doc.pose_index(region, pose).is_some()
            }
            Self::RenameRegion { region, .. }
            | Self::AddDof(region, _)
            | Self::Mirror(region, ..) => doc.region_index(region).is_some(),
            Self::Unsaved(_) | Self::Recover(..) | Self::NewRegion(..) | Self::Files(_) => true,
        }
    }

    /// Whether the dialog is about the open project (closed when another document opens).
    pub fn is_about_the_project(&self) -> bool {
        !matches!(self, Self::Unsaved(_) | Self::Recover(..) | Self::Files(_))
    }
}

/// Shows the open dialog; its choices become commands.
pub fn modal_ui(
    ctx: &egui::Context,
    modal: &mut Modal,
    doc: &Document,
    commands: &mut Commands,
) -> Outcome {
    match modal {
        Modal::Unsaved(pending) => unsaved_ui(ctx, pending, doc, commands),
        Modal::Recover(file, written, sidecar) => {
            recover_ui(ctx, file, *written, sidecar, commands)
        }
        Modal::RenamePose { region, pose, text } => {
            let title = format!("Rename pose \"{pose}\" of {region}");
            match text_dialog(ctx, "rename pose", &title, text) {
                Choice::Ok => {
                    let to = text.trim().to_owned();
                    let taken = doc.pose_index(region, &to).is_some() && to != *pose;
                    if to.is_empty() || taken {
                        commands.push(Command::Error(format!(
                            "a pose needs a name no other pose of the region has (\"{to}\")"
                        )));
                        return Outcome::Keep;
                    }
                    commands.push(Command::RenamePose {
                        region: region.clone(),
                        pose: pose.clone(),
                        to,
                    });
                    Outcome::Close
                }
                Choice::Cancel => Outcome::Close,
                Choice::None => Outcome::Keep,
            }
        }
        Modal::RenameRegion { region, text } => {
            let title = format!("Rename region \"{region}\"");
            match text_dialog(ctx, "rename region", &title, text) {
                Choice::Ok => {
                    let to = text.trim().to_owned();
                    if to.is_empty() || (to != *region && doc.region_index(&to).is_some()) {
                        commands.push(Command::Error(format!(
                            "a region needs a name no other region has (\"{to}\")"
                        )));
                        return Outcome::Keep;
                    }
                    commands.push(Command::RenameRegion {
                        region: region.clone(),
                        to,
                    });
                    Outcome::Close
                }
                Choice::Cancel => Outcome::Close,
                Choice::None => Outcome::Keep,
            }
        }
        Modal::PickShape {
            region,
            pose,
            filter,
        } => pick_shape_ui(ctx, doc, region, pose, filter, commands),
        Modal::NewRegion(name, form) => new_region_ui(ctx, doc, name, form, commands),
        Modal::AddDof(region, form) => add_dof_ui(ctx, doc, region, form, commands),
        Modal::Mirror(region, name, map) => mirror_ui(ctx, doc, region, name, map, commands),
        Modal::Files(browser) => file_browser_ui(ctx, browser, commands),
    }
}

fn unsaved_ui(
    ctx: &egui::Context,
    pending: &Pending,
    doc: &Document,
    commands: &mut Commands,
) -> Outcome {
    let ((save, discard, cancel), escape) = dialog(ctx, "unsaved", |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "{} has changes that are not saved.",
            doc.display_name()
        ));
        ui.label("Enter saves, Escape cancels.");
        ui.horizontal(|ui| {
            (
                ui.button("Save").clicked() || enter_pressed(ui.ctx()),
                ui.button("Discard").clicked(),
                ui.button("Cancel").clicked(),
            )
        })
        .inner
    });
    if save || discard {
        commands.push(Command::ResolveUnsaved {
            pending: pending.clone(),
            save,
        });
        Outcome::Close
    } else if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

/// "3 minutes ago" for a time in the past.
fn ago(when: SystemTime) -> String {
    let seconds = SystemTime::now()
        .duration_since(when)
        .map_or(0, |d| d.as_secs());
    match seconds {
        0..60 => format!("{seconds} s ago"),
        60..7200 => format!("{} min ago", seconds / 60),
        7200..172_800 => format!("{} hours ago", seconds / 3600),
        _ => format!("{} days ago", seconds / 86_400),
    }
}

/// What an autosave holds, in one line: its regions and poses.
fn sidecar_summary(sidecar: &Sidecar) -> String {
    let label = sidecar
        .project_path
        .clone()
        .unwrap_or_else(|| PathBuf::from("untitled"));
    match crate::rig::parse_project(&label, &sidecar.project) {
        Ok(project) => {
            let regions: Vec<String> = project
                .regions
                .iter()
                .map(|r| format!("{} ({} poses)", r.name, r.poses.len()))
                .collect();
            if regions.is_empty() {
                "no regions".to_owned()
            } else {
                format!("regions {}", regions.join(", "))
            }
        }
        Err(e) => format!("it cannot be read: {e}"),
    }
}

fn recover_ui(
    ctx: &egui::Context,
    file: &std::path::Path,
    written: Option<SystemTime>,
    sidecar: &Sidecar,
    commands: &mut Commands,
) -> Outcome {
    let ((recover, discard), escape) = dialog(ctx, "recover", |ui| {
        ui.heading("Recover unsaved changes?");
        let what = sidecar
            .project_path
            .as_ref()
            .map_or("an unsaved project".into(), |p| p.display().to_string());
        ui.label(format!(
            "posespace did not close cleanly; changes to {what} were autosaved."
        ));
        let when = written.map_or_else(|| "at an unknown time".to_owned(), ago);
        ui.label(format!("Written {when} to {}.", file.display()));
        ui.label(format!("It holds {}.", sidecar_summary(sidecar)));
        let mesh = sidecar
            .mesh_path
            .as_ref()
            .map_or("the built-in demo mesh".into(), |p| p.display().to_string());
        ui.label(format!("Mesh: {mesh}."));
        ui.horizontal(|ui| {
            (
                ui.button("Recover").clicked() || enter_pressed(ui.ctx()),
                ui.button("Discard").clicked(),
            )
        })
        .inner
    });
    if recover {
        commands.push(Command::Recover(Box::new(sidecar.clone()), file.to_owned()));
        Outcome::Close
    } else if discard || escape {
        commands.push(Command::DiscardAutosave(file.to_owned()));
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

/// A one-line text dialog.
fn text_dialog(ctx: &egui::Context, id: &str, title: &str, text: &mut String) -> Choice {
    let (choice, escape) = dialog(ctx, id, |ui| {
        ui.heading(title);
        let edit = ui.text_edit_singleline(text);
        if !edit.has_focus() && !edit.lost_focus() {
            edit.request_focus();
        }
        ui.label("Enter confirms, Escape cancels.");
        ui.horizontal(|ui| (ui.button("OK").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    let (ok, cancel) = choice;
    if ok || enter_pressed(ctx) {
        Choice::Ok
    } else if cancel || escape {
        Choice::Cancel
    } else {
        Choice::None
    }
}

fn pick_shape_ui(
    ctx: &egui::Context,
    doc: &Document,
    region: &str,
    pose: &str,
    filter: &mut String,
    commands: &mut Commands,
) -> Outcome {
    let shapes: Vec<String> = doc.asset().shapes().into_iter().map(|s| s.name).collect();
    let current = doc
        .pose_index(region, pose)
        .and_then(|(r, p)| doc.project.regions.get(r)?.poses.get(p))
        .and_then(|p| p.shape.clone());
    let needle = filter.to_lowercase();
    let matching: Vec<&String> = shapes
        .iter()
        .filter(|s| s.to_lowercase().contains(&needle))
        .collect();
    let mut chosen: Option<Option<String>> = None;
    let (cancel, escape) = dialog(ctx, "pick shape", |ui| {
        ui.heading(format!("Shape for pose \"{pose}\" of {region}"));
        ui.label(format!(
            "Now: {}",
            current.as_deref().unwrap_or("(no shape)")
        ));
        ui.horizontal(|ui| {
            ui.label("Search");
            let edit = ui.text_edit_singleline(filter);
            if !edit.has_focus() && !edit.lost_focus() {
                edit.request_focus();
            }
        });
        egui::ScrollArea::vertical()
            .max_height(320.0)
            .show(ui, |ui| {
                if ui
                    .selectable_label(current.is_none(), "(no shape)")
                    .clicked()
                {
                    chosen = Some(None);
                }
                for shape in &matching {
                    let mark = current.as_deref() == Some(shape.as_str());
                    if ui.selectable_label(mark, shape.as_str()).clicked() {
                        chosen = Some(Some((*shape).clone()));
                    }
                }
                if shapes.is_empty() {
                    ui.label("The mesh has no morph targets.");
                }
            });
        if matching.len() == 1 {
            ui.label("Enter picks the one match.");
        }
        ui.button("Cancel").clicked()
    });
    if chosen.is_none() && matching.len() == 1 && enter_pressed(ctx) {
        chosen = matching.first().map(|s| Some((*s).clone()));
    }
    if let Some(shape) = chosen {
        commands.push(Command::AssignShape {
            region: region.to_owned(),
            pose: pose.to_owned(),
            shape,
        });
        Outcome::Close
    } else if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

/// The nodes a DOF may read, once each: the skins' joints first, then other nodes, then `_end`
/// bones, then the nodes that show a mesh.
pub fn joint_choices(asset: &MeshAsset) -> Vec<String> {
    let is_joint = |i: usize| asset.skins.iter().any(|s| s.joints.contains(&i));
    let is_mesh = |i: usize| asset.instances.iter().any(|m| m.node == i);
    let mut ranked: Vec<(u8, usize, &str)> = asset
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let end = n.name.ends_with("_end") || n.name.ends_with("_End");
            let rank = if is_mesh(i) {
                3
            } else if end {
                2
            } else if is_joint(i) {
                0
            } else {
                1
            };
            (rank, i, n.name.as_str())
        })
        .collect();
    ranked.sort();
    let mut names: Vec<String> = Vec::new();
    for (_, _, name) in ranked {
        if !names.iter().any(|n| n == name) {
            names.push(name.to_owned());
        }
    }
    names
}

/// The fields of a DOF, with the skeleton's joints listed inside the dialog (no pop-up that could
/// open behind it).
fn dof_form_ui(ui: &mut egui::Ui, form: &mut DofForm, joints: &[String]) {
    egui::Grid::new("dof form").num_columns(2).show(ui, |ui| {
        ui.label("DOF name");
        ui.text_edit_singleline(&mut form.name);
        ui.end_row();
        ui.label("Joint");
        ui.vertical(|ui| {
            ui.horizontal(|ui| {
                ui.label("Filter");
                ui.text_edit_singleline(&mut form.joint_filter);
            });
            let needle = form.joint_filter.to_lowercase();
            egui::ScrollArea::vertical()
                .id_salt("joints")
                .max_height(140.0)
                .show(ui, |ui| {
                    for j in joints.iter().filter(|j| j.to_lowercase().contains(&needle)) {
                        ui.selectable_value(&mut form.joint, j.clone(), j);
                    }
                });
            ui.label(format!(
                "Chosen: {}",
                if form.joint.is_empty() {
                    "(none)"
                } else {
                    &form.joint
                }
            ));
        });
        ui.end_row();
        ui.label("Channel");
        ui.horizontal_wrapped(|ui| {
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

/// The DOF the form describes, or why it cannot be made.
pub fn check_dof(form: &DofForm, region: Option<&Region>) -> Result<Dof, String> {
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
    ctx: &egui::Context,
    doc: &Document,
    name: &mut String,
    form: &mut DofForm,
    commands: &mut Commands,
) -> Outcome {
    let joints = joint_choices(doc.asset());
    let (choice, escape) = dialog(ctx, "new region", |ui| {
        ui.heading("New region");
        ui.horizontal(|ui| {
            ui.label("Region name");
            ui.text_edit_singleline(name);
        });
        ui.label("Its first DOF (add more later):");
        dof_form_ui(ui, form, &joints);
        ui.horizontal(|ui| (ui.button("Create").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    let (ok, cancel) = choice;
    if ok || enter_pressed(ctx) {
        let region_name = name.trim().to_owned();
        if region_name.is_empty() || doc.region_index(&region_name).is_some() {
            commands.push(Command::Error(format!(
                "a region needs a name no other region has (\"{region_name}\")"
            )));
            return Outcome::Keep;
        }
        match check_dof(form, None) {
            Ok(dof) => {
                let rest = Pose {
                    name: "rest".into(),
                    values: vec![dof.default],
                    shape: None,
                    enabled: true,
                };
                commands.push(Command::AddRegion(Box::new(Region {
                    name: region_name,
                    dofs: vec![dof],
                    poses: vec![rest],
                    settings: RegionSettings::default(),
                })));
                Outcome::Close
            }
            Err(e) => {
                commands.push(Command::Error(e));
                Outcome::Keep
            }
        }
    } else if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

fn add_dof_ui(
    ctx: &egui::Context,
    doc: &Document,
    region: &str,
    form: &mut DofForm,
    commands: &mut Commands,
) -> Outcome {
    let joints = joint_choices(doc.asset());
    let (choice, escape) = dialog(ctx, "add dof", |ui| {
        ui.heading(format!("Add a DOF to {region}"));
        dof_form_ui(ui, form, &joints);
        ui.horizontal(|ui| (ui.button("Add").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    let (ok, cancel) = choice;
    if ok || enter_pressed(ctx) {
        let existing = doc
            .region_index(region)
            .and_then(|r| doc.project.regions.get(r));
        match check_dof(form, existing) {
            Ok(dof) => {
                commands.push(Command::AddDof {
                    region: region.to_owned(),
                    dof: Box::new(dof),
                });
                Outcome::Close
            }
            Err(e) => {
                commands.push(Command::Error(e));
                Outcome::Keep
            }
        }
    } else if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

fn mirror_ui(
    ctx: &egui::Context,
    doc: &Document,
    region: &str,
    name: &mut String,
    map: &mut String,
    commands: &mut Commands,
) -> Outcome {
    let (choice, escape) = dialog(ctx, "mirror", |ui| {
        ui.heading(format!("Mirror region {region}"));
        egui::Grid::new("mirror form")
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("New region");
                ui.text_edit_singleline(name);
                ui.end_row();
                ui.label("Names (LEFT=RIGHT)");
                ui.text_edit_singleline(map)
                    .on_hover_text("empty: the first of _L=_R, _l=_r, .L=.R, Left=Right ... found");
                ui.end_row();
            });
        ui.horizontal(|ui| (ui.button("Mirror").clicked(), ui.button("Cancel").clicked()))
            .inner
    });
    let (ok, cancel) = choice;
    if ok || enter_pressed(ctx) {
        let args: Vec<String> = map.split_whitespace().map(str::to_owned).collect();
        let result = parse_patterns(&args).and_then(|patterns| {
            mirror_region(
                &doc.project,
                region,
                name.trim(),
                &patterns,
                Some(doc.asset()),
            )
            .map_err(|e| e.to_string())
        });
        match result {
            Ok(mirrored) => {
                let shapes = doc.asset().shapes();
                let missing: Vec<String> = mirrored
                    .poses
                    .iter()
                    .filter_map(|p| p.shape.clone())
                    .filter(|s| !shapes.iter().any(|x| &x.name == s))
                    .collect();
                commands.push(Command::AddMirroredRegion(Box::new(mirrored), missing));
                Outcome::Close
            }
            Err(e) => {
                commands.push(Command::Error(e));
                Outcome::Keep
            }
        }
    } else if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}
