//! The editor's one edit path: every change of the document's content — a panel, a gesture in
//! a view, a lesson's *Show me*, a command, the palette, points loaded into a triangulation —
//! goes through [`EditorApp::try_edit`] (one step) or the gesture pair
//! [`EditorApp::begin_gesture`] / [`EditorApp::try_end_gesture`] (a drag, typing in a field:
//! one step however many frames it lasts). Both end in one function, `conclude`, which
//! validates the edited document ([`Document::validate`]), records exactly one undo step
//! when the content changed, and otherwise restores the document as it was before the edit
//! and names the problem as an [`EditError`].
//!
//! The view settings (`Document::view`: workspace, display toggles, camera, theme) are the
//! view, not content: the View commands, the workspace selector and the camera change them
//! directly and make no undo step, and Undo keeps them (see [`crate::history`]).
//!
//! Edits do not nest: the function given to [`EditorApp::try_edit`] changes the document
//! directly and never calls the edit path itself.

use super::EditorApp;
use crate::document::{Document, DocumentError};
use std::fmt::Display;

/// What an edit that cannot fail by itself returns (only the validation of the document it
/// leaves can refuse it).
pub const DONE: Result<(), std::convert::Infallible> = Ok(());

/// Why an edit of the document was not kept. The document is as it was before the edit.
#[derive(Debug, thiserror::Error)]
pub enum EditError {
    /// The edit left a document that does not validate.
    #[error("{what}: {source}")]
    Invalid {
        /// The edit ("degree 4", "cannot add the vertex").
        what: String,
        /// What is wrong with the edited document (its field path).
        #[source]
        source: DocumentError,
    },
    /// The edit itself refused to change the document (a vertex moved so that a triangle
    /// folds over, a lesson step without a solution).
    #[error("{what}: {reason}")]
    Refused {
        /// The edit.
        what: String,
        /// Why it refused.
        reason: String,
    },
}

impl EditError {
    /// The edit that was not kept.
    pub fn what(&self) -> &str {
        match self {
            EditError::Invalid { what, .. } | EditError::Refused { what, .. } => what,
        }
    }
}

impl EditorApp {
    /// The undo history (read only: edits go through [`EditorApp::try_edit`] and the gesture
    /// pair).
    pub fn history(&self) -> &crate::history::History {
        &self.history
    }

    /// Runs `edit`, called `what`, on the editor as one undoable step (what it returns on
    /// success is not used: the change is read from the document): when it succeeds and
    /// the document it leaves validates, the change is kept and recorded as one undo step
    /// (none when only the view changed); otherwise the document is restored and the error
    /// returned. `Ok(true)` when the content changed. A gesture in progress (a drag, a field
    /// being typed in) is ended first as its own step and goes on after the edit.
    pub fn try_edit<T, E: Display>(
        &mut self,
        what: &str,
        edit: impl FnOnce(&mut EditorApp) -> Result<T, E>,
    ) -> Result<bool, EditError> {
        let resume = self.history.pending_what().map(str::to_string);
        if resume.is_some() {
            self.try_end_gesture(|_| DONE)?;
        }
        let before = self.doc.clone();
        let result = edit(self).map(drop).map_err(|e| EditError::Refused {
            what: what.to_string(),
            reason: e.to_string(),
        });
        let kept = self.conclude(before, what, result);
        if let Some(w) = resume {
            self.history.begin(&self.doc, &w);
        }
        kept
    }

    /// [`EditorApp::try_edit`], with the error shown in the status bar. Returns whether the
    /// content changed.
    pub fn edit<T, E: Display>(
        &mut self,
        what: &str,
        edit: impl FnOnce(&mut EditorApp) -> Result<T, E>,
    ) -> bool {
        let kept = self.try_edit(what, edit);
        self.shown(kept)
    }

    /// Starts a gesture called `what` (a drag, typing in a field) that edits the document
    /// over many frames: one undo step when it ends ([`EditorApp::try_end_gesture`]).
    pub fn begin_gesture(&mut self, what: &str) {
        self.history.begin(&self.doc, what);
    }

    /// Starts a gesture whose changes began at `before` (a panel that notices a change of
    /// its fields after drawing them).
    pub fn begin_gesture_from(&mut self, before: &Document, what: &str) {
        self.history.begin(before, what);
    }

    /// Whether a gesture is in progress.
    pub fn gesture_in_progress(&self) -> bool {
        self.history.in_progress()
    }

    /// Ends the gesture in progress: `finish` completes it (a moved vertex refits the
    /// patches), then, as for [`EditorApp::try_edit`], the document is validated and the
    /// whole gesture is one undo step, or the document is restored to its state before the
    /// gesture and the error returned. `Ok(false)` without a gesture or a change.
    pub fn try_end_gesture<E: Display>(
        &mut self,
        finish: impl FnOnce(&mut EditorApp) -> Result<(), E>,
    ) -> Result<bool, EditError> {
        let Some((before, what)) = self.history.take_pending() else {
            return Ok(false);
        };
        let result = finish(self).map_err(|e| EditError::Refused {
            what: what.clone(),
            reason: e.to_string(),
        });
        self.conclude(before, &what, result)
    }

    /// [`EditorApp::try_end_gesture`] with nothing to finish, the error shown in the status
    /// bar. Returns whether the content changed.
    pub fn end_gesture(&mut self) -> bool {
        let kept = self.try_end_gesture(|_| DONE);
        self.shown(kept)
    }

    /// The end of every edit: validate, record one step, or restore `before`.
    fn conclude(
        &mut self,
        before: Document,
        what: &str,
        result: Result<(), EditError>,
    ) -> Result<bool, EditError> {
        let checked = result.and_then(|()| {
            self.doc.validate().map_err(|source| EditError::Invalid {
                what: what.to_string(),
                source,
            })
        });
        let kept = match checked {
            Ok(()) => {
                let changed = self.doc.differs_beyond_view(&before);
                self.history.record(before, &self.doc);
                Ok(changed)
            }
            Err(e) => {
                self.doc = before;
                Err(e)
            }
        };
        self.fix_selection();
        kept
    }

    /// Shows the error of an edit in the status bar; whether the content changed.
    fn shown(&mut self, kept: Result<bool, EditError>) -> bool {
        match kept {
            Ok(changed) => changed,
            Err(e) => {
                self.error(e.to_string());
                false
            }
        }
    }
}
