//! A reusable egui widget that draws a [`DisplayList`] into a rectangle, with camera input:
//! the editor's window back end of the display list (the same list the tiny-skia raster and
//! the SVG export draw, so the window, `blossom render` and File ▸ Export show one picture).
//!
//! Drawing: [`Frame::build_with`] projects, shades and depth-sorts the list (painter's
//! algorithm, lines and points depth-sorted with the triangles in 3D), then every primitive is
//! painted with egui's painter — runs of consecutive triangles as one [`egui::Mesh`], labels
//! with egui's fonts.
//!
//! # Use
//!
//! One call for a view with camera input and nothing to pick:
//!
//! ```ignore
//! let mut cam = crate::document::OrbitCamera::default();        // yaw, pitch, distance, target
//! let list: DisplayList = /* build it, any View */;
//! let out = DlView::new("my_view").show(ui, rect, &list, Navigation::Orbit(&mut cam));
//! // out.response: the egui response (hover, clicks, drags) of the whole rectangle
//! // out.projector.project(world) -> Option<(Pos2, depth)>: where a world point was drawn
//! ```
//!
//! With an orbit camera the list's own view is replaced by the camera
//! ([`orbit_camera`]); with [`Navigation::Plane`] a 2D list is panned and zoomed by a
//! [`PlaneNav`]; [`Navigation::Fixed`] draws the list's view as it is.
//!
//! Three steps when the caller picks things with the primary button (as the 3D views of the
//! editor drag control points):
//!
//! ```ignore
//! let mut view = DlView::new("view3d").interact(ui, rect);      // the response
//! let before = view.projector(&list.view, Navigation::Orbit(&mut cam)); // pick with this
//! let grabbed = view.response.drag_started() && pick(&before, press_pos).is_some();
//! view.navigate(ui, Navigation::Orbit(&mut cam), !grabbed_or_dragging); // orbit/pan/zoom
//! let list = build_list(&cam);                                   // with the updated camera
//! let projector = view.paint(ui, &list);                         // what was drawn
//! ```
//!
//! Input: primary drag orbits (unless the caller owns the primary button), secondary or
//! middle drag pans, the wheel (or pinch) zooms; in 2D, primary drag pans too.

use crate::document::OrbitCamera;
use blossom::glam::{DVec2, DVec3};
use blossom_render::display_list::{Color, DisplayList, Item, Marker, View};
use blossom_render::frame::{BuildFlags, Frame, Prim, RenderOptions, ViewMapper};
use eframe::egui::{self, Color32, Pos2, Rect, Sense, Stroke};

pub use crate::picture::editor::{FOV_DEG, orbit_camera};

/// The picture colours of egui's `visuals` (background, text, separators).
pub fn view_colors(visuals: &egui::Visuals) -> crate::picture::editor::ViewColors {
    crate::picture::editor::ViewColors {
        background: from_color32(visuals.extreme_bg_color),
        text: from_color32(visuals.text_color()),
        grid: from_color32(visuals.widgets.noninteractive.bg_stroke.color),
    }
}

/// Pan and zoom of a 2D list: the visible rectangle is the list's [`View::Plane`] moved by
/// `pan` (world units) and shrunk by `zoom` about its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneNav {
    /// World offset of the centre.
    pub pan: DVec2,
    /// Magnification (1 = the list's own rectangle).
    pub zoom: f64,
}

impl Default for PlaneNav {
    fn default() -> Self {
        PlaneNav {
            pan: DVec2::ZERO,
            zoom: 1.0,
        }
    }
}

impl PlaneNav {
    /// The list's plane view after this pan and zoom (other views unchanged).
    pub fn apply(&self, view: &View) -> View {
        match view {
            View::Plane { min, max } => {
                let c = (*min + *max) * 0.5 + self.pan;
                let half = (*max - *min) * 0.5 / self.zoom.max(1e-9);
                View::Plane {
                    min: c - half,
                    max: c + half,
                }
            }
            other => other.clone(),
        }
    }
}

/// Which camera state the widget's input edits.
#[derive(Debug)]
pub enum Navigation<'a> {
    /// A 3D orbit camera: it replaces the list's view.
    Orbit(&'a mut OrbitCamera),
    /// Pan and zoom of a 2D list.
    Plane(&'a mut PlaneNav),
    /// No camera input; the list's view as it is.
    Fixed,
}

impl Navigation<'_> {
    /// The view to draw for a list whose own view is `view`.
    pub fn view_for(&self, view: &View) -> View {
        match self {
            Navigation::Orbit(cam) => View::Camera(orbit_camera(cam)),
            Navigation::Plane(nav) => nav.apply(view),
            Navigation::Fixed => view.clone(),
        }
    }
}

