//! Speed of exact composition: `product` against `direct` and against merely
//! *sampling* outer(inner(·)) at the result's (degree + 1)^J grid points — what any fit-based
//! method must at least pay. All three are measured in the same run and the ratios printed.
//!
//! Two sampling baselines are timed: the library's evaluator ([`TensorNet::eval_basis`] on the
//! homogeneous nets, which allocates a little per point) and an allocation-free evaluator
//! written here — the strict lower bound.
//!
//! Run briefly: `cargo bench -p blossom --bench compose` (each measurement takes about
//! `BENCH_MS` milliseconds, default 150; set the environment variable to change it). A case
//! name (or part of it) as argument runs only the matching cases.

use blossom::compose::{Composer, InnerMap, Method, compose_with, direct::DIRECT_TERM_LIMIT};
use blossom::glam::{DVec2, DVec3};
use blossom::point::Hom;
use blossom::tensor::{TensorMap, TensorNet};
use blossom::{Point, Result};
use std::hint::black_box;
mod common;
use common::{FastEval, fmt_ns, madds, peak_madds_per_ns, peak_round, time_ns, time_pair_ns};

fn outer_net(degree: &[usize], rational: bool) -> TensorMap<DVec3> {
    let n: usize = degree.iter().map(|d| d + 1).product();
    let pts: Vec<DVec3> = (0..n)
        .map(|f| {
            let x = f as f64;
            DVec3::new(
                (x * 0.37).sin() * 3.0,
                (x * 0.71).cos() * 2.0,
                (x * 0.13).sin(),
            )
        })
        .collect();
    let w = rational.then(|| (0..n).map(|f| 1.0 + 0.5 * (f as f64 * 0.9).sin()).collect());
    TensorMap::new(degree.to_vec(), pts, w).unwrap()
}

fn inner_net<Q: Point>(degree: &[usize], rational: bool) -> TensorMap<Q> {
    let n: usize = degree.iter().map(|d| d + 1).product();
    let pts: Vec<Q> = (0..n)
        .map(|f| {
            let c: Vec<f64> = (0..Q::DIM)
                .map(|d| 0.5 + 0.4 * ((f * (d + 2)) as f64 * 0.61 + d as f64).sin())
                .collect();
            Q::from_coords(&c)
        })
        .collect();
    let w = rational.then(|| (0..n).map(|f| 1.0 + 0.3 * (f as f64 * 1.3).cos()).collect());
    TensorMap::new(degree.to_vec(), pts, w).unwrap()
}

/// The sampling baseline: outer(inner(t)) at every point of the (D+1)^J grid, with the
/// fastest evaluator of the library (explicit Bernstein sums on the homogeneous nets).
fn sample<Q: Point>(
    outer: &TensorNet<Hom<DVec3>>,
    inner: &TensorNet<Hom<Q>>,
    deg: &[usize],
) -> Result<DVec3> {
    let mut acc = DVec3::ZERO;
    let grid = TensorNet::new(
        deg.to_vec(),
        vec![0.0f64; deg.iter().map(|d| d + 1).product()],
    )?;
    let mut t = vec![0.0; deg.len()];
    let mut u = vec![0.0; Q::DIM];
    for f in 0..grid.points().len() {
        for (tj, (ij, dj)) in t.iter_mut().zip(grid.multi_index(f).iter().zip(deg)) {
            *tj = *ij as f64 / (*dj).max(1) as f64;
        }
        let k = inner.eval_basis(&t)?.project();
        for (d, ud) in u.iter_mut().enumerate() {
            *ud = k.coord(d);
        }
        acc += outer.eval_basis(&u)?.project();
    }
    Ok(acc)
}

/// The strict sampling baseline: the same grid with [`FastEval`] (no allocation per point).
fn sample_fast<Q: Point>(
    outer: &TensorNet<Hom<DVec3>>,
    fo: &mut FastEval<Hom<DVec3>>,
    inner: &TensorNet<Hom<Q>>,
    fi: &mut FastEval<Hom<Q>>,
    deg: &[usize],
    t: &mut [f64],
    u: &mut [f64],
) -> DVec3 {
    let mut acc = DVec3::ZERO;
    let total: usize = deg.iter().map(|d| d + 1).product();
    for f in 0..total {
        let mut g = f;
        for j in (0..deg.len()).rev() {
            t[j] = (g % (deg[j] + 1)) as f64 / deg[j].max(1) as f64;
            g /= deg[j] + 1;
        }
        let k = fi.eval(inner.points(), t).project();
        for (d, ud) in u.iter_mut().enumerate() {
            *ud = k.coord(d);
        }
        acc += fo.eval(outer.points(), u).project();
    }
    acc
}

