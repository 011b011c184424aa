//! Vertex 3-jets estimated jointly: one sparse least-squares problem over all points, in which
//! every point's cubic Taylor polynomial fits the values around it *and* agrees with its
//! neighbours' polynomials along the triangulation edges.
//!
//! The C² Clough–Tocher scheme (Farin 1980, §IV.2) needs second and third derivatives at
//! every vertex. Fitted from the values near one point alone ([`super::local_jets`]), they
//! are poorly determined wherever the neighbours lie on one side of the point: at and near the
//! convex hull. A point 0.3 % of the square's width from a hull edge, with all its
//! neighbours on the other side, gets second derivatives of the wrong sign, and the sextic
//! patches of the thin triangles there amplify the error (docs/MATH.md, "Accuracy from values
//! alone, and the hull").
//!
//! With T_v(x) = f_v + Σ_{1≤a+b≤3} ∂^{a,b}_v (x − P_v)^{(a,b)}/(a! b!) the cubic Taylor
//! polynomial at P_v (the value f_v is the datum; the nine partials are the unknowns), the
//! estimate minimises
//!
//! ```text
//! E = Σ_v Σ_{u ∈ N(v)} w_vu (T_v(P_u) − f_u)²
//!   + μ Σ_{edges ab} Σ_{k=0..3} ‖(L/2)^k/k! · (D^k T_a(M) − D^k T_b(M))‖²
//! ```
//!
//! * The first sum is the local fit: N(v) the nearest rings of neighbours (at least 18 points,
//!   twice the unknowns), w_vu = (s_v/|P_u − P_v|)² with s_v the nearest distance, exactly
//!   as in [`super::local_jets`].
//! * The second sum couples the two ends of every edge: M the midpoint, L the length, D^k the
//!   k-th derivative tensor (value, gradient, Hessian, third derivatives) compared in the
//!   Frobenius norm. The factor (L/2)^k/k! is the size of the k-th Taylor term over half the
//!   edge, so every residual is a value and the terms weigh alike; μ = 1 ([`COUPLING`]).
//!
//! For data from a cubic polynomial every residual vanishes at the exact jets, so the
//! estimate is exact (cubic precision, as the local fit) whenever the minimiser is unique. Far
//! from the hull the neighbours surround each point and the local fit dominates; near it the
//! coupling carries derivatives from the surrounded points outwards. The minimiser is unique
//! when every point's own fit is: the data term is then positive definite on each point's
//! unknowns, and the coupling only adds a positive semidefinite form. The normal equations
//! are sparse (9 × 9 blocks, one per point and one per edge) and are solved once by faer's
//! sparse Cholesky factorisation, on the scaled unknowns s_v^{a+b} ∂^{a,b}_v.

use super::{Jet, check_jet_inputs, ring_neighbours};
use crate::{Error, Result};
use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use glam::DVec2;
use nalgebra::DMatrix;

/// The weight μ of the edge coupling relative to the local fit.
pub const COUPLING: f64 = 1.0;

/// Order a + b of each of the nine unknowns (x, y, xx, xy, yy, xxx, xxy, xyy, yyy).
const ORDER: [i32; 9] = [1, 1, 2, 2, 2, 3, 3, 3, 3];

/// The cubic Taylor term's monomials at offset h: (h_x, h_y, h_x²/2, h_x h_y, …, h_y³/6).
fn monomials(h: DVec2) -> [f64; 9] {
    let (x, y) = (h.x, h.y);
    [
        x,
        y,
        x * x / 2.0,
        x * y,
        y * y / 2.0,
        x * x * x / 6.0,
        x * x * y / 2.0,
        x * y * y / 2.0,
        y * y * y / 6.0,
    ]
}

