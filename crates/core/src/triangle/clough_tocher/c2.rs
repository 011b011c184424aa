//! A C² Clough–Tocher scheme in τ_6^2 (Farin 1980, §IV.2, Fig. 11, eqs. (41'), (42'), (46),
//! Theorem 10) — a **reconstruction**: the paper's statement of (V3') and the solution of
//! (46) are cut off in the scan, and the figure is lost.
//!
//! # What the paper fixes, and the reading taken here
//!
//! Degree 6 on the centroid split, C² across the three interior edges; dim τ_6^2 = 37, the
//! data fix 33 ordinates and "four additional Bézier ordinates" s1…s4 are free. The
//! construction has three steps: (1) the ordinates "*" and a_1…a_15 from (V3') and (E2);
//! (2) s1, s2, s3 chosen, then per interior edge a 2×2 system — the C¹ condition (41') and
//! the C² condition (42') of one "fat butterfly" — for two ordinates g; (3) s4 chosen, then a
//! 6×6 system (46) of four C¹ and two C² conditions for six ordinates x next to the centroid.
//! Counting ordinates of the split (64 in all) gives this reading of the labels: the s1…s3
//! lie on the interior edges at distance 2 from the centroid, s4 is the centroid itself, the
//! g are the six ordinates of row k = 3 off the interior edges, the x the three edge
//! ordinates next to the centroid and the three b_{1,1,4}.
//!
//! With these labels (E1 = P0C, E2 = P1C, E3 = P2C; x1, x3, x5 on E1, E2, E3 next to C;
//! x2, x4, x6 the b_{1,1,4} of T_0, T_1, T_2; s1, s2, s3 the b_{2,0,4} on E1, E2, E3; g1, g2
//! the b_{2,1,3}, b_{1,2,3} of T_0, g3, g4 of T_1, g5, g6 of T_2) the construction satisfies
//! (41'), (42') on every interior edge and the system (46) — except that (46)'s fifth row,
//! printed `−3x3 + 3x4 = g3 + g4 − g1 − g2`, must read `−3x2 + 3x4 = g3 + g4 − g1 − g2`
//! (the C² condition across E2 between T_0 and T_1, like the sixth row for E3; as printed it
//! fails, checked in the tests; the corrected 6×6 system is nonsingular). The paper's
//! solution of (46) is lost; here steps 2–3 are solved together as one constant linear map.
//!
//! Step 1 must fill the three rows k = 0, 1, 2 along each boundary edge (45 ordinates) and
//! the interior-edge ordinates b_{3,0,3} at distance 3 from the vertices (3 more; Farin's
//! a_15 in (41')). Rows 0–2 carry the 2-jet of f along the edge, so two neighbours computing
//! them from the same vertex and edge data join C². At a vertex, the ordinates within
//! distance 2 come from the vertex's 2-jet (V2). At distance 3 there is the incompatibility
//! of Theorem 9: the seven ordinates of that ring in the two subtriangles at P must satisfy
//! the C¹ condition at the butterfly of row 2 and the C² condition of row 1 across the
//! interior edge PC (2 conditions, one unknown b_{3,0,3}), while each boundary edge's
//! middle ordinate b_{3,3,0} is wanted by both of its ends (8 conditions for 7 ordinates of
//! the boundary sextic). (V3') resolves both, as the paper says ("third derivatives parallel
//! to edges are organised so as to determine seven (instead of eight) ordinates per boundary
//! curve; this does not maintain C³ at the vertices, but retains C²"):
//!
//! * Each vertex has a 3-jet c (value, gradient, Hessian, four third derivatives).
//! * The middle ordinate of each boundary sextic is a mean of the two vertices' predictions,
//!   b_{3,3,0} = (κ_b·b_{3,3,0}\[c_a\] + κ_a·b_{3,3,0}\[c_b\])/(κ_a + κ_b), weighted by the
//!   conditioning κ of the correction form X below at each end (|X(ê)| for X scaled to
//!   largest coefficient 1); an end where X nearly vanishes on the edge (a sliver
//!   neighbour) keeps its own prediction. Let δ be the change this makes at vertex a.
//! * The rest of the ring at P on the edge's side (b_{3,2,1}, b_{3,1,2}) comes from c + δ·X,
//!   where the cubic form X at P (in x − P) is chosen so that the distance-3 ring stays C²
//!   across P's interior edges on *both* sides of the boundary edge: with m_e, m_{e'}, ℓ_L,
//!   m_{e''}, ℓ_{L'} the linear forms vanishing on the edge e, on the other edge e' of this
//!   triangle at P, on the interior edge PC, and on the neighbour's other edge e'' and
//!   interior edge PC', the five cubes are linearly dependent (binary cubics form a
//!   4-dimensional space): Σ x_i·(form_i)³ = 0, and X = x_2 m_{e'}³ + x_3 ℓ_L³ ≡
//!   −(x_4 m_{e''}³ + x_5 ℓ_{L'}³) modulo m_e³, normalised so that δX changes b_{3,3,0} by δ.
//!   Both triangles at the edge compute the same X modulo m_e³, which is all the rows 0–2
//!   see. On a boundary edge (no neighbour) X = m_{e'}³ (any element of span(m_{e'}³, ℓ_L³)
//!   would do; this one is the better conditioned). With this, the ring at P in this
//!   triangle is c + δ_e X_e + μ m_e³ on one side of PC and c + δ_{e'} X_{e'} + μ' m_{e'}³ on
//!   the other, and these differ by a multiple of ℓ_L³: C² across PC, C² (not C³) at P.
//!   b_{3,0,3} then follows from the C¹ condition and the C² condition holds by itself
//!   (checked numerically).
//! * **The guard** ([`C2Joins::Guarded`], the default). Across an interior edge the change δ
//!   is carried into the ring ordinates b_{3,2,1}, b_{3,1,2} on both sides, and their change
//!   per unit of δ, the *amplification* a = |(Δb_{3,2,1}, Δb_{3,1,2}, Δb'_{3,2,1},
//!   Δb'_{3,1,2})|/δ (`ring_amplification`), is fixed by the geometry alone. Each end's
//!   ring then moves by a·δ, and with Δ the two ends' disagreement, by
//!   h = max(a_a κ_a, a_b κ_b)/(κ_a + κ_b) · Δ. In a star of nearly collinear lines (a vertex
//!   a few thousandths from a hull edge between slivers) h is in the thousands, and an
//!   *estimated* 3-jet's small disagreement becomes a large error. Keeping the join only C¹
//!   frees X: it must then agree with the neighbour's form modulo m_e² only (the rows 0 and
//!   1 along the edge, not row 2), X = z₁ m_{e'}³ + z₂ ℓ_L³ on this side and
//!   z₃ m_{e''}³ + z₄ ℓ_{L'}³ on the other, with X(ê)·|e|³ = 1 on both and the same
//!   derivative across e. That leaves one free parameter, and `c1_ring_forms` takes the
//!   value that minimises the amplification. The C² form is one member of this family, so
//!   the C¹ join never amplifies more. The weights are then κ = 1/a at both ends, which
//!   equalises the two rings' changes at h = a_a a_b/(a_a + a_b)·Δ. An edge is joined C¹
//!   when that is less than the C² join's h by more than [`GUARD_FACTOR`]. The decision
//!   uses the geometry alone, and both triangles make it the same way. Where the data are
//!   consistent (Δ = 0, as for a global sextic) nothing moves, so sextic precision and C²
//!   continuity there are kept. [`C2Joins::Strict`] keeps C² across every edge, the paper's
//!   claim, at any amplification.
//! * (E2): one datum per edge, the second derivative across the edge at its midpoint, D_N²f(M)
//!   with N the unit normal; it fixes b_{2,2,2}, the only row-0–2 ordinate farther than 3
//!   from both vertices. (Farin's (E2) prescribes five numbers per edge, first cross
//!   derivatives at two points and second ones at three; with (V3') all but this one are
//!   implied, and prescribing them independently is exactly what Theorem 9 shows to be
//!   overdetermined.)
//!
//! Steps 2 and 3 are the same for every triangle in Bézier terms (the C^r conditions across
//! the interior edges have the constant coefficients of u0 = (−1, 3, −1), eq. (41)/(42)),
//! so the 16 remaining ordinates are a fixed linear function of the 48 from step 1: the C²
//! conditions (33 equations, rank 12) leave a 4-dimensional family, and the **rule for the
//! free ordinates** s1…s4 chosen here is: minimise the sum of squares of the residuals of
//! the twelve C³ conditions across the three interior edges (Theorem 5 with ρ = 3). A global
//! sextic satisfies all of them, so the rule keeps sextic precision (Theorem 10); the
//! minimiser is unique (checked). Third derivatives are continuous at the centroid by
//! Corollary 8 (checked numerically, as is C² across all edges with [`C2Joins::Strict`]).
//!
//! With scattered data the vertex 3-jets are estimated jointly
//! ([`crate::triangle::scattered::joint_cubic_jets`], or by the local cubic fits of
//! [`crate::triangle::scattered::local_jets`]) and the edge datum D_N²f(M) as the mean of
//! the two vertices' cubic Taylor predictions; the scheme then has cubic precision.

