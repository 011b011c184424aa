//! The least-change projection onto a C^r spline space, in f64: what the editor applies on
//! every mouse move while an ordinate is dragged.
//!
//! The space is the kernel of the C^r conditions `A x = 0` (Theorem 5 on every interior
//! edge; see the parent module). The orthogonal projector onto it is
//!
//! `P = I − Aᵀ (A Aᵀ)⁺ A`,
//!
//! the nearest spline in the Euclidean norm of the global ordinates. Two ways to apply it:
//!
//! * **Sparse** ([`Projector::from_independent_rows`], the default of
//!   [`super::SplineSpace::projector`]): the rows of A are linearly dependent around interior
//!   vertices, so `A Aᵀ` is singular. One sparse elimination modulo a random 61-bit prime
//!   picks `rank` rows that are independent over ℚ (a minor that is non-zero mod p is a
//!   non-zero integer), and they span the row space unless the prime divides a non-zero
//!   minor (the chance bounded in [`super::modular`]; a residual check of a projected test
//!   vector on all the rows, in [`super::SplineSpace::projector`], catches it). With Â
//!   those rows, each normalised to unit length, `P = I − Âᵀ G⁻¹ Â` with `G = Â Âᵀ`
//!   symmetric positive definite. `G⁻¹ Â x` is the least-squares solution z of `Âᵀ z ≈ x`,
//!   computed from a sparse QR factorisation `Âᵀ = Q R` (faer, with its fill-reducing column
//!   ordering) built once. QR rather than a Cholesky factor of G: G squares the condition
//!   number, and near-singular vertices of random meshes make it large (on 270 random
//!   Delaunay triangles, S₆², the Cholesky route met the conditions to 2·10⁻⁶, the QR route
//!   to 4·10⁻¹¹). A projection costs one application of Qᵀ, one triangular solve with R and
//!   one product with Âᵀ. Where that leaves a residual above [`REFINE_RESIDUAL`] (high
//!   smoothness, whose conditions hold high powers of barycentric coordinates), the
//!   correction is applied a second time (iterative refinement). Where even that misses the
//!   conditions by more than [`INDEPENDENT_RESIDUAL`], the exact row space is not
//!   representable in f64 at this position (e.g. S₁₅⁶ on a random mesh: 10⁻²), and the
//!   sparse projector is refused.
//! * **Dense** ([`Projector::from_rows`]): an SVD of the row-normalised conditions, with the
//!   numerical rank from a relative threshold on the singular values; kept for conditions
//!   whose independence is not known, and as the fallback when the sparse factor fails.
//!
//! Keeping the dragged ordinates fixed (`project_fixed`): among the splines y with
//! `y_f = x_f`, the nearest to x is `y = Px + P E_f μ` with `P_ff μ = x_f − (Px)_f` (Lagrange
//! multipliers of the constraints; `P_ff` the k × k block of P on the fixed ordinates,
//! pseudo-inverted when the fixed values are incompatible, then met in the least-squares
//! sense). The columns `P e_f` come from the same batch of solves as `Px`.
//!
//! The later frames of a drag need no solve at all ([`DragColumn`]): when y is already in
//! the space and only the dragged ordinate's target changes to v, the nearest spline with
//! `y_f = v` is `y + (v − y_f) · P e_f / (P e_f)_f` (the formula above with k = 1 and
//! `Py = y`), one scaled column added, O(N) per frame. `(P e_f)_f = ‖P e_f‖² > 0` because the
//! constants lie in the space.

use crate::point::Point;
use crate::{Error, Result};
use faer::linalg::solvers::SolveLstsq;
use faer::sparse::linalg::solvers::Qr;
use faer::sparse::{SparseColMat, Triplet};
use std::sync::Arc;

/// The largest [`Projector::residual`] on its own rows that
/// [`Projector::from_independent_rows`] accepts.
pub const INDEPENDENT_RESIDUAL: f64 = 1e-8;

/// Above this residual after one correction, [`Projector::from_independent_rows`] applies
/// the correction twice (one step of iterative refinement; on random meshes at S₁₅⁴ it takes
/// the residual from 10⁻⁷ to 10⁻¹⁰).
pub const REFINE_RESIDUAL: f64 = 1e-12;

