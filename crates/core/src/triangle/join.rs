//! C^r joins of Bézier triangles (Farin 1980 §III.1, Theorem 5, eq. (39), Examples 2–4).
//!
//! A patch with ordinates b over T1 = (P1, P2, P3) and a fourth vertex P4 = u0·P1 + v0·P2 +
//! w0·P3 across the edge P1P2 (w0 < 0) are given. The neighbour is written over T2 = (P1, P2,
//! P4) **in that vertex order** (docs/FORMATS.md §3.3), so the shared edge is the k = 0 row of both.
//! Theorem 5 (relabelled from Farin's vertex order (P4, P2, P1)): the two patches join in C^r
//! along P1P2 if and only if
//!
//! `c_{i,j,k} = b^k_{(i,j,0)}(u0) = b(P1ⁱ, P2ʲ, u0ᵏ)` for all k ≤ r,
//!
//! i.e. the first r + 1 rows of the neighbour are the blossom values of the first patch, and
//! for k = n this is the polynomial's own extension. The remaining (n−r)(n−r+1)/2 ordinates
//! (rows k > r) are free ([`Join::determined`]). With w0 = 0 (P4 on the line P1P2) Farin's
//! matrix A of eq. (38) is singular and no neighbour exists: that is an error. P4 on the same
//! side as P3 (w0 > 0) would make the triangles overlap, also an error.
//!
//! Farin's Example 2 is the case r = 1: `c_{i,j,1} = u0 b_{i+1,j,0} + v0 b_{i,j+1,0} +
//! w0 b_{i,j,1}` ("every shaded quadrilateral is plane"). Example 3 takes P2 as the centroid of
//! (P1, P4, P3), so u0 = (−1, 3, −1); the C¹ and C² conditions of Example 4 read, in this
//! labelling (i + j = n − 1 resp. n − 2),
//!
//! * (41) `3 b_{i,j+1,0} = b_{i+1,j,0} + b_{i,j,1} + c_{i,j,1}`,
//! * (42) `b_{i+1,j,1} − 3 b_{i,j+1,1} + b_{i,j,2} = c_{i+1,j,1} − 3 c_{i,j+1,1} + c_{i,j,2}`.
//!
//! (The OCR prints `c_{0,j,n−j}` in (41), which is an edge ordinate and makes the condition
//! false; the reading `c_{1,j,n−1−j}` (Farin's labels) follows from Example 2 with u0 =
//! (−1, 3, −1), and the last term of (42) is a `c`, not a `b`, by the symmetry of the
//! configuration: P3 has the coordinates (−1, 3, −1) in T2 as well.)

use super::{Bary, Domain, TrianglePatch, index, multi_indices};
use crate::point::Point;
use crate::{Error, Result};
use glam::DVec2;

/// How the free ordinates (rows k > r) of a C^r neighbour are filled.
#[derive(Debug, Clone, PartialEq)]
pub enum FreeOrdinates<P> {
    /// With the first patch's own polynomial extension (the neighbour is then C^n).
    Extension,
    /// With these values, in the fixed index order of the free ordinates (rows r+1, …, n).
    Values(Vec<P>),
}

/// The result of a C^r join.
#[derive(Debug, Clone, PartialEq)]
pub struct Join<P> {
    /// The neighbour over (P1, P2, P4).
    pub patch: TrianglePatch<P>,
    /// Per ordinate (fixed order): whether C^r continuity determines it (rows k ≤ r).
    pub determined: Vec<bool>,
    /// The barycentric coordinates u0 = (u0, v0, w0) of P4 with respect to T1.
    pub u0: Bary,
}

impl<P> Join<P> {
    /// The number of free ordinates, (n−r)(n−r+1)/2.
    pub fn free_count(&self) -> usize {
        self.determined.iter().filter(|d| !**d).count()
    }
}

