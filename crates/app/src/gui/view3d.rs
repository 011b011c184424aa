//! The 3-D view of the composition and FFD workspaces: the picture is
//! [`crate::picture::editor::view3d`] (the list File ▸ Export and `blossom render --workspace`
//! write) with this view's interaction overlay on top (the selected or dragged point ringed),
//! drawn through the [`super::dl_view`] widget: surfaces as shaded triangle meshes (Lambert,
//! zebra or isophote), isoparametric lines, control nets with draggable handles, composed
//! curves as thick lines, the teaching overlay.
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

use super::dl_view::{self, DlView, Navigation, PlaneNav, ScreenProjector};
use super::{EditorApp, Selection};
use crate::document::{OrbitCamera, SurfaceShading, Workspace};
use crate::format::{Num, ObjectJson};
use crate::picture::editor;
use blossom::glam::DVec3;
use blossom_render::display_list::{Color, DisplayList, View};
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
    /// The surfaces painted last frame: a handle behind them yields to a visible one.
    occluders: dl_view::Occluders,
}

/// A draggable 3-D control point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Handle {
    Surface(usize, usize),
    Lattice(usize, usize),
}

impl EditorApp {
    /// The 2D view of the composition workspace when every surface maps into R²
    /// ([`editor::planar_view`]); while a control point is dragged, the rectangle of the
    /// drag's start. `None` for a 3-D scene.
    pub fn planar_view(&self) -> Option<View> {
        let fresh = editor::planar_view(&self.doc, &self.derived)?;
        Some(match (&self.view3d.plane_frozen, self.view3d.dragging) {
            (Some(v), Some(_)) => v.clone(),
            _ => fresh,
        })
    }

    /// The view the 3-D panel draws: the 2D view (panned and zoomed) of a planar surface, else
    /// the document's orbit camera.
    fn panel_view(&self) -> View {
        self.plane_view_3d()
            .unwrap_or_else(|| View::Camera(editor::orbit_camera(&self.doc.view.camera)))
    }

    /// The 2D view of a planar surface with its pan and zoom (`None` for a 3-D scene).
    pub(super) fn plane_view_3d(&self) -> Option<View> {
        self.planar_view().map(|v| self.view3d.plane_nav.apply(&v))
    }

    /// The draggable control points of the 3-D view (the points of
    /// [`editor::view3d_nets`], drawn while the nets are shown).
    fn handles(&self) -> Vec<(Handle, DVec3)> {
        if !self.doc.view.show_nets {
            return Vec::new();
        }
        let ffd = self.doc.view.workspace == Workspace::Ffd;
        let mut handles = Vec::new();
        for (o, obj) in editor::view3d_nets(&self.doc).into_iter().enumerate() {
            if let Some((_, pts)) = editor::tensor_points(obj) {
                handles.extend(pts.into_iter().enumerate().map(|(k, p)| {
                    let h = if ffd {
                        Handle::Lattice(o, k)
                    } else {
                        Handle::Surface(o, k)
                    };
                    (h, p)
                }));
            }
        }
        handles
    }

    /// The display list of the 3-D view as it is now ([`editor::view3d`] with this editor's
    /// view state, colours of `visuals`): what the window draws under the interaction
    /// overlay and what File ▸ Export renders. The derived results must be up to date
    /// ([`crate::picture::derived::Derived::update`]).
    pub fn view3d_list(&self, visuals: &egui::Visuals) -> DisplayList {
        editor::view3d(&self.doc, &self.derived, &self.editor_view(visuals))
    }

    /// The interaction overlay of the 3-D view: the selected or dragged control point ringed.
    fn view3d_overlay(&self, l: &mut DisplayList, text: Color) {
        for (h, p) in self.handles() {
            let selected = matches!(
                (h, self.selection),
                (Handle::Surface(s, k), Some(Selection::SurfacePoint { surface, point }))
                    if s == surface && k == point
            ) || self.view3d.dragging == Some(h);
            if selected {
                l.point(p, 7.0, text);
                l.point(p, 4.0, editor::HANDLE);
            }
        }
    }

    /// Draws the scene's own picture ([`editor::stand_in`]) into `rect` where the workspace
    /// has nothing of the document to show, with a line saying what it is; `false` (nothing
    /// drawn) where the workspace has its own picture.
    pub(super) fn stand_in_view(
        &mut self,
        ui: &mut egui::Ui,
        rect: Rect,
        name: &'static str,
    ) -> bool {
        let Some(mut list) = editor::stand_in(&self.doc) else {
            return false;
        };
        list.title = None;
        list.caption = None;
        self.record_painted(name, &list);
        DlView::new("stand_in")
            .label("scene picture")
            .show(ui, rect, &list, Navigation::Fixed);
        ui.painter_at(rect).text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            "The scene's own picture (as blossom render draws it) — nothing here to edit in this workspace",
            egui::FontId::proportional(12.0),
            ui.visuals().text_color(),
        );
        true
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
            let best = before
                .pick_visible(&pts, pos, 10.0, &self.view3d.occluders)
                .map(|k| handles[k].0);
            self.view3d.plane_frozen = plane.clone();
            self.view3d.dragging = best;
            if let Some(h) = best {
                self.begin_gesture("move the control point");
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
            self.end_gesture();
        }
        if self.view3d.dragging.is_some() {
            // The derived results must see the moved point before the list is built.
            self.update_derived();
        }

        // --- drawing. Without the GPU every triangle is shaded and depth-sorted on the CPU:
        // not in a pass that is drawn again at once. (With it, the pass reuses the vertex
        // stream, and leaving the view out costs its text layouts instead.)
        if self.gpu.is_none() && self.redrawn_at_once(ui.ctx()) {
            return;
        }
        let visuals = ui.visuals().clone();
        let mut list = self.view3d_list(&visuals);
        list.title = None;
        list.caption = None;
        self.record_painted("3d", &list);
        self.view3d_overlay(&mut list, dl_view::from_color32(visuals.text_color()));
        it.paint(ui, &list);
        self.view3d.occluders = dl_view::Occluders::from_list(list);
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
            self.update_derived();
            self.view3d_list(&egui::Visuals::light())
        }
    }

    /// Whether the document's camera shows what the current 3-D view holds
    /// ([`editor::camera_shows`]).
    pub fn camera_shows_everything(&mut self) -> bool {
        let list = self.workspace_view3d_list();
        editor::camera_shows(&list, &self.doc.view.camera)
    }

    /// [`EditorApp::frame_view`] from the camera's own direction when
    /// [`EditorApp::camera_shows_everything`] is false.
    pub fn frame_view_if_needed(&mut self) {
        self.update_derived();
        if self.planar_view().is_none() && !self.camera_shows_everything() {
            let (yaw, pitch) = (self.doc.view.camera.yaw, self.doc.view.camera.pitch);
            self.frame_view(yaw, pitch);
        }
    }

    /// Points the 3-D camera of the current workspace from (`yaw`, `pitch`) at what its view
    /// shows ([`editor::frame_camera`]).
    pub fn frame_view(&mut self, yaw: f64, pitch: f64) {
        let list = self.workspace_view3d_list();
        editor::frame_camera(&list, &mut self.doc.view.camera, yaw, pitch);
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
