//! Root isolation of polynomials in Bernstein form by Bézier clipping with the convex-hull
//! property (needed by Lasser §V.2: the inner curve is split where it crosses a knot line,
//! i.e. at the roots of u(t) − ξ).
//!
//! f(t) = Σ c_i B_i^n(t) on [0, 1] is the graph of the Bézier curve with points (i/n, c_i);
//! by the convex-hull property every root lies in the x-range where the hull meets the axis.
//! Floating-point coefficients are only known to about δ = 16 (n + 1) ε max|c_i| (the
//! rounding of de Casteljau's algorithm), so the hull is intersected with the band |y| ≤ δ:
//!
//! 1. an interval whose coefficients all exceed δ (or all lie below −δ) holds no root;
//! 2. an interval with both end values beyond δ and exactly one sign change in its
//!    coefficients holds exactly one simple root (Descartes' rule of signs for the Bernstein
//!    basis); it is refined on the *original* polynomial to full precision (regula falsi
//!    with the Illinois modification and a bisection every third step, until the bracket's
//!    ends are neighbouring floats);
//! 3. otherwise the interval is clipped to the hull ∩ band; if that does not halve it, it is
//!    split in two (Bézier clipping with a subdivision fallback);
//! 4. an interval on which every coefficient lies in the band (f is numerically zero there),
//!    or one narrower than 2⁻⁵⁰ or deeper than 200 levels (or, past a node budget, any
//!    interval) is a *cluster*: a multiple root, a tangential touch within δ, or a stretch
//!    where f is numerically zero. Overlapping clusters are merged.
//!
//! A cluster's multiplicity is the smallest k ≥ 1 for which f^{(k)} has one strict sign on
//! the (slightly widened) cluster; f^{(k−1)} is then monotone there and its root, found by
//! bisection, is the reported position — for a double root that is the simple root of f', so
//! tangential roots are located to ~1e-15 as well (the root of f itself is only defined to
//! ~√δ by the coefficients). Where no such k exists (f and several derivatives numerically
//! zero on the whole cluster, e.g. many roots closer together than the coefficients resolve),
//! the multiplicity is an estimate: the lowest derivative order not numerically zero at the
//! cluster's centre (and the multiplicities are capped so that they add up to at most n).
//! An odd multiplicity means the sign of f changes (a crossing),
//! an even one a touch. The work is bounded by the depth limit and the node budget: the
//! routine never loops forever.

use crate::curve::{BezierCurve, de_casteljau, forward_differences};
use crate::{Error, Result};

/// One root (or root cluster) of a Bernstein polynomial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root's parameter.
    pub t: f64,
    /// The multiplicity (1 for a simple root; 2 for a tangential touch; …).
    pub multiplicity: usize,
    /// The isolating interval (equal ends for a simple root refined to full precision).
    pub interval: (f64, f64),
}

impl Root {
    /// Whether f changes sign at the root (odd multiplicity).
    pub fn crosses(&self) -> bool {
        self.multiplicity % 2 == 1
    }
}

const MAX_DEPTH: usize = 200;
const NODE_BUDGET: usize = 20_000;
const MIN_WIDTH: f64 = 1.0 / (1u64 << 50) as f64;

