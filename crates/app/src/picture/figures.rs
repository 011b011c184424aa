//! Construction figures of Farin (1980) that are not pictures of a document: the de
//! Casteljau schemes of Figs. 1 and 5, the degrees of freedom of Fig. 8 / Example 5, the
//! incompatibility of Fig. 10 / Theorem 9, and the dimension scenes of Theorem 11.
//!
//! A scene file may carry a `"render": {"figure": {...}}` object ([`Figure`], parsed by
//! [`parse`]); the scene is then drawn by [`display_list`] instead of the document picture.
//! Every point drawn is computed by `blossom`:
//!
//! * [`Figure::DeCasteljau`] — Fig. 1, the univariate scheme eq. (12),
//!   `b_i^r(t) = (1 − t)·b_i^{r−1} + t·b_{i+1}^{r−1}`, `[B_nφ](t) = b_0^n(t)` (eq. (13)), for a
//!   functional Bézier polynomial over [0, 1]: the control polygon (i/n, b_i), every
//!   intermediate polygon of the b_i^r(t) (abscissae (i + r·t)/n) with its labels, and the
//!   result point on the curve.
//! * [`Figure::TriangleDeCasteljau`] — Fig. 5, the triangular scheme eq. (33),
//!   `b_i^r(u) = u·b^{r−1}_{i+e1} + v·b^{r−1}_{i+e2} + w·b^{r−1}_{i+e3}`, on a functional
//!   triangle of the document (`surfaces[surface]`): the net, the intermediate nets of degree
//!   n − 1, …, 1 with labels, and the point \[B_nφ\](u) = b_0^n(u) above the domain point
//!   u·P1 + v·P2 + w·P3. The abscissa of b^r_{ijk}(u) is (i·P1 + j·P2 + k·P3 + r·X(u))/n.
//! * [`Figure::AddedTriangles`] — Fig. 8 / Example 5 ([`added_triangles`]): triangles added at
//!   once to built C^r patches; each new ordinate is marked by what fixes it (exact rank with
//!   `blossom::triangle::exact::Echelon` over the space's C^r conditions), the free ones
//!   numbering ρ(n, r).
//! * [`Figure::CtIncompatibility`] — Fig. 10 / Theorem 9 ([`ct_incompatibility`]): the
//!   ordinates of τ_n^r on a Clough–Tocher split that (V_r) and (E_{r−1}) fix, the ones (E_r)
//!   prescribes besides, and the fat butterfly that ties two of them together. The figure and
//!   the problem statement are lost in the OCR; the reading taken is documented there.
//! * [`Figure::Dimension`] — Theorem 11 ([`dimension_figure`]): a minimal determining set and
//!   the exact dimension beside eq. (48) and Schumaker's lower bound.

use super::error::SceneError;
use super::triangles::{NET_WIDTH, net_lines};
use crate::document::objects::functional_patch;
use crate::document::{Document, SceneTriangulation};
use crate::format::{Num, ObjectJson, nums_f64};
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom::triangle::dimension::SplineSpace;
use blossom::triangle::exact::Echelon;
use blossom::triangle::mesh;
use blossom::triangle::{Bary, TrianglePatch, multi_indices};
use blossom_render::camera::Camera;
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement, Shading};
use num_rational::BigRational;
use num_traits::One;
use serde::Deserialize;

/// A construction figure (the `"figure"` object of a scene file's `"render"`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Figure {
    /// Farin Fig. 1: the univariate de Casteljau scheme (eq. (12)) for the functional Bézier
    /// polynomial with Bézier ordinates `ordinates` over [0, 1], at the parameter `t`.
    DeCasteljau {
        /// The Bézier ordinates b_0, …, b_n.
        ordinates: Vec<Num>,
        /// The parameter t.
        t: Num,
    },
    /// Farin Fig. 5: the triangular de Casteljau scheme (eq. (33)) on the functional triangle
    /// `surfaces[surface]` of the document, at the barycentric point `at`.
    TriangleDeCasteljau {
        /// Index of a `triangle` surface with scalar ordinates.
        surface: usize,
        /// Barycentric coordinates (u, v, w), u + v + w = 1.
        at: [Num; 3],
    },
    /// Farin Fig. 8 / Example 5: the triangles of `triangulations[triangulation]` that are not
    /// in `built` are added at once to the already built patches; their ordinates are marked
    /// by what fixes them ([`added_triangles`]).
    AddedTriangles {
        /// Index of a triangulation with a degree and a smoothness.
        triangulation: usize,
        /// The already built triangles.
        built: Vec<usize>,
    },
    /// Farin Fig. 10 / Theorem 9: the ordinates of τ_n^r on a Clough–Tocher split fixed by
    /// (V_r) and (E_{r−1}), the ones (E_r) prescribes besides, and the fat butterfly at the
    /// boundary vertex `vertex` ([`ct_incompatibility`]).
    CtIncompatibility {
        /// Index of a triangulation: one triangle split at an interior point.
        triangulation: usize,
        /// The vertex (index into the triangulation's points) whose butterfly is drawn.
        vertex: usize,
    },
    /// Theorem 11: the exact dimension of S_n^r over `triangulations[triangulation]` beside
    /// Farin's count (48) and Schumaker's lower bound, with a minimal determining set.
    Dimension {
        /// Index of a triangulation with a degree and a smoothness.
        triangulation: usize,
    },
}

/// Parses the `"figure"` object of a scene file's `"render"` object.
pub fn parse(value: &serde_json::Value) -> Result<Figure, SceneError> {
    serde_json::from_value(value.clone()).map_err(|e| SceneError(format!("render.figure: {e}")))
}

