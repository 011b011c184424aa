//! Clough–Tocher over 10,000 scattered points, 100,000 queries (Farin §IV).
//!
//! Baseline, measured in the same run: piecewise-linear interpolation on the same
//! triangulation with the same point locator. Criterion times one pass over all queries;
//! afterwards a table (std::time::Instant, best of 5 passes) prints ns per query and the
//! ratios to the baseline, and the set-up times.

use blossom::glam::DVec2;
use blossom::triangle::clough_tocher::CloughTocher;
use blossom::triangle::clough_tocher::c1::EdgeRule;
use blossom::triangle::mesh::Triangulation;
use blossom::triangle::scattered::{
    Jet, Source, joint_cubic_jets, local_jets, min_energy_gradients,
};
use criterion::Criterion;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn points(n: usize, seed: u64) -> Vec<DVec2> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut v = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
    while v.len() < n {
        v.push(DVec2::new(next(), next()));
    }
    v
}

struct Setup {
    values: Vec<f64>,
    c1: CloughTocher,
    c2: CloughTocher,
    queries: Vec<DVec2>,
    times: Vec<(&'static str, Duration)>,
}

fn setup() -> Setup {
    let pts = points(10_000, 1);
    let queries = points(100_000, 2);
    let f = Source::Franke;
    let values: Vec<f64> = pts.iter().map(|p| f.value(*p)).collect();
    let mut times = Vec::new();
    let t0 = Instant::now();
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    times.push(("Delaunay triangulation (spade)", t0.elapsed()));
    let t0 = Instant::now();
    let edges: Vec<[usize; 2]> = tri.edges().iter().map(|e| [e.a, e.b]).collect();
    let g = min_energy_gradients(&pts, &values, &edges).unwrap();
    times.push(("global minimum-energy gradients", t0.elapsed()));
    let jets: Vec<Jet> = values
        .iter()
        .zip(&g.gradients)
        .map(|(v, g)| Jet::linear(*v, *g))
        .collect();
    let t0 = Instant::now();
    let c1 = CloughTocher::c1(&tri, &jets, EdgeRule::CentroidLinear, None).unwrap();
    times.push(("C¹ construction (centroid-linear) + locator", t0.elapsed()));
    let t0 = Instant::now();
    let adj = tri.adjacency();
    let _local = local_jets(&pts, &values, &adj, 3).unwrap();
    times.push(("local cubic 3-jet estimates", t0.elapsed()));
    let t0 = Instant::now();
    let jets3 = joint_cubic_jets(&pts, &values, &adj).unwrap();
    times.push(("joint cubic 3-jet estimates (the C² default)", t0.elapsed()));
    let t0 = Instant::now();
    let second = CloughTocher::edge_second_from_jets(&tri, &jets3).unwrap();
    let c2 = CloughTocher::c2(&tri, &jets3, &second).unwrap();
    times.push(("C² construction + locator", t0.elapsed()));
    Setup {
        values,
        c1,
        c2,
        queries,
        times,
    }
}

fn linear_pass(s: &Setup) -> f64 {
    let tris = s.c1.triangles();
    let mut acc = 0.0;
    for q in &s.queries {
        if let Some((t, l)) = s.c1.locate(*q) {
            let [a, b, c] = tris[t];
            acc += l.x * s.values[a] + l.y * s.values[b] + l.z * s.values[c];
        }
    }
    acc
}

fn ct_pass(ct: &CloughTocher, q: &[DVec2]) -> f64 {
    let mut acc = 0.0;
    for p in q {
        if let Some((v, g)) = ct.eval(*p) {
            acc += v + g.x;
        }
    }
    acc
}

/// CPU time (user + system) of this thread in seconds, from /proc (Linux; `None` elsewhere).
/// On a shared, loaded machine the CPU time of a pass is a steadier measure than wall time.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // Fields 14 and 15 of stat (utime, stime) are 11 and 12 after the command name.
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// (best wall-clock ns per query over 5 passes, CPU ns per query over 20 passes).
fn ns_per_query(s: &Setup, f: impl Fn() -> f64) -> (f64, Option<f64>) {
    let q = s.queries.len() as f64;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        black_box(f());
        best = best.min(t0.elapsed().as_nanos() as f64 / q);
    }
    let c0 = thread_cpu_seconds();
    for _ in 0..20 {
        black_box(f());
    }
    let cpu = c0
        .zip(thread_cpu_seconds())
        .map(|(a, b)| (b - a) * 1e9 / (20.0 * q));
    (best, cpu)
}

