//! Reading and writing project files: located errors on load, and saves that never lose work.

use super::project::{MigrationError, Project, ProjectDocument, VERSION, migrate};
use super::validate::{Problem, validate};
use crate::mesh::MeshAsset;
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a project could not be loaded or saved. Every variant names the file.
#[derive(Debug, Error)]
pub enum ProjectError {
    /// The file could not be read.
    #[error("{path}: cannot read the project: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the JSON parser said.
        message: String,
    },
    /// The JSON is not a posespace project, or from a newer posespace.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A field has the wrong type or an unknown key.
    #[error("{path}: {json_path}: {message}")]
    Field {
        /// The file.
        path: PathBuf,
        /// Where in the document, e.g. `regions[0].dofs[1].min`.
        json_path: String,
        /// What is wrong.
        message: String,
    },
    /// The project parses but is inconsistent; every problem is listed.
    #[error("{path}: {}", ProblemList(problems))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// All problems found.
        problems: Vec<Problem>,
    },
    /// The project's mesh could not be imported.
    #[error("{path}: mesh: {source}")]
    Mesh {
        /// The project file.
        path: PathBuf,
        /// The import error (it names the mesh file).
        source: Box<crate::mesh::ImportError>,
    },
    /// The project could not be written.
    #[error("{path}: cannot save the project: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Most problems an error message lists; the rest are counted ("and N more").
pub const MAX_LISTED_PROBLEMS: usize = 50;

struct ProblemList<'a>(&'a [Problem]);

impl fmt::Display for ProblemList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.0.len();
        write!(f, "{n} problem{}", if n == 1 { "" } else { "s" })?;
        for p in self.0.iter().take(MAX_LISTED_PROBLEMS) {
            write!(f, "\n  {p}")?;
        }
        if n > MAX_LISTED_PROBLEMS {
            write!(f, "\n  and {} more", n - MAX_LISTED_PROBLEMS)?;
        }
        Ok(())
    }
}

/// Parses project text read from `path` (used for messages) and checks it on its own (without the
/// mesh).
pub fn parse_project(path: &Path, text: &str) -> Result<Project, ProjectError> {
    let project = parse_document(path, text)?;
    invalid_unless_empty(path, validate(&project, None))?;
    Ok(project)
}

fn invalid_unless_empty(path: &Path, problems: Vec<Problem>) -> Result<(), ProjectError> {
    if problems.is_empty() {
        Ok(())
    } else {
        Err(ProjectError::Invalid {
            path: path.to_owned(),
            problems,
        })
    }
}

/// Parses project text into the model, reporting syntax, version and field errors (not validation).
fn parse_document(path: &Path, text: &str) -> Result<Project, ProjectError> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| ProjectError::Syntax {
            path: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: e
                .to_string()
                .split(" at line")
                .next()
                .unwrap_or_default()
                .to_owned(),
        })?;
    let value = migrate(value).map_err(|e| ProjectError::Format {
        path: path.to_owned(),
        message: match e {
            MigrationError::NotAProject(why) => format!("not a posespace project ({why})"),
            MigrationError::BadVersion(v) => format!("bad \"version\": {v}"),
            MigrationError::TooNew(v) => {
                format!("written by a newer posespace (format version {v}; this one reads up to {VERSION})")
            }
        },
    })?;
    let document: ProjectDocument = serde_path_to_error::deserialize(value).map_err(|e| {
        let json_path = e.path().to_string();
        ProjectError::Field {
            path: path.to_owned(),
            json_path,
            message: e.into_inner().to_string(),
        }
    })?;
    Ok(Project {
        mesh: document.mesh,
        regions: document.regions,
    })
}

/// Reads the project file at `path` and checks it on its own (not against the mesh).
pub fn read_project(path: &Path) -> Result<Project, ProjectError> {
    let text = read_text(path)?;
    parse_project(path, &text)
}

/// Reads a project file: a regular file (not a FIFO or device) of at most
/// [`crate::fileio::limits::PROJECT_BYTES`] bytes of UTF-8.
fn read_text(path: &Path) -> Result<String, ProjectError> {
    crate::fileio::read_regular_text(path, crate::fileio::limits::PROJECT_BYTES).map_err(|e| {
        ProjectError::Read {
            path: path.to_owned(),
            source: e.into(),
        }
    })
}

/// The mesh file of a project stored at `project_path`.
pub fn mesh_path(project_path: &Path, project: &Project) -> PathBuf {
    let base = project_path.parent().unwrap_or_else(|| Path::new("."));
    base.join(project.mesh.replace('/', std::path::MAIN_SEPARATOR_STR))
}

/// A project together with its imported mesh, both checked against each other.
#[derive(Clone, Debug)]
pub struct LoadedProject {
    /// Where the project file is.
    pub path: PathBuf,
    /// The project.
    pub project: Project,
    /// The mesh it refers to.
    pub asset: MeshAsset,
}

/// Reads a project and its mesh, and checks that every joint and shape it names exists. The problems
/// of the project on its own and against its mesh are reported together, so that one round of fixes
/// suffices.
pub fn load_project(path: &Path) -> Result<LoadedProject, ProjectError> {
    let text = read_text(path)?;
    let project = parse_document(path, &text)?;
    let asset = match crate::mesh::import_gltf(&mesh_path(path, &project)) {
        Ok(asset) => asset,
        Err(e) => {
            // Problems of the project itself still come first; the mesh error then stands alone.
            invalid_unless_empty(path, validate(&project, None))?;
            return Err(ProjectError::Mesh {
                path: path.to_owned(),
                source: Box::new(e),
            });
        }
    };
    check_against_mesh(path, &project, &asset)?;
    Ok(LoadedProject {
        path: path.to_owned(),
        project,
        asset,
    })
}

/// Checks a project against the mesh it drives.
pub fn check_against_mesh(
    path: &Path,
    project: &Project,
    asset: &MeshAsset,
) -> Result<(), ProjectError> {
    invalid_unless_empty(path, validate(project, Some(asset)))
}

/// Saves `project` to `path` without ever leaving a broken file: through
/// [`crate::fileio::write_atomically`] (a random, exclusively created temporary file in the same folder,
/// synced, renamed over `NAME`), keeping the previous file as `NAME.bak` ([`backup_path`]).
pub fn save_project(project: &Project, path: &Path) -> Result<(), ProjectError> {
    crate::fileio::write_atomically(path, project.to_json().as_bytes(), true).map_err(|source| {
        ProjectError::Write {
            path: path.to_owned(),
            source,
        }
    })
}

/// The backup a save of `path` keeps of the previous file.
pub fn backup_path(path: &Path) -> PathBuf {
    crate::fileio::backup_path(path)
}
