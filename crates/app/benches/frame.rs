//! CPU time per editor frame while a control point is dragged, against a frame budget of
//! 8 ms.
//!
//! Runs the editor's frame function headless (an `egui::Context` at 1280×800, no window) and
//! times each frame in two parts: the UI pass (`Context::run`: widgets, the composition cache,
//! the display list and the 3-D view's drawing data) and egui's tessellation of the shapes
//! (`Context::tessellate`); and, separately on the same kind of edits, the recomposition and
//! surface tessellation alone (`Derived::update`).
//!
//! Two drawing paths of the 3-D view, each measured in the same run:
//! * **window**: what the eframe window does (`EditorApp::gpu` set, as `gpu::init` does with a
//!   wgpu render state): meshes and solid lines become the GPU vertex stream
//!   (`gui::gpu::vertices`, reused while the list and the view are unchanged), only points,
//!   labels and dashed lines go through `Frame::build_with` and egui's painter. There is no
//!   device here: the upload (`queue.write_buffer` in the callback's `prepare`) and the GPU draw
//!   itself are NOT timed.
//! * **painter**: the fallback without wgpu (kittest, `BLOSSOM_NO_GPU=1`): every triangle is
//!   projected, shaded and depth-sorted on the CPU (`Frame::build_with`) and painted as egui
//!   meshes.
//!
//! Scenes: the default scene (a domain point dragged with real pointer events), the FFD vase
//! (an interior lattice point moved every frame: 8 bicubic patches recomposed to degree
//! (18, 18)) and the FFD teapot (32 bicubic patches in a tricubic lattice, degree (27, 27)).
//! For the FFD scenes a third row, **window, full recomp.**, takes the full linear-map product
//! on every frame (`Derived::with_full_recomposition`) instead of the rank-1 update.
//!
//! Baselines measured in the same run: the idle frame of the same scene and path (nothing
//! changed); the painter path (column `painter/x`); and for the recomposition, the full
//! product (column `full/rank-1`). Medians of 200 frames, with the 10th–90th percentile.
//!
//! `cargo bench -p blossom-app --bench frame` (about 30 s).

use blossom::glam::DVec2;
use blossom_app::document::Document;
use blossom_app::format::{Num, ObjectJson};
use blossom_app::gui::gpu::GpuAvailable;
use blossom_app::gui::{Derived, DomainMap, EditorApp};
use eframe::egui;
use std::time::{Duration, Instant};

const FRAMES: usize = 200;

#[derive(Default)]
struct Times {
    ui: Vec<Duration>,
    tess: Vec<Duration>,
}

impl Times {
    fn total(&self) -> Vec<Duration> {
        self.ui
            .iter()
            .zip(&self.tess)
            .map(|(a, b)| *a + *b)
            .collect()
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Median and 10th / 90th percentiles, ms.
fn stats(v: &[Duration]) -> (f64, f64, f64) {
    let mut v = v.to_vec();
    v.sort_unstable();
    let at = |q: f64| ms(v[((v.len() - 1) as f64 * q).round() as usize]);
    (at(0.5), at(0.1), at(0.9))
}

fn median(v: &[Duration]) -> f64 {
    stats(v).0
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

/// The drawing path and recomposition of one row.
#[derive(Clone, Copy, PartialEq)]
enum Path {
    /// The window's: GPU vertex stream (no device: the draw is not timed).
    Window,
    /// The window's, with the full linear-map product every frame.
    WindowFull,
    /// egui's painter for everything (CPU shading and depth sort).
    Painter,
}

impl Path {
    fn name(self) -> &'static str {
        match self {
            Path::Window => "window (GPU build)",
            Path::WindowFull => "window, full recomp.",
            Path::Painter => "painter fallback",
        }
    }

    fn derived(self) -> Derived {
        match self {
            Path::WindowFull => Derived::with_full_recomposition(),
            _ => Derived::default(),
        }
    }
}

fn new_app(doc: Document, path: Path) -> (egui::Context, EditorApp) {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(None);
    app.set_document(doc, None);
    app.derived = path.derived();
    // What `gpu::init` returns for a window with a wgpu render state.
    app.gpu = (path != Path::Painter).then_some(GpuAvailable { srgb: true });
    // Warm up: fonts, layout caches, first composition.
    for n in 0..5 {
        let mut out = ctx.run_ui(input(vec![], n), |ui| app.show(ui));
        out.textures_delta.clear();
    }
    (ctx, app)
}

/// Drags control point 1 of curve 0 around a circle with pointer events.
fn bench_default(path: Path) -> (Times, Times, Vec<Duration>) {
    let (ctx, mut app) = new_app(Document::default_scene(), path);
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
    let mut composer = path.derived();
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
fn bench_ffd(scene: &str, path: Path) -> (Times, Times, Vec<Duration>) {
    let (ctx, mut app) = new_app(load(scene), path);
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
    let mut composer = path.derived();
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
    // `cargo bench` passes `--bench`; further arguments filter the rows: each must occur in
    // "scene path" (e.g. `teapot 'window (GPU'`).
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let want = |row: &str| filter.iter().all(|f| row.contains(f.as_str()));
    println!(
        "editor frame CPU time at 1280x800, median of {FRAMES} frames [10th-90th percentile], ms"
    );
    println!(
        "window: the GPU vertex stream is built on the CPU (no device: upload and GPU draw not \
         timed); painter: CPU shading + depth sort"
    );
    println!(
        "{:<11} {:<21} {:>7} {:>7} {:>15} {:>7} {:>6} {:>9} {:>9} {:>10} {:>11}",
        "scene",
        "path",
        "idle",
        "drag",
        "[p10-p90]",
        "UI",
        "tess",
        "recomp.",
        "drag/idle",
        "painter/x",
        "full/rank-1"
    );
    for scene in ["default", "ffd-vase", "ffd-teapot"] {
        let paths: &[Path] = if scene == "default" {
            &[Path::Painter, Path::Window]
        } else {
            &[Path::Painter, Path::WindowFull, Path::Window]
        };
        let mut painter_drag = f64::NAN;
        let mut full_recompose = f64::NAN;
        for &path in paths {
            if !want(&format!("{scene} {}", path.name())) {
                continue;
            }
            let (idle, drag, compose) = if scene == "default" {
                bench_default(path)
            } else {
                bench_ffd(&format!("{scene}.json"), path)
            };
            let i = median(&idle.total());
            let (d, lo, hi) = stats(&drag.total());
            let c = median(&compose);
            if path == Path::Painter {
                painter_drag = d;
            }
            if path == Path::WindowFull {
                full_recompose = c;
            }
            let rank = if path == Path::Window && full_recompose.is_finite() {
                format!("{:.1}x", full_recompose / c)
            } else {
                "-".into()
            };
            println!(
                "{:<11} {:<21} {:>7.3} {:>7.3} {:>15} {:>7.3} {:>6.3} {:>9.3} {:>8.2}x {:>9.2}x {:>11}",
                scene,
                path.name(),
                i,
                d,
                format!("[{lo:.2}-{hi:.2}]"),
                median(&drag.ui),
                median(&drag.tess),
                c,
                d / i,
                painter_drag / d,
                rank
            );
        }
    }
}
