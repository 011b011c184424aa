//! The `product` algorithm: composition by Bernstein arithmetic (the default path).
//!
//! With the inner map in homogeneous form (U_d(t), W(t)) — W ≡ 1 for a polynomial inner map —
//! every outer Bernstein polynomial becomes
//!
//! B_i^l(U_d/W) = C(l, i) U_d^i (W − U_d)^{l−i} / W^l,
//!
//! so that Σ_I b_I Π_d B_{I_d}^{l_d}(u_d(t)) = [Σ_I b_I Π_d C(l_d, I_d) U_d^{I_d} (W − U_d)^{l_d − I_d}] / W^{Σ l_d}.
//! The bracket is a polynomial of degree (Σ l_d)·N; for a polynomial outer net run on
//! homogeneous points (b, 1) its weight part is Π_d (U_d + W − U_d)^{l_d} = W^{Σ l_d}, the
//! denominator, so one homogeneous computation covers all four polynomial/rational cases
//! (Lasser's Theorems 1–4 and the three special cases after Remark 3).
//!
//! All polynomial products are done in the *scaled* Bernstein basis Π_j t_j^{k_j}(1−t_j)^{D_j−k_j},
//! where the product formula of Lasser §II becomes a plain convolution; the binomials
//! C(D_j, k_j) are divided out once at the end (the same arithmetic as
//! [`crate::bernstein::multiply`], with the normalisation deferred). The outer net is
//! contracted one direction at a time, the last (fastest) one first:
//!
//! 1. powers U_d^i and (W − U_d)^k (k, i ≤ l_d) by repeated convolution, and the scalar
//!    polynomials A_{d,i} = C(l_d, i) U_d^i (W − U_d)^{l_d−i} of degree l_d·N;
//! 2. direction K: every fiber b_{…,0..l_K} becomes Σ_i b_{…,i} A_{K,i} (no convolution);
//! 3. direction d < K: every fiber of polynomials P_{…,i} becomes Σ_i P_{…,i} ∗ A_{d,i} —
//!    either by these l_d + 1 products, or by de Casteljau's algorithm run on the polynomials
//!    P_i with the degree-N "parameters" (W − U_d, U_d) (each step S ∗ P_i + U ∗ P_{i+1}),
//!    whichever needs fewer multiply-adds (de Casteljau wins for surfaces into volumes, where
//!    the P_i are large and U_d is small).
//!
//! Cost: with J inner parameters of degree N and outer degrees l_d, step 3 costs at most
//! (l_d + 1)·|deg P|·|l_d N| multiply-adds per coordinate (|D| = Π_j (D_j + 1)), i.e. it grows
//! polynomially, against the exponential term count of [`super::direct`].

use super::InnerMap;
use super::shape::{check_shapes, composed_degree};
use crate::Result;
use crate::bernstein::binomial;
use crate::point::Point;
use crate::tensor::{TensorNet, binomial_weights, convolve_acc};

/// Scaled-basis coefficients of U_d (numerator of coordinate d) and of W − U_d.
struct HomInner {
    degree: Vec<usize>,
    u: Vec<Vec<f64>>,
    s: Vec<Vec<f64>>,
}

fn hom_inner(inner: &InnerMap) -> HomInner {
    let n = inner.len();
    // β_g·C(N, g): the weight and the scaled-basis factor of inner control point g.
    let bw = binomial_weights(inner.degree());
    let w: Vec<f64> = (0..n).map(|g| inner.weight(g) * bw[g]).collect();
    let mut u = Vec::with_capacity(inner.dim());
    let mut s = Vec::with_capacity(inner.dim());
    for d in 0..inner.dim() {
        let c = inner.coord(d);
        u.push(c.iter().zip(&w).map(|(x, w)| x * w).collect());
        s.push(c.iter().zip(&w).map(|(x, w)| w - x * w).collect());
    }
    HomInner {
        degree: inner.degree().to_vec(),
        u,
        s,
    }
}

pub(crate) fn times_deg(deg: &[usize], k: usize) -> Vec<usize> {
    deg.iter().map(|d| d * k).collect()
}

pub(crate) fn add_deg(a: &[usize], b: &[usize]) -> Vec<usize> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

