//! The allocation-free path of the `product` algorithm for curves and surfaces as inner maps,
//! and [`Composer`], the reusable scratch space a caller keeps across a drag.
//!
//! For a curve or a surface as inner map (J ∈ {1, 2}: Lasser's Theorems 1–4 and every curve or
//! surface into a K-parameter net) every polynomial of [`super::product`] has at most two
//! parameters, so the degree bookkeeping fits in a pair (a curve's degree N is held as (0, N),
//! one row). This module runs *exactly the same arithmetic, in the same order* as
//! [`super::product::product_net_general`] (powers U_d^i, (W − U_d)^k in the scaled Bernstein
//! basis; A_{d,i} = C(l_d, i) U_d^i (W − U_d)^{l_d−i}; the last outer direction by scaling, the
//! others by the l_d + 1 basis products or by de Casteljau on polynomials, whichever the same
//! multiply-add count prefers; binomials divided out at the end), so the results are equal —
//! the tests compare both paths with `==` on random inputs of every combination. What differs
//! is only the bookkeeping:
//!
//! * every buffer lives in a [`Composer`] and is reused (no allocation once warm — the general
//!   path made about 25 small allocations per call, which dominated the cubic-into-bicubic
//!   case);
//! * the coordinates of the composed points are interleaved (point by point), so that each
//!   convolution step runs over DIM·row contiguous numbers instead of DIM separate short rows;
//! * binomial rows C(n, ·) are cached (computing C(18, ·) afresh costs more than a hundred
//!   divisions);
//! * optionally ([`Composer::new`]) the inner-map part — the scaled coefficients of U_d and
//!   W − U_d and the basis polynomials A_{d,i}, the "Bernstein power tables" — is cached and
//!   reused while the inner map and the outer degrees stay the same (an outer net dragged in
//!   the editor, an FFD lattice moved), keyed by an exact copy of the inner map;
//! * a rational outer net is read in place (no homogeneous copy), a polynomial outer net with a
//!   rational inner map is lifted to (b, 1) on the fly.
//!
//! [`super::product_net`] and [`super::compose`] use a per-thread [`Composer`] without
//! the inner cache, so they take the fast path too (allocating only the result).

mod kernel;

use super::InnerMap;
use super::product::product_net_general;
use super::shape::{check_shapes, composed_degree};
use crate::bernstein::{MAX_DEGREE, binomial};
use crate::point::{Hom, Point};
use crate::tensor::{RationalTensorNet, TensorMap, TensorNet};
use crate::{Error, Result};
use kernel::{Scratch, conv_sum, scale_sum};

/// Reusable scratch space (and an optional cache of the inner map's Bernstein power tables)
/// for composition by the `product` algorithm. Keep one across a drag: after the first call
/// with a given shape, composing a curve or a surface allocates nothing but the result
/// ([`Composer::compose`]) or nothing at all ([`Composer::net_into`],
/// [`Composer::points_into`]). Inner maps with J ≥ 3 parameters go to the general path
/// ([`super::product::product_net_general`]).
///
/// The results equal [`super::compose`] (the same arithmetic in the same order).
#[derive(Debug, Clone)]
pub struct Composer {
    cache: bool,
    /// The instruction set of the arithmetic (the widest vectors of this CPU).
    arch: pulp::Arch,
    /// Binomial rows (n, C(n, 0..=n)), computed with [`binomial`].
    rows: Vec<(usize, Vec<f64>)>,
    /// Whether `u`, `s`, `basis` hold the tables of the inner map described by the key.
    valid: bool,
    key_outer: Vec<usize>,
    key_n: Deg,
    key_params: usize,
    key_coords: Vec<f64>,
    key_weights: Option<Vec<f64>>,
    /// Scaled coefficients of U_d and W − U_d: K rows of N + 1.
    u: Vec<f64>,
    s: Vec<f64>,
    /// A_{d,i} = C(l_d, i) U_d^i (W − U_d)^{l_d − i}: direction d starts at `basis_off[d]`,
    /// (l_d + 1) rows of l_d·N + 1.
    basis: Vec<f64>,
    basis_off: Vec<usize>,
    /// Powers of U_d and of W − U_d (p^0, …, p^{l_d}, p^i at `offs[i]`).
    pu: Vec<f64>,
    ps: Vec<f64>,
    offs: Vec<usize>,
    /// W − U_d and U_d side by side for each direction (the two "parameters" of a de
    /// Casteljau step): direction d at `2·d·(N + 1)`.
    su: Vec<f64>,
    /// Polynomials of the contraction, and de Casteljau levels.
    cur: Vec<f64>,
    next: Vec<f64>,
    ca: Vec<f64>,
    cb: Vec<f64>,
    /// Scratch of the convolutions (zero-padded rows) and of the first contraction step (the
    /// outer points of one basis-polynomial sum).
    pad: Scratch,
    xs: Vec<f64>,
}

