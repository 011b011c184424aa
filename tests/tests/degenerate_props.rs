//! Property tests for degenerate geometry through the public subcommand APIs:
//! coincident control points, zero-area and sliver triangles, P4 on or near the shared edge's
//! line, weights near zero, inner curves leaving the domain, degrees at and past the limits,
//! huge magnitudes. Every input must give, without a panic, either a typed error with a
//! one-line message or a result whose numbers are all finite (serde_json writes a non-finite
//! f64 as `null`, so "finite" means: no `null` where a number belongs).
//!
//! An error is not always acceptable: where a generated input is valid (a non-degenerate
//! domain triangle such as the unit triangle, ordinary magnitudes, P4 clearly across the
//! edge), it must succeed, and its values are checked independently of Blossom — the
//! composed curve against F(K(t)) evaluated by the test's own Bernstein sums, the C^r
//! neighbour against the patch's polynomial extension with the rows k ≤ r determined, the
//! dimension of a cell against Schumaker's formula, the Clough–Tocher interpolant against the
//! data at the vertices. An input outside the documented range (r > n) must be refused.

use blossom_app::cli;
use proptest::prelude::*;
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Coordinates that stress the arithmetic: zeros, coincidences, tiny and huge magnitudes.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0f64..3.0,
        1 => Just(0.0),
        1 => Just(1.0),
        1 => Just(1e-300),
        1 => Just(-1e-300),
        1 => Just(1e150),
        1 => Just(-1e300),
    ]
}

/// Weights near zero, near overflow, and ordinary.
fn weight() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => 0.1f64..10.0,
        1 => Just(1e-300),
        1 => Just(1e-12),
        1 => Just(1e12),
        1 => Just(0.0),
        1 => Just(-1.0),
    ]
}

fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

/// Runs `f` on `input`; checks the no-panic / one-line-error / finite-result contract on the
/// output fields named in `numeric` (null is allowed elsewhere, e.g. for queries outside).
fn check(
    what: &str,
    input: &Value,
    numeric: &[&str],
    f: fn(&str, Option<u32>) -> Result<Value, cli::CliError>,
) -> Result<(), TestCaseError> {
    let text = input.to_string();
    let out = catch_unwind(AssertUnwindSafe(|| f(&text, None)));
    let out = match out {
        Err(_) => return Err(TestCaseError::fail(format!("{what} panicked on {text}"))),
        Ok(o) => o,
    };
    match out {
        Err(e) => {
            let m = e.to_string();
            prop_assert!(!m.is_empty() && !m.contains('\n'), "{what}: message {m:?}");
        }
        Ok(v) => {
            for key in numeric {
                prop_assert!(
                    !has_null(&v[*key]),
                    "{what}: non-finite numbers in {key:?} for {text}: {}",
                    v[*key]
                );
            }
        }
    }
    Ok(())
}

fn net(count: usize, dim: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(coord(), dim), count)
}

fn compose_case() -> impl Strategy<Value = Value> {
    (
        0usize..4,
        0usize..4,
        0usize..5,
        1usize..4,
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(l, m, n, dim, ow, iw, direct)| {
            let outer_count = (l + 1) * (m + 1);
            (
                net(outer_count, dim),
                // Inner points in [-2, 3]² leave the unit square (extrapolation).
                net(n + 1, 2),
                prop::collection::vec(weight(), outer_count),
                prop::collection::vec(weight(), n + 1),
                // Coincident control points: all inner points equal.
                any::<bool>(),
            )
                .prop_map(move |(op, mut ip, owt, iwt, coincide)| {
                    if coincide {
                        let p = ip[0].clone();
                        ip.iter_mut().for_each(|q| *q = p.clone());
                    }
                    let mut outer = json!({"type": "tensor", "degree": [l, m], "points": op});
                    if ow {
                        outer["weights"] = json!(owt);
                    }
                    let mut inner = json!({"type": "tensor", "degree": [n], "points": ip});
                    if iw {
                        inner["weights"] = json!(iwt);
                    }
                    let method = if direct { "direct" } else { "product" };
                    json!({"outer": outer, "inner": inner, "method": method})
                })
        })
}

/// A domain triangle that is often degenerate: coincident, collinear or a sliver.
fn domain() -> impl Strategy<Value = Vec<[f64; 2]>> {
    (
        prop_oneof![Just(0.0), Just(1e-300), Just(1e-9), -1.0f64..1.0],
        0u8..4,
    )
        .prop_map(|(eps, kind)| match kind {
            0 => vec![[0.0, 0.0], [1.0, 0.0], [0.5, eps]],
            1 => vec![[0.0, 0.0], [0.0, 0.0], [0.0, 1.0]],
            2 => vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0 + eps]],
            _ => vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        })
}

