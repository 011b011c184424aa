//! The one reader of geometric objects: a document's wire objects (docs/FORMATS.md §4,
//! [`ObjectJson`]) become `blossom` maps here, and nowhere else in the editor.
//!
//! * A `tensor` object is the (rational) tensor-product Bézier map
//!   F(u) = Σ_i w_i b_i B_i(u) / Σ_i w_i B_i(u), the last parameter fastest in `points`
//!   (docs/FORMATS.md §3.1): [`tensor_map3`], [`tensor_object3`].
//! * A `bspline` object is the (rational) tensor B-spline Σ_i w_i d_i N_i(u) / Σ_i w_i N_i(u),
//!   rational ones kept in homogeneous form (Lasser 1991 §IV): [`spline_map`], read through
//!   [`super::SplineSurfaceNet`] and [`super::CurveNet`].
//! * A `triangle` object is Farin's Bézier triangle Σ_{i+j+k=n} b_ijk B^n_ijk(τ) over its
//!   domain triangle (docs/FORMATS.md §3.2 order). Scalar ordinates are the functional patch,
//!   drawn as its graph with control points at the abscissae (i P1 + j P2 + k P3)/n (Farin 1980
//!   §1.2): [`triangle_map3`], [`functional_patch`].
//!
//! Points with fewer than 3 coordinates get zeros (a 2-D surface is Lasser's "2D solid").
//! Every number must be finite; a message names the field, e.g. `surfaces[0].object.points[3]`.
//! The document keeps the objects as read, exact strings included, so that saving writes
//! back what was read; the validation ([`super::Document::validate`]), the pictures, the
//! exporters and the editor's derived results all read them through these functions.

use crate::format::{FormatError, Num, ObjectJson, TensorJson, TriangleJson};
use crate::format::{nums_f64, rows_f64};
use blossom::compose::{InnerMap, TriangleMap};
use blossom::glam::{DVec2, DVec3};
use blossom::spline::BSplineTensor;
use blossom::tensor::TensorMap;
use blossom::triangle::{Domain, TrianglePatch};
use blossom::{Hom, Point};

fn error(what: &str, e: impl std::fmt::Display) -> FormatError {
    FormatError(format!("{what}: {e}"))
}

/// A point of up to 3 coordinates in R³ (missing coordinates are 0).
pub fn pad3(r: &[f64]) -> DVec3 {
    let c = |k: usize| r.get(k).copied().unwrap_or(0.0);
    DVec3::new(c(0), c(1), c(2))
}

/// The points `rows` in R³ and their number of coordinates in the file (3 for an empty list);
/// `what` names the field.
pub fn points3(what: &str, rows: &[Vec<Num>]) -> Result<(Vec<DVec3>, usize), FormatError> {
    let rows = rows_f64(what, rows, None)?;
    let dim = rows.first().map_or(3, Vec::len);
    Ok((rows.iter().map(|r| pad3(r)).collect(), dim))
}

/// The planar points `rows`, each of exactly 2 coordinates.
pub fn points2(what: &str, rows: &[Vec<Num>]) -> Result<Vec<DVec2>, FormatError> {
    Ok(rows_f64(what, rows, Some(2))?
        .iter()
        .map(|r| DVec2::new(r[0], r[1]))
        .collect())
}

/// The weights of a rational object (`what.weights`), `None` for a polynomial one.
pub fn weights(what: &str, w: &Option<Vec<Num>>) -> Result<Option<Vec<f64>>, FormatError> {
    w.as_ref()
        .map(|w| nums_f64(&format!("{what}.weights"), w))
        .transpose()
}

/// The points `rows` as `P`, each of exactly `P::DIM` coordinates (the command line's
/// outer maps in R¹ to R⁴).
pub fn points_of<P: Point>(what: &str, rows: &[Vec<Num>]) -> Result<Vec<P>, FormatError> {
    Ok(rows_f64(what, rows, Some(P::DIM))?
        .iter()
        .map(|r| P::from_coords(r))
        .collect())
}