/// Colour of the r-th level of a de Casteljau scheme (level 0 is the net).
pub fn level_color(r: usize, n: usize) -> Color {
    const LEVELS: [Color; 4] = [
        Color::GREEN,
        Color::ORANGE,
        Color::rgb(130, 70, 190),
        Color::rgb(20, 140, 160),
    ];
    if r == 0 {
        Color::BLUE
    } else if r == n {
        Color::ROSE
    } else {
        LEVELS[(r - 1) % LEVELS.len()]
    }
}

pub use blossom_render::text::script;

/// The label of b_i^r (univariate) or b_{ijk}^r (`idx` = "ijk"), e.g. `b₁²`, `b¹₁₀₁`.
pub fn ordinate_label(idx: &str, r: usize) -> String {
    if r == 0 {
        format!("b{}", script(idx, true))
    } else {
        format!("b{}{}", script(&r.to_string(), false), script(idx, true))
    }
}

fn label(l: &mut DisplayList, pos: DVec3, text: String, size: f32, color: Color, off: (f32, f32)) {
    l.push(Item::Label {
        pos,
        text,
        size,
        color,
        placement: LabelPlacement {
            offset: off,
            align: 0.5,
        },
    });
}

/// A fraction for labels: `½`, `¼`, `¾`, `⅓`, … for the common ones, else decimals.
pub fn fraction(x: f64) -> String {
    for (v, s) in [
        (0.5, "½"),
        (0.25, "¼"),
        (0.75, "¾"),
        (1.0 / 3.0, "⅓"),
        (2.0 / 3.0, "⅔"),
        (0.0, "0"),
        (1.0, "1"),
    ] {
        if (x - v).abs() < 1e-12 {
            return s.to_string();
        }
    }
    format!("{x}")
}

/// The display list of a figure (see the module documentation); the title and caption are
/// set by the caller.
pub fn display_list(fig: &Figure, doc: &Document) -> Result<DisplayList, SceneError> {
    match fig {
        Figure::DeCasteljau { ordinates, t } => {
            let b = nums_f64("render.figure.ordinates", ordinates).map_err(|e| SceneError(e.0))?;
            de_casteljau_figure(&b, t.to_f64())
        }
        Figure::TriangleDeCasteljau { surface, at } => {
            let patch = functional_triangle(doc, *surface)?;
            let u = Bary::new(at[0].to_f64(), at[1].to_f64(), at[2].to_f64());
            if (u.x + u.y + u.z - 1.0).abs() > 1e-12 || !u.is_finite() {
                return Err(SceneError(
                    "render.figure.at: barycentric coordinates must sum to 1".into(),
                ));
            }
            let cam = &doc.view.camera;
            Ok(triangle_de_casteljau_figure(
                &patch,
                u,
                cam.yaw.to_degrees(),
                cam.pitch.to_degrees(),
            ))
        }
        Figure::AddedTriangles {
            triangulation,
            built,
        } => {
            let t = triangulation_of(doc, *triangulation)?;
            Ok(added_triangles(t, built)?.display_list())
        }
        Figure::CtIncompatibility {
            triangulation,
            vertex,
        } => {
            let t = triangulation_of(doc, *triangulation)?;
            Ok(ct_incompatibility(t, *vertex)?.display_list())
        }
        Figure::Dimension { triangulation } => {
            let t = triangulation_of(doc, *triangulation)?;
            dimension_figure(t)
        }
    }
}

/// The points (abscissa, ordinate) of every level of the univariate scheme eq. (12) at t:
/// `levels[r][i]` = ((i + r·t)/n, b_i^r(t)), computed by `BezierCurve::de_casteljau_levels`
/// on the points (i/n, b_i) (the abscissae run through the same affine scheme).
pub fn univariate_levels(b: &[f64], t: f64) -> Result<Vec<Vec<DVec2>>, SceneError> {
    let n = b.len().saturating_sub(1);
    let pts: Vec<DVec2> = b
        .iter()
        .enumerate()
        .map(|(i, &y)| DVec2::new(if n == 0 { 0.0 } else { i as f64 / n as f64 }, y))
        .collect();
    let curve = BezierCurve::new(pts).map_err(|e| SceneError(format!("render.figure: {e}")))?;
    Ok(curve.de_casteljau_levels(t))
}

/// Fig. 1 draws the abscissa t at x = ASPECT·t (the picture is wider than tall; the axis is
/// labelled in t).
pub const ASPECT: f64 = 1.7;

