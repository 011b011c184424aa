//! Exact composition of tensor-product Bézier representations (Lasser 1991, Theorems 1–4,
//! Corollaries 1–4; Remark 1 for triangles).
//!
//! An *inner* map K(t): J parameters → R^K and a K-parameter *outer* TP net F of degree
//! (l_1, …, l_K) compose to the J-parameter TP net F∘K of degree (Σ_d l_d)·(N_1, …, N_J):
//! curve into surface (J = 1, K = 2: Theorem 1/3, degree (l+m)N), surface into volume (J = 2,
//! K = 3: Theorem 2/4, degree ((l+m+n)L, (l+m+n)M) — exact free-form deformation), and every
//! other (J, K) the same way ("a generalization to the case of composing tensor products of
//! arbitrary dimensions is straight forward", Lasser §III.2). Either side may be rational
//! (Lasser §IV and the three special cases after Remark 3): everything runs on homogeneous
//! points ([`crate::Hom`]) and is projected once.
//!
//! # Public API (what the CLI and the editor call)
//!
//! ```text
//! // the inner map, as coordinate lists (any K) or from a net of points (K = Q::DIM)
//! InnerMap::new(degree: Vec<usize>, coords: Vec<Vec<f64>>, weights: Option<Vec<f64>>) -> Result<InnerMap>
//! InnerMap::from_map<Q: Point>(&TensorMap<Q>) -> InnerMap
//! InnerMap::from_net<Q: Point>(&TensorNet<Q>) -> InnerMap
//!
//! compose<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<TensorMap<P>>   // product
//! compose_with<P: Point>(outer, inner, Method::Product | Method::Direct) -> Result<TensorMap<P>>
//! compose_polynomial<P: Point, Q: Point>(outer: &TensorNet<P>, inner: &TensorNet<Q>) -> Result<TensorNet<P>>
//! product_net<T: Point>(&TensorNet<T>, &InnerMap) -> Result<TensorNet<T>>   // T = P or Hom<P>
//! product::product_net_general<T: Point>(..)   // any J; the reference of the curve fast path
//!
//! // reusable scratch space, kept across a drag (no allocation once warm, for curves)
//! Composer::new() / Composer::without_cache() -> Composer
//! Composer::compose<P>(&mut self, &TensorMap<P>, &InnerMap) -> Result<TensorMap<P>>
//! Composer::net_into<T>(&mut self, &TensorNet<T>, &InnerMap, &mut Vec<T>) -> Result<()>
//! Composer::points_into<P>(&mut self, &TensorMap<P>, &InnerMap, &mut Vec<P>, &mut Vec<f64>) -> Result<()>
//!
//! // free-form deformation of many patches, in parallel across patches (rayon)
//! compose_many<P>(outer: &TensorMap<P>, inners: &[InnerMap]) -> Result<Vec<TensorMap<P>>>
//! Deformer::new().compose(outer, inners) / .points_into(outer, inners, &mut out)   // cached per patch
//! Deformer::with_linear_maps()   // each patch as a linear map of the outer points (fastest drag)
//! Composer::linear_map(&mut self, outer_degree, &InnerMap, &mut Vec<f64>) -> Result<()>
//! direct::direct_net<T: Point>(&TensorNet<T>, &InnerMap) -> Result<TensorNet<T>>
//! teaching<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<Teaching<P>>
//! ```
//!
//! The teaching view ([`Teaching`]) holds `stages: Vec<Stage<P>>` — stage s has
//! `alpha[d] = min(s, l_d)` de Casteljau steps per outer direction and one [`AuxNet`] per
//! combination of argument multisets: `args` (per direction, the inner control points whose
//! coordinates are the blossom arguments), `label` (`"b(u0,u0,v1,v1)"`), `multiplicity`
//! (ordered tuples it stands for), `net` (the partial blossom net of degree l − α, Euclidean)
//! and `weights` (rational outer maps). Stage 1 is Lasser's Fig. 2c/2d, the last stage his
//! Fig. 2e; `combinations` (one per composed control point B_R: `(aux index, weight)` pairs
//! summing to 1) is Fig. 2f; `result` is the composed map.
//!
//! # Two algorithms
//!
//! * [`product`] (default, [`Method::Product`]): Bernstein arithmetic — B_i^l(u(t)) from
//!   powers of u(t) and 1 − u(t) (W(t) − U(t) for a rational inner map), contracting the outer
//!   net one direction at a time. Polynomial cost.
//! * [`direct`] ([`Method::Direct`]): the Corollary sums over multisets of blossom arguments
//!   with the constants C_R (B_R for rational inner maps); the readable reference and the
//!   teaching view. Exponential cost, refused above [`DIRECT_TERM_LIMIT`] terms.
//!
//! Tests keep the two in agreement and check both against outer(inner(t)) evaluated directly.
//!
//! # Accuracy
//!
//! For an inner map inside the outer domain (all u_G ∈ [0, 1]) every coefficient of U^i and
//! (W − U)^k is non-negative, so each composed control point is a sum of non-negative
//! multiples of outer control points: no cancellation, and the rounding error of a composed
//! point is bounded by (number of multiply-adds on its path)·ε relative to max |b|. It grows
//! about linearly with the composed degree D = (Σ l_d)·N, never exponentially. Measured
//! (composed net evaluated against outer(inner(t)), error / max |b|): curves of degree D = 18,
//! 50, 200, 800 give 0.9e-15, 2.3e-15, 8.7e-15, 2.8e-14 (≈ 0.2·D·ε); the tricubic ∘ bicubic
//! case, degree (27, 27), gives 1.5e-15 (polynomial) and 0.7e-15 (rational), and the test
//! `tricubic_of_bicubic_is_accurate_to_1e12` holds it below 1e-12. For inner control points
//! *outside* the domain, 1 − u has mixed signs and terms cancel; the composed map itself then
//! grows like max(|u|, |1 − u|)^{Σ l}, and the error stays a few ε relative to the size of the
//! composed values (measured 2–4e-15 for degree 18–200 with control points in [−1, 2]²), though
//! not relative to max |b|.
//!
//! # Triangles
//!
//! A curve of degree N inside the domain triangle of a Bézier triangle of degree n maps to a
//! curve of degree n·N (Lasser's Remark 1; DeRose 1988): [`compose_triangle`] with a
//! [`TriangleMap`] built on [`crate::triangle::TrianglePatch`].

