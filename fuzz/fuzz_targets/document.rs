//! The document loader and everything a loaded document feeds without a window: any text must
//! be refused with a one-line message or load, validate, turn into a display list in every
//! view, rasterise and export to SVG — never panic, hang or take unbounded memory.
#![no_main]

use blossom_app::picture::scene::{Scene, SceneOptions, SceneView};
use blossom_render::{RenderOptions, render, to_svg};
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
    // A document that loads saves and loads again to the same document.
    let again = blossom_app::document::Document::from_json(&scene.document.to_json())
        .expect("a saved document loads");
    assert_eq!(again, scene.document, "save/load changed the document");
    let opts = RenderOptions {
        width: 48,
        height: 32,
        titles: true,
    };
    for view in [SceneView::Auto, SceneView::Surface, SceneView::Domain] {
        let list = match scene.display_list(&SceneOptions {
            view,
            ..Default::default()
        }) {
            Ok(l) => l,
            Err(e) => {
                assert!(!e.to_string().contains('\n'), "not one line: {e}");
                continue;
            }
        };
        let _ = render(&list, &opts);
        let _ = to_svg(&list, &opts);
    }
});
