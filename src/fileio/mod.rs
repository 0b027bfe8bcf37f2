//! Reading and writing the user's files safely: one atomic writer and one bounded reader for the whole
//! application (project save, autosave, command outputs, the demo mesh, sidecars).
//!
//! Writing goes to a temporary file with a random name created exclusively in the target's own folder
//! (so a planted file or symlink at a guessable name is never followed), is synced, then renamed over the
//! target; the folder is synced so the rename itself survives a crash. A failure at any step removes the
//! temporary file and leaves the target as it was. Reading refuses anything that is not a regular file
//! (a FIFO would block forever, `/dev/zero` never ends) and stops at a stated size cap instead of growing
//! without bound.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Writes `bytes` to `path` atomically: a random, exclusively created temporary file beside `path`,
/// fsync, then rename over `path`. With `keep_backup`, a previous file at `path` is first copied to
/// [`backup_path`] (`NAME.bak`). On any error the temporary file is removed and `path` is unchanged.
pub fn write_atomically(path: &Path, bytes: &[u8], keep_backup: bool) -> std::io::Result<()> {
    let folder = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // `tempfile` opens with O_CREAT | O_EXCL under a random name, and deletes the file when dropped
    // unless it was persisted: every early return below cleans up.
    let mut temporary = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".saving")
        .tempfile_in(&folder)?;
    temporary.write_all(bytes)?;
    temporary.as_file().sync_all()?;
    if keep_backup && std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        let backup = backup_path(path);
        // Copy through a temporary of its own so a crash never leaves a half backup either.
        let previous = std::fs::read(path)?;
        let mut backup_temporary = tempfile::Builder::new()
            .prefix(&format!(".{name}.bak."))
            .suffix(".saving")
            .tempfile_in(&folder)?;
        backup_temporary.write_all(&previous)?;
        backup_temporary.as_file().sync_all()?;
        backup_temporary.persist(&backup).map_err(|e| e.error)?;
    }
    temporary.persist(path).map_err(|e| e.error)?;
    // Persist the rename itself; not every platform can open a folder, so this is best effort.
    if let Ok(dir) = std::fs::File::open(&folder) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// The backup [`write_atomically`] keeps of the previous file: `NAME.bak` beside it.
pub fn backup_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{name}.bak"))
}

/// Why a file could not be read by [`read_regular_file`].
#[derive(Debug, Error)]
pub enum ReadError {
    /// The path does not name a regular file (a folder, FIFO, socket or device; symlinks are followed).
    #[error("not a regular file ({kind})")]
    NotRegular {
        /// What it is instead, in words.
        kind: &'static str,
    },
    /// The file is larger than the reader accepts.
    #[error("the file is larger than the limit of {limit} bytes")]
    TooLarge {
        /// The cap in bytes.
        limit: u64,
    },
    /// The operating system refused (missing file, no permission, ...).
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Reads a whole user file, refusing anything but a regular file and anything over `max_bytes` bytes.
/// The cap is also enforced while reading, so a file that grows under the reader cannot exceed it.
pub fn read_regular_file(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadError> {
    let file = open_regular(path)?;
    let declared = file.metadata()?.len();
    if declared > max_bytes {
        return Err(ReadError::TooLarge { limit: max_bytes });
    }
    let mut bytes = Vec::with_capacity(usize::try_from(declared).unwrap_or(0));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge { limit: max_bytes });
    }
    Ok(bytes)
}

/// Like [`read_regular_file`], for text: invalid UTF-8 is an `InvalidData` I/O error.
pub fn read_regular_text(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    let bytes = read_regular_file(path, max_bytes)?;
    String::from_utf8(bytes).map_err(|e| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })
}

/// Opens `path` for reading after checking it is a regular file. The check is made on the path first
/// (opening a FIFO for reading would block until a writer appears) and again on the open handle.
fn open_regular(path: &Path) -> Result<std::fs::File, ReadError> {
    let kind = |m: &std::fs::Metadata| -> Option<&'static str> {
        let t = m.file_type();
        if t.is_file() {
            None
        } else if t.is_dir() {
            Some("a folder")
        } else {
            Some(special_kind(&t))
        }
    };
    if let Some(kind) = kind(&std::fs::metadata(path)?) {
        return Err(ReadError::NotRegular { kind });
    }
    let file = std::fs::File::open(path)?;
    if let Some(kind) = kind(&file.metadata()?) {
        return Err(ReadError::NotRegular { kind });
    }
    Ok(file)
}

#[cfg(unix)]
fn special_kind(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::FileType) -> &'static str {
    "a special file"
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn writes_replaces_and_keeps_a_backup() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.json");
        write_atomically(&path, b"one", true).unwrap();
        assert!(!backup_path(&path).exists(), "no previous file, no backup");
        write_atomically(&path, b"two", true).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read(backup_path(&path)).unwrap(), b"one");
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".saving"))
            .collect();
        assert!(left.is_empty(), "temporary files left: {left:?}");
    }

    #[test]
    fn a_failed_write_leaves_the_target_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub");
        std::fs::create_dir(&path).unwrap();
        // Renaming a file over a non-empty folder fails after the temporary was written.
        std::fs::write(path.join("inside"), b"x").unwrap();
        assert!(write_atomically(&path, b"data", false).is_err());
        assert!(path.is_dir());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the folder remains");
    }

    #[test]
    fn reads_refuse_folders_and_caps() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            read_regular_file(dir.path(), 10),
            Err(ReadError::NotRegular { kind: "a folder" })
        ));
        let path = dir.path().join("f");
        std::fs::write(&path, b"0123456789").unwrap();
        assert_eq!(read_regular_file(&path, 10).unwrap().len(), 10);
        assert!(matches!(
            read_regular_file(&path, 9),
            Err(ReadError::TooLarge { limit: 9 })
        ));
    }

    #[cfg(unix)]
    #[test]
    fn reads_refuse_devices() {
        let zero = Path::new("/dev/zero");
        if zero.exists() {
            assert!(matches!(
                read_regular_file(zero, 1 << 20),
                Err(ReadError::NotRegular {
                    kind: "a character device"
                })
            ));
        }
    }
}