struct Row {
    name: String,
    degree: Vec<usize>,
    product: f64,
    reused: f64,
    cached: f64,
    direct: Option<f64>,
    sampling: f64,
    sampling_fast: f64,
    /// The core's peak rate (fused multiply-adds per ns), measured side by side with `cached`.
    peak: f64,
    /// Multiply-adds of the product algorithm (without the tables when cached).
    madds: f64,
    madds_cached: f64,
}

fn case<Q: Point>(name: &str, outer_deg: &[usize], inner_deg: &[usize], ro: bool, ri: bool) -> Row {
    let outer = outer_net(outer_deg, ro);
    let inner_map = inner_net::<Q>(inner_deg, ri);
    let inner = InnerMap::from_map(&inner_map);
    let result = compose_with(&outer, &inner, Method::Product).unwrap();
    let degree = result.degree().to_vec();
    let product = time_ns(|| {
        black_box(compose_with(black_box(&outer), black_box(&inner), Method::Product).unwrap());
    });
    // A caller-held Composer: buffers reused, output into reused vectors; without and with
    // the inner-map cache (the latter is a drag of the outer net: same inner map every call).
    let (mut pts, mut w) = (Vec::new(), Vec::new());
    let mut cold = Composer::without_cache();
    let reused = time_ns(|| {
        cold.points_into(black_box(&outer), black_box(&inner), &mut pts, &mut w)
            .unwrap();
        black_box(&pts);
    });
    // The cached run side by side with the core's peak multiply-add kernel.
    let mut warm = Composer::new();
    let (cached, peak) = time_pair_ns(
        || {
            warm.points_into(black_box(&outer), black_box(&inner), &mut pts, &mut w)
                .unwrap();
            black_box(&pts);
        },
        || {
            black_box(peak_round(true, PEAK_ROUNDS));
        },
    );
    let peak = peak_round(true, PEAK_ROUNDS) as f64 / peak;
    let g: f64 = inner_deg.iter().map(|d| (d + 1) as f64).product();
    let terms: f64 = outer_deg
        .iter()
        .map(|&l| {
            (1..=l)
                .map(|i| (g + i as f64 - 1.0) / i as f64)
                .product::<f64>()
        })
        .product();
    let direct = (terms <= DIRECT_TERM_LIMIT as f64).then(|| {
        time_ns(|| {
            black_box(compose_with(black_box(&outer), black_box(&inner), Method::Direct).unwrap());
        })
    });
    let ho = outer.homogeneous();
    let hi = inner_map.homogeneous();
    let sampling = time_ns(|| {
        black_box(sample(black_box(&ho), black_box(&hi), &degree).unwrap());
    });
    let (mut fo, mut fi) = (FastEval::new(&ho), FastEval::new(&hi));
    let (mut t, mut u) = (vec![0.0; degree.len()], vec![0.0; Q::DIM]);
    let sampling_fast = time_ns(|| {
        black_box(sample_fast(
            black_box(&ho),
            &mut fo,
            black_box(&hi),
            &mut fi,
            &degree,
            &mut t,
            &mut u,
        ));
    });
    let n = match *inner_deg {
        [n] => [0, n],
        [n0, n1] => [n0, n1],
        _ => [0, 0],
    };
    let dim = if ro || ri { 4 } else { 3 };
    Row {
        name: name.to_string(),
        degree,
        peak,
        madds: madds(outer_deg, n, dim),
        madds_cached: madds(outer_deg, n, dim) - madds(outer_deg, n, 0),
        product,
        reused,
        cached,
        direct,
        sampling,
        sampling_fast,
    }
}

/// Rounds of the peak kernel per call (12·lanes·rounds multiply-adds, about 10 µs).
const PEAK_ROUNDS: usize = 2000;

