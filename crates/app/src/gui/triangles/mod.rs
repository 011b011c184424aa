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
//! computed on a worker thread ([`worker`]).

mod handles;
mod panel;
mod worker;

use super::EditorApp;
use super::dl_view::{self, DlView, Navigation, PlaneNav};
use crate::document::{Document, SceneTriangulation};
use crate::picture::triangles::{Drawn, TriangleModel};
use blossom::glam::{DVec2, DVec3};
use blossom::triangle::dimension::{DragColumn, Projector, SplineSpace};
use blossom_render::display_list::{Color, DisplayList, View};
use eframe::egui::{self, Rect};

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
    /// The Clough–Tocher data handles drawn in the last frame (see [`handles`]).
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
        super::menu::TRIANGLES_SHORTCUTS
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

impl EditorApp {
    /// The active triangulation (if any).
    pub fn tri(&self) -> Option<&SceneTriangulation> {
        self.doc.triangulations.get(self.triangles.active)
    }

    fn tri_mut(&mut self) -> Option<&mut SceneTriangulation> {
        self.doc.triangulations.get_mut(self.triangles.active)
    }

    /// The model of the active triangulation (rebuilt when it changed).
    pub fn tri_model(&mut self) -> Option<&TriangleModel> {
        let t = self.tri()?.clone();
        if !t.needs_mesh() {
            self.triangles.model = None;
            return None;
        }
        if self.triangles.model.as_ref().is_none_or(|c| c.key != t) {
            let model = TriangleModel::new(&t).map_err(|e| e.0);
            self.triangles.model = Some(ModelCache { key: t, model });
        }
        self.triangles.model.as_ref()?.model.as_ref().ok()
    }

    /// The exact dimension report of the active space S_n^r: cached on (mesh, n, r), else
    /// requested from a worker thread (then the last result is returned, not current, until
    /// the new one arrives; see [`worker`]; not requested while a vertex is dragged). `None`
    /// without patches.
    pub fn tri_report(&mut self) -> Option<ReportView> {
        let t = self.tri()?.clone();
        let key = report_key(&t)?;
        // While a vertex is dragged the mesh changes every frame: ask when it is let go.
        let request = !matches!(self.triangles.drag, Some(Drag::Vertex(_)));
        Some(self.triangles.report.get(key, &t, request))
    }

    /// Whether an exact dimension is being computed on a worker thread.
    pub fn tri_report_busy(&self) -> bool {
        self.triangles.report.busy()
    }

    /// The least-change projector onto the active C^r space: built ahead on a worker thread
    /// while the space is shown ([`Self::tri_prefetch_projector`]), cached on (mesh, n, r);
    /// built here when it is needed before that (an edit that projects at once).
    fn tri_projector(&mut self) -> Result<(SplineSpace, Projector), String> {
        let t = self.tri().ok_or("no triangulation")?.clone();
        let key = report_key(&t).ok_or("no spline space")?;
        let mesh = t.mesh().map_err(|e| e.to_string())?;
        let space = SplineSpace::new(mesh, key.2, key.3).map_err(|e| e.to_string())?;
        let p = match self.triangles.projectors.cached(&key) {
            Some(p) => p,
            None => {
                let built = space.projector().map_err(|e| e.to_string());
                self.triangles.projectors.insert(key, built)
            }
        };
        let p = p.as_ref().clone()?;
        Ok((space, p))
    }

    /// Asks the worker for the active space's projector, so that the first drag finds it
    /// built (not while a vertex is dragged: the mesh changes every frame).
    fn tri_prefetch_projector(&mut self) {
        let Some(t) = self.tri().cloned() else {
            return;
        };
        if t.degree.is_none() || matches!(self.triangles.drag, Some(Drag::Vertex(_))) {
            return;
        }
        if let Some(key) = report_key(&t) {
            self.triangles.projectors.get(key, &t, true);
        }
    }

