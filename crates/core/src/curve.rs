//! Univariate Bézier curves, polynomial and rational (Farin 1980 §I; Lasser 1991 §II).
//!
//! A curve of degree n is X(t) = Σ b_i B_i^n(t), t ∈ [0, 1]. Implemented here:
//!
//! * evaluation by de Casteljau's algorithm b_i^r = (1−t) b_i^{r−1} + t b_{i+1}^{r−1}
//!   (Farin eqs. (11)–(13));
//! * r-th derivatives d^r/dt^r X = n!/(n−r)! Σ Δ^r b_i B_i^{n−r} (Farin eq. (7)) and from the
//!   de Casteljau scheme, n!/(n−r)! Σ Δ^r b_i^{n−r}(t)… (Farin eq. (15));
//! * degree elevation b*_i = i/(n+1) b_{i−1} + (1 − i/(n+1)) b_i (Farin eq. (5));
//! * the blossom (polar form) b(t_1, …, t_n): de Casteljau with a different parameter on each
//!   level; symmetric, multi-affine, and X(t) = b(t, …, t);
//! * subdivision and sub-segments: the curve over [s, t] has Bézier points b(s^{n−i}, t^i);
//! * the C^r extension onto an adjacent interval [1, β]: c_ρ = b^ρ_{n−ρ}(β), 0 ≤ ρ ≤ r
//!   (Farin eqs. (16)–(19)), i.e. c_ρ = b(1^{n−ρ}, β^ρ).
//!
//! A rational curve ([`RationalCurve`]) is the polynomial curve of its homogeneous points
//! (w_i b_i, w_i) followed by projection.

use crate::bernstein::{MAX_DEGREE, binomial, check_degree};
use crate::point::{Hom, Point};
use crate::{Error, Result};

/// A polynomial Bézier curve of degree `points.len() − 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCurve<P> {
    points: Vec<P>,
}

