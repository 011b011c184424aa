//! Bézier splines: piecewise Bézier curves with a stated continuity at each breakpoint
//! (Lasser 1991, §V.1, the setting of Theorem 5).
//!
//! A Bézier spline of degree n over breakpoints x_0 < x_1 < … < x_L is L Bézier curves; piece k
//! runs over [x_k, x_{k+1}] with local parameter s = (t − x_k)/(x_{k+1} − x_k). At each
//! interior breakpoint x_k a continuity C^{c_k} is *stated*; [`BezierSpline::measured_continuity`]
//! says what the points actually give.
//!
//! **Joins.** Two pieces A (over [a, x]) and B (over [x, b]) join C^r at x iff their
//! derivatives of orders 0..=r agree at x (Farin eqs. (16)–(19); equivalently their blossoms
//! agree whenever n − r arguments equal x). The defects are measured on the end differences
//! Δ^q of each piece's own points, scaled to the longer piece
//! ([`BezierSpline::join_defects`]): no extrapolation of either polynomial.
//!
//! **Conversion to a B-spline** (both ways, see also
//! [`super::bspline::BSplineCurve::to_bezier`]): with knot multiplicity n − c_k at x_k and n + 1
//! at the ends, control point i is the blossom of any piece over a span it influences at the
//! knots (t_{i+1}, …, t_{i+n}) (de Boor–Fix / Ramshaw). Every eligible piece must give the
//! same value when the stated continuity holds; the conversion checks that and refuses
//! otherwise.

use crate::curve::{
    BezierCurve, blossom_slice, de_casteljau, falling_factorial, forward_differences,
};
use crate::point::Point;
use crate::{Error, Result};

/// A piecewise Bézier curve of one degree with a stated continuity at each interior breakpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierSpline<P> {
    degree: usize,
    breaks: Vec<f64>,
    pieces: Vec<Vec<P>>,
    continuity: Vec<usize>,
}

/// Relative tolerance used by [`BezierSpline::to_bspline`] to accept the stated continuity.
pub const DEFAULT_JOIN_TOL: f64 = 1e-8;

impl<P: Point> BezierSpline<P> {
    /// A spline from strictly increasing finite `breaks` (L + 1 of them), L pieces of
    /// `degree + 1` finite points each, and L − 1 stated continuities (each ≤ degree).
    pub fn new(
        degree: usize,
        breaks: Vec<f64>,
        pieces: Vec<Vec<P>>,
        continuity: Vec<usize>,
    ) -> Result<Self> {
        crate::bernstein::check_degree("Bézier spline degree", degree)?;
        if pieces.is_empty() {
            return Err(Error::Invalid(
                "a Bézier spline needs at least one piece".into(),
            ));
        }
        if breaks.len() != pieces.len() + 1 {
            return Err(Error::count(
                "breakpoints of a Bézier spline",
                pieces.len() + 1,
                breaks.len(),
            ));
        }
        if continuity.len() != pieces.len() - 1 {
            return Err(Error::count(
                "continuities (one per interior breakpoint)",
                pieces.len() - 1,
                continuity.len(),
            ));
        }
        crate::error::check_finite("breakpoints", breaks.iter().copied())?;
        for k in 1..breaks.len() {
            if breaks[k] <= breaks[k - 1] {
                return Err(Error::Invalid(format!(
                    "breakpoints must increase strictly: breaks[{}] = {} ≥ breaks[{k}] = {}",
                    k - 1,
                    breaks[k - 1],
                    breaks[k]
                )));
            }
        }
        for (k, p) in pieces.iter().enumerate() {
            if p.len() != degree + 1 {
                return Err(Error::count(
                    format!("Bézier points of piece {k} (degree {degree})"),
                    degree + 1,
                    p.len(),
                ));
            }
            if let Some(i) = p.iter().position(|q| !q.is_finite_point()) {
                return Err(Error::NonFinite(format!("point {i} of piece {k}")));
            }
        }
        if let Some(k) = continuity.iter().position(|&c| c > degree) {
            return Err(Error::Invalid(format!(
                "stated continuity C^{} at breakpoint {} exceeds the degree {degree}",
                continuity[k],
                k + 1
            )));
        }
        Ok(BezierSpline {
            degree,
            breaks,
            pieces,
            continuity,
        })
    }

