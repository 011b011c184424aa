//! Free-form deformation of many patches: every inner map (a patch of a model, usually a
//! surface inside a volume — Lasser's Theorem 2/4) composed through the same outer map, in
//! parallel across patches with `rayon`. Each patch is an independent composition, so the
//! results equal [`super::compose`] patch by patch (the tests check that); the work is split
//! over the worker threads, each with its own scratch [`Composer`].

use super::composer::{MAX_STACK_DIM, apply_linear, fast};
use super::product::composed_degree;
use super::{Composer, InnerMap};
use crate::point::{Hom, Point};
use crate::tensor::{RationalTensorNet, TensorMap, TensorNet};
use crate::{Error, Result};
use rayon::prelude::*;

/// `outer ∘ inner` for every inner map, in parallel across patches (the product algorithm, as
/// [`super::compose`]). Errors: the first failing patch's error (shape mismatch, degree over
/// the limit).
pub fn compose_many<P: Point>(
    outer: &TensorMap<P>,
    inners: &[InnerMap],
) -> Result<Vec<TensorMap<P>>> {
    inners
        .par_iter()
        .map(|inner| super::compose(outer, inner))
        .collect()
}

/// A model of many patches deformed by one outer map, kept across a drag of the outer net:
/// one cached [`Composer`] per patch, so that while the patches stay put only the outer net's
/// part of the work is redone; the patches are composed in parallel.
///
/// With [`Deformer::with_linear_maps`] each patch instead keeps its composition as a linear
/// map of the outer control points ([`Composer::linear_map`]: S composed points × (l+1)(m+1)(n+1)
/// outer points numbers, 400 KB for a bicubic patch in a tricubic lattice), built on the first
/// call (2–3 ms per bicubic patch in a tricubic lattice, some fifteen compositions) and applied
/// on every later one — one dense matrix product per patch, about a quarter of a composition's
/// multiply-adds (measured 3× faster, see docs/PERFORMANCE.md). Its results equal
/// [`compose`](super::compose) to rounding (a different order of the same sums, all terms
/// non-negative for patches inside the lattice), not bit for bit.
#[derive(Debug, Clone, Default)]
pub struct Deformer {
    composers: Vec<Composer>,
    linear: bool,
    maps: Vec<LinearPatch>,
}

/// A patch's composition as a linear map, with what it was built for.
#[derive(Debug, Clone, Default)]
struct LinearPatch {
    inner: Option<InnerMap>,
    outer_degree: Vec<usize>,
    m: Vec<f64>,
    buf: Vec<f64>,
}

impl LinearPatch {
    /// The composed homogeneous (or, when both maps are polynomial, Euclidean) coordinates
    /// of `outer ∘ inner` into `self.buf`, interleaved; returns (points, coordinates each).
    fn apply<P: Point>(
        &mut self,
        c: &mut Composer,
        outer: &TensorMap<P>,
        inner: &InnerMap,
    ) -> Result<(usize, usize)> {
        if self.inner.as_ref() != Some(inner) || self.outer_degree != outer.degree() {
            self.inner = None;
            c.linear_map(outer.degree(), inner, &mut self.m)?;
            self.inner = Some(inner.clone());
            self.outer_degree = outer.degree().to_vec();
        }
        let rational = outer.is_rational() || inner.is_rational();
        let dim = P::DIM + usize::from(rational);
        match outer {
            TensorMap::Polynomial(o) => {
                let pts = o.points();
                apply_linear(
                    &self.m,
                    pts.len(),
                    dim,
                    |f, k| {
                        if k < P::DIM { pts[f].coord(k) } else { 1.0 }
                    },
                    &mut self.buf,
                );
            }
            TensorMap::Rational(r) => {
                let pts = r.homogeneous().points();
                apply_linear(
                    &self.m,
                    pts.len(),
                    dim,
                    |f, k| pts[f].coord(k),
                    &mut self.buf,
                );
            }
        }
        Ok((self.buf.len() / dim, dim))
    }
}

fn linear_ok<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> bool {
    fast(inner, outer.params()) && P::DIM < MAX_STACK_DIM
}

impl Deformer {
    /// An empty deformer (its composers are made on the first call).
    pub fn new() -> Self {
        Deformer::default()
    }

    /// A deformer that keeps each patch's composition as a linear map of the outer control
    /// points (see the type's documentation): the fastest choice for a drag of the outer net.
    pub fn with_linear_maps() -> Self {
        Deformer {
            linear: true,
            ..Deformer::default()
        }
    }

    fn prepare(&mut self, n: usize) {
        self.composers.resize_with(n, Composer::new);
        if self.linear {
            self.maps.resize_with(n, LinearPatch::default);
        }
    }