/// Farin Fig. 1 (see the module documentation).
pub fn de_casteljau_figure(b: &[f64], t: f64) -> Result<DisplayList, SceneError> {
    if !(0.0..=1.0).contains(&t) {
        return Err(SceneError("render.figure.t must lie in [0, 1]".into()));
    }
    if b.len() < 2 {
        return Err(SceneError(
            "render.figure.ordinates: a polynomial of degree ≥ 1 needs two ordinates".into(),
        ));
    }
    let n = b.len() - 1;
    // The abscissae are drawn stretched by ASPECT (the picture is wider than tall); the
    // axis is labelled in t.
    let levels: Vec<Vec<DVec2>> = univariate_levels(b, t)?
        .into_iter()
        .map(|lv| {
            lv.into_iter()
                .map(|p| DVec2::new(p.x * ASPECT, p.y))
                .collect()
        })
        .collect();
    let pts: Vec<DVec2> = levels[0].clone();
    let curve = BezierCurve::new(pts.clone()).map_err(|e| SceneError(e.to_string()))?;
    let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    let lo = b.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
    let hi = b.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let base = lo - 0.08 * (hi - lo).max(1e-9);
    // The t axis with the ticks i/n and the parameter t.
    l.polyline(
        &[DVec2::new(0.0, base), DVec2::new(ASPECT, base)],
        1.0,
        Color::rgb(60, 60, 75),
    );
    for i in 0..=n {
        let x = ASPECT * i as f64 / n as f64;
        l.polyline(
            &[DVec2::new(x, base - 0.012), DVec2::new(x, base + 0.012)],
            1.0,
            Color::rgb(60, 60, 75),
        );
    }
    label(
        &mut l,
        DVec2::new(0.0, base).extend(0.0),
        "0".into(),
        11.0,
        Color::INK,
        (0.0, 14.0),
    );
    label(
        &mut l,
        DVec2::new(ASPECT, base).extend(0.0),
        "1".into(),
        11.0,
        Color::INK,
        (0.0, 14.0),
    );
    let result = levels[n][0];
    l.dashed(&[DVec2::new(result.x, base), result], 1.0, Color::ROSE);
    label(
        &mut l,
        DVec2::new(result.x, base).extend(0.0),
        format!("t = {}", fraction(t)),
        11.0,
        Color::ROSE,
        (0.0, 14.0),
    );
    // The curve, then the polygons from the net to the last segment.
    l.bezier_curve(&curve, 2.2, Color::rgb(120, 120, 135));
    for (r, level) in levels.iter().enumerate().take(n) {
        let w = if r == 0 { 1.3 } else { 1.1 };
        l.polyline(level, w, level_color(r, n).with_alpha(220));
    }
    for (r, level) in levels.iter().enumerate() {
        let color = level_color(r, n);
        for (i, p) in level.iter().enumerate() {
            l.point(*p, if r == n { 5.0 } else { 3.5 }, color);
            if r == n {
                let text = format!(
                    "[B{}φ]({}) = {}",
                    script(&n.to_string(), true),
                    fraction(t),
                    ordinate_label("0", n)
                );
                label(
                    &mut l,
                    p.extend(0.0),
                    text,
                    12.0,
                    color.scaled(0.8),
                    (0.0, 22.0),
                );
                continue;
            }
            // The net's labels above its points; an intermediate point's label on the side
            // away from the result, so that the polygons stay clear.
            let text = ordinate_label(&i.to_string(), r);
            let (off, align) = if r == 0 {
                ((0.0, -9.0), 0.5)
            } else if p.x < result.x - 1e-9 {
                ((-8.0, 4.0), 1.0)
            } else {
                ((8.0, 4.0), 0.0)
            };
            l.push(Item::Label {
                pos: p.extend(0.0),
                text,
                size: 12.0,
                color: color.scaled(0.8),
                placement: LabelPlacement { offset: off, align },
            });
        }
    }
    l.fit_plane(0.04);
    Ok(l)
}

/// The functional triangle `surfaces[k]` of a document (scalar ordinates over its domain).
pub fn functional_triangle(doc: &Document, k: usize) -> Result<TrianglePatch<f64>, SceneError> {
    let what = format!("surfaces[{k}]");
    let s = doc
        .surfaces
        .get(k)
        .ok_or_else(|| SceneError(format!("render.figure.surface: no {what}")))?;
    let ObjectJson::Triangle(t) = &s.object else {
        return Err(SceneError(format!("{what} is not a triangle")));
    };
    Ok(functional_patch(&format!("{what}.object"), t)?)
}

/// The world points of every level of the triangular scheme eq. (33) at u: `levels[r][q]` is
/// (abscissa, b^r_{ijk}(u)) with (i, j, k) the q-th multi-index of degree n − r in the fixed
/// order, the abscissa (i·P1 + j·P2 + k·P3 + r·X(u))/n.
pub fn triangle_levels(p: &TrianglePatch<f64>, u: Bary) -> Vec<Vec<DVec3>> {
    let n = p.degree();
    let [p1, p2, p3] = p
        .domain()
        .map_or([DVec2::ZERO, DVec2::X, DVec2::Y], |d| d.vertices());
    let x = p1 * u.x + p2 * u.y + p3 * u.z;
    p.de_casteljau_levels(u)
        .into_iter()
        .enumerate()
        .map(|(r, level)| {
            multi_indices(n - r)
                .into_iter()
                .zip(level)
                .map(|([i, j, k], z)| {
                    let a = if n == 0 {
                        x
                    } else {
                        (p1 * i as f64 + p2 * j as f64 + p3 * k as f64 + x * r as f64) / n as f64
                    };
                    a.extend(z)
                })
                .collect()
        })
        .collect()
}