use super::{SplitNet, StepOrdinate, centroid, check_triangle, jet_ordinate, ordinate_position};
use crate::triangle::scattered::Jet;
use crate::triangle::{Domain, TrianglePatch, index, multi_indices, ordinate_count};
use crate::{Error, Result};
use glam::{DVec2, DVec3};
use nalgebra::{DMatrix, DVector, Matrix4, Matrix5};
use std::sync::OnceLock;

/// The steps of Fig. 11 as reconstructed (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum C2Step {
    /// "*": ordinates within distance 2 of a vertex, from its 2-jet (V2).
    Vertex,
    /// The distance-3 ring of each vertex, organised by (V3'); includes b_{3,3,0} (the mean of
    /// both ends) and the interior-edge b_{3,0,3} (a_15 of (41')), from C¹.
    Ring,
    /// b_{2,2,2} from the edge datum (E2).
    Edge,
    /// s1, s2, s3 (interior edges, distance 2 from the centroid) and s4 (the centroid), chosen
    /// by the rule of least C³ defect.
    Free,
    /// Step 2: the g, two per fat butterfly (eqs. (41'), (42')).
    Butterfly,
    /// Step 3: the x next to the centroid (system (46)).
    Centre,
}

impl C2Step {
    /// All steps in order.
    pub const ALL: [C2Step; 6] = [
        C2Step::Vertex,
        C2Step::Ring,
        C2Step::Edge,
        C2Step::Free,
        C2Step::Butterfly,
        C2Step::Centre,
    ];
}

