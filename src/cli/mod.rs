//! The command line: `posespace [FILE]` opens the editor, subcommands work without a window.

pub mod csv;
pub mod inspect;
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
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Blendshape weights of query poses against sample poses, as CSV on stdout.
    Weights(weights::WeightsArgs),
    /// What a mesh or project holds, and how well a project's poses cover their DOF box.
    Inspect(inspect::InspectArgs),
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

/// Runs the program with the process arguments.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Weights(args)) => weights::run(args, &mut Output::stdout()),
        Some(Command::Inspect(args)) => inspect::run(args, &mut Output::stdout()),
        None => Err(CliError::input(
            "the editor is not part of this build yet; see `posespace --help`",
        )),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "posespace: error: {}", e.message);
            ExitCode::from(e.status)
        }
    }
}
