//! The editor's own file browser: a path field and the folder's list, for desktops where the native
//! dialog cannot open (no XDG portal: rfd then answers at once as if the user had cancelled), or
//! whenever the user prefers it (File menu).

use super::command::{Command, Commands, FilePurpose};
use super::dialog::{Outcome, dialog, enter_pressed};
use std::path::{Path, PathBuf};

/// Most entries listed of one folder (a huge folder must not stall the frame or the memory).
const MAX_ENTRIES: usize = 2000;

/// One listed entry.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Entry {
    name: String,
    is_dir: bool,
}

/// The browser's state: what it is for, the folder shown, the path typed.
#[derive(Clone, Debug)]
pub struct FileBrowser {
    /// What the chosen file is for.
    pub purpose: FilePurpose,
    /// The folder listed.
    dir: PathBuf,
    /// The path field (a file name is taken relative to `dir`).
    pub path: String,
    /// The folder's entries, read when the folder changes.
    entries: Vec<Entry>,
    /// Why the folder could not be listed, or that it was cut short.
    listing_note: Option<String>,
    /// Why the native dialog is not used, shown at the top.
    pub reason: Option<String>,
    /// Why the last OK was refused.
    problem: Option<String>,
}

impl FileBrowser {
    /// A browser for `purpose`, starting from `suggested` (a file or folder) or the current folder.
    pub fn new(purpose: FilePurpose, suggested: Option<&Path>, reason: Option<String>) -> Self {
        let start = suggested
            .map(super::document::absolute)
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("/"));
        let (dir, name) = if start.is_dir() {
            (start, String::new())
        } else {
            let dir = start
                .parent()
                .map(Path::to_owned)
                .filter(|d| d.is_dir())
                .or_else(|| std::env::current_dir().ok())
                .unwrap_or_else(|| PathBuf::from("/"));
            let name = start
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            (dir, name)
        };
        let mut browser = Self {
            purpose,
            path: if purpose.writes() || !name.is_empty() {
                dir.join(&name).display().to_string()
            } else {
                String::new()
            },
            dir,
            entries: Vec::new(),
            listing_note: None,
            reason,
            problem: None,
        };
        browser.list();
        browser
    }

    /// The folder shown.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn list(&mut self) {
        self.entries.clear();
        self.listing_note = None;
        let extensions = self.purpose.extensions();
        match std::fs::read_dir(&self.dir) {
            Ok(read) => {
                for entry in read.flatten() {
                    if self.entries.len() >= MAX_ENTRIES {
                        self.listing_note = Some(format!("only the first {MAX_ENTRIES} entries"));
                        break;
                    }
                    let name = entry.file_name().to_string_lossy().into_owned();
                    if name.starts_with('.') {
                        continue;
                    }
                    let is_dir = entry.path().is_dir();
                    let shown = is_dir
                        || Path::new(&name)
                            .extension()
                            .is_some_and(|e| extensions.iter().any(|x| e.eq_ignore_ascii_case(x)));
                    if shown {
                        self.entries.push(Entry { name, is_dir });
                    }
                }
                self.entries
                    .sort_by(|a, b| b.is_dir.cmp(&a.is_dir).then(a.name.cmp(&b.name)));
            }
            Err(e) => self.listing_note = Some(format!("{}: {e}", self.dir.display())),
        }
    }

    fn enter(&mut self, dir: PathBuf) {
        self.dir = dir;
        if self.purpose.writes() {
            let name = Path::new(&self.path)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            self.path = self.dir.join(name).display().to_string();
        }
        self.list();
    }

    /// The file the path field names (relative names are taken in the folder shown).
    pub fn chosen(&self) -> Option<PathBuf> {
        let text = self.path.trim();
        if text.is_empty() {
            return None;
        }
        let path = PathBuf::from(text);
        Some(if path.is_absolute() {
            path
        } else {
            self.dir.join(path)
        })
    }

    /// Checks the chosen path for the purpose: a file to read must exist and be a file; a file to
    /// write needs an existing folder and a file name.
    pub fn check(&self) -> Result<PathBuf, String> {
        let path = self.chosen().ok_or("type a file name or pick a file")?;
        if path.is_dir() {
            return Err(format!("{} is a folder", path.display()));
        }
        if self.purpose.writes() {
            let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
            if parent.is_some_and(|p| !p.is_dir()) {
                return Err(format!("{}: no such folder", path.display()));
            }
        } else if !path.is_file() {
            return Err(format!("{}: no such file", path.display()));
        }
        Ok(path)
    }
}

