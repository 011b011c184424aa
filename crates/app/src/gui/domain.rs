//! The domain view: the parameter square [0,1]² of the surface, where the user draws domain
//! curves K(t) (Lasser's inner maps). Click adds a control point to the active curve (its degree
//! follows the number of points), Shift+click inserts one into the nearest polygon leg, drag
//! moves one (one undo step per drag), Delete removes the selected one.

use super::{EditorApp, Selection};
use crate::document::{CurveNet, DomainCurve, Rgb, curve_object};
use blossom::curve::{BezierCurve, RationalCurve};
use blossom::glam::DVec2;
use blossom::spline::BSplineCurve;
use eframe::egui::{self, Color32, Pos2, Rect, Sense, Stroke};

/// Palette for new curves.
pub const PALETTE: [Rgb; 6] = [
    [230, 90, 120],
    [80, 190, 120],
    [240, 170, 60],
    [150, 110, 230],
    [60, 180, 220],
    [220, 120, 60],
];

/// Interaction state of the domain view.
#[derive(Debug, Default)]
pub struct DomainState {
    dragging: Option<(usize, usize)>,
}

/// Maps the unit square to a square screen rectangle (v upwards).
#[derive(Debug, Clone, Copy)]
pub struct DomainMap {
    /// The screen square of [0,1]².
    pub square: Rect,
}

impl DomainMap {
    /// The largest square inside `rect` with a margin.
    pub fn fit(rect: Rect) -> Self {
        let side = (rect.width().min(rect.height()) - 60.0).max(10.0);
        DomainMap {
            square: Rect::from_center_size(rect.center(), egui::vec2(side, side)),
        }
    }

    /// Parameter point → screen.
    pub fn to_screen(&self, p: DVec2) -> Pos2 {
        let r = self.square;
        egui::pos2(
            r.left() + p.x as f32 * r.width(),
            r.bottom() - p.y as f32 * r.height(),
        )
    }

    /// Screen → parameter point.
    pub fn from_screen(&self, q: Pos2) -> DVec2 {
        let r = self.square;
        DVec2::new(
            ((q.x - r.left()) / r.width()) as f64,
            ((r.bottom() - q.y) / r.height()) as f64,
        )
    }
}

/// Colour of curve `i`.
pub fn curve_color(c: &DomainCurve, i: usize) -> Color32 {
    let [r, g, b] = c.color.unwrap_or(PALETTE[i % PALETTE.len()]);
    Color32::from_rgb(r, g, b)
}

/// Points along a (rational) Bézier domain curve, evaluated by de Casteljau (this is the
/// inner map K(t) itself, not a composition).
pub fn curve_polyline(net: &CurveNet, samples: usize) -> Vec<DVec2> {
    if net.points.is_empty() {
        return Vec::new();
    }
    let ts = (0..=samples).map(|k| k as f64 / samples as f64);
    if let Some((p, knots)) = &net.spline {
        let curve = match &net.weights {
            Some(w) => BSplineCurve::rational(*p, knots.clone(), &net.points, w)
                .map(|c| ts.map(|t| c.eval_projected(t)).collect()),
            None => BSplineCurve::new(*p, knots.clone(), net.points.clone())
                .map(|c| ts.map(|t| c.eval(t)).collect()),
        };
        return curve.unwrap_or_else(|_| net.points.clone());
    }
    match &net.weights {
        Some(w) => match RationalCurve::new(net.points.clone(), w.clone()) {
            Ok(c) => ts.map(|t| c.eval(t)).collect(),
            Err(_) => net.points.clone(),
        },
        None => {
            let c = BezierCurve::from_points_unchecked(net.points.clone());
            ts.map(|t| c.eval(t)).collect()
        }
    }
}

/// Distance from `p` to the segment `a`–`b` (screen units).
fn seg_dist(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * t).distance(p)
}

impl EditorApp {
    /// Starts a new domain curve with its first point at `p`; returns its index.
    pub fn add_curve_at(&mut self, p: DVec2) -> usize {
        let i = self.doc.curves.len();
        let surface = 0;
        self.doc.curves.push(DomainCurve {
            name: format!("curve {}", i + 1),
            surface,
            object: curve_object(&CurveNet::bezier(vec![p], None)),
            color: Some(PALETTE[i % PALETTE.len()]),
        });
        self.active_curve = Some(i);
        self.selection = Some(Selection::CurvePoint { curve: i, point: 0 });
        i
    }

