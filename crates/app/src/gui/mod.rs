//! The editor window (eframe 0.37, wgpu renderer).
//!
//! Layout: a menu bar (with keyboard shortcuts), a status bar with live figures, an inspector
//! on the left, and the workspace in the middle — for composition the parameter domain of the
//! surface (where the user draws domain curves) beside the 3-D view of the surface carrying the
//! composed curves (Lasser 1991, Theorem 1: a degree-N curve in the domain of a degree-(l, m)
//! surface is a Bézier curve of degree (l+m)·N on it).
//!
//! [`EditorApp::show`] draws one frame into any [`egui::Ui`]; the eframe window and the
//! egui_kittest tests (no GPU) both call it.

mod about;
pub mod command;
pub mod dl_view;
mod domain;
mod edit;
mod files;
pub mod gpu;
mod inspector;
mod learn;
mod menu;
mod run;
mod triangles;
mod unsaved;
mod view3d;
#[cfg(target_arch = "wasm32")]
mod web;
pub mod workspace;

pub use crate::picture::derived::{ComposedCurve, Derived};
pub use dl_view::{
    DlInteraction, DlResponse, DlView, Navigation, PlaneNav, ScreenProjector, orbit_camera,
};
pub use domain::DomainMap;
pub use edit::{DONE, EditError};
pub use files::{Autosave, ExportView, FileDialog, FileDialogKind, default_folder, examples};
pub use learn::{LearnState, Progress};
pub use triangles::{
    ActiveTriangulation, CtHandle, Example, HandleKind, ReportEntry, ReportView, TEST_FUNCTIONS,
    Tool, TrianglesState, TrianglesWorkspace,
};
pub use unsaved::Replacement;

use crate::document::{Document, Theme};
use crate::history::History;
use eframe::egui;
use std::path::PathBuf;
use std::time::Duration;

/// How the editor starts.
#[derive(Debug, Clone, Default)]
pub struct EditorOptions {
    /// A scene to open instead of the built-in example.
    pub open: Option<PathBuf>,
    /// A lesson to start, with the step to show (1-based).
    pub lesson: Option<(PathBuf, usize)>,
    /// Close after this many frames (smoke tests); also read from `BLOSSOM_SMOKE_FRAMES`.
    pub smoke_frames: Option<u64>,
}

