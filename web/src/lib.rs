//! The Blossom editor in the browser: the same [`blossom_app::gui::EditorApp`] as the desktop
//! window, started by eframe's web runner on the page's canvas and drawn by wgpu: on WebGPU
//! where the browser gives the page an adapter, else on WebGL2 through wgpu's GL back end
//! (every current browser has it; `&renderer=webgl2` in the address asks for it alone).
//!
//! The page's address chooses the scene: `#scene=NAME` fetches `assets/NAME.json` from the
//! site and opens it as an untitled copy, and `&workspace=composition|ffd|triangles` picks the
//! workspace; `#lesson=02` (or the lesson's whole file name) starts that lesson in the Learn
//! panel. `window.blossom.document()` returns the open document as JSON text and
//! `window.blossom.open(name, text)` opens a file as a drop would and
//! `window.blossom.download(name)` saves or exports as File ▸ Save As / Export would, and
//! `window.blossom.busy()` says whether the exact dimension is being computed,
//! `window.blossom.renderer()` which graphics interface draws the page, and
//! `window.blossom.capture()` with `captured()` read the drawn frame back as PNG bytes (for
//! tests and for scripts on the page). Autosave goes to the browser's local storage, with the
//! same recovery offer on the next visit.

use address::{Address, Renderer, parse_hash};
use blossom_app::document::{Document, Workspace};
use blossom_app::gui::{Autosave, EditorApp};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

mod address;

mod bundle {
    include!(concat!(env!("OUT_DIR"), "/bundle.rs"));
}

thread_local! {
    /// The document as last shown, as JSON (what `window.blossom.document()` returns).
    static DOCUMENT: RefCell<String> = const { RefCell::new(String::new()) };
    /// The status message shown (what `window.blossom.message()` returns).
    static MESSAGE: RefCell<String> = const { RefCell::new(String::new()) };
    /// CPU time of the recent frames in milliseconds (eframe's `cpu_usage`: the time spent in
    /// the editor's update and painting, not the GPU's), since the last reset.
    static FRAMES: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
    /// Milliseconds from the page's start to the end of the first frame.
    static FIRST_FRAME_MS: RefCell<Option<f64>> = const { RefCell::new(None) };
    /// A file handed over by `window.blossom.open(name, text)`, opened by the next frame.
    static HANDED: RefCell<Option<(String, String)>> = const { RefCell::new(None) };
    /// A download asked for by `window.blossom.download(name)`, done by the next frame.
    static DOWNLOAD: RefCell<Option<String>> = const { RefCell::new(None) };
    /// Whether the exact dimension was being computed at the last frame.
    static BUSY: RefCell<bool> = const { RefCell::new(false) };
    /// The graphics interface the page draws with ("WebGPU" or "WebGL2"), once it started.
    static RENDERER: RefCell<String> = const { RefCell::new(String::new()) };
    /// A capture of the drawn frame asked for by `window.blossom.capture()`, sent with the
    /// next frame.
    static CAPTURE_ASKED: RefCell<bool> = const { RefCell::new(false) };
    /// The last captured frame as PNG bytes (what `window.blossom.captured()` returns).
    static CAPTURED: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    /// A capture was sent and has not arrived: the page keeps drawing until it does (the
    /// read-back completes in a later frame).
    static CAPTURE_PENDING: RefCell<bool> = const { RefCell::new(false) };
    /// The editor's context, to wake an idle page when a hook hands it work.
    static CONTEXT: RefCell<Option<eframe::egui::Context>> = const { RefCell::new(None) };
}

/// Asks for a frame now (an idle page draws only on input).
fn wake() {
    CONTEXT.with(|c| {
        if let Some(ctx) = c.borrow().as_ref() {
            ctx.request_repaint();
        }
    });
}

/// Whether the exact dimension of the shown space is being computed (in slices between
/// frames: the page keeps drawing meanwhile).
#[wasm_bindgen]
pub fn blossom_busy() -> bool {
    BUSY.with(|b| *b.borrow())
}

