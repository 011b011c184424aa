//! Interpolation at the domain points of a triangle: the Bézier ordinates of the degree-n
//! polynomial that takes given values at the points (i·P1 + j·P2 + k·P3)/n, i + j + k = n.
//!
//! The domain points (i/n, j/n, k/n) in barycentric coordinates — where the ordinates
//! b_{ijk} sit (Farin 1980, eq. (24) and Fig. 2) — are unisolvent for polynomials of
//! degree n (the principal lattice of Nicolaides / Chung–Yao), so the collocation matrix
//! `A[a][b] = B^n_b(u_a)` (eq. (20)) is invertible and the interpolant is unique. It depends
//! on n only, not on the triangle, so one LU factorisation serves every triangle of a mesh
//! ([`LatticeInterpolator`]). A polynomial of degree ≤ n is reproduced exactly (up to
//! rounding): the editor's refit of a piecewise surface onto changed triangles uses this.

use super::{Bary, TrianglePatch, bernstein_all, multi_indices, ordinate_count};
use crate::bernstein::check_degree;
use crate::point::Point;
use crate::{Error, Result};
use nalgebra::DMatrix;

/// The inverse collocation matrix of degree n at the domain points (see the module doc).
#[derive(Debug, Clone)]
pub struct LatticeInterpolator {
    n: usize,
    inv: DMatrix<f64>,
}

/// The largest degree interpolated (the collocation matrix's condition grows with n; at 20 it
/// is still far from losing the digits an editor needs).
pub const MAX_INTERPOLATION_DEGREE: usize = 20;

impl LatticeInterpolator {
    /// Factors the collocation matrix of degree n (1 ≤ n ≤ [`MAX_INTERPOLATION_DEGREE`]).
    pub fn new(n: usize) -> Result<Self> {
        check_degree("interpolation degree", n)?;
        if n > MAX_INTERPOLATION_DEGREE {
            return Err(Error::too_large(
                "interpolation degree",
                n,
                MAX_INTERPOLATION_DEGREE,
            ));
        }
        let m = ordinate_count(n);
        let nf = n.max(1) as f64;
        let mut a = DMatrix::<f64>::zeros(m, m);
        for (row, [i, j, k]) in multi_indices(n).into_iter().enumerate() {
            let u = Bary::new(i as f64 / nf, j as f64 / nf, k as f64 / nf);
            for (col, b) in bernstein_all(n, u).into_iter().enumerate() {
                a[(row, col)] = b;
            }
        }
        let inv = a.try_inverse().ok_or_else(|| {
            Error::Invalid(format!(
                "the degree-{n} collocation matrix at the domain points is singular"
            ))
        })?;
        Ok(LatticeInterpolator { n, inv })
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.n
    }

    /// The barycentric coordinates (i/n, j/n, k/n) of the domain points, in the fixed order.
    pub fn points(&self) -> Vec<Bary> {
        let nf = self.n.max(1) as f64;
        multi_indices(self.n)
            .into_iter()
            .map(|[i, j, k]| Bary::new(i as f64 / nf, j as f64 / nf, k as f64 / nf))
            .collect()
    }

    /// The patch (without domain) taking `values[a]` at the a-th domain point (fixed order).
    pub fn patch<P: Point>(&self, values: &[P]) -> Result<TrianglePatch<P>> {
        let m = ordinate_count(self.n);
        if values.len() != m {
            return Err(Error::count(
                format!("values at the domain points of degree {}", self.n),
                m,
                values.len(),
            ));
        }
        let pts = (0..m)
            .map(|b| {
                values
                    .iter()
                    .enumerate()
                    .fold(P::zero(), |acc, (a, v)| acc + *v * self.inv[(b, a)])
            })
            .collect();
        TrianglePatch::new(self.n, pts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn interpolation_at_the_domain_points_recovers_the_ordinates() {
        // Random ordinates: the patch's values at its domain points (de Casteljau, a second
        // algorithm) interpolated back give the same ordinates.
        let mut s = 7u64;
        let mut rnd = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 1..=10 {
            let it = LatticeInterpolator::new(n).unwrap();
            let pts: Vec<DVec2> = (0..ordinate_count(n))
                .map(|_| DVec2::new(rnd(), rnd()))
                .collect();
            let p = TrianglePatch::new(n, pts.clone()).unwrap();
            let vals: Vec<DVec2> = it.points().iter().map(|u| p.eval(*u)).collect();
            let q = it.patch(&vals).unwrap();
            for (a, b) in q.points().iter().zip(&pts) {
                assert!((*a - *b).length() < 1e-9, "n = {n}: {a} vs {b}");
            }
        }
        // A polynomial given by its values: x² − 3xy + 1 at the domain points of degree 2
        // over the reference triangle (1,0,0) ↦ (0,0), (0,1,0) ↦ (1,0), (0,0,1) ↦ (0,1).
        let f = |u: Bary| {
            let (x, y) = (u.y, u.z);
            x * x - 3.0 * x * y + 1.0
        };
        let it = LatticeInterpolator::new(2).unwrap();
        let vals: Vec<f64> = it.points().iter().map(|u| f(*u)).collect();
        let q = it.patch(&vals).unwrap();
        // b_{110} (midpoint of the first edge) of x² + 1 along y = 0: the Bézier ordinates of
        // x² over [0, 1] are 0, 0, 1, so b_{110} = 0 + 1 = 1; b_{011}: on the edge from (1, 0) to
        // (0, 1), x = 1 − t, y = t: (1 − t)² − 3t(1 − t) + 1 has the ordinates 2, 1 − 3/2, 1.
        let b = |ijk| q.ordinate(ijk).unwrap();
        assert!((b([1, 1, 0]) - 1.0).abs() < 1e-13);
        assert!((b([0, 1, 1]) + 0.5).abs() < 1e-13);
        for u in [Bary::new(0.2, 0.3, 0.5), Bary::new(0.6, 0.1, 0.3)] {
            assert!((q.eval(u) - f(u)).abs() < 1e-13);
        }
        // Errors name the problem.
        let e = it.patch(&[1.0, 2.0]).unwrap_err().to_string();
        assert!(e.contains("values at the domain points of degree 2"), "{e}");
        assert!(LatticeInterpolator::new(21).is_err());
        assert!(LatticeInterpolator::new(0).is_ok_and(|i| i.patch(&[3.0]).is_ok()));
    }
}