/// Self-closing runs for CI and screenshots.
///
/// `BLOSSOM_SMOKE_FRAMES=N` (or `--smoke-frames N`) renders N frames, prints
/// `smoke run: rendered N frames on <adapter>` on stderr and closes the window.
/// `BLOSSOM_SCREENSHOT=out.png` additionally saves a screenshot of the last frame (egui's
/// `ViewportCommand::Screenshot`) and closes once it is written.
#[derive(Debug)]
pub struct SmokeControl {
    frames: Option<u64>,
    screenshot: Option<PathBuf>,
    frame: u64,
    requested: bool,
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl SmokeControl {
    /// No smoke run: the window stays open.
    pub fn none() -> Self {
        SmokeControl {
            frames: None,
            screenshot: None,
            frame: 0,
            requested: false,
            done: Default::default(),
        }
    }

    /// From the options and the environment.
    pub fn from_env(frames: Option<u64>) -> Self {
        let frames = frames.or_else(|| {
            std::env::var("BLOSSOM_SMOKE_FRAMES")
                .ok()
                .and_then(|s| s.trim().parse().ok())
        });
        let screenshot = std::env::var_os("BLOSSOM_SCREENSHOT").map(PathBuf::from);
        let frames = frames.or(screenshot.as_ref().map(|_| 20));
        SmokeControl {
            frames,
            screenshot,
            ..SmokeControl::none()
        }
    }

    /// Whether this is a self-closing run (no autosave, no recovery prompt).
    pub fn active(&self) -> bool {
        self.frames.is_some()
    }

    /// Call once per frame.
    pub fn tick(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        use std::sync::atomic::Ordering;
        let Some(n) = self.frames else { return };
        self.frame += 1;
        ctx.request_repaint();
        if self.frame < n {
            return;
        }
        let adapter = frame
            .wgpu_render_state()
            .map(|rs| {
                let info = rs.adapter.get_info();
                format!("{} ({:?})", info.name, info.backend)
            })
            .unwrap_or_else(|| "no wgpu adapter".into());
        match &self.screenshot {
            Some(path) if !self.requested => {
                self.requested = true;
                let path = path.clone();
                let done = self.done.clone();
                ctx.request_screenshot(move |image| {
                    let size = image.size;
                    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                    let saved = tiny_skia::IntSize::from_wh(size[0] as u32, size[1] as u32)
                        .and_then(|s| tiny_skia::Pixmap::from_vec(bytes, s))
                        .map(|p| p.save_png(&path));
                    match saved {
                        Some(Ok(())) => {
                            eprintln!("smoke run: screenshot saved to {}", path.display())
                        }
                        _ => eprintln!(
                            "smoke run: could not save the screenshot to {}",
                            path.display()
                        ),
                    }
                    done.store(true, Ordering::SeqCst);
                });
            }
            Some(_) if !self.done.load(Ordering::SeqCst) && self.frame < n + 120 => {}
            _ => {
                eprintln!("smoke run: rendered {} frames on {adapter}", self.frame);
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                self.frames = None;
            }
        }
    }
}

/// Opens the editor window and runs until it is closed.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_editor(opts: EditorOptions) -> Result<(), eframe::Error> {
    let smoke = SmokeControl::from_env(opts.smoke_frames);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("Blossom"),
        renderer: eframe::Renderer::Wgpu,
        // The 3-D views draw meshes through a wgpu paint callback (gui::gpu) that needs a
        // depth buffer in egui's render pass; MSAA smooths its edges.
        depth_buffer: gpu::DEPTH_BITS,
        multisampling: gpu::MSAA,
        ..Default::default()
    };
    eframe::run_native(
        "Blossom",
        native,
        Box::new(move |cc| {
            let autosave = if smoke.active() {
                None
            } else {
                Some(Autosave::default_location())
            };
            let mut app = EditorApp::new(autosave);
            if let Some(path) = &opts.open {
                app.open_path(path.clone());
            }
            if let Some((path, step)) = &opts.lesson {
                match crate::lesson::load(path) {
                    Ok(l) => {
                        app.start_lesson(l);
                        for _ in 1..*step {
                            app.lesson_next();
                        }
                    }
                    Err(e) => app.error(e.0),
                }
            }
            app.smoke = smoke;
            // BLOSSOM_NO_GPU=1 keeps the painter path (for comparisons).
            if std::env::var_os("BLOSSOM_NO_GPU").is_none() {
                app.gpu = gpu::init(cc.wgpu_render_state.as_ref());
            }
            Ok(Box::new(app))
        }),
    )
}

/// What is selected in the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// Control point `point` of domain curve `curve`.
    CurvePoint {
        /// Index into `Document::curves`.
        curve: usize,
        /// Control point index.
        point: usize,
    },
    /// Control point `point` of surface `surface`.
    SurfacePoint {
        /// Index into `Document::surfaces`.
        surface: usize,
        /// Control point index (row-major, docs/FORMATS.md §3.1).
        point: usize,
    },
}

/// A status line message.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The text.
    pub text: String,
    /// An error (shown in red) or information.
    pub error: bool,
}

/// A measured time in milliseconds as the inspector and the status bar show it, with
/// `decimals` decimals. The browser's clock advances in steps of 0.1 ms (timer coarsening),
/// so a shorter computation measures 0 there; it reads "< 0.1 ms", not as a time of zero.
pub(crate) fn ms_text(ms: f64, decimals: usize) -> String {
    if ms > 0.0 {
        format!("{ms:.decimals$} ms")
    } else {
        "< 0.1 ms".into()
    }
}

/// How long an information message stays in the status bar; errors stay until the next
/// message replaces them (or the user dismisses them).
pub const INFO_SECONDS: f64 = 6.0;

