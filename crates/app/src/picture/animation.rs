//! Animations of documents for slides (docs/FORMATS.md §6.9): the frames of Lasser's
//! construction (Theorem 1, Corollary 1, Figs. 2b–2f: every stage of the auxiliary nets, then
//! every composed point B_R as its convex combination), of a de Casteljau evaluation with
//! the parameter moving (Farin's Figs. 1 and 5, or the composed curve's in the teaching
//! view), and of a lesson's steps — each frame a display list of [`super::scene`], so an
//! animation shows what the still pictures show. [`write()`] encodes them with the back ends
//! of [`blossom_render::animation`]. `blossom render --animate` and File ▸ Export animation
//! both come here.

use super::figures::Figure;
use super::scene::{Scene, SceneOptions, display_list_from_document};
use super::teaching::TeachingPicture;
use crate::document::TeachingView;
use crate::format::Num;
use crate::lesson::Lesson;
use blossom_render::{DisplayList, RenderOptions, render, to_svg};
use std::path::{Path, PathBuf};

/// What an animation animates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Animation {
    /// Lasser's construction stage by stage, then each B_R's convex combination.
    Teaching,
    /// The parameter of a de Casteljau construction, from 0 to 1.
    DeCasteljau,
    /// The steps of a lesson.
    Lesson,
}

/// The frames of a lesson: each step as the lesson sets it up once its task (if any) is
/// done, captioned "Step k of n: title".
pub fn lesson_frames(lesson: &Lesson, opts: &SceneOptions) -> Result<Vec<DisplayList>, String> {
    let mut out = Vec::new();
    for k in 0..lesson.len() {
        let doc = lesson
            .document_at(k)
            .and_then(|d| lesson.solved(k, &d))
            .map_err(|e| e.0)?;
        let mut l = display_list_from_document(&doc, opts).map_err(|e| e.0)?;
        l.title = Some(lesson.title_text());
        l.caption = Some(format!(
            "Step {} of {}: {}",
            k + 1,
            lesson.len(),
            lesson.step_title(k)
        ));
        out.push(l);
    }
    Ok(out)
}

/// The frames of a [`Animation::Teaching`] or [`Animation::DeCasteljau`] animation of
/// `scene` (`frames`: the number of de Casteljau frames, at least 2).
pub fn scene_frames(
    scene: &Scene,
    what: Animation,
    frames: usize,
    opts: &SceneOptions,
) -> Result<Vec<DisplayList>, String> {
    let mut out = Vec::new();
    match what {
        Animation::Teaching => {
            let t = crate::lesson::quantity::teaching(&scene.document)?;
            let last = t.stages.len() - 1;
            let mut frame = |stage: usize, r: Option<usize>| -> Result<(), String> {
                let mut s = scene.clone();
                s.figure = None;
                s.document.view.teaching = Some(TeachingView {
                    stage,
                    combination: r.unwrap_or(0),
                    t: 0.5,
                });
                // Isolines only, so that the nets and points in front stay visible.
                s.options.shaded = s.options.shaded.or(Some(false));
                s.options.teaching = Some(TeachingPicture {
                    nets: stage > 0 && r.is_none(),
                    combination: r.is_some(),
                    de_casteljau: false,
                });
                let what = match r {
                    None if stage == 0 => "stage 0: the surface net (Fig. 2b)".to_string(),
                    None => format!("stage {stage}: the auxiliary nets"),
                    Some(r) => format!("B{} as a convex combination (Fig. 2f)", sub(r)),
                };
                let mut l = s.display_list(opts).map_err(|e| e.0)?;
                l.caption = Some(what);
                out.push(l);
                Ok(())
            };
            for stage in 0..=last {
                frame(stage, None)?;
            }
            for r in 0..t.combinations.len() {
                frame(last, Some(r))?;
            }
        }
        Animation::DeCasteljau => {
            let n = frames.max(2);
            for k in 0..n {
                let t = k as f64 / (n - 1) as f64;
                let mut s = scene.clone();
                let l = match &mut s.figure {
                    Some(Figure::DeCasteljau { t: ft, .. }) => {
                        *ft = Num::Float(t);
                        s.display_list(opts)
                    }
                    Some(Figure::TriangleDeCasteljau { at, .. }) => {
                        // From near P1 to near P3, through the middle.
                        let u = [0.7 - 0.5 * t, 0.15, 0.15 + 0.5 * t];
                        *at = u.map(Num::Float);
                        s.display_list(opts)
                    }
                    Some(_) => {
                        return Err("this scene's figure has no de Casteljau construction".into());
                    }
                    None => {
                        crate::lesson::quantity::teaching(&s.document).map_err(|e| {
                            format!(
                                "nothing to animate: no de Casteljau figure, and {}",
                                e.to_lowercase()
                            )
                        })?;
                        s.document.view.teaching = Some(TeachingView {
                            stage: 0,
                            combination: 0,
                            t,
                        });
                        s.options.teaching = Some(TeachingPicture {
                            nets: false,
                            combination: false,
                            de_casteljau: true,
                        });
                        s.display_list(opts)
                    }
                };
                let mut l = l.map_err(|e| e.0)?;
                l.caption = Some(format!("t = {t:.3}"));
                out.push(l);
            }
        }
        Animation::Lesson => {
            return Err("a lesson animation is made from a lesson, not a scene".into());
        }
    }
    Ok(out)
}

