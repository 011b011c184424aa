//! Piecewise polynomials over a triangulation and the dimension of C^r spline spaces
//! (Farin 1980 §III.2 and §V: ρ(n, r), eq. (44), Theorems 6, 7, 11, Corollaries 8, 12).
//!
//! # The space
//! A spline of degree n over a [`Triangulation`] is one Bézier triangle per triangle. C⁰
//! continuity identifies the ordinates on shared edges, so a continuous spline is a vector of
//! *global ordinates* ([`SplineSpace::ordinate_count`]: one per vertex, n − 1 per edge,
//! (n−1)(n−2)/2 per triangle; [`SplineSpace::triangle_ordinates`] maps each triangle's local
//! ordinates, in the fixed order, to global ones). C^r continuity across each interior edge
//! adds, by Theorem 5 ([`super::join`]), for k = 1, …, r and i + j = n − k the linear condition
//!
//! `c_{i,j,k} − Σ_{|λ|=k} B^k_λ(u0) b_{(i,j,0)+λ} = 0`
//!
//! with the two triangles written as (a, b, c) and (a, b, d) over the shared edge ab and u0 the
//! barycentric coordinates of d with respect to (a, b, c). All conditions of all interior edges
//! form one sparse system; the space S_n^r is its kernel.
//!
//! * [`SplineSpace::analyze`]: the **exact** rank of the system ([`super::exact`], rational
//!   arithmetic on the exact vertex coordinates — a float is taken as the rational it is), the
//!   dimension, and a minimal determining set (global ordinates that can be chosen freely; the
//!   first triangle's ordinates come first).
//! * [`SplineSpace::projector`]: the least-change projection of arbitrary ordinates onto the
//!   space in f64 (what the editor calls while the user drags an ordinate), optionally keeping
//!   some ordinates fixed.
//!
//! # Farin's counts and the truth
//! With k̄ = k(k+1)/2 (footnote to Theorem 6), Farin's dimension of τ_n^r, the C^r splines on
//! the Clough–Tocher split of one triangle, is `dim τ_n^r = (n+1)‾ + ρ(n, r)` (eq. (44)), and
//! for a simply connected triangulation with i interior and b boundary vertices Theorem 11
//! claims `dim = (n+1)‾ + i·ρ(n,r) + (b−3)·(n−r)‾` (eq. (48)); with one hole, Corollary 12 has
//! (i+1)·ρ (eq. (49)).
//!
//! * **Printed Theorem 6 (our reading)** — the OCR shows `ρ = n²/(r−1) + (n−2r)(n−r)` for
//!   1 ≤ r ≤ (n−1)/2, `1/(n−r−1)` for n/2 ≤ r ≤ n and 0 for r = n. Reading the fraction bars as
//!   Farin's overlines gives [`rho_printed`]: `ρ = (r−1)‾ + (n−2r)(n−r)` for 2r + 1 ≤ n,
//!   `(n−r−1)‾` for 2r ≥ n, r < n, and 0 for r = n. It matches the anchors ρ(3,1) = 2,
//!   dim τ_3^1 = 12, dim τ_6^2 = 37 and Theorem 7.
//! * **Correct closed form** ([`rho`], [`dim_clough_tocher`]) — the Clough–Tocher split is a
//!   cell with one interior vertex of three edges with three distinct slopes, for which
//!   Schumaker's formula is exact:
//!   `dim τ_n^r = (r+2 choose 2) + 3·(n−r+1 choose 2) + Σ_{j=1}^{n−r} (r+1−2j)₊`,
//!   so `ρ(n,r) = dim τ_n^r − (n+1)‾`; for 2r + 1 ≤ n this is `(n−2r)(n−r) + ⌊r²/4⌋`.
//!   The tests prove it by exact rank for every n ≤ 10 and r ≤ n. For 1 ≤ r ≤ n ≤ 10 the
//!   printed reading agrees with it exactly when r ≤ 2 or r ≥ n − 1, and is too large in the
//!   21 other cases (e.g. (n, r) = (5, 3): 22 instead of 21); [`ct_table`] lists every case.
//! * **Lower bound** ([`schumaker_lower_bound`], Schumaker 1979):
//!   `dim S_n^r ≥ (n+2 choose 2) + (n−r+1 choose 2)·E_I − [(n+2 choose 2) −
//!   (r+2 choose 2)]·V_I + Σ_v σ_v` with `σ_v = Σ_{j=1}^{n−r} (r + j + 1 − j·e_v)₊`, E_I / V_I the interior edges /
//!   vertices and e_v the number of distinct edge slopes at v (simply connected triangulations).
//! * **Where Theorem 11 fails** — it is the lower bound with every interior vertex counted
//!   as if it had three slopes (σ_v = Σ_j (r+1−2j)₊). A vertex with two slopes (the star of
//!   four triangles with both diagonals of a convex quadrilateral, which Farin excludes)
//!   has a larger σ, and the true dimension is larger; a vertex with four or more slopes has a
//!   smaller σ when r ≥ 2, and Theorem 11 then *overcounts* (e.g. S_5^2 on a star of five
//!   triangles: 36, not 37); at special positions (Morgan–Scott, n = 2, r = 1) the exact rank
//!   exceeds both. [`DimensionReport`] shows all these numbers beside the exact dimension.