impl<P: Point> BezierCurve<P> {
    /// A curve from its Bézier points (at least one, all finite, degree ≤ [`MAX_DEGREE`]).
    pub fn new(points: Vec<P>) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::Invalid(
                "a Bézier curve needs at least one control point".into(),
            ));
        }
        check_degree("curve degree", points.len() - 1)?;
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite_point() {
                return Err(Error::NonFinite(format!("control point {i} ({p:?})")));
            }
        }
        Ok(BezierCurve { points })
    }

    /// A curve from points already known to be valid (no checks; an empty list is degree 0
    /// at the origin).
    pub fn from_points_unchecked(mut points: Vec<P>) -> Self {
        if points.is_empty() {
            points.push(P::zero());
        }
        BezierCurve { points }
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The Bézier points b_0, …, b_n.
    pub fn points(&self) -> &[P] {
        &self.points
    }

    /// Consumes the curve, returning its Bézier points.
    pub fn into_points(self) -> Vec<P> {
        self.points
    }

    /// X(t) by de Casteljau's algorithm (stable; any real t, extrapolating outside [0, 1]).
    pub fn eval(&self, t: f64) -> P {
        de_casteljau(&self.points, t)
    }

    /// The whole de Casteljau triangle at t: `levels[r][i] = b_i^r(t)` (Farin eq. (12)); the
    /// editor animates it, and `levels[n][0] = X(t)`.
    pub fn de_casteljau_levels(&self, t: f64) -> Vec<Vec<P>> {
        let mut levels = vec![self.points.clone()];
        for r in 1..=self.degree() {
            let prev = &levels[r - 1];
            let next = (0..prev.len() - 1)
                .map(|i| P::lerp(prev[i], prev[i + 1], t))
                .collect();
            levels.push(next);
        }
        levels
    }

    /// The blossom b(t_1, …, t_n) (`args.len()` must equal the degree).
    pub fn blossom(&self, args: &[f64]) -> Result<P> {
        if args.len() != self.degree() {
            return Err(Error::count("blossom arguments", self.degree(), args.len()));
        }
        Ok(blossom_slice(&self.points, args))
    }

    /// The hodograph X'(t) = n Σ Δb_i B_i^{n−1}(t), a curve of degree n − 1 (degree 0 stays 0).
    pub fn derivative(&self) -> BezierCurve<P> {
        let n = self.degree();
        if n == 0 {
            return BezierCurve {
                points: vec![P::zero()],
            };
        }
        let pts = self
            .points
            .windows(2)
            .map(|w| (w[1] - w[0]) * n as f64)
            .collect();
        BezierCurve { points: pts }
    }

    /// The r-th derivative at t by Farin eq. (7): n!/(n−r)! Σ Δ^r b_i B_i^{n−r}(t).
    pub fn derivative_at(&self, t: f64, r: usize) -> P {
        let n = self.degree();
        if r > n {
            return P::zero();
        }
        let d = forward_differences(&self.points, r);
        de_casteljau(&d, t) * falling_factorial(n, r)
    }

    /// The r-th derivative at t by Farin eq. (15): run de Casteljau n − r steps, then take the
    /// r-th forward difference of the remaining r + 1 points. An independent route to
    /// [`Self::derivative_at`].
    pub fn derivative_at_casteljau(&self, t: f64, r: usize) -> P {
        let n = self.degree();
        if r > n {
            return P::zero();
        }
        let mut b = self.points.clone();
        for len in (r + 1..=n).rev() {
            for i in 0..len {
                b[i] = P::lerp(b[i], b[i + 1], t);
            }
        }
        forward_differences(&b[..=r], r)[0] * falling_factorial(n, r)
    }

    /// Splits at t into the curves over [0, t] and [t, 1] (each reparametrised to [0, 1]).
    pub fn subdivide(&self, t: f64) -> (BezierCurve<P>, BezierCurve<P>) {
        let n = self.degree();
        let mut b = self.points.clone();
        let mut left = Vec::with_capacity(n + 1);
        let mut right = vec![P::zero(); n + 1];
        left.push(b[0]);
        right[n] = b[n];
        for len in (1..=n).rev() {
            for i in 0..len {
                b[i] = P::lerp(b[i], b[i + 1], t);
            }
            left.push(b[0]);
            right[len - 1] = b[len - 1];
        }
        (BezierCurve { points: left }, BezierCurve { points: right })
    }

    /// The piece over [s, t] reparametrised to [0, 1]: Bézier points b(s^{n−i}, t^i).
    /// With s > t the piece runs backwards.
    pub fn segment(&self, s: f64, t: f64) -> BezierCurve<P> {
        let n = self.degree();
        let pts = (0..=n)
            .map(|i| {
                let mut args = vec![s; n - i];
                args.extend(std::iter::repeat_n(t, i));
                blossom_slice(&self.points, &args)
            })
            .collect();
        BezierCurve { points: pts }
    }

    /// Degree elevation by `r` (Farin eq. (5), applied r times): the same polynomial written
    /// with degree n + r.
    pub fn elevate(&self, r: usize) -> Result<BezierCurve<P>> {
        check_degree("elevated curve degree", self.degree() + r)?;
        Ok(BezierCurve {
            points: elevate_points(&self.points, r),
        })
    }

    /// The polynomial's own continuation over [1, β], as a Bézier curve over that interval:
    /// c_ρ = b(1^{n−ρ}, β^ρ), 0 ≤ ρ ≤ n (Farin eq. (19) for every ρ). Its first r + 1 points are
    /// the ones any C^r neighbour must have ([`Self::cr_extension`]).
    pub fn extension(&self, beta: f64) -> BezierCurve<P> {
        self.segment(1.0, beta)
    }

    /// The Bézier points c_0, …, c_r that C^r continuity at t = 1 forces on a neighbour over
    /// [1, β] (Farin eqs. (16)–(19)); an error when r > n or β ≤ 1.
    pub fn cr_extension(&self, r: usize, beta: f64) -> Result<Vec<P>> {
        if r > self.degree() {
            return Err(Error::Invalid(format!(
                "continuity order {r} exceeds the degree {}",
                self.degree()
            )));
        }
        if !(beta > 1.0 && beta.is_finite()) {
            return Err(Error::OutOfDomain(format!(
                "the adjacent interval [1, β] needs a finite β > 1, got {beta}"
            )));
        }
        Ok(self.extension(beta).points[..=r].to_vec())
    }
}

/// De Casteljau evaluation of a Bézier point list at t (empty list: zero).
pub fn de_casteljau<P: Point>(points: &[P], t: f64) -> P {
    match points.len() {
        0 => P::zero(),
        1 => points[0],
        2 => P::lerp(points[0], points[1], t),
        _ => on_copy(points, |b| de_casteljau_in_place(b, t)),
    }
}

/// Point lists up to this length are evaluated in a stack buffer (no allocation: root
/// finding and blossoms call these routines many times on short lists).
const STACK_POINTS: usize = 24;

