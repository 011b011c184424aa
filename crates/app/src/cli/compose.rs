//! `blossom compose FILE` (docs/FORMATS.md §6.2):
//!
//! ```text
//! {"outer": <tensor|bspline|triangle>, "inner": <tensor|bspline>, "method": "product"|"direct"?}
//!   -> {"result": <tensor>, "degree": [...], "rational": bool, "method": "...", "timing"?}
//! ```
//!
//! The outer map is a K-parameter tensor net (its inner map then has K-dimensional points) or
//! a Bézier triangle (inner points with 2 cartesian coordinates in the triangle's domain —
//! the unit triangle (0,0), (1,0), (0,1) when none is given — or 3 barycentric ones). When
//! either side is a `bspline`, the whole input goes to [`super::compose_spline::run`]
//! (Lasser §V). Outer points may have 1 to 4 coordinates. A rational result lists Euclidean
//! points and weights. Errors are one line naming the field or the problem.

use super::{CliError, timed, with_timing};
use crate::document::objects;
use crate::format::{FormatError, Num, ObjectJson, from_value_at};
use blossom::Point;
use blossom::compose::{InnerMap, Method, compose_triangle, compose_with};
use blossom::glam::{DVec2, DVec3, DVec4};
use blossom::tensor::TensorMap;
use serde_json::{Value, json};

fn input_err(msg: impl Into<String>) -> CliError {
    CliError::Input(FormatError(msg.into()))
}

/// Runs the subcommand on the JSON input `text`.
pub fn run(text: &str, repeat: Option<u32>) -> Result<Value, CliError> {
    let value: Value = serde_json::from_str(text).map_err(FormatError::from)?;
    let obj = value
        .as_object()
        .ok_or_else(|| input_err("the input must be a JSON object with \"outer\" and \"inner\""))?;
    let outer_v = obj
        .get("outer")
        .ok_or_else(|| input_err("missing field \"outer\""))?;
    let inner_v = obj
        .get("inner")
        .ok_or_else(|| input_err("missing field \"inner\""))?;
    let is_bspline = |v: &Value| v.get("type").and_then(Value::as_str) == Some("bspline");
    if is_bspline(outer_v) || is_bspline(inner_v) {
        return super::compose_spline::run(&value, repeat);
    }
    let method = match obj.get("method") {
        None | Some(Value::Null) => Method::Product,
        Some(Value::String(s)) => s
            .parse::<Method>()
            .map_err(|e| input_err(format!("method: {e}")))?,
        Some(other) => {
            return Err(input_err(format!(
                "method must be \"product\" or \"direct\", got {other}"
            )));
        }
    };
    let outer: ObjectJson = from_value_at("outer", outer_v.clone())?;
    let inner: ObjectJson = from_value_at("inner", inner_v.clone())?;
    if let (ObjectJson::Triangle(_), ObjectJson::Tensor(t)) = (&outer, &inner) {
        check_exact_barycentric(&t.points)?;
    }
    let inner = match inner {
        ObjectJson::Tensor(t) => {
            point_dim("inner.points", t.points.iter().map(Vec::len))?;
            objects::inner_map("inner", &t)?
        }
        _ => {
            return Err(input_err(
                "inner: the inner map must be a \"tensor\" or \"bspline\" object",
            ));
        }
    };
    let dim = match &outer {
        ObjectJson::Tensor(t) => point_dim("outer.points", t.points.iter().map(Vec::len))?,
        ObjectJson::Triangle(t) => {
            point_dim("outer.points", t.points.iter().map(|o| o.coords().len()))?
        }
        ObjectJson::Bspline(_) => return Err(input_err("outer: unexpected bspline object")),
    };
    let out = match dim {
        1 => compose_dim::<f64>(&outer, &inner, method, repeat)?,
        2 => compose_dim::<DVec2>(&outer, &inner, method, repeat)?,
        3 => compose_dim::<DVec3>(&outer, &inner, method, repeat)?,
        4 => compose_dim::<DVec4>(&outer, &inner, method, repeat)?,
        d => {
            return Err(input_err(format!(
                "outer.points: points with {d} coordinates are not supported (1 to 4)"
            )));
        }
    };
    Ok(out)
}

