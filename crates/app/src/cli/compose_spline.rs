//! `blossom compose` with B-spline objects on either side (Lasser §V, Theorems 5–6).
//!
//! Input: `{"outer": <tensor|bspline>, "inner": <tensor|bspline>, "method"?: "product"|"direct",
//! "clip"?: bool, "tol"?: number}`. The inner object is a curve (one parameter) whose points
//! have as many coordinates as the outer object has parameters (at most 4); the outer points
//! may have 1 to 4 coordinates. Output:
//!
//! ```text
//! {"result": {"type":"bspline","degree":[D],"knots":[[...]],"points":[...],"weights"?:[...]},
//!  "breakpoints": [{"t":…, "continuity": e, "guaranteed": e0, "multiplicity": μ,
//!                   "inner_continuity": a | null,
//!                   "crossings": [{"direction": d, "knot": ξ, "root_multiplicity": k,
//!                                  "outer_continuity": b}, …],
//!                   "param": [u, v, …]}, …],
//!  "pieces": L, "parts"?: [{"result": …, "breakpoints": …}, …]}
//! ```
//!
//! An inner object with two or more parameters (a surface into a volume, …) gives instead
//! `{"result": <bspline with one degree and knot vector per inner direction>,
//! "knot_lines": [[{"t", "continuity", "guaranteed", "multiplicity"}, …] per direction],
//! "cells": [[outer cell indices] per inner cell]}`; every inner cell must lie in one outer
//! cell (see `blossom::spline::compose::compose_tensor_spline`).
//!
//! `"parts"` appears with `"clip": true` when the inner curve leaves and re-enters the domain
//! (then `"result"` is the first part). See `blossom::spline::compose` for the mathematics.

use super::{CliError, timed, with_timing};
use crate::document::objects;
use crate::format::{BsplineJson, FormatError, ObjectJson, TensorJson, from_value_at, rows_f64};
use blossom::glam::DVec4;
use blossom::spline::compose::{
    ComposedSpline, ComposedTensor, MaybeHom, SplineComposeOptions, bezier_as_bspline,
    compose_spline_curve, compose_tensor_spline,
};
use blossom::spline::{BSplineCurve, BSplineTensor, BezierSpline};
use blossom::tensor::TensorNet;
use blossom::{Hom, Point};
use serde_json::{Value, json};

fn err(msg: impl Into<String>) -> CliError {
    CliError::Input(FormatError(msg.into()))
}

/// An object of the input as degrees, optional knots, padded points, optional weights and the
/// number of point coordinates.
struct Parsed {
    degree: Vec<usize>,
    knots: Option<Vec<Vec<f64>>>,
    points: Vec<DVec4>,
    weights: Option<Vec<f64>>,
    dim: usize,
}

fn parse_object(what: &str, v: &Value) -> Result<Parsed, CliError> {
    let obj: ObjectJson = from_value_at(what, v.clone())?;
    let (degree, knots, points, weights) = match obj {
        ObjectJson::Tensor(TensorJson {
            degree,
            points,
            weights,
        }) => (degree, None, points, weights),
        ObjectJson::Bspline(BsplineJson {
            degree,
            knots,
            points,
            weights,
        }) => (degree, Some(objects::knots(what, &knots)?), points, weights),
        ObjectJson::Triangle(_) => {
            return Err(err(format!(
                "{what}: a triangle cannot be combined with a bspline object (only tensor and \
                 bspline objects are supported here)"
            )));
        }
    };
    let dim = points.first().map_or(0, Vec::len);
    if !(1..=4).contains(&dim) {
        return Err(err(format!(
            "{what}.points: points need 1 to 4 coordinates, got {dim}"
        )));
    }
    let rows = rows_f64(&format!("{what}.points"), &points, Some(dim))?;
    let points = rows.iter().map(|r| DVec4::from_coords(r)).collect();
    let weights = objects::weights(what, &weights)?;
    Ok(Parsed {
        degree,
        knots,
        points,
        weights,
        dim,
    })
}

