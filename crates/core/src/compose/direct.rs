//! The `direct` algorithm: Lasser's Corollaries 1–4 as printed, and the teaching view.
//!
//! For an inner map with control points k_G (G a J-multi-index, 0 ≤ G_j ≤ N_j; Euclidean
//! coordinates u_G, v_G, w_G, …) and weights β_G (1 when polynomial), and an outer net of
//! degree (l_1, …, l_K), the composed control points are (Corollary 1 for J = 1, K = 2;
//! Corollary 2 for J = 2, K = 3; Corollaries 3–4 with weights; any J, K alike)
//!
//! Ω_R B_R = Σ_{|I| = R} B_R(N, I) · ω b_{0}^{l}(u_{I^u}, v_{I^v}, …),
//!
//! the sum over all index tuples I = (I^u, I^v, …), I^u = (I^u_1, …, I^u_{l_1}) of inner
//! multi-indices whose sum |I| (componentwise) is R, with the constants
//!
//! B_R(N, I) = Π_q β_{I_q} Π_j C(N_j, I_{q,j}) / Π_j C(r N_j, R_j),   r = Σ_d l_d
//!
//! (Lasser's C_R when all β = 1), and b_0^l(…) the blossom of the outer net with the u
//! coordinates of the inner points I^u_1, …, I^u_{l_1} as its u arguments, and so on. The
//! scan of the paper prints the upper index of B^r_R in (1) as r; it must read rN
//! (docs/MATH.md §2.2), which
//! is what the degree count and our tests confirm.
//!
//! **Multisets.** The blossom is symmetric in the arguments of one direction, so all
//! orderings of a tuple I^u give the same point: we sum over multisets and multiply by the
//! multinomial count of orderings. Lasser's Example 1 shows this: 16 ordered tuples, 9
//! distinct auxiliary points, and the weights 1/2, 1/2 and 1/6·(1, 4, 1).
//!
//! **Term limit.** The number of terms is Π_d C(|G| + l_d − 1, l_d) (|G| = Π_j (N_j + 1)),
//! which grows exponentially with the degrees: a cubic curve into a bicubic surface has
//! 20 · 20 = 400 terms, a bicubic surface into a tricubic volume 816³ ≈ 5.4·10⁸. [`direct`]
//! refuses more than [`DIRECT_TERM_LIMIT`] terms, [`teaching`] more than [`TEACHING_LIMIT`]
//! auxiliary nets.

use super::InnerMap;
use super::shape::{check_shapes, composed_degree};
use crate::bernstein::binomial;
use crate::point::{Hom, Point};
use crate::tensor::{RationalTensorNet, TensorMap, TensorNet};
use crate::{Error, Result};

/// The largest number of (multiset) terms [`direct`] evaluates: 2·10⁶, about a second of work.
pub const DIRECT_TERM_LIMIT: usize = 2_000_000;

/// The largest number of auxiliary nets (all stages together) [`teaching`] builds.
pub const TEACHING_LIMIT: usize = 20_000;

/// Nondecreasing sequences of length `k` over 0..g (multisets of size k), in lexicographic
/// order.
pub(crate) fn multisets_of(g: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    if g == 0 {
        if k == 0 {
            out.push(Vec::new());
        }
        return out;
    }
    let mut cur = vec![0usize; k];
    loop {
        out.push(cur.clone());
        // Next nondecreasing sequence.
        let mut i = k;
        loop {
            if i == 0 {
                return out;
            }
            i -= 1;
            if cur[i] + 1 < g {
                let v = cur[i] + 1;
                for c in cur[i..].iter_mut() {
                    *c = v;
                }
                break;
            }
        }
    }
}

/// C(g + k − 1, k) as f64 (the number of multisets), saturating.
fn multiset_count(g: usize, k: usize) -> f64 {
    binomial(g + k - 1, k)
}

