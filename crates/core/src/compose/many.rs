//! Free-form deformation of many patches: every inner map (a patch of a model, usually a
//! surface inside a volume — Lasser's Theorem 2/4) composed through the same outer map, in
//! parallel across patches with `rayon`. Each patch is an independent composition, so the
//! results equal [`super::compose`] patch by patch (the tests check that); the work is split
//! over the worker threads, each with its own scratch [`Composer`].

use super::composer::{MAX_STACK_DIM, apply_linear, fast};
use super::shape::composed_degree;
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
///
/// **Rank-1 updates.** The composed net is linear in the outer points, c = M·b, so when only
/// a few outer points moved since the last call (a drag moves one), the linear-map deformer
/// updates the composed net it kept instead of redoing the product:
/// c' = c + Σ_{I moved} M[·, I]·(b'_I − b_I) (homogeneous points for rational maps) — S·(DIM+1)
/// multiply-adds per moved point and patch instead of S·(DIM+1)·(l+1)(m+1)(n+1). It is used
/// while at most a quarter of the outer points changed; after [`REFRESH`] such updates in a
/// row the full product is taken again, so that the rounding of the updates cannot build up
/// (the tests check the updated net against the full product to 1e-12 relative). The
/// updates run on the calling thread (a few microseconds per patch: waking rayon's workers
/// would cost more); full products run in parallel. [`Deformer::incremental`] turns the
/// updates off (every call then takes the full product, as a baseline).
#[derive(Debug, Clone, Default)]
pub struct Deformer {
    composers: Vec<Composer>,
    linear: bool,
    full_only: bool,
    maps: Vec<LinearPatch>,
    /// The outer points of the last call, homogeneous and interleaved ((DIM + 1) numbers
    /// each: the points and 1 for a polynomial net), and the scratch of this call's.
    last: Vec<f64>,
    next: Vec<f64>,
    /// Outer points moved since the last call: (flat index, offset into `deltas`).
    moved: Vec<usize>,
    deltas: Vec<f64>,
}

/// How many rank-1 updates a linear patch takes before the full product is taken again.
pub const REFRESH: usize = 64;

/// A patch's composition as a linear map, with what it was built for.
#[derive(Debug, Clone, Default)]
struct LinearPatch {
    inner: Option<InnerMap>,
    outer_degree: Vec<usize>,
    m: Vec<f64>,
    /// The composed coordinates (`dim` each, interleaved) for the outer points `Deformer::last`
    /// when `synced`.
    buf: Vec<f64>,
    dim: usize,
    synced: bool,
    /// Rank-1 updates since the last full product.
    updates: usize,
}

impl LinearPatch {
    /// Whether the kept map and composed net fit `outer ∘ inner`, so that a rank-1 update of
    /// `moved` outer points is possible.
    fn can_update<P: Point>(&self, outer: &TensorMap<P>, inner: &InnerMap, moved: usize) -> bool {
        self.synced
            && self.updates + moved <= REFRESH
            && self.outer_degree == outer.degree()
            && self.dim == P::DIM + usize::from(outer.is_rational() || inner.is_rational())
            && self.inner.as_ref() == Some(inner)
    }

