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
//! * [`SplineSpace::analyze`]: the rank of the system on the exact vertex coordinates (a
//!   float is taken as the rational it is), the dimension, a minimal determining set (global
//!   ordinates that can be chosen freely; the first triangle's ordinates among them), and how
//!   the rank is known ([`Certainty`]).
//!
//! # Exactness
//! * **Exact rational elimination** ([`super::exact`], [`SplineSpace::analyze_rational`]):
//!   fraction-free elimination over ℚ, a proof; used up to [`RATIONAL_ORDINATES`] local
//!   ordinates, whose cost grows fast with the size and with r.
//! * **Rank modulo primes** ([`modular`], [`SplineSpace::analyze_modular`]): the same rows,
//!   made integer and reduced modulo random primes p ∈ [2⁶¹, 2⁶²), in sparse elimination.
//!   For every p, rank_p ≤ rank_ℚ, so `ordinates − max_p rank_p` is a proven **upper** bound
//!   of the dimension. It is **exact** (a [`Certainty::Proven`]) when it meets a proven lower
//!   bound: Schumaker's bound below (simply connected triangulations; by Hong 1991 it is
//!   the dimension for n ≥ 3r + 2, so this is the rule on large generic meshes), or the rank
//!   equal to the number of non-zero rows, or Hadamard's bound of the minors below a prime
//!   used (which then divides no non-zero minor). Otherwise the rank is exact unless every
//!   prime divides a fixed non-zero minor M; with `|M| ≤ 2^L` (Hadamard) at most ⌊L/61⌋
//!   primes ≥ 2⁶¹ do, among more than 2⁵⁵ primes in the range, so k random primes all fail
//!   with probability at most `(⌊L/61⌋ / 2⁵⁵)^k` ([`Certainty::Probabilistic`]; the module
//!   [`modular`] has the details). Then, up to [`PROOF_ORDINATES`], exact rational
//!   elimination is run after all, so every space of that size is proven.
//! * A probabilistic answer can only be too *large* a dimension (a bad prime loses rank);
//!   special positions such as Morgan–Scott, where the true dimension exceeds the generic
//!   one, are never missed by it.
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

pub mod modular;
mod projector;
mod task;
pub use projector::{DragColumn, Projector};
pub use task::AnalysisTask;

use super::exact::{Echelon, IntRow};
use super::mesh::Triangulation;
use super::{TrianglePatch, index, multi_indices, ordinate_count};
use crate::bernstein::check_degree;
use crate::point::Point;
use crate::{Error, Result};
use glam::DVec2;
use modular::{Elimination, ModRank};
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{FromPrimitive, Num, One, Zero};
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

/// The largest number of entries of the C^r conditions whose rank is computed (see
/// [`check_condition_size`]): the local ordinates bound the unknowns, but a condition of
/// order k has (k+1)(k+2)/2 + 1 entries, so for large r the conditions outgrow them (the
/// Clough–Tocher split at n = 100, r = 99 has 13.8 million for 15 453 local ordinates) and
/// the elimination becomes dense: the split at n = 50, r = 49 (948 444 entries) takes about
/// 8 s in the release build on a shared 2-core machine (`benches/dimension.rs`).
pub const MAX_CONDITION_ENTRIES: usize = 1_000_000;

/// The number of entries of the C^r conditions over `interior_edges` interior edges,
/// `interior_edges · Σ_{k=1}^{r} (n−k+1)·((k+1)(k+2)/2 + 1)`, checked against
/// [`MAX_CONDITION_ENTRIES`] ([`Error::TooLarge`] naming the edges, n and r).
pub fn check_condition_size(interior_edges: usize, n: usize, r: usize) -> Result<usize> {
    let per_edge = (1..=r.min(n)).try_fold(0usize, |acc, k| {
        (n - k + 1)
            .checked_mul((k + 1) * (k + 2) / 2 + 1)
            .and_then(|e| acc.checked_add(e))
    });
    let entries = per_edge
        .and_then(|e| e.checked_mul(interior_edges))
        .unwrap_or(usize::MAX);
    if entries > MAX_CONDITION_ENTRIES {
        return Err(Error::too_large(
            format!(
                "dimension: {interior_edges} interior edge(s) with degree {n} and smoothness \
                 {r} give C^r conditions whose number of entries"
            ),
            entries,
            MAX_CONDITION_ENTRIES,
        ));
    }
    Ok(entries)
}

