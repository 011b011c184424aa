//! The continuity checker for two Bézier triangles sharing an edge (Farin 1980 §II.3, eq.
//! (37); §III.1).
//!
//! Along an edge, the ρ-th derivative of a patch in any direction is a univariate polynomial
//! of degree n − ρ in the edge parameter whose Bézier points are `n!/(n−ρ)! b^ρ_{(n−ρ−j,j,0)}(u̇)`
//! (eq. (37)). Two patches join in C^r along the edge exactly when these polynomials agree for
//! ρ = 0, …, r in one direction transversal to the edge (together with the derivatives along
//! the edge, which follow from the lower orders). The checker takes the unit normal of the
//! edge as the cartesian direction, writes it in each patch's own barycentric coordinates,
//! and compares the two cross-boundary derivative curves coefficient by coefficient (the
//! largest coefficient difference bounds the largest jump along the edge and is zero exactly
//! when the curves agree).

use super::TrianglePatch;
use crate::point::Point;
use crate::{Error, Result};
use glam::DVec2;

/// The result of [`check_continuity`].
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuityReport {
    /// The shared edge as (vertex of the first patch, vertex of the first patch): the edge of
    /// the first patch opposite its vertex `edge_a`, and of the second opposite `edge_b`.
    pub edge_a: usize,
    /// The edge of the second patch (opposite this vertex).
    pub edge_b: usize,
    /// `jumps[ρ]`: the largest coefficient of the difference of the ρ-th normal derivatives
    /// along the edge, ρ = 0, …, n (cartesian units: value / length^ρ).
    pub jumps: Vec<f64>,
    /// `scales[ρ]`: the largest coefficient of either ρ-th derivative (for relative judgement).
    pub scales: Vec<f64>,
    /// The largest r such that the jumps of orders 0..=r are at most `tol·(1 + scale)`; `None`
    /// when the patches do not even meet continuously.
    pub order: Option<usize>,
}

/// Compares two patches (with domains) that share an edge; degrees may differ (the lower is
/// elevated). `tol` is the relative tolerance deciding the attained order. An error when a
/// patch has no domain or the domains share no edge (vertices equal within 1e−9 of their size).
pub fn check_continuity<P: Point>(
    a: &TrianglePatch<P>,
    b: &TrianglePatch<P>,
    tol: f64,
) -> Result<ContinuityReport> {
    let (da, db) = match (a.domain(), b.domain()) {
        (Some(x), Some(y)) => (*x, *y),
        _ => {
            return Err(Error::Invalid(
                "the continuity check needs both patches with their domain triangles".into(),
            ));
        }
    };
    let n = a.degree().max(b.degree());
    let a = a.elevate(n - a.degree())?;
    let b = b.elevate(n - b.degree())?;
    let (va, vb) = (da.vertices(), db.vertices());
    let size = va
        .iter()
        .chain(&vb)
        .map(|p| p.abs().max_element())
        .fold(1.0f64, f64::max);
    let same = |p: DVec2, q: DVec2| (p - q).abs().max_element() <= 1e-9 * size;
    // Edge m of a triangle runs from vertex m+1 to m+2 (cyclically), as in `boundary_curve`.
    let mut found = None;
    'outer: for ea in 0..3 {
        let (s, e) = (va[(ea + 1) % 3], va[(ea + 2) % 3]);
        for eb in 0..3 {
            let (t, f) = (vb[(eb + 1) % 3], vb[(eb + 2) % 3]);
            if same(s, t) && same(e, f) {
                found = Some((ea, eb, false));
                break 'outer;
            }
            if same(s, f) && same(e, t) {
                found = Some((ea, eb, true));
                break 'outer;
            }
        }
    }
    let (ea, eb, reversed) = found
        .ok_or_else(|| Error::Invalid("the two patches' domain triangles share no edge".into()))?;
    let (s, e) = (va[(ea + 1) % 3], va[(ea + 2) % 3]);
    let t = (e - s).normalize();
    let normal = DVec2::new(-t.y, t.x);
    let (dir_a, dir_b) = (da.direction(normal), db.direction(normal));
    let mut jumps = Vec::with_capacity(n + 1);
    let mut scales = Vec::with_capacity(n + 1);
    let mut order: Option<usize> = None;
    let mut broken = false;
    for rho in 0..=n {
        let ca = a.cross_boundary_derivative(ea, dir_a, rho)?.into_points();
        let mut cb = b.cross_boundary_derivative(eb, dir_b, rho)?.into_points();
        if reversed {
            cb.reverse();
        }
        let jump = ca
            .iter()
            .zip(&cb)
            .map(|(x, y)| (*x - *y).norm())
            .fold(0.0, f64::max);
        let scale = ca.iter().chain(&cb).map(|x| x.norm()).fold(0.0, f64::max);
        if !broken && jump <= tol * (1.0 + scale) {
            order = Some(rho);
        } else {
            broken = true;
        }
        jumps.push(jump);
        scales.push(scale);
    }
    Ok(ContinuityReport {
        edge_a: ea,
        edge_b: eb,
        jumps,
        scales,
        order,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangle::Domain;

    #[test]
    fn unrelated_patches_and_missing_edges() {
        let d1 = Domain::new(DVec2::ZERO, DVec2::X, DVec2::Y).unwrap();
        let d2 = Domain::new(DVec2::X, DVec2::ZERO, DVec2::new(0.5, -1.0)).unwrap();
        let p = TrianglePatch::with_domain(1, vec![0.0, 1.0, 2.0], d1).unwrap();
        // Same edge values (0 at the origin, 1 at X), reversed vertex order: C⁰ only.
        let q = TrianglePatch::with_domain(1, vec![1.0, 0.0, 5.0], d2).unwrap();
        let r = check_continuity(&p, &q, 1e-12).unwrap();
        assert_eq!(r.order, Some(0));
        assert!(r.jumps[1] > 1.0);
        // Not even continuous.
        let q = TrianglePatch::with_domain(1, vec![0.0, 1.0, 5.0], d2).unwrap();
        assert_eq!(check_continuity(&p, &q, 1e-12).unwrap().order, None);
        // A plane continues across: C¹ = C^n.
        let f = |x: DVec2| 2.0 * x.x - x.y;
        let q = TrianglePatch::with_domain(1, d2.vertices().iter().map(|&v| f(v)).collect(), d2)
            .unwrap();
        let p = TrianglePatch::with_domain(1, d1.vertices().iter().map(|&v| f(v)).collect(), d1)
            .unwrap();
        assert_eq!(check_continuity(&p, &q, 1e-12).unwrap().order, Some(1));
        let d3 = Domain::new(
            DVec2::new(5.0, 5.0),
            DVec2::new(6.0, 5.0),
            DVec2::new(5.0, 6.0),
        )
        .unwrap();
        let far = TrianglePatch::with_domain(1, vec![0.0; 3], d3).unwrap();
        assert!(check_continuity(&p, &far, 1e-12).is_err());
        let nod = TrianglePatch::new(1, vec![0.0; 3]).unwrap();
        assert!(check_continuity(&p, &nod, 1e-12).is_err());
    }
}