    /// The composed homogeneous (or, when both maps are polynomial, Euclidean) coordinates
    /// of `outer ∘ inner` into `self.buf`, interleaved; returns (points, coordinates each).
    /// `update`: the moved outer points and their displacements (homogeneous, DIM + 1 each)
    /// when a rank-1 update is to be taken ([`LinearPatch::can_update`]).
    fn apply<P: Point>(
        &mut self,
        c: &mut Composer,
        outer: &TensorMap<P>,
        inner: &InnerMap,
        update: Option<(&[usize], &[f64])>,
    ) -> Result<(usize, usize)> {
        let rational = outer.is_rational() || inner.is_rational();
        let dim = P::DIM + usize::from(rational);
        if let Some((moved, deltas)) = update {
            let sz = self.buf.len() / dim;
            for (k, &i) in moved.iter().enumerate() {
                let d = &deltas[k * (P::DIM + 1)..k * (P::DIM + 1) + dim];
                let col = &self.m[i * sz..(i + 1) * sz];
                for (o, &a) in self.buf.chunks_exact_mut(dim).zip(col) {
                    for (oc, &dc) in o.iter_mut().zip(d) {
                        *oc += a * dc;
                    }
                }
            }
            self.updates += moved.len();
            return Ok((sz, dim));
        }
        self.synced = false;
        if self.inner.as_ref() != Some(inner) || self.outer_degree != outer.degree() {
            self.inner = None;
            c.linear_map(outer.degree(), inner, &mut self.m)?;
            self.inner = Some(inner.clone());
            self.outer_degree = outer.degree().to_vec();
        }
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
        self.dim = dim;
        self.updates = 0;
        Ok((self.buf.len() / dim, dim))
    }
}

fn linear_ok<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> bool {
    fast(inner, outer.params()) && P::DIM < MAX_STACK_DIM
}

/// The homogeneous coordinates of `outer`'s points, interleaved, into `out`.
fn lift<P: Point>(outer: &TensorMap<P>, out: &mut Vec<f64>) {
    out.clear();
    match outer {
        TensorMap::Polynomial(o) => {
            for p in o.points() {
                out.extend((0..P::DIM).map(|k| p.coord(k)));
                out.push(1.0);
            }
        }
        TensorMap::Rational(r) => {
            for p in r.homogeneous().points() {
                out.extend((0..=P::DIM).map(|k| p.coord(k)));
            }
        }
    }
}

/// One patch's composed net as a `TensorMap` from its coordinates.
fn to_map<P: Point>(b: &[f64], sz: usize, dim: usize, deg: Vec<usize>) -> TensorMap<P> {
    if dim == P::DIM {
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
    }
}

/// One patch's Euclidean points and weights from its coordinates.
fn to_points<P: Point>(
    b: &[f64],
    sz: usize,
    dim: usize,
    pts: &mut Vec<P>,
    w: &mut Vec<f64>,
) -> Result<()> {
    pts.clear();
    w.clear();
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
}

impl Deformer {
    /// An empty deformer (its composers are made on the first call).
    pub fn new() -> Self {
        Deformer::default()
    }

    /// A deformer that keeps each patch's composition as a linear map of the outer control
    /// points (see the type's documentation): the fastest choice for a drag of the outer net.
    /// Rank-1 updates are on.
    pub fn with_linear_maps() -> Self {
        Deformer {
            linear: true,
            ..Deformer::default()
        }
    }

    /// Whether a linear-map deformer may update the composed nets it kept by rank-1 updates
    /// when few outer points moved (default `true`; `false`: the full matrix product on every
    /// call). No effect without linear maps.
    pub fn incremental(mut self, on: bool) -> Self {
        self.full_only = !on;
        self
    }

    fn prepare(&mut self, n: usize) {
        self.composers.resize_with(n, Composer::new);
        if self.linear {
            self.maps.resize_with(n, LinearPatch::default);
        }
    }

