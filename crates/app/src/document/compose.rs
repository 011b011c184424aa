//! The compositions of a document's domain curves with its surfaces, measured: one home
//! for the editor (`picture::derived`, which caches them) and the headless renderer
//! (`picture::scene`).
//!
//! * a Bézier domain curve on a Bézier surface: Lasser 1991, Theorem 1/3
//!   ([`blossom::compose::compose`]);
//! * a B-spline domain curve, or any curve on a B-spline surface: Lasser §V, Theorems 5–6
//!   ([`compose_bspline_curve`]) — the curve is split where it crosses the surface's knot
//!   lines, each piece composed exactly, and the minimal B-spline reassembled with the
//!   continuity attained at each breakpoint; rational nets through the homogeneous form
//!   (Lasser §IV).
//!
//! Each result carries its largest deviation from F(K(t)) with F and K evaluated separately
//! (de Casteljau or de Boor), so the exactness is visible in the status bar.

use super::{CurveNet, SplineSurfaceNet, SurfaceNet};
use blossom::compose::{InnerMap, compose};
use blossom::glam::{DVec2, DVec3};
use blossom::spline::compose::{MaybeHom, bezier_as_bspline};
use blossom::spline::{BSplineCurve, BSplineTensor, SplineComposeOptions, compose_bspline_curve};
use blossom::tensor::{TensorMap, TensorNet};
use web_time::Instant;

/// Parameter samples used to measure the deviation |C(t) − F(K(t))| and to draw curves.
pub const CURVE_SAMPLES: usize = 200;

/// A composed curve C = F∘K.
#[derive(Debug, Clone, PartialEq)]
pub struct ComposedCurve {
    /// Its degree (l + m)·N.
    pub degree: usize,
    /// Its control points.
    pub points: Vec<DVec3>,
    /// Its weights (rational surface or curve).
    pub weights: Option<Vec<f64>>,
    /// Its full knot vector (`points` + `degree` + 1 knots): the composed B-spline's knots
    /// (Lasser §V, Theorem 6), or (0^{D+1}, 1^{D+1}) for a Bézier curve of degree D.
    pub knots: Vec<f64>,
    /// C(t) at equally spaced t: `CURVE_SAMPLES + 1` of them for a Bézier curve,
    /// [`spline_samples`] + 1 for a spline.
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
/// Samples of a composed spline of degree `degree` with `breakpoints` knots: as many per
/// piece as a Bézier curve of that degree is drawn with
/// ([`blossom_render::display_list::segments_for_degree`]), at least [`CURVE_SAMPLES`], at
/// most 4096.
pub fn spline_samples(degree: usize, breakpoints: usize) -> usize {
    (blossom_render::display_list::segments_for_degree(degree) * (1 + breakpoints))
        .clamp(CURVE_SAMPLES, 4096)
}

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
    let n = spline_samples(sp.degree(), part.breakpoints.len());
    let mut samples = Vec::with_capacity(n + 1);
    let mut deviation: f64 = 0.0;
    for i in 0..=n {
        let t = a + (b - a) * i as f64 / n as f64;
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
        knots: sp.knots().to_vec(),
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
    let outer = s.homogeneous().map_err(err)?;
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
    let degree = composed.degree()[0];
    let mut knots = vec![0.0; degree + 1];
    knots.extend(vec![1.0; degree + 1]);
    Ok(ComposedCurve {
        degree,
        knots,
        points: composed.points(),
        weights: composed.weights(),
        samples,
        deviation,
        compose_ms,
        breakpoints: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Document;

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
        assert_eq!(k.knots.len(), k.points.len() + k.degree + 1);
        assert_eq!(
            k.knots[k.degree + 1..k.knots.len() - k.degree - 1].len(),
            k.points.len() - k.degree - 1
        );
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