pub(crate) fn len_of(deg: &[usize]) -> usize {
    deg.iter().map(|d| d + 1).product()
}

/// Powers p^0, …, p^k of scaled coefficients `p` of degree `degs[1]`, where `degs[i]` is the
/// degree of p^i (i times the degree of p).
pub(crate) fn powers_of(p: &[f64], degs: &[Vec<usize>], k: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(k + 1);
    out.push(vec![1.0]);
    for i in 1..=k {
        let mut next = vec![0.0; len_of(&degs[i])];
        convolve_acc(p, &degs[1], &out[i - 1], &degs[i - 1], &mut next);
        out.push(next);
    }
    out
}

/// The degrees i·N for i = 0, …, k.
pub(crate) fn multiples(n: &[usize], k: usize) -> Vec<Vec<usize>> {
    (0..=k).map(|i| times_deg(n, i)).collect()
}

/// The composed net of `outer ∘ inner` by Bernstein arithmetic for any number J of inner
/// parameters, with multi-parameter degree bookkeeping and fresh buffers.
/// [`super::product_net`] uses it for J ≥ 3; for curves and surfaces it is the reference the
/// allocation-free path of [`super::composer`] is tested against.
///
/// The steps of the module doc, one function each: `basis_products` (1),
/// `scale_last_direction` (2), `contract_direction` for every other direction (3), and
/// `points_from_scaled`, which divides the binomials out.
pub fn product_net_general<T: Point>(
    outer: &TensorNet<T>,
    inner: &InnerMap,
) -> Result<TensorNet<T>> {
    check_shapes(outer.params(), inner)?;
    let deg_out = composed_degree(outer.degree(), inner.degree())?;
    let h = hom_inner(inner);
    let k = outer.params();
    let l = outer.degree();
    if k == 0 {
        let p = outer.points()[0];
        return TensorNet::new(deg_out.clone(), vec![p; len_of(&deg_out)]);
    }
    let lmax = l.iter().copied().max().unwrap_or(0);
    let pd = PowerDegrees::new(&h.degree, lmax.max(1));
    let basis = basis_products(&h, l, &pd);
    let last = k - 1;
    let mut part = scale_last_direction(outer.points(), &basis[last], l[last], &pd);
    for d in (0..last).rev() {
        part = contract_direction(part, &h, d, l[d], &basis[d], &pd);
    }
    debug_assert_eq!(part.prefix, 1);
    debug_assert_eq!(part.deg, deg_out);
    let points = points_from_scaled(&part);
    Ok(TensorNet::from_parts(part.deg, points))
}

/// The degrees i·N of the powers p^0, …, p^k of a degree-N polynomial, their lengths, and
/// their offsets in one flat buffer holding them all (flat buffers: the small cases are
/// dominated by allocation otherwise).
struct PowerDegrees {
    /// degs[i] = i·N.
    degs: Vec<Vec<usize>>,
    /// lens[i] = |i·N|, the number of coefficients of p^i.
    lens: Vec<usize>,
    /// offs[i] = start of p^i in the buffer; offs[k + 1] its length.
    offs: Vec<usize>,
}

impl PowerDegrees {
    fn new(n: &[usize], k: usize) -> Self {
        let degs = multiples(n, k);
        let lens: Vec<usize> = degs.iter().map(|d| len_of(d)).collect();
        let mut offs = vec![0usize; k + 2];
        for i in 0..=k {
            offs[i + 1] = offs[i] + lens[i];
        }
        PowerDegrees { degs, lens, offs }
    }

    /// Writes p^0, …, p^upto of the degree-N polynomial `p` into `buf` by repeated
    /// convolution.
    fn fill(&self, p: &[f64], buf: &mut [f64], upto: usize) {
        let (degs, lens, offs) = (&self.degs, &self.lens, &self.offs);
        buf[..offs[upto + 1]].iter_mut().for_each(|x| *x = 0.0);
        buf[0] = 1.0;
        for i in 1..=upto {
            let (prev, next) = buf.split_at_mut(offs[i]);
            convolve_acc(
                p,
                &degs[1],
                &prev[offs[i - 1]..],
                &degs[i - 1],
                &mut next[..lens[i]],
            );
        }
    }
}