/// The number of orderings of a multiset (sorted): k! / Π mult!.
pub(crate) fn orderings_of(m: &[usize]) -> f64 {
    let mut r = 1.0;
    let mut run = 0usize;
    for (i, x) in m.iter().enumerate() {
        run = if i > 0 && m[i - 1] == *x { run + 1 } else { 1 };
        // Multiply by (i+1)/run: builds k!/Π mult! incrementally.
        r = r * (i + 1) as f64 / run as f64;
    }
    r
}

/// One direction's multiset with its data.
struct Pick {
    members: Vec<usize>,
    args: Vec<f64>,
    sum: Vec<usize>,
    coeff: f64,
}

fn picks(inner: &InnerMap, dir: usize, k: usize) -> Vec<Pick> {
    let g = inner.len();
    let coords = inner.coord(dir);
    let nb: Vec<f64> = (0..g)
        .map(|f| {
            let idx = inner.multi_index(f);
            let c: f64 = idx
                .iter()
                .zip(inner.degree())
                .map(|(&i, &n)| binomial(n, i))
                .product();
            c * inner.weight(f)
        })
        .collect();
    multisets_of(g, k)
        .into_iter()
        .map(|m| {
            let mut sum = vec![0usize; inner.params()];
            let mut coeff = orderings_of(&m);
            for &f in &m {
                for (s, i) in sum.iter_mut().zip(inner.multi_index(f)) {
                    *s += i;
                }
                coeff *= nb[f];
            }
            Pick {
                args: m.iter().map(|&f| coords[f]).collect(),
                members: m,
                sum,
                coeff,
            }
        })
        .collect()
}

fn term_count(inner: &InnerMap, alpha: &[usize]) -> f64 {
    alpha
        .iter()
        .map(|&a| multiset_count(inner.len(), a))
        .product()
}

/// Calls `f(picks, index sum, coefficient)` for every combination of one pick per direction.
fn for_each_combination(
    per_dir: &[Vec<Pick>],
    mut f: impl FnMut(&[&Pick], &[usize], f64) -> Result<()>,
) -> Result<()> {
    let k = per_dir.len();
    if per_dir.iter().any(|p| p.is_empty()) {
        return Ok(());
    }
    let mut idx = vec![0usize; k];
    loop {
        let chosen: Vec<&Pick> = idx.iter().zip(per_dir).map(|(&i, p)| &p[i]).collect();
        let j = chosen.first().map_or(0, |p| p.sum.len());
        let mut sum = vec![0usize; j];
        let mut coeff = 1.0;
        for p in &chosen {
            for (s, x) in sum.iter_mut().zip(&p.sum) {
                *s += x;
            }
            coeff *= p.coeff;
        }
        f(&chosen, &sum, coeff)?;
        let mut d = k;
        loop {
            if d == 0 {
                return Ok(());
            }
            d -= 1;
            idx[d] += 1;
            if idx[d] < per_dir[d].len() {
                break;
            }
            idx[d] = 0;
        }
    }
}

/// The composed net by the Corollary formula, for any point type `T` (`Hom<P>` for the
/// rational cases; see [`super::product_net`] for the meaning of the result).
pub fn direct_net<T: Point>(outer: &TensorNet<T>, inner: &InnerMap) -> Result<TensorNet<T>> {
    check_shapes(outer.params(), inner)?;
    let deg = composed_degree(outer.degree(), inner.degree())?;
    let terms = term_count(inner, outer.degree());
    if terms > DIRECT_TERM_LIMIT as f64 {
        return Err(Error::too_large(
            "number of terms of the direct method",
            terms.min(usize::MAX as f64) as usize,
            DIRECT_TERM_LIMIT,
        ));
    }
    let per_dir: Vec<Vec<Pick>> = outer
        .degree()
        .iter()
        .enumerate()
        .map(|(d, &l)| picks(inner, d, l))
        .collect();
    let out_net = TensorNet::from_parts(
        deg.clone(),
        vec![0.0f64; deg.iter().map(|d| d + 1).product()],
    );
    let mut out = vec![T::zero(); out_net.points().len()];
    let k = outer.params();
    if k == 0 {
        out.iter_mut().for_each(|o| *o = outer.points()[0]);
        return Ok(TensorNet::from_parts(deg, out));
    }
    for_each_combination(&per_dir, |chosen, sum, coeff| {
        let args: Vec<Vec<f64>> = chosen.iter().map(|p| p.args.clone()).collect();
        let b = outer.blossom(&args)?;
        let f = out_net.flat_index(sum);
        out[f] = out[f] + b * coeff;
        Ok(())
    })?;
    for (f, o) in out.iter_mut().enumerate() {
        let r = out_net.multi_index(f);
        let c: f64 = r
            .iter()
            .zip(&deg)
            .map(|(&ri, &d)| binomial(d, ri))
            .product();
        *o = *o * (1.0 / c);
    }
    Ok(TensorNet::from_parts(deg, out))
}