fn triangle_compose_case() -> impl Strategy<Value = Value> {
    (0usize..4, 0usize..4, 2usize..4, domain()).prop_flat_map(|(deg, n, idim, dom)| {
        let count = (deg + 1) * (deg + 2) / 2;
        (net(count, 3), net(n + 1, idim)).prop_map(move |(op, ip)| {
            json!({
                "outer": {"type": "triangle", "degree": deg, "domain": dom.clone(), "points": op},
                "inner": {"type": "tensor", "degree": [n], "points": ip},
            })
        })
    })
}

fn join_case() -> impl Strategy<Value = Value> {
    (0usize..5, 0usize..7, domain()).prop_flat_map(|(n, r, dom)| {
        let count = (n + 1) * (n + 2) / 2;
        (
            net(count, 1),
            // P4 below the edge, on its line, barely off it, or on P3's side.
            prop_oneof![
                Just([0.5, -1.0]),
                Just([2.0, 0.0]),
                Just([0.5, -1e-300]),
                Just([0.5, 1.0]),
                (coord(), coord()).prop_map(|(x, y)| [x, y]),
            ],
        )
            .prop_map(move |(pts, p4)| {
                json!({
                    "patch": {"type": "triangle", "degree": n, "domain": dom.clone(), "points": pts},
                    "opposite": p4, "r": r,
                })
            })
    })
}

/// Small point sets with coincident and collinear points, and random triangle indices.
fn mesh() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<[usize; 3]>)> {
    let pt = prop_oneof![
        3 => (-2i32..3, -2i32..3).prop_map(|(x, y)| [x as f64, y as f64]),
        1 => Just([0.0, 0.0]),
        1 => (0.0f64..1.0).prop_map(|t| [t, t]),
    ];
    (
        prop::collection::vec(pt, 3..7),
        prop::collection::vec([0usize..7, 0usize..7, 0usize..7], 1..4),
    )
}

fn dimension_case() -> impl Strategy<Value = Value> {
    (mesh(), 0usize..5, 0usize..5).prop_map(
        |((p, t), n, r)| json!({"points": p, "triangles": t, "degree": n, "smoothness": r}),
    )
}

fn ct_case() -> impl Strategy<Value = Value> {
    (mesh(), any::<bool>(), any::<bool>(), any::<bool>()).prop_flat_map(
        |((p, t), c2, give_triangles, far_query)| {
            let k = p.len();
            prop::collection::vec(coord(), k).prop_map(move |values| {
                let mut v = json!({
                    "points": p.clone(), "values": values,
                    "scheme": if c2 { "c2" } else { "c1" },
                    "query": if far_query { json!([[1e300, -1e300], [0.25, 0.25]]) }
                             else { json!([[0.0, 0.0], [0.5, 0.5]]) },
                });
                if give_triangles {
                    v["triangles"] = json!(t.clone());
                }
                v
            })
        },
    )
}