/// `f` on a work copy of `points`: on the stack up to [`STACK_POINTS`], else on the heap.
fn on_copy<P: Point, R>(points: &[P], f: impl FnOnce(&mut [P]) -> R) -> R {
    let n = points.len();
    if n <= STACK_POINTS {
        let mut buf = [P::zero(); STACK_POINTS];
        buf[..n].copy_from_slice(points);
        f(&mut buf[..n])
    } else {
        f(&mut points.to_vec())
    }
}

fn de_casteljau_in_place<P: Point>(b: &mut [P], t: f64) -> P {
    for len in (1..b.len()).rev() {
        for i in 0..len {
            b[i] = P::lerp(b[i], b[i + 1], t);
        }
    }
    b[0]
}

/// The blossom of a Bézier point list: level r of de Casteljau uses `args[r]`.
/// `args.len()` must be `points.len() − 1` (extra arguments are ignored, missing ones stop early).
pub fn blossom_slice<P: Point>(points: &[P], args: &[f64]) -> P {
    if points.is_empty() {
        return P::zero();
    }
    on_copy(points, |b| {
        for (level, len) in (1..b.len()).rev().enumerate() {
            let t = args.get(level).copied().unwrap_or(0.0);
            for i in 0..len {
                b[i] = P::lerp(b[i], b[i + 1], t);
            }
        }
        b[0]
    })
}

/// Forward differences Δ^r b_i, i = 0, …, n − r.
pub fn forward_differences<P: Point>(points: &[P], r: usize) -> Vec<P> {
    let mut d = points.to_vec();
    for _ in 0..r.min(points.len().saturating_sub(1)) {
        d = d.windows(2).map(|w| w[1] - w[0]).collect();
    }
    if r >= points.len() {
        return vec![P::zero()];
    }
    d
}

/// n!/(n−r)! as `f64`.
pub fn falling_factorial(n: usize, r: usize) -> f64 {
    (0..r).map(|k| (n - k) as f64).product()
}

/// Degree elevation of a Bézier point list by r (Farin eq. (5) applied r times).
pub fn elevate_points<P: Point>(points: &[P], r: usize) -> Vec<P> {
    let mut b = points.to_vec();
    for _ in 0..r {
        let n = b.len() - 1;
        let mut e = Vec::with_capacity(n + 2);
        e.push(b[0]);
        for i in 1..=n {
            let a = i as f64 / (n + 1) as f64;
            e.push(b[i - 1] * a + b[i] * (1.0 - a));
        }
        e.push(b[n]);
        b = e;
    }
    b
}

/// Elevation in one step by r, with the closed form
/// b*_k = Σ_j C(n,j) C(r,k−j) / C(n+r,k) · b_j; used by tests as the independent route.
pub fn elevate_points_direct<P: Point>(points: &[P], r: usize) -> Vec<P> {
    let n = points.len() - 1;
    (0..=n + r)
        .map(|k| {
            let lo = k.saturating_sub(r);
            (lo..=k.min(n)).fold(P::zero(), |acc, j| {
                acc + points[j] * (binomial(n, j) * binomial(r, k - j) / binomial(n + r, k))
            })
        })
        .collect()
}

/// A rational Bézier curve Σ w_i b_i B_i^n / Σ w_i B_i^n, held as the polynomial curve of its
/// homogeneous points (w_i b_i, w_i).
#[derive(Debug, Clone, PartialEq)]
pub struct RationalCurve<P> {
    hom: BezierCurve<Hom<P>>,
}

impl<P: Point> RationalCurve<P> {
    /// A rational curve from Euclidean points and positive finite weights.
    pub fn new(points: Vec<P>, weights: Vec<f64>) -> Result<Self> {
        let hom = crate::point::homogenize("a rational curve", points, weights)?;
        Ok(RationalCurve {
            hom: BezierCurve::new(hom)?,
        })
    }

    /// From homogeneous points (their weights are not checked for sign).
    pub fn from_homogeneous(hom: BezierCurve<Hom<P>>) -> Self {
        RationalCurve { hom }
    }

    /// The homogeneous polynomial curve.
    pub fn homogeneous(&self) -> &BezierCurve<Hom<P>> {
        &self.hom
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.hom.degree()
    }

    /// The Euclidean control points b_i.
    pub fn points(&self) -> Vec<P> {
        self.hom.points().iter().map(Hom::project).collect()
    }

    /// The weights w_i.
    pub fn weights(&self) -> Vec<f64> {
        self.hom.points().iter().map(|h| h.w).collect()
    }

    /// X(t): homogeneous de Casteljau, then projection.
    pub fn eval(&self, t: f64) -> P {
        self.hom.eval(t).project()
    }