fn main() {
    // `cargo bench` passes `--bench`; any other argument filters the cases by name.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let want = |n: &str| filter.is_empty() || filter.iter().any(|f| n.contains(f.as_str()));
    type Case = (&'static str, fn() -> Row);
    let cases: Vec<Case> = vec![
        ("cubic curve into bicubic surface", || {
            case::<DVec2>(
                "cubic curve into bicubic surface",
                &[3, 3],
                &[3],
                false,
                false,
            )
        }),
        ("N=5 curve into (5,5) surface", || {
            case::<DVec2>("N=5 curve into (5,5) surface", &[5, 5], &[5], false, false)
        }),
        ("bicubic surface into tricubic volume", || {
            case::<DVec3>(
                "bicubic surface into tricubic volume",
                &[3, 3, 3],
                &[3, 3],
                false,
                false,
            )
        }),
        ("biquadratic surface into triquadratic volume", || {
            case::<DVec3>(
                "biquadratic surface into triquadratic volume",
                &[2, 2, 2],
                &[2, 2],
                false,
                false,
            )
        }),
        ("rational cubic curve into rational bicubic surface", || {
            case::<DVec2>(
                "rational cubic curve into rational bicubic surface",
                &[3, 3],
                &[3],
                true,
                true,
            )
        }),
        ("rational N=5 curve into rational (5,5) surface", || {
            case::<DVec2>(
                "rational N=5 curve into rational (5,5) surface",
                &[5, 5],
                &[5],
                true,
                true,
            )
        }),
        (
            "rational bicubic surface into rational tricubic volume",
            || {
                case::<DVec3>(
                    "rational bicubic surface into rational tricubic volume",
                    &[3, 3, 3],
                    &[3, 3],
                    true,
                    true,
                )
            },
        ),
        (
            "polynomial cubic curve into rational bicubic surface",
            || {
                case::<DVec2>(
                    "polynomial cubic curve into rational bicubic surface",
                    &[3, 3],
                    &[3],
                    true,
                    false,
                )
            },
        ),
        (
            "rational cubic curve into polynomial bicubic surface",
            || {
                case::<DVec2>(
                    "rational cubic curve into polynomial bicubic surface",
                    &[3, 3],
                    &[3],
                    false,
                    true,
                )
            },
        ),
    ];
    println!(
        "{:<56} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "case",
        "degree",
        "product",
        "reused",
        "cached",
        "direct",
        "sampling",
        "samp.fast",
        "prod/smp",
        "prod/fast",
        "dir/prod",
        "dir/reuse",
        "madds",
        "cach/peak"
    );
    let mut rows = Vec::new();
    for (name, run) in cases {
        if !want(name) {
            continue;
        }
        rows.push(run());
    }
    let (fused, unfused) = (peak_madds_per_ns(true), peak_madds_per_ns(false));
    for r in rows {
        let deg = format!("{:?}", r.degree);
        println!(
            "{:<56} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
            r.name,
            deg,
            fmt_ns(r.product),
            fmt_ns(r.reused),
            fmt_ns(r.cached),
            r.direct.map_or("(refused)".to_string(), fmt_ns),
            fmt_ns(r.sampling),
            fmt_ns(r.sampling_fast),
            format!("{:.2}x", r.product / r.sampling),
            format!("{:.2}x", r.product / r.sampling_fast),
            r.direct
                .map_or("-".to_string(), |d| format!("{:.0}x", d / r.product)),
            r.direct
                .map_or("-".to_string(), |d| format!("{:.0}x", d / r.reused)),
            format!("{:.3e}", r.madds),
            format!("{:.1} %", 100.0 * r.madds_cached / r.cached / r.peak),
        );
    }
    println!(
        "product: compose_with(.., Product) (allocates the result); reused: a caller-held \
         Composer without cache, output into reused vectors; cached: Composer with the inner-map \
         tables cached (an outer net dragged); sampling: outer(inner(t)) at the (degree+1)^J grid \
         with TensorNet::eval_basis; samp.fast: the same with an allocation-free evaluator. \
         Times are minima over 0.5 ms batches. madds: multiply-adds of the product \
         algorithm; cach/peak: the cached run's rate (its multiply-adds without the tables) as \
         a fraction of this core's peak multiply-add rate, measured side by side with it \
         (alone at the end of the run: {fused:.1} fused multiply-adds per ns, {unfused:.1} \
         unfused as the library computes)."
    );
}