/// An outer B-spline surface (clamped knots, one interior knot in u) with the same nets.
fn bspline_compose_case() -> impl Strategy<Value = Value> {
    (1usize..3, 0usize..3, 1usize..3).prop_flat_map(|(p, n, dim)| {
        let count = (p + 2) * (p + 1);
        let mut ku = vec![0.0; p + 1];
        ku.push(0.5);
        ku.extend(vec![1.0; p + 1]);
        let kv: Vec<f64> = [vec![0.0; p + 1], vec![1.0; p + 1]].concat();
        (net(count, dim), net(n + 1, 2)).prop_map(move |(op, ip)| {
            json!({
                "outer": {"type": "bspline", "degree": [p, p], "knots": [ku.clone(), kv.clone()],
                          "points": op},
                "inner": {"type": "tensor", "degree": [n], "points": ip},
            })
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn compose_degenerate_nets(input in compose_case()) {
        check("compose", &input, &["result"], cli::compose::run)?;
    }

    #[test]
    fn compose_into_degenerate_triangles(input in triangle_compose_case()) {
        check("compose", &input, &["result"], cli::compose::run)?;
        if valid_triangle_compose(&input) {
            verify_triangle_compose(&input)?;
        }
    }

    #[test]
    fn compose_into_degenerate_bsplines(input in bspline_compose_case()) {
        check("compose", &input, &["result"], cli::compose::run)?;
        // A constant inner curve (degree 0) is refused (its composition is a point), and so is
        // one that leaves the knot ranges [0, 1]² (docs/FORMATS.md §6.3): inner control points
        // in [0, 1]² keep the curve inside.
        let inside = floats(&input["inner"]["points"]).iter().flatten().all(|x| (0.0..=1.0).contains(x));
        if all_moderate(&input) && inside && input["inner"]["degree"][0].as_u64() > Some(0) {
            verify_bspline_compose(&input)?;
        }
    }

    #[test]
    fn join_degenerate_configurations(input in join_case()) {
        check("join", &input, &["result"], cli::join::run)?;
        let (n, r) = (input["patch"]["degree"].as_u64().unwrap(), input["r"].as_u64().unwrap());
        if r > n {
            prop_assert!(cli::join::run(&input.to_string(), None).is_err(), "r > n accepted: {}", input);
        } else if valid_join(&input) {
            verify_join(&input)?;
        }
    }

    #[test]
    fn dimension_degenerate_meshes(input in dimension_case()) {
        check("dimension", &input, &["dimension"], cli::dimension::run)?;
    }

    #[test]
    fn clough_tocher_degenerate_data(input in ct_case()) {
        check("clough-tocher", &input, &["vertex_gradients"], cli::clough_tocher::run)?;
    }

    /// The valid counterpart of the degenerate joins: a non-degenerate domain (the unit
    /// triangle among others), P4 clearly across the edge, ordinary ordinates.
    #[test]
    fn ordinary_joins_are_the_polynomial_extension_with_rows_k_le_r_fixed(input in ordinary_join_case()) {
        prop_assert!(valid_join(&input), "{}", input);
        verify_join(&input)?;
    }

    /// The valid counterpart of the degenerate triangle compositions.
    #[test]
    fn ordinary_curves_in_triangles_compose_to_f_of_k(input in ordinary_triangle_compose_case()) {
        prop_assert!(valid_triangle_compose(&input), "{}", input);
        verify_triangle_compose(&input)?;
    }

    /// The dimension of S_n^r on a cell (one interior vertex, its k triangles): Schumaker's
    /// formula, exact for cells, C(r+2, 2) + k·C(n−r+1, 2) + Σ_{j=1}^{n−r} (r + j + 1 − j·e)₊
    /// with e the number of distinct lines through the interior vertex.
    #[test]
    fn the_dimension_of_a_cell_is_schumakers(cell in cell_case(), n in 1usize..5, r in 0usize..5) {
        let (points, triangles, e) = cell;
        let input = json!({"points": points, "triangles": triangles, "degree": n, "smoothness": r});
        let out = cli::dimension::run(&input.to_string(), None);
        if r > n {
            prop_assert!(out.is_err(), "r > n accepted: {}", input);
            return Ok(());
        }
        let out = match out {
            Ok(v) => v,
            Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
        };
        let k = triangles.len();
        let c2 = |a: usize| a * a.saturating_sub(1) / 2;
        let sigma: usize = (1..=n - r).map(|j| (r + j + 1).saturating_sub(j * e)).sum();
        let want = c2(r + 2) + k * c2(n - r + 1) + sigma;
        prop_assert_eq!(out["dimension"].as_u64(), Some(want as u64), "{} slopes, {}", e, input);
    }

    /// The Clough–Tocher interpolants interpolate: at every data point the value is the
    /// datum (distinct points, not all on a line, ordinary values).
    #[test]
    fn clough_tocher_interpolates_the_values_at_the_points(input in ordinary_ct_case()) {
        let out = match cli::clough_tocher::run(&input.to_string(), None) {
            Ok(v) => v,
            Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
        };
        let want: Vec<f64> = serde_json::from_value(input["values"].clone()).unwrap();
        let got = out["values"].as_array().unwrap();
        prop_assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            let g = g.as_f64();
            prop_assert!(g.is_some_and(|g| (g - w).abs() <= 1e-9 * (1.0 + w.abs())),
                "point {}: {:?} for the datum {} ({})", i, g, w, input);
        }
    }
}

/// Whether every number of `v` has a size below 10 (the generators' 1e150 and 1e300 are
/// out; 1e-300 is ordinary).
fn all_moderate(v: &Value) -> bool {
    match v {
        Value::Number(x) => x.as_f64().is_some_and(|x| x.abs() < 10.0),
        Value::Array(a) => a.iter().all(all_moderate),
        Value::Object(o) => o.values().all(all_moderate),
        _ => true,
    }
}

/// Twice the signed area of (a, b, c).
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn pt(v: &Value) -> [f64; 2] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
}

/// The barycentric coordinates of `p` with respect to the triangle `d` (Cramer's rule).
fn bary(d: [[f64; 2]; 3], p: [f64; 2]) -> [f64; 3] {
    let a = cross(d[0], d[1], d[2]);
    [
        cross(p, d[1], d[2]) / a,
        cross(d[0], p, d[2]) / a,
        cross(d[0], d[1], p) / a,
    ]
}

fn domain_of(v: &Value) -> [[f64; 2]; 3] {
    [pt(&v[0]), pt(&v[1]), pt(&v[2])]
}

fn factorial(k: usize) -> f64 {
    (1..=k).map(|x| x as f64).product()
}

/// A Bézier triangle of degree n at barycentric `u`: Σ b_{ijk} n!/(i! j! k!) uⁱ vʲ wᵏ over
/// the ordinates in the order of docs/FORMATS.md §3.2 (k rows, j within a row).
fn triangle_at(n: usize, ords: &[Vec<f64>], u: [f64; 3]) -> Vec<f64> {
    let mut out = vec![0.0; ords[0].len()];
    let mut idx = 0;
    for k in 0..=n {
        for j in 0..=n - k {
            let i = n - j - k;
            let c = factorial(n) / (factorial(i) * factorial(j) * factorial(k))
                * u[0].powi(i as i32)
                * u[1].powi(j as i32)
                * u[2].powi(k as i32);
            for (o, b) in out.iter_mut().zip(&ords[idx]) {
                *o += c * b;
            }
            idx += 1;
        }
    }
    out
}

/// Ordinates written as numbers or as lists of numbers.
fn ordinates(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| match p.as_array() {
            Some(a) => a.iter().map(|x| x.as_f64().unwrap()).collect(),
            None => vec![p.as_f64().unwrap()],
        })
        .collect()
}

/// A triangle composition the documentation promises to compute: a domain of clear area,
/// cartesian inner points (2 coordinates), ordinary magnitudes.
fn valid_triangle_compose(input: &Value) -> bool {
    let outer = &input["outer"];
    let d = domain_of(&outer["domain"]);
    all_moderate(input)
        && input["inner"]["points"][0]
            .as_array()
            .is_some_and(|p| p.len() == 2)
        && cross(d[0], d[1], d[2]).abs() >= 1e-3
}

/// The composed curve equals F(K(t)), F evaluated by [`triangle_at`] at K(t)'s barycentric
/// coordinates, at several t.
fn verify_triangle_compose(input: &Value) -> Result<(), TestCaseError> {
    let out = match cli::compose::run(&input.to_string(), None) {
        Ok(v) => v,
        Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
    };
    let outer = &input["outer"];
    let n = outer["degree"].as_u64().unwrap() as usize;
    let d = domain_of(&outer["domain"]);
    let b = ordinates(&outer["points"]);
    let inner = floats(&input["inner"]["points"]);
    let res = floats(&out["result"]["points"]);
    let size = b.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
    for t in [0.0, 0.3, 0.5, 0.77, 1.0] {
        let k = casteljau_h(&inner, t);
        let u = bary(d, [k[0], k[1]]);
        let want = triangle_at(n, &b, u);
        let got = casteljau_h(&res, t);
        let scale = size * (1.0 + u.iter().map(|x| x.abs()).sum::<f64>()).powi(n as i32);
        prop_assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            prop_assert!(
                (g - w).abs() <= 1e-9 * scale,
                "t = {}: {:?} vs F(K(t)) = {:?} for {}",
                t,
                got,
                want,
                input
            );
        }
    }
    Ok(())
}