/// All roots in [a, b] of f(t) = Σ c_i B_i^n((t − a)/(b − a)), sorted, each with its
/// multiplicity. An error for an empty or non-finite coefficient list, for a ≥ b, and for a
/// polynomial that vanishes identically (`Error::Degenerate`: then every t is a root).
pub fn roots_in(coeffs: &[f64], a: f64, b: f64) -> Result<Vec<Root>> {
    if coeffs.is_empty() {
        return Err(Error::Invalid(
            "root isolation of an empty polynomial".into(),
        ));
    }
    crate::error::check_finite("polynomial coefficients", coeffs.iter().copied())?;
    if !(a < b && a.is_finite() && b.is_finite()) {
        return Err(Error::Invalid(format!("root isolation over [{a}, {b}]")));
    }
    let scale = coeffs.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    if scale == 0.0 {
        return Err(Error::Degenerate(
            "the polynomial vanishes identically (every parameter is a root)".into(),
        ));
    }
    let n = coeffs.len() - 1;
    let delta = 16.0 * (n + 1) as f64 * f64::EPSILON * scale;
    let mut st = State {
        orig: coeffs,
        delta,
        nodes: 0,
        simple: Vec::new(),
        clusters: Vec::new(),
    };
    st.isolate(coeffs.to_vec(), 0.0, 1.0, 0);
    let mut roots: Vec<Root> = st
        .simple
        .iter()
        .map(|&t| Root {
            t,
            multiplicity: 1,
            interval: (t, t),
        })
        .collect();
    // Merge touching clusters, then classify each.
    st.clusters.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for c in st.clusters {
        match merged.last_mut() {
            Some(last) if c.0 <= last.1 + 4.0 * f64::EPSILON => last.1 = last.1.max(c.1),
            _ => merged.push(c),
        }
    }
    for (lo, hi) in merged {
        roots.push(classify(coeffs, delta, lo, hi));
    }
    roots.sort_by(|x, y| x.t.total_cmp(&y.t));
    // A simple root found next to a cluster describing the same zero: keep one.
    roots.dedup_by(|x, y| (x.t - y.t).abs() <= 8.0 * f64::EPSILON);
    // A degree-n polynomial has at most n roots counted with multiplicity: an excess can only
    // come from the estimate of an unresolved (wide) cluster; take it from the widest.
    let n_total: usize = roots.iter().map(|r| r.multiplicity).sum();
    if n_total > n
        && let Some(w) = roots
            .iter_mut()
            .max_by(|x, y| (x.interval.1 - x.interval.0).total_cmp(&(y.interval.1 - y.interval.0)))
    {
        w.multiplicity = w.multiplicity.saturating_sub(n_total - n).max(1);
    }
    let h = b - a;
    Ok(roots
        .into_iter()
        .map(|r| Root {
            t: a + h * r.t,
            multiplicity: r.multiplicity,
            interval: (a + h * r.interval.0, a + h * r.interval.1),
        })
        .collect())
}

struct State<'a> {
    orig: &'a [f64],
    delta: f64,
    nodes: usize,
    simple: Vec<f64>,
    clusters: Vec<(f64, f64)>,
}

impl State<'_> {
    fn isolate(&mut self, c: Vec<f64>, lo: f64, hi: f64, depth: usize) {
        self.nodes += 1;
        let d = self.delta;
        let n = c.len() - 1;
        if c.iter().all(|&x| x > d) || c.iter().all(|&x| x < -d) {
            return;
        }
        // Numerically zero on the whole interval, or too small to split: a cluster.
        if c.iter().all(|&x| x.abs() <= d)
            || hi - lo <= MIN_WIDTH
            || depth >= MAX_DEPTH
            || self.nodes > NODE_BUDGET
            || n == 0
        {
            self.clusters.push((lo, hi));
            return;
        }
        if c[0].abs() > d && c[n].abs() > d && sign_changes(&c) == 1 {
            self.simple.push(bisect(self.orig, lo, hi, c[0] < 0.0));
            return;
        }
        let Some((s0, s1)) = clip(&c, d) else {
            return;
        };
        let s0 = (s0 - 4.0 * f64::EPSILON).max(0.0);
        let s1 = (s1 + 4.0 * f64::EPSILON).min(1.0);
        let w = hi - lo;
        if s1 - s0 < 0.5 {
            let sub = sub_segment(&c, s0, s1);
            self.isolate(sub, lo + w * s0, lo + w * s1, depth + 1);
        } else {
            let (l, r) = BezierCurve::from_points_unchecked(c).subdivide(0.5);
            let mid = lo + 0.5 * w;
            self.isolate(l.into_points(), lo, mid, depth + 1);
            self.isolate(r.into_points(), mid, hi, depth + 1);
        }
    }
}

/// Sign changes of a sequence, ignoring exact zeros.
fn sign_changes(c: &[f64]) -> usize {
    let mut last = 0.0f64;
    let mut n = 0;
    for &x in c {
        if x != 0.0 {
            if last != 0.0 && (x < 0.0) != (last < 0.0) {
                n += 1;
            }
            last = x;
        }
    }
    n
}