use super::exact::Echelon;
use super::mesh::Triangulation;
use super::{TrianglePatch, index, multi_indices, ordinate_count};
use crate::bernstein::check_degree;
use crate::point::Point;
use crate::{Error, Result};
use glam::DVec2;
use num_rational::BigRational;
use num_traits::{FromPrimitive, Num};
use std::ops::Neg;

/// (n choose 2) for small integers, as i64 (0 for n < 2).
fn c2(n: i64) -> i64 {
    if n < 2 { 0 } else { n * (n - 1) / 2 }
}

/// Farin's k̄ = k(k+1)/2 (0 for k ≤ 0).
pub fn bar(k: i64) -> i64 {
    if k <= 0 { 0 } else { k * (k + 1) / 2 }
}

/// The correct dimension of τ_n^r, the C^r splines of degree n on the Clough–Tocher split of a
/// triangle: `(r+2 choose 2) + 3·(n−r+1 choose 2) + Σ_{j=1}^{n−r} (r+1−2j)₊` (r ≤ n).
pub fn dim_clough_tocher(n: usize, r: usize) -> i64 {
    let (n, r) = (n as i64, r.min(n) as i64);
    c2(r + 2) + 3 * c2(n - r + 1) + (1..=n - r).map(|j| (r + 1 - 2 * j).max(0)).sum::<i64>()
}

/// The correct ρ(n, r) = dim τ_n^r − (n+1)‾ (eq. (44) read as the definition of ρ).
pub fn rho(n: usize, r: usize) -> i64 {
    dim_clough_tocher(n, r) - bar(n as i64 + 1)
}

/// Our reading of the printed Theorem 6 (eq. (43)); `None` for r = 0 or r > n, outside its
/// stated range 1 ≤ r ≤ n.
pub fn rho_printed(n: usize, r: usize) -> Option<i64> {
    if r == 0 || r > n {
        return None;
    }
    let (n, r) = (n as i64, r as i64);
    Some(if r == n {
        0
    } else if 2 * r < n {
        bar(r - 1) + (n - 2 * r) * (n - r)
    } else {
        bar(n - r - 1)
    })
}

/// Farin's Theorem 11 (eq. (48)): (n+1)‾ + i·ρ + (b−3)·(n−r)‾ for a given ρ.
pub fn theorem11(n: usize, r: usize, i: usize, b: usize, rho: i64) -> i64 {
    bar(n as i64 + 1) + i as i64 * rho + (b as i64 - 3) * bar(n as i64 - r as i64)
}

/// Farin's Corollary 12 (eq. (49), one hole): (n+1)‾ + (i+1)·ρ + (b−3)·(n−r)‾.
pub fn corollary12(n: usize, r: usize, i: usize, b: usize, rho: i64) -> i64 {
    bar(n as i64 + 1) + (i as i64 + 1) * rho + (b as i64 - 3) * bar(n as i64 - r as i64)
}

/// Schumaker's σ_v = Σ_{j=1}^{n−r} (r + j + 1 − j·e)₊ for an interior vertex with e distinct
/// edge slopes.
pub fn schumaker_sigma(n: usize, r: usize, slopes: usize) -> i64 {
    let (n, r, e) = (n as i64, r as i64, slopes as i64);
    (1..=n - r).map(|j| (r + j + 1 - j * e).max(0)).sum()
}

/// Schumaker's (1979) lower bound of dim S_n^r over a simply connected `mesh` (see the module
/// documentation; the formula is evaluated for any mesh, but it bounds the dimension only for
/// simply connected ones).
pub fn schumaker_lower_bound(mesh: &Triangulation, n: usize, r: usize) -> i64 {
    let t = Topology::of(mesh);
    let (ni, ri) = (n as i64, r.min(n) as i64);
    c2(ni + 2) + c2(ni - ri + 1) * t.interior_edges as i64
        - (c2(ni + 2) - c2(ri + 2)) * t.interior_vertices.len() as i64
        + t.slopes
            .iter()
            .map(|&e| schumaker_sigma(n, r.min(n), e))
            .sum::<i64>()
}

