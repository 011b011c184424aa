//! Construction figures of Farin (1980) that are not pictures of a document: the de Casteljau
//! schemes of Figs. 1 and 5 (issue 9).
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
//!   n − 1, …, 1 with labels, and the point [B_nφ](u) = b_0^n(u) above the domain point
//!   u·P1 + v·P2 + w·P3. The abscissa of b^r_{ijk}(u) is (i·P1 + j·P2 + k·P3 + r·X(u))/n.

use super::camera::Camera;
use super::display_list::{Color, DisplayList, Item, LabelPlacement, Shading};
use super::scene::SceneError;
use super::triangles::net_lines;
use crate::document::Document;
use crate::format::{Num, ObjectJson, nums_f64, rows_f64};
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom::triangle::{Bary, Domain, TrianglePatch, multi_indices};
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

/// `digits` written with Unicode subscripts (for `sub`) or superscripts.
pub fn script(digits: &str, sub: bool) -> String {
    const SUB: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    digits
        .chars()
        .map(|c| match c.to_digit(10) {
            Some(d) if sub => SUB[d as usize],
            Some(d) => SUP[d as usize],
            None => c,
        })
        .collect()
}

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
    let coords: Vec<Num> = t
        .points
        .iter()
        .map(|o| {
            let c = o.coords();
            if c.len() == 1 {
                Ok(c[0].clone())
            } else {
                Err(SceneError(format!(
                    "{what}.object.points: the figure needs scalar ordinates (a functional patch)"
                )))
            }
        })
        .collect::<Result<_, _>>()?;
    let ords = nums_f64(&format!("{what}.object.points"), &coords).map_err(|e| SceneError(e.0))?;
    let d = match &t.domain {
        Some(d) => {
            rows_f64(&format!("{what}.object.domain"), d, Some(2)).map_err(|e| SceneError(e.0))?
        }
        None => vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]],
    };
    if d.len() != 3 {
        return Err(SceneError(format!("{what}.object.domain needs 3 vertices")));
    }
    let dom = Domain::new(
        DVec2::new(d[0][0], d[0][1]),
        DVec2::new(d[1][0], d[1][1]),
        DVec2::new(d[2][0], d[2][1]),
    )
    .map_err(|e| SceneError(format!("{what}.object.domain: {e}")))?;
    TrianglePatch::with_domain(t.degree, ords, dom)
        .map_err(|e| SceneError(format!("{what}.object: {e}")))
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
    l.view = super::display_list::View::Camera(camera);
    l
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_use_glyphs_of_the_shipped_font() {
        use ab_glyph::Font;
        let f = super::super::text::font();
        for c in "₀₁₂₃₄₅⁰¹²³⁴⁵φ½¼¾⅓⅔[]()=•".chars() {
            assert_ne!(f.glyph_id(c).0, 0, "the shipped font lacks {c:?}");
        }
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
