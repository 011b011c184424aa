//! A tensor-product map into a Bézier triangle (Lasser's Remark 1; DeRose 1988).
//!
//! Over the domain triangle (P1, P2, P3) a patch of degree n is
//! X(λ) = Σ_{i+j+k=n} b_{ijk} n!/(i! j! k!) λ_1^i λ_2^j λ_3^k (Farin eq. (24)). The
//! barycentric coordinates λ_a(t) of an inner map are affine images of it — Bézier maps of the
//! same degree N whose control points are the barycentric coordinates of the inner control
//! points — so, in homogeneous form (Λ_a = β λ_a, Λ_1 + Λ_2 + Λ_3 = W),
//!
//! X(K(t)) = Σ_{ijk} b_{ijk} n!/(i! j! k!) Λ_1^i Λ_2^j Λ_3^k / W^n,
//!
//! a map of degree n·N per inner direction ("lines of parameter space in general position map
//! to Bézier curves of degree n", Remark 1, for N = 1). The two algorithms mirror the tensor
//! case:
//!
//! * `product`: powers of Λ_1, Λ_2, Λ_3 multiplied in the scaled Bernstein basis, contracting
//!   the row index k last: Σ_k C(n, k) Λ_3^k · [Σ_j C(n−k, j) b_{n−j−k,j,k} Λ_1^{n−j−k} Λ_2^j];
//! * `direct`: B_R = Σ over multisets I of n inner control points with |I| = R of
//!   (orderings)·Π_q β_{I_q} C(N, I_q) / C(nN, R) · b(λ(k_{I_1}), …, λ(k_{I_n})), the triangle
//!   blossom ([`TrianglePatch::blossom`]) at the inner control points.
//!
//! Inner maps with 2 coordinates are cartesian points of the domain plane (the patch's domain,
//! or the unit triangle (0,0), (1,0), (0,1) when it has none); with 3 coordinates they are
//! barycentric coordinates (u, v, w) directly, which must sum to 1: a point with
//! |u + v + w − 1| > [`BARYCENTRIC_SUM_TOLERANCE`]·(|u| + |v| + |w|) is refused
//! ([`Error::BarycentricSum`], naming the point and its sum), and the accepted ones are divided
//! by their sum. Barycentric coordinates are affine, not homogeneous: (½, ½, ½) is not the
//! point (⅓, ⅓, ⅓), and reading it either way would make a polynomial inner map and the same
//! map with unit weights (whose denominator is W = Σ β(u + v + w)) disagree. With the sums
//! equal to 1, adding unit weights never changes a result.

use super::direct::{DIRECT_TERM_LIMIT, multisets_of, orderings_of};
use super::product::{add_deg, len_of, multiples, powers_of, times_deg};
use super::{InnerMap, Method};
use crate::bernstein::{binomial, check_degree};
use crate::point::{Hom, Point};
use crate::tensor::{
    RationalTensorNet, TensorMap, TensorNet, convolve_acc, net_size, scale_binomials,
};
use crate::triangle::{Bary, Domain, TrianglePatch, index};
use crate::{Error, Result};
use glam::{DVec2, DVec3};

/// A polynomial or rational Bézier triangle (rational: homogeneous ordinates (ω b, ω)).
#[derive(Debug, Clone, PartialEq)]
pub enum TriangleMap<P> {
    /// A polynomial patch.
    Polynomial(TrianglePatch<P>),
    /// A rational patch in homogeneous form.
    Rational(TrianglePatch<Hom<P>>),
}

impl<P: Point> TriangleMap<P> {
    /// A patch of degree n from its ordinates (docs/FORMATS.md §3.2 order), optional positive weights
    /// and optional domain.
    pub fn new(
        degree: usize,
        points: Vec<P>,
        weights: Option<Vec<f64>>,
        domain: Option<Domain>,
    ) -> Result<Self> {
        let mut m = match weights {
            None => TriangleMap::Polynomial(TrianglePatch::new(degree, points)?),
            Some(w) => {
                if w.len() != points.len() {
                    return Err(Error::count(
                        "weights of a rational triangle",
                        points.len(),
                        w.len(),
                    ));
                }
                for (i, &x) in w.iter().enumerate() {
                    if !x.is_finite() {
                        return Err(Error::NonFinite(format!("triangle weight {i}")));
                    }
                    if x <= 0.0 {
                        return Err(Error::Weight(format!(
                            "triangle weight {i} is {x}; weights must be positive"
                        )));
                    }
                }
                let h = points
                    .into_iter()
                    .zip(w)
                    .map(|(p, w)| Hom::new(p, w))
                    .collect();
                TriangleMap::Rational(TrianglePatch::new(degree, h)?)
            }
        };
        match &mut m {
            TriangleMap::Polynomial(p) => p.set_domain(domain),
            TriangleMap::Rational(p) => p.set_domain(domain),
        }
        Ok(m)
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        match self {
            TriangleMap::Polynomial(p) => p.degree(),
            TriangleMap::Rational(p) => p.degree(),
        }
    }

