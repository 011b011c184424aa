//! Lessons: guided walks through the constructions of both papers, as data
//! (docs/FORMATS.md §10).
//!
//! A lesson is one JSON file under `assets/lessons/`: a scene (an example document), a short
//! text, and steps. A step is a change of the document's explicit view state (a JSON merge
//! patch, RFC 7386, applied to `view`: the teaching stage of Lasser's Figs. 2a–2f, marked
//! points, the camera, what is drawn), a text that says what to look at, and optionally a
//! task that the editor checks against the core ([`check`]). Texts write mathematics inline:
//! `_{..}` and `^{..}` are sub- and superscripts (b_{ijk}, C^r; the editor sets them in
//! smaller lowered or raised type), and `{name args}` is a
//! number computed from the scene by the core ([`quantity`]) — no quoted figure is typed by
//! hand. A lesson file that does not read, or a step whose view patch, text or task is
//! wrong, is an error naming the file and the step.

pub mod check;
pub mod quantity;

use crate::document::{Document, ViewSettings};
use serde::Deserialize;
use serde_json::Value;
use std::path::{Path, PathBuf};

pub use check::{Check, CheckResult, Patch};

/// The `"format"` string of a lesson file.
pub const LESSON_FORMAT: &str = "blossom-lesson";
/// The lesson format version this build reads.
pub const LESSON_VERSION: u32 = 1;

/// A lesson that cannot be read or run; the message names the file and the step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct LessonError(pub String);

/// A lesson as written in its file (see the module documentation).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonFile {
    /// Always [`LESSON_FORMAT`].
    pub format: String,
    /// [`LESSON_VERSION`].
    pub version: u32,
    /// The lesson's title.
    pub title: String,
    /// Which paper and section it follows (shown above the text).
    #[serde(default)]
    pub source: String,
    /// The scene, relative to the lesson file (`"../lasser-example1.json"`).
    pub scene: String,
    /// The introduction (inline math and quantities allowed).
    #[serde(default)]
    pub text: String,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

/// One step of a lesson.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// A short title.
    pub title: String,
    /// What to look at (inline math and quantities allowed).
    pub text: String,
    /// A JSON merge patch on the document's `view` (teaching stage, marks, camera, …).
    #[serde(default)]
    pub view: Option<Value>,
    /// Something the student does, checked by the editor.
    #[serde(default)]
    pub task: Option<Task>,
}

/// A task of a step: what to do, how the editor checks it, and a solution (edits of the
/// document that satisfy the check; the lesson test applies them, and the editor's "Show me"
/// button too).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// What to do (inline math and quantities allowed).
    pub prompt: String,
    /// The condition the document must meet.
    pub check: Check,
    /// Document edits that meet it.
    pub solution: Vec<Patch>,
}

/// A lesson read from its file, with its scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// Where it was read from (for messages).
    pub name: String,
    /// The file's content.
    pub file: LessonFile,
    /// The scene document as the lesson starts.
    pub scene: Document,
    /// Where the scene was read from.
    pub scene_path: PathBuf,
}

/// Reads a lesson file and its scene, and checks every step: the view patches apply, every
/// quantity in the texts is computed, every check reads (an error names the step).
pub fn load(path: &Path) -> Result<Lesson, LessonError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| LessonError(format!("cannot read lesson {name}: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse(&name, &text, |scene| {
        let p = dir.join(scene);
        let t = std::fs::read_to_string(&p)
            .map_err(|e| format!("cannot read its scene {}: {e}", p.display()))?;
        Ok((t, p))
    })
}

