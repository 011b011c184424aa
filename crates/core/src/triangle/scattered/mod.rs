//! Scattered data for Clough–Tocher interpolation (Farin 1980, §IV): vertex data ("jets"),
//! test functions, and the estimation of derivatives that the data do not give.
//!
//! * [`Jet`]: the partial derivatives ∂^{a+b}f/∂xᵃ∂yᵇ, a + b ≤ r, at one point — Farin's
//!   `D^r f(P_i)`, the vertex data (V_r). Directional derivatives D_{v1}⋯D_{vr} f are read off
//!   by expanding ∏(v_x ∂_x + v_y ∂_y).
//! * [`Source`]: a polynomial Σ c·xⁱ·yʲ or Franke's test function (Franke 1979), with exact
//!   partial derivatives of any order, so that every datum a scheme needs is taken from it.
//! * [`min_energy_gradients`]: the global minimum-energy gradient estimate of Nielson (1983)
//!   and Renka & Cline (1984). Along every triangulation edge from P_a to P_b (length L, unit
//!   direction e, slope s = (f_b − f_a)/L) let W be the cubic Hermite interpolant of the values
//!   and of the slopes d_a = ∇f_a·e, d_b = ∇f_b·e. Then
//!   `∫₀ᴸ W''² = (4/L)(d_a² + d_a d_b + d_b² − 3s(d_a + d_b) + 3s²)`, and the gradients
//!   minimise the sum of these energies over all edges. The normal equations are a sparse
//!   symmetric positive definite system of 2N unknowns (definite because every vertex has
//!   two non-parallel edges), solved here by conjugate gradients with a 2×2 block-Jacobi
//!   preconditioner until the residual stops decreasing at rounding level — a full solve, not
//!   a few relaxation sweeps. Linear data have zero energy, so they are reproduced exactly.
//! * [`local_gradients`] and [`local_jets`]: cheap local estimates, weighted least-squares
//!   polynomial fits (degree 1, or degree r for jets of order r) through the vertex value over
//!   the nearest rings of neighbours; exact for polynomials of that degree.
//! * [`families`]: test functions (Franke; Renka and Brown) and point-set families for
//!   testing scattered-data interpolation on data it was not tuned on.
//! * [`joint_cubic_jets`] ([`joint`]): the 3-jets of all points at once, the local cubic fits
//!   coupled along the edges so that neighbours' Taylor polynomials agree; robust where the
//!   neighbours of a point lie on one side of it (at the hull), and still exact for cubics.

use crate::{Error, Result};
use glam::DVec2;
use nalgebra::{DMatrix, DVector};

pub mod families;
pub mod joint;
pub use joint::{joint_cubic_jets, joint_cubic_jets_guided};

/// Position of ∂^{a+b}/∂xᵃ∂yᵇ in a jet: by total order t = a + b, then by b.
#[inline]
pub const fn jet_index(a: usize, b: usize) -> usize {
    let t = a + b;
    t * (t + 1) / 2 + b
}

/// Number of partial derivatives of order ≤ r: (r + 1)(r + 2)/2.
pub const fn jet_len(order: usize) -> usize {
    (order + 1) * (order + 2) / 2
}

/// The partial derivatives of a function up to order r at a point (vertex data (V_r)).
#[derive(Debug, Clone, PartialEq)]
pub struct Jet {
    order: usize,
    d: Vec<f64>,
}

impl Jet {
    /// A jet of order `order` from its partials in the order of [`jet_index`]
    /// (f, f_x, f_y, f_xx, f_xy, f_yy, f_xxx, …).
    pub fn new(order: usize, partials: Vec<f64>) -> Result<Self> {
        if partials.len() != jet_len(order) {
            return Err(Error::count(
                format!("partial derivatives of order ≤ {order}"),
                jet_len(order),
                partials.len(),
            ));
        }
        crate::error::check_finite("partial derivatives", partials.iter().copied())?;
        Ok(Jet { order, d: partials })
    }

    /// The first-order jet of a value and a gradient.
    pub fn linear(value: f64, gradient: DVec2) -> Self {
        Jet {
            order: 1,
            d: vec![value, gradient.x, gradient.y],
        }
    }

    /// The jet of a function given by its partials `f(a, b)` = ∂^{a+b}f/∂xᵃ∂yᵇ.
    pub fn from_fn(order: usize, mut f: impl FnMut(usize, usize) -> f64) -> Self {
        let mut d = vec![0.0; jet_len(order)];
        for t in 0..=order {
            for b in 0..=t {
                d[jet_index(t - b, b)] = f(t - b, b);
            }
        }
        Jet { order, d }
    }

