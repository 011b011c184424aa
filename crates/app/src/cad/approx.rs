//! Degree limits: a piece whose degree exceeds K is replaced by a B-spline of degree ≤ K that
//! approximates the exact composition within a tolerance.
//!
//! The approximation is the least-squares fit, on a tensor grid of Chebyshev nodes in every
//! knot span, of the exact piece's homogeneous coordinates (w·x, w·y, w·z, w) — only (x, y, z)
//! for a polynomial piece — by a tensor B-spline of degree K on a refined knot vector: each
//! original span cut into s equal spans with simple knots (C^{K−1}); an original interior knot
//! keeps the continuity it had. On a tensor grid the least-squares problem separates (the
//! pseudo-inverse of a Kronecker product is the Kronecker product of the pseudo-inverses), so
//! the fit is one Householder QR solve per direction (Golub & Van Loan, §5.3). The number of
//! spans doubles (1, 2, 4, … 32) until the max distance to the exact piece over a dense grid
//! (4K + 1 points per span and direction, fewer for many spans, at least K + 3, evaluated by the B-spline basis recursion of de Boor,
//! "The NURBS Book" A2.2) is within the tolerance; a piece that never gets there is an error
//! naming it and the best error reached.

use super::basis::{Dir, collocation, grid_eval};
use super::{CadCurve, CadError, CadModel, CadSurface};
use blossom::glam::DVec3;

/// One approximated piece.
#[derive(Debug, Clone, PartialEq)]
pub struct Approximated {
    /// The piece's name.
    pub name: String,
    /// Its exact degrees (a curve: the second is 0).
    pub from: [usize; 2],
    /// The degrees written.
    pub to: [usize; 2],
    /// Spans per original span in each direction.
    pub spans: [usize; 2],
    /// Max distance from the exact piece over the dense sample.
    pub error: f64,
    /// Whether the piece is a curve (then only the first degree and span count mean
    /// anything).
    pub curve: bool,
}

impl Approximated {
    /// One line for stderr.
    pub fn note(&self, tol: f64) -> String {
        if self.curve {
            format!(
                "{}: degree {} approximated by degree {} on {} span(s), max distance {:e} \
                 (tolerance {tol:e})",
                self.name, self.from[0], self.to[0], self.spans[0], self.error
            )
        } else {
            format!(
                "{}: degree ({}, {}) approximated by degree ({}, {}) on {} × {} spans, max \
                 distance {:e} (tolerance {tol:e})",
                self.name,
                self.from[0],
                self.from[1],
                self.to[0],
                self.to[1],
                self.spans[0],
                self.spans[1],
                self.error
            )
        }
    }
}