/// The value of a clamped B-spline basis (Cox–de Boor) of degree p at t.
fn basis(knots: &[f64], p: usize, t: f64) -> Vec<f64> {
    let m = knots.len() - p - 1;
    let last = knots[knots.len() - 1];
    let mut nb: Vec<f64> = (0..knots.len() - 1)
        .map(|i| {
            let inside = knots[i] <= t && t < knots[i + 1];
            // The right end belongs to the last non-empty span.
            let end = t == last && knots[i] < knots[i + 1] && knots[i + 1] == last;
            if inside || end { 1.0 } else { 0.0 }
        })
        .collect();
    for q in 1..=p {
        for i in 0..knots.len() - 1 - q {
            let a = knots[i + q] - knots[i];
            let b = knots[i + q + 1] - knots[i + 1];
            let left = if a > 0.0 {
                (t - knots[i]) / a * nb[i]
            } else {
                0.0
            };
            let right = if b > 0.0 {
                (knots[i + q + 1] - t) / b * nb[i + 1]
            } else {
                0.0
            };
            nb[i] = left + right;
        }
    }
    nb.truncate(m);
    nb
}

/// A composition with a B-spline outer surface of ordinary magnitudes and an inner curve
/// inside the knot ranges that is not constant must succeed, and at
/// the ends of the inner curve (inside the knot range or not) the result is the surface at
/// K(0) and K(1), the surface evaluated by [`basis`] (inside the knot range only).
fn verify_bspline_compose(input: &Value) -> Result<(), TestCaseError> {
    let out = match cli::compose::run(&input.to_string(), None) {
        Ok(v) => v,
        Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
    };
    let outer = &input["outer"];
    let p = outer["degree"][0].as_u64().unwrap() as usize;
    let ku: Vec<f64> = serde_json::from_value(outer["knots"][0].clone()).unwrap();
    let kv: Vec<f64> = serde_json::from_value(outer["knots"][1].clone()).unwrap();
    let net = floats(&outer["points"]);
    let cols = kv.len() - p - 1;
    let inner = floats(&input["inner"]["points"]);
    let res = &out["result"];
    let size = net.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
    for (t, k) in [(0.0, &inner[0]), (1.0, &inner[inner.len() - 1])] {
        if !k.iter().all(|x| (0.0..=1.0).contains(x)) {
            continue;
        }
        let (bu, bv) = (basis(&ku, p, k[0]), basis(&kv, p, k[1]));
        let mut want = vec![0.0; net[0].len()];
        for (i, a) in bu.iter().enumerate() {
            for (j, b) in bv.iter().enumerate() {
                for (w, x) in want.iter_mut().zip(&net[i * cols + j]) {
                    *w += a * b * x;
                }
            }
        }
        // The result is a B-spline or a Bézier curve; its ends are its end points (clamped).
        let pts = floats(&res["points"]);
        let got = if t == 0.0 {
            &pts[0]
        } else {
            &pts[pts.len() - 1]
        };
        for (g, w) in got.iter().zip(&want) {
            prop_assert!(
                (g - w).abs() <= 1e-9 * size,
                "t = {}: {:?} vs S(K(t)) = {:?} for {}",
                t,
                got,
                want,
                input
            );
        }
    }
    Ok(())
}

