//! The B-spline kernel of the CAD exports: knot vectors with multiplicities, the basis values
//! (de Boor's recursion, "The NURBS Book" A2.2), collocation matrices and the evaluation of
//! a tensor B-spline on a grid by contraction with the basis values. The exact B-splines
//! (`bspline`, its tessellation) and the degree limit (`approx`, its least-squares fit) both
//! use it; in a file of its own so that neither imports the other.

use blossom::spline::bspline::find_span;

/// The distinct knots of `knots` and their multiplicities (equal values counted together).
pub fn multiplicities(knots: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut values: Vec<f64> = Vec::new();
    let mut mult: Vec<usize> = Vec::new();
    for &k in knots {
        match values.last() {
            Some(&last) if last == k => {
                if let Some(m) = mult.last_mut() {
                    *m += 1;
                }
            }
            _ => {
                values.push(k);
                mult.push(1);
            }
        }
    }
    (values, mult)
}

/// The full knot vector of distinct `values` with multiplicities `mult`.
pub fn expand_knots(values: &[f64], mult: &[usize]) -> Vec<f64> {
    values
        .iter()
        .zip(mult)
        .flat_map(|(&v, &m)| std::iter::repeat_n(v, m))
        .collect()
}

/// The nonzero B-spline basis values N_{span−p..=span, p}(t) (The NURBS Book, A2.2).
pub fn basis_funs(span: usize, t: f64, p: usize, knots: &[f64]) -> Vec<f64> {
    let mut n = vec![0.0; p + 1];
    let mut left = vec![0.0; p + 1];
    let mut right = vec![0.0; p + 1];
    n[0] = 1.0;
    for j in 1..=p {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let den = right[r + 1] + left[j - r];
            let temp = if den != 0.0 { n[r] / den } else { 0.0 };
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    n
}

/// The collocation matrix (rows: parameters, columns: basis functions), row-major.
pub(crate) fn collocation(p: usize, knots: &[f64], ts: &[f64]) -> Vec<f64> {
    let n = knots.len() - p - 1;
    let mut m = vec![0.0; ts.len() * n];
    for (r, &t) in ts.iter().enumerate() {
        let span = find_span(p, knots, n, t);
        for (k, b) in basis_funs(span, t, p, knots).into_iter().enumerate() {
            m[r * n + span - p + k] = b;
        }
    }
    m
}

/// A direction of a piece: degree and full knots.
#[derive(Debug, Clone)]
pub(crate) struct Dir {
    pub(crate) p: usize,
    pub(crate) knots: Vec<f64>,
}

impl Dir {
    pub(crate) fn count(&self) -> usize {
        self.knots.len() - self.p - 1
    }

    pub(crate) fn domain_knots(&self) -> (Vec<f64>, Vec<usize>) {
        let n = self.count();
        multiplicities(&self.knots[self.p..=n])
    }

    /// The refined knot vector of degree q: every span cut into `s`.
    pub(crate) fn refined(&self, q: usize, s: usize) -> Dir {
        let (values, mult) = self.domain_knots();
        let mut kv = Vec::new();
        let mut km = Vec::new();
        for (i, w) in values.windows(2).enumerate() {
            if i == 0 {
                kv.push(w[0]);
                km.push(q + 1);
            } else {
                // The original knot's continuity p − m, kept: multiplicity q − (p − m).
                let cont = self.p.saturating_sub(mult[i].min(self.p));
                km.push(q.saturating_sub(cont).clamp(1, q));
                kv.push(w[0]);
            }
            for k in 1..s {
                kv.push(w[0] + (w[1] - w[0]) * k as f64 / s as f64);
                km.push(1);
            }
        }
        kv.push(*values.last().unwrap_or(&1.0));
        km.push(q + 1);
        Dir {
            p: q,
            knots: expand_knots(&kv, &km),
        }
    }

    /// Parameters: `per` points in every span of `self` (Chebyshev nodes, or equally spaced
    /// with both ends when `closed`).
    pub(crate) fn samples(&self, per: usize, closed: bool) -> Vec<f64> {
        let (values, _) = self.domain_knots();
        let mut out = Vec::new();
        for (i, w) in values.windows(2).enumerate() {
            for k in 0..per {
                let x = if closed {
                    if i > 0 && k == 0 {
                        continue;
                    }
                    k as f64 / (per - 1) as f64
                } else {
                    let c = ((2 * k + 1) as f64 * std::f64::consts::PI / (2 * per) as f64).cos();
                    (1.0 - c) / 2.0
                };
                out.push(w[0] + (w[1] - w[0]) * x);
            }
        }
        out
    }
}

/// Values of a tensor B-spline with `dim` coordinates per control point on the grid
/// `ts[0] × ts[1]` (one direction for a curve), by contraction with the basis values.
pub(crate) fn grid_eval(dirs: &[Dir], coef: &[f64], dim: usize, ts: &[Vec<f64>]) -> Vec<f64> {
    let b0 = collocation(dirs[0].p, &dirs[0].knots, &ts[0]);
    let n0 = dirs[0].count();
    if dirs.len() == 1 {
        let mut out = vec![0.0; ts[0].len() * dim];
        for r in 0..ts[0].len() {
            for i in 0..n0 {
                let b = b0[r * n0 + i];
                if b != 0.0 {
                    for c in 0..dim {
                        out[r * dim + c] += b * coef[i * dim + c];
                    }
                }
            }
        }
        return out;
    }
    let b1 = collocation(dirs[1].p, &dirs[1].knots, &ts[1]);
    let n1 = dirs[1].count();
    let m1 = ts[1].len();
    // q[i][s] = Σ_j B_j(v_s) c_{ij}
    let mut q = vec![0.0; n0 * m1 * dim];
    for i in 0..n0 {
        for s in 0..m1 {
            for j in 0..n1 {
                let b = b1[s * n1 + j];
                if b != 0.0 {
                    for c in 0..dim {
                        q[(i * m1 + s) * dim + c] += b * coef[(i * n1 + j) * dim + c];
                    }
                }
            }
        }
    }
    let mut out = vec![0.0; ts[0].len() * m1 * dim];
    for r in 0..ts[0].len() {
        for i in 0..n0 {
            let b = b0[r * n0 + i];
            if b != 0.0 {
                for s in 0..m1 {
                    for c in 0..dim {
                        out[(r * m1 + s) * dim + c] += b * q[(i * m1 + s) * dim + c];
                    }
                }
            }
        }
    }
    out
}