/// The ten scaled quantities of the coupling at offset h from the vertex over an edge of
/// length l, as rows over the nine partials: the value (without f_v), the gradient times
/// l/2, the Hessian times l²/8 (xy counted twice: √2) and the third derivatives times l³/48
/// (xxy and xyy counted three times: √3).
fn coupling_rows(h: DVec2, l: f64) -> [[f64; 9]; 10] {
    let (x, y) = (h.x, h.y);
    let (s1, s2, s3) = (l / 2.0, l * l / 8.0, l * l * l / 48.0);
    let (r2, r3) = (2f64.sqrt(), 3f64.sqrt());
    [
        monomials(h),
        [1.0, 0.0, x, y, 0.0, x * x / 2.0, x * y, y * y / 2.0, 0.0].map(|c| c * s1),
        [0.0, 1.0, 0.0, x, y, 0.0, x * x / 2.0, x * y, y * y / 2.0].map(|c| c * s1),
        [0.0, 0.0, 1.0, 0.0, 0.0, x, y, 0.0, 0.0].map(|c| c * s2),
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, x, y, 0.0].map(|c| c * s2 * r2),
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, x, y].map(|c| c * s2),
        [0.0, 0.0, 0.0, 0.0, 0.0, s3, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, s3 * r3, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, s3 * r3, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, s3],
    ]
}

/// The joint estimate of the vertex 3-jets (see the module documentation). `adjacency[v]`
/// lists the neighbours of point v along the triangulation's edges (each edge appears in both
/// lists). The minimiser is unique when every point's own cubic fit is determined (its
/// neighbours, at least nine, do not lie on one conic or line through it), which is checked
/// first. Errors: mismatched lengths, non-finite data, a repeated point, a point whose
/// neighbours do not determine a cubic (small or collinear point sets; the caller may then
/// fall back to [`super::local_jets_up_to`], which lowers the order there), a failed solve.
pub fn joint_cubic_jets(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
) -> Result<Vec<Jet>> {
    joint_cubic_jets_guided(points, values, adjacency, |_| None)
}

