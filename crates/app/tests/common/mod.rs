//! Functions shared by the editor's egui_kittest interaction tests: a harness at the window
//! size of the README screenshots, and pointer gestures as a user makes them.
#![allow(dead_code)] // each test file uses a subset

use blossom_app::gui::EditorApp;
use eframe::egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::path::Path;

/// `app` in a 1280×800 harness, after one frame.
pub fn harness_with(app: EditorApp) -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run();
    h
}

/// The editor on its default scene.
pub fn harness() -> Harness<'static, EditorApp> {
    harness_with(EditorApp::new(None))
}

/// Press and release at one place.
pub fn click(h: &mut Harness<'_, EditorApp>, at: Pos2) {
    h.hover_at(at);
    h.run();
    h.drag_at(at);
    h.run();
    h.drop_at(at);
    h.run();
}

/// Press, move in a few steps, release: a drag as a user makes it.
pub fn drag(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=5 {
        h.hover_at(from + (to - from) * (k as f32 / 5.0));
        h.run();
    }
    h.drop_at(to);
    h.run();
}

/// Opens `path` through File ▸ Open (Ctrl+O, the path field, the Open button).
pub fn open_through_the_dialog(h: &mut Harness<'_, EditorApp>, path: &Path) {
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    h.run();
    // The field starts with the documents folder: replace it.
    h.state_mut().file_dialog.as_mut().unwrap().path.clear();
    h.run();
    let field = h.get_by_label("Path:");
    field.focus();
    field.type_text(&path.display().to_string());
    h.run();
    h.get_by_label("Open").click();
    h.run();
}