    /// The highest order held.
    pub fn order(&self) -> usize {
        self.order
    }

    /// All partials in the order of [`jet_index`].
    pub fn partials(&self) -> &[f64] {
        &self.d
    }

    /// ∂^{a+b}f/∂xᵃ∂yᵇ (0 above the order held).
    pub fn partial(&self, a: usize, b: usize) -> f64 {
        if a + b > self.order {
            0.0
        } else {
            self.d[jet_index(a, b)]
        }
    }

    /// The value f.
    pub fn value(&self) -> f64 {
        self.d[0]
    }

    /// The gradient (f_x, f_y) (zero for a jet of order 0).
    pub fn gradient(&self) -> DVec2 {
        DVec2::new(self.partial(1, 0), self.partial(0, 1))
    }

    /// The same jet cut to order `order` (or padded with zeros).
    pub fn truncated(&self, order: usize) -> Jet {
        Jet::from_fn(order, |a, b| self.partial(a, b))
    }

    /// The mixed directional derivative D_{v_1}⋯D_{v_r} f, the product of the operators
    /// (v_x ∂_x + v_y ∂_y) expanded into partials.
    pub fn directional(&self, dirs: &[DVec2]) -> f64 {
        // poly[b] = coefficient of ∂_x^{r−b} ∂_y^b.
        let mut poly = vec![1.0];
        for v in dirs {
            let mut next = vec![0.0; poly.len() + 1];
            for (b, &c) in poly.iter().enumerate() {
                next[b] += c * v.x;
                next[b + 1] += c * v.y;
            }
            poly = next;
        }
        let r = dirs.len();
        poly.iter()
            .enumerate()
            .map(|(b, &c)| c * self.partial(r - b, b))
            .sum()
    }

    /// The Taylor polynomial of the jet at the offset h from its point:
    /// Σ ∂^{a+b}f · h_xᵃ h_yᵇ / (a! b!).
    pub fn taylor(&self, h: DVec2) -> f64 {
        let mut s = 0.0;
        let mut fa = 1.0;
        let mut hx = 1.0;
        for a in 0..=self.order {
            if a > 0 {
                fa *= a as f64;
                hx *= h.x;
            }
            let mut fb = 1.0;
            let mut hy = 1.0;
            for b in 0..=self.order - a {
                if b > 0 {
                    fb *= b as f64;
                    hy *= h.y;
                }
                s += self.d[jet_index(a, b)] * hx * hy / (fa * fb);
            }
        }
        s
    }
}

/// A univariate polynomial exp-factor: e^{q(t)} with q of degree ≤ 2 (Franke's terms are
/// products of two such factors). Its a-th derivative is P_a(t)·e^{q(t)} with P_0 = 1,
/// P_{a+1} = P_a' + q'·P_a.
fn exp_quad_derivative(q: [f64; 3], t: f64, a: usize) -> f64 {
    // Polynomial coefficients in t.
    let mut p = vec![1.0];
    let dq = [q[1], 2.0 * q[2]];
    for _ in 0..a {
        let mut next = vec![0.0; p.len() + 1];
        for (i, &c) in p.iter().enumerate() {
            if i > 0 {
                next[i - 1] += c * i as f64;
            }
            next[i] += c * dq[0];
            next[i + 1] += c * dq[1];
        }
        p = next;
    }
    let pv = p.iter().rev().fold(0.0, |acc, &c| acc * t + c);
    pv * (q[0] + q[1] * t + q[2] * t * t).exp()
}

/// A test function with exact partial derivatives of every order.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Σ c·xⁱ·yʲ, terms `(c, i, j)`.
    Polynomial(Vec<(f64, u32, u32)>),
    /// Franke's function on [0, 1]² (Franke 1979):
    /// ¾e^{−((9x−2)²+(9y−2)²)/4} + ¾e^{−(9x+1)²/49−(9y+1)/10} + ½e^{−((9x−7)²+(9y−3)²)/4}
    /// − ⅕e^{−(9x−4)²−(9y−7)²}.
    Franke,
}

