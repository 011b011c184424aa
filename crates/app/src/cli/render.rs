//! `blossom render SCENE -o OUT.png [--size WxH]` (docs/FORMATS.md §6.7): a headless picture of a
//! saved scene, drawn by the tiny-skia back end of [`blossom_render`] — the same bytes every
//! run on the same machine. An output name ending in `.svg` writes the SVG export instead, one
//! ending in `.txt` the display-list snapshot ([`blossom_render::snapshot`]: stable text, for
//! regression tests that compare exactly). `--workspace W` draws what the editor shows in
//! workspace W ([`crate::picture::editor::opened`]) instead of the scene picture.
//! Prints `{"output": ..., "format": "png"|"svg"|"text", "width": w, "height": h, "items": n}`.
//!
//! `--animate WHAT` writes an animation for slides instead (docs/FORMATS.md §6.9): `teaching`
//! steps through Lasser's construction (Figs. 2b–2f: every stage, then every composed point
//! B_R as its convex combination), `de-casteljau` moves the parameter of a de Casteljau
//! construction (the composed curve's in the teaching view, or Farin's Figs. 1 and 5), and
//! `lesson` (the input is then a lesson file) shows each step of a lesson. `.png` writes an
//! animated PNG, `.gif` an animated GIF, `.svg` numbered SVG frames `OUT-01.svg`, ….

use super::CliError;
use crate::document::Workspace;
use crate::picture::animation;
pub use crate::picture::animation::Animation;
use crate::picture::editor::{self, ViewColors, WorkspaceView};
use crate::picture::scene::{Scene, SceneOptions, SceneView};
use blossom_render::{DisplayList, RenderOptions, render, to_svg};
use serde_json::{Value, json};
use std::path::PathBuf;

/// Arguments of `blossom render`.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderArgs {
    /// The scene (a saved document, JSON), or `-` for standard input.
    pub scene: PathBuf,
    /// The picture to write (`.png`, or `.svg` for the vector export).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "960x640", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Which picture: `auto` (surface with its domain), `surface`, or `domain`.
    #[arg(long, default_value = "auto", value_parser = parse_view)]
    pub view: SceneView,
    /// Draw what the editor shows in this workspace (`composition`, `ffd` or `triangles`)
    /// after opening the scene: its 3-D view, or with `--view domain` its domain view.
    #[arg(long, value_name = "W", value_parser = parse_workspace)]
    pub workspace: Option<Workspace>,
    /// Leave out the title and caption.
    #[arg(long)]
    pub no_titles: bool,
    /// Write an animation: `teaching`, `de-casteljau` or `lesson` (SCENE is then a lesson).
    #[arg(long, value_name = "WHAT", value_parser = parse_animation)]
    pub animate: Option<Animation>,
    /// Frames of a `de-casteljau` animation.
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u32).range(2..=600))]
    pub frames: u32,
    /// How long each frame shows, in milliseconds.
    #[arg(long, value_name = "MS", default_value_t = 800, value_parser = clap::value_parser!(u16).range(10..))]
    pub delay: u16,
}

fn parse_animation(s: &str) -> Result<Animation, String> {
    match s {
        "teaching" => Ok(Animation::Teaching),
        "de-casteljau" | "de_casteljau" => Ok(Animation::DeCasteljau),
        "lesson" => Ok(Animation::Lesson),
        _ => Err(format!(
            "animation \"{s}\": use teaching, de-casteljau or lesson"
        )),
    }
}

/// Parses `WxH` (also `W×H`), each side 1–16384.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("size \"{s}\" is not WIDTHxHEIGHT, e.g. 1280x800");
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    let max = blossom_render::raster::MAX_SIDE;
    if w == 0 || h == 0 || w > max || h > max {
        return Err(format!("size {w}x{h}: each side must be 1–{max} pixels"));
    }
    Ok((w, h))
}

fn parse_view(s: &str) -> Result<SceneView, String> {
    match s {
        "auto" => Ok(SceneView::Auto),
        "surface" => Ok(SceneView::Surface),
        "domain" => Ok(SceneView::Domain),
        _ => Err(format!("view \"{s}\": use auto, surface or domain")),
    }
}

fn parse_workspace(s: &str) -> Result<Workspace, String> {
    match s {
        "composition" => Ok(Workspace::Composition),
        "ffd" => Ok(Workspace::Ffd),
        "triangles" => Ok(Workspace::Triangles),
        _ => Err(format!(
            "workspace \"{s}\": use composition, ffd or triangles"
        )),
    }
}

