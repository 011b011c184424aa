//! The document loader, which every saved file and every autosave goes through: any text must
//! be refused with a one-line message or load and validate, and a document that loads must
//! save and load again to the same document — never panic, hang or take unbounded memory.
//! What a loaded document is drawn into is fuzzed by `document_render` (slower per input).
#![no_main]

use blossom_app::picture::scene::Scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scene = match Scene::from_json(text) {
        Ok(s) => s,
        Err(e) => {
            let m = e.to_string();
            assert!(
                !m.trim().is_empty() && !m.contains('\n'),
                "not one line: {m:?}"
            );
            return;
        }
    };
    let again = blossom_app::document::Document::from_json(&scene.document.to_json())
        .expect("a saved document loads");
    assert_eq!(again, scene.document, "save/load changed the document");
});