/// Downloads the scene or an export of it as the file `name`, as File ▸ Save As and the
/// Export commands do, by its extension: `.json` the scene, `.png`/`.svg` the view,
/// `.step`/`.stp`/`.igs`/`.iges`/`.glb`/`.obj` the exact geometry for CAD, `.gif` the
/// teaching animation. The outcome is in `window.blossom.message()`.
#[wasm_bindgen]
pub fn blossom_download(name: String) {
    DOWNLOAD.with(|d| *d.borrow_mut() = Some(name));
    wake();
}

/// The file action `window.blossom.download` takes for a file name, by its extension.
fn download_kind(name: &str) -> Option<blossom_app::gui::FileDialogKind> {
    use blossom_app::gui::FileDialogKind as K;
    let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
    Some(match ext.as_str() {
        "json" => K::SaveAs,
        "png" => K::ExportPng,
        "svg" => K::ExportSvg,
        "step" | "stp" | "igs" | "iges" | "glb" | "obj" => K::ExportCad,
        "gif" => K::ExportAnimation(blossom_app::picture::animation::Animation::Teaching),
        _ => return None,
    })
}

/// The status-bar message (errors included), empty when there is none.
#[wasm_bindgen]
pub fn blossom_message() -> String {
    MESSAGE.with(|m| m.borrow().clone())
}

/// Milliseconds from the page's start (`performance.now()` origin) to the end of the first
/// drawn frame; negative until then.
#[wasm_bindgen]
pub fn blossom_first_frame_ms() -> f64 {
    FIRST_FRAME_MS.with(|f| f.borrow().unwrap_or(-1.0))
}

/// The CPU frame times since the last [`blossom_frames_reset`], as JSON
/// `{"frames": n, "median_ms": m, "max_ms": x}`.
#[wasm_bindgen]
pub fn blossom_frames() -> String {
    FRAMES.with(|f| {
        let mut v = f.borrow().clone();
        v.sort_by(|a, b| a.total_cmp(b));
        let median = v.get(v.len() / 2).copied().unwrap_or(0.0);
        let max = v.last().copied().unwrap_or(0.0);
        format!(
            "{{\"frames\": {}, \"median_ms\": {median}, \"max_ms\": {max}}}",
            v.len()
        )
    })
}

/// Starts a new measurement of frame times.
#[wasm_bindgen]
pub fn blossom_frames_reset() {
    FRAMES.with(|f| f.borrow_mut().clear());
}

/// Opens `text` as the file `name`, as a dropped or uploaded file would be (a bad file shows
/// its error and leaves the document as it was).
#[wasm_bindgen]
pub fn blossom_open(name: String, text: String) {
    HANDED.with(|h| *h.borrow_mut() = Some((name, text)));
    wake();
}

/// The graphics interface the page draws with: "WebGPU" or "WebGL2" (empty until the editor
/// started).
#[wasm_bindgen]
pub fn blossom_renderer() -> String {
    RENDERER.with(|r| r.borrow().clone())
}

/// Asks for a capture of the next drawn frame, read back from the GPU by egui: the pixels the
/// editor drew, on WebGPU as on WebGL2 (for tests that compare the two).
/// [`blossom_captured`] returns it once it is taken.
#[wasm_bindgen]
pub fn blossom_capture() {
    CAPTURED.with(|c| c.borrow_mut().clear());
    CAPTURE_ASKED.with(|a| *a.borrow_mut() = true);
    wake();
}

/// The frame captured after [`blossom_capture`] as PNG bytes; empty until it is taken.
#[wasm_bindgen]
pub fn blossom_captured() -> Vec<u8> {
    CAPTURED.with(|c| c.borrow().clone())
}

/// The open document as JSON.
#[wasm_bindgen]
pub fn blossom_document() -> String {
    DOCUMENT.with(|d| d.borrow().clone())
}