fn outer_spline<T: Point>(p: &Parsed, pts: Vec<T>) -> Result<BSplineTensor<T>, CliError> {
    Ok(match &p.knots {
        Some(k) => BSplineTensor::new(p.degree.clone(), k.clone(), pts)?,
        None => bezier_as_bspline(&TensorNet::new(p.degree.clone(), pts)?)?,
    })
}

fn inner_spline<Q: Point>(p: &Parsed, pts: Vec<Q>) -> Result<BezierSpline<Q>, CliError> {
    if p.degree.len() != 1 {
        return Err(err(format!(
            "inner: only curves (one parameter) are composed with B-splines here; got {} \
             parameters",
            p.degree.len()
        )));
    }
    Ok(match &p.knots {
        Some(k) => {
            if k.len() != 1 {
                return Err(err(format!(
                    "inner.knots: expected 1 knot vector, got {}",
                    k.len()
                )));
            }
            BSplineCurve::new(p.degree[0], k[0].clone(), pts)?.to_bezier()
        }
        None => BezierSpline::new(p.degree[0], vec![0.0, 1.0], vec![pts], vec![])?,
    })
}

fn homogeneous(p: &Parsed, what: &str) -> Result<Vec<Hom<DVec4>>, CliError> {
    let w = p
        .weights
        .clone()
        .unwrap_or_else(|| vec![1.0; p.points.len()]);
    blossom::spline::bspline::to_homogeneous(&p.points, &w).map_err(|e| err(format!("{what}: {e}")))
}

fn part_json<T: MaybeHom>(c: &ComposedSpline<T>, dim: usize) -> Value {
    let s = &c.spline;
    let points: Vec<Vec<f64>> = s
        .points()
        .iter()
        .map(|p| (0..dim).map(|k| p.euclid_coord(k)).collect())
        .collect();
    let mut result = json!({
        "type": "bspline",
        "degree": [s.degree()],
        "knots": [s.knots()],
        "points": points,
    });
    if T::HOMOGENEOUS {
        let w: Vec<f64> = s.points().iter().map(|p| p.weight()).collect();
        result["weights"] = json!(w);
    }
    let bps: Vec<Value> = c
        .breakpoints
        .iter()
        .map(|b| {
            json!({
                "t": b.t,
                "continuity": b.continuity,
                "guaranteed": b.guaranteed,
                "multiplicity": b.multiplicity,
                "inner_continuity": b.inner_continuity,
                "crossings": b.crossings.iter().map(|x| json!({
                    "direction": x.direction,
                    "knot": x.knot,
                    "root_multiplicity": x.root_multiplicity,
                    "outer_continuity": x.outer_continuity,
                })).collect::<Vec<_>>(),
                "param": b.param,
            })
        })
        .collect();
    json!({"result": result, "breakpoints": bps, "pieces": c.pieces.pieces().len()})
}

fn tensor_json<T: MaybeHom>(c: &ComposedTensor<T>, dim: usize) -> Value {
    let s = &c.spline;
    let points: Vec<Vec<f64>> = s
        .points()
        .iter()
        .map(|p| (0..dim).map(|k| p.euclid_coord(k)).collect())
        .collect();
    let mut result = json!({
        "type": "bspline",
        "degree": s.degrees(),
        "knots": s.knots(),
        "points": points,
    });
    if T::HOMOGENEOUS {
        let w: Vec<f64> = s.points().iter().map(|p| p.weight()).collect();
        result["weights"] = json!(w);
    }
    let lines: Vec<Vec<Value>> = c
        .knot_lines
        .iter()
        .map(|dir| {
            dir.iter()
                .map(|l| {
                    json!({"t": l.t, "continuity": l.continuity, "guaranteed": l.guaranteed,
                           "multiplicity": l.multiplicity})
                })
                .collect()
        })
        .collect();
    json!({"result": result, "knot_lines": lines, "cells": c.cells})
}

fn output<T: MaybeHom>(parts: &[ComposedSpline<T>], dim: usize) -> Value {
    let mut out = part_json(&parts[0], dim);
    if parts.len() > 1 {
        out["parts"] = Value::Array(parts.iter().map(|p| part_json(p, dim)).collect());
    }
    out
}