/// The counts of a triangulation that Farin's and Schumaker's formulas use.
#[derive(Debug, Clone, PartialEq)]
pub struct Topology {
    /// Triangles.
    pub triangles: usize,
    /// Vertices used by some triangle.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Edges shared by two triangles (E_I).
    pub interior_edges: usize,
    /// Interior vertices (Farin's i, Schumaker's V_I), by index.
    pub interior_vertices: Vec<usize>,
    /// Boundary vertices (Farin's b).
    pub boundary_vertices: usize,
    /// Number of distinct edge slopes at each interior vertex (same order).
    pub slopes: Vec<usize>,
    /// Connected components.
    pub components: usize,
    /// Boundary loops (`None` when the boundary is not a union of simple loops).
    pub boundary_loops: Option<usize>,
    /// Interior vertices whose star is a convex quadrilateral with both diagonals (four edges,
    /// two slopes): excluded by Farin's Theorem 11.
    pub excluded_vertices: Vec<usize>,
}

impl Topology {
    /// The counts of `mesh` (slopes decided with exact predicates).
    pub fn of(mesh: &Triangulation) -> Topology {
        let interior_vertices = mesh.interior_vertices();
        let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); mesh.points().len()];
        for e in mesh.edges() {
            nbrs[e.a].push(e.b);
            nbrs[e.b].push(e.a);
        }
        let mut slopes = Vec::with_capacity(interior_vertices.len());
        let mut excluded = Vec::new();
        for &v in &interior_vertices {
            let mut classes: Vec<usize> = Vec::new();
            for &w in &nbrs[v] {
                if !classes.iter().any(|&c| mesh.orient(v, c, w) == 0) {
                    classes.push(w);
                }
            }
            if nbrs[v].len() == 4 && classes.len() == 2 {
                excluded.push(v);
            }
            slopes.push(classes.len());
        }
        Topology {
            triangles: mesh.triangles().len(),
            vertices: interior_vertices.len() + mesh.boundary_vertices().len(),
            edges: mesh.edges().len(),
            interior_edges: mesh.edges().iter().filter(|e| e.is_interior()).count(),
            boundary_vertices: mesh.boundary_vertices().len(),
            interior_vertices,
            slopes,
            components: mesh.components(),
            boundary_loops: mesh.boundary_loops().map(|l| l.len()),
            excluded_vertices: excluded,
        }
    }

    /// Whether the triangulation is connected with one simple boundary loop and Euler
    /// characteristic 1 (simply connected), the setting of Theorem 11.
    pub fn simply_connected(&self) -> bool {
        self.components == 1
            && self.boundary_loops == Some(1)
            && self.vertices as i64 - self.edges as i64 + self.triangles as i64 == 1
    }

    /// Whether the triangulation is connected with exactly one hole (Corollary 12).
    pub fn one_hole(&self) -> bool {
        self.components == 1
            && self.boundary_loops == Some(2)
            && self.vertices as i64 - self.edges as i64 + self.triangles as i64 == 0
    }
}

/// Numbers the exact and the f64 assembly share.
trait Scalar: Num + Clone + Neg<Output = Self> + FromPrimitive {}
impl Scalar for f64 {}
impl Scalar for BigRational {}

/// The largest C^r system whose dimension is computed exactly: at most this many local
/// ordinates, #triangles · (n+1)(n+2)/2 (the unknowns before C⁰ identification; the
/// conditions are fewer).
///
/// The exact rank ([`SplineSpace::analyze`]) is fraction-free Gaussian elimination on big
/// integers that grow with every elimination step, so the cost grows much faster than the
/// system, and most with the smoothness r. Measured with the debug build on a shared 2-core
/// machine (load ≈ 8): the 3-triangle Clough–Tocher split with r = n − 1 takes 1.0 s at n = 20,
/// 6.3 s at n = 30 and 11.8 s at n = 34 (1890 local ordinates); 72 triangles of degree 5
/// (1512) take 4.0 s with r = 4 and 0.08 s with r = 2; 18 triangles of degree 11, r = 9
/// (1404) 9.6 s. Extrapolated, the worst accepted input stays under about a minute. The one
/// home of this limit: `blossom dimension` and the editor's dimension panel both check it
/// with [`check_exact_size`] (through [`SplineSpace::exact_report`]).
pub const MAX_EXACT_ORDINATES: usize = 3_000;

