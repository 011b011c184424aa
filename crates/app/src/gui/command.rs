//! The editor's commands: one enum, where each command owns its label, its menu, its keyboard
//! shortcuts, its tooltip and when it is enabled. The menus, the key handling, Help › Shortcuts
//! and the command palette (Ctrl+K: type a few letters of any command, Enter runs it) are
//! all generated from [`Command::ALL`], so a command added here appears everywhere at once.

use super::{EditorApp, FileDialogKind};
use crate::document::{OrbitCamera, Theme, Workspace};
use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

/// Something the user can ask the editor to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// File › New.
    New,
    /// File › Open….
    Open,
    /// File › Save.
    Save,
    /// File › Save As….
    SaveAs,
    /// File › Export PNG….
    ExportPng,
    /// File › Export SVG….
    ExportSvg,
    /// File › Export CAD….
    ExportCad,
    /// Edit › Undo.
    Undo,
    /// Edit › Redo.
    Redo,
    /// Edit › Delete (the selected control point or vertex).
    Delete,
    /// Edit › Clear selection (also stops adding points, closes the file dialog).
    ClearSelection,
    /// View › Control nets.
    ToggleNets,
    /// View › Composed control polygons.
    ToggleComposedNets,
    /// View › Labels.
    ToggleLabels,
    /// View › Grid.
    ToggleGrid,
    /// View › Composition.
    Composition,
    /// View › Free-form deformation.
    Ffd,
    /// View › Triangles.
    Triangles,
    /// View › Dark theme.
    DarkTheme,
    /// View › Light theme.
    LightTheme,
    /// View › Reset 3-D view.
    ResetView,
    /// Workspace › Elevate in u (composition: the first surface, exact degree elevation).
    ElevateU,
    /// Workspace › Elevate in v.
    ElevateV,
    /// Workspace › New domain curve (the next click in the domain starts it).
    NewCurve,
    /// Workspace › Control-point approximation (FFD: show it instead of the exact FFD).
    ApproxFfd,
    /// Workspace › Delaunay triangulation (triangles: of the active triangulation's vertices).
    Delaunay,
    /// Workspace › Split the selected triangle (the Clough–Tocher construction step by step).
    SplitTriangle,
    /// Help › Learn.
    Learn,
    /// Help › Command palette.
    Palette,
    /// Help › Shortcuts.
    Shortcuts,
    /// Help › About this scene.
    AboutScene,
    /// Help › About Blossom.
    About,
}

const fn key(modifiers: Modifiers, key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(modifiers, key)
}
const CMD: Modifiers = Modifiers::COMMAND;
const CMD_SHIFT: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);