    /// The domain triangle, if any.
    pub fn domain(&self) -> Option<&Domain> {
        match self {
            TriangleMap::Polynomial(p) => p.domain(),
            TriangleMap::Rational(p) => p.domain(),
        }
    }

    /// Whether the patch is rational.
    pub fn is_rational(&self) -> bool {
        matches!(self, TriangleMap::Rational(_))
    }

    /// The homogeneous patch (weight 1 for a polynomial one).
    pub fn homogeneous(&self) -> TrianglePatch<Hom<P>> {
        match self {
            TriangleMap::Polynomial(p) => TrianglePatch::from_points_unchecked(
                p.degree(),
                p.points().iter().map(|&b| Hom { wp: b, w: 1.0 }).collect(),
                p.domain().copied(),
            ),
            TriangleMap::Rational(p) => p.clone(),
        }
    }

    /// X at barycentric coordinates λ.
    pub fn eval(&self, u: Bary) -> Result<P> {
        match self {
            TriangleMap::Polynomial(p) => Ok(p.eval(u)),
            TriangleMap::Rational(p) => {
                let h = p.eval(u);
                if h.w == 0.0 {
                    return Err(Error::Weight("the weight vanishes at this point".into()));
                }
                Ok(h.project())
            }
        }
    }

    /// The barycentric coordinates of an inner point with 2 (cartesian) or 3 (barycentric)
    /// coordinates, as described in the module documentation.
    pub fn barycentric(&self, x: &[f64]) -> Result<Bary> {
        match x.len() {
            3 => Ok(DVec3::new(x[0], x[1], x[2])),
            2 => Ok(self.frame().barycentric(DVec2::new(x[0], x[1]))),
            k => Err(Error::Shape(format!(
                "an inner map into a triangle needs 2 (cartesian) or 3 (barycentric) coordinates per point, got {k}"
            ))),
        }
    }

    fn frame(&self) -> Domain {
        self.domain().copied().unwrap_or_else(unit_triangle)
    }
}

fn unit_triangle() -> Domain {
    // (0,0), (1,0), (0,1) is not degenerate, so this cannot fail.
    Domain::new(DVec2::ZERO, DVec2::X, DVec2::Y).expect("the unit triangle is valid")
}

/// The relative tolerance on the sum of the barycentric coordinates of an inner control point
/// (see the module documentation): |u + v + w − 1| ≤ 10⁻¹²·(|u| + |v| + |w|).
pub const BARYCENTRIC_SUM_TOLERANCE: f64 = 1e-12;

/// Checks that barycentric coordinates sum to 1 within [`BARYCENTRIC_SUM_TOLERANCE`] and
/// divides them by their sum; `index` names the inner control point in the error.
pub fn normalized_barycentric(index: usize, b: Bary) -> Result<Bary> {
    let sum = b.x + b.y + b.z;
    let size = b.x.abs() + b.y.abs() + b.z.abs();
    if !sum.is_finite() || (sum - 1.0).abs() > BARYCENTRIC_SUM_TOLERANCE * size {
        return Err(Error::BarycentricSum { index, sum });
    }
    Ok(b / sum)
}

/// The inner map rewritten in barycentric coordinates (3 coordinate lists, same weights).
fn barycentric_inner<P: Point>(outer: &TriangleMap<P>, inner: &InnerMap) -> Result<InnerMap> {
    let k = inner.dim();
    if k != 2 && k != 3 {
        return Err(Error::Shape(format!(
            "an inner map into a triangle needs 2 (cartesian) or 3 (barycentric) coordinates per point, got {k}"
        )));
    }
    let mut coords: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(inner.len())).collect();
    for g in 0..inner.len() {
        let x: Vec<f64> = (0..k).map(|d| inner.coord(d)[g]).collect();
        let mut b = outer.barycentric(&x)?;
        if k == 3 {
            b = normalized_barycentric(g, b)?;
        }
        coords[0].push(b.x);
        coords[1].push(b.y);
        coords[2].push(b.z);
    }
    InnerMap::new(
        inner.degree().to_vec(),
        coords,
        inner.weights().map(|w| w.to_vec()),
    )
}

fn composed_degree(n: usize, inner: &InnerMap) -> Result<Vec<usize>> {
    let deg: Vec<usize> = inner
        .degree()
        .iter()
        .map(|&d| d.saturating_mul(n))
        .collect();
    for (j, &d) in deg.iter().enumerate() {
        check_degree(&format!("composed degree in inner direction {j}"), d)?;
    }
    net_size(&deg)?;
    Ok(deg)
}