/// A join the documentation promises to compute: a domain of clear area, P4 clearly on the
/// other side of P1P2, ordinary magnitudes, r ≤ n.
fn valid_join(input: &Value) -> bool {
    let d = domain_of(&input["patch"]["domain"]);
    let p4 = pt(&input["opposite"]);
    let (o3, o4) = (cross(d[0], d[1], d[2]), cross(d[0], d[1], p4));
    all_moderate(input)
        && input["r"].as_u64() <= input["patch"]["degree"].as_u64()
        && o3.abs() >= 1e-3
        && o4.abs() >= 1e-3
        && o3.signum() != o4.signum()
}

/// The neighbour over (P1, P2, P4) is the patch's own polynomial extension (so C^r, indeed
/// C^n, across P1P2): equal to the patch evaluated at T2's points by [`triangle_at`]; its
/// rows k ≤ r are the determined ones and the others the (n−r)(n−r+1)/2 free ones; u0 is P4's
/// barycentric coordinates.
fn verify_join(input: &Value) -> Result<(), TestCaseError> {
    let out = match cli::join::run(&input.to_string(), None) {
        Ok(v) => v,
        Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
    };
    let patch = &input["patch"];
    let n = patch["degree"].as_u64().unwrap() as usize;
    let r = input["r"].as_u64().unwrap() as usize;
    let d = domain_of(&patch["domain"]);
    let p4 = pt(&input["opposite"]);
    let t2 = [d[0], d[1], p4];
    let res = &out["result"];
    prop_assert_eq!(domain_of(&res["domain"]), t2, "the neighbour's domain");
    let u0 = bary(d, p4);
    for (g, w) in out["u0"].as_array().unwrap().iter().zip(u0) {
        prop_assert!(
            (g.as_f64().unwrap() - w).abs() <= 1e-9 * (1.0 + w.abs()),
            "u0 {} vs {:?}",
            out["u0"],
            u0
        );
    }
    let want_det: Vec<bool> = (0..=n).flat_map(|k| vec![k <= r; n - k + 1]).collect();
    let det: Vec<bool> = serde_json::from_value(out["determined"].clone()).unwrap();
    prop_assert_eq!(det, want_det, "determined rows for n = {}, r = {}", n, r);
    prop_assert_eq!(
        out["free"].as_u64(),
        Some(((n - r) * (n - r + 1) / 2) as u64)
    );
    let (b, c) = (ordinates(&patch["points"]), ordinates(&res["points"]));
    let size = b.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
    let scale = size * (1.0 + u0.iter().map(|x| x.abs()).sum::<f64>()).powi(n as i32);
    for w in [
        [1.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.2, 0.3, 0.5],
        [1.0 / 3.0; 3],
        [0.0, 0.1, 0.9],
        [0.0, 0.0, 1.0],
    ] {
        let x = [
            w[0] * t2[0][0] + w[1] * t2[1][0] + w[2] * t2[2][0],
            w[0] * t2[0][1] + w[1] * t2[1][1] + w[2] * t2[2][1],
        ];
        let (q, p) = (triangle_at(n, &c, w), triangle_at(n, &b, bary(d, x)));
        for (q, p) in q.iter().zip(&p) {
            prop_assert!(
                (q - p).abs() <= 1e-9 * scale,
                "at {:?}: neighbour {} vs patch {} for {}",
                w,
                q,
                p,
                input
            );
        }
    }
    Ok(())
}