/// Runs a composition where `outer` or `inner` (or both) is a `bspline` object; `input` is the
/// whole parsed input document of `blossom compose`.
pub fn run(input: &Value, repeat: Option<u32>) -> Result<Value, CliError> {
    let outer = parse_object(
        "outer",
        input
            .get("outer")
            .ok_or_else(|| err("missing field `outer`"))?,
    )?;
    let inner = parse_object(
        "inner",
        input
            .get("inner")
            .ok_or_else(|| err("missing field `inner`"))?,
    )?;
    let mut opts = SplineComposeOptions::default();
    if let Some(m) = input.get("method").and_then(Value::as_str) {
        opts.method = m.parse()?;
    }
    if let Some(c) = input.get("clip") {
        opts.clip = c
            .as_bool()
            .ok_or_else(|| err("clip: expected true or false"))?;
    }
    if let Some(t) = input.get("tol") {
        opts.tol = t
            .as_f64()
            .filter(|t| t.is_finite() && *t >= 0.0)
            .ok_or_else(|| err("tol: expected a non-negative number"))?;
    }
    let k = outer.degree.len();
    if inner.dim != k {
        return Err(err(format!(
            "inner.points have {} coordinates, but the outer map has {k} parameters",
            inner.dim
        )));
    }
    let rational = outer.weights.is_some() || inner.weights.is_some();
    let dim = outer.dim;
    if inner.degree.len() >= 2 {
        return run_tensor(&outer, &inner, &opts, rational, repeat);
    }
    let out = if !rational {
        let o = outer_spline(&outer, outer.points.clone())?;
        let i = inner_spline(&inner, inner.points.clone())?;
        let (parts, timing) = timed(repeat, || compose_spline_curve(&o, &i, &opts))?;
        with_timing(output(&parts, dim), timing)
    } else {
        let o = outer_spline(&outer, homogeneous(&outer, "outer")?)?;
        if inner.weights.is_some() {
            let i = inner_spline(&inner, homogeneous(&inner, "inner")?)?;
            let (parts, timing) = timed(repeat, || compose_spline_curve(&o, &i, &opts))?;
            with_timing(output(&parts, dim), timing)
        } else {
            let i = inner_spline(&inner, inner.points.clone())?;
            let (parts, timing) = timed(repeat, || compose_spline_curve(&o, &i, &opts))?;
            with_timing(output(&parts, dim), timing)
        }
    };
    Ok(out)
}

fn inner_tensor<Q: Point>(p: &Parsed, pts: Vec<Q>) -> Result<BSplineTensor<Q>, CliError> {
    outer_spline(p, pts)
}

