//! Triangulations of planar point sets, the domains of piecewise patches (Farin 1980 §V).
//!
//! [`Triangulation::new`] validates a given list of triangles (vertex indices in range, no
//! degenerate triangle, no two triangles whose interiors overlap, no hanging vertex on another
//! triangle's edge, no edge in more than two triangles); each problem is a typed
//! [`Error`] naming the triangle. Geometric predicates are exact: the orientation of three
//! points is decided in floating point when an error bound proves the sign (Shewchuk's
//! filter) and otherwise in exact rational arithmetic; a triangulation built from exact
//! rational coordinates ([`Triangulation::new_exact`]) decides every predicate exactly, so a
//! special configuration such as Morgan–Scott's is recognised as it is.
//!
//! [`Triangulation::delaunay`] triangulates a point set with the `spade` crate.
//! The topology (edges, interior/boundary vertices and edges, boundary loops, neighbours) is
//! what Farin's counts (Theorem 11: i interior and b boundary vertices) and the C^r
//! conditions of the [`super::dimension`] module are built from.

use super::{Bary, Domain};
use crate::{Error, Result};
use glam::DVec2;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use std::collections::BTreeMap;

/// An edge of a triangulation: vertices `a < b` and the one or two triangles containing it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshEdge {
    /// The smaller vertex index.
    pub a: usize,
    /// The larger vertex index.
    pub b: usize,
    /// The first triangle containing the edge.
    pub left: usize,
    /// The second triangle, for an interior edge.
    pub right: Option<usize>,
}

impl MeshEdge {
    /// Whether two triangles share this edge.
    pub fn is_interior(&self) -> bool {
        self.right.is_some()
    }
}

/// A validated planar triangulation: points, triangles (vertex index triples, either
/// orientation) and the derived topology.
#[derive(Debug, Clone, PartialEq)]
pub struct Triangulation {
    points: Vec<DVec2>,
    exact: Option<Vec<[BigRational; 2]>>,
    triangles: Vec<[usize; 3]>,
    edges: Vec<MeshEdge>,
    /// `tri_edges[t][m]`: the edge of triangle t opposite its vertex m.
    tri_edges: Vec<[usize; 3]>,
}

fn exact_of(x: f64) -> BigRational {
    // Finite by construction (checked before any predicate runs).
    BigRational::from_float(x).unwrap_or_else(|| BigRational::from_integer(BigInt::zero()))
}

/// The sign (−1, 0, 1) of the orientation det[b − a, c − a] of three f64 points, exactly:
/// a floating-point evaluation whose sign is certified by Shewchuk's error bound
/// (3 + 16ε)ε·(|l| + |r|), else an exact rational evaluation.
pub fn orient_sign(a: DVec2, b: DVec2, c: DVec2) -> i8 {
    let l = (b.x - a.x) * (c.y - a.y);
    let r = (b.y - a.y) * (c.x - a.x);
    let det = l - r;
    let bound = 3.330_669_073_875_472e-16 * (l.abs() + r.abs());
    if det > bound {
        return 1;
    }
    if -det > bound {
        return -1;
    }
    let e = |p: DVec2| [exact_of(p.x), exact_of(p.y)];
    orient_sign_exact(&e(a), &e(b), &e(c))
}

/// The sign of the orientation of three exact rational points.
pub fn orient_sign_exact(a: &[BigRational; 2], b: &[BigRational; 2], c: &[BigRational; 2]) -> i8 {
    let d = (&b[0] - &a[0]) * (&c[1] - &a[1]) - (&b[1] - &a[1]) * (&c[0] - &a[0]);
    if d.is_zero() {
        0
    } else if d.is_positive() {
        1
    } else {
        -1
    }
}