/// Checks, before any work, that the exact dimension of degree-n splines over `triangles`
/// triangles is within [`MAX_EXACT_ORDINATES`]; returns the number of local ordinates
/// #triangles · (n+1)(n+2)/2. A degree above the degree limit is that error
/// ([`check_degree`]); a larger system is [`Error::TooLarge`] naming the triangles, the degree
/// and the size.
pub fn check_exact_size(triangles: usize, n: usize) -> Result<usize> {
    check_degree("spline degree", n)?;
    let local = (n + 1)
        .checked_mul(n + 2)
        .map(|c| c / 2)
        .and_then(|c| c.checked_mul(triangles))
        .unwrap_or(usize::MAX);
    if local > MAX_EXACT_ORDINATES {
        return Err(Error::too_large(
            format!(
                "exact dimension: {triangles} triangle(s) of degree {n} give a C^r system whose \
                 number of local ordinates"
            ),
            local,
            MAX_EXACT_ORDINATES,
        ));
    }
    Ok(local)
}

/// The C^r spline space S_n^r over a triangulation (see the module documentation).
#[derive(Debug, Clone)]
pub struct SplineSpace {
    mesh: Triangulation,
    n: usize,
    r: usize,
    count: usize,
    tri_ids: Vec<Vec<usize>>,
    /// Global ordinates in the order the triangles are met (breadth first from triangle 0).
    discovery: Vec<usize>,
}

/// Exact analysis of a spline space.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Global ordinates (unknowns of the C^r system).
    pub ordinates: usize,
    /// Number of C^r conditions (rows).
    pub conditions: usize,
    /// Exact rank of the conditions.
    pub rank: usize,
    /// dim S_n^r = ordinates − rank.
    pub dimension: usize,
    /// A minimal determining set: global ordinates (increasing in discovery order) whose
    /// values can be chosen freely and determine the spline.
    pub determining_set: Vec<usize>,
    echelon: Echelon,
    col_of: Vec<usize>,
}

impl Analysis {
    /// The exact spline (global ordinates) with the given values on the determining set.
    pub fn spline_from_free(&self, values: &[BigRational]) -> Result<Vec<BigRational>> {
        if values.len() != self.determining_set.len() {
            return Err(Error::count(
                "values on the determining set",
                self.determining_set.len(),
                values.len(),
            ));
        }
        // Free columns in increasing column order are the determining set in decreasing
        // discovery order.
        let len = values.len();
        let by_col: Vec<BigRational> = (0..len).map(|pos| values[len - 1 - pos].clone()).collect();
        let x = self.echelon.kernel_vector(&by_col);
        Ok(self.col_of.iter().map(|&c| x[c].clone()).collect())
    }
}