/// The x-range [s0, s1] ⊂ [0, 1] where the convex hull of (i/n, c_i) meets the band |y| ≤ δ
/// (None if it does not).
fn clip(c: &[f64], d: f64) -> Option<(f64, f64)> {
    let n = (c.len() - 1) as f64;
    let (mut s0, mut s1) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut add = |x: f64| {
        s0 = s0.min(x);
        s1 = s1.max(x);
    };
    for (i, &y) in c.iter().enumerate() {
        if y.abs() <= d {
            add(i as f64 / n);
        }
    }
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let (xi, xj) = (i as f64 / n, j as f64 / n);
            for level in [d, -d] {
                let (yi, yj) = (c[i] - level, c[j] - level);
                if (yi < 0.0) != (yj < 0.0) && yi != 0.0 && yj != 0.0 {
                    add(xi + (xj - xi) * yi / (yi - yj));
                }
            }
        }
    }
    (s0 <= s1).then_some((s0.clamp(0.0, 1.0), s1.clamp(0.0, 1.0)))
}

/// The coefficients over [s0, s1] ⊂ [0, 1] (two subdivisions).
fn sub_segment(c: &[f64], s0: f64, s1: f64) -> Vec<f64> {
    let curve = BezierCurve::from_points_unchecked(c.to_vec());
    let left = if s1 < 1.0 {
        curve.subdivide(s1).0
    } else {
        curve
    };
    if s0 <= 0.0 || s1 <= 0.0 {
        return left.into_points();
    }
    left.subdivide(s0 / s1).1.into_points()
}

/// The sign change of the polynomial `c` (on [0, 1]) in [lo, hi], where it is negative at lo
/// iff `neg_at_lo`, to full precision: the bracket shrinks until its ends are neighbouring
/// floats. Steps are Illinois-modified regula falsi (superlinear on a simple root: a handful
/// of evaluations instead of the ~52 of bisection), and every third step is a bisection, so
/// the bracket at least halves every three steps whatever the values do.
fn bisect(c: &[f64], mut lo: f64, mut hi: f64, neg_at_lo: bool) -> f64 {
    // g < 0 at lo and g > 0 at hi (when rounding agrees).
    let g = |t: f64| {
        let v = de_casteljau(c, t);
        if neg_at_lo { v } else { -v }
    };
    let (mut glo, mut ghi) = (g(lo), g(hi));
    let mut last_side = 0i8;
    for step in 0..600 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let mut x = mid;
        if step % 3 != 2 && glo < 0.0 && ghi > 0.0 {
            let s = lo + (hi - lo) * (glo / (glo - ghi));
            if s > lo && s < hi {
                x = s;
            }
        }
        let v = g(x);
        if v == 0.0 {
            return x;
        }
        if v < 0.0 {
            lo = x;
            glo = v;
            // Illinois: the end that stayed twice has its value halved.
            if last_side == -1 {
                ghi *= 0.5;
            }
            last_side = -1;
        } else {
            hi = x;
            ghi = v;
            if last_side == 1 {
                glo *= 0.5;
            }
            last_side = 1;
        }
    }
    // The end with the smaller value.
    if de_casteljau(c, lo).abs() <= de_casteljau(c, hi).abs() {
        lo
    } else {
        hi
    }
}

