//! The shipped lessons run step by step, headlessly: every view patch applies, every quoted
//! quantity is computed, every task fails before its solution and passes after it, every
//! step pictures, and the numbers the lessons quote agree with independent computations and
//! with the papers' worked examples.

use super::quantity::{evaluate, interior_multiplicities};
use super::*;
use crate::picture::scene::{SceneOptions, display_list_from_document};
use serde_json::Value;

fn lesson(file: &str) -> Lesson {
    load(&shipped_dir().join(file)).unwrap_or_else(|e| panic!("{e}"))
}

fn q(l: &Lesson, step: usize, expr: &str) -> Quantity {
    evaluate(expr, &l.document_at(step).unwrap()).unwrap_or_else(|e| panic!("{expr}: {e}"))
}

fn value(l: &Lesson, step: usize, expr: &str) -> f64 {
    q(l, step, expr).value.unwrap()
}

use super::quantity::Quantity;

/// The scene file of a lesson as raw JSON (read without the document model).
fn raw_scene(l: &Lesson) -> Value {
    serde_json::from_str(&std::fs::read_to_string(&l.scene_path).unwrap()).unwrap()
}

#[test]
fn every_shipped_lesson_runs_step_by_step() {
    let all = list(&shipped_dir());
    assert!(all.len() >= 12, "{} lessons", all.len());
    let mut tasks = 0;
    for (path, l) in &all {
        let l = l
            .as_ref()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for k in 0..l.len() {
            let doc = l.document_at(k).unwrap();
            let text = l.text(Some(k), &doc).unwrap();
            assert!(!text.contains('{'), "{}: {text}", l.name);
            display_list_from_document(&doc, &SceneOptions::default())
                .unwrap_or_else(|e| panic!("{} step {}: {e}", l.name, k + 1));
            if let Some(r) = l.check(k, &doc) {
                tasks += 1;
                assert!(
                    matches!(r, CheckResult::NotYet(_)),
                    "{} step {}: the task is done before the student acts: {r:?}",
                    l.name,
                    k + 1
                );
                let solved = l.solved(k, &doc).unwrap();
                let r = l.check(k, &solved).unwrap();
                assert!(
                    r.done(),
                    "{} step {}: the solution fails: {r:?}",
                    l.name,
                    k + 1
                );
            }
        }
    }
    assert!(tasks >= 5, "{tasks} tasks");
}

#[test]
fn theorem1_degrees_come_from_the_composition() {
    let l = lesson("01-lasser-theorem1.json");
    let raw = raw_scene(&l);
    let deg = &raw["surfaces"][0]["object"]["degree"];
    let (dl, dm) = (deg[0].as_u64().unwrap(), deg[1].as_u64().unwrap());
    let n = raw["curves"][0]["object"]["points"]
        .as_array()
        .unwrap()
        .len() as u64
        - 1;
    assert_eq!(value(&l, 1, "degree.composed"), ((dl + dm) * n) as f64);
    assert_eq!(value(&l, 1, "composed.points"), ((dl + dm) * n + 1) as f64);
    assert!(value(&l, 2, "composed.deviation") < 1e-12);
    // The last task raises N to 4: degree (l+m)·4.
    let last = l.len() - 1;
    let solved = l.solved(last, &l.document_at(last).unwrap()).unwrap();
    let d = evaluate("degree.composed", &solved).unwrap().value.unwrap();
    assert_eq!(d, ((dl + dm) * 4) as f64);
}

#[test]
fn example1_quotes_lassers_weights() {
    let l = lesson("02-lasser-example1.json");
    // Lasser's Example 1: B_0..B_4 are 1, 1/2·(1,1), 1/6·(1,4,1), 1/2·(1,1), 1.
    let w = |r: usize| q(&l, 4, &format!("teaching.weights {r}")).text;
    assert_eq!(w(0), "1");
    assert_eq!(w(1), "1/2, 1/2");
    assert_eq!(w(2), "1/6, 4/6, 1/6");
    assert_eq!(w(3), "1/2, 1/2");
    assert_eq!(w(4), "1");
    // N = 1, l = m = 2: the blossom arguments are 2 u-indices and 2 v-indices from {0, 1}:
    // 2⁴ ordered tuples, 3·3 multisets.
    assert_eq!(value(&l, 3, "teaching.tuples"), 16.0);
    assert_eq!(value(&l, 3, "teaching.nets"), 9.0);
    assert_eq!(value(&l, 3, "teaching.stages"), 3.0);
    assert_eq!(value(&l, 5, "degree.composed"), 4.0);
    let b2 = q(&l, 4, "teaching.combination 2").text;
    assert_eq!(b2.matches('·').count(), 3, "{b2}");
}

