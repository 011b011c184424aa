//! The numbers a lesson quotes, computed from its scene by the core: a lesson text writes
//! `{name args}` and never the number itself (docs/FORMATS.md §10.2 lists the names).
//!
//! * Lasser 1991: the composed degree (l+m)·N of Theorem 1 as the composition returns it
//!   ([`blossom::compose::compose`]), its distance from F(K(t)) (exactness), the stages,
//!   auxiliary nets and convex combinations of Corollary 1 and Figs. 2a–2f
//!   ([`blossom::compose::teaching`]), the exact FFD of Theorem 2 against the control-point
//!   approximation, and the knots and continuities of the spline composition of §V.
//! * Farin 1980: ρ(n, r) and dim τ_n^r (Theorem 6, eq. (44)), the exact dimension of S_n^r
//!   on a triangulation (exact rank) beside the formula of Theorem 11, the attained C^r order
//!   and the normal-derivative jumps across an edge (Theorem 5), values of a triangle by de
//!   Casteljau (eq. (33)) and by the Bernstein sum, the change of values under degree
//!   elevation (Fig. 4), and the Clough–Tocher error against the data's polynomial
//!   (cubic/sextic precision, Theorems 9 and 10).

use super::check::{composed, edge_order};
use crate::document::Document;
use crate::picture::figures::functional_triangle;
use crate::picture::triangles::{DrawOptions, TriangleModel, draw};
use blossom::glam::{DVec2, DVec3};
use blossom::triangle::Bary;
use blossom::triangle::dimension::{self, Topology};
use blossom_render::display_list::DisplayList;

/// A computed number: the text a lesson shows, and the value where there is one (for tests).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// As the lesson prints it.
    pub text: String,
    /// The number (`None` for a list or a formula).
    pub value: Option<f64>,
}

fn int(n: impl Into<i64>) -> Quantity {
    let n = n.into();
    Quantity {
        text: n.to_string(),
        value: Some(n as f64),
    }
}

fn text(s: String) -> Quantity {
    Quantity {
        text: s,
        value: None,
    }
}

/// A small error or distance ([`sci`]).
fn small(x: f64) -> Quantity {
    Quantity {
        text: sci(x),
        value: Some(x),
    }
}

/// `x` with 3 decimals from 10⁻³ to 10⁴, else in scientific notation (`2.2e-16`, the
/// notation of the status bar and the command line), `0` when exactly zero.
pub fn sci(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.abs() >= 1e-3 && x.abs() < 1e4 {
        return format!("{x:.3}");
    }
    format!("{x:.1e}")
}

/// Parses argument `k` of `args` (or `default` when absent).
fn arg<T: std::str::FromStr>(args: &[&str], k: usize, default: Option<T>) -> Result<T, String> {
    match args.get(k) {
        Some(a) => a
            .parse()
            .map_err(|_| format!("argument {} (\"{a}\") is not a number", k + 1)),
        None => default.ok_or_else(|| format!("argument {} is missing", k + 1)),
    }
}

/// The quantity `expr` ("name arg arg …") computed on `doc`; an error names what is wrong
/// (an unknown name, a missing argument, a scene without the object).
pub fn evaluate(expr: &str, doc: &Document) -> Result<Quantity, String> {
    let mut parts = expr.split_whitespace();
    let name = parts.next().ok_or("an empty quantity")?;
    let args: Vec<&str> = parts.collect();
    for family in FAMILIES {
        if let Some(q) = family(name, &args, doc)? {
            return Ok(q);
        }
    }
    Err(format!("there is no quantity \"{name}\""))
}

/// One family of quantities: `Ok(None)` when `name` is not one of them.
type Family = fn(&str, &[&str], &Document) -> Result<Option<Quantity>, String>;

/// The families, by the theorem they quote.
const FAMILIES: [Family; 8] = [
    of_composition,
    of_teaching,
    of_free_form,
    of_spline,
    of_spaces,
    of_joins,
    of_patches,
    of_clough_tocher,
];

/// Lasser 1991, Theorem 1: the composed degree (l+m)·N, its control points and its distance from F(K(t)).
fn of_composition(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "degree.l" | "degree.m" | "degree.surface" => {
            let s = arg(a, 0, Some(0))?;
            let net = doc
                .surface_net(s)
                .ok_or_else(|| format!("the scene has no tensor-product surface {s}"))?;
            match name {
                "degree.l" => int(net.degree.0 as i64),
                "degree.m" => int(net.degree.1 as i64),
                _ => text(format!("({}, {})", net.degree.0, net.degree.1)),
            }
        }
        "degree.curve" => {
            let c = arg(a, 0, Some(0))?;
            let net = doc
                .curve_net(c)
                .ok_or_else(|| format!("the scene has no domain curve {c}"))?;
            int(net.degree() as i64)
        }
        "degree.composed" => int(composed(doc, arg(a, 0, Some(0))?)?.degree as i64),
        "composed.points" => int(composed(doc, arg(a, 0, Some(0))?)?.points.len() as i64),
        "composed.deviation" => small(composed(doc, arg(a, 0, Some(0))?)?.deviation),
        _ => return Ok(None),
    }))
}