/// The composed net for ordinates of any point type `T` (`Hom<P>` for rational maps),
/// by Bernstein arithmetic; `bary` is the inner map in barycentric coordinates.
fn product_tri<T: Point>(outer: &TrianglePatch<T>, bary: &InnerMap) -> Result<TensorNet<T>> {
    let n = outer.degree();
    let deg = composed_degree(n, bary)?;
    let nd = bary.degree().to_vec();
    // Scaled coefficients of Λ_a = β λ_a.
    let lam: Vec<Vec<f64>> = (0..3)
        .map(|a| {
            let mut v: Vec<f64> = (0..bary.len())
                .map(|g| bary.coord(a)[g] * bary.weight(g))
                .collect();
            scale_binomials(&nd, &mut v, false);
            v
        })
        .collect();
    let degs = multiples(&nd, n);
    let pw: Vec<Vec<Vec<f64>>> = lam.iter().map(|l| powers_of(l, &degs, n)).collect();
    let mut out = vec![T::zero(); len_of(&deg)];
    let pts = outer.points();
    for k in 0..=n {
        let m = n - k;
        let dm = times_deg(&nd, m);
        // Q_k = Σ_j C(m, j) b_{m−j, j, k} Λ_1^{m−j} Λ_2^j, degree m·N.
        let mut q = vec![T::zero(); len_of(&dm)];
        let mut prod = vec![0.0; len_of(&dm)];
        for j in 0..=m {
            prod.iter_mut().for_each(|x| *x = 0.0);
            convolve_acc(
                &pw[0][m - j],
                &times_deg(&nd, m - j),
                &pw[1][j],
                &times_deg(&nd, j),
                &mut prod,
            );
            let b = pts[index(n, j, k)] * binomial(m, j);
            for (o, &x) in q.iter_mut().zip(&prod) {
                *o = *o + b * x;
            }
        }
        // out += C(n, k) Λ_3^k ∗ Q_k.
        let c = binomial(n, k);
        let a3: Vec<f64> = pw[2][k].iter().map(|x| x * c).collect();
        debug_assert_eq!(add_deg(&times_deg(&nd, k), &dm), deg);
        convolve_acc(&a3, &times_deg(&nd, k), &q, &dm, &mut out);
    }
    scale_binomials(&deg, &mut out, true);
    Ok(TensorNet::from_parts(deg, out))
}

/// The composed net by the direct blossom formula (see the module documentation).
fn direct_tri<T: Point>(outer: &TrianglePatch<T>, bary: &InnerMap) -> Result<TensorNet<T>> {
    let n = outer.degree();
    let deg = composed_degree(n, bary)?;
    let g = bary.len();
    let terms = binomial(g + n - 1, n);
    if terms > DIRECT_TERM_LIMIT as f64 {
        return Err(Error::too_large(
            "number of terms of the direct method",
            terms.min(usize::MAX as f64) as usize,
            DIRECT_TERM_LIMIT,
        ));
    }
    let grid = TensorNet::from_parts(deg.clone(), vec![0.0f64; len_of(&deg)]);
    let nb: Vec<f64> = (0..g)
        .map(|f| {
            let c: f64 = bary
                .multi_index(f)
                .iter()
                .zip(bary.degree())
                .map(|(&i, &d)| binomial(d, i))
                .product();
            c * bary.weight(f)
        })
        .collect();
    let args_of = |f: usize| DVec3::new(bary.coord(0)[f], bary.coord(1)[f], bary.coord(2)[f]);
    let mut out = vec![T::zero(); len_of(&deg)];
    for m in multisets_of(g, n) {
        let mut sum = vec![0usize; bary.params()];
        let mut coeff = orderings_of(&m);
        for &f in &m {
            for (s, i) in sum.iter_mut().zip(bary.multi_index(f)) {
                *s += i;
            }
            coeff *= nb[f];
        }
        let args: Vec<Bary> = m.iter().map(|&f| args_of(f)).collect();
        let b = outer.blossom(&args)?;
        let pos = grid.flat_index(&sum);
        out[pos] = out[pos] + b * coeff;
    }
    for (f, o) in out.iter_mut().enumerate() {
        let c: f64 = grid
            .multi_index(f)
            .iter()
            .zip(&deg)
            .map(|(&r, &d)| binomial(d, r))
            .product();
        *o = *o * (1.0 / c);
    }
    Ok(TensorNet::from_parts(deg, out))
}

/// `outer ∘ inner` for a Bézier triangle `outer` of degree n and a J-parameter inner map of
/// degree N: a J-parameter TP map of degree n·N (polynomial when both are, else rational).
/// Errors: inner points with other than 2 or 3 coordinates, barycentric inner points whose
/// coordinates do not sum to 1 ([`Error::BarycentricSum`]), a composed degree over the limit,
/// too many terms for `direct`.
pub fn compose_triangle<P: Point>(
    outer: &TriangleMap<P>,
    inner: &InnerMap,
    method: Method,
) -> Result<TensorMap<P>> {
    let bary = barycentric_inner(outer, inner)?;
    let run = |p: &TrianglePatch<P>| match method {
        Method::Product => product_tri(p, &bary),
        Method::Direct => direct_tri(p, &bary),
    };
    if let (TriangleMap::Polynomial(p), false) = (outer, inner.is_rational()) {
        return Ok(TensorMap::Polynomial(run(p)?));
    }
    let h = outer.homogeneous();
    let net = match method {
        Method::Product => product_tri(&h, &bary)?,
        Method::Direct => direct_tri(&h, &bary)?,
    };
    Ok(TensorMap::Rational(RationalTensorNet::from_homogeneous(
        net,
    )))
}