/// How the C² scheme joins neighbouring triangles (see the module documentation, "the
/// guard").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum C2Joins {
    /// C² across every edge, except that an edge whose C² join would amplify the two ends'
    /// disagreement more than [`GUARD_FACTOR`] times as much as a C¹ join is joined C¹.
    #[default]
    Guarded,
    /// C² across every edge, whatever the amplification (Farin's claim for the scheme).
    Strict,
}

/// How one edge of a C² split joins its neighbour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EdgeJoin {
    /// No neighbour (a boundary edge of the triangulation).
    Boundary,
    /// Second derivatives continuous across the edge.
    C2,
    /// First derivatives continuous across the edge, the second not (the guard).
    C1,
}

/// The guard's threshold: an edge is joined C¹ when its C² join moves the distance-3 rings
/// more than this many times as much as the C¹ join would, for the same disagreement of the
/// ends (see the module documentation). Between 1 and about 20 the Franke tests of
/// docs/MATH.md §6.3 give the same worst ratios; 4 is the middle of that range, on a log scale.
pub const GUARD_FACTOR: f64 = 4.0;

/// Per-edge data of the C² scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct C2Edge {
    /// D_N² f at the edge midpoint, N the unit normal of the edge (either sign).
    pub second: f64,
    /// The third vertex of the neighbouring triangle across this edge, if any.
    pub neighbour: Option<DVec2>,
    /// The joining policy (both triangles at an edge must use the same one).
    pub joins: C2Joins,
}

/// The data of one C² Clough–Tocher triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct C2Data {
    /// The vertices P0, P1, P2, counter-clockwise.
    pub vertices: [DVec2; 3],
    /// The 3-jet at each vertex (order ≥ 3; higher orders are ignored).
    pub jets: [Jet; 3],
    /// The data of edge s (from P_s to P_{s+1}).
    pub edges: [C2Edge; 3],
}

/// The C² Clough–Tocher interpolant on one triangle with its construction record.
#[derive(Debug, Clone, PartialEq)]
pub struct C2Split {
    vertices: [DVec2; 3],
    patches: [TrianglePatch<f64>; 3],
    steps: Vec<StepOrdinate<C2Step>>,
    joins: [EdgeJoin; 3],
}

/// Coefficients (x³, x²y, xy², y³) of the cube of the linear form vanishing on the line
/// through the origin with direction v: (v_x y − v_y x)³. A component of the unit direction
/// below 10⁻¹⁰⁰ is taken as 0 (a turn of less than 10⁻¹⁰⁰ rad): its cube would be subnormal,
/// and subnormal pivots poison the 4 × 4 minors of [`ring_form`].
fn cube_of_line(v: DVec2) -> [f64; 4] {
    let v = v.normalize();
    let flush = |x: f64| if x.abs() < 1e-100 { 0.0 } else { x };
    let (a, b) = (flush(-v.y), flush(v.x));
    [a * a * a, 3.0 * a * a * b, 3.0 * a * b * b, b * b * b]
}

/// The jet (order 3, zero below) of the cubic form with coefficients (x³, x²y, xy², y³).
fn cubic_jet(c: [f64; 4]) -> Jet {
    Jet::from_fn(3, |a, b| match (a, b) {
        (3, 0) => 6.0 * c[0],
        (2, 1) => 2.0 * c[1],
        (1, 2) => 2.0 * c[2],
        (0, 3) => 6.0 * c[3],
        _ => 0.0,
    })
}

fn add_jets(a: &Jet, b: &Jet, t: f64) -> Jet {
    let order = a.order().max(b.order());
    Jet::from_fn(order, |i, j| a.partial(i, j) + t * b.partial(i, j))
}