/// Inner surfaces (and more parameters): `"result"` is the composed TP B-spline and
/// `"knot_lines"` lists, per inner direction, the knot lines with their continuity.
fn run_tensor(
    outer: &Parsed,
    inner: &Parsed,
    opts: &SplineComposeOptions,
    rational: bool,
    repeat: Option<u32>,
) -> Result<Value, CliError> {
    let dim = outer.dim;
    if !rational {
        let o = outer_spline(outer, outer.points.clone())?;
        let i = inner_tensor(inner, inner.points.clone())?;
        let (r, timing) = timed(repeat, || compose_tensor_spline(&o, &i, opts))?;
        return Ok(with_timing(tensor_json(&r, dim), timing));
    }
    let o = outer_spline(outer, homogeneous(outer, "outer")?)?;
    if inner.weights.is_some() {
        let i = inner_tensor(inner, homogeneous(inner, "inner")?)?;
        let (r, timing) = timed(repeat, || compose_tensor_spline(&o, &i, opts))?;
        Ok(with_timing(tensor_json(&r, dim), timing))
    } else {
        let i = inner_tensor(inner, inner.points.clone())?;
        let (r, timing) = timed(repeat, || compose_tensor_spline(&o, &i, opts))?;
        Ok(with_timing(tensor_json(&r, dim), timing))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_ratio_crossing_on_the_command_line() {
        let input = json!({
            "outer": {"type": "bspline", "degree": [2, 1],
                      "knots": [[0, 0, 0, 0.5, 1, 1, 1], [0, 0, 1, 1]],
                      "points": [[0,0,0],[0,1,1],[1,0,0],[1,1,2],[2,0,1],[2,1,0],[3,0,1],[3,1,1]]},
            "inner": {"type": "tensor", "degree": [2], "points": [[1, 0], ["1/4", 0.5], [0, 1]]}
        });
        let out = run(&input, None).unwrap();
        assert_eq!(out["result"]["type"], "bspline");
        assert_eq!(out["result"]["degree"][0], 6);
        let bps = out["breakpoints"].as_array().unwrap();
        assert_eq!(bps.len(), 1);
        let t = bps[0]["t"].as_f64().unwrap();
        assert!((t - (3.0 - 5f64.sqrt()) / 2.0).abs() < 1e-14);
        assert_eq!(bps[0]["continuity"], 1);
        let knots = out["result"]["knots"][0].as_array().unwrap();
        assert_eq!(knots.iter().filter(|k| k.as_f64() == Some(t)).count(), 5);
        assert_eq!(out["result"]["points"][0].as_array().unwrap().len(), 3);
    }

    #[test]
    fn bspline_inner_rational_outer_clip_and_errors() {
        let outer = json!({"type": "tensor", "degree": [1, 1],
                           "points": [[0,0],[0,1],[1,0],[1,1]], "weights": [1, 2, 1, 1]});
        let inner = json!({"type": "bspline", "degree": [2], "knots": [[0,0,0,0.5,1,1,1]],
                           "points": [[0.1,0.1],[0.5,0.9],[0.9,0.5],[0.2,0.2]]});
        let out = run(&json!({"outer": outer, "inner": inner}), Some(2)).unwrap();
        assert!(out["result"]["weights"].is_array());
        assert_eq!(out["breakpoints"][0]["t"], 0.5);
        assert_eq!(out["breakpoints"][0]["continuity"], 1);
        assert_eq!(out["timing"]["runs"], 2);
        let leaving = json!({"type": "tensor", "degree": [1], "points": [[0.5, 0.5], [1.5, 0.5]]});
        let outer_bs = json!({"type": "bspline", "degree": [1, 1],
                              "knots": [[0, 0, 0.5, 1, 1], [0, 0, 1, 1]],
                              "points": [[0,0],[0,1],[1,0],[1,1],[2,0],[2,1]]});
        let e = run(&json!({"outer": outer_bs, "inner": leaving}), None).unwrap_err();
        assert!(e.to_string().contains("leaves the outer domain"), "{e}");
        let out = run(
            &json!({"outer": outer_bs, "inner": leaving, "clip": true}),
            None,
        )
        .unwrap();
        let kn = out["result"]["knots"][0].as_array().unwrap();
        assert!((kn.last().unwrap().as_f64().unwrap() - 0.5).abs() < 1e-14);
        // A surface into a surface: the bilinear inner surface with its knot on u = 0.5 fits
        // the outer cells.
        let surf = json!({"type": "bspline", "degree": [1, 1], "knots": [[0, 0, 0.5, 1, 1], [0, 0, 1, 1]],
                          "points": [[0,0.1],[0,0.9],[0.5,0.2],[0.5,0.8],[1,0],[1,1]]});
        let out = run(&json!({"outer": outer_bs, "inner": surf}), None).unwrap();
        assert_eq!(out["result"]["degree"], json!([2, 2]));
        assert_eq!(out["knot_lines"][0][0]["continuity"], 0);
        assert!(run(&json!({"outer": outer_bs, "inner": outer_bs}), None).is_err());
        assert!(run(&json!({"outer": outer_bs}), None).is_err());
        let bad = json!({"type": "bspline", "degree": [1], "knots": [[0, 1, 1]],
                         "points": [[0.5, 0.5], [0.6, 0.6]]});
        assert!(run(&json!({"outer": outer_bs, "inner": bad}), None).is_err());
    }
}
