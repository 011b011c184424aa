//! The edits of the triangles workspace on borrowed parts of the editor: the document and
//! the workspace's state ([`ActiveTriangulation`]), apart from the history and the status
//! line, which the editor's edit path adds ([`EditorApp::edit`]: one undo step per edit, or
//! the document restored and the message shown).
//!
//! The mathematics of each edit (Farin 1980):
//! * a change of the mesh refits the patches: the surface before the change is evaluated at
//!   the new triangles' domain points and interpolated there
//!   ([`SceneTriangulation::refit_from`]; outside the old mesh the linear interpolant of the
//!   vertex heights), then projected onto S_n^r with the least change;
//! * raising the degree is exact (degree elevation, eq. (25)); lowering it keeps the heights
//!   at the vertices;
//! * dragging one ordinate moves the others onto S_n^r with the least change that keeps the
//!   dragged value (`Projector::drag_start`, then `DragColumn::step`, O(N) per frame).

use super::{Drag, HandleKind, ModelCache, TrianglesState, handles, height_at, report_key};
use super::{ReportView, dl_view};
use crate::document::{CloughTocherSettings, Document, SceneTriangulation};
use crate::format::Num;
use crate::gui::EditorApp;
use crate::picture::triangles::TriangleModel;
use blossom::glam::DVec2;
use blossom::triangle::dimension::{Projector, SplineSpace};
use eframe::egui;

/// The active triangulation of a document together with the triangles workspace's state
/// (its caches of the model, the dimension report and the projectors).
#[derive(Debug)]
pub struct ActiveTriangulation<'a> {
    /// The document edited.
    pub doc: &'a mut Document,
    /// The workspace's state: which triangulation is active, the selection, the caches.
    pub state: &'a mut TrianglesState,
}

impl EditorApp {
    /// The active triangulation with the triangles workspace's state, to query or edit.
    pub fn active_triangulation(&mut self) -> ActiveTriangulation<'_> {
        ActiveTriangulation {
            doc: &mut self.doc,
            state: &mut self.triangles,
        }
    }
}