/// [`joint_cubic_jets`] where the local fit of some points also fits samples of
/// another function: `guide(v)` lists pairs (x, g(x)), fitted by v's Taylor polynomial
/// beside the neighbours' values, with the same distance weights and a total weight equal
/// to that of the neighbours. The safeguard of the C² scheme guides the points whose jets it
/// distrusts by the C¹ interpolant sampled on their stars.
pub fn joint_cubic_jets_guided(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
    guide: impl Fn(usize) -> Option<Vec<(DVec2, f64)>>,
) -> Result<Vec<Jet>> {
    check_jet_inputs(points, values, adjacency, 3)?;
    let n = points.len();
    // Column scale of point v's unknowns: s_v^{a+b}, s_v its nearest neighbour distance.
    let mut scale = Vec::with_capacity(n);
    for (v, nb) in adjacency.iter().enumerate() {
        let s = nb
            .iter()
            .map(|&u| (points[u] - points[v]).length())
            .fold(f64::INFINITY, f64::min);
        if !(s > 0.0 && s.is_finite()) {
            return Err(Error::Degenerate(format!(
                "point {v} has no neighbour at a positive distance"
            )));
        }
        scale.push(s);
    }
    // The normal equations in 9 × 9 blocks: one per point (diagonal) and one per edge.
    let mut diag = vec![[[0.0f64; 9]; 9]; n];
    let mut rhs = vec![[0.0f64; 9]; n];
    let mut off: Vec<(usize, usize, [[f64; 9]; 9])> = Vec::new();
    let unscale = |v: usize, c: &[f64; 9]| -> [f64; 9] {
        std::array::from_fn(|k| c[k] / scale[v].powi(ORDER[k]))
    };
    let outer = |m: &mut [[f64; 9]; 9], x: &[f64; 9], y: &[f64; 9], w: f64| {
        for i in 0..9 {
            for j in 0..9 {
                m[i][j] += w * x[i] * y[j];
            }
        }
    };
    for v in 0..n {
        let nb = ring_neighbours(adjacency, v, 18);
        let mut rows: Vec<(DVec2, f64, f64)> = nb
            .iter()
            .map(|&u| (points[u] - points[v], values[u], 1.0))
            .collect();
        if let Some(samples) = guide(v) {
            let w = (nb.len() as f64 / samples.len().max(1) as f64).sqrt();
            rows.extend(
                samples
                    .into_iter()
                    .filter(|(x, _)| (*x - points[v]).length() > 0.0)
                    .map(|(x, g)| (x - points[v], g, w)),
            );
        }
        let mut fit = DMatrix::<f64>::zeros(rows.len(), 9);
        for (r, &(h, value, w)) in rows.iter().enumerate() {
            let sw = w * scale[v] / h.length();
            let row = unscale(v, &monomials(h).map(|c| c * sw));
            for (k, c) in row.iter().enumerate() {
                fit[(r, k)] = *c;
            }
            outer(&mut diag[v], &row, &row, 1.0);
            let b = sw * (value - values[v]);
            for k in 0..9 {
                rhs[v][k] += row[k] * b;
            }
        }
        // The local fit must determine the cubic at every point: then the data term is
        // positive definite on each point's unknowns and the minimiser is unique.
        let sv = fit.singular_values();
        if rows.len() < 9 || sv.min() <= 1e-10 * sv.max() {
            return Err(Error::Degenerate(format!(
                "the neighbours of point {v} do not determine a cubic fit"
            )));
        }
    }
    for (a, nb) in adjacency.iter().enumerate() {
        for &b in nb.iter().filter(|&&b| b > a) {
            let d = points[b] - points[a];
            let l = d.length();
            let (ra, rb) = (coupling_rows(d * 0.5, l), coupling_rows(d * -0.5, l));
            let mu = COUPLING;
            let mut block = [[0.0f64; 9]; 9];
            for q in 0..10 {
                // Residual ca·x_a − cb·x_b − r, weighted by μ.
                let (ca, cb) = (unscale(a, &ra[q]), unscale(b, &rb[q]));
                outer(&mut diag[a], &ca, &ca, mu);
                outer(&mut diag[b], &cb, &cb, mu);
                outer(&mut block, &ca, &cb, -mu);
                if q == 0 {
                    let r = values[b] - values[a];
                    for k in 0..9 {
                        rhs[a][k] += mu * ca[k] * r;
                        rhs[b][k] -= mu * cb[k] * r;
                    }
                }
            }
            off.push((a, b, block));
        }
    }
    // The lower triangle in compressed columns: column 9v + j holds rows 9v + i (i ≥ j) of
    // v's own block, then the blocks of v's neighbours u > v in increasing order.
    let mut below: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for (e, &(a, b, _)) in off.iter().enumerate() {
        below[a].push((b, e));
    }
    let cols = 9 * n;
    let mut col_ptr = Vec::with_capacity(cols + 1);
    let mut row_idx = Vec::new();
    let mut val = Vec::new();
    col_ptr.push(0usize);
    for v in 0..n {
        below[v].sort_unstable();
        for j in 0..9 {
            for i in j..9 {
                row_idx.push(9 * v + i);
                val.push(diag[v][i][j]);
            }
            for &(u, e) in &below[v] {
                // off[e] = (v, u, M) with M[j][i] the entry (row 9v + j, column 9u + i).
                for i in 0..9 {
                    row_idx.push(9 * u + i);
                    val.push(off[e].2[j][i]);
                }
            }
            col_ptr.push(row_idx.len());
        }
    }
    let normal = SparseColMat::new(
        SymbolicSparseColMat::new_checked(cols, cols, col_ptr, None, row_idx),
        val,
    );
    let llt = normal
        .sp_cholesky(Side::Lower)
        .map_err(|e| Error::Degenerate(format!("joint jets: sparse Cholesky failed ({e:?})")))?;
    let mut z = faer::Mat::<f64>::from_fn(cols, 1, |i, _| rhs[i / 9][i % 9]);
    llt.solve_in_place(z.as_mut());
    let mut jets = Vec::with_capacity(n);
    for v in 0..n {
        let mut d = Vec::with_capacity(10);
        d.push(values[v]);
        for k in 0..9 {
            d.push(z[(9 * v + k, 0)] / scale[v].powi(ORDER[k]));
        }
        if d.iter().any(|x| !x.is_finite()) {
            return Err(Error::Degenerate(format!(
                "joint jets: the data do not determine the derivatives at point {v}"
            )));
        }
        jets.push(Jet::new(3, d)?);
    }
    Ok(jets)
}

