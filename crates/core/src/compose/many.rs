//! Free-form deformation of many patches: every inner map (a patch of a model, usually a
//! surface inside a volume — Lasser's Theorem 2/4) composed through the same outer map, in
//! parallel across patches with `rayon`. Each patch is an independent composition, so the
//! results equal [`super::compose`] patch by patch (the tests check that); the work is split
//! over the worker threads, each with its own scratch [`Composer`].

use super::{Composer, InnerMap};
use crate::Result;
use crate::point::Point;
use crate::tensor::TensorMap;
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
#[derive(Debug, Clone, Default)]
pub struct Deformer {
    composers: Vec<Composer>,
}

impl Deformer {
    /// An empty deformer (its composers are made on the first call).
    pub fn new() -> Self {
        Deformer::default()
    }

    /// `outer ∘ inner` for every inner map (patch i uses composer i, whose tables are reused
    /// while patch i and the outer degrees are unchanged); the same results as
    /// [`compose_many`].
    pub fn compose<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inners: &[InnerMap],
    ) -> Result<Vec<TensorMap<P>>> {
        self.composers.resize_with(inners.len(), Composer::new);
        self.composers
            .par_iter_mut()
            .zip(inners.par_iter())
            .map(|(c, inner)| c.compose(outer, inner))
            .collect()
    }

    /// The Euclidean control points (and weights, empty when polynomial) of every composed
    /// patch into `out` (one entry per patch; resized), reusing its vectors: no allocation
    /// once warm.
    pub fn points_into<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inners: &[InnerMap],
        out: &mut Vec<(Vec<P>, Vec<f64>)>,
    ) -> Result<()> {
        self.composers.resize_with(inners.len(), Composer::new);
        out.resize_with(inners.len(), Default::default);
        self.composers
            .par_iter_mut()
            .zip(inners.par_iter())
            .zip(out.par_iter_mut())
            .try_for_each(|((c, inner), (pts, w))| c.points_into(outer, inner, pts, w))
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
            // Independently: a composed patch evaluates to outer(inner(s, t)).
            for (inner, r) in inners.iter().zip(&want2) {
                let t = [0.3, 0.8];
                let x = r.eval(&t).unwrap();
                let y = moved.eval(&inner.eval(&t).unwrap()).unwrap();
                assert!((x - y).length() < 1e-12, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn a_bad_patch_is_an_error() {
        let outer = lattice(false);
        let mut inners = patches();
        inners.push(InnerMap::new(vec![1], vec![vec![0.5; 2]; 2], None).unwrap());
        assert!(compose_many(&outer, &inners).is_err());
        assert!(Deformer::new().compose(&outer, &inners).is_err());
    }
}