/// Lasser 1991, Corollary 1 and Figs. 2a–2f: the stages, auxiliary nets and convex combinations of the construction.
fn of_teaching(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "teaching.stages" => int(teaching(doc)?.stages.len() as i64),
        "teaching.nets" | "teaching.tuples" => {
            let t = teaching(doc)?;
            let s: usize = arg(a, 0, Some(t.stages.len() - 1))?;
            let st = t
                .stages
                .get(s)
                .ok_or_else(|| format!("there is no stage {s}"))?;
            if name == "teaching.nets" {
                int(st.nets.len() as i64)
            } else {
                int(st.nets.iter().map(|n| n.multiplicity).sum::<usize>() as i64)
            }
        }
        "teaching.combination" | "teaching.weights" => {
            let t = teaching(doc)?;
            let r: usize = arg(a, 0, None)?;
            let c = t.combinations.get(r).ok_or_else(|| {
                format!(
                    "there is no composed point B_{r} (the curve has {})",
                    t.combinations.len()
                )
            })?;
            let ws: Vec<f64> = c.terms.iter().map(|&(_, w)| w).collect();
            let fr = crate::picture::teaching::fractions(&ws);
            let last = t.stages.last().ok_or("no stages")?;
            if name == "teaching.weights" {
                text(fr.join(", "))
            } else {
                let terms: Vec<String> = c
                    .terms
                    .iter()
                    .zip(&fr)
                    .map(|(&(k, _), f)| format!("{f}·{}", last.nets[k].label))
                    .collect();
                text(terms.join(" + "))
            }
        }
        _ => return Ok(None),
    }))
}

/// Lasser 1991, Theorem 2: the exact free-form deformation against the control-point approximation.
fn of_free_form(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "ffd.degree" => {
            let p = ffd(doc, a)?;
            let d = p.exact.degree();
            text(format!("({}, {})", d[0], d[1]))
        }
        "ffd.error" => small(ffd(doc, a)?.approx_error),
        "ffd.deviation" => small(ffd(doc, a)?.exact_error),
        _ => return Ok(None),
    }))
}

/// Lasser 1991, §V: the knots and continuities of a composed spline.
fn of_spline(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "spline.pieces" => {
            let k = composed(doc, arg(a, 0, Some(0))?)?;
            let mut ts: Vec<f64> = k.knots.clone();
            ts.dedup();
            int(ts.len().saturating_sub(1) as i64)
        }
        "spline.multiplicities" => {
            let k = composed(doc, arg(a, 0, Some(0))?)?;
            let ms = interior_multiplicities(&k.knots, k.degree);
            let items: Vec<String> = ms.iter().map(|(_, m)| m.to_string()).collect();
            text(if items.is_empty() {
                "none".into()
            } else {
                items.join(", ")
            })
        }
        "spline.breakpoints" => {
            let k = composed(doc, arg(a, 0, Some(0))?)?;
            let items: Vec<String> = k
                .breakpoints
                .iter()
                .map(|b| {
                    format!(
                        "t = {:.3}: C{}{}",
                        b.t,
                        super::script(&b.continuity.to_string(), false).unwrap_or_default(),
                        if b.inner_knot {
                            " (a knot of K)"
                        } else {
                            " (K crosses a knot line)"
                        }
                    )
                })
                .collect();
            if items.is_empty() {
                text("none".into())
            } else {
                text(items.join("; "))
            }
        }
        _ => return Ok(None),
    }))
}

