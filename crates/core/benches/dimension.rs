//! Benchmark (not a test): the exact dimension of S_6^2 on a 50-triangle triangulation.
//!
//! Prints a table: the exact rank with small rational coordinates (k/64), the exact rank with
//! the same points perturbed to binary floats taken exactly (long rationals), and the
//! baseline measured in the same run — the numerical rank of the same conditions by an f64
//! SVD (what the editor's projector pays once) — with the ratios to that baseline.
//! Run: `cargo bench -p blossom --bench dimension`.

use blossom::glam::DVec2;
use blossom::triangle::dimension::{Projector, SplineSpace};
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
    // The editor's case: a few hundred ordinates; build the projector once, then one
    // projection per mouse move with the dragged ordinate kept fixed.
    for (tris, n, r) in [(20, 5, 1), (50, 6, 2)] {
        let sp = SplineSpace::new(mesh(tris, false), n, r).expect("valid space");
        let (t_build, pr) = median(runs, || sp.projector());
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