/// The largest C^r system whose dimension is computed: at most this many local ordinates,
/// #triangles · (n+1)(n+2)/2 (the unknowns before C⁰ identification; the conditions are
/// fewer). The one home of this limit: `blossom dimension` and the editor's dimension panel
/// both check it with [`check_exact_size`] (through [`SplineSpace::exact_report`]).
///
/// Above [`RATIONAL_ORDINATES`] the rank is computed modulo word-size primes ([`modular`]);
/// sparse elimination in a nested-dissection order keeps the cost low on meshes: S₅¹ on
/// 2194 Delaunay triangles (46 074 local ordinates) takes about 0.2 s in the release build
/// (`benches/dimension.rs`). Large smoothness is limited by [`MAX_CONDITION_ENTRIES`].
pub const MAX_EXACT_ORDINATES: usize = 200_000;

/// Up to this many local ordinates [`SplineSpace::analyze`] uses exact rational elimination
/// (a proof, and the exact [`Analysis::spline_from_free`]) without trying primes first.
pub const RATIONAL_ORDINATES: usize = 1_000;

/// Up to this many local ordinates [`SplineSpace::analyze`] falls back on exact rational
/// elimination when the modular rank is not proven by a lower bound (the former limit of
/// the exact path: at most about a minute in a debug build, most with large r).
pub const PROOF_ORDINATES: usize = 3_000;

/// The number of random primes [`SplineSpace::analyze`] uses above [`RATIONAL_ORDINATES`].
pub const PRIMES: usize = 2;

/// Why a modular rank is known to be the rational rank.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProofReason {
    /// The rank mod p equals the number of non-zero rows, the largest the rank can be.
    RowsIndependent,
    /// ordinates − rank mod p (an upper bound of the dimension) equals Schumaker's lower
    /// bound (simply connected triangulations).
    SchumakerLowerBound,
    /// Hadamard's bound of the minors is below one of the primes, which therefore divides
    /// no non-zero minor.
    HadamardBound,
}

/// How the rank (hence the dimension) of an [`Analysis`] is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Certainty {
    /// Fraction-free elimination over ℚ: a proof.
    ExactRational,
    /// The rank modulo `primes` primes, proven equal to the rational rank by `reason`.
    Proven {
        /// How many primes were used.
        primes: usize,
        /// The proof.
        reason: ProofReason,
    },
    /// The largest rank modulo `primes` independent random primes in [2⁶¹, 2⁶²): it is never
    /// above the rational rank (the dimension never below the truth), and it is the rational
    /// rank with probability at least 1 − 2^`log2_failure` (see [`modular`]).
    Probabilistic {
        /// How many primes were used.
        primes: usize,
        /// log₂ of the bound on the failure probability (≤ 0).
        log2_failure: f64,
    },
    /// The largest rank modulo chosen (not random) primes: a lower bound of the rational
    /// rank, so the dimension is an upper bound, without a probability.
    RankLowerBound {
        /// How many primes were used.
        primes: usize,
    },
}

impl Certainty {
    /// Whether the dimension is proven exact.
    pub fn is_proof(&self) -> bool {
        matches!(self, Certainty::ExactRational | Certainty::Proven { .. })
    }

