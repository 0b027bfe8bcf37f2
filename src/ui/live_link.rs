//! The live link: while a pose is being sculpted in another application, the editor watches the
//! posed mesh it wrote for that pose; each time the sculpting application saves the file, the sculpt
//! is read back and becomes the pose's corrective (the app applies it as one undoable step).
//!
//! The file's folder is watched ([`notify`]), not the file, since many applications save by writing
//! a new file and renaming it over the old one. A save is read once the file has been quiet for
//! [`SETTLE`] and its size and modification time did not change while it was read; a file that does
//! not read or does not match the mesh is tried again every [`RETRY`] while it may still be being
//! written, and reported only when it stays that way for [`GIVE_UP_AFTER`]. So a half-written file
//! is never applied, and a file that really stopped matching the mesh is said so clearly.

use crate::mesh::MeshAsset;
use glam::Vec3;
use notify::{EventKind, RecursiveMode, Watcher};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::time::{Duration, Instant, SystemTime};

/// How long a file must be quiet (no change event) before it is read.
pub const SETTLE: Duration = Duration::from_millis(150);

/// How soon a file that could not be read or did not match the mesh is tried again.
pub const RETRY: Duration = Duration::from_millis(250);

/// How long a file may keep failing (being written, or really wrong) before the failure is shown.
pub const GIVE_UP_AFTER: Duration = Duration::from_secs(2);

/// What the watcher found after a save of the linked file.
#[derive(Clone, PartialEq)]
pub enum LinkUpdate {
    /// The sculpt: every vertex of the mesh, in the mesh's order, checked against the mesh.
    Sculpt(Vec<Vec3>),
    /// The file could not be read or did not match the mesh, and stayed so (the message names the
    /// file and the place).
    Failed(String),
}

impl std::fmt::Debug for LinkUpdate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Sculpt(v) => write!(f, "Sculpt({} vertices)", v.len()),
            Self::Failed(why) => write!(f, "Failed({why:?})"),
        }
    }
}

/// A pose linked to the file its sculpt comes from.
pub struct LiveLink {
    /// The region of the pose being sculpted.
    pub region: String,
    /// The pose being sculpted.
    pub pose: String,
    /// The posed mesh the sculpting application edits.
    pub file: PathBuf,
    /// What the last save brought (shown in the status bar): when, and the outcome.
    pub last: Option<(SystemTime, Result<String, String>)>,
    updates: Receiver<LinkUpdate>,
    /// Dropping the watcher ends the watching thread (its event channel closes).
    _watcher: notify::RecommendedWatcher,
}

impl std::fmt::Debug for LiveLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveLink")
            .field("region", &self.region)
            .field("pose", &self.pose)
            .field("file", &self.file)
            .field("last", &self.last)
            .finish_non_exhaustive()
    }
}

impl LiveLink {
    /// Starts watching `file` (which must exist: the posed mesh just written) for sculpts of pose
    /// `region/pose` of a mesh shaped like `asset`; `wake` is called from the watching thread when an
    /// update is ready (the editor asks for a repaint). The error says why the folder cannot be
    /// watched.
    pub fn start(
        region: &str,
        pose: &str,
        file: &Path,
        asset: Arc<MeshAsset>,
        wake: impl Fn() + Send + 'static,
    ) -> Result<Self, String> {
        let folder = match file.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        let name = file
            .file_name()
            .ok_or_else(|| format!("{}: not a file name", file.display()))?
            .to_owned();
        let (event_tx, event_rx) = channel();
        let mut watcher = notify::recommended_watcher(event_tx)
            .map_err(|e| format!("cannot watch {}: {e}", folder.display()))?;
        watcher
            .watch(&folder, RecursiveMode::NonRecursive)
            .map_err(|e| format!("cannot watch {}: {e}", folder.display()))?;
        let (update_tx, updates) = channel();
        let watched = Watched {
            file: file.to_owned(),
            name,
            written: stamp(file),
            asset,
        };
        std::thread::Builder::new()
            .name("live link".into())
            .spawn(move || watched.run(&event_rx, &update_tx, &wake))
            .map_err(|e| format!("cannot start the live link: {e}"))?;
        Ok(Self {
            region: region.to_owned(),
            pose: pose.to_owned(),
            file: file.to_owned(),
            last: None,
            updates,
            _watcher: watcher,
        })
    }

    /// The updates that arrived since the last call, oldest first.
    pub fn poll(&mut self) -> Vec<LinkUpdate> {
        self.updates.try_iter().collect()
    }