/// Shows the browser; OK (or Enter) pushes [`Command::FileChosen`].
pub fn file_browser_ui(
    ctx: &egui::Context,
    browser: &mut FileBrowser,
    commands: &mut Commands,
) -> Outcome {
    let mut go_to: Option<PathBuf> = None;
    let mut pick_and_ok = false;
    let ((ok, cancel), escape) = dialog(ctx, "files", |ui| {
        ui.set_min_width(520.0);
        ui.heading(browser.purpose.title());
        if let Some(reason) = &browser.reason {
            ui.colored_label(ui.visuals().warn_fg_color, reason);
        }
        ui.horizontal(|ui| {
            if ui.button("Up").on_hover_text("The folder above").clicked() {
                go_to = browser.dir.parent().map(Path::to_owned);
            }
            if ui.button("Home").clicked() {
                go_to = std::env::var_os("HOME").map(PathBuf::from);
            }
            ui.label(browser.dir.display().to_string());
        });
        egui::ScrollArea::vertical()
            .max_height(300.0)
            .auto_shrink([false, true])
            .show(ui, |ui| {
                for entry in &browser.entries {
                    let text = if entry.is_dir {
                        format!("{}/", entry.name)
                    } else {
                        entry.name.clone()
                    };
                    let full = browser.dir.join(&entry.name);
                    let selected = browser.chosen().as_deref() == Some(full.as_path());
                    let response = ui.selectable_label(selected, text);
                    if entry.is_dir && response.clicked() {
                        go_to = Some(full);
                    } else if !entry.is_dir {
                        if response.clicked() {
                            browser.path = full.display().to_string();
                        }
                        if response.double_clicked() {
                            browser.path = full.display().to_string();
                            pick_and_ok = true;
                        }
                    }
                }
                if browser.entries.is_empty() {
                    ui.weak("(no folders or matching files here)");
                }
            });
        if let Some(note) = &browser.listing_note {
            ui.weak(note);
        }
        ui.horizontal(|ui| {
            ui.label(if browser.purpose.writes() {
                "Save to"
            } else {
                "File"
            });
            let edit = egui::TextEdit::singleline(&mut browser.path).desired_width(420.0);
            let response = ui.add(edit);
            if !response.has_focus() && !response.lost_focus() && browser.path.is_empty() {
                response.request_focus();
            }
        });
        ui.weak(format!(
            "Files shown: {}. Enter confirms, Escape cancels.",
            browser
                .purpose
                .extensions()
                .iter()
                .map(|e| format!(".{e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        if let Some(problem) = &browser.problem {
            ui.colored_label(ui.visuals().error_fg_color, problem);
        }
        ui.horizontal(|ui| {
            let ok = if browser.purpose.writes() {
                "Save"
            } else {
                "Open"
            };
            (ui.button(ok).clicked(), ui.button("Cancel").clicked())
        })
        .inner
    });
    if let Some(dir) = go_to.filter(|d| d.is_dir()) {
        browser.enter(dir);
        return Outcome::Keep;
    }
    if ok || pick_and_ok || enter_pressed(ctx) {
        // A typed folder opens it rather than being refused.
        if let Some(dir) = browser.chosen().filter(|p| p.is_dir()) {
            browser.path.clear();
            browser.enter(dir);
            return Outcome::Keep;
        }
        return match browser.check() {
            Ok(path) => {
                commands.push(Command::FileChosen(browser.purpose, path));
                Outcome::Close
            }
            Err(why) => {
                browser.problem = Some(why);
                Outcome::Keep
            }
        };
    }
    if cancel || escape {
        Outcome::Close
    } else {
        Outcome::Keep
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn the_browser_lists_folders_first_and_only_matching_files() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(dir.path().join("b.json"), "{}").unwrap();
        std::fs::write(dir.path().join("a.txt"), "").unwrap();
        std::fs::write(dir.path().join("m.glb"), "").unwrap();
        let browser = FileBrowser::new(FilePurpose::SaveAs, Some(dir.path()), None);
        let names: Vec<&str> = browser.entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["sub", "b.json"]);
        let open = FileBrowser::new(FilePurpose::Open, Some(dir.path()), None);
        assert_eq!(open.entries.len(), 3);
    }

    #[test]
    fn a_file_to_read_must_exist_and_a_file_to_write_needs_its_folder() {
        let dir = tempfile::tempdir().unwrap();
        let mut open = FileBrowser::new(FilePurpose::Open, Some(dir.path()), None);
        open.path = "missing.json".into();
        assert!(open.check().unwrap_err().contains("no such file"));
        let mut save = FileBrowser::new(FilePurpose::SaveAs, Some(dir.path()), None);
        save.path = "new.json".into();
        assert_eq!(save.check().unwrap(), dir.path().join("new.json"));
        save.path = dir.path().join("no/such/x.json").display().to_string();
        assert!(save.check().unwrap_err().contains("no such folder"));
    }
}
