//! The domain view: the parameter square [0,1]² of the surface, where the user draws domain
//! curves K(t) (Lasser's inner maps). Click adds a control point to the active curve (its degree
//! follows the number of points), Shift+click inserts one into the nearest polygon leg, drag
//! moves one (one undo step per drag), Delete removes the selected one. A drag on empty space
//! (or with the right or middle button) pans and the wheel zooms, as in the 2D view; *Fit*
//! shows the whole square again.
//!
//! The view is drawn from a display list ([`EditorApp::domain_list`]) through the
//! [`super::dl_view`] widget (a 2D plane view, [`DOMAIN_MARGIN`] pixels inside the rectangle,
//! panned and zoomed by a [`PlaneNav`], so that it maps the square exactly as
//! [`DomainMap::fit_nav`]); File ▸ Export renders the same list, the whole square, with
//! tiny-skia or as SVG. The teaching view's Fig. 2a overlay is
//! [`crate::picture::teaching::domain_items`], the one `blossom render` draws.

use super::dl_view::{DlView, Navigation, PlaneNav, from_color32};
use super::{EditorApp, Selection};
use crate::document::{CurveNet, DomainCurve, Rgb, curve_object};
use blossom::curve::{BezierCurve, RationalCurve};
use blossom::glam::DVec2;
use blossom::spline::BSplineCurve;
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement, View};
use eframe::egui::{self, Color32, Pos2, Rect};