/// Maps world points to the screen positions where a [`DlView`] draws them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenProjector {
    /// The frame's mapping (pixels relative to the widget rectangle's top-left corner).
    pub mapper: ViewMapper,
    /// The widget rectangle's top-left corner on the screen.
    pub offset: egui::Vec2,
}

impl ScreenProjector {
    /// Screen position and depth (0 in 2D) of a world point; `None` behind the camera.
    pub fn project(&self, p: DVec3) -> Option<(Pos2, f64)> {
        self.mapper.map(p).map(|(q, d)| (to_pos(q, self.offset), d))
    }

    /// The world displacement that moves a point at depth `depth` by the screen vector
    /// `delta` (in the plane facing the camera; `along_view`: in depth, upward = away).
    pub fn unproject_delta(&self, delta: egui::Vec2, depth: f64, along_view: bool) -> DVec3 {
        self.mapper.unproject_delta(
            DVec2::new(delta.x as f64, delta.y as f64),
            depth,
            along_view,
        )
    }

    /// The world point of a screen position in a 2D view (`None` in 3D).
    pub fn unproject_plane(&self, pos: Pos2) -> Option<DVec2> {
        match self.mapper {
            ViewMapper::Plane {
                centre_world,
                centre_px,
                scale,
            } => {
                let q = DVec2::new(
                    (pos.x - self.offset.x) as f64,
                    (pos.y - self.offset.y) as f64,
                ) - centre_px;
                Some(centre_world + DVec2::new(q.x, -q.y) / scale)
            }
            ViewMapper::Camera(_) => None,
        }
    }

    /// The index of the world point nearest to the screen position `pos` within `radius`
    /// pixels (nearest to the viewer among equally near ones).
    pub fn pick(&self, points: &[DVec3], pos: Pos2, radius: f32) -> Option<usize> {
        let mut best: Option<(usize, f32, f64)> = None;
        for (i, p) in points.iter().enumerate() {
            if let Some((q, d)) = self.project(*p) {
                let dist = q.distance(pos);
                let better = match best {
                    None => dist <= radius,
                    Some((_, bd, bz)) => dist < bd - 0.5 || (dist <= bd + 0.5 && d < bz),
                };
                if better && dist <= radius {
                    best = Some((i, dist, d));
                }
            }
        }
        best.map(|b| b.0)
    }
}

/// The surfaces that a view painted, kept for picking in the next frame: the meshes of its
/// display list (moved out of it, not copied) and a depth tolerance of 0.5 % of the list's
/// extent.
#[derive(Debug, Clone, Default)]
pub struct Occluders {
    meshes: Vec<(Vec<DVec3>, Vec<[u32; 3]>)>,
    tol: f64,
}

impl Occluders {
    /// The meshes of `list`.
    pub fn from_list(list: DisplayList) -> Self {
        let tol = list
            .bounds()
            .map_or(0.0, |(lo, hi)| 0.005 * (hi - lo).length());
        let meshes = list
            .items
            .into_iter()
            .filter_map(|item| match item {
                Item::Mesh {
                    positions,
                    triangles,
                    ..
                } => Some((positions, triangles)),
                _ => None,
            })
            .collect();
        Occluders { meshes, tol }
    }

    /// The meshes' vertices as `proj` draws them (screen position and depth), once per pick.
    fn project(&self, proj: &ScreenProjector) -> Vec<Vec<Option<(Pos2, f64)>>> {
        self.meshes
            .iter()
            .map(|(positions, _)| positions.iter().map(|&v| proj.project(v)).collect())
            .collect()
    }