/// Solves min ‖A X − B‖ (A: m×n of full column rank, B: m×r, row-major) by Householder QR.
fn lstsq(mut a: Vec<f64>, m: usize, n: usize, mut b: Vec<f64>, r: usize) -> Option<Vec<f64>> {
    if m < n {
        return None;
    }
    let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    for k in 0..n {
        let norm = (k..m).map(|i| a[i * n + k].powi(2)).sum::<f64>().sqrt();
        if norm <= 1e-13 * scale {
            return None;
        }
        let alpha = if a[k * n + k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..m).map(|i| a[i * n + k]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for j in k..n {
            let d: f64 = (k..m).map(|i| v[i - k] * a[i * n + j]).sum::<f64>() * 2.0 / vv;
            for i in k..m {
                a[i * n + j] -= d * v[i - k];
            }
        }
        for j in 0..r {
            let d: f64 = (k..m).map(|i| v[i - k] * b[i * r + j]).sum::<f64>() * 2.0 / vv;
            for i in k..m {
                b[i * r + j] -= d * v[i - k];
            }
        }
    }
    let mut x = vec![0.0; n * r];
    for j in 0..r {
        for k in (0..n).rev() {
            let s: f64 = (k + 1..n).map(|c| a[k * n + c] * x[c * r + j]).sum();
            x[k * r + j] = (b[k * r + j] - s) / a[k * n + k];
        }
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The least-squares fit of grid values `data` (`ts[0] × ts[1]`, `dim` per point) by the
/// tensor B-spline on `dirs`: one QR solve per direction.
fn fit(dirs: &[Dir], ts: &[Vec<f64>], data: &[f64], dim: usize) -> Option<Vec<f64>> {
    let (m0, n0) = (ts[0].len(), dirs[0].count());
    let a0 = collocation(dirs[0].p, &dirs[0].knots, &ts[0]);
    if dirs.len() == 1 {
        return lstsq(a0, m0, n0, data.to_vec(), dim);
    }
    let (m1, n1) = (ts[1].len(), dirs[1].count());
    // Along u: data as m0 × (m1·dim) → x: n0 × (m1·dim).
    let x = lstsq(a0, m0, n0, data.to_vec(), m1 * dim)?;
    // Along v: transpose to m1 × (n0·dim) → y: n1 × (n0·dim).
    let mut xt = vec![0.0; m1 * n0 * dim];
    for i in 0..n0 {
        for s in 0..m1 {
            for c in 0..dim {
                xt[(s * n0 + i) * dim + c] = x[(i * m1 + s) * dim + c];
            }
        }
    }
    let a1 = collocation(dirs[1].p, &dirs[1].knots, &ts[1]);
    let y = lstsq(a1, m1, n1, xt, n0 * dim)?;
    let mut coef = vec![0.0; n0 * n1 * dim];
    for j in 0..n1 {
        for i in 0..n0 {
            for c in 0..dim {
                coef[(i * n1 + j) * dim + c] = y[(j * n0 + i) * dim + c];
            }
        }
    }
    Some(coef)
}

/// Homogeneous coefficients (w·x, w·y, w·z, w) — or (x, y, z) when `weights` is None.
fn coefficients(points: &[DVec3], weights: Option<&[f64]>) -> Vec<f64> {
    points
        .iter()
        .enumerate()
        .flat_map(|(i, p)| match weights {
            Some(w) => vec![p.x * w[i], p.y * w[i], p.z * w[i], w[i]],
            None => vec![p.x, p.y, p.z],
        })
        .collect()
}

fn project(v: &[f64], dim: usize) -> Vec<DVec3> {
    v.chunks_exact(dim)
        .map(|c| {
            let p = DVec3::new(c[0], c[1], c[2]);
            if dim == 4 { p / c[3] } else { p }
        })
        .collect()
}

/// Result of fitting one piece: directions, points, weights, spans, error.
type Fitted = (Vec<Dir>, Vec<DVec3>, Option<Vec<f64>>, usize, f64);

/// Fits the piece (`dirs`, homogeneous `coef` of `dim` coordinates) with degrees ≤ `k`.
fn approximate(
    name: &str,
    dirs: &[Dir],
    coef: &[f64],
    dim: usize,
    k: usize,
    tol: f64,
) -> Result<Fitted, CadError> {
    let mut best = f64::INFINITY;
    let mut s = 1;
    while s <= 32 {
        let new: Vec<Dir> = dirs
            .iter()
            .map(|d| {
                if d.p <= k {
                    d.refined(d.p, 1)
                } else {
                    d.refined(k, s)
                }
            })
            .collect();
        let ts: Vec<Vec<f64>> = new.iter().map(|d| d.samples(d.p + 2, false)).collect();
        let data = grid_eval(dirs, coef, dim, &ts);
        if let Some(c) = fit(&new, &ts, &data, dim) {
            let weights: Option<Vec<f64>> =
                (dim == 4).then(|| c.chunks_exact(4).map(|h| h[3]).collect());
            if weights.as_ref().is_none_or(|w| w.iter().all(|&x| x > 0.0)) {
                let dense: Vec<Vec<f64>> = new
                    .iter()
                    .map(|d| {
                        let spans = d.domain_knots().0.len().saturating_sub(1).max(1);
                        d.samples((600 / spans).clamp(d.p + 3, 4 * d.p + 1), true)
                    })
                    .collect();
                let want = project(&grid_eval(dirs, coef, dim, &dense), dim);
                let got = project(&grid_eval(&new, &c, dim, &dense), dim);
                let err = want
                    .iter()
                    .zip(&got)
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0, f64::max);
                if err <= tol {
                    let pts = project(&c, dim);
                    return Ok((new, pts, weights, s, err));
                }
                if err.is_finite() {
                    best = best.min(err);
                }
            }
        }
        s *= 2;
    }
    Err(CadError::Tolerance {
        patch: name.to_string(),
        max_degree: k,
        tolerance: tol,
        reached: best,
    })
}

fn surface(s: &CadSurface, k: usize, tol: f64) -> Result<(CadSurface, Approximated), CadError> {
    let dirs = [
        Dir {
            p: s.degree[0],
            knots: s.knots[0].clone(),
        },
        Dir {
            p: s.degree[1],
            knots: s.knots[1].clone(),
        },
    ];
    let dim = if s.weights.is_some() { 4 } else { 3 };
    let coef = coefficients(&s.points, s.weights.as_deref());
    let (new, points, weights, spans, error) = approximate(&s.name, &dirs, &coef, dim, k, tol)?;
    let out = CadSurface {
        name: s.name.clone(),
        degree: [new[0].p, new[1].p],
        knots: [new[0].knots.clone(), new[1].knots.clone()],
        points,
        weights,
    };
    out.check().map_err(|message| CadError::Compose {
        what: s.name.clone(),
        message,
    })?;
    let spans = [
        if s.degree[0] > k { spans } else { 1 },
        if s.degree[1] > k { spans } else { 1 },
    ];
    let rep = Approximated {
        name: s.name.clone(),
        from: s.degree,
        to: out.degree,
        spans,
        error,
        curve: false,
    };
    Ok((out, rep))
}

fn curve(c: &CadCurve, k: usize, tol: f64) -> Result<(CadCurve, Approximated), CadError> {
    let dirs = [Dir {
        p: c.degree,
        knots: c.knots.clone(),
    }];
    let dim = if c.weights.is_some() { 4 } else { 3 };
    let coef = coefficients(&c.points, c.weights.as_deref());
    let (new, points, weights, spans, error) = approximate(&c.name, &dirs, &coef, dim, k, tol)?;
    let out = CadCurve {
        name: c.name.clone(),
        degree: new[0].p,
        knots: new[0].knots.clone(),
        points,
        weights,
    };
    out.check().map_err(|message| CadError::Compose {
        what: c.name.clone(),
        message,
    })?;
    let rep = Approximated {
        name: c.name.clone(),
        from: [c.degree, 0],
        to: [out.degree, 0],
        spans: [spans, 1],
        error,
        curve: true,
    };
    Ok((out, rep))
}

/// Replaces every surface and curve of degree above `k` by an approximation within `tol`
/// (absolute distance); returns what was approximated, in model order.
pub fn limit_degree(
    model: &mut CadModel,
    k: usize,
    tol: f64,
) -> Result<Vec<Approximated>, CadError> {
    let mut report = Vec::new();
    for s in &mut model.surfaces {
        if s.degree.iter().any(|&d| d > k) {
            let (new, rep) = surface(s, k, tol)?;
            *s = new;
            report.push(rep);
        }
    }
    for c in &mut model.curves {
        if c.degree > k {
            let (new, rep) = curve(c, k, tol)?;
            *c = new;
            report.push(rep);
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cad::basis::basis_funs;
    use blossom::spline::bspline::find_span;

    #[test]
    fn basis_functions_sum_to_one_and_match_bernstein() {
        let knots = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        for t in [0.0, 0.3, 0.7, 1.0] {
            let span = find_span(3, &knots, 4, t);
            let b = basis_funs(span, t, 3, &knots);
            let bern = blossom::bernstein::bernstein_all(3, t);
            for (x, y) in b.iter().zip(&bern) {
                assert!((x - y).abs() < 1e-15);
            }
        }
        let knots = [0.0, 0.0, 0.0, 0.3, 0.5, 0.5, 1.0, 1.0, 1.0];
        for t in [0.0, 0.1, 0.3, 0.45, 0.5, 0.8, 1.0] {
            let span = find_span(2, &knots, 6, t);
            let s: f64 = basis_funs(span, t, 2, &knots).iter().sum();
            assert!((s - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn least_squares_reproduces_a_spline_of_the_space() {
        // A polynomial of degree 5 is reproduced exactly by degree 5 on any knots.
        let d = Dir {
            p: 5,
            knots: super::super::bspline::bezier_knots(5),
        };
        let coef: Vec<f64> = (0..6)
            .flat_map(|i| [i as f64, (i * i) as f64, 1.0])
            .collect();
        let new = d.refined(5, 3);
        assert_eq!(new.knots.len(), 6 + 2 + 6);
        let ts = vec![new.samples(7, false)];
        let data = grid_eval(std::slice::from_ref(&d), &coef, 3, &ts);
        let c = fit(std::slice::from_ref(&new), &ts, &data, 3).unwrap();
        let dense = vec![new.samples(9, true)];
        let a = grid_eval(&[d], &coef, 3, &dense);
        let b = grid_eval(&[new], &c, 3, &dense);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
    }
}