impl Default for Composer {
    fn default() -> Self {
        Composer::new()
    }
}

/// A degree (d0, d1) of a polynomial in at most two parameters; a one-parameter degree N is
/// held as (0, N) (one row), which makes every loop below the one-parameter loop.
type Deg = [usize; 2];

fn len(d: Deg) -> usize {
    (d[0] + 1) * (d[1] + 1)
}

fn add(a: Deg, b: Deg) -> Deg {
    [a[0] + b[0], a[1] + b[1]]
}

fn times(a: Deg, k: usize) -> Deg {
    [a[0] * k, a[1] * k]
}

fn zeroed(v: &mut Vec<f64>, n: usize) {
    v.clear();
    v.resize(n, 0.0);
}

/// Binomial row n from the cache (computed once with [`binomial`]); the index stays valid
/// until the cache is trimmed at the start of the next composition.
fn row(rows: &mut Vec<(usize, Vec<f64>)>, n: usize) -> usize {
    if let Some(i) = rows.iter().position(|(m, _)| *m == n) {
        return i;
    }
    rows.push((n, (0..=n).map(|k| binomial(n, k)).collect()));
    rows.len() - 1
}

/// The number of cached binomial rows above which the cache is emptied.
const MAX_ROWS: usize = 32;

/// The largest point dimension composed without a heap buffer for the coordinates.
pub(crate) const MAX_STACK_DIM: usize = 16;

thread_local! {
    static SCRATCH: std::cell::RefCell<Composer> = std::cell::RefCell::new(Composer::without_cache());
}

/// Runs `f` with this thread's scratch [`Composer`] (no inner cache), or a fresh one if it is
/// in use.
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut Composer) -> R) -> R {
    SCRATCH.with(|c| match c.try_borrow_mut() {
        Ok(mut c) => f(&mut c),
        Err(_) => f(&mut Composer::without_cache()),
    })
}

/// Point `f` of type `T` from interleaved coefficients (`T::DIM` numbers per point).
#[inline]
fn point_at<T: Point>(cur: &[f64], f: usize) -> T {
    T::from_coords(&cur[f * T::DIM..(f + 1) * T::DIM])
}

/// Points of type `T` from interleaved coefficients into `out` (cleared).
fn emit<T: Point>(cur: &[f64], sz: usize, out: &mut Vec<T>) {
    out.clear();
    out.extend((0..sz).map(|f| point_at::<T>(cur, f)));
}

/// Whether the fast path takes this case: J ∈ {1, 2} inner parameters, K ≥ 1.
pub(crate) fn fast(inner: &InnerMap, k: usize) -> bool {
    matches!(inner.params(), 1 | 2) && k > 0
}

/// The composed degree as a `Vec` (the result's), from the fast path's (d0, d1).
fn out_degree(inner: &InnerMap, d: Deg) -> Vec<usize> {
    if inner.params() == 1 {
        vec![d[1]]
    } else {
        d.to_vec()
    }
}

/// The general path for any map ([`product_net_general`], homogeneous when either side is
/// rational).
fn general<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<TensorMap<P>> {
    if let (TensorMap::Polynomial(o), false) = (outer, inner.is_rational()) {
        return Ok(TensorMap::Polynomial(product_net_general(o, inner)?));
    }
    let h = product_net_general(&outer.homogeneous(), inner)?;
    Ok(TensorMap::Rational(RationalTensorNet::from_homogeneous(h)))
}

