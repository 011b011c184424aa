//! Bézier tensors, B-splines and Bézier triangles: evaluation, derivatives, composition,
//! elevation, subdivision and blossoms, on flat arrays of control points (one row per point).

use crate::errors::{Failure, kind, run};
use blossom::Hom;
use blossom::Point;
use blossom::compose::{InnerMap, Method, TriangleMap, compose_triangle, compose_with};
use blossom::glam::{DVec2, DVec3, DVec4};
use blossom::spline::BSplineTensor;
use blossom::tensor::{TensorMap, TensorNet};
use blossom::triangle::{Domain, TrianglePatch};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// Runs `$body` with `$P` the point type of `$dim` coordinates.
macro_rules! by_dim {
    ($dim:expr, $P:ident => $body:expr) => {
        match $dim {
            1 => {
                type $P = f64;
                $body
            }
            2 => {
                type $P = DVec2;
                $body
            }
            3 => {
                type $P = DVec3;
                $body
            }
            4 => {
                type $P = DVec4;
                $body
            }
            d => Err(kind(
                "ShapeError",
                format!("control points with {d} coordinates are not supported (1 to 4)"),
            )),
        }
    };
}

/// Rows of a (n, d) array as points.
fn points_of<P: Point>(flat: &[f64], dim: usize) -> Vec<P> {
    flat.chunks_exact(dim).map(P::from_coords).collect()
}

/// Points as one flat vector of coordinates.
fn flat_of<P: Point>(points: &[P]) -> Vec<f64> {
    let mut out = Vec::with_capacity(points.len() * P::DIM);
    for p in points {
        for i in 0..P::DIM {
            out.push(p.coord(i));
        }
    }
    out
}

/// A contiguous slice of a read-only array.
fn slice<'a, D: numpy::ndarray::Dimension>(
    a: &'a numpy::PyReadonlyArray<'_, f64, D>,
    what: &str,
) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        pyo3::exceptions::PyValueError::new_err(format!("{what}: array is not contiguous"))
    })
}

fn opt_vec(w: &Option<PyReadonlyArray1<'_, f64>>) -> PyResult<Option<Vec<f64>>> {
    w.as_ref()
        .map(|w| slice(w, "weights").map(<[f64]>::to_vec))
        .transpose()
}

/// An array of shape (n, dim) from a flat vector.
fn array2<'py>(py: Python<'py>, flat: Vec<f64>, dim: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = flat.len().checked_div(dim).unwrap_or(0);
    let a = numpy::ndarray::Array2::from_shape_vec((n, dim), flat)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

fn method_of(s: &str) -> Result<Method, Failure> {
    s.parse::<Method>().map_err(|_| {
        kind(
            "InputError",
            format!("method: \"{s}\" is unknown (use \"product\" or \"direct\")"),
        )
    })
}

/// Checks that a composed map is finite with non-zero weights (as `blossom compose` does).
fn check_composed<P: Point>(m: &TensorMap<P>) -> Result<(), Failure> {
    if let Some(w) = m.weights()
        && let Some(i) = w.iter().position(|x| *x == 0.0 || !x.is_finite())
    {
        return Err(Failure::Core(blossom::Error::Weight(format!(
            "composed weight {i} is {}: that control point lies at infinity (does the inner map leave the outer domain?)",
            w[i]
        ))));
    }
    if let Some(k) = m.points().iter().position(|p| !p.is_finite_point()) {
        return Err(kind(
            "NonFiniteError",
            format!(
                "the composed map overflows: result control point {k} is not finite (scale the input's coordinates or weights down)"
            ),
        ));
    }
    Ok(())
}

type Composed = (Vec<usize>, Vec<f64>, Option<Vec<f64>>, usize);

fn parts<P: Point>(m: &TensorMap<P>) -> Composed {
    (
        m.degree().to_vec(),
        flat_of(&m.points()),
        m.weights(),
        P::DIM,
    )
}

fn inner_of(
    degree: Vec<usize>,
    flat: &[f64],
    dim: usize,
    weights: Option<Vec<f64>>,
) -> Result<InnerMap, Failure> {
    let n = flat.len().checked_div(dim).unwrap_or(0);
    let coords = (0..dim)
        .map(|d| (0..n).map(|g| flat[g * dim + d]).collect())
        .collect();
    Ok(InnerMap::new(degree, coords, weights)?)
}

