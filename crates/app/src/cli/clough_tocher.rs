//! `blossom clough-tocher FILE` (docs/FORMATS.md §6.5): Clough–Tocher interpolation over a
//! triangulation (Farin 1980 §IV).
//!
//! ```text
//! {"points": [[x,y],...], "values": [...]?, "gradients": [[gx,gy],...]?,
//!  "triangles": [[a,b,c],...]?, "scheme": "c1"|"c2",
//!  "edge": "data"|"normal-linear"|"centroid-linear"?, "edge_gradients": {"a-b": [gx,gy], ...}?,
//!  "source": {"terms": [[c,i,j],...]} | "franke"?, "query": [[x,y],...],
//!  "gradient_method": "global"|"local"?, "patches": bool?,
//!  "jets": [[f, fx, fy, fxx, fxy, fyy, fxxx, fxxy, fxyy, fyyy], ...]?,
//!  "edge_second": {"a-b": d, ...}?, "c2_joins": "guarded"|"strict"?}
//!   -> {"values": [v|null,...], "gradients": [[gx,gy]|null,...], "scheme", "edge"?,
//!       "c2_joins"?, "c1_edges"?, "c2_safeguard"?, "notes"?, "triangles": [[a,b,c],...],
//!       "vertex_gradients": [[gx,gy],...], "gradient_estimate"?, "patches"?, "timing"?}
//! ```
//!
//! Without `"triangles"` the points are Delaunay-triangulated
//! ([`blossom::triangle::mesh::delaunay_triangles`]: hull slivers of points collinear up to
//! rounding are removed, every point stays a vertex). With `"source"` every datum
//! (values, vertex derivatives, edge data) is taken exactly from Σ c·xⁱyʲ or Franke's
//! function. Otherwise `"values"` are required; C¹ vertex gradients are `"gradients"` or, when
//! absent, estimated by the global minimum-energy method (`"gradient_method": "local"`: the
//! local least-squares plane); C² vertex 3-jets are estimated jointly, by local cubic fits
//! coupled along the edges ([`blossom::triangle::scattered::joint_cubic_jets`];
//! `"gradient_method": "local"`, or a point set too small for it: local cubic least-squares
//! fits, quadratic or linear at points whose neighbours do not determine a cubic, listed in
//! `"jet_estimate": {"lower_degree_points": [...]}`; given gradients replace the fitted ones)
//! and the edge data from them, unless given:
//! `"jets"` (C² vertex data up to third order, one row of 10 partials per point; the values
//! are then optional) and `"edge_second"` (per edge "a-b", the second derivative across the
//! edge at its midpoint along the unit normal, the C² edge datum (E2)). `"edge"`
//! defaults to `"data"` when edge data are available (`"edge_gradients"` or `"source"`), else
//! to `"centroid-linear"`. The C² scheme joins neighbours C² except where that would amplify
//! the two ends' disagreement far more than a C¹ join (`"c2_joins": "guarded"`, the default;
//! docs/MATH.md §6.3); `"c1_edges"` lists those edges as [a, b] pairs, and
//! `"c2_joins": "strict"` keeps C² across every edge. From values alone the C² jets are kept
//! near the C¹ interpolant by the safeguard of `CloughTocher::c2_safeguarded`
//! (docs/MATH.md §6.3); `"c2_safeguard"` says what it did (`straying_triangles`,
//! `guided_vertices`, `still_straying`, `passes`), and `"notes"` says in words how many edges
//! are joined C¹ and why, and what the safeguard changed. With estimated gradients,
//! `"leave_one_out"` gives both schemes' RMS errors in predicting 32 interior points from
//! their neighbours ([`CloughTocher::leave_one_out`]), and a note warns when C²'s is larger.
//! `"patches": true` adds, per triangle,
//! its three subtriangle patches as triangle objects with domains. Query points outside the
//! triangulation give `null`.

use super::{CliError, timed, with_timing};
use crate::document::objects::points2;
use crate::format::{FormatError, Num, TriangleIndices, nums_f64, parse_source, rows_f64};
use blossom::glam::DVec2;
use blossom::triangle::clough_tocher::c1::EdgeRule;
use blossom::triangle::clough_tocher::{
    C2Joins, CloughTocher, GradientMethod, Scheme, VertexEstimate,
};
use blossom::triangle::mesh::Triangulation;
use blossom::triangle::scattered::Jet;
use serde::Deserialize;
use serde_json::{Map, Value, json};
use std::collections::HashMap;

fn input_err(msg: impl Into<String>) -> CliError {
    CliError::Input(FormatError(msg.into()))
}