/// Multiplicity and position of a cluster [lo, hi] (local parameters), see the module doc.
fn classify(c: &[f64], delta: f64, lo: f64, hi: f64) -> Root {
    let n = c.len() - 1;
    let w = 0.05 * (hi - lo) + 1e-12;
    let (wlo, whi) = ((lo - w).max(0.0), (hi + w).min(1.0));
    let mut deriv = c.to_vec();
    for k in 1..=n {
        // Coefficients of f^{(k)} (up to the positive factor n!/(n−k)!).
        deriv = forward_differences(&deriv, 1);
        let dk = delta * 2f64.powi(k as i32);
        let sub = sub_segment(&deriv, wlo, whi);
        if sub.iter().all(|&x| x > dk) || sub.iter().all(|&x| x < -dk) {
            // f^{(k−1)} is monotone on [wlo, whi]: its root there is the position.
            let prev = derivative_coeffs(c, k - 1);
            let (fa, fb) = (de_casteljau(&prev, wlo), de_casteljau(&prev, whi));
            let t = if (fa < 0.0) != (fb < 0.0) && fa != 0.0 && fb != 0.0 {
                bisect(&prev, wlo, whi, fa < 0.0)
            } else if fa.abs() <= fb.abs() {
                wlo
            } else {
                whi
            };
            return Root {
                t,
                multiplicity: k,
                interval: (lo, hi),
            };
        }
    }
    // f is numerically zero, with several derivatives, on the whole widened cluster (e.g. many
    // roots closer together than the coefficients can resolve): estimate the multiplicity as
    // the lowest derivative order that is not numerically zero at the centre.
    let t = 0.5 * (lo + hi);
    let mut multiplicity = n.max(1);
    for k in 1..=n {
        let v = de_casteljau(&forward_differences(c, k), t);
        if v.abs() > delta * 2f64.powi(k as i32) {
            multiplicity = k;
            break;
        }
    }
    Root {
        t,
        multiplicity,
        interval: (lo, hi),
    }
}