/// The least-change (orthogonal) projection onto the kernel of a set of linear conditions,
/// in f64 (see the module documentation): `project(x)` is the element of the kernel nearest
/// to x in the Euclidean norm. Built once per space; cheap to clone (the factor is shared).
#[derive(Debug, Clone)]
pub struct Projector {
    n: usize,
    rank: usize,
    /// How many times the sparse correction is applied (2: one step of refinement).
    passes: usize,
    kind: Arc<Kind>,
}

#[derive(Debug)]
enum Kind {
    /// Orthonormal basis of the row space, `rank` rows of length n.
    Dense(Vec<Vec<f64>>),
    /// Independent unit rows Â (sorted columns, no repeats) and the QR factors of Âᵀ.
    Sparse {
        rows: Vec<Vec<(usize, f64)>>,
        qr: Qr<usize, f64>,
    },
}

/// Each row divided by its length, columns sorted and repeated columns summed; zero rows
/// (after summing) are dropped.
fn normalise(rows: &[Vec<(usize, f64)>]) -> Vec<Vec<(usize, f64)>> {
    rows.iter()
        .filter_map(|row| {
            let mut r = row.clone();
            r.sort_unstable_by_key(|x| x.0);
            r.dedup_by(|later, kept| {
                if later.0 == kept.0 {
                    kept.1 += later.1;
                    true
                } else {
                    false
                }
            });
            r.retain(|x| x.1 != 0.0);
            let norm = r.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return None;
            }
            for x in r.iter_mut() {
                x.1 /= norm;
            }
            Some(r)
        })
        .collect()
}

impl Projector {
    /// From sparse rows over `n` unknowns, by a dense SVD; singular values below
    /// `rel_tol·σ_max` count as 0. Cost O(m n min(m, n)): for a few thousand unknowns.
    pub fn from_rows(rows: &[Vec<(usize, f64)>], n: usize, rel_tol: f64) -> Projector {
        let rows = normalise(rows);
        let m = rows.len();
        let mut q = Vec::new();
        if m > 0 && n > 0 {
            let mut a = nalgebra::DMatrix::<f64>::zeros(m, n);
            for (i, row) in rows.iter().enumerate() {
                for &(c, v) in row {
                    a[(i, c)] = v;
                }
            }
            let svd = a.svd(false, true);
            let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
            if let Some(vt) = svd.v_t.as_ref() {
                for (k, &s) in svd.singular_values.iter().enumerate() {
                    if s > rel_tol * smax {
                        q.push(vt.row(k).iter().copied().collect());
                    }
                }
            }
        }
        Projector {
            n,
            rank: q.len(),
            passes: 1,
            kind: Arc::new(Kind::Dense(q)),
        }
    }

    /// From linearly independent sparse rows over `n` unknowns, by a sparse QR factorisation
    /// of the transposed normalised rows. An error when a column is out of range, or when a
    /// projected test vector misses the rows by more than `INDEPENDENT_RESIDUAL` (the rows
    /// are dependent, or nearly so, in floating point).
    pub fn from_independent_rows(rows: &[Vec<(usize, f64)>], n: usize) -> Result<Projector> {
        if let Some(c) = rows.iter().flatten().map(|x| x.0).find(|&c| c >= n) {
            return Err(Error::Invalid(format!(
                "projector: condition column {c} does not exist (there are {n} unknowns)"
            )));
        }
        let rows = normalise(rows);
        let m = rows.len();
        // Âᵀ (n × m): column j is row j.
        let triplets: Vec<Triplet<usize, usize, f64>> = rows
            .iter()
            .enumerate()
            .flat_map(|(j, row)| row.iter().map(move |&(c, v)| Triplet::new(c, j, v)))
            .collect();
        let at = SparseColMat::<usize, f64>::try_new_from_triplets(n, m, &triplets)
            .map_err(|e| Error::Invalid(format!("projector: {e:?}")))?;
        let qr = at
            .sp_qr()
            .map_err(|e| Error::Invalid(format!("projector: sparse QR failed ({e:?})")))?;
        let mut p = Projector {
            n,
            rank: m,
            passes: 1,
            kind: Arc::new(Kind::Sparse { rows, qr }),
        };
        if let Kind::Sparse { rows, .. } = &*p.kind.clone() {
            let mut res = p.residual(rows);
            if res.is_nan() || res > REFINE_RESIDUAL {
                // One step of iterative refinement: the correction applied again to its own
                // result (the error contracts by about the first residual).
                p.passes = 2;
                res = p.residual(rows);
            }
            if res.is_nan() || res > INDEPENDENT_RESIDUAL {
                return Err(Error::Invalid(format!(
                    "projector: the {m} conditions are numerically dependent (a projected \
                     test vector misses them by {res:.1e})"
                )));
            }
        }
        Ok(p)
    }

