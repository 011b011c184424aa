//! B-spline curves and K-parameter tensor-product B-splines, polynomial and rational
//! (Lasser 1991, §V.2, the setting of Theorem 6).
//!
//! A B-spline curve of degree p with knots t_0 ≤ … ≤ t_{n+p} and control points d_0, …, d_{n−1}
//! is X(t) = Σ d_i N_i^p(t) on the domain [t_p, t_n]. Knot multiplicities are at most p + 1
//! at the ends and at most p in the interior of the domain (the curve is continuous); the
//! continuity at an interior knot of multiplicity μ is (at least) C^{p−μ}.
//! Rational B-splines are the same algorithms run on homogeneous points [`Hom`] followed by
//! a projection ([`to_homogeneous`], [`Hom::project`]); knot removal then measures errors in
//! homogeneous space.
//!
//! Implemented (all by blossoming/affine combinations, no basis-matrix solves):
//!
//! * evaluation by de Boor's algorithm;
//! * derivatives: the hodograph has degree p − 1 and points p (d_{i+1} − d_i)/(t_{i+p+1} − t_{i+1});
//! * knot insertion (Boehm): d'_i = α_i d_i + (1 − α_i) d_{i−1}, α_i = (u − t_i)/(t_{i+p} − t_i);
//! * Bézier extraction: insert every distinct domain knot to multiplicity p, then each nonempty
//!   span owns p + 1 consecutive points, its Bézier points ([`BSplineCurve::to_bezier`]);
//! * knot removal to a tolerance (Tiller's scheme): removing one occurrence of u inverts one
//!   insertion; the p − s unknown points are solved from both ends, and the one equation left
//!   over is the residual. Since the old curve equals the new one plus (residual) · N_i, the
//!   residual bounds the distance between the curves, so a removal is accepted iff
//!   residual ≤ tol;
//! * continuity at each knot: the nominal p − μ and the continuity actually present (measured
//!   on the Bézier pieces, [`super::bezier_spline::BezierSpline::measured_continuity`]).
//!
//! The tensor-product B-spline ([`BSplineTensor`]) of degrees (p_1, …, p_K) stores its points
//! row-major, the last parameter fastest (docs/FORMATS.md §3.1); every operation along direction k is
//! the curve operation applied to each column of the net in that direction.

use crate::point::{Hom, Point};
use crate::spline::bezier_spline::{BezierSpline, DEFAULT_JOIN_TOL};
use crate::{Error, Result};

// ---------------------------------------------------------------------------------------------
// Algorithms on (degree, knots, points) slices, shared by curves and tensor nets.

/// The knot span index k ∈ [p, n − 1] with t_k ≤ t < t_{k+1} (the last nonempty span for t at
/// or beyond the right end, the first for t before the left end).
pub fn find_span(p: usize, knots: &[f64], npts: usize, t: f64) -> usize {
    let hi = npts - 1;
    if t >= knots[npts] {
        let mut k = hi;
        while k > p && knots[k] >= knots[k + 1] {
            k -= 1;
        }
        return k;
    }
    if t < knots[p] {
        let mut k = p;
        while k < hi && knots[k] >= knots[k + 1] {
            k += 1;
        }
        return k;
    }
    // Last k with knots[k] ≤ t, within [p, hi].
    let k = knots.partition_point(|&u| u <= t) - 1;
    k.clamp(p, hi)
}

/// De Boor's algorithm: X(t) for degree p, the given knots and points.
pub fn de_boor<P: Point>(p: usize, knots: &[f64], pts: &[P], t: f64) -> P {
    let k = find_span(p, knots, pts.len(), t);
    let mut d: Vec<P> = pts[k - p..=k].to_vec();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let lo = knots[j + k - p];
            let hi = knots[j + 1 + k - r];
            let a = (t - lo) / (hi - lo);
            d[j] = P::lerp(d[j - 1], d[j], a);
        }
    }
    d[p]
}

/// Control points of the derivative (degree p − 1, knots without the first and last):
/// p (d_{i+1} − d_i)/(t_{i+p+1} − t_{i+1}); a zero denominator gives a zero point (its basis
/// function vanishes).
pub fn derivative_points<P: Point>(p: usize, knots: &[f64], pts: &[P]) -> Vec<P> {
    (0..pts.len() - 1)
        .map(|i| {
            let h = knots[i + p + 1] - knots[i + 1];
            if h > 0.0 {
                (pts[i + 1] - pts[i]) * (p as f64 / h)
            } else {
                P::zero()
            }
        })
        .collect()
}

/// One knot insertion of u (Boehm), in place; `u` must satisfy t_p ≤ u ≤ t_n. With k the
/// span, the new points are P_0 … P_{k−p}, then α_i P_i + (1 − α_i) P_{i−1} for
/// i = k − p + 1 … k with α_i = (u − t_i)/(t_{i+p} − t_i), then P_k … P_n: they are written
/// from the top down, so every P_{i−1} is still the old one when it is read.
fn insert_once<P: Point>(p: usize, knots: &mut Vec<f64>, pts: &mut Vec<P>, u: f64) {
    let (k, alphas) = insertion(p, knots, pts.len(), u);
    insert_points(p, pts, k, &alphas);
    knots.insert(k + 1, u);
}

/// The span k and the α_{k−p+1} … α_k of inserting u once into `knots` (with `npts` points).
fn insertion(p: usize, knots: &[f64], npts: usize, u: f64) -> (usize, Vec<f64>) {
    // Any nonempty span with t_k ≤ u ≤ t_{k+1} works (at t_{k+1} the α's reach 1).
    let k = find_span(p, knots, npts, u);
    let alphas = (k - p + 1..=k)
        .map(|i| (u - knots[i]) / (knots[i + p] - knots[i]))
        .collect();
    (k, alphas)
}

/// The points of one insertion at span k with the α's of [`insertion`], in place.
fn insert_points<P: Point>(p: usize, pts: &mut Vec<P>, k: usize, alphas: &[f64]) {
    pts.insert(k, pts[k]);
    for (i, &a) in (k - p + 1..k + 1).zip(alphas).rev() {
        pts[i] = pts[i] * a + pts[i - 1] * (1.0 - a);
    }
}

/// Bézier extraction of a B-spline of degree p over one knot vector, planned once and
/// applied to any number of point columns (every column of a tensor-product net shares the
/// knots, hence the spans and the α's): each interior knot u of multiplicity m is inserted
/// p − m times ([`insert_once`]'s formulas, in the same order), after which every nonempty
/// span [t_k, t_{k+1}] carries the Bézier points P_{k−p} … P_k of its piece.
struct Extraction {
    p: usize,
    /// Per insertion: the span k and α_{k−p+1} … α_k.
    steps: Vec<(usize, Vec<f64>)>,
    /// The span index k of each piece after the insertions.
    spans: Vec<usize>,
    breaks: Vec<f64>,
    continuity: Vec<usize>,
}