/// The cubic form X of the module documentation for vertex p of the edge towards q, with
/// this triangle's third vertex r and the neighbour's third vertex n (if any), scaled to
/// largest coefficient 1, and its conditioning κ = |X(ê)| (ê the unit edge direction): the
/// ring correction is δ·X/X(e). The two triangles at the edge order the two sides the same
/// way (by their third vertices), so they compute the same X.
pub(crate) fn ring_form(p: DVec2, q: DVec2, r: DVec2, n: Option<DVec2>) -> Result<([f64; 4], f64)> {
    let side = |x: DVec2| (cube_of_line(x - p), cube_of_line((p + q + x) / 3.0 - p));
    let x_form = match n {
        // No neighbour: any X in span(m_{e'}³, ℓ_L³) will do; m_{e'}³ is the better
        // conditioned (the triangle's angle at P is larger than the angle between e and PC).
        None => side(r).0,
        Some(n) => {
            let (first, second) = if (r.x, r.y) <= (n.x, n.y) {
                (side(r), side(n))
            } else {
                (side(n), side(r))
            };
            let cols = [cube_of_line(q - p), first.0, first.1, second.0, second.1];
            // Null vector by signed 4×4 minors.
            let mut x = [0.0; 5];
            for (omit, xi) in x.iter_mut().enumerate() {
                let mut m = Matrix4::zeros();
                let mut col = 0;
                for (i, c) in cols.iter().enumerate() {
                    if i == omit {
                        continue;
                    }
                    for row in 0..4 {
                        m[(row, col)] = c[row];
                    }
                    col += 1;
                }
                let sign = if omit % 2 == 0 { 1.0 } else { -1.0 };
                *xi = sign * m.determinant();
            }
            // Each column has norm ≤ 1 + 3 + 3 + 1, so a minor is at most 8⁴ (Hadamard).
            if x.iter().fold(0.0f64, |a, b| a.max(b.abs())) > MINOR_TOL * 8f64.powi(4) {
                [0, 1, 2, 3].map(|i| x[1] * cols[1][i] + x[2] * cols[2][i])
            } else {
                coincident_ring_form(&cols, (q - p).normalize())
            }
        }
    };
    let big = x_form.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    if big <= 0.0 || !big.is_finite() {
        return Err(Error::Degenerate(format!(
            "the lines at vertex {p} are not distinct (repeated edge directions)"
        )));
    }
    let x_form = x_form.map(|c| c / big);
    let e = (q - p).normalize();
    let kappa = cubic_value(&x_form, e).abs();
    Ok((x_form, kappa))
}

/// Below this fraction of their Hadamard bound the 4 × 4 minors of [`ring_form`] are taken to
/// vanish: the five lines at the vertex span fewer than four cubes.
const MINOR_TOL: f64 = 1e-12;

/// [`ring_form`] when two pairs of its five lines coincide (or nearly), e.g. when a split line
/// PC lies on the neighbour's edge and the neighbour's split line on this triangle's other
/// edge. The five cubes then span only three dimensions, every 4 × 4 minor vanishes, and the
/// dependencies Σ x_i·(form_i)³ = 0 form a space of dimension ≥ 2. Every dependency gives an
/// X = x_2 m_{e'}³ + x_3 ℓ_L³ with the property the construction needs (X lies in this side's
/// span and agrees with the other side's modulo m_e³); of them this takes the one that
/// changes b_{3,3,0} the most, X = Σ_k X_k(ê)·X_k over an orthonormal basis of the
/// dependencies (singular vectors of the 4 × 5 system, padded to 5 × 5), with ê the unit
/// edge direction. It depends on the columns alone, so the two triangles at the edge still
/// compute the same X.
fn coincident_ring_form(cols: &[[f64; 4]; 5], e: DVec2) -> [f64; 4] {
    let m = Matrix5::from_fn(|r, c| if r < 4 { cols[c][r] } else { 0.0 });
    let svd = m.svd(false, true);
    let Some(v_t) = svd.v_t else {
        return [0.0; 4];
    };
    let top = svd.singular_values.max();
    let mut form = [0.0; 4];
    for (k, s) in svd.singular_values.iter().enumerate() {
        if *s > 1e-8 * top {
            continue;
        }
        let xk = [0, 1, 2, 3].map(|i| v_t[(k, 1)] * cols[1][i] + v_t[(k, 2)] * cols[2][i]);
        let w = cubic_value(&xk, e);
        for i in 0..4 {
            form[i] += w * xk[i];
        }
    }
    form
}

/// The value X(v) of the binary cubic with coefficients (x³, x²y, xy², y³).
fn cubic_value(c: &[f64; 4], v: DVec2) -> f64 {
    c[0] * v.x * v.x * v.x
        + c[1] * v.x * v.x * v.y
        + c[2] * v.x * v.y * v.y
        + c[3] * v.y * v.y * v.y
}

/// The value X(ê) and the derivative across the edge (along ê⊥) at ê of the binary cubic
/// with coefficients (x³, x²y, xy², y³): the t³ and t²s coefficients of X(tê + sê⊥).
pub(crate) fn along_and_across(c: &[f64; 4], e: DVec2) -> (f64, f64) {
    let (x, y) = (e.x, e.y);
    let along = cubic_value(c, e);
    let dx = 3.0 * c[0] * x * x + 2.0 * c[1] * x * y + c[2] * y * y;
    let dy = c[1] * x * x + 2.0 * c[2] * x * y + 3.0 * c[3] * y * y;
    (along, e.perp().dot(DVec2::new(dx, dy)))
}

/// The polar form (blossom) X[u, v, w] of the binary cubic with coefficients
/// (x³, x²y, xy², y³): symmetric, trilinear, X[u, u, u] = X(u).
fn polar(c: &[f64; 4], u: DVec2, v: DVec2, w: DVec2) -> f64 {
    c[0] * u.x * v.x * w.x
        + c[1] * (u.x * v.x * w.y + u.x * v.y * w.x + u.y * v.x * w.x) / 3.0
        + c[2] * (u.x * v.y * w.y + u.y * v.x * w.y + u.y * v.y * w.x) / 3.0
        + c[3] * u.y * v.y * w.y
}

