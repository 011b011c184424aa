//! Speed of spline composition with breakpoints: a cubic B-spline curve on a bicubic
//! B-spline surface with several knot lines crossed. Measured in the same run and printed as
//! ratios:
//!
//! * `full`: [`compose_bspline_curve`] — Bézier extraction of the outer spline, root isolation
//!   at every knot line, per-piece product composition, continuity bookkeeping, minimal
//!   reassembly;
//! * `cached`: the same with the outer spline's Bézier cells extracted once beforehand
//!   ([`OuterSpline`]), what composing many curves on one surface pays per curve;
//! * `pieces only`: the per-piece Bézier compositions alone, with the split points known in
//!   advance (what a peer returning the redundant C⁰ form at least pays);
//! * `extraction`: the Bézier extraction of the outer spline alone (part of `full`);
//! * `sampling`: evaluating outer(inner(t)) by de Boor at (degree + 1) points per piece (what a
//!   fit-based method must at least pay).
//!
//! Run briefly: `cargo bench -p blossom --bench spline` (`BENCH_MS`, default 150, sets the
//! time per measurement).

use blossom::compose::{InnerMap, product_net};
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom::spline::compose::{OuterSpline, SplineComposeOptions, compose_bspline_curve};
use blossom::spline::{BSplineCurve, BSplineTensor};
use blossom::tensor::TensorNet;
use std::hint::black_box;
mod common;
use common::{fmt_ns, time_ns};

fn outer(cells: usize) -> BSplineTensor<DVec3> {
    let p = 3;
    let knots = || {
        let mut k = vec![0.0; p + 1];
        for i in 1..cells {
            k.push(i as f64 / cells as f64);
        }
        k.extend(vec![1.0; p + 1]);
        k
    };
    let n = cells + p;
    let pts = (0..n * n)
        .map(|g| {
            let (i, j) = (g / n, g % n);
            DVec3::new(i as f64, j as f64, ((g as f64) * 0.37).sin())
        })
        .collect();
    BSplineTensor::new(vec![p, p], vec![knots(), knots()], pts).unwrap()
}

fn inner(pieces: usize) -> BSplineCurve<DVec2> {
    let p = 3;
    let n = pieces + p;
    let pts = (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            DVec2::new(
                0.05 + 0.9 * s,
                0.5 + 0.4 * (6.0 * s).sin() * (1.0 - s * 0.5),
            )
        })
        .collect();
    let mut k = vec![0.0; p + 1];
    for i in 1..pieces {
        k.push(i as f64 / pieces as f64);
    }
    k.extend(vec![1.0; p + 1]);
    BSplineCurve::new(p, k, pts).unwrap()
}

fn main() {
    println!("spline composition (cubic curve on a bicubic B-spline surface, degree 18)");
    println!(
        "{:>6} {:>7} {:>6} {:>12} {:>12} {:>14} {:>12} {:>12} {:>10} {:>10} {:>10}",
        "cells",
        "pieces",
        "bps",
        "full",
        "cached",
        "pieces only",
        "extraction",
        "sampling",
        "full/pcs",
        "cach/pcs",
        "full/smp"
    );
    for (cells, pieces) in [(2, 2), (4, 4), (8, 8)] {
        let o = outer(cells);
        let c = inner(pieces);
        let opts = SplineComposeOptions::default();
        let r = compose_bspline_curve(&o, &c, &opts).unwrap();
        let part = &r[0];
        let bz = c.to_bezier();
        let ocells = o.to_bezier_cells();
        let nets: Vec<TensorNet<DVec3>> = ocells
            .cells
            .iter()
            .map(|x| TensorNet::new(ocells.degrees.clone(), x.clone()).unwrap())
            .collect();
        // The sub-pieces (inner piece, local interval, outer cell) of the full run.
        let subs: Vec<(usize, f64, f64, Vec<usize>)> = part
            .pieces
            .breaks()
            .windows(2)
            .zip(&part.cells)
            .map(|(w, cell)| {
                let j = bz.piece_index(0.5 * (w[0] + w[1]));
                let (a, b) = (bz.breaks()[j], bz.breaks()[j + 1]);
                (j, (w[0] - a) / (b - a), (w[1] - a) / (b - a), cell.clone())
            })
            .collect();
        let full = time_ns(|| {
            black_box(compose_bspline_curve(&o, &c, &opts).unwrap());
        });
        let prepared = OuterSpline::new(&o).unwrap();
        let bzc = c.to_bezier();
        let cached = time_ns(|| {
            black_box(prepared.compose_curve(&bzc, &opts).unwrap());
        });
        let pieces_only = time_ns(|| {
            for (j, s0, s1, cell) in &subs {
                let seg =
                    BezierCurve::from_points_unchecked(bz.pieces()[*j].clone()).segment(*s0, *s1);
                let coords: Vec<Vec<f64>> = (0..2)
                    .map(|d| {
                        let br = &ocells.breaks[d];
                        let (lo, hi) = (br[cell[d]], br[cell[d] + 1]);
                        seg.points()
                            .iter()
                            .map(|p| (if d == 0 { p.x } else { p.y } - lo) / (hi - lo))
                            .collect()
                    })
                    .collect();
                let map = InnerMap::new(vec![3], coords, None).unwrap();
                black_box(product_net(&nets[ocells.index(cell)], &map).unwrap());
            }
        });
        let extract = time_ns(|| {
            black_box(o.to_bezier_cells());
        });
        let deg = part.spline.degree();
        let samples = subs.len() * (deg + 1);
        let sampling = time_ns(|| {
            for i in 0..samples {
                let t = i as f64 / (samples - 1) as f64;
                let p = c.eval(t);
                black_box(o.eval(&[p.x, p.y]).unwrap());
            }
        });
        println!(
            "{:>6} {:>7} {:>6} {:>12} {:>12} {:>14} {:>12} {:>12} {:>10.2} {:>10.2} {:>10.2}",
            format!("{cells}x{cells}"),
            subs.len(),
            part.breakpoints.len(),
            fmt_ns(full),
            fmt_ns(cached),
            fmt_ns(pieces_only),
            fmt_ns(extract),
            fmt_ns(sampling),
            full / pieces_only,
            cached / pieces_only,
            full / sampling
        );
    }
}