    /// A spline whose stated continuity is the one measured with tolerance `tol` (relative to
    /// the size of the control points; see [`Self::measured_continuity`]).
    pub fn with_measured_continuity(
        degree: usize,
        breaks: Vec<f64>,
        pieces: Vec<Vec<P>>,
        tol: f64,
    ) -> Result<Self> {
        let n = pieces.len().saturating_sub(1);
        let mut s = Self::new(degree, breaks, pieces, vec![0; n])?;
        s.continuity = s.measured_continuity(tol);
        Ok(s)
    }

    /// The degree n of every piece.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// The breakpoints x_0 < … < x_L.
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }
    /// The Bézier points of every piece.
    pub fn pieces(&self) -> &[Vec<P>] {
        &self.pieces
    }
    /// Piece k as a Bézier curve over [0, 1] (local parameter).
    pub fn piece(&self, k: usize) -> BezierCurve<P> {
        BezierCurve::from_points_unchecked(self.pieces[k].clone())
    }
    /// The stated continuity at each interior breakpoint x_1, …, x_{L−1}.
    pub fn continuity(&self) -> &[usize] {
        &self.continuity
    }
    /// Replaces the stated continuities (same rules as in [`Self::new`]).
    pub fn set_continuity(&mut self, continuity: Vec<usize>) -> Result<()> {
        *self = Self::new(
            self.degree,
            std::mem::take(&mut self.breaks),
            std::mem::take(&mut self.pieces),
            continuity,
        )?;
        Ok(())
    }
    /// The parameter interval [x_0, x_L].
    pub fn domain(&self) -> (f64, f64) {
        (self.breaks[0], self.breaks[self.breaks.len() - 1])
    }

    /// The index of the piece that contains t (right-continuous; the last piece at and beyond
    /// x_L, the first before x_0).
    pub fn piece_index(&self, t: f64) -> usize {
        let l = self.pieces.len();
        // partition_point: number of interior breaks ≤ t.
        self.breaks[1..l].partition_point(|&x| x <= t)
    }

    /// The local parameter of t in piece k.
    fn local(&self, k: usize, t: f64) -> f64 {
        (t - self.breaks[k]) / (self.breaks[k + 1] - self.breaks[k])
    }

    /// X(t) (extrapolating outside the domain with the end pieces).
    pub fn eval(&self, t: f64) -> P {
        let k = self.piece_index(t);
        de_casteljau(&self.pieces[k], self.local(k, t))
    }

    /// The r-th derivative d^r X/dt^r with respect to the global parameter, from piece k:
    /// n!/(n−r)! Σ Δ^r b_i B_i^{n−r}(s) / h_k^r.
    pub fn derivative_in_piece(&self, k: usize, t: f64, r: usize) -> P {
        let n = self.degree;
        if r > n {
            return P::zero();
        }
        let h = self.breaks[k + 1] - self.breaks[k];
        let d = forward_differences(&self.pieces[k], r);
        de_casteljau(&d, self.local(k, t)) * (falling_factorial(n, r) / h.powi(r as i32))
    }

    /// The r-th derivative at t (right-sided at breakpoints, left-sided at x_L).
    pub fn derivative_at(&self, t: f64, r: usize) -> P {
        self.derivative_in_piece(self.piece_index(t), t, r)
    }

    /// The r-th derivative at the interior breakpoint x_k (1 ≤ k ≤ L − 1) from the left and
    /// from the right.
    pub fn one_sided_derivatives(&self, k: usize, r: usize) -> (P, P) {
        let x = self.breaks[k];
        (
            self.derivative_in_piece(k - 1, x, r),
            self.derivative_in_piece(k, x, r),
        )
    }

    /// The join defects at interior breakpoint x_k (1 ≤ k ≤ L − 1): entry r is
    /// max_{q ≤ r} δ_q / 2^q, where δ_q is the jump of the q-th derivative at x_k in the units
    /// of a Bézier point of the *longer* adjacent piece (length H):
    /// δ_q = |X_L^{(q)}(x_k) − X_R^{(q)}(x_k)| · H^q · (n−q)!/n!
    /// = |(H/h_L)^q Δ^q b^L_{n−q} − (H/h_R)^q Δ^q b^R_0|,
    /// i.e. how far the longer piece's points would have to move to make the join C^q — a
    /// bound on the geometric change of removing the knot once more (normalising to the
    /// shorter piece instead would hide jumps next to a very short piece, whose high
    /// derivatives its points do not determine well). A C^r join has entries 0..=r equal to
    /// 0; in floating point Δ^q carries rounding of about 2^q ε max|b|, hence the
    /// normalisation by 2^q (so that one tolerance fits every order).
    pub fn join_defects(&self, k: usize) -> Vec<f64> {
        let hl = self.breaks[k] - self.breaks[k - 1];
        let hr = self.breaks[k + 1] - self.breaks[k];
        self.defects_in_units(k, hl.max(hr))
    }

    /// [`Self::join_defects`] in the units of the *shorter* piece (H replaced by
    /// min(h_L, h_R)): both factors (h/h_·)^q ≤ 1, so an exact C^r join shows rounding-level
    /// entries 0..=r however unequal the pieces are — the right self-check of a join that is
    /// known to be C^r, but not a bound on the effect of removing a knot.
    pub fn join_defects_local(&self, k: usize) -> Vec<f64> {
        let hl = self.breaks[k] - self.breaks[k - 1];
        let hr = self.breaks[k + 1] - self.breaks[k];
        self.defects_in_units(k, hl.min(hr))
    }

    /// What reassembly needs at x_k, computed only as far as it is needed: the continuity
    /// attained, max(`guaranteed`, [`continuity_within`]`(`[`Self::join_defects`]`(k), eps)`),
    /// and the self-check [`Self::join_defects_local`]`(k)[guaranteed]`. The end differences
    /// Δ^q are built one order at a time (the same subtractions in the same order as the full
    /// table, so the same bits) and stop at the first order past `guaranteed` whose defect
    /// exceeds `eps`: O(n·r) work for a C^r join of degree n instead of O(n²).
    pub fn joint_check(&self, k: usize, guaranteed: usize, eps: f64) -> (usize, f64) {
        let hl = self.breaks[k] - self.breaks[k - 1];
        let hr = self.breaks[k + 1] - self.breaks[k];
        let (long, short) = (hl.max(hr), hl.min(hr));
        let (mut worst_long, mut worst_short): (f64, f64) = (0.0, 0.0);
        let mut measured = None;
        let mut check = 0.0;
        for (q, l, r) in self.end_differences(k) {
            worst_long = worst_long.max(defect(q, l, r, long, hl, hr));
            worst_short = worst_short.max(defect(q, l, r, short, hl, hr));
            if q == guaranteed {
                check = worst_short;
            }
            if measured.is_none() && worst_long > eps {
                measured = Some(q.saturating_sub(1));
            }
            if q >= guaranteed && measured.is_some() {
                break;
            }
        }
        (guaranteed.max(measured.unwrap_or(self.degree)), check)
    }

    fn defects_in_units(&self, k: usize, h: f64) -> Vec<f64> {
        let hl = self.breaks[k] - self.breaks[k - 1];
        let hr = self.breaks[k + 1] - self.breaks[k];
        let mut worst: f64 = 0.0;
        self.end_differences(k)
            .map(|(q, l, r)| {
                worst = worst.max(defect(q, l, r, h, hl, hr));
                worst
            })
            .collect()
    }

    /// The end differences at x_k, one order q = 0, 1, …, n at a time: (q, Δ^q b^L_{n−q} of
    /// the left piece, Δ^q b^R_0 of the right one).
    fn end_differences(&self, k: usize) -> EndDifferences<'_, P> {
        let n = self.degree;
        EndDifferences {
            left: &self.pieces[k - 1],
            right: &self.pieces[k],
            dl: Vec::with_capacity(n + 1),
            dr: Vec::with_capacity(n + 1),
        }
    }

    /// The size of the control points, max |b| (at least 1), used to make tolerances relative.
    pub fn scale(&self) -> f64 {
        self.pieces
            .iter()
            .flatten()
            .map(|p| p.norm())
            .fold(1.0, f64::max)
    }

    /// The continuity actually present at each interior breakpoint: the largest r ≤ n with
    /// every join defect up to order r at most `tol · scale` (r = n means the two pieces are
    /// one polynomial). A joint that is not even C⁰ reports 0 as well; check
    /// [`Self::join_defects`] if that matters.
    pub fn measured_continuity(&self, tol: f64) -> Vec<usize> {
        let eps = tol * self.scale();
        (1..self.pieces.len())
            .map(|k| continuity_within(&self.join_defects(k), eps))
            .collect()
    }

    /// Whether every joint is at least C⁰ within `tol` (relative).
    pub fn is_continuous(&self, tol: f64) -> bool {
        let eps = tol * self.scale();
        (1..self.pieces.len()).all(|k| self.join_defects(k)[0] <= eps)
    }

    /// The blossom of piece k at global arguments.
    pub fn piece_blossom(&self, k: usize, args: &[f64]) -> P {
        let (a, b) = (self.breaks[k], self.breaks[k + 1]);
        let local: Vec<f64> = args.iter().map(|&x| (x - a) / (b - a)).collect();
        blossom_slice(&self.pieces[k], &local)
    }
}