pub mod composer;
pub mod direct;
pub mod many;
pub mod product;
mod shape;
pub mod triangle;

pub use composer::Composer;
pub use direct::{
    AuxNet, Combination, DIRECT_TERM_LIMIT, Stage, TEACHING_LIMIT, Teaching, teaching,
};
pub use many::{Deformer, compose_many};
pub use triangle::{
    BARYCENTRIC_SUM_TOLERANCE, TriangleMap, compose_triangle, normalized_barycentric,
};

use crate::point::Point;
use crate::tensor::{RationalTensorNet, TensorMap, TensorNet, net_size};
use crate::{Error, Result};

/// The algorithm of [`compose_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Bernstein arithmetic (fast, the default).
    #[default]
    Product,
    /// Lasser's Corollary sums (the reference; exponential cost, term limit).
    Direct,
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "product" => Ok(Method::Product),
            "direct" => Ok(Method::Direct),
            _ => Err(Error::Invalid(format!(
                "method \"{s}\" is unknown (use \"product\" or \"direct\")"
            ))),
        }
    }
}

/// An inner map: a J-parameter TP net whose control points lie in the K-dimensional
/// parameter space of the outer map, polynomial or rational, stored as K coordinate lists
/// (row-major, last index fastest) so that K is not bounded by a point type.
#[derive(Debug, Clone, PartialEq)]
pub struct InnerMap {
    degree: Vec<usize>,
    coords: Vec<Vec<f64>>,
    weights: Option<Vec<f64>>,
}

