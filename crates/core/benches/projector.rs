//! Benchmark (not a test): the least-change projector onto S_n^r that the editor applies
//! while an ordinate is dragged ([`SplineSpace::projector`]).
//!
//! For each space: the time to build the projector; the first frame of a drag (a full
//! `project_fixed` with the dragged ordinate kept, and its [`DragColumn`], [`Projector::drag_start`]); each later frame
//! ([`DragColumn::step`]); and — where it is affordable — the dense SVD projector of the same
//! conditions measured in the same run as the baseline ([`Projector::from_rows`]: its build
//! and its `project_fixed`, which is what every frame cost before), with the ratios and the
//! largest difference between the two projections. Meshes: Delaunay triangulations of random points
//! with coordinates k/1024 in the unit square.
//! Run: `cargo bench -p blossom --bench projector` (`BENCH_RUNS` sets the repetitions).

use blossom::glam::DVec2;
use blossom::triangle::dimension::{DragColumn, Projector, SplineSpace};
use blossom::triangle::mesh::Triangulation;
use std::time::Instant;

/// A Delaunay mesh of `points` random points k/1024 (the four corners among them).
fn random_points_mesh(points: usize, mut seed: u64) -> Triangulation {
    let mut pts = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
    while pts.len() < points {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let p = DVec2::new(
            ((seed >> 33) % 1025) as f64 / 1024.0,
            ((seed >> 11) % 1025) as f64 / 1024.0,
        );
        if !pts.contains(&p) {
            pts.push(p);
        }
    }
    Triangulation::delaunay(pts).expect("distinct points")
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let v = f();
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(v);
    }
    (best, out.expect("one run"))
}

fn main() {
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    println!(
        "{:<28} {:>7} {:>11} {:>11} {:>11} {:>15} {:>15} {:>9}",
        "space",
        "ordin.",
        "build [ms]",
        "first [ms]",
        "later [ms]",
        "SVD build",
        "SVD frame",
        "max diff"
    );
    for (points, n, r) in [
        (14, 5, 1),
        (30, 6, 2),
        (100, 6, 2),
        (520, 6, 2),
        (30, 15, 2),
        (30, 15, 4),
        (30, 15, 6),
    ] {
        let sp = SplineSpace::new(random_points_mesh(points, 7 + points as u64), n, r)
            .expect("valid space");
        let tris = sp.mesh().triangles().len();
        let count = sp.ordinate_count();
        let x: Vec<f64> = (0..count).map(|i| (i as f64 * 0.37).sin()).collect();
        let id = sp.triangle_ordinates(tris / 2)[1];
        let label = format!("S_{n}^{r}, {tris} triangles");
        let (t_build, pr) = match time(runs, || sp.projector()) {
            (t, Ok(p)) => (t, p),
            (t, Err(e)) => {
                println!("{label:<28} {count:>7} {:>11.2}  refused: {e}", t * 1e3);
                continue;
            }
        };
        let (t_first, (y, col)) = time(runs.max(5), || -> (Vec<f64>, DragColumn) {
            pr.drag_start(&x, id).expect("draggable")
        });
        let mut z = y.clone();
        let (t_later, ()) = time(runs.max(5) * 20, || {
            let v = z[id] + 1e-3;
            col.step(&mut z, v).expect("same length");
        });
        if count <= 2000 {
            let rows = sp.conditions_f64();
            let (t_svd, dense) = time(runs, || Projector::from_rows(&rows, count, 1e-9));
            let (t_dstep, z) = time(runs.max(5), || dense.project_fixed(&x, &[id]).expect("ok"));
            let diff = y
                .iter()
                .zip(&z)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!(
                "{label:<28} {count:>7} {:>11.2} {:>11.3} {:>11.4} {:>15} {:>15} {diff:>9.1e}",
                t_build * 1e3,
                t_first * 1e3,
                t_later * 1e3,
                format!("{:.1} ({:.0}×)", t_svd * 1e3, t_svd / t_build),
                format!("{:.3} ({:.0}×)", t_dstep * 1e3, t_dstep / t_later),
            );
        } else {
            println!(
                "{label:<28} {count:>7} {:>11.2} {:>11.3} {:>11.4} {:>15} {:>15} {:>9}",
                t_build * 1e3,
                t_first * 1e3,
                t_later * 1e3,
                "—",
                "—",
                "—"
            );
        }
    }
}
