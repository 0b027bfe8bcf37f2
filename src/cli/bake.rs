//! `posespace bake`: per-frame shape weights of an animation, as CSV.
//!
//! The animation is either a CSV table of DOF values (a `frame` column and `region/dof` columns) or a
//! clip of a glTF file, sampled at a frame rate and measured on the project's skeleton.

use super::csv::{CsvError, Table};
use super::output::write_file_atomically;
use super::weights::csv_field;
use super::{CliError, Output};
use crate::mesh::Animation;
use crate::mesh::import_mesh_file;
use crate::rig::{
    Baker, ClipFrames, LoadedProject, Project, default_frame, load_project, read_project, retarget,
    sample_clip,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `posespace bake`.
#[derive(Debug, clap::Args)]
pub struct BakeArgs {
    /// The project file (`.json`).
    pub project: PathBuf,
    /// The animation: a CSV table (a `frame` column and `region/dof` columns; a DOF without a column
    /// stays at its default) or a `.glb` / `.gltf` / `.fbx` file with animation clips (FBX
    /// animation stacks).
    #[arg(long, value_name = "A.csv|A.glb|A.fbx")]
    pub animation: PathBuf,
    /// The glTF clip to bake (may be left out when the file has exactly one).
    #[arg(long, value_name = "NAME")]
    pub clip: Option<String>,
    /// Frames per second at which a glTF clip is sampled, from its first key to its last.
    #[arg(long, value_name = "FPS")]
    pub fps: Option<f64>,
    /// Where to write the weights (replaced atomically); default: stdout.
    #[arg(long, value_name = "W.csv")]
    pub out: Option<PathBuf>,
}

/// The frame rate a glTF clip is sampled at without `--fps`.
pub const DEFAULT_FPS: f64 = 30.0;

/// Runs the command, writing the CSV to `--out` or to `out`.
pub fn run(args: &BakeArgs, out: &mut Output) -> Result<(), CliError> {
    let text = if is_gltf(&args.animation) {
        bake_clip(args)?
    } else {
        if args.clip.is_some() || args.fps.is_some() {
            return Err(CliError::input(format!(
                "{}: --clip and --fps apply to glTF and FBX animations (.glb, .gltf, .fbx), not to CSV",
                args.animation.display()
            )));
        }
        bake_csv(args)?
    };
    match &args.out {
        Some(path) => write_file_atomically(path, &text),
        None => out.write(&text),
    }
}

pub(super) fn is_gltf(path: &Path) -> bool {
    crate::mesh::is_mesh_file(path)
}

pub(super) fn baker(path: &Path, project: &Project) -> Result<Baker, CliError> {
    Baker::new(project).map_err(|e| CliError::region(&path.display().to_string(), &e))
}

/// The output: a header `frame,<shape>,...` and one row per frame.
struct WeightTable {
    text: String,
    row: Vec<f64>,
}

impl WeightTable {
    fn new(baker: &Baker) -> Self {
        let mut text = String::from("frame");
        for shape in baker.shapes() {
            text.push(',');
            text.push_str(&csv_field(shape));
        }
        text.push('\n');
        Self {
            text,
            row: vec![0.0; baker.shapes().len()],
        }
    }

    fn push(&mut self, frame: f64) {
        let _ = write!(self.text, "{frame}");
        for w in &self.row {
            let _ = write!(self.text, ",{w}");
        }
        self.text.push('\n');
    }
}

fn bake_csv(args: &BakeArgs) -> Result<String, CliError> {
    let project = read_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let mut baker = baker(&args.project, &project)?;
    let (labels, values, file) = csv_frames(&args.animation, &project, &baker)?;
    let width = baker.width();
    let mut out = WeightTable::new(&baker);
    for (i, &frame) in labels.iter().enumerate() {
        baker
            .bake_frame(i, &values[i * width..(i + 1) * width], &mut out.row)
            .map_err(|e| CliError::input(format!("{file}: {e}")))?;
        out.push(frame);
    }
    Ok(out.text)
}

/// A CSV table of DOF values: each row's `frame` label and every DOF value of the project
/// (row-major, defaults where the table has no column), and the file's name for errors.
pub(super) fn csv_frames(
    path: &Path,
    project: &Project,
    baker: &Baker,
) -> Result<(Vec<f64>, Vec<f64>, String), CliError> {
    let table = Table::read(path)?;
    let (frame_column, columns) = animation_columns(&table, &baker.dof_names())?;
    let defaults = default_frame(project);
    let mut labels = Vec::with_capacity(table.rows.len());
    let mut values = Vec::with_capacity(table.rows.len() * defaults.len());
    for row in &table.rows {
        labels.push(table.number(&row[frame_column])?);
        let start = values.len();
        values.extend_from_slice(&defaults);
        for &(column, dof) in &columns {
            values[start + dof] = table.number(&row[column])?;
        }
    }
    Ok((labels, values, table.file.clone()))
}

/// The `frame` column and, for every other column, its index in a frame (by its `region/dof` name).
fn animation_columns(
    table: &Table,
    dofs: &[String],
) -> Result<(usize, Vec<(usize, usize)>), CsvError> {
    let frame = table.column("frame").ok_or_else(|| CsvError {
        file: table.file.clone(),
        line: table.header.first().map_or(1, |h| h.line),
        column: 1,
        message: "no 'frame' column".into(),
    })?;
    let mut columns = Vec::new();
    for (c, field) in table.header.iter().enumerate() {
        if c == frame {
            continue;
        }
        let dof = dofs.iter().position(|d| *d == field.text).ok_or_else(|| {
            table.error_at(
                field,
                format!(
                    "unknown column '{}': expected 'frame' or REGION/DOF, one of {}",
                    field.text,
                    dofs.join(", ")
                ),
            )
        })?;
        columns.push((c, dof));
    }
    Ok((frame, columns))
}

fn bake_clip(args: &BakeArgs) -> Result<String, CliError> {
    let loaded = load_project(&args.project).map_err(|e| CliError::input(e.to_string()))?;
    let mut baker = baker(&args.project, &loaded.project)?;
    let file = args.animation.display().to_string();
    let fps = args.fps.unwrap_or(DEFAULT_FPS);
    let (frames, _) = clip_frames(&loaded, &args.animation, args.clip.as_deref(), fps)?;
    let width = baker.width();
    let mut out = WeightTable::new(&baker);
    for (i, _) in frames.times.iter().enumerate() {
        let values = &frames.values[i * width..(i + 1) * width];
        baker
            .bake_frame(i, values, &mut out.row)
            .map_err(|e| CliError::input(format!("{file}: {e}")))?;
        out.push(i as f64);
    }
    Ok(out.text)
}

/// The clip `clip` (or the file's only one) of the mesh file `path`, moved onto the project
/// mesh's nodes and sampled at `fps`: the DOF values per frame, and the clip itself.
pub(super) fn clip_frames(
    loaded: &LoadedProject,
    path: &Path,
    clip: Option<&str>,
    fps: f64,
) -> Result<(ClipFrames, Animation), CliError> {
    let chosen = pick_clip(loaded, path, clip)?;
    let frames = sample_clip(&loaded.asset, &loaded.project, &chosen, fps)
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    Ok((frames, chosen))
}

/// The clip `clip` (or the file's only one) of the mesh file `path`, moved onto the project mesh's
/// nodes. A missing or ambiguous clip is an input error that lists the clips there are.
pub(super) fn pick_clip(
    loaded: &LoadedProject,
    path: &Path,
    clip: Option<&str>,
) -> Result<Animation, CliError> {
    let file = path.display().to_string();
    let source = import_mesh_file(path).map_err(|e| CliError::input(e.to_string()))?;
    let names: Vec<&str> = source.animations.iter().map(|a| a.name.as_str()).collect();
    let available = || {
        if names.is_empty() {
            "the file has no clips".to_owned()
        } else {
            format!("available clips: {}", names.join(", "))
        }
    };
    let chosen = match (clip, source.animations.as_slice()) {
        (Some(name), clips) => clips.iter().find(|a| a.name == name).ok_or_else(|| {
            CliError::input(format!("{file}: no clip \"{name}\" ({})", available()))
        })?,
        (None, [only]) => only,
        (None, _) => {
            return Err(CliError::input(format!(
                "{file}: name the clip with --clip ({})",
                available()
            )));
        }
    };
    Ok(retarget(chosen, &source.nodes, &loaded.asset.nodes))
}
