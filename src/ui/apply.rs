//! The one place where commands change the editor: edits go through the document (undo, revision),
//! and a dialog that refers to something that no longer exists is closed.

use super::app::EditorApp;
use super::command::{Command, DialogRequest, FilePurpose};
use super::modals::{DofForm, Modal};
use crate::rig::{Pose, Project, Region};

impl EditorApp {
    /// Carries out one command.
    pub fn apply(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Open => self.choose_file(ctx, FilePurpose::Open),
            Command::OpenPath(path) => self.open(ctx, path),
            Command::ImportMesh => self.choose_file(ctx, FilePurpose::ImportMesh),
            Command::OpenDemo => self.open_demo(),
            Command::Save => self.save(ctx),
            Command::SaveAs => self.save_as(ctx),
            Command::ExportRegion => {
                if self.doc.project.regions.is_empty() {
                    self.error("there is no region to export: add one first");
                } else {
                    self.choose_file(ctx, FilePurpose::ExportRegion);
                }
            }
            Command::ExportRig => self.choose_file(ctx, FilePurpose::ExportRig),
            Command::ToggleInAppFiles => self.views.in_app_files = !self.views.in_app_files,
            Command::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            Command::Undo => {
                self.doc.undo();
            }
            Command::Redo => {
                self.doc.redo();
            }
            Command::AddPoseHere => self.add_pose_here(),
            Command::SculptCurrentPose => {
                let r = self.doc.region;
                let count = |doc: &super::document::Document| {
                    doc.project.regions.get(r).map_or(0, |reg| reg.poses.len())
                };
                let before = count(&self.doc);
                self.add_pose_here();
                if count(&self.doc) > before
                    && let Some(reg) = self.doc.project.regions.get(r)
                    && let Some(pose) = reg.poses.last()
                {
                    let (region, pose) = (reg.name.clone(), pose.name.clone());
                    self.sculpt_pose(ctx, &region, &pose);
                }
            }
            Command::SculptPose { region, pose } => self.sculpt_pose(ctx, &region, &pose),
            Command::StopLiveLink => {
                if let Some(link) = self.live_link.take() {
                    self.note(format!(
                        "the live link of pose {}/{} is off; {} is no longer watched",
                        link.region,
                        link.pose,
                        link.file.display()
                    ));
                }
            }
            Command::FrameMesh => self.views.viewport.frame_all(),
            Command::ResetView => self.views.viewport.reset_view(),
            Command::ToggleWireframe => flip(&mut self.views.viewport.view.wireframe),
            Command::ToggleHeatmap => flip(&mut self.views.viewport.view.heatmap),
            Command::ToggleSkeleton => flip(&mut self.views.viewport.view.skeleton),
            Command::ToggleHelp => flip(&mut self.views.show_help),
            Command::SelectRegion(r) => {
                if r < self.doc.project.regions.len() {
                    self.doc.region = r;
                    self.doc.selected_pose = None;
                }
            }
            Command::SelectPose(p) => {
                let count = self
                    .doc
                    .project
                    .regions
                    .get(self.doc.region)
                    .map_or(0, |r| r.poses.len());
                self.doc.selected_pose = p.filter(|&p| p < count);
            }
            Command::SetValue { region, dof, value } => self.doc.set_value(region, dof, value),
            Command::ResetDofs(r) => {
                let defaults = self
                    .doc
                    .project
                    .regions
                    .get(r)
                    .map(Region::default_values)
                    .unwrap_or_default();
                for (d, v) in defaults.into_iter().enumerate() {
                    self.doc.set_value(r, d, v);
                }
            }
            Command::GoToPose { region, pose } => self.go_to_pose(region, pose),
            Command::AddPose {
                region,
                stem,
                values,
            } => {
                if self.add_pose(region, &stem, values.clone()) {
                    for (d, v) in values.into_iter().enumerate() {
                        self.doc.set_value(region, d, v);
                    }
                }
            }
            Command::SetPoseEnabled {
                region,
                pose,
                enabled,
            } => self.edit_pose(&region, &pose, label(enabled), |_, p| p.enabled = enabled),
            Command::MovePoseHere { region, pose } => {
                let values = self
                    .doc
                    .region_index(&region)
                    .and_then(|r| self.doc.values.get(r).cloned());
                if let Some(values) = values {
                    self.edit_pose(&region, &pose, "update pose", |_, p| p.values = values);
                }
            }
            Command::RenamePose { region, pose, to } => {
                if self.doc.pose_index(&region, &to).is_some() || to.trim().is_empty() {
                    self.error(format!(
                        "a pose needs a name no other pose of the region has (\"{to}\")"
                    ));
                } else {
                    self.edit_pose(&region, &pose, "rename pose", |reg, p| {
                        let old = std::mem::replace(&mut p.name, to.clone());
                        if reg.settings.rest_pose.as_deref() == Some(old.as_str()) {
                            reg.settings.rest_pose = Some(to);
                        }
                    });
                }
            }
            Command::SetRestPose { region, pose } => {
                let name = pose.clone();
                self.edit_pose(&region, &pose, "set rest pose", |reg, _| {
                    reg.settings.rest_pose = Some(name)
                });
            }
            Command::DeletePose { region, pose } => {
                if let Some((r, p)) = self.found(&region, &pose) {
                    self.doc.edit("delete pose", |project| {
                        if let Some(reg) = project.regions.get_mut(r)
                            && p < reg.poses.len()
                        {
                            let gone = reg.poses.remove(p);
                            if reg.settings.rest_pose.as_deref() == Some(gone.name.as_str()) {
                                reg.settings.rest_pose = None;
                            }
                        }
                    });
                }
            }
            Command::AssignShape {
                region,
                pose,
                shape,
            } => self.edit_pose(&region, &pose, "assign shape", |_, p| p.shape = shape),
            Command::AddRegion(region) => self.add_region(*region, "add region"),
            Command::AddMirroredRegion(region, missing) => {
                self.add_region(*region, "mirror region");
                if !missing.is_empty() {
                    self.error(format!(
                        "the mesh lacks the mirrored shapes {}; assign them before saving",
                        missing.join(", ")
                    ));
                }
            }
            Command::RenameRegion { region, to } => {
                if to.trim().is_empty() || self.doc.region_index(&to).is_some() {
                    self.error(format!(
                        "a region needs a name no other region has (\"{to}\")"
                    ));
                } else {
                    self.edit_region(&region, "rename region", |reg| reg.name = to);
                }
            }
            Command::DeleteRegion(region) => {
                if let Some(r) = self.doc.region_index(&region) {
                    self.doc.edit("delete region", |project| {
                        if r < project.regions.len() {
                            project.regions.remove(r);
                        }
                    });
                }
            }
            Command::AddDof { region, dof } => {
                let existing = self
                    .doc
                    .region_index(&region)
                    .and_then(|r| self.doc.project.regions.get(r));
                if existing.is_some_and(|reg| reg.dofs.iter().any(|d| d.name == dof.name)) {
                    self.error(format!("the region already has a DOF \"{}\"", dof.name));
                } else {
                    self.edit_region(&region, "add DOF", |reg| {
                        for pose in &mut reg.poses {
                            pose.values.push(dof.default);
                        }
                        if let Some(ranges) = &mut reg.settings.ranges {
                            ranges.push([dof.min, dof.max]);
                        }
                        reg.dofs.push(*dof);
                    });
                }
            }
            Command::RemoveDof { region, dof } => {
                self.edit_region(&region, "remove DOF", |reg| {
                    let Some(d) = reg.dofs.iter().position(|x| x.name == dof) else {
                        return;
                    };
                    reg.dofs.remove(d);
                    for pose in &mut reg.poses {
                        if d < pose.values.len() {
                            pose.values.remove(d);
                        }
                    }
                    if let Some(ranges) = &mut reg.settings.ranges
                        && d < ranges.len()
                    {
                        ranges.remove(d);
                    }
                });
            }
            Command::Dialog(request) => self.open_dialog(request),
            Command::Error(text) => self.error(text),
            Command::ResolveUnsaved { pending, save } => {
                if !save {
                    self.resume(ctx, pending);
                } else if self.doc.path.is_some() {
                    self.save(ctx);
                    if !self.doc.is_dirty() {
                        self.resume(ctx, pending);
                    }
                } else {
                    self.note("choose where to save, then repeat what you were doing");
                    self.save_as(ctx);
                }
            }
            Command::Recover(sidecar, file) => {
                self.recover(&sidecar);
                remove_autosave(self, &file);
            }
            Command::DiscardAutosave(file) => remove_autosave(self, &file),
            Command::FileChosen(purpose, path) => match purpose {
                FilePurpose::Open => self.open(ctx, path),
                FilePurpose::ImportMesh => self.import_mesh(ctx, path),
                FilePurpose::SaveAs => {
                    self.save_to(&path);
                }
                FilePurpose::ExportRegion => {
                    self.export_region(&path);
                }
                FilePurpose::ExportRig => {
                    self.export_rig(&path);
                }
            },
        }
        // Edits, undo and redo change the project: a dialog about something gone closes.
        self.revalidate_dialog();
    }

    /// The indices of a pose, or an error saying it is gone.
    fn found(&mut self, region: &str, pose: &str) -> Option<(usize, usize)> {
        let found = self.doc.pose_index(region, pose);
        if found.is_none() {
            self.error(format!(
                "region \"{region}\" has no pose \"{pose}\" (any more)"
            ));
        }
        found
    }

    /// Edits pose `pose` of region `region` (found by name when the command is applied).
    fn edit_pose(
        &mut self,
        region: &str,
        pose: &str,
        label: &str,
        change: impl FnOnce(&mut Region, &mut Pose),
    ) {
        let Some((r, p)) = self.found(region, pose) else {
            return;
        };
        self.doc.edit(label, |project: &mut Project| {
            if let Some(reg) = project.regions.get_mut(r)
                && p < reg.poses.len()
            {
                let mut edited = reg.poses[p].clone();
                change(reg, &mut edited);
                if let Some(slot) = reg.poses.get_mut(p) {
                    *slot = edited;
                }
            }
        });
    }

    /// Edits region `region` (found by name when the command is applied).
    fn edit_region(&mut self, region: &str, label: &str, change: impl FnOnce(&mut Region)) {
        let Some(r) = self.doc.region_index(region) else {
            self.error(format!("there is no region \"{region}\" (any more)"));
            return;
        };
        self.doc.edit(label, |project| {
            if let Some(reg) = project.regions.get_mut(r) {
                change(reg);
            }
        });
    }

    fn add_region(&mut self, region: Region, label: &str) {
        if self.doc.region_index(&region.name).is_some() {
            self.error(format!(
                "a region needs a name no other region has (\"{}\")",
                region.name
            ));
            return;
        }
        if self.doc.edit(label, |project| project.regions.push(region)) {
            self.doc.region = self.doc.project.regions.len().saturating_sub(1);
            self.doc.selected_pose = None;
        }
    }

    /// Moves the sliders to a pose and selects it.
    fn go_to_pose(&mut self, r: usize, p: usize) {
        let Some(values) = self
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
            self.doc.set_value(r, d, v);
        }
        self.doc.region = r;
        self.doc.selected_pose = Some(p);
    }

    /// Writes pose `pose` of region `region` posed as OBJ beside the project, says where (or why
    /// not) and starts the live link on it.
    fn sculpt_pose(&mut self, ctx: &egui::Context, region: &str, pose: &str) {
        let (path, note) = match super::sculpt_pose::write_sculpt_file(&self.doc, region, pose) {
            Ok(written) => written,
            Err(error) => return self.error(error),
        };
        let wake = {
            let ctx = ctx.clone();
            move || ctx.request_repaint()
        };
        match super::live_link::LiveLink::start(region, pose, &path, self.doc.shared_asset(), wake)
        {
            Ok(link) => {
                self.live_link = Some(link);
                // Show the pose being sculpted, so that each save is seen where it was made.
                if let Some((r, p)) = self.doc.pose_index(region, pose) {
                    self.go_to_pose(r, p);
                }
                self.note(format!(
                    "{note}. Live link on: each save of the file updates the corrective."
                ));
            }
            Err(e) => {
                self.note(note);
                self.error(format!("no live link: {e}"));
            }
        }
    }

    /// Adds a pose of the selected region at the current values, named `pose1`, `pose2`, ...
    fn add_pose_here(&mut self) {
        let r = self.doc.region;
        let Some(region) = self.doc.project.regions.get(r) else {
            self.error("there is no region to add a pose to: add a region first");
            return;
        };
        let values = self
            .doc
            .values
            .get(r)
            .cloned()
            .unwrap_or_else(|| region.default_values());
        let name = (1..)
            .map(|i| format!("pose{i}"))
            .find(|n| !region.poses.iter().any(|p| &p.name == n))
            .unwrap_or_else(|| "pose".into());
        self.add_pose(r, &name, values);
    }

    /// Adds a pose named `stem` (or `stem2`, `stem3`, ... if taken) to region `r` and selects it;
    /// refused when a pose is already at `values`.
    fn add_pose(&mut self, r: usize, stem: &str, values: Vec<f64>) -> bool {
        let Some(region) = self.doc.project.regions.get(r) else {
            return false;
        };
        if let Some(same) = region.poses.iter().find(|p| p.values == values) {
            self.error(format!("pose \"{}\" is already at these values", same.name));
            return false;
        }
        let name = (1..)
            .map(|i| {
                if i == 1 {
                    stem.to_owned()
                } else {
                    format!("{stem}{i}")
                }
            })
            .find(|n| !region.poses.iter().any(|p| &p.name == n))
            .unwrap_or_else(|| stem.to_owned());
        let pose = Pose {
            name,
            values,
            shape: None,
            enabled: true,
        };
        let added = self.doc.edit("add pose", |project| {
            if let Some(reg) = project.regions.get_mut(r) {
                reg.poses.push(pose);
            }
        });
        if added {
            self.doc.region = r;
            self.doc.selected_pose = self
                .doc
                .project
                .regions
                .get(r)
                .and_then(|reg| reg.poses.len().checked_sub(1));
        }
        added
    }

    fn open_dialog(&mut self, request: DialogRequest) {
        let modal = match request {
            DialogRequest::RenamePose { region, pose } => Modal::RenamePose {
                text: pose.clone(),
                region,
                pose,
            },
            DialogRequest::PickShape { region, pose } => Modal::PickShape {
                region,
                pose,
                filter: String::new(),
            },
            DialogRequest::RenameRegion(region) => Modal::RenameRegion {
                text: region.clone(),
                region,
            },
            DialogRequest::Mirror(region) => {
                let name = format!("{region}_mirrored");
                Modal::Mirror(region, name, String::new())
            }
            DialogRequest::AddDof(region) => Modal::AddDof(region, DofForm::default()),
            DialogRequest::NewRegion => Modal::NewRegion(
                format!("region{}", self.doc.project.regions.len() + 1),
                DofForm::default(),
            ),
        };
        if modal.still_valid(&self.doc) {
            self.views.modal = Some(modal);
        }
    }
}

fn flip(flag: &mut bool) {
    *flag = !*flag;
}

fn label(enabled: bool) -> &'static str {
    if enabled {
        "enable pose"
    } else {
        "disable pose"
    }
}

fn remove_autosave(app: &mut EditorApp, file: &std::path::Path) {
    if let Err(e) = std::fs::remove_file(file)
        && e.kind() != std::io::ErrorKind::NotFound
    {
        app.error(format!(
            "{}: cannot remove the autosave: {e}",
            file.display()
        ));
    }
}
