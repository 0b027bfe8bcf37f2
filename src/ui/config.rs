//! Where the editor keeps its own files: recent files and the autosave of a never-saved project.

use std::path::{Path, PathBuf};

/// Most recent files remembered.
const RECENT_LIMIT: usize = 10;

/// The editor's folder: `$XDG_CONFIG_HOME/posespace`, else `~/.config/posespace`.
pub fn default_config_dir() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("posespace"))
}

/// The recently opened or saved files, most recent first (kept in the editor's folder `dir`).
pub fn recent_files(dir: Option<&Path>) -> Vec<PathBuf> {
    let Some(path) = dir.map(|d| d.join("recent.json")) else {
        return Vec::new();
    };
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str::<Vec<PathBuf>>(&t).ok())
        .unwrap_or_default()
}

/// Puts `file` first in the recent files; an error names the list's file (the editor shows it: a
/// read-only home loses only the list, but the user is told).
pub fn remember_recent(dir: Option<&Path>, file: &Path) -> Result<(), String> {
    let Some(dir) = dir else { return Ok(()) };
    let mut list = recent_files(Some(dir));
    let file = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_owned());
    list.retain(|p| *p != file);
    list.insert(0, file);
    list.truncate(RECENT_LIMIT);
    let target = dir.join("recent.json");
    let text = serde_json::to_string_pretty(&list)
        .map_err(|e| format!("{}: cannot write the recent files: {e}", target.display()))?;
    std::fs::create_dir_all(dir)
        .and_then(|()| crate::fileio::write_atomically(&target, text.as_bytes(), false))
        .map_err(|e| format!("{}: cannot write the recent files: {e}", target.display()))
}
