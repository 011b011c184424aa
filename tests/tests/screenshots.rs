//! Picture regression suite, at two levels:
//!
//! * **Pixels**: every scene renders headlessly with tiny-skia and must match its golden PNG
//!   in `tests/snapshots/` within [`Tolerance::default`] (scattered antialiasing noise passes,
//!   any connected cluster of more than three changed pixels fails). On a mismatch the test
//!   writes `<name>.new.png` and `<name>.diff.png` next to the golden and names them.
//! * **Display lists**: every scene's display list, written as stable text
//!   ([`blossom_render::snapshot`]), must equal `tests/snapshots/lists/<name>.txt` exactly; a
//!   mismatch prints a line diff and writes `<name>.new.txt`.
//!
//! * **The editor's views**: each scene in the workspace it opens in, as the window shows it
//!   ([`blossom_app::picture::editor`]), must match `tests/snapshots/editor-<name>-<view>.png`
//!   and its display list `tests/snapshots/lists/editor-<name>-<view>.txt`.
//!
//! The files under `tests/snapshots/` are exactly the goldens these tests and
//! `readme_example.rs` check ([`goldens`]): an orphan or a missing one fails.
//!
//! `UPDATE_SNAPSHOTS=missing cargo test -p blossom-tests --test screenshots` writes the
//! goldens that do not exist yet (a new scene's); `UPDATE_SNAPSHOTS=1` also rewrites those that
//! differ beyond the tolerance, never one that matches. A run that wrote files fails with
//! their list (look at each before committing it, then run again without the variable); with
//! `CI` set an update is refused.

use blossom::curve::{BezierCurve, de_casteljau};
use blossom::glam::{DVec2, DVec3};
use blossom_app::document::Workspace;
use blossom_app::picture::editor::{ViewColors, WorkspaceView, opened};
use blossom_app::picture::scene::{Scene, SceneOptions};
use blossom_render::{
    Camera, Color, DisplayList, GoldenOutcome, RenderOptions, RgbaImage, SnapshotOutcome,
    Tolerance, check_golden, check_snapshot, compare_images, render, snapshot,
};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Golden size: small, so the repository stays light and the suite fast.
const SIZE: (u32, u32) = (480, 320);

fn snapshots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("snapshots")
}

/// What the golden checks of one test found: the failures, and the files an update wrote.
#[derive(Default)]
struct Checks {
    failures: Vec<String>,
    written: Vec<String>,
}

impl Checks {
    /// Checks `image` against the golden PNG `golden`.
    fn image(&mut self, image: &RgbaImage, golden: &Path) {
        match check_golden(image, golden, Tolerance::default()) {
            Ok(GoldenOutcome::Matched(_)) => {}
            Ok(GoldenOutcome::Updated { golden, reason }) => self
                .written
                .push(format!("{} ({reason})", golden.display())),
            Err(e) => self.failures.push(e.to_string()),
        }
    }

    /// Checks the display list `list` against the snapshot file `file`.
    fn list(&mut self, list: &DisplayList, file: &Path) {
        match check_snapshot(list, file) {
            Ok(SnapshotOutcome::Matched) => {}
            Ok(SnapshotOutcome::Updated { file, reason }) => {
                self.written.push(format!("{} ({reason})", file.display()))
            }
            Err(e) => self.failures.push(e.to_string()),
        }
    }

    /// Fails with every failure, and with the list of the files an update wrote.
    fn finish(mut self) {
        if !self.written.is_empty() {
            self.failures.push(format!(
                "UPDATE_SNAPSHOTS wrote {} file(s); look at each, then run again without it:\n  {}",
                self.written.len(),
                self.written.join("\n  ")
            ));
        }
        assert!(self.failures.is_empty(), "{}", self.failures.join("\n"));
    }
}