impl InnerMap {
    /// From the degree (J entries), K coordinate lists (`coords[d][g]` is coordinate d of
    /// control point g) and optional positive weights.
    pub fn new(
        degree: Vec<usize>,
        coords: Vec<Vec<f64>>,
        weights: Option<Vec<f64>>,
    ) -> Result<Self> {
        let n = net_size(&degree)?;
        for (d, c) in coords.iter().enumerate() {
            if c.len() != n {
                return Err(Error::count(
                    format!("coordinate {d} of the inner control points"),
                    n,
                    c.len(),
                ));
            }
            crate::error::check_finite(&format!("inner coordinate {d}"), c.iter().copied())?;
        }
        if let Some(w) = &weights {
            if w.len() != n {
                return Err(Error::count("weights of the inner map", n, w.len()));
            }
            for (i, &x) in w.iter().enumerate() {
                if !x.is_finite() {
                    return Err(Error::NonFinite(format!("inner weight {i}")));
                }
                if x <= 0.0 {
                    return Err(Error::Weight(format!(
                        "inner weight {i} is {x}; weights must be positive"
                    )));
                }
            }
        }
        Ok(InnerMap {
            degree,
            coords,
            weights,
        })
    }

    /// From a polynomial net of points (K = `Q::DIM`).
    pub fn from_net<Q: Point>(net: &TensorNet<Q>) -> Self {
        InnerMap {
            degree: net.degree().to_vec(),
            coords: (0..Q::DIM)
                .map(|d| net.points().iter().map(|p| p.coord(d)).collect())
                .collect(),
            weights: None,
        }
    }

    /// From a polynomial or rational map (K = `Q::DIM`).
    pub fn from_map<Q: Point>(map: &TensorMap<Q>) -> Self {
        match map {
            TensorMap::Polynomial(n) => InnerMap::from_net(n),
            TensorMap::Rational(r) => {
                let pts = r.points();
                InnerMap {
                    degree: r.degree().to_vec(),
                    coords: (0..Q::DIM)
                        .map(|d| pts.iter().map(|p| p.coord(d)).collect())
                        .collect(),
                    weights: Some(r.weights()),
                }
            }
        }
    }

    /// The degree (N_1, …, N_J).
    pub fn degree(&self) -> &[usize] {
        &self.degree
    }

    /// The number of inner parameters J.
    pub fn params(&self) -> usize {
        self.degree.len()
    }

    /// The dimension K of the inner points (the outer map's number of parameters).
    pub fn dim(&self) -> usize {
        self.coords.len()
    }

    /// The number of control points.
    pub fn len(&self) -> usize {
        self.degree.iter().map(|d| d + 1).product()
    }

    /// Whether there are no control points (never: a net has at least one).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether the inner map is rational.
    pub fn is_rational(&self) -> bool {
        self.weights.is_some()
    }

    /// Coordinate `d` of every control point.
    pub fn coord(&self, d: usize) -> &[f64] {
        &self.coords[d]
    }

    /// The weight of control point `g` (1 for a polynomial map).
    pub fn weight(&self, g: usize) -> f64 {
        self.weights.as_ref().map_or(1.0, |w| w[g])
    }

