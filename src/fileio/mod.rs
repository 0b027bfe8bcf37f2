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

/// Size caps of the files posespace reads, each stated in the error when exceeded.
pub mod limits {
    /// A project file (JSON): far above any real rig, small enough to parse in memory.
    pub const PROJECT_BYTES: u64 = 64 << 20;
    /// A mesh (`.glb`/`.gltf`) or one of its external buffers.
    pub const MESH_BYTES: u64 = 2 << 30;
    /// A CSV table of poses or DOF values.
    pub const CSV_BYTES: u64 = 1 << 30;
}

/// The marker every temporary file of [`write_atomically`] ends with: `.NAME.XXXXXX.saving`, where
/// `XXXXXX` is random. A kill during a write can leave one behind; the next write of the same target
/// removes it (see [`remove_stale_temporaries`]).
pub const TEMPORARY_SUFFIX: &str = ".saving";

/// How old a leftover temporary file must be before a later write of the same target removes it: a
/// write in progress in another process is never that slow to finish writing its bytes.
pub const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(60);

/// Writes `bytes` to `path` atomically: a random, exclusively created temporary file beside `path`,
/// fsync, then rename over `path`. With `keep_backup`, a previous regular file at `path` is first
/// copied to [`backup_path`] (`NAME.bak`), itself atomically. On any error the temporary files are
/// removed and `path` is unchanged.
///
/// The temporary name is `.NAME.XXXXXX.saving` with a random `XXXXXX`, created with `O_CREAT | O_EXCL`
/// (so a file or symlink planted at any name is never opened, let alone followed); a symlink at `path`
/// itself is replaced by the new file, never written through.
pub fn write_atomically(path: &Path, bytes: &[u8], keep_backup: bool) -> std::io::Result<()> {
    let folder = folder_of(path);
    let name = file_name(path)?;
    remove_stale_temporaries(path);
    // `tempfile` opens with O_CREAT | O_EXCL (retrying other random names if one exists) and deletes
    // the file when dropped unless it was persisted: every early return below cleans up.
    let mut temporary = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(TEMPORARY_SUFFIX)
        .tempfile_in(&folder)?;
    // The temporary is created private (0600); the result gets the previous file's permissions, or
    // the usual rw-r--r-- of a new document, as a plain `File::create` would have given it.
    let created = temporary.as_file().metadata()?.permissions();
    temporary
        .as_file()
        .set_permissions(target_permissions(path, created))?;
    temporary.write_all(bytes)?;
    temporary.as_file().sync_all()?;
    if keep_backup && std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        // Copy through a temporary of its own so a crash never leaves a half backup either.
        let mut previous = std::fs::File::open(path)?;
        let mut backup_temporary = tempfile::Builder::new()
            .prefix(&format!(".{name}.bak."))
            .suffix(TEMPORARY_SUFFIX)
            .tempfile_in(&folder)?;
        std::io::copy(&mut previous, backup_temporary.as_file_mut())?;
        backup_temporary.as_file().sync_all()?;
        backup_temporary
            .persist(backup_path(path))
            .map_err(|e| e.error)?;
    }
    // A failed persist hands the temporary back inside the error; dropping it removes the file.
    temporary.persist(path).map_err(|e| e.error)?;
    // Persist the rename itself; not every platform can open a folder, so this is best effort.
    if let Ok(dir) = std::fs::File::open(&folder) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// The permissions a write of `path` gives the file: those of the regular file there now, else
/// rw-r--r-- (0644) on Unix and `created` (the temporary's own) elsewhere.
fn target_permissions(path: &Path, created: std::fs::Permissions) -> std::fs::Permissions {
    if let Ok(meta) = std::fs::symlink_metadata(path)
        && meta.is_file()
    {
        return meta.permissions();
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = created;
        std::fs::Permissions::from_mode(0o644)
    }
    #[cfg(not(unix))]
    created
}

