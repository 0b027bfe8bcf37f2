//! `posespace export PROJECT --gltf RIG.glb [--animation A [--clip NAME] [--fps F]]`: the rig as
//! one binary glTF (see [`crate::rig::rig_gltf`]).

use std::path::Path;

use super::CliError;
use super::bake::{DEFAULT_FPS, baker, clip_frames, csv_frames, is_gltf};
use super::export::ExportArgs;
use crate::rig::{ClipFrames, RigClip, load_project, rig_glb};

/// Writes the rig of `args.project` to `gltf`.
pub fn run(args: &ExportArgs, gltf: &Path) -> Result<(), CliError> {
    let loaded = load_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let project_file = args.project.display().to_string();
    let fps = args.fps.unwrap_or(DEFAULT_FPS);
    if !(fps.is_finite() && fps > 0.0) {
        return Err(CliError::input(format!(
            "--fps {fps}: must be a positive number"
        )));
    }
    let failed = |e: crate::rig::RigExportError| CliError::input(format!("{project_file}: {e}"));
    let (bytes, _) = match &args.animation {
        None => rig_glb(&loaded, None).map_err(failed)?,
        Some(animation) if is_gltf(animation) => {
            let (frames, clip) = clip_frames(&loaded, animation, args.clip.as_deref(), fps)?;
            // glTF clips start at 0; the frames keep the source clip's clock.
            let rig_clip = RigClip {
                name: clip.name.clone(),
                frames: &frames,
                source: Some(&clip),
            };
            rig_glb(&loaded, Some(rig_clip)).map_err(failed)?
        }
        Some(animation) => {
            if args.clip.is_some() {
                return Err(CliError::input(format!(
                    "{}: --clip applies to glTF and FBX animations, not to CSV",
                    animation.display()
                )));
            }
            let baker = baker(&args.project, &loaded.project)?;
            let (labels, values, file) = csv_frames(animation, &loaded.project, &baker)?;
            let times: Vec<f64> = labels.iter().map(|&frame| frame / fps).collect();
            if let Some(bad) = times.iter().find(|t| !t.is_finite() || **t < 0.0) {
                return Err(CliError::input(format!(
                    "{file}: frame at {bad} s: glTF clips cannot start before 0"
                )));
            }
            if times.windows(2).any(|w| w[1] <= w[0]) {
                return Err(CliError::input(format!(
                    "{file}: frames must increase from row to row"
                )));
            }
            let frames = ClipFrames { times, values };
            let name = animation
                .file_stem()
                .map_or_else(|| "clip".to_owned(), |s| s.to_string_lossy().into_owned());
            let rig_clip = RigClip {
                name,
                frames: &frames,
                source: None,
            };
            rig_glb(&loaded, Some(rig_clip)).map_err(failed)?
        }
    };
    crate::fileio::write_atomically(gltf, &bytes, false)
        .map_err(|e| CliError::input(format!("{}: cannot write: {e}", gltf.display())))
}
