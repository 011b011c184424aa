//! Free-form deformation of many patches: 32 bicubic patches through a tricubic
//! lattice, each composed exactly into a TP surface of degree (27, 27) (Lasser Theorem 2).
//! Two models: 32 patches generated here (a closed blob of 4 × 8 patches inside the unit cube,
//! deterministic) and the Utah teapot of `assets/ffd-teapot.json` (32 patches, its lattice).
//!
//! Measured in the same run and printed with ratios:
//! * `serial`: [`compose`] patch after patch on one thread;
//! * `parallel`: [`compose_many`] (rayon across patches);
//! * `drag`: a [`Deformer`] kept across calls (per-patch cached tables, output vectors reused,
//!   parallel) — what an editor pays per frame while the lattice is dragged;
//! * `linear`: a [`Deformer::with_linear_maps`] (each patch's composition kept as a linear
//!   map of the lattice points, applied as one matrix product per frame), on one thread and
//!   on all, with the rank-1 updates off (`incremental(false)`: the same outer net every
//!   call, the full product each time); `lin.setup` is its first call (building the maps);
//! * `rank-1`: the same deformer with rank-1 updates (the default) while ONE interior lattice
//!   point moves every call, as in a drag — an O(S) update of each composed net;
//! * baseline `sampling`: outer(inner(s, t)) at the 28 × 28 grid of every patch with an
//!   allocation-free evaluator, on one thread and in parallel — what a fit-based method must at
//!   least pay.
//!
//! Run briefly: `cargo bench -p blossom --bench ffd` (`BENCH_MS`, default 150, per measurement).

use blossom::compose::{Deformer, InnerMap, compose, compose_many};
use blossom::glam::DVec3;
use blossom::point::Hom;
use blossom::tensor::{TensorMap, TensorNet};
use rayon::prelude::*;
use std::hint::black_box;
mod common;
use common::{FastEval, fmt_ns, time_ns};

/// A deformed tricubic lattice over the unit cube (twisted about z, bent), optionally rational.
fn lattice(rational: bool) -> TensorMap<DVec3> {
    let mut pts = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..4 {
                let (x, y, z) = (i as f64 / 3.0, j as f64 / 3.0, k as f64 / 3.0);
                let a = 0.6 * z;
                let (c, s) = (a.cos(), a.sin());
                let (px, py) = (x - 0.5, y - 0.5);
                pts.push(DVec3::new(
                    c * px - s * py + 0.2 * z * z,
                    s * px + c * py,
                    z + 0.1 * (3.0 * x).sin(),
                ));
            }
        }
    }
    let w = rational.then(|| {
        (0..64)
            .map(|f| 1.0 + 0.4 * ((f * 7 % 11) as f64 / 10.0))
            .collect()
    });
    TensorMap::new(vec![3, 3, 3], pts, w).unwrap()
}

/// 32 bicubic patches: a 4 × 8 grid of patches over a closed, bumpy blob inside the cube.
fn generated_patches() -> Vec<InnerMap> {
    let mut out = Vec::new();
    for pu in 0..4 {
        for pv in 0..8 {
            let mut c: Vec<Vec<f64>> = vec![Vec::new(); 3];
            for i in 0..4 {
                for j in 0..4 {
                    let th = std::f64::consts::PI * (pu as f64 + i as f64 / 3.0) / 4.0;
                    let ph = std::f64::consts::TAU * (pv as f64 + j as f64 / 3.0) / 8.0;
                    let r = 0.35 + 0.05 * (3.0 * ph).sin() * th.sin();
                    c[0].push(0.5 + r * th.sin() * ph.cos());
                    c[1].push(0.5 + r * th.sin() * ph.sin());
                    c[2].push(0.5 + r * th.cos());
                }
            }
            out.push(InnerMap::new(vec![3, 3], c, None).unwrap());
        }
    }
    out
}

/// The teapot scene: its lattice and its 32 embedded patches (lattice parameters).
fn teapot() -> (TensorMap<DVec3>, Vec<InnerMap>) {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("../../../assets/ffd-teapot.json")).unwrap();
    let vol = &v["volumes"][0];
    let pts = |p: &serde_json::Value| -> Vec<[f64; 3]> {
        p.as_array()
            .unwrap()
            .iter()
            .map(|q| {
                let a = q.as_array().unwrap();
                [0, 1, 2].map(|i| a[i].as_f64().unwrap())
            })
            .collect()
    };
    let lat = pts(&vol["lattice"]["points"]);
    let outer = TensorMap::new(
        vec![3, 3, 3],
        lat.iter().map(|p| DVec3::from_array(*p)).collect(),
        None,
    )
    .unwrap();
    let inners = vol["embedded"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            let p = pts(&e["points"]);
            let c = (0..3).map(|d| p.iter().map(|q| q[d]).collect()).collect();
            InnerMap::new(vec![3, 3], c, None).unwrap()
        })
        .collect();
    (outer, inners)
}

/// outer(inner(s, t)) at the 28 × 28 grid of one patch, allocation-free.
fn sample_patch(
    outer: &TensorNet<Hom<DVec3>>,
    fo: &mut FastEval<Hom<DVec3>>,
    inner: &TensorNet<DVec3>,
    fi: &mut FastEval<DVec3>,
) -> DVec3 {
    let mut acc = DVec3::ZERO;
    for a in 0..=27 {
        for b in 0..=27 {
            let k = fi.eval(inner.points(), &[a as f64 / 27.0, b as f64 / 27.0]);
            acc += fo.eval(outer.points(), &[k.x, k.y, k.z]).project();
        }
    }
    acc
}

