//! Output files of commands, written so that a failure never leaves a half-written file.

use super::CliError;
use std::path::Path;

/// Writes `text` to `path` through [`crate::fileio::write_atomically`]: a random, exclusively created
/// temporary file beside it, synced, then renamed over `path`. A failure leaves `path` as it was and
/// no temporary file; a symlink planted at a temporary name is never followed.
pub fn write_file_atomically(path: &Path, text: impl AsRef<[u8]>) -> Result<(), CliError> {
    crate::fileio::write_atomically(path, text.as_ref(), false)
        .map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))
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
