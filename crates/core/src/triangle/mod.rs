//! Bernstein–Bézier polynomials over triangles (Farin 1980, §§II–V).
//!
//! A patch of degree n over the domain triangle T = (P1, P2, P3) is
//! `X(u) = Σ_{i+j+k=n} b_{ijk} B^n_{ijk}(u)`, `B^n_{ijk}(u) = n!/(i! j! k!) uⁱ vʲ wᵏ`
//! (Farin eqs. (20), (24)), with barycentric coordinates u = (u, v, w), u + v + w = 1.
//! The ordinates `b_{ijk}` may be scalars (Farin's *functional* patches, the graph over the
//! plane) or points of any [`Point`] type.
//!
//! **Index order (fixed, docs/FORMATS.md §3.2):** `b_{i,j,k}` sits at (i·P1 + j·P2 + k·P3)/n and the
//! list is ordered `for k in 0..=n { for j in 0..=n-k { i = n-j-k } }`: first the row on the
//! edge P1P2 (k = 0) from P1 to P2, then the rows parallel to it, ending at b_{0,0,n}. See
//! [`index`], [`multi_index`], [`multi_indices`].
//!
//! Implemented here (the module map is `join` for C^r neighbours, `continuity` for the
//! checker, `mesh` for triangulations and piecewise patches, `dimension` for spline spaces):
//!
//! * evaluation by de Casteljau's algorithm `b^r_i = u b^{r−1}_{i+a1} + v b^{r−1}_{i+a2} +
//!   w b^{r−1}_{i+a3}` (Theorem 4, eq. (33)) — [`TrianglePatch::eval`] — and by the explicit
//!   Bernstein sum (24) — [`TrianglePatch::eval_sum`];
//! * the blossom (polar form) `b(u_1, …, u_n)`: de Casteljau with a different barycentric
//!   argument on each level; symmetric and multi-affine, `X(u) = b(u, …, u)`, and
//!   `b_{ijk} = b(a1ⁱ, a2ʲ, a3ᵏ)` with the vertices a1 = (1,0,0), a2, a3;
//! * degree elevation `b*_{ijk} = (i b_{i−1,j,k} + j b_{i,j−1,k} + k b_{i,j,k−1})/(n+1)`
//!   (eq. (25); the OCR prints `i+1` etc. in the subscripts, the derivation and the test
//!   "elevation preserves values" give `−1`);
//! * the r-th directional derivative with respect to a barycentric direction u̇ (u̇ + v̇ + ẇ =
//!   0, or any triple — Farin's Remark (a) after Theorem 1) both ways: n − r de Casteljau
//!   steps with u then r steps with u̇ (eq. (35)), or r steps with u̇ then n − r with u
//!   (eq. (36)); mixed derivatives in several directions `n!/(n−r)! b(u^{n−r}, u̇_1, …, u̇_r)`;
//! * cross-boundary derivatives along an edge, a univariate polynomial of degree n − r in the
//!   edge parameter (eq. (37)), and the boundary curves themselves;
//! * subdivision at an interior point (three patches) and at an edge point (two patches),
//!   read off the de Casteljau levels (`b^i_{0jk}(u)` is the ordinate `c_{ijk}` of the piece
//!   over (U, P2, P3), and cyclically);
//! * cartesian ⇄ barycentric conversion on a [`Domain`], with a typed error for a degenerate
//!   triangle.
//!
//! Barycentric coordinates and directions are [`DVec3`] `(u, v, w)` ([`Bary`]).
//!
//! # The API the editor's triangles workspace calls
//!
//! * One patch: [`TrianglePatch::with_domain`] (ordinates in the fixed order, a [`Domain`]);
//!   [`TrianglePatch::abscissae`] gives where each ordinate sits in the plane (the Bézier net's
//!   abscissae, to draw and pick); [`TrianglePatch::eval`] / [`TrianglePatch::eval_at`] for
//!   the surface, [`TrianglePatch::de_casteljau_levels`] for the animated construction
//!   (Fig. 5), [`TrianglePatch::gradient`] and [`TrianglePatch::derivative`] for tangent planes,
//!   [`TrianglePatch::boundary_curve`], [`TrianglePatch::subdivide`] /
//!   [`TrianglePatch::subdivide_edge`], [`TrianglePatch::elevate`].
//! * A neighbour: [`join::join_at`]`(patch, p4, r, FreeOrdinates::Extension)` returns the
//!   neighbour over (P1, P2, P4) and the `determined` flags (rows k ≤ r; draw them locked);
//!   `FreeOrdinates::Values` fills the free ones with the user's values.
//!   [`continuity::check_continuity`] reports the jumps of the cross-boundary derivatives of
//!   each order and the order attained (for a status line).
//! * A spline over a triangulation: [`mesh::Triangulation::new`] (validated; typed errors) or
//!   [`mesh::Triangulation::delaunay`]; [`dimension::SplineSpace::new`]`(mesh, n, r)`;
//!   global ordinates `x` with positions [`dimension::SplineSpace::abscissae`];
//!   [`dimension::SplineSpace::patches`]`(&x)` for drawing, and while the user drags ordinate
//!   `id`: build `let p = space.projector()?` once (a sparse QR factorisation), on the first
//!   mouse move `let (y, col) = p.drag_start(&x, id)?` (the nearest C^r spline that keeps the
//!   dragged value, and that ordinate's projector column), then per mouse move
//!   `col.step(&mut y, value)?` (O(N): microseconds even on a thousand triangles — see
//!   `benches/projector.rs`); `p.project_fixed(&x, &[id])` projects an arbitrary x.
//!   [`dimension::SplineSpace::report`] gives the exact dimension beside Farin's and
//!   Schumaker's counts, and `analysis.determining_set` the ordinates that may be chosen
//!   freely.

