//! Property tests for degenerate geometry through the public subcommand APIs:
//! coincident control points, zero-area and sliver triangles, P4 on or near the shared edge's
//! line, weights near zero, inner curves leaving the domain, degrees at and past the limits,
//! huge magnitudes. Every input must give, without a panic, either a typed error with a
//! one-line message or a result whose numbers are all finite (serde_json writes a non-finite
//! f64 as `null`, so "finite" means: no `null` where a number belongs).

use blossom_app::cli;
use proptest::prelude::*;
use serde_json::{Value, json};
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
    }

    #[test]
    fn compose_into_degenerate_bsplines(input in bspline_compose_case()) {
        check("compose", &input, &["result"], cli::compose::run)?;
    }

    #[test]
    fn join_degenerate_configurations(input in join_case()) {
        check("join", &input, &["result"], cli::join::run)?;
    }

    #[test]
    fn dimension_degenerate_meshes(input in dimension_case()) {
        check("dimension", &input, &["dimension"], cli::dimension::run)?;
    }

    #[test]
    fn clough_tocher_degenerate_data(input in ct_case()) {
        check("clough-tocher", &input, &["vertex_gradients"], cli::clough_tocher::run)?;
    }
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