/// The editor's state.
#[derive(Debug)]
pub struct EditorApp {
    /// The document being edited.
    pub doc: Document,
    /// Undo/redo: changed only by the edit path (`edit`), read with [`EditorApp::history`].
    history: History,
    /// Where the document was opened from / saved to.
    pub path: Option<PathBuf>,
    /// For an untitled scene opened from a file (an example, an import, an upload): that
    /// file's name without its extension, which Save As and Export suggest.
    pub untitled_name: Option<String>,
    /// The document as last saved or opened (for the unsaved-changes mark).
    pub saved: Document,
    /// The selected control point.
    pub selection: Option<Selection>,
    /// The domain curve new points go to.
    pub active_curve: Option<usize>,
    /// The next click in the domain starts a new curve.
    pub new_curve_pending: bool,
    /// Derived results of the document (compositions, tessellations, FFD), cached.
    pub derived: Derived,
    /// An open file dialog (path field, with the system dialog where available).
    pub file_dialog: Option<FileDialog>,
    /// The last status message.
    pub message: Option<Message>,
    /// When the message was set (egui time, seconds), for the expiry of information.
    message_at: Option<f64>,
    /// Autosave and crash recovery (`None` in tests and smoke runs).
    pub autosave: Option<Autosave>,
    /// A recovery file found at start-up, offered to the user.
    pub recovery: Option<(PathBuf, Document)>,
    /// Screen rectangle of the domain view in the last frame (for tests).
    pub domain_rect: Option<egui::Rect>,
    /// Screen rectangle of the 3-D view in the last frame.
    pub view_rect: Option<egui::Rect>,
    /// Show the keyboard shortcuts window.
    pub show_shortcuts: bool,
    /// Show the About window.
    pub show_about: bool,
    /// Show Help ▸ About this scene.
    pub show_scene_about: bool,
    /// Show the status message whole in a window (selectable, copyable).
    pub show_message: bool,
    /// Teaching view state.
    pub teaching: Option<inspector::TeachingState>,
    view3d: view3d::ViewState,
    /// The triangles workspace's state.
    pub triangles: triangles::TrianglesState,
    domain: domain::DomainState,
    smoke: SmokeControl,
    /// Show the control-point-only approximation of FFD instead of the exact one.
    pub show_approx_ffd: bool,
    /// Which view File ▸ Export PNG / SVG writes.
    pub export_view: ExportView,
    /// The wgpu mesh pipeline of the window (`None`: painter only, as in kittest).
    pub gpu: Option<gpu::GpuAvailable>,
    examples: Option<Vec<(String, PathBuf)>>,
    window_title: String,
    /// A replacement of the document waiting for the answer about unsaved changes.
    pending_replacement: Option<Replacement>,
    /// A replacement waiting for Save As to finish.
    after_save: Option<Replacement>,
    /// The user agreed to close with unsaved changes (or saved them).
    quit_confirmed: bool,
    /// A CAD import that left entities out, waiting for the user to agree to open the rest.
    pending_import: Option<(Box<Document>, PathBuf, Vec<String>)>,
    /// The degree limit of File ▸ Export CAD (`None`: exact, whatever the degree).
    pub cad_max_degree: Option<usize>,
    /// Close the window at the end of this frame.
    close_requested: bool,
    /// The document at the start of the pass being drawn ([`EditorApp::redrawn_at_once`]).
    pass_start: Option<Document>,
    /// Help ▸ Learn: the lessons panel and the lesson in progress.
    pub learn: LearnState,
    /// Files built into the program (the browser build's example scenes and lessons), by
    /// path; read instead of the file system where a path matches.
    bundled: Vec<(PathBuf, String)>,
    /// A file chosen in the browser's file picker, picked up by the next frame.
    #[cfg(target_arch = "wasm32")]
    uploaded: web::Uploaded,
    /// The command palette (Ctrl+K) while it is open.
    pub palette: Option<command::PaletteState>,
    /// Keep [`EditorApp::painted`] (tests that compare the window with `blossom render`).
    pub record_painted: bool,
    /// With `record_painted`: the picture each view painted in the last frame,
    /// by view ("3d", "domain", "triangles-3d", "triangles-plane"), without the interaction
    /// overlay and without title and caption.
    pub painted: std::collections::BTreeMap<&'static str, blossom_render::DisplayList>,
}