/// Franke's four terms as (c, q_x, q_y): c·e^{q_x(x)}·e^{q_y(y)}, q given by coefficients of
/// 1, t, t².
const FRANKE: [(f64, [f64; 3], [f64; 3]); 4] = [
    // −(9x−2)²/4 = −(81x² − 36x + 4)/4
    (0.75, [-1.0, 9.0, -81.0 / 4.0], [-1.0, 9.0, -81.0 / 4.0]),
    // −(9x+1)²/49, −(9y+1)/10
    (
        0.75,
        [-1.0 / 49.0, -18.0 / 49.0, -81.0 / 49.0],
        [-0.1, -0.9, 0.0],
    ),
    // −(9x−7)²/4, −(9y−3)²/4
    (
        0.5,
        [-49.0 / 4.0, 63.0 / 2.0, -81.0 / 4.0],
        [-9.0 / 4.0, 27.0 / 2.0, -81.0 / 4.0],
    ),
    // −(9x−4)², −(9y−7)²
    (-0.2, [-16.0, 72.0, -81.0], [-49.0, 126.0, -81.0]),
];

impl Source {
    /// f(p).
    pub fn value(&self, p: DVec2) -> f64 {
        self.partial(p, 0, 0)
    }

    /// ∇f(p).
    pub fn gradient(&self, p: DVec2) -> DVec2 {
        DVec2::new(self.partial(p, 1, 0), self.partial(p, 0, 1))
    }

    /// ∂^{a+b}f/∂xᵃ∂yᵇ at p, exactly (up to rounding).
    pub fn partial(&self, p: DVec2, a: usize, b: usize) -> f64 {
        match self {
            Source::Polynomial(terms) => terms
                .iter()
                .map(|&(c, i, j)| {
                    let (i, j) = (i as usize, j as usize);
                    if a > i || b > j {
                        return 0.0;
                    }
                    let fx: f64 = ((i - a + 1)..=i).map(|m| m as f64).product();
                    let fy: f64 = ((j - b + 1)..=j).map(|m| m as f64).product();
                    c * fx * fy * p.x.powi((i - a) as i32) * p.y.powi((j - b) as i32)
                })
                .sum(),
            Source::Franke => FRANKE
                .iter()
                .map(|&(c, qx, qy)| {
                    c * exp_quad_derivative(qx, p.x, a) * exp_quad_derivative(qy, p.y, b)
                })
                .sum(),
        }
    }

    /// The jet of order `order` at p.
    pub fn jet(&self, p: DVec2, order: usize) -> Jet {
        Jet::from_fn(order, |a, b| self.partial(p, a, b))
    }

    /// The total degree of a polynomial source (`None` for Franke's function).
    pub fn degree(&self) -> Option<usize> {
        match self {
            Source::Polynomial(t) => Some(
                t.iter()
                    .filter(|(c, _, _)| *c != 0.0)
                    .map(|&(_, i, j)| (i + j) as usize)
                    .max()
                    .unwrap_or(0),
            ),
            Source::Franke => None,
        }
    }
}

fn check_points_values(points: &[DVec2], values: &[f64]) -> Result<()> {
    if points.len() != values.len() {
        return Err(Error::count(
            "values (one per point)",
            points.len(),
            values.len(),
        ));
    }
    crate::error::check_finite("points", points.iter().flat_map(|p| [p.x, p.y]))?;
    crate::error::check_finite("values", values.iter().copied())
}

/// The edge energy Σ_edges ∫ W''² of [`min_energy_gradients`] for given gradients, computed
/// directly from the cubic Hermite interpolant's second derivative at its two ends
/// (W'' is linear, so ∫ W''² = L(w₀² + w₀w₁ + w₁²)/3) — an evaluation independent of the
/// assembled normal equations.
pub fn edge_energy(points: &[DVec2], values: &[f64], edges: &[[usize; 2]], grads: &[DVec2]) -> f64 {
    edges
        .iter()
        .map(|&[a, b]| {
            let d = points[b] - points[a];
            let l = d.length();
            let e = d / l;
            let (da, db) = (grads[a].dot(e), grads[b].dot(e));
            let s = (values[b] - values[a]) / l;
            // Hermite cubic on [0, L]: W''(0) = (6s − 4da − 2db)/L, W''(L) = (−6s + 2da + 4db)/L.
            let w0 = (6.0 * s - 4.0 * da - 2.0 * db) / l;
            let w1 = (-6.0 * s + 2.0 * da + 4.0 * db) / l;
            l * (w0 * w0 + w0 * w1 + w1 * w1) / 3.0
        })
        .sum()
}

/// The result of [`min_energy_gradients`].
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalGradients {
    /// The minimising gradient at every point.
    pub gradients: Vec<DVec2>,
    /// Conjugate-gradient iterations used.
    pub iterations: usize,
    /// Final relative residual ‖b − Hg‖/‖b‖ (0 when b = 0).
    pub residual: f64,
}