    /// The r-th derivative at t, from the homogeneous derivatives by the Leibniz rule:
    /// with X = A/w, A^{(r)} = Σ_k C(r,k) w^{(k)} X^{(r−k)}, so
    /// X^{(r)} = (A^{(r)} − Σ_{k≥1} C(r,k) w^{(k)} X^{(r−k)}) / w.
    pub fn derivative_at(&self, t: f64, r: usize) -> P {
        let mut xs: Vec<P> = Vec::with_capacity(r + 1);
        let h: Vec<Hom<P>> = (0..=r).map(|k| self.hom.derivative_at(t, k)).collect();
        let w0 = h[0].w;
        for q in 0..=r {
            let mut a = h[q].wp;
            for k in 1..=q {
                a = a - xs[q - k] * (binomial(q, k) * h[k].w);
            }
            xs.push(a * (1.0 / w0));
        }
        xs[r]
    }

    /// Degree elevation by r (elevation of the homogeneous curve).
    pub fn elevate(&self, r: usize) -> Result<RationalCurve<P>> {
        Ok(RationalCurve {
            hom: self.hom.elevate(r)?,
        })
    }

    /// Splits at t.
    pub fn subdivide(&self, t: f64) -> (RationalCurve<P>, RationalCurve<P>) {
        let (a, b) = self.hom.subdivide(t);
        (RationalCurve { hom: a }, RationalCurve { hom: b })
    }
}