/// Removes temporary files that an interrupted [`write_atomically`] of `path` left beside it (a killed
/// process cannot clean up): regular files named `.NAME.XXXXXX.saving` or `.NAME.bak.XXXXXX.saving`
/// whose last change is older than [`STALE_AFTER`]. Returns how many it removed. Best effort: a file
/// it cannot inspect or remove is left.
pub fn remove_stale_temporaries(path: &Path) -> usize {
    let Ok(name) = file_name(path) else {
        return 0;
    };
    let Ok(entries) = std::fs::read_dir(folder_of(path)) else {
        return 0;
    };
    let prefix = format!(".{name}.");
    let mut removed = 0;
    for entry in entries.flatten() {
        let entry_name = entry.file_name();
        let Some(entry_name) = entry_name.to_str() else {
            continue;
        };
        let Some(middle) = entry_name
            .strip_prefix(&prefix)
            .and_then(|rest| rest.strip_suffix(TEMPORARY_SUFFIX))
        else {
            continue;
        };
        let random = middle.strip_prefix("bak.").unwrap_or(middle);
        if random.is_empty() || !random.chars().all(|c| c.is_ascii_alphanumeric()) {
            continue;
        }
        // Not followed: a symlink or anything but a regular file is left alone.
        let Ok(meta) = std::fs::symlink_metadata(entry.path()) else {
            continue;
        };
        let old = meta
            .modified()
            .ok()
            .and_then(|m| m.elapsed().ok())
            .is_some_and(|age| age >= STALE_AFTER);
        if meta.is_file() && old && std::fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn file_name(path: &Path) -> std::io::Result<String> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the path names no file (it ends in `..` or is a root)",
            )
        })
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
    #[error("the file has {size} bytes, more than the limit of {limit} bytes")]
    TooLarge {
        /// The file's size in bytes (at least; reading stopped past the limit).
        size: u64,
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
        return Err(ReadError::TooLarge {
            size: declared,
            limit: max_bytes,
        });
    }
    let mut bytes = Vec::with_capacity(usize::try_from(declared).unwrap_or(0));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge {
            size: bytes.len() as u64,
            limit: max_bytes,
        });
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

impl From<ReadError> for std::io::Error {
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Io(e) => e,
            other => std::io::Error::new(std::io::ErrorKind::InvalidInput, other.to_string()),
        }
    }
}

/// Opens `path` for reading after checking it is a regular file (symlinks followed). The check is made
/// on the path first (opening a FIFO for reading would block until a writer appears) and again on the
/// open handle. For readers that take only a bounded prefix of a file (a glTF buffer).
pub fn open_regular(path: &Path) -> Result<std::fs::File, ReadError> {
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

    #[cfg(unix)]
    #[test]
    fn a_new_file_is_readable_by_others_and_a_replaced_one_keeps_its_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("new.json");
        write_atomically(&path, b"one", false).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), 0o644);
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_atomically(&path, b"two", true).unwrap();
        assert_eq!(mode(&path), 0o600);
    }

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

    #[cfg(unix)]
    #[test]
    fn stale_temporaries_are_removed_but_links_and_others_are_not() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("W.csv");
        let old = std::time::SystemTime::now() - 2 * STALE_AFTER;
        let age = |p: &Path| {
            std::fs::File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(old)
                .unwrap();
        };
        let stale = dir.path().join(".W.csv.aB3dE9.saving");
        let stale_backup = dir.path().join(".W.csv.bak.Qw12er.saving");
        let fresh = dir.path().join(".W.csv.zzzzzz.saving");
        let other = dir.path().join(".W.csvx.aB3dE9.saving");
        let odd = dir.path().join(".W.csv.a/b.saving".replace('/', "_"));
        for p in [&stale, &stale_backup, &fresh, &other, &odd] {
            std::fs::write(p, b"x").unwrap();
        }
        for p in [&stale, &stale_backup, &other, &odd] {
            age(p);
        }
        let victim = dir.path().join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        age(&victim);
        let link = dir.path().join(".W.csv.LiNk00.saving");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        assert_eq!(remove_stale_temporaries(&path), 2);
        assert!(!stale.exists() && !stale_backup.exists());
        assert!(fresh.exists() && other.exists() && odd.exists());
        assert!(std::fs::symlink_metadata(&link).is_ok(), "a link is left");
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
        // A write removes them too, and leaves none of its own.
        std::fs::write(&stale, b"x").unwrap();
        age(&stale);
        write_atomically(&path, b"frame\n", false).unwrap();
        assert!(!stale.exists());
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
            Err(ReadError::TooLarge { size: 10, limit: 9 })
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