impl SplineSpace {
    /// The space S_n^r over `mesh`; an error when n = 0, r > n or n exceeds the degree limit.
    pub fn new(mesh: Triangulation, n: usize, r: usize) -> Result<Self> {
        check_degree("spline degree", n)?;
        if n == 0 {
            return Err(Error::Invalid(
                "spline degree 0: the degree must be at least 1".into(),
            ));
        }
        if r > n {
            return Err(Error::Invalid(format!(
                "smoothness r = {r} exceeds the degree n = {n}"
            )));
        }
        // Global ordinates: vertices, then n − 1 per edge, then interiors.
        let np = mesh.points().len();
        let mut vid = vec![usize::MAX; np];
        let mut count = 0;
        for t in mesh.triangles() {
            for &v in t {
                if vid[v] == usize::MAX {
                    vid[v] = count;
                    count += 1;
                }
            }
        }
        let edge_base: Vec<usize> = mesh
            .edges()
            .iter()
            .map(|_| {
                let b = count;
                count += n.saturating_sub(1);
                b
            })
            .collect();
        let inner = if n >= 3 { (n - 1) * (n - 2) / 2 } else { 0 };
        let mut tri_ids = Vec::with_capacity(mesh.triangles().len());
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let tbase = count;
            count += inner;
            let mut ids = Vec::with_capacity(ordinate_count(n));
            let mut interior = 0;
            for [i, j, k] in multi_indices(n) {
                let e = [i, j, k];
                let zeros = e.iter().filter(|&&x| x == 0).count();
                let id = if zeros == 2 {
                    vid[tri[(0..3).find(|&m| e[m] == n).unwrap_or(0)]]
                } else if zeros == 1 {
                    let m = (0..3).find(|&m| e[m] == 0).unwrap_or(0);
                    let edge = mesh.tri_edges()[t][m];
                    let eb = mesh.edges()[edge].b;
                    let pos = (0..3).find(|&q| tri[q] == eb).map(|q| e[q]).unwrap_or(0);
                    edge_base[edge] + pos - 1
                } else {
                    interior += 1;
                    tbase + interior - 1
                };
                ids.push(id);
            }
            tri_ids.push(ids);
        }
        // Discovery order: breadth first over triangles from triangle 0, each component in turn.
        let nt = mesh.triangles().len();
        let mut seen_t = vec![false; nt];
        let mut seen_o = vec![false; count];
        let mut discovery = Vec::with_capacity(count);
        for s in 0..nt {
            if seen_t[s] {
                continue;
            }
            seen_t[s] = true;
            let mut queue = std::collections::VecDeque::from([s]);
            while let Some(t) = queue.pop_front() {
                for &id in &tri_ids[t] {
                    if !seen_o[id] {
                        seen_o[id] = true;
                        discovery.push(id);
                    }
                }
                for m in 0..3 {
                    if let Some(u) = mesh.neighbour(t, m)
                        && !seen_t[u]
                    {
                        seen_t[u] = true;
                        queue.push_back(u);
                    }
                }
            }
        }
        Ok(SplineSpace {
            mesh,
            n,
            r,
            count,
            tri_ids,
            discovery,
        })
    }

    /// The triangulation.
    pub fn mesh(&self) -> &Triangulation {
        &self.mesh
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.n
    }

    /// The smoothness r.
    pub fn smoothness(&self) -> usize {
        self.r
    }

    /// The number of global (C⁰) ordinates.
    pub fn ordinate_count(&self) -> usize {
        self.count
    }

    /// For triangle t: the global ordinate of each local ordinate, in the fixed order.
    pub fn triangle_ordinates(&self, t: usize) -> &[usize] {
        &self.tri_ids[t]
    }

    /// The domain position of each global ordinate ((i·Pa + j·Pb + k·Pc)/n in any triangle
    /// containing it).
    pub fn abscissae(&self) -> Vec<DVec2> {
        let mut out = vec![DVec2::ZERO; self.count];
        let n = self.n as f64;
        for (t, tri) in self.mesh.triangles().iter().enumerate() {
            let p = tri.map(|v| self.mesh.points()[v]);
            for (pos, [i, j, k]) in multi_indices(self.n).into_iter().enumerate() {
                out[self.tri_ids[t][pos]] =
                    (p[0] * i as f64 + p[1] * j as f64 + p[2] * k as f64) / n;
            }
        }
        out
    }

    /// The per-triangle patches (with domains) of the spline with global ordinates `x`.
    pub fn patches<P: Point>(&self, x: &[P]) -> Result<Vec<TrianglePatch<P>>> {
        if x.len() != self.count {
            return Err(Error::count("global ordinates", self.count, x.len()));
        }
        (0..self.mesh.triangles().len())
            .map(|t| {
                let pts = self.tri_ids[t].iter().map(|&id| x[id]).collect();
                TrianglePatch::with_domain(self.n, pts, self.mesh.domain(t)?)
            })
            .collect()
    }

    /// The global ordinates of per-triangle patches; ordinates shared by several triangles are
    /// averaged (the least-squares C⁰ fit).
    pub fn gather<P: Point>(&self, patches: &[TrianglePatch<P>]) -> Result<Vec<P>> {
        if patches.len() != self.tri_ids.len() {
            return Err(Error::count(
                "patches (one per triangle)",
                self.tri_ids.len(),
                patches.len(),
            ));
        }
        let mut sum = vec![P::zero(); self.count];
        let mut cnt = vec![0usize; self.count];
        for (t, p) in patches.iter().enumerate() {
            if p.degree() != self.n {
                return Err(Error::Shape(format!(
                    "patch {t} has degree {}, the space has degree {}",
                    p.degree(),
                    self.n
                )));
            }
            for (pos, &id) in self.tri_ids[t].iter().enumerate() {
                sum[id] = sum[id] + p.points()[pos];
                cnt[id] += 1;
            }
        }
        Ok(sum
            .into_iter()
            .zip(cnt)
            .map(|(s, c)| s * (1.0 / c.max(1) as f64))
            .collect())
    }

    fn conditions<F: Scalar>(&self, coord: impl Fn(usize) -> [F; 2]) -> Vec<Vec<(usize, F)>> {
        let (n, r) = (self.n, self.r);
        let mut rows = Vec::new();
        if r == 0 {
            return rows;
        }
        let area2 = |p: &[F; 2], q: &[F; 2], s: &[F; 2]| {
            (q[0].clone() - p[0].clone()) * (s[1].clone() - p[1].clone())
                - (q[1].clone() - p[1].clone()) * (s[0].clone() - p[0].clone())
        };
        let fact: Vec<F> = (0..=r)
            .scan(F::one(), |acc, k| {
                if k > 0 {
                    *acc = acc.clone() * F::from_usize(k).unwrap_or_else(F::one);
                }
                Some(acc.clone())
            })
            .collect();
        for e in self.mesh.edges() {
            let Some(right) = e.right else { continue };
            let left = e.left;
            let third = |t: usize| {
                self.mesh.triangles()[t]
                    .iter()
                    .copied()
                    .find(|&v| v != e.a && v != e.b)
                    .unwrap_or(0)
            };
            let (c, d) = (third(left), third(right));
            let (pa, pb, pc, pd) = (coord(e.a), coord(e.b), coord(c), coord(d));
            let area = area2(&pa, &pb, &pc);
            let u0 = [
                area2(&pd, &pb, &pc) / area.clone(),
                area2(&pa, &pd, &pc) / area.clone(),
                area2(&pa, &pb, &pd) / area,
            ];
            // Powers u0_m^p, p ≤ r.
            let pw: Vec<Vec<F>> = u0
                .iter()
                .map(|x| {
                    (0..=r)
                        .scan(F::one(), |acc, p| {
                            if p > 0 {
                                *acc = acc.clone() * x.clone();
                            }
                            Some(acc.clone())
                        })
                        .collect()
                })
                .collect();
            // Global id of the ordinate of triangle t with exponents (ea at a, eb at b, ex at
            // its third vertex).
            let gid = |t: usize, ea: usize, eb: usize, ex: usize| {
                let tri = self.mesh.triangles()[t];
                let mut ex3 = [0usize; 3];
                for m in 0..3 {
                    ex3[m] = if tri[m] == e.a {
                        ea
                    } else if tri[m] == e.b {
                        eb
                    } else {
                        ex
                    };
                }
                self.tri_ids[t][index(n, ex3[1], ex3[2])]
            };
            for k in 1..=r {
                for j in 0..=n - k {
                    let i = n - k - j;
                    let mut row: Vec<(usize, F)> = vec![(gid(right, i, j, k), F::one())];
                    for l3 in 0..=k {
                        for l2 in 0..=k - l3 {
                            let l1 = k - l2 - l3;
                            let coef = fact[k].clone()
                                / (fact[l1].clone() * fact[l2].clone() * fact[l3].clone())
                                * pw[0][l1].clone()
                                * pw[1][l2].clone()
                                * pw[2][l3].clone();
                            if !coef.is_zero() {
                                row.push((gid(left, i + l1, j + l2, l3), -coef));
                            }
                        }
                    }
                    rows.push(row);
                }
            }
        }
        rows
    }

    /// The C^r conditions (k = 1..r per interior edge) in exact rational arithmetic on the
    /// exact vertex coordinates; entries (global ordinate, coefficient).
    pub fn conditions_exact(&self) -> Vec<Vec<(usize, BigRational)>> {
        self.conditions(|v| self.mesh.exact_point(v))
    }

    /// The same conditions in f64.
    pub fn conditions_f64(&self) -> Vec<Vec<(usize, f64)>> {
        let p = self.mesh.points();
        self.conditions(|v| [p[v].x, p[v].y])
    }

    /// The exact rank, dimension and a minimal determining set.
    pub fn analyze(&self) -> Analysis {
        // Column of each global ordinate: reverse discovery order, so that pivots (determined
        // ordinates) are taken late in the discovery and the first triangles stay free.
        let mut col_of = vec![0usize; self.count];
        for (pos, &id) in self.discovery.iter().enumerate() {
            col_of[id] = self.count - 1 - pos;
        }
        let rows = self.conditions_exact();
        let mut ech = Echelon::new(self.count);
        for row in &rows {
            let mapped: Vec<(usize, BigRational)> =
                row.iter().map(|(id, v)| (col_of[*id], v.clone())).collect();
            ech.insert_rational(&mapped);
        }
        let mut free: Vec<usize> = ech.free_columns();
        free.reverse(); // increasing discovery position
        let determining_set = free
            .iter()
            .map(|&c| self.discovery[self.count - 1 - c])
            .collect();
        Analysis {
            ordinates: self.count,
            conditions: rows.len(),
            rank: ech.rank(),
            dimension: self.count - ech.rank(),
            determining_set,
            echelon: ech,
            col_of,
        }
    }

    /// The least-change projector onto the space (f64; see [`Projector`]). The numerical rank
    /// uses the relative singular value threshold 1e−9 on row-normalised conditions.
    pub fn projector(&self) -> Projector {
        Projector::from_rows(&self.conditions_f64(), self.count, 1e-9)
    }

    /// The full report of the exact dimension beside Farin's and Schumaker's counts.
    pub fn report(&self) -> DimensionReport {
        let a = self.analyze();
        DimensionReport::new(&self.mesh, self.n, self.r, a)
    }

    /// [`Self::report`] after [`check_exact_size`]: the exact dimension of a space within
    /// [`MAX_EXACT_ORDINATES`], else the size error (before any elimination).
    pub fn exact_report(&self) -> Result<DimensionReport> {
        check_exact_size(self.mesh.triangles().len(), self.n)?;
        Ok(self.report())
    }
}