/// Joins of ordinary patches over non-degenerate domains (the unit triangle among them).
fn ordinary_join_case() -> impl Strategy<Value = Value> {
    (
        0usize..5,
        0usize..5,
        prop_oneof![
            Just([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            (0.2f64..2.0, -1.0f64..1.0, 0.3f64..2.0).prop_map(|(a, b, c)| [
                [0.0, 0.0],
                [a, 0.0],
                [b, c]
            ]),
        ],
        (-1.0f64..2.0, -2.0f64..-0.2),
    )
        .prop_flat_map(|(n, r, dom, p4)| {
            let count = (n + 1) * (n + 2) / 2;
            prop::collection::vec(-3.0f64..3.0, count).prop_map(move |pts| {
                json!({
                    "patch": {"type": "triangle", "degree": n, "domain": dom, "points": pts},
                    "opposite": [p4.0, p4.1], "r": r.min(n),
                })
            })
        })
}

/// Curves in ordinary triangles (the unit triangle among them), inner points around the
/// domain, cartesian.
fn ordinary_triangle_compose_case() -> impl Strategy<Value = Value> {
    (
        0usize..4,
        0usize..4,
        prop_oneof![
            Just([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            (0.2f64..2.0, -1.0f64..1.0, 0.3f64..2.0).prop_map(|(a, b, c)| [
                [0.0, 0.0],
                [a, 0.0],
                [b, c]
            ]),
        ],
    )
        .prop_flat_map(|(deg, n, dom)| {
            let count = (deg + 1) * (deg + 2) / 2;
            (
                prop::collection::vec(prop::collection::vec(-3.0f64..3.0, 3), count),
                prop::collection::vec(prop::collection::vec(-0.5f64..1.5, 2), n + 1),
            )
                .prop_map(move |(op, ip)| {
                    json!({
                        "outer": {"type": "triangle", "degree": deg, "domain": dom, "points": op},
                        "inner": {"type": "tensor", "degree": [n], "points": ip},
                    })
                })
        })
}

/// A cell: an interior vertex at the origin and k ≥ 3 neighbours on eight integer
/// directions 45° apart (no two consecutive ones more than 135° apart), at lengths 1 to 3;
/// with the triangles of the fan and e, the number of distinct lines through the origin
/// (directions d and d + 4 lie on one line).
fn cell_case() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<[usize; 3]>, usize)> {
    const DIRS: [[f64; 2]; 8] = [
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [-1.0, 1.0],
        [-1.0, 0.0],
        [-1.0, -1.0],
        [0.0, -1.0],
        [1.0, -1.0],
    ];
    (
        prop::collection::vec(any::<bool>(), 8),
        prop::collection::vec(1u8..4, 8),
    )
        .prop_filter_map(
            "a gap of more than 135° or fewer than 3 neighbours",
            |(take, len)| {
                let dirs: Vec<usize> = (0..8).filter(|&d| take[d]).collect();
                let gaps_ok = dirs.len() >= 3
                    && dirs.iter().enumerate().all(|(i, &d)| {
                        let next = dirs[(i + 1) % dirs.len()];
                        let gap = (next + 8 - d) % 8;
                        gap <= 3 && gap > 0
                    });
                if !gaps_ok {
                    return None;
                }
                let mut points = vec![[0.0, 0.0]];
                points.extend(dirs.iter().map(|&d| {
                    let l = len[d] as f64;
                    [DIRS[d][0] * l, DIRS[d][1] * l]
                }));
                let k = dirs.len();
                let triangles: Vec<[usize; 3]> =
                    (0..k).map(|i| [0, i + 1, (i + 1) % k + 1]).collect();
                let lines: BTreeSet<usize> = dirs.iter().map(|d| d % 4).collect();
                Some((points, triangles, lines.len()))
            },
        )
}

/// Distinct integer points, not all on one line, with ordinary values; queries at the points.
fn ordinary_ct_case() -> impl Strategy<Value = Value> {
    (
        prop::collection::btree_set((-3i32..4, -3i32..4), 4..9),
        any::<bool>(),
    )
        .prop_filter_map("collinear points", |(set, c2)| {
            let pts: Vec<[f64; 2]> = set.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
            let flat = pts.iter().all(|p| cross(pts[0], pts[1], *p) == 0.0);
            (!flat).then_some((pts, c2))
        })
        .prop_flat_map(|(pts, c2)| {
            let k = pts.len();
            prop::collection::vec(-2.0f64..3.0, k).prop_map(move |values| {
                json!({
                    "points": pts.clone(), "values": values, "query": pts.clone(),
                    "scheme": if c2 { "c2" } else { "c1" },
                })
            })
        })
}

/// Degrees at and just past the limit: the composed degree (l+m)·n = 1000 is accepted and
/// 1001... is refused with a message naming the limit (never a panic).
#[test]
fn compose_degrees_at_and_past_the_limit() {
    for (l, n, ok) in [
        (250usize, 4usize, true),
        (1000, 1, true),
        (251, 4, false),
        (1001, 1, false),
    ] {
        let outer: Vec<[f64; 1]> = (0..=l).map(|k| [k as f64 / l as f64]).collect();
        let inner: Vec<[f64; 2]> = (0..=n).map(|k| [k as f64 / n as f64, 0.0]).collect();
        let input = json!({
            "outer": {"type": "tensor", "degree": [l, 0], "points": outer},
            "inner": {"type": "tensor", "degree": [n], "points": inner},
        });
        let out = catch_unwind(|| cli::compose::run(&input.to_string(), None)).unwrap();
        match out {
            Ok(v) => {
                assert!(ok, "l={l} n={n} accepted");
                assert_eq!(v["degree"], json!([l * n]));
                assert!(!has_null(&v["result"]), "l={l} n={n}: non-finite output");
            }
            Err(e) => {
                assert!(!ok, "l={l} n={n} refused: {e}");
                assert!(e.to_string().contains("limit"), "{e}");
            }
        }
    }
}

/// Every numeric leaf of `v` with its path in the form the error messages use
/// (`outer.points[2][0]`).
fn numeric_leaves(v: &Value, path: String, out: &mut Vec<(String, Vec<PathStep>)>) {
    fn walk(
        v: &Value,
        path: &str,
        steps: &mut Vec<PathStep>,
        out: &mut Vec<(String, Vec<PathStep>)>,
    ) {
        match v {
            Value::Number(_) => out.push((path.to_string(), steps.clone())),
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    steps.push(PathStep::Index(i));
                    walk(x, &format!("{path}[{i}]"), steps, out);
                    steps.pop();
                }
            }
            Value::Object(o) => {
                for (k, x) in o {
                    steps.push(PathStep::Key(k.clone()));
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(x, &p, steps, out);
                    steps.pop();
                }
            }
            _ => {}
        }
    }
    walk(v, &path, &mut Vec::new(), out);
}

#[derive(Debug, Clone)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn leaf_mut<'a>(v: &'a mut Value, steps: &[PathStep]) -> &'a mut Value {
    steps.iter().fold(v, |v, s| match s {
        PathStep::Key(k) => &mut v[k.as_str()],
        PathStep::Index(i) => &mut v[*i],
    })
}

