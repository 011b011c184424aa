//! The exact B-spline model a scene exports to CAD (shared by every format).
//!
//! * A tensor Bézier net of degree (l, m) is the B-spline with clamped knots
//!   (0^{l+1}, 1^{l+1}) × (0^{m+1}, 1^{m+1}) and the same control points (the Bernstein
//!   polynomials are the B-splines of that knot vector; de Boor 1972, Farin's "Curves and
//!   Surfaces" §8.1).
//! * A B-spline surface keeps its knots and points.
//! * A domain curve K on a surface F exports as the composed curve F∘K: degree (l+m)·N for a
//!   Bézier curve (Lasser 1991, Theorem 1/3), the minimal composed B-spline of Lasser §V,
//!   Theorem 6 (its own knots) otherwise — both from [`crate::document::compose`].
//! * A free-form deformation exports as its exact deformed patches lattice ∘ embedded
//!   (Lasser Theorem 2/4, [`crate::document::ffd`]): degree ((l+m+n)·p, (l+m+n)·q).
//!
//! Rational pieces keep their weights (Euclidean points and weights, the NURBS convention).
//! Bézier triangles and triangulations have no exact tensor-product B-spline form without a
//! degenerate edge; they are left out, and [`CadModel::notes`] says so.

use super::CadError;
pub use super::basis::{expand_knots, multiplicities};
use crate::document::compose::{compose_curve, compose_on_spline_surface};
use crate::document::{Document, ffd};
use crate::format::ObjectJson;
use blossom::Hom;
use blossom::glam::{DVec3, DVec4};
use blossom::spline::bspline::derivative_points;
use blossom::spline::{BSplineCurve, BSplineTensor};
use blossom::tensor::TensorMap;

/// A (rational) B-spline surface in R³.
#[derive(Debug, Clone, PartialEq)]
pub struct CadSurface {
    /// The name written into the file.
    pub name: String,
    /// Degrees (p, q) in u and v.
    pub degree: [usize; 2],
    /// Full knot vectors in u and v (`count + degree + 1` knots each).
    pub knots: [Vec<f64>; 2],
    /// Control points row-major: `points[i * nv + j]`, i along u, j along v.
    pub points: Vec<DVec3>,
    /// Positive weights, in the order of `points` (rational surfaces only).
    pub weights: Option<Vec<f64>>,
}

/// A (rational) B-spline curve in R³.
#[derive(Debug, Clone, PartialEq)]
pub struct CadCurve {
    /// The name written into the file.
    pub name: String,
    /// The degree.
    pub degree: usize,
    /// The full knot vector (`points.len() + degree + 1` knots).
    pub knots: Vec<f64>,
    /// The control points.
    pub points: Vec<DVec3>,
    /// Positive weights (rational curves only).
    pub weights: Option<Vec<f64>>,
}

/// What a scene exports: its surfaces and curves as exact B-splines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CadModel {
    /// The surfaces: the document's surfaces, then the deformed patches of its volumes.
    pub surfaces: Vec<CadSurface>,
    /// The composed curves F∘K, in the order of the document's curves.
    pub curves: Vec<CadCurve>,
    /// What was left out and why (one line each).
    pub notes: Vec<String>,
}

/// The clamped knots (0^{p+1}, 1^{p+1}) of a Bézier piece of degree p.
pub fn bezier_knots(p: usize) -> Vec<f64> {
    let mut k = vec![0.0; p + 1];
    k.extend(vec![1.0; p + 1]);
    k
}

fn check_knots(what: &str, p: usize, knots: &[f64], count: usize) -> Result<(), String> {
    if p == 0 {
        return Err(format!(
            "{what} has degree 0 (piecewise constant); CAD B-splines need degree ≥ 1"
        ));
    }
    if count == 0 {
        return Err(format!("{what} has no control points"));
    }
    if knots.len() != count + p + 1 {
        return Err(format!(
            "{what} has {} knots, {count} points of degree {p} need {}",
            knots.len(),
            count + p + 1
        ));
    }
    if let Some(i) = knots.iter().position(|k| !k.is_finite()) {
        return Err(format!("{what}: knot {i} is {}", knots[i]));
    }
    if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
        return Err(format!("{what}: knot {} decreases", i + 1));
    }
    if knots[p] >= knots[count] {
        return Err(format!("{what}: the parameter domain is empty"));
    }
    Ok(())
}