pub mod clough_tocher;
pub mod continuity;
pub mod dimension;
pub mod exact;
pub mod interpolate;
pub mod join;
pub mod mesh;
pub mod scattered;

use crate::bernstein::{binomial, check_degree};
use crate::curve::{BezierCurve, falling_factorial};
use crate::point::Point;
use crate::{Error, Result};
use glam::{DVec2, DVec3};

/// Barycentric coordinates (u, v, w) with respect to (P1, P2, P3), or a barycentric direction
/// (u̇, v̇, ẇ) (sum 0).
pub type Bary = DVec3;

/// The vertices a1 = (1,0,0), a2 = (0,1,0), a3 = (0,0,1) in barycentric coordinates.
pub const VERTICES: [Bary; 3] = [DVec3::X, DVec3::Y, DVec3::Z];

/// Number of ordinates of a degree-n patch, (n+1)(n+2)/2.
pub const fn ordinate_count(n: usize) -> usize {
    (n + 1) * (n + 2) / 2
}

/// Position of `b_{i,j,k}` (i = n − j − k) in the fixed order of docs/FORMATS.md §3.2:
/// `k(n+1) − k(k−1)/2 + j`. Only j and k are needed; the caller guarantees j + k ≤ n.
#[inline]
pub const fn index(n: usize, j: usize, k: usize) -> usize {
    k * (n + 1) - (k * k.saturating_sub(1)) / 2 + j
}

/// Position of the multi-index `[i, j, k]` (i + j + k = n), or `None` when the sum is not n.
pub fn index_of(n: usize, ijk: [usize; 3]) -> Option<usize> {
    (ijk[0] + ijk[1] + ijk[2] == n).then(|| index(n, ijk[1], ijk[2]))
}

/// The multi-index `[i, j, k]` at position `pos` of a degree-n list (`pos <
/// ordinate_count(n)`; larger positions give `None`).
pub fn multi_index(n: usize, pos: usize) -> Option<[usize; 3]> {
    if pos >= ordinate_count(n) {
        return None;
    }
    let mut start = 0;
    for k in 0..=n {
        let len = n - k + 1;
        if pos < start + len {
            let j = pos - start;
            return Some([n - j - k, j, k]);
        }
        start += len;
    }
    None
}