/// One auxiliary net of the teaching view: the partial blossom
/// b_{i,j}^{i+α,j+β}(u_{I^u}, v_{I^v}) of Lasser's Theorem 1 (eq. (3)), a net of degree
/// (l_1 − α_1, …).
#[derive(Debug, Clone, PartialEq)]
pub struct AuxNet<P> {
    /// Per outer direction, the inner control points (flat indices into the inner net,
    /// nondecreasing) whose coordinate in that direction is a blossom argument: `args[0] =
    /// [0, 0]`, `args[1] = [1, 1]` is b(u0, u0, v1, v1).
    pub args: Vec<Vec<usize>>,
    /// The label in Lasser's notation, e.g. `b(u0,u0,v1,v1)`; directions are named u, v, w
    /// (p1, p2, … beyond three), inner points by their index (`u3` for a curve, `u[1,2]` for
    /// a surface).
    pub label: String,
    /// How many ordered index tuples of Lasser's sums give this net (16 tuples, 9 nets in
    /// Example 1).
    pub multiplicity: usize,
    /// The Euclidean control points (projected for a rational outer map).
    pub net: TensorNet<P>,
    /// Their weights for a rational outer map (ω_{i,j}^{i+α,j+β} of eq. (9)).
    pub weights: Option<Vec<f64>>,
}

/// One stage of the construction: all auxiliary nets for α (steps per outer direction).
#[derive(Debug, Clone, PartialEq)]
pub struct Stage<P> {
    /// The de Casteljau steps done in each outer direction.
    pub alpha: Vec<usize>,
    /// The auxiliary nets, one per multiset combination.
    pub nets: Vec<AuxNet<P>>,
}

/// A composed control point as a convex combination of final-stage auxiliary points
/// (Lasser's Fig. 2f).
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// The multi-index R of the composed control point B_R.
    pub index: Vec<usize>,
    /// (index into the last stage's `nets`, weight); the weights sum to 1 and B_R = Σ weight ·
    /// point (for rational maps: the normalised homogeneous weights B_R(N, I)·ω / Ω_R).
    pub terms: Vec<(usize, f64)>,
}

/// The whole teaching view of a composition.
#[derive(Debug, Clone, PartialEq)]
pub struct Teaching<P> {
    /// Stages s = 0, 1, …, max l_d with α_d = min(s, l_d): stage 0 is the outer net itself,
    /// stage 1 the nets of Fig. 2c, …, the last one the single points of Fig. 2e.
    pub stages: Vec<Stage<P>>,
    /// One combination per composed control point, in the result's row-major order.
    pub combinations: Vec<Combination>,
    /// The composed map (by the direct formula).
    pub result: TensorMap<P>,
}

fn dir_name(d: usize, k: usize) -> String {
    if k <= 3 {
        ["u", "v", "w"][d].to_string()
    } else {
        format!("p{}", d + 1)
    }
}

fn label(inner: &InnerMap, args: &[Vec<usize>]) -> String {
    let k = args.len();
    let mut parts = Vec::new();
    for (d, a) in args.iter().enumerate() {
        for &f in a {
            let name = dir_name(d, k);
            if inner.params() == 1 {
                parts.push(format!("{name}{f}"));
            } else {
                let idx: Vec<String> = inner.multi_index(f).iter().map(|i| i.to_string()).collect();
                parts.push(format!("{name}[{}]", idx.join(",")));
            }
        }
    }
    format!("b({})", parts.join(","))
}

