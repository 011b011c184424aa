//! Help ▸ About this scene: where the open scene comes from (its `about.source`: the paper
//! and the theorem, figure or example), what it shows (its caption), what to try in it
//! (`about.try`), and the lessons built on it, each one click from its first step.

use super::EditorApp;
use crate::lesson::Lesson;
use eframe::egui;

impl EditorApp {
    /// Whether Help ▸ About this scene has anything to say about the open document.
    pub fn scene_has_about(&self) -> bool {
        self.doc.about.is_some() || !self.doc.caption.is_empty()
    }

    /// The About this scene window, while it is open.
    pub(super) fn scene_about_window(&mut self, ctx: &egui::Context) {
        if !self.show_scene_about {
            return;
        }
        let lessons = self.lessons_on_scene(&self.doc.title.clone());
        let mut open = true;
        let mut start: Option<Lesson> = None;
        egui::Window::new("About this scene")
            .open(&mut open)
            .collapsible(false)
            .default_width(440.0)
            .show(ctx, |ui| {
                let title = if self.doc.title.is_empty() {
                    "Untitled scene"
                } else {
                    self.doc.title.as_str()
                };
                ui.heading(title);
                let about = self.doc.about.clone().unwrap_or_default();
                if !about.source.is_empty() {
                    ui.strong(&about.source);
                }
                if !self.doc.caption.is_empty() {
                    ui.add_space(4.0);
                    ui.label(&self.doc.caption);
                }
                if !about.try_this.is_empty() {
                    ui.add_space(8.0);
                    ui.strong("What to try");
                    for t in &about.try_this {
                        ui.label(format!("• {t}"));
                    }
                }
                if !lessons.is_empty() {
                    ui.add_space(8.0);
                    ui.strong("Lessons on this scene");
                    for l in &lessons {
                        if ui
                            .button(l.title_text())
                            .on_hover_text(format!("{} · {} steps", l.file.source, l.len()))
                            .clicked()
                        {
                            start = Some(l.clone());
                        }
                    }
                }
            });
        self.show_scene_about = open;
        if let Some(l) = start {
            self.show_scene_about = false;
            self.start_lesson(l);
        }
    }
}
