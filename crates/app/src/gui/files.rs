//! Files: the open/save dialog (system dialog through `rfd` where a desktop portal runs, a path
//! field always), the examples under `assets/`, autosave and crash recovery.
//!
//! Nothing here fails silently: a dialog that returns nothing says so and leaves the path
//! field open; a file that cannot be read or written puts the reason in the status bar.

use super::EditorApp;
use crate::document::{Document, write_atomic};
use eframe::egui;
use std::path::PathBuf;
use std::time::Duration;
use web_time::Instant;

/// What a file dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileDialogKind {
    /// Open a scene.
    Open,
    /// Save the scene under a new name.
    SaveAs,
    /// Save a picture of the window.
    ExportPng,
    /// Save the current view as SVG.
    ExportSvg,
    /// Write the scene's exact geometry for CAD (STEP, IGES, glTF binary, OBJ by extension).
    ExportCad,
    /// Write an animation (GIF, animated PNG or numbered SVG frames by extension).
    ExportAnimation(crate::picture::animation::Animation),
}

impl FileDialogKind {
    fn title(self) -> &'static str {
        match self {
            FileDialogKind::Open => "Open scene",
            FileDialogKind::SaveAs => "Save scene as",
            FileDialogKind::ExportPng => "Export PNG",
            FileDialogKind::ExportSvg => "Export SVG",
            FileDialogKind::ExportCad => "Export CAD (.step, .igs, .glb, .obj)",
            FileDialogKind::ExportAnimation(_) => "Export animation (.gif, .png, .svg frames)",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            FileDialogKind::Open | FileDialogKind::SaveAs => "json",
            FileDialogKind::ExportPng => "png",
            FileDialogKind::ExportSvg => "svg",
            FileDialogKind::ExportCad => "step",
            FileDialogKind::ExportAnimation(_) => "gif",
        }
    }
}

/// An open file dialog: a path field, plus a "Browse…" button for the system dialog.
#[derive(Debug, Clone)]
pub struct FileDialog {
    /// What the dialog does.
    pub kind: FileDialogKind,
    /// The path typed (or picked).
    pub path: String,
    /// A note shown under the field (why the system dialog was not used, ...).
    pub note: Option<String>,
}

/// Whether a system file dialog can work: an XDG desktop portal is reached over D-Bus,
/// so without `DBUS_SESSION_BUS_ADDRESS` (Xvfb, containers, plain X servers) it
/// cannot, and `rfd` would only report "cancelled".
pub fn system_dialog_available() -> bool {
    if cfg!(target_arch = "wasm32") {
        // In the browser files go through the page (upload and download), not a dialog.
        false
    } else if cfg!(target_os = "linux") {
        std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some_and(|v| !v.is_empty())
    } else {
        true
    }
}

/// Where dialogs start for an untitled scene: `$XDG_DOCUMENTS_DIR`, else `~/Documents`, else
/// the home folder, else the working directory (each only if it is a folder). In the browser:
/// nothing (files go through the page).
pub fn default_folder() -> PathBuf {
    if cfg!(target_arch = "wasm32") {
        return PathBuf::new();
    }
    let home = std::env::var_os("HOME").map(PathBuf::from);
    let candidates = [
        std::env::var_os("XDG_DOCUMENTS_DIR").map(PathBuf::from),
        home.as_ref().map(|h| h.join("Documents")),
        home,
        std::env::current_dir().ok(),
    ];
    candidates
        .into_iter()
        .flatten()
        .find(|d| d.is_absolute() && d.is_dir())
        .unwrap_or_default()
}

#[cfg(target_arch = "wasm32")]
fn pick_with_system_dialog(_kind: FileDialogKind, _start: &str) -> Option<PathBuf> {
    None
}

#[cfg(not(target_arch = "wasm32"))]
fn pick_with_system_dialog(kind: FileDialogKind, start: &str) -> Option<PathBuf> {
    let mut d = rfd::FileDialog::new().add_filter(kind.extension(), &[kind.extension()]);
    let start = std::path::Path::new(start);
    if start.is_dir() {
        d = d.set_directory(start);
    } else {
        if let Some(dir) = start.parent().filter(|d| d.is_dir()) {
            d = d.set_directory(dir);
        }
        if let Some(name) = start.file_name() {
            d = d.set_file_name(name.to_string_lossy());
        }
    }
    match kind {
        FileDialogKind::Open => d.pick_file(),
        _ => d.save_file(),
    }
}

