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
//! [`Triangulation::delaunay`] triangulates a point set with the `spade` crate and removes the
//! hull slivers that points collinear only up to rounding produce ([`delaunay_triangles`]:
//! every point stays a vertex, every triangle's smallest altitude exceeds
//! [`SLIVER_TOLERANCE`] times the largest coordinate), as Qhull merges such facets by default.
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
    /// The vertex of `triangle` (one of the edge's triangles) that is not on the edge.
    pub fn opposite(&self, triangle: &[usize; 3]) -> usize {
        triangle
            .iter()
            .copied()
            .find(|&v| v != self.a && v != self.b)
            .unwrap_or(0)
    }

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

    /// The Delaunay triangulation of `points` (via `spade`) without rounding slivers, as
    /// [`delaunay_triangles`] documents; an error for non-finite or coinciding points, and
    /// when all points are collinear, exactly or up to rounding (no triangle).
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

    /// The neighbours of every vertex along the edges, in edge order (each edge a-b puts b
    /// in a's list and a in b's).
    pub fn adjacency(&self) -> Vec<Vec<usize>> {
        let mut adj = vec![Vec::new(); self.points.len()];
        for e in &self.edges {
            adj[e.a].push(e.b);
            adj[e.b].push(e.a);
        }
        adj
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

/// The relative altitude below which [`delaunay_triangles`] counts a triangle as a rounding
/// sliver: τ = 256ε = 2⁻⁴⁴ ≈ 5.7·10⁻¹⁴, applied as `h ≤ τ·M` with h the triangle's smallest
/// altitude and M the largest coordinate magnitude of the point set.
pub const SLIVER_TOLERANCE: f64 = 256.0 * f64::EPSILON;

/// The smallest altitude 2A/L_max of the triangle (a, b, c) (0 for coinciding vertices).
fn smallest_altitude(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let twice_area = (b - a).perp_dot(c - a).abs();
    let longest = (b - a).length().max((c - b).length()).max((a - c).length());
    if longest > 0.0 {
        twice_area / longest
    } else {
        0.0
    }
}

/// Delaunay triangles of a point set (vertex index triples, counter-clockwise) via `spade`:
/// shared by every module that needs a triangulation it was not given.
///
/// `spade` decides its predicates exactly, so points that are collinear only up to rounding
/// (four hull points at y = 0.1 ± 3·10⁻¹⁶, say) yield hull triangles of area ~10⁻¹⁶ that no
/// interpolation scheme can use. Like Qhull's default merging of such facets, these slivers
/// are removed: a triangle whose smallest altitude h = 2A/L_max is at most
/// [`SLIVER_TOLERANCE`]·M (M = max |coordinate| over the points, so h is within a few
/// hundred units of rounding of the coordinates) is peeled off the boundary, one at a time,
/// when it has exactly one boundary edge and its third vertex is interior (so the boundary
/// stays one manifold curve and no vertex loses its last triangle); a peeled triangle can
/// expose the next sliver. The union is then no longer exactly convex (it misses regions of
/// width ≤ τ·M along the hull).
///
/// Guarantees of a successful result: **every input point is a vertex** (no point is ever
/// dropped), every triangle is counter-clockwise with smallest altitude h > τ·M, hence
/// 2A/L_max² > τ/(2√2) ≈ 2·10⁻¹⁴ (the diameter is at most 2√2·M), and the triangles form a
/// valid triangulation ([`Triangulation::new`] accepts them). Errors: non-finite or
/// coinciding points; all points collinear, exactly or up to rounding; and a sliver that
/// cannot be peeled (inside the point set, or two points within τ·M of each other), named by
/// its vertices.
pub fn delaunay_triangles(points: &[DVec2]) -> Result<Vec<[usize; 3]>> {
    let scaled = scaled_to_unit(points)?;
    peel_slivers(&scaled, spade_triangles(points, &scaled)?)
}

/// The points times 2^−e, e = ⌈log₂ M⌉ (M = max |coordinate|), so that the largest magnitude
/// lies in [½, 1]: exact (below the subnormal range) and harmless to every predicate and to the
/// relative sliver test, while areas and lengths neither overflow nor underflow. An error for
/// non-finite points.
fn scaled_to_unit(points: &[DVec2]) -> Result<Vec<DVec2>> {
    for (i, p) in points.iter().enumerate() {
        if !p.is_finite() {
            return Err(Error::NonFinite(format!("point {i} ({p})")));
        }
    }
    let scale = points
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0f64, f64::max);
    let e = if scale > 0.0 {
        scale.log2().ceil() as i32
    } else {
        0
    };
    // Applied in two halves so that neither factor overflows.
    let (s1, s2) = (2f64.powi(-(e / 2)), 2f64.powi(-(e - e / 2)));
    Ok(points.iter().map(|p| *p * s1 * s2).collect())
}