/// Batches of 2,000 queries timed one by one, for about a second: (minimum, median) ns per
/// query over the batches. On a shared machine the minimum is a batch that ran undisturbed.
fn batch_ns(q: &[DVec2], f: impl Fn(&[DVec2]) -> f64) -> (f64, f64) {
    let budget = Duration::from_millis(
        std::env::var("BENCH_MS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1000),
    );
    let mut v = Vec::new();
    let start = Instant::now();
    while start.elapsed() < budget || v.len() < 50 {
        for c in q.chunks(2000) {
            let t0 = Instant::now();
            black_box(f(c));
            v.push(t0.elapsed().as_nanos() as f64 / c.len() as f64);
        }
    }
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn linear_batch(s: &Setup, q: &[DVec2]) -> f64 {
    let tris = s.c1.triangles();
    let mut acc = 0.0;
    for p in q {
        if let Some((t, l)) = s.c1.locate(*p) {
            let [a, b, c] = tris[t];
            acc += l.x * s.values[a] + l.y * s.values[b] + l.z * s.values[c];
        }
    }
    acc
}

fn main() {
    let s = setup();
    let mut c = Criterion::default()
        .sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    let mut g = c.benchmark_group("clough_tocher_100k_queries");
    g.bench_function("linear_baseline", |b| b.iter(|| black_box(linear_pass(&s))));
    g.bench_function("c1_value_gradient", |b| {
        b.iter(|| black_box(ct_pass(&s.c1, &s.queries)))
    });
    g.bench_function("c2_value_gradient", |b| {
        b.iter(|| black_box(ct_pass(&s.c2, &s.queries)))
    });
    g.finish();
    c.final_summary();

    let lin = ns_per_query(&s, || linear_pass(&s));
    let c1 = ns_per_query(&s, || ct_pass(&s.c1, &s.queries));
    let c2 = ns_per_query(&s, || ct_pass(&s.c2, &s.queries));
    let cpu = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{v:.1}"));
    let ratio = |x: Option<f64>| {
        x.zip(lin.1)
            .map_or("n/a".to_string(), |(a, b)| format!("{:.2}", a / b))
    };
    println!("\nClough–Tocher, 10,000 scattered points (Franke), 100,000 random queries");
    println!("{:<48} {:>12}", "set-up step (wall clock)", "time");
    for (name, t) in &s.times {
        println!("{name:<48} {:>9.1} ms", t.as_secs_f64() * 1e3);
    }
    println!(
        "{:<48} {:>12} {:>8} {:>12} {:>8}",
        "evaluation", "wall ns/q", "ratio", "CPU ns/q", "ratio"
    );
    for (name, x) in [
        ("baseline: piecewise linear (same locator)", lin),
        ("C¹ Clough–Tocher value + gradient", c1),
        ("C² Clough–Tocher value + gradient", c2),
    ] {
        println!(
            "{name:<48} {:>12.1} {:>8.2} {:>12} {:>8}",
            x.0,
            x.0 / lin.0,
            cpu(x.1),
            ratio(x.1)
        );
    }
    println!("(wall: best of 5 passes; CPU: thread CPU time over 20 passes, 10 ms ticks)");
    let lb = batch_ns(&s.queries, |q| linear_batch(&s, q));
    let b1 = batch_ns(&s.queries, |q| ct_pass(&s.c1, q));
    let b2 = batch_ns(&s.queries, |q| ct_pass(&s.c2, q));
    println!(
        "{:<48} {:>12} {:>8} {:>12} {:>8}",
        "batches of 2,000 random queries", "min ns/q", "ratio", "median ns/q", "ratio"
    );
    for (name, x) in [
        ("baseline: piecewise linear (same locator)", lb),
        ("C¹ Clough–Tocher value + gradient", b1),
        ("C² Clough–Tocher value + gradient", b2),
    ] {
        println!(
            "{name:<48} {:>12.1} {:>8.2} {:>12.1} {:>8.2}",
            x.0,
            x.0 / lb.0,
            x.1,
            x.1 / lb.1
        );
    }
    println!("(min: the fastest batch, i.e. one that ran undisturbed; median: the typical batch)");
}