/// Which paper an example scene belongs to, from its file name: Farin's (`farin-*`,
/// `theorem11-*`) or Lasser's (the composition, spline and FFD scenes, and the default).
pub fn example_group(path: &std::path::Path) -> &'static str {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if stem.starts_with("farin-") || stem.starts_with("theorem11-") {
        "Farin 1980 — triangles and Cʳ splines"
    } else {
        "Lasser 1991 — composition"
    }
}

/// A sort key that orders the numbers inside a name by value ("fig3" before "fig10").
fn natural_key(s: &str) -> Vec<(u8, u64, String)> {
    let mut key = Vec::new();
    let mut chars = s.chars().peekable();
    while let Some(&c) = chars.peek() {
        let digit = c.is_ascii_digit();
        let mut run = String::new();
        while let Some(&d) = chars.peek() {
            if d.is_ascii_digit() != digit {
                break;
            }
            run.push(d);
            chars.next();
        }
        key.push(if digit {
            (1, run.parse().unwrap_or(u64::MAX), String::new())
        } else {
            (0, 0, run.to_lowercase())
        });
    }
    key
}

/// The example scenes: every Blossom document (a JSON file with `"version"`) under `assets/`
/// of the source tree (or `./assets`), grouped by paper (`example_group`; Lasser's first)
/// and sorted naturally by file name within a group, with canonical paths.
pub fn examples() -> Vec<(String, PathBuf)> {
    let source = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets"));
    let mut dirs = vec![std::fs::canonicalize(&source).unwrap_or(source)];
    dirs.push(PathBuf::from("assets"));
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let files: Vec<(PathBuf, String)> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .filter_map(|p| Some((p.clone(), std::fs::read_to_string(&p).ok()?)))
            .collect();
        let found = examples_in(&files);
        if !found.is_empty() {
            return found;
        }
    }
    Vec::new()
}

/// The example scenes among `files` (path and text): the documents, named by title and file
/// name, in the order of [`examples`].
pub fn examples_in(files: &[(PathBuf, String)]) -> Vec<(String, PathBuf)> {
    let mut found: Vec<(String, PathBuf)> = files
        .iter()
        .filter(|(p, _)| p.extension().is_some_and(|e| e == "json"))
        .filter_map(|(p, text)| {
            let doc = Document::from_json(text).ok()?;
            let stem = p.file_stem()?.to_string_lossy().into_owned();
            let name = if doc.title.is_empty() {
                stem
            } else {
                format!("{} ({stem})", doc.title)
            };
            Some((name, p.clone()))
        })
        .collect();
    found.sort_by_cached_key(|(_, p)| {
        let group = example_group(p);
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        (!group.starts_with("Lasser"), natural_key(&stem))
    });
    found
}

impl EditorApp {
    /// Opens the file dialog of `kind` with a suggested path.
    pub fn open_file_dialog(&mut self, kind: FileDialogKind) {
        // In the browser, Open goes straight to the page's file picker.
        #[cfg(target_arch = "wasm32")]
        if kind == FileDialogKind::Open {
            super::web::pick_file(self.uploaded.clone());
            return;
        }
        let suggested = match (&self.path, kind) {
            (Some(p), FileDialogKind::Open | FileDialogKind::SaveAs) => p.display().to_string(),
            (Some(p), _) => p.with_extension(kind.extension()).display().to_string(),
            // An untitled scene: the user's documents folder, and for Save As and Export the
            // name of the file the scene came from (an example's copy is saved there, never
            // into the examples folder).
            (None, FileDialogKind::Open) => {
                let mut d = default_folder().display().to_string();
                if !d.is_empty() && !d.ends_with(std::path::MAIN_SEPARATOR) {
                    d.push(std::path::MAIN_SEPARATOR);
                }
                d
            }
            (None, _) => {
                let name = self.untitled_name.as_deref().unwrap_or("scene");
                default_folder()
                    .join(format!("{name}.{}", kind.extension()))
                    .display()
                    .to_string()
            }
        };
        let note = (!system_dialog_available())
            .then(|| "No desktop portal (D-Bus session) found: type a path.".to_string());
        self.file_dialog = Some(FileDialog {
            kind,
            path: suggested,
            note,
        });
    }