impl ActiveTriangulation<'_> {
    /// The active triangulation (if any).
    pub fn get(&self) -> Option<&SceneTriangulation> {
        self.doc.triangulations.get(self.state.active)
    }

    /// The active triangulation, to change.
    pub fn get_mut(&mut self) -> Option<&mut SceneTriangulation> {
        self.doc.triangulations.get_mut(self.state.active)
    }

    /// The model of the active triangulation (rebuilt when it changed).
    pub fn model(&mut self) -> Option<&TriangleModel> {
        let t = self.get()?.clone();
        if !t.needs_mesh() {
            self.state.model = None;
            return None;
        }
        if self.state.model.as_ref().is_none_or(|c| c.key != t) {
            let model = TriangleModel::new(&t).map_err(|e| e.0);
            self.state.model = Some(ModelCache { key: t, model });
        }
        self.state.model.as_ref()?.model.as_ref().ok()
    }

    /// The exact dimension report of the active space S_n^r: cached on (mesh, n, r), else
    /// requested from a worker thread (then the last result is returned, not current, until
    /// the new one arrives; see `worker`; not requested while a vertex is dragged).
    /// `None` without patches.
    pub fn report(&mut self) -> Option<ReportView> {
        let t = self.get()?.clone();
        let key = report_key(&t)?;
        // While a vertex is dragged the mesh changes every frame: ask when it is let go.
        let request = !matches!(self.state.drag, Some(Drag::Vertex(_)));
        Some(self.state.report.get(key, &t, request))
    }

    /// The least-change projector onto the active C^r space: built ahead on a worker thread
    /// while the space is shown ([`Self::prefetch_projector`]), cached on (mesh, n, r); built
    /// here when it is needed before that (an edit that projects at once).
    fn projector(&mut self) -> Result<(SplineSpace, Projector), String> {
        let t = self.get().ok_or("no triangulation")?.clone();
        let key = report_key(&t).ok_or("no spline space")?;
        let mesh = t.mesh().map_err(|e| e.to_string())?;
        let space = SplineSpace::new(mesh, key.2, key.3).map_err(|e| e.to_string())?;
        let p = match self.state.projectors.cached(&key) {
            Some(p) => p,
            None => {
                let built = space.projector().map_err(|e| e.to_string());
                self.state.projectors.insert(key, built)
            }
        };
        let p = p.as_ref().clone()?;
        Ok((space, p))
    }

    /// Asks the worker for the active space's projector, so that the first drag finds it
    /// built (not while a vertex is dragged: the mesh changes every frame).
    pub fn prefetch_projector(&mut self) {
        let Some(t) = self.get().cloned() else {
            return;
        };
        if t.degree.is_none() || matches!(self.state.drag, Some(Drag::Vertex(_))) {
            return;
        }
        if let Some(key) = report_key(&t) {
            self.state.projectors.get(key, &t, true);
        }
    }

    /// Projects the active triangulation's patches onto its C^r space (least change).
    pub fn project(&mut self) -> Result<(), String> {
        let Some(t) = self.get().cloned() else {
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
        let (space, proj) = self.projector()?;
        let x = space.gather(&patches).map_err(|e| e.to_string())?;
        let x = proj.project(&x).map_err(|e| e.to_string())?;
        self.set_patches(&space, &x)
    }

    /// Writes the patches of the spline with global ordinates `x` in `space`.
    fn set_patches(&mut self, space: &SplineSpace, x: &[f64]) -> Result<(), String> {
        let ps = space.patches(x).map_err(|e| e.to_string())?;
        let ords: Vec<Vec<f64>> = ps.iter().map(|p| p.points().to_vec()).collect();
        if let Some(t) = self.get_mut() {
            t.set_ordinates(&ords);
        }
        Ok(())
    }

    /// After a change of the mesh from `old`: the heights at the vertices (of the surface
    /// before the change, `heights`) become the values; the patches are refitted to the old
    /// surface and projected onto C^r. Clough–Tocher vertex gradients stay when there is still
    /// one per vertex. With `delaunay`, the triangles are the Delaunay triangulation first.
    fn remesh(
        &mut self,
        heights: Vec<f64>,
        old: &SceneTriangulation,
        delaunay: bool,
    ) -> Result<(), String> {
        let Some(t) = self.get_mut() else {
            return Ok(());
        };
        if t.degree.is_some() {
            t.values = Some(heights.into_iter().map(Num::Float).collect());
            t.ordinates = None;
        } else if t.values.is_some() {
            t.values = Some(heights.into_iter().map(Num::Float).collect());
        }
        let np = t.points.len();
        if let Some(ct) = t.clough_tocher.as_mut() {
            ct.split = None;
            if ct.gradients.as_ref().is_some_and(|g| g.len() != np) {
                ct.gradients = None;
            }
        }
        t.display.join = None;
        if delaunay {
            t.triangles.clear();
            if t.needs_mesh() {
                t.triangles = t.effective_triangles().map_err(|e| e.to_string())?;
            }
        }
        self.finish_vertex_move(old)
    }

    /// Refits the active triangulation's patches from its state `old` (not projected).
    pub fn refit(&mut self, old: &SceneTriangulation) -> Result<(), String> {
        if let Some(t) = self.get_mut() {
            t.refit_from(old).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// After vertices moved (from `old`): check the mesh, refit, project.
    pub fn finish_vertex_move(&mut self, old: &SceneTriangulation) -> Result<(), String> {
        self.doc.validate().map_err(|e| e.to_string())?;
        self.refit(old)?;
        self.project()
    }

    /// The active triangulation as it is, and the surface's heights at its vertices.
    fn before_edit(&mut self) -> Option<(SceneTriangulation, Vec<f64>)> {
        let t = self.get()?.clone();
        let verts = t.vertices();
        let old = t.values_f64();
        let model = self.model().cloned();
        let heights = verts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                model
                    .as_ref()
                    .and_then(|m| height_at(m, &t, *p))
                    .or_else(|| old.as_ref().and_then(|v| v.get(i).copied()))
                    .unwrap_or(0.0)
            })
            .collect();
        Some((t, heights))
    }

    /// Moves vertex i to p: the patches are refitted to the surface before the move and
    /// projected onto C^r. Refused when the mesh becomes invalid, e.g. a triangle folds over.
    pub fn move_vertex(&mut self, i: usize, p: DVec2) -> Result<bool, String> {
        let Some(old) = self.get().cloned() else {
            return Ok(false);
        };
        let Some(pt) = self.get_mut().and_then(|t| t.points.get_mut(i)) else {
            return Ok(false);
        };
        *pt = vec![Num::Float(p.x), Num::Float(p.y)];
        self.finish_vertex_move(&old)?;
        Ok(true)
    }

    /// Adds a vertex at p (the surface's height there becomes its value) and selects it.
    pub fn add_vertex(&mut self, p: DVec2) -> Result<bool, String> {
        let Some((old, mut heights)) = self.before_edit() else {
            return Ok(false);
        };
        let model = self.model().cloned();
        let h = model
            .as_ref()
            .and_then(|m| height_at(m, &old, p))
            .unwrap_or(0.0);
        // Edited Clough–Tocher gradients stay; the new vertex gets the interpolant's.
        let g = model
            .as_ref()
            .and_then(|m| m.ct.as_ref())
            .and_then(|c| c.interp.eval(p))
            .map_or(DVec2::ZERO, |x| x.1);
        heights.push(h);
        let Some(t) = self.get_mut() else {
            return Ok(false);
        };
        t.points.push(vec![Num::Float(p.x), Num::Float(p.y)]);
        if let Some(v) = t.values.as_mut() {
            v.push(Num::Float(h));
        }
        if let Some(gr) = t.clough_tocher.as_mut().and_then(|c| c.gradients.as_mut()) {
            gr.push(vec![Num::Float(g.x), Num::Float(g.y)]);
        }
        let n = t.points.len();
        let delaunay = self.state.auto_delaunay;
        self.remesh(heights, &old, delaunay)?;
        self.state.selected_vertex = n.checked_sub(1);
        Ok(true)
    }

    /// Deletes vertex i and the triangles using it.
    pub fn delete_vertex(&mut self, i: usize) -> Result<bool, String> {
        let Some((old, mut heights)) = self.before_edit() else {
            return Ok(false);
        };
        let Some(t) = self.get_mut().filter(|t| i < t.points.len()) else {
            return Ok(false);
        };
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
        let delaunay = self.state.auto_delaunay;
        self.remesh(heights, &old, delaunay)?;
        self.state.selected_vertex = None;
        self.state.selected_triangle = None;
        Ok(true)
    }

    /// Replaces the triangles by the Delaunay triangulation of the vertices.
    pub fn delaunay(&mut self) -> Result<bool, String> {
        let Some((old, heights)) = self.before_edit() else {
            return Ok(false);
        };
        let tris = blossom::triangle::mesh::delaunay_triangles(&old.vertices())
            .map_err(|e| e.to_string())?;
        if let Some(t) = self.get_mut() {
            t.triangles = tris;
        }
        self.remesh(heights, &old, false)?;
        Ok(true)
    }

    /// Adds the triangle (a, b, c) drawn by hand (the mesh must stay valid).
    pub fn add_triangle(&mut self, tri: [usize; 3]) -> Result<bool, String> {
        let Some((old, heights)) = self.before_edit() else {
            return Ok(false);
        };
        if let Some(t) = self.get_mut() {
            t.triangles.push(tri);
            t.mesh().map_err(|e| e.to_string())?;
        }
        self.remesh(heights, &old, false)?;
        Ok(true)
    }

    /// Sets the degree n: raising is exact (degree elevation, eq. (25)); lowering keeps the
    /// heights at the vertices. The patches are then projected onto C^r.
    pub fn set_degree(&mut self, n: usize) -> Result<bool, String> {
        let Some((_, heights)) = self.before_edit() else {
            return Ok(false);
        };
        let model = self.model().cloned();
        let Some(t) = self.get_mut() else {
            return Ok(false);
        };
        let old = t.degree;
        if old == Some(n) {
            return Ok(false);
        }
        t.degree = Some(n);
        t.smoothness = t.smoothness.min(n);
        match (old, model.and_then(|m| m.patches)) {
            (Some(o), Some(ps)) if n > o => {
                let up = ps
                    .iter()
                    .map(|p| p.elevate(n - o).map(|q| q.points().to_vec()))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| e.to_string())?;
                t.set_ordinates(&up);
            }
            _ => {
                t.values = Some(heights.into_iter().map(Num::Float).collect());
                t.ordinates = None;
            }
        }
        self.doc.validate().map_err(|e| e.to_string())?;
        self.project()?;
        Ok(true)
    }

    /// Sets the smoothness r and projects the patches onto the new C^r space (least change).
    pub fn set_smoothness(&mut self, r: usize) -> Result<bool, String> {
        let Some(t) = self.get_mut() else {
            return Ok(false);
        };
        if t.smoothness == r {
            return Ok(false);
        }
        t.smoothness = r;
        self.doc.validate().map_err(|e| e.to_string())?;
        self.project()?;
        Ok(true)
    }

    /// Splits triangle `t` (Clough–Tocher; switched on with Franke's function if it was off)
    /// and shows the first construction step.
    pub fn split(&mut self, t: usize) -> Result<bool, String> {
        let Some(tr) = self.get_mut() else {
            return Ok(false);
        };
        let ct = tr
            .clough_tocher
            .get_or_insert_with(|| CloughTocherSettings {
                source: Some(super::panel::source(0)),
                ..Default::default()
            });
        ct.split = Some(t);
        ct.step = Some(1);
        Ok(true)
    }

    /// Changes the Clough–Tocher settings by `f`; a change only when they differ after it.
    pub fn set_clough_tocher(
        &mut self,
        f: impl FnOnce(&mut Option<CloughTocherSettings>),
    ) -> Result<bool, String> {
        let Some(tr) = self.get_mut() else {
            return Ok(false);
        };
        let old = tr.clough_tocher.clone();
        f(&mut tr.clough_tocher);
        Ok(tr.clough_tocher != old)
    }

    /// Moves global ordinate `id` by `dz` and projects the others back onto C^r with the
    /// smallest change that keeps the dragged value (one frame of a drag). The first frame of
    /// a drag projects in full and keeps the ordinate's projector column; the later frames
    /// add a multiple of that column ([`blossom::triangle::dimension::DragColumn::step`]:
    /// the same least change, O(N)).
    pub fn move_ordinate(&mut self, id: usize, dz: f64) -> Result<(), String> {
        let t = self.get().cloned().ok_or("no triangulation")?;
        let key = report_key(&t).ok_or("no spline space")?;
        let mesh = t.mesh().map_err(|e| e.to_string())?;
        let patches = t
            .patches(&mesh)
            .map_err(|e| e.to_string())?
            .ok_or("no patches")?;
        let (space, proj) = self.projector()?;
        let mut x = space.gather(&patches).map_err(|e| e.to_string())?;
        let target = x.get(id).ok_or("no such ordinate")? + dz;
        if !target.is_finite() {
            return Err("the ordinate is not finite".into());
        }
        match &self.state.drag_column {
            Some((k, col)) if *k == key && col.ordinate() == id => {
                col.step(&mut x, target).map_err(|e| e.to_string())?;
            }
            _ => {
                x[id] = target;
                let (y, col) = proj.drag_start(&x, id).map_err(|e| e.to_string())?;
                x = y;
                self.state.drag_column = Some((key, col));
            }
        }
        self.set_patches(&space, &x)
    }

    /// One frame of a handle drag in the 3-D view (`proj`: the view's projector): the handle
    /// of `kind` of vertex i goes to the height of its vertical line under the screen position
    /// `target` (see `handles`); a gradient tip sets fx = (z − f)/L (resp. fy), the value
    /// handle sets f. Estimated gradients are written for every vertex first.
    pub fn drag_handle(
        &mut self,
        proj: &dl_view::ScreenProjector,
        kind: HandleKind,
        i: usize,
        target: egui::Pos2,
    ) -> Result<(), String> {
        let t = self.get().cloned().ok_or("no triangulation")?;
        let model = self.model().cloned();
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
        let tm = self.get_mut().ok_or("no triangulation")?;
        match kind {
            HandleKind::Value => {
                if let Some(v) = tm.values.as_mut().and_then(|v| v.get_mut(i)) {
                    *v = Num::Float(z);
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
                    ct.gradients = Some(
                        grads
                            .iter()
                            .map(|g| vec![Num::Float(g.x), Num::Float(g.y)])
                            .collect(),
                    );
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plane 1 + 2x + 3y, the surface of the triangulation below.
    fn plane(p: DVec2) -> f64 {
        1.0 + 2.0 * p.x + 3.0 * p.y
    }

    /// The unit square with a fifth vertex, cubic C¹ patches of the plane's values.
    fn square() -> Document {
        let pts = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.4, 0.55),
        ];
        let mut t = SceneTriangulation::from_points(&pts);
        t.values = Some(pts.iter().map(|&p| Num::Float(plane(p))).collect());
        t.degree = Some(3);
        t.smoothness = 1;
        let mut doc = Document::default();
        doc.triangulations.push(t);
        doc.validate().unwrap();
        doc
    }

    /// The largest deviation of the patches from the plane at their domain points and
    /// centroids.
    fn deviation(doc: &Document) -> f64 {
        let t = &doc.triangulations[0];
        let mesh = t.mesh().unwrap();
        let patches = t.patches(&mesh).unwrap().unwrap();
        let pts = mesh.points();
        let mut worst: f64 = 0.0;
        for (tri, patch) in mesh.triangles().iter().zip(&patches) {
            for u in [
                (1.0, 0.0, 0.0),
                (0.2, 0.3, 0.5),
                (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0),
            ] {
                let x = pts[tri[0]] * u.0 + pts[tri[1]] * u.1 + pts[tri[2]] * u.2;
                let z = patch.eval(blossom::triangle::Bary::new(u.0, u.1, u.2));
                worst = worst.max((z - plane(x)).abs());
            }
        }
        worst
    }

    /// The edits run on a document and the workspace's state alone, without the editor, and
    /// keep a surface of degree ≤ n exactly: a new vertex takes the plane's height, a moved
    /// vertex and a raised degree keep the plane (refit, then projection onto S_n^r).
    #[test]
    fn edits_keep_a_plane_without_the_editor() {
        let mut doc = square();
        let mut state = TrianglesState::default();
        let mut a = ActiveTriangulation {
            doc: &mut doc,
            state: &mut state,
        };
        let p = DVec2::new(0.7, 0.3);
        assert!(a.add_vertex(p).unwrap());
        assert_eq!(a.state.selected_vertex, Some(5));
        let t = a.get().unwrap();
        assert_eq!(t.points.len(), 6);
        let h = t.values_f64().unwrap()[5];
        assert!((h - plane(p)).abs() < 1e-12, "{h}");
        assert!(deviation(a.doc) < 1e-12);
        assert!(a.move_vertex(4, DVec2::new(0.3, 0.6)).unwrap());
        assert!(deviation(a.doc) < 1e-12);
        assert!(a.set_degree(5).unwrap());
        assert!(!a.set_degree(5).unwrap(), "the same degree is no change");
        assert!(deviation(a.doc) < 1e-12);
        assert!(a.delete_vertex(5).unwrap());
        assert_eq!(a.get().unwrap().points.len(), 5);
        assert!(deviation(a.doc) < 1e-12);
        // A fold is refused with the mesh's reason; the caller restores the document.
        let e = a.move_vertex(4, DVec2::new(1.5, 0.5)).unwrap_err();
        assert!(!e.is_empty());
    }
}
