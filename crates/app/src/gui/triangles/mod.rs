//! The triangles workspace: piecewise Bézier patches over a triangulation, their
//! C^r joins, the dimension of the spline space, Clough–Tocher splits and curves composed
//! onto the patches (Farin 1980; Lasser 1991, Remark 1).
//!
//! Left: the triangulation in the plane — click to add a vertex, drag to move one, Delete to
//! remove the selected one; in "Draw triangles" mode three clicks on vertices make a
//! triangle; in "Select" mode a click picks a triangle (for the Clough–Tocher split) or an
//! edge (whose Theorem 5 rows are highlighted). Right: the 3-D view of the same
//! [`crate::picture::triangles`] display list that `blossom render` draws — drag an ordinate up
//! or down and the others follow onto the C^r space with the smallest change
//! (`Projector::project_fixed`). The inspector on the left holds degree, smoothness, the
//! dimension panel, display switches, Clough–Tocher and scattered data.
//!
//! Every edit is validated as a document ([`Document::validate`]); an edit that would make it
//! invalid (overlapping triangles, a vertex on top of another, …) is refused with the message
//! in the status bar and the document stays as it was. Changing the mesh (adding, moving,
//! deleting vertices, new triangles) refits the patches: the surface before the change is
//! evaluated at the new triangles' domain points and interpolated there
//! ([`SceneTriangulation::refit_from`]; outside the old mesh the linear interpolant of the vertex
//! heights), then projected onto C^r — a polynomial of degree ≤ n is kept exactly. Raising
//! the degree is exact (degree elevation), lowering it keeps the heights at the vertices.
//! A Clough–Tocher interpolant of vertex values shows its data as 3-D handles (a value
//! handle and two tangent arrows per vertex, see [`handles`]). The exact dimension is
//! computed on a worker thread ([`worker`]). The edits themselves live in [`edit`], on the
//! borrowed document and workspace state ([`ActiveTriangulation`]), apart from the window.

mod edit;
mod handles;
mod panel;
mod worker;

use super::EditorApp;
use super::dl_view::{self, DlView, Navigation, PlaneNav};
use crate::document::{Document, SceneTriangulation};
use crate::picture::triangles::{Drawn, TriangleModel};
use blossom::glam::{DVec2, DVec3};
use blossom::triangle::dimension::DragColumn;
use blossom_render::display_list::{Color, DisplayList, View};
use eframe::egui::{self, Rect};

pub use edit::ActiveTriangulation;
pub use handles::{CtHandle, HandleKind};
pub use panel::{Example, TEST_FUNCTIONS};
pub use worker::{ReportEntry, ReportView};

/// What a click in the plane view does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Click: add a vertex; drag: move one.
    #[default]
    Vertices,
    /// Three clicks on vertices: a triangle.
    DrawTriangles,
    /// Click: select a triangle or an edge.
    Select,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Drag {
    Vertex(usize),
    CurvePoint(usize, usize),
    /// A global ordinate of the spline space.
    Ordinate(usize),
    /// A Clough–Tocher data handle (value or gradient arrow tip) of a vertex.
    Handle(handles::HandleKind, usize),
}

/// The derived data of the active triangulation, rebuilt when it changes.
#[derive(Debug)]
struct ModelCache {
    key: SceneTriangulation,
    model: Result<TriangleModel, String>,
}

