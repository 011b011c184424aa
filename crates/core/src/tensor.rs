//! Tensor-product Bézier nets with K parameters (Lasser 1991, §II), polynomial and rational.
//!
//! A net of degree (n_1, …, n_K) is
//!
//! X(u_1, …, u_K) = Σ_{i_1=0}^{n_1} ⋯ Σ_{i_K=0}^{n_K} b_{i_1…i_K} B_{i_1}^{n_1}(u_1) ⋯ B_{i_K}^{n_K}(u_K),
//!
//! a curve for K = 1, a TPB-surface for K = 2 and a TPB-volume for K = 3 (Lasser §II). The
//! control points are stored **row-major, the last parameter's index fastest** (docs/FORMATS.md §3.1):
//! `points[(i_1·(n_2+1) + i_2)·(n_3+1) + i_3] = b_{i_1,i_2,i_3}`.
//!
//! Every algorithm is the univariate one of [`crate::curve`] applied to the *fibers* of the net
//! (the rows in one direction with all other indices fixed): "as a consequence of the tensor
//! product definition algorithms in u, in v and in w commute, and the result is independent of
//! the order" (Lasser §II). Implemented:
//!
//! * evaluation (de Casteljau per direction, [`TensorNet::eval`]; any order of directions,
//!   [`TensorNet::eval_in_order`]; and the explicit Bernstein sum [`TensorNet::eval_basis`]);
//! * partial derivatives ∂^r/∂u_d^r: n_d!/(n_d−r)! Δ_d^r b (Farin eq. (7) per direction);
//! * the blossom with one argument list per direction, and the partial blossoms
//!   b_{i,j}^{i+α,j+β}(u_{I^u}^α, v_{I^v}^β) of Lasser's Theorem 1 ([`TensorNet::polar`]):
//!   α de Casteljau steps in u with the arguments u_{I_1}, …, u_{I_α}, β steps in v, …; the
//!   point b_i^{i+α}(t_1, …, t_α) of a fiber is the blossom of the sub-polygon b_i, …, b_{i+α};
//! * the sub-patch over a box [s_1, t_1] × ⋯ × [s_K, t_K] (Bézier points b(s^{n−i}, t^i) per
//!   direction; Lasser: the auxiliary points b_{0,0}^{l,m}(u_{I^u}, v_{I^v}) of a line are the
//!   Bézier points of the surface over [u_0, u_1] × [v_0, v_1]);
//! * degree elevation per direction (Farin eq. (5));
//! * the product of two nets in tensor Bernstein form (the product formula of Lasser §II in
//!   each direction, [`multiply`]).
//!
//! A rational net ([`RationalTensorNet`]) is the polynomial net of its homogeneous points
//! (ω b, ω) followed by one projection (Lasser §IV).

use crate::bernstein::{self, bernstein_all_into, binomial, check_degree};
use crate::curve::{
    BezierCurve, blossom_slice, de_casteljau, elevate_points, falling_factorial,
    forward_differences,
};
use crate::point::{Hom, Point};
use crate::{Error, Result};

/// The largest number of control points a net may have (2²⁴ ≈ 16.8 million).
pub const MAX_POINTS: usize = 1 << 24;

/// The number of control points Π (n_d + 1) of a net of degree `degree`, checking every degree
/// against [`bernstein::MAX_DEGREE`] and the count against [`MAX_POINTS`].
pub fn net_size(degree: &[usize]) -> Result<usize> {
    let mut n: usize = 1;
    for (d, &deg) in degree.iter().enumerate() {
        if deg > bernstein::MAX_DEGREE {
            check_degree(&format!("degree in direction {d}"), deg)?;
        }
        n = n
            .checked_mul(deg + 1)
            .filter(|&n| n <= MAX_POINTS)
            .ok_or_else(|| Error::too_large("number of control points", usize::MAX, MAX_POINTS))?;
    }
    Ok(n)
}

fn size_of(degree: &[usize]) -> usize {
    degree.iter().map(|d| d + 1).product()
}

fn describe(degree: &[usize]) -> String {
    let parts: Vec<String> = degree.iter().map(|d| d.to_string()).collect();
    format!("({})", parts.join(", "))
}