/// Values (or the partial derivative of the given orders) of a tensor-product Bézier map at
/// the parameter rows of `u`: an array (q, dim).
#[pyfunction]
#[pyo3(signature = (degree, points, weights, u, orders=None))]
pub fn tensor_eval<'py>(
    py: Python<'py>,
    degree: Vec<usize>,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    u: PyReadonlyArray2<'py, f64>,
    orders: Option<Vec<usize>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let dim = points.shape()[1];
    let k = u.shape()[1];
    let (pts, us, w) = (
        slice(&points, "points")?,
        slice(&u, "u")?,
        opt_vec(&weights)?,
    );
    let out = run(py, move || {
        by_dim!(dim, P => {
            let m = TensorMap::<P>::new(degree, points_of(pts, dim), w)?;
            if k != m.params() {
                return Err(kind("ShapeError", format!(
                    "u has {k} columns but the map has {} parameters", m.params())));
            }
            let mut out = Vec::with_capacity(us.len() / k.max(1) * dim);
            for row in us.chunks_exact(k.max(1)) {
                let p: P = match (&orders, &m) {
                    (None, m) => m.eval(row)?,
                    (Some(o), TensorMap::Polynomial(n)) => n.partial_at(row, o)?,
                    (Some(o), TensorMap::Rational(r)) => r.partial_at(row, o)?,
                };
                for i in 0..dim {
                    out.push(p.coord(i));
                }
            }
            Ok(out)
        })
    })?;
    array2(py, out, dim)
}

fn compose_parts(
    outer_degree: Vec<usize>,
    outer: &[f64],
    dim: usize,
    outer_w: Option<Vec<f64>>,
    inner: &InnerMap,
    method: Method,
    repeat: usize,
) -> Result<(Composed, f64), Failure> {
    by_dim!(dim, P => {
        let o = TensorMap::<P>::new(outer_degree, points_of(outer, dim), outer_w)?;
        if inner.dim() != o.params() {
            return Err(kind("ShapeError", format!(
                "inner control points have {} coordinates but the outer map has {} parameters",
                inner.dim(), o.params())));
        }
        let mut m = compose_with(&o, inner, method)?;
        let start = std::time::Instant::now();
        for _ in 1..repeat {
            m = compose_with(&o, inner, method)?;
        }
        let per = start.elapsed().as_secs_f64() / (repeat.max(2) - 1) as f64;
        check_composed(&m)?;
        Ok((parts(&m), per))
    })
}

type ComposedPy<'py> = (
    Vec<usize>,
    Bound<'py, PyArray2<f64>>,
    Option<Bound<'py, PyArray1<f64>>>,
);

fn composed_py(py: Python<'_>, c: Composed) -> PyResult<ComposedPy<'_>> {
    let (deg, pts, w, dim) = c;
    Ok((
        deg,
        array2(py, pts, dim)?,
        w.map(|w| PyArray1::from_vec(py, w)),
    ))
}

/// `outer ∘ inner` for tensor-product Bézier maps (Lasser's Theorems 1–4): the degree, the
/// control points (rows) and the weights (None when polynomial).
#[pyfunction]
pub fn tensor_compose<'py>(
    py: Python<'py>,
    outer_degree: Vec<usize>,
    outer_points: PyReadonlyArray2<'py, f64>,
    outer_weights: Option<PyReadonlyArray1<'py, f64>>,
    inner_degree: Vec<usize>,
    inner_points: PyReadonlyArray2<'py, f64>,
    inner_weights: Option<PyReadonlyArray1<'py, f64>>,
    method: &str,
) -> PyResult<ComposedPy<'py>> {
    let dim = outer_points.shape()[1];
    let kdim = inner_points.shape()[1];
    let (o, i) = (
        slice(&outer_points, "outer")?,
        slice(&inner_points, "inner")?,
    );
    let (ow, iw) = (opt_vec(&outer_weights)?, opt_vec(&inner_weights)?);
    let method = method.to_string();
    let c = run(py, move || {
        let inner = inner_of(inner_degree, i, kdim, iw)?;
        Ok(compose_parts(outer_degree, o, dim, ow, &inner, method_of(&method)?, 1)?.0)
    })?;
    composed_py(py, c)
}

/// The core's own time per composition (seconds), the maps read once and composed `repeat`
/// times natively: the reference for the per-call overhead of [`tensor_compose`].
#[pyfunction]
pub fn tensor_compose_repeat<'py>(
    py: Python<'py>,
    outer_degree: Vec<usize>,
    outer_points: PyReadonlyArray2<'py, f64>,
    inner_degree: Vec<usize>,
    inner_points: PyReadonlyArray2<'py, f64>,
    repeat: usize,
) -> PyResult<f64> {
    let dim = outer_points.shape()[1];
    let kdim = inner_points.shape()[1];
    let (o, i) = (
        slice(&outer_points, "outer")?,
        slice(&inner_points, "inner")?,
    );
    run(py, move || {
        let inner = inner_of(inner_degree, i, kdim, None)?;
        Ok(compose_parts(
            outer_degree,
            o,
            dim,
            None,
            &inner,
            Method::Product,
            repeat + 1,
        )?
        .1)
    })
}