    /// max over `rows` of |a·y| / (‖a‖ ‖y‖∞), y the projection of a fixed test vector: how
    /// well the projection meets the conditions `rows` (NaN when it fails outright).
    pub fn residual(&self, rows: &[Vec<(usize, f64)>]) -> f64 {
        let mut y = vec![
            (0..self.n)
                .map(|i| (i as f64 * 0.618_034 + 0.3).sin())
                .collect::<Vec<f64>>(),
        ];
        self.project_columns(&mut y);
        let y = &y[0];
        let scale = y
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let mut worst = 0.0f64;
        for row in rows {
            let norm = row.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt();
            let dot: f64 = row
                .iter()
                .map(|&(c, v)| v * y.get(c).copied().unwrap_or(0.0))
                .sum();
            if norm > 0.0 {
                let r = dot.abs() / (norm * scale);
                if r.is_nan() || r > worst {
                    worst = r;
                }
            }
        }
        worst
    }

    /// The rank of the conditions (numerical for [`Self::from_rows`]; the number of rows for
    /// [`Self::from_independent_rows`]).
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The dimension of the space (unknowns − rank).
    pub fn dimension(&self) -> usize {
        self.n - self.rank
    }

    /// The number of unknowns.
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Replaces every column (length n) by its projection.
    pub fn project_columns(&self, cols: &mut [Vec<f64>]) {
        match &*self.kind {
            Kind::Dense(q) => {
                for x in cols.iter_mut() {
                    for qr in q {
                        let d: f64 = qr.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
                        for (xi, qi) in x.iter_mut().zip(qr) {
                            *xi -= d * qi;
                        }
                    }
                }
            }
            Kind::Sparse { rows, qr } => {
                if rows.is_empty() || cols.is_empty() {
                    return;
                }
                // z = argmin ‖Âᵀ z − x‖ = G⁻¹ Â x for all columns at once (the first m rows
                // after the solve); then x −= Âᵀ z.
                for _ in 0..self.passes {
                    let mut z = faer::Mat::<f64>::from_fn(self.n, cols.len(), |i, j| cols[j][i]);
                    qr.solve_lstsq_in_place(z.as_mut());
                    for (j, x) in cols.iter_mut().enumerate() {
                        for (i, row) in rows.iter().enumerate() {
                            let zi = z[(i, j)];
                            for &(c, v) in row {
                                x[c] -= v * zi;
                            }
                        }
                    }
                }
            }
        }
    }

    /// The column of ordinate `f` for the later frames of a drag ([`DragColumn`]): one
    /// projection of e_f. An error when f does not exist or when its diagonal entry of the
    /// projector vanishes (the ordinate is 0 on every element of the space).
    pub fn drag_column(&self, f: usize) -> Result<DragColumn> {
        if f >= self.n {
            return Err(Error::Invalid(format!(
                "dragged ordinate {f} does not exist (there are {})",
                self.n
            )));
        }
        let mut e = vec![vec![0.0; self.n]];
        e[0][f] = 1.0;
        self.project_columns(&mut e);
        DragColumn::new(f, e.swap_remove(0))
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
        self.fixed_projection(x, fixed).map(|r| r.0)
    }

    /// The first frame of a drag of ordinate `f`: [`Self::project_fixed`] of x with f kept,
    /// and the [`DragColumn`] for the later frames, from one batch of solves.
    pub fn drag_start<P: Point>(&self, x: &[P], f: usize) -> Result<(Vec<P>, DragColumn)> {
        let (y, mut pe) = self.fixed_projection(x, &[f])?;
        let w = pe.pop().unwrap_or_default();
        Ok((y, DragColumn::new(f, w)?))
    }