/// The largest r whose join defects up to order r are all at most `eps` (0 if none is):
/// the continuity a row of [`BezierSpline::join_defects`] shows.
pub fn continuity_within(defects: &[f64], eps: f64) -> usize {
    defects
        .iter()
        .take_while(|&&x| x <= eps)
        .count()
        .saturating_sub(1)
}

/// One term of the join defects ([`BezierSpline::join_defects`]) in the units of a piece of
/// length `h`: |(h/h_L)^q Δ^q b^L_{n−q} − (h/h_R)^q Δ^q b^R_0| / 2^q.
fn defect<P: Point>(q: usize, l: P, r: P, h: f64, hl: f64, hr: f64) -> f64 {
    (l * (h / hl).powi(q as i32) - r * (h / hr).powi(q as i32)).norm() / 2f64.powi(q as i32)
}

/// The end differences of two adjacent pieces, grown one order at a time: after order q,
/// `dl[j]` = Δ^j b^L_{n−q} and `dr[j]` = Δ^j b^R_{q−j} (j ≤ q). Each new order takes the
/// next point and q subtractions, Δ^{j+1} b_i = Δ^j b_{i+1} − Δ^j b_i: the subtractions of
/// [`forward_differences`] on the end points in the same order, so the same bits, and a
/// caller that stops at order r has paid O(n·r), not O(n²).
struct EndDifferences<'a, P> {
    left: &'a [P],
    right: &'a [P],
    dl: Vec<P>,
    dr: Vec<P>,
}