/// Farin 1980, Theorems 6 and 11: ρ(n, r), dim τ_n^r and the exact dimension of S_n^r on a triangulation.
fn of_spaces(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "rho" => int(dimension::rho(arg(a, 0, None)?, arg(a, 1, None)?)),
        "dim.ct" => int(dimension::dim_clough_tocher(
            arg(a, 0, None)?,
            arg(a, 1, None)?,
        )),
        "dim.triangle" => {
            let n: i64 = arg(a, 0, None)?;
            int(dimension::bar(n + 1))
        }
        "triangles" | "degree.n" | "smoothness.r" => {
            let t: usize = arg(a, 0, Some(0))?;
            let tri = doc
                .triangulations
                .get(t)
                .ok_or_else(|| format!("the scene has no triangulation {t}"))?;
            match name {
                "triangles" => {
                    int(tri.effective_triangles().map_err(|e| e.to_string())?.len() as i64)
                }
                "degree.n" => int(tri
                    .degree
                    .ok_or_else(|| format!("triangulation {t} has no degree"))?
                    as i64),
                _ => int(tri.smoothness as i64),
            }
        }
        "dimension" | "dimension.theorem11" | "ordinates" | "interior.vertices" => {
            let t = arg(a, 0, Some(0))?;
            let (model, tri) = triangle_model(doc, t)?;
            let space = model
                .space
                .as_ref()
                .ok_or_else(|| format!("triangulation {t} has no degree"))?;
            match name {
                "dimension" => int(space.analyze().dimension as i64),
                "ordinates" => int(space.ordinate_count() as i64),
                _ => {
                    let top = Topology::of(&model.mesh);
                    let i = top.interior_vertices.len();
                    if name == "interior.vertices" {
                        int(i as i64)
                    } else {
                        let n = tri.degree.unwrap_or(0);
                        let r = tri.smoothness;
                        int(dimension::theorem11(
                            n,
                            r,
                            i,
                            top.boundary_vertices,
                            dimension::rho(n, r),
                        ))
                    }
                }
            }
        }
        _ => return Ok(None),
    }))
}

/// Farin 1980, Theorem 5: the C^r order attained across an edge and the jumps of the normal derivatives.
fn of_joins(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "edge.order" => {
            let (e0, e1): (usize, usize) = (arg(a, 0, None)?, arg(a, 1, None)?);
            let t = arg(a, 2, Some(0))?;
            match edge_order(doc, t, [e0, e1])? {
                Some(o) => int(o as i64),
                None => text("none (the patches do not meet)".into()),
            }
        }
        "edge.jump" => {
            let (e0, e1, order): (usize, usize, usize) =
                (arg(a, 0, None)?, arg(a, 1, None)?, arg(a, 2, None)?);
            let t = arg(a, 3, Some(0))?;
            let (model, _) = triangle_model(doc, t)?;
            let want = [e0.min(e1), e0.max(e1)];
            let b = model
                .badges()
                .into_iter()
                .find(|b| b.edge == want)
                .ok_or_else(|| format!("no interior edge {e0}–{e1} in triangulation {t}"))?;
            let j: &f64 = b
                .report
                .jumps
                .get(order)
                .ok_or_else(|| format!("order {order} is above the degree of the patches"))?;
            small(*j)
        }
        _ => return Ok(None),
    }))
}

/// Farin 1980, eq. (33) and Fig. 4: values of a triangle patch by de Casteljau and by the Bernstein sum, and degree elevation.
fn of_patches(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "triangle.degree" => {
            let p = functional_triangle(doc, arg(a, 0, Some(0))?).map_err(|e| e.0)?;
            int(p.degree() as i64)
        }
        "triangle.value" | "triangle.sum" => {
            let p = functional_triangle(doc, arg(a, 0, None)?).map_err(|e| e.0)?;
            let u = bary(a, 1)?;
            let v = if name == "triangle.value" {
                p.eval(u)
            } else {
                p.eval_sum(u)
            };
            Quantity {
                text: format!("{v:.6}"),
                value: Some(v),
            }
        }
        "elevation.change" => {
            let p = functional_triangle(doc, arg(a, 0, Some(0))?).map_err(|e| e.0)?;
            let q = p.elevate(1).map_err(|e| e.to_string())?;
            let mut m: f64 = 0.0;
            let k = 12;
            for i in 0..=k {
                for j in 0..=k - i {
                    let u = Bary::new(i as f64, j as f64, (k - i - j) as f64) / k as f64;
                    m = m.max((p.eval(u) - q.eval(u)).abs());
                }
            }
            small(m)
        }
        _ => return Ok(None),
    }))
}

/// Farin 1980, Theorems 9 and 10: the Clough–Tocher error against the data's function.
fn of_clough_tocher(name: &str, a: &[&str], doc: &Document) -> Result<Option<Quantity>, String> {
    Ok(Some(match name {
        "ct.error" => {
            let t = arg(a, 0, Some(0))?;
            let (model, tri) = triangle_model(doc, t)?;
            let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
            let drawn = draw(&mut l, &tri, Some(&model), &DrawOptions::default());
            small(
                drawn.ct_error.ok_or_else(|| {
                    format!("triangulation {t} has no Clough–Tocher test function")
                })?,
            )
        }
        _ => return Ok(None),
    }))
}

/// The interior knots of a clamped knot vector of degree `p` with their multiplicities.
pub fn interior_multiplicities(knots: &[f64], p: usize) -> Vec<(f64, usize)> {
    let inner = knots
        .get(p + 1..knots.len().saturating_sub(p + 1))
        .unwrap_or(&[]);
    let mut out: Vec<(f64, usize)> = Vec::new();
    for &t in inner {
        match out.last_mut() {
            Some((u, m)) if *u == t => *m += 1,
            _ => out.push((t, 1)),
        }
    }
    out
}