/// Parses lesson `text` (named `name` in messages); `read_scene` turns the file's `"scene"`
/// into the scene's text and path.
pub fn parse(
    name: &str,
    text: &str,
    read_scene: impl FnOnce(&str) -> Result<(String, PathBuf), String>,
) -> Result<Lesson, LessonError> {
    let bad = |msg: String| LessonError(format!("lesson {name}: {msg}"));
    let de = &mut serde_json::Deserializer::from_str(text);
    let file: LessonFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let at = e.path().to_string();
        let inner = e.into_inner();
        if at == "." {
            bad(inner.to_string())
        } else {
            bad(format!("{at}: {inner}"))
        }
    })?;
    if file.format != LESSON_FORMAT {
        return Err(bad(format!(
            "\"format\" is \"{}\", not \"{LESSON_FORMAT}\"",
            file.format
        )));
    }
    if file.version != LESSON_VERSION {
        return Err(bad(format!(
            "version {} (this build reads version {LESSON_VERSION})",
            file.version
        )));
    }
    if file.steps.is_empty() {
        return Err(bad("a lesson needs at least one step".into()));
    }
    let (scene_text, scene_path) = read_scene(&file.scene).map_err(bad)?;
    let scene = Document::from_json(&scene_text)
        .map_err(|e| bad(format!("its scene {}: {e}", file.scene)))?;
    let lesson = Lesson {
        name: name.to_string(),
        file,
        scene,
        scene_path,
    };
    lesson.validate()?;
    Ok(lesson)
}

impl Lesson {
    /// The title.
    pub fn title(&self) -> &str {
        &self.file.title
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.file.steps.len()
    }

    /// Whether there are no steps (never, for a lesson that loaded).
    pub fn is_empty(&self) -> bool {
        self.file.steps.is_empty()
    }

    fn step_error(&self, k: usize, msg: impl std::fmt::Display) -> LessonError {
        let title = self.file.steps.get(k).map_or("", |s| s.title.as_str());
        LessonError(format!(
            "lesson {}, step {} (\"{title}\"): {msg}",
            self.name,
            k + 1
        ))
    }

    /// The document at step `k` as the lesson sets it up: the scene with the view patches of
    /// steps 0..=k applied in turn.
    pub fn document_at(&self, k: usize) -> Result<Document, LessonError> {
        let mut doc = self.scene.clone();
        for j in 0..=k.min(self.len() - 1) {
            self.apply_view(j, &mut doc)?;
        }
        Ok(doc)
    }

    /// Applies step `k`'s view patch to `doc` (its other fields stay as they are).
    pub fn apply_view(&self, k: usize, doc: &mut Document) -> Result<(), LessonError> {
        let Some(patch) = self.file.steps.get(k).and_then(|s| s.view.as_ref()) else {
            return Ok(());
        };
        doc.view = patched_view(&doc.view, patch).map_err(|e| self.step_error(k, e))?;
        Ok(())
    }

    /// The text of step `k` (its quantities computed on `doc`), or of the introduction for
    /// `None`.
    pub fn text(&self, k: Option<usize>, doc: &Document) -> Result<String, LessonError> {
        self.spans(k, doc).map(|s| flatten(&s))
    }

    /// The text of step `k` (or of the introduction for `None`) as pieces of normal, sub-
    /// and superscript text, its quantities computed on `doc`.
    pub fn spans(
        &self,
        k: Option<usize>,
        doc: &Document,
    ) -> Result<Vec<(String, Script)>, LessonError> {
        let raw = match k {
            None => &self.file.text,
            Some(k) => &self.file.steps[k].text,
        };
        render_spans(raw, doc).map_err(|e| match k {
            None => LessonError(format!("lesson {}, introduction: {e}", self.name)),
            Some(k) => self.step_error(k, e),
        })
    }

    /// The prompt of step `k`'s task as pieces (see [`Lesson::spans`]).
    pub fn prompt_spans(
        &self,
        k: usize,
        doc: &Document,
    ) -> Result<Option<Vec<(String, Script)>>, LessonError> {
        match &self.file.steps[k].task {
            None => Ok(None),
            Some(t) => render_spans(&t.prompt, doc)
                .map(Some)
                .map_err(|e| self.step_error(k, format!("task prompt: {e}"))),
        }
    }

    /// The title of step `k` with its inline math written out.
    pub fn step_title(&self, k: usize) -> String {
        let raw = &self.file.steps[k].title;
        render_text(raw, &self.scene).unwrap_or_else(|_| raw.clone())
    }

