//! Output files of commands, written so that a failure never leaves a half-written file.

use super::CliError;
use crate::rig::file::{temporary_path, write_temporary};
use std::path::Path;

/// Writes `text` to `path` the way the project saver does: to a temporary file beside it, synced, then
/// renamed over `path` (atomic on one file system). A failure leaves `path` as it was.
pub fn write_file_atomically(path: &Path, text: impl AsRef<[u8]>) -> Result<(), CliError> {
    let failed = |why: String| CliError::input(format!("{}: cannot write: {why}", path.display()));
    let temporary = write_temporary(path, text).map_err(|e| {
        let _ = std::fs::remove_file(temporary_path(path));
        match e {
            crate::rig::ProjectError::Write { source, .. } => failed(source.to_string()),
            other => failed(other.to_string()),
        }
    })?;
    if let Err(e) = std::fs::rename(&temporary, path) {
        let _ = std::fs::remove_file(&temporary);
        return Err(failed(e.to_string()));
    }
    Ok(())
}

/// Writes an image as PNG through [`write_file_atomically`], so a failure leaves no half image.
pub fn write_png_atomically(image: &image::RgbaImage, path: &Path) -> Result<(), CliError> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| {
            CliError::internal(format!("{}: cannot encode the image: {e}", path.display()))
        })?;
    write_file_atomically(path, bytes.into_inner())
}