impl Extraction {
    fn new(p: usize, knots: &[f64], npts: usize) -> Self {
        let (a, b) = (knots[p], knots[npts]);
        let distinct: Vec<(f64, usize)> = multiplicities(knots)
            .into_iter()
            .filter(|&(u, _)| u >= a && u <= b)
            .collect();
        let mut kn = knots.to_vec();
        let mut n = npts;
        let mut steps = Vec::new();
        for &(u, m) in &distinct {
            for _ in m..p {
                let (k, alphas) = insertion(p, &kn, n, u);
                steps.push((k, alphas));
                kn.insert(k + 1, u);
                n += 1;
            }
        }
        let mut breaks = Vec::new();
        let mut spans = Vec::new();
        for k in p..n {
            if kn[k + 1] > kn[k] {
                if breaks.is_empty() {
                    breaks.push(kn[k]);
                }
                breaks.push(kn[k + 1]);
                spans.push(k);
            }
        }
        let continuity = distinct[1..distinct.len() - 1]
            .iter()
            .map(|&(_, m)| p - m)
            .collect();
        Extraction {
            p,
            steps,
            spans,
            breaks,
            continuity,
        }
    }

    /// The Bézier points of one column, piece after piece ((p + 1) per piece); `pts` is
    /// used as the work space.
    fn apply<P: Point>(&self, pts: &mut Vec<P>, out: &mut Vec<P>) {
        let p = self.p;
        for (k, alphas) in &self.steps {
            insert_points(p, pts, *k, alphas);
        }
        for &k in &self.spans {
            out.extend_from_slice(&pts[k - p..=k]);
        }
    }
}

/// The alphas of one removal: for i ∈ [r−p, r−s], α_i = (u − t'_i)/(t'_{i+p} − t'_i) with t'
/// the knots without index r.
fn removal_alphas(p: usize, knots: &[f64], r: usize, s: usize) -> Vec<f64> {
    let kp = |j: usize| if j < r { knots[j] } else { knots[j + 1] };
    let u = knots[r];
    (r - p..=r - s)
        .map(|i| (u - kp(i)) / (kp(i + p) - kp(i)))
        .collect()
}

/// One removal of the knot t_r (its last occurrence; multiplicity s): the new points and the
/// residual (the distance bound between the old and the new curve).
fn remove_once<P: Point>(p: usize, knots: &[f64], pts: &[P], r: usize, s: usize) -> (Vec<P>, f64) {
    let al = removal_alphas(p, knots, r, s);
    let a = |i: usize| al[i - (r - p)];
    let nu = p - s; // unknowns Q_{r−p} … Q_{r−s−1}
    let h = nu / 2;
    let mut q: Vec<P> = Vec::with_capacity(pts.len() - 1);
    q.extend_from_slice(&pts[..r - p]); // Q_j = P_j, j ≤ r−p−1
    // Forward: Q_i = (P_i − (1 − α_i) Q_{i−1}) / α_i, i = r−p … r−p+h−1.
    for i in r - p..r - p + h {
        let prev = q[i - 1];
        q.push((pts[i] - prev * (1.0 - a(i))) * (1.0 / a(i)));
    }
    // Backward: Q_{i−1} = (P_i − α_i Q_i) / (1 − α_i), i = r−s … r−p+h+1, from Q_{r−s} = P_{r−s+1}.
    let mut back: Vec<P> = vec![pts[r - s + 1]]; // Q_{r−s}
    let mut i = r - s;
    while i > r - p + h {
        let qi = *back.last().unwrap_or(&pts[r - s + 1]);
        back.push((pts[i] - qi * a(i)) * (1.0 / (1.0 - a(i))));
        i -= 1;
    }
    // back = [Q_{r−s}, Q_{r−s−1}, …, Q_{r−p+h}]
    let i = r - p + h;
    let qi = *back.last().unwrap_or(&pts[r - s + 1]);
    let qim1 = if h == 0 { pts[r - p - 1] } else { q[i - 1] };
    let residual = (pts[i] - (qi * a(i) + qim1 * (1.0 - a(i)))).norm();
    back.reverse();
    q.extend(back); // Q_{r−p+h} … Q_{r−s}
    q.extend_from_slice(&pts[r - s + 2..]); // Q_j = P_{j+1}, j ≥ r−s+1
    (q, residual)
}

/// Checks a knot vector for degree p and `npts` points; `what` names the direction.
pub fn check_knots(what: &str, p: usize, knots: &[f64], npts: usize) -> Result<()> {
    if p == 0 {
        return Err(Error::Invalid(format!(
            "{what}: B-splines of degree 0 are not continuous; degree ≥ 1 is required"
        )));
    }
    crate::bernstein::check_degree(&format!("{what} degree"), p)?;
    if npts < p + 1 {
        return Err(Error::Invalid(format!(
            "{what}: degree {p} needs at least {} control points, got {npts}",
            p + 1
        )));
    }
    if knots.len() != npts + p + 1 {
        return Err(Error::count(
            format!("{what}: knots (points + degree + 1)"),
            npts + p + 1,
            knots.len(),
        ));
    }
    crate::error::check_finite(&format!("{what} knots"), knots.iter().copied())?;
    if let Some(i) = (1..knots.len()).find(|&i| knots[i] < knots[i - 1]) {
        return Err(Error::Invalid(format!(
            "{what}: knots must not decrease (knot {i} = {} < {})",
            knots[i],
            knots[i - 1]
        )));
    }
    let (a, b) = (knots[p], knots[npts]);
    if a >= b {
        return Err(Error::Invalid(format!(
            "{what}: empty domain [t_p, t_n] = [{a}, {b}]"
        )));
    }
    for (u, m) in multiplicities(knots) {
        let interior = u > a && u < b;
        if m > p + 1 || (interior && m > p) {
            return Err(Error::Invalid(format!(
                "{what}: knot {u} has multiplicity {m}; at most {} allowed{}",
                if interior { p } else { p + 1 },
                if interior {
                    " inside the domain (the curve must be continuous)"
                } else {
                    ""
                }
            )));
        }
    }
    Ok(())
}

/// The distinct knot values with their multiplicities.
pub fn multiplicities(knots: &[f64]) -> Vec<(f64, usize)> {
    let mut out: Vec<(f64, usize)> = Vec::new();
    for &u in knots {
        match out.last_mut() {
            Some((v, m)) if *v == u => *m += 1,
            _ => out.push((u, 1)),
        }
    }
    out
}

/// The homogeneous points (w_i d_i, w_i) of a rational object, checking positive weights.
pub fn to_homogeneous<P: Point>(points: &[P], weights: &[f64]) -> Result<Vec<Hom<P>>> {
    if points.len() != weights.len() {
        return Err(Error::count("weights", points.len(), weights.len()));
    }
    crate::error::check_finite("weights", weights.iter().copied())?;
    if let Some(i) = weights.iter().position(|&w| w <= 0.0) {
        return Err(Error::Weight(format!(
            "weight {i} is {}; weights must be positive",
            weights[i]
        )));
    }
    Ok(points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| Hom::new(p, w))
        .collect())
}

// ---------------------------------------------------------------------------------------------

/// The continuity bookkeeping of one distinct interior knot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnotContinuity {
    /// The knot value.
    pub t: f64,
    /// Its multiplicity μ.
    pub multiplicity: usize,
    /// The continuity p − μ the knot vector guarantees.
    pub nominal: usize,
    /// The continuity the control points actually give (≥ nominal up to rounding).
    pub measured: usize,
}

/// A polynomial B-spline curve (rational: use `P = Hom<Q>`).
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineCurve<P> {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<P>,
}