#[derive(Debug, Deserialize)]
struct Input {
    points: Vec<Vec<Num>>,
    #[serde(default)]
    values: Option<Vec<Num>>,
    #[serde(default)]
    gradients: Option<Vec<Vec<Num>>>,
    #[serde(default)]
    triangles: Option<Vec<TriangleIndices>>,
    scheme: String,
    #[serde(default)]
    edge: Option<String>,
    #[serde(default)]
    edge_gradients: Option<HashMap<String, Vec<Num>>>,
    #[serde(default)]
    source: Option<Value>,
    query: Vec<Vec<Num>>,
    #[serde(default)]
    gradient_method: Option<String>,
    #[serde(default)]
    patches: Option<bool>,
    #[serde(default)]
    jets: Option<Vec<Vec<Num>>>,
    #[serde(default)]
    edge_second: Option<HashMap<String, Num>>,
    #[serde(default)]
    c2_joins: Option<String>,
}

/// Parses an edge key "a-b" into (min, max).
fn edge_key(k: &str) -> Result<(usize, usize), CliError> {
    let bad = || input_err(format!("edge_gradients: key \"{k}\" is not \"a-b\""));
    let (a, b) = k.split_once('-').ok_or_else(bad)?;
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = b.trim().parse().map_err(|_| bad())?;
    Ok((a.min(b), a.max(b)))
}

/// The checked input: every field parsed, sized and cross-checked before any work.
struct Request {
    input: Input,
    points: Vec<DVec2>,
    query: Vec<DVec2>,
    scheme_c2: bool,
    joins: C2Joins,
    source: Option<blossom::triangle::scattered::Source>,
    given_jets: Option<Vec<Jet>>,
    values: Option<Vec<f64>>,
    gradients: Option<Vec<DVec2>>,
    edge_grads: Option<HashMap<(usize, usize), DVec2>>,
    rule: EdgeRule,
    local: bool,
    triangles: Option<Vec<[usize; 3]>>,
}

/// Runs the subcommand on the JSON input `text`.
pub fn run(text: &str, repeat: Option<u32>) -> Result<Value, CliError> {
    let req = parse_request(text)?;
    let (out, timing) = timed(repeat, || {
        let tri = match &req.triangles {
            Some(t) => Triangulation::new(req.points.clone(), t.clone())?,
            None => Triangulation::delaunay(req.points.clone())?,
        };
        let (ct, extra) = interpolant(&req, &tri)?;
        output(&req, &ct, extra)
    })?;
    Ok(with_timing(out, timing))
}

/// One entry per point, or an error naming the field and both counts.
fn check_count(what: &str, got: usize, points: usize) -> Result<(), CliError> {
    if got != points {
        return Err(input_err(format!(
            "{what}: expected {points} entries (one per point), got {got}"
        )));
    }
    Ok(())
}

/// Parses and checks the input (docs/FORMATS.md §6.5).
fn parse_request(text: &str) -> Result<Request, CliError> {
    let input: Input = crate::format::parse(text)?;
    let points = points2("points", &input.points)?;
    let query = points2("query", &input.query)?;
    let scheme_c2 = match input.scheme.as_str() {
        "c1" => false,
        "c2" => true,
        s => {
            return Err(input_err(format!("scheme \"{s}\" (use \"c1\" or \"c2\")")));
        }
    };
    let joins = match input.c2_joins.as_deref() {
        None | Some("guarded") => C2Joins::Guarded,
        Some("strict") => C2Joins::Strict,
        Some(s) => {
            return Err(input_err(format!(
                "c2_joins \"{s}\" (use \"guarded\" or \"strict\")"
            )));
        }
    };
    if input.c2_joins.is_some() && !scheme_c2 {
        return Err(input_err("c2_joins: used by scheme \"c2\" only"));
    }
    let source = input.source.as_ref().map(parse_source).transpose()?;
    let given_jets = match &input.jets {
        None => None,
        Some(rows) => {
            if !scheme_c2 {
                return Err(input_err(
                    "jets: vertex 3-jets are used by scheme \"c2\" only",
                ));
            }
            let rows = rows_f64("jets", rows, Some(10))?;
            if rows.len() != points.len() {
                return Err(input_err(format!(
                    "jets: expected {} rows (one per point), got {}",
                    points.len(),
                    rows.len()
                )));
            }
            Some(
                rows.into_iter()
                    .map(|r| Jet::new(3, r))
                    .collect::<Result<Vec<_>, _>>()?,
            )
        }
    };
    let values = match (&input.values, &source) {
        (Some(v), _) => {
            let v = nums_f64("values", v)?;
            check_count("values", v.len(), points.len())?;
            Some(v)
        }
        (None, Some(_)) => None,
        (None, None) if given_jets.is_some() => None,
        (None, None) => {
            return Err(input_err(
                "missing field \"values\" (or give a \"source\" to interpolate)",
            ));
        }
    };
    let gradients = input
        .gradients
        .as_ref()
        .map(|g| points2("gradients", g))
        .transpose()?;
    if let Some(g) = &gradients {
        check_count("gradients", g.len(), points.len())?;
    }
    let edge_grads = match &input.edge_gradients {
        None => None,
        Some(m) => {
            let mut out = HashMap::new();
            for (k, v) in m {
                let key = edge_key(k)?;
                let g = rows_f64(
                    &format!("edge_gradients[\"{k}\"]"),
                    std::slice::from_ref(v),
                    Some(2),
                )?;
                out.insert(key, DVec2::new(g[0][0], g[0][1]));
            }
            Some(out)
        }
    };
    let rule = match input.edge.as_deref() {
        Some(s) => EdgeRule::parse(s).map_err(|e| input_err(format!("edge: {e}")))?,
        None if edge_grads.is_some() || source.is_some() => EdgeRule::Data,
        None => EdgeRule::CentroidLinear,
    };
    let local = match input.gradient_method.as_deref() {
        None | Some("global") => false,
        Some("local") => true,
        Some(s) => {
            return Err(input_err(format!(
                "gradient_method \"{s}\" (use \"global\" or \"local\")"
            )));
        }
    };
    let triangles: Option<Vec<[usize; 3]>> = input
        .triangles
        .as_ref()
        .map(|t| t.iter().map(|x| x.0).collect());
    for (t, tr) in triangles.iter().flatten().enumerate() {
        if let Some(&v) = tr.iter().find(|&&v| v >= points.len()) {
            return Err(input_err(format!(
                "triangles[{t}] names point {v}, but there are {} points",
                points.len()
            )));
        }
    }
    Ok(Request {
        input,
        points,
        query,
        scheme_c2,
        joins,
        source,
        given_jets,
        values,
        gradients,
        edge_grads,
        rule,
        local,
        triangles,
    })
}