    /// Projects the active triangulation's patches onto its C^r space (least change).
    pub fn tri_project(&mut self) -> Result<(), String> {
        let Some(t) = self.tri().cloned() else {
            return Ok(());
        };
        if t.degree.is_none() {
            return Ok(());
        }
        let mesh = t.mesh().map_err(|e| e.to_string())?;
        let patches = t
            .patches(&mesh)
            .map_err(|e| e.to_string())?
            .unwrap_or_default();
        let (space, proj) = self.tri_projector()?;
        let x = space.gather(&patches).map_err(|e| e.to_string())?;
        let x = proj.project(&x).map_err(|e| e.to_string())?;
        let ps = space.patches(&x).map_err(|e| e.to_string())?;
        let ords: Vec<Vec<f64>> = ps.iter().map(|p| p.points().to_vec()).collect();
        if let Some(t) = self.tri_mut() {
            t.set_ordinates(&ords);
        }
        Ok(())
    }

    /// Validates the document after an edit: keeps it and records one undo step, or restores
    /// `before` and shows the error. Returns whether the edit was kept.
    fn tri_commit(&mut self, before: Document, what: &str) -> bool {
        match self.doc.validate() {
            Ok(()) => {
                self.record(before);
                true
            }
            Err(e) => {
                self.doc = before;
                self.error(format!("{what}: {e}"));
                false
            }
        }
    }

    /// After a change of the mesh (`before`: the document before it): the heights at the
    /// vertices (of the surface before the change, `heights`) become the values; the patches
    /// are refitted to the old surface at the new triangles' domain points
    /// ([`SceneTriangulation::refit_from`]; outside the old mesh: the linear interpolant of the
    /// heights) and projected onto C^r. Clough–Tocher vertex gradients stay when there is
    /// still one per vertex.
    fn tri_remesh(&mut self, heights: Vec<f64>, before: &Document) -> Result<(), String> {
        let Some(t) = self.tri_mut() else {
            return Ok(());
        };
        if t.degree.is_some() {
            t.values = Some(heights.into_iter().map(crate::format::Num::Float).collect());
            t.ordinates = None;
        } else if t.values.is_some() {
            t.values = Some(heights.into_iter().map(crate::format::Num::Float).collect());
        }
        let np = t.points.len();
        if let Some(ct) = t.clough_tocher.as_mut() {
            ct.split = None;
            if ct.gradients.as_ref().is_some_and(|g| g.len() != np) {
                ct.gradients = None;
            }
        }
        t.display.join = None;
        if self.triangles.auto_delaunay
            && let Some(t) = self.tri_mut()
        {
            t.triangles.clear();
            if t.needs_mesh() {
                t.triangles = t.effective_triangles().map_err(|e| e.to_string())?;
            }
        }
        self.doc.validate().map_err(|e| e.to_string())?;
        self.tri_refit(before)?;
        self.tri_project()
    }

    /// Refits the active triangulation's patches from its state in `before` (not projected).
    fn tri_refit(&mut self, before: &Document) -> Result<(), String> {
        let active = self.triangles.active;
        if let Some(old) = before.triangulations.get(active)
            && let Some(t) = self.doc.triangulations.get_mut(active)
        {
            t.refit_from(old).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Moves vertex i to p: the patches are refitted to the surface before the move and
    /// projected onto C^r; one undo step. Refused (document kept) when the mesh becomes
    /// invalid, e.g. a triangle folds over.
    pub fn tri_move_vertex(&mut self, i: usize, p: DVec2) -> bool {
        let before = self.doc.clone();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        let Some(pt) = t.points.get_mut(i) else {
            return false;
        };
        *pt = vec![
            crate::format::Num::Float(p.x),
            crate::format::Num::Float(p.y),
        ];
        if let Err(e) = self.tri_finish_vertex_move(&before) {
            self.doc = before;
            self.error(format!("cannot move the vertex there: {e}"));
            return false;
        }
        self.tri_commit(before, "cannot move the vertex there")
    }

    /// After vertices moved (from `before`): check the mesh, refit, project.
    fn tri_finish_vertex_move(&mut self, before: &Document) -> Result<(), String> {
        self.doc.validate().map_err(|e| e.to_string())?;
        self.tri_refit(before)?;
        self.tri_project()
    }

    fn tri_heights(&mut self) -> Vec<f64> {
        let Some(t) = self.tri().cloned() else {
            return Vec::new();
        };
        let verts = t.vertices();
        let old = t.values_f64();
        let model = self.tri_model().cloned();
        verts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                model
                    .as_ref()
                    .and_then(|m| height_at(m, &t, *p))
                    .or_else(|| old.as_ref().and_then(|v| v.get(i).copied()))
                    .unwrap_or(0.0)
            })
            .collect()
    }