    /// Whether a point drawn at screen position `q` and depth `depth` lies behind one of the
    /// surfaces (their vertices `mapped` by [`Occluders::project`]): some triangle covers `q`
    /// on the screen with its depth there (interpolated linearly between its corners) less
    /// than `depth − tol`.
    fn hides(&self, mapped: &[Vec<Option<(Pos2, f64)>>], q: Pos2, depth: f64) -> bool {
        let q = DVec2::new(q.x as f64, q.y as f64);
        self.meshes
            .iter()
            .zip(mapped)
            .any(|((_, triangles), mapped)| {
                triangles.iter().any(|t| {
                    let corner = |i: u32| mapped.get(i as usize).copied().flatten();
                    let (Some(a), Some(b), Some(c)) = (corner(t[0]), corner(t[1]), corner(t[2]))
                    else {
                        return false;
                    };
                    let v = |p: Pos2| DVec2::new(p.x as f64, p.y as f64);
                    let (pa, pb, pc) = (v(a.0), v(b.0), v(c.0));
                    let area = (pb - pa).perp_dot(pc - pa);
                    if area.abs() < 1e-9 {
                        return false;
                    }
                    let wb = (q - pa).perp_dot(pc - pa) / area;
                    let wc = (pb - pa).perp_dot(q - pa) / area;
                    let wa = 1.0 - wb - wc;
                    let inside = wa >= 0.0 && wb >= 0.0 && wc >= 0.0;
                    inside && wa * a.1 + wb * b.1 + wc * c.1 < depth - self.tol
                })
            })
    }
}

impl ScreenProjector {
    /// As [`ScreenProjector::pick`], but a handle hidden behind one of `occluders`' surfaces
    /// is taken only when no visible handle lies within `radius`: among the handles near
    /// `pos`, the nearest visible one wins (a net point under a surface does not steal the
    /// drag from the ordinate in front of it).
    pub fn pick_visible(
        &self,
        points: &[DVec3],
        pos: Pos2,
        radius: f32,
        occluders: &Occluders,
    ) -> Option<usize> {
        let mut near: Vec<(usize, f32, f64, Pos2)> = points
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let (q, d) = self.project(*p)?;
                let dist = q.distance(pos);
                (dist <= radius).then_some((i, dist, d, q))
            })
            .collect();
        near.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
        if near.len() < 2 {
            // Nothing to choose between: no need to look at the surfaces.
            return near.first().map(|n| n.0);
        }
        let mapped = occluders.project(self);
        near.iter()
            .find(|(_, _, d, q)| !occluders.hides(&mapped, *q, *d))
            .or(near.first())
            .map(|n| n.0)
    }
}

fn to_pos(q: DVec2, offset: egui::Vec2) -> Pos2 {
    egui::pos2(q.x as f32 + offset.x, q.y as f32 + offset.y)
}

/// The egui colour of a display-list colour (straight alpha → premultiplied).
pub fn color32(c: Color) -> Color32 {
    Color32::from_rgba_unmultiplied(c.r, c.g, c.b, c.a)
}

/// The display-list colour of an egui colour.
pub fn from_color32(c: Color32) -> Color {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    Color::rgba(r, g, b, a)
}

/// A display-list view widget (see the module documentation).
#[derive(Debug, Clone)]
pub struct DlView {
    id: egui::Id,
    label: String,
    margin: f32,
    points_on_top: bool,
    gpu: Option<super::gpu::GpuAvailable>,
}

/// What [`DlView::show`] returns.
#[derive(Debug, Clone)]
pub struct DlResponse {
    /// The response of the whole rectangle (click and drag sense).
    pub response: egui::Response,
    /// Where world points were drawn.
    pub projector: ScreenProjector,
    /// Whether the camera changed this frame.
    pub camera_changed: bool,
}

/// A [`DlView`] between [`DlView::interact`] and [`DlInteraction::paint`].
#[derive(Debug, Clone)]
pub struct DlInteraction {
    /// The response of the rectangle.
    pub response: egui::Response,
    /// The rectangle.
    pub rect: Rect,
    view: DlView,
    view_override: Option<View>,
}

impl DlView {
    /// A view whose egui id is derived from `id_salt` (unique per view on screen).
    pub fn new(id_salt: impl std::hash::Hash + std::fmt::Debug) -> Self {
        DlView {
            id: egui::Id::unique(("blossom_dl_view", id_salt)),
            label: "view".into(),
            margin: 0.0,
            points_on_top: false,
            gpu: None,
        }
    }

    /// The accessible label of the canvas (kittest finds the view by it).
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Inner margin in pixels between the rectangle and the drawing area (default 0).
    pub fn margin(mut self, margin: f32) -> Self {
        self.margin = margin;
        self
    }

    /// In 3D, paint points (handles) on top of everything instead of depth-sorting them.
    pub fn points_on_top(mut self, on_top: bool) -> Self {
        self.points_on_top = on_top;
        self
    }

    /// Draw the meshes and solid lines of 3D lists on the GPU (wgpu paint callback with a
    /// depth buffer) when `gpu` is given — the editor passes what [`super::gpu::init`]
    /// returned for the window; `None` keeps egui's painter for everything.
    pub fn gpu(mut self, gpu: Option<super::gpu::GpuAvailable>) -> Self {
        self.gpu = gpu;
        self
    }

