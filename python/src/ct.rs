//! Clough–Tocher interpolation of scattered data (Farin §IV) for
//! `blossom_cagd.CloughTocher2DInterpolator`: one interpolant per value column over one
//! triangulation; queries are located once and evaluated for every column, in parallel.

use crate::errors::{Failure, kind, run};
use blossom::glam::DVec2;
use blossom::triangle::clough_tocher::c1::EdgeRule;
use blossom::triangle::clough_tocher::{C2Joins, CloughTocher, GradientMethod, Scheme};
use blossom::triangle::mesh::Triangulation;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray3,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use rayon::prelude::*;

/// The number of threads queries are evaluated on (rayon's pool).
#[pyfunction]
pub fn num_threads() -> usize {
    rayon::current_num_threads()
}

/// Queries below this count are evaluated on the calling thread.
const PARALLEL_FROM: usize = 4096;

/// Clough–Tocher interpolants of the columns of `values` over one triangulation.
#[pyclass(module = "blossom_cagd._core", frozen)]
#[derive(Debug)]
pub struct CloughTocherCore {
    cts: Vec<CloughTocher>,
    npoints: usize,
    triangles: Vec<[usize; 3]>,
    c1_edges: Vec<[usize; 2]>,
    estimate: String,
}

/// One interpolant per column of `values` (row-major (n, k)) over one triangulation: the
/// given triangles, or the Delaunay triangulation of the points.
fn build(
    points: Vec<DVec2>,
    triangles: Option<Vec<[usize; 3]>>,
    values: &[f64],
    ncols: usize,
    gradients: Option<&[f64]>,
    scheme: Scheme,
    method: GradientMethod,
    joins: C2Joins,
) -> Result<CloughTocherCore, Failure> {
    let npoints = points.len();
    if values.len() != npoints * ncols {
        return Err(kind(
            "ShapeError",
            format!(
                "values: expected {npoints} rows (one per point), got {}",
                values.len() / ncols.max(1)
            ),
        ));
    }
    if let Some(g) = gradients
        && g.len() != npoints * ncols * 2
    {
        return Err(kind(
            "ShapeError",
            format!(
                "gradients: expected shape ({npoints}, {ncols}, 2), got {} numbers",
                g.len()
            ),
        ));
    }
    let tri = match triangles {
        Some(t) => Triangulation::new(points, t)?,
        None => Triangulation::delaunay(points)?,
    };
    // The columns are independent: built in parallel.
    let built: Vec<(CloughTocher, String)> = (0..ncols)
        .into_par_iter()
        .map(|c| {
            let col: Vec<f64> = (0..npoints).map(|i| values[i * ncols + c]).collect();
            let grads: Option<Vec<DVec2>> = gradients.map(|g| {
                (0..npoints)
                    .map(|i| DVec2::new(g[(i * ncols + c) * 2], g[(i * ncols + c) * 2 + 1]))
                    .collect()
            });
            let (ct, how) =
                CloughTocher::from_values(&tri, &col, grads.as_deref(), scheme, method)?;
            let ct = match (scheme, joins) {
                (Scheme::C2, C2Joins::Strict) => ct.with_c2_joins(C2Joins::Strict)?,
                _ => ct,
            };
            Ok((ct, format!("{how:?}")))
        })
        .collect::<Result<_, Failure>>()?;
    let estimate = built
        .last()
        .map_or_else(|| "given".to_string(), |b| b.1.clone());
    let cts: Vec<CloughTocher> = built.into_iter().map(|b| b.0).collect();
    let triangles = cts
        .first()
        .map(|c| c.triangles().to_vec())
        .unwrap_or_default();
    let mut c1_edges: Vec<[usize; 2]> = cts.iter().flat_map(|c| c.c1_edges().to_vec()).collect();
    c1_edges.sort_unstable();
    c1_edges.dedup();
    Ok(CloughTocherCore {
        cts,
        npoints,
        triangles,
        c1_edges,
        estimate,
    })
}

type Evaluated<'py> = (Bound<'py, PyArray2<f64>>, Option<Bound<'py, PyArray3<f64>>>);

