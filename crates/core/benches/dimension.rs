//! Benchmark (not a test): the exact dimension of S_6^2 on a 50-triangle triangulation, and
//! the rank modulo primes at real mesh sizes.
//!
//! Prints a table: the exact rank with small rational coordinates (k/64), the exact rank with
//! the same points perturbed to binary floats taken exactly (long rationals), and the
//! baseline measured in the same run — the numerical rank of the same conditions by an f64
//! SVD (what the editor's projector pays once) — with the ratios to that baseline. Then the
//! modular rank (two random primes, [`SplineSpace::analyze_modular`]) against exact rational
//! elimination ([`SplineSpace::analyze_rational`]) on S_5^1 over 100 triangles (both paths,
//! same run, ratio), and S_5^1 over 2200 Delaunay triangles of random points k/1024
//! (≈ 46 000 local ordinates, far above the reach of the rational path) through
//! [`SplineSpace::analyze`], with its certainty and Schumaker's lower bound.
//! Run: `cargo bench -p blossom --bench dimension`.

use blossom::glam::DVec2;
use blossom::triangle::dimension::{Projector, SplineSpace, schumaker_lower_bound};
use blossom::triangle::mesh::{Triangulation, delaunay_triangles};
use num_rational::BigRational;
use std::time::Instant;

fn mesh(triangles: usize, float_coords: bool) -> Triangulation {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut pts: Vec<(i64, i64)> = vec![(0, 0), (640, 0), (640, 640), (0, 640)];
    loop {
        let cand = ((next() % 641) as i64, (next() % 641) as i64);
        if pts.contains(&cand) {
            continue;
        }
        pts.push(cand);
        let f: Vec<DVec2> = pts
            .iter()
            .map(|&(x, y)| DVec2::new(x as f64 / 64.0, y as f64 / 64.0))
            .collect();
        let Ok(t) = delaunay_triangles(&f) else {
            continue;
        };
        if t.len() == triangles {
            return if float_coords {
                // Perturb by a non-dyadic amount: the floats are long binary fractions.
                let g: Vec<DVec2> = f
                    .iter()
                    .map(|p| *p + DVec2::new(1e-7, 3e-7) * p.x.sin())
                    .collect();
                Triangulation::new(g, t).expect("valid")
            } else {
                let e = pts
                    .iter()
                    .map(|&(x, y)| {
                        [
                            BigRational::new(x.into(), 64.into()),
                            BigRational::new(y.into(), 64.into()),
                        ]
                    })
                    .collect();
                Triangulation::new_exact(e, t).expect("valid")
            };
        }
        if t.len() > triangles {
            pts.pop();
        }
    }
}

/// Delaunay triangulation of random points with coordinates k/1024 in [0, 1]² (the corners
/// first), with about `triangles` triangles (each interior point adds two).
fn random_delaunay(triangles: usize) -> Triangulation {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut pts: Vec<(u64, u64)> = vec![(0, 0), (1024, 0), (1024, 1024), (0, 1024)];
    let mut seen: std::collections::HashSet<(u64, u64)> = pts.iter().copied().collect();
    while pts.len() < 4 + (triangles - 2) / 2 {
        let c = (next() % 1025, next() % 1025);
        if seen.insert(c) {
            pts.push(c);
        }
    }
    let f: Vec<DVec2> = pts
        .iter()
        .map(|&(x, y)| DVec2::new(x as f64 / 1024.0, y as f64 / 1024.0))
        .collect();
    Triangulation::delaunay(f).expect("distinct points")
}

fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t0 = Instant::now();
        last = Some(f());
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last.expect("runs ≥ 1"))
}

