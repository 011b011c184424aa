//! Curves over a triangulation: a Bézier curve K in the plane of a piecewise triangular
//! spline is split where it crosses the mesh edges, and each piece, lying in one triangle, is
//! composed with that triangle's patch (Lasser 1991, Remark 1: a degree-N curve in a degree-n
//! triangular patch is a Bézier curve of degree n·N on it).
//!
//! The crossings with the edge from a to b are the roots in [0, 1] of the signed distance
//! d(t) = (b − a) × (K(t) − a) / |b − a|, a Bernstein polynomial of degree N with
//! coefficients d_i = (b − a) × (k_i − a) / |b − a| (the distance is affine in the point),
//! isolated by [`super::roots::roots_in`], and kept where K(t) lies on the segment.

use super::roots::roots_in;
use crate::compose::{InnerMap, Method, TriangleMap, compose_triangle};
use crate::curve::BezierCurve;
use crate::tensor::TensorMap;
use crate::triangle::TrianglePatch;
use crate::triangle::mesh::Triangulation;
use crate::{Error, Result};
use glam::{DVec2, DVec3};

/// The parameters in (0, 1) where the curve with control points `k` crosses an edge of the
/// mesh: roots of the signed distance from each edge's line (a Bézier polynomial of degree N)
/// whose point lies on the edge segment.
pub fn edge_crossings(mesh: &Triangulation, k: &[DVec2]) -> Vec<f64> {
    let curve = match BezierCurve::new(k.to_vec()) {
        Ok(c) => c,
        Err(_) => return Vec::new(),
    };
    let pts = mesh.points();
    let mut ts = Vec::new();
    for e in mesh.edges() {
        let (a, b) = (pts[e.a], pts[e.b]);
        let len = (b - a).length();
        if len == 0.0 {
            continue;
        }
        let coeffs: Vec<f64> = k.iter().map(|q| (b - a).perp_dot(*q - a) / len).collect();
        let Ok(roots) = roots_in(&coeffs, 0.0, 1.0) else {
            continue;
        };
        for root in roots {
            let q = curve.eval(root.t);
            let s = (q - a).dot(b - a) / (len * len);
            if (-1e-9..=1.0 + 1e-9).contains(&s) && root.t > 1e-12 && root.t < 1.0 - 1e-12 {
                ts.push(root.t);
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    ts
}

/// One piece of a curve over the mesh: the parameter interval, the triangle it runs in (if
/// any) and its exact image on that triangle's patch.
#[derive(Debug, Clone)]
pub struct CurvePiece {
    /// The curve parameters [s, t].
    pub interval: (f64, f64),
    /// The triangle containing the piece (`None`: outside the triangulation).
    pub triangle: Option<usize>,
    /// The composed Bézier curve (x, y, z) of degree n·N on the patch.
    pub composed: Option<TensorMap<DVec3>>,
}

/// Splits the curve at the mesh edges and composes each piece with its triangle's patch.
pub fn compose_on_mesh(
    mesh: &Triangulation,
    patches: &[TrianglePatch<f64>],
    k: &[DVec2],
) -> Result<Vec<CurvePiece>> {
    let curve = BezierCurve::new(k.to_vec())?;
    let mut cuts = vec![0.0];
    cuts.extend(edge_crossings(mesh, k));
    cuts.push(1.0);
    let mut out = Vec::new();
    for w in cuts.windows(2) {
        let (s, t) = (w[0], w[1]);
        let mid = curve.eval(0.5 * (s + t));
        let tri = mesh.locate(mid).map(|x| x.0);
        let composed = match tri {
            Some(tr) => {
                let p = &patches[tr];
                let d = *p
                    .domain()
                    .ok_or_else(|| Error::Invalid("a patch without its domain".into()))?;
                let abs = p.abscissae().unwrap_or_default();
                let pts: Vec<DVec3> = abs
                    .iter()
                    .zip(p.points())
                    .map(|(a, &z)| a.extend(z))
                    .collect();
                let outer = TriangleMap::new(p.degree(), pts, None, Some(d))?;
                let piece = curve.segment(s, t);
                let inner = TensorMap::new(vec![piece.degree()], piece.into_points(), None)?;
                Some(compose_triangle(
                    &outer,
                    &InnerMap::from_map(&inner),
                    Method::Product,
                )?)
            }
            None => None,
        };
        out.push(CurvePiece {
            interval: (s, t),
            triangle: tri,
            composed,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangle::Domain;

    /// Two triangles sharing the edge P1P2 = (0, 0)–(1, 0.1), with quadratic patches whose
    /// ordinates are unrelated (no join condition is needed for the composition).
    fn two_patches() -> (Triangulation, Vec<TrianglePatch<f64>>) {
        let p = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.1),
            DVec2::new(0.3, 1.0),
            DVec2::new(0.6, -1.0),
        ];
        let tris = vec![[0, 1, 2], [1, 0, 3]];
        let mesh = Triangulation::new(p.to_vec(), tris.clone()).unwrap();
        let patches = tris
            .iter()
            .enumerate()
            .map(|(t, v)| {
                let d = Domain::new(p[v[0]], p[v[1]], p[v[2]]).unwrap();
                let ords: Vec<f64> = (0..6).map(|i| (i as f64 * 0.7 + t as f64).sin()).collect();
                TrianglePatch::with_domain(2, ords, d).unwrap()
            })
            .collect();
        (mesh, patches)
    }

    /// A quadratic from inside the first triangle across the shared edge into the second:
    /// two pieces, cut on the edge line, each of degree n·N = 4 and equal to the patch of its
    /// triangle at K(t) (the patch summed in its Bernstein basis, independently of the
    /// composition).
    #[test]
    fn a_curve_across_an_edge_is_composed_piece_by_piece() {
        let (mesh, patches) = two_patches();
        let k = [
            DVec2::new(0.3, 0.4),
            DVec2::new(0.5, 0.0),
            DVec2::new(0.55, -0.4),
        ];
        let cuts = edge_crossings(&mesh, &k);
        assert_eq!(cuts.len(), 1, "{cuts:?}");
        let curve = BezierCurve::new(k.to_vec()).unwrap();
        let cut = curve.eval(cuts[0]);
        let (p1, p2) = (DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.1));
        assert!((p2 - p1).perp_dot(cut - p1).abs() < 1e-12);
        let pieces = compose_on_mesh(&mesh, &patches, &k).unwrap();
        assert_eq!(pieces.len(), 2);
        assert_eq!(
            pieces.iter().map(|p| p.triangle).collect::<Vec<_>>(),
            [Some(0), Some(1)]
        );
        assert_eq!(pieces[0].interval, (0.0, cuts[0]));
        for piece in &pieces {
            let map = piece.composed.as_ref().unwrap();
            assert_eq!(map.degree(), &[4]);
            let patch = &patches[piece.triangle.unwrap()];
            let (s, e) = piece.interval;
            for q in 0..=10 {
                let tau = q as f64 / 10.0;
                let x = curve.eval(s + (e - s) * tau);
                let want = x.extend(patch.eval_sum(patch.domain().unwrap().barycentric(x)));
                let got = map.eval(&[tau]).unwrap();
                assert!((got - want).length() < 1e-12, "{got} against {want}");
            }
        }
    }

    /// A curve that leaves the triangulation: the piece outside has no triangle and no
    /// composed curve; a curve inside one triangle is one piece.
    #[test]
    fn pieces_outside_the_mesh_are_kept_without_a_composition() {
        let (mesh, patches) = two_patches();
        let out = [DVec2::new(0.3, 0.4), DVec2::new(1.5, 0.5)];
        let pieces = compose_on_mesh(&mesh, &patches, &out).unwrap();
        assert_eq!(pieces.len(), 2);
        assert!(pieces[0].composed.is_some());
        assert_eq!(pieces[1].triangle, None);
        assert!(pieces[1].composed.is_none());
        let inside = [DVec2::new(0.3, 0.4), DVec2::new(0.4, 0.5)];
        assert_eq!(compose_on_mesh(&mesh, &patches, &inside).unwrap().len(), 1);
    }
}