#[cfg(test)]
mod tests {
    use super::super::{Source, local_jets};
    use super::*;
    use crate::triangle::mesh::Triangulation;

    /// The four corners of the unit square and n − 4 points of the Halton sequence in bases
    /// 2 and 3 from index `start` (well spread, with points close to the sides).
    fn points(n: usize, start: u64) -> Vec<DVec2> {
        let radical = |mut i: u64, b: u64| {
            let (mut f, mut r) = (1.0, 0.0);
            while i > 0 {
                f /= b as f64;
                r += f * (i % b) as f64;
                i /= b;
            }
            r
        };
        let mut v = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let mut i = start;
        while v.len() < n {
            i += 1;
            v.push(DVec2::new(radical(i, 2), radical(i, 3)));
        }
        v
    }

    /// Every partial of order ≤ 3 of a full cubic, at every point (hull vertices included).
    #[test]
    fn joint_jets_are_exact_for_cubics() {
        let tri = Triangulation::delaunay(points(60, 3)).unwrap();
        let pts = tri.points();
        let terms: Vec<(f64, u32, u32)> = (0..=3u32)
            .flat_map(|t| (0..=t).map(move |b| (0.3 + t as f64 - 0.7 * b as f64, t - b, b)))
            .collect();
        let s = Source::Polynomial(terms);
        let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
        let jets = joint_cubic_jets(pts, &vals, &tri.adjacency()).unwrap();
        let mut worst = 0.0f64;
        for (j, p) in jets.iter().zip(pts) {
            let exact = s.jet(*p, 3);
            for (a, b) in j.partials().iter().zip(exact.partials()) {
                worst = worst.max((a - b).abs() / (1.0 + b.abs()));
            }
        }
        assert!(worst < 1e-9, "largest relative error {worst:e}");
    }

    /// The value, gradient, Hessian (xx, xy, yy) and third derivatives of the cubic Taylor
    /// polynomial of `j` at offset h, from the jet's directional derivatives.
    fn taylor(j: &Jet, h: DVec2) -> [f64; 10] {
        let fact = [1.0, 1.0, 2.0, 6.0];
        let at = |base: &[DVec2]| -> f64 {
            (0..=3 - base.len())
                .map(|k| {
                    let mut dirs = base.to_vec();
                    dirs.extend(std::iter::repeat_n(h, k));
                    j.directional(&dirs) / fact[k]
                })
                .sum()
        };
        let (x, y) = (DVec2::X, DVec2::Y);
        [
            at(&[]),
            at(&[x]),
            at(&[y]),
            at(&[x, x]),
            at(&[x, y]),
            at(&[y, y]),
            at(&[x, x, x]),
            at(&[x, x, y]),
            at(&[x, y, y]),
            at(&[y, y, y]),
        ]
    }