/// The global minimum-energy gradients (Nielson 1983; Renka & Cline 1984; see the module
/// doc): minimise Σ_edges ∫ W''² over all vertex gradients. `edges` lists each triangulation
/// edge once. Errors: mismatched lengths, non-finite numbers, an edge of zero length, a
/// vertex without two non-parallel edges (the minimum is then not unique).
pub fn min_energy_gradients(
    points: &[DVec2],
    values: &[f64],
    edges: &[[usize; 2]],
) -> Result<GlobalGradients> {
    check_points_values(points, values)?;
    let n = points.len();
    // 2×2 diagonal blocks, off-diagonal blocks per edge, right-hand side.
    let mut diag = vec![[0.0f64; 3]; n]; // (xx, xy, yy)
    let mut off = Vec::with_capacity(edges.len()); // (a, b, coefficient 4/L, unit e)
    let mut rhs = vec![DVec2::ZERO; n];
    for &[a, b] in edges {
        if a >= n || b >= n || a == b {
            return Err(Error::Invalid(format!(
                "edge {a}-{b} does not join two of the {n} points"
            )));
        }
        let d = points[b] - points[a];
        let l = d.length();
        if l == 0.0 || !l.is_finite() {
            return Err(Error::Degenerate(format!(
                "edge {a}-{b} has zero length (repeated point)"
            )));
        }
        let e = d / l;
        let c = 4.0 / l;
        let s = (values[b] - values[a]) / l;
        // Energy (4/L)(da² + da db + db² − 3s(da + db) + 3s²), da = e·g_a: its Hessian blocks
        // are (8/L) e eᵀ on the diagonal and (4/L) e eᵀ off it; the linear part gives 12s/L·e.
        for v in [a, b] {
            diag[v][0] += 2.0 * c * e.x * e.x;
            diag[v][1] += 2.0 * c * e.x * e.y;
            diag[v][2] += 2.0 * c * e.y * e.y;
            rhs[v] += e * (3.0 * c * s);
        }
        off.push((a, b, c, e));
    }
    // Block-Jacobi preconditioner: inverse of each 2×2 block.
    let mut inv = Vec::with_capacity(n);
    for (v, [xx, xy, yy]) in diag.iter().copied().enumerate() {
        let det = xx * yy - xy * xy;
        if det <= 1e-14 * (xx * yy).max(f64::MIN_POSITIVE) || !det.is_finite() {
            return Err(Error::Degenerate(format!(
                "point {v} lacks two non-parallel edges: its gradient is not determined"
            )));
        }
        inv.push([yy / det, -xy / det, xx / det]);
    }
    let apply = |g: &[DVec2], out: &mut [DVec2]| {
        for v in 0..n {
            let [xx, xy, yy] = diag[v];
            out[v] = DVec2::new(xx * g[v].x + xy * g[v].y, xy * g[v].x + yy * g[v].y);
        }
        for &(a, b, c, e) in &off {
            out[a] += e * (c * e.dot(g[b]));
            out[b] += e * (c * e.dot(g[a]));
        }
    };
    let precond = |r: &[DVec2], z: &mut [DVec2]| {
        for v in 0..n {
            let [xx, xy, yy] = inv[v];
            z[v] = DVec2::new(xx * r[v].x + xy * r[v].y, xy * r[v].x + yy * r[v].y);
        }
    };
    let dot = |a: &[DVec2], b: &[DVec2]| a.iter().zip(b).map(|(x, y)| x.dot(*y)).sum::<f64>();
    let bnorm = dot(&rhs, &rhs).sqrt();
    // Start from the block-Jacobi guess.
    let mut g = vec![DVec2::ZERO; n];
    precond(&rhs, &mut g);
    let mut hg = vec![DVec2::ZERO; n];
    apply(&g, &mut hg);
    let mut r: Vec<DVec2> = rhs.iter().zip(&hg).map(|(b, h)| *b - *h).collect();
    let mut z = vec![DVec2::ZERO; n];
    precond(&r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut hp = vec![DVec2::ZERO; n];
    let mut best = (dot(&r, &r).sqrt(), g.clone());
    let mut stall = 0;
    let mut iterations = 0;
    let max_iter = 20 * n + 100;
    while iterations < max_iter && bnorm > 0.0 {
        if best.0 <= 1e-15 * bnorm {
            break;
        }
        iterations += 1;
        apply(&p, &mut hp);
        let php = dot(&p, &hp);
        if php <= 0.0 || !php.is_finite() {
            break;
        }
        let alpha = rz / php;
        for v in 0..n {
            g[v] += p[v] * alpha;
            r[v] -= hp[v] * alpha;
        }
        // Recompute the true residual now and then to avoid drift.
        if iterations % 50 == 0 {
            apply(&g, &mut hg);
            for v in 0..n {
                r[v] = rhs[v] - hg[v];
            }
        }
        let rn = dot(&r, &r).sqrt();
        if rn < best.0 * (1.0 - 1e-3) {
            best = (rn, g.clone());
            stall = 0;
        } else {
            // The residual no longer decreases: rounding level reached.
            stall += 1;
            if stall > 30 {
                break;
            }
        }
        precond(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for v in 0..n {
            p[v] = z[v] + p[v] * beta;
        }
    }
    let gradients = best.1;
    apply(&gradients, &mut hg);
    let res = rhs
        .iter()
        .zip(&hg)
        .map(|(b, h)| (*b - *h).length_squared())
        .sum::<f64>()
        .sqrt();
    Ok(GlobalGradients {
        gradients,
        iterations,
        residual: if bnorm > 0.0 { res / bnorm } else { res },
    })
}

/// For each point, the neighbours of its nearest rings (breadth first over `adjacency`)
/// until at least `want` are collected (or the component is exhausted).
fn ring_neighbours(adjacency: &[Vec<usize>], v: usize, want: usize) -> Vec<usize> {
    let mut seen = vec![v];
    let mut frontier = vec![v];
    let mut out = Vec::new();
    while out.len() < want && !frontier.is_empty() {
        let mut next = Vec::new();
        for &u in &frontier {
            for &w in &adjacency[u] {
                if !seen.contains(&w) {
                    seen.push(w);
                    next.push(w);
                }
            }
        }
        out.extend_from_slice(&next);
        frontier = next;
    }
    out
}

/// The input checks of [`local_jets`] and [`local_jets_up_to`].
fn check_jet_inputs(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
    order: usize,
) -> Result<()> {
    check_points_values(points, values)?;
    if !(1..=6).contains(&order) {
        return Err(Error::Invalid(format!(
            "local jet order {order} (use 1 to 6)"
        )));
    }
    if adjacency.len() != points.len() {
        return Err(Error::count(
            "adjacency lists (one per point)",
            points.len(),
            adjacency.len(),
        ));
    }
    Ok(())
}

/// Local estimate of the jet of order `order` (1 ≤ order ≤ 6) at every point: the weighted
/// least-squares polynomial of degree `order` through the point's own value, fitted to the
/// values of its nearest rings of neighbours (at least twice as many as unknowns; weights
/// 1/|h|² in units of the nearest distance). Exact for data from a polynomial of degree ≤
/// `order` whenever the fit is unique. `adjacency[v]` lists the neighbours of point v.
pub fn local_jets(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
    order: usize,
) -> Result<Vec<Jet>> {
    check_jet_inputs(points, values, adjacency, order)?;
    (0..points.len())
        .map(|v| local_jet(points, values, adjacency, v, order))
        .collect()
}

/// [`local_jets`] with a per-point fallback: at every point the jet of the highest order
/// ≤ `order` whose least-squares fit is determined (too few neighbours, or neighbours that
/// do not determine the fit, e.g. all on one line, lower the order down to 1), padded with
/// zero partials up to `order`. Returns the jets and, per point, the order actually fitted.
/// Errors as [`local_jets`] when not even the plane (order 1) is determined at some point.
pub fn local_jets_up_to(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
    order: usize,
) -> Result<(Vec<Jet>, Vec<usize>)> {
    check_jet_inputs(points, values, adjacency, order)?;
    let mut jets = Vec::with_capacity(points.len());
    let mut orders = Vec::with_capacity(points.len());
    for v in 0..points.len() {
        let mut fitted = order;
        let jet = loop {
            match local_jet(points, values, adjacency, v, fitted) {
                Ok(j) => break j,
                Err(Error::Degenerate(_)) if fitted > 1 => fitted -= 1,
                Err(e) => return Err(e),
            }
        };
        jets.push(jet.truncated(order));
        orders.push(fitted);
    }
    Ok((jets, orders))
}

/// The weighted least-squares jet of order `order` at point v (see [`local_jets`]).
fn local_jet(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
    v: usize,
    order: usize,
) -> Result<Jet> {
    let unknowns = jet_len(order) - 1;
    let nb = ring_neighbours(adjacency, v, 2 * unknowns);
    if nb.len() < unknowns {
        return Err(Error::Degenerate(format!(
            "point {v} has only {} neighbours, a degree-{order} fit needs {unknowns}",
            nb.len()
        )));
    }
    let scale = nb
        .iter()
        .map(|&u| (points[u] - points[v]).length())
        .fold(f64::INFINITY, f64::min);
    if scale == 0.0 {
        return Err(Error::Degenerate(format!("point {v} is repeated")));
    }
    let mut a = DMatrix::zeros(nb.len(), unknowns);
    let mut rhs = DVector::zeros(nb.len());
    for (row, &u) in nb.iter().enumerate() {
        let h = (points[u] - points[v]) / scale;
        let w = 1.0 / h.length_squared();
        let sw = w.sqrt();
        let mut col = 0;
        for t in 1..=order {
            for b in 0..=t {
                let aa = t - b;
                let fact: f64 = (1..=aa).chain(1..=b).map(|m| m as f64).product();
                a[(row, col)] = sw * h.x.powi(aa as i32) * h.y.powi(b as i32) / fact;
                col += 1;
            }
        }
        rhs[row] = sw * (values[u] - values[v]);
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if smin <= 1e-10 * smax {
        return Err(Error::Degenerate(format!(
            "the neighbours of point {v} do not determine a degree-{order} fit"
        )));
    }
    let sol = svd
        .solve(&rhs, 0.0)
        .map_err(|e| Error::Degenerate(format!("least squares at point {v}: {e}")))?;
    let mut d = vec![values[v]];
    let mut col = 0;
    for t in 1..=order {
        let f = scale.powi(t as i32);
        for _ in 0..=t {
            d.push(sol[col] / f);
            col += 1;
        }
    }
    Ok(Jet { order, d })
}

/// The cheap local gradient estimate: [`local_jets`] of order 1 (weighted least-squares plane
/// through the point's value). Exact for linear data.
pub fn local_gradients(
    points: &[DVec2],
    values: &[f64],
    adjacency: &[Vec<usize>],
) -> Result<Vec<DVec2>> {
    Ok(local_jets(points, values, adjacency, 1)?
        .iter()
        .map(Jet::gradient)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of order 4 (error O(h⁴)).
    fn fd(f: impl Fn(DVec2) -> f64, p: DVec2, dir: DVec2, h: f64) -> f64 {
        (-f(p + dir * (2.0 * h)) + 8.0 * f(p + dir * h) - 8.0 * f(p - dir * h)
            + f(p - dir * (2.0 * h)))
            / (12.0 * h)
    }

    #[test]
    fn franke_derivatives_match_finite_differences() {
        let s = Source::Franke;
        let p = DVec2::new(0.37, 0.61);
        // Known value of Franke's function at (0.5, 0.5)? Check the formula term by term.
        let direct = |q: DVec2| {
            let (x, y) = (q.x, q.y);
            0.75 * (-((9.0 * x - 2.0).powi(2) + (9.0 * y - 2.0).powi(2)) / 4.0).exp()
                + 0.75 * (-(9.0 * x + 1.0).powi(2) / 49.0 - (9.0 * y + 1.0) / 10.0).exp()
                + 0.5 * (-((9.0 * x - 7.0).powi(2) + (9.0 * y - 3.0).powi(2)) / 4.0).exp()
                - 0.2 * (-(9.0 * x - 4.0).powi(2) - (9.0 * y - 7.0).powi(2)).exp()
        };
        assert!((s.value(p) - direct(p)).abs() < 1e-14);
        let h = 1e-3;
        for (a, b) in [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (2, 1)] {
            let fx = fd(|q| s.partial(q, a, b), p, DVec2::X, h);
            let fy = fd(|q| s.partial(q, a, b), p, DVec2::Y, h);
            let scale = 1.0 + s.partial(p, a + 1, b).abs();
            assert!(
                (fx - s.partial(p, a + 1, b)).abs() < 1e-6 * scale,
                "{a},{b}"
            );
            assert!(
                (fy - s.partial(p, a, b + 1)).abs() < 1e-6 * scale,
                "{a},{b}"
            );
        }
    }

    #[test]
    fn polynomial_partials_and_jet_directional() {
        // f = 2x³y − y² + 5
        let s = Source::Polynomial(vec![(2.0, 3, 1), (-1.0, 0, 2), (5.0, 0, 0)]);
        let p = DVec2::new(0.5, -2.0);
        assert_eq!(s.partial(p, 2, 1), 12.0 * 0.5);
        assert_eq!(s.partial(p, 0, 2), -2.0);
        assert_eq!(s.partial(p, 4, 0), 0.0);
        assert_eq!(s.degree(), Some(4));
        let j = s.jet(p, 4);
        // D_u D_v f against finite differences of the gradient.
        let (u, v) = (DVec2::new(0.3, -1.1), DVec2::new(2.0, 0.7));
        let fdv = fd(|q| s.gradient(q).dot(v), p, u, 1e-3);
        assert!((j.directional(&[u, v]) - fdv).abs() < 1e-8);
        // The Taylor polynomial of order ≥ degree reproduces the polynomial.
        let h = DVec2::new(0.7, 0.4);
        assert!((j.taylor(h) - s.value(p + h)).abs() < 1e-12);
    }

    fn grid(k: usize, jitter: f64) -> (Vec<DVec2>, Vec<[usize; 2]>, Vec<Vec<usize>>) {
        // A (k+1)² grid on [0,1]², triangulated with alternating diagonals, jittered inside.
        let mut pts = Vec::new();
        let mut state = 12345u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let h = 1.0 / k as f64;
        for j in 0..=k {
            for i in 0..=k {
                let mut p = DVec2::new(i as f64 * h, j as f64 * h);
                if i > 0 && i < k && j > 0 && j < k {
                    p += DVec2::new(rnd(), rnd()) * (jitter * h);
                }
                pts.push(p);
            }
        }
        let id = |i: usize, j: usize| j * (k + 1) + i;
        let mut edges = Vec::new();
        for j in 0..=k {
            for i in 0..=k {
                if i < k {
                    edges.push([id(i, j), id(i + 1, j)]);
                }
                if j < k {
                    edges.push([id(i, j), id(i, j + 1)]);
                }
                if i < k && j < k {
                    if (i + j) % 2 == 0 {
                        edges.push([id(i, j), id(i + 1, j + 1)]);
                    } else {
                        edges.push([id(i + 1, j), id(i, j + 1)]);
                    }
                }
            }
        }
        let mut adj = vec![Vec::new(); pts.len()];
        for &[a, b] in &edges {
            adj[a].push(b);
            adj[b].push(a);
        }
        (pts, edges, adj)
    }

    #[test]
    fn global_gradients_reproduce_linear_data() {
        let (pts, edges, _) = grid(8, 0.4);
        let vals: Vec<f64> = pts.iter().map(|p| 3.0 - 2.0 * p.x + 0.5 * p.y).collect();
        let g = min_energy_gradients(&pts, &vals, &edges).unwrap();
        for gr in &g.gradients {
            assert!((*gr - DVec2::new(-2.0, 0.5)).length() < 1e-12, "{gr}");
        }
        assert!(edge_energy(&pts, &vals, &edges, &g.gradients) < 1e-20);
    }

    #[test]
    fn global_gradients_minimise_the_energy() {
        // The solution is a stationary point of the independently computed energy: central
        // differences of a quadratic are exact up to rounding.
        let (pts, edges, _) = grid(5, 0.3);
        let s = Source::Franke;
        let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
        let sol = min_energy_gradients(&pts, &vals, &edges).unwrap();
        assert!(sol.residual < 1e-13, "residual {}", sol.residual);
        let e0 = edge_energy(&pts, &vals, &edges, &sol.gradients);
        let h = 1e-3;
        let mut worst: f64 = 0.0;
        for v in 0..pts.len() {
            for dir in [DVec2::X, DVec2::Y] {
                let mut gp = sol.gradients.clone();
                gp[v] += dir * h;
                let mut gm = sol.gradients.clone();
                gm[v] -= dir * h;
                let d = (edge_energy(&pts, &vals, &edges, &gp)
                    - edge_energy(&pts, &vals, &edges, &gm))
                    / (2.0 * h);
                worst = worst.max(d.abs());
                // ...and any perturbation raises the energy.
                assert!(edge_energy(&pts, &vals, &edges, &gp) >= e0);
            }
        }
        assert!(
            worst < 1e-8 * (1.0 + e0),
            "largest energy derivative {worst}"
        );
        // And the CG solution agrees with a dense solve of the same normal equations built
        // from the energy's second differences.
        let m = 2 * pts.len();
        let energy_at = |x: &[f64]| {
            let g: Vec<DVec2> = x.chunks(2).map(|c| DVec2::new(c[0], c[1])).collect();
            edge_energy(&pts, &vals, &edges, &g)
        };
        let zero = vec![0.0; m];
        let e_zero = energy_at(&zero);
        let mut hmat = DMatrix::zeros(m, m);
        let mut grad0 = DVector::zeros(m);
        for i in 0..m {
            let mut xi = zero.clone();
            xi[i] = 1.0;
            let ei = energy_at(&xi);
            let mut xm = zero.clone();
            xm[i] = -1.0;
            let em = energy_at(&xm);
            grad0[i] = (ei - em) / 2.0;
            hmat[(i, i)] = ei + em - 2.0 * e_zero;
        }
        for i in 0..m {
            for j in 0..i {
                let mut x = zero.clone();
                x[i] = 1.0;
                x[j] = 1.0;
                let eij = energy_at(&x);
                let v = eij - e_zero - grad0[i] - grad0[j] - 0.5 * (hmat[(i, i)] + hmat[(j, j)]);
                hmat[(i, j)] = v;
                hmat[(j, i)] = v;
            }
        }
        let dense = hmat.cholesky().unwrap().solve(&(-grad0));
        for v in 0..pts.len() {
            let d = DVec2::new(dense[2 * v], dense[2 * v + 1]);
            assert!(
                (d - sol.gradients[v]).length() < 1e-8,
                "{v}: {d} vs {}",
                sol.gradients[v]
            );
        }
    }

    #[test]
    fn global_gradient_error_falls_with_refinement() {
        // Gradient error at the points of [0.2, 0.8]² for Franke's function, on a regular
        // grid (symmetric stencils: the error terms cancel, rate ≈ 4) and on a grid whose
        // interior points are jittered by up to ±15% of h (rate ≈ 1: the first-order
        // term Σ_e f''_e·e of the stationarity condition no longer cancels).
        let s = Source::Franke;
        for (jitter, label, min_rate) in [(0.0, "regular", 3.0), (0.3, "jittered", 0.8)] {
            let mut rows = Vec::new();
            for k in [16usize, 32, 64] {
                let (pts, edges, _) = grid(k, jitter);
                let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
                let g = min_energy_gradients(&pts, &vals, &edges).unwrap();
                let errs: Vec<f64> = pts
                    .iter()
                    .zip(&g.gradients)
                    .filter(|(p, _)| p.x > 0.2 && p.x < 0.8 && p.y > 0.2 && p.y < 0.8)
                    .map(|(p, gr)| (*gr - s.gradient(*p)).length())
                    .collect();
                let max = errs.iter().fold(0.0f64, |a, &b| a.max(b));
                let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
                println!(
                    "global gradients, Franke, {label} grid h = 1/{k}: interior error max {max:.3e}, rms {rms:.3e} ({} CG iterations, relative residual {:.1e})",
                    g.iterations, g.residual
                );
                assert!(g.residual < 1e-13);
                rows.push(rms);
            }
            let rates: Vec<f64> = rows.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            println!(
                "{label}: measured convergence rates of the rms error (log2 ratio per halving of h) {rates:.2?}"
            );
            assert!(
                rates.iter().all(|&r| r > min_rate),
                "{label} rates {rates:?}"
            );
        }
    }

    #[test]
    fn local_fits_are_exact_for_their_degree() {
        let (pts, _, adj) = grid(6, 0.35);
        let lin = Source::Polynomial(vec![(1.0, 0, 0), (2.0, 1, 0), (-3.0, 0, 1)]);
        let vals: Vec<f64> = pts.iter().map(|p| lin.value(*p)).collect();
        for g in local_gradients(&pts, &vals, &adj).unwrap() {
            assert!((g - DVec2::new(2.0, -3.0)).length() < 1e-10);
        }
        let cubic = Source::Polynomial(vec![(1.0, 3, 0), (-2.0, 1, 2), (0.5, 0, 2), (1.0, 1, 0)]);
        let vals: Vec<f64> = pts.iter().map(|p| cubic.value(*p)).collect();
        let jets = local_jets(&pts, &vals, &adj, 3).unwrap();
        for (p, j) in pts.iter().zip(&jets) {
            let exact = cubic.jet(*p, 3);
            for (x, y) in j.partials().iter().zip(exact.partials()) {
                assert!((x - y).abs() < 1e-7 * (1.0 + y.abs()), "{x} vs {y} at {p}");
            }
        }
    }

    #[test]
    fn errors_name_the_problem() {
        let pts = [DVec2::ZERO, DVec2::X, DVec2::X * 2.0];
        let e = min_energy_gradients(&pts, &[0.0, 1.0, 2.0], &[[0, 1], [1, 2]]).unwrap_err();
        assert!(e.to_string().contains("non-parallel"), "{e}");
        let e = min_energy_gradients(&pts, &[0.0, 1.0], &[[0, 1]]).unwrap_err();
        assert!(matches!(e, Error::Count { .. }));
        let e = min_energy_gradients(&pts, &[0.0, 1.0, 2.0], &[[0, 7]]).unwrap_err();
        assert!(e.to_string().contains("0-7"));
    }
}