/// Per ordinate of a degree-n patch: whether it lies in a row k ≤ r (determined by C^r
/// continuity across the k = 0 edge).
pub fn determined_mask(n: usize, r: usize) -> Vec<bool> {
    multi_indices(n)
        .into_iter()
        .map(|[_, _, k]| k <= r)
        .collect()
}

/// Farin's matrix A of eq. (38) (rows as printed): barycentric coordinates in T1 times A are
/// those in Farin's T2 = (P4, P2, P1). An error when w0 = 0.
pub fn farin_matrix(u0: Bary) -> Result<[[f64; 3]; 3]> {
    let (u, v, w) = (u0.x, u0.y, u0.z);
    if w == 0.0 {
        return Err(singular(u0));
    }
    Ok([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0 / w, -v / w, -u / w]])
}

fn singular(u0: Bary) -> Error {
    Error::Degenerate(format!(
        "the opposite vertex P4 lies on the line through P1 and P2 (its barycentric \
         coordinates are {u0}, w0 = 0): Farin's matrix A is singular and no neighbour triangle \
         exists"
    ))
}

/// The barycentric coordinates u0 of P4 with respect to the domain of `patch`, checked:
/// an error when P4 lies on the line P1P2 (w0 = 0 up to 1e−12) or on P3's side (w0 > 0).
pub fn opposite_coordinates(domain: &Domain, p4: DVec2) -> Result<Bary> {
    if !p4.is_finite() {
        return Err(Error::NonFinite(format!("opposite vertex P4 ({p4})")));
    }
    let u0 = domain.barycentric(p4);
    if u0.z.abs() <= 1e-12 {
        return Err(singular(u0));
    }
    if u0.z > 0.0 {
        return Err(Error::Invalid(format!(
            "the opposite vertex P4 = {p4} lies on the same side of P1P2 as P3 (w0 = {} > 0): \
             the neighbour triangle (P1, P2, P4) would overlap the patch",
            u0.z
        )));
    }
    Ok(u0)
}

/// The polynomial's own extension written over (P1, P2, P4): `c_{i,j,k} = b^k_{(i,j,0)}(u0)`
/// for every k, read off the de Casteljau pyramid at u0. No checks on u0.
pub fn extension<P: Point>(patch: &TrianglePatch<P>, u0: Bary) -> Vec<P> {
    let n = patch.degree();
    let levels = patch.de_casteljau_levels(u0);
    multi_indices(n)
        .into_iter()
        .map(|[_, j, k]| levels[k][index(n - k, j, 0)])
        .collect()
}

/// The C^r neighbour across P1P2 of `patch` for the opposite vertex with barycentric
/// coordinates `u0` (w0 ≠ 0). Rows k ≤ r are fixed by Theorem 5; the others are filled as
/// `free` says. The result has no domain (see [`join_at`]).
pub fn join<P: Point>(
    patch: &TrianglePatch<P>,
    u0: Bary,
    r: usize,
    free: FreeOrdinates<P>,
) -> Result<Join<P>> {
    let n = patch.degree();
    if !u0.is_finite() {
        return Err(Error::NonFinite(format!("coordinates of P4 ({u0})")));
    }
    if u0.z == 0.0 {
        return Err(singular(u0));
    }
    if r > n {
        return Err(Error::Invalid(format!(
            "continuity order r = {r} exceeds the degree n = {n} (C^n already makes the \
             neighbour the polynomial's own extension)"
        )));
    }
    let determined = determined_mask(n, r);
    let mut points = extension(patch, u0);
    if let FreeOrdinates::Values(vals) = free {
        let nfree = (n - r) * (n - r + 1) / 2;
        if vals.len() != nfree {
            return Err(Error::count(
                format!("free ordinates of a C^{r} neighbour of degree {n}"),
                nfree,
                vals.len(),
            ));
        }
        let mut it = vals.into_iter();
        for (p, d) in points.iter_mut().zip(&determined) {
            if !*d {
                // `it` has exactly as many values as there are free slots.
                let v = it.next().unwrap_or_else(P::zero);
                if !v.is_finite_point() {
                    return Err(Error::NonFinite(format!("free ordinate value {v:?}")));
                }
                *p = v;
            }
        }
    }
    Ok(Join {
        patch: TrianglePatch::from_points_unchecked(n, points, None),
        determined,
        u0,
    })
}