    /// Draws `list` into `rect` with camera input from `nav`; primary drag navigates.
    pub fn show(
        self,
        ui: &mut egui::Ui,
        rect: Rect,
        list: &DisplayList,
        mut nav: Navigation<'_>,
    ) -> DlResponse {
        let mut it = self.interact(ui, rect);
        let camera_changed = it.navigate(ui, &mut nav, &list.view, true);
        it.set_view(nav.view_for(&list.view));
        let projector = it.paint(ui, list);
        DlResponse {
            response: it.response,
            projector,
            camera_changed,
        }
    }

    /// Step 1: registers the rectangle for clicks and drags.
    pub fn interact(self, ui: &mut egui::Ui, rect: Rect) -> DlInteraction {
        let response = ui.interact(rect, self.id, Sense::click_and_drag());
        let label = self.label.clone();
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, &label));
        DlInteraction {
            response,
            rect,
            view: self,
            view_override: None,
        }
    }
}

impl DlInteraction {
    fn flags(&self) -> (RenderOptions, BuildFlags) {
        let size = self.rect.size();
        let opts = RenderOptions {
            width: size.x.max(1.0).ceil() as u32,
            height: size.y.max(1.0).ceil() as u32,
            titles: false,
        };
        let flags = BuildFlags {
            text_outlines: false,
            meshes: true,
            area: Some(DVec2::new(size.x as f64, size.y as f64)),
            margin: Some(self.view.margin),
            points_on_top: self.view.points_on_top,
            solid_lines: true,
            // Every view writes its hint line across the top (about 20 px): a legend goes
            // below it.
            header: 24.0,
        };
        (opts, flags)
    }

    /// The projector of `view` (for example the view before this frame's navigation, to
    /// pick what the user pressed on).
    pub fn projector_for(&self, view: &View) -> ScreenProjector {
        let m = self.view.margin as f64;
        let size = self.rect.size();
        let area = DVec2::new(
            (size.x as f64 - 2.0 * m).max(1.0),
            (size.y as f64 - 2.0 * m).max(1.0),
        );
        ScreenProjector {
            mapper: ViewMapper::new(view, DVec2::splat(m), area),
            offset: self.rect.min.to_vec2(),
        }
    }

    /// The projector of a list with own view `view` under navigation `nav`.
    pub fn projector(&self, view: &View, nav: &Navigation<'_>) -> ScreenProjector {
        self.projector_for(&nav.view_for(view))
    }

