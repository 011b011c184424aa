//! The editor and bad files, with egui_kittest (no GPU): opening a bad document
//! shows the loader's message in the status bar and keeps the document exactly as it was; a
//! file from a newer format version is refused, never half-read; a recovery file left by a
//! crash is offered and Enter restores it. (The same recovery with the real window, a real
//! click and `kill -9` is `tests/e2e/autosave_recovery.sh`, run by `.ci/run`.)

use blossom_app::document::Document;
use blossom_app::gui::{Autosave, EditorApp};
use eframe::egui::Key;
mod common;
use common::{harness_with, open_through_the_dialog};
use egui_kittest::kittest::Queryable;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The bad-input corpus of the tests package.
fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad_inputs")
}

#[test]
fn opening_a_bad_file_shows_the_message_and_keeps_the_document() {
    let mut h = harness_with(EditorApp::new(None));
    let before = h.state().doc.clone();
    let undo_before = h.state().history().can_undo();
    let file = corpus().join("doc_path_point_bool.json");
    open_through_the_dialog(&mut h, &file);
    let app = h.state();
    assert_eq!(app.doc, before, "a failed open must not touch the document");
    assert_eq!(app.path, None);
    assert_eq!(app.history().can_undo(), undo_before);
    let m = app.message.as_ref().expect("a message");
    assert!(m.error, "{m:?}");
    assert!(
        m.text
            .contains("surfaces[0].object.points[3][1]: invalid type"),
        "the message names the field: {m:?}"
    );
    assert!(!m.text.contains('\n'), "{m:?}");
    // It is on screen: in the status bar, and whole inside the Open dialog, which stays open.
    assert!(h.state().file_dialog.is_some());
    assert_eq!(
        h.query_all_by_label_contains("surfaces[0].object.points[3][1]")
            .count(),
        2
    );
}

#[test]
fn a_newer_format_version_is_refused_clearly() {
    let mut h = harness_with(EditorApp::new(None));
    let before = h.state().doc.clone();
    open_through_the_dialog(&mut h, &corpus().join("doc_newer_version.json"));
    let app = h.state();
    assert_eq!(app.doc, before);
    let m = app.message.as_ref().expect("a message");
    assert!(
        m.error && m.text.contains("version 7") && m.text.contains("newer Blossom"),
        "{m:?}"
    );
    assert_eq!(
        h.query_all_by_label_contains("open it with a newer Blossom")
            .count(),
        2,
        "in the status bar and in the dialog"
    );
}

#[test]
fn every_bad_document_in_the_corpus_leaves_the_editor_as_it_was() {
    let mut h = harness_with(EditorApp::new(None));
    let before = h.state().doc.clone();
    let mut n = 0;
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("doc_") && n.ends_with(".json"))
        })
        .collect();
    files.sort();
    for file in files {
        assert!(!h.state_mut().open_path(file.clone()), "{file:?} opened");
        h.run();
        let app = h.state();
        assert_eq!(app.doc, before, "{file:?} changed the document");
        assert_eq!(app.path, None, "{file:?}");
        let m = app.message.as_ref().unwrap();
        assert!(m.error && !m.text.contains('\n'), "{file:?}: {m:?}");
        n += 1;
    }
    assert!(n >= 40, "only {n} bad documents");
}

#[test]
fn a_recovery_file_is_offered_and_enter_restores_it() {
    let dir = std::env::temp_dir().join(format!("blossom-robust-recovery-{}", std::process::id()));
    let path = dir.join("state/recovery.json");
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    // The crashed editor's document: the default scene with a fifth curve point.
    let mut crashed = Document::default_scene();
    let mut net = crashed.curve_net(0).unwrap();
    net.points.push(blossom::glam::DVec2::new(0.9, 0.1));
    crashed.set_curve_net(0, &net);
    crashed.save(&path).unwrap();

    let app = EditorApp::new(Some(Autosave::new(path.clone(), Duration::from_secs(3600))));
    let mut h = harness_with(app);
    assert_ne!(
        h.state().doc,
        crashed,
        "nothing is restored before the user says so"
    );
    h.get_by_label_contains("did not exit cleanly");
    h.key_press(Key::Enter);
    h.run();
    let app = h.state();
    assert_eq!(app.doc, crashed, "Enter recovers the autosaved document");
    assert!(app.recovery.is_none());
    assert!(app.doc != app.saved, "the recovered document is unsaved");
    std::fs::remove_dir_all(&dir).unwrap();
}