    /// Save (Ctrl+S): to the current path, or Save As.
    pub fn save(&mut self) {
        match self.path.clone() {
            Some(p) => {
                self.save_to(p);
            }
            None => self.open_file_dialog(FileDialogKind::SaveAs),
        }
    }

    /// Carries out a dialog's action on `path`; true when done (the dialog closes).
    pub fn file_action(&mut self, kind: FileDialogKind, path: PathBuf) -> bool {
        if path.as_os_str().is_empty() {
            self.error("type a file path first");
            return false;
        }
        #[cfg(target_arch = "wasm32")]
        if let Some(done) = self.web_file_action(kind, &path) {
            return done;
        }
        match kind {
            FileDialogKind::Open => self.open_path(path),
            FileDialogKind::SaveAs => {
                let saved = self.save_to(path);
                if saved {
                    self.saved_as();
                }
                saved
            }
            FileDialogKind::ExportPng => self.export_picture(path, false),
            FileDialogKind::ExportSvg => self.export_picture(path, true),
            FileDialogKind::ExportCad => self.export_cad(path),
            FileDialogKind::ExportAnimation(a) => self.export_animation(a, path),
        }
    }

    /// Writes an animation of the document as it is (File ▸ Export animation): Lasser's
    /// construction, a de Casteljau evaluation, or the steps of the lesson in progress
    /// ([`crate::picture::animation`]), at 960×640 in the light theme.
    pub fn export_animation(
        &mut self,
        what: crate::picture::animation::Animation,
        path: PathBuf,
    ) -> bool {
        let render = animation_render_options();
        match self.animation_frames(what).and_then(|f| {
            let n = f.len();
            crate::picture::animation::write(&f, &render, &path, 800).map(|w| (n, w))
        }) {
            Ok((n, w)) => {
                self.info(format!(
                    "exported {n} frames to {}",
                    w.files
                        .first()
                        .map(|f| f.display().to_string())
                        .unwrap_or_default()
                ));
                true
            }
            Err(e) => {
                self.error(format!("could not export the animation: {e}"));
                false
            }
        }
    }

    /// The frames of File ▸ Export animation `what`: the scene's construction or the lesson's
    /// steps, in the light theme.
    pub fn animation_frames(
        &self,
        what: crate::picture::animation::Animation,
    ) -> Result<Vec<blossom_render::DisplayList>, String> {
        use crate::picture::animation::{self, Animation};
        use crate::picture::scene::{Scene, SceneOptions};
        let opts = SceneOptions::default();
        match what {
            Animation::Lesson => match &self.learn.progress {
                Some(p) => animation::lesson_frames(&p.lesson, &opts),
                None => Err("start a lesson first (Help › Learn)".to_string()),
            },
            _ => {
                let mut doc = self.doc.clone();
                doc.view.theme = crate::document::Theme::Light;
                let scene = Scene {
                    caption: Some(doc.caption.clone()).filter(|c| !c.is_empty()),
                    document: doc,
                    options: SceneOptions::default(),
                    figure: None,
                };
                animation::scene_frames(&scene, what, 24, &opts)
            }
        }
    }