/// The changes of the ring ordinates (b_{3,2,1}, b_{3,1,2}) at vertex p of the edge towards q
/// that the cubic form `form` makes in the subtriangle whose centroid is `centroid`, per unit
/// change of b_{3,3,0}. For a cubic form only the third-order term of [`jet_ordinate`]
/// remains, b_{3,j,k} = X[e^j, d^k]/20 with e = q − p, d = centroid − p, so the changes are
/// X[e, e, d]/X[e, e, e] and X[e, d, d]/X[e, e, e].
fn ring_changes(form: &[f64; 4], p: DVec2, q: DVec2, centroid: DVec2) -> [f64; 2] {
    let (e, d) = (q - p, centroid - p);
    let unit = polar(form, e, e, e);
    [polar(form, e, e, d) / unit, polar(form, e, d, d) / unit]
}

/// The two triangles at the edge from p to q, in the order both of them use: by their third
/// vertices, with each one's split centroid computed the same way from either side.
fn sides(p: DVec2, q: DVec2, r: DVec2, n: DVec2) -> [(DVec2, DVec2); 2] {
    let (a, b) = if (r.x, r.y) <= (n.x, n.y) {
        (r, n)
    } else {
        (n, r)
    };
    [(a, (p + q + a) / 3.0), (b, (p + q + b) / 3.0)]
}

/// The amplification a of the module documentation for the C² ring form at vertex p of the
/// edge towards q (this triangle's third vertex r, the neighbour's n): the length of the
/// change of the four ring ordinates next to the edge, on both sides, per unit change of
/// b_{3,3,0}. The C² form agrees on both sides modulo m_e³, so one form serves both.
pub(crate) fn ring_amplification(form: &[f64; 4], p: DVec2, q: DVec2, r: DVec2, n: DVec2) -> f64 {
    let [(_, c1), (_, c2)] = sides(p, q, r, n);
    let [a, b] = ring_changes(form, p, q, c1);
    let [c, d] = ring_changes(form, p, q, c2);
    (a * a + b * b + c * c + d * d).sqrt()
}

/// The ring form of a C¹ join at vertex p of the edge towards q (this triangle's third
/// vertex r, the neighbour's n), as in the module documentation: X = z₁ m_{e'}³ + z₂ ℓ_L³ in
/// the first triangle (ordered by [`sides`]) and z₃ m_{e''}³ + z₄ ℓ_{L'}³ in the second, both
/// with X(ê) = 1 and the same derivative β across the edge, and of this one-parameter family
/// (in β) the member with the least amplification. Returns this triangle's form and the
/// amplification, or `None` when a side's two forms cannot take every (X(ê), β).
pub(crate) fn c1_ring_forms(p: DVec2, q: DVec2, r: DVec2, n: DVec2) -> Option<([f64; 4], f64)> {
    let e = (q - p).normalize();
    let sides = sides(p, q, r, n);
    // Per side, the two forms and the coefficients z(β) = z⁰ + β z¹ that give
    // (X(ê), across) = (1, β): the inverse of the 2 × 2 map z ↦ (X(ê), across).
    let per_side = sides.map(|(x, c)| {
        let f = [cube_of_line(x - p), cube_of_line(c - p)];
        let [(a0, b0), (a1, b1)] = f.map(|g| along_and_across(&g, e));
        let det = a0 * b1 - a1 * b0;
        let z0 = [b1 / det, -b0 / det];
        let z1 = [-a1 / det, a0 / det];
        (f, c, z0, z1)
    });
    // The ring changes per unit change of b_{3,3,0} ([`ring_changes`]); with X(ê) = 1 the
    // divisor X[e, e, e] is |q − p|³.
    let (e3, len3) = (q - p, (q - p).length().powi(3));
    let changes = |f: &[[f64; 4]; 2], c: DVec2, z: [f64; 2]| {
        let form = [0, 1, 2, 3].map(|i| z[0] * f[0][i] + z[1] * f[1][i]);
        let d = c - p;
        [
            polar(&form, e3, e3, d) / len3,
            polar(&form, e3, d, d) / len3,
        ]
    };
    let (mut v0, mut v1) = ([0.0; 4], [0.0; 4]);
    for (k, (f, c, z0, z1)) in per_side.iter().enumerate() {
        let (a, b) = (changes(f, *c, *z0), changes(f, *c, *z1));
        v0[2 * k..2 * k + 2].copy_from_slice(&a);
        v1[2 * k..2 * k + 2].copy_from_slice(&b);
    }
    let dot = |x: &[f64; 4], y: &[f64; 4]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let beta = if dot(&v1, &v1) > 0.0 {
        -dot(&v0, &v1) / dot(&v1, &v1)
    } else {
        0.0
    };
    let amp = v0
        .iter()
        .zip(&v1)
        .map(|(a, b)| (a + beta * b).powi(2))
        .sum::<f64>()
        .sqrt();
    let this = usize::from(sides[0].0 != r);
    let (f, _, z0, z1) = &per_side[this];
    let z = [z0[0] + beta * z1[0], z0[1] + beta * z1[1]];
    let form = [0, 1, 2, 3].map(|i| z[0] * f[0][i] + z[1] * f[1][i]);
    (amp.is_finite() && amp > 0.0 && form.iter().all(|x| x.is_finite())).then_some((form, amp))
}