fn sub(r: usize) -> String {
    crate::lesson::script(&r.to_string(), true).unwrap_or_else(|| r.to_string())
}

/// What [`write()`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// `"apng"`, `"gif"` or `"svg"`.
    pub format: &'static str,
    /// The files (one, or the numbered SVG frames).
    pub files: Vec<PathBuf>,
}

/// The frames as one animated file in memory: `ext` "gif" (GIF) or "png" (animated PNG),
/// `delay_ms` per frame; the browser downloads these bytes.
pub fn encode(
    frames: &[DisplayList],
    opts: &RenderOptions,
    ext: &str,
    delay_ms: u16,
) -> Result<Vec<u8>, String> {
    let images = frames
        .iter()
        .map(|l| render(l, opts))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    match ext {
        "gif" => blossom_render::animation::encode_gif(&images, delay_ms),
        "png" => blossom_render::animation::encode_apng(&images, delay_ms),
        other => {
            return Err(format!(
                "an animation is encoded as gif or png, not {other}"
            ));
        }
    }
    .map_err(|e| e.to_string())
}

/// Writes `frames` to `out`: `.png` an animated PNG, `.gif` an animated GIF, `.svg` numbered
/// SVG files `OUT-01.svg`, …; each frame shows `delay_ms`. Another extension is an error.
pub fn write(
    frames: &[DisplayList],
    opts: &RenderOptions,
    out: &Path,
    delay_ms: u16,
) -> Result<Written, String> {
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let put = |path: &Path, bytes: &[u8]| {
        crate::document::write_atomic(path, bytes)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    };
    let mut files = Vec::new();
    let format = match ext.as_str() {
        "svg" => {
            let stem = out.with_extension("");
            for (k, l) in frames.iter().enumerate() {
                let p = PathBuf::from(format!("{}-{:02}.svg", stem.display(), k + 1));
                put(&p, to_svg(l, opts).as_bytes())?;
                files.push(p);
            }
            "svg"
        }
        "png" | "gif" => {
            let bytes = encode(frames, opts, &ext, delay_ms)?;
            put(out, &bytes)?;
            files.push(out.to_path_buf());
            if ext == "gif" { "gif" } else { "apng" }
        }
        _ => {
            return Err(format!(
                "{}: an animation is written as .png (animated PNG), .gif or .svg (numbered frames)",
                out.display()
            ));
        }
    };
    Ok(Written { format, files })
}