    /// Waits up to `timeout` for the next update (tests; the editor polls).
    pub fn wait(&mut self, timeout: Duration) -> Option<LinkUpdate> {
        self.updates.recv_timeout(timeout).ok()
    }
}

/// The size and modification time of a file, to tell whether it changed.
type Stamp = Option<(u64, SystemTime)>;

fn stamp(path: &Path) -> Stamp {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.len(), meta.modified().ok()?))
}

fn is_obj(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

/// Whether the file's last byte ends a line (or the file is empty).
fn ends_a_line(path: &Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return true; // not a regular file: reading it says so
    }
    let Ok(mut file) = std::fs::File::open(path) else {
        return false;
    };
    let mut last = [b'\n'];
    match file.seek(SeekFrom::End(-1)) {
        Ok(_) => file.read_exact(&mut last).is_ok() && last[0] == b'\n',
        Err(_) => true,
    }
}

/// What the watching thread knows.
struct Watched {
    file: PathBuf,
    name: std::ffi::OsString,
    /// The file as last read (or as the editor wrote it): a save that leaves it so is no change.
    written: Stamp,
    asset: Arc<MeshAsset>,
}

impl Watched {
    /// Whether a watcher event is about the linked file.
    fn concerns(&self, event: &notify::Event) -> bool {
        !matches!(
            event.kind,
            EventKind::Access(notify::event::AccessKind::Open(_))
        ) && event
            .paths
            .iter()
            .any(|p| p.file_name() == Some(self.name.as_os_str()))
    }

    /// Reads the file if it is settled: `None` when it changed while being read or is gone (to try
    /// again), else the sculpt or why it does not fit. An OBJ whose last line has no end yet is
    /// still being written (every OBJ writer ends its lines), unless `last_try`.
    fn read_settled(&self, last_try: bool) -> Option<Result<Vec<Vec3>, String>> {
        let before = stamp(&self.file)?;
        if !last_try && is_obj(&self.file) && !ends_a_line(&self.file) {
            return Some(Err(format!(
                "{}: the last line has no end (the file is still being written)",
                self.file.display()
            )));
        }
        let read = crate::rig::sculpt::read_sculpt(&self.asset, &self.file);
        (stamp(&self.file) == Some(before)).then_some(read)
    }

    /// The thread's loop: waits for events about the file, reads it once it has settled, and sends
    /// what it found; ends when the watcher is dropped.
    fn run(
        mut self,
        events: &Receiver<notify::Result<notify::Event>>,
        updates: &Sender<LinkUpdate>,
        wake: &dyn Fn(),
    ) {
        // When to read next, since when the file has failed to read, and the last sculpt sent.
        let mut due: Option<Instant> = None;
        let mut failing_since: Option<Instant> = None;
        let mut sent: Option<Vec<Vec3>> = None;
        loop {
            let wait = due.map_or(Duration::from_secs(3600), |d| {
                d.saturating_duration_since(Instant::now())
            });
            match events.recv_timeout(wait) {
                Ok(Ok(event)) => {
                    if self.concerns(&event) {
                        due = Some(Instant::now() + SETTLE);
                    }
                }
                Ok(Err(e)) => {
                    let _ = updates.send(LinkUpdate::Failed(format!(
                        "{}: watching failed: {e}",
                        self.file.display()
                    )));
                    wake();
                }
                Err(RecvTimeoutError::Disconnected) => return,
                Err(RecvTimeoutError::Timeout) => {
                    due = None;
                    let now_stamp = stamp(&self.file);
                    if now_stamp.is_some() && now_stamp == self.written {
                        failing_since = None;
                        continue;
                    }
                    let last_try = failing_since.is_some_and(|t| t.elapsed() >= GIVE_UP_AFTER);
                    let update = match self.read_settled(last_try) {
                        Some(Ok(sculpt)) => {
                            self.written = now_stamp;
                            failing_since = None;
                            if sent.as_ref() == Some(&sculpt) {
                                // Saved again as it was (or its end written after a complete start).
                                continue;
                            }
                            sent = Some(sculpt.clone());
                            LinkUpdate::Sculpt(sculpt)
                        }
                        failed => {
                            failing_since.get_or_insert_with(Instant::now);
                            if !last_try {
                                due = Some(Instant::now() + RETRY);
                                continue;
                            }
                            failing_since = None;
                            self.written = now_stamp;
                            LinkUpdate::Failed(match failed {
                                Some(Err(why)) => why,
                                _ => format!(
                                    "{}: the file is gone or keeps changing",
                                    self.file.display()
                                ),
                            })
                        }
                    };
                    if updates.send(update).is_err() {
                        return;
                    }
                    wake();
                }
            }
        }
    }
}
