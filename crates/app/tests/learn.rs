//! Help ▸ Learn in the editor (egui_kittest, no GPU): lessons start from the menu, steps go
//! forward and back, tasks are checked live and "Show me" solves them as an undoable edit,
//! unsaved work is asked about before a lesson's scene replaces it, and every step of every
//! shipped lesson draws with the interface's fonts.

mod common;

use blossom_app::gui::EditorApp;
use common::{harness, harness_with};
use eframe::egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable;

#[test]
fn a_lesson_starts_from_the_help_menu_and_walks_its_steps() {
    let mut h = harness();
    h.get_by_label("Help").click();
    h.run();
    h.get_by_label("Learn").click();
    h.run();
    assert!(h.state().learn.open);
    h.get_by_label("Figs. 2a–2f: the construction step by step")
        .click();
    h.run();
    assert_eq!(h.state().lesson_step(), Some(0));
    assert!(h.state().doc.title.starts_with("Lasser's Example 1"));
    assert!(
        !h.state().dirty(),
        "a lesson's scene opens as an untitled, unchanged copy"
    );
    for _ in 0..3 {
        h.get_by_label("Next").click();
        h.run();
    }
    assert_eq!(h.state().lesson_step(), Some(3));
    let stage = |h: &egui_kittest::Harness<'_, EditorApp>| {
        h.state().doc.view.teaching.as_ref().map(|t| t.stage)
    };
    assert_eq!(stage(&h), Some(1));
    assert_eq!(h.state_mut().lesson_task_done(), Some(false));
    // The quoted numbers are on screen, computed: 9 blossom values from 16 tuples.
    h.get_by_label_contains("9 blossom values");
    h.get_by_label_contains("16 ordered index tuples");
    h.get_by_label("Show me").click();
    h.run();
    assert_eq!(stage(&h), Some(2));
    assert_eq!(h.state_mut().lesson_task_done(), Some(true));
    h.get_by_label_contains("Done:");
    // Back: the view as it was before step 4.
    h.get_by_label("Back").click();
    h.run();
    assert_eq!(h.state().lesson_step(), Some(2));
    assert_eq!(stage(&h), Some(1));
    // Closing the panel keeps the place; reopening resumes.
    h.get_by_label("Close").click();
    h.run();
    assert!(!h.state().learn.open);
    h.get_by_label("Help").click();
    h.run();
    h.get_by_label("Learn").click();
    h.run();
    assert_eq!(h.state().lesson_step(), Some(2));
    h.get_by_label("Leave lesson").click();
    h.run();
    assert_eq!(h.state().lesson_step(), None);
    // The "Lessons" tab of the menu bar shows and hides the panel.
    h.get_by_label("Lessons").click();
    h.run();
    assert!(!h.state().learn.open);
    h.get_by_label("Lessons").click();
    h.run();
    assert!(h.state().learn.open);
    h.get_by_label_contains("Guided lessons");
}

#[test]
fn show_me_is_one_undoable_edit_and_the_check_follows_the_document() {
    let mut app = EditorApp::new(None);
    app.learn.open = true;
    assert!(app.start_shipped_lesson("01"));
    let mut h = harness_with(app);
    for _ in 0..3 {
        h.get_by_label("Next").click();
        h.run();
    }
    assert_eq!(h.state_mut().lesson_task_done(), Some(false));
    h.get_by_label_contains("not yet");
    h.get_by_label("Show me").click();
    h.run();
    assert_eq!(h.state_mut().lesson_task_done(), Some(true));
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state_mut().lesson_task_done(), Some(false));
}

#[test]
fn a_lesson_asks_before_it_replaces_unsaved_work() {
    let mut app = EditorApp::new(None);
    app.doc.title = "my own work".into();
    app.learn.open = true;
    assert!(app.start_shipped_lesson("02"));
    assert!(app.pending_replacement().is_some());
    let mut h = harness_with(app);
    h.get_by_label("Cancel").click();
    h.run();
    h.run();
    assert_eq!(h.state().doc.title, "my own work");
    assert_eq!(h.state().lesson_step(), None, "the lesson did not start");
}

#[test]
fn every_step_of_every_lesson_draws() {
    // The harness panics on a glyph that the interface's fonts lack: every text is drawn.
    let lessons = blossom_app::lesson::list(&blossom_app::lesson::shipped_dir());
    assert!(lessons.len() >= 12);
    for (path, l) in lessons {
        let l = l.unwrap();
        let mut app = EditorApp::new(None);
        app.learn.open = true;
        app.start_lesson(l.clone());
        let mut h = harness_with(app);
        for k in 0..l.len() {
            assert_eq!(h.state().lesson_step(), Some(k), "{}", path.display());
            h.run();
            if k + 1 < l.len() {
                h.get_by_label("Next").click();
                h.run();
            }
        }
    }
}