/// The state of the triangles workspace.
#[derive(Debug)]
pub struct TrianglesState {
    /// The triangulation edited.
    pub active: usize,
    /// The plane view's tool.
    pub tool: Tool,
    /// The selected vertex.
    pub selected_vertex: Option<usize>,
    /// The selected triangle (the one "Split" uses).
    pub selected_triangle: Option<usize>,
    /// Vertices clicked so far for a new triangle.
    pub pending: Vec<usize>,
    /// Recompute the Delaunay triangulation after adding or deleting vertices.
    pub auto_delaunay: bool,
    /// Screen rectangle of the plane view in the last frame (for tests).
    pub plane_rect: Option<Rect>,
    /// Screen rectangle of the 3-D view in the last frame.
    pub view_rect: Option<Rect>,
    /// What the 3-D view drew in the last frame (ordinate positions for picking).
    pub drawn: Drawn,
    /// The Clough–Tocher data handles drawn in the last frame (see `handles`).
    pub handles: Vec<CtHandle>,
    /// Number of scattered points to generate.
    pub scatter_count: usize,
    /// Path field for loading points.
    pub load_path: String,
    plane: PlaneNav,
    drag: Option<Drag>,
    drag_before: Option<Document>,
    /// Pointer minus handle position on screen when a handle was grabbed.
    grab: egui::Vec2,
    model: Option<ModelCache>,
    report: worker::DimensionWorker,
    projectors: worker::ProjectorWorker,
    /// The dragged ordinate's projector column while an ordinate is dragged (set by the
    /// drag's first frame, cleared when a drag starts).
    drag_column: Option<(ReportKey, DragColumn)>,
    seed: u64,
    /// The last frame's plane projector (where world points of the plane view were drawn).
    pub plane_projector: Option<dl_view::ScreenProjector>,
    /// The last frame's 3-D projector (before this frame's camera change).
    pub view_projector: Option<dl_view::ScreenProjector>,
    /// The patches painted last frame in the 3-D view: an ordinate behind them yields to a
    /// visible one when a drag starts.
    occluders: dl_view::Occluders,
}

use worker::ReportKey;

/// The triangles workspace ([`super::workspace::WorkspaceUi`]): the plane of the active
/// triangulation beside the 3-D view of its patches, the inspector's triangles panel, and the
/// triangulation's facts in the status bar. Its state is [`TrianglesState`].
#[derive(Debug, Clone, Copy)]
pub struct TrianglesWorkspace;

impl super::workspace::WorkspaceUi for TrianglesWorkspace {
    fn name(&self) -> &'static str {
        "Triangles"
    }

    fn gestures(&self) -> &'static [(&'static str, &'static str)] {
        super::command::TRIANGLES_SHORTCUTS
    }

    fn inspector(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.triangles_inspector(ui);
    }

    fn views(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.triangles_workspace(ui);
    }

    fn status(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        for f in app.triangles_status() {
            ui.label(f);
            ui.separator();
        }
    }

    fn export_3d(&self, app: &mut EditorApp) -> (DisplayList, blossom_render::RenderOptions) {
        app.triangles_export_3d()
    }

    fn export_plane(&self, app: &mut EditorApp) -> (DisplayList, blossom_render::RenderOptions) {
        app.triangles_export_plane()
    }
}

impl Default for TrianglesState {
    fn default() -> Self {
        TrianglesState {
            active: 0,
            tool: Tool::Vertices,
            selected_vertex: None,
            selected_triangle: None,
            pending: Vec::new(),
            auto_delaunay: true,
            plane_rect: None,
            view_rect: None,
            drawn: Drawn::default(),
            handles: Vec::new(),
            scatter_count: 40,
            load_path: String::new(),
            plane: PlaneNav::default(),
            drag: None,
            drag_before: None,
            grab: egui::Vec2::ZERO,
            model: None,
            report: worker::DimensionWorker::default(),
            projectors: worker::ProjectorWorker::default(),
            drag_column: None,
            seed: 1,
            plane_projector: None,
            view_projector: None,
            occluders: dl_view::Occluders::default(),
        }
    }
}

/// The name a triangulation is shown by: its own, else "triangulation i".
pub fn display_name(i: usize, t: &SceneTriangulation) -> String {
    if t.name.is_empty() {
        format!("triangulation {i}")
    } else {
        t.name.clone()
    }
}

fn report_key(t: &SceneTriangulation) -> Option<ReportKey> {
    let tris = t.effective_triangles().ok()?;
    Some((t.points.clone(), tris, t.degree?, t.smoothness))
}

/// The surface height at p: the patches', else the Clough–Tocher interpolant's, else the
/// linear interpolant of the values; `None` outside.
fn height_at(model: &TriangleModel, t: &SceneTriangulation, p: DVec2) -> Option<f64> {
    let (tr, u) = model.mesh.locate(p)?;
    if let Some(ps) = &model.patches {
        return Some(ps[tr].eval(u));
    }
    if let Some(ct) = &model.ct {
        return ct.interp.value(p);
    }
    let v = t.values_f64()?;
    let tri = model.mesh.triangles()[tr];
    Some(u.x * v[tri[0]] + u.y * v[tri[1]] + u.z * v[tri[2]])
}