/// The full knot vectors of a `bspline` object, one per direction (`what.knots[d]`).
pub fn knots(what: &str, k: &[Vec<Num>]) -> Result<Vec<Vec<f64>>, FormatError> {
    k.iter()
        .enumerate()
        .map(|(d, kv)| nums_f64(&format!("{what}.knots[{d}]"), kv))
        .collect()
}

/// A `tensor` object as a map into the space of `P` (points of exactly `P::DIM`
/// coordinates).
pub fn tensor_map<P: Point>(what: &str, t: &TensorJson) -> Result<TensorMap<P>, FormatError> {
    let pts = points_of::<P>(&format!("{what}.points"), &t.points)?;
    TensorMap::new(t.degree.clone(), pts, weights(what, &t.weights)?).map_err(|e| error(what, e))
}

/// A one-parameter or K-parameter `tensor` object as the inner map of a composition: its
/// points have as many coordinates as the outer map has parameters (Lasser's K(t)).
pub fn inner_map(what: &str, t: &TensorJson) -> Result<InnerMap, FormatError> {
    let k = t.points.first().map_or(0, Vec::len);
    let rows = rows_f64(&format!("{what}.points"), &t.points, Some(k))?;
    let coords: Vec<Vec<f64>> = (0..k)
        .map(|d| rows.iter().map(|r| r[d]).collect())
        .collect();
    InnerMap::new(t.degree.clone(), coords, weights(what, &t.weights)?).map_err(|e| error(what, e))
}

/// A `tensor` object as a map into R³ and its number of coordinates.
pub fn tensor_map3(what: &str, t: &TensorJson) -> Result<(TensorMap<DVec3>, usize), FormatError> {
    let (pts, dim) = points3(&format!("{what}.points"), &t.points)?;
    let map = TensorMap::new(t.degree.clone(), pts, weights(what, &t.weights)?)
        .map_err(|e| error(what, e))?;
    Ok((map, dim))
}

/// An object that must be a `tensor` (an FFD lattice or an embedded surface) as a map into R³.
pub fn tensor_object3(what: &str, obj: &ObjectJson) -> Result<TensorMap<DVec3>, FormatError> {
    let ObjectJson::Tensor(t) = obj else {
        return Err(FormatError(format!("{what} must be a tensor object")));
    };
    Ok(tensor_map3(what, t)?.0)
}

/// A (rational) B-spline map; rational ones in homogeneous form, projected when evaluated.
#[derive(Debug, Clone)]
pub enum SplineMap<P> {
    /// A polynomial B-spline.
    Poly(BSplineTensor<P>),
    /// A rational B-spline: the B-spline of the homogeneous points (w·d, w).
    Rational(BSplineTensor<Hom<P>>),
}

impl<P: Point> SplineMap<P> {
    /// The point at parameters `x` (`None` outside the domain or where the weight sum is 0).
    pub fn eval(&self, x: &[f64]) -> Option<P> {
        match self {
            SplineMap::Poly(s) => s.eval(x).ok(),
            SplineMap::Rational(s) => s.eval(x).ok().filter(|h| h.w != 0.0).map(|h| h.project()),
        }
    }

    /// The parameter domain per direction, [t_p, t_{len−p−1}].
    pub fn domain(&self) -> Vec<(f64, f64)> {
        match self {
            SplineMap::Poly(s) => s.domain(),
            SplineMap::Rational(s) => s.domain(),
        }
    }
}

/// The (rational) B-spline with `degree` and full `knots` per direction over `points`
/// (row-major, the last direction fastest), in homogeneous form when `weights` are given.
pub fn spline_map<P: Point>(
    degree: &[usize],
    knots: &[Vec<f64>],
    points: &[P],
    weights: Option<&[f64]>,
) -> blossom::Result<SplineMap<P>> {
    let (degree, knots) = (degree.to_vec(), knots.to_vec());
    match weights {
        None => BSplineTensor::new(degree, knots, points.to_vec()).map(SplineMap::Poly),
        Some(w) if w.len() != points.len() => Err(blossom::Error::Count {
            what: "weights of a rational B-spline".into(),
            expected: points.len(),
            got: w.len(),
        }),
        Some(w) => {
            let h = points
                .iter()
                .zip(w)
                .map(|(&p, &w)| Hom::new(p, w))
                .collect();
            BSplineTensor::new(degree, knots, h).map(SplineMap::Rational)
        }
    }
}

