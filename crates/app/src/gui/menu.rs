//! Menu bar, keyboard shortcuts, status bar and the small windows (shortcuts, About,
//! recovery offer).

use super::{EditorApp, ExportView, FileDialogKind, Selection, files};
use crate::document::{Document, Theme, Workspace};
use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

const NEW: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::N);
const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const SAVE_AS: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::S);
const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const REDO_Y: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
const DELETE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Delete);
const ESCAPE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Escape);

/// The shortcut list shown in Help ▸ Shortcuts.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Ctrl+N", "new scene"),
    ("Ctrl+O", "open a scene"),
    ("Ctrl+S / Ctrl+Shift+S", "save / save as"),
    ("Ctrl+Z", "undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    ("Delete", "delete the selected control point"),
    (
        "Esc",
        "clear the selection / stop adding points / close a dialog",
    ),
    ("click (domain)", "add a control point to the active curve"),
    (
        "Shift+click (domain)",
        "insert a control point into the nearest polygon leg",
    ),
    ("drag (domain, 3-D view)", "move a control point"),
    ("Shift+drag (3-D view)", "move a control point in depth"),
    ("drag / right-drag / wheel (3-D view)", "orbit / pan / zoom"),
];

impl EditorApp {
    /// A new scene: the default surface, no curves.
    pub fn new_document(&mut self) {
        let mut doc = Document::default_scene();
        doc.curves.clear();
        doc.title = "untitled".into();
        self.set_document(doc, None);
        self.new_curve_pending = true;
        self.info("new scene: click in the domain to place the first curve's points");
    }