    /// Adds a vertex at p (the surface's height there becomes its value).
    pub fn tri_add_vertex(&mut self, p: DVec2) -> bool {
        let before = self.doc.clone();
        let mut heights = self.tri_heights();
        let model = self.tri_model().cloned();
        let h = model
            .as_ref()
            .and_then(|m| self.tri().and_then(|t| height_at(m, t, p)))
            .unwrap_or(0.0);
        // Edited Clough–Tocher gradients stay; the new vertex gets the interpolant's.
        let g = model
            .as_ref()
            .and_then(|m| m.ct.as_ref())
            .and_then(|c| c.interp.eval(p))
            .map_or(DVec2::ZERO, |x| x.1);
        heights.push(h);
        let Some(t) = self.tri_mut() else {
            return false;
        };
        t.points.push(vec![
            crate::format::Num::Float(p.x),
            crate::format::Num::Float(p.y),
        ]);
        if let Some(v) = t.values.as_mut() {
            v.push(crate::format::Num::Float(h));
        }
        if let Some(gr) = t.clough_tocher.as_mut().and_then(|c| c.gradients.as_mut()) {
            gr.push(vec![
                crate::format::Num::Float(g.x),
                crate::format::Num::Float(g.y),
            ]);
        }
        if let Err(e) = self.tri_remesh(heights, &before) {
            self.doc = before;
            self.error(format!("cannot add the vertex: {e}"));
            return false;
        }
        let n = self.tri().map_or(0, |t| t.points.len());
        self.triangles.selected_vertex = n.checked_sub(1);
        self.tri_commit(before, "cannot add the vertex")
    }

    /// Deletes vertex i and the triangles using it.
    pub fn tri_delete_vertex(&mut self, i: usize) -> bool {
        let before = self.doc.clone();
        let mut heights = self.tri_heights();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        if i >= t.points.len() {
            return false;
        }
        t.points.remove(i);
        if i < heights.len() {
            heights.remove(i);
        }
        if let Some(v) = t.values.as_mut() {
            v.remove(i);
        }
        t.triangles.retain(|tr| !tr.contains(&i));
        for tr in &mut t.triangles {
            for v in tr.iter_mut() {
                if *v > i {
                    *v -= 1;
                }
            }
        }
        if let Some(c) = t.clough_tocher.as_mut()
            && let Some(g) = c.gradients.as_mut()
            && i < g.len()
        {
            g.remove(i);
        }
        if let Err(e) = self.tri_remesh(heights, &before) {
            self.doc = before;
            self.error(format!("cannot delete the vertex: {e}"));
            return false;
        }
        self.triangles.selected_vertex = None;
        self.triangles.selected_triangle = None;
        self.tri_commit(before, "cannot delete the vertex")
    }

    /// Replaces the triangles by the Delaunay triangulation of the vertices.
    pub fn tri_delaunay(&mut self) -> bool {
        let before = self.doc.clone();
        let heights = self.tri_heights();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        match blossom::triangle::mesh::delaunay_triangles(&t.vertices()) {
            Ok(tris) => t.triangles = tris,
            Err(e) => {
                self.error(format!("Delaunay: {e}"));
                return false;
            }
        }
        self.tri_remesh_kept(before, heights, "Delaunay")
    }

    /// Adds the triangle (a, b, c) drawn by hand (the mesh must stay valid).
    pub fn tri_add_triangle(&mut self, tri: [usize; 3]) -> bool {
        let before = self.doc.clone();
        let heights = self.tri_heights();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        t.triangles.push(tri);
        if let Err(e) = t.mesh() {
            self.doc = before;
            self.error(format!("cannot add the triangle {tri:?}: {e}"));
            return false;
        }
        self.tri_remesh_kept(before, heights, &format!("cannot add the triangle {tri:?}"))
    }

    /// Refits the patches to the triangles just set (without re-running Delaunay), then
    /// records one undo step; on failure restores `before` and reports `what: error`.
    fn tri_remesh_kept(&mut self, before: Document, heights: Vec<f64>, what: &str) -> bool {
        let auto = self.triangles.auto_delaunay;
        self.triangles.auto_delaunay = false;
        let r = self.tri_remesh(heights, &before);
        self.triangles.auto_delaunay = auto;
        if let Err(e) = r {
            self.doc = before;
            self.error(format!("{what}: {e}"));
            return false;
        }
        self.tri_commit(before, what)
    }

