//! The editor's one edit path, without a window: every command that changes a document's
//! content, run on the example scenes, makes exactly one undo step and leaves a valid
//! document, and Undo gives the content back; the commands of the view make no step; *Show
//! me* is one step that Undo takes back, also when the solution is a view setting; a gesture
//! is one step however many changes it makes; an edit that leaves an invalid document is
//! refused by a typed error and changes nothing.

use blossom_app::document::Document;
use blossom_app::gui::command::Command;
use blossom_app::gui::{DONE, EditError, EditorApp, Selection, examples};
use std::collections::BTreeSet;

/// The commands that change a document's content (when they are enabled and have something
/// to act on); every other command changes at most the view, a dialog or a panel.
const CONTENT: [Command; 5] = [
    Command::Delete,
    Command::ElevateU,
    Command::ElevateV,
    Command::Delaunay,
    Command::SplitTriangle,
];

/// The editor on `doc`, with something selected for Delete and Split to act on.
fn opened(doc: &Document) -> EditorApp {
    let mut app = EditorApp::new(None);
    app.set_document(doc.clone(), None);
    if app.doc.curve_net(0).is_some_and(|n| !n.points.is_empty()) {
        app.selection = Some(Selection::CurvePoint { curve: 0, point: 0 });
    }
    let has_triangle = app
        .doc
        .triangulations
        .first()
        .is_some_and(|t| t.mesh().is_ok_and(|m| !m.triangles().is_empty()));
    if has_triangle {
        app.triangles.selected_triangle = Some(0);
    }
    app.update_derived();
    app
}

#[test]
fn every_command_that_changes_the_content_is_one_undo_step_and_leaves_a_valid_document() {
    let scenes = examples();
    assert!(scenes.len() >= 20, "{} example scenes", scenes.len());
    let mut changed: BTreeSet<String> = BTreeSet::new();
    let mut workspaces: BTreeSet<String> = BTreeSet::new();
    for (title, path) in &scenes {
        let doc = Document::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        workspaces.insert(format!("{:?}", doc.view.workspace));
        let mut app = opened(&doc);
        for &c in Command::ALL {
            // Undo and Redo walk the history; New replaces the document (run last, below).
            if matches!(c, Command::Undo | Command::Redo | Command::New) {
                continue;
            }
            if !app.command_enabled(c) {
                continue;
            }
            let before = app.doc.clone();
            let steps = app.history().undo_steps();
            app.run_command(c);
            let at = format!("{c:?} on \"{title}\" ({})", path.display());
            app.doc
                .validate()
                .unwrap_or_else(|e| panic!("{at} left an invalid document: {e}"));
            let content = app.doc.differs_beyond_view(&before);
            assert_eq!(
                app.history().undo_steps(),
                steps + usize::from(content),
                "{at}: one undo step for a change of the content, none otherwise"
            );
            if content {
                assert!(CONTENT.contains(&c), "{at} changed the content");
                changed.insert(format!("{c:?}"));
                app.undo();
                assert!(
                    !app.doc.differs_beyond_view(&before),
                    "{at}: Undo gives the content back"
                );
                assert_eq!(app.history().undo_steps(), steps);
            }
            // The next command starts from the scene as opened.
            app.doc.view = before.view.clone();
            app.file_dialog = None;
            app.palette = None;
            if app.selection.is_none() {
                app = opened(&doc);
            }
        }
        // Every change was undone, so New replaces the document at once, with a new history.
        assert!(!app.dirty(), "\"{title}\": the scene as opened");
        app.run_command(Command::New);
        assert!(app.pending_replacement().is_none());
        assert_eq!(app.doc.title, "untitled", "New replaced \"{title}\"");
        assert!(app.doc.curves.is_empty() && app.doc.triangulations.is_empty());
        assert_eq!(app.history().undo_steps(), 0, "New starts a fresh history");
    }
    assert_eq!(
        workspaces.len(),
        3,
        "the scenes open in every workspace: {workspaces:?}"
    );
    let expected: BTreeSet<String> = CONTENT.iter().map(|c| format!("{c:?}")).collect();
    assert_eq!(
        changed, expected,
        "every content command changed some scene"
    );
}