/// Farin Fig. 5 (see the module documentation), seen from azimuth/elevation in degrees.
pub fn triangle_de_casteljau_figure(
    p: &TrianglePatch<f64>,
    u: Bary,
    azimuth_deg: f64,
    elevation_deg: f64,
) -> DisplayList {
    let n = p.degree();
    let levels = triangle_levels(p, u);
    let [p1, p2, p3] = p
        .domain()
        .map_or([DVec2::ZERO, DVec2::X, DVec2::Y], |d| d.vertices());
    let base = p.points().iter().copied().fold(0.0f64, f64::min);
    let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    // The domain triangle in the plane z = base, lightly filled, with the point u.
    let fill = Color::rgb(240, 241, 246);
    l.push(Item::Mesh {
        positions: vec![p1.extend(base), p2.extend(base), p3.extend(base)],
        normals: None,
        triangles: vec![[0, 1, 2]],
        color: fill,
        shading: Shading::Flat,
    });
    l.push(Item::Polyline {
        points: vec![p1.extend(base), p2.extend(base), p3.extend(base)],
        width: 1.0,
        color: Color::rgb(60, 60, 75),
        closed: true,
        dashed: false,
    });
    for (v, name) in [(p1, "P₁"), (p2, "P₂"), (p3, "P₃")] {
        label(
            &mut l,
            v.extend(base),
            name.into(),
            11.0,
            Color::INK,
            (0.0, 14.0),
        );
    }
    let x = p1 * u.x + p2 * u.y + p3 * u.z;
    l.point(x.extend(base), 3.0, Color::ROSE);
    label(
        &mut l,
        x.extend(base),
        format!("({}, {}, {})", fraction(u.x), fraction(u.y), fraction(u.z)),
        10.0,
        Color::ROSE.scaled(0.8),
        (0.0, 16.0),
    );
    // The patch's boundary curves for context.
    for e in 0..3 {
        let line: Vec<DVec3> = (0..=48)
            .map(|s| {
                let a = s as f64 / 48.0;
                let mut b = [1.0 - a, a, 0.0];
                b.rotate_right(e);
                let w = Bary::new(b[0], b[1], b[2]);
                (p1 * w.x + p2 * w.y + p3 * w.z).extend(p.eval(w))
            })
            .collect();
        l.polyline(&line, 1.6, Color::rgb(150, 150, 165));
    }
    let result = levels[n][0];
    l.dashed(&[x.extend(base), result], 1.0, Color::ROSE);
    for (r, level) in levels.iter().enumerate() {
        let color = level_color(r, n);
        if r < n {
            net_lines(
                &mut l,
                level,
                n - r,
                color.with_alpha(if r == 0 { 150 } else { 230 }),
                NET_WIDTH,
            );
        }
    }
    for (r, level) in levels.iter().enumerate() {
        let color = level_color(r, n);
        for (q, pos) in level.iter().enumerate() {
            l.point(*pos, if r == n { 5.0 } else { 3.2 }, color);
            let [i, j, k] = multi_indices(n - r)[q];
            let text = if r == n {
                format!("[B{}φ](u)", script(&n.to_string(), true))
            } else {
                ordinate_label(&format!("{i}{j}{k}"), r)
            };
            let (off, align, size) = if r == 0 {
                ((0.0, -7.0), 0.5, 9.5)
            } else if r == n {
                ((-8.0, -7.0), 1.0, 11.0)
            } else {
                ((6.0, 9.0), 0.0, 8.5)
            };
            l.push(Item::Label {
                pos: *pos,
                text,
                size,
                color: color.scaled(0.75),
                placement: LabelPlacement { offset: off, align },
            });
        }
    }
    let (lo, hi) = l.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
    let mut camera = Camera::fit(lo, hi, azimuth_deg, elevation_deg);
    // The bounding sphere is generous for a flat patch: move in.
    camera.eye = camera.target + (camera.eye - camera.target) / 1.15;
    l.view = blossom_render::display_list::View::Camera(camera);
    l
}

// ---------------------------------------------------------------------------------------
// Ordinate figures on triangulations: Figs. 8 and 10, Theorem 11.

/// What fixes an ordinate in the ordinate figures (each drawn with its own marker).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OrdinateMark {
    /// An ordinate of an already built patch (small grey dot).
    Given,
    /// Farin's "•": fixed by C^r across an edge with a built patch (Fig. 8), or by the data
    /// (V_r) and (E_{r−1}) (Fig. 10) — a black dot.
    Fixed,
    /// Fixed by the built patches only through a C^r condition across a new edge: the
    /// quadrilateral of Example 5 that "must be plane" (a black dot in a ring).
    Plane,
    /// Farin's "↗": specified arbitrarily (a blue dot).
    Free,
    /// Farin's "O": determined by the others (a ring).
    Determined,
    /// Farin's "□" of Fig. 10: prescribed a second time by (E_r) (an orange square).
    Prescribed,
    /// Any other ordinate (a small light dot).
    Other,
}

/// One marked ordinate: its domain point, its mark and its global ordinate in the spline
/// space (`SplineSpace` numbering).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marked {
    /// The abscissa (domain point).
    pub pos: DVec2,
    /// What fixes it.
    pub mark: OrdinateMark,
    /// The global ordinate.
    pub global: usize,
}

fn triangulation_of(doc: &Document, k: usize) -> Result<&SceneTriangulation, SceneError> {
    doc.triangulations.get(k).ok_or_else(|| {
        SceneError(format!(
            "render.figure.triangulation: no triangulations[{k}]"
        ))
    })
}

fn space_of(
    t: &SceneTriangulation,
    what: &str,
) -> Result<(mesh::Triangulation, SplineSpace), SceneError> {
    let m = t
        .exact_mesh()
        .map_err(|e| SceneError(format!("{what}: {e}")))?;
    let n = t
        .degree
        .ok_or_else(|| SceneError(format!("{what} needs a degree")))?;
    // The figures compute exact ranks: refuse, before any work, what the exact dimension
    // refuses everywhere else.
    blossom::triangle::dimension::check_exact_size(m.triangles().len(), n)
        .map_err(|e| SceneError(format!("{what}: {e}")))?;
    let space = SplineSpace::new(m.clone(), n, t.smoothness)
        .map_err(|e| SceneError(format!("{what}: {e}")))?;
    Ok((m, space))
}

fn unit(id: usize) -> Vec<(usize, BigRational)> {
    vec![(id, BigRational::one())]
}