impl<P: Point> BSplineCurve<P> {
    /// A curve of degree p ≥ 1 from `points.len() + p + 1` non-decreasing finite knots and
    /// finite points (multiplicities: ≤ p inside the domain, ≤ p + 1 elsewhere).
    pub fn new(degree: usize, knots: Vec<f64>, points: Vec<P>) -> Result<Self> {
        check_knots("B-spline curve", degree, &knots, points.len())?;
        if let Some(i) = points.iter().position(|q| !q.is_finite_point()) {
            return Err(Error::NonFinite(format!("control point {i}")));
        }
        Ok(BSplineCurve {
            degree,
            knots,
            points,
        })
    }

    /// The degree p.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// The knots t_0, …, t_{n+p}.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
    /// The control points d_0, …, d_{n−1}.
    pub fn points(&self) -> &[P] {
        &self.points
    }
    /// The domain [t_p, t_n].
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.points.len()])
    }

    /// X(t) by de Boor's algorithm (outside the domain: the end polynomials continued).
    pub fn eval(&self, t: f64) -> P {
        de_boor(self.degree, &self.knots, &self.points, t)
    }

    /// The derivative curve X' (degree p − 1; a degree-1 curve gives a piecewise constant
    /// B-spline of degree 0, which [`Self::eval`] still evaluates).
    pub fn derivative(&self) -> BSplineCurve<P> {
        BSplineCurve {
            degree: self.degree - 1,
            knots: self.knots[1..self.knots.len() - 1].to_vec(),
            points: derivative_points(self.degree, &self.knots, &self.points),
        }
    }

    /// The r-th derivative at t (right-sided at knots).
    pub fn derivative_at(&self, t: f64, r: usize) -> P {
        if r > self.degree {
            return P::zero();
        }
        let (mut p, mut kn, mut pts) = (self.degree, self.knots.clone(), self.points.clone());
        for _ in 0..r {
            pts = derivative_points(p, &kn, &pts);
            kn = kn[1..kn.len() - 1].to_vec();
            p -= 1;
        }
        if p == 0 {
            let k = find_span(0, &kn, pts.len(), t);
            return pts[k];
        }
        de_boor(p, &kn, &pts, t)
    }

    /// The multiplicity of the value u among the knots.
    pub fn multiplicity(&self, u: f64) -> usize {
        self.knots.iter().filter(|&&x| x == u).count()
    }

    /// Inserts u `times` times (Boehm); u must lie in the domain and the multiplicity may not
    /// exceed p (interior) or p + 1 (domain ends).
    pub fn insert_knot(&self, u: f64, times: usize) -> Result<BSplineCurve<P>> {
        let (kn, pts) = insert_checked(
            "B-spline curve",
            self.degree,
            &self.knots,
            &self.points,
            u,
            times,
        )?;
        Ok(BSplineCurve {
            degree: self.degree,
            knots: kn,
            points: pts,
        })
    }

    /// Removes the interior knot u up to `times` times, stopping at the first removal whose
    /// residual (a bound on the distance between the curves) exceeds `tol`. Returns the curve
    /// and the number of removals done.
    pub fn remove_knot(&self, u: f64, times: usize, tol: f64) -> Result<(BSplineCurve<P>, usize)> {
        let (kn, cols, done) = remove_columns(
            "B-spline curve",
            self.degree,
            &self.knots,
            vec![self.points.clone()],
            u,
            times,
            tol,
        )?;
        let pts = cols.into_iter().next().unwrap_or_default();
        Ok((
            BSplineCurve {
                degree: self.degree,
                knots: kn,
                points: pts,
            },
            done,
        ))
    }

    /// Removes every interior knot as often as `tol` allows (the minimal representation within
    /// `tol`).
    pub fn remove_all_knots(&self, tol: f64) -> BSplineCurve<P> {
        let mut c = self.clone();
        let (a, b) = c.domain();
        let inner: Vec<f64> = multiplicities(&c.knots)
            .into_iter()
            .map(|(u, _)| u)
            .filter(|&u| u > a && u < b)
            .collect();
        for u in inner {
            if let Ok((c2, _)) = c.remove_knot(u, usize::MAX, tol) {
                c = c2;
            }
        }
        c
    }

    /// Bézier extraction: the same curve as a Bézier spline over the distinct domain knots,
    /// with stated continuity p − μ at each interior knot.
    pub fn to_bezier(&self) -> BezierSpline<P> {
        let p = self.degree;
        let plan = Extraction::new(p, &self.knots, self.points.len());
        let mut flat = Vec::with_capacity(plan.spans.len() * (p + 1));
        plan.apply(&mut self.points.clone(), &mut flat);
        let pieces = flat.chunks(p + 1).map(<[P]>::to_vec).collect();
        // Every invariant of `BezierSpline::new` holds by construction.
        BezierSpline::new(p, plan.breaks, pieces, plan.continuity).expect("Bézier extraction")
    }

    /// Nominal and measured continuity at each distinct interior knot (`tol` relative to the
    /// size of the control points).
    pub fn knot_continuity(&self, tol: f64) -> Vec<KnotContinuity> {
        let bz = self.to_bezier();
        let measured = bz.measured_continuity(tol);
        bz.breaks()[1..bz.breaks().len() - 1]
            .iter()
            .zip(bz.continuity())
            .zip(measured)
            .map(|((&t, &nominal), measured)| KnotContinuity {
                t,
                multiplicity: self.degree - nominal,
                nominal,
                measured,
            })
            .collect()
    }
}

impl<P: Point> BSplineCurve<Hom<P>> {
    /// A rational B-spline from Euclidean points and positive weights, in homogeneous form.
    pub fn rational(degree: usize, knots: Vec<f64>, points: &[P], weights: &[f64]) -> Result<Self> {
        BSplineCurve::new(degree, knots, to_homogeneous(points, weights)?)
    }
    /// The rational curve's point at t (homogeneous de Boor, then projection).
    pub fn eval_projected(&self, t: f64) -> P {
        self.eval(t).project()
    }
}

/// Checked repeated insertion on slices.
fn insert_checked<P: Point>(
    what: &str,
    p: usize,
    knots: &[f64],
    pts: &[P],
    u: f64,
    times: usize,
) -> Result<(Vec<f64>, Vec<P>)> {
    let (a, b) = (knots[p], knots[pts.len()]);
    if !(u >= a && u <= b) {
        return Err(Error::OutOfDomain(format!(
            "{what}: knot {u} outside the domain [{a}, {b}]"
        )));
    }
    let m = knots.iter().filter(|&&x| x == u).count();
    let cap = if u > a && u < b { p } else { p + 1 };
    if m + times > cap {
        return Err(Error::Invalid(format!(
            "{what}: inserting {u} {times} times gives multiplicity {} > {cap}",
            m + times
        )));
    }
    let (mut kn, mut q) = (knots.to_vec(), pts.to_vec());
    for _ in 0..times {
        insert_once(p, &mut kn, &mut q, u);
    }
    Ok((kn, q))
}