/// Pixels between the domain view's rectangle and its square (on the smaller side).
pub const DOMAIN_MARGIN: f32 = 30.0;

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
    /// Pan and zoom of the view.
    pub nav: PlaneNav,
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
        let side = (rect.width().min(rect.height()) - 2.0 * DOMAIN_MARGIN).max(10.0);
        DomainMap {
            square: Rect::from_center_size(rect.center(), egui::vec2(side, side)),
        }
    }

    /// [`Self::fit`] after the pan and zoom `nav` of the domain view: the visible centre
    /// (½, ½) + `nav.pan` is drawn at the centre of `rect`, at `nav.zoom` times the scale.
    pub fn fit_nav(rect: Rect, nav: &PlaneNav) -> Self {
        let base = Self::fit(rect).square;
        let side = base.width() * nav.zoom as f32;
        let centre = base.center() + egui::vec2(-(nav.pan.x as f32), nav.pan.y as f32) * side;
        DomainMap {
            square: Rect::from_center_size(centre, egui::vec2(side, side)),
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

    /// Where the domain view drew the parameter square in the last frame (with its pan and
    /// zoom).
    pub fn domain_map(&self) -> Option<DomainMap> {
        self.domain_rect
            .map(|r| DomainMap::fit_nav(r, &self.domain.nav))
    }

    pub(super) fn domain_view(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let mut it = DlView::new("domain")
            .label("Domain")
            .margin(DOMAIN_MARGIN)
            .interact(ui, rect);
        let resp = it.response.clone();
        self.domain_rect = Some(rect);
        let map = DomainMap::fit_nav(rect, &self.domain.nav);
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
        // Pan (a drag on empty space, or with the right or middle button) and zoom (wheel).
        let square = View::Plane {
            min: DVec2::ZERO,
            max: DVec2::ONE,
        };
        let grabbed = self.domain.dragging.is_some();
        it.navigate(
            ui,
            &mut Navigation::Plane(&mut self.domain.nav),
            &square,
            !grabbed,
        );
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

        // --- drawing: the display list (what Export renders), then the hint line.
        let visuals = ui.visuals().clone();
        let mut list = self.domain_list(&visuals);
        list.title = None;
        list.caption = None;
        it.set_view(self.domain.nav.apply(&square));
        it.paint(ui, &list);
        if self.domain.nav != PlaneNav::default() {
            let bar = Rect::from_min_size(
                rect.left_bottom() + egui::vec2(8.0, -30.0),
                egui::vec2(rect.width() - 16.0, 24.0),
            );
            ui.scope_builder(egui::UiBuilder::new().max_rect(bar), |ui| {
                if ui
                    .small_button("Fit")
                    .on_hover_text("show the whole parameter square")
                    .clicked()
                {
                    self.domain.nav = PlaneNav::default();
                }
            });
        }
        ui.painter_at(rect).text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            if self.new_curve_pending {
                "Domain — click to start a new curve"
            } else {
                "Domain — click: add · Shift+click: insert · drag: move or pan · wheel: zoom · Del: delete"
            },
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
    }

    /// The display list of the domain view as it is now (theme colours of `visuals`): the
    /// parameter square [0,1]² with its grid (or a B-spline surface's knot lines, Lasser §V),
    /// the teaching view's parameter lines (Fig. 2a), every domain curve in its colour with
    /// its control polygon, points (the selected one ringed, the active curve's larger) and
    /// the breakpoints of its composition with their continuity C^e. What the window draws
    /// and what File ▸ Export renders for the domain.
    pub fn domain_list(&self, visuals: &egui::Visuals) -> DisplayList {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l.background = from_color32(visuals.extreme_bg_color);
        let text = from_color32(visuals.text_color());
        let grid = from_color32(visuals.widgets.noninteractive.bg_stroke.color);
        let label = |l: &mut DisplayList, pos: DVec2, s: String, color, offset, align| {
            l.push(Item::Label {
                pos: pos.extend(0.0),
                text: s,
                size: 12.0,
                color,
                placement: LabelPlacement { offset, align },
            });
        };
        let line = |l: &mut DisplayList, a: DVec2, b: DVec2, w: f32, c: Color| {
            l.polyline(&[a, b], w, c);
        };
        // A B-spline surface shows its knot grid (the cells where it is one polynomial
        // piece, Lasser §V); a Bézier surface a plain 10×10 grid.
        let spline = (0..self.doc.surfaces.len()).find_map(|i| self.doc.spline_surface(i));
        if let Some(sp) = &spline {
            let (ku, kv) = sp.knot_lines();
            let c = text.with_alpha(150);
            for u in ku.iter().filter(|u| (0.0..=1.0).contains(*u)) {
                line(&mut l, DVec2::new(*u, 0.0), DVec2::new(*u, 1.0), 1.2, c);
            }
            for v in kv.iter().filter(|v| (0.0..=1.0).contains(*v)) {
                line(&mut l, DVec2::new(0.0, *v), DVec2::new(1.0, *v), 1.2, c);
            }
        }
        if self.doc.view.show_grid && spline.is_none() {
            for k in 1..10 {
                let t = k as f64 / 10.0;
                let w = if k == 5 { 1.0 } else { 0.5 };
                line(&mut l, DVec2::new(t, 0.0), DVec2::new(t, 1.0), w, grid);
                line(&mut l, DVec2::new(0.0, t), DVec2::new(1.0, t), w, grid);
            }
        }
        let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y, DVec2::ZERO];
        l.polyline(&square, 1.5, text);
        label(&mut l, DVec2::ZERO, "0".into(), text, (0.0, 16.0), 0.0);
        label(&mut l, DVec2::X, "u = 1".into(), text, (0.0, 16.0), 1.0);
        label(&mut l, DVec2::Y, "v = 1".into(), text, (0.0, -4.0), 0.0);
        let nets: Vec<Option<CurveNet>> = (0..self.doc.curves.len())
            .map(|i| self.doc.curve_net(i))
            .collect();
        // Teaching view (Lasser Fig. 2a): the parameter lines through the active curve's
        // control points and their intersections, the arguments of the blossom values.
        if self.doc.view.teaching.is_some()
            && let Some(Some(n)) = self.active_curve.and_then(|i| nets.get(i))
        {
            crate::picture::teaching::domain_items(
                &mut l,
                &n.points,
                DVec2::ZERO,
                DVec2::ONE,
                self.doc.view.show_labels,
            );
        }
        crate::picture::marks::items(&mut l, &self.doc.view.marks, true);
        for (i, n) in nets.iter().enumerate() {
            let Some(n) = n else { continue };
            let col = from_color32(curve_color(&self.doc.curves[i], i));
            let active = self.active_curve == Some(i);
            if self.doc.view.show_nets {
                l.polyline(&n.points, 1.0, col.with_alpha(150));
            }
            l.polyline(&curve_polyline(n, 160), if active { 3.0 } else { 2.0 }, col);
            if let Some(Ok(k)) = self.derived.curves.get(i) {
                for b in &k.breakpoints {
                    l.point(b.param, 3.5, text);
                    if self.doc.view.show_labels || active {
                        label(
                            &mut l,
                            b.param,
                            format!("C{}", b.continuity),
                            text,
                            (5.0, 16.0),
                            0.0,
                        );
                    }
                }
            }
            for (k, &p) in n.points.iter().enumerate() {
                let selected = self.selection == Some(Selection::CurvePoint { curve: i, point: k });
                let r = if active { 5.5 } else { 4.0 };
                if selected {
                    l.point(p, r + 3.0, text);
                }
                l.point(p, r, col);
                if self.doc.view.show_labels {
                    let w = n
                        .weights
                        .as_ref()
                        .map(|w| format!(" w={:.3}", w[k]))
                        .unwrap_or_default();
                    label(&mut l, p, format!("k{k}{w}"), text, (7.0, -7.0), 0.0);
                }
            }
        }
        l.title = (!self.doc.title.is_empty()).then(|| self.doc.title.clone());
        l.caption = (!self.doc.caption.is_empty()).then(|| self.doc.caption.clone());
        l
    }
}