fn assert_snapshot(name: &str, list: &DisplayList) {
    let image = render(list, &RenderOptions::new(SIZE.0, SIZE.1)).unwrap();
    let mut checks = Checks::default();
    checks.image(&image, &snapshots().join(format!("{name}.png")));
    checks.finish();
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
    let mut checks = Checks::default();
    for (name, text) in &scenes {
        let scene = match Scene::from_json(text) {
            Ok(s) => s,
            Err(e) => {
                checks.failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        if scene.document.title.is_empty() || scene.caption.is_none() {
            checks.failures.push(format!(
                "{name}: a scene needs a \"title\" and a \"caption\""
            ));
        }
        let list = match scene.display_list(&SceneOptions::default()) {
            Ok(l) => l,
            Err(e) => {
                checks.failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        let image = render(&list, &RenderOptions::new(SIZE.0, SIZE.1)).unwrap();
        checks.image(&image, &snapshots().join(format!("scene-{name}.png")));
        checks.list(&list, &snapshots().join(format!("lists/{name}.txt")));
    }
    checks.finish();
}

/// The scenes that the editor shows by their own picture (Farin's Figs. 1, 3–5): their
/// workspace has no domain view of the document.
const NO_DOMAIN_VIEW: [&str; 4] = [
    "farin-fig1-de-casteljau",
    "farin-fig3-triangle",
    "farin-fig4-elevation",
    "farin-fig5-triangle-de-casteljau",
];

/// The golden files of the README example (`readme_example.rs`).
const README_GOLDENS: [&str; 4] = [
    "readme-default.png",
    "readme-parabola.png",
    "readme-parabola.txt",
    "readme-patch.png",
];

/// The editor's views of the scene `name`: the 3-D view, and the domain view (the
/// triangulation's plane in the triangles workspace) except in the FFD workspace, which has
/// only its 3-D view, and in the scenes of [`NO_DOMAIN_VIEW`].
fn editor_views(name: &str, ws: Workspace) -> Vec<(WorkspaceView, &'static str)> {
    let mut views = vec![(WorkspaceView::View3d, "3d")];
    if ws != Workspace::Ffd && !NO_DOMAIN_VIEW.contains(&name) {
        views.push((WorkspaceView::Domain, "domain"));
    }
    views
}

/// Every golden file the picture tests check, relative to `tests/snapshots/`.
fn goldens() -> BTreeSet<String> {
    let mut out: BTreeSet<String> = ["api_curves_2d.png", "api_surface_3d.png"]
        .into_iter()
        .chain(README_GOLDENS)
        .map(String::from)
        .collect();
    for (name, text) in asset_scenes() {
        out.insert(format!("scene-{name}.png"));
        out.insert(format!("lists/{name}.txt"));
        let ws = blossom_app::document::Document::from_json(&text)
            .map(|d| d.view.workspace)
            .unwrap_or_default();
        for (_, view) in editor_views(&name, ws) {
            out.insert(format!("editor-{name}-{view}.png"));
            out.insert(format!("lists/editor-{name}-{view}.txt"));
        }
    }
    out
}

/// The files under `tests/snapshots/` (what a failed check writes beside a golden left out).
fn golden_files(dir: &Path, prefix: &str, out: &mut BTreeSet<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            golden_files(&path, &format!("{prefix}{name}/"), out);
        } else if ![".new.png", ".diff.png", ".new.txt"]
            .iter()
            .any(|s| name.ends_with(s))
        {
            out.insert(format!("{prefix}{name}"));
        }
    }
}

/// The golden files are exactly those the tests check: a file no test reads (a scene that
/// was removed or renamed) and a golden that is missing both fail.
#[test]
fn the_golden_files_are_exactly_the_checked_ones() {
    let expected = goldens();
    let mut found = BTreeSet::new();
    golden_files(&snapshots(), "", &mut found);
    let orphans: Vec<&String> = found.difference(&expected).collect();
    let missing: Vec<&String> = expected.difference(&found).collect();
    assert!(
        orphans.is_empty() && missing.is_empty(),
        "golden files that no test checks: {orphans:?}; goldens missing: {missing:?}"
    );
    // Each example scene has its scene picture, its list and its editor views.
    assert!(
        expected.len() >= 4 * asset_scenes().len(),
        "{}",
        expected.len()
    );
}

/// The editor's views of every example scene in the workspace it opens in
/// ([`editor_views`]), rendered by tiny-skia at the golden size, must match
/// `tests/snapshots/editor-<name>-<view>.png`, and their display lists
/// `tests/snapshots/lists/editor-<name>-<view>.txt`. These are the lists the window paints
/// (the editor-equals-render test of the app checks that for every workspace), so the goldens
/// guard the picture users see. A scene of [`NO_DOMAIN_VIEW`] must answer that it has none.
#[test]
fn editor_views_match_their_goldens() {
    let mut checks = Checks::default();
    for (name, text) in asset_scenes() {
        let doc = match blossom_app::document::Document::from_json(&text) {
            Ok(d) => d,
            Err(e) => {
                checks.failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        let ws = doc.view.workspace;
        if NO_DOMAIN_VIEW.contains(&name.as_str()) {
            match opened(&doc, ws, WorkspaceView::Domain, ViewColors::LIGHT) {
                Err(e) if e.0.contains("no domain view") => {}
                other => checks.failures.push(format!(
                    "{name} is listed without a domain view, but the editor answers {:?}",
                    other.map(|l| l.items.len())
                )),
            }
        }
        for (which, view) in editor_views(&name, ws) {
            let list = match opened(&doc, ws, which, ViewColors::LIGHT) {
                Ok(l) => l,
                Err(e) => {
                    checks.failures.push(format!("{name} {view}: {e}"));
                    continue;
                }
            };
            let image = render(&list, &RenderOptions::new(SIZE.0, SIZE.1)).unwrap();
            checks.image(
                &image,
                &snapshots().join(format!("editor-{name}-{view}.png")),
            );
            let file = snapshots().join(format!("lists/editor-{name}-{view}.txt"));
            checks.list(&list, &file);
        }
    }
    checks.finish();
}

/// The default scene's display list, and what a user's regression test must catch: a
/// one-digit change of the caption and one domain control point moved by 1e-3 of the view
/// both fail the display-list snapshot *and* the pixel comparison at the golden size, and a
/// colour change fails both too; rendering the unchanged list passes both.
#[test]
fn regression_checks_catch_a_digit_a_small_move_and_a_colour() {
    use blossom_app::picture::scene::SceneView;
    let list_of = |edit: &dyn Fn(&mut serde_json::Value), view: SceneView| {
        let mut v: serde_json::Value =
            serde_json::from_str(blossom_app::document::DEFAULT_SCENE).unwrap();
        edit(&mut v);
        let scene = Scene::from_json(&v.to_string()).unwrap();
        let opts = SceneOptions {
            view,
            ..SceneOptions::default()
        };
        scene.display_list(&opts).unwrap()
    };
    let doc = |edit: &dyn Fn(&mut serde_json::Value)| list_of(edit, SceneView::Auto);
    let base = doc(&|_| {});
    let opts = RenderOptions::new(SIZE.0, SIZE.1);
    let base_img = render(&base, &opts).unwrap();
    assert!(
        compare_images(
            &render(&base, &opts).unwrap(),
            &base_img,
            Tolerance::default()
        )
        .unwrap()
        .matches()
    );
    // One digit of the caption.
    let digit = doc(&|v| {
        let c = v["caption"].as_str().unwrap().to_string();
        let pos = c
            .find(|ch: char| ch.is_ascii_digit())
            .expect("a digit in the caption");
        let d = c.as_bytes()[pos];
        let mut c2 = c.into_bytes();
        c2[pos] = if d == b'9' { b'8' } else { d + 1 };
        v["caption"] = String::from_utf8(c2).unwrap().into();
    });
    // One domain control point moved by 1e-3 of the view: the domain picture, whose view is
    // the parameter square (with a margin), so 1e-3 there is 1e-3 of the picture's extent.
    let nudge = |v: &mut serde_json::Value| {
        let p = &mut v["curves"][0]["object"]["points"][1][0];
        *p = (p.as_f64().unwrap() + 1e-3).into();
    };
    let domain = list_of(&|_| {}, SceneView::Domain);
    let domain_moved = list_of(&nudge, SceneView::Domain);
    let moved = doc(&nudge);
    // The composed curve's colour.
    let recoloured = doc(&|v| v["curves"][0]["color"] = serde_json::json!([40, 150, 90]));
    let base_text = snapshot::to_text(&base);
    // The display-list snapshot sees all three, in the whole scene picture.
    for (what, list) in [("digit", &digit), ("move", &moved), ("colour", &recoloured)] {
        assert_ne!(
            snapshot::to_text(list),
            base_text,
            "{what}: the snapshot must change"
        );
    }
    // The pixel check at the golden size: the digit and the colour in the scene picture, the
    // move in the picture whose view it is 1e-3 of.
    let domain_img = render(&domain, &opts).unwrap();
    for (what, list, base_img) in [
        ("digit", &digit, &base_img),
        ("colour", &recoloured, &base_img),
        ("move", &domain_moved, &domain_img),
    ] {
        let img = render(list, &opts).unwrap();
        let c = compare_images(&img, base_img, Tolerance::default()).unwrap();
        assert!(!c.matches(), "{what}: the pixel check must fail, but {c}");
        // The old rule alone (0.1 % of the pixels) let each of these pass.
        let old = compare_images(&img, base_img, Tolerance::fraction_only(16, 0.001)).unwrap();
        println!(
            "{what}: {c}; fraction rule alone matches: {}",
            old.matches()
        );
    }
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

/// Every text the pictures can show exists in the shipped font: the title, caption and every
/// label of every example scene in every view, with labels and nets on and off, and every
/// string literal of the picture code (labels built from format strings). A missing glyph
/// would be drawn as the font's empty box.
#[test]
fn every_drawn_text_has_glyphs_in_the_shipped_font() {
    use blossom_app::picture::scene::SceneView;
    use blossom_render::text::missing_glyphs;
    let mut texts: Vec<(String, String)> = Vec::new();
    for (name, json) in asset_scenes() {
        let scene = Scene::from_json(&json).unwrap();
        for view in [SceneView::Auto, SceneView::Surface, SceneView::Domain] {
            for on in [false, true] {
                let opts = SceneOptions {
                    view,
                    nets: Some(on),
                    composed_nets: Some(on),
                    labels: Some(on),
                    ..SceneOptions::default()
                };
                let Ok(list) = scene.display_list(&opts) else {
                    continue; // a view the scene does not have (e.g. no domain)
                };
                let mut push = |t: &str| texts.push((format!("{name} ({view:?})"), t.to_string()));
                list.title.as_deref().map(&mut push);
                list.caption.as_deref().map(&mut push);
                for item in &list.items {
                    if let blossom_render::Item::Label { text, .. } = item {
                        push(text);
                    }
                }
            }
        }
    }
    // String literals of the picture code.
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../crates/app/src/picture");
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let code = std::fs::read_to_string(&path).unwrap();
        // Literals on code lines (comments are not drawn); a line with an odd number of
        // quotes continues a string over lines and is left out.
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            let line = line.split(" // ").next().unwrap_or(line);
            if line.matches('"').count() % 2 == 1 {
                continue;
            }
            for (k, lit) in line.split('"').enumerate() {
                if k % 2 == 1 {
                    texts.push((path.display().to_string(), lit.to_string()));
                }
            }
        }
    }
    assert!(texts.len() > 500, "only {} texts found", texts.len());
    let mut failures: Vec<String> = texts
        .iter()
        .filter_map(|(whence, t)| {
            let m = missing_glyphs(t);
            (!m.is_empty()).then(|| format!("{whence}: {t:?} lacks {m:?}"))
        })
        .collect();
    failures.sort();
    failures.dedup();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