#[pymethods]
impl CloughTocherCore {
    /// Builds the interpolants: `points` (n, 2), `values` (n, k), optional `triangles`
    /// (m, 3) (else Delaunay) and `gradients` (n, k, 2); `scheme` "c1" or "c2", `edge`
    /// "centroid-linear" or "normal-linear" (C¹), `gradient_method` "global" or "local",
    /// `c2_joins` "guarded" or "strict".
    #[new]
    #[pyo3(signature = (points, values, triangles, gradients, scheme, edge, gradient_method, c2_joins))]
    fn new(
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        triangles: Option<PyReadonlyArray2<'_, i64>>,
        gradients: Option<PyReadonlyArray3<'_, f64>>,
        scheme: &str,
        edge: &str,
        gradient_method: &str,
        c2_joins: &str,
    ) -> PyResult<Self> {
        let ncols = values.shape()[1];
        let pts: Vec<DVec2> = points
            .as_slice()?
            .chunks_exact(2)
            .map(|c| DVec2::new(c[0], c[1]))
            .collect();
        let tris: Option<Vec<[usize; 3]>> = match &triangles {
            None => None,
            Some(t) => {
                let s = t.as_slice()?;
                let n = pts.len();
                let mut out = Vec::with_capacity(s.len() / 3);
                for (i, c) in s.chunks_exact(3).enumerate() {
                    let mut tri = [0usize; 3];
                    for (j, &v) in c.iter().enumerate() {
                        if v < 0 || v as usize >= n {
                            return Err(crate::errors::to_py(
                                py,
                                kind(
                                    "ShapeError",
                                    format!(
                                        "triangles[{i}][{j}]: index {v} is not one of the {n} points"
                                    ),
                                ),
                            ));
                        }
                        tri[j] = v as usize;
                    }
                    out.push(tri);
                }
                Some(out)
            }
        };
        let vals = values.as_slice()?;
        let grads = gradients.as_ref().map(|g| g.as_slice()).transpose()?;
        let (scheme, edge, gm, joins) = (
            scheme.to_string(),
            edge.to_string(),
            gradient_method.to_string(),
            c2_joins.to_string(),
        );
        run(py, move || {
            let scheme = match scheme.as_str() {
                "c1" => {
                    let rule = EdgeRule::parse(&edge)?;
                    if rule == EdgeRule::Data {
                        return Err(kind(
                            "InputError",
                            "edge: \"data\" needs edge data; use \"centroid-linear\" or \"normal-linear\"",
                        ));
                    }
                    Scheme::C1(rule)
                }
                "c2" => Scheme::C2,
                s => {
                    return Err(kind(
                        "InputError",
                        format!("scheme: \"{s}\" is unknown (use \"c1\" or \"c2\")"),
                    ));
                }
            };
            let method = match gm.as_str() {
                "global" => GradientMethod::Global,
                "local" => GradientMethod::Local,
                s => {
                    return Err(kind(
                        "InputError",
                        format!(
                            "gradient_method: \"{s}\" is unknown (use \"global\" or \"local\")"
                        ),
                    ));
                }
            };
            let joins = match joins.as_str() {
                "guarded" => C2Joins::Guarded,
                "strict" => C2Joins::Strict,
                s => {
                    return Err(kind(
                        "InputError",
                        format!("c2_joins: \"{s}\" is unknown (use \"guarded\" or \"strict\")"),
                    ));
                }
            };
            build(pts, tris, vals, ncols, grads, scheme, method, joins)
        })
    }

    /// Values (q, k) at the query rows `xi` (q, 2), `fill` outside the triangulation, and
    /// with `gradients` also the gradients (q, k, 2).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        xi: PyReadonlyArray2<'py, f64>,
        fill: f64,
        gradients: bool,
    ) -> PyResult<Evaluated<'py>> {
        let q = xi.shape()[0];
        let k = self.cts.len();
        let xs = xi.as_slice()?;
        let (vals, grads) = run(py, || {
            let mut vals = vec![fill; q * k];
            let mut grads = if gradients {
                vec![fill; q * k * 2]
            } else {
                Vec::new()
            };
            let one = |p: &[f64], v: &mut [f64], g: &mut [f64]| {
                let Some(first) = self.cts.first() else {
                    return;
                };
                if let Some((t, l)) = first.locate(DVec2::new(p[0], p[1])) {
                    for (c, ct) in self.cts.iter().enumerate() {
                        let (val, gr) = ct.eval_in(t, l);
                        v[c] = val;
                        if !g.is_empty() {
                            g[2 * c] = gr.x;
                            g[2 * c + 1] = gr.y;
                        }
                    }
                }
            };
            let chunk = 1024;
            if q >= PARALLEL_FROM && gradients {
                xs.par_chunks(2 * chunk)
                    .zip(vals.par_chunks_mut(k * chunk))
                    .zip(grads.par_chunks_mut(2 * k * chunk))
                    .for_each(|((x, v), g)| {
                        for (i, p) in x.chunks_exact(2).enumerate() {
                            one(
                                p,
                                &mut v[i * k..(i + 1) * k],
                                &mut g[2 * i * k..2 * (i + 1) * k],
                            );
                        }
                    });
            } else if q >= PARALLEL_FROM {
                xs.par_chunks(2 * chunk)
                    .zip(vals.par_chunks_mut(k * chunk))
                    .for_each(|(x, v)| {
                        for (i, p) in x.chunks_exact(2).enumerate() {
                            one(p, &mut v[i * k..(i + 1) * k], &mut []);
                        }
                    });
            } else {
                for (i, p) in xs.chunks_exact(2).enumerate() {
                    let g: &mut [f64] = if gradients {
                        &mut grads[2 * i * k..2 * (i + 1) * k]
                    } else {
                        &mut []
                    };
                    one(p, &mut vals[i * k..(i + 1) * k], g);
                }
            }
            Ok((vals, grads))
        })?;
        let v = PyArray1::from_vec(py, vals).reshape([q, k])?;
        let g = if gradients {
            Some(PyArray1::from_vec(py, grads).reshape([q, k, 2])?)
        } else {
            None
        };
        Ok((v, g))
    }

    /// The vertex gradients used, (n, k, 2).
    fn vertex_gradients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let k = self.cts.len();
        let mut out = vec![0.0; self.npoints * k * 2];
        for (c, ct) in self.cts.iter().enumerate() {
            for (i, j) in ct.jets().iter().enumerate() {
                let g = j.gradient();
                out[(i * k + c) * 2] = g.x;
                out[(i * k + c) * 2 + 1] = g.y;
            }
        }
        PyArray1::from_vec(py, out).reshape([self.npoints, k, 2])
    }

    /// The triangles used (m, 3), counter-clockwise.
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let flat: Vec<i64> = self
            .triangles
            .iter()
            .flat_map(|t| t.map(|v| v as i64))
            .collect();
        PyArray1::from_vec(py, flat).reshape([self.triangles.len(), 3])
    }

    /// The edges the C² guard joined only C¹ (pairs, smaller index first).
    fn c1_edges(&self) -> Vec<[usize; 2]> {
        self.c1_edges.clone()
    }

    /// How the vertex derivatives were obtained, in words.
    fn estimate(&self) -> String {
        self.estimate.clone()
    }
}
