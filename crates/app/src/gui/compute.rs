//! What the views draw, computed by `blossom` and cached on the inputs: the composed curves
//! (Lasser 1991, Theorem 1/3: [`blossom::compose::compose`]), their deviation from F(K(t))
//! evaluated pointwise, the surface tessellations, and for free-form deformation the exact
//! deformed surfaces (Theorem 2/4) beside the common control-point-only approximation.
//!
//! Nothing is recomposed or approximated here: composed nets come from `blossom::compose`,
//! points on them from `TensorMap::eval`.

use crate::document::{CurveNet, Document, SplineSurfaceNet, SurfaceNet};
use crate::format::{ObjectJson, nums_f64, rows_f64};
use blossom::Hom;
use blossom::bernstein::bernstein_all;
use blossom::compose::{Deformer, InnerMap, compose};
use blossom::glam::{DVec2, DVec3};
use blossom::spline::compose::{MaybeHom, bezier_as_bspline};
use blossom::spline::{BSplineCurve, BSplineTensor, SplineComposeOptions, compose_bspline_curve};
use blossom::tensor::TensorMap;
use blossom::tensor::TensorNet;
use std::time::Instant;

/// Parameter samples used to measure the deviation |C(t) − F(K(t))| and to draw curves.
pub const CURVE_SAMPLES: usize = 200;

/// Grid resolution of surface tessellations (per direction).
pub const SURFACE_GRID: usize = 32;

/// A composed curve C = F∘K.
#[derive(Debug, Clone, PartialEq)]
pub struct ComposedCurve {
    /// Its degree (l + m)·N.
    pub degree: usize,
    /// Its control points.
    pub points: Vec<DVec3>,
    /// Its weights (rational surface or curve).
    pub weights: Option<Vec<f64>>,
    /// C(t) at `CURVE_SAMPLES + 1` equally spaced t.
    pub samples: Vec<DVec3>,
    /// max_t |C(t) − F(K(t))| over the samples (F and K evaluated separately).
    pub deviation: f64,
    /// Wall time of the composition, ms.
    pub compose_ms: f64,
    /// For a B-spline domain curve: the knots of the composed B-spline (Lasser §V, Theorem
    /// 6) with the continuity attained there.
    pub breakpoints: Vec<BreakMark>,
}

/// A knot of a composed spline curve.
#[derive(Debug, Clone, PartialEq)]
pub struct BreakMark {
    /// The curve parameter.
    pub t: f64,
    /// K(t) in the domain.
    pub param: DVec2,
    /// C(t) on the surface.
    pub point: DVec3,
    /// The continuity C^e attained there.
    pub continuity: usize,
    /// Whether t is a knot of the domain curve (else a knot-line crossing).
    pub inner_knot: bool,
}

/// A tessellated surface: a (g+1)×(g+1) grid of points and normals, row-major in u.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Grid size g (cells per direction).
    pub grid: usize,
    /// Points F(i/g, j/g) at `i*(g+1)+j`.
    pub points: Vec<DVec3>,
    /// Unit normals (from neighbouring grid points).
    pub normals: Vec<DVec3>,
}

/// One free-form deformation: the deformed embedded surfaces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Deformed {
    /// Exact: lattice ∘ embedded surface (Lasser Theorem 2), tessellated.
    pub exact: Vec<Mesh>,
    /// Approximate: the embedded nets with each control point moved by the lattice.
    pub approx: Vec<Mesh>,
    /// Degrees of the exact composed surfaces.
    pub degrees: Vec<(usize, usize)>,
    /// max |exact − approx| over the grid points.
    pub approx_error: f64,
    /// Time to compose all patches, ms.
    pub compose_ms: f64,
    /// An error message if the lattice could not be used.
    pub error: Option<String>,
}

