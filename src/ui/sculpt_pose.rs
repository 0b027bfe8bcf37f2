//! "Sculpt this pose…": the mesh as posed at a sample pose, written as OBJ beside the project for a
//! sculpting application; the live link ([`super::live_link`]) or `posespace sculpt` brings the
//! sculpt back, and [`import_sculpt`] makes it the pose's corrective as one undoable step.

use std::path::{Path, PathBuf};

use super::document::Document;
use crate::mesh::obj::write_obj;
use crate::mesh::{deform, posed_file_meshes};
use crate::rig::PoseDriver;
use crate::rig::sculpt::{SculptOptions, invert_sculpt, pose_values, record_sculpt};
use glam::Vec3;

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

/// Writes pose `pose` of region `region` of the open document as posed OBJ beside the project file
/// (the previous file kept as `.bak`) and returns where, with the note that says so; or why it
/// cannot (an unsaved project has no folder to write beside, a name that is gone, a write that
/// failed).
pub fn write_sculpt_file(
    doc: &Document,
    region: &str,
    pose: &str,
) -> Result<(PathBuf, String), String> {
    let Some(project_path) = doc.path.clone() else {
        return Err(
            "Save the project first: the posed mesh to sculpt is written beside it.".into(),
        );
    };
    let project = &doc.project;
    let label = format!("{region}/{pose}");
    let (r, p) = project
        .regions
        .iter()
        .enumerate()
        .find(|(_, reg)| reg.name == region)
        .and_then(|(r, reg)| Some((r, reg.poses.iter().position(|x| x.name == pose)?)))
        .ok_or_else(|| format!("there is no pose {label} any more"))?;
    let path = sculpt_file(&project_path, region, pose);
    let asset = doc.asset();
    let mut driver =
        PoseDriver::new(project, asset).map_err(|e| format!("Cannot pose {label}: {e}"))?;
    let (scene_pose, _) = driver.pose(project, asset, &pose_values(project, r, p));
    let bytes = write_obj(&posed_file_meshes(asset, &deform(asset, &scene_pose))).into_bytes();
    crate::fileio::write_atomically(&path, &bytes, true)
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    let note = format!(
        "Wrote {} (pose {label}). Sculpt it keeping the vertex order and save it; without the editor, `posespace sculpt {} --pose {label} --mesh {}` does the same",
        path.display(),
        project_path.display(),
        path.display()
    );
    Ok((path, note))
}

/// Makes `sculpt` (every vertex of the mesh, posed at pose `region/pose`, read from `file`) the
/// pose's corrective, as one undoable step; returns what changed, or why it cannot (naming `file`).
pub fn import_sculpt(
    doc: &mut Document,
    region: &str,
    pose: &str,
    file: &Path,
    sculpt: &[Vec3],
) -> Result<String, String> {
    let label = format!("{region}/{pose}");
    let target = doc
        .pose_index(region, pose)
        .ok_or_else(|| format!("there is no pose {label} any more"))?;
    if sculpt.len() != doc.asset().vertex_count() {
        return Err(format!(
            "{}: {} vertices, but the mesh has {} now",
            file.display(),
            sculpt.len(),
            doc.asset().vertex_count()
        ));
    }
    let outcome = invert_sculpt(
        &doc.project,
        doc.asset(),
        target,
        sculpt,
        &SculptOptions::default(),
    )
    .map_err(|e| format!("{}: {e}", file.display()))?;
    if outcome.moved == 0 && outcome.replaces {
        // Saved as exported (or saved again unchanged): the pose keeps the shape it has.
        return Ok(format!("pose {label}: the sculpt changes nothing"));
    }
    let source = doc.shared_source();
    let mesh = source
        .meshes
        .get(outcome.mesh)
        .ok_or_else(|| format!("{}: the mesh changed", file.display()))?;
    let changed = doc.edit(&format!("sculpt {label}"), |project| {
        record_sculpt(project, mesh, &outcome)
    });
    Ok(if changed {
        format!(
            "{} shape {} of pose {label}: {} of {} vertices sculpted, largest delta {:.4}",
            if outcome.replaces {
                "replaced"
            } else {
                "added"
            },
            outcome.shape,
            outcome.moved,
            outcome.vertices,
            outcome.max_delta
        )
    } else {
        format!("pose {label}: the sculpt changes nothing")
    })
}