/// [`join`] for a patch with a domain and the cartesian opposite vertex P4; the result's
/// domain is (P1, P2, P4).
pub fn join_at<P: Point>(
    patch: &TrianglePatch<P>,
    p4: DVec2,
    r: usize,
    free: FreeOrdinates<P>,
) -> Result<Join<P>> {
    let d = *patch.domain().ok_or_else(|| {
        Error::Invalid("the patch needs its domain triangle (P1, P2, P3) for a join".into())
    })?;
    let u0 = opposite_coordinates(&d, p4)?;
    let mut j = join(patch, u0, r, free)?;
    let [p1, p2, _] = d.vertices();
    j.patch.set_domain(Some(Domain::new(p1, p2, p4)?));
    Ok(j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangle::continuity::check_continuity;
    use crate::triangle::ordinate_count;
    use glam::DVec3;

    fn example3() -> (TrianglePatch<f64>, DVec2) {
        // Example 3: P2 is the centroid of P1, P4, P3, so P4 = 3P2 − P1 − P3. Farin's table
        // of ordinates is lost in the scan: any cubic shows the construction.
        let (p1, p2, p3) = (
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 2.0),
        );
        let d = Domain::new(p1, p2, p3).unwrap();
        let vals = vec![0.0, 1.0, 3.0, 2.0, -1.0, 4.0, 1.0, 0.5, 2.5, 6.0];
        (
            TrianglePatch::with_domain(3, vals, d).unwrap(),
            p2 * 3.0 - p1 - p3,
        )
    }

    #[test]
    fn example3_has_u0_minus1_3_minus1() {
        let (p, p4) = example3();
        let u0 = opposite_coordinates(p.domain().unwrap(), p4).unwrap();
        assert!((u0 - DVec3::new(-1.0, 3.0, -1.0)).abs().max_element() < 1e-14);
    }

    #[test]
    fn example2_rule_for_r1() {
        let (p, p4) = example3();
        let j = join_at(&p, p4, 1, FreeOrdinates::Extension).unwrap();
        let (n, u0) = (3, j.u0);
        let b = |i, jj, k| p.ordinate([i, jj, k]).unwrap();
        let c = |i, jj, k| j.patch.ordinate([i, jj, k]).unwrap();
        for jj in 0..=n {
            assert_eq!(c(n - jj, jj, 0), b(n - jj, jj, 0));
        }
        for jj in 0..n {
            let i = n - 1 - jj;
            let e = u0.x * b(i + 1, jj, 0) + u0.y * b(i, jj + 1, 0) + u0.z * b(i, jj, 1);
            assert!((c(i, jj, 1) - e).abs() < 1e-12);
        }
        assert_eq!(j.free_count(), 3);
    }

    #[test]
    fn example4_conditions_41_and_42_hold() {
        let (p, p4) = example3();
        let free = FreeOrdinates::Values(vec![7.0]);
        let j = join_at(&p, p4, 2, free).unwrap();
        assert_eq!(j.free_count(), 1);
        let n = 3;
        let b = |i, jj, k| p.ordinate([i, jj, k]).unwrap();
        let c = |i, jj, k| j.patch.ordinate([i, jj, k]).unwrap();
        for jj in 0..n {
            let i = n - 1 - jj;
            let lhs = 3.0 * b(i, jj + 1, 0);
            let rhs = b(i + 1, jj, 0) + b(i, jj, 1) + c(i, jj, 1);
            assert!((lhs - rhs).abs() < 1e-12, "(41) j={jj}");
        }
        for jj in 0..n - 1 {
            let i = n - 2 - jj;
            let lhs = b(i + 1, jj, 1) - 3.0 * b(i, jj + 1, 1) + b(i, jj, 2);
            let rhs = c(i + 1, jj, 1) - 3.0 * c(i, jj + 1, 1) + c(i, jj, 2);
            assert!((lhs - rhs).abs() < 1e-11, "(42) j={jj}");
        }
        assert_eq!(c(0, 0, 3), 7.0);
        // Exactly C², not C³ (the free ordinate 7 is not the extension's value).
        let rep = check_continuity(&p, &j.patch, 1e-9).unwrap();
        assert_eq!(rep.order, Some(2), "{rep:?}");
    }

    #[test]
    fn joins_are_cr_and_generically_not_cr_plus_1() {
        let d = Domain::new(
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.2),
            DVec2::new(0.3, 1.1),
        )
        .unwrap();
        for n in 1..=6 {
            let vals: Vec<f64> = (0..ordinate_count(n))
                .map(|i| ((i * 7 + n) as f64 * 0.37).sin())
                .collect();
            let p = TrianglePatch::with_domain(n, vals, d).unwrap();
            let p4 = DVec2::new(0.8, -0.9);
            for r in 0..=n {
                let nfree = (n - r) * (n - r + 1) / 2;
                let free: Vec<f64> = (0..nfree).map(|i| 10.0 + i as f64).collect();
                let j = join_at(&p, p4, r, FreeOrdinates::Values(free)).unwrap();
                assert_eq!(j.free_count(), nfree);
                let rep = check_continuity(&p, &j.patch, 1e-9).unwrap();
                assert_eq!(rep.order, Some(r), "n={n} r={r}: {rep:?}");
                let ext = join_at(&p, p4, r, FreeOrdinates::Extension).unwrap();
                let rep = check_continuity(&p, &ext.patch, 1e-9).unwrap();
                assert_eq!(rep.order, Some(n), "extension n={n}");
                // The extension evaluates to the same polynomial.
                let q = DVec2::new(0.6, -0.3);
                let v1 = p.eval_at(q).unwrap();
                let v2 = ext.patch.eval_at(q).unwrap();
                assert!((v1 - v2).abs() < 1e-10 * (1.0 + v1.abs()));
            }
        }
    }

    #[test]
    fn bad_joins_are_errors() {
        let (p, _) = example3();
        let e = join_at(&p, DVec2::new(5.0, 0.0), 1, FreeOrdinates::Extension).unwrap_err();
        assert!(e.to_string().contains("singular"), "{e}");
        let e = join_at(&p, DVec2::new(1.0, 1.0), 1, FreeOrdinates::Extension).unwrap_err();
        assert!(e.to_string().contains("same side"), "{e}");
        let e = join_at(&p, DVec2::new(1.0, -1.0), 4, FreeOrdinates::Extension).unwrap_err();
        assert!(e.to_string().contains("exceeds"), "{e}");
        let e = join_at(
            &p,
            DVec2::new(1.0, -1.0),
            1,
            FreeOrdinates::Values(vec![1.0]),
        )
        .unwrap_err();
        assert!(matches!(e, Error::Count { .. }), "{e}");
        assert!(farin_matrix(DVec3::new(0.5, 0.5, 0.0)).is_err());
    }

    #[test]
    fn farin_matrix_maps_as_eq_38_says() {
        // a1 = u0·A, a2 = a2·A, a3 = a1·A (Farin's T2 = (P4, P2, P1)).
        let u0 = DVec3::new(-1.0, 3.0, -1.0);
        let a = farin_matrix(u0).unwrap();
        let mul = |x: [f64; 3]| [0, 1, 2].map(|c| x[0] * a[0][c] + x[1] * a[1][c] + x[2] * a[2][c]);
        assert_eq!(mul([-1.0, 3.0, -1.0]), [1.0, 0.0, 0.0]);
        assert_eq!(mul([0.0, 1.0, 0.0]), [0.0, 1.0, 0.0]);
        assert_eq!(mul([1.0, 0.0, 0.0]), [0.0, 0.0, 1.0]);
    }
}