    /// Adds a control point at `p` to the active curve (or a new curve); one undo step.
    pub fn click_domain(&mut self, p: DVec2, insert: bool) {
        if self.doc.surfaces.is_empty() {
            self.error("the scene has no surface to draw on");
            return;
        }
        let p = p.clamp(DVec2::ZERO, DVec2::ONE);
        let before = self.doc.clone();
        let target = self
            .active_curve
            .filter(|_| !self.new_curve_pending)
            .and_then(|i| self.doc.curve_net(i).map(|n| (i, n)));
        match target {
            Some((i, mut net)) => {
                let k = if insert && net.points.len() >= 2 {
                    // Into the nearest leg of the control polygon.
                    let map = |q: DVec2| egui::pos2(q.x as f32, q.y as f32);
                    let pp = map(p);
                    let leg = (0..net.points.len() - 1)
                        .min_by(|&a, &b| {
                            let da = seg_dist(pp, map(net.points[a]), map(net.points[a + 1]));
                            let db = seg_dist(pp, map(net.points[b]), map(net.points[b + 1]));
                            da.total_cmp(&db)
                        })
                        .unwrap_or(0);
                    leg + 1
                } else {
                    net.points.len()
                };
                net.points.insert(k, p);
                if let Some(w) = &mut net.weights {
                    w.insert(k, 1.0);
                }
                self.doc.set_curve_net(i, &net);
                self.selection = Some(Selection::CurvePoint { curve: i, point: k });
            }
            None => {
                self.add_curve_at(p);
                self.new_curve_pending = false;
            }
        }
        self.record(before);
    }

    /// Moves control point `point` of curve `curve` to `p` (during a drag; the history entry is
    /// made when the drag ends).
    pub fn move_curve_point(&mut self, curve: usize, point: usize, p: DVec2) {
        if let Some(mut net) = self.doc.curve_net(curve)
            && point < net.points.len()
        {
            net.points[point] = p.clamp(DVec2::ZERO, DVec2::ONE);
            self.doc.set_curve_net(curve, &net);
        }
    }

    pub(super) fn domain_view(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let resp = ui.interact(
            rect,
            egui::Id::unique("blossom_domain"),
            Sense::click_and_drag(),
        );
        resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Domain"));
        self.domain_rect = Some(rect);
        let map = DomainMap::fit(rect);
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals().clone();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        let nets: Vec<Option<CurveNet>> = (0..self.doc.curves.len())
            .map(|i| self.doc.curve_net(i))
            .collect();

        // --- interaction
        let pick = |pos: Pos2| -> Option<(usize, usize)> {
            let mut best = None;
            let mut best_d = 10.0;
            for (i, n) in nets.iter().enumerate() {
                let Some(n) = n else { continue };
                for (k, &p) in n.points.iter().enumerate() {
                    let d = map.to_screen(p).distance(pos);
                    if d < best_d {
                        best_d = d;
                        best = Some((i, k));
                    }
                }
            }
            best
        };
        let press = ui.input(|i| i.pointer.press_origin());
        if resp.drag_started()
            && let Some(pos) = press.or(resp.interact_pointer_pos())
            && let Some((i, k)) = pick(pos)
        {
            self.domain.dragging = Some((i, k));
            self.active_curve = Some(i);
            self.selection = Some(Selection::CurvePoint { curve: i, point: k });
            self.history.begin(&self.doc);
        }
        if resp.dragged()
            && let (Some((i, k)), Some(pos)) = (self.domain.dragging, resp.interact_pointer_pos())
        {
            self.move_curve_point(i, k, map.from_screen(pos));
        }
        if resp.drag_stopped() && self.domain.dragging.take().is_some() {
            self.history.commit(&self.doc);
        }
        if resp.clicked()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            match pick(pos) {
                Some((i, k)) => {
                    self.active_curve = Some(i);
                    self.selection = Some(Selection::CurvePoint { curve: i, point: k });
                }
                None if map.square.expand(8.0).contains(pos) => {
                    let shift = ui.input(|i| i.modifiers.shift);
                    self.click_domain(map.from_screen(pos), shift);
                }
                None => self.selection = None,
            }
        }