    /// The two sums of the module documentation's E, evaluated from the jets.
    fn energy(pts: &[DVec2], vals: &[f64], adj: &[Vec<usize>], jets: &[Jet]) -> (f64, f64) {
        let mut data = 0.0;
        for v in 0..pts.len() {
            let s = adj[v]
                .iter()
                .map(|&u| (pts[u] - pts[v]).length())
                .fold(f64::INFINITY, f64::min);
            for u in super::super::ring_neighbours(adj, v, 18) {
                let h = pts[u] - pts[v];
                data += (s / h.length()).powi(2) * (taylor(&jets[v], h)[0] - vals[u]).powi(2);
            }
        }
        let mut coupling = 0.0;
        for (a, nb) in adj.iter().enumerate() {
            for &b in nb.iter().filter(|&&b| b > a) {
                let d = pts[b] - pts[a];
                let l = d.length();
                let (ta, tb) = (taylor(&jets[a], d * 0.5), taylor(&jets[b], d * -0.5));
                let w = [
                    1.0,
                    l / 2.0,
                    l / 2.0,
                    l * l / 8.0,
                    l * l / 8.0,
                    l * l / 8.0,
                    l * l * l / 48.0,
                    l * l * l / 48.0,
                    l * l * l / 48.0,
                    l * l * l / 48.0,
                ];
                let count = [1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 3.0, 3.0, 1.0];
                for k in 0..10 {
                    coupling += COUPLING * count[k] * (w[k] * (ta[k] - tb[k])).powi(2);
                }
            }
        }
        (data, coupling)
    }

    /// The joint jets minimise E; the local fits minimise its first sum alone. So, with both
    /// sums evaluated independently from the jets: E(joint) ≤ E(local), the joint jets fit
    /// the data no better, and their neighbours agree better (Franke's function at 100
    /// points).
    #[test]
    fn joint_jets_minimise_the_stated_energy() {
        let tri = Triangulation::delaunay(points(104, 0)).unwrap();
        let pts = tri.points();
        let s = Source::Franke;
        let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
        let adj = tri.adjacency();
        let joint = joint_cubic_jets(pts, &vals, &adj).unwrap();
        let local = local_jets(pts, &vals, &adj, 3).unwrap();
        let (dj, cj) = energy(pts, &vals, &adj, &joint);
        let (dl, cl) = energy(pts, &vals, &adj, &local);
        assert!(
            dj + cj <= (dl + cl) * (1.0 + 1e-9),
            "{} > {}",
            dj + cj,
            dl + cl
        );
        assert!(dj >= dl * (1.0 - 1e-9) && cj < cl, "{dj} {dl} {cj} {cl}");
        // A small step away from the joint minimum raises E.
        let mut moved = joint.clone();
        let mut d = moved[40].partials().to_vec();
        d[4] += 1e-3;
        moved[40] = Jet::new(3, d).unwrap();
        let (dm, cm) = energy(pts, &vals, &adj, &moved);
        assert!(dm + cm > dj + cj, "{} ≤ {}", dm + cm, dj + cj);
    }

    /// A single triangle does not determine nine partials a point: the estimate refuses with
    /// a typed error (the interpolant then falls back to the local fits of lower order).
    #[test]
    fn joint_jets_refuse_an_undetermined_system() {
        let pts = vec![DVec2::ZERO, DVec2::X, DVec2::Y];
        let adj = vec![vec![1, 2], vec![0, 2], vec![0, 1]];
        match joint_cubic_jets(&pts, &[1.0, 2.0, 3.0], &adj) {
            Err(Error::Degenerate(m)) => assert!(m.contains("determine"), "{m}"),
            other => panic!("{other:?}"),
        }
        let tri = Triangulation::delaunay(pts).unwrap();
        let (jets, how) = crate::triangle::clough_tocher::CloughTocher::vertex_jets(
            &tri,
            &[1.0, 2.0, 3.0],
            None,
            crate::triangle::clough_tocher::Scheme::C2,
            crate::triangle::clough_tocher::GradientMethod::Global,
        )
        .unwrap();
        assert!(matches!(
            how,
            crate::triangle::clough_tocher::VertexEstimate::LocalCubic { .. }
        ));
        assert!((jets[1].gradient() - DVec2::new(1.0, 2.0)).length() < 1e-12);
    }
}