/// Removes u up to `times` times from every column at once (same knots), accepting a removal
/// while the largest residual is ≤ tol.
fn remove_columns<P: Point>(
    what: &str,
    p: usize,
    knots: &[f64],
    mut cols: Vec<Vec<P>>,
    u: f64,
    times: usize,
    tol: f64,
) -> Result<(Vec<f64>, Vec<Vec<P>>, usize)> {
    let npts = cols.first().map_or(0, Vec::len);
    let (a, b) = (knots[p], knots[npts]);
    if !(u > a && u < b) {
        return Err(Error::OutOfDomain(format!(
            "{what}: only interior knots can be removed; {u} is not inside ({a}, {b})"
        )));
    }
    let mut kn = knots.to_vec();
    let mut done = 0;
    while done < times {
        let s = kn.iter().filter(|&&x| x == u).count();
        if s == 0 {
            if done == 0 {
                return Err(Error::Invalid(format!("{what}: {u} is not a knot")));
            }
            break;
        }
        let r = kn.partition_point(|&x| x <= u) - 1;
        let mut worst: f64 = 0.0;
        let mut next = Vec::with_capacity(cols.len());
        for c in &cols {
            let (q, res) = remove_once(p, &kn, c, r, s);
            worst = worst.max(res);
            next.push(q);
        }
        if worst.is_nan() || worst > tol {
            break;
        }
        cols = next;
        kn.remove(r);
        done += 1;
    }
    Ok((kn, cols, done))
}

// ---------------------------------------------------------------------------------------------

/// A K-parameter tensor-product B-spline (rational: `P = Hom<Q>`), points row-major with the
/// last parameter fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineTensor<P> {
    degrees: Vec<usize>,
    knots: Vec<Vec<f64>>,
    points: Vec<P>,
}

/// The Bézier pieces of a tensor-product B-spline: one TP Bézier net per nonempty cell.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCells<P> {
    /// The degree per direction.
    pub degrees: Vec<usize>,
    /// The distinct domain knots per direction (cell boundaries).
    pub breaks: Vec<Vec<f64>>,
    /// Nominal continuity p_k − μ at each interior break, per direction.
    pub continuity: Vec<Vec<usize>>,
    /// The cell nets, row-major over the cell index (last direction fastest); each net is
    /// row-major with Π (p_k + 1) points.
    pub cells: Vec<Vec<P>>,
}

impl<P> BezierCells<P> {
    /// The number of cells per direction.
    pub fn shape(&self) -> Vec<usize> {
        self.breaks.iter().map(|b| b.len() - 1).collect()
    }
    /// The flat index of the cell with per-direction indices `idx`.
    pub fn index(&self, idx: &[usize]) -> usize {
        idx.iter()
            .zip(self.shape())
            .fold(0, |acc, (&i, n)| acc * n + i)
    }
    /// The per-direction indices of the cell with flat index `flat` (the inverse of
    /// [`Self::index`]).
    pub fn unindex(&self, flat: usize) -> Vec<usize> {
        let shape = self.shape();
        let mut rem = flat;
        let mut idx = vec![0usize; shape.len()];
        for d in (0..shape.len()).rev() {
            idx[d] = rem % shape[d];
            rem /= shape[d];
        }
        idx
    }
    /// The cell (per-direction indices) containing the parameter point `x` (clamped to the
    /// domain; right-continuous).
    pub fn locate(&self, x: &[f64]) -> Vec<usize> {
        self.breaks
            .iter()
            .zip(x)
            .map(|(b, &v)| b[1..b.len() - 1].partition_point(|&y| y <= v))
            .collect()
    }
}

/// Visits the columns of a row-major net along direction d: calls `f` with each column and
/// collects the results (which must all have the same length) into a net with the new size.
fn map_columns<P: Point>(
    points: &[P],
    dims: &[usize],
    d: usize,
    mut f: impl FnMut(&[P]) -> Vec<P>,
) -> (Vec<P>, usize) {
    let before: usize = dims[..d].iter().product();
    let after: usize = dims[d + 1..].iter().product();
    let n = dims[d];
    let mut results: Vec<Vec<P>> = Vec::with_capacity(before * after);
    let mut col = Vec::with_capacity(n);
    for o in 0..before {
        for i in 0..after {
            col.clear();
            col.extend((0..n).map(|j| points[(o * n + j) * after + i]));
            results.push(f(&col));
        }
    }
    let m = results.first().map_or(0, Vec::len);
    let mut out = vec![P::zero(); before * m * after];
    for o in 0..before {
        for i in 0..after {
            let r = &results[o * after + i];
            for j in 0..m {
                out[(o * m + j) * after + i] = r[j];
            }
        }
    }
    (out, m)
}

/// The columns of a net along direction d.
fn columns<P: Point>(points: &[P], dims: &[usize], d: usize) -> Vec<Vec<P>> {
    let mut cols = Vec::new();
    map_columns(points, dims, d, |c| {
        cols.push(c.to_vec());
        vec![]
    });
    cols
}

/// The net assembled from columns along direction d (inverse of [`columns`]).
fn from_columns<P: Point>(cols: &[Vec<P>], dims: &[usize], d: usize) -> Vec<P> {
    let mut it = cols.iter();
    let mut dims0 = dims.to_vec();
    dims0[d] = 1;
    let dummy = vec![P::zero(); dims0.iter().product()];
    map_columns(&dummy, &dims0, d, |_| {
        it.next().cloned().unwrap_or_default()
    })
    .0
}

impl<P: Point> BSplineTensor<P> {
    /// A TP B-spline from degrees, one knot vector per direction and Π n_k points.
    pub fn new(degrees: Vec<usize>, knots: Vec<Vec<f64>>, points: Vec<P>) -> Result<Self> {
        if degrees.is_empty() {
            return Err(Error::Invalid(
                "a B-spline needs at least one parameter".into(),
            ));
        }
        if knots.len() != degrees.len() {
            return Err(Error::count(
                "knot vectors (one per direction)",
                degrees.len(),
                knots.len(),
            ));
        }
        let mut total = 1usize;
        for (k, (&p, kn)) in degrees.iter().zip(&knots).enumerate() {
            let n = kn.len().saturating_sub(p + 1);
            check_knots(&format!("B-spline direction {k}"), p, kn, n)?;
            total = total
                .checked_mul(n)
                .ok_or_else(|| Error::too_large("control net size", usize::MAX, usize::MAX))?;
        }
        if points.len() != total {
            return Err(Error::count("B-spline control points", total, points.len()));
        }
        if let Some(i) = points.iter().position(|q| !q.is_finite_point()) {
            return Err(Error::NonFinite(format!("control point {i}")));
        }
        Ok(BSplineTensor {
            degrees,
            knots,
            points,
        })
    }

    /// A curve as a 1-parameter tensor B-spline.
    pub fn from_curve(c: &BSplineCurve<P>) -> Self {
        BSplineTensor {
            degrees: vec![c.degree],
            knots: vec![c.knots.clone()],
            points: c.points.clone(),
        }
    }