    /// The 3-D picture that File ▸ Export writes: the 3-D view's display list of the
    /// workspace on screen ([`super::workspace::WorkspaceUi::export_3d`]) with the document's
    /// camera, in the light theme, with the title and caption, and its size in pixels (twice
    /// the view's size on screen, so the framing matches the window; 1280×800 before the view
    /// was first drawn).
    pub fn export_list(&mut self) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        super::workspace::of(self.doc.view.workspace).export_3d(self)
    }

    /// The domain picture that File ▸ Export writes ([`ExportView::Domain`]): the plane view of
    /// the workspace on screen ([`super::workspace::WorkspaceUi::export_plane`]) in the light
    /// theme, with the title and caption, at twice the view's size on screen (800×800 before
    /// it was first drawn).
    pub fn domain_export_list(
        &mut self,
    ) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        super::workspace::of(self.doc.view.workspace).export_plane(self)
    }

    /// The composition's 3-D view as File ▸ Export writes it ([`EditorApp::view3d_list`]).
    pub(super) fn composition_export_3d(
        &mut self,
    ) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        self.update_derived();
        let list = self.view3d_list(&egui::Visuals::light());
        (list, export_size(self.view_rect, (1280, 800)))
    }

    /// The composition's domain view as File ▸ Export writes it ([`EditorApp::domain_list`]).
    pub(super) fn composition_export_plane(
        &mut self,
    ) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        self.update_derived();
        let list = self.domain_list(&egui::Visuals::light());
        (list, export_size(self.domain_rect, (800, 800)))
    }

    /// The triangles workspace's 3-D view as File ▸ Export writes it
    /// ([`EditorApp::tri_view3d_list`]).
    pub(super) fn triangles_export_3d(
        &mut self,
    ) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        let list = self.tri_view3d_list(&egui::Visuals::light());
        (list, export_size(self.triangles.view_rect, (1280, 800)))
    }

    /// The triangles workspace's plane view as File ▸ Export writes it
    /// ([`EditorApp::tri_plane_export_list`]).
    pub(super) fn triangles_export_plane(
        &mut self,
    ) -> (blossom_render::DisplayList, blossom_render::RenderOptions) {
        let list = self.tri_plane_export_list(&egui::Visuals::light());
        (list, export_size(self.triangles.plane_rect, (800, 800)))
    }

    /// What File ▸ Export writes for [`EditorApp::export_view`], as PNG or SVG bytes, and the
    /// picture's size: the chosen view of the workspace on screen (in the triangles workspace
    /// the plane view is its domain view; the FFD workspace has only its 3-D view). "Both" is
    /// [`EditorApp::both_export`].
    pub fn export_bytes(&mut self, svg: bool) -> Result<(Vec<u8>, u32, u32), String> {
        let view = if super::workspace::of(self.doc.view.workspace).has_plane_view() {
            self.export_view
        } else {
            ExportView::View3d
        };
        let (list, opts) = match view {
            ExportView::View3d => self.export_list(),
            ExportView::Domain => self.domain_export_list(),
            ExportView::Both => {
                let both = self.both_export().ok_or("there is no view to export")?;
                let (w, h) = both.size();
                let bytes = if svg {
                    both.svg().into_bytes()
                } else {
                    let img = both.png().map_err(|e| e.to_string())?;
                    img.encode_png().map_err(|e| e.to_string())?
                };
                return Ok((bytes, w, h));
            }
        };
        let bytes = if svg {
            blossom_render::to_svg(&list, &opts).into_bytes()
        } else {
            let img = blossom_render::render(&list, &opts).map_err(|e| e.to_string())?;
            img.encode_png().map_err(|e| e.to_string())?
        };
        Ok((bytes, opts.width, opts.height))
    }

    /// File ▸ Export view ▸ Both: the domain left of the 3-D view at one height, under the
    /// document's title and over its caption, both spanning the whole width.
    pub fn both_export(&mut self) -> Option<blossom_render::SideBySide> {
        let parts = vec![self.domain_export_list(), self.export_list()];
        blossom_render::SideBySide::new(parts)
    }

    /// The options of File ▸ Export CAD: the default tolerance and File ▸ CAD degree limit.
    pub fn cad_export_options(&self) -> crate::cad::ExportOptions {
        crate::cad::ExportOptions {
            max_degree: self.cad_max_degree,
            ..crate::cad::ExportOptions::default()
        }
    }

    /// File ▸ Export CAD: the scene's exact geometry in the format of `path`'s extension
    /// ([`crate::cad::export_document`]), exact, or within File ▸ CAD degree limit
    /// ([`EditorApp::cad_max_degree`]) with the error reached; what was left out is named in
    /// the status bar, errors too.
    pub fn export_cad(&mut self, path: PathBuf) -> bool {
        let opts = self.cad_export_options();
        match crate::cad::export_document(&self.doc, &path, &opts) {
            Ok(s) => {
                self.info(cad_export_message(
                    &format!("exported {}", path.display()),
                    &s,
                ));
                true
            }
            Err(e) => {
                self.error(format!("could not export {}: {e}", path.display()));
                false
            }
        }
    }

    /// Renders the chosen view from its display list ([`EditorApp::export_bytes`]: tiny-skia
    /// for PNG, the SVG back end for SVG) and writes it atomically; errors go to the status
    /// bar.
    pub fn export_picture(&mut self, path: PathBuf, svg: bool) -> bool {
        let written = self.export_bytes(svg).and_then(|(b, w, h)| {
            write_atomic(&path, &b)
                .map(|()| (w, h))
                .map_err(|e| e.to_string())
        });
        match written {
            Ok((w, h)) => {
                self.info(format!("exported {} ({w}×{h})", path.display()));
                true
            }
            Err(e) => {
                self.error(format!("could not export {}: {e}", path.display()));
                false
            }
        }
    }

    /// The file dialog window.
    pub(super) fn file_dialog_window(&mut self, ctx: &egui::Context) {
        let Some(mut dlg) = self.file_dialog.take() else {
            return;
        };
        let mut open = true;
        let mut action: Option<PathBuf> = None;
        egui::Window::new(dlg.kind.title())
            .collapsible(false)
            .resizable(false)
            .open(&mut open)
            .show(ctx, |ui| {
                let label = ui.label("Path:");
                let field = ui.add(
                    egui::TextEdit::singleline(&mut dlg.path)
                        .desired_width(420.0)
                        .hint_text(format!("/path/to/file.{}", dlg.kind.extension())),
                );
                let field = field.labelled_by(label.id);
                if field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    action = Some(PathBuf::from(dlg.path.trim()));
                }
                if let Some(note) = &dlg.note {
                    ui.colored_label(ui.visuals().warn_fg_color, note);
                }
                ui.horizontal(|ui| {
                    let ok = match dlg.kind {
                        FileDialogKind::Open => "Open",
                        FileDialogKind::SaveAs => "Save",
                        _ => "Export",
                    };
                    if ui.button(ok).clicked() {
                        action = Some(PathBuf::from(dlg.path.trim()));
                    }
                    if system_dialog_available() && ui.button("Browse…").clicked() {
                        match pick_with_system_dialog(dlg.kind, dlg.path.trim()) {
                            Some(p) => action = Some(p),
                            None => {
                                dlg.note = Some(
                                    "The system dialog returned no file (cancelled, or no \
                                     portal answered): type a path instead."
                                        .into(),
                                )
                            }
                        }
                    }
                });
            });
        let done = match action {
            Some(p) => {
                dlg.path = p.display().to_string();
                let done = self.file_action(dlg.kind, p);
                if !done {
                    // The whole error, wrapped, inside the dialog that stays open.
                    dlg.note = self
                        .message
                        .as_ref()
                        .filter(|m| m.error)
                        .map(|m| m.text.clone());
                }
                done
            }
            None => false,
        };
        if open && !done {
            self.file_dialog = Some(dlg);
        } else if !done {
            // Closed without saving: what waited for Save As does not happen.
            self.after_save = None;
        }
    }
}

