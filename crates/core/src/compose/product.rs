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
//! 3. direction d < K: every fiber of polynomials P_{…,i} becomes Σ_i P_{…,i} ∗ A_{d,i}.
//!
//! Cost: with J inner parameters of degree N and outer degrees l_d, step 3 costs about
//! (l_d + 1)·|deg P|·|l_d N| point multiply-adds (|D| = Π_j (D_j + 1)), i.e. it grows
//! polynomially, against the exponential term count of [`super::direct`].

use super::InnerMap;
use crate::bernstein::{binomial, check_degree};
use crate::point::Point;
use crate::tensor::{TensorNet, convolve_acc, net_size, scale_binomials};
use crate::{Error, Result};

/// Scaled-basis coefficients of U_d (numerator of coordinate d) and of W − U_d.
struct HomInner {
    degree: Vec<usize>,
    u: Vec<Vec<f64>>,
    s: Vec<Vec<f64>>,
}

fn hom_inner(inner: &InnerMap) -> HomInner {
    let n = inner.len();
    let w: Vec<f64> = (0..n).map(|g| inner.weight(g)).collect();
    let mut u = Vec::with_capacity(inner.dim());
    let mut s = Vec::with_capacity(inner.dim());
    for d in 0..inner.dim() {
        let c = inner.coord(d);
        let mut ud: Vec<f64> = c.iter().zip(&w).map(|(x, w)| x * w).collect();
        let mut sd: Vec<f64> = c.iter().zip(&w).map(|(x, w)| w - x * w).collect();
        scale_binomials(inner.degree(), &mut ud, false);
        scale_binomials(inner.degree(), &mut sd, false);
        u.push(ud);
        s.push(sd);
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

/// Powers p^0, …, p^k of scaled coefficients `p` of degree `n` (p^i has degree i·n).
pub(crate) fn powers_of(p: &[f64], n: &[usize], k: usize) -> Vec<Vec<f64>> {
    let mut out = vec![vec![1.0]];
    for i in 1..=k {
        let prev_deg = times_deg(n, i - 1);
        let mut next = vec![0.0; len_of(&times_deg(n, i))];
        convolve_acc(p, n, &out[i - 1], &prev_deg, &mut next);
        out.push(next);
    }
    out
}

/// The composed degree (Σ_d l_d)·N_j per inner direction j, checked against the limits.
pub(crate) fn composed_degree(
    outer_degree: &[usize],
    inner_degree: &[usize],
) -> Result<Vec<usize>> {
    let r: usize = outer_degree.iter().sum();
    let deg: Vec<usize> = inner_degree.iter().map(|&n| r.saturating_mul(n)).collect();
    for (j, &d) in deg.iter().enumerate() {
        check_degree(&format!("composed degree in inner direction {j}"), d)?;
    }
    net_size(&deg)?;
    Ok(deg)
}

pub(crate) fn check_shapes(outer_params: usize, inner: &InnerMap) -> Result<()> {
    if inner.dim() != outer_params {
        return Err(Error::Shape(format!(
            "the inner map has {}-dimensional points but the outer map has {} parameters",
            inner.dim(),
            outer_params
        )));
    }
    Ok(())
}

/// The composed net of `outer ∘ inner` by Bernstein arithmetic, for any point type `T` (run
/// it on `Hom<P>` for the rational cases). For a polynomial inner map and a polynomial `T`
/// this is the polynomial composition; with a rational inner map the result is the
/// homogeneous numerator Σ_I b_I Π C U^I (W−U)^{l−I} (its weight part, for `T = Hom<P>`, is the
/// composed denominator).
pub fn product_net<T: Point>(outer: &TensorNet<T>, inner: &InnerMap) -> Result<TensorNet<T>> {
    check_shapes(outer.params(), inner)?;
    let deg_out = composed_degree(outer.degree(), inner.degree())?;
    let h = hom_inner(inner);
    let n = &h.degree;
    let k = outer.params();
    let l = outer.degree();
    if k == 0 {
        let p = outer.points()[0];
        return TensorNet::new(deg_out.clone(), vec![p; len_of(&deg_out)]);
    }
    // Step 1: A_{d,i} = C(l_d,i) U_d^i (W−U_d)^{l_d−i}, degree l_d·N (scaled basis).
    let basis: Vec<Vec<Vec<f64>>> = (0..k)
        .map(|d| {
            let up = powers_of(&h.u[d], n, l[d]);
            let sp = powers_of(&h.s[d], n, l[d]);
            let deg_a = times_deg(n, l[d]);
            (0..=l[d])
                .map(|i| {
                    let mut a = vec![0.0; len_of(&deg_a)];
                    convolve_acc(
                        &up[i],
                        &times_deg(n, i),
                        &sp[l[d] - i],
                        &times_deg(n, l[d] - i),
                        &mut a,
                    );
                    let c = binomial(l[d], i);
                    a.iter_mut().for_each(|x| *x *= c);
                    a
                })
                .collect()
        })
        .collect();
    // Step 2: the last direction, by scaling (the control points are constants).
    let pts = outer.points();
    let last = k - 1;
    let len_last = l[last] + 1;
    let mut cur_deg = times_deg(n, l[last]);
    let mut sz = len_of(&cur_deg);
    let mut prefix = pts.len() / len_last;
    let mut cur = vec![T::zero(); prefix * sz];
    for p in 0..prefix {
        let dst = &mut cur[p * sz..(p + 1) * sz];
        for i in 0..len_last {
            let b = pts[p * len_last + i];
            for (o, &a) in dst.iter_mut().zip(&basis[last][i]) {
                *o = *o + b * a;
            }
        }
    }
    // Step 3: the remaining directions, by convolution.
    for d in (0..last).rev() {
        let len_d = l[d] + 1;
        let deg_a = times_deg(n, l[d]);
        let new_deg = add_deg(&cur_deg, &deg_a);
        let new_sz = len_of(&new_deg);
        let new_prefix = prefix / len_d;
        let mut next = vec![T::zero(); new_prefix * new_sz];
        for q in 0..new_prefix {
            let dst = &mut next[q * new_sz..(q + 1) * new_sz];
            for i in 0..len_d {
                let src = &cur[(q * len_d + i) * sz..(q * len_d + i + 1) * sz];
                convolve_acc(&basis[d][i], &deg_a, src, &cur_deg, dst);
            }
        }
        cur = next;
        cur_deg = new_deg;
        sz = new_sz;
        prefix = new_prefix;
    }
    debug_assert_eq!(cur_deg, deg_out);
    scale_binomials(&cur_deg, &mut cur, true);
    Ok(TensorNet::from_parts(cur_deg, cur))
}
