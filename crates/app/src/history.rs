//! Undo/redo over whole-document snapshots.
//!
//! Documents are small (control nets of a few hundred numbers), so each undo entry is simply
//! the document as it was before an edit. The editor's one edit path (`gui::edit`) is the only
//! caller that adds entries: a single-step edit calls [`History::record`] once the edited
//! document has validated; an edit that spans many frames — a drag, typing in a field — is
//! one entry: [`History::begin`] when it starts, and [`History::take_pending`] when it ends,
//! whose snapshot is recorded once the document validates.
//!
//! The view settings (`Document::view`: workspace, toggles, camera) are not content: undoing
//! a step that changed the content restores the content and keeps the view as it is now. A
//! step that changed the view alone (a lesson's *Show me* of a teaching stage) restores that
//! view, the camera excepted.

use crate::document::Document;

/// The most undo steps kept; older ones are dropped.
pub const HISTORY_LIMIT: usize = 500;

/// One undo or redo entry: the document to go back to.
#[derive(Debug, Clone)]
struct Step {
    /// The document on the other side of the step.
    doc: Document,
    /// The step changed only the view settings (so undoing it restores them).
    view_only: bool,
}

impl Step {
    /// Puts the step's document into `doc` and returns the step back to where `doc` was.
    fn apply(self, doc: &mut Document) -> Step {
        let mut next = self.doc;
        if self.view_only {
            next.view.camera = doc.view.camera.clone();
        } else {
            next.view = doc.view.clone();
        }
        Step {
            doc: std::mem::replace(doc, next),
            view_only: self.view_only,
        }
    }
}

/// Undo and redo stacks of document snapshots.
#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Step>,
    redo: Vec<Step>,
    /// The snapshot at the start of a multi-frame edit, with what the edit is.
    pending: Option<(Document, String)>,
}

impl History {
    /// An empty history.
    pub fn new() -> Self {
        History::default()
    }

    /// Records `before`, the document as it was before a completed edit that gave `after`.
    /// Clears redo. An edit that changed nothing but the camera is not recorded; one that
    /// changed only the view settings is recorded as a view step. Returns whether a step was
    /// recorded.
    pub fn record(&mut self, before: Document, after: &Document) -> bool {
        if !after.differs_beyond_camera(&before) {
            return false;
        }
        let view_only = !after.differs_beyond_view(&before);
        self.undo.push(Step {
            doc: before,
            view_only,
        });
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        true
    }

    /// Starts a multi-frame edit (a drag) called `what`: remembers the state before it. A
    /// second `begin` before the edit ends keeps the first snapshot.
    pub fn begin(&mut self, doc: &Document, what: &str) {
        if self.pending.is_none() {
            self.pending = Some((doc.clone(), what.to_string()));
        }
    }

    /// Whether a multi-frame edit is in progress.
    pub fn in_progress(&self) -> bool {
        self.pending.is_some()
    }

    /// What the multi-frame edit in progress is.
    pub fn pending_what(&self) -> Option<&str> {
        self.pending.as_ref().map(|p| p.1.as_str())
    }

    /// Ends the multi-frame edit in progress: its snapshot and what it is, for the caller to
    /// record (or restore) once it has checked the document.
    pub fn take_pending(&mut self) -> Option<(Document, String)> {
        self.pending.take()
    }

    /// Undoes the last edit into `doc`; false if there is nothing to undo. A multi-frame edit
    /// still in progress is recorded first (the editor ends it through its edit path before).
    pub fn undo(&mut self, doc: &mut Document) -> bool {
        self.end_pending(doc);
        match self.undo.pop() {
            Some(step) => {
                self.redo.push(step.apply(doc));
                true
            }
            None => false,
        }
    }

    /// Redoes the last undone edit into `doc`; false if there is nothing to redo.
    pub fn redo(&mut self, doc: &mut Document) -> bool {
        self.end_pending(doc);
        match self.redo.pop() {
            Some(step) => {
                self.undo.push(step.apply(doc));
                true
            }
            None => false,
        }
    }

    fn end_pending(&mut self, doc: &Document) {
        if let Some((before, _)) = self.pending.take() {
            self.record(before, doc);
        }
    }

    /// The most recent undo entry (the state before the last recorded edit).
    pub fn last(&self) -> Option<&Document> {
        self.undo.last().map(|s| &s.doc)
    }

    /// How many steps [`History::undo`] can go back (a multi-frame edit in progress not
    /// counted).
    pub fn undo_steps(&self) -> usize {
        self.undo.len()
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
        h.begin(&d, "drag");
        for t in ["c1", "c2", "c"] {
            d.title = t.into();
            h.begin(&d, "drag"); // repeated begins keep the first snapshot
        }
        let (start, what) = h.take_pending().unwrap();
        assert_eq!((start.title.as_str(), what.as_str()), ("b", "drag"));
        assert!(h.record(start, &d));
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
        assert!(!h.record(d.clone(), &d));
        assert_eq!(h.undo_steps(), 2);
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "b");
    }

    #[test]
    fn undo_during_a_drag_ends_it_first() {
        let mut h = History::new();
        let mut d = doc("a");
        h.begin(&d, "drag");
        d.title = "moved".into();
        assert!(h.can_undo());
        assert!(h.undo(&mut d));
        assert_eq!(d.title, "a");
        assert!(h.redo(&mut d));
        assert_eq!(d.title, "moved");
    }

    /// Undoing a content step keeps the view as it is now; a step that changed only the view
    /// restores it (but not the camera); a camera move alone is no step.
    #[test]
    fn undo_keeps_the_view_except_for_a_view_step() {
        let mut h = History::new();
        let mut d = doc("a");
        let before = d.clone();
        d.view.camera.yaw += 1.0;
        assert!(!h.record(before, &d), "the camera alone is no step");
        // A content step, then the view changed by hand: undo keeps the new view.
        let before = d.clone();
        d.title = "b".into();
        assert!(h.record(before, &d));
        d.view.show_grid = !d.view.show_grid;
        let grid = d.view.show_grid;
        assert!(h.undo(&mut d));
        assert_eq!((d.title.as_str(), d.view.show_grid), ("a", grid));
        assert!(h.redo(&mut d));
        assert_eq!((d.title.as_str(), d.view.show_grid), ("b", grid));
        // A view step: undo restores the view, keeps the camera.
        let before = d.clone();
        d.view.show_labels = !d.view.show_labels;
        assert!(h.record(before.clone(), &d));
        d.view.camera.pitch += 0.5;
        let camera = d.view.camera.clone();
        assert!(h.undo(&mut d));
        assert_eq!(d.view.show_labels, before.view.show_labels);
        assert_eq!(d.view.camera, camera);
        assert!(h.redo(&mut d));
        assert_eq!(d.view.show_labels, !before.view.show_labels);
    }
}