/// The echelon form of the C^r conditions of a space.
fn conditions_echelon(space: &SplineSpace) -> Echelon {
    let mut e = Echelon::new(space.ordinate_count());
    for row in space.conditions_exact() {
        e.insert_rational(&row);
    }
    e
}

/// Farin Fig. 8 / Example 5 on a triangulation: the triangles not in `built` added at once.
#[derive(Debug, Clone)]
pub struct AddedTriangles {
    /// Degree n.
    pub n: usize,
    /// Smoothness r.
    pub r: usize,
    /// Every global ordinate with its mark.
    pub marks: Vec<Marked>,
    /// dim S_n^r over the built triangles (exact rank).
    pub dim_built: usize,
    /// dim S_n^r over all triangles (exact rank).
    pub dim_all: usize,
    mesh: mesh::Triangulation,
    built: Vec<usize>,
}

/// The marks of Fig. 8 (Farin's Example 5 read on the configuration of `t`):
///
/// * [`OrdinateMark::Given`]: ordinates of the built triangles;
/// * [`OrdinateMark::Fixed`] ("•"): ordinates of a new triangle at distance 1, …, r from an edge it
///   shares with a built triangle — fixed by Theorem 5 across that edge;
/// * [`OrdinateMark::Plane`]: the other ordinates that the built patches determine (exact rank: the
///   unit functional lies in the span of the C^r conditions and the built ordinates) — in
///   Example 5 the one fixed "because the quadrilateral must be plane";
/// * [`OrdinateMark::Free`] ("↗") and [`OrdinateMark::Determined`] ("O"): the rest, taken in the order of
///   their distance from the built triangles ("proceeding from left to right"): free when
///   independent of the built ordinates and the ones chosen before, else determined. The
///   number of free ordinates is dim S(all) − dim S(built), ρ(n, r) in Farin's setting.
pub fn added_triangles(
    t: &SceneTriangulation,
    built: &[usize],
) -> Result<AddedTriangles, SceneError> {
    let what = "render.figure";
    let (m, space) = space_of(t, "render.figure.triangulation")?;
    let (n, r) = (space.degree(), space.smoothness());
    let tris = m.triangles().to_vec();
    if built.is_empty() || built.iter().any(|&b| b >= tris.len()) {
        return Err(SceneError(format!(
            "{what}.built must name some of the {} triangles",
            tris.len()
        )));
    }
    let count = space.ordinate_count();
    let abs = space.abscissae();
    let mut mark = vec![OrdinateMark::Other; count];
    let mut ech = conditions_echelon(&space);
    for &b in built {
        for &id in space.triangle_ordinates(b) {
            if mark[id] != OrdinateMark::Given {
                mark[id] = OrdinateMark::Given;
                ech.insert_rational(&unit(id));
            }
        }
    }
    // "•": rows at distance 1..r from an edge shared with a built triangle.
    for (ti, tri) in tris.iter().enumerate() {
        if built.contains(&ti) {
            continue;
        }
        for &b in built {
            let shared: Vec<usize> = (0..3).filter(|&c| tris[b].contains(&tri[c])).collect();
            if shared.len() != 2 {
                continue;
            }
            let opposite = 3 - shared[0] - shared[1];
            for (local, ijk) in multi_indices(n).into_iter().enumerate() {
                let id = space.triangle_ordinates(ti)[local];
                if mark[id] == OrdinateMark::Other && ijk[opposite] <= r {
                    mark[id] = OrdinateMark::Fixed;
                }
            }
        }
    }
    let centre = {
        let ids: Vec<usize> = (0..count)
            .filter(|&i| mark[i] == OrdinateMark::Given)
            .collect();
        ids.iter().map(|&i| abs[i]).sum::<DVec2>() / ids.len().max(1) as f64
    };
    let mut rest: Vec<usize> = (0..count)
        .filter(|&i| mark[i] == OrdinateMark::Other)
        .collect();
    rest.sort_by(|&a, &b| {
        (abs[a] - centre)
            .length()
            .total_cmp(&(abs[b] - centre).length())
            .then(a.cmp(&b))
    });
    for &id in &rest {
        if !ech.clone().insert_rational(&unit(id)) {
            mark[id] = OrdinateMark::Plane;
        }
    }
    for &id in &rest {
        if mark[id] == OrdinateMark::Other {
            mark[id] = if ech.insert_rational(&unit(id)) {
                OrdinateMark::Free
            } else {
                OrdinateMark::Determined
            };
        }
    }
    // The built part on its own, for its dimension.
    let used: Vec<usize> = {
        let mut v: Vec<usize> = built.iter().flat_map(|&b| tris[b]).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let exact: Vec<_> = used.iter().map(|&v| m.exact_point(v)).collect();
    let sub_tris = built
        .iter()
        .map(|&b| tris[b].map(|v| used.binary_search(&v).unwrap_or(0)))
        .collect();
    let sub = mesh::Triangulation::new_exact(exact, sub_tris)
        .map_err(|e| SceneError(format!("{what}.built: {e}")))?;
    let dim_built = SplineSpace::new(sub, n, r)
        .map_err(|e| SceneError(format!("{what}.built: {e}")))?
        .analyze()
        .dimension;
    let dim_all = space.analyze().dimension;
    Ok(AddedTriangles {
        n,
        r,
        marks: marked(&abs[..count], &mark[..count]),
        dim_built,
        dim_all,
        mesh: m,
        built: built.to_vec(),
    })
}

/// A marker of `mark` at `p`; `s` is the picture's world size (for the squares).
fn draw_mark(l: &mut DisplayList, p: DVec2, mark: OrdinateMark, s: f64) {
    let ink = Color::INK;
    match mark {
        OrdinateMark::Given => {
            l.point(p, 2.3, Color::GREY);
        }
        OrdinateMark::Fixed => {
            l.point(p, 4.0, ink);
        }
        OrdinateMark::Plane => {
            l.point(p, 5.5, Color::WHITE);
            l.point(p, 2.2, ink);
        }
        OrdinateMark::Free => {
            l.point(p, 4.5, Color::BLUE);
        }
        OrdinateMark::Determined => {
            l.point(p, 4.5, Color::WHITE);
        }
        OrdinateMark::Prescribed => {
            let h = 0.014 * s;
            let sq = [
                p + DVec2::new(-h, -h),
                p + DVec2::new(h, -h),
                p + DVec2::new(h, h),
                p + DVec2::new(-h, h),
            ];
            l.push(Item::Mesh {
                positions: sq.iter().map(|q| q.extend(0.0)).collect(),
                normals: None,
                triangles: vec![[0, 1, 2], [0, 2, 3]],
                color: Color::ORANGE,
                shading: Shading::Flat,
            });
            l.push(Item::Polyline {
                points: sq.iter().map(|q| q.extend(0.0)).collect(),
                width: 1.2,
                color: ink,
                closed: true,
                dashed: false,
            });
        }
        OrdinateMark::Other => {
            l.point(p, 2.0, Color::rgb(200, 200, 210));
        }
    }
}

/// The mesh in the plane: edges, the given triangles filled light grey, and thin net lines.
fn draw_mesh(l: &mut DisplayList, m: &mesh::Triangulation, n: usize, filled: &[usize]) {
    let pts = m.points();
    for &t in filled {
        let tri = m.triangles()[t];
        l.push(Item::Mesh {
            positions: tri.iter().map(|&v| pts[v].extend(0.0)).collect(),
            normals: None,
            triangles: vec![[0, 1, 2]],
            color: Color::rgb(232, 233, 240),
            shading: Shading::Flat,
        });
    }
    for tri in m.triangles() {
        let [a, b, c] = tri.map(|v| pts[v]);
        let net: Vec<DVec3> = multi_indices(n)
            .into_iter()
            .map(|[i, j, k]| ((a * i as f64 + b * j as f64 + c * k as f64) / n as f64).extend(0.0))
            .collect();
        net_lines(l, &net, n, Color::rgb(215, 215, 225), NET_WIDTH);
    }
    for e in m.edges() {
        l.polyline(&[pts[e.a], pts[e.b]], 1.3, Color::rgb(60, 60, 75));
    }
}

/// A legend column left of the picture's geometry: (mark, text) rows, then plain text rows.
fn legend(l: &mut DisplayList, lo: DVec2, hi: DVec2, rows: &[(Option<OrdinateMark>, String)]) {
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let s = w.max(h);
    let x = lo.x - 0.62 * w.max(1.2 * h);
    for (k, (mark, text)) in rows.iter().enumerate() {
        let p = DVec2::new(x, hi.y - h * 0.1 * k as f64);
        if let Some(m) = mark {
            draw_mark(l, p, *m, s);
        }
        l.push(Item::Label {
            pos: p.extend(0.0),
            text: text.clone(),
            size: 11.5,
            color: Color::INK,
            placement: LabelPlacement {
                offset: (if mark.is_some() { 10.0 } else { -4.0 }, 4.0),
                align: 0.0,
            },
        });
    }
}

fn bounds2(m: &mesh::Triangulation) -> (DVec2, DVec2) {
    let p = m.points();
    p.iter()
        .fold((p[0], p[0]), |(a, b), q| (a.min(*q), b.max(*q)))
}

fn space_name(n: usize, r: usize) -> String {
    format!(
        "S{}{}",
        script(&n.to_string(), true),
        script(&r.to_string(), false)
    )
}

impl AddedTriangles {
    /// The number of ordinates with this mark.
    pub fn count(&self, mark: OrdinateMark) -> usize {
        self.marks.iter().filter(|m| m.mark == mark).count()
    }

    /// The 2D picture: the built triangles shaded, every ordinate with its marker, a legend.
    pub fn display_list(&self) -> DisplayList {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        draw_mesh(&mut l, &self.mesh, self.n, &self.built);
        let (lo, hi) = bounds2(&self.mesh);
        let s = (hi - lo).max_element();
        for m in &self.marks {
            draw_mark(&mut l, m.pos, m.mark, s);
        }
        for v in self.mesh.interior_vertices() {
            label(
                &mut l,
                self.mesh.points()[v].extend(0.0),
                "V".into(),
                12.0,
                Color::INK,
                (-9.0, -7.0),
            );
        }
        let rc = script(&self.r.to_string(), false);
        let rows = vec![
            (Some(OrdinateMark::Given), "built patches".to_string()),
            (
                Some(OrdinateMark::Fixed),
                format!("• C{rc} across the built edges"),
            ),
            (
                Some(OrdinateMark::Plane),
                "fixed: a plane quadrilateral".into(),
            ),
            (
                Some(OrdinateMark::Free),
                format!("free (Farin's arrows): {}", self.count(OrdinateMark::Free)),
            ),
            (Some(OrdinateMark::Determined), "O determined".into()),
            (
                None,
                format!(
                    "ρ({},{}) = {} − {} = {}",
                    self.n,
                    self.r,
                    self.dim_all,
                    self.dim_built,
                    self.dim_all as i64 - self.dim_built as i64
                ),
            ),
            (
                None,
                format!("(dim {} after − before)", space_name(self.n, self.r)),
            ),
        ];
        legend(&mut l, lo, hi, &rows);
        l.fit_plane(0.04);
        l
    }
}

/// Farin Fig. 10 on a Clough–Tocher split (see [`ct_incompatibility`]).
#[derive(Debug, Clone)]
pub struct CtIncompatibility {
    /// Degree n.
    pub n: usize,
    /// Smoothness r.
    pub r: usize,
    /// Every global ordinate with its mark.
    pub marks: Vec<Marked>,
    /// The ordinates of the fat butterfly at the chosen vertex, in order around it.
    pub butterfly: Vec<usize>,
    mesh: mesh::Triangulation,
}

/// The marks of Fig. 10 (Theorem 9's proof, our reading of the lost figure and of the cut-off
/// problem statement (V_r), (E_r)): in each subtriangle (P, P', C) with boundary edge PP' and
/// the split point C, an ordinate b with exponents (e_P, e_P', e_C)
///
/// * is [`OrdinateMark::Fixed`] ("•") when e_P ≥ n − r or e_P' ≥ n − r — fixed by the r-jets (V_r)
///   at the vertices — or e_C ≤ r − 1 — the rows next to the boundary, whose remaining
///   ordinates the cross-boundary derivatives of order 1, …, r − 1 (E_{r−1}) fix;
/// * is [`OrdinateMark::Prescribed`] ("□") when e_C = r and it is not fixed: (E_r) prescribes the
///   r-th cross-boundary derivative and with it these ordinates as well.
///
/// The fat butterfly at the boundary vertex P is the layer e_P = n − r − 1 within distance r
/// of the interior edge PC in the two subtriangles at P: the C^r condition across PC there
/// ties the two □ of that layer together (eqs. (41), (42) for r = 2).
pub fn ct_incompatibility(
    t: &SceneTriangulation,
    vertex: usize,
) -> Result<CtIncompatibility, SceneError> {
    let what = "render.figure";
    let (m, space) = space_of(t, "render.figure.triangulation")?;
    let (n, r) = (space.degree(), space.smoothness());
    let inner = m.interior_vertices();
    if inner.len() != 1 || m.triangles().len() != 3 {
        return Err(SceneError(format!(
            "{what}.triangulation must be one Clough–Tocher split: 3 triangles around one \
             interior point"
        )));
    }
    if r == 0 || r >= n {
        return Err(SceneError(format!("{what}: the figure needs 1 ≤ r < n")));
    }
    let c = inner[0];
    if vertex >= m.points().len() || vertex == c {
        return Err(SceneError(format!(
            "{what}.vertex must be a corner of the split triangle"
        )));
    }
    let count = space.ordinate_count();
    let abs = space.abscissae();
    let mut mark = vec![OrdinateMark::Other; count];
    let mut layer: Vec<(usize, usize, usize)> = Vec::new(); // (triangle, distance, id)
    for (ti, tri) in m.triangles().iter().enumerate() {
        let mc = (0..3).find(|&k| tri[k] == c).unwrap_or(2);
        let (ma, mb) = ((mc + 1) % 3, (mc + 2) % 3);
        for (local, e) in multi_indices(n).into_iter().enumerate() {
            let id = space.triangle_ordinates(ti)[local];
            let v_r = e[ma] >= n - r || e[mb] >= n - r;
            let new = if v_r || e[mc] < r {
                OrdinateMark::Fixed
            } else if e[mc] == r {
                OrdinateMark::Prescribed
            } else {
                OrdinateMark::Other
            };
            if mark[id] != OrdinateMark::Fixed {
                mark[id] = new;
            }
            // The butterfly layer at `vertex`.
            if let Some(mp) = (0..3).find(|&k| tri[k] == vertex) {
                let other = 3 - mp - mc;
                if e[mp] == n - r - 1 && e[other] <= r {
                    layer.push((ti, e[other], id));
                }
            }
        }
    }
    // Order the layer around the vertex: one triangle from far to the edge, the other back.
    let first = layer.first().map_or(0, |x| x.0);
    let mut a: Vec<(usize, usize)> = layer
        .iter()
        .filter(|x| x.0 == first)
        .map(|x| (x.1, x.2))
        .collect();
    let mut b: Vec<(usize, usize)> = layer
        .iter()
        .filter(|x| x.0 != first)
        .map(|x| (x.1, x.2))
        .collect();
    a.sort_by_key(|x| std::cmp::Reverse(x.0));
    b.sort();
    let mut butterfly: Vec<usize> = a.into_iter().map(|x| x.1).collect();
    for (_, id) in b {
        if !butterfly.contains(&id) {
            butterfly.push(id);
        }
    }
    for &id in &butterfly {
        if mark[id] == OrdinateMark::Other {
            mark[id] = OrdinateMark::Determined;
        }
    }
    Ok(CtIncompatibility {
        n,
        r,
        marks: marked(&abs[..count], &mark[..count]),
        butterfly,
        mesh: m,
    })
}

/// Each global ordinate (its abscissa and mark), in global order.
fn marked(abs: &[DVec2], mark: &[OrdinateMark]) -> Vec<Marked> {
    abs.iter()
        .zip(mark)
        .enumerate()
        .map(|(global, (&pos, &mark))| Marked { pos, mark, global })
        .collect()
}

impl CtIncompatibility {
    /// The number of ordinates with this mark.
    pub fn count(&self, mark: OrdinateMark) -> usize {
        self.marks.iter().filter(|m| m.mark == mark).count()
    }

    /// The 2D picture: the split, the butterfly as a band, the marked ordinates, a legend.
    pub fn display_list(&self) -> DisplayList {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        draw_mesh(&mut l, &self.mesh, self.n, &[]);
        let (lo, hi) = bounds2(&self.mesh);
        let s = (hi - lo).max_element();
        let band: Vec<DVec2> = self.butterfly.iter().map(|&i| self.marks[i].pos).collect();
        l.polyline(&band, 9.0, Color::ORANGE.with_alpha(90));
        for m in &self.marks {
            draw_mark(&mut l, m.pos, m.mark, s);
        }
        let (n, r) = (self.n, self.r);
        let rows = vec![
            (
                Some(OrdinateMark::Fixed),
                format!("• by (V{r}) and (E{})", r - 1),
            ),
            (
                Some(OrdinateMark::Prescribed),
                format!(
                    "prescribed by (E{r}): {}",
                    self.count(OrdinateMark::Prescribed)
                ),
            ),
            (
                Some(OrdinateMark::Determined),
                "O on the butterfly's edge".into(),
            ),
            (None, "fat butterfly (41), (42): one".into()),
            (None, "square fixes the other".into()),
            (
                None,
                format!(
                    "τ{}{}: (V{r}) + (E{r}) overdetermined",
                    script(&n.to_string(), true),
                    script(&r.to_string(), false)
                ),
            ),
        ];
        legend(&mut l, lo, hi, &rows);
        l.fit_plane(0.04);
        l
    }
}

/// Theorem 11: the triangulation in the plane with a minimal determining set of S_n^r (exact
/// rank) in blue, and the exact dimension beside Farin's count (48) and Schumaker's lower
/// bound (`SplineSpace::report`).
pub fn dimension_figure(t: &SceneTriangulation) -> Result<DisplayList, SceneError> {
    let (m, space) = space_of(t, "render.figure.triangulation")?;
    let (n, r) = (space.degree(), space.smoothness());
    let rep = space.report();
    let abs = space.abscissae();
    let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    draw_mesh(&mut l, &m, n, &[]);
    let (lo, hi) = bounds2(&m);
    let s = (hi - lo).max_element();
    let free = &rep.analysis.determining_set;
    for (i, p) in abs.iter().enumerate() {
        let mark = if free.contains(&i) {
            OrdinateMark::Free
        } else {
            OrdinateMark::Other
        };
        draw_mark(&mut l, *p, mark, s);
    }
    for &v in &rep.topology.interior_vertices {
        let c = if rep.topology.excluded_vertices.contains(&v) {
            Color::ORANGE
        } else {
            Color::ROSE
        };
        l.point(m.points()[v], 6.5, c.with_alpha(120));
    }
    let opt = |x: Option<i64>| x.map_or("—".to_string(), |v| v.to_string());
    let sp = space_name(n, r);
    let mut rows = vec![
        (
            Some(OrdinateMark::Free),
            format!("exact dim {sp} = {}", rep.dimension()),
        ),
        (None, format!("Theorem 11 (48): {}", opt(rep.farin))),
        (None, format!("lower bound: {}", opt(rep.lower_bound))),
        (
            None,
            format!(
                "i = {}, b = {}, ρ({n},{r}) = {}",
                rep.topology.interior_vertices.len(),
                rep.topology.boundary_vertices,
                rep.rho
            ),
        ),
    ];
    rows.push((None, "rings: interior vertices".into()));
    if !rep.topology.excluded_vertices.is_empty() {
        rows.push((None, "orange: a star Farin excludes".into()));
    }
    legend(&mut l, lo, hi, &rows);
    l.fit_plane(0.04);
    Ok(l)
}

/// The Theorem 11 example triangulations, whose one home is their scene file:
/// `assets/theorem11-morgan-scott.json` (Morgan–Scott at its symmetric position, exact
/// coordinates) or, with `quadrilateral`, `assets/theorem11-quadrilateral-diagonals.json`
/// (a convex quadrilateral with both diagonals); n = 2, r = 1. The editor's examples use them.
pub fn theorem11_example(quadrilateral: bool) -> Option<SceneTriangulation> {
    let text = if quadrilateral {
        include_str!("../../../../assets/theorem11-quadrilateral-diagonals.json")
    } else {
        include_str!("../../../../assets/theorem11-morgan-scott.json")
    };
    Document::from_json(text)
        .ok()?
        .triangulations
        .into_iter()
        .next()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_use_glyphs_of_the_shipped_font() {
        use ab_glyph::Font;
        let f = blossom_render::text::font();
        for c in "₀₁₂₃₄₅⁰¹²³⁴⁵φ½¼¾⅓⅔[]()=•".chars() {
            assert_ne!(f.glyph_id(c).0, 0, "the shipped font lacks {c:?}");
        }
    }

    #[test]
    fn theorem11_examples_load_from_their_scene_files() {
        let ms = theorem11_example(false).unwrap();
        assert_eq!((ms.points.len(), ms.triangles.len()), (6, 7));
        let q = theorem11_example(true).unwrap();
        assert_eq!((q.points.len(), q.triangles.len()), (5, 4));
        assert_eq!((q.degree, q.smoothness), (Some(2), 1));
    }

    #[test]
    fn univariate_levels_follow_eq_12() {
        let b = [0.0, 1.0, 0.5, 0.25];
        let lv = univariate_levels(&b, 0.5).unwrap();
        assert_eq!(lv.len(), 4);
        // b_0^1 = (b0 + b1)/2 at abscissa 1/6.
        assert!((lv[1][0] - DVec2::new(1.0 / 6.0, 0.5)).length() < 1e-15);
        assert!((lv[3][0].x - 0.5).abs() < 1e-15);
    }
}
