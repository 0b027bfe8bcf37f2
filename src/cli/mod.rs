//! The command line: `posespace [FILE]` opens the editor, subcommands work without a window.

pub mod bake;
pub mod csv;
pub mod export;
pub mod export_gltf;
pub mod inspect;
pub mod mirror;
pub mod output;
pub mod posed;
pub mod render;
pub mod sculpt;
pub mod weights;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// posespace: a pose-space editor for character riggers (simplicial interpolation of correctives).
#[derive(Debug, Parser)]
#[command(
    name = "posespace",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// What to do; without a command the editor opens.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A project (`.json`) or mesh (`.glb`, `.gltf`) to open in the editor (default: the built-in demo).
    pub file: Option<PathBuf>,
    /// Save what the editor shows as a PNG once it has rendered `--exit-after-frames` frames.
    #[arg(long, value_name = "OUT.png")]
    pub screenshot: Option<PathBuf>,
    /// Close the editor after this many frames (exit status 0).
    #[arg(long, value_name = "N")]
    pub exit_after_frames: Option<u64>,
    /// Open the editor with a DOF at this value, in the DOF's units (degrees for rotations).
    /// Repeatable.
    #[arg(long = "pose", value_name = "REGION/DOF=VALUE")]
    pub pose: Vec<String>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Blendshape weights of query poses against sample poses, as CSV on stdout.
    Weights(weights::WeightsArgs),
    /// What a mesh or project holds, and how well a project's poses cover their DOF box.
    Inspect(inspect::InspectArgs),
    /// A project's regions as setup JSON that a runtime evaluates without posespace.
    Export(export::ExportArgs),
    /// Per-frame shape weights of an animation (CSV of DOF values, or a glTF clip), as CSV.
    Bake(bake::BakeArgs),
    /// Add the mirror image of a region (left to right) to a project.
    Mirror(mirror::MirrorArgs),
    /// Render a project at a pose to a PNG, without a window.
    Render(render::RenderArgs),
    /// Write the mesh deformed at a pose (skinning and correctives) as OBJ or glb, for sculpting.
    Posed(posed::PosedArgs),
    /// Turn a sculpt of the posed mesh into the pose's corrective, saved with the project.
    Sculpt(sculpt::SculptArgs),
}

/// An error to report on stderr, with the exit status it maps to.
#[derive(Debug)]
pub struct CliError {
    /// 2 for bad input (files, arguments), 1 for everything else.
    pub status: u8,
    /// The message, already naming the file and place.
    pub message: String,
}

impl CliError {
    /// Bad input: exit status 2.
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            status: 2,
            message: message.into(),
        }
    }

    /// A failure that is not the input's fault: exit status 1.
    pub fn internal(message: impl Into<String>) -> Self {
        Self {
            status: 1,
            message: message.into(),
        }
    }
}

impl CliError {
    /// A region's pose space could not be built: an engine invariant that failed
    /// ([`crate::interp::BuildError::Internal`]) is an internal failure (exit 1), anything else is the
    /// input's fault (exit 2). `file` names the input in the message.
    pub fn region(file: &str, e: &crate::rig::RegionError) -> Self {
        let message = format!("{file}: {e}");
        if matches!(e.error, crate::interp::BuildError::Internal(_)) {
            Self::internal(message)
        } else {
            Self::input(message)
        }
    }
}

impl From<csv::CsvError> for CliError {
    fn from(e: csv::CsvError) -> Self {
        Self::input(e.to_string())
    }
}

/// Where a command writes its result: stdout, written only once the whole result is ready, so a
/// failing command prints nothing there.
pub struct Output {
    sink: Box<dyn Write>,
}

impl Output {
    /// Standard output.
    pub fn stdout() -> Self {
        Self {
            sink: Box::new(std::io::stdout()),
        }
    }

    /// A writer of the caller's choice (for tests).
    pub fn to(sink: Box<dyn Write>) -> Self {
        Self { sink }
    }

    /// Writes `text` and flushes.
    pub fn write(&mut self, text: &str) -> Result<(), CliError> {
        self.sink
            .write_all(text.as_bytes())
            .and_then(|()| self.sink.flush())
            .map_err(|e| CliError::internal(format!("cannot write the output: {e}")))
    }
}

/// Loads the project at `path`, or the built-in demo without one; errors are input errors.
pub fn load_project_or_demo(
    path: Option<&std::path::Path>,
) -> Result<crate::rig::LoadedProject, CliError> {
    match path {
        Some(p) => crate::rig::load_project(p).map_err(|e| CliError::input(e.to_string())),
        None => crate::demo::demo_project().map_err(|e| CliError::internal(e.to_string())),
    }
}

/// Opens the editor; a failed `--screenshot` makes the exit status 1.
fn run_editor(cli: &Cli) -> Result<(), CliError> {
    let failed = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let options = crate::ui::EditorOptions {
        file: cli.file.clone(),
        screenshot: cli.screenshot.clone(),
        exit_after_frames: cli.exit_after_frames,
        pose: cli.pose.clone(),
        failed: failed.clone(),
        config_dir: None,
        ..crate::ui::EditorOptions::default()
    };
    crate::ui::run(options).map_err(CliError::internal)?;
    if failed.load(std::sync::atomic::Ordering::SeqCst) {
        return Err(CliError::internal("the screenshot could not be written"));
    }
    Ok(())
}

/// Runs the program with the process arguments.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Weights(args)) => weights::run(args, &mut Output::stdout()),
        Some(Command::Inspect(args)) => inspect::run(args, &mut Output::stdout()),
        Some(Command::Export(args)) => export::run(args),
        Some(Command::Bake(args)) => bake::run(args, &mut Output::stdout()),
        Some(Command::Mirror(args)) => mirror::run(args),
        Some(Command::Render(args)) => render::run(args),
        Some(Command::Posed(args)) => posed::run(args),
        Some(Command::Sculpt(args)) => sculpt::run(args, &mut Output::stdout()),
        None => run_editor(&cli),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "posespace: error: {}", e.message);
            ExitCode::from(e.status)
        }
    }
}
