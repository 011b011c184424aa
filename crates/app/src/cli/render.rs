//! `blossom render SCENE -o OUT.png [--size WxH]` (DESIGN.md §6): a headless picture of a
//! saved scene, drawn by the tiny-skia back end of [`crate::render`] — the same bytes every
//! run on the same machine. An output name ending in `.svg` writes the SVG export instead.
//! Prints `{"output": ..., "format": "png"|"svg", "width": w, "height": h, "items": n}`.

use super::CliError;
use crate::render::scene::{Scene, SceneOptions, SceneView};
use crate::render::{RenderOptions, render, to_svg};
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
    /// Leave out the title and caption.
    #[arg(long)]
    pub no_titles: bool,
}

/// Parses `WxH` (also `W×H`), each side 1–16384.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("size \"{s}\" is not WIDTHxHEIGHT, e.g. 1280x800");
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    let max = crate::render::raster::MAX_SIDE;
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

/// Renders the scene `text` as `args` say and writes the output file.
pub fn run(text: &str, args: &RenderArgs) -> Result<Value, CliError> {
    let scene = Scene::from_json(text).map_err(|e| CliError::Render(e.0))?;
    let list = scene
        .display_list(&SceneOptions {
            view: args.view,
            ..Default::default()
        })
        .map_err(|e| CliError::Render(e.0))?;
    let opts = RenderOptions {
        width: args.size.0,
        height: args.size.1,
        titles: !args.no_titles,
    };
    let out = &args.output;
    let name = out.display().to_string();
    let is_svg = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let bytes = if is_svg {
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
        "format": if is_svg { "svg" } else { "png" },
        "width": opts.width,
        "height": opts.height,
        "items": list.items.len(),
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
        };
        let e = run(r#"{"surfaces": []}"#, &bad).unwrap_err();
        assert!(e.to_string().contains("version"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
