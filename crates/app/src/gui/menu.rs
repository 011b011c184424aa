//! Menu bar (its entries are [`Command`]s, with their shortcuts), status bar and the small
//! windows (shortcuts, About, recovery offer, the command palette).

use super::command::Command;
use super::{EditorApp, ExportView, FileDialogKind, files};
use crate::document::Document;
use eframe::egui;

impl EditorApp {
    /// File › New: a new scene (asking first about unsaved changes).
    pub fn new_document(&mut self) {
        self.replace_document(super::Replacement::New);
    }

    /// A new scene: the default surface, no curves.
    pub(super) fn new_document_now(&mut self) {
        let mut doc = Document::default_scene();
        doc.curves.clear();
        doc.title = "untitled".into();
        // The default scene's caption and description are about its curve, which a new scene
        // does not have.
        doc.caption = String::new();
        doc.about = None;
        doc.render = None;
        self.set_document(doc, None);
        self.new_curve_pending = true;
        self.info("new scene: click in the domain to place the first curve's points");
    }

    pub(super) fn menu_bar(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                for c in [Command::New, Command::Open, Command::Save, Command::SaveAs] {
                    self.command_item(ui, c);
                }
                ui.separator();
                for c in [Command::ExportPng, Command::ExportSvg, Command::ExportCad] {
                    self.command_item(ui, c);
                }
                ui.menu_button("Export animation", |ui| {
                    use crate::picture::animation::Animation;
                    if ui
                        .button("Lasser's construction…")
                        .on_hover_text(
                            "Figs. 2b–2f: every stage, then every B_R (GIF, PNG or SVG frames)",
                        )
                        .clicked()
                    {
                        self.open_file_dialog(FileDialogKind::ExportAnimation(Animation::Teaching));
                    }
                    if ui
                        .button("De Casteljau at t = 0…1…")
                        .on_hover_text("the de Casteljau levels of the composed curve as t moves")
                        .clicked()
                    {
                        self.open_file_dialog(FileDialogKind::ExportAnimation(
                            Animation::DeCasteljau,
                        ));
                    }
                    if ui
                        .add_enabled(
                            self.learn.progress.is_some(),
                            egui::Button::new("The lesson's steps…"),
                        )
                        .on_hover_text("one frame per step of the lesson in progress")
                        .clicked()
                    {
                        self.open_file_dialog(FileDialogKind::ExportAnimation(Animation::Lesson));
                    }
                });
                ui.menu_button("CAD degree limit", |ui| {
                    let d = &mut self.cad_max_degree;
                    ui.radio_value(d, None, "exact (any degree)").on_hover_text(
                        "write the composed Bézier surfaces as they are: exact, of the composed \
                         degree (some CAD systems refuse degrees above 25)",
                    );
                    for k in [25, 15, 9, 5] {
                        ui.radio_value(
                            d,
                            Some(k),
                            format!("degree ≤ {k}, within 1e-9 of the model size"),
                        )
                        .on_hover_text(
                            "a least-squares B-spline fit; the error reached is reported",
                        );
                    }
                });
                ui.menu_button("Export view", |ui| {
                    let v = &mut self.export_view;
                    ui.radio_value(v, ExportView::View3d, "3-D");
                    ui.radio_value(v, ExportView::Domain, "Domain (parameter square)")
                        .on_hover_text(
                            "composition: the parameter square with the domain curves; \
                             triangles: the plane view of the triangulation",
                        );
                    ui.radio_value(v, ExportView::Both, "Both side by side")
                        .on_hover_text("the 3-D view and the domain view in one picture");
                });
                ui.separator();
                ui.menu_button("Examples", |ui| {
                    let examples = self.example_list();
                    if examples.is_empty() {
                        ui.label("no scenes found under assets/");
                    }
                    let mut group = "";
                    for (name, path) in examples {
                        let g = files::example_group(&path);
                        if g != group {
                            if !group.is_empty() {
                                ui.separator();
                            }
                            ui.label(egui::RichText::new(g).strong());
                            group = g;
                        }
                        if ui.button(name).clicked() {
                            self.open_example(path);
                        }
                    }
                });
            });
            ui.menu_button("Edit", |ui| self.command_items(ui, "Edit"));
            ui.menu_button("View", |ui| {
                for group in [
                    &[
                        Command::ToggleNets,
                        Command::ToggleComposedNets,
                        Command::ToggleLabels,
                        Command::ToggleGrid,
                    ][..],
                    &[Command::Composition, Command::Ffd, Command::Triangles],
                    &[Command::DarkTheme, Command::LightTheme],
                    &[Command::ResetView],
                ] {
                    for &c in group {
                        self.command_item(ui, c);
                    }
                    if group != [Command::ResetView] {
                        ui.separator();
                    }
                }
            });
            ui.menu_button("Workspace", |ui| self.command_items(ui, "Workspace"));
            ui.menu_button("Help", |ui| self.command_items(ui, "Help"));
            // The Learn panel as a tab at the end of the menu bar, always one click away.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.toggle_value(&mut self.learn.open, "Lessons")
                    .on_hover_text("Show or hide the Learn panel (Help › Learn)");
            });
        });
    }

    /// The status bar's facts about the triangles workspace's active triangulation: its size,
    /// the space S_n^r and its dimension (or "computing…"), the Clough–Tocher error.
    pub(super) fn triangles_status(&mut self) -> Vec<String> {
        let Some(t) = self.tri().cloned() else {
            return vec!["no triangulation yet (New triangulation in the panel)".into()];
        };
        let mut out = vec![format!(
            "{}: {} vertices, {} triangles",
            super::triangles::display_name(self.triangles.active, &t),
            t.points.len(),
            t.effective_triangles().map_or(0, |v| v.len())
        )];
        if let Some(n) = t.degree {
            let r = t.smoothness;
            let dim = match self.active_triangulation().report() {
                Some(v) if v.current => match v.entry.as_ref().map(|e| &e.report) {
                    Some(Ok(rep)) => format!("dimension {}", rep.dimension()),
                    Some(Err(e)) => format!("dimension: {e}"),
                    None => "dimension: computing…".to_string(),
                },
                _ => "dimension: computing…".to_string(),
            };
            out.push(format!(
                "degree {n}, C{} · {dim}",
                blossom_render::text::script(&r.to_string(), false)
            ));
        }
        if let Some(e) = self.triangles.drawn.ct_error {
            out.push(format!("Clough–Tocher max |CT − f| = {e:.2e}"));
        }
        out
    }

    /// The status bar's facts about the first surface: its degree and size (a B-spline
    /// surface: its summary), each followed by a separator.
    pub(super) fn surface_status(&self, ui: &mut egui::Ui) {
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
    }

    /// The status bar's facts about the deformed patches: their exact degree, the time to
    /// compose them and the approximate FFD's error, each followed by a separator.
    pub(super) fn ffd_status(&self, ui: &mut egui::Ui) {
        for d in &self.derived.deformed {
            if let Some(&(a, b)) = d.degrees.first() {
                ui.label(format!(
                    "FFD: {} patch(es) → exact degree ({a}, {b}), compose {}, \
                     approximate-FFD error {:.2e}",
                    d.exact.len(),
                    super::ms_text(d.compose_ms, 2),
                    d.approx_error
                ));
                ui.separator();
            }
        }
    }

    /// The status bar's facts about the domain curves: how many, and the active curve's
    /// degree, composed degree, compose time and deviation (or its error).
    pub(super) fn curve_status(&self, ui: &mut egui::Ui) {
        let doc = &self.doc;
        ui.label(format!("{} curve(s)", doc.curves.len()));
        if let Some(i) = self.active_curve
            && let (Some(c), Some(r)) = (doc.curve_net(i), self.derived.curves.get(i))
        {
            ui.separator();
            match r {
                Ok(k) => ui.label(format!(
                    "{}: degree {}, composed degree {}, {} points, compose {}, \
                     max deviation {:.1e}",
                    doc.curves[i].name,
                    c.degree(),
                    k.degree,
                    k.points.len(),
                    super::ms_text(k.compose_ms, 2),
                    k.deviation
                )),
                Err(e) => ui.colored_label(ui.visuals().error_fg_color, e),
            };
        }
    }

    pub(super) fn status_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            super::workspace::of(self.doc.view.workspace).status(self, ui);
            // Information expires; an error stays until replaced or dismissed. A message is
            // shown whole: cut to the bar's width with the full text on hover, and in full in
            // the message window (click), where it can be selected and copied.
            let now = ui.input(|i| i.time);
            if self.message.as_ref().is_some_and(|m| !m.error) {
                match self.message_at {
                    None => self.message_at = Some(now),
                    Some(t) if now - t > super::INFO_SECONDS => self.message = None,
                    Some(t) => ui.ctx().request_repaint_after_secs(
                        (super::INFO_SECONDS - (now - t)) as f32 + 0.05,
                    ),
                }
            }
            if let Some(m) = &self.message {
                ui.separator();
                let text = if m.error {
                    egui::RichText::new(&m.text).color(ui.visuals().error_fg_color)
                } else {
                    egui::RichText::new(&m.text)
                };
                let shown = ui
                    .add(
                        egui::Label::new(text)
                            .truncate()
                            .sense(egui::Sense::click()),
                    )
                    .on_hover_text(format!("{}\n\n(click to show it in a window)", m.text));
                if shown.clicked() {
                    self.show_message = true;
                }
            }
        });
    }

    pub(super) fn windows(&mut self, ctx: &egui::Context) {
        self.file_dialog_window(ctx);
        if let Some(m) = self.message.clone() {
            let mut open = self.show_message;
            egui::Window::new(if m.error { "Error" } else { "Message" })
                .open(&mut open)
                .collapsible(false)
                .default_width(480.0)
                .show(ctx, |ui| {
                    let mut text = m.text.as_str();
                    ui.add(
                        egui::TextEdit::multiline(&mut text)
                            .desired_width(f32::INFINITY)
                            .desired_rows(3),
                    );
                    if ui.button("Dismiss").clicked() {
                        self.message = None;
                    }
                });
            self.show_message = open && self.message.is_some();
        } else {
            self.show_message = false;
        }
        egui::Window::new("Keyboard shortcuts")
            .open(&mut self.show_shortcuts)
            .collapsible(false)
            .show(ctx, |ui| {
                let ws = super::workspace::of(self.doc.view.workspace);
                let (name, own) = (ws.name(), ws.gestures());
                ui.heading(format!("{name} workspace"));
                egui::Grid::new("shortcuts_ws")
                    .striped(true)
                    .show(ui, |ui| {
                        for (k, what) in own {
                            ui.strong(*k);
                            ui.label(*what);
                            ui.end_row();
                        }
                    });
                ui.separator();
                ui.heading("Everywhere");
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for (k, what) in super::command::shortcut_rows(ctx) {
                        ui.strong(k);
                        ui.label(what);
                        ui.end_row();
                    }
                });
            });
        self.scene_about_window(ctx);
        self.palette_window(ctx);
        egui::Window::new("About Blossom")
            .open(&mut self.show_about)
            .collapsible(false)
            .show(ctx, |ui| {
                ui.heading(format!("Blossom {}", env!("CARGO_PKG_VERSION")));
                ui.label(
                    "Exact composition of tensor-product Bézier representations (Lasser 1991) \
                     and Bézier triangles with Cʳ joins (Farin 1980), built on blossoming.",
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