impl Composer {
    /// A composer that caches the inner map's power tables between calls (reused while the
    /// inner map and the outer degrees are unchanged, e.g. while an outer net is dragged).
    pub fn new() -> Self {
        Composer {
            cache: true,
            arch: pulp::Arch::new(),
            rows: Vec::new(),
            valid: false,
            key_outer: Vec::new(),
            key_n: [0, 0],
            key_params: 0,
            key_coords: Vec::new(),
            key_weights: None,
            u: Vec::new(),
            s: Vec::new(),
            basis: Vec::new(),
            basis_off: Vec::new(),
            pu: Vec::new(),
            ps: Vec::new(),
            offs: Vec::new(),
            su: Vec::new(),
            cur: Vec::new(),
            next: Vec::new(),
            ca: Vec::new(),
            cb: Vec::new(),
            pad: Scratch::default(),
            xs: Vec::new(),
        }
    }

    /// A composer that reuses its buffers but recomputes the inner map's tables on every call
    /// (what [`super::compose`] uses per thread).
    pub fn without_cache() -> Self {
        Composer {
            cache: false,
            ..Composer::new()
        }
    }

    /// `outer ∘ inner` by the product algorithm, like [`super::compose`] (polynomial when both
    /// maps are, rational otherwise); allocates only the result (J ≤ 2).
    pub fn compose<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inner: &InnerMap,
    ) -> Result<TensorMap<P>> {
        if !fast(inner, outer.params()) || P::DIM >= MAX_STACK_DIM {
            return general(outer, inner);
        }
        match (outer, inner.is_rational()) {
            (TensorMap::Polynomial(o), false) => {
                let mut pts = Vec::new();
                let d = self.net(o.degree(), o.points().len(), inner, &mut pts, |f, c| {
                    o.points()[f].coord(c)
                })?;
                Ok(TensorMap::Polynomial(TensorNet::from_parts(
                    out_degree(inner, d),
                    pts,
                )))
            }
            _ => {
                let mut pts: Vec<Hom<P>> = Vec::new();
                let d = self.homogeneous_net(outer, inner, &mut pts)?;
                Ok(TensorMap::Rational(RationalTensorNet::from_homogeneous(
                    TensorNet::from_parts(out_degree(inner, d), pts),
                )))
            }
        }
    }

    /// The composed net's control points of `outer ∘ inner` ([`super::product_net`])
    /// written into `out` (cleared first; no allocation once its capacity suffices, for J ≤ 2). Run it on `Hom<P>` points for rational cases. Returns nothing; the
    /// degree is (Σ l_d)·N per inner direction.
    pub fn net_into<T: Point>(
        &mut self,
        outer: &TensorNet<T>,
        inner: &InnerMap,
        out: &mut Vec<T>,
    ) -> Result<()> {
        if !fast(inner, outer.params()) || T::DIM > MAX_STACK_DIM {
            let net = product_net_general(outer, inner)?;
            out.clear();
            out.extend_from_slice(net.points());
            return Ok(());
        }
        self.net(outer.degree(), outer.points().len(), inner, out, |f, c| {
            outer.points()[f].coord(c)
        })?;
        Ok(())
    }

    /// The Euclidean control points of `outer ∘ inner` into `points` and, when the result is
    /// rational, its weights into `weights` (cleared, left empty for a polynomial result) —
    /// what an editor redraws on every frame of a drag; no allocation once warm (J ≤ 2).
    /// Errors as [`super::compose`], and [`Error::Weight`] for a composed weight that is 0
    /// (a control point at infinity).
    pub fn points_into<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inner: &InnerMap,
        points: &mut Vec<P>,
        weights: &mut Vec<f64>,
    ) -> Result<()> {
        weights.clear();
        if let (TensorMap::Polynomial(o), false) = (outer, inner.is_rational()) {
            return self.net_into(o, inner, points);
        }
        points.clear();
        let mut push = |h: Hom<P>| -> Result<()> {
            if h.w == 0.0 || !h.w.is_finite() {
                return Err(Error::Weight(format!(
                    "composed weight {} of control point {} (a point at infinity)",
                    h.w,
                    points.len()
                )));
            }
            points.push(h.project());
            weights.push(h.w);
            Ok(())
        };
        if !fast(inner, outer.params()) || P::DIM >= MAX_STACK_DIM {
            let h = product_net_general(&outer.homogeneous(), inner)?;
            for &p in h.points() {
                push(p)?;
            }
            return Ok(());
        }
        // Build the homogeneous points straight into the Euclidean lists.
        let sz = len(self.homogeneous_coords(outer, inner)?);
        for f in 0..sz {
            push(point_at(&self.cur, f))?;
        }
        Ok(())
    }

    /// Homogeneous control points of the inner map composed into `outer` (either kind) into `out`;
    /// returns the composed degree.
    fn homogeneous_net<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inner: &InnerMap,
        out: &mut Vec<Hom<P>>,
    ) -> Result<Deg> {
        let d = self.homogeneous_coords(outer, inner)?;
        emit(&self.cur, len(d), out);
        Ok(d)
    }

    /// The kernel on the homogeneous points of `outer` (a rational net read in place, a
    /// polynomial one lifted to (b, 1) on the fly); the coefficients are left in `self.cur`.
    /// Returns the composed degree.
    fn homogeneous_coords<P: Point>(
        &mut self,
        outer: &TensorMap<P>,
        inner: &InnerMap,
    ) -> Result<Deg> {
        match outer {
            TensorMap::Rational(r) => {
                let h = r.homogeneous();
                self.kernel::<Hom<P>>(h.degree(), h.points().len(), inner, |f, c| {
                    h.points()[f].coord(c)
                })
            }
            TensorMap::Polynomial(o) => {
                self.kernel::<Hom<P>>(o.degree(), o.points().len(), inner, |f, c| {
                    if c < P::DIM {
                        o.points()[f].coord(c)
                    } else {
                        1.0
                    }
                })
            }
        }
    }

    /// The kernel with points of type `T` (coordinate `c` of outer point `f` given by
    /// `coord`), result into `out`; returns the composed degree.
    fn net<T: Point>(
        &mut self,
        l: &[usize],
        npts: usize,
        inner: &InnerMap,
        out: &mut Vec<T>,
        coord: impl Fn(usize, usize) -> f64,
    ) -> Result<Deg> {
        let d = self.kernel::<T>(l, npts, inner, coord)?;
        emit(&self.cur, len(d), out);
        Ok(d)
    }

    /// The inner-map tables (U_d, W − U_d, A_{d,i}) for outer degrees `l`, reused when cached.
    fn tables(&mut self, l: &[usize], inner: &InnerMap) {
        let n = inner_deg(inner);
        let nl = len(n);
        let k = l.len();
        if self.cache
            && self.valid
            && self.key_n == n
            && self.key_params == inner.params()
            && self.key_outer == l
            && self.key_weights.as_deref() == inner.weights()
            && (0..k).all(|d| self.key_coords[d * nl..(d + 1) * nl] == *inner.coord(d))
        {
            return;
        }
        self.valid = false;
        // β_g·C(N, g): the weight and the scaled-basis factor of inner control point g
        // (C(N0, g0)·C(N1, g1) for surfaces, multiplied in the general path's order).
        let (r0, r1) = (row(&mut self.rows, n[0]), row(&mut self.rows, n[1]));
        zeroed(&mut self.u, k * nl);
        zeroed(&mut self.s, k * nl);
        for d in 0..k {
            let c = inner.coord(d);
            for g in 0..nl {
                let bw = self.rows[r0].1[g / (n[1] + 1)] * self.rows[r1].1[g % (n[1] + 1)];
                let w = inner.weight(g) * bw;
                self.u[d * nl + g] = c[g] * w;
                self.s[d * nl + g] = w - c[g] * w;
            }
        }
        let lmax = l.iter().copied().max().unwrap_or(0).max(1);
        self.offs.clear();
        self.offs.push(0);
        for i in 0..=lmax {
            let o = self.offs[i] + len(times(n, i));
            self.offs.push(o);
        }
        self.basis_off.clear();
        self.basis_off.push(0);
        for d in 0..k {
            let o = self.basis_off[d] + (l[d] + 1) * len(times(n, l[d]));
            self.basis_off.push(o);
        }
        zeroed(&mut self.basis, self.basis_off[k]);
        zeroed(&mut self.pu, self.offs[lmax + 1]);
        zeroed(&mut self.ps, self.offs[lmax + 1]);
        self.su.clear();
        for d in 0..k {
            self.su.extend_from_slice(&self.s[d * nl..(d + 1) * nl]);
            self.su.extend_from_slice(&self.u[d * nl..(d + 1) * nl]);
        }
        let offs = &self.offs;
        let fill = |p: &[f64], buf: &mut [f64], upto: usize, pad: &mut Scratch| {
            buf[..offs[upto + 1]].iter_mut().for_each(|x| *x = 0.0);
            buf[0] = 1.0;
            for i in 1..=upto {
                let (prev, next) = buf.split_at_mut(offs[i]);
                let prev = &prev[offs[i - 1]..];
                conv_sum(
                    self.arch,
                    p,
                    0,
                    prev,
                    0,
                    1,
                    n,
                    times(n, i - 1),
                    1,
                    next,
                    pad,
                );
            }
        };
        for d in 0..k {
            let ld = l[d];
            fill(
                &self.u[d * nl..(d + 1) * nl],
                &mut self.pu,
                ld,
                &mut self.pad,
            );
            fill(
                &self.s[d * nl..(d + 1) * nl],
                &mut self.ps,
                ld,
                &mut self.pad,
            );
            let la = len(times(n, ld));
            let rl = row(&mut self.rows, ld);
            let a = &mut self.basis[self.basis_off[d]..self.basis_off[d + 1]];
            for (i, ai) in a.chunks_exact_mut(la).enumerate() {
                let (pu, ps) = (&self.pu[offs[i]..], &self.ps[offs[ld - i]..]);
                conv_sum(
                    self.arch,
                    pu,
                    0,
                    ps,
                    0,
                    1,
                    times(n, i),
                    times(n, ld - i),
                    1,
                    ai,
                    &mut self.pad,
                );
                let c = self.rows[rl].1[i];
                ai.iter_mut().for_each(|x| *x *= c);
            }
        }
        if self.cache {
            self.key_n = n;
            self.key_params = inner.params();
            self.key_outer.clear();
            self.key_outer.extend_from_slice(l);
            self.key_coords.clear();
            for d in 0..k {
                self.key_coords.extend_from_slice(inner.coord(d));
            }
            match (&mut self.key_weights, inner.weights()) {
                (Some(kw), Some(w)) => {
                    kw.clear();
                    kw.extend_from_slice(w);
                }
                (kw, w) => *kw = w.map(<[f64]>::to_vec),
            }
            self.valid = true;
        }
    }

    /// The kernel for points of type `T` (coordinate `c` of outer point `f` is `coord(f, c)`):
    /// leaves the composed coefficients (normalised Bernstein form, row-major) in `self.cur`,
    /// point by point with the `T::DIM` coordinates interleaved (point f at
    /// `f·DIM .. (f+1)·DIM`), so that every convolution runs over DIM·row contiguous numbers;
    /// returns the composed degree. Per coefficient, the additions happen in the order of the
    /// general path (which keeps the coordinates apart), so the sums are the same.
    fn kernel<T: Point>(
        &mut self,
        l: &[usize],
        npts: usize,
        inner: &InnerMap,
        coord: impl Fn(usize, usize) -> f64,
    ) -> Result<Deg> {
        let dim = T::DIM;
        check_shapes(l.len(), inner)?;
        debug_assert!(fast(inner, l.len()) && dim <= MAX_STACK_DIM);
        let r: usize = l.iter().sum();
        if inner
            .degree()
            .iter()
            .any(|&n| r.saturating_mul(n) > MAX_DEGREE)
        {
            composed_degree(l, inner.degree())?;
        }
        let n = inner_deg(inner);
        crate::tensor::net_size(&times(n, r))?;
        let k = l.len();
        if self.rows.len() > MAX_ROWS {
            self.rows.clear();
        }
        self.tables(l, inner);
        // Step 2: the last direction, by scaling (the control points are constants).
        let last = k - 1;
        let len_last = l[last] + 1;
        let mut cur_deg = times(n, l[last]);
        let mut sz = len(cur_deg);
        let mut prefix = npts / len_last;
        // Written whole below: no zeroing.
        self.cur.resize(prefix * sz * dim, 0.0);
        let basis_last = &self.basis[self.basis_off[last]..self.basis_off[last + 1]];
        zeroed(&mut self.xs, len_last * dim);
        for p in 0..prefix {
            for (f, x) in self.xs.chunks_exact_mut(dim).enumerate() {
                for (c, xc) in x.iter_mut().enumerate() {
                    *xc = coord(p * len_last + f, c);
                }
            }
            let dst = &mut self.cur[p * sz * dim..(p + 1) * sz * dim];
            scale_sum(self.arch, basis_last, &self.xs, len_last, sz, dim, dst);
        }
        // Step 3: the remaining directions (the same choice of method as the general path).
        let nlen = len(n);
        for d in (0..last).rev() {
            let len_d = l[d] + 1;
            let deg_a = times(n, l[d]);
            let la = len(deg_a);
            let new_deg = add(cur_deg, deg_a);
            let new_sz = len(new_deg);
            let new_prefix = prefix / len_d;
            // Written whole below: no zeroing.
            self.next.resize(new_prefix * new_sz * dim, 0.0);
            let cost_basis = len_d * sz * la;
            let cost_casteljau: usize = (1..len_d)
                .map(|r| (len_d - r) * 2 * len(add(cur_deg, times(n, r - 1))) * nlen)
                .sum();
            let su = &self.su[2 * d * nlen..2 * (d + 1) * nlen];
            let (psz, nsz) = (sz * dim, new_sz * dim);
            if cost_casteljau < cost_basis {
                // Every level is written before it is read: no zeroing.
                self.ca.resize(len_d * nsz, 0.0);
                self.cb.resize(len_d * nsz, 0.0);
                let (mut a, mut b) = (&mut self.ca, &mut self.cb);
                for q in 0..new_prefix {
                    let p0 = &self.cur[q * len_d * psz..(q + 1) * len_d * psz];
                    let next = &mut self.next[q * nsz..(q + 1) * nsz];
                    if len_d == 1 {
                        next.copy_from_slice(p0);
                        continue;
                    }
                    for r in 1..len_d {
                        let dp = add(cur_deg, times(n, r - 1));
                        for i in 0..len_d - r {
                            // (W − U_d)·P_i + U_d·P_{i+1}: the first level reads the
                            // polynomials in place, the last writes the result in place.
                            let (src, stride) = if r == 1 {
                                (&p0[i * psz..], psz)
                            } else {
                                (&a[i * nsz..], nsz)
                            };
                            let dst = if r == len_d - 1 {
                                &mut *next
                            } else {
                                &mut b[i * nsz..]
                            };
                            conv_sum(
                                self.arch,
                                su,
                                nlen,
                                src,
                                stride,
                                2,
                                n,
                                dp,
                                dim,
                                dst,
                                &mut self.pad,
                            );
                        }
                        std::mem::swap(&mut a, &mut b);
                    }
                }
            } else {
                let basis = &self.basis[self.basis_off[d]..self.basis_off[d + 1]];
                for q in 0..new_prefix {
                    // Σ_i A_{d,i}·P_i
                    let dst = &mut self.next[q * nsz..(q + 1) * nsz];
                    let src = &self.cur[q * len_d * psz..];
                    conv_sum(
                        self.arch,
                        basis,
                        la,
                        src,
                        psz,
                        len_d,
                        deg_a,
                        cur_deg,
                        dim,
                        dst,
                        &mut self.pad,
                    );
                }
            }
            std::mem::swap(&mut self.cur, &mut self.next);
            cur_deg = new_deg;
            sz = new_sz;
            prefix = new_prefix;
        }
        debug_assert_eq!(prefix, 1);
        // Divide the binomials C(D0, f0)·C(D1, f1) out (the same reciprocal multiply as the
        // general path).
        let (r0, r1) = (
            row(&mut self.rows, cur_deg[0]),
            row(&mut self.rows, cur_deg[1]),
        );
        let (c0, c1) = (&self.rows[r0].1, &self.rows[r1].1);
        let w1 = cur_deg[1] + 1;
        for (f, o) in self.cur[..sz * dim].chunks_exact_mut(dim).enumerate() {
            let s = 1.0 / (c0[f / w1] * c1[f % w1]);
            o.iter_mut().for_each(|x| *x *= s);
        }
        Ok(cur_deg)
    }

    /// The composition as a linear map of the outer control points: for outer degrees `l`
    /// and this inner map (J ≤ 2), `m[I·S + f]` (S composed points, I the outer control
    /// point's flat index) is coefficient f of the composed net of the outer net with b_I = 1
    /// and every other b = 0, i.e. the normalised Bernstein coefficients of
    /// Π_d C(l_d, I_d) U_d^{I_d} (W − U_d)^{l_d − I_d}. Then composed point f is
    /// Σ_I m[I·S + f]·b_I (homogeneous points for rational maps) — the whole composition
    /// becomes one matrix product, which is what a drag of the outer net repeats.
    /// `m` is resized. Errors as [`super::compose`], and J ≥ 3 is refused.
    pub fn linear_map(&mut self, l: &[usize], inner: &InnerMap, m: &mut Vec<f64>) -> Result<()> {
        check_shapes(l.len(), inner)?;
        if !fast(inner, l.len()) {
            return Err(Error::Invalid(format!(
                "the linear map of a composition needs a curve or a surface as inner map, \
                 not {} parameters",
                inner.params()
            )));
        }
        composed_degree(l, inner.degree())?;
        if self.rows.len() > MAX_ROWS {
            self.rows.clear();
        }
        self.tables(l, inner);
        let n = inner_deg(inner);
        // Products over the directions, d = 0 first (its index slowest, as in the net).
        zeroed(&mut self.cur, 1);
        self.cur[0] = 1.0;
        let mut count = 1;
        let mut deg: Deg = [0, 0];
        for (d, &ld) in l.iter().enumerate() {
            let deg_a = times(n, ld);
            let (la, lq) = (len(deg_a), len(deg));
            let new_deg = add(deg, deg_a);
            let nl = len(new_deg);
            zeroed(&mut self.next, count * (ld + 1) * nl);
            let basis = &self.basis[self.basis_off[d]..self.basis_off[d + 1]];
            for q in 0..count {
                let src = &self.cur[q * lq..(q + 1) * lq];
                for i in 0..=ld {
                    let o = (q * (ld + 1) + i) * nl;
                    let (a, out) = (&basis[i * la..], &mut self.next[o..o + nl]);
                    conv_sum(
                        self.arch,
                        a,
                        0,
                        src,
                        0,
                        1,
                        deg_a,
                        deg,
                        1,
                        out,
                        &mut self.pad,
                    );
                }
            }
            std::mem::swap(&mut self.cur, &mut self.next);
            count *= ld + 1;
            deg = new_deg;
        }
        let (r0, r1) = (row(&mut self.rows, deg[0]), row(&mut self.rows, deg[1]));
        let (c0, c1) = (&self.rows[r0].1, &self.rows[r1].1);
        let (sz, w1) = (len(deg), deg[1] + 1);
        m.clear();
        m.extend_from_slice(&self.cur[..count * sz]);
        for col in m.chunks_exact_mut(sz) {
            for (f, x) in col.iter_mut().enumerate() {
                *x *= 1.0 / (c0[f / w1] * c1[f % w1]);
            }
        }
        Ok(())
    }
}