/// Which view File ▸ Export PNG / SVG writes (File ▸ Export view).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExportView {
    /// The 3-D view.
    #[default]
    View3d,
    /// The domain view (composition workspace).
    Domain,
    /// The domain left of the 3-D view, one picture.
    Both,
}

/// Twice the size of a view on screen (64 to 4096 pixels a side), or `fallback` before it
/// was drawn.
fn export_size(rect: Option<egui::Rect>, fallback: (u32, u32)) -> blossom_render::RenderOptions {
    let (w, h) = rect
        .map(|r| {
            let px = |x: f32| (2.0 * x).round().clamp(64.0, 4096.0) as u32;
            (px(r.width()), px(r.height()))
        })
        .unwrap_or(fallback);
    blossom_render::RenderOptions::new(w, h)
}

/// Periodic autosave to a recovery file, removed on a clean exit; a recovery file present at
/// start-up means the last run did not exit cleanly, and is offered to the user.
#[derive(Debug)]
pub struct Autosave {
    /// The recovery file.
    pub path: PathBuf,
    /// How often a changed document is written.
    pub interval: Duration,
    last: Instant,
    last_written: Option<Document>,
}

impl Autosave {
    /// Autosave to `path` every `interval`.
    pub fn new(path: PathBuf, interval: Duration) -> Self {
        Autosave {
            path,
            interval,
            last: Instant::now(),
            last_written: None,
        }
    }

