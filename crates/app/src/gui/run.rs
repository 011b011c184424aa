//! Running the editor's commands ([`super::command`] holds them as data): whether one is
//! enabled or checked now, running it (through the edit path where it changes the document),
//! the key handling, the menu entries and the command palette.

use super::command::{Command, PaletteState, match_rank, words_begin};
use super::{EditorApp, FileDialogKind};
use crate::document::{OrbitCamera, Theme, Workspace};
use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

impl EditorApp {
    /// Whether `c` can run now (Undo with nothing to undo cannot).
    pub fn command_enabled(&self, c: Command) -> bool {
        match c {
            Command::Undo => self.history.can_undo(),
            Command::Redo => self.history.can_redo(),
            Command::Delete => self.selection.is_some(),
            Command::AboutScene => self.scene_has_about(),
            _ if c.workspace().is_some_and(|w| w != self.doc.view.workspace) => false,
            Command::ElevateU | Command::ElevateV => self.doc.surface_net(0).is_some(),
            Command::ApproxFfd => !self.doc.volumes.is_empty(),
            Command::Delaunay => self.tri().is_some_and(|t| t.points.len() >= 3),
            Command::SplitTriangle => self.triangles.selected_triangle.is_some(),
            _ => true,
        }
    }

    /// Whether a toggle or choice `c` is on (`None` for an action).
    pub fn command_checked(&self, c: Command) -> Option<bool> {
        let v = &self.doc.view;
        Some(match c {
            Command::ToggleNets => v.show_nets,
            Command::ToggleComposedNets => v.show_composed_nets,
            Command::ToggleLabels => v.show_labels,
            Command::ToggleGrid => v.show_grid,
            Command::Composition => v.workspace == Workspace::Composition,
            Command::Ffd => v.workspace == Workspace::Ffd,
            Command::Triangles => v.workspace == Workspace::Triangles,
            Command::DarkTheme => v.theme == Theme::Dark,
            Command::LightTheme => v.theme == Theme::Light,
            Command::ApproxFfd => self.show_approx_ffd,
            _ => return None,
        })
    }

    /// Runs `c` (nothing when it is not enabled).
    pub fn run_command(&mut self, c: Command) {
        if !self.command_enabled(c) {
            return;
        }
        let v = &mut self.doc.view;
        match c {
            Command::ToggleNets => v.show_nets = !v.show_nets,
            Command::ToggleComposedNets => v.show_composed_nets = !v.show_composed_nets,
            Command::ToggleLabels => v.show_labels = !v.show_labels,
            Command::ToggleGrid => v.show_grid = !v.show_grid,
            Command::Composition => v.workspace = Workspace::Composition,
            Command::Ffd => v.workspace = Workspace::Ffd,
            Command::Triangles => v.workspace = Workspace::Triangles,
            Command::DarkTheme => v.theme = Theme::Dark,
            Command::LightTheme => v.theme = Theme::Light,
            Command::ApproxFfd => self.show_approx_ffd = !self.show_approx_ffd,
            _ => self.run_action(c),
        }
    }

    fn run_action(&mut self, c: Command) {
        match c {
            Command::New => self.new_document(),
            Command::Open => self.open_file_dialog(FileDialogKind::Open),
            Command::Save => self.save(),
            Command::SaveAs => self.open_file_dialog(FileDialogKind::SaveAs),
            Command::ExportPng => self.open_file_dialog(FileDialogKind::ExportPng),
            Command::ExportSvg => self.open_file_dialog(FileDialogKind::ExportSvg),
            Command::ExportCad => self.open_file_dialog(FileDialogKind::ExportCad),
            Command::Undo => {
                self.undo();
            }
            Command::Redo => {
                self.redo();
            }
            Command::Delete => self.delete_selected(),
            Command::ClearSelection => {
                if self.file_dialog.is_some() {
                    self.file_dialog = None;
                } else {
                    self.selection = None;
                    self.new_curve_pending = false;
                }
            }
            Command::ResetView => {
                let home = OrbitCamera::default();
                self.frame_view(home.yaw, home.pitch);
            }
            Command::ElevateU => self.elevate_surface(0),
            Command::ElevateV => self.elevate_surface(1),
            Command::NewCurve => {
                self.new_curve_pending = true;
                self.info("click in the domain to start the new curve");
            }
            Command::Delaunay => {
                self.edit("Delaunay", |app| app.active_triangulation().delaunay());
            }
            Command::SplitTriangle => {
                if let Some(t) = self.triangles.selected_triangle {
                    self.edit("split", |app| app.active_triangulation().split(t));
                }
            }
            Command::Learn => self.learn.open = true,
            Command::Palette => self.palette = Some(PaletteState::default()),
            Command::Shortcuts => self.show_shortcuts = true,
            Command::AboutScene => self.show_scene_about = true,
            Command::About => self.show_about = true,
            // The toggles and choices are run by `run_command`.
            _ => {}
        }
    }