/// The interpolant over `tri`, with what was estimated on the way (`jet_estimate`,
/// `gradient_estimate`) for the output.
fn interpolant(
    req: &Request,
    tri: &Triangulation,
) -> Result<(CloughTocher, Map<String, Value>), CliError> {
    let mut extra = Map::new();
    let ct = match (&req.source, req.scheme_c2) {
        (Some(src), false) => CloughTocher::from_source(tri, src, Scheme::C1(req.rule))?,
        (Some(src), true) => {
            let ct = CloughTocher::from_source(tri, src, Scheme::C2)?;
            match req.joins {
                C2Joins::Guarded => ct,
                joins => ct.with_c2_joins(joins)?,
            }
        }
        (None, true) => c2_from_data(req, tri, &mut extra)?,
        (None, false) => c1_from_data(req, tri, &mut extra)?,
    };
    Ok((ct, extra))
}

/// The C² scheme from given or estimated vertex 3-jets and given or derived edge data.
fn c2_from_data(
    req: &Request,
    tri: &Triangulation,
    extra: &mut Map<String, Value>,
) -> Result<CloughTocher, CliError> {
    let method = if req.local {
        GradientMethod::Local
    } else {
        GradientMethod::Global
    };
    // From values alone, with the edge data derived: the editor's path, with the safeguard
    // of the joint estimate (`CloughTocher::from_values`).
    if let (None, Some(vals), None) = (&req.given_jets, &req.values, &req.input.edge_second) {
        let (ct, how) =
            CloughTocher::from_values(tri, vals, req.gradients.as_deref(), Scheme::C2, method)?;
        extra.insert("jet_estimate".into(), jet_estimate(how));
        if req.gradients.is_none() && method == GradientMethod::Global {
            let loo = CloughTocher::leave_one_out(tri, vals, LEAVE_ONE_OUT_POINTS)?;
            if loo.points > 0 {
                extra.insert(
                    "leave_one_out".into(),
                    json!({"points": loo.points, "c1_rms": loo.c1, "c2_rms": loo.c2}),
                );
            }
        }
        return Ok(match req.joins {
            C2Joins::Guarded => ct,
            joins => ct.with_c2_joins(joins)?,
        });
    }
    let jets = match (&req.given_jets, &req.values) {
        (Some(j), _) => j.clone(),
        (None, Some(vals)) => {
            let (jets, how) =
                CloughTocher::vertex_jets(tri, vals, req.gradients.as_deref(), Scheme::C2, method)?;
            extra.insert("jet_estimate".into(), jet_estimate(how));
            jets
        }
        (None, None) => unreachable!("values or jets checked when parsing"),
    };
    let second = match &req.input.edge_second {
        None => CloughTocher::edge_second_from_jets(tri, &jets)?,
        Some(m) => {
            let mut by_edge = HashMap::new();
            for (k, v) in m {
                let x = v.to_f64();
                if !x.is_finite() {
                    return Err(input_err(format!(
                        "edge_second[\"{k}\"] is not a finite number"
                    )));
                }
                by_edge.insert(edge_key(k)?, x);
            }
            per_edge(tri, &by_edge, "edge_second")?
        }
    };
    Ok(CloughTocher::c2_joined(tri, &jets, &second, req.joins)?)
}

/// How many points the leave-one-out check of C² from values predicts.
const LEAVE_ONE_OUT_POINTS: usize = 32;