    /// Sets the degree n: raising is exact (degree elevation, eq. (25)); lowering keeps the
    /// heights at the vertices. The patches are then projected onto C^r.
    pub fn tri_set_degree(&mut self, n: usize) -> bool {
        let before = self.doc.clone();
        let heights = self.tri_heights();
        let model = self.tri_model().cloned();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        let old = t.degree;
        if old == Some(n) {
            return false;
        }
        t.degree = Some(n);
        t.smoothness = t.smoothness.min(n);
        match (old, model.and_then(|m| m.patches)) {
            (Some(o), Some(ps)) if n > o => {
                let up: Result<Vec<Vec<f64>>, _> = ps
                    .iter()
                    .map(|p| p.elevate(n - o).map(|q| q.points().to_vec()))
                    .collect();
                match up {
                    Ok(o) => t.set_ordinates(&o),
                    Err(e) => {
                        self.doc = before;
                        self.error(format!("degree {n}: {e}"));
                        return false;
                    }
                }
            }
            _ => {
                t.values = Some(heights.into_iter().map(crate::format::Num::Float).collect());
                t.ordinates = None;
            }
        }
        if let Err(e) = self.doc.validate() {
            self.doc = before;
            self.error(format!("degree {n}: {e}"));
            return false;
        }
        if let Err(e) = self.tri_project() {
            self.doc = before;
            self.error(format!("degree {n}: {e}"));
            return false;
        }
        self.tri_commit(before, "degree")
    }

    /// Sets the smoothness r and projects the patches onto the new C^r space (least change).
    pub fn tri_set_smoothness(&mut self, r: usize) -> bool {
        let before = self.doc.clone();
        let Some(t) = self.tri_mut() else {
            return false;
        };
        if t.smoothness == r {
            return false;
        }
        t.smoothness = r;
        if let Err(e) = self.doc.validate() {
            self.doc = before;
            self.error(format!("smoothness: {e}"));
            return false;
        }
        if let Err(e) = self.tri_project() {
            self.doc = before;
            self.error(format!("smoothness: {e}"));
            return false;
        }
        self.tri_commit(before, "smoothness")
    }

    /// Moves global ordinate `id` by `dz` and projects the others back onto C^r with the
    /// smallest change that keeps the dragged value (one frame of a drag). The first frame of
    /// a drag projects in full and keeps the ordinate's projector column; the later frames
    /// add a multiple of that column ([`DragColumn::step`]: the same least change, O(N)).
    pub fn tri_move_ordinate(&mut self, id: usize, dz: f64) -> Result<(), String> {
        let t = self.tri().cloned().ok_or("no triangulation")?;
        let key = report_key(&t).ok_or("no spline space")?;
        let mesh = t.mesh().map_err(|e| e.to_string())?;
        let patches = t
            .patches(&mesh)
            .map_err(|e| e.to_string())?
            .ok_or("no patches")?;
        let (space, proj) = self.tri_projector()?;
        let mut x = space.gather(&patches).map_err(|e| e.to_string())?;
        let target = x.get(id).ok_or("no such ordinate")? + dz;
        if !target.is_finite() {
            return Err("the ordinate is not finite".into());
        }
        match &self.triangles.drag_column {
            Some((k, col)) if *k == key && col.ordinate() == id => {
                col.step(&mut x, target).map_err(|e| e.to_string())?;
            }
            _ => {
                x[id] = target;
                let (y, col) = proj.drag_start(&x, id).map_err(|e| e.to_string())?;
                x = y;
                self.triangles.drag_column = Some((key, col));
            }
        }
        let ps = space.patches(&x).map_err(|e| e.to_string())?;
        let ords: Vec<Vec<f64>> = ps.iter().map(|p| p.points().to_vec()).collect();
        if let Some(t) = self.tri_mut() {
            t.set_ordinates(&ords);
        }
        Ok(())
    }

