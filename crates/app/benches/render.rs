//! Headless rendering benchmark: the default scene at 1280×800 with tiny-skia,
//! against the baseline of filling an empty 1280×800 canvas, measured in the same run.
//!
//! `cargo bench -p blossom-app --bench render` runs criterion (short measurement) and then
//! prints a table of medians from its own timing loop with the ratio to the baseline.

use blossom_render::frame::Frame;
use blossom_render::raster::rasterize;
use blossom_render::{DisplayList, RenderOptions, render};
use criterion::Criterion;
use std::hint::black_box;
use std::time::{Duration, Instant};

const W: u32 = 1280;
const H: u32 = 800;

/// The scene the editor opens with.
fn default_scene() -> DisplayList {
    blossom_app::picture::scene::default_display_list()
}

fn median_ns(mut f: impl FnMut(), runs: usize) -> (f64, f64) {
    for _ in 0..3 {
        f();
    }
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_nanos() as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[runs / 2], t[runs * 9 / 10] - t[runs / 10])
}

fn main() {
    let opts = RenderOptions::new(W, H);
    let empty = DisplayList::plane(Default::default(), blossom::glam::DVec2::ONE);
    let scene = default_scene();
    let frame = Frame::build(&scene, &opts);

    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
        .configure_from_args();
    c.bench_function("render/empty_canvas_1280x800", |b| {
        b.iter(|| render(black_box(&empty), &opts).unwrap())
    });
    c.bench_function("render/default_scene_1280x800", |b| {
        b.iter(|| render(black_box(&scene), &opts).unwrap())
    });
    c.bench_function("render/default_scene_frame_only", |b| {
        b.iter(|| Frame::build(black_box(&scene), &opts))
    });
    c.bench_function("render/default_scene_raster_only", |b| {
        b.iter(|| rasterize(black_box(&frame)).unwrap())
    });
    c.final_summary();

    let runs = 30;
    let (base, base_spread) = median_ns(
        || {
            black_box(render(&empty, &opts).unwrap());
        },
        runs,
    );
    let rows = [
        ("empty canvas fill (baseline)", base, base_spread),
        {
            let (m, s) = median_ns(
                || {
                    black_box(render(&scene, &opts).unwrap());
                },
                runs,
            );
            ("default scene: project + raster", m, s)
        },
        {
            let (m, s) = median_ns(
                || {
                    black_box(Frame::build(&scene, &opts));
                },
                runs,
            );
            ("default scene: project only", m, s)
        },
        {
            let (m, s) = median_ns(
                || {
                    black_box(rasterize(&frame).unwrap());
                },
                runs,
            );
            ("default scene: raster only", m, s)
        },
        {
            let img = render(&scene, &opts).unwrap();
            let (m, s) = median_ns(
                || {
                    black_box(img.encode_png().unwrap());
                },
                runs,
            );
            ("PNG encoding of the image", m, s)
        },
    ];
    println!("\nrender benchmark, {W}×{H}, {runs} runs each (median, 10–90 % spread)");
    println!(
        "{:<36} {:>12} {:>12} {:>10}",
        "case", "median ms", "spread ms", "× base"
    );
    for (name, m, s) in rows {
        println!(
            "{name:<36} {:>12.3} {:>12.3} {:>10.1}",
            m / 1e6,
            s / 1e6,
            m / base
        );
    }
    let prims = frame.prims.len();
    println!(
        "default scene: {} items, {prims} primitives",
        scene.items.len()
    );
}