    /// `outer ∘ inner` for every inner map (patch i uses composer i, whose tables are reused
    /// while patch i and the outer degrees are unchanged); the same results as
    /// [`compose_many`] (to rounding with linear maps).
    pub fn compose<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inners: &[InnerMap],
    ) -> Result<Vec<TensorMap<P>>> {
        self.prepare(inners.len());
        if !self.linear {
            return self
                .composers
                .par_iter_mut()
                .zip(inners.par_iter())
                .map(|(c, inner)| c.compose(outer, inner))
                .collect();
        }
        self.composers
            .par_iter_mut()
            .zip(self.maps.par_iter_mut())
            .zip(inners.par_iter())
            .map(|((c, lp), inner)| {
                if !linear_ok(outer, inner) {
                    return c.compose(outer, inner);
                }
                let (sz, dim) = lp.apply(c, outer, inner)?;
                let deg = composed_degree(outer.degree(), inner.degree())?;
                let b = &lp.buf;
                Ok(if dim == P::DIM {
                    let pts = (0..sz)
                        .map(|f| P::from_coords(&b[f * dim..(f + 1) * dim]))
                        .collect();
                    TensorMap::Polynomial(TensorNet::from_parts(deg, pts))
                } else {
                    let pts = (0..sz)
                        .map(|f| Hom::<P>::from_coords(&b[f * dim..(f + 1) * dim]))
                        .collect();
                    TensorMap::Rational(RationalTensorNet::from_homogeneous(TensorNet::from_parts(
                        deg, pts,
                    )))
                })
            })
            .collect()
    }

    /// The Euclidean control points (and weights, empty when polynomial) of every composed
    /// patch into `out` (one entry per patch; resized), reusing its vectors: no allocation
    /// once warm. Errors as [`Composer::points_into`].
    pub fn points_into<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inners: &[InnerMap],
        out: &mut Vec<(Vec<P>, Vec<f64>)>,
    ) -> Result<()> {
        self.prepare(inners.len());
        out.resize_with(inners.len(), Default::default);
        if !self.linear {
            return self
                .composers
                .par_iter_mut()
                .zip(inners.par_iter())
                .zip(out.par_iter_mut())
                .try_for_each(|((c, inner), (pts, w))| c.points_into(outer, inner, pts, w));
        }
        self.composers
            .par_iter_mut()
            .zip(self.maps.par_iter_mut())
            .zip(inners.par_iter())
            .zip(out.par_iter_mut())
            .try_for_each(|(((c, lp), inner), (pts, w))| {
                if !linear_ok(outer, inner) {
                    return c.points_into(outer, inner, pts, w);
                }
                let (sz, dim) = lp.apply(c, outer, inner)?;
                pts.clear();
                w.clear();
                let b = &lp.buf;
                if dim == P::DIM {
                    pts.extend((0..sz).map(|f| P::from_coords(&b[f * dim..(f + 1) * dim])));
                    return Ok(());
                }
                for f in 0..sz {
                    let h = Hom::<P>::from_coords(&b[f * dim..(f + 1) * dim]);
                    if h.w == 0.0 || !h.w.is_finite() {
                        return Err(Error::Weight(format!(
                            "composed weight {} of control point {f} (a point at infinity)",
                            h.w
                        )));
                    }
                    pts.push(h.project());
                    w.push(h.w);
                }
                Ok(())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compose::compose;
    use glam::DVec3;

    fn lattice(rational: bool) -> TensorMap<DVec3> {
        let n = 4 * 4 * 4;
        let pts: Vec<DVec3> = (0..n)
            .map(|f| {
                let (i, j, k) = (f / 16, (f / 4) % 4, f % 4);
                DVec3::new(i as f64, j as f64, k as f64) / 3.0
                    + DVec3::new(0.1 * (f as f64).sin(), 0.05 * (f as f64 * 0.7).cos(), 0.0)
            })
            .collect();
        let w = rational.then(|| (0..n).map(|f| 1.0 + 0.3 * (f as f64).cos().abs()).collect());
        TensorMap::new(vec![3, 3, 3], pts, w).unwrap()
    }

    fn patches() -> Vec<InnerMap> {
        (0..9)
            .map(|p| {
                let c = |d: usize| -> Vec<f64> {
                    (0..16)
                        .map(|g| 0.5 + 0.4 * ((g * (d + 2) + p) as f64 * 0.61 + d as f64).sin())
                        .collect()
                };
                let w = (p % 2 == 1).then(|| (0..16).map(|g| 1.0 + 0.1 * g as f64).collect());
                InnerMap::new(vec![3, 3], vec![c(0), c(1), c(2)], w).unwrap()
            })
            // and a curve drawn inside the lattice
            .chain(std::iter::once(
                InnerMap::new(
                    vec![2],
                    vec![
                        vec![0.1, 0.5, 0.9],
                        vec![0.2, 0.9, 0.3],
                        vec![0.5, 0.5, 0.6],
                    ],
                    None,
                )
                .unwrap(),
            ))
            .collect()
    }

    #[test]
    fn many_patches_equal_one_by_one() {
        for rational in [false, true] {
            let outer = lattice(rational);
            let inners = patches();
            let want: Vec<_> = inners.iter().map(|i| compose(&outer, i).unwrap()).collect();
            assert_eq!(compose_many(&outer, &inners).unwrap(), want);
            let mut d = Deformer::new();
            assert_eq!(d.compose(&outer, &inners).unwrap(), want);
            // Outer net moved: the cached tables are reused, the results follow.
            let moved = match &outer {
                TensorMap::Polynomial(n) => TensorMap::Polynomial(n.map(|p| *p * 1.5)),
                TensorMap::Rational(r) => TensorMap::new(
                    r.degree().to_vec(),
                    r.points().iter().map(|p| *p * 1.5).collect(),
                    Some(r.weights()),
                )
                .unwrap(),
            };
            let want2: Vec<_> = inners.iter().map(|i| compose(&moved, i).unwrap()).collect();
            assert_eq!(d.compose(&moved, &inners).unwrap(), want2);
            let mut out = Vec::new();
            d.points_into(&moved, &inners, &mut out).unwrap();
            for (o, w) in out.iter().zip(&want2) {
                assert_eq!(o.0, w.points());
                assert_eq!(o.1, w.weights().unwrap_or_default());
            }
            // Linear maps: equal to rounding, before and after the lattice moved.
            let mut lin = Deformer::with_linear_maps();
            for (o, w) in [(&outer, &want), (&moved, &want2)] {
                let got = lin.compose(o, &inners).unwrap();
                lin.points_into(o, &inners, &mut out).unwrap();
                for ((g, p), w) in got.iter().zip(&out).zip(w) {
                    assert_eq!(g.degree(), w.degree());
                    assert_eq!(g.is_rational(), w.is_rational());
                    let (gp, wp) = (g.points(), w.points());
                    let scale = wp.iter().map(|p| p.length()).fold(1.0, f64::max);
                    for ((a, b), c) in gp.iter().zip(&wp).zip(&p.0) {
                        assert!((*a - *b).length() <= 1e-13 * scale, "{a} vs {b}");
                        assert!((*c - *b).length() <= 1e-13 * scale, "{c} vs {b}");
                    }
                    let ww = w.weights().unwrap_or_default();
                    assert_eq!(p.1.len(), ww.len());
                    for (a, b) in p.1.iter().zip(&ww) {
                        assert!((a - b).abs() <= 1e-13 * b.abs(), "{a} vs {b}");
                    }
                }
            }
            // Independently: a composed patch evaluates to outer(inner(s, t)).
            for (inner, r) in inners.iter().zip(&want2) {
                let t = &[0.3, 0.8][..inner.params()];
                let x = r.eval(t).unwrap();
                let y = moved.eval(&inner.eval(t).unwrap()).unwrap();
                assert!((x - y).length() < 1e-12, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn linear_map_refuses_volumes_as_inner_maps() {
        let v = InnerMap::new(vec![1, 1, 1], vec![vec![0.5; 8]; 3], None).unwrap();
        let mut m = Vec::new();
        assert!(Composer::new().linear_map(&[1, 1, 1], &v, &mut m).is_err());
        // ... and a volume as patch falls back to the composer.
        let outer = lattice(false);
        let want = compose(&outer, &v).unwrap();
        let got = Deformer::with_linear_maps().compose(&outer, &[v]).unwrap();
        assert_eq!(got[0], want);
    }

    #[test]
    fn a_bad_patch_is_an_error() {
        let outer = lattice(false);
        let mut inners = patches();
        inners.push(InnerMap::new(vec![1], vec![vec![0.5; 2]; 2], None).unwrap());
        assert!(compose_many(&outer, &inners).is_err());
        assert!(Deformer::new().compose(&outer, &inners).is_err());
        assert!(
            Deformer::with_linear_maps()
                .compose(&outer, &inners)
                .is_err()
        );
        let mut out = Vec::new();
        let mut d = Deformer::with_linear_maps();
        assert!(d.points_into(&outer, &inners, &mut out).is_err());
    }
}
