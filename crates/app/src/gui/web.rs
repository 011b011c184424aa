//! The browser's side of files (the `wasm32` build): a scene is opened through the page's
//! file picker (rfd's asynchronous dialog, an `<input type=file>`) or dropped onto the page,
//! and Save and Export download the file instead of writing it.

use eframe::egui;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;

/// A file the user chose in the browser: its name and bytes, picked up by the next frame.
/// Files are read asynchronously, after the frame that asked for them; delivering one asks
/// egui for that next frame, which an idle page would otherwise draw only at the next input
/// event.
#[derive(Debug, Clone, Default)]
pub struct Uploaded {
    file: Rc<RefCell<Option<(String, Vec<u8>)>>>,
    repaint: Rc<RefCell<Option<egui::Context>>>,
}

impl Uploaded {
    /// Hands over a file that has been read, and wakes the page.
    fn deliver(&self, name: String, bytes: Vec<u8>) {
        *self.file.borrow_mut() = Some((name, bytes));
        if let Some(ctx) = self.repaint.borrow().as_ref() {
            ctx.request_repaint();
        }
    }

    /// The file delivered since the last frame, if any; `ctx` is the context to wake when the
    /// next one arrives.
    pub fn take(&self, ctx: &egui::Context) -> Option<(String, Vec<u8>)> {
        if self.repaint.borrow().is_none() {
            *self.repaint.borrow_mut() = Some(ctx.clone());
        }
        self.file.borrow_mut().take()
    }
}

/// Opens the browser's file picker; the chosen file lands in `slot`.
pub fn pick_file(slot: Uploaded) {
    wasm_bindgen_futures::spawn_local(async move {
        if let Some(h) = rfd::AsyncFileDialog::new()
            .add_filter("Blossom scene", &["json"])
            .pick_file()
            .await
        {
            let bytes = h.read().await;
            slot.deliver(h.file_name(), bytes);
        }
    });
}

/// Reads a file dropped onto the page (browsers read files asynchronously) into `slot`; a
/// file that cannot be read lands there with no bytes, which then opens as an error.
pub fn read_dropped(f: std::sync::Arc<dyn egui::DroppedFile + Send + Sync>, slot: Uploaded) {
    wasm_bindgen_futures::spawn_local(async move {
        let name = f
            .path()
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "the dropped file".into());
        let bytes = f.bytes_async().await.unwrap_or_default();
        slot.deliver(name, bytes);
    });
}

/// Lets the browser download `bytes` as the file `name`.
pub fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), String> {
    let e = |e: wasm_bindgen::JsValue| format!("the browser refused the download: {e:?}");
    let window = web_sys::window().ok_or("no browser window")?;
    let document = window.document().ok_or("no document")?;
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let props = web_sys::BlobPropertyBag::new();
    props.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &props).map_err(e)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(e)?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(e)?
        .dyn_into()
        .map_err(|_| "no anchor element")?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(e)?;
    Ok(())
}

impl super::EditorApp {
    /// File actions in the browser: Open uses the page's file picker; Save As, Export PNG/SVG,
    /// Export CAD and Export animation (GIF or animated PNG) download the file under the name
    /// typed; `None` for the actions that have no
    /// browser form.
    pub(super) fn web_file_action(
        &mut self,
        kind: super::FileDialogKind,
        path: &std::path::Path,
    ) -> Option<bool> {
        use super::FileDialogKind as K;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene.json".into());
        let (bytes, mime) = match kind {
            K::Open => {
                pick_file(self.uploaded.clone());
                return Some(true);
            }
            K::SaveAs => (self.doc.to_json().into_bytes(), "application/json"),
            K::ExportPng | K::ExportSvg => {
                let svg = kind == K::ExportSvg;
                match self.export_bytes(svg) {
                    Ok((b, _, _)) => (b, if svg { "image/svg+xml" } else { "image/png" }),
                    Err(e) => {
                        self.error(format!("could not export: {e}"));
                        return Some(false);
                    }
                }
            }
            K::ExportCad => {
                let opts = self.cad_export_options();
                match crate::cad::export_document_bytes(&self.doc, path, &opts) {
                    Ok((b, summary)) => {
                        let done = super::files::cad_export_message(
                            &format!("downloaded {name}"),
                            &summary,
                        );
                        return Some(self.finish_download(&name, &b, cad_mime(&name), done));
                    }
                    Err(e) => {
                        self.error(format!("could not export {name}: {e}"));
                        return Some(false);
                    }
                }
            }
            K::ExportAnimation(what) => {
                let ext = path
                    .extension()
                    .map(|e| e.to_string_lossy().to_ascii_lowercase())
                    .unwrap_or_default();
                if ext != "gif" && ext != "png" {
                    self.error(format!(
                        "{name}: in the browser an animation is downloaded as .gif or .png \
                         (animated PNG)"
                    ));
                    return Some(false);
                }
                let bytes = self.animation_frames(what).and_then(|f| {
                    crate::picture::animation::encode(
                        &f,
                        &super::files::animation_render_options(),
                        &ext,
                        800,
                    )
                    .map(|b| (b, f.len()))
                });
                match bytes {
                    Ok((b, n)) => {
                        let mime = if ext == "gif" {
                            "image/gif"
                        } else {
                            "image/apng"
                        };
                        let done = format!("downloaded {name} ({n} frames)");
                        return Some(self.finish_download(&name, &b, mime, done));
                    }
                    Err(e) => {
                        self.error(format!("could not export the animation: {e}"));
                        return Some(false);
                    }
                }
            }
        };
        let done = format!("downloaded {name}");
        let ok = self.finish_download(&name, &bytes, mime, done);
        if ok && kind == K::SaveAs {
            self.saved = self.doc.clone();
        }
        Some(ok)
    }

    /// Downloads `bytes` as `name` and says `done` in the status bar (or why not).
    fn finish_download(&mut self, name: &str, bytes: &[u8], mime: &str, done: String) -> bool {
        match download(name, bytes, mime) {
            Ok(()) => {
                self.info(done);
                true
            }
            Err(e) => {
                self.error(e);
                false
            }
        }
    }
}

/// The media type of a CAD file by its extension.
fn cad_mime(name: &str) -> &'static str {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".step") || lower.ends_with(".stp") {
        "model/step"
    } else if lower.ends_with(".igs") || lower.ends_with(".iges") {
        "model/iges"
    } else if lower.ends_with(".glb") {
        "model/gltf-binary"
    } else {
        "text/plain"
    }
}