/// The cache: recomputes an entry only when its inputs change.
#[derive(Debug, Default)]
pub struct Composer {
    curve_keys: Vec<Option<(SurfaceKey, CurveNet)>>,
    /// Per domain curve: its composition, or why there is none.
    pub curves: Vec<Result<ComposedCurve, String>>,
    surface_keys: Vec<Option<SurfaceKey>>,
    /// Per surface: its tessellation (empty for non-tensor surfaces).
    pub meshes: Vec<Mesh>,
    volume_keys: Vec<Option<(ObjectJson, Vec<ObjectJson>)>>,
    /// Per volume: the deformed surfaces.
    pub deformed: Vec<Deformed>,
    deformers: Vec<Deformer>,
}

/// What a surface's cached entries depend on.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceKey {
    /// A (rational) Bézier surface.
    Bezier(SurfaceNet),
    /// A (rational) B-spline surface.
    Spline(SplineSurfaceNet),
}

impl SurfaceKey {
    /// Surface `i` of `doc`, when it is a two-parameter tensor or B-spline surface.
    pub fn of(doc: &Document, i: usize) -> Option<SurfaceKey> {
        doc.surface_net(i)
            .map(SurfaceKey::Bezier)
            .or_else(|| doc.spline_surface(i).map(SurfaceKey::Spline))
    }
}

/// The surface as a `blossom` map.
pub fn surface_map(s: &SurfaceNet) -> Result<TensorMap<DVec3>, String> {
    s.tensor_map().map_err(|e| e.to_string())
}

/// The domain curve as a `blossom` inner map (K = 2).
pub fn curve_inner(c: &CurveNet) -> Result<InnerMap, String> {
    if c.spline.is_some() {
        return Err("the teaching view shows Bézier curves (Lasser Theorem 1)".into());
    }
    if c.points.is_empty() {
        return Err("the curve has no control points".into());
    }
    c.inner_map().map_err(|e| e.to_string())
}

fn euclid3<T: MaybeHom>(p: &T) -> DVec3 {
    DVec3::new(p.euclid_coord(0), p.euclid_coord(1), p.euclid_coord(2))
}

/// The spline path (Lasser §V): F as a B-spline (a Bézier net is one with clamped knots),
/// K a B-spline curve; the result is the minimal B-spline with its breakpoints.
fn compose_spline_generic<T: MaybeHom, Q: MaybeHom>(
    outer: &BSplineTensor<T>,
    inner: &BSplineCurve<Q>,
    f: &dyn Fn(DVec2) -> Result<DVec3, String>,
    k: &dyn Fn(f64) -> DVec2,
) -> Result<ComposedCurve, String> {
    let t0 = Instant::now();
    let parts = compose_bspline_curve(outer, inner, &SplineComposeOptions::default())
        .map_err(|e| e.to_string())?;
    let compose_ms = t0.elapsed().as_secs_f64() * 1e3;
    let part = parts
        .into_iter()
        .next()
        .ok_or_else(|| "the curve lies outside the domain".to_string())?;
    let sp = &part.spline;
    let (a, b) = sp.domain();
    let mut samples = Vec::with_capacity(CURVE_SAMPLES + 1);
    let mut deviation: f64 = 0.0;
    for i in 0..=CURVE_SAMPLES {
        let t = a + (b - a) * i as f64 / CURVE_SAMPLES as f64;
        let p = euclid3(&sp.eval(t));
        let q = f(k(t))?;
        deviation = deviation.max((p - q).length());
        samples.push(p);
    }
    let breakpoints = part
        .breakpoints
        .iter()
        .map(|bp| BreakMark {
            t: bp.t,
            param: DVec2::new(bp.param[0], bp.param[1]),
            point: euclid3(&sp.eval(bp.t)),
            continuity: bp.continuity,
            inner_knot: bp.inner_continuity.is_some(),
        })
        .collect();
    let rational = T::HOMOGENEOUS;
    Ok(ComposedCurve {
        degree: sp.degree(),
        points: sp.points().iter().map(euclid3).collect(),
        weights: rational.then(|| sp.points().iter().map(MaybeHom::weight).collect()),
        samples,
        deviation,
        compose_ms,
        breakpoints,
    })
}

