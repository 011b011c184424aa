//! The computations whose results are records (spline composition, joins, dimensions) and
//! scene pictures, through the command line's own code: the input is the JSON of
//! docs/FORMATS.md §6 (exact numbers as strings), the output the JSON the command line prints.

use crate::errors::{Failure, kind, run};
use blossom_app::cli;
use blossom_app::picture::scene::{Scene, SceneOptions, SceneView};
use blossom_render::{RenderOptions, render, to_svg};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// Runs the subcommand `command` (`compose`, `join`, `dimension` or `clough-tocher`) on the
/// JSON input `text` and returns its JSON output.
#[pyfunction]
#[pyo3(name = "cli")]
pub fn run_cli(py: Python<'_>, command: &str, text: String) -> PyResult<String> {
    let command = command.to_string();
    run(py, move || {
        let out = match command.as_str() {
            "compose" => cli::compose::run(&text, None)?,
            "join" => cli::join::run(&text, None)?,
            "dimension" => cli::dimension::run(&text, None)?,
            "clough-tocher" => cli::clough_tocher::run(&text, None)?,
            other => return Err(kind("InputError", format!("unknown command {other:?}"))),
        };
        Ok(out.to_string())
    })
}

/// A scene document (JSON text) drawn as PNG, SVG or display-list text (`format` "png",
/// "svg" or "text"), `width`×`height` pixels, with the view `auto`, `surface` or `domain`.
#[pyfunction]
#[pyo3(signature = (text, format="png", width=960, height=640, view="auto", titles=true))]
pub fn render_scene<'py>(
    py: Python<'py>,
    text: String,
    format: &str,
    width: u32,
    height: u32,
    view: &str,
    titles: bool,
) -> PyResult<Bound<'py, PyBytes>> {
    let (format, view) = (format.to_string(), view.to_string());
    let bytes = run(py, move || {
        if !(1..=16384).contains(&width) || !(1..=16384).contains(&height) {
            return Err(kind(
                "InputError",
                format!("size {width}x{height}: each side must be 1 to 16384 pixels"),
            ));
        }
        let view = match view.as_str() {
            "auto" => SceneView::Auto,
            "surface" => SceneView::Surface,
            "domain" => SceneView::Domain,
            v => {
                return Err(kind(
                    "InputError",
                    format!("view \"{v}\": use auto, surface or domain"),
                ));
            }
        };
        let scene = Scene::from_json(&text).map_err(|e| kind("InputError", e.0))?;
        let mut list = scene
            .display_list(&SceneOptions {
                view,
                ..Default::default()
            })
            .map_err(|e| kind("InputError", e.0))?;
        if !titles {
            list.title = None;
            list.caption = None;
        }
        let opts = RenderOptions {
            width,
            height,
            titles,
        };
        match format.as_str() {
            "png" => render(&list, &opts)
                .map_err(|e| kind("InputError", e.to_string()))?
                .encode_png()
                .map_err(|e| kind("InputError", e.to_string())),
            "svg" => Ok(to_svg(&list, &opts).into_bytes()),
            "text" => Ok(blossom_render::snapshot::to_text(&list).into_bytes()),
            f => Err(kind(
                "InputError",
                format!("format \"{f}\": use png, svg or text"),
            )),
        }
    })?;
    Ok(PyBytes::new(py, &bytes))
}

/// Panics inside a native call, for the test that a panic becomes `InternalError`.
#[pyfunction]
pub fn panic_for_test(py: Python<'_>) -> PyResult<()> {
    run(py, || -> Result<(), Failure> {
        let v: Vec<u8> = Vec::new();
        let i = v.len() + 1;
        if v.get(i).is_none() {
            panic!("index {i} out of range (deliberate)");
        }
        Ok(())
    })
}