    /// A short name: "exact rational elimination", "modular rank, proven",
    /// "modular rank, probabilistic" or "modular rank, upper bound of the dimension".
    pub fn method(&self) -> &'static str {
        match self {
            Certainty::ExactRational => "exact rational elimination",
            Certainty::Proven { .. } => "modular rank, proven",
            Certainty::Probabilistic { .. } => "modular rank, probabilistic",
            Certainty::RankLowerBound { .. } => "modular rank, upper bound of the dimension",
        }
    }

    /// log₂ of the bound on the probability that the dimension is wrong (−∞ for a proof,
    /// `None` when no probability is known).
    pub fn failure_log2(&self) -> Option<f64> {
        match self {
            Certainty::ExactRational | Certainty::Proven { .. } => Some(f64::NEG_INFINITY),
            Certainty::Probabilistic { log2_failure, .. } => Some(*log2_failure),
            Certainty::RankLowerBound { .. } => None,
        }
    }

    /// The statement, in words.
    pub fn describe(&self) -> String {
        let pl = |k: usize| if k == 1 { "prime" } else { "primes" };
        match *self {
            Certainty::ExactRational => "proof: exact rational elimination".into(),
            Certainty::Proven { primes, reason } => {
                let why = match reason {
                    ProofReason::RowsIndependent => {
                        "all conditions are independent modulo a prime, so over the rationals"
                    }
                    ProofReason::SchumakerLowerBound => {
                        "the modular rank gives dim ≤ d and Schumaker's lower bound dim ≥ d"
                    }
                    ProofReason::HadamardBound => {
                        "Hadamard's bound of the minors is below the primes, none can divide one"
                    }
                };
                format!("proof: rank modulo {primes} {} ({why})", pl(primes))
            }
            Certainty::Probabilistic {
                primes,
                log2_failure,
            } => format!(
                "exact with probability ≥ 1 − 2^{:.0} (rank modulo {primes} random {} in \
                 [2^61, 2^62)); the dimension is never below the true one",
                log2_failure.ceil(),
                pl(primes)
            ),
            Certainty::RankLowerBound { primes } => format!(
                "upper bound of the dimension (rank modulo {primes} chosen {}, not proven)",
                pl(primes)
            ),
        }
    }
}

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

/// What every modular elimination of a space starts from: the integer data of each interior
/// edge ([`SplineSpace::edge_data`]), the columns of each condition and the column order.
#[derive(Debug, Clone)]
struct ModularSetup {
    edges: Vec<[BigInt; 4]>,
    columns: Vec<Vec<usize>>,
    order: Vec<usize>,
}

/// Analysis of a spline space: rank, dimension, determining set and how they are known.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Global ordinates (unknowns of the C^r system).
    pub ordinates: usize,
    /// Number of C^r conditions (rows).
    pub conditions: usize,
    /// Rank of the conditions: proven or exact with the probability [`Analysis::certainty`]
    /// states, and never above the rational rank.
    pub rank: usize,
    /// dim S_n^r = ordinates − rank.
    pub dimension: usize,
    /// A minimal determining set: global ordinates (increasing in discovery order) whose
    /// values can be chosen freely and determine the spline; the first triangle's ordinates
    /// are among them. From the modular rank it is a determining set mod p, and one over ℚ
    /// whenever the rank is the rational rank.
    pub determining_set: Vec<usize>,
    /// How the rank is known.
    pub certainty: Certainty,
    /// The exact echelon form (exact rational elimination only).
    echelon: Option<Echelon>,
    col_of: Vec<usize>,
}