    /// The number of parameters K.
    pub fn params(&self) -> usize {
        self.degrees.len()
    }
    /// The degrees.
    pub fn degrees(&self) -> &[usize] {
        &self.degrees
    }
    /// The knot vectors.
    pub fn knots(&self) -> &[Vec<f64>] {
        &self.knots
    }
    /// The control points (row-major).
    pub fn points(&self) -> &[P] {
        &self.points
    }
    /// The number of control points per direction.
    pub fn dims(&self) -> Vec<usize> {
        self.knots
            .iter()
            .zip(&self.degrees)
            .map(|(k, p)| k.len() - p - 1)
            .collect()
    }
    /// The domain per direction.
    pub fn domain(&self) -> Vec<(f64, f64)> {
        self.knots
            .iter()
            .zip(self.dims())
            .zip(&self.degrees)
            .map(|((k, n), &p)| (k[p], k[n]))
            .collect()
    }

    /// The point at the parameter `x` (K values): de Boor along the last direction, then the
    /// next, … (tensor-product evaluation).
    pub fn eval(&self, x: &[f64]) -> Result<P> {
        if x.len() != self.params() {
            return Err(Error::count("parameters", self.params(), x.len()));
        }
        let mut pts = self.points.clone();
        let mut dims = self.dims();
        for d in (0..self.params()).rev() {
            let (p, kn) = (self.degrees[d], &self.knots[d]);
            let (next, _) = map_columns(&pts, &dims, d, |c| vec![de_boor(p, kn, c, x[d])]);
            pts = next;
            dims[d] = 1;
        }
        Ok(pts[0])
    }

    /// The partial derivative ∂/∂x_d as a TP B-spline (degree p_d − 1 in direction d; for
    /// p_d = 1 the result is piecewise constant in d and only [`Self::eval`]-able where that
    /// makes sense — use [`Self::partial_at`]).
    pub fn partial_at(&self, x: &[f64], orders: &[usize]) -> Result<P> {
        if x.len() != self.params() || orders.len() != self.params() {
            return Err(Error::count("parameters", self.params(), x.len()));
        }
        let mut pts = self.points.clone();
        let mut dims = self.dims();
        for d in (0..self.params()).rev() {
            let (p, kn) = (self.degrees[d], &self.knots[d]);
            let r = orders[d];
            let (next, _) = map_columns(&pts, &dims, d, |c| {
                let curve = BSplineCurve {
                    degree: p,
                    knots: kn.clone(),
                    points: c.to_vec(),
                };
                vec![curve.derivative_at(x[d], r)]
            });
            pts = next;
            dims[d] = 1;
        }
        Ok(pts[0])
    }

    /// Inserts u `times` times into the knots of direction d.
    pub fn insert_knot(&self, d: usize, u: f64, times: usize) -> Result<BSplineTensor<P>> {
        self.check_dir(d)?;
        let dims = self.dims();
        let p = self.degrees[d];
        let kn = &self.knots[d];
        let what = format!("B-spline direction {d}");
        let mut new_knots = None;
        let mut err = None;
        let (pts, _) = map_columns(&self.points, &dims, d, |c| {
            match insert_checked(&what, p, kn, c, u, times) {
                Ok((k2, q)) => {
                    new_knots = Some(k2);
                    q
                }
                Err(e) => {
                    err = Some(e);
                    c.to_vec()
                }
            }
        });
        if let Some(e) = err {
            return Err(e);
        }
        let mut knots = self.knots.clone();
        knots[d] = new_knots.unwrap_or_else(|| kn.clone());
        Ok(BSplineTensor {
            degrees: self.degrees.clone(),
            knots,
            points: pts,
        })
    }

    /// Removes the interior knot u of direction d up to `times` times, while the largest
    /// residual over all columns is ≤ tol; returns the net and the number removed.
    pub fn remove_knot(
        &self,
        d: usize,
        u: f64,
        times: usize,
        tol: f64,
    ) -> Result<(BSplineTensor<P>, usize)> {
        self.check_dir(d)?;
        let dims = self.dims();
        let cols = columns(&self.points, &dims, d);
        let (kn, cols, done) = remove_columns(
            &format!("B-spline direction {d}"),
            self.degrees[d],
            &self.knots[d],
            cols,
            u,
            times,
            tol,
        )?;
        let mut nd = dims.clone();
        nd[d] = kn.len() - self.degrees[d] - 1;
        let mut knots = self.knots.clone();
        knots[d] = kn;
        Ok((
            BSplineTensor {
                degrees: self.degrees.clone(),
                knots,
                points: from_columns(&cols, &nd, d),
            },
            done,
        ))
    }

    fn check_dir(&self, d: usize) -> Result<()> {
        if d >= self.params() {
            return Err(Error::Invalid(format!(
                "direction {d} does not exist (the B-spline has {} parameters)",
                self.params()
            )));
        }
        Ok(())
    }

    /// Bézier extraction in every direction: the TP Bézier net of each nonempty cell.
    pub fn to_bezier_cells(&self) -> BezierCells<P> {
        let k = self.params();
        let mut pts = self.points.clone();
        let mut dims = self.dims();
        let mut breaks = Vec::with_capacity(k);
        let mut continuity = Vec::with_capacity(k);
        // After extraction along d, direction d holds L_d·(p_d+1) points, piece-major.
        for d in 0..k {
            let plan = Extraction::new(self.degrees[d], &self.knots[d], dims[d]);
            let (next, m) = map_columns(&pts, &dims, d, |c| {
                let mut out = Vec::with_capacity(plan.spans.len() * (plan.p + 1));
                plan.apply(&mut c.to_vec(), &mut out);
                out
            });
            pts = next;
            dims[d] = m;
            breaks.push(plan.breaks);
            continuity.push(plan.continuity);
        }
        // Regroup: index along d is (cell_d, local_d).
        let shape: Vec<usize> = breaks.iter().map(|b| b.len() - 1).collect();
        let local: Vec<usize> = self.degrees.iter().map(|p| p + 1).collect();
        let ncells: usize = shape.iter().product();
        let nloc: usize = local.iter().product();
        // Flat index in `pts` of (cell c, local l): Σ_d (c_d·(p_d+1) + l_d)·stride_d, split
        // into a per-cell base and a per-local offset.
        let mut stride = vec![1usize; k];
        for d in (0..k.saturating_sub(1)).rev() {
            stride[d] = stride[d + 1] * dims[d + 1];
        }
        let offsets = |sizes: &[usize], scale: &[usize], count: usize| -> Vec<usize> {
            (0..count)
                .map(|mut rem| {
                    let mut flat = 0;
                    for d in (0..k).rev() {
                        flat += (rem % sizes[d]) * scale[d] * stride[d];
                        rem /= sizes[d];
                    }
                    flat
                })
                .collect()
        };
        let local_off = offsets(&local, &vec![1; k], nloc);
        let cells: Vec<Vec<P>> = offsets(&shape, &local, ncells)
            .into_iter()
            .map(|base| local_off.iter().map(|&o| pts[base + o]).collect())
            .collect();
        BezierCells {
            degrees: self.degrees.clone(),
            breaks,
            continuity,
            cells,
        }
    }