/// All multi-indices `[i, j, k]` of degree n in the fixed order.
pub fn multi_indices(n: usize) -> Vec<[usize; 3]> {
    let mut v = Vec::with_capacity(ordinate_count(n));
    for k in 0..=n {
        for j in 0..=n - k {
            v.push([n - j - k, j, k]);
        }
    }
    v
}

/// The trinomial coefficient n!/(i! j! k!) as `f64`.
pub fn trinomial(ijk: [usize; 3]) -> f64 {
    let n = ijk[0] + ijk[1] + ijk[2];
    binomial(n, ijk[0]) * binomial(n - ijk[0], ijk[1])
}

/// All Bernstein polynomials B^n_{ijk}(u) (eq. (20)) in the fixed order, by the recursion of
/// Lemma 3 (eq. (31)); they sum to (u + v + w)ⁿ (= 1 for barycentric coordinates).
pub fn bernstein_all(n: usize, u: Bary) -> Vec<f64> {
    // Degree-m values from degree m−1: B^m_{ijk} = u B_{i−1,j,k} + v B_{i,j−1,k} + w B_{i,j,k−1}.
    let mut b = vec![1.0];
    for m in 1..=n {
        let mut next = vec![0.0; ordinate_count(m)];
        for k in 0..=m - 1 {
            for j in 0..=m - 1 - k {
                let x = b[index(m - 1, j, k)];
                next[index(m, j, k)] += u.x * x;
                next[index(m, j + 1, k)] += u.y * x;
                next[index(m, j, k + 1)] += u.z * x;
            }
        }
        b = next;
    }
    b
}

/// One de Casteljau step (eq. (33)) on a degree-m net held in `b[..ordinate_count(m)]`, in
/// place: afterwards `b[..ordinate_count(m−1)]` holds `u·b_{i+a1} + v·b_{i+a2} + w·b_{i+a3}`.
/// `m = 0` does nothing.
pub fn casteljau_step<P: Point>(b: &mut [P], m: usize, u: Bary) {
    if m == 0 {
        return;
    }
    // Writing position k·m − k(k−1)/2 + j never exceeds the positions still to be read.
    let mut out = 0;
    for k in 0..m {
        let s = index(m, 0, k);
        let s1 = index(m, 0, k + 1);
        for j in 0..m - k {
            b[out] = b[s + j] * u.x + b[s + j + 1] * u.y + b[s1 + j] * u.z;
            out += 1;
        }
    }
}

/// The blossom of a degree-n net (`points.len() = ordinate_count(n)`) at `args` (level r of
/// de Casteljau uses `args[r]`; missing arguments stop early, leaving `points[0]` of the
/// partial level).
pub fn blossom_slice<P: Point>(points: &[P], n: usize, args: &[Bary]) -> P {
    let mut b = points.to_vec();
    for (level, a) in args.iter().take(n).enumerate() {
        casteljau_step(&mut b, n - level, *a);
    }
    b.first().copied().unwrap_or_else(P::zero)
}

/// A planar domain triangle (P1, P2, P3) with non-zero area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    vertices: [DVec2; 3],
}