/// Barycentric inner points (3 coordinates) given entirely as exact strings must sum to exactly
/// 1; the others are checked by [`compose_triangle`] within
/// [`blossom::compose::BARYCENTRIC_SUM_TOLERANCE`].
fn check_exact_barycentric(points: &[Vec<Num>]) -> Result<(), CliError> {
    use num_rational::BigRational;
    use num_traits::One;
    for (g, p) in points.iter().enumerate() {
        if p.len() != 3 || !p.iter().all(|x| matches!(x, Num::Exact(_))) {
            continue;
        }
        let sum = p
            .iter()
            .filter_map(Num::to_rational)
            .fold(BigRational::from_integer(0.into()), |a, b| a + b);
        if !sum.is_one() {
            return Err(input_err(format!(
                "inner.points[{g}]: barycentric coordinates given exactly sum to {sum}, not \
                 exactly 1"
            )));
        }
    }
    Ok(())
}

/// The common length of the coordinate lists (an error if they differ or there are none).
fn point_dim(what: &str, mut lens: impl Iterator<Item = usize>) -> Result<usize, CliError> {
    let first = lens
        .next()
        .ok_or_else(|| input_err(format!("{what} is empty")))?;
    for (i, l) in lens.enumerate() {
        if l != first {
            return Err(input_err(format!(
                "{what}[{}] has {l} coordinates, expected {first} like {what}[0]",
                i + 1
            )));
        }
    }
    if first == 0 {
        return Err(input_err(format!("{what}[0] has no coordinates")));
    }
    Ok(first)
}

fn compose_dim<P: Point>(
    outer: &ObjectJson,
    inner: &InnerMap,
    method: Method,
    repeat: Option<u32>,
) -> Result<Value, CliError> {
    let (result, timing) = match outer {
        ObjectJson::Tensor(t) => {
            let o = objects::tensor_map::<P>("outer", t)?;
            if inner.dim() != o.params() {
                return Err(input_err(format!(
                    "inner.points have {} coordinates but the outer tensor has {} parameters (degree has {} entries)",
                    inner.dim(),
                    o.params(),
                    o.params()
                )));
            }
            timed(repeat, || compose_with(&o, inner, method))?
        }
        ObjectJson::Triangle(t) => {
            let o = objects::triangle_map::<P>("outer", t)?;
            timed(repeat, || compose_triangle(&o, inner, method))?
        }
        ObjectJson::Bspline(_) => return Err(input_err("outer: unexpected bspline object")),
    };
    if let Some(w) = result.weights()
        && let Some(i) = w.iter().position(|x| *x == 0.0 || !x.is_finite())
    {
        return Err(CliError::Math(blossom::Error::Weight(format!(
            "composed weight {i} is {}: that control point lies at infinity (does the inner map leave the outer domain?)",
            w[i]
        ))));
    }
    // Huge (finite) input can overflow f64 in the products; refuse rather than print `null`.
    let bad_point = result
        .points()
        .iter()
        .position(|p| p.coords().iter().any(|x| !x.is_finite()));
    let bad_weight = result
        .weights()
        .and_then(|w| w.iter().position(|x| !x.is_finite()));
    if let Some(k) = bad_point.or(bad_weight) {
        return Err(input_err(format!(
            "the composed map overflows: result control point {k} is not finite \
             (scale the input's coordinates or weights down)"
        )));
    }
    let method_name = match method {
        Method::Product => "product",
        Method::Direct => "direct",
    };
    let out = json!({
        "result": tensor_json(&result),
        "degree": result.degree(),
        "rational": result.is_rational(),
        "method": method_name,
    });
    Ok(with_timing(out, timing))
}