#[test]
fn ffd_degree_error_and_exactness() {
    let l = lesson("03-lasser-theorem2-ffd.json");
    let raw = raw_scene(&l);
    let ld: u64 = raw["volumes"][0]["lattice"]["degree"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d.as_u64().unwrap())
        .sum();
    let ed = &raw["volumes"][0]["embedded"][0]["degree"];
    let want = format!(
        "({}, {})",
        ld * ed[0].as_u64().unwrap(),
        ld * ed[1].as_u64().unwrap()
    );
    assert_eq!(q(&l, 1, "ffd.degree").text, want);
    assert!(value(&l, 1, "ffd.deviation") < 1e-12);
    assert!(value(&l, 2, "ffd.error") > 1e-3);
}

#[test]
fn rational_and_spline_compositions() {
    let l = lesson("04-lasser-theorem3-rational.json");
    assert_eq!(value(&l, 0, "degree.composed"), 12.0);
    assert_eq!(value(&l, 1, "degree.composed 1"), 6.0);
    assert!(value(&l, 1, "composed.deviation") < 1e-12);
    let l = lesson("05-lasser-splines.json");
    let doc = l.document_at(1).unwrap();
    let k = super::check::composed(&doc, 0).unwrap();
    let ms = interior_multiplicities(&k.knots, k.degree);
    assert!(!ms.is_empty());
    // Theorem 6: multiplicity = degree − continuity at every remaining knot.
    for (t, m) in &ms {
        let bp = k
            .breakpoints
            .iter()
            .find(|b| (b.t - t).abs() < 1e-9)
            .unwrap();
        assert_eq!(*m, k.degree - bp.continuity, "at t = {t}");
    }
    assert_eq!(value(&l, 0, "spline.pieces"), (ms.len() + 1) as f64);
}

/// Σ b_{ijk}·n!/(i!j!k!)·u^i v^j w^k in the fixed index order, from the file's numbers.
fn bernstein(n: usize, ords: &[f64], u: [f64; 3]) -> f64 {
    let f = |k: usize| (1..=k).product::<usize>() as f64;
    let mut q = 0;
    let mut s = 0.0;
    for k in 0..=n {
        for j in 0..=n - k {
            let i = n - j - k;
            s += ords[q] * f(n) / (f(i) * f(j) * f(k))
                * u[0].powi(i as i32)
                * u[1].powi(j as i32)
                * u[2].powi(k as i32);
            q += 1;
        }
    }
    s
}

fn ordinates(raw: &Value, s: usize) -> Vec<f64> {
    raw["surfaces"][s]["object"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| match v {
            Value::String(t) => match t.split_once('/') {
                Some((a, b)) => a.parse::<f64>().unwrap() / b.parse::<f64>().unwrap(),
                None => t.parse().unwrap(),
            },
            v => v.as_f64().unwrap(),
        })
        .collect()
}