impl Renderer {
    /// The wgpu back ends to try: WebGPU first where it is asked for (wgpu leaves it out
    /// when the browser has no adapter for the page), then WebGL2 through the GL back end.
    fn backends(self) -> eframe::wgpu::Backends {
        match self {
            Renderer::WebGpu => eframe::wgpu::Backends::BROWSER_WEBGPU | eframe::wgpu::Backends::GL,
            Renderer::WebGl2 => eframe::wgpu::Backends::GL,
        }
    }
}

/// A scene fetched from the site: its name and text, or the error.
type Fetched = Rc<RefCell<Option<(String, Result<String, String>)>>>;

struct WebApp {
    app: EditorApp,
    fetched: Fetched,
    workspace: Option<Workspace>,
    /// A scene of the address is still being fetched.
    fetching: bool,
    last: Option<Document>,
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut eframe::egui::Ui, frame: &mut eframe::Frame) {
        CONTEXT.with(|c| {
            if c.borrow().is_none() {
                *c.borrow_mut() = Some(ui.ctx().clone());
            }
        });
        let arrived = self.fetched.borrow_mut().take();
        if let Some((name, text)) = arrived {
            self.fetching = false;
            match text.and_then(|t| Document::from_json(&t).map_err(|e| e.to_string())) {
                Ok(mut doc) => {
                    if let Some(w) = self.workspace {
                        doc.view.workspace = w;
                    }
                    self.app.open_document(doc, format!("{name}.json"));
                }
                Err(e) => self.app.error(format!("could not open {name}: {e}")),
            }
        }
        if let Some((name, text)) = HANDED.with(|h| h.borrow_mut().take()) {
            self.app.open_bytes(&name, text.as_bytes());
        }
        if let Some(name) = DOWNLOAD.with(|d| d.borrow_mut().take()) {
            match download_kind(&name) {
                Some(kind) => {
                    self.app.file_action(kind, std::path::PathBuf::from(&name));
                }
                None => self.app.error(format!(
                    "{name}: download a .json, .png, .svg, .step, .igs, .glb, .obj or .gif file"
                )),
            }
        }
        self.app.ui(ui, frame);
        if CAPTURE_ASKED.with(|a| std::mem::take(&mut *a.borrow_mut())) {
            CAPTURE_PENDING.with(|p| *p.borrow_mut() = true);
            ui.ctx().request_screenshot(|image| {
                let [w, h] = image.size;
                let bytes = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                let png = blossom_render::RgbaImage::from_raw(w as u32, h as u32, bytes)
                    .and_then(|i| i.encode_png().ok())
                    .unwrap_or_default();
                CAPTURED.with(|c| *c.borrow_mut() = png);
                CAPTURE_PENDING.with(|p| *p.borrow_mut() = false);
            });
        }
        if CAPTURE_PENDING.with(|p| *p.borrow()) {
            ui.ctx().request_repaint();
        }
        // Keep repainting while a scene is being fetched.
        if self.fetching {
            ui.ctx().request_repaint();
        }
        let text = self
            .app
            .message
            .as_ref()
            .map(|m| m.text.clone())
            .unwrap_or_default();
        MESSAGE.with(|m| *m.borrow_mut() = text);
        BUSY.with(|b| *b.borrow_mut() = self.app.triangles.report_busy());
        if let Some(cpu) = frame.info().cpu_usage {
            FRAMES.with(|f| {
                let mut f = f.borrow_mut();
                if f.len() < 100_000 {
                    f.push(cpu * 1000.0);
                }
            });
        }
        FIRST_FRAME_MS.with(|f| {
            if f.borrow().is_none() {
                let now = web_sys::window()
                    .and_then(|w| w.performance())
                    .map(|p| p.now());
                *f.borrow_mut() = now;
            }
        });
        if self.last.as_ref() != Some(&self.app.doc) {
            let json = self.app.doc.to_json();
            DOCUMENT.with(|d| *d.borrow_mut() = json);
            self.last = Some(self.app.doc.clone());
        }
    }
}