/// Composes a B-spline domain curve into a Bézier surface (spline composition).
fn compose_spline_curve(
    s: &SurfaceNet,
    c: &CurveNet,
    p: usize,
    knots: &[f64],
) -> Result<ComposedCurve, String> {
    let map = surface_map(s)?;
    let f = |uv: DVec2| map.eval(&[uv.x, uv.y]).map_err(|e| e.to_string());
    let err = |e: blossom::Error| e.to_string();
    let rational = s.weights.is_some() || c.weights.is_some();
    let k_eval: Box<dyn Fn(f64) -> DVec2> = match &c.weights {
        Some(w) => {
            let kc = BSplineCurve::rational(p, knots.to_vec(), &c.points, w).map_err(err)?;
            Box::new(move |t| kc.eval_projected(t))
        }
        None => {
            let kc = BSplineCurve::new(p, knots.to_vec(), c.points.clone()).map_err(err)?;
            Box::new(move |t| kc.eval(t))
        }
    };
    if !rational {
        let net = TensorNet::new(vec![s.degree.0, s.degree.1], s.points.clone()).map_err(err)?;
        let outer = bezier_as_bspline(&net).map_err(err)?;
        let inner = BSplineCurve::new(p, knots.to_vec(), c.points.clone()).map_err(err)?;
        return compose_spline_generic(&outer, &inner, &f, &*k_eval);
    }
    let outer = bezier_as_bspline(&map.homogeneous()).map_err(err)?;
    match &c.weights {
        Some(w) => {
            let inner = BSplineCurve::rational(p, knots.to_vec(), &c.points, w).map_err(err)?;
            compose_spline_generic(&outer, &inner, &f, &*k_eval)
        }
        None => {
            let inner = BSplineCurve::new(p, knots.to_vec(), c.points.clone()).map_err(err)?;
            compose_spline_generic(&outer, &inner, &f, &*k_eval)
        }
    }
}

/// A domain curve as a B-spline curve: its own knots, or for a Bézier curve of degree N the
/// clamped knots (0^{N+1}, 1^{N+1}) (one piece).
fn curve_knots(c: &CurveNet) -> Result<(usize, Vec<f64>), String> {
    match &c.spline {
        Some((p, knots)) => Ok((*p, knots.clone())),
        None => {
            let n = c.degree();
            if n == 0 {
                return Err("a domain curve needs at least two control points".into());
            }
            let mut k = vec![0.0; n + 1];
            k.extend(vec![1.0; n + 1]);
            Ok((n, k))
        }
    }
}

