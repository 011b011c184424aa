//! Bernstein polynomials, binomial coefficients and Bernstein-form polynomial arithmetic.
//!
//! B_i^n(t) = C(n, i) tⁱ (1 − t)ⁿ⁻ⁱ (Lasser §II; Farin eq. (1)). The identities used here:
//!
//! * recursion B_i^n = (1 − t) B_i^{n−1} + t B_{i−1}^{n−1} (Farin eq. (10)), which gives the
//!   stable evaluation of all B_i^n(t) at once ([`bernstein_all`]);
//! * the **product formula** B_i^m · B_j^n = C(m,i) C(n,j) / C(m+n, i+j) · B_{i+j}^{m+n}
//!   (Lasser §II), from which the product of two polynomials in Bernstein form follows
//!   ([`multiply`]), and with it powers ([`power`]).
//!
//! Accuracy at high degree: composed degrees reach the hundreds, so binomials are never formed
//! as factorials. [`binomial`] uses the multiplicative formula (relative error ≤ 2k·ε), and the
//! product weights C(m,i)C(n,j)/C(m+n,k) — hypergeometric probabilities, all in [0, 1] — are
//! formed from binomials that stay below `f64::MAX` for every degree up to [`MAX_DEGREE`].

use crate::point::Point;
use crate::{Error, Result};

/// The largest polynomial degree Blossom accepts anywhere.
///
/// C(1000, 500) ≈ 2.7·10²⁹⁹ is still a finite `f64`; beyond about 1020 the binomials of the
/// product formula overflow. Composed degrees of practical models are far below (a tricubic
/// volume composed with a bicubic surface has degree 27 per direction).
pub const MAX_DEGREE: usize = 1000;

/// Checks `degree ≤ MAX_DEGREE`; `what` names the degree in the error.
pub fn check_degree(what: &str, degree: usize) -> Result<()> {
    if degree > MAX_DEGREE {
        return Err(Error::too_large(what, degree, MAX_DEGREE));
    }
    Ok(())
}

/// The binomial coefficient C(n, k) as `f64` (0 when k > n).
///
/// Exact while the result is below 2⁵³; otherwise within 2·min(k, n−k) ulps.
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut r = 1.0f64;
    for i in 1..=k {
        // r = C(n-k+i, i) at the end of step i; every partial result is an integer.
        r = r * ((n - k + i) as f64) / (i as f64);
    }
    r.round_if_small()
}

trait RoundIfSmall {
    fn round_if_small(self) -> Self;
}
impl RoundIfSmall for f64 {
    fn round_if_small(self) -> f64 {
        if self < 9.0e15 { self.round() } else { self }
    }
}

/// The row C(n, 0), ..., C(n, n).
pub fn binomial_row(n: usize) -> Vec<f64> {
    (0..=n).map(|k| binomial(n, k)).collect()
}

/// The single Bernstein polynomial B_i^n(t) (0 when i > n).
pub fn bernstein(n: usize, i: usize, t: f64) -> f64 {
    if i > n {
        return 0.0;
    }
    binomial(n, i) * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32)
}

/// All B_0^n(t), ..., B_n^n(t), by the recursion (Farin eq. (10)); they sum to 1.
pub fn bernstein_all(n: usize, t: f64) -> Vec<f64> {
    let mut b = vec![0.0; n + 1];
    bernstein_all_into(t, &mut b);
    b
}

/// Writes B_0^n(t), ..., B_n^n(t) into `out` (n = `out.len() − 1`) without allocating.
pub fn bernstein_all_into(t: f64, out: &mut [f64]) {
    if out.is_empty() {
        return;
    }
    let s = 1.0 - t;
    out[0] = 1.0;
    for j in 1..out.len() {
        let mut saved = 0.0;
        for k in 0..j {
            let tmp = out[k];
            out[k] = saved + s * tmp;
            saved = t * tmp;
        }
        out[j] = saved;
    }
}

/// The weight C(m,i)·C(n,j)/C(m+n,i+j) of the product formula.
pub fn product_weight(m: usize, i: usize, n: usize, j: usize) -> f64 {
    binomial(m, i) * binomial(n, j) / binomial(m + n, i + j)
}

/// Product of a scalar polynomial `a` (degree m = len − 1) and a polynomial `b` with values in
/// any [`Point`] type (degree n), both in Bernstein form; the result has degree m + n:
///
/// c_k = Σ_{i+j=k} C(m,i) C(n,j) / C(m+n,k) · a_i b_j.
///
/// An empty factor gives an empty result.
pub fn multiply<P: Point>(a: &[f64], b: &[P]) -> Vec<P> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let (m, n) = (a.len() - 1, b.len() - 1);
    let ca = binomial_row(m);
    let cb = binomial_row(n);
    let mut c = vec![P::zero(); m + n + 1];
    for (i, &ai) in a.iter().enumerate() {
        if ai == 0.0 {
            continue;
        }
        for (j, &bj) in b.iter().enumerate() {
            c[i + j] = c[i + j] + bj * (ai * ca[i] * cb[j]);
        }
    }
    for (k, ck) in c.iter_mut().enumerate() {
        *ck = *ck * (1.0 / binomial(m + n, k));
    }
    c
}