    /// `$XDG_STATE_HOME/blossom/recovery.json` (default `~/.local/state`), else the temp dir;
    /// every 20 s, or every `$BLOSSOM_AUTOSAVE_SECS` seconds (a positive number; the
    /// end-to-end recovery test uses 1).
    /// In the browser: the page's local storage, every 20 s.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn default_location() -> Self {
        let base = std::env::var_os("XDG_STATE_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/state")))
            .unwrap_or_else(std::env::temp_dir);
        let secs = std::env::var("BLOSSOM_AUTOSAVE_SECS")
            .ok()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s > 0.0 && *s <= 86_400.0)
            .unwrap_or(20.0);
        Autosave::new(
            base.join("blossom/recovery.json"),
            Duration::from_secs_f64(secs),
        )
    }

    /// The browser's autosave (see the native `default_location`).
    #[cfg(target_arch = "wasm32")]
    pub fn default_location() -> Self {
        Autosave::new(
            PathBuf::from("blossom/recovery.json"),
            Duration::from_secs(20),
        )
    }

    /// The recovery document left by an unclean exit, if any.
    pub fn find_recovery(&self) -> Option<(PathBuf, Document)> {
        #[cfg(target_arch = "wasm32")]
        let doc = Document::from_json(&web_storage::get(&self.path)?).ok()?;
        #[cfg(not(target_arch = "wasm32"))]
        let doc = Document::load(&self.path).ok()?;
        Some((self.path.clone(), doc))
    }

    /// Writes the recovery file if the interval has passed and the (unsaved) document changed;
    /// removes it when the document has no unsaved changes.
    pub fn tick(&mut self, doc: &Document, dirty: bool) -> Result<(), String> {
        if self.last.elapsed() < self.interval {
            return Ok(());
        }
        self.last = Instant::now();
        self.write_now(doc, dirty)
    }

    /// [`Autosave::tick`] without waiting for the interval.
    pub fn write_now(&mut self, doc: &Document, dirty: bool) -> Result<(), String> {
        if !dirty {
            if self.last_written.take().is_some() {
                self.remove();
            }
            return Ok(());
        }
        if self.last_written.as_ref() == Some(doc) {
            return Ok(());
        }
        #[cfg(target_arch = "wasm32")]
        web_storage::set(&self.path, &doc.to_json())?;
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(dir) = self.path.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            doc.save(&self.path).map_err(|e| e.to_string())?;
        }
        self.last_written = Some(doc.clone());
        Ok(())
    }

    /// Removes the recovery file (clean exit, or the user declined it).
    pub fn remove(&self) {
        #[cfg(target_arch = "wasm32")]
        web_storage::remove(&self.path);
        #[cfg(not(target_arch = "wasm32"))]
        let _ = std::fs::remove_file(&self.path);
    }
}

/// In the browser the recovery "file" is an entry of the page's local storage, keyed by the
/// path's text.
#[cfg(target_arch = "wasm32")]
mod web_storage {
    use std::path::Path;

    fn storage() -> Option<web_sys::Storage> {
        web_sys::window()?.local_storage().ok()?
    }

    pub fn get(key: &Path) -> Option<String> {
        storage()?.get_item(&key.display().to_string()).ok()?
    }

