//! Reading and writing project files: located errors on load, and saves that never lose work.

use super::project::{MigrationError, Project, ProjectDocument, VERSION, migrate};
use super::sidecar::{MAX_SIDECAR_BYTES, SculptedShapes, sidecar_name, sidecar_path};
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
    /// The project's sidecar of sculpted shapes could not be read or does not fit the mesh.
    #[error("{path}: sculpted shapes {sidecar}: {message}")]
    Sidecar {
        /// The project file.
        path: PathBuf,
        /// The sidecar file.
        sidecar: PathBuf,
        /// What is wrong.
        message: String,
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
        sculpted: SculptedShapes {
            file: document.shapes,
            meshes: Vec::new(),
        },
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
    /// The mesh it refers to, with the project's sculpted shapes merged in.
    pub asset: MeshAsset,
    /// The mesh as its file has it, when the sculpted shapes changed it (`None`: the same as
    /// `asset`). The editor keeps it so that undoing a sculpt restores the file's shape.
    pub source: Option<MeshAsset>,
}

/// Reads a project and its mesh, and checks that every joint and shape it names exists. The problems
/// of the project on its own and against its mesh are reported together, so that one round of fixes
/// suffices.
///
/// A mesh file (`.glb`, `.gltf`, `.fbx`) is accepted too: it becomes a project without regions
/// whose mesh is that file, as when the editor opens one.
pub fn load_project(path: &Path) -> Result<LoadedProject, ProjectError> {
    if crate::mesh::is_mesh_file(path) {
        let asset = crate::mesh::import_mesh_file(path).map_err(|e| ProjectError::Mesh {
            path: path.to_owned(),
            source: Box::new(e),
        })?;
        let mesh = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return Ok(LoadedProject {
            path: path.to_owned(),
            project: Project {
                mesh,
                regions: Vec::new(),
                sculpted: Default::default(),
            },
            asset,
            source: None,
        });
    }
    let text = read_text(path)?;
    let mut project = parse_document(path, &text)?;
    let mut asset = match crate::mesh::import_mesh_file(&mesh_path(path, &project)) {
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
    let source = project.sculpted.file.is_some().then(|| asset.clone());
    load_sidecar(path, &mut project, &mut asset)?;
    check_against_mesh(path, &project, &asset)?;
    Ok(LoadedProject {
        path: path.to_owned(),
        project,
        asset,
        source,
    })
}

/// Reads the sidecar the project names (if any) into `project.sculpted` and merges its shapes into
/// `asset`, so that every consumer sees them as shapes of the mesh.
pub fn load_sidecar(
    path: &Path,
    project: &mut Project,
    asset: &mut MeshAsset,
) -> Result<(), ProjectError> {
    let Some(file) = project.sculpted.file.clone() else {
        return Ok(());
    };
    let sidecar = sidecar_path(path, &file);
    let failed = |message: String| ProjectError::Sidecar {
        path: path.to_owned(),
        sidecar: sidecar.clone(),
        message,
    };
    let bytes = crate::fileio::read_regular_file(&sidecar, MAX_SIDECAR_BYTES)
        .map_err(|e| failed(e.to_string()))?;
    let label = sidecar.display().to_string();
    let shapes = crate::mesh::import_gltf_slice(&bytes, sidecar.parent(), &label)
        .map_err(|e| failed(e.to_string()))?;
    let sculpted = SculptedShapes::from_asset(file, shapes);
    sculpted.merge_into(asset).map_err(failed)?;
    project.sculpted = sculpted;
    Ok(())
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
///
/// A project with sculpted shapes first writes its sidecar (`NAME.shapes.glb`, atomically, keeping
/// `NAME.shapes.glb.bak`), then the project file that names it.
pub fn save_project(project: &Project, path: &Path) -> Result<(), ProjectError> {
    let mut project = std::borrow::Cow::Borrowed(project);
    if !project.sculpted.is_empty() {
        let name = sidecar_name(path);
        let bytes =
            crate::mesh::write_glb_with(&project.sculpted.to_asset(), true).map_err(|e| {
                ProjectError::Write {
                    path: path.to_owned(),
                    source: std::io::Error::other(format!("sculpted shapes: {e}")),
                }
            })?;
        crate::fileio::write_atomically(&sidecar_path(path, &name), &bytes, true).map_err(
            |source| ProjectError::Write {
                path: sidecar_path(path, &name),
                source,
            },
        )?;
        project.to_mut().sculpted.file = Some(name);
    }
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