fn main() {
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let small = SplineSpace::new(mesh(50, false), 6, 2).expect("valid space");
    let float = SplineSpace::new(mesh(50, true), 6, 2).expect("valid space");
    let (t_svd, p) = median(runs, || {
        Projector::from_rows(&small.conditions_f64(), small.ordinate_count(), 1e-9)
    });
    let (t_small, a) = median(runs, || small.analyze());
    let (t_float, b) = median(runs, || float.analyze());
    println!(
        "S_6^2 on 50 triangles: {} ordinates, {} conditions",
        a.ordinates, a.conditions
    );
    println!(
        "{:<44} {:>12} {:>10} {:>8}",
        "method", "time [ms]", "dimension", "ratio"
    );
    println!(
        "{:<44} {:>12.2} {:>10} {:>8.2}",
        "f64 SVD rank (baseline)",
        t_svd * 1e3,
        p.dimension(),
        1.0
    );
    println!(
        "{:<44} {:>12.2} {:>10} {:>8.2}",
        "exact rank, coordinates k/64",
        t_small * 1e3,
        a.dimension,
        t_small / t_svd
    );
    println!(
        "{:<44} {:>12.2} {:>10} {:>8.2}",
        "exact rank, binary-float coordinates",
        t_float * 1e3,
        b.dimension,
        t_float / t_svd
    );
    // The modular rank against exact rational elimination on a case both can do.
    let both = SplineSpace::new(random_delaunay(100), 5, 1).expect("valid space");
    let (t_rat, ar) = median(runs, || both.analyze_rational());
    let (t_mod, am) = median(runs, || both.analyze_modular(2));
    println!(
        "S_5^1 on {} triangles ({} local ordinates): exact rational {:.1} ms, modular (2 \
         primes) {:.1} ms, ratio rational/modular {:.1}; dimensions {} and {} ({})",
        both.mesh().triangles().len(),
        both.mesh().triangles().len() * 21,
        t_rat * 1e3,
        t_mod * 1e3,
        t_rat / t_mod,
        ar.dimension,
        am.dimension,
        am.certainty.describe()
    );
    // Real mesh size: S_5^1 on 2200 triangles, through analyze (modular, two primes).
    let big_mesh = random_delaunay(2200);
    let lb = schumaker_lower_bound(&big_mesh, 5, 1);
    let big = SplineSpace::new(big_mesh, 5, 1).expect("valid space");
    let (t_big, ab) = median(runs.min(3), || big.analyze());
    println!(
        "S_5^1 on {} triangles ({} local ordinates, {} global, {} conditions): {:.2} s, \
         dimension {} (Schumaker's lower bound {lb}), {}",
        big.mesh().triangles().len(),
        big.mesh().triangles().len() * 21,
        ab.ordinates,
        ab.conditions,
        t_big,
        ab.dimension,
        ab.certainty.describe()
    );
    // Near the size limit: S_5^1 on 9500 triangles (≈ 199 500 local ordinates).
    let huge = SplineSpace::new(random_delaunay(9500), 5, 1).expect("valid space");
    let (t_huge, ah) = median(1, || huge.analyze());
    println!(
        "S_5^1 on {} triangles ({} local ordinates): {:.2} s, dimension {}, {}",
        huge.mesh().triangles().len(),
        huge.mesh().triangles().len() * 21,
        t_huge,
        ah.dimension,
        ah.certainty.describe()
    );
    // Large smoothness: the Clough–Tocher split at n = 50, r = 49 (948 444 condition
    // entries, near the entry limit of a million), through analyze.
    let ct = SplineSpace::new(blossom::triangle::dimension::clough_tocher_split(), 50, 49)
        .expect("valid space");
    let (t_ct, act) = median(1, || ct.analyze());
    println!(
        "Clough–Tocher S_50^49 ({} global ordinates, {} conditions): {:.2} s, dimension {} \
         (closed form {}), {}",
        act.ordinates,
        act.conditions,
        t_ct,
        act.dimension,
        blossom::triangle::dimension::dim_clough_tocher(50, 49),
        act.certainty.describe()
    );
    // The editor's case: a few hundred ordinates; build the projector once, then one
    // projection per mouse move with the dragged ordinate kept fixed.
    for (tris, n, r) in [(20, 5, 1), (50, 6, 2)] {
        let sp = SplineSpace::new(mesh(tris, false), n, r).expect("valid space");
        let (t_build, pr) = median(runs, || sp.projector().expect("projector"));
        let x: Vec<f64> = (0..sp.ordinate_count())
            .map(|i| (i as f64 * 0.37).sin())
            .collect();
        let (t_step, _) = median(runs.max(5), || pr.project_fixed(&x, &[7]).expect("valid"));
        println!(
            "editor S_{n}^{r} on {tris} triangles ({} ordinates): projector build {:.1} ms, \
             drag step {:.3} ms",
            sp.ordinate_count(),
            t_build * 1e3,
            t_step * 1e3
        );
    }
}