/// The tensor object JSON of a map (docs/FORMATS.md §4).
pub fn tensor_json<P: Point>(m: &TensorMap<P>) -> Value {
    let points: Vec<Vec<f64>> = m.points().iter().map(|p| p.coords()).collect();
    let mut v = json!({"type": "tensor", "degree": m.degree(), "points": points});
    if let Some(w) = m.weights() {
        v["weights"] = json!(w);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use blossom::tensor::TensorNet;

    fn eval_result(out: &Value, t: &[f64]) -> Vec<f64> {
        let r = &out["result"];
        let degree: Vec<usize> = serde_json::from_value(r["degree"].clone()).unwrap();
        let pts: Vec<Vec<f64>> = serde_json::from_value(r["points"].clone()).unwrap();
        let w: Option<Vec<f64>> = serde_json::from_value(r["weights"].clone()).unwrap();
        let p: Vec<DVec3> = pts.iter().map(|c| DVec3::from_coords(c)).collect();
        let m = TensorMap::new(degree, p, w).unwrap();
        m.eval(t).unwrap().coords()
    }

    const SURFACE: &str = r#"{"type":"tensor","degree":[2,1],
        "points":[[0,0,0],[0,1,0.5],[0.5,0,1],[0.5,1,0],[1,0,0.2],[1,1,1]]}"#;

    fn surface() -> TensorNet<DVec3> {
        let v: Vec<[f64; 3]> = vec![
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.5],
            [0.5, 0.0, 1.0],
            [0.5, 1.0, 0.0],
            [1.0, 0.0, 0.2],
            [1.0, 1.0, 1.0],
        ];
        TensorNet::new(
            vec![2, 1],
            v.iter().map(|a| DVec3::from_array(*a)).collect(),
        )
        .unwrap()
    }

    #[test]
    fn curve_into_surface_both_methods_and_timing() {
        for method in ["product", "direct"] {
            let text = format!(
                r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[2],
                   "points":[[0.1,0.2],["1/2","0.9"],[0.8,0.3]]}},"method":"{method}"}}"#
            );
            let out = run(&text, Some(3)).unwrap();
            assert_eq!(out["degree"], json!([6]));
            assert_eq!(out["method"], json!(method));
            assert_eq!(out["rational"], json!(false));
            assert_eq!(out["result"]["type"], json!("tensor"));
            assert_eq!(out["timing"]["runs"], json!(3));
            let s = surface();
            for i in 0..=5 {
                let t = i as f64 / 5.0;
                // K(t) by hand: quadratic Bernstein.
                let (a, b, c) = ((1.0 - t) * (1.0 - t), 2.0 * t * (1.0 - t), t * t);
                let k = [0.1 * a + 0.5 * b + 0.8 * c, 0.2 * a + 0.9 * b + 0.3 * c];
                let want = s.eval(&k).unwrap();
                let got = eval_result(&out, &[t]);
                assert!((DVec3::from_coords(&got) - want).length() < 1e-13);
            }
        }
    }

    #[test]
    fn rational_and_triangle_outer() {
        let text = r#"{"outer":{"type":"tensor","degree":[1],"points":[[0,0],[2,2]],"weights":[1,3]},
                       "inner":{"type":"tensor","degree":[1],"points":[[0],[1]],"weights":[1,2]}}"#;
        let out = run(text, None).unwrap();
        assert_eq!(out["rational"], json!(true));
        assert_eq!(out["degree"], json!([1]));
        assert!(out["result"]["weights"].is_array());
        assert!(out.get("timing").is_none());
        // Degree-2 triangle over a domain, a line inside it: degree 2·1.
        let tri = r#"{"outer":{"type":"triangle","degree":2,"domain":[[0,0],[2,0],[0,2]],
                      "points":[1,2,3,4,5,6]},
                      "inner":{"type":"tensor","degree":[1],"points":[[0.2,0.2],[1.0,0.5]]}}"#;
        let out = run(tri, None).unwrap();
        assert_eq!(out["degree"], json!([2]));
        assert_eq!(out["result"]["points"].as_array().unwrap().len(), 3);
        // The first point is the patch value at (0.2, 0.2): barycentric (0.8, 0.1, 0.1).
        let (u, v, w) = (0.8, 0.1, 0.1);
        let want = u * u
            + 2.0 * 2.0 * u * v
            + 3.0 * v * v
            + 4.0 * 2.0 * u * w
            + 5.0 * 2.0 * v * w
            + 6.0 * w * w;
        let got = out["result"]["points"][0][0].as_f64().unwrap();
        assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    }

    #[test]
    fn bad_input_gives_one_line_errors() {
        let cases = [
            (r#"{"inner":{}}"#, "outer"),
            (r#"[1,2]"#, "object"),
            (
                &format!(
                    r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[1],"points":[[0,0,0],[1,1,1]]}}}}"#
                ),
                "parameters",
            ),
            (
                &format!(
                    r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[2],"points":[[0,0],[1,1]]}}}}"#
                ),
                "expected 3",
            ),
            (
                &format!(
                    r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[1],"points":[[0,0],[1,"x"]]}}}}"#
                ),
                "inner",
            ),
            (
                &format!(
                    r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[400],"points":{}}}}}"#,
                    serde_json::to_string(&vec![[0.5, 0.5]; 401]).unwrap()
                ),
                "exceeds the limit",
            ),
            (
                &format!(
                    r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[1],"points":[[0,0],[1,1]]}},"method":"fast"}}"#
                ),
                "method",
            ),
            (
                r#"{"outer":{"type":"tensor","degree":[1],"points":[[0],[1,2]]},"inner":{"type":"tensor","degree":[0],"points":[[0]]}}"#,
                "outer.points[1]",
            ),
            (
                r#"{"outer":{"type":"tensor","degree":[1],"points":[[0],[1]],"weights":[1,-1]},"inner":{"type":"tensor","degree":[0],"points":[[0]]}}"#,
                "weight",
            ),
            (
                r#"{"outer":{"type":"triangle","degree":1,"points":[1,2,3]},"inner":{"type":"triangle","degree":1,"points":[1,2,3]}}"#,
                "inner",
            ),
        ];
        for (text, needle) in cases {
            let e = run(text, None).unwrap_err().to_string();
            assert!(!e.contains('\n'), "{e}");
            assert!(e.contains(needle), "{text}: {e}");
        }
        // A rational outer map whose denominator vanishes on the inner map's image: with
        // weights (1, 3) it is (1 − u) + 3u = 0 at u = −1/2, where the constant inner map sits.
        let text = r#"{"outer":{"type":"tensor","degree":[1],"points":[[0],[1]],"weights":[1,3]},
                       "inner":{"type":"tensor","degree":[0],"points":[[-0.5]]}}"#;
        let e = run(text, None).unwrap_err().to_string();
        assert!(e.contains("infinity"), "{e}");
        // NaN cannot be written in JSON; a huge exact string overflows to infinity.
        let text = format!(
            r#"{{"outer":{SURFACE},"inner":{{"type":"tensor","degree":[1],"points":[[0,0],["1e400",1]]}}}}"#
        );
        assert!(run(&text, None).is_err());
    }

    #[test]
    fn barycentric_inner_points_must_sum_to_one() {
        // b_002 = 1: the patch is w² at barycentric (u, v, w).
        let case = |pts: &str, weights: &str| {
            format!(
                r#"{{"outer":{{"type":"triangle","degree":2,"points":[0,0,0,0,0,1]}},
                    "inner":{{"type":"tensor","degree":[1],"points":{pts}{weights}}}}}"#
            )
        };
        for weights in ["", r#","weights":[1,1]"#] {
            for (pts, needle) in [
                (
                    "[[0.5,0.5,0.5],[1,0,0]]",
                    "point 0 has barycentric coordinates summing to 1.5",
                ),
                (
                    "[[1,0,0],[0,0,2]]",
                    "point 1 has barycentric coordinates summing to 2",
                ),
                (
                    "[[1,0,0],[1,-1,0]]",
                    "point 1 has barycentric coordinates summing to 0",
                ),
                (
                    r#"[["1/3","1/3","1/2"],[1,0,0]]"#,
                    "inner.points[0]: barycentric coordinates given exactly sum to 7/6",
                ),
                (
                    r#"[[1,0,0],["1","1/1000000000000000000000000","0"]]"#,
                    "not exactly 1",
                ),
            ] {
                let e = run(&case(pts, weights), None).unwrap_err().to_string();
                assert!(e.contains(needle), "{pts} {weights}: {e}");
            }
            // Exact sums of 1 and float sums within the tolerance are accepted, with the same
            // value with and without unit weights: w² at (0.1, 0.2, 0.7) is 0.49.
            for pts in [
                r#"[["1/10","2/10","7/10"],[0,0,1]]"#,
                "[[0.1,0.2,0.7],[0,0,1]]",
            ] {
                let out = run(&case(pts, weights), None).unwrap();
                // At t = 0 the map is its first control point (Euclidean when rational).
                let got = out["result"]["points"][0][0].as_f64().unwrap();
                assert!((got - 0.49).abs() < 1e-15, "{pts} {weights}: {got}");
            }
        }
        crate::cli::corpus::check(
            &[
                "compose_triangle_bary_sum.json",
                "compose_triangle_bary_sum_zero_weighted.json",
                "compose_triangle_bary_exact_sum.json",
            ],
            |t| run(t, None),
        );
    }

    #[test]
    fn bspline_input_is_delegated() {
        let text = r#"{"outer":{"type":"bspline","degree":[1],"knots":[[0,0,1,1]],"points":[[0],[1]]},
                       "inner":{"type":"tensor","degree":[1],"points":[[0],[1]]}}"#;
        let direct = crate::cli::compose_spline::run(&serde_json::from_str(text).unwrap(), None);
        let via = run(text, None);
        assert_eq!(
            direct.map_err(|e| e.to_string()),
            via.map_err(|e| e.to_string())
        );
    }
}