/// The constant completion of steps 2–3 (see the module documentation).
#[derive(Debug)]
pub(crate) struct Completion {
    /// Canonical (subtriangle, multi-index) of the 48 ordinates known after step 1.
    pub known: Vec<(usize, [usize; 3])>,
    /// The 16 ordinates of steps 2–3.
    pub unknown: Vec<(usize, [usize; 3])>,
    /// unknown = g · known.
    pub g: DMatrix<f64>,
    /// Rank of the C² conditions on the unknowns (12 expected).
    pub rank: usize,
    /// Smallest singular value of the C³ least-squares problem on the free family (> 0 means
    /// the rule has a unique minimiser).
    pub rule_sigma_min: f64,
}

/// Canonical ids of the 64 ordinates of the degree-6 split.
/// A (subtriangle, multi-index) name of an ordinate.
pub(crate) type Owner = (usize, [usize; 3]);

pub(crate) fn split_ids(n: usize) -> (Vec<Owner>, [Vec<usize>; 3]) {
    let mut canon = Vec::new();
    let mut id = [
        vec![usize::MAX; ordinate_count(n)],
        vec![usize::MAX; ordinate_count(n)],
        vec![usize::MAX; ordinate_count(n)],
    ];
    for s in 0..3 {
        for ijk in multi_indices(n) {
            let o = super::owners(n, s, ijk);
            let c = o[0];
            let k = match canon.iter().position(|x| *x == c) {
                Some(k) => k,
                None => {
                    canon.push(c);
                    canon.len() - 1
                }
            };
            id[s][index(n, ijk[1], ijk[2])] = k;
        }
    }
    (canon, id)
}

/// The C^ρ conditions (Theorem 5, u0 = (−1, 3, −1)) across the interior edge P_{s+1}C between
/// T_s and T_{s+1}, for one ρ: rows over the split's ordinate ids.
pub(crate) fn interior_conditions(
    n: usize,
    id: &[Vec<usize>; 3],
    rho: usize,
) -> Vec<Vec<(usize, f64)>> {
    let u0: [f64; 3] = [-1.0, 3.0, -1.0];
    let mut rows = Vec::new();
    for s in 0..3 {
        let t = (s + 1) % 3;
        // T_s relabelled (P_{s+1}, C, P_s): (α, β, γ) is T_s's (γ, α, β); T_{s+1} relabelled
        // (P_{s+1}, C, P_{s+2}): (α, β, γ) is T_{s+1}'s (α, γ, β).
        let b_id = |be: usize, ga: usize| id[t][index(n, ga, be)];
        for al in 0..=n - rho {
            let be = n - rho - al;
            let mut row = vec![(b_id(be, rho), 1.0)];
            // Σ_{p+q+r=ρ} ρ!/(p!q!r!) u0^(p,q,r) b_{(α+p, β+q, r)}.
            for r in 0..=rho {
                for q in 0..=rho - r {
                    let p = rho - r - q;
                    let w = crate::triangle::trinomial([p, q, r])
                        * u0[0].powi(p as i32)
                        * u0[1].powi(q as i32)
                        * u0[2].powi(r as i32);
                    // T_s's ordinate with (α+p, β+q, r) in the relabelled order is
                    // (i, j, k) = (r, α+p, β+q).
                    row.push((id[s][index(n, al + p, be + q)], -w));
                }
            }
            rows.push(row);
        }
    }
    rows
}

fn completion() -> &'static Completion {
    static C: OnceLock<Completion> = OnceLock::new();
    C.get_or_init(build_completion)
}

fn build_completion() -> Completion {
    let n = 6;
    let (canon, id) = split_ids(n);
    let is_known = |(_, [i, j, k]): (usize, [usize; 3])| k <= 2 || (k == 3 && (i == 0 || j == 0));
    let known: Vec<_> = canon.iter().copied().filter(|&c| is_known(c)).collect();
    let unknown: Vec<_> = canon.iter().copied().filter(|&c| !is_known(c)).collect();
    let col_of = |g: usize| -> (bool, usize) {
        let c = canon[g];
        match known.iter().position(|x| *x == c) {
            Some(p) => (true, p),
            None => (
                false,
                unknown.iter().position(|x| *x == c).expect("partition"),
            ),
        }
    };
    let assemble = |rows: &[Vec<(usize, f64)>]| {
        let mut u = DMatrix::<f64>::zeros(rows.len(), unknown.len());
        let mut k = DMatrix::<f64>::zeros(rows.len(), known.len());
        for (r, row) in rows.iter().enumerate() {
            for &(g, w) in row {
                match col_of(g) {
                    (true, p) => k[(r, p)] += w,
                    (false, p) => u[(r, p)] += w,
                }
            }
        }
        (u, k)
    };
    let mut c2rows = interior_conditions(n, &id, 1);
    c2rows.extend(interior_conditions(n, &id, 2));
    let (au, ak) = assemble(&c2rows);
    let (bu, bk) = assemble(&interior_conditions(n, &id, 3));
    let svd = au.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let vt = svd.v_t.as_ref().expect("requested");
    let mut rank = 0;
    let mut null_cols = Vec::new();
    // nalgebra's thin SVD of a tall matrix gives all 16 right singular vectors.
    for (i, &sv) in svd.singular_values.iter().enumerate() {
        if sv > 1e-10 * smax {
            rank += 1;
        } else {
            null_cols.push(vt.row(i).transpose());
        }
    }
    let z = DMatrix::from_columns(&null_cols);
    let pinv = svd.pseudo_inverse(1e-10 * smax).expect("svd with u, v");
    let p = -(&pinv * &ak);
    let bz = &bu * &z;
    let bsvd = bz.clone().svd(true, true);
    let rule_sigma_min = bsvd.singular_values.min();
    let bz_pinv = bsvd.pseudo_inverse(1e-12).expect("svd with u, v");
    let g = &p - &z * (&bz_pinv * (&bu * &p + &bk));
    Completion {
        known,
        unknown,
        g,
        rank,
        rule_sigma_min,
    }
}