/// The partial derivative of the given orders of X = A/ω from the homogeneous partials by the
/// Leibniz rule: X^{(r)} = (A^{(r)} − Σ_{0 ≠ s ≤ r} C(r, s) ω^{(s)} X^{(r−s)}) / ω.
fn rational_partial<P: Point>(
    partial: impl Fn(&[usize]) -> Result<Hom<P>, Failure>,
    orders: &[usize],
) -> Result<P, Failure> {
    let grid = TensorNet::constant(orders.to_vec(), 0.0f64)?;
    let cnt = grid.points().len();
    let h: Vec<Hom<P>> = (0..cnt)
        .map(|f| partial(&grid.multi_index(f)))
        .collect::<Result<_, _>>()?;
    let w0 = h[0].w;
    if w0 == 0.0 {
        return Err(Failure::Core(blossom::Error::Weight(
            "the weight vanishes at this parameter".into(),
        )));
    }
    let mut xs: Vec<P> = Vec::with_capacity(cnt);
    for f in 0..cnt {
        let q = grid.multi_index(f);
        let mut a = h[f].wp;
        for (g, hg) in h.iter().enumerate().take(f + 1).skip(1) {
            let s = grid.multi_index(g);
            if s.iter().zip(&q).all(|(a, b)| a <= b) {
                let c: f64 = s
                    .iter()
                    .zip(&q)
                    .map(|(&si, &qi)| blossom::bernstein::binomial(qi, si))
                    .product();
                let rest: Vec<usize> = q.iter().zip(&s).map(|(a, b)| a - b).collect();
                a = a - xs[grid.flat_index(&rest)] * (c * hg.w);
            }
        }
        xs.push(a * (1.0 / w0));
    }
    Ok(xs[cnt - 1])
}

/// Values (or a partial derivative) of a tensor-product B-spline at the parameter rows of `u`.
#[pyfunction]
#[pyo3(signature = (degrees, knots, points, weights, u, orders=None))]
pub fn bspline_eval<'py>(
    py: Python<'py>,
    degrees: Vec<usize>,
    knots: Vec<Vec<f64>>,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    u: PyReadonlyArray2<'py, f64>,
    orders: Option<Vec<usize>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let dim = points.shape()[1];
    let k = u.shape()[1];
    let (pts, us, w) = (
        slice(&points, "points")?,
        slice(&u, "u")?,
        opt_vec(&weights)?,
    );
    let out = run(py, move || {
        if k != degrees.len() {
            return Err(kind(
                "ShapeError",
                format!(
                    "u has {k} columns but the B-spline has {} parameters",
                    degrees.len()
                ),
            ));
        }
        by_dim!(dim, P => {
            let ps: Vec<P> = points_of(pts, dim);
            let hom: Vec<Hom<P>> = match &w {
                None => ps.iter().map(|p| Hom::new(*p, 1.0)).collect(),
                Some(w) => blossom::spline::bspline::to_homogeneous(&ps, w)?,
            };
            let zero = vec![0; k];
            let orders = orders.unwrap_or(zero);
            let mut out = Vec::with_capacity(us.len() / k.max(1) * dim);
            if w.is_none() {
                let s = BSplineTensor::new(degrees, knots, ps)?;
                for row in us.chunks_exact(k.max(1)) {
                    let p = s.partial_at(row, &orders)?;
                    out.extend((0..dim).map(|i| p.coord(i)));
                }
            } else {
                let s = BSplineTensor::new(degrees, knots, hom)?;
                for row in us.chunks_exact(k.max(1)) {
                    let p = rational_partial(|o| Ok(s.partial_at(row, o)?), &orders)?;
                    out.extend((0..dim).map(|i| p.coord(i)));
                }
            }
            Ok(out)
        })
    })?;
    array2(py, out, dim)
}

/// A triangle patch in homogeneous form (unit weights when polynomial).
fn hom_patch<P: Point>(
    degree: usize,
    flat: &[f64],
    dim: usize,
    weights: &Option<Vec<f64>>,
) -> Result<TrianglePatch<Hom<P>>, Failure> {
    let pts: Vec<P> = points_of(flat, dim);
    let h = match weights {
        None => pts.iter().map(|p| Hom::new(*p, 1.0)).collect(),
        Some(w) => blossom::point::homogenize("a rational triangle", pts, w.clone())?,
    };
    Ok(TrianglePatch::new(degree, h)?)
}

/// Euclidean points (flat) and weights of homogeneous ordinates.
fn split_hom<P: Point>(h: &[Hom<P>]) -> (Vec<f64>, Vec<f64>) {
    let pts: Vec<P> = h.iter().map(Hom::project).collect();
    (flat_of(&pts), h.iter().map(|x| x.w).collect())
}

fn bary_rows(flat: &[f64]) -> Vec<DVec3> {
    flat.chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect()
}