#[test]
fn show_me_is_one_step_and_undo_gives_the_state_before_it_back() {
    // Lesson 1, step 4: the solution moves a control point of the domain curve.
    let mut app = EditorApp::new(None);
    assert!(app.start_shipped_lesson("01"));
    for _ in 0..3 {
        app.lesson_next();
    }
    assert_eq!(app.lesson_step(), Some(3));
    assert_eq!(app.lesson_task_done(), Some(false));
    let before = app.doc.clone();
    let steps = app.history().undo_steps();
    app.lesson_show_me();
    assert_eq!(app.lesson_task_done(), Some(true), "{:?}", app.message);
    assert_eq!(app.history().undo_steps(), steps + 1);
    assert_eq!(
        app.doc.curve_net(0).unwrap().points[2],
        blossom::glam::DVec2::new(0.5, 0.45),
        "the solution's point"
    );
    app.undo();
    assert_eq!(app.doc, before, "Undo restores the document as it was");
    assert_eq!(app.lesson_task_done(), Some(false));

    // Lesson 2, step 4: the solution is a view setting (the teaching stage).
    let mut app = EditorApp::new(None);
    assert!(app.start_shipped_lesson("02"));
    for _ in 0..3 {
        app.lesson_next();
    }
    assert_eq!(app.lesson_step(), Some(3));
    let before = app.doc.clone();
    app.lesson_show_me();
    assert_eq!(app.history().undo_steps(), 1, "{:?}", app.message);
    assert_ne!(app.doc.view.teaching, before.view.teaching);
    assert_eq!(app.lesson_task_done(), Some(true));
    app.undo();
    assert_eq!(app.doc, before, "Undo restores the teaching stage");
}

#[test]
fn an_edit_that_leaves_an_invalid_document_is_refused_by_name_and_changes_nothing() {
    let mut app = EditorApp::new(None);
    let before = app.doc.clone();
    let e = app
        .try_edit("move the curve", |app| {
            app.doc.curves[0].surface = 7;
            DONE
        })
        .unwrap_err();
    assert!(matches!(e, EditError::Invalid { .. }), "{e:?}");
    assert_eq!(e.what(), "move the curve");
    assert!(e.to_string().starts_with("move the curve: "), "{e}");
    assert_eq!(app.doc, before);
    assert_eq!(app.history().undo_steps(), 0);
    // An edit that refuses itself: its reason, and the document as it was.
    let e = app
        .try_edit("rename", |app| {
            app.doc.title = "half done".into();
            Err::<(), _>("no such name")
        })
        .unwrap_err();
    assert!(matches!(e, EditError::Refused { .. }), "{e:?}");
    assert_eq!(e.to_string(), "rename: no such name");
    assert_eq!(app.doc, before);
    // The shown form puts the message in the status bar.
    assert!(!app.edit("move the curve", |app| {
        app.doc.curves[0].surface = 7;
        DONE
    }));
    let m = app.message.clone().unwrap();
    assert!(m.error && m.text.starts_with("move the curve: "), "{m:?}");
    assert_eq!(app.history().undo_steps(), 0);
}

#[test]
fn a_gesture_is_one_step_and_one_that_ends_invalid_restores_the_document() {
    let mut app = EditorApp::new(None);
    let start = app.doc.clone();
    app.begin_gesture("drag");
    for k in 1..=5 {
        let mut net = app.doc.curve_net(0).unwrap();
        net.points[0].x = 0.1 * k as f64;
        app.doc.set_curve_net(0, &net);
    }
    assert!(app.end_gesture());
    assert_eq!(app.history().undo_steps(), 1, "five changes, one step");
    let dragged = app.doc.clone();
    // A single edit during a gesture: the gesture's changes so far are their own step.
    let caption = app.doc.caption.clone();
    app.begin_gesture("typing");
    app.doc.title = "typed".into();
    assert!(app.edit("caption", |app| {
        app.doc.caption = "new".into();
        DONE
    }));
    assert_eq!(app.history().undo_steps(), 3);
    assert!(
        app.gesture_in_progress(),
        "the gesture goes on after the edit"
    );
    assert!(!app.end_gesture(), "nothing changed since the edit");
    app.undo();
    assert_eq!(
        (app.doc.title.as_str(), app.doc.caption.as_str()),
        ("typed", caption.as_str())
    );
    app.undo();
    assert_eq!(app.doc, dragged);
    app.undo();
    assert!(!app.doc.differs_beyond_view(&start));
    // A gesture that ends with an invalid document: it is put back and the error named.
    let before = app.doc.clone();
    let steps = app.history().undo_steps();
    app.begin_gesture("cannot move the curve");
    app.doc.curves[0].surface = 3;
    let e = app.try_end_gesture(|_| DONE).unwrap_err();
    assert!(matches!(e, EditError::Invalid { .. }) && e.what() == "cannot move the curve");
    assert_eq!(app.doc, before);
    assert_eq!(app.history().undo_steps(), steps);
}