    /// The inverse of [`Self::to_bezier_cells`]: the clamped TP B-spline whose Bézier cells
    /// are `cells`, with knot multiplicity p_d − c at each interior break of direction d (c
    /// from `cells.continuity`, trusted as stated). Control points come from blossoms of the
    /// cell pieces (see [`BezierSpline::to_bspline`]).
    pub fn from_bezier_cells(cells: &BezierCells<P>) -> Result<BSplineTensor<P>> {
        let k = cells.degrees.len();
        if cells.breaks.len() != k || cells.continuity.len() != k {
            return Err(Error::Shape(
                "Bézier cells: one break list per direction".into(),
            ));
        }
        let shape = cells.shape();
        let local: Vec<usize> = cells.degrees.iter().map(|p| p + 1).collect();
        let nloc: usize = local.iter().product();
        if cells.cells.len() != shape.iter().product::<usize>()
            || cells.cells.iter().any(|c| c.len() != nloc)
        {
            return Err(Error::Shape(
                "Bézier cells: wrong number of cells or points".into(),
            ));
        }
        // The full piece-major net: direction d has shape[d]·(p_d+1) entries.
        let mut dims: Vec<usize> = shape.iter().zip(&local).map(|(s, l)| s * l).collect();
        let mut pts = vec![P::zero(); dims.iter().product()];
        for (c, cell) in cells.cells.iter().enumerate() {
            let mut rem = c;
            let mut ci = vec![0usize; k];
            for d in (0..k).rev() {
                ci[d] = rem % shape[d];
                rem /= shape[d];
            }
            for (l, p) in cell.iter().enumerate() {
                let mut rem = l;
                let mut li = vec![0usize; k];
                for d in (0..k).rev() {
                    li[d] = rem % local[d];
                    rem /= local[d];
                }
                let mut flat = 0usize;
                for d in 0..k {
                    flat = flat * dims[d] + ci[d] * local[d] + li[d];
                }
                pts[flat] = *p;
            }
        }
        let mut knots = Vec::with_capacity(k);
        for d in 0..k {
            let p = cells.degrees[d];
            let mut kn: Option<Vec<f64>> = None;
            let mut err = None;
            let (next, m) = map_columns(&pts, &dims, d, |col| {
                let pieces: Vec<Vec<P>> = col.chunks(p + 1).map(<[P]>::to_vec).collect();
                let r = BezierSpline::new(
                    p,
                    cells.breaks[d].clone(),
                    pieces,
                    cells.continuity[d].clone(),
                )
                .and_then(|s| s.to_bspline_tol(f64::INFINITY));
                match r {
                    Ok(b) => {
                        if kn.is_none() {
                            kn = Some(b.knots().to_vec());
                        }
                        b.points().to_vec()
                    }
                    Err(e) => {
                        err = Some(e);
                        Vec::new()
                    }
                }
            });
            if let Some(e) = err {
                return Err(e);
            }
            pts = next;
            dims[d] = m;
            knots.push(kn.unwrap_or_default());
        }
        BSplineTensor::new(cells.degrees.clone(), knots, pts)
    }

    /// Nominal continuity per distinct interior knot of direction d, with the continuity
    /// measured across that knot line (the smallest over all columns; `tol` relative).
    pub fn knot_continuity(&self, d: usize, tol: f64) -> Result<Vec<KnotContinuity>> {
        self.check_dir(d)?;
        let dims = self.dims();
        let mut out: Vec<KnotContinuity> = Vec::new();
        for c in columns(&self.points, &dims, d) {
            let curve = BSplineCurve {
                degree: self.degrees[d],
                knots: self.knots[d].clone(),
                points: c,
            };
            let kc = curve.knot_continuity(tol);
            if out.is_empty() {
                out = kc;
            } else {
                for (o, n) in out.iter_mut().zip(kc) {
                    o.measured = o.measured.min(n.measured);
                }
            }
        }
        Ok(out)
    }
}

/// The B-spline form of a Bézier spline (the inverse of [`BSplineCurve::to_bezier`]).
impl<P: Point> BezierSpline<P> {
    /// The B-spline with knot multiplicity n − c_k at x_k and n + 1 at the ends (clamped), using
    /// the stated continuity; see the module doc. Refuses with an error naming the breakpoint
    /// when the pieces do not join with the stated continuity within
    /// [`DEFAULT_JOIN_TOL`] · [`Self::scale`].
    pub fn to_bspline(&self) -> Result<BSplineCurve<P>> {
        self.to_bspline_tol(DEFAULT_JOIN_TOL)
    }

    /// [`Self::to_bspline`] with a relative tolerance of your choice.
    pub fn to_bspline_tol(&self, tol: f64) -> Result<BSplineCurve<P>> {
        let n = self.degree();
        if n == 0 {
            return Err(Error::Invalid(
                "a degree-0 Bézier spline has no continuous B-spline form".into(),
            ));
        }
        let l = self.pieces().len();
        let mut knots = vec![self.breaks()[0]; n + 1];
        // span_piece[k] = the piece over the knot span [knots[k], knots[k+1]] (nonempty spans).
        for k in 1..l {
            let mult = n - self.continuity()[k - 1];
            knots.extend(std::iter::repeat_n(self.breaks()[k], mult));
        }
        knots.extend(std::iter::repeat_n(self.breaks()[l], n + 1));
        let npts = knots.len() - n - 1;
        let eps = tol * self.scale();
        let mut points = Vec::with_capacity(npts);
        for i in 0..npts {
            let args = &knots[i + 1..=i + n];
            // Candidates: the pieces inside the support [t_i, t_{i+n+1}] of N_i; the one that
            // needs the least extrapolation (distance of the arguments outside its interval,
            // in units of its length) gives the value.
            let (sa, sb) = (knots[i], knots[i + n + 1]);
            let mut best: Option<(f64, usize)> = None;
            let first = self.breaks()[..l].partition_point(|&x| x < sa);
            let mut cands = Vec::new();
            for piece in first..l {
                let (a, b) = (self.breaks()[piece], self.breaks()[piece + 1]);
                if b > sb {
                    break;
                }
                // max_x max(a − x, x − b, 0) over the sorted arguments: their ends decide.
                let reach = (a - args[0]).max(args[n - 1] - b).max(0.0) / (b - a);
                if best.is_none_or(|(d, _)| reach < d) {
                    best = Some((reach, piece));
                }
                if eps.is_finite() {
                    cands.push(piece);
                }
            }
            let best = best.map(|(d, piece)| (d, self.blossom_at_knots(piece, args)));
            let vals: Vec<P> = if eps.is_finite() {
                cands.iter().map(|&c| self.piece_blossom(c, args)).collect()
            } else {
                Vec::new()
            };
            let (_, v) = best.ok_or_else(|| {
                Error::Invalid(format!(
                    "B-spline control point {i} influences no knot span"
                ))
            })?;
            for w in &vals {
                let d = (*w - v).norm();
                if d > eps {
                    let x = knots[i + 1..=i + n]
                        .iter()
                        .copied()
                        .find(|x| self.breaks()[1..l].contains(x))
                        .unwrap_or(knots[i + 1]);
                    return Err(Error::Invalid(format!(
                        "the pieces do not join with the stated continuity near t = {x} \
                         (blossom mismatch {d:.3e} for B-spline point {i})"
                    )));
                }
            }
            points.push(v);
        }
        BSplineCurve::new(n, knots, points)
    }

