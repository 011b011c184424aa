//! How the cost of exact composition grows: `product` time against output size
//! (number of composed control points) for degrees d = 1..8, in two families:
//!
//! * curve of degree d into a surface of degree (d, d): output 2d² + 1 points;
//! * surface of degree (d, d) into a volume of degree (d, d, d): output (3d² + 1)² points.
//!
//! For each family the bench prints the least-squares slope of log(time) against log(size)
//! (over all d and over d = 4..8, where the leading terms dominate) beside the theoretical
//! exponent, and the same for the sampling baseline (outer(inner(·)) at the output's grid with
//! an allocation-free evaluator), measured in the same run.
//!
//! Theory (multiply-adds of `product`, leading terms; the derivation is in
//! docs/PERFORMANCE.md):
//! * curve into surface: the last outer direction by scaling costs (d+1)²·(d²+1)·dim ≈ d⁴,
//!   the other by l + 1 = d + 1 products of polynomials of d² + 1 coefficients each: ≈ d⁵.
//!   Output size S ≈ 2d², so time ∝ S^{5/2}. Sampling: S points × (d+1)² outer terms ∝ S².
//! * surface into volume: the middle direction runs de Casteljau on d + 1 fibres of d + 1
//!   polynomials of about d⁴ coefficients with (d+1)²-coefficient factors (≈ d²/2 steps):
//!   ≈ d·(d²/2)·d⁴·d² ∝ d⁹; the first direction ∝ d⁸. S ≈ 9d⁴, so time ∝ S^{9/4}. Sampling: S × (d+1)³ ∝ S^{7/4}.
//!
//! Run: `cargo bench -p blossom --bench growth` (`BENCH_MS`, default 150, per measurement).

use blossom::Point;
use blossom::compose::{Composer, InnerMap};
use blossom::glam::DVec3;
use blossom::point::Hom;
use blossom::tensor::{TensorMap, TensorNet};
use std::hint::black_box;
use std::time::Instant;
mod common;
use common::{FastEval, fmt_ns, madds, time_ns};

fn outer(degree: &[usize]) -> TensorMap<DVec3> {
    let n: usize = degree.iter().map(|d| d + 1).product();
    let pts = (0..n)
        .map(|f| {
            let x = f as f64;
            DVec3::new((x * 0.37).sin(), (x * 0.71).cos(), (x * 0.13).sin())
        })
        .collect();
    TensorMap::new(degree.to_vec(), pts, None).unwrap()
}

fn inner(degree: &[usize], k: usize) -> InnerMap {
    let n: usize = degree.iter().map(|d| d + 1).product();
    let c = (0..k)
        .map(|d| {
            (0..n)
                .map(|f| 0.5 + 0.4 * ((f * (d + 2)) as f64 * 0.61 + d as f64).sin())
                .collect()
        })
        .collect();
    InnerMap::new(degree.to_vec(), c, None).unwrap()
}

/// Time per call: `time_ns` for short calls, the best of three for long ones.
fn measure(mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    f();
    let one = t0.elapsed().as_nanos() as f64;
    if one > 5e7 {
        (0..3)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_nanos() as f64
            })
            .fold(one, f64::min)
    } else {
        time_ns(f)
    }
}

/// Sampling outer(inner(·)) at the output's (degree+1)^J grid, allocation-free.
fn sampling(o: &TensorMap<DVec3>, i: &InnerMap, out_deg: &[usize]) -> f64 {
    let ho = o.homogeneous();
    let k = i.dim();
    let pts: Vec<Hom<DVec3>> = (0..i.len())
        .map(|g| {
            Hom::new(
                DVec3::from_slice(&[0, 1, 2].map(|d| i.coord(d.min(k - 1))[g])),
                1.0,
            )
        })
        .collect();
    let hi = TensorNet::new(i.degree().to_vec(), pts).unwrap();
    let (mut fo, mut fi) = (FastEval::new(&ho), FastEval::new(&hi));
    let total: usize = out_deg.iter().map(|d| d + 1).product();
    let mut t = vec![0.0; out_deg.len()];
    let mut u = vec![0.0; k];
    measure(|| {
        let mut acc = DVec3::ZERO;
        for f in 0..total {
            let mut g = f;
            for j in (0..out_deg.len()).rev() {
                t[j] = (g % (out_deg[j] + 1)) as f64 / out_deg[j] as f64;
                g /= out_deg[j] + 1;
            }
            let p = fi.eval(hi.points(), &t).project();
            for (d, ud) in u.iter_mut().enumerate() {
                *ud = p.coord(d);
            }
            acc += fo.eval(ho.points(), &u).project();
        }
        black_box(acc);
    })
}

/// Least-squares slope of log y against log x.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn family(name: &str, j: usize, k: usize, theory: (f64, f64)) {
    println!("\n{name}");
    println!(
        "{:>3} {:>10} {:>12} {:>12} {:>10} {:>12} {:>9}",
        "d", "points", "product", "sampling", "prod/smp", "multiply-adds", "ns/madd"
    );
    let mut comp = Composer::without_cache();
    let (mut sizes, mut prod, mut samp, mut counts) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for d in 1..=8usize {
        let o = outer(&vec![d; k]);
        let i = inner(&vec![d; j], k);
        let out_deg = vec![k * d * d; j];
        let size: usize = out_deg.iter().map(|x| x + 1).product();
        let mut pts = Vec::new();
        let mut w = Vec::new();
        let p = measure(|| {
            comp.points_into(black_box(&o), black_box(&i), &mut pts, &mut w)
                .unwrap();
            black_box(&pts);
        });
        assert_eq!(pts.len(), size);
        let s = sampling(&o, &i, &out_deg);
        let nn = if j == 1 { [0, d] } else { [d, d] };
        let m = madds(&vec![d; k], nn, 3);
        println!(
            "{d:>3} {size:>10} {:>12} {:>12} {:>9.2}x {m:>12.3e} {:>9.3}",
            fmt_ns(p),
            fmt_ns(s),
            p / s,
            p / m
        );
        counts.push(m);
        sizes.push(size as f64);
        prod.push(p);
        samp.push(s);
    }
    let hi = 3..8;
    println!(
        "fitted exponent of time vs output size: product {:.2} (d=1..8), {:.2} (d=4..8); \
         of the multiply-add count {:.2} (d=1..8), {:.2} (d=4..8), asymptotic {:.2}; \
         sampling {:.2} (d=1..8), {:.2} (d=4..8), asymptotic {:.2}",
        slope(&sizes, &prod),
        slope(&sizes[hi.clone()], &prod[hi.clone()]),
        slope(&sizes, &counts),
        slope(&sizes[hi.clone()], &counts[hi.clone()]),
        theory.0,
        slope(&sizes, &samp),
        slope(&sizes[hi.clone()], &samp[hi]),
        theory.1
    );
}

fn main() {
    family(
        "curve of degree d into a surface of degree (d, d): output 2d²+1 points",
        1,
        2,
        (2.5, 2.0),
    );
    family(
        "surface of degree (d, d) into a volume of degree (d, d, d): output (3d²+1)² points",
        2,
        3,
        (2.25, 1.75),
    );
}
