//! Help ▸ Learn: the lessons of [`crate::lesson`] in a side panel.
//!
//! The panel lists the shipped lessons in the order of the papers. A started lesson opens its
//! scene (asking first about unsaved changes, as every replacement does) and shows one step
//! at a time: its text with the quantities computed on the current document, and its task
//! with a live check ([`crate::lesson::Check`], evaluated against the core whenever the
//! document changes). *Next* applies the next step's view patch; *Back* restores the view as
//! it was before the step; *Show me* applies the task's solution as one undoable edit.
//! Closing the panel keeps the place; *Leave lesson* ends it.

use super::{EditorApp, Replacement};
use crate::document::{Document, ViewSettings};
use crate::lesson::{self, CheckResult, Lesson, LessonError, Script};
use eframe::egui;
use std::path::PathBuf;

/// A lesson in progress.
#[derive(Debug, Clone)]
pub struct Progress {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown (0-based).
    pub step: usize,
    /// The view before each step taken with *Next* (what *Back* restores).
    before: Vec<ViewSettings>,
    /// The document the lesson starts from, until the editor has opened it.
    starting: Option<Document>,
    /// Step texts computed for a document: (step, document, text, prompt, check).
    cache: Option<Cached>,
}

#[derive(Debug, Clone)]
struct Cached {
    step: usize,
    doc: Document,
    text: Result<Vec<(String, Script)>, LessonError>,
    prompt: Result<Option<Vec<(String, Script)>>, LessonError>,
    check: Option<CheckResult>,
}

/// The Learn panel's state.
#[derive(Debug, Default)]
pub struct LearnState {
    /// Whether the panel is shown.
    pub open: bool,
    /// The lessons found (read when the panel first opens).
    lessons: Option<Vec<(PathBuf, Result<Lesson, LessonError>)>>,
    /// The lesson in progress.
    pub progress: Option<Progress>,
}

impl LearnState {
    /// Drops the list of lessons, so that it is read again when the panel shows it.
    pub fn forget_lessons(&mut self) {
        self.lessons = None;
    }
}

impl EditorApp {
    /// Starts `lesson` at its first step: its scene replaces the document (after the
    /// unsaved-changes question, if there are changes).
    pub fn start_lesson(&mut self, lesson: Lesson) {
        let doc = match lesson.document_at(0) {
            Ok(d) => d,
            Err(e) => {
                self.error(e.0);
                return;
            }
        };
        let path = lesson.scene_path.clone();
        self.learn.progress = Some(Progress {
            lesson,
            step: 0,
            before: Vec::new(),
            starting: Some(doc.clone()),
            cache: None,
        });
        self.learn.open = true;
        self.replace_document(Replacement::Open {
            doc: Box::new(doc),
            path,
            keep_path: false,
        });
        self.settle_lesson_start();
    }

    /// Starts the shipped lesson whose file name begins with `prefix` (`"02"`); false when
    /// there is none.
    pub fn start_shipped_lesson(&mut self, prefix: &str) -> bool {
        self.load_lessons();
        let found = self.learn.lessons.as_ref().and_then(|ls| {
            ls.iter().find_map(|(p, l)| {
                let name = p.file_name()?.to_string_lossy().into_owned();
                name.starts_with(prefix).then(|| l.clone().ok()).flatten()
            })
        });
        match found {
            Some(l) => {
                self.start_lesson(l);
                true
            }
            None => false,
        }
    }

    /// The shipped lessons whose scene has the title `title` (the lessons built on a scene).
    pub(super) fn lessons_on_scene(&mut self, title: &str) -> Vec<Lesson> {
        if title.is_empty() {
            return Vec::new();
        }
        self.load_lessons();
        self.learn
            .lessons
            .iter()
            .flatten()
            .filter_map(|(_, l)| l.as_ref().ok())
            .filter(|l| l.scene.title == title)
            .cloned()
            .collect()
    }

    fn load_lessons(&mut self) {
        if self.learn.lessons.is_some() {
            return;
        }
        let bundled: Vec<&(PathBuf, String)> = self
            .bundled
            .iter()
            .filter(|(p, _)| {
                p.parent().is_some_and(|d| d.ends_with("lessons"))
                    && p.extension().is_some_and(|e| e == "json")
            })
            .collect();
        if bundled.is_empty() {
            self.learn.lessons = Some(lesson::list(&lesson::shipped_dir()));
            return;
        }
        // The built-in lessons (the browser build): scenes are read from the built-in files.
        let mut found: Vec<(PathBuf, Result<Lesson, LessonError>)> = bundled
            .into_iter()
            .map(|(p, text)| {
                let dir = p.parent().unwrap_or(std::path::Path::new(""));
                let l = lesson::parse(&p.display().to_string(), text, |scene| {
                    let sp = dir.join(scene);
                    self.bundled_text(&sp)
                        .map(|t| (t.to_string(), sp.clone()))
                        .ok_or_else(|| format!("its scene {} is not built in", sp.display()))
                });
                (p.clone(), l)
            })
            .collect();
        found.sort_by(|a, b| a.0.cmp(&b.0));
        self.learn.lessons = Some(found);
    }