fn check_points(what: &str, points: &[DVec3], weights: Option<&[f64]>) -> Result<(), String> {
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(format!("{what}: control point {i} is {}", points[i]));
    }
    if let Some(w) = weights {
        if w.len() != points.len() {
            return Err(format!(
                "{what} has {} weights for {} points",
                w.len(),
                points.len()
            ));
        }
        if let Some(i) = w.iter().position(|&x| !(x.is_finite() && x > 0.0)) {
            return Err(format!("{what}: weight {i} is {}, not positive", w[i]));
        }
    }
    Ok(())
}

fn hom(points: &[DVec3], weights: Option<&[f64]>) -> Vec<Hom<DVec3>> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| Hom::new(*p, weights.map_or(1.0, |w| w[i])))
        .collect()
}

impl CadSurface {
    /// A tensor Bézier patch as a B-spline with clamped knots (rational when weighted). A
    /// direction of degree 0 (constant) is written with degree 1 and each point twice (degree
    /// elevation, exact), since CAD systems want degrees ≥ 1.
    pub fn from_bezier(name: String, map: &TensorMap<DVec3>) -> Result<CadSurface, String> {
        let [l, m] = *map.degree() else {
            return Err(format!("{name}: a surface has 2 parameters"));
        };
        let mut points = map.points();
        let mut weights = map.weights();
        let (mut l, mut m) = (l, m);
        if m == 0 {
            points = points.iter().flat_map(|p| [*p, *p]).collect();
            weights = weights.map(|w| w.iter().flat_map(|x| [*x, *x]).collect());
            m = 1;
        }
        if l == 0 {
            points = [points.clone(), points].concat();
            weights = weights.map(|w| [w.clone(), w].concat());
            l = 1;
        }
        let s = CadSurface {
            name,
            degree: [l, m],
            knots: [bezier_knots(l), bezier_knots(m)],
            points,
            weights,
        };
        s.check()?;
        Ok(s)
    }

    /// Control points per direction (nu, nv).
    pub fn counts(&self) -> (usize, usize) {
        (
            self.knots[0].len().saturating_sub(self.degree[0] + 1),
            self.knots[1].len().saturating_sub(self.degree[1] + 1),
        )
    }

    /// Checks the shape: knots non-decreasing and matching the points, finite numbers,
    /// positive weights. The message names the surface.
    pub fn check(&self) -> Result<(), String> {
        let (nu, nv) = self.counts();
        let w = &self.name;
        check_knots(&format!("{w} (u)"), self.degree[0], &self.knots[0], nu)?;
        check_knots(&format!("{w} (v)"), self.degree[1], &self.knots[1], nv)?;
        if self.points.len() != nu * nv {
            return Err(format!(
                "{w} has {} control points, its knots need {nu}×{nv}",
                self.points.len()
            ));
        }
        check_points(w, &self.points, self.weights.as_deref())
    }

    /// The parameter domain [u0, u1] × [v0, v1].
    pub fn domain(&self) -> [(f64, f64); 2] {
        let (nu, nv) = self.counts();
        let d = |k: &[f64], p: usize, n: usize| (k[p], k[n]);
        [
            d(&self.knots[0], self.degree[0], nu),
            d(&self.knots[1], self.degree[1], nv),
        ]
    }

    /// The surface on homogeneous points (weight 1 for a polynomial surface), for de Boor.
    pub fn homogeneous(&self) -> Result<BSplineTensor<Hom<DVec3>>, String> {
        self.check()?;
        BSplineTensor::new(
            self.degree.to_vec(),
            self.knots.to_vec(),
            hom(&self.points, self.weights.as_deref()),
        )
        .map_err(|e| format!("{}: {e}", self.name))
    }
}

impl CadCurve {
    /// Checks the shape like [`CadSurface::check`].
    pub fn check(&self) -> Result<(), String> {
        check_knots(&self.name, self.degree, &self.knots, self.points.len())?;
        check_points(&self.name, &self.points, self.weights.as_deref())
    }

