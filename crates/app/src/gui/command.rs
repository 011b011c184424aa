//! The editor's commands as data: one enum, where each command owns its label, its menu, its
//! keyboard shortcuts, its tooltip and its workspace, and the gestures of the views beside
//! them; nothing here runs a command (that is `run`). The menus, the key handling, Help ›
//! Shortcuts ([`shortcut_rows`]) and the command palette (Ctrl+K: type a few letters of any
//! command, Enter runs it) are all generated from [`Command::ALL`] and the gesture lists, so a
//! command added here appears everywhere at once.

use crate::document::Workspace;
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
    pub(super) fn fires_while_typing(self) -> bool {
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
pub(super) fn words_begin(text: &str, query: &str) -> bool {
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

/// The gestures of every workspace (the keys of the commands, [`Command::shortcuts`], are
/// listed beside them in Help › Shortcuts).
pub const GESTURES: &[(&str, &str)] = &[
    ("Ctrl+plus / Ctrl+minus", "zoom the interface"),
    ("drag / right-drag / wheel (3-D view)", "orbit / pan / zoom"),
];

/// The keys and gestures of the composition workspace.
pub const COMPOSITION_SHORTCUTS: &[(&str, &str)] = &[
    ("click (domain)", "add a control point to the active curve"),
    (
        "Shift+click (domain)",
        "insert a control point into the nearest polygon leg",
    ),
    ("drag (domain, 3-D view)", "move a control point"),
    ("Shift+drag (3-D view)", "move a control point in depth"),
    ("Delete", "delete the selected control point"),
];

/// The keys and gestures of the free-form deformation workspace.
pub const FFD_SHORTCUTS: &[(&str, &str)] = &[
    (
        "drag (3-D view)",
        "move a lattice point (the patches follow exactly)",
    ),
    ("Shift+drag (3-D view)", "move a lattice point in depth"),
];

/// The keys and gestures of the triangles workspace.
pub const TRIANGLES_SHORTCUTS: &[(&str, &str)] = &[
    (
        "click (plane)",
        "add a vertex, or select the vertex under the pointer",
    ),
    ("drag (plane)", "move a vertex (the patches are refitted)"),
    ("Delete", "remove the selected vertex"),
    (
        "click × 3 (plane, Draw triangles)",
        "make a triangle of three vertices",
    ),
    ("click (plane, Select)", "pick a triangle or an edge"),
    (
        "drag an ordinate (3-D view)",
        "move it; the others follow onto the Cʳ space",
    ),
    ("right-drag / wheel (plane)", "pan / zoom"),
];

/// The rows of Help › Shortcuts that hold in every workspace: each command with keys (its keys
/// as `ctx` writes them; menu, label and tooltip), then the [`GESTURES`].
pub fn shortcut_rows(ctx: &egui::Context) -> Vec<(String, String)> {
    let commands = Command::ALL
        .iter()
        .filter(|c| !c.shortcuts().is_empty())
        .map(|&c| {
            (
                c.shortcut_text(ctx),
                format!("{} › {}: {}", c.menu(), c.label(), c.tooltip()),
            )
        });
    let gestures = GESTURES
        .iter()
        .map(|(k, what)| (k.to_string(), what.to_string()));
    commands.chain(gestures).collect()
}
