//! What the fuzz targets check, in one place: an error is one line of text, and a document
//! that loads saves and loads back to itself.

use blossom_app::document::Document;
use blossom_app::picture::scene::Scene;

/// Fails unless the error's message is one non-empty line (what the command line, the status
/// bar and the browser show).
pub fn assert_one_line(e: &dyn std::fmt::Display) {
    let m = e.to_string();
    assert!(
        !m.trim().is_empty() && !m.contains('\n'),
        "not one line: {m:?}"
    );
}

/// The document loader on `text`: a one-line error, or a scene whose document saves and
/// loads again to the same document.
pub fn check_document(text: &str) {
    match Scene::from_json(text) {
        Ok(scene) => {
            let again =
                Document::from_json(&scene.document.to_json()).expect("a saved document loads");
            assert_eq!(again, scene.document, "save/load changed the document");
        }
        Err(e) => assert_one_line(&e),
    }
}