    /// The weights, if rational.
    pub fn weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }

    /// The multi-index of control point `g`.
    pub fn multi_index(&self, mut g: usize) -> Vec<usize> {
        let mut idx = vec![0; self.degree.len()];
        for d in (0..self.degree.len()).rev() {
            idx[d] = g % (self.degree[d] + 1);
            g /= self.degree[d] + 1;
        }
        idx
    }

    /// The homogeneous net of coordinate d: control points (w_g·x_g, w_g) as `Hom<f64>`.
    fn coordinate_net(&self, d: usize) -> TensorNet<crate::Hom<f64>> {
        let pts = self.coords[d]
            .iter()
            .enumerate()
            .map(|(g, &x)| crate::Hom::new(x, self.weight(g)))
            .collect();
        TensorNet::from_parts(self.degree.clone(), pts)
    }

    /// The image point K(t) (K coordinates).
    pub fn eval(&self, t: &[f64]) -> Result<Vec<f64>> {
        (0..self.dim())
            .map(|d| {
                let h = self.coordinate_net(d).eval(t)?;
                if h.w == 0.0 {
                    return Err(Error::Weight(format!("the inner weight vanishes at {t:?}")));
                }
                Ok(h.project())
            })
            .collect()
    }
}

/// `outer ∘ inner` by the default [`Method::Product`]. The result is polynomial when both
/// maps are, rational otherwise. Errors: an inner map whose points do not have as many
/// coordinates as the outer map has parameters, a composed degree above
/// [`crate::bernstein::MAX_DEGREE`] (or more than [`crate::tensor::MAX_POINTS`] points).
pub fn compose<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<TensorMap<P>> {
    compose_with(outer, inner, Method::Product)
}

/// `outer ∘ inner` by the chosen algorithm (see [`compose`]).
pub fn compose_with<P: Point>(
    outer: &TensorMap<P>,
    inner: &InnerMap,
    method: Method,
) -> Result<TensorMap<P>> {
    match method {
        Method::Direct => direct::direct(outer, inner),
        Method::Product => {
            if matches!(inner.params(), 1 | 2) && outer.params() > 0 {
                // Curves and surfaces: the allocation-free path (reads a rational outer net
                // in place).
                return composer::with_scratch(|c| c.compose(outer, inner));
            }
            if let (TensorMap::Polynomial(o), false) = (outer, inner.is_rational()) {
                return Ok(TensorMap::Polynomial(product_net(o, inner)?));
            }
            let h = product_net(&outer.homogeneous(), inner)?;
            Ok(TensorMap::Rational(RationalTensorNet::from_homogeneous(h)))
        }
    }
}

/// The composed net of `outer ∘ inner` by Bernstein arithmetic, for any point type `T` (run
/// it on `Hom<P>` for the rational cases). For a polynomial inner map and a polynomial `T`
/// this is the polynomial composition; with a rational inner map the result is the
/// homogeneous numerator Σ_I b_I Π C U^I (W−U)^{l−I} (its weight part, for `T = Hom<P>`, is the
/// composed denominator).
///
/// A curve or a surface as inner map (J ∈ {1, 2}) takes the allocation-free path of
/// [`composer`] (a per-thread [`Composer`] without the inner cache: the same
/// arithmetic in the same order, so the same result as [`product::product_net_general`]); J ≥ 3 takes
/// the general path.
pub fn product_net<T: Point>(outer: &TensorNet<T>, inner: &InnerMap) -> Result<TensorNet<T>> {
    if !matches!(inner.params(), 1 | 2) || outer.params() == 0 {
        return product::product_net_general(outer, inner);
    }
    let mut out = Vec::new();
    composer::with_scratch(|c| c.net_into(outer, inner, &mut out))?;
    let deg = shape::composed_degree(outer.degree(), inner.degree())?;
    Ok(TensorNet::from_parts(deg, out))
}
/// The polynomial case with the inner map as a net of points (`Q::DIM` = K): e.g. a planar
/// curve (`TensorNet<DVec2>` of degree \[N\]) into a surface (`TensorNet<DVec3>` of degree
/// [l, m]) gives the curve of degree [(l+m)N] (Theorem 1, Corollary 1).
pub fn compose_polynomial<P: Point, Q: Point>(
    outer: &TensorNet<P>,
    inner: &TensorNet<Q>,
) -> Result<TensorNet<P>> {
    product_net(outer, &InnerMap::from_net(inner))
}

#[cfg(test)]
mod tests;