/// The `"jet_estimate"` output field: how the C² vertex jets were estimated.
fn jet_estimate(how: VertexEstimate) -> Value {
    let mut est = match how {
        VertexEstimate::JointCubic => json!({"method": "joint cubic least squares"}),
        _ => json!({"method": "local cubic least squares"}),
    };
    if let VertexEstimate::LocalCubic { reduced } = how
        && !reduced.is_empty()
    {
        est["lower_degree_points"] = json!(reduced);
    }
    est
}

/// The C¹ scheme from the values with given or estimated gradients and the edge rule.
fn c1_from_data(
    req: &Request,
    tri: &Triangulation,
    extra: &mut Map<String, Value>,
) -> Result<CloughTocher, CliError> {
    let vals = req.values.as_ref().expect("checked when parsing");
    let method = if req.local {
        GradientMethod::Local
    } else {
        GradientMethod::Global
    };
    let (jets, how) = CloughTocher::vertex_jets(
        tri,
        vals,
        req.gradients.as_deref(),
        Scheme::C1(req.rule),
        method,
    )?;
    match how {
        VertexEstimate::Local => {
            extra.insert("gradient_estimate".into(), json!({"method": "local"}));
        }
        VertexEstimate::Global {
            iterations,
            residual,
        } => {
            extra.insert(
                "gradient_estimate".into(),
                json!({"method": "global", "iterations": iterations,
                       "relative_residual": residual}),
            );
        }
        VertexEstimate::Given | VertexEstimate::JointCubic | VertexEstimate::LocalCubic { .. } => {}
    }
    let eg = match (&req.edge_grads, req.rule) {
        (Some(m), EdgeRule::Data) => {
            let out = per_edge(tri, m, "edge_gradients")?;
            for k in m.keys() {
                if !tri.edges().iter().any(|e| (e.a, e.b) == *k) {
                    return Err(input_err(format!(
                        "edge_gradients: \"{}-{}\" is not an edge of the triangulation",
                        k.0, k.1
                    )));
                }
            }
            Some(out)
        }
        (None, EdgeRule::Data) => {
            return Err(input_err(
                "edge \"data\" needs \"edge_gradients\" (or a \"source\")",
            ));
        }
        _ => None,
    };
    Ok(CloughTocher::c1(tri, &jets, req.rule, eg.as_deref())?)
}

/// The datum of every edge of `tri`, in its edge order, from data keyed by "a-b" (a < b),
/// or an error naming the first edge without one.
fn per_edge<V: Copy>(
    tri: &Triangulation,
    by_edge: &HashMap<(usize, usize), V>,
    what: &str,
) -> Result<Vec<V>, CliError> {
    tri.edges()
        .iter()
        .map(|e| {
            by_edge.get(&(e.a, e.b)).copied().ok_or_else(|| {
                input_err(format!(
                    "{what} lacks the edge \"{}-{}\" of the triangulation",
                    e.a, e.b
                ))
            })
        })
        .collect()
}