    /// The parameter domain [t0, t1].
    pub fn domain(&self) -> (f64, f64) {
        (
            self.knots[self.degree],
            self.knots[self.knots.len() - self.degree - 1],
        )
    }

    /// The curve on homogeneous points, for de Boor.
    pub fn homogeneous(&self) -> Result<BSplineCurve<Hom<DVec3>>, String> {
        self.check()?;
        BSplineCurve::new(
            self.degree,
            self.knots.clone(),
            hom(&self.points, self.weights.as_deref()),
        )
        .map_err(|e| format!("{}: {e}", self.name))
    }
}

fn label(kind: &str, index: usize, name: &str) -> String {
    if name.trim().is_empty() {
        format!("{kind}[{index}]")
    } else {
        format!("{kind}[{index}] {name}")
    }
}

impl CadModel {
    /// The exact B-spline model of a (validated) document: its tensor and B-spline surfaces,
    /// every domain curve composed onto its surface, every volume's deformed patches.
    /// Bézier triangles, curves on them and triangulations are left out (see
    /// [`CadModel::notes`]).
    pub fn from_document(doc: &Document) -> Result<CadModel, CadError> {
        let mut model = CadModel::default();
        let compose_err = |what: String, message: String| CadError::Compose { what, message };
        for (i, s) in doc.surfaces.iter().enumerate() {
            let name = label("surfaces", i, &s.name);
            let what = format!("surfaces[{i}]");
            match &s.object {
                ObjectJson::Tensor(_) => {
                    let net = doc.surface_net(i).ok_or_else(|| {
                        compose_err(what.clone(), "not a valid tensor net".into())
                    })?;
                    let map = net
                        .tensor_map()
                        .map_err(|e| compose_err(what.clone(), e.to_string()))?;
                    let cs =
                        CadSurface::from_bezier(name, &map).map_err(|e| compose_err(what, e))?;
                    model.surfaces.push(cs);
                }
                ObjectJson::Bspline(_) => {
                    let net = doc.spline_surface(i).ok_or_else(|| {
                        compose_err(what.clone(), "not a valid two-parameter B-spline".into())
                    })?;
                    let cs = CadSurface {
                        name,
                        degree: [net.degree.0, net.degree.1],
                        knots: [net.knots.0, net.knots.1],
                        points: net.points,
                        weights: net.weights,
                    };
                    cs.check().map_err(|e| compose_err(what, e))?;
                    model.surfaces.push(cs);
                }
                ObjectJson::Triangle(_) => model.notes.push(format!(
                    "{name}: a Bézier triangle is left out (no tensor-product B-spline form \
                     without a degenerate edge)"
                )),
            }
        }
        for (i, c) in doc.curves.iter().enumerate() {
            let name = label("curves", i, &c.name);
            let what = format!("curves[{i}]");
            let net = doc
                .curve_net(i)
                .ok_or_else(|| compose_err(what.clone(), "not a valid domain curve".into()))?;
            let composed = if let Some(s) = doc.surface_net(c.surface) {
                compose_curve(&s, &net)
            } else if let Some(s) = doc.spline_surface(c.surface) {
                compose_on_spline_surface(&s, &net)
            } else {
                model.notes.push(format!(
                    "{name}: left out, it lies on surfaces[{}], a Bézier triangle",
                    c.surface
                ));
                continue;
            };
            let mut k = composed.map_err(|e| compose_err(what.clone(), e))?;
            if k.degree == 0 && k.points.len() == 1 {
                // A constant curve: degree 1 with its point twice (exact).
                k.degree = 1;
                k.points.push(k.points[0]);
                k.weights = k.weights.map(|w| vec![w[0]; 2]);
                k.knots = bezier_knots(1);
            }
            let cc = CadCurve {
                name,
                degree: k.degree,
                knots: k.knots,
                points: k.points,
                weights: k.weights,
            };
            cc.check().map_err(|e| compose_err(what, e))?;
            model.curves.push(cc);
        }
        for (vi, v) in doc.volumes.iter().enumerate() {
            let what = format!("volumes[{vi}]");
            let patches =
                ffd::deformed_patches(&what, v).map_err(|e| compose_err(what.clone(), e))?;
            for (k, p) in patches.iter().enumerate() {
                let mut name = format!("{what}.embedded[{k}]");
                if !v.name.trim().is_empty() {
                    name = format!("{name} {}", v.name);
                }
                let cs = CadSurface::from_bezier(name, p)
                    .map_err(|e| compose_err(format!("{what}.embedded[{k}]"), e))?;
                model.surfaces.push(cs);
            }
        }
        if !doc.triangulations.is_empty() {
            model.notes.push(format!(
                "{} triangulation(s) left out (triangular patches have no tensor-product \
                 B-spline form without a degenerate edge)",
                doc.triangulations.len()
            ));
        }
        Ok(model)
    }