/// The stages, auxiliary nets and convex-combination weights of the direct formula — the data
/// of Lasser's Figs. 2c–2f — and the composed map. Errors as [`super::compose`], and when
/// more than [`TEACHING_LIMIT`] auxiliary nets would be built.
pub fn teaching<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<Teaching<P>> {
    let hom = outer.homogeneous();
    check_shapes(hom.params(), inner)?;
    let deg = composed_degree(hom.degree(), inner.degree())?;
    let l = hom.degree().to_vec();
    let smax = l.iter().copied().max().unwrap_or(0);
    let mut total = 0.0;
    for s in 0..=smax {
        let alpha: Vec<usize> = l.iter().map(|&x| x.min(s)).collect();
        total += term_count(inner, &alpha);
    }
    if total > TEACHING_LIMIT as f64 {
        return Err(Error::too_large(
            "number of auxiliary nets of the teaching view",
            total.min(usize::MAX as f64) as usize,
            TEACHING_LIMIT,
        ));
    }
    let rational = outer.is_rational();
    let mut stages = Vec::with_capacity(smax + 1);
    let mut last_coeffs = Vec::new();
    let mut last_sums = Vec::new();
    for s in 0..=smax {
        let alpha: Vec<usize> = l.iter().map(|&x| x.min(s)).collect();
        let per_dir: Vec<Vec<Pick>> = alpha
            .iter()
            .enumerate()
            .map(|(d, &a)| picks(inner, d, a))
            .collect();
        let mut nets = Vec::new();
        let last = s == smax;
        for_each_combination(&per_dir, |chosen, sum, coeff| {
            let args: Vec<Vec<f64>> = chosen.iter().map(|p| p.args.clone()).collect();
            let members: Vec<Vec<usize>> = chosen.iter().map(|p| p.members.clone()).collect();
            let h = hom.polar(&args)?;
            let multiplicity = members.iter().map(|m| orderings_of(m)).product::<f64>() as usize;
            let (net, weights) = if rational {
                let pts: Vec<P> = h.points().iter().map(Hom::project).collect();
                let w: Vec<f64> = h.points().iter().map(|x| x.w).collect();
                (TensorNet::from_parts(h.degree().to_vec(), pts), Some(w))
            } else {
                (h.map(|x| x.wp), None)
            };
            if last {
                last_coeffs.push(coeff * h.points()[0].w);
                last_sums.push(sum.to_vec());
            }
            nets.push(AuxNet {
                label: label(inner, &members),
                args: members,
                multiplicity,
                net,
                weights,
            });
            Ok(())
        })?;
        stages.push(Stage { alpha, nets });
    }
    let grid = TensorNet::from_parts(
        deg.clone(),
        vec![0.0f64; deg.iter().map(|d| d + 1).product()],
    );
    let mut combinations: Vec<Combination> = (0..grid.points().len())
        .map(|f| Combination {
            index: grid.multi_index(f),
            terms: Vec::new(),
        })
        .collect();
    for (a, (c, sum)) in last_coeffs.iter().zip(&last_sums).enumerate() {
        combinations[grid.flat_index(sum)].terms.push((a, *c));
    }
    for comb in combinations.iter_mut() {
        let tot: f64 = comb.terms.iter().map(|t| t.1).sum();
        if tot != 0.0 {
            comb.terms.iter_mut().for_each(|t| t.1 /= tot);
        }
    }
    let result = direct(outer, inner)?;
    Ok(Teaching {
        stages,
        combinations,
        result,
    })
}

/// `outer ∘ inner` by the direct formula, polynomial or rational (see [`super::compose`]).
pub fn direct<P: Point>(outer: &TensorMap<P>, inner: &InnerMap) -> Result<TensorMap<P>> {
    if let (TensorMap::Polynomial(o), false) = (outer, inner.is_rational()) {
        return Ok(TensorMap::Polynomial(direct_net(o, inner)?));
    }
    let h = direct_net(&outer.homogeneous(), inner)?;
    Ok(TensorMap::Rational(RationalTensorNet::from_homogeneous(h)))
}