/// The exact dimension beside Farin's counts and the lower bound.
#[derive(Debug, Clone)]
pub struct DimensionReport {
    /// Degree n.
    pub degree: usize,
    /// Smoothness r.
    pub smoothness: usize,
    /// The exact analysis (rank, dimension, determining set).
    pub analysis: Analysis,
    /// The counts of the triangulation.
    pub topology: Topology,
    /// The correct ρ(n, r) (Clough–Tocher closed form).
    pub rho: i64,
    /// Our reading of the printed Theorem 6 (None for r = 0).
    pub rho_printed: Option<i64>,
    /// Theorem 11 (simply connected) or Corollary 12 (one hole) with the correct ρ; `None`
    /// when neither applies.
    pub farin: Option<i64>,
    /// The same formula with the printed ρ.
    pub farin_printed: Option<i64>,
    /// Which of Farin's formulas applied: "theorem 11", "corollary 12", or why none.
    pub farin_formula: String,
    /// Schumaker's lower bound (simply connected triangulations only: on a triangulation
    /// with a hole the formula can exceed the true dimension, e.g. a ring of eight triangles,
    /// n = 1, r = 0: 11 > 8).
    pub lower_bound: Option<i64>,
}

impl DimensionReport {
    fn new(mesh: &Triangulation, n: usize, r: usize, analysis: Analysis) -> Self {
        let topology = Topology::of(mesh);
        let (i, b) = (topology.interior_vertices.len(), topology.boundary_vertices);
        let rho_c = rho(n, r);
        let rho_p = rho_printed(n, r);
        let (farin, farin_printed, farin_formula) = if topology.simply_connected() {
            (
                Some(theorem11(n, r, i, b, rho_c)),
                rho_p.map(|p| theorem11(n, r, i, b, p)),
                "theorem 11".to_string(),
            )
        } else if topology.one_hole() {
            (
                Some(corollary12(n, r, i, b, rho_c)),
                rho_p.map(|p| corollary12(n, r, i, b, p)),
                "corollary 12".to_string(),
            )
        } else {
            (
                None,
                None,
                "none: Theorem 11 needs a simply connected triangulation, Corollary 12 one \
                 with a single hole"
                    .to_string(),
            )
        };
        DimensionReport {
            degree: n,
            smoothness: r,
            lower_bound: topology
                .simply_connected()
                .then(|| schumaker_lower_bound(mesh, n, r)),
            analysis,
            topology,
            rho: rho_c,
            rho_printed: rho_p,
            farin,
            farin_printed,
            farin_formula,
        }
    }