/// The display list `args` ask for: the scene's picture, or with `--workspace` the editor's.
fn display_list(text: &str, args: &RenderArgs) -> Result<DisplayList, CliError> {
    let scene = Scene::from_json(text).map_err(|e| CliError::Render(e.0))?;
    let mut list = match args.workspace {
        Some(w) => {
            let which = match args.view {
                SceneView::Domain => WorkspaceView::Domain,
                SceneView::Auto | SceneView::Surface => WorkspaceView::View3d,
            };
            editor::opened(&scene.document, w, which, ViewColors::LIGHT)
        }
        None => scene.display_list(&SceneOptions {
            view: args.view,
            ..Default::default()
        }),
    }
    .map_err(|e| CliError::Render(e.0))?;
    if args.no_titles {
        list.title = None;
        list.caption = None;
    }
    Ok(list)
}

/// Renders the scene `text` as `args` say and writes the output file.
pub fn run(text: &str, args: &RenderArgs) -> Result<Value, CliError> {
    if let Some(a) = args.animate {
        return animate(text, a, args);
    }
    let list = display_list(text, args)?;
    let opts = RenderOptions {
        width: args.size.0,
        height: args.size.1,
        titles: !args.no_titles,
    };
    let out = &args.output;
    let name = out.display().to_string();
    let ext = |x: &str| out.extension().is_some_and(|e| e.eq_ignore_ascii_case(x));
    let (is_svg, is_text) = (ext("svg"), ext("txt"));
    let bytes = if is_text {
        blossom_render::snapshot::to_text(&list).into_bytes()
    } else if is_svg {
        to_svg(&list, &opts).into_bytes()
    } else {
        let image = render(&list, &opts).map_err(|e| CliError::Render(e.to_string()))?;
        image
            .encode_png()
            .map_err(|e| CliError::Render(e.to_string()))?
    };
    std::fs::write(out, bytes)
        .map_err(|e| CliError::Render(format!("cannot write {name}: {e}")))?;
    Ok(json!({
        "output": name,
        "format": if is_text { "text" } else if is_svg { "svg" } else { "png" },
        "width": opts.width,
        "height": opts.height,
        "items": list.items.len(),
    }))
}

/// The display lists of an animation's frames ([`crate::picture::animation`]).
pub fn animation_frames(
    text: &str,
    what: Animation,
    args: &RenderArgs,
) -> Result<Vec<DisplayList>, CliError> {
    let opts = SceneOptions {
        view: args.view,
        ..Default::default()
    };
    if what == Animation::Lesson {
        let dir = if args.scene.as_os_str() == "-" {
            std::path::PathBuf::from(".")
        } else {
            args.scene
                .parent()
                .map(|p| p.to_path_buf())
                .unwrap_or_default()
        };
        let lesson = crate::lesson::parse(&args.scene.display().to_string(), text, |s| {
            let p = dir.join(s);
            std::fs::read_to_string(&p)
                .map(|t| (t, p.clone()))
                .map_err(|e| format!("cannot read its scene {}: {e}", p.display()))
        })
        .map_err(|e| CliError::Render(e.0))?;
        return animation::lesson_frames(&lesson, &opts).map_err(CliError::Render);
    }
    let scene = Scene::from_json(text).map_err(|e| CliError::Render(e.0))?;
    animation::scene_frames(&scene, what, args.frames as usize, &opts).map_err(CliError::Render)
}