impl Analysis {
    /// The exact spline (global ordinates) with the given values on the determining set; an
    /// error for an analysis without the exact echelon form (the modular rank).
    pub fn spline_from_free(&self, values: &[BigRational]) -> Result<Vec<BigRational>> {
        let Some(echelon) = &self.echelon else {
            return Err(Error::Invalid(format!(
                "an exact spline from the determining set needs exact rational elimination; \
                 this analysis ({} ordinates) is a {}",
                self.ordinates,
                self.certainty.method()
            )));
        };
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
        let x = echelon.kernel_vector(&by_col);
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

    /// The global id of the ordinate of triangle t with exponents (ea at a, eb at b, ex at
    /// its third vertex), for the edge ab.
    fn edge_gid(&self, t: usize, a: usize, b: usize, ea: usize, eb: usize, ex: usize) -> usize {
        let tri = self.mesh.triangles()[t];
        let mut ex3 = [0usize; 3];
        for m in 0..3 {
            ex3[m] = if tri[m] == a {
                ea
            } else if tri[m] == b {
                eb
            } else {
                ex
            };
        }
        self.tri_ids[t][index(self.n, ex3[1], ex3[2])]
    }

    /// Per interior edge (in edge order), the integers `[A, A1, A2, A3]` of its conditions:
    /// u0 = (A1, A2, A3)/A are the barycentric coordinates of the right triangle's third
    /// vertex d with respect to the left one (a, b, c), A = 2·area(a, b, c) and A_m the same
    /// with d in place of the m-th vertex, all four scaled by one rational to coprime
    /// integers.
    fn edge_data(&self) -> Vec<[BigInt; 4]> {
        let area2 = |p: &[BigRational; 2], q: &[BigRational; 2], s: &[BigRational; 2]| {
            (&q[0] - &p[0]) * (&s[1] - &p[1]) - (&q[1] - &p[1]) * (&s[0] - &p[0])
        };
        let pts: Vec<[BigRational; 2]> = (0..self.mesh.points().len())
            .map(|v| self.mesh.exact_point(v))
            .collect();
        let mut out = Vec::new();
        for e in self.mesh.edges() {
            let Some(right) = e.right else { continue };
            let left = e.left;
            let third = |t: usize| e.opposite(&self.mesh.triangles()[t]);
            let (pa, pb, pc, pd) = (&pts[e.a], &pts[e.b], &pts[third(left)], &pts[third(right)]);
            let q = [
                area2(pa, pb, pc),
                area2(pd, pb, pc),
                area2(pa, pd, pc),
                area2(pa, pb, pd),
            ];
            let lcm = q.iter().fold(BigInt::one(), |acc, x| acc.lcm(x.denom()));
            let mut ints = q.map(|x| x.numer() * (&lcm / x.denom()));
            let g = ints.iter().fold(BigInt::zero(), |acc, x| acc.gcd(x));
            if !g.is_zero() && !g.is_one() {
                for x in ints.iter_mut() {
                    *x /= &g;
                }
            }
            out.push(ints);
        }
        out
    }

    /// The columns (global ordinates) of every C^r condition, in the order of
    /// [`Self::conditions_exact`] (structural: all (k+1)(k+2)/2 + 1 entries).
    fn condition_columns(&self) -> Vec<Vec<usize>> {
        let (n, r) = (self.n, self.r);
        let mut rows = Vec::new();
        for e in self.mesh.edges() {
            let Some(right) = e.right else { continue };
            let (a, b, left) = (e.a, e.b, e.left);
            for k in 1..=r {
                for j in 0..=n - k {
                    let i = n - k - j;
                    let mut row = vec![self.edge_gid(right, a, b, i, j, k)];
                    for l3 in 0..=k {
                        for l2 in 0..=k - l3 {
                            let l1 = k - l2 - l3;
                            row.push(self.edge_gid(left, a, b, i + l1, j + l2, l3));
                        }
                    }
                    rows.push(row);
                }
            }
        }
        rows
    }

    /// The C^r conditions modulo the prime of `field`, each row multiplied by A^k (integer
    /// rows of the same span, see [`Self::edge_data`]): the right triangle's entry is A^k,
    /// the left one's −k!/(l1! l2! l3!) · A1^l1 A2^l2 A3^l3, in the column order of
    /// `columns` ([`Self::condition_columns`]).
    fn conditions_modular(
        &self,
        edges: &[[BigInt; 4]],
        columns: &[Vec<usize>],
        f: &modular::Field,
    ) -> Vec<modular::ModRow> {
        let (n, r) = (self.n, self.r);
        let one = f.from_u64(1);
        let mut fact = vec![one; r + 1];
        for k in 1..=r {
            fact[k] = f.mul(fact[k - 1], f.from_u64(k as u64));
        }
        // p > 2⁶¹ > r: the factorials are invertible.
        let ifact: Vec<u64> = fact.iter().map(|&x| f.inv(x).unwrap_or(0)).collect();
        let mut out = Vec::with_capacity(columns.len());
        let mut cols = columns.iter();
        for ints in edges {
            let res = ints.each_ref().map(|x| f.from_bigint(x));
            let pw: Vec<Vec<u64>> = res
                .iter()
                .map(|&x| {
                    let mut v = vec![one; r + 1];
                    for p in 1..=r {
                        v[p] = f.mul(v[p - 1], x);
                    }
                    v
                })
                .collect();
            for k in 1..=r {
                for _ in 0..=n - k {
                    let Some(c) = cols.next() else {
                        return out;
                    };
                    let mut vals = Vec::with_capacity(c.len());
                    vals.push(pw[0][k]);
                    for l3 in 0..=k {
                        for l2 in 0..=k - l3 {
                            let l1 = k - l2 - l3;
                            let m = f.mul(f.mul(fact[k], ifact[l1]), f.mul(ifact[l2], ifact[l3]));
                            let v = f.mul(m, f.mul(pw[1][l1], f.mul(pw[2][l2], pw[3][l3])));
                            vals.push(f.sub(0, v));
                        }
                    }
                    out.push(modular::ModRow {
                        cols: c.clone(),
                        vals,
                    });
                }
            }
        }
        out
    }

    /// An upper bound L of Σ_rows log₂ ‖row‖₂ for the integer rows of
    /// [`Self::conditions_modular`]: a row of order k has 1 + (k+1)(k+2)/2 entries, each at
    /// most max(|A|^k, 3^k · max_m |A_m|^k) in absolute value (the multinomials of order k
    /// sum to 3^k).
    fn log2_hadamard(&self, edges: &[[BigInt; 4]]) -> f64 {
        let (n, r) = (self.n, self.r);
        let mut total = 0.0;
        for ints in edges {
            let ba = ints[0].bits() as f64;
            let bm = ints[1..].iter().map(|x| x.bits()).max().unwrap_or(0) as f64;
            let per = ba.max(3f64.log2() + bm);
            for k in 1..=r {
                let len = 1 + (k + 1) * (k + 2) / 2;
                total += (n - k + 1) as f64 * (0.5 * (len as f64).log2() + k as f64 * per);
            }
        }
        // Slack for the rounding of the f64 sums.
        total * (1.0 + 1e-12) + 1e-6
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
            let third = |t: usize| e.opposite(&self.mesh.triangles()[t]);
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

    /// The exact rank, dimension and a minimal determining set, with how the rank is known
    /// ([`Certainty`]): exact rational elimination up to [`RATIONAL_ORDINATES`] local
    /// ordinates; above, the rank modulo [`PRIMES`] random primes ([`Self::analyze_modular`]),
    /// which is a proof when it meets a lower bound of the dimension; when it does not and
    /// the space has at most [`PROOF_ORDINATES`] local ordinates, exact rational elimination
    /// after all. No size check: see [`Self::exact_report`].
    pub fn analyze(&self) -> Analysis {
        let local = self.local_ordinates();
        if local <= RATIONAL_ORDINATES {
            return self.analyze_rational();
        }
        let m = self.analyze_modular(PRIMES);
        if m.certainty.is_proof() || local > PROOF_ORDINATES {
            m
        } else {
            self.analyze_rational()
        }
    }

    /// #triangles · (n+1)(n+2)/2, the size that [`check_exact_size`] limits.
    fn local_ordinates(&self) -> usize {
        self.mesh.triangles().len() * ordinate_count(self.n)
    }

    /// The exact analysis by fraction-free rational elimination ([`super::exact`]), whatever
    /// the size; [`Certainty::ExactRational`].
    pub fn analyze_rational(&self) -> Analysis {
        let (col_of, rows) = self.rational_rows();
        let mut ech = Echelon::new(self.count);
        let count = rows.len();
        for row in rows {
            ech.insert(row);
        }
        self.rational_conclusion(ech, col_of, count)
    }

    /// The exact conditions as integer rows (each condition of order k multiplied by A^k,
    /// the same rows as [`Self::conditions_modular`] without the reduction: no rational
    /// arithmetic), with each global ordinate mapped to its elimination column: reverse
    /// discovery order, so that pivots (determined ordinates) are taken late in the discovery
    /// and the first triangles stay free. Returns (column of each ordinate, rows).
    fn rational_rows(&self) -> (Vec<usize>, Vec<IntRow>) {
        let mut col_of = vec![0usize; self.count];
        for (pos, &id) in self.discovery.iter().enumerate() {
            col_of[id] = self.count - 1 - pos;
        }
        let (n, r) = (self.n, self.r);
        let edges = self.edge_data();
        let columns = self.condition_columns();
        // Multinomials k!/(l1! l2! l3!) as binomial products.
        let binom = |a: usize, b: usize| -> BigInt {
            (0..b).fold(BigInt::one(), |acc, i| acc * (a - i) / (i + 1))
        };
        let mut rows = Vec::with_capacity(columns.len());
        let mut cols = columns.iter();
        for ints in &edges {
            let pw: Vec<Vec<BigInt>> = ints
                .iter()
                .map(|x| {
                    let mut v = vec![BigInt::one(); r + 1];
                    for p in 1..=r {
                        v[p] = &v[p - 1] * x;
                    }
                    v
                })
                .collect();
            for k in 1..=r {
                for _ in 0..=n - k {
                    let Some(c) = cols.next() else {
                        return (col_of, rows);
                    };
                    let mut entries = Vec::with_capacity(c.len());
                    entries.push((col_of[c[0]], pw[0][k].clone()));
                    let mut at = c[1..].iter();
                    for l3 in 0..=k {
                        for l2 in 0..=k - l3 {
                            let l1 = k - l2 - l3;
                            let m = binom(k, l1) * binom(k - l1, l2);
                            let v = m * &pw[1][l1] * &pw[2][l2] * &pw[3][l3];
                            if let Some(&id) = at.next() {
                                entries.push((col_of[id], -v));
                            }
                        }
                    }
                    rows.push(IntRow::from_integers(entries));
                }
            }
        }
        (col_of, rows)
    }

    /// The analysis once every row of [`Self::rational_rows`] is in `ech`.
    fn rational_conclusion(&self, ech: Echelon, col_of: Vec<usize>, rows: usize) -> Analysis {
        let mut free: Vec<usize> = ech.free_columns();
        free.reverse(); // increasing discovery position
        let determining_set = free
            .iter()
            .map(|&c| self.discovery[self.count - 1 - c])
            .collect();
        Analysis {
            ordinates: self.count,
            conditions: rows,
            rank: ech.rank(),
            dimension: self.count - ech.rank(),
            determining_set,
            certainty: Certainty::ExactRational,
            echelon: Some(ech),
            col_of,
        }
    }

    /// The analysis from the rank modulo `primes` (at least 1) primes drawn at random among
    /// the primes in [2⁶¹, 2⁶²) ([`modular`]), whatever the size.
    pub fn analyze_modular(&self, primes: usize) -> Analysis {
        let ps: Vec<u64> = (0..primes.max(1))
            .map(|_| modular::random_prime())
            .collect();
        self.modular_analysis(&ps, true)
            .expect("random_prime gives primes in range")
    }

    /// [`Self::analyze_modular`] with given primes (reproducible; each must be an odd prime
    /// below 2⁶², else an error naming it). The failure probability of [`Certainty`] assumes
    /// random primes; with chosen ones the certainty says only that the result is a
    /// lower bound of the rank, unless a lower bound of the dimension proves it.
    pub fn analyze_modular_with_primes(&self, primes: &[u64]) -> Result<Analysis> {
        if primes.is_empty() {
            return Err(Error::Invalid(
                "modular rank: at least one prime is needed".into(),
            ));
        }
        self.modular_analysis(primes, false)
    }

    /// The column order of the modular elimination: nested dissection of the abscissae, the
    /// first triangle's ordinates last (so that they stay free).
    fn elimination_order(&self, columns: &[Vec<usize>]) -> Vec<usize> {
        let abs: Vec<[f64; 2]> = self.abscissae().iter().map(|p| [p.x, p.y]).collect();
        let last: Vec<usize> = self
            .tri_ids
            .first()
            .map(|ids| {
                let mut v = ids.clone();
                v.sort_unstable();
                v.dedup();
                v
            })
            .unwrap_or_default();
        modular::dissection_order(&abs, columns, &last)
    }

    fn modular_analysis(&self, primes: &[u64], random: bool) -> Result<Analysis> {
        let fields = modular::fields(primes).map_err(|p| {
            Error::Invalid(format!(
                "modular rank: {p} is not an odd prime below 2^62 (primes {primes:?})"
            ))
        })?;
        let setup = self.modular_setup();
        let results = modular::eliminate_many(&fields, self.count, &setup.order, |f| {
            self.conditions_modular(&setup.edges, &setup.columns, f)
        });
        Ok(self.modular_conclusion(&setup.edges, setup.columns.len(), &fields, results, random))
    }

    /// What every modular elimination of this space starts from.
    fn modular_setup(&self) -> ModularSetup {
        let edges = self.edge_data();
        let columns = self.condition_columns();
        let order = self.elimination_order(&columns);
        ModularSetup {
            edges,
            columns,
            order,
        }
    }

    /// The elimination of the conditions modulo the prime of `field`, not yet run.
    fn modular_elimination(&self, setup: &ModularSetup, field: modular::Field) -> Elimination {
        let rows = self.conditions_modular(&setup.edges, &setup.columns, &field);
        Elimination::new(&rows, self.count, &setup.order, field)
    }

    /// The analysis from the ranks modulo the primes of `fields` (`results`, one each) of
    /// the `conditions` rows, with the certainty that they allow.
    fn modular_conclusion(
        &self,
        edges: &[[BigInt; 4]],
        conditions: usize,
        fields: &[modular::Field],
        results: Vec<ModRank>,
        random: bool,
    ) -> Analysis {
        // rank_p ≤ rank over ℚ for every p: the largest is the best lower bound.
        let best = results
            .iter()
            .max_by_key(|m| m.rank)
            .cloned()
            .unwrap_or(ModRank {
                prime: 0,
                rank: 0,
                free_columns: (0..self.count).collect(),
                pivot_rows: Vec::new(),
            });
        let dimension = self.count - best.rank;
        let k = fields.len();
        let schumaker = Topology::of(&self.mesh)
            .simply_connected()
            .then(|| schumaker_lower_bound(&self.mesh, self.n, self.r));
        let log2_h = self.log2_hadamard(edges);
        // Every row is non-zero over ℚ (its entry of the right triangle is A^k ≠ 0).
        let certainty = if best.rank == conditions {
            Certainty::Proven {
                primes: k,
                reason: ProofReason::RowsIndependent,
            }
        } else if schumaker == Some(dimension as i64) {
            Certainty::Proven {
                primes: k,
                reason: ProofReason::SchumakerLowerBound,
            }
        } else if log2_h < fields.iter().map(|f| f.floor_log2()).max().unwrap_or(0) as f64 {
            // |M| ≤ 2^L < 2^⌊log₂ p⌋ ≤ p: p cannot divide a non-zero minor.
            Certainty::Proven {
                primes: k,
                reason: ProofReason::HadamardBound,
            }
        } else if random {
            Certainty::Probabilistic {
                primes: k,
                log2_failure: modular::failure_log2(log2_h, k),
            }
        } else {
            Certainty::RankLowerBound { primes: k }
        };
        let mut disc_pos = vec![0usize; self.count];
        for (pos, &id) in self.discovery.iter().enumerate() {
            disc_pos[id] = pos;
        }
        let mut determining_set = best.free_columns;
        determining_set.sort_unstable_by_key(|&id| disc_pos[id]);
        Analysis {
            ordinates: self.count,
            conditions,
            rank: best.rank,
            dimension,
            determining_set,
            certainty,
            echelon: None,
            col_of: Vec::new(),
        }
    }

    /// The least-change projector onto the space (f64; see [`Projector`]). The sparse
    /// factor on the rows that one elimination modulo a random prime finds independent,
    /// accepted when a projected test vector satisfies every condition to
    /// [`PROJECTOR_RESIDUAL`] (a second prime is tried once); otherwise, up to
    /// [`DENSE_PROJECTOR_UNKNOWNS`] global ordinates, a dense SVD with the relative singular
    /// value threshold 1e−9; above, an error.
    pub fn projector(&self) -> Result<Projector> {
        let rows = self.conditions_f64();
        if rows.is_empty() {
            return Projector::from_independent_rows(&[], self.count);
        }
        let setup = self.modular_setup();
        for _ in 0..2 {
            let Some(field) = modular::Field::new(modular::random_prime()) else {
                continue;
            };
            let mut elimination = self.modular_elimination(&setup, field);
            elimination.run(usize::MAX);
            let rank = elimination.finish();
            let independent: Vec<Vec<(usize, f64)>> =
                rank.pivot_rows.iter().map(|&i| rows[i].clone()).collect();
            if let Ok(p) = Projector::from_independent_rows(&independent, self.count)
                && p.residual(&rows) <= PROJECTOR_RESIDUAL
            {
                return Ok(p);
            }
        }
        if self.count <= DENSE_PROJECTOR_UNKNOWNS {
            return Ok(Projector::from_rows(&rows, self.count, 1e-9));
        }
        Err(Error::Invalid(format!(
            "S_{}^{}: the C^{} conditions are too ill-conditioned in floating point for the \
             sparse projector, and {} ordinates exceed the dense limit {}",
            self.n, self.r, self.r, self.count, DENSE_PROJECTOR_UNKNOWNS
        )))
    }

    /// The full report of the exact dimension beside Farin's and Schumaker's counts.
    pub fn report(&self) -> DimensionReport {
        self.report_of(self.analyze())
    }

    /// The report of an analysis of this space (from [`Self::analyze`] or an
    /// [`AnalysisTask`]).
    pub fn report_of(&self, analysis: Analysis) -> DimensionReport {
        DimensionReport::new(&self.mesh, self.n, self.r, analysis)
    }

    /// [`Self::report`] after [`check_exact_size`] and [`check_condition_size`]: the dimension
    /// of a space within [`MAX_EXACT_ORDINATES`] and [`MAX_CONDITION_ENTRIES`] (with its
    /// [`Certainty`]), else the size error (before the conditions are built).
    pub fn exact_report(&self) -> Result<DimensionReport> {
        self.check_sizes()?;
        Ok(self.report())
    }

    /// [`check_exact_size`] and [`check_condition_size`] for this space.
    fn check_sizes(&self) -> Result<()> {
        check_exact_size(self.mesh.triangles().len(), self.n)?;
        let interior = self.mesh.edges().iter().filter(|e| e.is_interior()).count();
        check_condition_size(interior, self.n, self.r)?;
        Ok(())
    }

    /// [`Self::analyze`] as a task done in steps ([`AnalysisTask`]) after the size checks of
    /// [`Self::exact_report`]: for a caller that must stay responsive without threads.
    pub fn analysis_task(&self) -> Result<AnalysisTask> {
        self.check_sizes()?;
        Ok(AnalysisTask::new(self.clone()))
    }
}

/// The largest [`Projector::residual`] on all the conditions (the dependent ones too) that
/// [`SplineSpace::projector`] accepts.
pub const PROJECTOR_RESIDUAL: f64 = 1e-8;

/// The most global ordinates for which [`SplineSpace::projector`] falls back to a dense SVD.
pub const DENSE_PROJECTOR_UNKNOWNS: usize = 3000;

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

    /// How the dimension is known (proof or probability).
    pub fn certainty(&self) -> &Certainty {
        &self.analysis.certainty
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
                exact: sp.analyze_rational().dimension,
                closed_form: dim_clough_tocher(n, r),
                printed: rho_printed(n, r).map(|p| bar(n as i64 + 1) + p),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests;
