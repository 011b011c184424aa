//! CPU time per editor frame while a control point is dragged (issue 7's benchmark).
//!
//! Runs the editor's frame function headless (an `egui::Context` at 1280×800, no GPU) and
//! times each frame in three parts: the UI pass (`Context::run`: widgets, the composition
//! cache, the 3-D projection and shape building), egui's tessellation of the shapes into
//! triangles (`Context::tessellate`), and — measured separately on the same edits — the
//! recomposition and surface tessellation alone (`Composer::update`). The GPU upload and
//! draw are not included.
//!
//! Scenes: the default scene (a domain point dragged with real pointer events), the FFD vase
//! (an interior lattice point moved every frame: 8 bicubic patches recomposed to degree
//! (18, 18)) and the FFD teapot (32 bicubic patches in a tricubic lattice, degree (27, 27)).
//! The 3-D view goes through the display-list widget's painter path here (no GPU): display
//! list, `Frame::build` (projection, shading, depth sort) and egui shapes are all in "UI".
//! Baseline, measured in the same run: an idle frame of the same scene (nothing changed, the
//! composition cached). The table prints medians and the ratio drag / idle.
//!
//! `cargo bench -p blossom-app --bench frame` (about 20 s).

use blossom::glam::DVec2;
use blossom_app::document::Document;
use blossom_app::format::{Num, ObjectJson};
use blossom_app::gui::{Composer, DomainMap, EditorApp};
use eframe::egui;
use std::time::{Duration, Instant};

const FRAMES: usize = 200;

#[derive(Default)]
struct Times {
    ui: Vec<Duration>,
    tess: Vec<Duration>,
}

fn median(v: &mut [Duration]) -> f64 {
    v.sort_unstable();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn input(events: Vec<egui::Event>, frame: usize) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 800.0),
        )),
        time: Some(frame as f64 / 60.0),
        events,
        ..Default::default()
    }
}

fn frame(
    ctx: &egui::Context,
    app: &mut EditorApp,
    events: Vec<egui::Event>,
    n: usize,
    t: &mut Times,
) {
    let t0 = Instant::now();
    let mut out = ctx.run_ui(input(events, n), |ui| app.show(ui));
    let t1 = Instant::now();
    out.textures_delta.clear(); // no renderer: nothing uploads the font atlas
    let prims = ctx.tessellate(out.shapes, out.pixels_per_point);
    let t2 = Instant::now();
    std::hint::black_box(prims);
    t.ui.push(t1 - t0);
    t.tess.push(t2 - t1);
}

fn load(path: &str) -> Document {
    let full = format!("{}/../../assets/{path}", env!("CARGO_MANIFEST_DIR"));
    Document::load(std::path::Path::new(&full)).expect("example scene")
}

fn new_app(doc: Document) -> (egui::Context, EditorApp) {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(None);
    app.set_document(doc, None);
    // Warm up: fonts, layout caches, first composition.
    for n in 0..5 {
        let mut out = ctx.run_ui(input(vec![], n), |ui| app.show(ui));
        out.textures_delta.clear();
    }
    (ctx, app)
}

/// Drags control point 1 of curve 0 around a circle with pointer events.
fn bench_default() -> (Times, Times, Vec<Duration>) {
    let (ctx, mut app) = new_app(Document::default_scene());
    let mut idle = Times::default();
    for n in 0..FRAMES {
        frame(&ctx, &mut app, vec![], 10 + n, &mut idle);
    }
    let map = DomainMap::fit(app.domain_rect.expect("domain drawn"));
    let start = app.doc.curve_net(0).unwrap().points[1];
    let at = |k: usize| {
        let a = k as f64 * 0.05;
        map.to_screen(DVec2::new(0.5, 0.5) + DVec2::new(a.cos(), a.sin()) * 0.3)
    };
    let mut drag = Times::default();
    let p0 = map.to_screen(start);
    let mut n = 1000;
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    let mut scratch = Times::default();
    frame(
        &ctx,
        &mut app,
        vec![egui::Event::PointerMoved(p0)],
        n,
        &mut scratch,
    );
    frame(&ctx, &mut app, vec![press(p0, true)], n + 1, &mut scratch);
    n += 2;
    for k in 0..FRAMES {
        frame(
            &ctx,
            &mut app,
            vec![egui::Event::PointerMoved(at(k))],
            n + k,
            &mut drag,
        );
    }
    frame(
        &ctx,
        &mut app,
        vec![press(at(FRAMES), false)],
        n + FRAMES,
        &mut scratch,
    );
    assert_ne!(
        app.doc.curve_net(0).unwrap().points[1],
        start,
        "the drag moved the point"
    );
    // Recomposition alone, on the same kind of edit.
    let mut doc = app.doc.clone();
    let mut composer = Composer::default();
    composer.update(&doc);
    let mut compose = Vec::new();
    for k in 0..FRAMES {
        let mut net = doc.curve_net(0).unwrap();
        net.points[1] = DVec2::new(0.5, 0.5) + DVec2::new((k as f64).cos(), (k as f64).sin()) * 0.3;
        doc.set_curve_net(0, &net);
        let t0 = Instant::now();
        composer.update(&doc);
        compose.push(t0.elapsed());
    }
    (idle, drag, compose)
}