    /// The lesson's title with its inline math written out.
    pub fn title_text(&self) -> String {
        render_text(&self.file.title, &self.scene).unwrap_or_else(|_| self.file.title.clone())
    }

    /// The prompt of step `k`'s task, if it has one.
    pub fn prompt(&self, k: usize, doc: &Document) -> Result<Option<String>, LessonError> {
        match &self.file.steps[k].task {
            None => Ok(None),
            Some(t) => render_text(&t.prompt, doc)
                .map(Some)
                .map_err(|e| self.step_error(k, format!("task prompt: {e}"))),
        }
    }

    /// Evaluates step `k`'s check on `doc` (`None` for a step without a task).
    pub fn check(&self, k: usize, doc: &Document) -> Option<CheckResult> {
        let task = self.file.steps.get(k)?.task.as_ref()?;
        Some(task.check.evaluate(doc))
    }

    /// `doc` with step `k`'s solution applied.
    pub fn solved(&self, k: usize, doc: &Document) -> Result<Document, LessonError> {
        let Some(task) = self.file.steps.get(k).and_then(|s| s.task.as_ref()) else {
            return Ok(doc.clone());
        };
        check::apply_patches(doc, &task.solution)
            .map_err(|e| self.step_error(k, format!("solution: {e}")))
    }

    /// Runs every step as the editor would (view patch, text, prompt, check) and reports
    /// the first problem.
    fn validate(&self) -> Result<(), LessonError> {
        let mut doc = self.scene.clone();
        self.text(None, &doc)?;
        render_text(&self.file.title, &doc)
            .map_err(|e| LessonError(format!("lesson {}, title: {e}", self.name)))?;
        for k in 0..self.len() {
            render_text(&self.file.steps[k].title, &doc)
                .map_err(|e| self.step_error(k, format!("title: {e}")))?;
            self.apply_view(k, &mut doc)?;
            self.text(Some(k), &doc)?;
            self.prompt(k, &doc)?;
            if let Some(CheckResult::Invalid(e)) = self.check(k, &doc) {
                return Err(self.step_error(k, format!("check: {e}")));
            }
        }
        Ok(())
    }
}

/// `view` with the merge patch `patch` applied (RFC 7386: objects merge, `null` removes,
/// anything else replaces); an error names what does not fit the view settings.
pub fn patched_view(view: &ViewSettings, patch: &Value) -> Result<ViewSettings, String> {
    if !patch.is_object() {
        return Err("\"view\" must be an object (a patch on the document's view)".into());
    }
    let mut v = serde_json::to_value(view).map_err(|e| e.to_string())?;
    merge_patch(&mut v, patch);
    serde_path_to_error::deserialize(v).map_err(|e| format!("view.{}: {}", e.path(), e.inner()))
}

/// RFC 7386 JSON merge patch.
pub fn merge_patch(target: &mut Value, patch: &Value) {
    let Value::Object(p) = patch else {
        *target = patch.clone();
        return;
    };
    if !target.is_object() {
        *target = Value::Object(Default::default());
    }
    let Value::Object(t) = target else { return };
    for (k, v) in p {
        if v.is_null() {
            t.remove(k);
        } else {
            merge_patch(t.entry(k.clone()).or_insert(Value::Null), v);
        }
    }
}

/// How a piece of lesson text sits on the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Script {
    /// Ordinary text.
    Normal,
    /// A subscript (`_{..}`).
    Sub,
    /// A superscript (`^{..}`).
    Sup,
}