    /// Once the lesson's scene is open (or the user kept the old document), the lesson begins
    /// (or is dropped).
    fn settle_lesson_start(&mut self) {
        let Some(p) = &mut self.learn.progress else {
            return;
        };
        let Some(start) = &p.starting else { return };
        if self.pending_replacement.is_some() || self.after_save.is_some() {
            return;
        }
        if !self.doc.differs_beyond_camera(start) {
            p.starting = None;
        } else {
            self.learn.progress = None;
            self.info("the lesson did not start: the document was kept");
        }
    }

    /// The current step of the lesson in progress, `None` without one.
    pub fn lesson_step(&self) -> Option<usize> {
        self.learn
            .progress
            .as_ref()
            .filter(|p| p.starting.is_none())
            .map(|p| p.step)
    }

    /// Goes to the next step (its view patch applied to the current view).
    pub fn lesson_next(&mut self) {
        let Some(p) = &mut self.learn.progress else {
            return;
        };
        if p.step + 1 >= p.lesson.len() {
            return;
        }
        let mut doc = self.doc.clone();
        match p.lesson.apply_view(p.step + 1, &mut doc) {
            Ok(()) => {
                p.before.push(self.doc.view.clone());
                p.step += 1;
                self.doc.view = doc.view;
            }
            Err(e) => self.error(e.0),
        }
    }

    /// Goes back one step: the view as it was before the step.
    pub fn lesson_back(&mut self) {
        let Some(p) = &mut self.learn.progress else {
            return;
        };
        if let Some(v) = p.before.pop() {
            p.step -= 1;
            self.doc.view = v;
        }
    }

    /// Applies the current step's solution (one undo step).
    pub fn lesson_show_me(&mut self) {
        let Some(p) = &self.learn.progress else {
            return;
        };
        let step = p.step;
        let solved = p.lesson.solved(step, &self.doc);
        self.edit("show me", |app| {
            app.doc = solved?;
            Ok::<(), LessonError>(())
        });
    }

    /// Whether the current step's task is done (`None`: no lesson, or no task).
    pub fn lesson_task_done(&mut self) -> Option<bool> {
        let doc = self.doc.clone();
        let p = self.learn.progress.as_mut()?;
        cached(p, &doc).check.as_ref().map(CheckResult::done)
    }