    /// Step 2: applies orbit (primary drag, when `primary` is true), pan (secondary or
    /// middle drag; in 2D also primary) and zoom (wheel, pinch) to `nav`. Returns whether the
    /// camera changed. `list_view` is the list's own view (the base of a plane pan/zoom).
    pub fn navigate(
        &mut self,
        ui: &egui::Ui,
        nav: &mut Navigation<'_>,
        list_view: &View,
        primary: bool,
    ) -> bool {
        let r = &self.response;
        let delta = r.drag_delta();
        let prim = primary && r.dragged_by(egui::PointerButton::Primary);
        let pan = r.dragged_by(egui::PointerButton::Secondary)
            || r.dragged_by(egui::PointerButton::Middle);
        let (scroll, pinch) = if r.hovered() {
            ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()))
        } else {
            (0.0, 1.0)
        };
        let zoom = (scroll as f64 * 0.003).exp() * pinch as f64;
        let mut changed = false;
        match nav {
            Navigation::Orbit(cam) => {
                if prim && delta != egui::Vec2::ZERO {
                    cam.yaw -= delta.x as f64 * 0.01;
                    cam.pitch = (cam.pitch + delta.y as f64 * 0.01).clamp(-1.55, 1.55);
                    changed = true;
                }
                if pan && delta != egui::Vec2::ZERO {
                    let proj = self.projector_for(&View::Camera(orbit_camera(cam)));
                    let shift = proj.unproject_delta(delta, cam.distance, false);
                    let t = DVec3::from_array(cam.target) - shift;
                    if t.is_finite() {
                        cam.target = t.to_array();
                        changed = true;
                    }
                }
                if zoom != 1.0 && zoom.is_finite() {
                    cam.distance = (cam.distance / zoom).clamp(0.05, 100.0);
                    changed = true;
                }
            }
            Navigation::Plane(p) => {
                if (prim || pan) && delta != egui::Vec2::ZERO {
                    // Pixels to world units: the scale of the current plane mapping.
                    if let ViewMapper::Plane { scale, .. } =
                        self.projector_for(&p.apply(list_view)).mapper
                    {
                        p.pan -= DVec2::new(delta.x as f64, -delta.y as f64) / scale;
                        changed = true;
                    }
                }
                if zoom != 1.0 && zoom.is_finite() {
                    p.zoom = (p.zoom * zoom).clamp(0.05, 200.0);
                    changed = true;
                }
            }
            Navigation::Fixed => {}
        }
        changed
    }

    /// Draws with `view` instead of the list's own view.
    pub fn set_view(&mut self, view: View) {
        self.view_override = Some(view);
    }

    /// Step 3: paints `list` (with the view of [`DlInteraction::set_view`] if given) and
    /// returns where world points were drawn.
    pub fn paint(&self, ui: &egui::Ui, list: &DisplayList) -> ScreenProjector {
        let (opts, mut flags) = self.flags();
        let view = self.view_override.as_ref().unwrap_or(&list.view);
        let gpu = self
            .view
            .gpu
            .filter(|_| matches!(view, View::Camera(_)) && self.view.margin == 0.0);
        if gpu.is_some() {
            flags.meshes = false;
            flags.solid_lines = false;
        }
        let owned;
        let list = if *view != list.view {
            let mut l = list.clone();
            l.view = view.clone();
            owned = l;
            &owned
        } else {
            list
        };
        let frame = Frame::build_with(list, &opts, &flags);
        let painter = ui.painter_at(self.rect);
        painter.rect_filled(self.rect, 4.0, color32(list.background));
        if let (Some(gpu), ViewMapper::Camera(proj)) = (gpu, &frame.mapper) {
            super::gpu::paint(&painter, self.rect, self.view.id.value(), list, proj, gpu);
        }
        paint_frame(&painter, &frame, self.rect.min.to_vec2());
        ScreenProjector {
            mapper: frame.mapper,
            offset: self.rect.min.to_vec2(),
        }
    }
}

/// Paints a projected frame with egui's painter, its pixel (0, 0) at `offset`.
pub fn paint_frame(painter: &egui::Painter, frame: &Frame, offset: egui::Vec2) {
    let mut mesh = egui::Mesh::default();
    let flush = |mesh: &mut egui::Mesh| {
        if !mesh.is_empty() {
            painter.add(egui::Shape::mesh(std::mem::take(mesh)));
        }
    };
    for prim in &frame.prims {
        match prim {
            Prim::Triangle { p, color } => {
                let c = color32(*color);
                let base = mesh.vertices.len() as u32;
                for q in p {
                    mesh.colored_vertex(to_pos(*q, offset), c);
                }
                mesh.add_triangle(base, base + 1, base + 2);
                continue;
            }
            _ => flush(&mut mesh),
        }
        match prim {
            Prim::Triangle { .. } => {}
            Prim::Polyline {
                points,
                width,
                color,
                closed,
                dashed,
            } => {
                let pts: Vec<Pos2> = points.iter().map(|q| to_pos(*q, offset)).collect();
                let stroke = Stroke::new(*width, color32(*color));
                if *dashed {
                    let mut pts = pts;
                    if *closed && let Some(first) = pts.first().copied() {
                        pts.push(first);
                    }
                    let w = width.max(1.0);
                    painter.extend(egui::Shape::dashed_line(&pts, stroke, 4.0 * w, 3.0 * w));
                } else if *closed {
                    painter.add(egui::Shape::closed_line(pts, stroke));
                } else if pts.len() == 2 {
                    painter.line_segment([pts[0], pts[1]], stroke);
                } else {
                    painter.add(egui::Shape::line(pts, stroke));
                }
            }
            Prim::Disc {
                centre,
                radius,
                fill,
                outline,
                marker,
            } => {
                let c = to_pos(*centre, offset);
                let r = *radius;
                match marker {
                    Marker::Disc => {
                        painter.circle(c, r, color32(*fill), Stroke::new(1.0, color32(*outline)));
                    }
                    Marker::Square => {
                        let rect = egui::Rect::from_center_size(c, egui::vec2(2.0 * r, 2.0 * r));
                        painter.rect(
                            rect,
                            0.0,
                            color32(*fill),
                            Stroke::new(1.0, color32(*outline)),
                            egui::StrokeKind::Middle,
                        );
                    }
                    Marker::Ring => {
                        painter.circle(c, r, color32(*outline), Stroke::new(2.0, color32(*fill)));
                    }
                    Marker::Cross => {
                        let s = Stroke::new(2.0, color32(*fill));
                        painter.line_segment([c + egui::vec2(-r, -r), c + egui::vec2(r, r)], s);
                        painter.line_segment([c + egui::vec2(-r, r), c + egui::vec2(r, -r)], s);
                    }
                }
            }
            Prim::Text {
                color,
                text,
                anchor,
                size,
                align,
                ..
            } => {
                let a = if *align <= 0.25 {
                    egui::Align::Min
                } else if *align >= 0.75 {
                    egui::Align::Max
                } else {
                    egui::Align::Center
                };
                // The anchor's y is the baseline: place the bottom of the text a little below.
                let pos = to_pos(*anchor, offset) + egui::vec2(0.0, 0.25 * size);
                let galley = painter.layout_no_wrap(
                    text.clone(),
                    egui::FontId::proportional(size * 1.1),
                    color32(*color),
                );
                let rect = egui::Align2([a, egui::Align::Max]).anchor_size(pos, galley.size());
                // egui's text metrics differ a little from the frame's: keep the text inside
                // the view here too (the frame already moved the anchor inside).
                let clip = painter.clip_rect().shrink(2.0);
                let dx = if rect.right() > clip.right() {
                    (clip.right() - rect.right()).max(clip.left() - rect.left())
                } else {
                    (clip.left() - rect.left()).max(0.0)
                };
                let at = rect.min + egui::vec2(dx, 0.0);
                // The halo of the background colour that the raster and SVG back ends draw
                // (a stroke of the letters): here the galley in the background colour at
                // eight offsets of about half the halo's width.
                let bg = color32(blossom_render::raster::halo_color(*color, frame.background));
                let r = 0.5 * blossom_render::raster::TEXT_HALO;
                for k in 0..8 {
                    let a = k as f32 * std::f32::consts::FRAC_PI_4;
                    painter.galley_with_override_text_color(
                        at + r * egui::vec2(a.cos(), a.sin()),
                        galley.clone(),
                        bg,
                    );
                }
                painter.galley(at, galley, color32(*color));
            }
        }
    }
    flush(&mut mesh);
}