/// Composes a (Bézier or B-spline) domain curve into a B-spline surface: Lasser §V,
/// Theorem 6, by [`compose_bspline_curve`] — the curve is split where it crosses the
/// surface's knot lines, each piece composed exactly, and the minimal B-spline reassembled
/// with the continuity attained at each breakpoint. Rational surfaces or curves go through the
/// homogeneous form (Lasser §IV).
pub fn compose_on_spline_surface(
    s: &SplineSurfaceNet,
    c: &CurveNet,
) -> Result<ComposedCurve, String> {
    let err = |e: blossom::Error| e.to_string();
    let (p, knots) = curve_knots(c)?;
    let degrees = vec![s.degree.0, s.degree.1];
    let sk = vec![s.knots.0.clone(), s.knots.1.clone()];
    let k_eval: Box<dyn Fn(f64) -> DVec2> = match &c.weights {
        Some(w) => {
            let kc = BSplineCurve::rational(p, knots.clone(), &c.points, w).map_err(err)?;
            Box::new(move |t| kc.eval_projected(t))
        }
        None => {
            let kc = BSplineCurve::new(p, knots.clone(), c.points.clone()).map_err(err)?;
            Box::new(move |t| kc.eval(t))
        }
    };
    let rational = s.weights.is_some() || c.weights.is_some();
    if !rational {
        let outer = BSplineTensor::new(degrees, sk, s.points.clone()).map_err(err)?;
        let f = |uv: DVec2| outer.eval(&[uv.x, uv.y]).map_err(err);
        let inner = BSplineCurve::new(p, knots, c.points.clone()).map_err(err)?;
        return compose_spline_generic(&outer, &inner, &f, &*k_eval);
    }
    let ws = s
        .weights
        .clone()
        .unwrap_or_else(|| vec![1.0; s.points.len()]);
    if ws.len() != s.points.len() {
        return Err(format!(
            "the surface has {} weights for {} points",
            ws.len(),
            s.points.len()
        ));
    }
    let hom: Vec<Hom<DVec3>> = s
        .points
        .iter()
        .zip(&ws)
        .map(|(p, w)| Hom::new(*p, *w))
        .collect();
    let outer = BSplineTensor::new(degrees, sk, hom).map_err(err)?;
    let f = |uv: DVec2| {
        let h = outer.eval(&[uv.x, uv.y]).map_err(err)?;
        if h.w == 0.0 {
            return Err("the surface's weights sum to zero here".to_string());
        }
        Ok(h.project())
    };
    match &c.weights {
        Some(w) => {
            let inner = BSplineCurve::rational(p, knots, &c.points, w).map_err(err)?;
            compose_spline_generic(&outer, &inner, &f, &*k_eval)
        }
        None => {
            let inner = BSplineCurve::new(p, knots, c.points.clone()).map_err(err)?;
            compose_spline_generic(&outer, &inner, &f, &*k_eval)
        }
    }
}

/// Tessellates a B-spline surface on a (g+1)² grid of its parameter domain (de Boor at
/// each grid point; rational nets projected).
pub fn tessellate_spline(s: &SplineSurfaceNet, g: usize) -> Result<Mesh, String> {
    let err = |e: blossom::Error| e.to_string();
    let ((u0, u1), (v0, v1)) = s.domain().ok_or("the knot vectors are too short")?;
    let degrees = vec![s.degree.0, s.degree.1];
    let sk = vec![s.knots.0.clone(), s.knots.1.clone()];
    let ws = s
        .weights
        .clone()
        .unwrap_or_else(|| vec![1.0; s.points.len()]);
    let hom: Vec<Hom<DVec3>> = s
        .points
        .iter()
        .zip(&ws)
        .map(|(p, w)| Hom::new(*p, *w))
        .collect();
    let net = BSplineTensor::new(degrees, sk, hom).map_err(err)?;
    let n = g + 1;
    let mut points = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let u = u0 + (u1 - u0) * i as f64 / g as f64;
            let v = v0 + (v1 - v0) * j as f64 / g as f64;
            let h = net.eval(&[u, v]).map_err(err)?;
            points.push(if h.w != 0.0 { h.project() } else { h.wp });
        }
    }
    let normals = grid_normals(&points, n);
    Ok(Mesh {
        grid: g,
        points,
        normals,
    })
}

/// Composes curve `c` into surface `s` and measures it: Lasser's Theorem 1/3 for a Bézier
/// curve ([`compose`]), the spline composition of §V for a B-spline curve.
pub fn compose_curve(s: &SurfaceNet, c: &CurveNet) -> Result<ComposedCurve, String> {
    if let Some((p, knots)) = &c.spline {
        return compose_spline_curve(s, c, *p, knots);
    }
    let outer = surface_map(s)?;
    let inner = curve_inner(c)?;
    let t0 = Instant::now();
    let composed = compose(&outer, &inner).map_err(|e| e.to_string())?;
    let compose_ms = t0.elapsed().as_secs_f64() * 1e3;
    let kmap = c.bezier_map().map_err(|e| e.to_string())?;
    let mut samples = Vec::with_capacity(CURVE_SAMPLES + 1);
    let mut deviation: f64 = 0.0;
    for k in 0..=CURVE_SAMPLES {
        let t = k as f64 / CURVE_SAMPLES as f64;
        let p = composed.eval(&[t]).map_err(|e| e.to_string())?;
        let uv = kmap.eval(&[t]).map_err(|e| e.to_string())?;
        let q = outer.eval(&[uv.x, uv.y]).map_err(|e| e.to_string())?;
        deviation = deviation.max((p - q).length());
        samples.push(p);
    }
    Ok(ComposedCurve {
        degree: composed.degree()[0],
        points: composed.points(),
        weights: composed.weights(),
        samples,
        deviation,
        compose_ms,
        breakpoints: Vec::new(),
    })
}