/// The domain triangle (P1, P2, P3) that a `triangle` object gives, if it gives one.
pub fn given_domain(what: &str, t: &TriangleJson) -> Result<Option<Domain>, FormatError> {
    let Some(d) = &t.domain else {
        return Ok(None);
    };
    let dw = format!("{what}.domain");
    let v = points2(&dw, d)?;
    let [p1, p2, p3] = v[..] else {
        return Err(FormatError(format!(
            "{dw} has {} vertices, a triangle has 3",
            v.len()
        )));
    };
    Domain::new(p1, p2, p3).map(Some).map_err(|e| error(&dw, e))
}

/// The domain triangle of a `triangle` object; the unit triangle (0,0), (1,0), (0,1) when
/// the object gives none.
pub fn triangle_domain(what: &str, t: &TriangleJson) -> Result<Domain, FormatError> {
    match given_domain(what, t)? {
        Some(d) => Ok(d),
        None => Domain::new(DVec2::ZERO, DVec2::X, DVec2::Y).map_err(|e| error(what, e)),
    }
}

/// A `triangle` object as a map into the space of `P` (ordinates of exactly `P::DIM`
/// coordinates; a scalar is a 1-vector), over its given domain or the unit triangle.
pub fn triangle_map<P: Point>(what: &str, t: &TriangleJson) -> Result<TriangleMap<P>, FormatError> {
    let rows: Vec<Vec<Num>> = t.points.iter().map(|o| o.coords()).collect();
    let pts = points_of::<P>(&format!("{what}.points"), &rows)?;
    let domain = given_domain(what, t)?;
    TriangleMap::new(t.degree, pts, weights(what, &t.weights)?, domain).map_err(|e| error(what, e))
}

/// A `triangle` object as a map into R³, its domain and whether it is planar. Scalar
/// ordinates become the graph (x, y, value) over the domain, control points at the abscissae
/// (i P1 + j P2 + k P3)/n; 2-D ordinates get z = 0.
pub fn triangle_map3(
    what: &str,
    t: &TriangleJson,
) -> Result<(TriangleMap<DVec3>, Domain, bool), FormatError> {
    let coords: Vec<Vec<Num>> = t.points.iter().map(|o| o.coords()).collect();
    let rows = rows_f64(&format!("{what}.points"), &coords, None)?;
    let domain = triangle_domain(what, t)?;
    let dim = rows.first().map_or(3, Vec::len);
    let n = t.degree;
    let pts: Vec<DVec3> = if dim == 1 {
        let [p1, p2, p3] = domain.vertices();
        let mut out = Vec::with_capacity(rows.len());
        let mut r = rows.iter();
        for k in 0..=n {
            for j in 0..=n - k {
                let i = n - j - k;
                let a = if n == 0 {
                    (p1 + p2 + p3) / 3.0
                } else {
                    (p1 * i as f64 + p2 * j as f64 + p3 * k as f64) / n as f64
                };
                let z = r.next().map_or(0.0, |v| v[0]);
                out.push(a.extend(z));
            }
        }
        out
    } else {
        rows.iter().map(|r| pad3(r)).collect()
    };
    let map = TriangleMap::new(n, pts, weights(what, &t.weights)?, Some(domain))
        .map_err(|e| error(what, e))?;
    Ok((map, domain, dim == 2))
}