    /// For linear maps: lifts `outer`, finds the points moved since the last call, and says
    /// whether every patch can take a rank-1 update (then no patch needs a product). Ends
    /// with `self.last` holding the new points.
    fn diff<P: Point>(&mut self, outer: &TensorMap<P>, inners: &[InnerMap]) -> bool {
        lift(outer, &mut self.next);
        self.moved.clear();
        self.deltas.clear();
        let w = P::DIM + 1;
        let comparable = !self.full_only && self.last.len() == self.next.len();
        if comparable {
            for (i, (a, b)) in self
                .next
                .chunks_exact(w)
                .zip(self.last.chunks_exact(w))
                .enumerate()
            {
                if a != b {
                    self.moved.push(i);
                    self.deltas.extend(a.iter().zip(b).map(|(x, y)| x - y));
                }
            }
        }
        std::mem::swap(&mut self.last, &mut self.next);
        let npts = self.last.len() / w;
        comparable
            && self.moved.len() * 4 <= npts
            && self.maps.iter().zip(inners).all(|(lp, inner)| {
                linear_ok(outer, inner) && lp.can_update(outer, inner, self.moved.len())
            })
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
        let cheap = self.diff(outer, inners);
        let (moved, deltas) = (&self.moved[..], &self.deltas[..]);
        let one = |c: &mut Composer, lp: &mut LinearPatch, inner: &InnerMap| {
            if !linear_ok(outer, inner) {
                return c.compose(outer, inner);
            }
            let update = cheap.then_some((moved, deltas));
            let (sz, dim) = lp.apply(c, outer, inner, update)?;
            lp.synced = true;
            let deg = composed_degree(outer.degree(), inner.degree())?;
            Ok(to_map(&lp.buf, sz, dim, deg))
        };
        if cheap {
            return self
                .composers
                .iter_mut()
                .zip(self.maps.iter_mut())
                .zip(inners)
                .map(|((c, lp), inner)| one(c, lp, inner))
                .collect();
        }
        self.maps.iter_mut().for_each(|lp| lp.synced = false);
        self.composers
            .par_iter_mut()
            .zip(self.maps.par_iter_mut())
            .zip(inners.par_iter())
            .map(|((c, lp), inner)| one(c, lp, inner))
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
        let cheap = self.diff(outer, inners);
        let (moved, deltas) = (&self.moved[..], &self.deltas[..]);
        let one = |c: &mut Composer,
                   lp: &mut LinearPatch,
                   inner: &InnerMap,
                   (pts, w): &mut (Vec<P>, Vec<f64>)| {
            if !linear_ok(outer, inner) {
                return c.points_into(outer, inner, pts, w);
            }
            let update = cheap.then_some((moved, deltas));
            let (sz, dim) = lp.apply(c, outer, inner, update)?;
            lp.synced = true;
            to_points(&lp.buf, sz, dim, pts, w)
        };
        if cheap {
            return self
                .composers
                .iter_mut()
                .zip(self.maps.iter_mut())
                .zip(inners)
                .zip(out.iter_mut())
                .try_for_each(|(((c, lp), inner), o)| one(c, lp, inner, o));
        }
        self.maps.iter_mut().for_each(|lp| lp.synced = false);
        self.composers
            .par_iter_mut()
            .zip(self.maps.par_iter_mut())
            .zip(inners.par_iter())
            .zip(out.par_iter_mut())
            .try_for_each(|(((c, lp), inner), o)| one(c, lp, inner, o))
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

    /// The lattice with points `moved` displaced (and, if rational, their weights changed);
    /// the other points keep their coordinates exactly (homogeneous ones if rational).
    fn nudge(outer: &TensorMap<DVec3>, moved: &[usize], step: usize) -> TensorMap<DVec3> {
        let shift = |i: usize| {
            let a = (step * 7 + i) as f64 * 0.37;
            (
                DVec3::new(0.05 * a.cos(), 0.04 * a.sin(), 0.03 * (1.3 * a).cos()),
                1.0 + 0.05 * (0.9 * a).sin(),
            )
        };
        match outer {
            TensorMap::Polynomial(n) => {
                let mut pts = n.points().to_vec();
                for &i in moved {
                    pts[i] += shift(i).0;
                }
                TensorMap::Polynomial(TensorNet::from_parts(n.degree().to_vec(), pts))
            }
            TensorMap::Rational(r) => {
                let h = r.homogeneous();
                let mut pts = h.points().to_vec();
                for &i in moved {
                    let (d, s) = shift(i);
                    let p = pts[i].project() + d;
                    let w = pts[i].w * s;
                    pts[i] = Hom { wp: p * w, w };
                }
                TensorMap::Rational(RationalTensorNet::from_homogeneous(TensorNet::from_parts(
                    h.degree().to_vec(),
                    pts,
                )))
            }
        }
    }

    fn assert_close(got: &[TensorMap<DVec3>], want: &[TensorMap<DVec3>], what: &str) {
        assert_eq!(got.len(), want.len(), "{what}: number of nets");
        for (g, w) in got.iter().zip(want) {
            assert_eq!(g.degree(), w.degree());
            assert_eq!(g.is_rational(), w.is_rational());
            let (gp, wp) = (g.points(), w.points());
            assert_eq!(gp.len(), wp.len(), "{what}: number of points");
            assert_eq!(
                g.weights().map(|w| w.len()),
                w.weights().map(|w| w.len()),
                "{what}: number of weights"
            );
            let scale = wp.iter().map(|p| p.length()).fold(1.0, f64::max);
            for (a, b) in gp.iter().zip(&wp) {
                assert!((*a - *b).length() <= 1e-12 * scale, "{what}: {a} vs {b}");
            }
            for (a, b) in g
                .weights()
                .unwrap_or_default()
                .iter()
                .zip(&w.weights().unwrap_or_default())
            {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs(),
                    "{what}: weight {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn rank_one_updates_equal_full_recomposition() {
        for rational in [false, true] {
            let mut outer = lattice(rational);
            let inners = patches();
            let mut upd = Deformer::with_linear_maps();
            let mut full = Deformer::with_linear_maps().incremental(false);
            let mut out = Vec::new();
            upd.compose(&outer, &inners).unwrap();
            let mut updates = 0;
            // A drag of one interior point, then of two points, a move of the whole lattice
            // (full product again), and long enough to pass REFRESH.
            for step in 0..3 * REFRESH {
                let moved: Vec<usize> = match (step, step % 50) {
                    (140, _) => (0..64).collect(),
                    (_, 0..=29) => vec![21],
                    (_, 30..=39) => vec![5, 42],
                    _ => vec![(step * 13) % 64],
                };
                outer = nudge(&outer, &moved, step);
                // The reference: the full product (itself checked against `compose` here
                // every 16 steps and in `many_patches_equal_one_by_one`).
                let want = full.compose(&outer, &inners).unwrap();
                assert_eq!(full.maps[0].updates, 0);
                if step % 16 == 0 {
                    let direct: Vec<_> =
                        inners.iter().map(|i| compose(&outer, i).unwrap()).collect();
                    assert_close(&want, &direct, &format!("full, step {step}"));
                }
                let before = upd.maps[0].updates;
                let got = if step % 2 == 0 {
                    upd.compose(&outer, &inners).unwrap()
                } else {
                    upd.points_into(&outer, &inners, &mut out).unwrap();
                    out.iter()
                        .zip(&want)
                        .map(|((p, w), m)| {
                            let w = (!w.is_empty()).then(|| w.clone());
                            TensorMap::new(m.degree().to_vec(), p.clone(), w).unwrap()
                        })
                        .collect()
                };
                let after = upd.maps[0].updates;
                // The update path was taken exactly when few points moved and REFRESH allows.
                if moved.len() <= 16 && before + moved.len() <= REFRESH {
                    assert_eq!(after, before + moved.len(), "step {step}");
                    updates += 1;
                } else {
                    assert_eq!(after, 0, "step {step}: full product");
                }
                assert_close(&got, &want, &format!("rank-1, step {step}"));
            }
            assert!(updates > 2 * REFRESH, "{updates} updates");
            // Unchanged outer net: nothing to do, the same result.
            let a = upd.compose(&outer, &inners).unwrap();
            assert_eq!(upd.compose(&outer, &inners).unwrap(), a);
            // A changed patch set: its maps are rebuilt, never updated from stale ones.
            let fewer = &inners[1..4];
            let want: Vec<_> = fewer.iter().map(|i| compose(&outer, i).unwrap()).collect();
            assert_close(&upd.compose(&outer, fewer).unwrap(), &want, "fewer patches");
            outer = nudge(&outer, &[21], 999);
            let want: Vec<_> = fewer.iter().map(|i| compose(&outer, i).unwrap()).collect();
            assert_close(&upd.compose(&outer, fewer).unwrap(), &want, "after rebuild");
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