    /// The blossom of piece k at the knots `args` (sorted). When every argument is an end of
    /// the piece, a^{n−j} b^j, that is the Bézier point b_j itself (the de Casteljau steps
    /// at local parameters 0 and 1 only select), which is taken directly: most B-spline
    /// points of a spline with high knot multiplicities are such points.
    fn blossom_at_knots(&self, k: usize, args: &[f64]) -> P {
        let (a, b) = (self.breaks()[k], self.breaks()[k + 1]);
        if args.iter().all(|&x| x == a || x == b) {
            return self.pieces()[k][args.iter().filter(|&&x| x == b).count()];
        }
        self.piece_blossom(k, args)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;

    /// Cox–de Boor recursion for N_i^p(t) (right-continuous; the last span closed), the
    /// independent reference.
    fn basis(p: usize, kn: &[f64], i: usize, t: f64, npts: usize) -> f64 {
        if p == 0 {
            let last = kn[npts];
            // t at the right end of the domain: the last nonempty span counts.
            if t == last {
                return f64::from(kn[i + 1] == last && kn[i] < last);
            }
            return f64::from(kn[i] <= t && t < kn[i + 1]);
        }
        let mut v = 0.0;
        let d1 = kn[i + p] - kn[i];
        if d1 > 0.0 {
            v += (t - kn[i]) / d1 * basis(p - 1, kn, i, t, npts);
        }
        let d2 = kn[i + p + 1] - kn[i + 1];
        if d2 > 0.0 {
            v += (kn[i + p + 1] - t) / d2 * basis(p - 1, kn, i + 1, t, npts);
        }
        v
    }

    /// Random knots: clamped or not, with interior multiplicities ≤ p.
    fn knots_for(p: usize, npts: usize, seed: &[f64], clamped: bool) -> Vec<f64> {
        let m = npts + p + 1;
        let mut k: Vec<f64> = Vec::with_capacity(m);
        let mut x = 0.0;
        let mut run = 0;
        for j in 0..m {
            let clamp_here = clamped && (j <= p || j >= npts);
            let repeat = clamp_here || (seed[j] < 0.25 && run < p - 1);
            if j > 0 && !repeat {
                x += 0.2 + seed[j];
                run = 0;
            } else if j > 0 {
                run += 1;
            }
            k.push(x);
        }
        if clamped {
            // Ends: p+1 equal knots.
            let a = k[p];
            let b = k[npts];
            for j in 0..=p {
                k[j] = a;
                k[m - 1 - j] = b;
            }
        }
        k
    }

    fn curve_strategy() -> impl Strategy<Value = BSplineCurve<DVec2>> {
        (1usize..5, 0usize..5, any::<bool>())
            .prop_flat_map(|(p, extra, clamped)| {
                let npts = p + 1 + extra;
                (
                    Just(p),
                    Just(clamped),
                    proptest::collection::vec(0.0f64..1.0, npts + p + 1),
                    proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0), npts),
                )
            })
            .prop_filter_map("valid knots", |(p, clamped, seed, pts)| {
                let npts = pts.len();
                let kn = knots_for(p, npts, &seed, clamped);
                let pts = pts.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
                BSplineCurve::new(p, kn, pts).ok()
            })
    }

    fn sample(c: &BSplineCurve<DVec2>, k: usize) -> Vec<f64> {
        let (a, b) = c.domain();
        (0..=k).map(|j| a + (b - a) * j as f64 / k as f64).collect()
    }

    /// At the ends of a piece the blossom is the Bézier point: b(a^{n−j}, b^j) = b_j, and the
    /// shortcut gives exactly the bits of the de Casteljau blossom.
    #[test]
    fn blossom_at_piece_ends_is_the_bezier_point() {
        let n = 7;
        let pts: Vec<DVec2> = (0..=n)
            .map(|i| DVec2::new((i as f64 * 1.3).sin() * 3.0, (i as f64 * 0.7).cos() - 0.5))
            .collect();
        let s = BezierSpline::new(n, vec![0.3, 1.1], vec![pts.clone()], vec![]).unwrap();
        for j in 0..=n {
            let mut args = vec![0.3; n - j];
            args.extend(vec![1.1; j]);
            assert_eq!(s.blossom_at_knots(0, &args), pts[j]);
            assert_eq!(s.piece_blossom(0, &args), pts[j]);
        }
        // An interior argument takes the general blossom.
        let args = [0.3, 0.3, 0.5, 1.1, 1.1, 1.1, 1.1];
        assert_eq!(s.blossom_at_knots(0, &args), s.piece_blossom(0, &args));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn de_boor_equals_basis_sum(c in curve_strategy()) {
            for t in sample(&c, 13) {
                let n = c.points().len();
                let v = (0..n).fold(DVec2::ZERO, |acc, i| {
                    acc + c.points()[i] * basis(c.degree(), c.knots(), i, t, n)
                });
                prop_assert!((v - c.eval(t)).length() < 1e-11, "{v} vs {}", c.eval(t));
            }
        }

        #[test]
        fn derivative_against_finite_differences(c in curve_strategy()) {
            let (a, b) = c.domain();
            let kc = multiplicities(c.knots());
            for t in sample(&c, 11) {
                // Skip points too close to a knot (the derivative may jump there).
                if kc.iter().any(|&(u, _)| (u - t).abs() < 1e-3) || t <= a || t >= b { continue; }
                let h = 1e-6;
                let fd = (c.eval(t + h) - c.eval(t - h)) / (2.0 * h);
                prop_assert!((fd - c.derivative_at(t, 1)).length() < 1e-5 * (1.0 + fd.length()));
                let d = c.derivative();
                if c.degree() >= 2 {
                    prop_assert!((d.eval(t) - c.derivative_at(t, 1)).length() < 1e-10);
                    let fd2 = (c.derivative_at(t + h, 1) - c.derivative_at(t - h, 1)) / (2.0 * h);
                    prop_assert!((fd2 - c.derivative_at(t, 2)).length() < 1e-4 * (1.0 + fd2.length()));
                }
            }
        }

        #[test]
        fn insertion_then_removal_round_trips(c in curve_strategy(), s in 0.05f64..0.95, times in 1usize..4) {
            let (a, b) = c.domain();
            let u = a + (b - a) * s;
            let m = c.multiplicity(u);
            let times = times.min(c.degree() - m);
            prop_assume!(times >= 1);
            let ins = c.insert_knot(u, times).unwrap();
            prop_assert_eq!(ins.multiplicity(u), m + times);
            for t in sample(&c, 17) {
                prop_assert!((ins.eval(t) - c.eval(t)).length() < 1e-11);
            }
            let (back, done) = ins.remove_knot(u, times, 1e-9).unwrap();
            prop_assert_eq!(done, times);
            prop_assert_eq!(back.knots(), c.knots());
            for (p, q) in back.points().iter().zip(c.points()) {
                prop_assert!((*p - *q).length() < 1e-8);
            }
        }

        #[test]
        fn bezier_extraction_reproduces(c in curve_strategy()) {
            let bz = c.to_bezier();
            for t in sample(&c, 23) {
                prop_assert!((bz.eval(t) - c.eval(t)).length() < 1e-11);
            }
            // Back to a B-spline: the same knots inside the domain (clamped ends).
            let b2 = bz.to_bspline().unwrap();
            for t in sample(&c, 23) {
                prop_assert!((b2.eval(t) - c.eval(t)).length() < 1e-10);
            }
            // Generic data: the measured continuity is the nominal one.
            for k in c.knot_continuity(1e-9) {
                prop_assert_eq!(k.measured, k.nominal);
                prop_assert_eq!(k.multiplicity + k.nominal, c.degree());
            }
        }
    }

    #[test]
    fn generic_knot_is_not_removable_and_errors_name_the_problem() {
        let pts: Vec<DVec2> = [(0.0, 0.0), (1.0, 2.0), (2.0, -1.0), (3.0, 3.0), (4.0, 0.0)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        let kn = vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 3.0, 3.0];
        let c = BSplineCurve::new(2, kn.clone(), pts.clone()).unwrap();
        let (c2, done) = c.remove_knot(1.0, 1, 1e-9).unwrap();
        assert_eq!(done, 0);
        assert_eq!(c2, c);
        // With a huge tolerance it goes.
        let (_, done) = c.remove_knot(1.0, 1, 1e3).unwrap();
        assert_eq!(done, 1);
        assert!(c.remove_knot(0.5, 1, 1.0).is_err());
        assert!(c.remove_knot(0.0, 1, 1.0).is_err());
        assert!(c.insert_knot(1.0, 2).is_err()); // multiplicity 3 > p inside
        assert!(c.insert_knot(5.0, 1).is_err());
        assert!(BSplineCurve::new(2, kn[..7].to_vec(), pts.clone()).is_err());
        let mut six = pts.clone();
        six.push(DVec2::ONE);
        let e = BSplineCurve::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 3.0, 3.0, 3.0], six)
            .unwrap_err()
            .to_string();
        assert!(e.contains("multiplicity 3"), "{e}");
        assert!(BSplineCurve::new(0, vec![0.0, 1.0], vec![DVec2::ZERO]).is_err());
    }

    #[test]
    fn rational_bspline_circle() {
        // A full circle as a quadratic NURBS with 9 points and knots 0,0,0,¼,¼,½,½,¾,¾,1,1,1.
        let w = std::f64::consts::FRAC_1_SQRT_2;
        let p = [
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 0.0),
            (-1.0, -1.0),
            (0.0, -1.0),
            (1.0, -1.0),
            (1.0, 0.0),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        let ws = [1.0, w, 1.0, w, 1.0, w, 1.0, w, 1.0];
        let kn = vec![
            0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
        ];
        let c = BSplineCurve::rational(2, kn, &p, &ws).unwrap();
        for j in 0..=40 {
            let t = j as f64 / 40.0;
            assert!((c.eval_projected(t).length() - 1.0).abs() < 1e-14);
        }
        // Insertion keeps the circle.
        let c2 = c.insert_knot(0.1, 2).unwrap();
        assert!((c2.eval_projected(0.33).length() - 1.0).abs() < 1e-14);
        assert!(BSplineCurve::rational(2, vec![0.0; 6], &p[..3], &[1.0, -1.0, 1.0]).is_err());
    }

    #[test]
    fn tensor_surface_eval_insert_extract_remove() {
        // Bicubic × biquadratic surface with interior knots.
        let ku = vec![0.0, 0.0, 0.0, 0.0, 0.4, 1.0, 1.0, 1.0, 1.0];
        let kv = vec![0.0, 0.0, 0.0, 0.5, 0.5, 2.0, 2.0, 2.0];
        let (nu, nv) = (5, 5);
        let pts: Vec<DVec2> = (0..nu * nv)
            .map(|k| {
                let (i, j) = (k / nv, k % nv);
                DVec2::new(
                    i as f64 + 0.3 * ((k * 7) % 3) as f64,
                    j as f64 - 0.2 * ((k * 5) % 4) as f64,
                )
            })
            .collect();
        let s = BSplineTensor::new(vec![3, 2], vec![ku.clone(), kv.clone()], pts.clone()).unwrap();
        let reference = |u: f64, v: f64| {
            let mut acc = DVec2::ZERO;
            for i in 0..nu {
                for j in 0..nv {
                    acc += pts[i * nv + j] * basis(3, &ku, i, u, nu) * basis(2, &kv, j, v, nv);
                }
            }
            acc
        };
        let grid: Vec<(f64, f64)> = (0..=6)
            .flat_map(|a| (0..=6).map(move |b| (a as f64 / 6.0, 2.0 * b as f64 / 6.0)))
            .collect();
        for &(u, v) in &grid {
            assert!((s.eval(&[u, v]).unwrap() - reference(u, v)).length() < 1e-12);
        }
        let s2 = s
            .insert_knot(1, 1.3, 2)
            .unwrap()
            .insert_knot(0, 0.7, 1)
            .unwrap();
        for &(u, v) in &grid {
            assert!((s2.eval(&[u, v]).unwrap() - reference(u, v)).length() < 1e-12);
        }
        let (s3, done) = s2.remove_knot(1, 1.3, 5, 1e-9).unwrap();
        assert_eq!(done, 2);
        let (s3, done) = s3.remove_knot(0, 0.7, 5, 1e-9).unwrap();
        assert_eq!(done, 1);
        assert_eq!(s3.knots(), s.knots());
        for (a, b) in s3.points().iter().zip(s.points()) {
            assert!((*a - *b).length() < 1e-9);
        }
        // The original interior knots are not removable (generic data).
        assert_eq!(s.remove_knot(1, 0.5, 1, 1e-9).unwrap().1, 0);
        // Bézier cells reproduce the surface.
        let cells = s.to_bezier_cells();
        assert_eq!(cells.shape(), vec![2, 2]);
        assert_eq!(cells.continuity, vec![vec![2], vec![0]]);
        for &(u, v) in &grid {
            let c = cells.locate(&[u, v]);
            let net = &cells.cells[cells.index(&c)];
            let (bu, bv) = (&cells.breaks[0], &cells.breaks[1]);
            let lu = (u - bu[c[0]]) / (bu[c[0] + 1] - bu[c[0]]);
            let lv = (v - bv[c[1]]) / (bv[c[1] + 1] - bv[c[1]]);
            let rows: Vec<DVec2> = (0..4)
                .map(|i| crate::curve::de_casteljau(&net[i * 3..i * 3 + 3], lv))
                .collect();
            let val = crate::curve::de_casteljau(&rows, lu);
            assert!((val - reference(u, v)).length() < 1e-12);
        }
        // Back from the cells: the same B-spline (knots clamped already).
        let back = BSplineTensor::from_bezier_cells(&cells).unwrap();
        assert_eq!(back.knots(), s.knots());
        for (a, b) in back.points().iter().zip(s.points()) {
            assert!((*a - *b).length() < 1e-12);
        }
        // Partial derivatives against finite differences.
        let (u, v) = (0.3, 0.9);
        let h = 1e-6;
        let fd = (s.eval(&[u, v + h]).unwrap() - s.eval(&[u, v - h]).unwrap()) / (2.0 * h);
        assert!((s.partial_at(&[u, v], &[0, 1]).unwrap() - fd).length() < 1e-6);
        let kc = s.knot_continuity(1, 1e-9).unwrap();
        assert_eq!(kc.len(), 1);
        assert_eq!((kc[0].nominal, kc[0].measured), (0, 0));
        assert!(s.eval(&[0.5]).is_err());
        assert!(BSplineTensor::new(vec![3, 2], vec![ku, kv], pts[..24].to_vec()).is_err());
    }
}
