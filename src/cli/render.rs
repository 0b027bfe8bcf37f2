//! `posespace render`: a headless render of a project at a pose, to PNG.

use super::{CliError, load_project_or_demo};
use crate::gpu::{Camera, ViewOptions, render_png};
use crate::mesh::deform;
use crate::rig::{PoseDriver, Project};
use std::path::PathBuf;

/// Arguments of `posespace render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The project to render (default: the built-in demo).
    pub project: Option<PathBuf>,
    /// A DOF value in the DOF's units (degrees for rotations). Repeatable; other DOFs stay at their
    /// defaults.
    #[arg(long = "pose", value_name = "REGION/DOF=VALUE")]
    pub poses: Vec<String>,
    /// Orbit angles around the mesh in degrees, and optionally the distance (default: framed).
    #[arg(long, value_name = "YAW,PITCH[,DISTANCE]")]
    pub camera: Option<String>,
    /// Image size.
    #[arg(long, default_value = "1280x720", value_name = "WxH")]
    pub size: String,
    /// Colour by how far the correctives move each vertex.
    #[arg(long)]
    pub heatmap: bool,
    /// Draw the triangle edges.
    #[arg(long)]
    pub wireframe: bool,
    /// Draw the skeleton.
    #[arg(long)]
    pub skeleton: bool,
    /// Where to write the PNG.
    #[arg(long, value_name = "frame.png")]
    pub out: PathBuf,
}

/// Parses `REGION/DOF=VALUE` against the project into `(region, dof, value)`.
pub fn parse_pose(project: &Project, text: &str) -> Result<(usize, usize, f64), CliError> {
    crate::rig::parse_dof_setting(project, text)
        .map_err(|why| CliError::input(format!("--pose {why}")))
}

fn parse_size(text: &str) -> Result<[u32; 2], CliError> {
    let bad = || {
        CliError::input(format!(
            "--size '{text}': expected WIDTHxHEIGHT, e.g. 1280x720"
        ))
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if w == 0 || h == 0 || w > 8192 || h > 8192 {
        return Err(CliError::input(format!(
            "--size '{text}': each side must be 1 to 8192 pixels"
        )));
    }
    Ok([w, h])
}

fn parse_camera(text: &str, camera: &mut Camera) -> Result<(), CliError> {
    let bad = || {
        CliError::input(format!(
            "--camera '{text}': expected YAW,PITCH[,DISTANCE] (degrees)"
        ))
    };
    let parts: Vec<f32> = text
        .split(',')
        .map(|p| p.trim().parse::<f32>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    if !(2..=3).contains(&parts.len()) || parts.iter().any(|v| !v.is_finite()) {
        return Err(bad());
    }
    camera.yaw = parts[0].to_radians();
    camera.pitch = parts[1]
        .to_radians()
        .clamp(-Camera::MAX_PITCH, Camera::MAX_PITCH);
    if let Some(&d) = parts.get(2) {
        if d <= 0.0 {
            return Err(bad());
        }
        camera.distance = d;
    }
    Ok(())
}

/// Runs the command.
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let loaded = load_project_or_demo(args.project.as_deref())?;
    let (project, asset) = (&loaded.project, &loaded.asset);
    let size = parse_size(&args.size)?;
    let mut values: Vec<Vec<f64>> = project.regions.iter().map(|r| r.default_values()).collect();
    for text in &args.poses {
        let (r, d, v) = parse_pose(project, text)?;
        values[r][d] = v;
    }
    let mut driver = PoseDriver::new(project, asset)
        .map_err(|e| CliError::input(format!("{}: {e}", loaded.path.display())))?;
    let (pose, _) = driver.pose(project, asset, &values);
    // Frame the mesh at rest so that every pose of a project is seen from the same place.
    let (rest_pose, _) = driver.pose(
        project,
        asset,
        &project
            .regions
            .iter()
            .map(|r| r.default_values())
            .collect::<Vec<_>>(),
    );
    let aspect = size[0] as f32 / size[1] as f32;
    let mut camera = match deform(asset, &rest_pose).bounds() {
        Some(bounds) => Camera::framing(&bounds, aspect),
        None => Camera::default(),
    };
    camera.yaw = 30f32.to_radians();
    camera.pitch = 15f32.to_radians();
    if let Some(text) = &args.camera {
        parse_camera(text, &mut camera)?;
    }
    let view = ViewOptions {
        heatmap: args.heatmap,
        wireframe: args.wireframe,
        skeleton: args.skeleton,
        ..ViewOptions::default()
    };
    let image = render_png(asset, &pose, &camera, size, &view)
        .map_err(|e| CliError::internal(format!("render: {e}")))?;
    super::output::write_png_atomically(&image, &args.out)
}