impl Triangulation {
    /// A triangulation of the f64 `points` by the given `triangles` (vertex indices), after
    /// validation (see the module documentation). Points that no triangle uses are allowed.
    pub fn new(points: Vec<DVec2>, triangles: Vec<[usize; 3]>) -> Result<Self> {
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::NonFinite(format!("point {i} ({p})")));
            }
        }
        let t = Triangulation::build(points, None, triangles)?;
        t.validate_geometry()?;
        Ok(t)
    }

    /// A triangulation of points given exactly as rationals; every predicate is exact.
    pub fn new_exact(points: Vec<[BigRational; 2]>, triangles: Vec<[usize; 3]>) -> Result<Self> {
        let f = points
            .iter()
            .map(|[x, y]| DVec2::new(rational_f64(x), rational_f64(y)))
            .collect();
        let t = Triangulation::build(f, Some(points), triangles)?;
        t.validate_geometry()?;
        Ok(t)
    }

    /// The Delaunay triangulation of `points` (via `spade`); an error for non-finite or
    /// coinciding points, and when all points are collinear (no triangle).
    pub fn delaunay(points: Vec<DVec2>) -> Result<Self> {
        let triangles = delaunay_triangles(&points)?;
        // spade's triangles are valid by construction: only the topology is built.
        Triangulation::build(points, None, triangles)
    }

    fn build(
        points: Vec<DVec2>,
        exact: Option<Vec<[BigRational; 2]>>,
        triangles: Vec<[usize; 3]>,
    ) -> Result<Self> {
        if triangles.is_empty() {
            return Err(Error::Invalid(
                "a triangulation needs at least one triangle".into(),
            ));
        }
        let np = points.len();
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                if v >= np {
                    return Err(Error::Invalid(format!(
                        "triangle {t} {tri:?} has vertex index {v}, but there are only {np} points"
                    )));
                }
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(Error::Degenerate(format!(
                    "triangle {t} {tri:?} repeats a vertex"
                )));
            }
        }
        let mut map: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        let mut edges: Vec<MeshEdge> = Vec::new();
        let mut tri_edges = vec![[0usize; 3]; triangles.len()];
        for (t, tri) in triangles.iter().enumerate() {
            for m in 0..3 {
                let (p, q) = (tri[(m + 1) % 3], tri[(m + 2) % 3]);
                let key = (p.min(q), p.max(q));
                let e = match map.get(&key) {
                    Some(&e) => {
                        if edges[e].right.is_some() {
                            return Err(Error::Invalid(format!(
                                "edge {}-{} belongs to more than two triangles ({}, {} and {t})",
                                key.0,
                                key.1,
                                edges[e].left,
                                edges[e].right.unwrap_or(0)
                            )));
                        }
                        edges[e].right = Some(t);
                        e
                    }
                    None => {
                        edges.push(MeshEdge {
                            a: key.0,
                            b: key.1,
                            left: t,
                            right: None,
                        });
                        map.insert(key, edges.len() - 1);
                        edges.len() - 1
                    }
                };
                tri_edges[t][m] = e;
            }
        }
        Ok(Triangulation {
            points,
            exact,
            triangles,
            edges,
            tri_edges,
        })
    }

    /// The orientation sign of three vertices (exact).
    pub fn orient(&self, a: usize, b: usize, c: usize) -> i8 {
        match &self.exact {
            Some(e) => orient_sign_exact(&e[a], &e[b], &e[c]),
            None => orient_sign(self.points[a], self.points[b], self.points[c]),
        }
    }

    fn validate_geometry(&self) -> Result<()> {
        let used = self.used_vertices();
        // Degenerate triangles.
        for (t, tri) in self.triangles.iter().enumerate() {
            if self.orient(tri[0], tri[1], tri[2]) == 0 {
                return Err(Error::Degenerate(format!(
                    "triangle {t} {tri:?} has zero area (its vertices are collinear)"
                )));
            }
        }
        // Coinciding used points.
        let mut order: Vec<usize> = used.clone();
        order.sort_by(|&i, &j| {
            self.points[i]
                .x
                .total_cmp(&self.points[j].x)
                .then(self.points[i].y.total_cmp(&self.points[j].y))
        });
        for w in order.windows(2) {
            if self.same_point(w[0], w[1]) {
                return Err(Error::Degenerate(format!(
                    "points {} and {} coincide",
                    w[0].min(w[1]),
                    w[0].max(w[1])
                )));
            }
        }
        let boxes: Vec<[DVec2; 2]> = self
            .triangles
            .iter()
            .map(|t| {
                let ps = t.map(|v| self.points[v]);
                [ps[0].min(ps[1]).min(ps[2]), ps[0].max(ps[1]).max(ps[2])]
            })
            .collect();
        // A tiny margin keeps the f64 boxes of exact inputs conservative.
        let overlap = |a: &[DVec2; 2], b: &[DVec2; 2]| {
            let m = 1e-9 * (1.0 + a[1].abs().max_element().max(b[1].abs().max_element()));
            a[0].x <= b[1].x + m
                && b[0].x <= a[1].x + m
                && a[0].y <= b[1].y + m
                && b[0].y <= a[1].y + m
        };
        // Overlapping triangles (separating axis test with exact signs).
        for s in 0..self.triangles.len() {
            for t in s + 1..self.triangles.len() {
                if overlap(&boxes[s], &boxes[t]) && !self.separated(s, t) {
                    return Err(Error::Invalid(format!(
                        "triangles {s} {:?} and {t} {:?} overlap",
                        self.triangles[s], self.triangles[t]
                    )));
                }
            }
        }
        // Hanging vertices: a vertex inside an edge it is not an endpoint of.
        for e in &self.edges {
            let eb = {
                let (p, q) = (self.points[e.a], self.points[e.b]);
                [p.min(q), p.max(q)]
            };
            for &v in &used {
                if v == e.a || v == e.b {
                    continue;
                }
                let p = self.points[v];
                if !overlap(&eb, &[p, p]) {
                    continue;
                }
                if self.orient(e.a, e.b, v) == 0 && self.strictly_between(e.a, e.b, v) {
                    return Err(Error::Invalid(format!(
                        "vertex {v} lies inside the edge {}-{} of triangle {} (a hanging vertex: \
                         split the triangle there)",
                        e.a, e.b, e.left
                    )));
                }
            }
        }
        Ok(())
    }

    fn same_point(&self, i: usize, j: usize) -> bool {
        match &self.exact {
            Some(e) => e[i] == e[j],
            None => self.points[i] == self.points[j],
        }
    }

    /// For collinear a, b, v: whether v lies strictly between a and b.
    fn strictly_between(&self, a: usize, b: usize, v: usize) -> bool {
        let dot_sign = |p: usize, q: usize, r: usize| -> i8 {
            // sign of (q − p)·(r − p)
            match &self.exact {
                Some(e) => {
                    let d = (&e[q][0] - &e[p][0]) * (&e[r][0] - &e[p][0])
                        + (&e[q][1] - &e[p][1]) * (&e[r][1] - &e[p][1]);
                    if d.is_zero() {
                        0
                    } else if d.is_positive() {
                        1
                    } else {
                        -1
                    }
                }
                None => {
                    let d = (self.points[q] - self.points[p]).dot(self.points[r] - self.points[p]);
                    if d > 0.0 {
                        1
                    } else if d < 0.0 {
                        -1
                    } else {
                        0
                    }
                }
            }
        };
        dot_sign(v, a, b) < 0
    }

    /// Whether the interiors of triangles s and t are disjoint: some edge line of one has
    /// all vertices of the other on its closed outer side.
    fn separated(&self, s: usize, t: usize) -> bool {
        let (ts, tt) = (self.triangles[s], self.triangles[t]);
        let sep = |a: [usize; 3], b: [usize; 3]| {
            (0..3).any(|m| {
                let (p, q, r) = (a[m], a[(m + 1) % 3], a[(m + 2) % 3]);
                let inside = self.orient(p, q, r);
                b.iter().all(|&x| self.orient(p, q, x) * inside <= 0)
            })
        };
        sep(ts, tt) || sep(tt, ts)
    }

    fn used_vertices(&self) -> Vec<usize> {
        let mut used = vec![false; self.points.len()];
        for t in &self.triangles {
            for &v in t {
                used[v] = true;
            }
        }
        (0..self.points.len()).filter(|&v| used[v]).collect()
    }

    /// The points (f64; the nearest floats of exact coordinates).
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// The exact coordinates, when the triangulation was built from them.
    pub fn exact_points(&self) -> Option<&[[BigRational; 2]]> {
        self.exact.as_deref()
    }

    /// The exact coordinates of vertex v (the f64 value taken exactly when none were given).
    pub fn exact_point(&self, v: usize) -> [BigRational; 2] {
        match &self.exact {
            Some(e) => e[v].clone(),
            None => [exact_of(self.points[v].x), exact_of(self.points[v].y)],
        }
    }

    /// The triangles as vertex index triples.
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    /// All edges, each once.
    pub fn edges(&self) -> &[MeshEdge] {
        &self.edges
    }

    /// `tri_edges()[t][m]` is the index (into [`Self::edges`]) of the edge of triangle t
    /// opposite its vertex m.
    pub fn tri_edges(&self) -> &[[usize; 3]] {
        &self.tri_edges
    }

    /// The neighbour of triangle t across the edge opposite its vertex m.
    pub fn neighbour(&self, t: usize, m: usize) -> Option<usize> {
        let e = &self.edges[self.tri_edges[t][m]];
        if e.left == t { e.right } else { Some(e.left) }
    }

    /// The domain triangle of triangle t (its vertices in the stored order).
    pub fn domain(&self, t: usize) -> Result<Domain> {
        let [a, b, c] = self.triangles[t];
        Domain::new(self.points[a], self.points[b], self.points[c])
    }

    /// Whether vertex v lies on a boundary edge.
    pub fn boundary_flags(&self) -> Vec<bool> {
        let mut f = vec![false; self.points.len()];
        for e in self.edges.iter().filter(|e| !e.is_interior()) {
            f[e.a] = true;
            f[e.b] = true;
        }
        f
    }

    /// The vertices used by some triangle and not on the boundary.
    pub fn interior_vertices(&self) -> Vec<usize> {
        let b = self.boundary_flags();
        self.used_vertices()
            .into_iter()
            .filter(|&v| !b[v])
            .collect()
    }

    /// The vertices on the boundary.
    pub fn boundary_vertices(&self) -> Vec<usize> {
        let b = self.boundary_flags();
        self.used_vertices().into_iter().filter(|&v| b[v]).collect()
    }

    /// The number of connected components (triangles joined through shared edges).
    pub fn components(&self) -> usize {
        let n = self.triangles.len();
        let mut seen = vec![false; n];
        let mut count = 0;
        for s in 0..n {
            if seen[s] {
                continue;
            }
            count += 1;
            let mut stack = vec![s];
            seen[s] = true;
            while let Some(t) = stack.pop() {
                for m in 0..3 {
                    if let Some(u) = self.neighbour(t, m)
                        && !seen[u]
                    {
                        seen[u] = true;
                        stack.push(u);
                    }
                }
            }
        }
        count
    }

    /// The boundary as closed loops of vertices, or `None` when some boundary vertex has more
    /// than two boundary edges (two pieces touching at a vertex).
    pub fn boundary_loops(&self) -> Option<Vec<Vec<usize>>> {
        let mut adj: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for e in self.edges.iter().filter(|e| !e.is_interior()) {
            adj.entry(e.a).or_default().push(e.b);
            adj.entry(e.b).or_default().push(e.a);
        }
        if adj.values().any(|n| n.len() != 2) {
            return None;
        }
        let mut seen: BTreeMap<usize, bool> = adj.keys().map(|&k| (k, false)).collect();
        let mut loops = Vec::new();
        for &start in adj.keys() {
            if seen[&start] {
                continue;
            }
            let mut lp = vec![start];
            seen.insert(start, true);
            let (mut prev, mut cur) = (start, adj[&start][0]);
            while cur != start {
                lp.push(cur);
                seen.insert(cur, true);
                let nb = &adj[&cur];
                let next = if nb[0] == prev { nb[1] } else { nb[0] };
                prev = cur;
                cur = next;
            }
            loops.push(lp);
        }
        Some(loops)
    }

    /// The triangle containing the point p and p's barycentric coordinates in it, or `None`
    /// when p lies outside (a tolerance of 1e−12 in barycentric units admits boundary points).
    pub fn locate(&self, p: DVec2) -> Option<(usize, Bary)> {
        let mut best: Option<(usize, Bary, f64)> = None;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.triangles[t].map(|v| self.points[v]);
            let area = (b - a).perp_dot(c - a);
            if area == 0.0 {
                continue;
            }
            let u = (b - p).perp_dot(c - p) / area;
            let v = (c - p).perp_dot(a - p) / area;
            let bc = Bary::new(u, v, 1.0 - u - v);
            let m = bc.min_element();
            if best.as_ref().is_none_or(|x| m > x.2) {
                best = Some((t, bc, m));
            }
        }
        best.filter(|x| x.2 >= -1e-12).map(|x| (x.0, x.1))
    }
}