#[cfg(test)]
mod tests {
    use super::*;
    use blossom_render::camera::Camera;
    use blossom_render::display_list::Shading;

    /// A handle under a surface does not steal the drag from a visible one next to it, and is
    /// still taken when it is the only one near the pointer.
    #[test]
    fn picking_prefers_handles_in_front_of_the_surface() {
        let cam = Camera::orbit(DVec3::ZERO, 6.0, 30.0, 75.0, 40.0);
        let mut list = DisplayList::with_camera(cam);
        list.push(Item::Mesh {
            positions: vec![
                DVec3::new(-2.0, -2.0, 0.0),
                DVec3::new(2.0, -2.0, 0.0),
                DVec3::new(2.0, 2.0, 0.0),
                DVec3::new(-2.0, 2.0, 0.0),
            ],
            normals: None,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            color: Color::BLUE,
            shading: Shading::Lambert,
        });
        let proj = ScreenProjector {
            mapper: ViewMapper::new(&View::Camera(cam), DVec2::ZERO, DVec2::new(400.0, 400.0)),
            offset: egui::Vec2::ZERO,
        };
        let occ = Occluders::from_list(list);
        let hidden = DVec3::new(0.0, 0.0, -0.4);
        let visible = DVec3::new(0.04, 0.0, 0.1);
        let (qh, _) = proj.project(hidden).unwrap();
        let (qv, _) = proj.project(visible).unwrap();
        let apart = qh.distance(qv);
        assert!(apart > 1.0 && apart < 9.0, "{apart}");
        let pts = [hidden, visible];
        // The pointer right on the hidden one: the plain pick takes it, the visible pick
        // takes the handle in front.
        assert_eq!(proj.pick(&pts, qh, 10.0), Some(0));
        assert_eq!(proj.pick_visible(&pts, qh, 10.0, &occ), Some(1));
        // Alone near the pointer, the hidden handle is still taken (it is drawn on top).
        assert_eq!(proj.pick_visible(&pts[..1], qh, 10.0, &occ), Some(0));
        // Without surfaces nothing is hidden.
        assert_eq!(
            proj.pick_visible(&pts, qh, 10.0, &Occluders::default()),
            Some(0)
        );
    }
}