    /// [`Self::project_fixed`] and the projected unit vectors `P e_f` of the fixed ordinates.
    fn fixed_projection<P: Point>(
        &self,
        x: &[P],
        fixed: &[usize],
    ) -> Result<(Vec<P>, Vec<Vec<f64>>)> {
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
        // Columns: the coordinates of x, then e_f for every fixed ordinate; one batch.
        let mut cols: Vec<Vec<f64>> = (0..P::DIM)
            .map(|d| x.iter().map(|p| p.coord(d)).collect())
            .collect();
        for &f in fixed {
            let mut e = vec![0.0; self.n];
            e[f] = 1.0;
            cols.push(e);
        }
        self.project_columns(&mut cols);
        let (px, pe) = cols.split_at_mut(P::DIM);
        if k > 0 {
            // P_ff[a][b] = (P e_{f_b})_{f_a}, pseudo-inverted once for all coordinates.
            let pff = nalgebra::DMatrix::<f64>::from_fn(k, k, |a, b| pe[b][fixed[a]]);
            let pinv = pff
                .pseudo_inverse(1e-12)
                .map_err(|e| Error::Invalid(format!("projection failed: {e}")))?;
            for (d, col) in px.iter_mut().enumerate() {
                let rhs: Vec<f64> = fixed.iter().map(|&f| x[f].coord(d) - col[f]).collect();
                for (a, pea) in pe.iter().enumerate() {
                    let mu: f64 = (0..k).map(|b| pinv[(a, b)] * rhs[b]).sum();
                    if mu != 0.0 {
                        for (c, v) in col.iter_mut().zip(pea.iter()) {
                            *c += mu * v;
                        }
                    }
                }
            }
        }
        let y = (0..self.n)
            .map(|i| {
                let c: Vec<f64> = (0..P::DIM).map(|d| px[d][i]).collect();
                P::from_coords(&c)
            })
            .collect();
        Ok((y, cols.split_off(P::DIM)))
    }
}

/// One dragged ordinate's column of the projector, `w = P e_f / (P e_f)_f`
/// ([`Projector::drag_column`]): for y in the space, `y + (v − y_f) w` is the element of the
/// space nearest to y with ordinate f at v (see the module documentation).
#[derive(Debug, Clone)]
pub struct DragColumn {
    f: usize,
    w: Vec<f64>,
}

impl DragColumn {
    /// From `P e_f`: divided by its entry f, or an error when that vanishes.
    fn new(f: usize, mut w: Vec<f64>) -> Result<DragColumn> {
        let d = w.get(f).copied().unwrap_or(0.0);
        if d.is_nan() || d <= 1e-14 {
            return Err(Error::Invalid(format!(
                "ordinate {f} cannot be dragged: it is 0 on every spline of the space"
            )));
        }
        for v in w.iter_mut() {
            *v /= d;
        }
        Ok(DragColumn { f, w })
    }

    /// The dragged ordinate.
    pub fn ordinate(&self) -> usize {
        self.f
    }

    /// Moves ordinate f of `y` (an element of the space) to `value` with the least change of
    /// the others: `y += (value − y_f) w`. An error when y has the wrong length.
    pub fn step<P: Point>(&self, y: &mut [P], value: P) -> Result<()> {
        if y.len() != self.w.len() {
            return Err(Error::count("ordinates to move", self.w.len(), y.len()));
        }
        let delta: Vec<f64> = (0..P::DIM)
            .map(|d| value.coord(d) - y[self.f].coord(d))
            .collect();
        let mut c = vec![0.0; P::DIM];
        for (p, &w) in y.iter_mut().zip(&self.w) {
            if w != 0.0 {
                for (d, cd) in c.iter_mut().enumerate() {
                    *cd = p.coord(d) + delta[d] * w;
                }
                *p = P::from_coords(&c);
            }
        }
        // Exactly the target, not up to rounding.
        y[self.f] = value;
        Ok(())
    }
}