fn gif_frames(path: &std::path::Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let mut d = gif::DecodeOptions::new()
        .read_info(std::io::Cursor::new(bytes))
        .unwrap();
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    n
}

#[test]
fn file_export_animation_writes_the_construction_and_the_lesson() {
    use blossom_app::gui::FileDialogKind;
    use blossom_app::picture::animation::Animation;
    let dir = std::env::temp_dir().join(format!("blossom-learn-anim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut h = harness();
    // The menu offers it; the lesson entry waits for a lesson.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export animation").click();
    h.run();
    h.get_by_label("Lasser's construction…");
    // The default scene: a cubic curve on a bicubic surface: stages 0..3, then B_0..B_18.
    let out = dir.join("construction.gif");
    let ok = h.state_mut().file_action(
        FileDialogKind::ExportAnimation(Animation::Teaching),
        out.clone(),
    );
    assert!(ok, "{:?}", h.state().message);
    assert_eq!(gif_frames(&out), 4 + 19);
    let out = dir.join("steps.gif");
    let ok = h.state_mut().file_action(
        FileDialogKind::ExportAnimation(Animation::Lesson),
        out.clone(),
    );
    assert!(!ok, "no lesson in progress");
    assert!(h.state().message.as_ref().unwrap().text.contains("Learn"));
    assert!(h.state_mut().start_shipped_lesson("02"));
    let ok = h.state_mut().file_action(
        FileDialogKind::ExportAnimation(Animation::Lesson),
        out.clone(),
    );
    assert!(ok, "{:?}", h.state().message);
    assert_eq!(gif_frames(&out), 6);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn built_in_files_serve_the_examples_menu_and_the_lessons() {
    // The browser build has no file system: the scenes and lessons come built in, under
    // paths that exist nowhere on disk.
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let mut files = Vec::new();
    for (rel, dir) in [
        ("nowhere/assets", assets.clone()),
        ("nowhere/assets/lessons", assets.join("lessons")),
    ] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "json") {
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                files.push((
                    std::path::PathBuf::from(format!("{rel}/{name}")),
                    std::fs::read_to_string(&p).unwrap(),
                ));
            }
        }
    }
    let mut app = EditorApp::new(None);
    app.provide_files(files);
    let mut h = harness_with(app);
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Examples").click();
    h.run();
    h.get_by_label_contains("(ffd-teapot)").click();
    h.run();
    assert_eq!(h.state().doc.volumes.len(), 1, "{:?}", h.state().message);
    assert!(h.state_mut().start_shipped_lesson("10"));
    h.run();
    assert_eq!(h.state().lesson_step(), Some(0));
    assert!(h.state().doc.title.contains("Morgan"));
}

/// Help ▸ About this scene says where the scene comes from, what it shows and what to try,
/// and starts the lessons built on it; a new, empty scene has nothing to say, so the entry is
/// disabled. Every example scene describes itself (a source and something to try).
#[test]
fn about_this_scene_names_its_source_and_starts_its_lesson() {
    for (name, path) in blossom_app::gui::examples() {
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = blossom_app::document::Document::from_json(&text).unwrap();
        let about = doc
            .about
            .unwrap_or_else(|| panic!("{name} has no \"about\""));
        assert!(
            about.source.contains("19"),
            "{name}: source {:?}",
            about.source
        );
        assert!(!about.try_this.is_empty(), "{name}: nothing to try");
    }
    let mut h = harness();
    let about = h
        .state()
        .doc
        .about
        .clone()
        .expect("the default scene describes itself");
    h.get_by_label("Help").click();
    h.run();
    h.get_by_label("About this scene").click();
    h.run();
    assert!(h.state().show_scene_about);
    h.get_by_label(&about.source);
    h.get_by_label(&format!("• {}", about.try_this[0]));
    h.get_by_label_contains("maps to the exact Bézier curve");
    // The lesson on Theorem 1 uses this scene: one click starts it.
    h.get_by_label("A curve on a surface is a Bézier curve")
        .click();
    h.run();
    assert!(!h.state().show_scene_about);
    assert!(h.state().learn.open);
    assert_eq!(h.state().lesson_step(), Some(0));
    // File ▸ New: no caption, no description.
    h.get_by_label("Leave lesson").click();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert!(h.state().doc.about.is_none() && h.state().doc.caption.is_empty());
    assert!(!h.state().scene_has_about());
}