impl EditorApp {
    /// The editor on the built-in example scene. With `autosave`, a recovery file left by an
    /// unclean exit is offered, and the document is autosaved periodically.
    pub fn new(autosave: Option<Autosave>) -> Self {
        let doc = Document::default_scene();
        let recovery = autosave.as_ref().and_then(Autosave::find_recovery);
        EditorApp {
            saved: doc.clone(),
            doc,
            history: History::new(),
            path: None,
            untitled_name: None,
            selection: None,
            active_curve: Some(0),
            new_curve_pending: false,
            derived: Derived::default(),
            file_dialog: None,
            message: None,
            message_at: None,
            autosave,
            recovery,
            domain_rect: None,
            view_rect: None,
            show_shortcuts: false,
            show_about: false,
            show_scene_about: false,
            show_message: false,
            teaching: None,
            view3d: view3d::ViewState::default(),
            triangles: triangles::TrianglesState::default(),
            domain: domain::DomainState::default(),
            smoke: SmokeControl::none(),
            show_approx_ffd: false,
            export_view: ExportView::default(),
            gpu: None,
            examples: None,
            window_title: String::new(),
            pending_replacement: None,
            after_save: None,
            quit_confirmed: false,
            pending_import: None,
            cad_max_degree: None,
            close_requested: false,
            pass_start: None,
            learn: LearnState::default(),
            bundled: Vec::new(),
            #[cfg(target_arch = "wasm32")]
            uploaded: Default::default(),
            palette: None,
            record_painted: false,
            painted: Default::default(),
        }
    }

    /// The view state of this editor's pictures ([`crate::picture::editor::EditorView`]) in
    /// the colours of `visuals`: the active curve, the FFD approximation switch, the teaching
    /// picture, the 3-D view's pan and zoom of a planar surface, the domain view's pan and
    /// zoom.
    pub fn editor_view(&self, visuals: &egui::Visuals) -> crate::picture::editor::EditorView {
        let domain_square = blossom_render::View::Plane {
            min: blossom::glam::DVec2::ZERO,
            max: blossom::glam::DVec2::ONE,
        };
        crate::picture::editor::EditorView {
            colors: dl_view::view_colors(visuals),
            active_curve: self.active_curve,
            approx_ffd: self.show_approx_ffd,
            teaching: self
                .teaching
                .as_ref()
                .map(|t| t.picture)
                .unwrap_or_else(|| {
                    crate::picture::editor::EditorView::opening(
                        &self.doc,
                        dl_view::view_colors(visuals),
                    )
                    .teaching
                }),
            view3d: self.plane_view_3d(),
            domain: (self.domain.nav != PlaneNav::default())
                .then(|| self.domain.nav.apply(&domain_square)),
        }
    }

    /// Brings the derived results up to date with the document (and the teaching view's
    /// construction with the active curve): what the inspector, status bar and views read.
    pub fn update_derived(&mut self) {
        self.derived.update(&self.doc);
        self.derived.update_teaching(&self.doc, self.active_curve);
    }

    /// Whether this pass is drawn again at once. An edit made in it (a click or drag in a view,
    /// a field, a shortcut) changed the document after the panels had drawn their numbers, so
    /// the pass is discarded and run again, and inspector, status bar and views never show
    /// different states in one painted frame (a camera move changes no number). A view asks
    /// after its interaction and leaves out its painting then, which the pass run again does.
    fn redrawn_at_once(&self, ctx: &egui::Context) -> bool {
        if self
            .pass_start
            .as_ref()
            .is_some_and(|d| self.doc.differs_beyond_camera(d))
        {
            ctx.request_discard("the document changed during the pass");
        }
        ctx.will_discard()
    }

    /// Keeps `list` as what view `name` painted (with [`EditorApp::record_painted`]).
    fn record_painted(&mut self, name: &'static str, list: &blossom_render::DisplayList) {
        if self.record_painted {
            self.painted.insert(name, list.clone());
        }
    }

    /// Whether the document differs from the saved one (the camera alone does not count).
    pub fn dirty(&self) -> bool {
        self.doc.differs_beyond_camera(&self.saved)
    }