/// Tessellates a two-parameter map on a (g+1)² grid: the Bernstein values of each grid
/// parameter are computed once (`bernstein_all`, Farin eq. (10)) and the net is contracted one
/// direction at a time on the homogeneous points — O(g·(l+1)(m+1) + g²(l+1)) per patch instead
/// of a de Casteljau evaluation per grid point.
pub fn tessellate(map: &TensorMap<DVec3>, g: usize) -> Mesh {
    let n = g + 1;
    let hom = map.homogeneous();
    let (l, m) = match hom.degree() {
        [l, m] => (*l, *m),
        _ => return Mesh::default(),
    };
    let pts = hom.points();
    let basis = |deg: usize| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| bernstein_all(deg, i as f64 / g as f64))
            .collect()
    };
    let (bu, bv) = (basis(l), basis(m));
    // q[a][j] = Σ_b B_b^m(v_j) · P_{a,b}
    let zero = Hom {
        wp: DVec3::ZERO,
        w: 0.0,
    };
    let mut q = vec![zero; (l + 1) * n];
    for a in 0..=l {
        for (j, bj) in bv.iter().enumerate() {
            let mut acc = zero;
            for (b, &w) in bj.iter().enumerate() {
                let p = pts[a * (m + 1) + b];
                acc.wp += p.wp * w;
                acc.w += p.w * w;
            }
            q[a * n + j] = acc;
        }
    }
    let mut points = Vec::with_capacity(n * n);
    for bi in &bu {
        for j in 0..n {
            let mut acc = zero;
            for (a, &w) in bi.iter().enumerate() {
                let p = q[a * n + j];
                acc.wp += p.wp * w;
                acc.w += p.w * w;
            }
            points.push(acc.project());
        }
    }
    let normals = grid_normals(&points, n);
    Mesh {
        grid: g,
        points,
        normals,
    }
}

fn grid_normals(points: &[DVec3], n: usize) -> Vec<DVec3> {
    let at = |i: usize, j: usize| points[i * n + j];
    let mut normals = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let du = at((i + 1).min(n - 1), j) - at(i.saturating_sub(1), j);
            let dv = at(i, (j + 1).min(n - 1)) - at(i, j.saturating_sub(1));
            let nrm = du.cross(dv);
            normals.push(if nrm.length() > 1e-14 {
                nrm.normalize()
            } else {
                DVec3::Z
            });
        }
    }
    normals
}

fn tensor_of(obj: &ObjectJson) -> Result<TensorMap<DVec3>, String> {
    let ObjectJson::Tensor(t) = obj else {
        return Err("only tensor nets can be used here".into());
    };
    let rows = rows_f64("points", &t.points, None).map_err(|e| e.0)?;
    let pts = rows
        .iter()
        .map(|r| DVec3::new(r[0], r[1], r.get(2).copied().unwrap_or(0.0)))
        .collect();
    let w = match &t.weights {
        Some(w) => Some(nums_f64("weights", w).map_err(|e| e.0)?),
        None => None,
    };
    TensorMap::new(t.degree.clone(), pts, w).map_err(|e| e.to_string())
}