/// A lesson text as pieces of normal, sub- and superscript text, with its quantities
/// computed on `doc`: `{name args}` → [`quantity::evaluate`], `{{`/`}}` → braces, `_{..}` /
/// `^{..}` (or `_x`, `^x` for one character) → sub/superscripts. The editor lays the pieces
/// out with smaller raised or lowered type; [`render_text`] flattens them.
pub fn render_spans(raw: &str, doc: &Document) -> Result<Vec<(String, Script)>, String> {
    let mut out: Vec<(String, Script)> = Vec::new();
    let push = |t: &str, s: Script, out: &mut Vec<(String, Script)>| match out.last_mut() {
        Some((last, ls)) if *ls == s => last.push_str(t),
        _ => out.push((t.to_string(), s)),
    };
    let mut chars = raw.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '{' if chars.peek() == Some(&'{') => {
                chars.next();
                push("{", Script::Normal, &mut out);
            }
            '}' if chars.peek() == Some(&'}') => {
                chars.next();
                push("}", Script::Normal, &mut out);
            }
            '{' => {
                let mut expr = String::new();
                loop {
                    match chars.next() {
                        Some('}') => break,
                        Some(c) => expr.push(c),
                        None => return Err(format!("unclosed quantity \"{{{expr}\"")),
                    }
                }
                let q = quantity::evaluate(expr.trim(), doc)
                    .map_err(|e| format!("quantity {{{}}}: {e}", expr.trim()))?;
                push(&q.text, Script::Normal, &mut out);
            }
            '}' => return Err("a \"}\" without its \"{\" (write }} for a brace)".into()),
            '_' | '^' => {
                let script = if c == '_' { Script::Sub } else { Script::Sup };
                let group: String = if chars.peek() == Some(&'{') {
                    chars.next();
                    let mut g = String::new();
                    loop {
                        match chars.next() {
                            Some('}') => break,
                            Some(c) => g.push(c),
                            None => return Err(format!("unclosed \"{c}{{{g}\"")),
                        }
                    }
                    g
                } else {
                    match chars.next() {
                        Some(n) => n.to_string(),
                        None => return Err(format!("\"{c}\" at the end of the text")),
                    }
                };
                push(&group, script, &mut out);
            }
            _ => {
                let mut b = [0; 4];
                push(c.encode_utf8(&mut b), Script::Normal, &mut out);
            }
        }
    }
    Ok(out)
}

/// A lesson text as one string ([`render_spans`] flattened): sub- and superscripts of digits
/// in Unicode (b_{11} → b₁₁), others written `_x` / `_(xy)` (for pictures and the command
/// line).
pub fn render_text(raw: &str, doc: &Document) -> Result<String, String> {
    render_spans(raw, doc).map(|s| flatten(&s))
}

/// Text pieces as one string (see [`render_text`]).
pub fn flatten(spans: &[(String, Script)]) -> String {
    let mut out = String::new();
    for (t, s) in spans {
        let s = *s;
        let (mark, sub) = match s {
            Script::Normal => {
                out.push_str(t);
                continue;
            }
            Script::Sub => ('_', true),
            Script::Sup => ('^', false),
        };
        match script(t, sub) {
            Some(u) => out.push_str(&u),
            None if t.chars().count() == 1 => {
                out.push(mark);
                out.push_str(t);
            }
            None => {
                out.push(mark);
                out.push('(');
                out.push_str(t);
                out.push(')');
            }
        }
    }
    out
}

/// `s` in Unicode sub- or superscript digits (the glyphs the editor's and the pictures'
/// fonts have), or `None` when it holds anything else.
pub fn script(s: &str, sub: bool) -> Option<String> {
    s.chars()
        .all(|c| c.is_ascii_digit())
        .then(|| blossom_render::text::script(s, sub))
}

/// The lesson files of a folder, in the order of their names (`01-…`, `02-…`: the order of
/// the papers), each with its title; files that do not read are listed with their error.
pub fn list(dir: &Path) -> Vec<(PathBuf, Result<Lesson, LessonError>)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let l = load(&p);
            (p, l)
        })
        .collect()
}

/// `path` with `.` and `dir/..` removed (no file system access): `assets/lessons/../x.json`
/// is `assets/x.json`.
pub fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            c => out.push(c.as_os_str()),
        }
    }
    out
}

/// The folder of the lessons shipped with Blossom: `assets/lessons` of the source tree, or
/// of the working directory.
pub fn shipped_dir() -> PathBuf {
    let source = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/lessons"));
    if source.is_dir() {
        std::fs::canonicalize(&source).unwrap_or(source)
    } else {
        PathBuf::from("assets/lessons")
    }
}