    pub fn set(key: &Path, value: &str) -> Result<(), String> {
        storage()
            .ok_or("the browser offers no local storage")?
            .set_item(&key.display().to_string(), value)
            .map_err(|e| format!("local storage: {e:?}"))
    }

    pub fn remove(key: &Path) {
        if let Some(s) = storage() {
            let _ = s.remove_item(&key.display().to_string());
        }
    }
}

/// The size of File ▸ Export animation's frames (960×640, with title and caption).
pub fn animation_render_options() -> blossom_render::RenderOptions {
    blossom_render::RenderOptions {
        width: 960,
        height: 640,
        titles: true,
    }
}

/// The status-bar line after a CAD export: `done` ("exported x.step"), what was written, how
/// (exact, or within the error reached under the degree limit), the degree-25 warning, and
/// what was left out.
pub fn cad_export_message(done: &str, s: &crate::cad::ExportSummary) -> String {
    let how = match s.max_error {
        Some(e) => format!("approximated within {e:.2e} of the exact composition"),
        None => "exact".to_string(),
    };
    let mut text = format!(
        "{done} ({} surface(s), {} curve(s), degree ≤ {}, {how})",
        s.surfaces, s.curves, s.max_degree_written
    );
    if s.max_degree_written > 25 {
        text.push_str(
            "; some CAD kernels read degree ≤ 25 only: File › CAD degree limit writes an \
             approximation within a tolerance",
        );
    }
    for n in &s.notes {
        text.push_str("; ");
        text.push_str(n);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn autosave_writes_offers_and_removes_the_recovery_file() {
        let dir = std::env::temp_dir().join(format!("blossom-autosave-{}", std::process::id()));
        let path = dir.join("state/recovery.json");
        let mut a = Autosave::new(path.clone(), Duration::from_secs(3600));
        let mut doc = Document::default_scene();
        // Nothing unsaved: nothing written.
        a.write_now(&doc, false).unwrap();
        assert!(a.find_recovery().is_none());
        // Unsaved changes: written (creating the directory), and found on the next start.
        doc.title = "edited".into();
        a.write_now(&doc, true).unwrap();
        let (p, found) = a.find_recovery().unwrap();
        assert_eq!((p, found), (path.clone(), doc.clone()));
        // The interval has not passed: tick writes nothing new.
        doc.title = "edited again".into();
        a.tick(&doc, true).unwrap();
        assert_eq!(a.find_recovery().unwrap().1.title, "edited");
        // Saved (not dirty): the recovery file goes away.
        a.write_now(&doc, false).unwrap();
        assert!(!path.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn examples_are_documents() {
        let list = examples();
        assert!(list.iter().any(|(_, p)| p.ends_with("default.json")));
        for (_, p) in list {
            Document::load(&p).unwrap();
        }
    }

    /// Lasser's scenes come first, then Farin's; numbers sort by value (Fig. 3 before Fig. 10),
    /// and no path keeps a `..`.
    #[test]
    fn examples_are_grouped_by_paper_and_sorted_naturally() {
        let list = examples();
        let pos = |stem: &str| {
            list.iter()
                .position(|(_, p)| p.file_stem().is_some_and(|s| s == stem))
                .unwrap_or_else(|| panic!("{stem} is not among the examples"))
        };
        assert!(pos("farin-fig3-triangle") < pos("farin-fig10-ct-incompatibility"));
        assert!(pos("farin-fig9-clough-tocher-c1") < pos("farin-fig11-clough-tocher-c2"));
        assert!(pos("lasser-fig2f") < pos("farin-example2-c1-join"));
        assert!(pos("ffd-vase") < pos("theorem11-morgan-scott"));
        let groups: Vec<&str> = list.iter().map(|(_, p)| example_group(p)).collect();
        let switches = groups.windows(2).filter(|w| w[0] != w[1]).count();
        assert_eq!(switches, 1, "one block per paper: {groups:?}");
        for (_, p) in &list {
            assert!(
                !p.components().any(|c| c.as_os_str() == ".."),
                "{}",
                p.display()
            );
        }
        assert!(natural_key("fig2") < natural_key("fig10"));
    }
}