/// Deforms the embedded surfaces by the lattice: exactly (composition) and approximately.
/// The exact compositions go through `deformer` (the editor's are
/// `Deformer::with_linear_maps`: each patch's composition kept as a linear map of the lattice
/// points, patches in parallel), so a drag of the lattice costs one matrix product per patch.
pub fn deform(
    lattice: &ObjectJson,
    embedded: &[ObjectJson],
    g: usize,
    deformer: &mut Deformer,
) -> Deformed {
    let mut out = Deformed::default();
    let lat = match tensor_of(lattice) {
        Ok(l) => l,
        Err(e) => {
            out.error = Some(e);
            return out;
        }
    };
    let mut maps = Vec::with_capacity(embedded.len());
    for e in embedded {
        match tensor_of(e) {
            Ok(m) => maps.push(m),
            Err(e) => {
                out.error = Some(e);
                return out;
            }
        }
    }
    let inners: Vec<InnerMap> = maps.iter().map(InnerMap::from_map).collect();
    let t0 = Instant::now();
    let composed = match deformer.compose(&lat, &inners) {
        Ok(c) => maps.into_iter().zip(c).collect::<Vec<_>>(),
        Err(e) => {
            out.error = Some(e.to_string());
            return out;
        }
    };
    out.compose_ms = t0.elapsed().as_secs_f64() * 1e3;
    for (m, c) in composed {
        out.degrees.push((c.degree()[0], c.degree()[1]));
        let exact = tessellate(&c, g);
        // The common approximation: move each control point of the embedded net by the
        // lattice, keep the net's degree.
        let moved: Vec<DVec3> = m
            .points()
            .iter()
            .map(|p| lat.eval(&[p.x, p.y, p.z]).unwrap_or(*p))
            .collect();
        let approx = TensorMap::new(m.degree().to_vec(), moved, m.weights())
            .map(|a| tessellate(&a, g))
            .unwrap_or_default();
        for (a, b) in exact.points.iter().zip(&approx.points) {
            out.approx_error = out.approx_error.max((*a - *b).length());
        }
        out.exact.push(exact);
        out.approx.push(approx);
    }
    out
}