/// Moves one interior lattice point on a small circle around its place (as a drag does).
fn move_lattice_point(doc: &mut Document, k: usize, centre: &[f64; 3], index: usize) {
    let ObjectJson::Tensor(t) = &mut doc.volumes[0].lattice else {
        unreachable!("the FFD scenes have a tensor lattice")
    };
    let a = k as f64 * 0.07;
    t.points[index] = vec![
        Num::Float(centre[0] + 0.15 * a.cos()),
        Num::Float(centre[1] + 0.15 * a.sin()),
        Num::Float(centre[2]),
    ];
}

/// An interior lattice point (index (1, 1, 1)) and its position.
fn interior_point(doc: &Document) -> (usize, [f64; 3]) {
    let ObjectJson::Tensor(t) = &doc.volumes[0].lattice else {
        unreachable!("the FFD scenes have a tensor lattice")
    };
    let (m, n) = (t.degree[1] + 1, t.degree[2] + 1);
    let index = (m + 1) * n + 1;
    let p = &t.points[index];
    (index, [p[0].to_f64(), p[1].to_f64(), p[2].to_f64()])
}

/// Moves an interior lattice point every frame (as a drag does) in an FFD scene.
fn bench_ffd(scene: &str) -> (Times, Times, Vec<Duration>) {
    let (ctx, mut app) = new_app(load(scene));
    let (index, centre) = interior_point(&app.doc);
    let mut idle = Times::default();
    for n in 0..FRAMES {
        frame(&ctx, &mut app, vec![], 10 + n, &mut idle);
    }
    let mut drag = Times::default();
    for k in 0..FRAMES {
        move_lattice_point(&mut app.doc, k, &centre, index);
        frame(&ctx, &mut app, vec![], 1000 + k, &mut drag);
    }
    let mut doc = app.doc.clone();
    let mut composer = Composer::default();
    composer.update(&doc);
    let mut compose = Vec::new();
    for k in 0..FRAMES {
        move_lattice_point(&mut doc, k + 500, &centre, index);
        let t0 = Instant::now();
        composer.update(&doc);
        compose.push(t0.elapsed());
    }
    (idle, drag, compose)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing useful: run once
    // quickly in that case.
    println!("editor frame CPU time at 1280x800 (median of {FRAMES} frames, ms)");
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>12} {:>12} {:>14}",
        "scene", "idle", "drag", "drag UI", "drag tess.", "recompose", "drag/idle"
    );
    for (name, (mut idle, mut drag, mut compose)) in [
        ("default", bench_default()),
        ("ffd-vase", bench_ffd("ffd-vase.json")),
        ("ffd-teapot", bench_ffd("ffd-teapot.json")),
    ] {
        let idle_total: Vec<Duration> = idle
            .ui
            .iter()
            .zip(&idle.tess)
            .map(|(a, b)| *a + *b)
            .collect();
        let mut idle_total = idle_total;
        let mut drag_total: Vec<Duration> = drag
            .ui
            .iter()
            .zip(&drag.tess)
            .map(|(a, b)| *a + *b)
            .collect();
        let i = median(&mut idle_total);
        let d = median(&mut drag_total);
        println!(
            "{:<16} {:>10.3} {:>10.3} {:>10.3} {:>12.3} {:>12.3} {:>13.2}x",
            name,
            i,
            d,
            median(&mut drag.ui),
            median(&mut drag.tess),
            median(&mut compose),
            d / i
        );
        let _ = median(&mut idle.ui);
    }
}
