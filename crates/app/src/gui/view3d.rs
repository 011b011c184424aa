//! The 3-D view of the composition and FFD workspaces: the editor builds a
//! [`DisplayList`] of what it shows ([`EditorApp::view3d_list`] — the same list that File ▸
//! Export PNG/SVG renders with tiny-skia) and draws it through the [`super::dl_view`] widget:
//! surfaces as shaded triangle meshes (Lambert, zebra or isophote), isoparametric lines,
//! control nets with draggable handles, composed curves as thick lines, the teaching overlay.
//!
//! Depth: the widget's painter path sorts triangles, line segments and points together by
//! depth (exact for one non-self-intersecting surface, approximate where objects
//! interpenetrate).
//!
//! Handles are dragged in the plane facing the camera, with Shift along the view direction.
//!
//! A surface that maps into R² (Lasser's "2D solid": control points with two coordinates) is
//! shown in a 2D view instead ([`EditorApp::planar_view`]): the plane fitted to the surface,
//! panned by a primary or secondary drag and zoomed by the wheel; export draws the same.

use super::dl_view::{self, DlView, Navigation, PlaneNav, ScreenProjector, from_color32};
use super::{EditorApp, Selection};
use crate::document::{OrbitCamera, SurfaceShading, Workspace};
use crate::format::{Num, ObjectJson};
use blossom::glam::{DVec2, DVec3};
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement, Shading, View};
use eframe::egui::{self, Rect};

/// Interaction state of the 3-D view.
#[derive(Debug, Default)]
pub struct ViewState {
    dragging: Option<Handle>,
    /// Pan and zoom of the 2D view of a planar surface.
    plane_nav: PlaneNav,
    /// The 2D view's rectangle when the drag of a control point began: kept until it ends,
    /// so that a point dragged past the edge does not rescale the view under the pointer.
    plane_frozen: Option<View>,
}

/// A draggable 3-D control point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Handle {
    Surface(usize, usize),
    Lattice(usize, usize),
}

/// The control points of a tensor or B-spline net with its "degree" per direction (points
/// per direction − 1, which is what [`net_edges`] needs).
fn tensor_points(obj: &ObjectJson) -> Option<(Vec<usize>, Vec<DVec3>)> {
    let (dims, rows) = match obj {
        ObjectJson::Tensor(t) => (t.degree.clone(), &t.points),
        ObjectJson::Bspline(b) => (
            b.knots
                .iter()
                .zip(&b.degree)
                .map(|(k, p)| k.len().checked_sub(p + 2))
                .collect::<Option<Vec<usize>>>()?,
            &b.points,
        ),
        ObjectJson::Triangle(_) => return None,
    };
    if dims.iter().map(|d| d + 1).product::<usize>() != rows.len() {
        return None;
    }
    let pts = rows
        .iter()
        .map(|r| {
            let c = |k: usize| r.get(k).map_or(0.0, Num::to_f64);
            DVec3::new(c(0), c(1), c(2))
        })
        .collect();
    Some((dims, pts))
}

/// Line segments of a TP control net (neighbours along each direction).
fn net_edges(degree: &[usize]) -> Vec<(usize, usize)> {
    let dims: Vec<usize> = degree.iter().map(|d| d + 1).collect();
    let total: usize = dims.iter().product();
    let mut strides = vec![1; dims.len()];
    for d in (0..dims.len().saturating_sub(1)).rev() {
        strides[d] = strides[d + 1] * dims[d + 1];
    }
    let mut edges = Vec::new();
    for f in 0..total {
        for d in 0..dims.len() {
            let idx = (f / strides[d]) % dims[d];
            if idx + 1 < dims[d] {
                edges.push((f, f + strides[d]));
            }
        }
    }
    edges
}

/// Handle colour (yellow).
const HANDLE: Color = Color::rgb(250, 210, 90);

impl EditorApp {
    /// The display-list shading of the view setting.
    pub fn surface_shading(&self) -> Shading {
        match self.doc.view.shading {
            SurfaceShading::Lambert => Shading::Lambert,
            SurfaceShading::Zebra => Shading::Zebra { stripes: 12 },
            SurfaceShading::Isophote => Shading::Isophote { bands: 10 },
        }
    }

