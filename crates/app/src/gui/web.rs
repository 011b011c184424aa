//! The browser's side of files (the `wasm32` build): a scene is opened through the page's
//! file picker (rfd's asynchronous dialog, an `<input type=file>`) or dropped onto the page,
//! and Save and Export download the file instead of writing it.

use eframe::egui;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;

/// A file the user chose in the browser: its name and bytes, picked up by the next frame.
pub type Uploaded = Rc<RefCell<Option<(String, Vec<u8>)>>>;

/// Opens the browser's file picker; the chosen file lands in `slot`.
pub fn pick_file(slot: Uploaded) {
    wasm_bindgen_futures::spawn_local(async move {
        if let Some(h) = rfd::AsyncFileDialog::new()
            .add_filter("Blossom scene", &["json"])
            .pick_file()
            .await
        {
            let bytes = h.read().await;
            *slot.borrow_mut() = Some((h.file_name(), bytes));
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
        *slot.borrow_mut() = Some((name, bytes));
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
    /// File actions in the browser: Open uses the page's file picker, Save As and Export
    /// PNG/SVG download the file under the name typed; `None` for the actions that have no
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
            _ => {
                self.error("this export is not available in the browser; use the desktop editor");
                return Some(false);
            }
        };
        match download(&name, &bytes, mime) {
            Ok(()) => {
                if kind == K::SaveAs {
                    self.saved = self.doc.clone();
                }
                self.info(format!("downloaded {name}"));
                Some(true)
            }
            Err(e) => {
                self.error(e);
                Some(false)
            }
        }
    }
}
