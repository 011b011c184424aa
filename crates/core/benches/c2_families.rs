//! The C² Clough–Tocher scheme from values only against C¹, over the whole family of point
//! sets and test functions of `blossom::triangle::scattered::families` (docs/MATH.md §6.3,
//! docs/PERFORMANCE.md): 6 generators × n ∈ {50, 100, 200, 400, 1000} × 7 functions × 2 seeds
//! = 420 sets. For each set, the maximum errors of both schemes on an 80 × 80 grid of [0, 1]²
//! and of [0.1, 0.9]², and their ratio C²/C¹. Prints one line per set that misses 1.5×, and
//! a summary per part: the tuned part (the generators and functions the scheme was developed
//! on) and the held-out part (everything else).
//!
//! `cargo bench -p blossom --bench c2_families` (about a minute in release on two cores).
//! `C2_FAMILIES_ALL=1` prints every set.

use blossom::glam::DVec2;
use blossom::triangle::clough_tocher::c1::EdgeRule;
use blossom::triangle::clough_tocher::{CloughTocher, GradientMethod, Scheme};
use blossom::triangle::mesh::Triangulation;
use blossom::triangle::scattered::families::{Generator, TestFunction};

/// The part of the family the safeguard was developed on: three generators, four functions.
/// Everything else was held out until the end.
fn is_tuning_set(g: Generator, f: TestFunction) -> bool {
    matches!(
        g,
        Generator::UniformLcg | Generator::JitteredGrid | Generator::Clustered
    ) && matches!(
        f,
        TestFunction::Franke | TestFunction::Cliff | TestFunction::Saddle | TestFunction::Gentle
    )
}
use rayon::prelude::*;
use std::time::Instant;

struct Row {
    generator: Generator,
    function: TestFunction,
    n: usize,
    seed: u64,
    c1: (f64, f64),
    c2: (f64, f64),
    unsafe_c2: (f64, f64),
    c1_edges: usize,
    fallback: usize,
}

fn errors(ct: &CloughTocher, f: TestFunction) -> (f64, f64) {
    let (mut max, mut inner) = (0.0f64, 0.0f64);
    for i in 0..80 {
        for j in 0..80 {
            let p = DVec2::new(i as f64 / 79.0, j as f64 / 79.0);
            let e = (ct.value(p).unwrap_or(f64::NAN) - f.value(p)).abs();
            let e = if e.is_nan() { f64::INFINITY } else { e };
            max = max.max(e);
            if p.x > 0.1 && p.x < 0.9 && p.y > 0.1 && p.y < 0.9 {
                inner = inner.max(e);
            }
        }
    }
    (max, inner)
}

fn run(generator: Generator, function: TestFunction, n: usize, seed: u64) -> Row {
    let pts = generator.points(n, seed);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let values: Vec<f64> = pts.iter().map(|p| function.value(*p)).collect();
    let (c1, _) = CloughTocher::from_values(
        &tri,
        &values,
        None,
        Scheme::C1(EdgeRule::CentroidLinear),
        GradientMethod::Global,
    )
    .unwrap();
    let (c2, _) =
        CloughTocher::from_values(&tri, &values, None, Scheme::C2, GradientMethod::Global).unwrap();
    // The C² scheme without the safeguard: the estimated jets as they are.
    let (jets, _) =
        CloughTocher::vertex_jets(&tri, &values, None, Scheme::C2, GradientMethod::Global).unwrap();
    let second = CloughTocher::edge_second_from_jets(&tri, &jets).unwrap();
    let bare = CloughTocher::c2(&tri, &jets, &second).unwrap();
    Row {
        unsafe_c2: errors(&bare, function),
        generator,
        function,
        n,
        seed,
        c1: errors(&c1, function),
        c2: errors(&c2, function),
        c1_edges: c2.c1_edges().len(),
        fallback: c2.c2_fallback().map_or(0, |f| f.guided.len()),
    }
}