/// NaN and infinity in every numeric field of every README example and example scene, in
/// every spelling that gets past the JSON parser (`"NaN"`, `"-Infinity"`, `"1e400"`, which is
/// exact but not a finite f64, so even `dimension`'s exact input refuses it): each must be
/// refused with a one-line message that names the field (its path, or the list it sits in),
/// never accepted, never a panic.
#[test]
fn nan_and_infinity_in_every_numeric_field_are_refused_by_name() {
    type Run = Box<dyn Fn(&str) -> Result<(), String>>;
    let cli_run = |f: fn(&str, Option<u32>) -> Result<Value, cli::CliError>| -> Run {
        Box::new(move |t: &str| f(t, None).map(drop).map_err(|e| e.to_string()))
    };
    let doc_run: Run = Box::new(|t: &str| {
        blossom_app::document::Document::from_json(t)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let cases: Vec<(&str, Run)> = vec![
        ("cli/compose-example1.json", cli_run(cli::compose::run)),
        ("cli/compose-bspline.json", cli_run(cli::compose::run)),
        ("cli/join-example3.json", cli_run(cli::join::run)),
        ("cli/dimension-ct.json", cli_run(cli::dimension::run)),
        (
            "cli/clough-tocher-cubic.json",
            cli_run(cli::clough_tocher::run),
        ),
        ("default.json", doc_run),
    ];
    let mut failures = Vec::new();
    let mut checked = 0;
    for (file, run) in &cases {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let base: Value = serde_json::from_str(&text).unwrap();
        assert!(run(&text).is_ok(), "{file} itself must be valid");
        let mut leaves = Vec::new();
        numeric_leaves(&base, String::new(), &mut leaves);
        for (path, steps) in leaves {
            for bad in ["NaN", "-Infinity", "1e400"] {
                // `dimension` computes with exact rationals, but its output positions are f64:
                // 10⁴⁰⁰ is refused there too, by name.
                let mut v = base.clone();
                *leaf_mut(&mut v, &steps) = Value::String(bad.into());
                let t = v.to_string();
                checked += 1;
                let parent = path.rsplit_once('[').map_or(path.as_str(), |(p, _)| p);
                match catch_unwind(AssertUnwindSafe(|| run(&t))) {
                    Err(_) => failures.push(format!("{file}: {path} = {bad:?}: PANIC")),
                    Ok(Ok(())) => failures.push(format!("{file}: {path} = {bad:?}: accepted")),
                    Ok(Err(m)) if m.contains('\n') => {
                        failures.push(format!("{file}: {path} = {bad:?}: not one line: {m:?}"))
                    }
                    Ok(Err(m)) if !m.contains(&path) && !m.contains(parent) => {
                        failures.push(format!("{file}: {path} = {bad:?}: does not name it: {m}"))
                    }
                    Ok(Err(_)) => {}
                }
            }
        }
    }
    assert!(checked > 300, "only {checked} cases");
    assert!(
        failures.is_empty(),
        "{} of {checked}:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// De Casteljau on homogeneous points (w·p, w) of any dimension.
fn casteljau_h(pts: &[Vec<f64>], t: f64) -> Vec<f64> {
    let mut b: Vec<Vec<f64>> = pts.to_vec();
    for r in 1..b.len() {
        for i in 0..b.len() - r {
            b[i] = b[i]
                .iter()
                .zip(&b[i + 1])
                .map(|(x, y)| (1.0 - t) * x + t * y)
                .collect();
        }
    }
    b[0].clone()
}

fn homog(points: &[Vec<f64>], weights: Option<&[f64]>) -> Vec<Vec<f64>> {
    points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let w = weights.map_or(1.0, |w| w[k]);
            let mut h: Vec<f64> = p.iter().map(|x| w * x).collect();
            h.push(w);
            h
        })
        .collect()
}

fn euclid(h: &[f64]) -> Vec<f64> {
    let w = h[h.len() - 1];
    h[..h.len() - 1].iter().map(|x| x / w).collect()
}

fn floats(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// Ordinary nets (coordinates of size about 1, inner points inside the parameter square,
/// weights in [0.1, 10]) must compose — no error is acceptable there — and the composed curve
/// must equal F(K(t)) evaluated independently (homogeneous de Casteljau on the outer rows,
/// then along the column) at several t, by both methods.
fn ordinary_compose_case() -> impl Strategy<Value = Value> {
    (
        0usize..4,
        0usize..4,
        0usize..5,
        1usize..4,
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(l, m, n, dim, ow, iw, direct)| {
            let oc = (l + 1) * (m + 1);
            (
                prop::collection::vec(prop::collection::vec(-2.0f64..3.0, dim), oc),
                prop::collection::vec(prop::collection::vec(0.0f64..1.0, 2), n + 1),
                prop::collection::vec(0.1f64..10.0, oc),
                prop::collection::vec(0.1f64..10.0, n + 1),
            )
                .prop_map(move |(op, ip, owt, iwt)| {
                    let mut outer = json!({"type": "tensor", "degree": [l, m], "points": op});
                    if ow {
                        outer["weights"] = json!(owt);
                    }
                    let mut inner = json!({"type": "tensor", "degree": [n], "points": ip});
                    if iw {
                        inner["weights"] = json!(iwt);
                    }
                    let method = if direct { "direct" } else { "product" };
                    json!({"outer": outer, "inner": inner, "method": method})
                })
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn ordinary_nets_compose_to_f_of_k(input in ordinary_compose_case()) {
        let out = cli::compose::run(&input.to_string(), None);
        let out = match out {
            Ok(v) => v,
            Err(e) => return Err(TestCaseError::fail(format!("refused {input}: {e}"))),
        };
        let (outer, inner, res) = (&input["outer"], &input["inner"], &out["result"]);
        let m = outer["degree"][1].as_u64().unwrap() as usize;
        let ow: Option<Vec<f64>> = outer.get("weights").map(|w| serde_json::from_value(w.clone()).unwrap());
        let iw: Option<Vec<f64>> = inner.get("weights").map(|w| serde_json::from_value(w.clone()).unwrap());
        let rw: Option<Vec<f64>> = res.get("weights").map(|w| serde_json::from_value(w.clone()).unwrap());
        let oh = homog(&floats(&outer["points"]), ow.as_deref());
        let ih = homog(&floats(&inner["points"]), iw.as_deref());
        let rh = homog(&floats(&res["points"]), rw.as_deref());
        for t in [0.0, 0.21, 0.5, 0.83, 1.0] {
            let k = euclid(&casteljau_h(&ih, t));
            let rows: Vec<Vec<f64>> = oh.chunks(m + 1).map(|row| casteljau_h(row, k[1])).collect();
            let want = euclid(&casteljau_h(&rows, k[0]));
            let got = euclid(&casteljau_h(&rh, t));
            prop_assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-9 * (1.0 + w.abs()),
                    "t = {}: {:?} vs F(K(t)) = {:?} for {}", t, got, want, input);
            }
        }
    }
}
