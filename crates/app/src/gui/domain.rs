//! The domain view: the parameter square [0,1]² of the surface, where the user draws domain
//! curves K(t) (Lasser's inner maps). Click adds a control point to the active curve (its degree
//! follows the number of points), Shift+click inserts one into the nearest polygon leg, drag
//! moves one (one undo step per drag), Delete removes the selected one. A drag on empty space
//! (or with the right or middle button) pans and the wheel zooms, as in the 2D view; *Fit*
//! shows the whole square again.
//!
//! The view is drawn from the display list [`crate::picture::editor::domain`] (with the
//! selected point ringed on top, the interaction overlay) through the
//! [`super::dl_view`] widget (a 2D plane view, [`DOMAIN_MARGIN`] pixels inside the rectangle,
//! panned and zoomed by a [`PlaneNav`], so that it maps the square exactly as
//! [`DomainMap::fit_nav`]); File ▸ Export renders the same list (the square with a margin for
//! its labels, or the panned and zoomed view) with tiny-skia or as SVG. The teaching view's Fig. 2a overlay is
//! [`crate::picture::teaching::domain_items`], the one `blossom render` draws.

use super::dl_view::{DlView, Navigation, PlaneNav, from_color32};
use super::{EditorApp, Selection};
use crate::document::{CurveNet, DomainCurve, curve_object};
use crate::picture::editor;
use blossom::glam::DVec2;
use blossom_render::display_list::{Color, DisplayList, View};
use eframe::egui::{self, Pos2, Rect};

/// Pixels between the domain view's rectangle and its square (on the smaller side).
pub const DOMAIN_MARGIN: f32 = 30.0;

pub use crate::picture::editor::PALETTE;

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
    /// The screen square of \[0,1\]².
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

/// Distance from `p` to the segment `a`–`b` (screen units).
fn seg_dist(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * t).distance(p)
}

impl EditorApp {
    /// Starts a new domain curve with its first point at `p`; returns its index.
    fn add_curve_at(&mut self, p: DVec2) -> usize {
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
        self.edit("add the point", |app| {
            app.add_domain_point(p, insert);
            crate::gui::DONE
        });
    }

    /// [`EditorApp::click_domain`]'s change of the document (inside the edit path).
    fn add_domain_point(&mut self, p: DVec2, insert: bool) {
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
    }

    /// Moves control point `point` of curve `curve` to `p` (during a drag; the history entry is
    /// made when the drag ends).
    fn move_curve_point(&mut self, curve: usize, point: usize, p: DVec2) {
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
            self.begin_gesture("move the point");
        }
        if resp.dragged()
            && let (Some((i, k)), Some(pos)) = (self.domain.dragging, resp.interact_pointer_pos())
        {
            self.move_curve_point(i, k, map.from_screen(pos));
        }
        if resp.drag_stopped() && self.domain.dragging.take().is_some() {
            self.end_gesture();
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
        self.record_painted("domain", &list);
        self.domain_overlay(&mut list, from_color32(visuals.text_color()));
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

    /// The display list of the domain view as it is now ([`editor::domain`] with this
    /// editor's view state, colours of `visuals`): what the window draws under the
    /// interaction overlay and what File ▸ Export renders for the domain.
    pub fn domain_list(&self, visuals: &egui::Visuals) -> DisplayList {
        editor::domain(&self.doc, &self.derived, &self.editor_view(visuals))
    }

    /// The interaction overlay of the domain view: the selected control point ringed.
    fn domain_overlay(&self, l: &mut DisplayList, text: Color) {
        if let Some(Selection::CurvePoint { curve, point }) = self.selection
            && let Some(n) = self.doc.curve_net(curve)
            && let Some(&p) = n.points.get(point)
            && let Some(c) = self.doc.curves.get(curve)
        {
            let r = editor::domain_point_radius(self.active_curve == Some(curve));
            l.point(p, r + 3.0, text);
            l.point(p, r, editor::curve_color(c, curve));
        }
    }
}