/// The largest degree accepted for curves (re-exported for documentation).
pub const MAX_CURVE_DEGREE: usize = MAX_DEGREE;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bernstein::{bernstein, eval_sum};
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn pts2() -> impl Strategy<Value = Vec<DVec2>> {
        proptest::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 1..10)
            .prop_map(|v| v.into_iter().map(|(x, y)| DVec2::new(x, y)).collect())
    }

    fn close(a: DVec2, b: DVec2, tol: f64) -> bool {
        (a - b).length() <= tol * (1.0 + a.length().max(b.length()))
    }

    proptest! {
        #[test]
        fn casteljau_equals_bernstein_sum(p in pts2(), t in -0.5f64..1.5) {
            let c = BezierCurve::new(p.clone()).unwrap();
            prop_assert!(close(c.eval(t), eval_sum(&p, t), 1e-11));
        }

        #[test]
        fn elevation_preserves_polynomial(p in pts2(), r in 0usize..5, t in 0.0f64..1.0) {
            let c = BezierCurve::new(p.clone()).unwrap();
            let e = c.elevate(r).unwrap();
            prop_assert_eq!(e.degree(), c.degree() + r);
            prop_assert!(close(e.eval(t), c.eval(t), 1e-12));
            let d = elevate_points_direct(&p, r);
            for (a, b) in e.points().iter().zip(&d) {
                prop_assert!(close(*a, *b, 1e-12));
            }
        }

        #[test]
        fn subdivision_pieces_match(p in pts2(), s in 0.05f64..0.95, t in 0.0f64..1.0) {
            let c = BezierCurve::new(p).unwrap();
            let (l, r) = c.subdivide(s);
            prop_assert!(close(l.eval(t), c.eval(s * t), 1e-11));
            prop_assert!(close(r.eval(t), c.eval(s + (1.0 - s) * t), 1e-11));
            let seg = c.segment(s, 1.0);
            for (a, b) in seg.points().iter().zip(r.points()) {
                prop_assert!(close(*a, *b, 1e-11));
            }
        }

        #[test]
        fn blossom_symmetric_multiaffine_diagonal(p in pts2(), args in proptest::collection::vec(-1.0f64..2.0, 10),
                                                  a in -1.0f64..2.0, b in -1.0f64..2.0, lam in 0.0f64..1.0, t in 0.0f64..1.0) {
            let c = BezierCurve::new(p).unwrap();
            let n = c.degree();
            let args = &args[..n];
            if n >= 2 {
                let mut sw = args.to_vec();
                sw.swap(0, n - 1);
                prop_assert!(close(c.blossom(args).unwrap(), c.blossom(&sw).unwrap(), 1e-11));
            }
            if n >= 1 {
                let mut x = args.to_vec();
                x[0] = a;
                let fa = c.blossom(&x).unwrap();
                x[0] = b;
                let fb = c.blossom(&x).unwrap();
                x[0] = (1.0 - lam) * a + lam * b;
                prop_assert!(close(c.blossom(&x).unwrap(), fa * (1.0 - lam) + fb * lam, 1e-10));
            }
            prop_assert!(close(c.blossom(&vec![t; n]).unwrap(), c.eval(t), 1e-12));
        }

        #[test]
        fn derivative_methods_agree(p in pts2(), r in 0usize..5, t in 0.0f64..1.0) {
            let c = BezierCurve::new(p).unwrap();
            let a = c.derivative_at(t, r);
            let b = c.derivative_at_casteljau(t, r);
            prop_assert!(close(a, b, 1e-10));
            let mut h = c.clone();
            for _ in 0..r { h = h.derivative(); }
            prop_assert!(close(h.eval(t), a, 1e-10));
        }

        #[test]
        fn cr_extension_is_cr(p in pts2(), beta in 1.2f64..3.0) {
            let c = BezierCurve::new(p).unwrap();
            let n = c.degree();
            let ext = c.extension(beta);
            // The continuation over [1, β] is the same polynomial: compare derivatives at the
            // joint, with the chain rule factor (β − 1)^r.
            for r in 0..=n {
                let lhs = c.derivative_at(1.0, r);
                let rhs = ext.derivative_at(0.0, r) * (1.0 / (beta - 1.0).powi(r as i32));
                prop_assert!(close(lhs, rhs, 1e-8));
            }
        }
    }

    #[test]
    fn derivative_against_monomial_form() {
        // X(t) = (t³, t²) written in Bernstein form: t³ = B_3^3, t² = (B_2^3 + B_3^3·1)…
        // use the explicit coefficients t² = Σ i(i−1)/(n(n−1)) B_i^n.
        let n = 3;
        let pts: Vec<DVec2> = (0..=n)
            .map(|i| {
                let i = i as f64;
                DVec2::new(if i == 3.0 { 1.0 } else { 0.0 }, i * (i - 1.0) / 6.0)
            })
            .collect();
        let c = BezierCurve::new(pts).unwrap();
        for &t in &[0.0, 0.3, 0.7, 1.0] {
            assert!(close(c.eval(t), DVec2::new(t * t * t, t * t), 1e-14));
            assert!(close(
                c.derivative_at(t, 1),
                DVec2::new(3.0 * t * t, 2.0 * t),
                1e-13
            ));
            assert!(close(
                c.derivative_at(t, 2),
                DVec2::new(6.0 * t, 2.0),
                1e-13
            ));
            assert!(close(c.derivative_at(t, 3), DVec2::new(6.0, 0.0), 1e-13));
            assert_eq!(c.derivative_at(t, 4), DVec2::ZERO);
        }
        let _ = bernstein(3, 1, 0.5);
    }

    #[test]
    fn rational_circle_and_derivative() {
        // Quarter circle: (1,0), (1,1), (0,1) with weights 1, 1/√2, 1.
        let w = std::f64::consts::FRAC_1_SQRT_2;
        let c = RationalCurve::new(
            vec![
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 1.0),
                DVec2::new(0.0, 1.0),
            ],
            vec![1.0, w, 1.0],
        )
        .unwrap();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let p = c.eval(t);
            assert!((p.length() - 1.0).abs() < 1e-14);
            // Tangent is orthogonal to the radius on a circle.
            let d = c.derivative_at(t, 1);
            assert!(p.dot(d).abs() < 1e-12);
            // Second derivative against central differences of the first.
            let h = 1e-5;
            let fd = (c.derivative_at(t + h, 1) - c.derivative_at(t - h, 1)) / (2.0 * h);
            assert!((fd - c.derivative_at(t, 2)).length() < 1e-6);
        }
        let e = c.elevate(2).unwrap();
        assert!((e.eval(0.37) - c.eval(0.37)).length() < 1e-14);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(BezierCurve::<f64>::new(vec![]).is_err());
        assert!(matches!(
            BezierCurve::new(vec![1.0, f64::NAN]),
            Err(Error::NonFinite(_))
        ));
        assert!(RationalCurve::new(vec![DVec3::ZERO; 2], vec![1.0]).is_err());
        assert!(matches!(
            RationalCurve::new(vec![DVec3::ZERO; 2], vec![1.0, 0.0]),
            Err(Error::Weight(_))
        ));
        let c = BezierCurve::new(vec![0.0, 1.0, 3.0]).unwrap();
        assert!(c.blossom(&[0.5]).is_err());
        assert!(c.cr_extension(3, 2.0).is_err());
        assert!(c.cr_extension(1, 0.5).is_err());
        assert!(BezierCurve::new(vec![0.0; MAX_DEGREE + 2]).is_err());
    }
}