impl Domain {
    /// The triangle (P1, P2, P3); an error if a vertex is not finite or the triangle is
    /// degenerate (its area is below 1e−14 times the square of its longest edge).
    pub fn new(p1: DVec2, p2: DVec2, p3: DVec2) -> Result<Self> {
        for (i, p) in [p1, p2, p3].iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::NonFinite(format!("domain vertex P{} ({p})", i + 1)));
            }
        }
        let a2 = (p2 - p1).perp_dot(p3 - p1);
        let scale = (p2 - p1)
            .length_squared()
            .max((p3 - p2).length_squared())
            .max((p1 - p3).length_squared());
        if a2.abs() <= 1e-14 * scale || scale == 0.0 {
            return Err(Error::Degenerate(format!(
                "domain triangle ({p1}, {p2}, {p3}) has zero area (its vertices are collinear)"
            )));
        }
        Ok(Domain {
            vertices: [p1, p2, p3],
        })
    }

    /// From an array of three vertices.
    pub fn from_array(v: [DVec2; 3]) -> Result<Self> {
        Domain::new(v[0], v[1], v[2])
    }

    /// The vertices (P1, P2, P3).
    pub fn vertices(&self) -> [DVec2; 3] {
        self.vertices
    }

    /// Twice the signed area, (P2 − P1) × (P3 − P1) (positive when counter-clockwise).
    pub fn signed_area2(&self) -> f64 {
        let [p1, p2, p3] = self.vertices;
        (p2 - p1).perp_dot(p3 - p1)
    }

    /// Barycentric coordinates of the point p: u = [P P2 P3]/[P1 P2 P3], v = [P1 P P3]/[…],
    /// w = [P1 P2 P]/[…] (signed areas; Farin §II.1). Points outside T have a negative
    /// coordinate.
    pub fn barycentric(&self, p: DVec2) -> Bary {
        let [p1, p2, p3] = self.vertices;
        let a = self.signed_area2();
        let u = (p2 - p).perp_dot(p3 - p) / a;
        let v = (p3 - p).perp_dot(p1 - p) / a;
        DVec3::new(u, v, 1.0 - u - v)
    }

    /// The cartesian point u·P1 + v·P2 + w·P3.
    pub fn cartesian(&self, u: Bary) -> DVec2 {
        let [p1, p2, p3] = self.vertices;
        p1 * u.x + p2 * u.y + p3 * u.z
    }

    /// The barycentric direction (u̇, v̇, ẇ), summing to 0, of the plane vector d:
    /// d = u̇·P1 + v̇·P2 + ẇ·P3.
    pub fn direction(&self, d: DVec2) -> Bary {
        let [p1, p2, p3] = self.vertices;
        let a = self.signed_area2();
        let du = (p2 - p1).perp_dot(p3 - p1);
        debug_assert!(du != 0.0);
        // Solve d = v̇ (P2 − P1) + ẇ (P3 − P1), u̇ = −v̇ − ẇ.
        let v = d.perp_dot(p3 - p1) / a;
        let w = (p2 - p1).perp_dot(d) / a;
        DVec3::new(-v - w, v, w)
    }

    /// The plane vector u̇·P1 + v̇·P2 + ẇ·P3 of a barycentric direction.
    pub fn vector(&self, d: Bary) -> DVec2 {
        self.cartesian(d)
    }

    /// Whether the point p lies in the closed triangle, up to `tol` in barycentric units.
    pub fn contains(&self, p: DVec2, tol: f64) -> bool {
        let b = self.barycentric(p);
        b.x >= -tol && b.y >= -tol && b.z >= -tol
    }

    /// The domain with its vertices relabelled: vertex m of the result is `P_{perm[m]}`.
    pub fn permuted(&self, perm: [usize; 3]) -> Domain {
        Domain {
            vertices: perm.map(|m| self.vertices[m]),
        }
    }
}

/// A Bézier polynomial of degree n over a triangle (Farin's `B_n φ`, eq. (24)), with
/// ordinates of any [`Point`] type in the fixed order of docs/FORMATS.md §3.2, and an optional planar
/// [`Domain`] (needed only for cartesian queries).
#[derive(Debug, Clone, PartialEq)]
pub struct TrianglePatch<P> {
    degree: usize,
    points: Vec<P>,
    domain: Option<Domain>,
}

impl<P: Point> TrianglePatch<P> {
    /// A patch of degree `degree` from its (n+1)(n+2)/2 ordinates (finite, degree ≤
    /// [`crate::bernstein::MAX_DEGREE`]).
    pub fn new(degree: usize, points: Vec<P>) -> Result<Self> {
        check_degree("triangle degree", degree)?;
        if points.len() != ordinate_count(degree) {
            return Err(Error::count(
                format!("ordinates of a degree-{degree} triangle patch"),
                ordinate_count(degree),
                points.len(),
            ));
        }
        for (pos, p) in points.iter().enumerate() {
            if !p.is_finite_point() {
                let [i, j, k] = multi_index(degree, pos).unwrap_or([0; 3]);
                return Err(Error::NonFinite(format!(
                    "ordinate b_({i},{j},{k}) = {p:?}"
                )));
            }
        }
        Ok(TrianglePatch {
            degree,
            points,
            domain: None,
        })
    }