struct Row {
    name: &'static str,
    serial: f64,
    parallel: f64,
    drag: f64,
    lin_setup: f64,
    lin1: f64,
    lin: f64,
    rank1: f64,
    sampling: f64,
    sampling_par: f64,
}

fn case(name: &'static str, outer: &TensorMap<DVec3>, inners: &[InnerMap]) -> Row {
    let serial = time_ns(|| {
        for i in inners {
            black_box(compose(black_box(outer), i).unwrap());
        }
    });
    let parallel = time_ns(|| {
        black_box(compose_many(black_box(outer), inners).unwrap());
    });
    let mut d = Deformer::new();
    let mut out = Vec::new();
    let drag = time_ns(|| {
        d.points_into(black_box(outer), inners, &mut out).unwrap();
        black_box(&out);
    });
    let t0 = std::time::Instant::now();
    let mut ld = Deformer::with_linear_maps().incremental(false);
    ld.points_into(outer, inners, &mut out).unwrap();
    let lin_setup = t0.elapsed().as_nanos() as f64;
    let lin = time_ns(|| {
        ld.points_into(black_box(outer), inners, &mut out).unwrap();
        black_box(&out);
    });
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let lin1 = one.install(|| {
        time_ns(|| {
            ld.points_into(black_box(outer), inners, &mut out).unwrap();
            black_box(&out);
        })
    });
    // One interior point (index (1, 1, 1)) moved on a small circle every call.
    let mut rd = Deformer::with_linear_maps();
    rd.points_into(outer, inners, &mut out).unwrap();
    let (deg, base, w) = (outer.degree().to_vec(), outer.points(), outer.weights());
    let frames: Vec<TensorMap<DVec3>> = (0..16)
        .map(|k| {
            let mut p = base.clone();
            let a = k as f64 * 0.4;
            p[21] += DVec3::new(0.05 * a.cos(), 0.05 * a.sin(), 0.0);
            TensorMap::new(deg.clone(), p, w.clone()).unwrap()
        })
        .collect();
    let mut k = 0;
    let rank1 = time_ns(|| {
        k = (k + 1) % frames.len();
        rd.points_into(black_box(&frames[k]), inners, &mut out)
            .unwrap();
        black_box(&out);
    });
    let ho = outer.homogeneous();
    let nets: Vec<TensorNet<DVec3>> = inners
        .iter()
        .map(|i| {
            let pts = (0..16)
                .map(|g| DVec3::new(i.coord(0)[g], i.coord(1)[g], i.coord(2)[g]))
                .collect();
            TensorNet::new(vec![3, 3], pts).unwrap()
        })
        .collect();
    let (mut fo, mut fi) = (FastEval::new(&ho), FastEval::new(&nets[0]));
    let sampling = time_ns(|| {
        for n in &nets {
            black_box(sample_patch(&ho, &mut fo, n, &mut fi));
        }
    });
    let sampling_par = time_ns(|| {
        let s: DVec3 = nets
            .par_iter()
            .map_init(
                || (FastEval::new(&ho), FastEval::new(&nets[0])),
                |(fo, fi), n| sample_patch(&ho, fo, n, fi),
            )
            .sum();
        black_box(s);
    });
    Row {
        name,
        serial,
        parallel,
        drag,
        lin_setup,
        lin1,
        lin,
        rank1,
        sampling,
        sampling_par,
    }
}

fn main() {
    println!(
        "FFD: 32 bicubic patches through a tricubic lattice, composed degree (27, 27); \
         rayon threads: {}",
        rayon::current_num_threads()
    );
    let gen_inners = generated_patches();
    let (tea_outer, tea_inners) = teapot();
    let rows = [
        case(
            "generated, polynomial lattice",
            &lattice(false),
            &gen_inners,
        ),
        case("generated, rational lattice", &lattice(true), &gen_inners),
        case("teapot (assets/ffd-teapot.json)", &tea_outer, &tea_inners),
    ];
    println!(
        "{:<34} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9} {:>9}",
        "case",
        "serial",
        "parallel",
        "drag",
        "lin.setup",
        "linear 1t",
        "linear",
        "rank-1",
        "sampling",
        "samp.par",
        "ser/par",
        "ser/samp",
        "lin1/samp",
        "lin/rank1"
    );
    for r in rows {
        println!(
            "{:<34} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7.2}x {:>8.2}x {:>8.2}x {:>8.1}x",
            r.name,
            fmt_ns(r.serial),
            fmt_ns(r.parallel),
            fmt_ns(r.drag),
            fmt_ns(r.lin_setup),
            fmt_ns(r.lin1),
            fmt_ns(r.lin),
            fmt_ns(r.rank1),
            fmt_ns(r.sampling),
            fmt_ns(r.sampling_par),
            r.serial / r.parallel,
            r.serial / r.sampling,
            r.lin1 / r.sampling,
            r.lin / r.rank1,
        );
    }
    println!(
        "serial: compose() patch by patch; parallel: compose_many (rayon); drag: Deformer with \
         per-patch cached tables, outputs reused; linear: Deformer::with_linear_maps (1t: on one \
         thread; rank-1 updates off), lin.setup its first call; rank-1: the same with rank-1 \
         updates while one lattice point moves per call; sampling: the 28x28 grid per patch with an \
         allocation-free evaluator (samp.par: in parallel). Minima over short batches."
    );
}
