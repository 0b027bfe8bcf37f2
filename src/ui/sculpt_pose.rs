//! "Sculpt this pose…": the mesh as posed at a sample pose, written as OBJ beside the project for a
//! sculpting application; `posespace sculpt` (or, later, the live link) brings the sculpt back.

use std::path::{Path, PathBuf};

use super::app::EditorApp;
use crate::mesh::obj::write_obj;
use crate::mesh::{deform, posed_meshes};
use crate::rig::PoseDriver;
use crate::rig::sculpt::pose_values;

/// Where the posed OBJ of pose `pose` of region `region` goes for a project saved at `project`:
/// `NAME.REGION.POSE.obj` beside it.
pub fn sculpt_file(project: &Path, region: &str, pose: &str) -> PathBuf {
    let stem = project
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "project".into());
    let clean = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    project.with_file_name(format!("{stem}.{}.{}.obj", clean(region), clean(pose)))
}

/// Writes pose `(r, p)` of the open project as posed OBJ beside the project file and says where, or
/// says why it cannot (an unsaved project has no folder to write beside).
pub fn sculpt_this_pose(app: &mut EditorApp, r: usize, p: usize) -> Option<PathBuf> {
    let Some(project_path) = app.doc.path.clone() else {
        app.error("Save the project first: the posed mesh to sculpt is written beside it.");
        return None;
    };
    let project = &app.doc.project;
    let (Some(region), Some(pose)) = (
        project.regions.get(r),
        project.regions.get(r).and_then(|reg| reg.poses.get(p)),
    ) else {
        return None;
    };
    let path = sculpt_file(&project_path, &region.name, &pose.name);
    let label = format!("{}/{}", region.name, pose.name);
    let asset = &app.doc.asset;
    let bytes = match PoseDriver::new(project, asset) {
        Ok(mut driver) => {
            let (scene_pose, _) = driver.pose(project, asset, &pose_values(project, r, p));
            write_obj(&posed_meshes(asset, &deform(asset, &scene_pose))).into_bytes()
        }
        Err(e) => {
            app.error(format!("Cannot pose {label}: {e}"));
            return None;
        }
    };
    match crate::fileio::write_atomically(&path, &bytes, false) {
        Ok(()) => {
            app.note(format!(
                "Wrote {} (pose {label}). Sculpt it keeping the vertex order, then run: posespace sculpt {} --pose {label} --mesh {}",
                path.display(),
                project_path.display(),
                path.display()
            ));
            Some(path)
        }
        Err(e) => {
            app.error(format!("{}: cannot write: {e}", path.display()));
            None
        }
    }
}

/// "Sculpt the current pose…": adds a pose of the selected region at the current slider values, then
/// [`sculpt_this_pose`] on it. Nothing is written when no pose could be added (one is already there).
pub fn sculpt_current_pose(app: &mut EditorApp, ctx: &egui::Context) -> Option<PathBuf> {
    let r = app.region;
    let before = app
        .doc
        .project
        .regions
        .get(r)
        .map_or(0, |reg| reg.poses.len());
    super::regions::add_pose_at_current(app, ctx);
    let after = app
        .doc
        .project
        .regions
        .get(r)
        .map_or(0, |reg| reg.poses.len());
    (after > before)
        .then(|| sculpt_this_pose(app, r, before))
        .flatten()
}