    /// [`Self::new`] with a domain triangle.
    pub fn with_domain(degree: usize, points: Vec<P>, domain: Domain) -> Result<Self> {
        let mut p = Self::new(degree, points)?;
        p.domain = Some(domain);
        Ok(p)
    }

    /// A patch from ordinates known to be valid (count not checked beyond a debug assertion).
    pub fn from_points_unchecked(degree: usize, points: Vec<P>, domain: Option<Domain>) -> Self {
        debug_assert_eq!(points.len(), ordinate_count(degree));
        TrianglePatch {
            degree,
            points,
            domain,
        }
    }

    /// The patch whose ordinates are `f(i, j, k)`.
    pub fn from_fn(degree: usize, mut f: impl FnMut([usize; 3]) -> P) -> Result<Self> {
        Self::new(
            degree,
            multi_indices(degree).into_iter().map(&mut f).collect(),
        )
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The ordinates in the fixed order.
    pub fn points(&self) -> &[P] {
        &self.points
    }

    /// Mutable access to the ordinates (the count cannot change).
    pub fn points_mut(&mut self) -> &mut [P] {
        &mut self.points
    }

    /// Consumes the patch, returning its ordinates.
    pub fn into_points(self) -> Vec<P> {
        self.points
    }

    /// The ordinate `b_{i,j,k}`, or `None` when i + j + k ≠ n.
    pub fn ordinate(&self, ijk: [usize; 3]) -> Option<P> {
        index_of(self.degree, ijk).map(|p| self.points[p])
    }

    /// The domain triangle, if any.
    pub fn domain(&self) -> Option<&Domain> {
        self.domain.as_ref()
    }

    /// Sets (or clears) the domain triangle.
    pub fn set_domain(&mut self, domain: Option<Domain>) {
        self.domain = domain;
    }

    fn require_domain(&self) -> Result<&Domain> {
        self.domain.as_ref().ok_or_else(|| {
            Error::Invalid("this triangle patch has no domain triangle (P1, P2, P3)".into())
        })
    }

    /// The domain positions (i·P1 + j·P2 + k·P3)/n of the ordinates (the abscissae of
    /// Farin's Bézier net), or `None` without a domain. Degree 0: the centroid.
    pub fn abscissae(&self) -> Option<Vec<DVec2>> {
        let d = self.domain.as_ref()?;
        let n = self.degree.max(1) as f64;
        Some(
            multi_indices(self.degree)
                .into_iter()
                .map(|[i, j, k]| {
                    if self.degree == 0 {
                        d.cartesian(DVec3::splat(1.0 / 3.0))
                    } else {
                        d.cartesian(DVec3::new(i as f64, j as f64, k as f64) / n)
                    }
                })
                .collect(),
        )
    }

    /// X(u) by de Casteljau's algorithm (Theorem 4, eq. (33)); any u (also outside T).
    pub fn eval(&self, u: Bary) -> P {
        let mut b = self.points.clone();
        for m in (1..=self.degree).rev() {
            casteljau_step(&mut b, m, u);
        }
        b[0]
    }

    /// X(u) by the explicit Bernstein sum Σ b_i B^n_i(u) (eq. (24)), the independent route.
    pub fn eval_sum(&self, u: Bary) -> P {
        bernstein_all(self.degree, u)
            .iter()
            .zip(&self.points)
            .fold(P::zero(), |acc, (&w, &p)| acc + p * w)
    }

    /// X at the cartesian point p (needs a domain).
    pub fn eval_at(&self, p: DVec2) -> Result<P> {
        Ok(self.eval(self.require_domain()?.barycentric(p)))
    }

    /// The whole de Casteljau pyramid at u: `levels[r]` is the degree-(n − r) net of the
    /// `b^r_i(u)` (eq. (33)) in the fixed order; `levels[n][0] = X(u)`. The editor animates it.
    pub fn de_casteljau_levels(&self, u: Bary) -> Vec<Vec<P>> {
        let n = self.degree;
        let mut levels = Vec::with_capacity(n + 1);
        let mut b = self.points.clone();
        levels.push(b.clone());
        for m in (1..=n).rev() {
            casteljau_step(&mut b, m, u);
            levels.push(b[..ordinate_count(m - 1)].to_vec());
        }
        levels
    }

    /// The net of the `b^r_i(u)`, i + j + k = n − r (r de Casteljau steps with u, eq. (33)).
    /// With a direction u̇ instead of a point this is the derivative net of eq. (36) up to
    /// the factor n!/(n − r)!. `r > n` gives the degree-0 net of X(u).
    pub fn casteljau_net(&self, u: Bary, r: usize) -> Vec<P> {
        let r = r.min(self.degree);
        let mut b = self.points.clone();
        for s in 0..r {
            casteljau_step(&mut b, self.degree - s, u);
        }
        b.truncate(ordinate_count(self.degree - r));
        b
    }

    /// The blossom b(u_1, …, u_n) (`args.len()` must equal the degree). Symmetric,
    /// affine in each argument (for barycentric arguments; linear for directions), with
    /// b(u, …, u) = X(u) and b(a1ⁱ, a2ʲ, a3ᵏ) = b_{ijk}.
    pub fn blossom(&self, args: &[Bary]) -> Result<P> {
        if args.len() != self.degree {
            return Err(Error::count("blossom arguments", self.degree, args.len()));
        }
        Ok(blossom_slice(&self.points, self.degree, args))
    }

    /// The same polynomial written with degree n + r (eq. (25), applied r times).
    pub fn elevate(&self, r: usize) -> Result<TrianglePatch<P>> {
        check_degree("elevated triangle degree", self.degree + r)?;
        let mut b = self.points.clone();
        for m in self.degree..self.degree + r {
            let mut e = vec![P::zero(); ordinate_count(m + 1)];
            let s = 1.0 / (m + 1) as f64;
            for (pos, [i, j, k]) in multi_indices(m + 1).into_iter().enumerate() {
                let mut acc = P::zero();
                if i > 0 {
                    acc = acc + b[index(m, j, k)] * (i as f64);
                }
                if j > 0 {
                    acc = acc + b[index(m, j - 1, k)] * (j as f64);
                }
                if k > 0 {
                    acc = acc + b[index(m, j, k - 1)] * (k as f64);
                }
                e[pos] = acc * s;
            }
            b = e;
        }
        Ok(TrianglePatch {
            degree: self.degree + r,
            points: b,
            domain: self.domain,
        })
    }

    /// The r-th directional derivative D^r_{u̇} X(u) by eq. (35): n − r de Casteljau steps
    /// with u, then r steps with the direction u̇, times n!/(n − r)!. Zero for r > n.
    pub fn derivative(&self, u: Bary, dir: Bary, r: usize) -> P {
        let n = self.degree;
        if r > n {
            return P::zero();
        }
        let mut b = self.points.clone();
        for s in 0..n - r {
            casteljau_step(&mut b, n - s, u);
        }
        for s in 0..r {
            casteljau_step(&mut b, r - s, dir);
        }
        b[0] * falling_factorial(n, r)
    }

    /// The r-th directional derivative by eq. (36): r steps with u̇ first, then n − r steps
    /// with u (the independent route to [`Self::derivative`]).
    pub fn derivative_36(&self, u: Bary, dir: Bary, r: usize) -> P {
        let n = self.degree;
        if r > n {
            return P::zero();
        }
        let mut b = self.points.clone();
        for s in 0..r {
            casteljau_step(&mut b, n - s, dir);
        }
        for s in 0..n - r {
            casteljau_step(&mut b, n - r - s, u);
        }
        b[0] * falling_factorial(n, r)
    }

    /// The mixed derivative D_{u̇_1} ⋯ D_{u̇_r} X(u) = n!/(n − r)! · b(u^{n−r}, u̇_1, …, u̇_r).
    pub fn mixed_derivative(&self, u: Bary, dirs: &[Bary]) -> P {
        let n = self.degree;
        let r = dirs.len();
        if r > n {
            return P::zero();
        }
        let mut args: Vec<Bary> = dirs.to_vec();
        args.extend(std::iter::repeat_n(u, n - r));
        blossom_slice(&self.points, n, &args) * falling_factorial(n, r)
    }

    /// The r-th directional derivative as a patch of degree n − r: ordinates
    /// n!/(n − r)! · b^r_i(u̇) (eq. (36)). Keeps the domain.
    pub fn derivative_patch(&self, dir: Bary, r: usize) -> TrianglePatch<P> {
        let n = self.degree;
        if r > n {
            return TrianglePatch {
                degree: 0,
                points: vec![P::zero()],
                domain: self.domain,
            };
        }
        let f = falling_factorial(n, r);
        let points = self
            .casteljau_net(dir, r)
            .into_iter()
            .map(|p| p * f)
            .collect();
        TrianglePatch {
            degree: n - r,
            points,
            domain: self.domain,
        }
    }

    /// The cartesian gradient (∂X/∂x, ∂X/∂y) at the barycentric point u (needs a domain).
    pub fn gradient(&self, u: Bary) -> Result<[P; 2]> {
        let d = self.require_domain()?;
        Ok([
            self.derivative(u, d.direction(DVec2::X), 1),
            self.derivative(u, d.direction(DVec2::Y), 1),
        ])
    }

    /// The patch with its vertices relabelled: vertex m of the result is `P_{perm[m]}`
    /// (`perm` a permutation of 0, 1, 2), so its ordinate with multi-index a is the ordinate
    /// of `self` whose index in position `perm[m]` is `a[m]`. The polynomial is unchanged.
    pub fn permuted(&self, perm: [usize; 3]) -> Result<TrianglePatch<P>> {
        let mut seen = [false; 3];
        for &m in &perm {
            if m > 2 || seen[m] {
                return Err(Error::Invalid(format!(
                    "{perm:?} is not a permutation of the vertices 0, 1, 2"
                )));
            }
            seen[m] = true;
        }
        let n = self.degree;
        let points = multi_indices(n)
            .into_iter()
            .map(|a| {
                let mut old = [0; 3];
                for m in 0..3 {
                    old[perm[m]] = a[m];
                }
                self.points[index(n, old[1], old[2])]
            })
            .collect();
        Ok(TrianglePatch {
            degree: n,
            points,
            domain: self.domain.map(|d| d.permuted(perm)),
        })
    }

    /// The boundary curve on edge `edge` (Farin's e_{edge+1}, opposite vertex P_{edge+1}),
    /// a univariate Bézier curve of degree n: edge 2 runs from P1 to P2 (the k = 0 row),
    /// edge 0 from P2 to P3, edge 1 from P3 to P1.
    pub fn boundary_curve(&self, edge: usize) -> Result<BezierCurve<P>> {
        let p = self.permuted(edge_perm(edge)?)?;
        Ok(BezierCurve::from_points_unchecked(
            p.points[..=self.degree].to_vec(),
        ))
    }

    /// The r-th cross-boundary derivative with respect to the barycentric direction u̇
    /// (given in this patch's coordinates) along edge `edge`, as a univariate Bézier curve of
    /// degree n − r in the edge parameter (eq. (37)): along edge 2 its points are
    /// n!/(n − r)! · b^r_{(n−r−j, j, 0)}(u̇), j = 0, …, n − r.
    pub fn cross_boundary_derivative(
        &self,
        edge: usize,
        dir: Bary,
        r: usize,
    ) -> Result<BezierCurve<P>> {
        let perm = edge_perm(edge)?;
        let p = self.permuted(perm)?;
        let d = DVec3::new(dir[perm[0]], dir[perm[1]], dir[perm[2]]);
        let dp = p.derivative_patch(d, r);
        Ok(BezierCurve::from_points_unchecked(
            dp.points[..=dp.degree].to_vec(),
        ))
    }

    /// The polynomial written over the triangle whose vertices have barycentric coordinates
    /// `a`, `b`, `c` (with respect to this patch): ordinates b(aⁱ, bʲ, cᵏ). The new domain is
    /// the image of the old one (kept only when non-degenerate).
    pub fn reparametrize(&self, a: Bary, b: Bary, c: Bary) -> TrianglePatch<P> {
        let n = self.degree;
        let points = multi_indices(n)
            .into_iter()
            .map(|[i, j, k]| {
                let mut args = Vec::with_capacity(n);
                args.extend(std::iter::repeat_n(a, i));
                args.extend(std::iter::repeat_n(b, j));
                args.extend(std::iter::repeat_n(c, k));
                blossom_slice(&self.points, n, &args)
            })
            .collect();
        let domain = self
            .domain
            .and_then(|d| Domain::new(d.cartesian(a), d.cartesian(b), d.cartesian(c)).ok());
        TrianglePatch {
            degree: n,
            points,
            domain,
        }
    }

    /// Subdivision at the point U (barycentric u): the three patches over (U, P2, P3),
    /// (P1, U, P3) and (P1, P2, U), read off the de Casteljau pyramid at u (the ordinate
    /// c_{ijk} of the first is `b^i_{0,j,k}(u)`, of the second `b^j_{i,0,k}(u)`, of the third
    /// `b^k_{i,j,0}(u)`). For U on an edge one piece is degenerate (it has no domain then);
    /// see [`Self::subdivide_edge`].
    pub fn subdivide(&self, u: Bary) -> [TrianglePatch<P>; 3] {
        let n = self.degree;
        let levels = self.de_casteljau_levels(u);
        let piece = |which: usize| {
            let points = multi_indices(n)
                .into_iter()
                .map(|a| {
                    let r = a[which];
                    let mut rest = a;
                    rest[which] = 0;
                    levels[r][index(n - r, rest[1], rest[2])]
                })
                .collect();
            let domain = self.domain.and_then(|d| {
                let mut v = d.vertices();
                v[which] = d.cartesian(u);
                Domain::from_array(v).ok()
            });
            TrianglePatch {
                degree: n,
                points,
                domain,
            }
        };
        [piece(0), piece(1), piece(2)]
    }

    /// Subdivision at the point of edge `edge` with edge parameter t (edge 2: U = (1 − t)P1 +
    /// tP2; edge 0: (1 − t)P2 + tP3; edge 1: (1 − t)P3 + tP1) into two patches: the one
    /// containing the edge's start vertex first. Each keeps the vertex order of the parent
    /// with U in place of the replaced vertex.
    pub fn subdivide_edge(&self, edge: usize, t: f64) -> Result<[TrianglePatch<P>; 2]> {
        let perm = edge_perm(edge)?;
        let mut u = DVec3::ZERO;
        u[perm[0]] = 1.0 - t;
        u[perm[1]] = t;
        let [p0, p1, p2] = self.subdivide(u);
        let pieces = [p0, p1, p2];
        // The piece replacing the edge's end vertex contains the start vertex.
        let first = pieces[perm[1]].clone();
        let second = pieces[perm[0]].clone();
        Ok([first, second])
    }
}

/// The vertex relabelling that makes edge `edge` (opposite vertex `edge`) the P1P2 edge,
/// keeping the cyclic order: edge 2 → (0, 1, 2), edge 0 → (1, 2, 0), edge 1 → (2, 0, 1).
pub fn edge_perm(edge: usize) -> Result<[usize; 3]> {
    match edge {
        0 => Ok([1, 2, 0]),
        1 => Ok([2, 0, 1]),
        2 => Ok([0, 1, 2]),
        _ => Err(Error::Invalid(format!(
            "edge {edge} does not exist (a triangle has edges 0, 1, 2)"
        ))),
    }
}

#[cfg(test)]
mod tests;