/// The nearest f64 of a rational.
pub fn rational_f64(q: &BigRational) -> f64 {
    use num_traits::ToPrimitive;
    q.to_f64().unwrap_or(f64::NAN)
}

/// Delaunay triangles of a point set (vertex index triples, counter-clockwise) via `spade`:
/// the shared helper of every module that needs a triangulation it was not given. An error for
/// non-finite or coinciding points, and when all points are collinear.
pub fn delaunay_triangles(points: &[DVec2]) -> Result<Vec<[usize; 3]>> {
    use spade::{DelaunayTriangulation, Point2, Triangulation as _};
    let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    let mut map: Vec<usize> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        if !p.is_finite() {
            return Err(Error::NonFinite(format!("point {i} ({p})")));
        }
        let before = dt.num_vertices();
        let h = dt.insert(Point2::new(p.x, p.y)).map_err(|e| {
            Error::Invalid(format!("point {i} ({p}) cannot be triangulated: {e:?}"))
        })?;
        if dt.num_vertices() == before {
            return Err(Error::Degenerate(format!(
                "points {} and {i} coincide",
                map[h.index()]
            )));
        }
        debug_assert_eq!(h.index(), map.len());
        map.push(i);
    }
    let tris: Vec<[usize; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| map[v.fix().index()]))
        .collect();
    if tris.is_empty() {
        return Err(Error::Degenerate(format!(
            "the {} points are collinear (or fewer than three): no triangle",
            points.len()
        )));
    }
    Ok(tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_with_centre() -> (Vec<DVec2>, Vec<[usize; 3]>) {
        let pts = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.5, 0.5),
        ];
        let tris = vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
        (pts, tris)
    }

    #[test]
    fn topology_of_a_star() {
        let (p, t) = square_with_centre();
        let m = Triangulation::new(p, t).unwrap();
        assert_eq!(m.edges().len(), 8);
        assert_eq!(m.edges().iter().filter(|e| e.is_interior()).count(), 4);
        assert_eq!(m.interior_vertices(), vec![4]);
        assert_eq!(m.boundary_vertices(), vec![0, 1, 2, 3]);
        assert_eq!(m.boundary_loops().unwrap().len(), 1);
        assert_eq!(m.components(), 1);
        assert_eq!(m.neighbour(0, 0), Some(1)); // across 1-4
        assert_eq!(m.neighbour(0, 2), None); // 0-1 is on the boundary
        let (t, b) = m.locate(DVec2::new(0.5, 0.1)).unwrap();
        assert_eq!(t, 0);
        assert!((m.domain(t).unwrap().cartesian(b) - DVec2::new(0.5, 0.1)).length() < 1e-15);
        assert!(m.locate(DVec2::new(2.0, 0.0)).is_none());
        assert!(m.locate(DVec2::new(1.0, 0.5)).is_some());
    }

    #[test]
    fn invalid_triangulations_are_typed_errors() {
        let (p, _) = square_with_centre();
        let e = Triangulation::new(p.clone(), vec![[0, 1, 9]]).unwrap_err();
        assert!(e.to_string().contains("vertex index 9"), "{e}");
        let e = Triangulation::new(p.clone(), vec![[0, 4, 2]]).unwrap_err();
        assert!(matches!(e, Error::Degenerate(_)), "{e}");
        let e = Triangulation::new(p.clone(), vec![[0, 1, 2], [0, 1, 3]]).unwrap_err();
        assert!(e.to_string().contains("overlap"), "{e}");
        let e = Triangulation::new(p.clone(), vec![[0, 1, 2], [0, 2, 3], [0, 1, 4]]).unwrap_err();
        assert!(e.to_string().contains("overlap"), "{e}");
        // Vertex 4 (the centre) on the diagonal 0-2 of the two halves: a hanging vertex.
        let e = Triangulation::new(p.clone(), vec![[0, 1, 2], [0, 2, 3], [0, 4, 3]]).unwrap_err();
        assert!(
            e.to_string().contains("overlap") || e.to_string().contains("hanging"),
            "{e}"
        );
        let e = Triangulation::new(p.clone(), vec![[0, 1, 2], [4, 3, 0]]).unwrap_err();
        assert!(e.to_string().contains("hanging"), "{e}");
        let e = Triangulation::new(p.clone(), vec![]).unwrap_err();
        assert!(matches!(e, Error::Invalid(_)));
        let mut q = p.clone();
        q.push(DVec2::new(1.0, 1.0));
        let e = Triangulation::new(q, vec![[0, 1, 2], [0, 5, 3]]).unwrap_err();
        assert!(e.to_string().contains("coincide"), "{e}");
        // A fan of three triangles around one edge.
        let p3 = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.5, 1.0),
            DVec2::new(0.5, -1.0),
            DVec2::new(0.5, 2.0),
        ];
        let e = Triangulation::new(p3, vec![[0, 1, 2], [0, 1, 3], [1, 0, 4]]).unwrap_err();
        assert!(
            e.to_string().contains("more than two") || e.to_string().contains("overlap"),
            "{e}"
        );
    }

    #[test]
    fn exact_predicates_see_exact_collinearity() {
        let r = |a: i64, b: i64| BigRational::new(a.into(), b.into());
        // (0,0), (1/3, 1/3), (2/3, 2/3) are collinear exactly but not in f64 necessarily.
        let pts = vec![[r(0, 1), r(0, 1)], [r(1, 3), r(1, 3)], [r(2, 3), r(2, 3)]];
        assert!(Triangulation::new_exact(pts, vec![[0, 1, 2]]).is_err());
        assert_eq!(
            orient_sign(DVec2::ZERO, DVec2::new(0.1, 0.1), DVec2::new(0.3, 0.3)),
            orient_sign_exact(
                &[exact_of(0.0), exact_of(0.0)],
                &[exact_of(0.1), exact_of(0.1)],
                &[exact_of(0.3), exact_of(0.3)]
            )
        );
    }

    #[test]
    fn delaunay_of_a_grid() {
        let mut pts = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                pts.push(DVec2::new(
                    i as f64 + 0.01 * j as f64,
                    j as f64 + 0.013 * i as f64,
                ));
            }
        }
        let m = Triangulation::delaunay(pts.clone()).unwrap();
        // Euler's formula for a triangulated convex hull: T = 2V − b − 2.
        let b = m.boundary_vertices().len();
        assert_eq!(m.triangles().len(), 2 * pts.len() - b - 2);
        for t in m.triangles() {
            assert_eq!(orient_sign(pts[t[0]], pts[t[1]], pts[t[2]]), 1);
        }
        // The same triangles pass the full validation.
        assert!(Triangulation::new(pts.clone(), m.triangles().to_vec()).is_ok());
        let mut dup = pts.clone();
        dup.push(pts[3]);
        assert!(
            delaunay_triangles(&dup)
                .unwrap_err()
                .to_string()
                .contains("coincide")
        );
        let line = vec![DVec2::ZERO, DVec2::X, DVec2::X * 2.0];
        assert!(delaunay_triangles(&line).is_err());
    }
}