        // --- drawing
        let grid_col = visuals.widgets.noninteractive.bg_stroke.color;
        // A B-spline surface shows its knot grid (the cells where it is one polynomial
        // piece, Lasser §V); a Bézier surface a plain 10×10 grid.
        let spline = (0..self.doc.surfaces.len()).find_map(|i| self.doc.spline_surface(i));
        if let Some(sp) = &spline {
            let (ku, kv) = sp.knot_lines();
            let s = Stroke::new(1.2, visuals.text_color().gamma_multiply(0.6));
            for u in ku.iter().filter(|u| (0.0..=1.0).contains(*u)) {
                painter.line_segment(
                    [
                        map.to_screen(DVec2::new(*u, 0.0)),
                        map.to_screen(DVec2::new(*u, 1.0)),
                    ],
                    s,
                );
            }
            for v in kv.iter().filter(|v| (0.0..=1.0).contains(*v)) {
                painter.line_segment(
                    [
                        map.to_screen(DVec2::new(0.0, *v)),
                        map.to_screen(DVec2::new(1.0, *v)),
                    ],
                    s,
                );
            }
        }
        if self.doc.view.show_grid && spline.is_none() {
            for k in 1..10 {
                let t = k as f64 / 10.0;
                let s = Stroke::new(if k == 5 { 1.0 } else { 0.5 }, grid_col);
                painter.line_segment(
                    [
                        map.to_screen(DVec2::new(t, 0.0)),
                        map.to_screen(DVec2::new(t, 1.0)),
                    ],
                    s,
                );
                painter.line_segment(
                    [
                        map.to_screen(DVec2::new(0.0, t)),
                        map.to_screen(DVec2::new(1.0, t)),
                    ],
                    s,
                );
            }
        }
        painter.rect_stroke(
            map.square,
            0.0,
            Stroke::new(1.5, visuals.text_color()),
            egui::StrokeKind::Middle,
        );
        let text = visuals.text_color();
        let font = egui::FontId::proportional(12.0);
        painter.text(
            map.square.left_bottom() + egui::vec2(0.0, 4.0),
            egui::Align2::LEFT_TOP,
            "0",
            font.clone(),
            text,
        );
        painter.text(
            map.square.right_bottom() + egui::vec2(0.0, 4.0),
            egui::Align2::RIGHT_TOP,
            "u = 1",
            font.clone(),
            text,
        );
        painter.text(
            map.square.left_top() - egui::vec2(0.0, 3.0),
            egui::Align2::LEFT_BOTTOM,
            "v = 1",
            font.clone(),
            text,
        );
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            if self.new_curve_pending {
                "Domain — click to start a new curve"
            } else {
                "Domain — click: add point · Shift+click: insert · drag: move · Del: delete"
            },
            font.clone(),
            text,
        );
        // Teaching view (Lasser Fig. 2a): the parameter lines u = u_I, v = v_I through the
        // active curve's control points k_I = (u_I, v_I) and their intersections (u_I, v_J),
        // the arguments of the auxiliary blossom values.
        if self.doc.view.teaching.is_some()
            && let Some(Some(n)) = self.active_curve.and_then(|i| nets.get(i))
        {
            let col = Color32::from_rgb(120, 230, 200);
            let dash = Stroke::new(1.0, col.gamma_multiply(0.7));
            for (k, p) in n.points.iter().enumerate() {
                let a = map.to_screen(DVec2::new(p.x, 0.0));
                let b = map.to_screen(DVec2::new(p.x, 1.0));
                painter.extend(egui::Shape::dashed_line(&[a, b], dash, 4.0, 4.0));
                let c = map.to_screen(DVec2::new(0.0, p.y));
                let d = map.to_screen(DVec2::new(1.0, p.y));
                painter.extend(egui::Shape::dashed_line(&[c, d], dash, 4.0, 4.0));
                painter.text(
                    a + egui::vec2(0.0, 16.0),
                    egui::Align2::CENTER_TOP,
                    format!("u{k}"),
                    font.clone(),
                    col,
                );
                painter.text(
                    c - egui::vec2(4.0, 0.0),
                    egui::Align2::RIGHT_CENTER,
                    format!("v{k}"),
                    font.clone(),
                    col,
                );
                for q in &n.points {
                    let x = map.to_screen(DVec2::new(p.x, q.y));
                    painter.rect_stroke(
                        Rect::from_center_size(x, egui::vec2(6.0, 6.0)),
                        0.0,
                        Stroke::new(1.0, col),
                        egui::StrokeKind::Middle,
                    );
                }
            }
        }
        for (i, n) in nets.iter().enumerate() {
            let Some(n) = n else { continue };
            let col = curve_color(&self.doc.curves[i], i);
            let active = self.active_curve == Some(i);
            if self.doc.view.show_nets {
                let poly: Vec<Pos2> = n.points.iter().map(|&p| map.to_screen(p)).collect();
                painter.add(egui::Shape::line(
                    poly,
                    Stroke::new(1.0, col.gamma_multiply(0.6)),
                ));
            }
            let curve: Vec<Pos2> = curve_polyline(n, 160)
                .into_iter()
                .map(|p| map.to_screen(p))
                .collect();
            painter.add(egui::Shape::line(
                curve,
                Stroke::new(if active { 3.0 } else { 2.0 }, col),
            ));
            if let Some(Ok(k)) = self.composer.curves.get(i) {
                for b in &k.breakpoints {
                    let q = map.to_screen(b.param);
                    painter.circle_stroke(q, 3.5, Stroke::new(1.5, text));
                    if self.doc.view.show_labels || active {
                        painter.text(
                            q + egui::vec2(5.0, 5.0),
                            egui::Align2::LEFT_TOP,
                            format!("C{}", b.continuity),
                            font.clone(),
                            text,
                        );
                    }
                }
            }
            for (k, &p) in n.points.iter().enumerate() {
                let q = map.to_screen(p);
                let selected = self.selection == Some(Selection::CurvePoint { curve: i, point: k });
                let r = if active { 5.5 } else { 4.0 };
                painter.circle_filled(q, r, col);
                if selected {
                    painter.circle_stroke(q, r + 3.0, Stroke::new(2.0, text));
                }
                if self.doc.view.show_labels {
                    let w = n
                        .weights
                        .as_ref()
                        .map(|w| format!(" w={:.3}", w[k]))
                        .unwrap_or_default();
                    painter.text(
                        q + egui::vec2(7.0, -7.0),
                        egui::Align2::LEFT_BOTTOM,
                        format!("k{k}{w}"),
                        font.clone(),
                        text,
                    );
                }
            }
        }
        let _ = &self.composer;
    }
}