    /// The 2D view of the composition workspace when every surface maps into R² (control
    /// points with two coordinates, Lasser's "2D solid"): the rectangle around the surfaces
    /// and their control points with a 6 % margin, before pan and zoom (while a control point
    /// is dragged, the rectangle of the drag's start). `None` for a 3-D scene.
    pub fn planar_view(&self) -> Option<View> {
        let fresh = self.planar_bounds()?;
        Some(match (&self.view3d.plane_frozen, self.view3d.dragging) {
            (Some(v), Some(_)) => v.clone(),
            _ => fresh,
        })
    }

    /// [`Self::planar_view`] from the current geometry.
    fn planar_bounds(&self) -> Option<View> {
        if self.doc.view.workspace != Workspace::Composition || self.doc.surfaces.is_empty() {
            return None;
        }
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for (i, m) in self.derived.meshes.iter().enumerate() {
            let ctl = self.doc.surface_control(i)?;
            if ctl.points.first().is_none_or(|r| r.len() != 2) {
                return None;
            }
            let pts = ctl
                .points
                .iter()
                .map(|r| DVec2::new(r[0].to_f64(), r[1].to_f64()))
                .chain(m.points.iter().map(|p| p.truncate()));
            for p in pts {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return None;
        }
        let pad = (hi - lo).max_element().max(1e-9) * 0.06;
        Some(View::Plane {
            min: lo - DVec2::splat(pad),
            max: hi + DVec2::splat(pad),
        })
    }

    /// The view the 3-D panel draws: the 2D view (panned and zoomed) of a planar surface, else
    /// the document's orbit camera.
    fn panel_view(&self) -> View {
        match self.planar_view() {
            Some(v) => self.view3d.plane_nav.apply(&v),
            None => View::Camera(dl_view::orbit_camera(&self.doc.view.camera)),
        }
    }

    /// The draggable control points of the 3-D view.
    fn handles(&self) -> Vec<(Handle, DVec3)> {
        let mut handles: Vec<(Handle, DVec3)> = Vec::new();
        if !self.doc.view.show_nets {
            return handles;
        }
        if self.doc.view.workspace == Workspace::Ffd {
            for (v, vol) in self.doc.volumes.iter().enumerate() {
                if let Some((_, pts)) = tensor_points(&vol.lattice) {
                    handles.extend(
                        pts.into_iter()
                            .enumerate()
                            .map(|(k, p)| (Handle::Lattice(v, k), p)),
                    );
                }
            }
        } else {
            for (s, surf) in self.doc.surfaces.iter().enumerate() {
                if let Some((_, pts)) = tensor_points(&surf.object) {
                    handles.extend(
                        pts.into_iter()
                            .enumerate()
                            .map(|(k, p)| (Handle::Surface(s, k), p)),
                    );
                }
            }
        }
        handles
    }

    /// The display list of the 3-D view as it is now (camera of the document, theme colours
    /// of `visuals`): what the window draws and what Export PNG/SVG renders. The derived results must
    /// be up to date ([`super::Derived::update`]).
    pub fn view3d_list(&self, visuals: &egui::Visuals) -> DisplayList {
        let ffd = self.doc.view.workspace == Workspace::Ffd;
        let mut l = DisplayList::with_camera(dl_view::orbit_camera(&self.doc.view.camera));
        let planar = self.planar_view().is_some();
        l.view = self.panel_view();
        l.background = from_color32(visuals.extreme_bg_color);
        let text = from_color32(visuals.text_color());
        let shading = self.surface_shading();
        let mesh_items = |l: &mut DisplayList, m: &super::compute::Mesh, c: Color, iso: bool| {
            let g = m.grid;
            if g == 0 || m.points.len() != (g + 1) * (g + 1) {
                return;
            }
            l.grid_mesh(m.points.clone(), Some(m.normals.clone()), g, c, shading);
            if iso {
                let n = g + 1;
                let step = (g / 8).max(1);
                for i in (0..n).step_by(step) {
                    let row: Vec<DVec3> = (0..n).map(|j| m.points[i * n + j]).collect();
                    let col: Vec<DVec3> = (0..n).map(|j| m.points[j * n + i]).collect();
                    l.polyline(&row, 0.7, Color::rgba(0, 0, 0, 70));
                    l.polyline(&col, 0.7, Color::rgba(0, 0, 0, 70));
                }
            }
        };
        if ffd {
            for (v, vol) in self.doc.volumes.iter().enumerate() {
                let [r, g, b] = vol.color.unwrap_or([200, 170, 120]);
                if let Some(d) = self.derived.deformed.get(v) {
                    let meshes = if self.show_approx_ffd {
                        &d.approx
                    } else {
                        &d.exact
                    };
                    for m in meshes {
                        mesh_items(&mut l, m, Color::rgb(r, g, b), false);
                    }
                }
            }
        } else {
            for (s, surf) in self.doc.surfaces.iter().enumerate() {
                let [r, g, b] = surf.color.unwrap_or([110, 160, 210]);
                if let Some(m) = self.derived.meshes.get(s) {
                    mesh_items(&mut l, m, Color::rgb(r, g, b), true);
                }
            }
            // Composed curves: exact, from blossom::compose.
            for (i, c) in self.doc.curves.iter().enumerate() {
                let col = from_color32(super::domain::curve_color(c, i));
                let Some(Ok(k)) = self.derived.curves.get(i) else {
                    continue;
                };
                let w = if self.active_curve == Some(i) {
                    4.0
                } else {
                    3.0
                };
                l.polyline(&k.samples, w, col);
                for b in &k.breakpoints {
                    l.point(b.point, 3.5, text);
                    l.push(Item::Label {
                        pos: b.point,
                        text: format!("C{}", b.continuity),
                        size: 11.0,
                        color: text,
                        placement: LabelPlacement {
                            offset: (6.0, 14.0),
                            align: 0.0,
                        },
                    });
                }
                if self.doc.view.show_composed_nets {
                    l.dashed(&k.points, 1.0, col.with_alpha(200));
                    for p in &k.points {
                        l.point(*p, 2.5, col);
                    }
                }
            }
        }
        // Control nets and handles.
        if self.doc.view.show_nets {
            let net_col = text.with_alpha(140);
            let objects: Vec<&ObjectJson> = if ffd {
                self.doc.volumes.iter().map(|v| &v.lattice).collect()
            } else {
                self.doc.surfaces.iter().map(|s| &s.object).collect()
            };
            for obj in objects {
                if let Some((deg, pts)) = tensor_points(obj) {
                    for (a, b) in net_edges(&deg) {
                        l.polyline(&[pts[a], pts[b]], 1.0, net_col);
                    }
                }
            }
            for (h, p) in self.handles() {
                let selected = matches!(
                    (h, self.selection),
                    (Handle::Surface(s, k), Some(Selection::SurfacePoint { surface, point }))
                        if s == surface && k == point
                ) || self.view3d.dragging == Some(h);
                if selected {
                    l.point(p, 7.0, text);
                }
                l.point(p, 4.0, HANDLE);
                if self.doc.view.show_labels
                    && let Handle::Surface(s, k) = h
                    && let Some((deg, _)) = self
                        .doc
                        .surfaces
                        .get(s)
                        .and_then(|x| tensor_points(&x.object))
                    && deg.len() == 2
                {
                    let m = deg[1] + 1;
                    l.push(Item::Label {
                        pos: p,
                        text: format!("b{}{}", k / m, k % m),
                        size: 11.0,
                        color: text,
                        placement: LabelPlacement::default(),
                    });
                }
            }
        }
        // Teaching overlay: auxiliary points of the selected stage.
        self.teaching_items(&mut l);
        crate::picture::marks::items(&mut l, &self.doc.view.marks, false);
        // Axes (x and y only in the 2D view).
        for (axis, col, name) in [
            (DVec3::X, Color::rgb(220, 80, 80), "x"),
            (DVec3::Y, Color::rgb(80, 200, 80), "y"),
            (DVec3::Z, Color::rgb(90, 130, 240), "z"),
        ]
        .into_iter()
        .take(if planar { 2 } else { 3 })
        {
            l.polyline(&[DVec3::ZERO, axis * 0.2], 1.5, col);
            l.push(Item::Label {
                pos: axis * 0.2,
                text: name.into(),
                size: 11.0,
                color: col,
                placement: LabelPlacement {
                    offset: (2.0, -2.0),
                    align: 0.0,
                },
            });
        }
        l.title = (!self.doc.title.is_empty()).then(|| self.doc.title.clone());
        l.caption = (!self.doc.caption.is_empty()).then(|| self.doc.caption.clone());
        l
    }

    pub(super) fn view_3d(&mut self, ui: &mut egui::Ui, rect: Rect) {
        self.view_rect = Some(rect);
        let mut it = DlView::new("view3d")
            .label("3-D view")
            .points_on_top(true)
            .gpu(self.gpu)
            .interact(ui, rect);
        let plane = self.planar_view();
        let cam_view = self.panel_view();
        let before: ScreenProjector = it.projector_for(&cam_view);
        let handles = self.handles();

        // --- interaction: drag a handle, else orbit (primary) / pan (secondary); wheel zooms.
        let resp = it.response.clone();
        let press = ui.input(|i| i.pointer.press_origin());
        if resp.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = press
        {
            let pts: Vec<DVec3> = handles.iter().map(|h| h.1).collect();
            let best = before.pick(&pts, pos, 10.0).map(|k| handles[k].0);
            self.view3d.plane_frozen = plane.clone();
            self.view3d.dragging = best;
            if let Some(h) = best {
                self.history.begin(&self.doc);
                if let Handle::Surface(surface, point) = h {
                    self.selection = Some(Selection::SurfacePoint { surface, point });
                }
            }
        }
        if resp.dragged_by(egui::PointerButton::Primary)
            && let Some(h) = self.view3d.dragging
        {
            let depth = ui.input(|i| i.modifiers.shift);
            let p = handles.iter().find(|(k, _)| *k == h).map(|x| x.1);
            if let Some(p) = p
                && let Some((_, z)) = before.project(p)
            {
                let q = p + before.unproject_delta(resp.drag_delta(), z, depth);
                self.move_handle(h, q);
            }
        }
        let orbit = self.view3d.dragging.is_none();
        match &plane {
            Some(base) => {
                let mut nav = Navigation::Plane(&mut self.view3d.plane_nav);
                it.navigate(ui, &mut nav, base, orbit);
            }
            None => {
                let list_view = cam_view.clone();
                let mut nav = Navigation::Orbit(&mut self.doc.view.camera);
                it.navigate(ui, &mut nav, &list_view, orbit);
            }
        }
        if resp.drag_stopped() && self.view3d.dragging.take().is_some() {
            self.view3d.plane_frozen = None;
            self.history.commit(&self.doc);
        }
        if self.view3d.dragging.is_some() {
            // The derived results must see the moved point before the list is built.
            self.derived.update(&self.doc);
        }

        // --- drawing
        let visuals = ui.visuals().clone();
        let mut list = self.view3d_list(&visuals);
        list.title = None;
        list.caption = None;
        it.paint(ui, &list);
        let ffd = self.doc.view.workspace == Workspace::Ffd;
        let painter = ui.painter_at(rect);
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            if ffd {
                "FFD — drag lattice points · drag: orbit · right-drag: pan · wheel: zoom"
            } else if plane.is_some() {
                "Surface in R² (2-D view) — drag points · drag: pan · wheel: zoom"
            } else {
                "Surface — drag points (Shift: depth) · drag: orbit · right-drag: pan · wheel: zoom"
            },
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
        self.view_bar(ui, rect, true);
    }

    /// The bar under a 3-D view: camera presets (each frames what the view shows, see
    /// [`EditorApp::frame_view`]) and, with `shading`, the surface shading.
    pub(super) fn view_bar(&mut self, ui: &mut egui::Ui, rect: Rect, shading: bool) {
        let bar = Rect::from_min_size(
            rect.left_bottom() + egui::vec2(8.0, -30.0),
            egui::vec2(rect.width() - 16.0, 24.0),
        );
        let home = OrbitCamera::default();
        let mut preset: Option<(f64, f64)> = None;
        ui.scope_builder(egui::UiBuilder::new().max_rect(bar), |ui| {
            ui.horizontal(|ui| {
                let half_pi = std::f64::consts::FRAC_PI_2;
                for (name, yaw, pitch, tip) in [
                    (
                        "Reset",
                        home.yaw,
                        home.pitch,
                        "the initial view, framing the whole scene",
                    ),
                    ("Top", -half_pi, 1.55, "from above"),
                    ("Front", -half_pi, 0.0, "from the front (−y)"),
                    ("Side", 0.0, 0.0, "from the side (+x)"),
                    ("Iso", home.yaw, home.pitch, "isometric-like view"),
                ] {
                    if ui.small_button(name).on_hover_text(tip).clicked() {
                        preset = Some((yaw, pitch));
                    }
                }
                if shading {
                    ui.separator();
                    let sh = &mut self.doc.view.shading;
                    ui.selectable_value(sh, SurfaceShading::Lambert, "Shaded");
                    ui.selectable_value(sh, SurfaceShading::Zebra, "Zebra")
                        .on_hover_text("reflection lines: they break at a crease");
                    ui.selectable_value(sh, SurfaceShading::Isophote, "Isophotes")
                        .on_hover_text("bands of equal light intensity");
                }
            });
        });
        if let Some((yaw, pitch)) = preset {
            self.view3d.plane_nav = PlaneNav::default();
            self.frame_view(yaw, pitch);
        }
    }

    /// The display list of the current workspace's 3-D view, in the light theme (for framing).
    fn workspace_view3d_list(&mut self) -> DisplayList {
        if self.doc.view.workspace == Workspace::Triangles {
            self.tri_view3d_list(&egui::Visuals::light())
        } else {
            self.derived.update(&self.doc);
            self.view3d_list(&egui::Visuals::light())
        }
    }

    /// Whether the document's camera shows what the current 3-D view holds: the eye outside
    /// its bounding box, the box's centre inside the field of view, and the bounding sphere no
    /// wider than 1.5 × the field of view (the sphere is conservative: a camera that frames the
    /// box's content well often cuts into its sphere).
    pub fn camera_shows_everything(&mut self) -> bool {
        let list = self.workspace_view3d_list();
        let Some((lo, hi)) = list
            .bounds()
            .filter(|(l, h)| l.is_finite() && h.is_finite())
        else {
            return true;
        };
        let cam = dl_view::orbit_camera(&self.doc.view.camera);
        let inside = (cam.eye.cmpge(lo) & cam.eye.cmple(hi)).all();
        let (c, r) = ((lo + hi) * 0.5, 0.5 * (hi - lo).length());
        let to_c = c - cam.eye;
        let d = to_c.length();
        let axis = (cam.target - cam.eye).normalize_or_zero();
        let half = 0.5 * dl_view::FOV_DEG.to_radians();
        !inside
            && d > 0.0
            && to_c.angle_between(axis) <= half
            && (r / d).min(1.0).asin() <= 1.5 * half
    }

    /// [`EditorApp::frame_view`] from the camera's own direction when
    /// [`EditorApp::camera_shows_everything`] is false.
    pub fn frame_view_if_needed(&mut self) {
        if self.planar_view().is_none() && !self.camera_shows_everything() {
            let (yaw, pitch) = (self.doc.view.camera.yaw, self.doc.view.camera.pitch);
            self.frame_view(yaw, pitch);
        }
    }

    /// Points the 3-D camera of the current workspace from (`yaw`, `pitch`) at the centre of
    /// the bounding box of what its view shows, from the distance at which the bounding
    /// sphere fits the field of view with a 10 % margin: the eye is never inside the model.
    pub fn frame_view(&mut self, yaw: f64, pitch: f64) {
        let list = self.workspace_view3d_list();
        let cam = &mut self.doc.view.camera;
        cam.yaw = yaw;
        cam.pitch = pitch;
        if let Some((lo, hi)) = list.bounds()
            && lo.is_finite()
            && hi.is_finite()
        {
            let radius = (0.5 * (hi - lo).length()).max(1e-6);
            cam.target = ((lo + hi) * 0.5).to_array();
            cam.distance = 1.1 * radius / (0.5 * dl_view::FOV_DEG.to_radians()).sin();
        }
    }

    fn move_handle(&mut self, h: Handle, p: DVec3) {
        match h {
            Handle::Surface(s, k) => {
                self.doc.set_surface_point(s, k, p);
            }
            Handle::Lattice(v, k) => {
                if let Some(vol) = self.doc.volumes.get_mut(v)
                    && let ObjectJson::Tensor(t) = &mut vol.lattice
                    && let Some(row) = t.points.get_mut(k)
                {
                    *row = vec![Num::Float(p.x), Num::Float(p.y), Num::Float(p.z)];
                }
            }
        }
    }
}
