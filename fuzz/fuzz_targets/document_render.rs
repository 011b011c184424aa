//! Everything a loaded document feeds without a window: a document that loads must turn into
//! a display list in every view (or a one-line error), rasterise and export to SVG — never
//! panic, hang or take unbounded memory. The loader alone is the `document` target.
#![no_main]

use blossom_app::picture::scene::{Scene, SceneOptions, SceneView};
use blossom_render::{RenderOptions, render, to_svg};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = Scene::from_json(text) else {
        return;
    };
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
                blossom_fuzz::assert_one_line(&e);
                continue;
            }
        };
        let _ = render(&list, &opts);
        let _ = to_svg(&list, &opts);
    }
});