    /// One frame of a handle drag in the 3-D view (`proj`: the view's projector): the handle
    /// of `kind` of vertex i goes to the height of its vertical line under the screen position
    /// `target` (see [`handles`]); a gradient tip sets fx = (z − f)/L (resp. fy), the value
    /// handle sets f. Estimated gradients are written for every vertex first.
    pub fn tri_drag_handle(
        &mut self,
        proj: &dl_view::ScreenProjector,
        kind: HandleKind,
        i: usize,
        target: egui::Pos2,
    ) -> Result<(), String> {
        let t = self.tri().cloned().ok_or("no triangulation")?;
        let model = self.tri_model().cloned();
        let (values, mut grads, l) =
            handles::vertex_data(&t, model.as_ref()).ok_or("no vertex data to edit")?;
        let (f, g) = (
            *values.get(i).ok_or("no such vertex")?,
            *grads.get(i).ok_or("no such vertex")?,
        );
        let p = t.vertices()[i];
        let (foot, z0) = match kind {
            HandleKind::Value => (p, f),
            HandleKind::GradX => (p + DVec2::new(l, 0.0), f + l * g.x),
            HandleKind::GradY => (p + DVec2::new(0.0, l), f + l * g.y),
        };
        let z = handles::height_under(proj, foot, z0, 0.05 * l, target)
            .ok_or("the handle's line is not visible")?;
        let num = crate::format::Num::Float;
        let tm = self.tri_mut().ok_or("no triangulation")?;
        match kind {
            HandleKind::Value => {
                if let Some(v) = tm.values.as_mut().and_then(|v| v.get_mut(i)) {
                    *v = num(z);
                }
            }
            HandleKind::GradX | HandleKind::GradY => {
                let s = (z - f) / l;
                if kind == HandleKind::GradX {
                    grads[i].x = s;
                } else {
                    grads[i].y = s;
                }
                if let Some(ct) = tm.clough_tocher.as_mut() {
                    ct.gradients = Some(grads.iter().map(|g| vec![num(g.x), num(g.y)]).collect());
                }
            }
        }
        Ok(())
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
        if self.tri_report_busy() {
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
        let model = self.tri_model().cloned();
        let free = if t
            .as_ref()
            .is_some_and(|t| t.display.free && t.degree.is_some())
        {
            self.tri_report()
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
        crate::picture::editor::triangles_plane(
            &self.doc,
            self.tri(),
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
                self.history.begin(&self.doc);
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
                    if let Some(b) = self.triangles.drag_before.clone()
                        && self.doc.validate().is_ok()
                    {
                        let _ = self.tri_refit(&b);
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
            if let (Drag::Vertex(_), Some(b)) = (d, before) {
                // A moved vertex changes the domains: check the mesh, refit, re-project.
                if let Err(e) = self.tri_finish_vertex_move(&b) {
                    self.doc = b;
                    self.error(format!("cannot move the vertex there: {e}"));
                }
            }
            self.history.commit(&self.doc);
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
                    self.tri_add_vertex(w);
                }
            },
            Tool::DrawTriangles => {
                if let Some(v) = hit
                    && !self.triangles.pending.contains(&v)
                {
                    self.triangles.pending.push(v);
                    if self.triangles.pending.len() == 3 {
                        let p = std::mem::take(&mut self.triangles.pending);
                        self.tri_add_triangle([p[0], p[1], p[2]]);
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
                    let before = self.doc.clone();
                    if let Some(t) = self.tri_mut() {
                        t.display.join = if t.display.join == Some(edge) {
                            None
                        } else {
                            Some(edge)
                        };
                    }
                    self.tri_commit(before, "join");
                } else {
                    self.triangles.selected_triangle = mesh.locate(w).map(|x| x.0);
                }
            }
        }
    }

    fn tri_view3d(&mut self, ui: &mut egui::Ui, rect: Rect) {
        self.tri_prefetch_projector();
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
                self.history.begin(&self.doc);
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
                            && let Err(e) = self.tri_move_ordinate(id, dz)
                        {
                            self.error(format!("cannot move the ordinate: {e}"));
                        }
                    }
                }
                Some(Drag::Handle(kind, i)) => {
                    if let Some(p) = resp.interact_pointer_pos() {
                        let target = p - self.triangles.grab;
                        if let Err(e) = self.tri_drag_handle(&before, kind, i, target) {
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
            self.history.commit(&self.doc);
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
                let model = self.tri_model().cloned();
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