/// The number of interior edges (shared by two triangles) of the interpolant's triangulation.
fn interior_edges(ct: &CloughTocher) -> usize {
    let mut count: HashMap<(usize, usize), u8> = HashMap::new();
    for t in ct.triangles() {
        for s in 0..3 {
            let (a, b) = (t[s], t[(s + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    count.values().filter(|&&c| c == 2).count()
}

/// The output object: the values and gradients at the query points (`null` outside), the
/// triangulation, the vertex gradients, the patches when asked for, and `extra`.
fn output(req: &Request, ct: &CloughTocher, extra: Map<String, Value>) -> Result<Value, CliError> {
    let mut vals_out = Vec::with_capacity(req.query.len());
    let mut grads_out = Vec::with_capacity(req.query.len());
    for q in &req.query {
        match ct.eval(*q) {
            Some((v, g)) => {
                vals_out.push(json!(v));
                grads_out.push(json!([g.x, g.y]));
            }
            None => {
                vals_out.push(Value::Null);
                grads_out.push(Value::Null);
            }
        }
    }
    let mut out = Map::new();
    out.insert("values".into(), Value::Array(vals_out));
    out.insert("gradients".into(), Value::Array(grads_out));
    out.insert(
        "scheme".into(),
        json!(if req.scheme_c2 { "c2" } else { "c1" }),
    );
    if req.scheme_c2 {
        let joins = match req.joins {
            C2Joins::Guarded => "guarded",
            C2Joins::Strict => "strict",
        };
        out.insert("c2_joins".into(), json!(joins));
        out.insert("c1_edges".into(), json!(ct.c1_edges()));
        let mut notes = Vec::new();
        if !ct.c1_edges().is_empty() {
            notes.push(format!(
                "{} of {} edges are joined C¹ only: there a C² join would amplify the two \
                 vertices' disagreement more than {} times as much as a C¹ join (stars of \
                 nearly collinear lines, slivers at the hull)",
                ct.c1_edges().len(),
                interior_edges(ct),
                blossom::triangle::clough_tocher::c2::GUARD_FACTOR
            ));
        }
        if let Some(f) = ct.c2_fallback() {
            out.insert(
                "c2_safeguard".into(),
                json!({"straying_triangles": f.triangles.len(),
                       "guided_vertices": f.guided,
                       "still_straying": f.remaining,
                       "passes": f.passes}),
            );
            if !f.triangles.is_empty() {
                notes.push(format!(
                    "{} triangles strayed from the C¹ interpolant by more than {} times as \
                     far as their vertices' Taylor cubics; the jets of {} vertices were \
                     estimated again, guided by the C¹ interpolant ({} rebuilds, {} still \
                     straying)",
                    f.triangles.len(),
                    blossom::triangle::clough_tocher::SAFEGUARD_FACTOR,
                    f.guided.len(),
                    f.passes,
                    f.remaining.len()
                ));
            }
        }
        if let Some(loo) = extra.get("leave_one_out") {
            let (c1, c2) = (loo["c1_rms"].as_f64(), loo["c2_rms"].as_f64());
            if let (Some(c1), Some(c2)) = (c1, c2)
                && c2 > c1
            {
                notes.push(format!(
                    "warning: on the leave-one-out check ({} points, each predicted from its \
                     neighbours without it) C² errs more than C¹: RMS {c2:.3e} against \
                     {c1:.3e}; these data may favour the C¹ scheme",
                    loo["points"]
                ));
            }
        }
        if !notes.is_empty() {
            out.insert("notes".into(), json!(notes));
        }
    } else {
        out.insert("edge".into(), json!(req.rule.name()));
    }
    out.insert("triangles".into(), json!(ct.triangles()));
    out.insert(
        "vertex_gradients".into(),
        json!(
            ct.jets()
                .iter()
                .map(|j| [j.gradient().x, j.gradient().y])
                .collect::<Vec<_>>()
        ),
    );
    if req.input.patches == Some(true) {
        let mut all = Vec::with_capacity(ct.triangles().len());
        for t in 0..ct.triangles().len() {
            let ps = ct.patches(t)?;
            all.push(Value::Array(
                ps.iter()
                    .map(|p| {
                        let d = p.domain().expect("patches have domains").vertices();
                        json!({"type": "triangle", "degree": p.degree(),
                               "domain": d.map(|v| [v.x, v.y]),
                               "points": p.points()})
                    })
                    .collect(),
            ));
        }
        out.insert("patches".into(), Value::Array(all));
    }
    out.extend(extra);
    Ok(Value::Object(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_json(v: Value) -> Result<Value, CliError> {
        run(&v.to_string(), None)
    }

    fn square_points() -> Vec<[f64; 2]> {
        vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.4, 0.55],
            [0.7, 0.3],
            [0.25, 0.2],
        ]
    }

    #[test]
    fn edge_data_missing_an_edge_is_named() {
        let tri = json!([[0, 1, 2]]);
        let e = run_json(json!({
            "points": [[0, 0], [1, 0], [0, 1]], "values": [1, 2, 3], "triangles": tri,
            "scheme": "c1", "edge": "data", "edge_gradients": {"0-1": [0, 1], "2-0": [1, 0]},
            "query": [[0.2, 0.2]]
        }))
        .unwrap_err()
        .to_string();
        assert!(e.contains("edge_gradients lacks the edge \"1-2\""), "{e}");
        let jets: Vec<Vec<f64>> = (0..3).map(|i| vec![i as f64; 10]).collect();
        let e = run_json(json!({
            "points": [[0, 0], [1, 0], [0, 1]], "jets": jets, "triangles": tri,
            "scheme": "c2", "edge_second": {"0-1": 0.5, "1-2": 0.25},
            "query": [[0.2, 0.2]]
        }))
        .unwrap_err()
        .to_string();
        assert!(e.contains("edge_second lacks the edge \"0-2\""), "{e}");
    }

    #[test]
    fn cubic_source_is_reproduced_and_outside_is_null() {
        // f = x³ − 2xy² + y
        let out = run_json(json!({
            "points": square_points(), "scheme": "c1",
            "source": {"terms": [[1, 3, 0], [-2, 1, 2], [1, 0, 1]]},
            "query": [[0.3, 0.6], [0.9, 0.1], [1.5, 0.5]]
        }))
        .unwrap();
        let f = |x: f64, y: f64| x.powi(3) - 2.0 * x * y * y + y;
        let v = out["values"].as_array().unwrap();
        assert!((v[0].as_f64().unwrap() - f(0.3, 0.6)).abs() < 1e-12);
        assert!((v[1].as_f64().unwrap() - f(0.9, 0.1)).abs() < 1e-12);
        assert!(v[2].is_null());
        assert!(out["gradients"][2].is_null());
        let g = &out["gradients"][0];
        assert!((g[0].as_f64().unwrap() - (3.0 * 0.09 - 2.0 * 0.36)).abs() < 1e-10);
        assert_eq!(out["edge"], "data");
    }

    #[test]
    fn c2_sextic_source_and_patches() {
        let out = run_json(json!({
            "points": square_points(), "scheme": "c2",
            "source": {"terms": [[1, 6, 0], [-1, 2, 4], ["1/2", 0, 3]]},
            "query": [[0.3, 0.6]], "patches": true
        }))
        .unwrap();
        let f = |x: f64, y: f64| x.powi(6) - x * x * y.powi(4) + 0.5 * y.powi(3);
        assert!((out["values"][0].as_f64().unwrap() - f(0.3, 0.6)).abs() < 1e-12);
        let patches = out["patches"].as_array().unwrap();
        assert_eq!(patches.len(), out["triangles"].as_array().unwrap().len());
        assert_eq!(patches[0][0]["degree"], 6);
        assert_eq!(patches[0][0]["points"].as_array().unwrap().len(), 28);
    }

    /// The C² guard: two points 0.003 and 0.004 from the side x = 1 between slivers. By
    /// default the edges joined C¹ are listed; `"strict"` joins C² everywhere and lists none;
    /// a misspelt policy, or one given to the C¹ scheme, is named.
    #[test]
    fn c2_joins_are_guarded_by_default_and_strict_on_request() {
        let mut pts: Vec<[f64; 2]> = square_points();
        pts.extend([[0.997, 0.13], [0.996, 0.41], [0.998, 0.77]]);
        for i in 1..5 {
            for j in 1..5 {
                pts.push([i as f64 / 5.0 + 0.013 * j as f64, j as f64 / 5.0]);
            }
        }
        let input = |joins: Option<&str>| {
            let mut v = json!({"points": pts, "source": "franke", "scheme": "c2",
                               "query": [[0.99, 0.25]]});
            if let Some(j) = joins {
                v["c2_joins"] = json!(j);
            }
            v
        };
        let guarded = run_json(input(None)).unwrap();
        assert_eq!(guarded["c2_joins"], "guarded");
        let listed = guarded["c1_edges"].as_array().unwrap();
        assert!(!listed.is_empty(), "{guarded}");
        assert!(listed.iter().all(|e| e.as_array().unwrap().len() == 2));
        let strict = run_json(input(Some("strict"))).unwrap();
        assert_eq!(strict["c2_joins"], "strict");
        assert_eq!(strict["c1_edges"], json!([]));
        assert_ne!(strict["values"][0], guarded["values"][0]);
        let e = run_json(input(Some("loose"))).unwrap_err().to_string();
        assert!(e.contains("c2_joins \"loose\""), "{e}");
        let mut c1 = input(Some("strict"));
        c1["scheme"] = json!("c1");
        let e = run_json(c1).unwrap_err().to_string();
        assert!(e.contains("c2_joins"), "{e}");
    }

    /// C² from values: the joint cubic estimate by default, the local fits on request; both
    /// reproduce a cubic, and a point set too small for the joint system falls back to the
    /// local fits and names the points fitted with a lower degree.
    #[test]
    fn c2_from_values_reports_its_safeguard_and_says_why() {
        use blossom::triangle::scattered::families::{Generator, TestFunction};
        // Gaussian clusters, 50 points, the gentle hill: C² pieces stray from C¹ there.
        let pts = Generator::Clustered.points(50, 2);
        let vals: Vec<f64> = pts.iter().map(|p| TestFunction::Gentle.value(*p)).collect();
        let pts: Vec<[f64; 2]> = pts.iter().map(|p| [p.x, p.y]).collect();
        let out = run_json(json!({"points": pts, "values": vals, "scheme": "c2",
                                  "query": [[0.5, 0.5]]}))
        .unwrap();
        let sg = &out["c2_safeguard"];
        let straying = sg["straying_triangles"].as_u64().unwrap();
        let guided = sg["guided_vertices"].as_array().unwrap().len();
        assert!(straying > 0 && guided > 0, "{sg}");
        let notes: Vec<&str> = out["notes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        let want = format!("{straying} triangles strayed");
        assert!(notes.iter().any(|n| n.starts_with(&want)), "{notes:?}");
        let c1 = out["c1_edges"].as_array().unwrap().len();
        if c1 > 0 {
            let want = format!("{c1} of ");
            assert!(
                notes
                    .iter()
                    .any(|n| n.starts_with(&want) && n.contains("amplify"))
            );
        }
        let loo = &out["leave_one_out"];
        assert!(loo["points"].as_u64().unwrap() > 0, "{loo}");
        let (l1, l2) = (
            loo["c1_rms"].as_f64().unwrap(),
            loo["c2_rms"].as_f64().unwrap(),
        );
        assert!(l1 > 0.0 && l2 > 0.0, "{loo}");
        assert_eq!(
            notes
                .iter()
                .any(|n| n.starts_with("warning: on the leave-one-out")),
            l2 > l1
        );
        // Given jets: no safeguard runs, and nothing is reported.
        let cubic = json!({"points": square_points(), "scheme": "c2", "query": [[0.5, 0.5]],
                           "jets": vec![vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]; 7]});
        let out = run_json(cubic).unwrap();
        assert!(
            out.get("c2_safeguard").is_none() && out.get("notes").is_none(),
            "{out}"
        );
    }

    #[test]
    fn c2_jet_estimate_is_joint_by_default_and_local_on_request() {
        let pts: Vec<[f64; 2]> = (0..49)
            .map(|k| {
                let (i, j) = ((k % 7) as f64, (k / 7) as f64);
                [i / 6.0 + 0.01 * j.sin(), j / 6.0 + 0.01 * (i * 1.7).cos()]
            })
            .collect();
        let f = |p: &[f64; 2]| p[0].powi(3) - 2.0 * p[0] * p[1] * p[1] + 0.5 * p[1];
        let vals: Vec<f64> = pts.iter().map(f).collect();
        for (method, expected) in [
            (None, "joint cubic least squares"),
            (Some("global"), "joint cubic least squares"),
            (Some("local"), "local cubic least squares"),
        ] {
            let mut input = json!({"points": pts, "values": vals, "scheme": "c2",
                                   "query": [[0.45, 0.55]]});
            if let Some(m) = method {
                input["gradient_method"] = json!(m);
            }
            let out = run_json(input).unwrap();
            assert_eq!(out["jet_estimate"]["method"], expected, "{method:?}");
            let v = out["values"][0].as_f64().unwrap();
            assert!((v - f(&[0.45, 0.55])).abs() < 1e-8, "{method:?}: {v}");
        }
        let out = run_json(
            json!({"points": square_points(), "values": [0, 1, 2, 3, 4, 5, 6],
                                  "scheme": "c2", "query": [[0.5, 0.5]]}),
        )
        .unwrap();
        assert_eq!(out["jet_estimate"]["method"], "local cubic least squares");
        assert!(
            out["jet_estimate"]["lower_degree_points"].is_array(),
            "{out}"
        );
    }

    #[test]
    fn values_with_estimated_gradients_and_given_edge_data() {
        // Linear data: the global estimate is exact, so any rule reproduces it.
        let pts = square_points();
        let vals: Vec<f64> = pts.iter().map(|p| 1.0 + 2.0 * p[0] - p[1]).collect();
        for edge in ["normal-linear", "centroid-linear"] {
            let out = run_json(json!({
                "points": pts, "values": vals, "scheme": "c1", "edge": edge,
                "query": [[0.5, 0.5]]
            }))
            .unwrap();
            assert!((out["values"][0].as_f64().unwrap() - 1.5).abs() < 1e-12);
            assert_eq!(out["gradient_estimate"]["method"], "global");
        }
        // Given triangles and edge gradients (data rule).
        let tris = [[0, 1, 2], [0, 2, 3]];
        let out = run_json(json!({
            "points": [[0, 0], [1, 0], [1, 1], [0, 1]], "values": [0, 1, 2, 1],
            "gradients": [[1, 1], [1, 1], [1, 1], [1, 1]], "triangles": tris,
            "edge_gradients": {"0-1": [1, 1], "1-2": [1, 1], "0-2": [1, 1], "2-3": [1, 1],
                               "0-3": [1, 1]},
            "scheme": "c1", "query": [[0.2, 0.7]], "repeat": 1
        }))
        .unwrap();
        assert!((out["values"][0].as_f64().unwrap() - 0.9).abs() < 1e-12);
    }

    #[test]
    fn c2_with_given_jets_and_edge_data() {
        // f = x²y − y³ + x: exact 3-jets and second normal derivatives at edge midpoints.
        let pts: Vec<[f64; 2]> = vec![[0.0, 0.0], [1.0, 0.0], [0.3, 0.9], [1.1, 1.0]];
        let jet = |x: f64, y: f64| {
            vec![
                x * x * y - y.powi(3) + x,
                2.0 * x * y + 1.0,
                x * x - 3.0 * y * y,
                2.0 * y,
                2.0 * x,
                -6.0 * y,
                0.0,
                2.0,
                0.0,
                -6.0,
            ]
        };
        let jets: Vec<Vec<f64>> = pts.iter().map(|p| jet(p[0], p[1])).collect();
        let tris = vec![[0usize, 1, 2], [1, 3, 2]];
        let mut second = Map::new();
        for (a, b) in [(0, 1), (1, 2), (0, 2), (1, 3), (2, 3)] {
            let (p, q) = (pts[a], pts[b]);
            let (mx, my) = ((p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0);
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let l = (dx * dx + dy * dy).sqrt();
            let (nx, ny) = (-dy / l, dx / l);
            let h = [2.0 * my, 2.0 * mx, -6.0 * my];
            second.insert(
                format!("{a}-{b}"),
                json!(h[0] * nx * nx + 2.0 * h[1] * nx * ny + h[2] * ny * ny),
            );
        }
        let out = run_json(json!({
            "points": pts, "jets": jets, "triangles": tris, "edge_second": second,
            "scheme": "c2", "query": [[0.5, 0.4], [0.8, 0.7]]
        }))
        .unwrap();
        for (k, (x, y)) in [(0.5, 0.4), (0.8, 0.7)].into_iter().enumerate() {
            let v = out["values"][k].as_f64().unwrap();
            assert!((v - (x * x * y - y * y * y + x)).abs() < 1e-12, "{v}");
        }
        let e = run_json(json!({
            "points": pts, "jets": jets, "triangles": tris, "edge_second": {"0-1": 0},
            "scheme": "c2", "query": []
        }))
        .unwrap_err();
        assert!(e.to_string().contains("edge_second lacks"), "{e}");
    }

    #[test]
    fn errors_name_the_field() {
        let msg = |v: Value| run_json(v).unwrap_err().to_string();
        let pts = square_points();
        assert!(msg(json!({"points": pts, "scheme": "c1", "query": []})).contains("values"));
        assert!(
            msg(json!({"points": pts, "scheme": "c3", "values": [0,0,0,0,0,0,0], "query": []}))
                .contains("scheme")
        );
        assert!(
            msg(json!({"points": pts, "scheme": "c1", "values": [0, 1], "query": []}))
                .contains("values")
        );
        assert!(
            msg(
                json!({"points": pts, "scheme": "c1", "values": [0,0,0,0,0,0,0],
                       "edge": "data", "query": []})
            )
            .contains("edge_gradients")
        );
        assert!(
            msg(
                json!({"points": [[0,0],[1,0],[0,1]], "values": [0,0,0], "scheme": "c1",
                       "gradients": [[0,0],[0,0],[0,0]],
                       "edge_gradients": {"0-1": [0,0], "1-2": [0,0]}, "query": []})
            )
            .contains("0-2")
        );
        assert!(
            msg(json!({"points": pts, "scheme": "c1", "source": "frank", "query": []}))
                .contains("source")
        );
        assert!(
            msg(
                json!({"points": pts, "scheme": "c1", "values": [0,0,0,0,0,0,0],
                       "triangles": [[0, 1, 9]], "query": []})
            )
            .contains("triangles[0]")
        );
    }

    #[test]
    fn repeat_adds_timing() {
        let out = run(
            &json!({"points": square_points(), "scheme": "c1", "source": "franke",
                    "query": [[0.5, 0.5]]})
            .to_string(),
            Some(3),
        )
        .unwrap();
        assert_eq!(out["timing"]["runs"], 3);
    }

    #[test]
    fn triangles_of_other_than_three_indices_are_shape_errors() {
        let text = r#"{"points": [[0, 0], [1, 0], [0, 1], [1, 1]], "values": [0, 1, 1, 2],
                       "triangles": [[0, 1, 2, 3]], "scheme": "c1", "query": [[0.3, 0.3]]}"#;
        let e = run(text, None).unwrap_err().to_string();
        assert!(
            e.starts_with("triangles[0] has 4 indices; a triangle has 3"),
            "{e}"
        );
        assert!(!e.contains("invalid JSON"), "{e}");
        crate::cli::corpus::check(
            &[
                "ct_triangle_four_indices.json",
                "ct_triangle_two_indices.json",
                "ct_path_triangle_fraction.json",
            ],
            |t| run(t, None),
        );
    }

    #[test]
    fn nearly_collinear_hull_points_interpolate() {
        // matplotlib's test_delaunay_robust points (rows at y ≈ −0.5 and ≈ −0.40625, a few
        // ulps off): both schemes triangulate them and reproduce the values at the points.
        let pts: [[f64; 2]; 7] = [
            [0.8660254037844384, -0.5000000000000004],
            [0.7577722283113836, -0.5000000000000004],
            [0.6495190528383288, -0.5000000000000003],
            [0.5412658773652739, -0.5000000000000003],
            [0.811898816047911, -0.40625000000000044],
            [0.7036456405748561, -0.4062500000000004],
            [0.5953924651018013, -0.40625000000000033],
        ];
        let values: Vec<f64> = pts
            .iter()
            .map(|p| (3.0 * p[0]).sin() + p[1] * p[1])
            .collect();
        for scheme in ["c1", "c2"] {
            let text = json!({"points": pts, "values": values, "scheme": scheme, "query": pts})
                .to_string();
            let out = run(&text, None).unwrap_or_else(|e| panic!("{scheme}: {e}"));
            assert_eq!(out["triangles"].as_array().unwrap().len(), 5, "{scheme}");
            for (k, v) in values.iter().enumerate() {
                let got = out["values"][k].as_f64().unwrap();
                assert!((got - v).abs() < 1e-12, "{scheme} point {k}: {got} vs {v}");
            }
        }
    }
}