#[test]
fn de_casteljau_and_elevation_quote_independent_values() {
    let l = lesson("06-farin-de-casteljau.json");
    let ords = ordinates(&raw_scene(&l), 0);
    let want = bernstein(3, &ords, [0.5, 0.25, 0.25]);
    assert!((value(&l, 1, "triangle.value 0 0.5 0.25 0.25") - want).abs() < 1e-14);
    assert!((value(&l, 2, "triangle.sum 0 0.5 0.25 0.25") - want).abs() < 1e-14);
    // The edge P1P2 is the cubic b300, b210, b120, b030 (Fig. 1's scheme at t = 1/2).
    let edge = (ords[0] + 3.0 * ords[1] + 3.0 * ords[2] + ords[3]) / 8.0;
    assert!((value(&l, 2, "triangle.value 0 0.5 0.5 0") - edge).abs() < 1e-14);
    let l = lesson("07-farin-elevation.json");
    assert!(value(&l, 1, "elevation.change 0") < 1e-14);
    // The scene's second triangle is the elevated quadratic of Fig. 4: eq. (25) by hand.
    let raw = raw_scene(&l);
    let (b, c) = (ordinates(&raw, 0), ordinates(&raw, 1));
    let at = |n: usize, i: usize, j: usize, k: usize| -> Option<usize> {
        blossom::triangle::index_of(n, [i, j, k])
    };
    for k in 0..=3usize {
        for j in 0..=3 - k {
            let i = 3 - j - k;
            let mut s = 0.0;
            for (m, ijk) in [
                (i, [i.wrapping_sub(1), j, k]),
                (j, [i, j.wrapping_sub(1), k]),
                (k, [i, j, k.wrapping_sub(1)]),
            ] {
                if m > 0 {
                    s += m as f64 * b[at(2, ijk[0], ijk[1], ijk[2]).unwrap()];
                }
            }
            let e = c[at(3, i, j, k).unwrap()];
            assert!((s / 3.0 - e).abs() < 1e-12, "c_{i}{j}{k}");
        }
    }
}

#[test]
fn joins_rho_and_dimensions() {
    let l = lesson("08-farin-cr-join.json");
    assert_eq!(value(&l, 0, "edge.order 0 1"), 1.0);
    assert!(value(&l, 0, "edge.jump 0 1 0") < 1e-9);
    assert!(value(&l, 0, "edge.jump 0 1 1") < 1e-9);
    assert!(value(&l, 0, "edge.jump 0 1 2") > 1e-6);
    let l = lesson("09-farin-rho.json");
    // Farin's Example 5: ρ(3, 1) = 2; the printed Theorem 6 for 2r < n:
    // ρ = (r−1)‾ + (n−2r)(n−r).
    assert_eq!(value(&l, 0, "rho 3 1"), 2.0);
    assert_eq!(value(&l, 1, "rho 4 1"), 6.0);
    assert_eq!(value(&l, 1, "rho 5 1"), 12.0);
    assert_eq!(value(&l, 1, "rho 5 2"), 4.0);
    assert_eq!(value(&l, 1, "dim.ct 3 1"), 12.0);
    // One interior vertex, four boundary vertices: 10 + ρ + (4−3)·(3−1)‾ = 15.
    assert_eq!(value(&l, 2, "dimension.theorem11"), 15.0);
    assert_eq!(value(&l, 2, "dimension"), 15.0);
    let l = lesson("10-farin-dimension.json");
    // Morgan–Scott: dim S_2^1 = 7 at the symmetric position, the formula 6.
    assert_eq!(value(&l, 0, "dimension.theorem11"), 6.0);
    assert_eq!(value(&l, 1, "dimension"), 7.0);
    assert_eq!(value(&l, 0, "interior.vertices"), 3.0);
    let raw = raw_scene(&l);
    let t = &raw["triangulations"][0];
    assert_eq!(
        value(&l, 0, "triangles"),
        t["triangles"].as_array().unwrap().len() as f64
    );
    assert_eq!(value(&l, 0, "degree.n"), t["degree"].as_f64().unwrap());
    assert_eq!(
        value(&l, 0, "smoothness.r"),
        t["smoothness"].as_f64().unwrap()
    );
}

#[test]
fn clough_tocher_precision() {
    let l = lesson("11-farin-clough-tocher.json");
    assert!(value(&l, 1, "ct.error") < 1e-12);
    let l = lesson("12-farin-clough-tocher-c2.json");
    assert!(value(&l, 1, "ct.error") < 1e-10);
    // dim τ_7^2 = (8)‾ + ρ(7, 2), ρ(7, 2) = (2−1)‾ + (7−4)·(7−2) = 16 by the printed Theorem 6.
    assert_eq!(value(&l, 0, "dim.ct 7 2"), 36.0 + 16.0);
    assert_eq!(value(&l, 0, "dim.triangle 7"), 36.0);
}