    /// Sets an information message in the status bar.
    pub fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: false,
        });
        self.message_at = None;
    }

    /// Sets an error message in the status bar.
    pub fn error(&mut self, text: impl Into<String>) {
        self.message = Some(Message {
            text: text.into(),
            error: true,
        });
        self.message_at = None;
    }

    /// Replaces the document (New, Open, an example, recovery): clears history and selection.
    pub fn set_document(&mut self, doc: Document, path: Option<PathBuf>) {
        self.saved = doc.clone();
        self.doc = doc;
        self.path = path;
        self.untitled_name = None;
        self.history.clear();
        self.selection = None;
        self.active_curve = if self.doc.curves.is_empty() {
            None
        } else {
            Some(0)
        };
        self.new_curve_pending = false;
        self.teaching = None;
        self.domain.nav = dl_view::PlaneNav::default();
    }

    /// Opens a scene file (asking first about unsaved changes); errors go to the status bar
    /// (and the file dialog stays usable). `true` when the file was read.
    pub fn open_path(&mut self, path: PathBuf) -> bool {
        self.open_path_as(path, true)
    }

    /// Gives the editor a built-in set of files (path, text) — the example scenes under
    /// `assets/` and the lessons under `assets/lessons/` — for a build without a file system
    /// (the browser). The Examples menu and the Learn panel then list these, and opening one
    /// of their paths reads its text.
    pub fn provide_files(&mut self, files: Vec<(PathBuf, String)>) {
        self.bundled = files;
        self.examples = None;
        self.learn.forget_lessons();
    }

    /// The text of a built-in file ([`EditorApp::provide_files`]) at `path`.
    pub fn bundled_text(&self, path: &std::path::Path) -> Option<&str> {
        let want = crate::lesson::normalize(path);
        self.bundled
            .iter()
            .find(|(p, _)| crate::lesson::normalize(p) == want)
            .map(|(_, t)| t.as_str())
    }

    /// Opens `doc` (read elsewhere: fetched by the web page, uploaded) as an untitled scene
    /// named `name`, asking first about unsaved changes.
    pub fn open_document(&mut self, doc: Document, name: String) {
        self.replace_document(Replacement::Open {
            doc: Box::new(doc),
            path: PathBuf::from(name),
            keep_path: false,
        });
    }

    /// Opens a scene file given as bytes (dropped or uploaded in the browser) as an untitled
    /// scene; a file that does not read is an error naming it, and nothing is replaced.
    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) {
        let doc = std::str::from_utf8(bytes)
            .map_err(|_| "not a text file".to_string())
            .and_then(|t| Document::from_json(t).map_err(|e| e.to_string()));
        match doc {
            Ok(doc) => self.open_document(doc, name.to_string()),
            Err(e) => self.error(format!("could not open {name}: {e}")),
        }
    }

    /// Opens a built-in example as an untitled copy, so that Save never writes into the
    /// examples folder (asking first about unsaved changes).
    pub fn open_example(&mut self, path: PathBuf) -> bool {
        self.open_path_as(path, false)
    }

    fn open_path_as(&mut self, path: PathBuf, keep_path: bool) -> bool {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if matches!(
            ext.as_deref(),
            Some("step" | "stp" | "igs" | "iges" | "bpt")
        ) {
            return self.import_cad(path);
        }
        let read = match self.bundled_text(&path) {
            Some(text) => Document::from_json(text),
            None => Document::load(&path),
        };
        match read {
            Ok(doc) => {
                self.replace_document(Replacement::Open {
                    doc: Box::new(doc),
                    path,
                    keep_path,
                });
                true
            }
            Err(e) => {
                self.error(format!("could not open: {e}"));
                false
            }
        }
    }

    /// Imports the B-spline surfaces of a STEP or IGES file, or the patches of a Newell
    /// `.bpt` file, as a new untitled scene (asking first about unsaved changes). Entities that
    /// are not imported are named in the status bar; a file that cannot be read replaces
    /// nothing.
    pub fn import_cad(&mut self, path: PathBuf) -> bool {
        match crate::cad::import::import_file(&path) {
            Ok(imp) if imp.notes.is_empty() => {
                self.replace_document(Replacement::Open {
                    doc: Box::new(imp.document),
                    path,
                    keep_path: false,
                });
                true
            }
            Ok(imp) => {
                // Some entities cannot be imported: ask before opening the rest.
                self.pending_import = Some((Box::new(imp.document), path, imp.notes));
                true
            }
            Err(e) => {
                self.error(format!("could not import: {e}"));
                false
            }
        }
    }

    /// Saves to `path` (atomically); remembers the path on success.
    pub fn save_to(&mut self, path: PathBuf) -> bool {
        match self.doc.save(&path) {
            Ok(()) => {
                self.info(format!("saved {}", path.display()));
                self.saved = self.doc.clone();
                self.path = Some(path);
                true
            }
            Err(e) => {
                self.error(format!("could not save: {e}"));
                false
            }
        }
    }

    /// Undo (Ctrl+Z). A gesture in progress is ended (validated) first; when it cannot be
    /// kept, its end restored the document and nothing more is undone.
    pub fn undo(&mut self) {
        if self.gesture_in_progress() && self.try_end_gesture_shown().is_none() {
            return;
        }
        if self.history.undo(&mut self.doc) {
            self.fix_selection();
            self.info("undone");
        }
    }

    /// Redo (Ctrl+Shift+Z, Ctrl+Y).
    pub fn redo(&mut self) {
        if self.gesture_in_progress() && self.try_end_gesture_shown().is_none() {
            return;
        }
        if self.history.redo(&mut self.doc) {
            self.fix_selection();
            self.info("redone");
        }
    }

    /// Ends the gesture in progress; `None` (the error shown) when it was not kept.
    fn try_end_gesture_shown(&mut self) -> Option<bool> {
        match self.try_end_gesture(|_| edit::DONE) {
            Ok(changed) => Some(changed),
            Err(e) => {
                self.error(e.to_string());
                None
            }
        }
    }

    /// Drops a selection or active curve that no longer exists.
    fn fix_selection(&mut self) {
        let doc = &self.doc;
        let valid = |s: &Selection| match *s {
            Selection::CurvePoint { curve, point } => {
                doc.curve_net(curve).is_some_and(|c| point < c.points.len())
            }
            Selection::SurfacePoint { surface, point } => doc
                .surface_control(surface)
                .is_some_and(|s| point < s.points.len()),
        };
        if !self.selection.as_ref().is_some_and(valid) {
            self.selection = None;
        }
        if self
            .active_curve
            .is_some_and(|c| c >= self.doc.curves.len())
        {
            self.active_curve = self.doc.curves.len().checked_sub(1);
        }
    }

    /// Deletes the selected control point (a curve left without points is removed); one undo
    /// step.
    pub fn delete_selected(&mut self) {
        let Some(Selection::CurvePoint { curve, point }) = self.selection else {
            if self.selection.is_some() {
                self.info("surface control points cannot be deleted; change the degree instead");
            }
            return;
        };
        let Some(mut net) = self.doc.curve_net(curve) else {
            return;
        };
        let mut removed = false;
        let kept = self.edit("delete the point", |app| {
            net.points.remove(point);
            if let Some(w) = &mut net.weights {
                w.remove(point);
            }
            if net.points.is_empty() {
                app.doc.curves.remove(curve);
                app.selection = None;
                removed = true;
            } else {
                app.doc.set_curve_net(curve, &net);
                app.selection = Some(Selection::CurvePoint {
                    curve,
                    point: point.min(net.points.len() - 1),
                });
            }
            edit::DONE
        });
        if kept && removed {
            self.info("curve deleted");
        }
    }

    /// Draws one frame of the editor into `ui` (the whole window).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        install_symbols_font(&ctx);
        ctx.set_theme(match self.doc.view.theme {
            Theme::Dark => egui::Theme::Dark,
            Theme::Light => egui::Theme::Light,
        });
        // Derived results (composed curves, tessellations) of the document as it is at the
        // start of the pass: the inspector and status bar, drawn first, show these numbers.
        self.update_derived();
        self.pass_start = Some(self.doc.clone());
        self.handle_shortcuts(&ctx);
        egui::Panel::top("menu_bar").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("status_bar").show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("inspector")
            .default_size(330.0)
            .resizable(true)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.inspector(ui));
            });
        if self.learn.open {
            egui::Panel::right("learn")
                .default_size(330.0)
                .resizable(true)
                .show(ui, |ui| self.learn_panel(ui));
        }
        egui::CentralPanel::default().show(ui, |ui| {
            workspace::of(self.doc.view.workspace).views(self, ui)
        });
        self.windows(&ctx);
        // A scene or CAD file dropped onto the window opens (asking about unsaved changes); in
        // the browser a dropped file comes as bytes.
        let dropped = ctx.input(|i| i.raw.dropped_files.first().cloned());
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(f) = dropped {
            self.open_path(f.path().to_path_buf());
        }
        #[cfg(target_arch = "wasm32")]
        if let Some(f) = dropped {
            web::read_dropped(f, self.uploaded.clone());
        }
        #[cfg(target_arch = "wasm32")]
        {
            if let Some((name, bytes)) = self.uploaded.take(&ctx) {
                self.open_bytes(&name, &bytes);
            }
        }
        self.unsaved_dialog(&ctx);
        // Closing the window with unsaved changes asks first.
        if ctx.input(|i| i.viewport().close_requested()) && !self.quit_confirmed && self.dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.replace_document(Replacement::Quit);
        }
        if std::mem::take(&mut self.close_requested) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        // Inspector edits (drag values, text fields) end when the pointer is released and no
        // field has keyboard focus: that makes one undo step.
        if self.gesture_in_progress()
            && !ctx.input(|i| i.pointer.any_down())
            && !ctx.egui_wants_keyboard_input()
        {
            self.end_gesture();
        }
        // An edit in this pass changed the document: the pass runs again at once.
        self.redrawn_at_once(&ctx);
        let dirty = self.dirty();
        if let Some(a) = &mut self.autosave {
            if let Err(e) = a.tick(&self.doc, dirty) {
                self.message = Some(Message {
                    text: format!("autosave failed: {e}"),
                    error: true,
                });
            }
            ctx.request_repaint_after(Duration::from_secs(5));
        }
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.smoke.tick(ui.ctx(), frame);
        let title = format!(
            "Blossom — {}{}",
            self.path
                .as_ref()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| {
                    if self.doc.title.is_empty() {
                        "untitled".into()
                    } else {
                        self.doc.title.clone()
                    }
                }),
            if self.dirty() { " •" } else { "" }
        );
        if title != self.window_title {
            ui.ctx()
                .send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.window_title = title;
        }
        self.show(ui);
    }

    fn on_exit(&mut self) {
        // A clean exit: no recovery offer next time.
        if let Some(a) = &self.autosave {
            a.remove();
        }
    }
}