impl Command {
    /// Every command, in menu order.
    pub const ALL: &'static [Command] = &[
        Command::New,
        Command::Open,
        Command::Save,
        Command::SaveAs,
        Command::ExportPng,
        Command::ExportSvg,
        Command::ExportCad,
        Command::Undo,
        Command::Redo,
        Command::Delete,
        Command::ClearSelection,
        Command::ToggleNets,
        Command::ToggleComposedNets,
        Command::ToggleLabels,
        Command::ToggleGrid,
        Command::Composition,
        Command::Ffd,
        Command::Triangles,
        Command::DarkTheme,
        Command::LightTheme,
        Command::ResetView,
        Command::ElevateU,
        Command::ElevateV,
        Command::NewCurve,
        Command::ApproxFfd,
        Command::Delaunay,
        Command::SplitTriangle,
        Command::Learn,
        Command::Palette,
        Command::Shortcuts,
        Command::AboutScene,
        Command::About,
    ];

    /// The menu the command is in.
    pub fn menu(self) -> &'static str {
        use Command::*;
        match self {
            New | Open | Save | SaveAs | ExportPng | ExportSvg | ExportCad => "File",
            Undo | Redo | Delete | ClearSelection => "Edit",
            ToggleNets | ToggleComposedNets | ToggleLabels | ToggleGrid | Composition | Ffd
            | Triangles | DarkTheme | LightTheme | ResetView => "View",
            ElevateU | ElevateV | NewCurve | ApproxFfd | Delaunay | SplitTriangle => "Workspace",
            Learn | Palette | Shortcuts | AboutScene | About => "Help",
        }
    }

    /// The workspace whose menu holds it (`None`: every workspace has it).
    pub fn workspace(self) -> Option<Workspace> {
        use Command::*;
        match self {
            ElevateU | ElevateV | NewCurve => Some(Workspace::Composition),
            ApproxFfd => Some(Workspace::Ffd),
            Delaunay | SplitTriangle => Some(Workspace::Triangles),
            _ => None,
        }
    }

    /// The label of its menu entry (and of its line in the palette).
    pub fn label(self) -> &'static str {
        use Command::*;
        match self {
            New => "New",
            Open => "Open…",
            Save => "Save",
            SaveAs => "Save As…",
            ExportPng => "Export PNG…",
            ExportSvg => "Export SVG…",
            ExportCad => "Export CAD…",
            Undo => "Undo",
            Redo => "Redo",
            Delete => "Delete",
            ClearSelection => "Clear selection",
            ToggleNets => "Control nets",
            ToggleComposedNets => "Composed control polygons",
            ToggleLabels => "Labels",
            ToggleGrid => "Grid",
            Composition => "Composition",
            Ffd => "Free-form deformation",
            Triangles => "Triangles",
            DarkTheme => "Dark theme",
            LightTheme => "Light theme",
            ResetView => "Reset 3-D view",
            ElevateU => "Elevate the surface in u",
            ElevateV => "Elevate the surface in v",
            NewCurve => "New domain curve",
            ApproxFfd => "Control-point approximation",
            Delaunay => "Delaunay triangulation",
            SplitTriangle => "Split the selected triangle",
            Learn => "Learn",
            Palette => "Command palette…",
            Shortcuts => "Shortcuts",
            AboutScene => "About this scene",
            About => "About Blossom",
        }
    }

    /// What it does, in a sentence (the tooltip of its menu entry and of its palette line).
    pub fn tooltip(self) -> &'static str {
        use Command::*;
        match self {
            New => "a new scene with the default surface (asks about unsaved changes)",
            Open => "open a scene, or a STEP, IGES or .bpt file (asks about unsaved changes)",
            Save => {
                "save the scene (the previous file is replaced only once the new one is written)"
            }
            SaveAs => "save the scene under a new name",
            ExportPng => "the chosen view (File › Export view) as a PNG picture",
            ExportSvg => "the chosen view (File › Export view) as SVG",
            ExportCad => {
                "the exact composed geometry as STEP or IGES B-splines, or a glTF / OBJ mesh (by \
                 the file's extension)"
            }
            Undo => "undo the last edit",
            Redo => "redo the edit undone last",
            Delete => "delete the selected control point of a domain curve",
            ClearSelection => "clear the selection, stop adding points, close a dialog",
            ToggleNets => "show the control nets of surfaces, lattices and domain curves",
            ToggleComposedNets => "show the control polygons of the composed curves F∘K",
            ToggleLabels => "label the control points",
            ToggleGrid => "the grid of the parameter square",
            Composition => "curves in the domain of a surface, composed exactly (Lasser)",
            Ffd => "surfaces inside a lattice, deformed exactly (Lasser, Theorem 2)",
            Triangles => "Bézier triangles, Cʳ joins, Clough–Tocher splits (Farin)",
            DarkTheme => "dark colours",
            LightTheme => "light colours (what exports use)",
            ResetView => "the initial 3-D view, framing the whole scene",
            ElevateU | ElevateV => {
                "exact degree elevation of the surface: its degree grows by one, the surface and \
                 the composed curves do not change"
            }
            NewCurve => "the next click in the domain starts a new curve",
            ApproxFfd => {
                "show the approximate FFD, which moves only the control points of the embedded \
                 surfaces, instead of the exact one"
            }
            Delaunay => "replace the triangles by the Delaunay triangulation of the vertices",
            SplitTriangle => {
                "show the Clough–Tocher construction of the selected triangle step by step"
            }
            Learn => "guided lessons through both papers",
            Palette => "find any command by typing a few letters of its name",
            Shortcuts => "the keys and gestures of this workspace and of every workspace",
            AboutScene => "where this scene comes from, what it shows, what to try",
            About => "the version of Blossom and what it is",
        }
    }

    /// Its keyboard shortcuts (the first is the one menus show).
    pub fn shortcuts(self) -> &'static [KeyboardShortcut] {
        use Command::*;
        const NEW: [KeyboardShortcut; 1] = [key(CMD, Key::N)];
        const OPEN: [KeyboardShortcut; 1] = [key(CMD, Key::O)];
        const SAVE: [KeyboardShortcut; 1] = [key(CMD, Key::S)];
        const SAVE_AS: [KeyboardShortcut; 1] = [key(CMD_SHIFT, Key::S)];
        const UNDO: [KeyboardShortcut; 1] = [key(CMD, Key::Z)];
        const REDO: [KeyboardShortcut; 2] = [key(CMD_SHIFT, Key::Z), key(CMD, Key::Y)];
        const DELETE: [KeyboardShortcut; 2] = [
            key(Modifiers::NONE, Key::Delete),
            key(Modifiers::NONE, Key::Backspace),
        ];
        const ESCAPE: [KeyboardShortcut; 1] = [key(Modifiers::NONE, Key::Escape)];
        const PALETTE: [KeyboardShortcut; 1] = [key(CMD, Key::K)];
        match self {
            New => &NEW,
            Open => &OPEN,
            Save => &SAVE,
            SaveAs => &SAVE_AS,
            Undo => &UNDO,
            Redo => &REDO,
            Delete => &DELETE,
            ClearSelection => &ESCAPE,
            Palette => &PALETTE,
            _ => &[],
        }
    }

    /// Whether its shortcuts work while a text field has the keyboard (the ones with Ctrl do;
    /// Delete, Backspace and Esc belong to the text field then).
    fn fires_while_typing(self) -> bool {
        self.shortcuts()
            .first()
            .is_some_and(|s| s.modifiers.command)
    }

    /// The shortcuts as text ("Ctrl+Shift+Z / Ctrl+Y"), empty without one.
    pub fn shortcut_text(self, ctx: &egui::Context) -> String {
        let keys: Vec<String> = self
            .shortcuts()
            .iter()
            .map(|s| ctx.format_shortcut(s))
            .collect();
        keys.join(" / ")
    }
}

/// The command palette's state while it is open.
#[derive(Debug, Clone, Default)]
pub struct PaletteState {
    /// What the user typed.
    pub query: String,
    /// The highlighted line among the matches.
    pub chosen: usize,
}

/// Whether every word of `query` begins a word of `text` (case-insensitive).
fn words_begin(text: &str, query: &str) -> bool {
    let text = text.to_lowercase();
    let words: Vec<&str> = text
        .split(|ch: char| !ch.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    query
        .to_lowercase()
        .split_whitespace()
        .all(|q| words.iter().any(|w| w.starts_with(q)))
}

/// How command `c` matches `query`: `Some(0)` when every word of the query begins a word of
/// its menu or label, `Some(1)` when it does so only with its tooltip, `None` otherwise.
/// An empty query matches every command.
pub fn match_rank(c: Command, query: &str) -> Option<u8> {
    let name = format!("{} {}", c.menu(), c.label());
    if words_begin(&name, query) {
        Some(0)
    } else if words_begin(&format!("{name} {}", c.tooltip()), query) {
        Some(1)
    } else {
        None
    }
}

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