impl<P: Point> Iterator for EndDifferences<'_, P> {
    type Item = (usize, P, P);

    fn next(&mut self) -> Option<Self::Item> {
        let q = self.dl.len();
        let n = self.left.len() - 1;
        if q > n {
            return None;
        }
        let mut l = self.left[n - q];
        for d in &mut self.dl {
            let next = *d - l;
            *d = l;
            l = next;
        }
        self.dl.push(l);
        let mut r = self.right[q];
        for d in &mut self.dr {
            let next = r - *d;
            *d = r;
            r = next;
        }
        self.dr.push(r);
        Some((q, l, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;

    /// A spline with C^c joins built by construction: piece k+1 starts with the C^c extension
    /// of piece k (Farin eq. (19)), then free points.
    fn build(n: usize, breaks: &[f64], c: &[usize], free: &[DVec2]) -> BezierSpline<DVec2> {
        let mut free = free.iter().cycle().copied();
        let mut pieces: Vec<Vec<DVec2>> = vec![(0..=n).map(|_| free.next().unwrap()).collect()];
        for k in 1..breaks.len() - 1 {
            let prev = BezierCurve::from_points_unchecked(pieces[k - 1].clone());
            let h0 = breaks[k] - breaks[k - 1];
            let h1 = breaks[k + 1] - breaks[k];
            let ext = prev.segment(1.0, 1.0 + h1 / h0).into_points();
            let mut p: Vec<DVec2> = ext[..=c[k - 1]].to_vec();
            while p.len() < n + 1 {
                p.push(free.next().unwrap());
            }
            pieces.push(p);
        }
        BezierSpline::new(n, breaks.to_vec(), pieces, c.to_vec()).unwrap()
    }

    fn pts() -> impl Strategy<Value = Vec<DVec2>> {
        proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 40)
            .prop_map(|v| v.into_iter().map(|(x, y)| DVec2::new(x, y)).collect())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn measured_continuity_and_derivatives(n in 1usize..6, free in pts(), seed in 0usize..1000) {
            let breaks = [0.0, 0.7, 1.0, 2.5];
            let c: Vec<usize> = (0..2).map(|j| (seed >> (3 * j)) % n).collect();
            let s = build(n, &breaks, &c, &free);
            prop_assert_eq!(s.measured_continuity(1e-9), c.clone());
            for k in 1..3 {
                for r in 0..=c[k - 1] {
                    let (a, b) = s.one_sided_derivatives(k, r);
                    prop_assert!((a - b).length() <= 1e-7 * (1.0 + a.length()));
                }
                let (a, b) = s.one_sided_derivatives(k, c[k - 1] + 1);
                prop_assert!((a - b).length() > 1e-6, "generic data should break C^{}", c[k-1]+1);
            }
        }

        /// The join defects from the difference tables equal, bit for bit, the definition
        /// evaluated order by order with [`forward_differences`] of the end points.
        #[test]
        fn join_defects_equal_their_definition(n in 1usize..12, free in pts(), h in 0.05f64..4.0) {
            let breaks = [0.0, 1.0, 1.0 + h];
            let s = build(n, &breaks, &[0], &free);
            let (left, right) = (&s.pieces()[0], &s.pieces()[1]);
            let h = breaks[2] - breaks[1];
            for units in [h.max(1.0), h.min(1.0)] {
                let mut worst: f64 = 0.0;
                let reference: Vec<f64> = (0..=n)
                    .map(|q| {
                        let dl = forward_differences(&left[n - q..], q)[0] * units.powi(q as i32);
                        let dr = forward_differences(&right[..=q], q)[0] * (units / h).powi(q as i32);
                        worst = worst.max((dl - dr).norm() / 2f64.powi(q as i32));
                        worst
                    })
                    .collect();
                let got = if units == h.max(1.0) { s.join_defects(1) } else { s.join_defects_local(1) };
                prop_assert_eq!(&got, &reference);
            }
            for g in 0..=n {
                for eps in [0.0, 1e-9, 1e-3, 10.0] {
                    let (attained, check) = s.joint_check(1, g, eps);
                    prop_assert_eq!(attained, g.max(continuity_within(&s.join_defects(1), eps)));
                    prop_assert_eq!(check, s.join_defects_local(1)[g]);
                }
            }
        }

        #[test]
        fn bspline_round_trip(n in 1usize..6, free in pts(), seed in 0usize..1000, t in 0.0f64..2.5) {
            let breaks = [0.0, 0.4, 1.0, 1.7, 2.5];
            let c: Vec<usize> = (0..3).map(|j| (seed >> (3 * j)) % n).collect();
            let s = build(n, &breaks, &c, &free);
            let b = s.to_bspline().unwrap();
            prop_assert!((b.eval(t) - s.eval(t)).length() < 1e-10 * s.scale());
            // Multiplicities are n − c.
            for (k, x) in breaks[1..4].iter().enumerate() {
                let m = b.knots().iter().filter(|&&u| u == *x).count();
                prop_assert_eq!(m, n - c[k]);
            }
            let back = b.to_bezier();
            prop_assert_eq!(back.continuity(), &c[..]);
            for (p, q) in back.pieces().iter().flatten().zip(s.pieces().iter().flatten()) {
                prop_assert!((*p - *q).length() < 1e-10 * s.scale());
            }
        }
    }

    #[test]
    fn wrong_stated_continuity_is_refused() {
        let free: Vec<DVec2> = (0..20)
            .map(|i| DVec2::new(i as f64, ((i * 7) % 5) as f64))
            .collect();
        let s = build(3, &[0.0, 1.0, 2.0], &[1], &free);
        let mut s2 = s.clone();
        s2.set_continuity(vec![2]).unwrap();
        let e = s2.to_bspline().unwrap_err().to_string();
        assert!(e.contains("t = 1"), "{e}");
        assert!(s.to_bspline().is_ok());
        assert!(BezierSpline::new(2, vec![0.0, 1.0], vec![vec![0.0; 3]], vec![]).is_ok());
        assert!(BezierSpline::new(2, vec![0.0, 0.0], vec![vec![0.0; 3]], vec![]).is_err());
        assert!(BezierSpline::new(2, vec![0.0, 1.0], vec![vec![0.0; 2]], vec![]).is_err());
        assert!(BezierSpline::new(1, vec![0.0, 1.0, 2.0], vec![vec![0.0; 2]; 2], vec![2]).is_err());
    }
}