/// Adds the picture module's symbols font (`blossom_render::text::SYMBOLS_FONT_BYTES`: the
/// modifier letters of Cʳ and Sₙʳ, arrows, set symbols, ■ and ○) to egui's fonts as the last
/// fallback of both families, once per context (it takes effect from the next frame), so the
/// window draws the same characters as the exported pictures.
pub fn install_symbols_font(ctx: &egui::Context) {
    let id = egui::Id::unique("blossom_symbols_font");
    if ctx.data(|d| d.get_temp::<bool>(id)).unwrap_or(false) {
        return;
    }
    let mut fonts = egui::FontDefinitions::default();
    fonts.font_data.insert(
        "blossom-symbols".into(),
        std::sync::Arc::new(egui::FontData::from_static(
            blossom_render::text::SYMBOLS_FONT_BYTES,
        )),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("blossom-symbols".into());
    }
    ctx.set_fonts(fonts);
    ctx.data_mut(|d| d.insert_temp(id, true));
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_time_below_the_clock_resolution_is_not_shown_as_zero() {
        assert_eq!(super::ms_text(0.0, 3), "< 0.1 ms");
        assert_eq!(super::ms_text(0.0213, 3), "0.021 ms");
        assert_eq!(super::ms_text(12.345, 2), "12.35 ms");
    }
}