async fn fetch_text(url: &str) -> Result<String, String> {
    let window = web_sys::window().ok_or("no window")?;
    let resp = wasm_bindgen_futures::JsFuture::from(window.fetch_with_str(url))
        .await
        .map_err(|e| format!("{e:?}"))?;
    let resp: web_sys::Response = resp.dyn_into().map_err(|_| "not a response")?;
    if !resp.ok() {
        return Err(format!("{url}: HTTP {}", resp.status()));
    }
    let text = wasm_bindgen_futures::JsFuture::from(resp.text().map_err(|e| format!("{e:?}"))?)
        .await
        .map_err(|e| format!("{e:?}"))?;
    text.as_string().ok_or_else(|| format!("{url} is not text"))
}

/// Starts the editor on the page's `blossom_canvas`.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&format!("Blossom panicked: {info}").into());
    }));
    // Warnings and errors of eframe, egui and wgpu go to the browser's console.
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    wasm_bindgen_futures::spawn_local(async {
        let window = web_sys::window().expect("a browser window");
        let document = window.document().expect("a document");
        let canvas = document
            .get_element_by_id("blossom_canvas")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            .expect("the page has a canvas with id blossom_canvas");
        let hash = window.location().hash().unwrap_or_default();
        let address = parse_hash(&hash);
        let fetched: Fetched = Rc::new(RefCell::new(None));
        let fetching = matches!(&address, Ok(Address { scene: Some(_), .. }));
        if let Ok(Address {
            scene: Some(name), ..
        }) = &address
        {
            let (name, slot) = (name.clone(), fetched.clone());
            wasm_bindgen_futures::spawn_local(async move {
                let text = fetch_text(&format!("assets/{name}.json")).await;
                *slot.borrow_mut() = Some((name, text));
            });
        }
        let mut options = eframe::WebOptions {
            depth_buffer: blossom_app::gui::gpu::DEPTH_BITS,
            ..Default::default()
        };
        // WebGPU where the browser has it, else WebGL2 (every current browser has that);
        // `&renderer=webgl2` asks for WebGL2 alone.
        let renderer = address.as_ref().map(|a| a.renderer).unwrap_or_default();
        if let eframe::egui_wgpu::WgpuSetup::CreateNew(c) = &mut options.wgpu_options.wgpu_setup {
            c.instance_descriptor.backends = renderer.backends();
        }
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    let mut app = EditorApp::new(Some(Autosave::default_location()));
                    // The example scenes and lessons, built into the page.
                    app.provide_files(
                        bundle::FILES
                            .iter()
                            .map(|(p, t)| (std::path::PathBuf::from(p), t.to_string()))
                            .collect(),
                    );
                    if let Some(rs) = cc.wgpu_render_state.as_ref() {
                        let name = match rs.adapter.get_info().backend {
                            eframe::wgpu::Backend::BrowserWebGpu => "WebGPU",
                            _ => "WebGL2",
                        };
                        RENDERER.with(|r| *r.borrow_mut() = name.to_string());
                    }
                    // The canvas is drawn without multisampling.
                    app.gpu =
                        blossom_app::gui::gpu::init_with_samples(cc.wgpu_render_state.as_ref(), 1);
                    let mut workspace = None;
                    match address {
                        Ok(a) => {
                            if let Some(l) = &a.lesson
                                && !app.start_shipped_lesson(l)
                            {
                                app.error(format!("there is no lesson \"{l}\""));
                            }
                            workspace = a.workspace;
                            if let (Some(w), None) = (a.workspace, &a.scene) {
                                app.doc.view.workspace = w;
                                app.saved.view.workspace = w;
                            }
                        }
                        Err(e) => app.error(e),
                    }
                    Ok(Box::new(WebApp {
                        app,
                        fetched,
                        workspace,
                        fetching,
                        last: None,
                    }))
                }),
            )
            .await;
        if let Some(loading) = document.get_element_by_id("loading") {
            loading.remove();
        }
        if let Err(e) = started {
            web_sys::console::error_1(&e);
        }
    });
}
