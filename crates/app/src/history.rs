//! Undo/redo over whole-document snapshots.
//!
//! Documents are small (control nets of a few hundred numbers), so each undo entry is simply
//! the document as it was before an edit. An edit that spans many frames — a drag — is one
//! entry: the editor calls [`History::begin`] when the drag starts and [`History::commit`] when
//! it ends; a single-step edit calls [`History::record`] with the state before it.

use crate::document::Document;

/// The most undo steps kept; older ones are dropped.
pub const HISTORY_LIMIT: usize = 500;

/// Undo and redo stacks of document snapshots.
#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Document>,
    redo: Vec<Document>,
    pending: Option<Document>,
}

impl History {
    /// An empty history.
    pub fn new() -> Self {
        History::default()
    }

    /// Records `before`, the document as it was before a completed edit. Clears redo. An
    /// edit that changed nothing (`before == *after`) is not recorded.
    pub fn record(&mut self, before: Document, after: &Document) {
        if before == *after {
            return;
        }
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Starts a multi-frame edit (a drag): remembers the state before it. A second `begin`
    /// before `commit` keeps the first snapshot.
    pub fn begin(&mut self, doc: &Document) {
        if self.pending.is_none() {
            self.pending = Some(doc.clone());
        }
    }

    /// Whether a multi-frame edit is in progress.
    pub fn in_progress(&self) -> bool {
        self.pending.is_some()
    }

    /// Ends a multi-frame edit: one undo entry (if anything changed).
    pub fn commit(&mut self, doc: &Document) {
        if let Some(before) = self.pending.take() {
            self.record(before, doc);
        }
    }

    /// Undoes the last edit into `doc`; false if there is nothing to undo.
    pub fn undo(&mut self, doc: &mut Document) -> bool {
        self.commit(doc);
        match self.undo.pop() {
            Some(before) => {
                self.redo.push(std::mem::replace(doc, before));
                true
            }
            None => false,
        }
    }

    /// Redoes the last undone edit into `doc`; false if there is nothing to redo.
    pub fn redo(&mut self, doc: &mut Document) -> bool {
        self.commit(doc);
        match self.redo.pop() {
            Some(after) => {
                self.undo.push(std::mem::replace(doc, after));
                true
            }
            None => false,
        }
    }

    /// The most recent undo entry (the state before the last recorded edit).
    pub fn last(&self) -> Option<&Document> {
        self.undo.last()
    }

    /// Whether [`History::undo`] would do something.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty() || self.pending.is_some()
    }

    /// Whether [`History::redo`] would do something.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything (after New/Open).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
        self.pending = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(title: &str) -> Document {
        Document {
            title: title.into(),
            ..Document::default()
        }
    }

    #[test]
    fn undo_redo_and_drag_grouping() {
        let mut h = History::new();
        let mut d = doc("a");
        assert!(!h.can_undo() && !h.undo(&mut d));
        // A single edit a -> b.
        let before = d.clone();
        d.title = "b".into();
        h.record(before, &d);
        // A drag over several frames b -> c1 -> c2 -> c: one entry.
        h.begin(&d);
        for t in ["c1", "c2", "c"] {
            d.title = t.into();
            h.begin(&d); // repeated begins keep the first snapshot
        }
        h.commit(&d);
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "b");
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "a");
        assert!(!h.undo(&mut d));
        assert!(h.redo(&mut d));
        assert!(h.redo(&mut d));
        assert_eq!(d.title, "c");
        assert!(!h.redo(&mut d));
        // A new edit clears redo.
        h.undo(&mut d);
        let before = d.clone();
        d.title = "x".into();
        h.record(before, &d);
        assert!(!h.can_redo());
        // A no-op edit records nothing.
        h.record(d.clone(), &d);
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "b");
    }

    #[test]
    fn undo_during_a_drag_ends_it_first() {
        let mut h = History::new();
        let mut d = doc("a");
        h.begin(&d);
        d.title = "moved".into();
        assert!(h.can_undo());
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "a");
        assert!(h.redo(&mut d));
        assert_eq!(d.title, "moved");
    }
}