impl TrianglesState {
    /// Whether an exact dimension is being computed on a worker thread.
    pub fn report_busy(&self) -> bool {
        self.report.busy()
    }
}

impl EditorApp {
    /// The active triangulation (if any).
    pub fn tri(&self) -> Option<&SceneTriangulation> {
        self.doc.triangulations.get(self.triangles.active)
    }

    fn tri_mut(&mut self) -> Option<&mut SceneTriangulation> {
        self.doc.triangulations.get_mut(self.triangles.active)
    }

    /// Draws the triangles workspace into the central panel.
    fn triangles_workspace(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        if self.doc.triangulations.is_empty() {
            let picture =
                Rect::from_min_max(rect.min, egui::pos2(rect.right(), rect.bottom() - 70.0));
            let shown = self.stand_in_view(ui, picture, "triangles-3d");
            ui.vertical_centered(|ui| {
                ui.add_space(if shown {
                    rect.height() - 64.0
                } else {
                    rect.height() * 0.4
                });
                ui.label("No triangulation in this document.");
                if ui.button("New triangulation").clicked() {
                    self.tri_new_example(Example::Cubic);
                }
            });
            return;
        }
        if self.triangles.active >= self.doc.triangulations.len() {
            self.triangles.active = 0;
        }
        let gap = 6.0;
        let half = (rect.width() - gap) / 2.0;
        let left = Rect::from_min_size(rect.min, egui::vec2(half, rect.height()));
        let right = Rect::from_min_max(egui::pos2(left.right() + gap, rect.top()), rect.max);
        self.plane_view(ui, left);
        self.tri_view3d(ui, right);
        if self.triangles.report_busy() {
            // Look for the worker's answer (the panel may be hidden); in the browser the
            // next frame advances the computation by one slice.
            let wait = if cfg!(target_arch = "wasm32") { 0 } else { 50 };
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(wait));
        }
        ui.allocate_rect(rect, egui::Sense::hover());
    }

    /// The display list of the triangles workspace's 3-D view (patches, nets, badges, the
    /// Clough–Tocher split; [`crate::picture::triangles::draw`]) with the document's camera
    /// and the colours of `visuals`: what the window shows under its handles, and what File ▸
    /// Export writes from this workspace. Records what was drawn (the ordinates that can be
    /// picked) in `self.triangles.drawn`.
    pub fn tri_view3d_list(&mut self, visuals: &egui::Visuals) -> DisplayList {
        let t = self.tri().cloned();
        let model = self.active_triangulation().model().cloned();
        let free = if t
            .as_ref()
            .is_some_and(|t| t.display.free && t.degree.is_some())
        {
            self.active_triangulation()
                .report()
                .filter(|v| v.current)
                .and_then(|v| v.entry)
                .and_then(|e| e.free.clone())
        } else {
            None
        };
        let (list, drawn) = crate::picture::editor::triangles3d(
            &self.doc,
            t.as_ref(),
            model.as_ref(),
            free,
            dl_view::view_colors(visuals),
        );
        self.triangles.drawn = drawn;
        list
    }

    /// The display list of the triangles workspace's plane view
    /// ([`crate::picture::editor::triangles_plane`]: the triangulation, its vertices, curves and
    /// the Clough–Tocher split) in the colours of `visuals`, with the document's title and
    /// caption: what File ▸ Export writes as the workspace's domain view.
    pub fn tri_plane_export_list(&mut self, visuals: &egui::Visuals) -> DisplayList {
        let c1_edges = self
            .active_triangulation()
            .model()
            .and_then(|m| m.ct.as_ref())
            .map(|c| c.interp.c1_edges().to_vec())
            .unwrap_or_default();
        crate::picture::editor::triangles_plane(
            &self.doc,
            self.tri(),
            &c1_edges,
            dl_view::view_colors(visuals),
        )
    }

    /// The interaction overlay of the plane view: the selected triangle filled, the selected
    /// and pending vertices larger and orange.
    fn plane_overlay(&self, l: &mut DisplayList) {
        let Some(t) = self.tri() else { return };
        let verts = t.vertices();
        let tris = t.effective_triangles().unwrap_or_default();
        if let Some(s) = self.triangles.selected_triangle
            && let Some(tr) = tris.get(s)
            && tr.iter().all(|&i| i < verts.len())
        {
            l.mesh(
                tr.iter().map(|&i| verts[i].extend(0.0)).collect(),
                vec![[0, 1, 2]],
                Color::rgba(230, 140, 30, 60),
                blossom_render::Shading::Flat,
            );
        }
        for (i, p) in verts.iter().enumerate() {
            if self.triangles.selected_vertex == Some(i) || self.triangles.pending.contains(&i) {
                l.point(*p, 6.0, Color::ORANGE);
            }
        }
    }

    fn plane_view(&mut self, ui: &mut egui::Ui, rect: Rect) {
        self.triangles.plane_rect = Some(rect);
        let visuals = ui.visuals().clone();
        let mut list = self.tri_plane_export_list(&visuals);
        list.title = None;
        list.caption = None;
        self.record_painted("triangles-plane", &list);
        self.plane_overlay(&mut list);
        let mut it = DlView::new("triangles_plane")
            .label("triangulation")
            .margin(8.0)
            .interact(ui, rect);
        let nav_view = self.triangles.plane.apply(&list.view);
        let before = it.projector_for(&nav_view);
        self.triangles.plane_projector = Some(before);
        let resp = it.response.clone();
        let t = self.tri().cloned();
        let verts: Vec<DVec3> = t
            .as_ref()
            .map(|t| t.vertices().iter().map(|p| p.extend(0.0)).collect())
            .unwrap_or_default();
        let press = ui.input(|i| i.pointer.press_origin());
        if resp.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = press
        {
            let vertex = before.pick(&verts, pos, 9.0);
            let curve_pt = t.as_ref().and_then(|t| {
                (0..t.curves.len()).find_map(|c| {
                    let k: Vec<DVec3> = t.curve_points(c)?.iter().map(|p| p.extend(0.0)).collect();
                    before.pick(&k, pos, 9.0).map(|j| (c, j))
                })
            });
            self.triangles.drag = match (vertex, curve_pt, self.triangles.tool) {
                (Some(v), _, Tool::Vertices) => Some(Drag::Vertex(v)),
                (None, Some((c, j)), _) => Some(Drag::CurvePoint(c, j)),
                _ => None,
            };
            if self.triangles.drag.is_some() {
                self.begin_gesture(match self.triangles.drag {
                    Some(Drag::Vertex(_)) => "cannot move the vertex there",
                    _ => "cannot move the curve point there",
                });
                self.triangles.drag_before = Some(self.doc.clone());
                if let Some(Drag::Vertex(v)) = self.triangles.drag {
                    self.triangles.selected_vertex = Some(v);
                }
            }
        }
        if resp.dragged_by(egui::PointerButton::Primary)
            && let Some(pos) = resp.interact_pointer_pos()
            && let Some(w) = before.unproject_plane(pos)
        {
            match self.triangles.drag {
                Some(Drag::Vertex(v)) => {
                    if let Some(t) = self.tri_mut()
                        && let Some(p) = t.points.get_mut(v)
                    {
                        *p = vec![
                            crate::format::Num::Float(w.x),
                            crate::format::Num::Float(w.y),
                        ];
                    }
                    // The surface follows: refitted to the one before the drag (projected
                    // onto C^r when the drag ends); skipped while the mesh is invalid.
                    if let Some(old) = self
                        .triangles
                        .drag_before
                        .as_ref()
                        .and_then(|b| b.triangulations.get(self.triangles.active).cloned())
                        && self.doc.validate().is_ok()
                    {
                        let _ = self.active_triangulation().refit(&old);
                    }
                }
                Some(Drag::CurvePoint(c, j)) => {
                    if let Some(t) = self.tri_mut()
                        && let Some(curve) = t.curves.get_mut(c)
                        && let crate::format::ObjectJson::Tensor(tj) = &mut curve.object
                        && let Some(p) = tj.points.get_mut(j)
                    {
                        *p = vec![
                            crate::format::Num::Float(w.x),
                            crate::format::Num::Float(w.y),
                        ];
                    }
                }
                _ => {}
            }
        }
        if resp.drag_stopped()
            && let Some(d) = self.triangles.drag.take()
        {
            let before = self.triangles.drag_before.take();
            // A moved vertex changes the domains: check the mesh, refit, re-project (the
            // drag is one undo step, or the document before it comes back).
            let old = match (d, before) {
                (Drag::Vertex(_), Some(b)) => b.triangulations.get(self.triangles.active).cloned(),
                _ => None,
            };
            let ended = self.try_end_gesture(|app| match &old {
                Some(old) => app.active_triangulation().finish_vertex_move(old),
                None => Ok(()),
            });
            if let Err(e) = ended {
                self.error(e.to_string());
            }
        }
        if resp.clicked()
            && let Some(pos) = resp.interact_pointer_pos()
            && let Some(w) = before.unproject_plane(pos)
        {
            self.plane_click(&before, pos, w, &verts);
        }
        let grabbing = self.triangles.drag.is_some();
        {
            let mut nav = Navigation::Plane(&mut self.triangles.plane);
            it.navigate(ui, &mut nav, &list.view, !grabbing);
        }
        it.set_view(self.triangles.plane.apply(&list.view));
        let proj = it.paint(ui, &list);
        self.triangles.plane_projector = Some(proj);
        let hint = match self.triangles.tool {
            Tool::Vertices => {
                "Click: add a vertex · drag: move · Delete: remove selected · right-drag: pan"
            }
            Tool::DrawTriangles => "Click three vertices: a triangle",
            Tool::Select => "Click a triangle (split) or an edge (Theorem 5 rows)",
        };
        ui.painter_at(rect).text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            hint,
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
    }

    fn plane_click(
        &mut self,
        proj: &dl_view::ScreenProjector,
        pos: egui::Pos2,
        w: DVec2,
        verts: &[DVec3],
    ) {
        let hit = proj.pick(verts, pos, 9.0);
        match self.triangles.tool {
            Tool::Vertices => match hit {
                Some(v) => self.triangles.selected_vertex = Some(v),
                None => {
                    self.edit("cannot add the vertex", |app| {
                        app.active_triangulation().add_vertex(w)
                    });
                }
            },
            Tool::DrawTriangles => {
                if let Some(v) = hit
                    && !self.triangles.pending.contains(&v)
                {
                    self.triangles.pending.push(v);
                    if self.triangles.pending.len() == 3 {
                        let p = std::mem::take(&mut self.triangles.pending);
                        let tri = [p[0], p[1], p[2]];
                        self.edit(&format!("cannot add the triangle {tri:?}"), |app| {
                            app.active_triangulation().add_triangle(tri)
                        });
                    }
                }
            }
            Tool::Select => {
                let Some(t) = self.tri().cloned() else { return };
                let Ok(mesh) = t.mesh() else { return };
                // The nearest edge within 6 px, else the triangle containing the point.
                let pts = mesh.points();
                let mut best: Option<(f32, [usize; 2])> = None;
                for e in mesh.edges() {
                    let (Some((a, _)), Some((b, _))) = (
                        proj.project(pts[e.a].extend(0.0)),
                        proj.project(pts[e.b].extend(0.0)),
                    ) else {
                        continue;
                    };
                    let ab = b - a;
                    let s = ((pos - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
                    let d = (a + ab * s).distance(pos);
                    if d < 6.0 && best.is_none_or(|b| d < b.0) {
                        best = Some((d, [e.a, e.b]));
                    }
                }
                if let Some((_, edge)) = best {
                    self.edit("join", |app| {
                        if let Some(t) = app.tri_mut() {
                            t.display.join = if t.display.join == Some(edge) {
                                None
                            } else {
                                Some(edge)
                            };
                        }
                        crate::gui::DONE
                    });
                } else {
                    self.triangles.selected_triangle = mesh.locate(w).map(|x| x.0);
                }
            }
        }
    }

    fn tri_view3d(&mut self, ui: &mut egui::Ui, rect: Rect) {
        self.active_triangulation().prefetch_projector();
        self.triangles.view_rect = Some(rect);
        let visuals = ui.visuals().clone();
        let mut it = DlView::new("triangles_3d")
            .label("triangles 3-D view")
            .points_on_top(true)
            .interact(ui, rect);
        let cam_view = View::Camera(crate::picture::editor::orbit_camera(&self.doc.view.camera));
        let before = it.projector_for(&cam_view);
        self.triangles.view_projector = Some(before);
        let resp = it.response.clone();
        let press = ui.input(|i| i.pointer.press_origin());
        if resp.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = press
        {
            let ords = self.triangles.drawn.ordinates.clone();
            let pts: Vec<DVec3> = ords.iter().map(|o| o.pos).collect();
            self.triangles.drag = before
                .pick_visible(&pts, pos, 10.0, &self.triangles.occluders)
                .and_then(|k| ords[k].global)
                .map(Drag::Ordinate);
            self.triangles.drag_column = None;
            if self.triangles.drag.is_none() {
                // Clough–Tocher data handles: vertex values and gradient arrow tips.
                let hs = self.triangles.handles.clone();
                let pts: Vec<DVec3> = hs.iter().map(|h| h.pos).collect();
                if let Some(k) = before.pick_visible(&pts, pos, 10.0, &self.triangles.occluders) {
                    self.triangles.drag = Some(Drag::Handle(hs[k].kind, hs[k].vertex));
                    self.triangles.selected_vertex = Some(hs[k].vertex);
                    self.triangles.grab = before
                        .project(hs[k].pos)
                        .map_or(egui::Vec2::ZERO, |(q, _)| pos - q);
                }
            }
            if self.triangles.drag.is_some() {
                self.begin_gesture("drag");
            }
        }
        if resp.dragged_by(egui::PointerButton::Primary) {
            let d = resp.drag_delta();
            match self.triangles.drag {
                Some(Drag::Ordinate(id)) => {
                    let pos = self
                        .triangles
                        .drawn
                        .ordinates
                        .iter()
                        .find(|o| o.global == Some(id))
                        .map(|o| o.pos);
                    if let Some(p) = pos
                        && let Some((_, depth)) = before.project(p)
                    {
                        let dz = before.unproject_delta(d, depth, false).z;
                        if dz != 0.0
                            && let Err(e) = self.active_triangulation().move_ordinate(id, dz)
                        {
                            self.error(format!("cannot move the ordinate: {e}"));
                        }
                    }
                }
                Some(Drag::Handle(kind, i)) => {
                    if let Some(p) = resp.interact_pointer_pos() {
                        let target = p - self.triangles.grab;
                        if let Err(e) = self
                            .active_triangulation()
                            .drag_handle(&before, kind, i, target)
                        {
                            self.error(format!("cannot move the handle: {e}"));
                        }
                    }
                }
                _ => {}
            }
        }
        if resp.drag_stopped()
            && matches!(
                self.triangles.drag,
                Some(Drag::Ordinate(_) | Drag::Handle(..))
            )
        {
            self.triangles.drag = None;
            self.end_gesture();
        }
        let orbit = !matches!(
            self.triangles.drag,
            Some(Drag::Ordinate(_) | Drag::Handle(..))
        );
        {
            let mut nav = Navigation::Orbit(&mut self.doc.view.camera);
            it.navigate(ui, &mut nav, &cam_view, orbit);
        }
        let mut list = self.tri_view3d_list(&visuals);
        list.title = None;
        list.caption = None;
        self.record_painted("triangles-3d", &list);
        self.triangles.handles = match self.tri().cloned() {
            Some(t) => {
                let model = self.active_triangulation().model().cloned();
                handles::handles(&t, model.as_ref(), self.triangles.selected_vertex)
            }
            None => Vec::new(),
        };
        // Interaction overlay: the Clough–Tocher data handles, on top of the picture.
        handles::draw_handles(&mut list, &self.triangles.handles);
        it.paint(ui, &list);
        self.triangles.occluders = dl_view::Occluders::from_list(list);
        let painter = ui.painter_at(rect);
        let mut line =
            "Patches — drag an ordinate (the others follow in Cʳ) · drag: orbit · wheel: zoom"
                .to_string();
        if let Some(e) = self.triangles.drawn.ct_error {
            line = format!("Clough–Tocher: max |CT − f| = {e:.2e} on the sample grid");
        }
        if let Some(Err(e)) = self.triangles.model.as_ref().map(|c| &c.model) {
            line = format!("cannot draw: {e}");
        }
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            line,
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
        // The same camera presets as the other 3-D views (shading is the panel's setting).
        self.view_bar(ui, rect, false);
    }
}