/// The coefficients of f^{(k)} (up to a positive factor) as a Bernstein polynomial.
fn derivative_coeffs(c: &[f64], k: usize) -> Vec<f64> {
    forward_differences(c, k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bernstein::multiply;
    use proptest::prelude::*;

    /// Bernstein coefficients of Π (t − r_j) (degree = number of roots), elevated by `extra`.
    fn from_roots(rs: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in rs {
            // t − r = (−r) B_0^1 + (1 − r) B_1^1.
            c = multiply(&[-r, 1.0 - r], &c);
        }
        c
    }

    #[test]
    fn irrational_crossing_golden_ratio() {
        // u(t) = 1/2 + (t² − 3t + 1)/2 has Bernstein coefficients (1, 1/4, 0); u(t) = 1/2 at
        // t = (3 − √5)/2 (the other root (3 + √5)/2 lies outside [0, 1]).
        let c = [1.0 - 0.5, 0.25 - 0.5, 0.0 - 0.5];
        let r = roots_in(&c, 0.0, 1.0).unwrap();
        assert_eq!(r.len(), 1);
        let exact = (3.0 - 5f64.sqrt()) / 2.0;
        assert!((r[0].t - exact).abs() < 1e-14, "{} vs {exact}", r[0].t);
        assert_eq!(r[0].multiplicity, 1);
        assert!(r[0].crosses());
    }

    #[test]
    fn tangential_and_multiple_roots() {
        // Double root at 0.3 (touch), triple at 0.7 (crossing), simple at 0.9.
        let c = from_roots(&[0.3, 0.3, 0.7, 0.7, 0.7, 0.9]);
        let r = roots_in(&c, 0.0, 1.0).unwrap();
        assert_eq!(r.len(), 3, "{r:?}");
        assert_eq!(r[0].multiplicity, 2);
        assert!(!r[0].crosses());
        assert!((r[0].t - 0.3).abs() < 1e-12, "{r:?}");
        assert_eq!(r[1].multiplicity, 3);
        assert!((r[1].t - 0.7).abs() < 1e-10, "{r:?}");
        assert_eq!(r[2].multiplicity, 1);
        assert!((r[2].t - 0.9).abs() < 1e-14);
        // A pure tangency u(t) = (t − 1/3)² against the level 0, and a root at the end.
        let c = from_roots(&[1.0 / 3.0, 1.0 / 3.0]);
        let r = roots_in(&c, 0.0, 1.0).unwrap();
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].multiplicity, 2);
        assert!((r[0].t - 1.0 / 3.0).abs() < 1e-14);
        let r = roots_in(&from_roots(&[0.0, 0.5]), 0.0, 1.0).unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[0].t, 0.0);
        assert!((r[1].t - 0.5).abs() < 1e-15);
    }

    #[test]
    fn bad_input_and_no_roots() {
        assert!(roots_in(&[], 0.0, 1.0).is_err());
        assert!(matches!(
            roots_in(&[0.0, 0.0], 0.0, 1.0),
            Err(Error::Degenerate(_))
        ));
        assert!(roots_in(&[1.0, f64::NAN], 0.0, 1.0).is_err());
        assert!(roots_in(&[1.0, 2.0], 1.0, 1.0).is_err());
        assert!(roots_in(&[1.0, -2.0, 3.0, 0.5], 0.0, 1.0).unwrap().len() <= 2);
        assert!(roots_in(&[1.0, 0.5, 2.0], 0.0, 1.0).unwrap().is_empty());
        // Mapped interval.
        let r = roots_in(&[-1.0, 1.0], 2.0, 4.0).unwrap();
        assert_eq!(r[0].t, 3.0);
    }

    #[test]
    fn high_degree_with_clustered_roots_terminates() {
        // Wilkinson-like: 12 roots close together, plus a quadruple root.
        let mut rs: Vec<f64> = (0..12).map(|k| 0.1 + 0.01 * k as f64).collect();
        rs.extend([0.8; 4]);
        let c = from_roots(&rs);
        let r = roots_in(&c, 0.0, 1.0).unwrap();
        let total: usize = r.iter().map(|x| x.multiplicity).sum();
        assert_eq!(total, 16, "{r:?}");
        assert!(
            r.iter()
                .any(|x| x.interval.0 <= 0.1 && x.interval.1 >= 0.21),
            "{r:?}"
        );
        assert!(
            r.iter()
                .any(|x| (x.t - 0.8).abs() < 1e-6 && x.multiplicity >= 2)
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        /// The regula-falsi steps end where plain bisection ends: at the sign change, to
        /// the rounding of the polynomial's values.
        fn refinement_agrees_with_plain_bisection(c in proptest::collection::vec(-2.0f64..2.0, 2..9)) {
            let n = c.len() - 1;
            // One sign change: exactly one root (Descartes), the case `bisect` is used for.
            prop_assume!(c[0] < -0.1 && c[n] > 0.1 && sign_changes(&c) == 1);
            fn plain(c: &[f64]) -> f64 {
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        return lo;
                    }
                    if de_casteljau(c, mid) < 0.0 { lo = mid } else { hi = mid }
                }
            }
            let t = bisect(&c, 0.0, 1.0, true);
            let r = plain(&c);
            // The polynomial's values are known to δ; |f'| bounds how far that moves a root.
            let delta = 16.0 * (n + 1) as f64 * f64::EPSILON * 2.0;
            prop_assert!(de_casteljau(&c, t).abs() <= delta, "f({t}) = {}", de_casteljau(&c, t));
            let d: Vec<f64> = (1..=n).map(|i| n as f64 * (c[i] - c[i - 1])).collect();
            let slope = de_casteljau(&d, r).abs();
            prop_assert!((t - r).abs() <= 2.0 * delta / slope + 4.0 * f64::EPSILON, "{t} vs {r} (slope {slope})");
        }

        #[test]
        fn separated_simple_roots_found(k in 1usize..7, seed in proptest::collection::vec(0.0f64..1.0, 7), extra in -1.0f64..1.0) {
            // k roots at least 0.05 apart inside (0, 1).
            let mut rs: Vec<f64> = seed[..k].iter().map(|s| 0.02 + 0.96 * s).collect();
            rs.sort_by(f64::total_cmp);
            rs.dedup_by(|a, b| (*a - *b).abs() < 0.05);
            let mut c = from_roots(&rs);
            // Multiply by a positive factor (1 + extra·t/2 > 0) to make it less special.
            c = multiply(&[1.0, 1.0 + 0.5 * extra], &c);
            let r = roots_in(&c, 0.0, 1.0).unwrap();
            prop_assert_eq!(r.len(), rs.len(), "{:?} vs {:?}", r, rs);
            for (x, y) in r.iter().zip(&rs) {
                prop_assert!((x.t - y).abs() < 1e-12, "{} vs {}", x.t, y);
                prop_assert_eq!(x.multiplicity, 1);
            }
        }
    }
}