    /// Whether there is nothing to write.
    pub fn is_empty(&self) -> bool {
        self.surfaces.is_empty() && self.curves.is_empty()
    }

    /// The axis-aligned box of all control points (which contains the geometry: the convex
    /// hull property of positive-weight B-splines), `None` when empty.
    pub fn bounding_box(&self) -> Option<(DVec3, DVec3)> {
        let mut pts = self
            .surfaces
            .iter()
            .flat_map(|s| &s.points)
            .chain(self.curves.iter().flat_map(|c| &c.points));
        let first = *pts.next()?;
        Some(pts.fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))))
    }

    /// The length of the bounding box's diagonal (0 when empty).
    pub fn diagonal(&self) -> f64 {
        self.bounding_box()
            .map_or(0.0, |(lo, hi)| (hi - lo).length())
    }
}

/// A triangle mesh with per-vertex normals (the tessellated view of a surface).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit normals, one per vertex.
    pub normals: Vec<DVec3>,
    /// Triangles as vertex indices, counter-clockwise seen from the normal's side.
    pub triangles: Vec<[u32; 3]>,
}

/// Distinct knots spanning the domain of a direction (the breakpoints of its pieces).
fn spans(knots: &[f64], p: usize) -> usize {
    let n = knots.len() - p - 1;
    let (values, _) = multiplicities(&knots[p..=n]);
    values.len().saturating_sub(1).max(1)
}

/// The unit normal of the homogeneous surface at (u, v): S = A/w, S_u = (A_u − w_u S)/w, and
/// S_u × S_v normalised; `None` where it vanishes.
fn normal_at(s: &BSplineTensor<Hom<DVec3>>, u: f64, v: f64) -> Option<DVec3> {
    let h = s.eval(&[u, v]).ok()?;
    let hu = s.partial_at(&[u, v], &[1, 0]).ok()?;
    let hv = s.partial_at(&[u, v], &[0, 1]).ok()?;
    let p = h.wp / h.w;
    let su = (hu.wp - p * hu.w) / h.w;
    let sv = (hv.wp - p * hv.w) / h.w;
    let n = su.cross(sv);
    let len = n.length();
    (len > 1e-300 && len.is_finite() && len > 1e-12 * su.length() * sv.length()).then(|| n / len)
}

/// The homogeneous control points (w·x, w·y, w·z, w) of a surface, row-major.
fn hom4(s: &CadSurface) -> Vec<DVec4> {
    s.points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let w = s.weights.as_ref().map_or(1.0, |w| w[i]);
            DVec4::new(p.x * w, p.y * w, p.z * w, w)
        })
        .collect()
}

fn flat(v: &[DVec4]) -> Vec<f64> {
    v.iter().flat_map(|p| p.to_array()).collect()
}