fn animate(text: &str, what: Animation, args: &RenderArgs) -> Result<Value, CliError> {
    let lists = animation_frames(text, what, args)?;
    let opts = RenderOptions {
        width: args.size.0,
        height: args.size.1,
        titles: !args.no_titles,
    };
    let w = animation::write(&lists, &opts, &args.output, args.delay).map_err(CliError::Render)?;
    Ok(json!({
        "output": args.output.display().to_string(),
        "format": w.format,
        "frames": lists.len(),
        "files": w.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "width": opts.width,
        "height": opts.height,
        "delay_ms": args.delay,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_named_errors() {
        assert_eq!(parse_size("1280x800"), Ok((1280, 800)));
        assert_eq!(parse_size("64×48"), Ok((64, 48)));
        assert!(parse_size("1280").unwrap_err().contains("WIDTHxHEIGHT"));
        assert!(parse_size("0x10").unwrap_err().contains("1–16384"));
        assert!(parse_view("sideways").is_err());
    }

    #[test]
    fn renders_the_default_scene_to_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("blossom-render-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (file, fmt) in [("a.png", "png"), ("a.svg", "svg")] {
            let args = RenderArgs {
                scene: "-".into(),
                output: dir.join(file),
                size: (120, 80),
                view: SceneView::Auto,
                no_titles: false,
                workspace: None,
                animate: None,
                frames: 24,
                delay: 800,
            };
            let v = run(crate::document::DEFAULT_SCENE, &args).unwrap();
            assert_eq!(v["format"], fmt);
            assert!(std::fs::metadata(dir.join(file)).unwrap().len() > 100);
        }
        let png = std::fs::read(dir.join("a.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let bad = RenderArgs {
            scene: "-".into(),
            output: dir.join("b.png"),
            size: (10, 10),
            view: SceneView::Auto,
            no_titles: false,
            workspace: None,
            animate: None,
            frames: 24,
            delay: 800,
        };
        let e = run(r#"{"surfaces": []}"#, &bad).unwrap_err();
        assert!(e.to_string().contains("version"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn asset(name: &str) -> std::path::PathBuf {
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets")
            .join(name)
    }

    fn anim(scene: std::path::PathBuf, what: Animation, out: std::path::PathBuf) -> RenderArgs {
        RenderArgs {
            scene,
            output: out,
            size: (160, 120),
            view: SceneView::Auto,
            no_titles: false,
            workspace: None,
            animate: Some(what),
            frames: 5,
            delay: 500,
        }
    }

    #[test]
    fn animations_have_one_frame_per_stage_step_or_parameter() {
        let dir = std::env::temp_dir().join(format!("blossom-anim-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Lasser's Example 1: stages 0, 1, 2 (l = m = 2), then B_0..B_4 (degree 4).
        let scene = asset("lasser-example1.json");
        let text = std::fs::read_to_string(&scene).unwrap();
        let a = anim(scene.clone(), Animation::Teaching, dir.join("fig2.gif"));
        let v = run(&text, &a).unwrap();
        assert_eq!(v["frames"], 8);
        let bytes = std::fs::read(dir.join("fig2.gif")).unwrap();
        let mut d = gif::DecodeOptions::new()
            .read_info(std::io::Cursor::new(bytes))
            .unwrap();
        let mut n = 0;
        while d.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        assert_eq!(n, 8);
        // The same frames as numbered SVG files.
        let a = anim(scene, Animation::Teaching, dir.join("fig2.svg"));
        let v = run(&text, &a).unwrap();
        assert_eq!(v["files"].as_array().unwrap().len(), 8);
        assert!(dir.join("fig2-08.svg").exists());
        // Farin's Fig. 1: the parameter moves.
        let scene = asset("farin-fig1-de-casteljau.json");
        let text = std::fs::read_to_string(&scene).unwrap();
        let a = anim(scene, Animation::DeCasteljau, dir.join("fig1.png"));
        let lists = animation_frames(&text, Animation::DeCasteljau, &a).unwrap();
        assert_eq!(lists.len(), 5);
        assert_ne!(lists[0].items, lists[4].items);
        assert_eq!(run(&text, &a).unwrap()["format"], "apng");
        // A lesson: one frame per step.
        let lesson = asset("lessons/02-lasser-example1.json");
        let text = std::fs::read_to_string(&lesson).unwrap();
        let a = anim(lesson, Animation::Lesson, dir.join("lesson.gif"));
        let lists = animation_frames(&text, Animation::Lesson, &a).unwrap();
        assert_eq!(lists.len(), 6);
        assert!(lists[4].caption.as_deref().unwrap().contains("Step 5 of 6"));
        // Refusals name the problem.
        let a = anim("x.json".into(), Animation::Teaching, dir.join("x.jpg"));
        let e = run(crate::document::DEFAULT_SCENE, &a)
            .unwrap_err()
            .to_string();
        assert!(e.contains(".gif"), "{e}");
        let a = anim("x.json".into(), Animation::Teaching, dir.join("x.gif"));
        let e = run(r#"{"version": 1}"#, &a).unwrap_err().to_string();
        assert!(e.contains("Bézier curve"), "{e}");
        assert!(parse_animation("spin").unwrap_err().contains("teaching"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