/// The rank of the C² conditions on the 16 ordinates of steps 2–3 and the smallest singular
/// value of the free-ordinate rule (12 and > 0: four free ordinates, a unique choice).
pub fn completion_diagnostics() -> (usize, usize, f64) {
    let c = completion();
    (c.unknown.len(), c.rank, c.rule_sigma_min)
}

impl C2Split {
    /// Runs the construction. Errors: a degenerate or clockwise triangle, jets of order < 3,
    /// non-finite data, a degenerate configuration of lines at a vertex.
    pub fn new(data: &C2Data) -> Result<Self> {
        let v = data.vertices;
        check_triangle(v, "triangle")?;
        for (m, j) in data.jets.iter().enumerate() {
            if j.order() < 3 {
                return Err(Error::Invalid(format!(
                    "vertex {m} needs derivatives up to order 3 for the C² scheme (got {})",
                    j.order()
                )));
            }
        }
        let n = 6;
        let c = centroid(v);
        let mut net = SplitNet::new(n);
        let mut steps = Vec::new();
        let mut record = |net: &mut SplitNet, step, s: usize, ijk: [usize; 3], x: f64| {
            if !x.is_finite() {
                return Err(Error::NonFinite(format!(
                    "ordinate {ijk:?} of subtriangle {s} (check the data)"
                )));
            }
            if net.is_set(s, ijk) {
                return Ok(());
            }
            net.put(s, ijk, x);
            steps.push(StepOrdinate {
                step,
                owners: super::owners(n, s, ijk),
                position: ordinate_position(v, n, s, ijk),
                value: x,
            });
            Ok(())
        };
        let mut joins = [EdgeJoin::Boundary; 3];
        // Step 1.
        for s in 0..3 {
            let (p, q, r) = (v[s], v[(s + 1) % 3], v[(s + 2) % 3]);
            let (jp, jq) = (&data.jets[s], &data.jets[(s + 1) % 3]);
            let e = data.edges[s];
            // (V2): distance ≤ 2 from P_s (i ≥ 4) and from P_{s+1} (j ≥ 4), rows k ≤ 2.
            for ijk in multi_indices(n) {
                let [i, j, k] = ijk;
                if k > 2 {
                    continue;
                }
                if i >= 4 {
                    record(
                        &mut net,
                        C2Step::Vertex,
                        s,
                        ijk,
                        jet_ordinate(jp, q - p, c - p, n, j, k),
                    )?;
                } else if j >= 4 {
                    record(
                        &mut net,
                        C2Step::Vertex,
                        s,
                        ijk,
                        jet_ordinate(jq, p - q, c - q, n, i, k),
                    )?;
                }
            }
            // (V3'): the rings at distance 3. The middle ordinate of the boundary sextic is
            // the κ-weighted mean of the two ends' predictions (the plain mean when both are
            // equally well conditioned; an end whose correction form is nearly degenerate keeps
            // its own prediction).
            let pred_p = jet_ordinate(jp, q - p, c - p, n, 3, 0);
            let pred_q = jet_ordinate(jq, p - q, c - q, n, 3, 0);
            let (mut form_p, mut kappa_p) = ring_form(p, q, r, e.neighbour)?;
            let (mut form_q, mut kappa_q) = ring_form(q, p, r, e.neighbour)?;
            if kappa_p + kappa_q <= 0.0 || !(kappa_p + kappa_q).is_finite() {
                return Err(Error::Degenerate(format!(
                    "the ring corrections at both ends of edge {s} ({p}, {q}) vanish on the edge"
                )));
            }
            joins[s] = if e.neighbour.is_some() {
                EdgeJoin::C2
            } else {
                EdgeJoin::Boundary
            };
            // The guard: a C¹ join where the C² join would amplify far more.
            if let (Some(nb), C2Joins::Guarded) = (e.neighbour, e.joins) {
                let a_p = ring_amplification(&form_p, p, q, r, nb);
                let a_q = ring_amplification(&form_q, q, p, r, nb);
                let h_c2 = (a_p * kappa_p).max(a_q * kappa_q) / (kappa_p + kappa_q);
                if let (Some((fp, b_p)), Some((fq, b_q))) =
                    (c1_ring_forms(p, q, r, nb), c1_ring_forms(q, p, r, nb))
                {
                    let h_c1 = b_p * b_q / (b_p + b_q);
                    if GUARD_FACTOR * h_c1 < h_c2 {
                        (form_p, kappa_p, form_q, kappa_q) = (fp, 1.0 / b_p, fq, 1.0 / b_q);
                        joins[s] = EdgeJoin::C1;
                    }
                }
            }
            let mid = (kappa_q * pred_p + kappa_p * pred_q) / (kappa_p + kappa_q);
            for (jet, a, b, pred, form) in [(jp, p, q, pred_p, form_p), (jq, q, p, pred_q, form_q)]
            {
                let raw = cubic_jet(form);
                let unit = jet_ordinate(&raw, b - a, c - a, n, 3, 0);
                let g = if mid == pred {
                    jet.clone()
                } else {
                    add_jets(jet, &raw, (mid - pred) / unit)
                };
                for (jj, kk) in [(3, 0), (2, 1), (1, 2)] {
                    let x = jet_ordinate(&g, b - a, c - a, n, jj, kk);
                    // Multi-index in T_s: from P_s it is (3, jj, kk); from P_{s+1} (jj, 3, kk).
                    let ijk = if a == p { [3, jj, kk] } else { [jj, 3, kk] };
                    record(&mut net, C2Step::Ring, s, ijk, x)?;
                }
            }
            // (E2): b_{2,2,2} from D_N² f(M) = 30·b(M⁴, N̂, N̂) = base + 11.25·N̂_w²·b_{222}.
            let d = Domain::new(p, q, c)?;
            let nn = d.direction((q - p).perp().normalize());
            let mut trial = net.nets[s].clone();
            trial[index(n, 2, 2)] = 0.0;
            let patch = TrianglePatch::from_points_unchecked(n, trial, None);
            let m = DVec3::new(0.5, 0.5, 0.0);
            let base = patch.mixed_derivative(m, &[nn, nn]);
            let coef = 11.25 * nn.z * nn.z;
            record(
                &mut net,
                C2Step::Edge,
                s,
                [2, 2, 2],
                (e.second - base) / coef,
            )?;
        }
        // b_{3,0,3} on the interior edge P_sC from C¹ (eq. (41)):
        // 3·b_{303}(T_s) = b_{402}(T_s) + b_{312}(T_s) + b_{132}(T_{s−1}).
        for s in 0..3 {
            let x =
                (net.get(s, [4, 0, 2]) + net.get(s, [3, 1, 2]) + net.get((s + 2) % 3, [1, 3, 2]))
                    / 3.0;
            record(&mut net, C2Step::Ring, s, [3, 0, 3], x)?;
        }
        // Steps 2–3: the constant completion.
        let comp = completion();
        let k = DVector::from_iterator(
            comp.known.len(),
            comp.known.iter().map(|&(s, ijk)| net.get(s, ijk)),
        );
        let u = &comp.g * k;
        for (&(s, ijk), &x) in comp.unknown.iter().zip(u.iter()) {
            let [i, j, kk] = ijk;
            let step = if kk == 6 || (kk == 4 && (i == 0 || j == 0)) {
                C2Step::Free
            } else if kk == 3 {
                C2Step::Butterfly
            } else {
                C2Step::Centre
            };
            record(&mut net, step, s, ijk, x)?;
        }
        debug_assert!(net.set.iter().all(|s| s.iter().all(|&b| b)));
        steps.sort_by_key(|o| o.step);
        let patches = [0, 1, 2].map(|s| {
            let d = Domain::new(v[s], v[(s + 1) % 3], c).expect("checked non-degenerate");
            TrianglePatch::from_points_unchecked(n, net.nets[s].clone(), Some(d))
        });
        Ok(C2Split {
            vertices: v,
            patches,
            steps,
            joins,
        })
    }

    /// How each edge s (from P_s to P_{s+1}) joins its neighbour: C² unless the guard made
    /// it C¹ (see [`C2Joins`]).
    pub fn joins(&self) -> [EdgeJoin; 3] {
        self.joins
    }

    /// The vertices P0, P1, P2.
    pub fn vertices(&self) -> [DVec2; 3] {
        self.vertices
    }

    /// The sextic patches over (P_s, P_{s+1}, C), with their domains.
    pub fn patches(&self) -> &[TrianglePatch<f64>; 3] {
        &self.patches
    }

    /// Every distinct ordinate once, by step, with the step that set it.
    pub fn construction(&self) -> &[StepOrdinate<C2Step>] {
        &self.steps
    }

    /// The ordinates set by one step.
    pub fn step(&self, step: C2Step) -> impl Iterator<Item = &StepOrdinate<C2Step>> {
        self.steps.iter().filter(move |o| o.step == step)
    }

    /// The interpolant's value at p.
    pub fn value(&self, p: DVec2) -> f64 {
        let d = Domain::new(self.vertices[0], self.vertices[1], self.vertices[2])
            .expect("checked non-degenerate");
        let (s, u) = super::c1::sub_barycentric(d.barycentric(p));
        self.patches[s].eval(u)
    }
}