    /// Runs the commands whose shortcut was pressed this frame.
    pub(super) fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        if self.pending_replacement().is_some() || self.pending_import_notes().is_some() {
            // The unsaved-changes question is modal: its keys (Esc) are its own.
            return;
        }
        if self.palette.is_some() {
            // The palette has the keyboard: Esc closes it, Enter runs its choice.
            return;
        }
        let typing = ctx.egui_wants_keyboard_input();
        // egui matches Ctrl+S also when Shift is held: shortcuts with more modifiers are
        // asked first (Ctrl+Shift+S is Save As, not Save).
        let mut keys: Vec<(Command, &KeyboardShortcut)> = Command::ALL
            .iter()
            .filter(|c| !typing || c.fires_while_typing())
            .flat_map(|&c| c.shortcuts().iter().map(move |s| (c, s)))
            .collect();
        let count = |m: Modifiers| {
            [m.alt, m.shift, m.command || m.ctrl]
                .iter()
                .filter(|b| **b)
                .count()
        };
        keys.sort_by_key(|(_, s)| std::cmp::Reverse(count(s.modifiers)));
        let mut fired: Vec<Command> = Vec::new();
        for (c, s) in keys {
            if ctx.input_mut(|i| i.consume_shortcut(s)) && !fired.contains(&c) {
                fired.push(c);
            }
        }
        for c in fired {
            self.run_command(c);
        }
    }

    /// The menu entry of `c`: a checkbox for a toggle or choice, else a button with its
    /// shortcut; disabled when the command cannot run, with its tooltip.
    pub(super) fn command_item(&mut self, ui: &mut egui::Ui, c: Command) {
        let enabled = self.command_enabled(c);
        let resp = match self.command_checked(c) {
            Some(mut on) => {
                let before = on;
                let r = ui.add_enabled(enabled, egui::Checkbox::new(&mut on, c.label()));
                if on != before {
                    self.run_command(c);
                }
                r
            }
            None => {
                let keys = c.shortcut_text(ui.ctx());
                let mut b = egui::Button::new(c.label());
                if !keys.is_empty() {
                    b = b.shortcut_text(keys);
                }
                let r = ui.add_enabled(enabled, b);
                if r.clicked() {
                    self.run_command(c);
                }
                r
            }
        };
        resp.on_hover_text(c.tooltip());
    }

    /// The menu entries of every command in `menu` that the current workspace has, in order.
    pub(super) fn command_items(&mut self, ui: &mut egui::Ui, menu: &str) {
        let workspace = self.doc.view.workspace;
        for &c in Command::ALL
            .iter()
            .filter(|c| c.menu() == menu && c.workspace().is_none_or(|w| w == workspace))
        {
            self.command_item(ui, c);
        }
    }

    /// The commands the palette lists for its query: the enabled ones that match
    /// ([`match_rank`]), those matching by name first.
    pub fn palette_matches(&self) -> Vec<Command> {
        let q = self.palette.as_ref().map_or("", |p| p.query.as_str());
        let mut found: Vec<(u8, Command)> = Command::ALL
            .iter()
            .copied()
            .filter(|&c| c != Command::Palette && self.command_enabled(c))
            .filter_map(|c| match_rank(c, q).map(|r| (r, c)))
            .collect();
        // Matches by name first, then by description; menu order within each.
        found.sort_by_key(|(r, _)| *r);
        found.into_iter().map(|(_, c)| c).collect()
    }

    /// The example scenes (title, path) as File ▸ Examples lists them (found once).
    pub fn example_list(&mut self) -> Vec<(String, std::path::PathBuf)> {
        let bundled = &self.bundled;
        self.examples
            .get_or_insert_with(|| {
                if bundled.is_empty() {
                    super::files::examples()
                } else {
                    super::files::examples_in(bundled)
                }
            })
            .clone()
    }

    /// The example scenes the palette offers after its commands: for a query that is not
    /// empty, those whose title or file name has a word beginning with every word of it.
    pub fn palette_examples(&mut self) -> Vec<(String, std::path::PathBuf)> {
        let q = self
            .palette
            .as_ref()
            .map_or("", |p| p.query.as_str())
            .to_string();
        if q.trim().is_empty() {
            return Vec::new();
        }
        self.example_list()
            .into_iter()
            .filter(|(title, path)| {
                let stem = path
                    .file_stem()
                    .map(|s| s.to_string_lossy())
                    .unwrap_or_default();
                words_begin(&format!("example {title} {stem}"), &q)
            })
            .collect()
    }

    /// The command palette window (Ctrl+K): a search field and the matching commands; Enter
    /// runs the highlighted one, ↑/↓ move, Esc closes.
    pub(super) fn palette_window(&mut self, ctx: &egui::Context) {
        let Some(mut st) = self.palette.take() else {
            return;
        };
        let (found, examples) = {
            self.palette = Some(st.clone());
            (self.palette_matches(), self.palette_examples())
        };
        let total = found.len() + examples.len();
        st.chosen = st.chosen.min(total.saturating_sub(1));
        let (enter, esc, up, down) = ctx.input(|i| {
            (
                i.key_pressed(Key::Enter),
                i.key_pressed(Key::Escape),
                i.key_pressed(Key::ArrowUp),
                i.key_pressed(Key::ArrowDown),
            )
        });
        let mut run = None;
        let mut open_example = None;
        let mut open = true;
        egui::Window::new("Command palette")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 60.0))
            .open(&mut open)
            .show(ctx, |ui| {
                let field = ui
                    .horizontal(|ui| {
                        let label = ui.label("Command:");
                        ui.add(
                            egui::TextEdit::singleline(&mut st.query)
                                .hint_text("type a few letters…")
                                .desired_width(320.0),
                        )
                        .labelled_by(label.id)
                    })
                    .inner;
                field.request_focus();
                if field.changed() {
                    st.chosen = 0;
                }
                ui.separator();
                if total == 0 {
                    ui.weak("no command or example matches");
                }
                for (k, &c) in found.iter().enumerate() {
                    let text = format!("{} › {}", c.menu(), c.label());
                    let keys = c.shortcut_text(ctx);
                    let mut b = egui::Button::selectable(k == st.chosen, text);
                    if !keys.is_empty() {
                        b = b.shortcut_text(keys);
                    }
                    if ui.add(b).on_hover_text(c.tooltip()).clicked() {
                        run = Some(c);
                    }
                }
                for (k, (title, path)) in examples.iter().enumerate() {
                    let text = format!("File › Examples › {title}");
                    let b = egui::Button::selectable(found.len() + k == st.chosen, text);
                    if ui
                        .add(b)
                        .on_hover_text("open this example as an untitled copy")
                        .clicked()
                    {
                        open_example = Some(path.clone());
                    }
                }
            });
        if down && st.chosen + 1 < total {
            st.chosen += 1;
        }
        if up {
            st.chosen = st.chosen.saturating_sub(1);
        }
        if enter && run.is_none() && open_example.is_none() {
            match found.get(st.chosen) {
                Some(&c) => run = Some(c),
                None => {
                    open_example = examples
                        .get(st.chosen - found.len().min(st.chosen))
                        .map(|e| e.1.clone())
                }
            }
        }
        let done = run.is_some() || open_example.is_some();
        self.palette = (open && !esc && !done).then_some(st);
        if let Some(c) = run {
            self.run_command(c);
        }
        if let Some(path) = open_example {
            // Asks first when there are unsaved changes, as File ▸ Examples does.
            self.open_example(path);
        }
    }
}