    /// The exact dimension.
    pub fn dimension(&self) -> usize {
        self.analysis.dimension
    }
}

/// One row of the Clough–Tocher table: the exact dimension of τ_n^r beside the formulas.
#[derive(Debug, Clone, PartialEq)]
pub struct CtRow {
    /// Degree.
    pub n: usize,
    /// Smoothness.
    pub r: usize,
    /// dim τ_n^r by exact rank.
    pub exact: usize,
    /// The closed form [`dim_clough_tocher`].
    pub closed_form: i64,
    /// (n+1)‾ + printed ρ, when defined.
    pub printed: Option<i64>,
}

/// The Clough–Tocher split of the triangle (0,0), (1,0), (0,1) at its centroid (exact
/// coordinates 1/3, 1/3), as a triangulation.
pub fn clough_tocher_split() -> Triangulation {
    let q = |a: i64, b: i64| BigRational::new(a.into(), b.into());
    Triangulation::new_exact(
        vec![
            [q(0, 1), q(0, 1)],
            [q(1, 1), q(0, 1)],
            [q(0, 1), q(1, 1)],
            [q(1, 3), q(1, 3)],
        ],
        vec![[0, 1, 3], [1, 2, 3], [2, 0, 3]],
    )
    .expect("the Clough–Tocher split is a valid triangulation")
}

/// The exact dimension of τ_n^r for every 1 ≤ n ≤ `max_n` and r ≤ n, beside the closed form
/// and the printed reading.
pub fn ct_table(max_n: usize) -> Vec<CtRow> {
    let mut out = Vec::new();
    for n in 1..=max_n {
        for r in 0..=n {
            let sp = SplineSpace::new(clough_tocher_split(), n, r)
                .expect("r ≤ n and a small degree are valid");
            out.push(CtRow {
                n,
                r,
                exact: sp.analyze().dimension,
                closed_form: dim_clough_tocher(n, r),
                printed: rho_printed(n, r).map(|p| bar(n as i64 + 1) + p),
            });
        }
    }
    out
}