fn bary(a: &[&str], k: usize) -> Result<Bary, String> {
    let u: f64 = arg(a, k, None)?;
    let v: f64 = arg(a, k + 1, None)?;
    let w: f64 = arg(a, k + 2, None)?;
    if ((u + v + w) - 1.0).abs() > 1e-12 {
        return Err(format!("barycentric ({u}, {v}, {w}) does not sum to 1"));
    }
    Ok(Bary::new(u, v, w))
}

pub(crate) fn teaching(doc: &Document) -> Result<blossom::compose::Teaching<DVec3>, String> {
    let (s, c) = doc
        .curves
        .iter()
        .enumerate()
        .find_map(|(i, c)| {
            let cn = doc.curve_net(i).filter(|n| n.spline.is_none())?;
            Some((doc.surface_net(c.surface)?, cn))
        })
        .ok_or("the scene has no Bézier curve on a tensor-product surface")?;
    let outer = crate::document::compose::surface_map(&s)?;
    let inner = crate::document::compose::curve_inner(&c)?;
    blossom::compose::teaching(&outer, &inner).map_err(|e| e.to_string())
}

fn triangle_model(
    doc: &Document,
    t: usize,
) -> Result<(TriangleModel, crate::document::SceneTriangulation), String> {
    let tri = doc
        .triangulations
        .get(t)
        .ok_or_else(|| format!("the scene has no triangulation {t}"))?;
    Ok((
        TriangleModel::new(tri).map_err(|e| e.to_string())?,
        tri.clone(),
    ))
}

/// Exact and approximate FFD of embedded surface `args[1]` (default 0) of volume `args[0]`.
struct Ffd {
    exact: blossom::tensor::TensorMap<DVec3>,
    /// max over a grid of |exact(u, v) − approximate(u, v)|, the approximation being the
    /// embedded net with each control point moved through the lattice (Sederberg–Parry).
    approx_error: f64,
    /// max over the grid of |exact(u, v) − lattice(embedded(u, v))|: rounding only.
    exact_error: f64,
}

fn ffd(doc: &Document, a: &[&str]) -> Result<Ffd, String> {
    use crate::document::ffd::deformed_patches;
    use crate::document::objects::tensor_object3;
    let vi: usize = arg(a, 0, Some(0))?;
    let si: usize = arg(a, 1, Some(0))?;
    let v = doc
        .volumes
        .get(vi)
        .ok_or_else(|| format!("the scene has no volume {vi}"))?;
    let exact = deformed_patches(&format!("volumes[{vi}]"), v)?
        .into_iter()
        .nth(si)
        .ok_or_else(|| format!("volume {vi} has no embedded surface {si}"))?;
    let lattice = tensor_object3("lattice", &v.lattice).map_err(|e| e.0)?;
    let emb = tensor_object3("embedded", &v.embedded[si]).map_err(|e| e.0)?;
    let moved: Vec<DVec3> = emb
        .points()
        .iter()
        .map(|p| lattice.eval(&[p.x, p.y, p.z]))
        .collect::<blossom::Result<_>>()
        .map_err(|e| e.to_string())?;
    let approx = blossom::tensor::TensorMap::new(emb.degree().to_vec(), moved, None)
        .map_err(|e| e.to_string())?;
    let (mut approx_error, mut exact_error) = (0.0f64, 0.0f64);
    let k = 16;
    for i in 0..=k {
        for j in 0..=k {
            let (u, w) = (i as f64 / k as f64, j as f64 / k as f64);
            let e = exact.eval(&[u, w]).map_err(|e| e.to_string())?;
            let p = emb.eval(&[u, w]).map_err(|e| e.to_string())?;
            let direct = lattice.eval(&[p.x, p.y, p.z]).map_err(|e| e.to_string())?;
            let ap = approx.eval(&[u, w]).map_err(|e| e.to_string())?;
            approx_error = approx_error.max((e - ap).length());
            exact_error = exact_error.max((e - direct).length());
        }
    }
    Ok(Ffd {
        exact,
        approx_error,
        exact_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_and_bad_arguments_are_named() {
        let doc = Document::default_scene();
        assert!(evaluate("nothing", &doc).unwrap_err().contains("nothing"));
        assert!(evaluate("rho 3", &doc).unwrap_err().contains("argument 2"));
        assert!(evaluate("rho x 1", &doc).unwrap_err().contains("\"x\""));
        assert!(
            evaluate("dimension", &doc)
                .unwrap_err()
                .contains("triangulation 0")
        );
    }

    #[test]
    fn scientific_notation() {
        assert_eq!(sci(0.0), "0");
        assert_eq!(sci(2.2e-16), "2.2e-16");
        assert_eq!(sci(0.125), "0.125");
    }
}