/// The exact Delaunay triangles of `spade`, slivers included. `spade` accepts coordinates of
/// magnitude 0 or within [2⁻¹⁴², 2²⁰¹]: the points are first scaled by a power of two (exact,
/// and Delaunay triangulations are invariant under scaling) so that the largest magnitude lies
/// in [½, 1), and a scaled coordinate below 2⁻¹⁴² is then set to 0 (a move far below the
/// rounding tolerance of [`delaunay_triangles`]).
fn spade_triangles(points: &[DVec2], scaled: &[DVec2]) -> Result<Vec<[usize; 3]>> {
    use spade::{DelaunayTriangulation, MIN_ALLOWED_VALUE, Point2, Triangulation as _};
    let fit = |x: f64| if x.abs() < MIN_ALLOWED_VALUE { 0.0 } else { x };
    let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    let mut map: Vec<usize> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let before = dt.num_vertices();
        let q = scaled[i];
        let h = dt.insert(Point2::new(fit(q.x), fit(q.y))).map_err(|e| {
            Error::Invalid(format!("point {i} ({p}) cannot be triangulated: {e:?}"))
        })?;
        if dt.num_vertices() == before {
            let j = map[h.index()];
            return Err(Error::Degenerate(if points[j] == *p {
                format!("points {j} and {i} coincide")
            } else {
                format!(
                    "points {j} and {i} coincide up to 2^-142 times the largest coordinate \
                     ({} and {p})",
                    points[j]
                )
            }));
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

/// Removes the rounding slivers of a Delaunay triangulation from its boundary (see
/// [`delaunay_triangles`]).
fn peel_slivers(points: &[DVec2], tris: Vec<[usize; 3]>) -> Result<Vec<[usize; 3]>> {
    let scale = points
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0f64, f64::max);
    let tol = SLIVER_TOLERANCE * scale;
    let altitude = |t: &[usize; 3]| smallest_altitude(points[t[0]], points[t[1]], points[t[2]]);
    let sliver: Vec<bool> = tris.iter().map(|t| altitude(t) <= tol).collect();
    if !sliver.iter().any(|&s| s) {
        return Ok(tris);
    }
    if sliver.iter().all(|&s| s) {
        return Err(Error::Degenerate(format!(
            "the {} points are collinear up to rounding: every Delaunay triangle has an \
             altitude of at most {SLIVER_TOLERANCE:.1e} times the largest coordinate",
            points.len()
        )));
    }
    let key = |p: usize, q: usize| (p.min(q), p.max(q));
    let edge = |t: &[usize; 3], m: usize| key(t[(m + 1) % 3], t[(m + 2) % 3]);
    // Triangles per edge (one or two) and boundary edges per vertex.
    let mut on_edge: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (t, tri) in tris.iter().enumerate() {
        for m in 0..3 {
            on_edge.entry(edge(tri, m)).or_default().push(t);
        }
    }
    let mut boundary_edges = vec![0usize; points.len()];
    for (&(a, b), ts) in &on_edge {
        if ts.len() == 1 {
            boundary_edges[a] += 1;
            boundary_edges[b] += 1;
        }
    }
    let mut alive = vec![true; tris.len()];
    let mut queue: Vec<usize> = (0..tris.len()).filter(|&t| sliver[t]).collect();
    while let Some(t) = queue.pop() {
        if !alive[t] {
            continue;
        }
        let tri = tris[t];
        let open: Vec<usize> = (0..3)
            .filter(|&m| on_edge.get(&edge(&tri, m)).is_some_and(|ts| ts.len() == 1))
            .collect();
        // Exactly one boundary edge, opposite an interior vertex.
        if open.len() != 1 || boundary_edges[tri[open[0]]] > 0 {
            continue;
        }
        alive[t] = false;
        let (a, b) = edge(&tri, open[0]);
        on_edge.remove(&(a, b));
        boundary_edges[a] -= 1;
        boundary_edges[b] -= 1;
        for m in (0..3).filter(|&m| m != open[0]) {
            let e = edge(&tri, m);
            boundary_edges[e.0] += 1;
            boundary_edges[e.1] += 1;
            if let Some(ts) = on_edge.get_mut(&e) {
                ts.retain(|&u| u != t);
                // The neighbour across a newly exposed edge may be the next sliver.
                if let Some(&u) = ts.first()
                    && sliver[u]
                {
                    queue.push(u);
                }
            }
        }
    }
    if let Some(t) = (0..tris.len()).find(|&t| alive[t] && sliver[t]) {
        let [a, b, c] = tris[t];
        return Err(Error::Degenerate(format!(
            "the Delaunay triangle [{a}, {b}, {c}] has an altitude of {:.1e} times the largest \
             coordinate, at most the rounding tolerance {SLIVER_TOLERANCE:.1e}, and cannot be \
             removed without losing a point: points {a}, {b} and {c} are collinear up to \
             rounding (or two of them nearly coincide)",
            altitude(&tris[t]) / scale
        )));
    }
    Ok(tris
        .into_iter()
        .zip(alive)
        .filter_map(|(t, a)| a.then_some(t))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangle::clough_tocher::c1::EdgeRule;
    use crate::triangle::clough_tocher::{CloughTocher, GradientMethod, Scheme};
    use proptest::prelude::*;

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

    /// Checks the guarantees of [`delaunay_triangles`] independently of it: every point a
    /// vertex, every triangle counter-clockwise (exact predicate) with smallest altitude above
    /// τ·M, and the full validation of [`Triangulation::new`] (no overlaps, no hanging
    /// vertices).
    pub(crate) fn assert_valid_delaunay(points: &[DVec2], tris: &[[usize; 3]]) {
        Triangulation::new(points.to_vec(), tris.to_vec()).unwrap_or_else(|e| panic!("{e}"));
        // Areas of tiny or huge points under- or overflow: measure them scaled by 2^-k.
        let m = points
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        let half = 2f64.powi(-(m.log2() as i32) / 2);
        let points: Vec<DVec2> = points.iter().map(|p| *p * half * half).collect();
        let m = m * half * half;
        let mut used = vec![false; points.len()];
        for t in tris {
            let [a, b, c] = t.map(|v| points[v]);
            assert_eq!(
                orient_sign(a, b, c),
                1,
                "triangle {t:?} is not counter-clockwise"
            );
            let l = (b - a).length().max((c - b).length()).max((a - c).length());
            let h = (b - a).perp_dot(c - a) / l;
            assert!(h > SLIVER_TOLERANCE * m, "triangle {t:?}: altitude {h:e}");
            // The relative area bound stated in the documentation.
            assert!(h / l > SLIVER_TOLERANCE / 8f64.sqrt(), "triangle {t:?}");
            for &v in t {
                used[v] = true;
            }
        }
        assert!(used.iter().all(|&u| u), "a point was dropped: {used:?}");
    }

    /// Whether some raw Delaunay triangle is a rounding sliver.
    fn has_raw_sliver(points: &[DVec2]) -> bool {
        let s = scaled_to_unit(points).unwrap();
        let m = s
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        spade_triangles(points, &s)
            .unwrap()
            .iter()
            .any(|t| smallest_altitude(s[t[0]], s[t[1]], s[t[2]]) <= SLIVER_TOLERANCE * m)
    }

    #[test]
    fn nearly_collinear_hull_points_leave_no_sliver() {
        // Four hull points at y = 0.1 ± 3·10⁻¹⁶ under three points above.
        let pts = vec![
            DVec2::new(0.0, 0.1 + 3e-16),
            DVec2::new(0.3, 0.1 - 3e-16),
            DVec2::new(0.7, 0.1 + 3e-16),
            DVec2::new(1.0, 0.1 - 3e-16),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.5, 0.8),
            DVec2::new(1.0, 1.0),
        ];
        assert!(
            has_raw_sliver(&pts),
            "the input no longer exercises the peeling"
        );
        let tris = delaunay_triangles(&pts).unwrap();
        assert_valid_delaunay(&pts, &tris);
        // matplotlib's test_delaunay_robust points: all 7, and the first 6.
        let mpl = [
            DVec2::new(0.8660254037844384, -0.5000000000000004),
            DVec2::new(0.7577722283113836, -0.5000000000000004),
            DVec2::new(0.6495190528383288, -0.5000000000000003),
            DVec2::new(0.5412658773652739, -0.5000000000000003),
            DVec2::new(0.811898816047911, -0.40625000000000044),
            DVec2::new(0.7036456405748561, -0.4062500000000004),
            DVec2::new(0.5953924651018013, -0.40625000000000033),
        ];
        for n in [7, 6] {
            let p = &mpl[..n];
            assert!(has_raw_sliver(p), "{n} points");
            let tris = delaunay_triangles(p).unwrap();
            assert_valid_delaunay(p, &tris);
            // Two rows of 4 and n − 4 points: a strip of 2 + (n − 4) − 2 + ... triangles,
            // V − 2 = n − 2 for a triangulated strip whose vertices all lie on its boundary.
            assert_eq!(tris.len(), n - 2, "{n} points: {tris:?}");
        }
        // With the rows at y = −0.5 and y = −0.40625 exactly nothing is peeled.
        let exact: Vec<DVec2> = mpl
            .iter()
            .map(|p| DVec2::new(p.x, if p.y < -0.45 { -0.5 } else { -0.40625 }))
            .collect();
        assert!(!has_raw_sliver(&exact));
        let tris = delaunay_triangles(&exact).unwrap();
        assert_valid_delaunay(&exact, &tris);
        assert_eq!(tris.len(), 5);
    }

    #[test]
    fn tiny_and_huge_coordinates_triangulate() {
        // spade refuses magnitudes outside [2^-142, 2^201] (other than 0).
        for s in [1e-300, 1e-100, 1.0, 1e100, 1e300] {
            let mut pts: Vec<DVec2> = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.3, 0.6]]
                .iter()
                .map(|&[x, y]| DVec2::new(x, y) * s)
                .collect();
            pts[0].x = f64::from_bits(1); // the smallest subnormal, 5e-324
            let tris = delaunay_triangles(&pts).unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
            assert_valid_delaunay(&pts, &tris);
            assert_eq!(tris.len(), 4, "scale {s:e}");
        }
        // Points closer than 2^-142 of the largest coordinate are refused by name.
        let pts = [DVec2::ZERO, DVec2::new(1e-300, 0.0), DVec2::X, DVec2::Y];
        let e = delaunay_triangles(&pts).unwrap_err();
        assert!(
            e.to_string().contains("points 0 and 1 coincide up to"),
            "{e}"
        );
    }

    #[test]
    fn points_collinear_up_to_rounding_are_an_error() {
        let pts: Vec<DVec2> = (0..5)
            .map(|i| {
                DVec2::new(
                    0.1 * i as f64,
                    if i % 2 == 0 { 0.3f64.next_up() } else { 0.3 },
                )
            })
            .collect();
        let e = delaunay_triangles(&pts).unwrap_err();
        assert!(
            matches!(e, Error::Degenerate(_)) && e.to_string().contains("collinear up to rounding"),
            "{e}"
        );
    }

    /// Moves x by `d` units in the last place.
    fn ulps(mut x: f64, d: i32) -> f64 {
        for _ in 0..d.unsigned_abs() {
            x = if d > 0 { x.next_up() } else { x.next_down() };
        }
        x
    }

    /// A random subset of a k × k grid (spacing `step`, offset `origin`; many collinear
    /// subsets), every coordinate then moved by up to 4 ulps; with the grid indices.
    fn snapped_points() -> impl Strategy<Value = (Vec<DVec2>, Vec<(i64, i64)>)> {
        (
            2i64..7,
            prop::sample::select(vec![1.0, 0.1, 1e-3, 1e3]),
            prop::sample::select(vec![0.0, 0.5, -3.0, 100.0]),
            prop::collection::vec((0i64..49, -4i32..=4, -4i32..=4), 3..40),
        )
            .prop_map(|(k, step, origin, picks)| {
                let mut seen = std::collections::BTreeSet::new();
                let mut pts = Vec::new();
                let mut idx = Vec::new();
                for (c, dx, dy) in picks {
                    let (i, j) = (c % k, (c / k) % k);
                    if seen.insert((i, j)) {
                        let x = origin + step * i as f64;
                        let y = origin - 0.5 * step + step * j as f64;
                        pts.push(DVec2::new(ulps(x, dx), ulps(y, dy)));
                        idx.push((i, j));
                    }
                }
                (pts, idx)
            })
    }

    /// Whether grid points are collinear, decided exactly on their integer indices.
    fn grid_collinear(idx: &[(i64, i64)]) -> bool {
        let (a, b) = (idx[0], idx[1]);
        idx.iter()
            .all(|c| (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0) == 0)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Every result is a valid triangulation, and every Clough–Tocher interpolant of
        /// values at its points reproduces them there. (About half of the cases have raw
        /// `spade` slivers to peel, counted when this test was written.)
        #[test]
        fn perturbed_grid_points_triangulate_and_interpolate((pts, idx) in snapped_points()) {
            prop_assume!(pts.len() >= 3);
            let result = delaunay_triangles(&pts);
            if grid_collinear(&idx) {
                prop_assert!(result.is_err(), "collinear grid points gave {result:?}");
                return Ok(());
            }
            let tris = match result {
                Ok(t) => t,
                Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
            };
            assert_valid_delaunay(&pts, &tris);
            let tri = Triangulation::delaunay(pts.clone()).unwrap();
            prop_assert_eq!(tri.triangles(), &tris[..]);
            // Values from the grid indices: independent of the spacing and offset.
            let values: Vec<f64> = idx
                .iter()
                .map(|&(i, j)| (0.7 * i as f64).sin() + (1.3 * j as f64).cos() + 0.1 * (i * j) as f64)
                .collect();
            for (scheme, method) in [
                (Scheme::C1(EdgeRule::CentroidLinear), GradientMethod::Global),
                (Scheme::C1(EdgeRule::NormalLinear), GradientMethod::Local),
                (Scheme::C2, GradientMethod::Global),
            ] {
                let (ct, _) = CloughTocher::from_values(&tri, &values, None, scheme, method)
                    .map_err(|e| TestCaseError::fail(format!("{scheme:?}: {e}")))?;
                for (p, v) in pts.iter().zip(&values) {
                    let got = ct.value(*p);
                    prop_assert!(
                        got.is_some_and(|g| (g - v).abs() < 1e-9 * (1.0 + v.abs())),
                        "{scheme:?} at {p}: {got:?} vs {v}"
                    );
                }
            }
        }
    }
}