/// Values of a Bézier triangle at barycentric rows (q, 3).
#[pyfunction]
pub fn triangle_eval<'py>(
    py: Python<'py>,
    degree: usize,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    bary: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let dim = points.shape()[1];
    let (pts, b, w) = (
        slice(&points, "points")?,
        slice(&bary, "bary")?,
        opt_vec(&weights)?,
    );
    let out = run(py, move || {
        by_dim!(dim, P => {
            let m = TriangleMap::<P>::new(degree, points_of(pts, dim), w, None)?;
            let mut out = Vec::with_capacity(b.len() / 3 * dim);
            for u in bary_rows(b) {
                let p = m.eval(u)?;
                out.extend((0..dim).map(|i| p.coord(i)));
            }
            Ok(out)
        })
    })?;
    array2(py, out, dim)
}

type PatchPy<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// The triangle raised by r degrees (Farin's eq. (25)): points and weights.
#[pyfunction]
pub fn triangle_elevate<'py>(
    py: Python<'py>,
    degree: usize,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    r: usize,
) -> PyResult<PatchPy<'py>> {
    let dim = points.shape()[1];
    let (pts, w) = (slice(&points, "points")?, opt_vec(&weights)?);
    let (p, w) = run(py, move || {
        by_dim!(dim, P => {
            let e = hom_patch::<P>(degree, pts, dim, &w)?.elevate(r)?;
            Ok(split_hom(e.points()))
        })
    })?;
    Ok((array2(py, p, dim)?, PyArray1::from_vec(py, w)))
}

/// The three patches of the subdivision at the barycentric point u (over (U, P2, P3),
/// (P1, U, P3), (P1, P2, U)).
#[pyfunction]
pub fn triangle_subdivide<'py>(
    py: Python<'py>,
    degree: usize,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    u: [f64; 3],
) -> PyResult<Vec<PatchPy<'py>>> {
    let dim = points.shape()[1];
    let (pts, w) = (slice(&points, "points")?, opt_vec(&weights)?);
    let pieces = run(py, move || {
        by_dim!(dim, P => {
            let h = hom_patch::<P>(degree, pts, dim, &w)?;
            Ok(h.subdivide(DVec3::from_array(u)).iter().map(|p| split_hom(p.points())).collect::<Vec<_>>())
        })
    })?;
    pieces
        .into_iter()
        .map(|(p, w)| Ok((array2(py, p, dim)?, PyArray1::from_vec(py, w))))
        .collect()
}

/// The blossom b(u_1, …, u_n) at n barycentric arguments (rows of `args`).
#[pyfunction]
pub fn triangle_blossom<'py>(
    py: Python<'py>,
    degree: usize,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    args: PyReadonlyArray2<'py, f64>,
) -> PyResult<Vec<f64>> {
    let dim = points.shape()[1];
    let (pts, a, w) = (
        slice(&points, "points")?,
        slice(&args, "args")?,
        opt_vec(&weights)?,
    );
    run(py, move || {
        by_dim!(dim, P => {
            let h = hom_patch::<P>(degree, pts, dim, &w)?;
            let b = h.blossom(&bary_rows(a))?;
            if b.w == 0.0 {
                return Err(Failure::Core(blossom::Error::Weight("the blossom's weight is 0".into())));
            }
            Ok(b.project().coords())
        })
    })
}

/// `outer ∘ inner` for a Bézier triangle `outer` (Lasser's Remark 1): inner points with 2
/// cartesian coordinates (in `domain`, the unit triangle when None) or 3 barycentric ones.
#[pyfunction]
pub fn triangle_compose<'py>(
    py: Python<'py>,
    degree: usize,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    domain: Option<[[f64; 2]; 3]>,
    inner_degree: Vec<usize>,
    inner_points: PyReadonlyArray2<'py, f64>,
    inner_weights: Option<PyReadonlyArray1<'py, f64>>,
    method: &str,
) -> PyResult<ComposedPy<'py>> {
    let dim = points.shape()[1];
    let kdim = inner_points.shape()[1];
    let (o, i) = (slice(&points, "outer")?, slice(&inner_points, "inner")?);
    let (ow, iw) = (opt_vec(&weights)?, opt_vec(&inner_weights)?);
    let method = method.to_string();
    let c = run(py, move || {
        let method = method_of(&method)?;
        let inner = inner_of(inner_degree, i, kdim, iw)?;
        let domain = domain
            .map(|d| Domain::from_array(d.map(DVec2::from_array)))
            .transpose()?;
        by_dim!(dim, P => {
            let m = TriangleMap::<P>::new(degree, points_of(o, dim), ow, domain)?;
            let r = compose_triangle(&m, &inner, method)?;
            check_composed(&r)?;
            Ok(parts(&r))
        })
    })?;
    composed_py(py, c)
}