fn main() {
    let all = std::env::var_os("C2_FAMILIES_ALL").is_some();
    // `C2_FAMILIES_PART=tuned` (or `held-out`) runs that part alone.
    let only = std::env::var("C2_FAMILIES_PART").ok();
    let mut cases = Vec::new();
    for g in Generator::ALL {
        for n in [50usize, 100, 200, 400, 1000] {
            for f in TestFunction::ALL {
                for seed in 1u64..=2 {
                    let tuned = is_tuning_set(g, f);
                    if only.as_deref().is_some_and(|p| (p == "tuned") != tuned) {
                        continue;
                    }
                    cases.push((g, f, n, seed));
                }
            }
        }
    }
    let t0 = Instant::now();
    let rows: Vec<Row> = cases
        .par_iter()
        .map(|&(g, f, n, s)| run(g, f, n, s))
        .collect();
    let secs = t0.elapsed().as_secs_f64();
    for tuned in [true, false] {
        let part: Vec<&Row> = rows
            .iter()
            .filter(|r| is_tuning_set(r.generator, r.function) == tuned)
            .collect();
        let name = if tuned { "tuned" } else { "held-out" };
        let mut pass = 0;
        let mut bare_pass = 0;
        let mut bare_worst = 0.0f64;
        let (mut worst, mut worst_inner) = (0.0f64, 0.0f64);
        let mut worst_at = String::new();
        for r in &part {
            let ratio = r.c2.0 / r.c1.0;
            let inner = r.c2.1 / r.c1.1;
            if ratio <= 1.5 {
                pass += 1;
            }
            let bare = r.unsafe_c2.0 / r.c1.0;
            if bare <= 1.5 {
                bare_pass += 1;
            }
            bare_worst = bare_worst.max(bare);
            if ratio > worst {
                worst = ratio;
                worst_at = format!(
                    "{} {} n={} seed {}",
                    r.generator.name(),
                    r.function.name(),
                    r.n,
                    r.seed
                );
            }
            worst_inner = worst_inner.max(inner);
            if all || ratio > 1.5 {
                println!(
                    "{name:8} {:16} {:7} n={:4} seed {}: C¹ {:.3e} C² {:.3e} ratio {ratio:.2} (inside {inner:.2}, without safeguard {:.2}), C¹ edges {}, guided vertices {}",
                    r.generator.name(),
                    r.function.name(),
                    r.n,
                    r.seed,
                    r.c1.0,
                    r.c2.0,
                    r.unsafe_c2.0 / r.c1.0,
                    r.c1_edges,
                    r.fallback
                );
            }
        }
        println!(
            "{name}: {pass} of {} sets within 1.5×; worst ratio {worst:.3} ({worst_at}); worst inside [0.1, 0.9]² {worst_inner:.3}",
            part.len()
        );
        println!(
            "{name}, without the safeguard: {bare_pass} of {} within 1.5×, worst ratio {bare_worst:.3}",
            part.len()
        );
    }
    println!("{} sets in {secs:.1} s", rows.len());
    build_times();
}

/// The build times from values at 10 000 points (uniform, Franke's function), best of three
/// in this run: C¹, C² without the safeguard, and C² with it (the default).
fn build_times() {
    let f = TestFunction::Franke;
    let pts = Generator::UniformLcg.points(10_000, 1);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let values: Vec<f64> = pts.iter().map(|p| f.value(*p)).collect();
    let best = |run: &dyn Fn()| {
        (0..3)
            .map(|_| {
                let t0 = Instant::now();
                run();
                t0.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let c1 = best(&|| {
        CloughTocher::from_values(
            &tri,
            &values,
            None,
            Scheme::C1(EdgeRule::CentroidLinear),
            GradientMethod::Global,
        )
        .unwrap();
    });
    let bare = best(&|| {
        let (jets, _) =
            CloughTocher::vertex_jets(&tri, &values, None, Scheme::C2, GradientMethod::Global)
                .unwrap();
        let second = CloughTocher::edge_second_from_jets(&tri, &jets).unwrap();
        CloughTocher::c2(&tri, &jets, &second).unwrap();
    });
    let safe = best(&|| {
        CloughTocher::from_values(&tri, &values, None, Scheme::C2, GradientMethod::Global).unwrap();
    });
    println!(
        "build from values, 10 000 points: C¹ {:.1} ms, C² without the safeguard {:.1} ms ({:.1}× C¹), C² {:.1} ms ({:.1}× C¹, {:.2}× without the safeguard)",
        c1 * 1e3,
        bare * 1e3,
        bare / c1,
        safe * 1e3,
        safe / c1,
        safe / bare
    );
}