impl Composer {
    /// Brings every entry up to date with `doc`.
    pub fn update(&mut self, doc: &Document) {
        let ns = doc.surfaces.len();
        self.surface_keys.resize(ns, None);
        self.meshes.resize(ns, Mesh::default());
        for i in 0..ns {
            let key = SurfaceKey::of(doc, i);
            if self.surface_keys[i] != key {
                self.meshes[i] = match &key {
                    Some(SurfaceKey::Bezier(s)) => surface_map(s)
                        .ok()
                        .map(|m| tessellate(&m, SURFACE_GRID))
                        .unwrap_or_default(),
                    Some(SurfaceKey::Spline(s)) => {
                        tessellate_spline(s, SURFACE_GRID).unwrap_or_default()
                    }
                    None => Mesh::default(),
                };
                self.surface_keys[i] = key;
            }
        }
        let nc = doc.curves.len();
        self.curve_keys.resize(nc, None);
        self.curves.resize(nc, Err("not composed yet".to_string()));
        for i in 0..nc {
            let surface = doc.curves[i].surface;
            let key = match (SurfaceKey::of(doc, surface), doc.curve_net(i)) {
                (Some(s), Some(c)) => Some((s, c)),
                _ => None,
            };
            if self.curve_keys[i] != key || key.is_none() {
                self.curves[i] = match &key {
                    Some((SurfaceKey::Bezier(s), c)) => compose_curve(s, c),
                    Some((SurfaceKey::Spline(s), c)) => compose_on_spline_surface(s, c),
                    None => Err(
                        "the editor composes curves on Bézier and B-spline tensor surfaces"
                            .to_string(),
                    ),
                };
                self.curve_keys[i] = key;
            }
        }
        let nv = doc.volumes.len();
        self.volume_keys.resize(nv, None);
        self.deformed.resize(nv, Deformed::default());
        self.deformers.resize_with(nv, Deformer::with_linear_maps);
        for i in 0..nv {
            let v = &doc.volumes[i];
            let key = Some((v.lattice.clone(), v.embedded.clone()));
            if self.volume_keys[i] != key {
                self.deformed[i] = deform(&v.lattice, &v.embedded, 10, &mut self.deformers[i]);
                self.volume_keys[i] = key;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_composes_to_degree_18_on_the_surface() {
        let doc = Document::default_scene();
        let mut c = Composer::default();
        c.update(&doc);
        let k = c.curves[0].as_ref().unwrap();
        assert_eq!(k.degree, 18);
        assert_eq!(k.points.len(), 19);
        // The composition is exact: C(t) = F(K(t)) to rounding.
        assert!(k.deviation < 1e-12, "deviation {}", k.deviation);
        // Endpoints: C(0) = F(K(0)), independently from the surface net by de Casteljau.
        let s = doc.surface_net(0).unwrap();
        let f = surface_map(&s).unwrap();
        let k0 = doc.curve_net(0).unwrap().points[0];
        assert!((k.points[0] - f.eval(&[k0.x, k0.y]).unwrap()).length() < 1e-14);
        assert_eq!(c.meshes[0].points.len(), (SURFACE_GRID + 1).pow(2));
    }

    #[test]
    fn tessellation_matches_pointwise_evaluation() {
        // Rational bicubic × biquadratic net: grid points against TensorMap::eval (de Casteljau).
        let pts: Vec<DVec3> = (0..12)
            .map(|k| DVec3::new((k / 3) as f64, (k % 3) as f64, ((k * 7) % 5) as f64 * 0.3))
            .collect();
        let w: Vec<f64> = (0..12).map(|k| 1.0 + 0.2 * (k % 4) as f64).collect();
        let map = TensorMap::new(vec![3, 2], pts, Some(w)).unwrap();
        let g = 7;
        let mesh = tessellate(&map, g);
        for i in 0..=g {
            for j in 0..=g {
                let e = map
                    .eval(&[i as f64 / g as f64, j as f64 / g as f64])
                    .unwrap();
                assert!((mesh.points[i * (g + 1) + j] - e).length() < 1e-12);
            }
        }
    }

    #[test]
    fn bspline_domain_curves_compose_by_the_spline_path() {
        let doc = Document::default_scene();
        let s = doc.surface_net(0).unwrap();
        let pts = vec![
            DVec2::new(0.1, 0.1),
            DVec2::new(0.2, 0.8),
            DVec2::new(0.5, 0.3),
            DVec2::new(0.8, 0.9),
            DVec2::new(0.9, 0.2),
        ];
        // Cubic with one interior knot at 1/2: two pieces, C² at the knot.
        let c = CurveNet {
            points: pts.clone(),
            weights: None,
            spline: Some((3, crate::document::uniform_clamped_knots(3, 5))),
        };
        let k = compose_curve(&s, &c).unwrap();
        assert_eq!(k.degree, 18, "(3 + 3)·3");
        assert!(k.deviation < 1e-12, "{}", k.deviation);
        // The domain curve's interior knot stays a breakpoint of the composed spline.
        let inner: Vec<&BreakMark> = k.breakpoints.iter().filter(|b| b.inner_knot).collect();
        assert_eq!(inner.len(), 1);
        assert!((inner[0].t - 0.5).abs() < 1e-12);
        // Rational: weights on the curve and on the surface.
        let rc = CurveNet {
            weights: Some(vec![1.0, 2.0, 0.5, 1.0, 1.5]),
            ..c.clone()
        };
        let k = compose_curve(&s, &rc).unwrap();
        assert!(k.deviation < 1e-12, "{}", k.deviation);
        let mut rs = s.clone();
        rs.weights = Some((0..16).map(|i| 1.0 + 0.1 * i as f64).collect());
        let k = compose_curve(&rs, &rc).unwrap();
        assert!(k.deviation < 1e-12, "{}", k.deviation);
        assert!(k.weights.is_some());
    }
}