/// Step 1: A_{d,i} = C(l_d, i) U_d^i (W − U_d)^{l_d−i} of degree l_d·N (scaled basis) for
/// every direction d, stored as `basis[d][i·|l_d N| ..]`.
fn basis_products(h: &HomInner, l: &[usize], pd: &PowerDegrees) -> Vec<Vec<f64>> {
    let total = *pd.offs.last().unwrap_or(&0);
    let mut up = vec![0.0; total];
    let mut sp = vec![0.0; total];
    let (degs, lens, offs) = (&pd.degs, &pd.lens, &pd.offs);
    l.iter()
        .enumerate()
        .map(|(d, &ld)| {
            pd.fill(&h.u[d], &mut up, ld);
            pd.fill(&h.s[d], &mut sp, ld);
            let la = lens[ld];
            let mut a = vec![0.0; (ld + 1) * la];
            for (i, ai) in a.chunks_exact_mut(la).enumerate() {
                convolve_acc(
                    &up[offs[i]..offs[i + 1]],
                    &degs[i],
                    &sp[offs[ld - i]..offs[ld - i + 1]],
                    &degs[ld - i],
                    ai,
                );
                let c = binomial(ld, i);
                ai.iter_mut().for_each(|x| *x *= c);
            }
            a
        })
        .collect()
}

/// The outer net contracted in its last directions: `prefix` polynomials of degree `deg`
/// per coordinate, stored as structure of arrays (coordinate c of polynomial p at
/// `coeffs[(c·prefix + p)·|deg| ..]`), so that every convolution is a plain f64 loop the
/// compiler can vectorise.
struct Partial {
    coeffs: Vec<f64>,
    deg: Vec<usize>,
    prefix: usize,
}

/// Step 2: the last direction, of degree `l_last`, by scaling: every fibre
/// b_{…,0..l_last} becomes Σ_i b_{…,i} A_{last,i} (the control points are constants).
fn scale_last_direction<T: Point>(
    pts: &[T],
    a_last: &[f64],
    l_last: usize,
    pd: &PowerDegrees,
) -> Partial {
    let dim = T::DIM;
    let len_last = l_last + 1;
    let sz = pd.lens[l_last];
    let prefix = pts.len() / len_last;
    let mut coeffs = vec![0.0; dim * prefix * sz];
    for p in 0..prefix {
        for i in 0..len_last {
            let b = pts[p * len_last + i];
            let a = &a_last[i * sz..(i + 1) * sz];
            for c in 0..dim {
                let x = b.coord(c);
                if x == 0.0 {
                    continue;
                }
                let dst = &mut coeffs[(c * prefix + p) * sz..(c * prefix + p + 1) * sz];
                for (o, &ai) in dst.iter_mut().zip(a) {
                    *o += x * ai;
                }
            }
        }
    }
    Partial {
        coeffs,
        deg: pd.degs[l_last].clone(),
        prefix,
    }
}

/// Step 3 for direction d, of degree `l_d`: every fibre of polynomials P_0, …, P_{l_d}
/// becomes Σ_i A_{d,i} ∗ P_i. Two ways to form it, chosen by their multiply-add counts: with
/// the basis polynomials (l_d + 1 products of |P|·|l_d N|, [`contract_by_basis`]), or by de
/// Casteljau's algorithm on the P_i with the degree-N "parameters" (W − U_d, U_d): level r has
/// l_d − r + 1 steps S ∗ P_i + U ∗ P_{i+1} at degree deg P + (r − 1)N
/// ([`contract_by_casteljau`]). The second is cheaper once P is large (surfaces into volumes),
/// the first for curves.
fn contract_direction(
    part: Partial,
    h: &HomInner,
    d: usize,
    l_d: usize,
    basis_d: &[f64],
    pd: &PowerDegrees,
) -> Partial {
    let len_d = l_d + 1;
    let sz = len_of(&part.deg);
    let cost_basis = len_d * sz * pd.lens[l_d];
    let cost_casteljau: usize = (1..len_d)
        .map(|r| (len_d - r) * 2 * len_of(&add_deg(&part.deg, &pd.degs[r - 1])) * pd.lens[1])
        .sum();
    if cost_casteljau < cost_basis {
        contract_by_casteljau(&part, h, d, l_d, pd)
    } else {
        contract_by_basis(&part, l_d, basis_d, pd)
    }
}