/// A polynomial tensor-product Bézier net with K = `degree.len()` parameters (K = 0 is a
/// single point).
#[derive(Debug, Clone, PartialEq)]
pub struct TensorNet<P> {
    degree: Vec<usize>,
    points: Vec<P>,
}

impl<P: Point> TensorNet<P> {
    /// A net from its degree per direction and its control points (row-major, last index
    /// fastest). Errors: wrong count, a non-finite point, a degree over the limit.
    pub fn new(degree: Vec<usize>, points: Vec<P>) -> Result<Self> {
        let n = net_size(&degree)?;
        if points.len() != n {
            return Err(Error::count(
                format!("control points of a degree {} net", describe(&degree)),
                n,
                points.len(),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite_point() {
                return Err(Error::NonFinite(format!("control point {i} ({p:?})")));
            }
        }
        Ok(TensorNet { degree, points })
    }

    /// A net whose size is known to match (no checks beyond a debug assertion).
    pub(crate) fn from_parts(degree: Vec<usize>, points: Vec<P>) -> Self {
        debug_assert_eq!(points.len(), size_of(&degree));
        TensorNet { degree, points }
    }

    /// A curve as a one-parameter net.
    pub fn from_curve(c: &BezierCurve<P>) -> Self {
        TensorNet {
            degree: vec![c.degree()],
            points: c.points().to_vec(),
        }
    }

    /// The net with every control point equal to `p` (the constant map, written with degree
    /// `degree`).
    pub fn constant(degree: Vec<usize>, p: P) -> Result<Self> {
        let n = net_size(&degree)?;
        TensorNet::new(degree, vec![p; n])
    }

    /// The degree (n_1, …, n_K).
    pub fn degree(&self) -> &[usize] {
        &self.degree
    }

    /// The number of parameters K.
    pub fn params(&self) -> usize {
        self.degree.len()
    }

    /// The control points, row-major with the last index fastest.
    pub fn points(&self) -> &[P] {
        &self.points
    }

    /// Consumes the net, returning its control points.
    pub fn into_points(self) -> Vec<P> {
        self.points
    }

    /// The flat position of the multi-index `idx` (each `idx[d] ≤ n_d`).
    pub fn flat_index(&self, idx: &[usize]) -> usize {
        idx.iter()
            .zip(&self.degree)
            .fold(0, |acc, (&i, &n)| acc * (n + 1) + i)
    }

    /// The multi-index of the flat position `flat`.
    pub fn multi_index(&self, mut flat: usize) -> Vec<usize> {
        let mut idx = vec![0; self.degree.len()];
        for d in (0..self.degree.len()).rev() {
            let len = self.degree[d] + 1;
            idx[d] = flat % len;
            flat /= len;
        }
        idx
    }

    /// The control point b_{idx}.
    pub fn point(&self, idx: &[usize]) -> P {
        self.points[self.flat_index(idx)]
    }

    /// Applies `f` to every control point (e.g. an affine map of space, or the homogeneous
    /// embedding).
    pub fn map<Q: Point>(&self, f: impl FnMut(&P) -> Q) -> TensorNet<Q> {
        TensorNet {
            degree: self.degree.clone(),
            points: self.points.iter().map(f).collect(),
        }
    }

    fn check_dir(&self, dir: usize) -> Result<()> {
        if dir >= self.degree.len() {
            return Err(Error::Invalid(format!(
                "direction {dir} does not exist in a net with {} parameters",
                self.degree.len()
            )));
        }
        Ok(())
    }

    fn check_args(&self, what: &str, u: &[f64]) -> Result<()> {
        if u.len() != self.degree.len() {
            return Err(Error::count(
                format!("{what} of a {}-parameter net", self.degree.len()),
                self.degree.len(),
                u.len(),
            ));
        }
        Ok(())
    }

    /// Replaces every fiber in direction `dir` (the control points with all other indices
    /// fixed, in order of their index in `dir`) by `f(fiber)`, which must have `new_len`
    /// entries; the net's degree in `dir` becomes `new_len − 1`.
    fn map_fibers(&self, dir: usize, new_len: usize, mut f: impl FnMut(&[P]) -> Vec<P>) -> Self {
        let len = self.degree[dir] + 1;
        let outer: usize = self.degree[..dir].iter().map(|d| d + 1).product();
        let inner: usize = self.degree[dir + 1..].iter().map(|d| d + 1).product();
        let mut out = vec![P::zero(); outer * new_len * inner];
        let mut fiber = Vec::with_capacity(len);
        for o in 0..outer {
            for k in 0..inner {
                fiber.clear();
                fiber.extend((0..len).map(|i| self.points[(o * len + i) * inner + k]));
                let g = f(&fiber);
                debug_assert_eq!(g.len(), new_len);
                for (i, p) in g.into_iter().enumerate() {
                    out[(o * new_len + i) * inner + k] = p;
                }
            }
        }
        let mut degree = self.degree.clone();
        degree[dir] = new_len - 1;
        TensorNet {
            degree,
            points: out,
        }
    }

    /// Removes direction `dir` by evaluating it at `t` (de Casteljau on every fiber): the net
    /// of the remaining K − 1 parameters.
    pub fn contract(&self, dir: usize, t: f64) -> Result<Self> {
        self.check_dir(dir)?;
        let mut net = self.map_fibers(dir, 1, |f| vec![de_casteljau(f, t)]);
        net.degree.remove(dir);
        Ok(net)
    }

    /// X(u) by de Casteljau's algorithm, contracting the last direction first (its fibers are
    /// contiguous). `u.len()` must be K. Any real u (extrapolation outside [0, 1]^K).
    pub fn eval(&self, u: &[f64]) -> Result<P> {
        self.check_args("evaluation parameters", u)?;
        let mut cur = std::borrow::Cow::Borrowed(&self.points[..]);
        for d in (0..self.degree.len()).rev() {
            let len = self.degree[d] + 1;
            let next: Vec<P> = cur.chunks(len).map(|f| de_casteljau(f, u[d])).collect();
            cur = std::borrow::Cow::Owned(next);
        }
        Ok(cur[0])
    }

    /// X(u), contracting the directions in the given `order` (a permutation of 0..K). By the
    /// tensor-product structure every order gives the same point (Lasser §II).
    pub fn eval_in_order(&self, u: &[f64], order: &[usize]) -> Result<P> {
        self.check_args("evaluation parameters", u)?;
        let mut seen = vec![false; self.degree.len()];
        if order.len() != self.degree.len()
            || order
                .iter()
                .any(|&d| d >= seen.len() || std::mem::replace(&mut seen[d], true))
        {
            return Err(Error::Invalid(format!(
                "{order:?} is not a permutation of the {} directions",
                self.degree.len()
            )));
        }
        // Contracting direction d renumbers the later ones.
        let mut net = self.clone();
        let mut alive: Vec<usize> = (0..self.degree.len()).collect();
        for &d in order {
            let pos = alive.iter().position(|&a| a == d).unwrap_or(0);
            net = net.contract(pos, u[d])?;
            alive.remove(pos);
        }
        Ok(net.points[0])
    }

    /// X(u) by the explicit tensor Bernstein sum Σ b_I Π_d B_{I_d}^{n_d}(u_d) (all B_i^n(u_d)
    /// by the stable recursion, no allocation per fiber). The independent route to
    /// [`Self::eval`], and the fast evaluator for u inside [0, 1]^K.
    pub fn eval_basis(&self, u: &[f64]) -> Result<P> {
        self.check_args("evaluation parameters", u)?;
        let k = self.degree.len();
        let mut basis: Vec<Vec<f64>> = self.degree.iter().map(|&n| vec![0.0; n + 1]).collect();
        for (b, &t) in basis.iter_mut().zip(u) {
            bernstein_all_into(t, b);
        }
        if k == 0 {
            return Ok(self.points[0]);
        }
        // Contract the last direction on contiguous rows, then the earlier ones on the
        // (short) vector of partial sums.
        let last = &basis[k - 1];
        let mut cur: Vec<P> = self
            .points
            .chunks(last.len())
            .map(|row| {
                row.iter()
                    .zip(last)
                    .fold(P::zero(), |acc, (&p, &w)| acc + p * w)
            })
            .collect();
        for d in (0..k - 1).rev() {
            let b = &basis[d];
            cur = cur
                .chunks(b.len())
                .map(|row| {
                    row.iter()
                        .zip(b)
                        .fold(P::zero(), |acc, (&p, &w)| acc + p * w)
                })
                .collect();
        }
        Ok(cur[0])
    }

    /// The net of the partial derivative ∂/∂u_dir: degree n − 1 in `dir`, control points
    /// n·(b_{…,i+1,…} − b_{…,i,…}) (Farin eq. (7) on every fiber). Degree 0 gives the zero net.
    pub fn derivative(&self, dir: usize) -> Result<Self> {
        self.derivative_n(dir, 1)
    }

    /// The net of ∂^r/∂u_dir^r: n!/(n−r)! Δ^r on every fiber, degree max(n − r, 0).
    pub fn derivative_n(&self, dir: usize, r: usize) -> Result<Self> {
        self.check_dir(dir)?;
        let n = self.degree[dir];
        if r > n {
            return Ok(self.map_fibers(dir, 1, |_| vec![P::zero()]));
        }
        let c = falling_factorial(n, r);
        Ok(self.map_fibers(dir, n - r + 1, |f| {
            forward_differences(f, r)
                .into_iter()
                .map(|p| p * c)
                .collect()
        }))
    }

    /// The mixed partial derivative ∂^{|r|} X / ∂u_1^{r_1} ⋯ ∂u_K^{r_K} at u.
    pub fn partial_at(&self, u: &[f64], orders: &[usize]) -> Result<P> {
        self.check_args("evaluation parameters", u)?;
        if orders.len() != self.degree.len() {
            return Err(Error::count(
                "derivative orders",
                self.degree.len(),
                orders.len(),
            ));
        }
        let mut net = std::borrow::Cow::Borrowed(self);
        for (d, &r) in orders.iter().enumerate() {
            if r > 0 {
                net = std::borrow::Cow::Owned(net.derivative_n(d, r)?);
            }
        }
        net.eval(u)
    }

    /// The partial blossoms of Lasser's Theorem 1: in each direction d, `args[d].len() = α_d ≤
    /// n_d` de Casteljau steps with the parameters `args[d]` (level q uses `args[d][q]`). The
    /// result is the net b_{i}^{i+α}(args) of degree (n_1 − α_1, …, n_K − α_K). With
    /// α = n it is the single blossom value ([`Self::blossom`]).
    ///
    /// The point b_i^{i+α}(t_1, …, t_α) of a fiber is the blossom of the sub-polygon
    /// b_i, …, b_{i+α} at (t_1, …, t_α) (computed by [`blossom_slice`]); it is symmetric in the
    /// arguments of one direction, and steps in different directions commute.
    pub fn polar(&self, args: &[Vec<f64>]) -> Result<Self> {
        if args.len() != self.degree.len() {
            return Err(Error::count(
                format!(
                    "blossom argument lists of a {}-parameter net",
                    self.degree.len()
                ),
                self.degree.len(),
                args.len(),
            ));
        }
        for (d, a) in args.iter().enumerate() {
            if a.len() > self.degree[d] {
                return Err(Error::Invalid(format!(
                    "{} blossom arguments in direction {d}, but the degree there is {}",
                    a.len(),
                    self.degree[d]
                )));
            }
            check_finite_args(d, a)?;
        }
        let mut net = std::borrow::Cow::Borrowed(self);
        for (d, a) in args.iter().enumerate() {
            if a.is_empty() {
                continue;
            }
            let alpha = a.len();
            let new_len = net.degree[d] + 1 - alpha;
            net = std::borrow::Cow::Owned(net.map_fibers(d, new_len, |f| {
                (0..new_len)
                    .map(|i| blossom_slice(&f[i..=i + alpha], a))
                    .collect()
            }));
        }
        Ok(net.into_owned())
    }

    /// The blossom (polar form) b(args_1; …; args_K) with `args[d].len() = n_d`: symmetric in
    /// the arguments of each direction, affine in each, and X(u) = b(u_1^{n_1}; …; u_K^{n_K}).
    pub fn blossom(&self, args: &[Vec<f64>]) -> Result<P> {
        for (d, a) in args.iter().enumerate() {
            if let Some(&n) = self.degree.get(d)
                && a.len() != n
            {
                return Err(Error::count(
                    format!("blossom arguments in direction {d}"),
                    n,
                    a.len(),
                ));
            }
        }
        Ok(self.polar(args)?.points[0])
    }

    /// The sub-patch over the box Π [s_d, t_d] (`ranges[d] = (s_d, t_d)`), reparametrised to
    /// [0, 1]^K: per direction the Bézier points b(s^{n−i}, t^i) of the curve segment. With
    /// s_d > t_d the patch runs backwards in that direction.
    pub fn subpatch(&self, ranges: &[(f64, f64)]) -> Result<Self> {
        if ranges.len() != self.degree.len() {
            return Err(Error::count(
                "parameter ranges of a sub-patch",
                self.degree.len(),
                ranges.len(),
            ));
        }
        for (d, &(s, t)) in ranges.iter().enumerate() {
            check_finite_args(d, &[s, t])?;
        }
        let mut net = self.clone();
        for (d, &(s, t)) in ranges.iter().enumerate() {
            let len = net.degree[d] + 1;
            net = net.map_fibers(d, len, |f| {
                BezierCurve::from_points_unchecked(f.to_vec())
                    .segment(s, t)
                    .into_points()
            });
        }
        Ok(net)
    }

    /// Degree elevation by `r` in direction `dir` (Farin eq. (5) on every fiber).
    pub fn elevate(&self, dir: usize, r: usize) -> Result<Self> {
        self.check_dir(dir)?;
        let n = self.degree[dir] + r;
        check_degree(&format!("elevated degree in direction {dir}"), n)?;
        let mut degree = self.degree.clone();
        degree[dir] = n;
        net_size(&degree)?;
        Ok(self.map_fibers(dir, n + 1, |f| elevate_points(f, r)))
    }

    /// Degree elevation to `target` (each `target[d] ≥ n_d`).
    pub fn elevate_to(&self, target: &[usize]) -> Result<Self> {
        if target.len() != self.degree.len() {
            return Err(Error::count(
                "target degrees",
                self.degree.len(),
                target.len(),
            ));
        }
        let mut net = self.clone();
        for (d, &t) in target.iter().enumerate() {
            if t < self.degree[d] {
                return Err(Error::Invalid(format!(
                    "cannot elevate degree {} to {t} in direction {d}",
                    self.degree[d]
                )));
            }
            net = net.elevate(d, t - self.degree[d])?;
        }
        Ok(net)
    }
}

fn check_finite_args(dir: usize, a: &[f64]) -> Result<()> {
    crate::error::check_finite(&format!("parameter in direction {dir}"), a.iter().copied())
}

/// Multiplies the entries of a net (row-major, degree `degree`) by Π_d C(n_d, i_d): the
/// coefficients in the *scaled* Bernstein basis Π_d u_d^{i_d} (1 − u_d)^{n_d − i_d}, in which
/// products of polynomials are plain convolutions.
pub(crate) fn scale_binomials<P: Point>(degree: &[usize], values: &mut [P], inverse: bool) {
    let f = binomial_weights(degree);
    for (v, &c) in values.iter_mut().zip(&f) {
        *v = *v * if inverse { 1.0 / c } else { c };
    }
}

/// Π_d C(n_d, i_d) for every multi-index of a net of degree `degree`, row-major.
pub(crate) fn binomial_weights(degree: &[usize]) -> Vec<f64> {
    let mut f = vec![1.0];
    for &n in degree {
        let row: Vec<f64> = (0..=n).map(|i| binomial(n, i)).collect();
        f = f
            .iter()
            .flat_map(|&a| row.iter().map(move |&b| a * b))
            .collect();
    }
    f
}

/// Flat offsets Σ_d i_d·stride_d of every multi-index of a net of degree `deg`, with the
/// strides of a net of degree `into` (each `into[d] ≥ deg[d]`).
pub(crate) fn offsets_into(deg: &[usize], into: &[usize]) -> Vec<usize> {
    let mut strides = vec![1usize; into.len()];
    for d in (0..into.len().saturating_sub(1)).rev() {
        strides[d] = strides[d + 1] * (into[d + 1] + 1);
    }
    let mut out = Vec::with_capacity(size_of(deg));
    let mut idx = vec![0usize; deg.len()];
    loop {
        out.push(idx.iter().zip(&strides).map(|(i, s)| i * s).sum());
        let mut d = deg.len();
        loop {
            if d == 0 {
                return out;
            }
            d -= 1;
            idx[d] += 1;
            if idx[d] <= deg[d] {
                break;
            }
            idx[d] = 0;
        }
    }
}

/// out += a ∗ b, the multivariate convolution of scalar coefficients `a` (degree `da`) and
/// point coefficients `b` (degree `db`), written into `out` of degree `da + db`. In the scaled
/// Bernstein basis this is the product of the polynomials.
pub(crate) fn convolve_acc<P: Point>(
    a: &[f64],
    da: &[usize],
    b: &[P],
    db: &[usize],
    out: &mut [P],
) {
    if da.is_empty() {
        for (o, &p) in out.iter_mut().zip(b) {
            *o = *o + p * a[0];
        }
        return;
    }
    // Fast paths without index tables for one and two parameters.
    if da.len() == 1 {
        for (i, &x) in a.iter().enumerate() {
            if x != 0.0 {
                for (o, &p) in out[i..i + b.len()].iter_mut().zip(b) {
                    *o = *o + p * x;
                }
            }
        }
        return;
    }
    if da.len() == 2 {
        let (ra, rb) = (da[1] + 1, db[1] + 1);
        let ro = ra + rb - 1;
        for (ia, &x) in a.iter().enumerate() {
            if x == 0.0 {
                continue;
            }
            let (i0, i1) = (ia / ra, ia % ra);
            for (j0, src) in b.chunks_exact(rb).enumerate() {
                let base = (i0 + j0) * ro + i1;
                for (o, &p) in out[base..base + rb].iter_mut().zip(src) {
                    *o = *o + p * x;
                }
            }
        }
        return;
    }
    let dout: Vec<usize> = da.iter().zip(db).map(|(x, y)| x + y).collect();
    let oa = offsets_into(da, &dout);
    // Rows of b along the last direction are contiguous in b and in out.
    let k = db.len() - 1;
    let row = db[k] + 1;
    let mut row_deg = db.to_vec();
    row_deg[k] = 0;
    let ob = offsets_into(&row_deg, &dout);
    for (ia, &x) in a.iter().enumerate() {
        if x == 0.0 {
            continue;
        }
        let base = oa[ia];
        for (r, &off) in ob.iter().enumerate() {
            let src = &b[r * row..(r + 1) * row];
            let dst = &mut out[base + off..base + off + row];
            for (d, &s) in dst.iter_mut().zip(src) {
                *d = *d + s * x;
            }
        }
    }
}

/// The product of a scalar polynomial `a` and a point-valued polynomial `b`, both K-parameter
/// nets in tensor Bernstein form: by the product formula in every direction (Lasser §II),
///
/// c_R = Σ_{I+J=R} Π_d [C(m_d, I_d) C(n_d, J_d) / C(m_d+n_d, R_d)] a_I b_J,
///
/// of degree m + n. For K = 1 this is [`bernstein::multiply`].
pub fn multiply<P: Point>(a: &TensorNet<f64>, b: &TensorNet<P>) -> Result<TensorNet<P>> {
    if a.params() != b.params() {
        return Err(Error::Shape(format!(
            "cannot multiply a {}-parameter net by a {}-parameter net",
            a.params(),
            b.params()
        )));
    }
    let deg: Vec<usize> = a.degree.iter().zip(&b.degree).map(|(x, y)| x + y).collect();
    let n = net_size(&deg)?;
    if a.params() == 1 {
        return Ok(TensorNet::from_parts(
            deg,
            bernstein::multiply(&a.points, &b.points),
        ));
    }
    let mut sa = a.points.clone();
    scale_binomials(&a.degree, &mut sa, false);
    let mut sb = b.points.clone();
    scale_binomials(&b.degree, &mut sb, false);
    let mut out = vec![P::zero(); n];
    convolve_acc(&sa, &a.degree, &sb, &b.degree, &mut out);
    scale_binomials(&deg, &mut out, true);
    Ok(TensorNet::from_parts(deg, out))
}

/// A rational tensor-product Bézier net Σ ω_I b_I B_I / Σ ω_I B_I (Lasser §IV), held as the
/// polynomial net of its homogeneous points (ω_I b_I, ω_I).
#[derive(Debug, Clone, PartialEq)]
pub struct RationalTensorNet<P> {
    hom: TensorNet<Hom<P>>,
}

impl<P: Point> RationalTensorNet<P> {
    /// A rational net from Euclidean control points and positive finite weights (one per
    /// point).
    pub fn new(degree: Vec<usize>, points: Vec<P>, weights: Vec<f64>) -> Result<Self> {
        let hom = crate::point::homogenize("a rational net", points, weights)?;
        Ok(RationalTensorNet {
            hom: TensorNet::new(degree, hom)?,
        })
    }

    /// From a homogeneous net (weights not checked for sign).
    pub fn from_homogeneous(hom: TensorNet<Hom<P>>) -> Self {
        RationalTensorNet { hom }
    }

    /// The homogeneous polynomial net.
    pub fn homogeneous(&self) -> &TensorNet<Hom<P>> {
        &self.hom
    }

    /// The degree per direction.
    pub fn degree(&self) -> &[usize] {
        self.hom.degree()
    }

    /// The number of parameters K.
    pub fn params(&self) -> usize {
        self.hom.params()
    }

    /// The Euclidean control points b_I.
    pub fn points(&self) -> Vec<P> {
        self.hom.points().iter().map(Hom::project).collect()
    }

    /// The weights ω_I.
    pub fn weights(&self) -> Vec<f64> {
        self.hom.points().iter().map(|h| h.w).collect()
    }

    /// X(u): homogeneous de Casteljau, then projection.
    pub fn eval(&self, u: &[f64]) -> Result<P> {
        let h = self.hom.eval(u)?;
        project_checked(h)
    }

    /// The mixed partial derivative ∂^{|r|}X/∂u^r at u, from the homogeneous partials by the
    /// Leibniz rule: with X = A/ω, A^{(r)} = Σ_{s ≤ r} C(r, s) ω^{(s)} X^{(r−s)} (multi-index
    /// binomials), so X^{(r)} = (A^{(r)} − Σ_{0 ≠ s ≤ r} C(r, s) ω^{(s)} X^{(r−s)}) / ω.
    pub fn partial_at(&self, u: &[f64], orders: &[usize]) -> Result<P> {
        if orders.len() != self.params() {
            return Err(Error::count(
                "derivative orders",
                self.params(),
                orders.len(),
            ));
        }
        // All multi-indices s ≤ r, in an order where s' ≤ s comes before s (row-major).
        let box_deg = orders.to_vec();
        let cnt = net_size(&box_deg)?;
        let grid = TensorNet::from_parts(box_deg, vec![0.0f64; cnt]);
        let mut h = Vec::with_capacity(cnt);
        for f in 0..cnt {
            h.push(self.hom.partial_at(u, &grid.multi_index(f))?);
        }
        let w0 = h[0].w;
        if w0 == 0.0 {
            return Err(Error::Weight(format!("the weight vanishes at {u:?}")));
        }
        let mut xs: Vec<P> = Vec::with_capacity(cnt);
        for f in 0..cnt {
            let q = grid.multi_index(f);
            let mut a = h[f].wp;
            for g in 1..=f {
                let s = grid.multi_index(g);
                if s.iter().zip(&q).all(|(a, b)| a <= b) {
                    let c: f64 = s
                        .iter()
                        .zip(&q)
                        .map(|(&si, &qi)| binomial(qi, si))
                        .product();
                    let rest: Vec<usize> = q.iter().zip(&s).map(|(a, b)| a - b).collect();
                    a = a - xs[grid.flat_index(&rest)] * (c * h[g].w);
                }
            }
            xs.push(a * (1.0 / w0));
        }
        Ok(xs[cnt - 1])
    }

    /// The blossom of the homogeneous net, projected.
    pub fn blossom(&self, args: &[Vec<f64>]) -> Result<P> {
        project_checked(self.hom.blossom(args)?)
    }

    /// The sub-patch over a box (see [`TensorNet::subpatch`]).
    pub fn subpatch(&self, ranges: &[(f64, f64)]) -> Result<Self> {
        Ok(RationalTensorNet {
            hom: self.hom.subpatch(ranges)?,
        })
    }

    /// Degree elevation by `r` in direction `dir`.
    pub fn elevate(&self, dir: usize, r: usize) -> Result<Self> {
        Ok(RationalTensorNet {
            hom: self.hom.elevate(dir, r)?,
        })
    }
}

fn project_checked<P: Point>(h: Hom<P>) -> Result<P> {
    if h.w == 0.0 {
        return Err(Error::Weight(
            "the weight vanishes at this parameter".into(),
        ));
    }
    Ok(h.project())
}

/// A tensor-product Bézier map, polynomial or rational: what the command line and the editor
/// hand to [`crate::compose`].
#[derive(Debug, Clone, PartialEq)]
pub enum TensorMap<P> {
    /// A polynomial net.
    Polynomial(TensorNet<P>),
    /// A rational net.
    Rational(RationalTensorNet<P>),
}

impl<P: Point> TensorMap<P> {
    /// A polynomial map, or a rational one when `weights` is given.
    pub fn new(degree: Vec<usize>, points: Vec<P>, weights: Option<Vec<f64>>) -> Result<Self> {
        Ok(match weights {
            None => TensorMap::Polynomial(TensorNet::new(degree, points)?),
            Some(w) => TensorMap::Rational(RationalTensorNet::new(degree, points, w)?),
        })
    }

    /// The degree per direction.
    pub fn degree(&self) -> &[usize] {
        match self {
            TensorMap::Polynomial(n) => n.degree(),
            TensorMap::Rational(n) => n.degree(),
        }
    }

    /// The number of parameters.
    pub fn params(&self) -> usize {
        self.degree().len()
    }

    /// Whether the map is rational.
    pub fn is_rational(&self) -> bool {
        matches!(self, TensorMap::Rational(_))
    }

    /// The Euclidean control points.
    pub fn points(&self) -> Vec<P> {
        match self {
            TensorMap::Polynomial(n) => n.points().to_vec(),
            TensorMap::Rational(n) => n.points(),
        }
    }

    /// The weights (`None` for a polynomial map).
    pub fn weights(&self) -> Option<Vec<f64>> {
        match self {
            TensorMap::Polynomial(_) => None,
            TensorMap::Rational(n) => Some(n.weights()),
        }
    }

    /// The homogeneous net (weight 1 everywhere for a polynomial map).
    pub fn homogeneous(&self) -> TensorNet<Hom<P>> {
        match self {
            TensorMap::Polynomial(n) => n.map(|&p| Hom { wp: p, w: 1.0 }),
            TensorMap::Rational(n) => n.homogeneous().clone(),
        }
    }

    /// X(u).
    pub fn eval(&self, u: &[f64]) -> Result<P> {
        match self {
            TensorMap::Polynomial(n) => n.eval(u),
            TensorMap::Rational(n) => n.eval(u),
        }
    }
}

impl<P: Point> From<TensorNet<P>> for TensorMap<P> {
    fn from(n: TensorNet<P>) -> Self {
        TensorMap::Polynomial(n)
    }
}

impl<P: Point> From<RationalTensorNet<P>> for TensorMap<P> {
    fn from(n: RationalTensorNet<P>) -> Self {
        TensorMap::Rational(n)
    }
}

#[cfg(test)]
mod tests;
