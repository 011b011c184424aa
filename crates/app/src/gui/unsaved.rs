//! Nothing replaces unsaved work without asking: File ▸ New, Open, an example and closing the
//! window go through [`EditorApp::replace_document`], which asks *Save / Discard / Cancel*
//! while the document has changes that are not saved (the title's "•").
//!
//! * **Save** saves to the document's file (or asks for one with Save As) and then goes on;
//!   if saving fails, nothing is replaced and the error is shown.
//! * **Discard** goes on and drops the changes.
//! * **Cancel** (or Escape) keeps everything as it was.

use super::{EditorApp, FileDialogKind};
use crate::document::Document;
use eframe::egui;
use std::path::PathBuf;

/// What waits for the user's answer about unsaved changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Replacement {
    /// File ▸ New.
    New,
    /// A document read from `path` (File ▸ Open); `keep_path: false` opens it as an untitled
    /// copy (the built-in examples, so that Save never writes into the examples folder).
    Open {
        /// The document read.
        doc: Box<Document>,
        /// Where it was read from.
        path: PathBuf,
        /// Whether Save writes back to `path`.
        keep_path: bool,
    },
    /// Closing the window.
    Quit,
}

impl Replacement {
    fn what(&self) -> String {
        match self {
            Replacement::New => "starting a new scene".into(),
            Replacement::Open { path, .. } => format!(
                "opening {}",
                path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into()
                )
            ),
            Replacement::Quit => "closing Blossom".into(),
        }
    }
}

impl EditorApp {
    /// Carries out `r` at once when there are no unsaved changes, else asks first (the answer
    /// is given in the *Unsaved changes* dialog, or by [`EditorApp::answer_unsaved`]).
    pub fn replace_document(&mut self, r: Replacement) {
        if self.dirty() {
            self.pending_replacement = Some(r);
        } else {
            self.carry_out(r);
        }
    }

    /// Whether closing the window was agreed to (no unsaved changes were left, or the user
    /// saved or discarded them).
    pub fn quit_confirmed(&self) -> bool {
        self.quit_confirmed
    }

    /// The question waiting for an answer, if any.
    pub fn pending_replacement(&self) -> Option<&Replacement> {
        self.pending_replacement.as_ref()
    }

    /// Answers the *Unsaved changes* question: `Some(true)` save, `Some(false)` discard,
    /// `None` cancel.
    pub fn answer_unsaved(&mut self, save: Option<bool>) {
        let Some(r) = self.pending_replacement.take() else {
            return;
        };
        match save {
            None => self.info("kept the unsaved changes"),
            Some(false) => self.carry_out(r),
            Some(true) => match self.path.clone() {
                Some(path) => {
                    if self.save_to(path) {
                        self.carry_out(r);
                    }
                }
                None => {
                    // Ask where to save; go on once saved there.
                    self.after_save = Some(r);
                    self.open_file_dialog(FileDialogKind::SaveAs);
                }
            },
        }
    }

    /// Continues what waited for a Save As (called when it succeeded).
    pub(super) fn saved_as(&mut self) {
        if let Some(r) = self.after_save.take() {
            self.carry_out(r);
        }
    }

    fn carry_out(&mut self, r: Replacement) {
        match r {
            Replacement::New => self.new_document_now(),
            Replacement::Open {
                doc,
                path,
                keep_path,
            } => {
                if keep_path {
                    self.info(format!("opened {}", path.display()));
                    self.set_document(*doc, Some(path));
                } else {
                    self.info(format!(
                        "opened {} as an untitled scene",
                        path.file_name()
                            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
                    ));
                    self.set_document(*doc, None);
                    self.untitled_name = path
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .filter(|s| !s.is_empty());
                }
                // A saved camera that does not show the whole scene (or sits inside it) is
                // replaced by one that frames it from the same direction.
                self.frame_view_if_needed();
            }
            Replacement::Quit => {
                self.quit_confirmed = true;
                self.close_requested = true;
            }
        }
    }

    /// What a CAD import waiting for agreement left out (one line each), if one waits.
    pub fn pending_import_notes(&self) -> Option<&[String]> {
        self.pending_import.as_ref().map(|(_, _, n)| n.as_slice())
    }

    /// Answers the question of a partial CAD import: `true` opens the rest (asking then
    /// about unsaved changes), `false` keeps the document.
    pub fn answer_import(&mut self, open: bool) {
        let Some((doc, path, notes)) = self.pending_import.take() else {
            return;
        };
        if open {
            self.replace_document(Replacement::Open {
                doc,
                path,
                keep_path: false,
            });
            if self.pending_replacement.is_none() {
                self.info(format!("imported without: {}", notes.join("; ")));
            }
        } else {
            self.info("the import was cancelled; nothing changed");
        }
    }

    /// The dialog of a partial CAD import (modal): what cannot be imported, and whether to
    /// open the rest.
    fn import_dialog(&mut self, ctx: &egui::Context) {
        let Some((doc, path, notes)) = &self.pending_import else {
            return;
        };
        let mut answer = None;
        let title = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        let count = doc.surfaces.len();
        let modal = egui::Modal::new(egui::Id::unique("blossom_partial_import")).show(ctx, |ui| {
            ui.set_max_width(460.0);
            ui.heading("Part of the file cannot be imported");
            ui.label(format!(
                "{title}: {} item(s) are not imported:",
                notes.len()
            ));
            egui::ScrollArea::vertical()
                .max_height(160.0)
                .show(ui, |ui| {
                    for n in notes {
                        ui.label(format!("• {n}"));
                    }
                });
            ui.label(format!(
                "The rest, {count} surface(s), can be opened as a new scene."
            ));
            ui.horizontal(|ui| {
                if ui.button("Open the rest").clicked() {
                    answer = Some(true);
                }
                if ui.button("Cancel").clicked() {
                    answer = Some(false);
                }
            });
        });
        if answer.is_none() && modal.should_close() {
            answer = Some(false);
        }
        if let Some(a) = answer {
            self.answer_import(a);
        }
    }

    /// The *Unsaved changes* dialog (modal) while a question waits.
    pub(super) fn unsaved_dialog(&mut self, ctx: &egui::Context) {
        self.import_dialog(ctx);
        let Some(r) = &self.pending_replacement else {
            return;
        };
        let name = self.path.as_ref().and_then(|p| p.file_name()).map_or_else(
            || "The untitled scene".to_string(),
            |n| n.to_string_lossy().into(),
        );
        let what = r.what();
        let mut answer: Option<Option<bool>> = None;
        let modal = egui::Modal::new(egui::Id::unique("blossom_unsaved_changes")).show(ctx, |ui| {
            ui.set_max_width(380.0);
            ui.heading("Unsaved changes");
            ui.label(format!(
                "{name} has changes that are not saved. Save them before {what}?"
            ));
            ui.add_space(8.0);
            ui.horizontal(|ui| {
                if ui.button("Save").clicked() {
                    answer = Some(Some(true));
                }
                if ui
                    .button("Discard")
                    .on_hover_text("drop the changes and go on")
                    .clicked()
                {
                    answer = Some(Some(false));
                }
                if ui.button("Cancel").on_hover_text("Esc").clicked() {
                    answer = Some(None);
                }
            });
        });
        // Escape (or a click beside the dialog) cancels.
        if answer.is_none() && modal.should_close() {
            answer = Some(None);
        }
        if let Some(a) = answer {
            self.answer_unsaved(a);
        }
    }
}