/// Tessellates a surface on a grid of `g` cells per knot span (at most 128 per direction).
/// The homogeneous surface A = (w·S, w) and its partial derivatives A_u, A_v (the B-splines
/// of the difference points, de Boor's derivative formula) are evaluated on the whole grid by
/// contraction with the basis values; S = A/w, S_u = (A_u − w_u S)/w, and the normal is
/// S_u × S_v normalised (taken a little inside the domain where it vanishes, e.g. on a
/// collapsed edge).
pub fn tessellate_surface(s: &CadSurface, g: usize) -> Result<TriMesh, String> {
    use super::basis::{Dir, grid_eval};
    let net = s.homogeneous()?;
    let [(u0, u1), (v0, v1)] = s.domain();
    let [p, q] = s.degree;
    let (nu, nv) = s.counts();
    let gu = (spans(&s.knots[0], p) * g).clamp(1, 128);
    let gv = (spans(&s.knots[1], q) * g).clamp(1, 128);
    let us: Vec<f64> = (0..=gu)
        .map(|i| u0 + (u1 - u0) * i as f64 / gu as f64)
        .collect();
    let vs: Vec<f64> = (0..=gv)
        .map(|j| v0 + (v1 - v0) * j as f64 / gv as f64)
        .collect();
    let hom = hom4(s);
    let du_dir = |d: usize| Dir {
        p: s.degree[d] - 1,
        knots: s.knots[d][1..s.knots[d].len() - 1].to_vec(),
    };
    let dir = |d: usize| Dir {
        p: s.degree[d],
        knots: s.knots[d].clone(),
    };
    // ∂/∂u: difference points down each column j; ∂/∂v: along each row i.
    let mut hu = vec![DVec4::ZERO; (nu - 1) * nv];
    for j in 0..nv {
        let col: Vec<DVec4> = (0..nu).map(|i| hom[i * nv + j]).collect();
        for (i, d) in derivative_points(p, &s.knots[0], &col)
            .into_iter()
            .enumerate()
        {
            hu[i * nv + j] = d;
        }
    }
    let mut hv = Vec::with_capacity(nu * (nv - 1));
    for i in 0..nu {
        hv.extend(derivative_points(
            q,
            &s.knots[1],
            &hom[i * nv..(i + 1) * nv],
        ));
    }
    let grid = [us.clone(), vs.clone()];
    let a = grid_eval(&[dir(0), dir(1)], &flat(&hom), 4, &grid);
    let au = grid_eval(&[du_dir(0), dir(1)], &flat(&hu), 4, &grid);
    let av = grid_eval(&[dir(0), du_dir(1)], &flat(&hv), 4, &grid);
    let at4 = |v: &[f64], k: usize| DVec4::from_slice(&v[4 * k..4 * k + 4]);
    let mut mesh = TriMesh::default();
    for (i, &u) in us.iter().enumerate() {
        for (j, &v) in vs.iter().enumerate() {
            let k = i * (gv + 1) + j;
            let h = at4(&a, k);
            if h.w == 0.0 || !h.is_finite() {
                return Err(format!(
                    "{}: the surface is undefined at ({u}, {v})",
                    s.name
                ));
            }
            let pt = h.truncate() / h.w;
            mesh.positions.push(pt);
            let (hu, hv) = (at4(&au, k), at4(&av, k));
            let su = (hu.truncate() - pt * hu.w) / h.w;
            let sv = (hv.truncate() - pt * hv.w) / h.w;
            let n = su.cross(sv);
            let len = n.length();
            let direct =
                (len.is_finite() && len > 1e-300 && len > 1e-12 * su.length() * sv.length())
                    .then(|| n / len);
            let (a, b) = (i as f64 / gu as f64, j as f64 / gv as f64);
            let nudged = |t: f64| {
                let (du, dv) = ((0.5 - a) * t, (0.5 - b) * t);
                normal_at(&net, u + (u1 - u0) * du, v + (v1 - v0) * dv)
            };
            let n = direct
                .or_else(|| nudged(1e-6))
                .or_else(|| nudged(1e-3))
                .unwrap_or(DVec3::Z);
            mesh.normals.push(n);
        }
    }
    let at = |i: usize, j: usize| (i * (gv + 1) + j) as u32;
    for i in 0..gu {
        for j in 0..gv {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // (u, v) counter-clockwise: the normal S_u × S_v points at the viewer.
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    Ok(mesh)
}

/// Points of a curve at `n` equal parameter steps per knot span (at most 4096 in all).
pub fn sample_curve(c: &CadCurve, n: usize) -> Result<Vec<DVec3>, String> {
    let k = c.homogeneous()?;
    let (t0, t1) = c.domain();
    let total = (spans(&c.knots, c.degree) * n).clamp(1, 4096);
    (0..=total)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / total as f64;
            let h = k.eval(t);
            if h.w == 0.0 {
                return Err(format!("{}: the weights vanish at t = {t}", c.name));
            }
            Ok(h.project())
        })
        .collect()
}