    pub(super) fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let fire = |s: &KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(s));
        if fire(&NEW) {
            self.new_document();
        }
        if fire(&OPEN) {
            self.open_file_dialog(FileDialogKind::Open);
        }
        if fire(&SAVE_AS) {
            self.open_file_dialog(FileDialogKind::SaveAs);
        }
        if fire(&SAVE) {
            self.save();
        }
        if fire(&REDO) || fire(&REDO_Y) {
            self.redo();
        }
        if fire(&UNDO) {
            self.undo();
        }
        if typing {
            return;
        }
        let backspace = KeyboardShortcut::new(Modifiers::NONE, Key::Backspace);
        if fire(&DELETE) || fire(&backspace) {
            self.delete_selected();
        }
        if fire(&ESCAPE) {
            if self.file_dialog.is_some() {
                self.file_dialog = None;
            } else {
                self.selection = None;
                self.new_curve_pending = false;
            }
        }
    }

    pub(super) fn menu_bar(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        let sc = |s: &KeyboardShortcut| ctx.format_shortcut(s);
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .add(egui::Button::new("New").shortcut_text(sc(&NEW)))
                    .clicked()
                {
                    self.new_document();
                }
                if ui
                    .add(egui::Button::new("Open…").shortcut_text(sc(&OPEN)))
                    .clicked()
                {
                    self.open_file_dialog(FileDialogKind::Open);
                }
                if ui
                    .add(egui::Button::new("Save").shortcut_text(sc(&SAVE)))
                    .clicked()
                {
                    self.save();
                }
                if ui
                    .add(egui::Button::new("Save As…").shortcut_text(sc(&SAVE_AS)))
                    .clicked()
                {
                    self.open_file_dialog(FileDialogKind::SaveAs);
                }
                ui.separator();
                if ui.button("Export PNG…").clicked() {
                    self.open_file_dialog(FileDialogKind::ExportPng);
                }
                if ui.button("Export SVG…").clicked() {
                    self.open_file_dialog(FileDialogKind::ExportSvg);
                }
                ui.menu_button("Export view", |ui| {
                    let v = &mut self.export_view;
                    ui.radio_value(v, ExportView::View3d, "3-D");
                    ui.radio_value(v, ExportView::Domain, "Domain (parameter square)")
                        .on_hover_text("the parameter square with the domain curves (composition)");
                    ui.radio_value(v, ExportView::Both, "Both side by side");
                });
                ui.separator();
                ui.menu_button("Examples", |ui| {
                    let examples = self.examples.get_or_insert_with(files::examples).clone();
                    if examples.is_empty() {
                        ui.label("no scenes found under assets/");
                    }
                    for (name, path) in examples {
                        if ui.button(name).clicked() {
                            self.open_path(path);
                        }
                    }
                });
            });
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        self.history.can_undo(),
                        egui::Button::new("Undo").shortcut_text(sc(&UNDO)),
                    )
                    .clicked()
                {
                    self.undo();
                }
                if ui
                    .add_enabled(
                        self.history.can_redo(),
                        egui::Button::new("Redo").shortcut_text(format!(
                            "{} / {}",
                            sc(&REDO),
                            sc(&REDO_Y)
                        )),
                    )
                    .clicked()
                {
                    self.redo();
                }
                if ui
                    .add_enabled(
                        matches!(self.selection, Some(Selection::CurvePoint { .. })),
                        egui::Button::new("Delete").shortcut_text(sc(&DELETE)),
                    )
                    .clicked()
                {
                    self.delete_selected();
                }
                if ui
                    .add(egui::Button::new("Clear selection").shortcut_text(sc(&ESCAPE)))
                    .clicked()
                {
                    self.selection = None;
                    self.new_curve_pending = false;
                }
            });
            ui.menu_button("View", |ui| {
                let before = self.doc.view.clone();
                let v = &mut self.doc.view;
                ui.checkbox(&mut v.show_nets, "Control nets");
                ui.checkbox(&mut v.show_composed_nets, "Composed control polygons");
                ui.checkbox(&mut v.show_labels, "Labels");
                ui.checkbox(&mut v.show_grid, "Grid");
                ui.separator();
                ui.radio_value(&mut v.workspace, Workspace::Composition, "Composition");
                ui.radio_value(&mut v.workspace, Workspace::Ffd, "Free-form deformation");
                ui.radio_value(&mut v.workspace, Workspace::Triangles, "Triangles");
                ui.separator();
                ui.radio_value(&mut v.theme, Theme::Dark, "Dark theme");
                ui.radio_value(&mut v.theme, Theme::Light, "Light theme");
                ui.separator();
                if ui.button("Reset 3-D view").clicked() {
                    v.camera = Default::default();
                }
                if before != self.doc.view {
                    // View settings are part of the document but not worth an undo step each.
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Shortcuts").clicked() {
                    self.show_shortcuts = true;
                }
                if ui.button("About Blossom").clicked() {
                    self.show_about = true;
                }
            });
        });
    }

    pub(super) fn status_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let doc = &self.doc;
            if let Some(s) = doc.surface_net(0) {
                ui.label(format!(
                    "surface: degree ({}, {}), {} points{}",
                    s.degree.0,
                    s.degree.1,
                    s.points.len(),
                    if s.weights.is_some() {
                        ", rational"
                    } else {
                        ""
                    }
                ));
                ui.separator();
            }
            if let Some(s) = doc.spline_surface(0) {
                ui.label(s.summary());
                ui.separator();
            }
            if doc.view.workspace == Workspace::Ffd {
                for d in &self.composer.deformed {
                    if let Some(&(a, b)) = d.degrees.first() {
                        ui.label(format!(
                            "FFD: {} patch(es) -> exact degree ({a}, {b}), compose {:.2} ms, \
                             approximate-FFD error {:.2e}",
                            d.exact.len(),
                            d.compose_ms,
                            d.approx_error
                        ));
                        ui.separator();
                    }
                }
            }
            ui.label(format!("{} curve(s)", doc.curves.len()));
            if let Some(i) = self.active_curve
                && let (Some(c), Some(r)) = (doc.curve_net(i), self.composer.curves.get(i))
            {
                ui.separator();
                match r {
                    Ok(k) => ui.label(format!(
                        "{}: degree {}, composed degree {}, {} points, compose {:.2} ms, \
                         max deviation {:.1e}",
                        doc.curves[i].name,
                        c.degree(),
                        k.degree,
                        k.points.len(),
                        k.compose_ms,
                        k.deviation
                    )),
                    Err(e) => ui.colored_label(ui.visuals().error_fg_color, e),
                };
            }
            if let Some(m) = &self.message {
                ui.separator();
                if m.error {
                    ui.colored_label(ui.visuals().error_fg_color, &m.text);
                } else {
                    ui.label(&m.text);
                }
            }
        });
    }

    pub(super) fn windows(&mut self, ctx: &egui::Context) {
        self.file_dialog_window(ctx);
        egui::Window::new("Keyboard shortcuts")
            .open(&mut self.show_shortcuts)
            .collapsible(false)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for (k, what) in SHORTCUTS {
                        ui.strong(*k);
                        ui.label(*what);
                        ui.end_row();
                    }
                });
            });
        egui::Window::new("About Blossom")
            .open(&mut self.show_about)
            .collapsible(false)
            .show(ctx, |ui| {
                ui.heading(format!("Blossom {}", env!("CARGO_PKG_VERSION")));
                ui.label(
                    "Exact composition of tensor-product Bézier representations (Lasser 1991) \
                     and Bézier triangles with C^r joins (Farin 1980), built on blossoming.",
                );
            });
        if let Some((path, doc)) = self.recovery.clone() {
            let mut choice = None;
            egui::Window::new("Recover unsaved work?")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label(format!(
                        "Blossom did not exit cleanly last time. An autosaved scene was found:\n{}",
                        path.display()
                    ));
                    ui.horizontal(|ui| {
                        if ui.button("Recover").on_hover_text("Enter").clicked() {
                            choice = Some(true);
                        }
                        if ui.button("Discard").clicked() {
                            choice = Some(false);
                        }
                    });
                });
            // Enter recovers (what the end-to-end recovery test presses, tests/e2e/).
            if choice.is_none()
                && !ctx.egui_wants_keyboard_input()
                && ctx.input(|i| i.key_pressed(egui::Key::Enter))
            {
                choice = Some(true);
            }
            match choice {
                Some(true) => {
                    self.set_document(doc, None);
                    // Unsaved: mark it dirty so it is autosaved again until saved.
                    self.saved = Document::default();
                    self.recovery = None;
                    self.info("recovered the autosaved scene (not yet saved)");
                }
                Some(false) => {
                    if let Some(a) = &self.autosave {
                        a.remove();
                    }
                    self.recovery = None;
                }
                None => {}
            }
        }
    }
}