#[cfg(test)]
mod shipped;

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn inline_math_and_braces() {
        let doc = Document::default();
        assert_eq!(
            render_text("b_{11} + x^2 C^r", &doc).unwrap(),
            "b₁₁ + x² C^r"
        );
        assert_eq!(
            render_spans("b_{ij}^2", &doc).unwrap(),
            vec![
                ("b".to_string(), Script::Normal),
                ("ij".to_string(), Script::Sub),
                ("2".to_string(), Script::Sup)
            ]
        );
        assert_eq!(
            render_text("C^{q} u_I b_{IJ}", &doc).unwrap(),
            "C^q u_I b_(IJ)"
        );
        assert_eq!(render_text("{{a}}", &doc).unwrap(), "{a}");
        assert!(render_text("{nope", &doc).unwrap_err().contains("unclosed"));
        assert!(render_text("a } b", &doc).unwrap_err().contains("}}"));
        assert!(
            render_text("{no.such.quantity}", &doc)
                .unwrap_err()
                .contains("no.such.quantity")
        );
    }

    #[test]
    fn paths_normalize_without_the_file_system() {
        assert_eq!(
            normalize(Path::new("assets/lessons/../default.json")),
            PathBuf::from("assets/default.json")
        );
        assert_eq!(normalize(Path::new("./a/./b")), PathBuf::from("a/b"));
        assert_eq!(normalize(Path::new("../x")), PathBuf::from("../x"));
    }

    #[test]
    fn merge_patch_follows_rfc_7386() {
        let mut t = json!({"a": 1, "b": {"c": 2, "d": 3}});
        merge_patch(&mut t, &json!({"a": null, "b": {"c": 5}, "e": [1]}));
        assert_eq!(t, json!({"b": {"c": 5, "d": 3}, "e": [1]}));
    }

    #[test]
    fn view_patches_are_checked_against_the_view_settings() {
        let v = ViewSettings::default();
        let p = patched_view(&v, &json!({"teaching": {"stage": 2}, "show_labels": true})).unwrap();
        assert_eq!(p.teaching.unwrap().stage, 2);
        assert!(p.show_labels);
        let e = patched_view(&v, &json!({"show_labels": "yes"})).unwrap_err();
        assert!(e.contains("show_labels"), "{e}");
        assert!(patched_view(&v, &json!(3)).is_err());
    }

    #[test]
    fn bad_lesson_files_name_the_problem() {
        let scene = |_: &str| Ok((crate::document::DEFAULT_SCENE.to_string(), "s.json".into()));
        let e = parse("x.json", "{", scene).unwrap_err().0;
        assert!(e.starts_with("lesson x.json"), "{e}");
        let e = parse(
            "x.json",
            r#"{"format": "blossom-lesson", "version": 1, "title": "t", "scene": "s",
                "steps": [{"title": "one", "text": "ok"}, {"title": "two", "text": "x", "colour": 1}]}"#,
            scene,
        )
        .unwrap_err()
        .0;
        assert!(e.contains("steps[1]") && e.contains("colour"), "{e}");
        let e = parse(
            "x.json",
            r#"{"format": "blossom-lesson", "version": 1, "title": "t", "scene": "s",
                "steps": [{"title": "one", "text": "ok"}, {"title": "two", "text": "{degree.composed 7}"}]}"#,
            scene,
        )
        .unwrap_err()
        .0;
        assert!(
            e.contains("step 2 (\"two\")") && e.contains("curve 7"),
            "{e}"
        );
        let e = parse(
            "x.json",
            r#"{"format": "blossom-lesson", "version": 1, "title": "t", "scene": "s",
                "steps": [{"title": "one", "text": "ok", "view": {"teaching": {"stage": -1}}}]}"#,
            scene,
        )
        .unwrap_err()
        .0;
        assert!(
            e.contains("step 1") && e.contains("view.teaching.stage"),
            "{e}"
        );
        let e = parse(
            "x.json",
            r#"{"format": "blossom-lesson", "version": 2, "title": "t", "scene": "s", "steps": []}"#,
            scene,
        )
        .unwrap_err()
        .0;
        assert!(e.contains("version 2"), "{e}");
    }
}