/// The k-th power of a scalar polynomial in Bernstein form (degree k·m). `power(a, 0)` is the
/// constant 1.
pub fn power(a: &[f64], k: usize) -> Vec<f64> {
    let mut r = vec![1.0];
    for _ in 0..k {
        r = multiply(a, &r);
    }
    r
}

/// Value of a polynomial in Bernstein form by the explicit sum Σ b_i B_i^n(t) (the reference
/// that de Casteljau evaluation is tested against).
pub fn eval_sum<P: Point>(b: &[P], t: f64) -> P {
    if b.is_empty() {
        return P::zero();
    }
    let w = bernstein_all(b.len() - 1, t);
    b.iter()
        .zip(&w)
        .fold(P::zero(), |acc, (&p, &wi)| acc + p * wi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn binomials_exact_and_large() {
        assert_eq!(binomial(5, 2), 10.0);
        assert_eq!(binomial(52, 5), 2_598_960.0);
        assert_eq!(binomial(3, 4), 0.0);
        assert!((binomial(60, 30) / 118_264_581_564_861_424.0 - 1.0).abs() < 1e-15);
        // C(1000, 500) by the log-gamma sum, independently.
        let ln: f64 = (501..=1000).map(|i| (i as f64).ln()).sum::<f64>()
            - (1..=500).map(|i| (i as f64).ln()).sum::<f64>();
        let rel = (binomial(1000, 500).ln() - ln).abs();
        assert!(rel < 1e-10, "{rel}");
        assert!(binomial(MAX_DEGREE, MAX_DEGREE / 2).is_finite());
    }

    #[test]
    fn pascal_rule_holds() {
        for n in 1..200 {
            for k in 1..n {
                let lhs = binomial(n, k);
                let rhs = binomial(n - 1, k - 1) + binomial(n - 1, k);
                assert!((lhs - rhs).abs() <= 1e-14 * lhs, "C({n},{k})");
            }
        }
    }

    proptest! {
        #[test]
        fn recursion_matches_explicit(n in 0usize..60, t in 0.0f64..1.0) {
            let all = bernstein_all(n, t);
            for (i, v) in all.iter().enumerate() {
                let e = bernstein(n, i, t);
                prop_assert!((v - e).abs() <= 1e-12 * (1.0 + e.abs()), "i={i}: {v} vs {e}");
            }
            let s: f64 = all.iter().sum();
            prop_assert!((s - 1.0).abs() < 1e-12);
        }

        #[test]
        fn product_formula(m in 0usize..12, n in 0usize..12, t in 0.0f64..1.0) {
            for i in 0..=m {
                for j in 0..=n {
                    let lhs = bernstein(m, i, t) * bernstein(n, j, t);
                    let rhs = product_weight(m, i, n, j) * bernstein(m + n, i + j, t);
                    prop_assert!((lhs - rhs).abs() < 1e-13);
                }
            }
        }

        #[test]
        fn multiply_is_pointwise_product(
            a in proptest::collection::vec(-3.0f64..3.0, 1..8),
            b in proptest::collection::vec(-3.0f64..3.0, 1..8),
            t in -0.2f64..1.2,
        ) {
            let c = multiply(&a, &b);
            prop_assert_eq!(c.len(), a.len() + b.len() - 1);
            let lhs = eval_sum(&c, t);
            let rhs = eval_sum(&a, t) * eval_sum(&b, t);
            prop_assert!((lhs - rhs).abs() < 1e-11 * (1.0 + rhs.abs()));
        }

        #[test]
        fn power_is_repeated_product(a in proptest::collection::vec(-2.0f64..2.0, 1..5),
                                     k in 0usize..6, t in 0.0f64..1.0) {
            let p = power(&a, k);
            let v = eval_sum(&a, t).powi(k as i32);
            prop_assert!((eval_sum(&p, t) - v).abs() < 1e-10 * (1.0 + v.abs()));
        }
    }

    #[test]
    fn degree_limit_is_an_error() {
        assert!(check_degree("degree", MAX_DEGREE).is_ok());
        assert!(matches!(
            check_degree("degree", MAX_DEGREE + 1),
            Err(Error::TooLarge { .. })
        ));
    }
}
