//! Undo and redo of every edit to the document, as whole snapshots (projects are small and meshes are
//! shared, so a snapshot is cheap, and it can never get out of step with the edit it undoes).

/// Most undo steps kept.
const LIMIT: usize = 200;

/// One step: its label, the state on the other side of it and that state's content id (which tells
/// the document whether it is back at its saved state).
type Step<S> = (String, S, u64);

/// The undo and redo stacks, each entry the state `S` before (or after) one edit, with a label.
#[derive(Clone, Debug)]
pub struct History<S> {
    undo: Vec<Step<S>>,
    redo: Vec<Step<S>>,
}

impl<S> Default for History<S> {
    fn default() -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
        }
    }
}

impl<S: Clone> History<S> {
    /// Records `before` (content id `content`), the state as it was before an edit described by
    /// `label`.
    pub fn record(&mut self, label: impl Into<String>, before: S, content: u64) {
        self.undo.push((label.into(), before, content));
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Undoes the last edit: returns the state to restore and its content id, given the current
    /// ones.
    pub fn undo(&mut self, current: &S, content: u64) -> Option<(S, u64)> {
        let (label, before, id) = self.undo.pop()?;
        self.redo.push((label, current.clone(), content));
        Some((before, id))
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self, current: &S, content: u64) -> Option<(S, u64)> {
        let (label, after, id) = self.redo.pop()?;
        self.undo.push((label, current.clone(), content));
        Some((after, id))
    }

    /// The label of the edit that undo would revert.
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|e| e.0.as_str())
    }

    /// The label of the edit that redo would repeat.
    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|e| e.0.as_str())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::rig::Project;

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
        let mut h = History::<Project>::default();
        h.record("to b", a.clone(), 0);
        h.record("to c", b.clone(), 1);
        assert_eq!(h.undo_label(), Some("to c"));
        assert_eq!(h.undo(&c, 2), Some((b.clone(), 1)));
        assert_eq!(h.undo(&b, 1), Some((a.clone(), 0)));
        assert_eq!(h.undo(&a, 0), None);
        assert_eq!(h.redo(&a, 0), Some((b.clone(), 1)));
        // A new edit drops the redo stack.
        h.record("elsewhere", b, 1);
        assert_eq!(h.redo(&a, 3), None);
    }
}