/// Composed points from a linear map `m` (S = `m.len() / outer.len()` points per column):
/// `out[f] = Σ_I m[I·S + f]·outer[I]` for points of `dim` coordinates given by `coord`,
/// interleaved into `out` (resized to S·dim).
pub(crate) fn apply_linear(
    m: &[f64],
    npts: usize,
    dim: usize,
    coord: impl Fn(usize, usize) -> f64,
    out: &mut Vec<f64>,
) {
    let sz = m.len() / npts.max(1);
    zeroed(out, sz * dim);
    let mut x = [0.0; MAX_STACK_DIM];
    for (i, col) in m.chunks_exact(sz).enumerate() {
        for (c, xc) in x[..dim].iter_mut().enumerate() {
            *xc = coord(i, c);
        }
        for (o, &a) in out.chunks_exact_mut(dim).zip(col) {
            for (oc, &xc) in o.iter_mut().zip(&x[..dim]) {
                *oc += xc * a;
            }
        }
    }
}

/// The inner degree as (N0, N1); a curve's N as (0, N).
fn inner_deg(inner: &InnerMap) -> Deg {
    match *inner.degree() {
        [n] => [0, n],
        [n0, n1] => [n0, n1],
        _ => [0, 0],
    }
}

#[cfg(test)]
mod tests;