/// A functional `triangle` object (scalar ordinates) as the polynomial patch
/// Σ b_ijk B^n_ijk over its domain; refused when an ordinate is a point.
pub fn functional_patch(what: &str, t: &TriangleJson) -> Result<TrianglePatch<f64>, FormatError> {
    let pw = format!("{what}.points");
    let coords: Vec<Num> = t
        .points
        .iter()
        .map(|o| match &o.coords()[..] {
            [c] => Ok(c.clone()),
            _ => Err(FormatError(format!(
                "{pw}: the figure needs scalar ordinates (a functional patch)"
            ))),
        })
        .collect::<Result<_, _>>()?;
    let ords = nums_f64(&pw, &coords)?;
    let dom = triangle_domain(what, t)?;
    TrianglePatch::with_domain(t.degree, ords, dom).map_err(|e| error(what, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::parse;
    use blossom::triangle::Bary;

    fn object(json: &str) -> ObjectJson {
        parse(json).unwrap()
    }

    #[test]
    fn a_rational_tensor_is_the_quotient_of_its_sums() {
        // A quarter circle as a rational quadratic: (1,0), (1,1), (0,1) with weights 1, 1/√2, 1.
        let ObjectJson::Tensor(t) = object(
            r#"{"type":"tensor","degree":[2],"points":[[1,0],[1,1],[0,1]],
                "weights":[1,0.7071067811865476,1]}"#,
        ) else {
            panic!("a tensor")
        };
        let (map, dim) = tensor_map3("k", &t).unwrap();
        assert_eq!(dim, 2);
        for u in [0.0, 0.2, 0.5, 0.9] {
            let p = map.eval(&[u]).unwrap();
            // Independently: Σ w_i b_i B_i / Σ w_i B_i written out.
            let b = [(1.0 - u) * (1.0 - u), 2.0 * u * (1.0 - u), u * u];
            let w = [1.0, 0.5f64.sqrt(), 1.0];
            let den: f64 = (0..3).map(|i| w[i] * b[i]).sum();
            let x = (w[0] * b[0] + w[1] * b[1]) / den;
            let y = (w[1] * b[1] + w[2] * b[2]) / den;
            assert!((p - DVec3::new(x, y, 0.0)).length() < 1e-14);
            assert!((p.length() - 1.0).abs() < 1e-14, "on the unit circle");
        }
    }

    #[test]
    fn a_scalar_triangle_is_the_graph_over_its_abscissae() {
        // b_002 = 1 (k = 2: the ordinate at P3), the rest 0, over a moved domain.
        let ObjectJson::Triangle(t) = object(
            r#"{"type":"triangle","degree":2,"domain":[[1,1],[3,1],[1,2]],
                "points":[0,0,0,0,0,1]}"#,
        ) else {
            panic!("a triangle")
        };
        let (map, domain, planar) = triangle_map3("s", &t).unwrap();
        assert!(!planar);
        assert_eq!(domain.vertices()[1], DVec2::new(3.0, 1.0));
        let patch = functional_patch("s", &t).unwrap();
        for (a, b, c) in [(1.0, 0.0, 0.0), (0.2, 0.3, 0.5), (0.0, 0.5, 0.5)] {
            let x = DVec2::new(1.0, 1.0) * a + DVec2::new(3.0, 1.0) * b + DVec2::new(1.0, 2.0) * c;
            // The graph of B^2_002 = τ3² at the point with barycentric coordinates (a, b, c).
            let want = x.extend(c * c);
            let got = map.eval(Bary::new(a, b, c)).unwrap();
            assert!((got - want).length() < 1e-13, "{got} vs {want}");
            assert!((patch.eval_at(x).unwrap() - c * c).abs() < 1e-13);
        }
    }

    #[test]
    fn messages_name_the_field() {
        let ObjectJson::Triangle(t) =
            object(r#"{"type":"triangle","degree":1,"domain":[[0,0],[1,0]],"points":[0,0,0]}"#)
        else {
            panic!("a triangle")
        };
        let e = triangle_map3("surfaces[2].object", &t).unwrap_err();
        assert_eq!(
            e.0,
            "surfaces[2].object.domain has 2 vertices, a triangle has 3"
        );
        let ObjectJson::Triangle(t) =
            object(r#"{"type":"triangle","degree":1,"points":[[0,1],[1,0],[0,0]]}"#)
        else {
            panic!("a triangle")
        };
        let e = functional_patch("surfaces[0].object", &t).unwrap_err();
        assert!(
            e.0.starts_with("surfaces[0].object.points: the figure needs scalar"),
            "{e}"
        );
        let lattice = object(r#"{"type":"triangle","degree":0,"points":[0]}"#);
        let e = tensor_object3("volumes[1].lattice", &lattice).unwrap_err();
        assert_eq!(e.0, "volumes[1].lattice must be a tensor object");
    }
}