/// Step 3 by the basis polynomials: Σ_i A_{d,i} ∗ P_i, l_d + 1 convolutions per fibre.
fn contract_by_basis(part: &Partial, l_d: usize, basis_d: &[f64], pd: &PowerDegrees) -> Partial {
    let len_d = l_d + 1;
    let (deg_a, la) = (&pd.degs[l_d], pd.lens[l_d]);
    let sz = len_of(&part.deg);
    let dim = part.coeffs.len() / (part.prefix * sz);
    let new_deg = add_deg(&part.deg, deg_a);
    let new_sz = len_of(&new_deg);
    let new_prefix = part.prefix / len_d;
    let mut next = vec![0.0; dim * new_prefix * new_sz];
    for c in 0..dim {
        for q in 0..new_prefix {
            let o = (c * new_prefix + q) * new_sz;
            let dst = &mut next[o..o + new_sz];
            for i in 0..len_d {
                let s0 = (c * part.prefix + q * len_d + i) * sz;
                convolve_acc(
                    &basis_d[i * la..(i + 1) * la],
                    deg_a,
                    &part.coeffs[s0..s0 + sz],
                    &part.deg,
                    dst,
                );
            }
        }
    }
    Partial {
        coeffs: next,
        deg: new_deg,
        prefix: new_prefix,
    }
}

/// Step 3 by de Casteljau's algorithm on the polynomials of each fibre, with the degree-N
/// parameters (W − U_d, U_d): l_d levels of S ∗ P_i + U ∗ P_{i+1}.
fn contract_by_casteljau(
    part: &Partial,
    h: &HomInner,
    d: usize,
    l_d: usize,
    pd: &PowerDegrees,
) -> Partial {
    let len_d = l_d + 1;
    let degs = &pd.degs;
    let sz = len_of(&part.deg);
    let dim = part.coeffs.len() / (part.prefix * sz);
    let new_deg = add_deg(&part.deg, &degs[l_d]);
    let new_sz = len_of(&new_deg);
    let new_prefix = part.prefix / len_d;
    let mut next = vec![0.0; dim * new_prefix * new_sz];
    let full = new_sz;
    let mut a = vec![0.0; len_d * full];
    let mut b = vec![0.0; len_d * full];
    let lvl_degs: Vec<Vec<usize>> = (0..len_d).map(|r| add_deg(&part.deg, &degs[r])).collect();
    for c in 0..dim {
        for q in 0..new_prefix {
            for i in 0..len_d {
                let s0 = (c * part.prefix + q * len_d + i) * sz;
                a[i * full..i * full + sz].copy_from_slice(&part.coeffs[s0..s0 + sz]);
            }
            for r in 1..len_d {
                let (dprev, dnew) = (&lvl_degs[r - 1], &lvl_degs[r]);
                let (lp, ln) = (len_of(dprev), len_of(dnew));
                for i in 0..len_d - r {
                    let dst = &mut b[i * full..i * full + ln];
                    dst.iter_mut().for_each(|x| *x = 0.0);
                    convolve_acc(&h.s[d], &degs[1], &a[i * full..i * full + lp], dprev, dst);
                    convolve_acc(
                        &h.u[d],
                        &degs[1],
                        &a[(i + 1) * full..(i + 1) * full + lp],
                        dprev,
                        dst,
                    );
                }
                std::mem::swap(&mut a, &mut b);
            }
            let o = (c * new_prefix + q) * new_sz;
            next[o..o + new_sz].copy_from_slice(&a[..new_sz]);
        }
    }
    Partial {
        coeffs: next,
        deg: new_deg,
        prefix: new_prefix,
    }
}

/// The composed control points: the fully contracted scaled-basis coefficients divided by
/// their binomials C(D, k).
fn points_from_scaled<T: Point>(part: &Partial) -> Vec<T> {
    let dim = T::DIM;
    let sz = len_of(&part.deg);
    let inv = binomial_weights(&part.deg);
    let mut coords = vec![0.0; dim];
    (0..sz)
        .map(|f| {
            let s = 1.0 / inv[f];
            for (c, x) in coords.iter_mut().enumerate() {
                *x = part.coeffs[c * sz + f] * s;
            }
            T::from_coords(&coords)
        })
        .collect()
}
