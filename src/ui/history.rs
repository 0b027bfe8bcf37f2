//! Undo and redo of every edit to the project, as whole-project snapshots (projects are small; a
//! snapshot can never get out of step with the edit it undoes).

use crate::rig::Project;

/// Most undo steps kept.
const LIMIT: usize = 200;

/// The undo and redo stacks, each entry the project before (or after) one edit, with a label.
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<(String, Project)>,
    redo: Vec<(String, Project)>,
}

impl History {
    /// Records `before`, the project as it was before an edit described by `label`.
    pub fn record(&mut self, label: impl Into<String>, before: Project) {
        self.undo.push((label.into(), before));
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Undoes the last edit: returns the project to restore, given the current one.
    pub fn undo(&mut self, current: &Project) -> Option<Project> {
        let (label, before) = self.undo.pop()?;
        self.redo.push((label, current.clone()));
        Some(before)
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self, current: &Project) -> Option<Project> {
        let (label, after) = self.redo.pop()?;
        self.undo.push((label, current.clone()));
        Some(after)
    }

    /// The label of the edit that undo would revert.
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|e| e.0.as_str())
    }

    /// The label of the edit that redo would repeat.
    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|e| e.0.as_str())
    }

    /// Forgets everything (a new document).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn undo_then_redo_walks_back_and_forth() {
        let a = Project {
            mesh: "a.glb".into(),
            sculpted: Default::default(),
            regions: Vec::new(),
        };
        let b = Project {
            mesh: "b.glb".into(),
            sculpted: Default::default(),
            regions: Vec::new(),
        };
        let c = Project {
            mesh: "c.glb".into(),
            sculpted: Default::default(),
            regions: Vec::new(),
        };
        let mut h = History::default();
        h.record("to b", a.clone());
        h.record("to c", b.clone());
        assert_eq!(h.undo_label(), Some("to c"));
        assert_eq!(h.undo(&c), Some(b.clone()));
        assert_eq!(h.undo(&b), Some(a.clone()));
        assert_eq!(h.undo(&a), None);
        assert_eq!(h.redo(&a), Some(b.clone()));
        // A new edit drops the redo stack.
        h.record("elsewhere", b);
        assert_eq!(h.redo(&a), None);
    }
}