/// The least-change (orthogonal) projection onto the kernel of a set of linear conditions,
/// in f64: `project(x)` is the spline nearest to x in the Euclidean norm of the global
/// ordinates. Built once per space (an SVD of the row-normalised conditions); each projection
/// then costs O(rank · N) per coordinate.
#[derive(Debug, Clone)]
pub struct Projector {
    n: usize,
    /// Orthonormal basis of the row space, `rank` rows of length n.
    q: Vec<Vec<f64>>,
}

impl Projector {
    /// From sparse rows over `n` unknowns; singular values below `rel_tol·σ_max` count as 0.
    pub fn from_rows(rows: &[Vec<(usize, f64)>], n: usize, rel_tol: f64) -> Projector {
        let m = rows.len();
        if m == 0 || n == 0 {
            return Projector { n, q: Vec::new() };
        }
        let mut a = nalgebra::DMatrix::<f64>::zeros(m, n);
        for (i, row) in rows.iter().enumerate() {
            let norm = row.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt();
            if norm == 0.0 {
                continue;
            }
            for &(c, v) in row {
                a[(i, c)] += v / norm;
            }
        }
        let svd = a.svd(false, true);
        let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
        let mut q = Vec::new();
        if let Some(vt) = svd.v_t.as_ref() {
            for (k, &s) in svd.singular_values.iter().enumerate() {
                if s > rel_tol * smax {
                    q.push(vt.row(k).iter().copied().collect());
                }
            }
        }
        Projector { n, q }
    }

    /// The numerical rank of the conditions.
    pub fn rank(&self) -> usize {
        self.q.len()
    }

    /// The dimension of the space (unknowns − rank).
    pub fn dimension(&self) -> usize {
        self.n - self.q.len()
    }

    fn project_coord(&self, x: &mut [f64]) {
        for q in &self.q {
            let d: f64 = q.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
            for (xi, qi) in x.iter_mut().zip(q) {
                *xi -= d * qi;
            }
        }
    }

    /// The element of the space nearest to `x` (coordinate by coordinate).
    pub fn project<P: Point>(&self, x: &[P]) -> Result<Vec<P>> {
        self.project_fixed(x, &[])
    }

    /// The element of the space nearest to `x` among those that keep the ordinates `fixed`
    /// at their values in `x` (the dragged ordinate): `y = Px + P E_f μ` with
    /// `P_ff μ = x_f − (Px)_f`, P the orthogonal projector onto the space. When the fixed
    /// values are incompatible, they are met in the least-squares sense.
    pub fn project_fixed<P: Point>(&self, x: &[P], fixed: &[usize]) -> Result<Vec<P>> {
        if x.len() != self.n {
            return Err(Error::count("ordinates to project", self.n, x.len()));
        }
        if let Some(&f) = fixed.iter().find(|&&f| f >= self.n) {
            return Err(Error::Invalid(format!(
                "fixed ordinate {f} does not exist (there are {})",
                self.n
            )));
        }
        let k = fixed.len();
        // P_ff = I − Q_f^T Q_f (k × k), its pseudo-inverse once for all coordinates.
        let pinv = if k > 0 {
            let mut pff = nalgebra::DMatrix::<f64>::identity(k, k);
            for q in &self.q {
                for a in 0..k {
                    for b in 0..k {
                        pff[(a, b)] -= q[fixed[a]] * q[fixed[b]];
                    }
                }
            }
            Some(
                pff.pseudo_inverse(1e-12)
                    .map_err(|e| Error::Invalid(format!("projection failed: {e}")))?,
            )
        } else {
            None
        };
        let mut out = vec![vec![0.0; self.n]; P::DIM];
        for (d, col) in out.iter_mut().enumerate() {
            for (c, p) in col.iter_mut().zip(x) {
                *c = p.coord(d);
            }
            let orig: Vec<f64> = fixed.iter().map(|&f| col[f]).collect();
            self.project_coord(col);
            if let Some(pinv) = &pinv {
                let rhs: Vec<f64> = (0..k).map(|a| orig[a] - col[fixed[a]]).collect();
                let mu: Vec<f64> = (0..k)
                    .map(|a| (0..k).map(|b| pinv[(a, b)] * rhs[b]).sum())
                    .collect();
                let mut corr = vec![0.0; self.n];
                for a in 0..k {
                    corr[fixed[a]] += mu[a];
                }
                self.project_coord(&mut corr);
                for (c, v) in col.iter_mut().zip(&corr) {
                    *c += v;
                }
            }
        }
        Ok((0..self.n)
            .map(|i| {
                let c: Vec<f64> = (0..P::DIM).map(|d| out[d][i]).collect();
                P::from_coords(&c)
            })
            .collect())
    }
}

#[cfg(test)]
mod tests;
