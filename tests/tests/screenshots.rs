//! Screenshot regression suite (issue 9): every scene renders headlessly with tiny-skia and
//! must match its golden PNG in `tests/snapshots/` within [`Tolerance::default`]. On a
//! mismatch the test writes `<name>.new.png` and `<name>.diff.png` next to the golden and
//! names them; `UPDATE_SNAPSHOTS=1 cargo test -p blossom-tests --test screenshots` rewrites
//! the goldens (look at every one before committing it).

use blossom::curve::{BezierCurve, de_casteljau};
use blossom::glam::{DVec2, DVec3};
use blossom_app::render::scene::{Scene, SceneOptions};
use blossom_app::render::{
    Camera, Color, DisplayList, RenderOptions, Tolerance, check_golden, render,
};
use std::path::PathBuf;

/// Golden size: small, so the repository stays light and the suite fast.
const SIZE: (u32, u32) = (480, 320);

fn snapshots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("snapshots")
}

fn assert_snapshot(name: &str, list: &DisplayList) {
    let image = render(list, &RenderOptions::new(SIZE.0, SIZE.1)).unwrap();
    let golden = snapshots().join(format!("{name}.png"));
    if let Err(e) = check_golden(&image, &golden, Tolerance::default()) {
        panic!("{e}");
    }
}

/// A hand-made 2D list through the public API: two Bézier curves with control polygons and
/// labels.
fn curves_2d() -> DisplayList {
    let mut l = DisplayList::plane(DVec2::new(-0.05, -0.05), DVec2::new(1.05, 1.05))
        .titled("Bézier curves (display-list API)")
        .captioned(
            "A cubic and a quadratic with their control polygons; labels use the shipped font.",
        );
    let cubic = BezierCurve::new(vec![
        DVec2::new(0.0, 0.1),
        DVec2::new(0.25, 0.95),
        DVec2::new(0.7, -0.05),
        DVec2::new(1.0, 0.8),
    ])
    .unwrap();
    let quad = BezierCurve::new(vec![
        DVec2::new(0.1, 0.6),
        DVec2::new(0.5, 1.0),
        DVec2::new(0.9, 0.3),
    ])
    .unwrap();
    l.control_polygon(cubic.points());
    l.bezier_curve(&cubic, 3.0, Color::ROSE);
    l.control_polygon(quad.points());
    l.bezier_curve(&quad, 2.0, Color::GREEN);
    for (i, p) in cubic.points().iter().enumerate() {
        l.label(*p, format!("b{i}"));
    }
    l
}

fn bicubic_net() -> Vec<DVec3> {
    let mut net = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            let (x, y) = (i as f64 / 3.0, j as f64 / 3.0);
            let z = if (1..3).contains(&i) && (1..3).contains(&j) {
                0.6
            } else {
                0.0
            } - 0.25 * (i == 3 && j == 0) as i32 as f64;
            net.push(DVec3::new(x, y, z));
        }
    }
    net
}

/// Tensor evaluation by de Casteljau along each row, then along the column of results.
fn eval_net(net: &[DVec3], u: f64, v: f64) -> DVec3 {
    let rows: Vec<DVec3> = (0..4)
        .map(|i| de_casteljau(&net[i * 4..i * 4 + 4], v))
        .collect();
    de_casteljau(&rows, u)
}

/// A hand-made 3D list: a shaded bicubic patch with isolines, control net and a curve.
fn surface_3d() -> DisplayList {
    let net = bicubic_net();
    let f = |u: f64, v: f64| eval_net(&net, u, v);
    let mut l = DisplayList::with_camera(Camera::fit(
        DVec3::new(0.0, 0.0, -0.25),
        DVec3::new(1.0, 1.0, 0.5),
        -60.0,
        30.0,
    ))
    .titled("Bicubic patch (3D display list)")
    .captioned("Depth-sorted Lambert-shaded triangles, isoparametric lines and the control net.");
    l.parametric_surface(f, 24, 24, Color::SURFACE);
    l.isolines(f, 6, 48, 0.8, Color::rgb(90, 100, 130));
    l.control_net(&net, 4, 4);
    let curve: Vec<DVec3> = (0..=96)
        .map(|k| {
            let t = k as f64 / 96.0;
            f(
                0.15 + 0.7 * t,
                0.5 + 0.35 * (std::f64::consts::TAU * t).sin(),
            )
        })
        .collect();
    l.polyline(&curve, 2.5, Color::ROSE);
    l
}

#[test]
fn api_curves_2d() {
    assert_snapshot("api_curves_2d", &curves_2d());
}

#[test]
fn api_surface_3d() {
    assert_snapshot("api_surface_3d", &surface_3d());
}

/// The example scenes under `assets/` (every `*.json`), sorted by name.
fn asset_scenes() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "json").then(|| {
                let name = p.file_stem().unwrap().to_string_lossy().into_owned();
                (name, std::fs::read_to_string(&p).unwrap())
            })
        })
        .collect();
    out.sort();
    out
}

/// Every example scene renders, has a title and a caption, and matches its golden
/// `tests/snapshots/scene-<name>.png`. All scenes are checked before the test fails, and
/// the failure lists each one with the files it wrote.
#[test]
fn example_scenes_match_their_goldens() {
    let scenes = asset_scenes();
    assert!(
        scenes.len() >= 5,
        "expected the example scenes, found {scenes:?}"
    );
    let mut failures = Vec::new();
    for (name, text) in &scenes {
        let scene = match Scene::from_json(text) {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        if scene.document.title.is_empty() || scene.caption.is_none() {
            failures.push(format!(
                "{name}: a scene needs a \"title\" and a \"caption\""
            ));
        }
        let list = match scene.display_list(&SceneOptions::default()) {
            Ok(l) => l,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        let image = render(&list, &RenderOptions::new(SIZE.0, SIZE.1)).unwrap();
        let golden = snapshots().join(format!("scene-{name}.png"));
        if let Err(e) = check_golden(&image, &golden, Tolerance::default()) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Rendering is deterministic byte for byte: the same scene twice gives the same PNG.
#[test]
fn rendering_is_byte_for_byte_deterministic() {
    let scene = Scene::from_json(blossom_app::document::DEFAULT_SCENE).unwrap();
    let list = scene.display_list(&SceneOptions::default()).unwrap();
    let opts = RenderOptions::new(SIZE.0, SIZE.1);
    let a = render(&list, &opts).unwrap().encode_png().unwrap();
    let b = render(&list, &opts).unwrap().encode_png().unwrap();
    assert_eq!(a, b);
}
