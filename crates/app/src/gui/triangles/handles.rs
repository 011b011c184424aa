//! Clough–Tocher vertex data as handles in the 3-D view (a value plus gradient arrows), for
//! an interpolant of vertex values (not of a test function).
//!
//! At each vertex P = (x, y) with value f and gradient (fx, fy) the view shows the value
//! handle at (x, y, f) and two **tangent arrows** of the surface's tangent plane there: from
//! (x, y, f) along (1, 0, fx) and (0, 1, fy), each with the same plan length L (12 % of the
//! larger side of the vertices' bounding box), so the x-tip sits at (x + L, y, f + L·fx) and the
//! y-tip at (x, y + L, f + L·fy). Each tip moves on the vertical line above its foot: dragging
//! it to height z sets fx = (z − f)/L (resp. fy); dragging the value handle sets f and carries
//! both tips along (the gradient is kept). Tangent arrows were chosen over one arrow of
//! steepest ascent because each then edits one number along a fixed line, with no ambiguity
//! of a 3-D position under a 2-D pointer. The height under the pointer is the point of the
//! vertical line whose screen image is nearest to the pointer ([`height_under`]).
//!
//! With more than [`ALL_ARROWS`] vertices only the selected vertex shows its arrows (the value
//! handles are always shown). Gradients that were estimated (no `gradients` in the file) are
//! written for every vertex on the first arrow drag, so the others stay as they were.

use crate::document::SceneTriangulation;
use crate::picture::triangles::TriangleModel;
use blossom::glam::{DVec2, DVec3};
use blossom_render::display_list::{Color, DisplayList};
use eframe::egui::Pos2;

use super::dl_view::ScreenProjector;

/// Up to this many vertices, every vertex shows its gradient arrows.
pub const ALL_ARROWS: usize = 16;

/// What a handle edits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandleKind {
    /// The vertex value f.
    Value,
    /// The x-derivative fx (the tip of the arrow along (1, 0, fx)).
    GradX,
    /// The y-derivative fy (the tip of the arrow along (0, 1, fy)).
    GradY,
}

/// A handle drawn in the last frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CtHandle {
    /// The vertex.
    pub vertex: usize,
    /// What it edits.
    pub kind: HandleKind,
    /// The vertex's data point (x, y, f).
    pub base: DVec3,
    /// Where the handle is: the data point, or the arrow's tip.
    pub pos: DVec3,
}

/// The vertex data of `t` that the handles edit: values and gradients (given, else the
/// interpolant's estimated ones), and the arrows' plan length L. `None` unless `t` is a
/// Clough–Tocher interpolant of vertex values.
pub fn vertex_data(
    t: &SceneTriangulation,
    model: Option<&TriangleModel>,
) -> Option<(Vec<f64>, Vec<DVec2>, f64)> {
    let ct = t.clough_tocher.as_ref()?;
    if t.degree.is_some() || ct.source.is_some() {
        return None;
    }
    let values = t.values_f64()?;
    let grads: Vec<DVec2> = match ct.gradients_f64() {
        Some(g) => g,
        None => model?
            .ct
            .as_ref()?
            .interp
            .jets()
            .iter()
            .map(|j| j.gradient())
            .collect(),
    };
    if grads.len() != values.len() {
        return None;
    }
    Some((values, grads, arrow_length(&t.vertices())))
}

/// The arrows' plan length: 12 % of the larger side of the bounding box (1 without extent).
pub fn arrow_length(v: &[DVec2]) -> f64 {
    let (lo, hi) = v.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let side = (hi - lo).max_element();
    if side.is_finite() && side > 0.0 {
        0.12 * side
    } else {
        1.0
    }
}

/// The handles of `t`: every value handle, and the arrow tips of every vertex (of the
/// selected one only when there are more than [`ALL_ARROWS`]).
pub fn handles(
    t: &SceneTriangulation,
    model: Option<&TriangleModel>,
    selected: Option<usize>,
) -> Vec<CtHandle> {
    let Some((values, grads, l)) = vertex_data(t, model) else {
        return Vec::new();
    };
    let verts = t.vertices();
    let all = verts.len() <= ALL_ARROWS;
    let mut out = Vec::with_capacity(3 * verts.len());
    for (i, ((p, f), g)) in verts.iter().zip(&values).zip(&grads).enumerate() {
        let base = p.extend(*f);
        out.push(CtHandle {
            vertex: i,
            kind: HandleKind::Value,
            base,
            pos: base,
        });
        if all || selected == Some(i) {
            out.push(CtHandle {
                vertex: i,
                kind: HandleKind::GradX,
                base,
                pos: base + DVec3::new(l, 0.0, l * g.x),
            });
            out.push(CtHandle {
                vertex: i,
                kind: HandleKind::GradY,
                base,
                pos: base + DVec3::new(0.0, l, l * g.y),
            });
        }
    }
    out
}

/// Colour of the x arrows.
pub const ARROW_X: Color = Color::rgb(215, 70, 60);
/// Colour of the y arrows.
pub const ARROW_Y: Color = Color::rgb(60, 160, 80);

/// Draws the arrows (shaft, head in the vertical plane of the arrow, tip disc) and the value
/// handles.
pub fn draw_handles(l: &mut DisplayList, handles: &[CtHandle]) {
    for h in handles {
        match h.kind {
            HandleKind::Value => {
                l.point(h.pos, 5.0, Color::ORANGE);
            }
            HandleKind::GradX | HandleKind::GradY => {
                let color = if h.kind == HandleKind::GradX {
                    ARROW_X
                } else {
                    ARROW_Y
                };
                let a = h.pos - h.base;
                let len = a.length();
                if len > 0.0 {
                    let d = a / len;
                    // A perpendicular in the vertical plane through the arrow.
                    let plan = DVec3::new(d.x, d.y, 0.0).normalize_or_zero();
                    let side = (DVec3::Z * d.dot(plan) - plan * d.z).normalize_or_zero();
                    let back = h.pos - d * (0.2 * len);
                    l.polyline(&[h.base, h.pos], 2.0, color);
                    l.polyline(&[back + side * (0.08 * len), h.pos], 2.0, color);
                    l.polyline(&[back - side * (0.08 * len), h.pos], 2.0, color);
                }
                l.point(h.pos, 4.5, color);
            }
        }
    }
}

/// The height z at which the point (foot, z) appears nearest to the screen position
/// `target`: Gauss–Newton on the screen distance, started at `z0` (the image of a vertical line
/// is a straight line, so the secant direction is exact and this converges to the foot of
/// the perpendicular from `target`). `scale` is a world length of a few pixels for the
/// secant. `None` when the line is not visible or is seen end-on.
pub fn height_under(
    proj: &ScreenProjector,
    foot: DVec2,
    z0: f64,
    scale: f64,
    target: Pos2,
) -> Option<f64> {
    let mut z = z0;
    let h = scale.abs().max(1e-9);
    for _ in 0..12 {
        let (s, _) = proj.project(foot.extend(z))?;
        let (s2, _) = proj.project(foot.extend(z + h))?;
        let j = (s2 - s) / h as f32;
        let jj = j.length_sq() as f64;
        if jj < 1e-12 {
            return None;
        }
        let dz = (target - s).dot(j) as f64 / jj;
        z += dz;
        if dz.abs() < 1e-9 * (1.0 + z.abs()) {
            break;
        }
    }
    z.is_finite().then_some(z)
}