    pub(super) fn learn_panel(&mut self, ui: &mut egui::Ui) {
        self.settle_lesson_start();
        ui.horizontal(|ui| {
            ui.heading("Learn");
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if ui
                    .button("Close")
                    .on_hover_text("Hide the panel; the lesson keeps its place")
                    .clicked()
                {
                    self.learn.open = false;
                }
            });
        });
        ui.separator();
        if self.learn.progress.is_none() {
            self.lesson_list(ui);
            return;
        }
        egui::ScrollArea::vertical().show(ui, |ui| self.lesson_step_ui(ui));
    }

    fn lesson_list(&mut self, ui: &mut egui::Ui) {
        self.load_lessons();
        ui.label("Guided lessons through Lasser's composition and Farin's triangles.");
        ui.add_space(6.0);
        let mut start = None;
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (path, l) in self.learn.lessons.iter().flatten() {
                match l {
                    Ok(l) => {
                        let title = title_job(ui, &l.file.title, &l.scene);
                        let b = ui
                            .add(egui::Button::new(title).wrap())
                            .on_hover_text(format!("{} · {} steps", l.file.source, l.len()));
                        if b.clicked() {
                            start = Some(l.clone());
                        }
                        ui.weak(&l.file.source);
                        ui.add_space(4.0);
                    }
                    Err(e) => {
                        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
                        ui.colored_label(
                            ui.visuals().error_fg_color,
                            format!("{}: {}", name.unwrap_or_default(), e.0),
                        );
                    }
                }
            }
            if self.learn.lessons.as_ref().is_some_and(Vec::is_empty) {
                ui.weak(format!(
                    "no lessons found in {}",
                    lesson::shipped_dir().display()
                ));
            }
        });
        if let Some(l) = start {
            self.start_lesson(l);
        }
    }

    fn lesson_step_ui(&mut self, ui: &mut egui::Ui) {
        let doc = self.doc.clone();
        let Some(p) = self.learn.progress.as_mut() else {
            return;
        };
        if p.starting.is_some() {
            ui.label("Opening the lesson's scene…");
            return;
        }
        let (k, n) = (p.step, p.lesson.len());
        ui.label(title_job(ui, &p.lesson.file.title, &doc));
        ui.weak(&p.lesson.file.source);
        if k == 0 {
            match p.lesson.spans(None, &doc) {
                Ok(t) => {
                    ui.add_space(4.0);
                    math_label(ui, &t);
                }
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.0);
                }
            }
        }
        ui.add_space(8.0);
        let step_title = format!("Step {} of {n}: {}", k + 1, p.lesson.file.steps[k].title);
        ui.label(title_job(ui, &step_title, &doc));
        let c = cached(p, &doc).clone();
        match &c.text {
            Ok(t) => {
                math_label(ui, t);
            }
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, &e.0);
            }
        }
        let mut show_me = false;
        match (&c.prompt, &c.check) {
            (Ok(Some(prompt)), Some(check)) => {
                ui.add_space(6.0);
                ui.group(|ui| {
                    ui.label(egui::RichText::new("Task").strong());
                    math_label(ui, prompt);
                    match check {
                        CheckResult::Done(m) => {
                            ui.colored_label(
                                egui::Color32::from_rgb(40, 170, 90),
                                format!("Done: {m}"),
                            );
                        }
                        CheckResult::NotYet(m) => {
                            ui.weak(format!("not yet: {m}"));
                            show_me = ui
                                .button("Show me")
                                .on_hover_text(
                                    "Do it for me (an edit of the scene: Ctrl+Z undoes it)",
                                )
                                .clicked();
                        }
                        CheckResult::Invalid(m) => {
                            ui.colored_label(ui.visuals().error_fg_color, m);
                        }
                    }
                });
            }
            (Err(e), _) => {
                ui.colored_label(ui.visuals().error_fg_color, &e.0);
            }
            _ => {}
        }
        ui.add_space(8.0);
        let (mut back, mut next, mut leave) = (false, false, false);
        ui.horizontal(|ui| {
            back = ui
                .add_enabled(k > 0, egui::Button::new("Back"))
                .on_hover_text("The previous step, with the view as it was")
                .clicked();
            next = ui
                .add_enabled(k + 1 < n, egui::Button::new("Next"))
                .clicked();
            leave = ui.button("Leave lesson").clicked();
        });
        if show_me {
            self.lesson_show_me();
        }
        if back {
            self.lesson_back();
        }
        if next {
            self.lesson_next();
        }
        if leave {
            self.learn.progress = None;
        }
    }
}

fn cached<'a>(p: &'a mut Progress, doc: &Document) -> &'a Cached {
    let fresh = p
        .cache
        .as_ref()
        .is_some_and(|c| c.step == p.step && c.doc == *doc);
    if !fresh {
        p.cache = Some(Cached {
            step: p.step,
            doc: doc.clone(),
            text: p.lesson.spans(Some(p.step), doc),
            prompt: p.lesson.prompt_spans(p.step, doc),
            check: p.lesson.check(p.step, doc),
        });
    }
    p.cache.as_ref().expect("just filled")
}

/// A label with sub- and superscripts set in smaller, lowered or raised type.
fn math_label(ui: &mut egui::Ui, spans: &[(String, Script)]) -> egui::Response {
    let job = math_job(ui, spans, false);
    ui.label(job)
}

/// Lesson text in a title: the raw text with its inline math, strong.
fn title_job(ui: &egui::Ui, raw: &str, doc: &Document) -> egui::text::LayoutJob {
    let spans =
        lesson::render_spans(raw, doc).unwrap_or_else(|_| vec![(raw.to_string(), Script::Normal)]);
    math_job(ui, &spans, true)
}

fn math_job(ui: &egui::Ui, spans: &[(String, Script)], strong: bool) -> egui::text::LayoutJob {
    let style = ui.style();
    let body = egui::TextStyle::Body.resolve(style);
    let color = if strong {
        ui.visuals().strong_text_color()
    } else {
        ui.visuals().text_color()
    };
    let small = egui::FontId::new(body.size * 0.72, body.family.clone());
    let mut job = egui::text::LayoutJob::default();
    for (t, s) in spans {
        let format = match s {
            Script::Normal => egui::TextFormat::simple(body.clone(), color),
            Script::Sub => egui::TextFormat {
                font_id: small.clone(),
                color,
                valign: egui::Align::BOTTOM,
                ..Default::default()
            },
            Script::Sup => egui::TextFormat {
                font_id: small.clone(),
                color,
                valign: egui::Align::TOP,
                ..Default::default()
            },
        };
        job.append(t, 0.0, format);
    }
    job.wrap.max_width = ui.available_width();
    job
}
