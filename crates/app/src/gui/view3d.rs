//! The 3-D view, drawn with egui's painter: a perspective camera orbiting a target, the
//! surface as a Lambert-shaded triangle mesh sorted back to front (painter's algorithm),
//! isoparametric lines, control nets with draggable handles, composed curves as thick lines.
//!
//! First step of the viewport (a wgpu paint callback with a depth buffer is the planned
//! successor): depth sorting per triangle is exact for a single non-self-intersecting surface
//! seen from outside, and approximate where surfaces or curves interpenetrate.

use super::{EditorApp, Selection};
use crate::document::{Camera, Workspace};
use crate::format::{Num, ObjectJson};
use blossom::glam::DVec3;
use eframe::egui::{self, Color32, Pos2, Rect, Sense, Stroke};

/// Interaction state of the 3-D view.
#[derive(Debug, Default)]
pub struct ViewState {
    dragging: Option<Handle>,
}

/// A draggable 3-D control point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Handle {
    Surface(usize, usize),
    Lattice(usize, usize),
}

/// A projection of world points onto a screen rectangle.
#[derive(Debug, Clone, Copy)]
pub struct Projector {
    eye: DVec3,
    right: DVec3,
    up: DVec3,
    fwd: DVec3,
    focal: f64,
    center: Pos2,
}

impl Projector {
    /// The camera looking at its target, into `rect` (vertical field of view 35°, z up).
    pub fn new(cam: &Camera, rect: Rect) -> Self {
        let target = DVec3::from_array(cam.target);
        let dir = DVec3::new(
            cam.pitch.cos() * cam.yaw.cos(),
            cam.pitch.cos() * cam.yaw.sin(),
            cam.pitch.sin(),
        );
        let eye = target + dir * cam.distance.max(1e-3);
        let fwd = (target - eye).normalize();
        let right = fwd.cross(DVec3::Z).try_normalize().unwrap_or(DVec3::X);
        let up = right.cross(fwd);
        let focal = 0.5 * rect.height().min(rect.width()) as f64 / (35f64.to_radians() / 2.0).tan();
        Projector {
            eye,
            right,
            up,
            fwd,
            focal,
            center: rect.center(),
        }
    }

    /// Screen position and depth (distance along the view direction); `None` behind the eye.
    pub fn project(&self, p: DVec3) -> Option<(Pos2, f64)> {
        let d = p - self.eye;
        let z = d.dot(self.fwd);
        if z < 1e-3 {
            return None;
        }
        let x = d.dot(self.right) / z * self.focal;
        let y = d.dot(self.up) / z * self.focal;
        Some((
            egui::pos2(self.center.x + x as f32, self.center.y - y as f32),
            z,
        ))
    }

    /// World displacement for a screen drag `delta` at depth `z` (in the plane facing the
    /// camera), or along the view direction with `depth`.
    pub fn unproject_delta(&self, delta: egui::Vec2, z: f64, depth: bool) -> DVec3 {
        let s = z / self.focal;
        if depth {
            self.fwd * (-delta.y as f64) * s
        } else {
            (self.right * delta.x as f64 - self.up * delta.y as f64) * s
        }
    }

    /// A light direction fixed to the camera (upper left, towards the scene).
    pub fn light(&self) -> DVec3 {
        (-self.fwd + self.up * 0.6 - self.right * 0.4).normalize()
    }
}

fn shade(base: Color32, n: DVec3, light: DVec3) -> Color32 {
    let k = 0.25 + 0.75 * n.dot(light).abs();
    let f = |c: u8| (c as f64 * k).round().clamp(0.0, 255.0) as u8;
    Color32::from_rgb(f(base.r()), f(base.g()), f(base.b()))
}

/// Draws a tessellated surface as a depth-sorted shaded mesh plus iso lines.
fn draw_mesh(
    painter: &egui::Painter,
    proj: &Projector,
    mesh: &super::compute::Mesh,
    base: Color32,
    iso: Option<Color32>,
) {
    let g = mesh.grid;
    if g == 0 || mesh.points.is_empty() {
        return;
    }
    let n = g + 1;
    let light = proj.light();
    let projected: Vec<Option<(Pos2, f64)>> =
        mesh.points.iter().map(|&p| proj.project(p)).collect();
    let mut m = egui::Mesh::default();
    for (k, pr) in projected.iter().enumerate() {
        let pos = pr.map_or(Pos2::ZERO, |p| p.0);
        m.colored_vertex(pos, shade(base, mesh.normals[k], light));
    }
    let mut tris: Vec<(f64, [u32; 3])> = Vec::with_capacity(2 * g * g);
    for i in 0..g {
        for j in 0..g {
            let a = i * n + j;
            let b = a + n;
            for t in [[a, b, b + 1], [a, b + 1, a + 1]] {
                let zs: Option<Vec<f64>> = t.iter().map(|&v| projected[v].map(|p| p.1)).collect();
                if let Some(zs) = zs {
                    let z = zs.iter().sum::<f64>() / 3.0;
                    tris.push((z, [t[0] as u32, t[1] as u32, t[2] as u32]));
                }
            }
        }
    }
    tris.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, t) in tris {
        m.add_triangle(t[0], t[1], t[2]);
    }
    painter.add(egui::Shape::mesh(m));
    if let Some(col) = iso {
        let step = (g / 8).max(1);
        let stroke = Stroke::new(0.7, col);
        for i in (0..n).step_by(step) {
            let row: Vec<Pos2> = (0..n)
                .filter_map(|j| projected[i * n + j].map(|p| p.0))
                .collect();
            painter.add(egui::Shape::line(row, stroke));
            let col_line: Vec<Pos2> = (0..n)
                .filter_map(|j| projected[j * n + i].map(|p| p.0))
                .collect();
            painter.add(egui::Shape::line(col_line, stroke));
        }
    }
}

fn tensor_points(obj: &ObjectJson) -> Option<(Vec<usize>, Vec<DVec3>)> {
    let ObjectJson::Tensor(t) = obj else {
        return None;
    };
    let pts = t
        .points
        .iter()
        .map(|r| {
            let c = |k: usize| r.get(k).map_or(0.0, Num::to_f64);
            DVec3::new(c(0), c(1), c(2))
        })
        .collect();
    Some((t.degree.clone(), pts))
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

impl EditorApp {
    pub(super) fn view_3d(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let resp = ui.interact(
            rect,
            egui::Id::unique("blossom_view3d"),
            Sense::click_and_drag(),
        );
        resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "3-D view"));
        self.view_rect = Some(rect);
        let visuals = ui.visuals().clone();
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        let proj = Projector::new(&self.doc.view.camera, rect);
        let ffd = self.doc.view.workspace == Workspace::Ffd;

        // Handles: surface nets (composition) or lattices (FFD).
        let mut handles: Vec<(Handle, DVec3)> = Vec::new();
        if self.doc.view.show_nets {
            if ffd {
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
        }

        // --- interaction: drag a handle, else orbit (primary) / pan (secondary); wheel zooms.
        let press = ui.input(|i| i.pointer.press_origin());
        if resp.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = press
        {
            let mut best = None;
            let mut best_d = 10.0;
            for (h, p) in &handles {
                if let Some((q, _)) = proj.project(*p) {
                    let d = q.distance(pos);
                    if d < best_d {
                        best_d = d;
                        best = Some(*h);
                    }
                }
            }
            self.view3d.dragging = best;
            if let Some(h) = best {
                self.history.begin(&self.doc);
                if let Handle::Surface(surface, point) = h {
                    self.selection = Some(Selection::SurfacePoint { surface, point });
                }
            }
        }
        let delta = resp.drag_delta();
        if resp.dragged_by(egui::PointerButton::Primary) {
            match self.view3d.dragging {
                Some(h) => {
                    let depth = ui.input(|i| i.modifiers.shift);
                    let p = handles.iter().find(|(k, _)| *k == h).map(|x| x.1);
                    if let Some(p) = p
                        && let Some((_, z)) = proj.project(p)
                    {
                        let q = p + proj.unproject_delta(delta, z, depth);
                        self.move_handle(h, q);
                    }
                }
                None => {
                    let cam = &mut self.doc.view.camera;
                    cam.yaw -= delta.x as f64 * 0.01;
                    cam.pitch = (cam.pitch + delta.y as f64 * 0.01).clamp(-1.55, 1.55);
                }
            }
        }
        if resp.dragged_by(egui::PointerButton::Secondary)
            || resp.dragged_by(egui::PointerButton::Middle)
        {
            let cam = &mut self.doc.view.camera;
            let t = DVec3::from_array(cam.target);
            let shift = proj.unproject_delta(delta, cam.distance, false);
            cam.target = (t - shift).to_array();
        }
        if resp.drag_stopped() && self.view3d.dragging.take().is_some() {
            self.history.commit(&self.doc);
        }
        if resp.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                let cam = &mut self.doc.view.camera;
                cam.distance = (cam.distance * (-scroll as f64 * 0.003).exp()).clamp(0.05, 100.0);
            }
        }
        let proj = Projector::new(&self.doc.view.camera, rect);

        // --- drawing
        let iso = Some(Color32::from_black_alpha(70));
        if ffd {
            for (v, vol) in self.doc.volumes.iter().enumerate() {
                let [r, g, b] = vol.color.unwrap_or([200, 170, 120]);
                if let Some(d) = self.composer.deformed.get(v) {
                    let meshes = if self.show_approx_ffd {
                        &d.approx
                    } else {
                        &d.exact
                    };
                    // Sort whole patches far-to-near, then triangles within each.
                    let mut order: Vec<(f64, usize)> = meshes
                        .iter()
                        .enumerate()
                        .map(|(k, m)| {
                            let c = m.points.iter().copied().sum::<DVec3>()
                                / m.points.len().max(1) as f64;
                            (proj.project(c).map_or(0.0, |x| x.1), k)
                        })
                        .collect();
                    order.sort_by(|a, b| b.0.total_cmp(&a.0));
                    for (_, k) in order {
                        draw_mesh(
                            &painter,
                            &proj,
                            &meshes[k],
                            Color32::from_rgb(r, g, b),
                            None,
                        );
                    }
                }
            }
        } else {
            for (s, surf) in self.doc.surfaces.iter().enumerate() {
                let [r, g, b] = surf.color.unwrap_or([110, 160, 210]);
                if let Some(m) = self.composer.meshes.get(s) {
                    draw_mesh(&painter, &proj, m, Color32::from_rgb(r, g, b), iso);
                }
            }
            // Composed curves: exact, from blossom::compose.
            for (i, c) in self.doc.curves.iter().enumerate() {
                let col = super::domain::curve_color(c, i);
                if let Some(Ok(k)) = self.composer.curves.get(i) {
                    let line: Vec<Pos2> = k
                        .samples
                        .iter()
                        .filter_map(|&p| proj.project(p).map(|x| x.0))
                        .collect();
                    let w = if self.active_curve == Some(i) {
                        4.0
                    } else {
                        3.0
                    };
                    painter.add(egui::Shape::line(line, Stroke::new(w, col)));
                    for b in &k.breakpoints {
                        if let Some((q, _)) = proj.project(b.point) {
                            painter.circle_stroke(q, 4.0, Stroke::new(1.5, visuals.text_color()));
                            painter.text(
                                q + egui::vec2(6.0, 4.0),
                                egui::Align2::LEFT_TOP,
                                format!("C{}", b.continuity),
                                egui::FontId::proportional(11.0),
                                visuals.text_color(),
                            );
                        }
                    }
                    if self.doc.view.show_composed_nets {
                        let poly: Vec<Pos2> = k
                            .points
                            .iter()
                            .filter_map(|&p| proj.project(p).map(|x| x.0))
                            .collect();
                        painter.add(egui::Shape::dashed_line(
                            &poly,
                            Stroke::new(1.0, col.gamma_multiply(0.8)),
                            5.0,
                            3.0,
                        ));
                        for q in poly {
                            painter.circle_filled(q, 2.5, col);
                        }
                    }
                }
            }
        }
        // Control nets and handles.
        if self.doc.view.show_nets {
            let net_col = visuals.text_color().gamma_multiply(0.55);
            let objects: Vec<&ObjectJson> = if ffd {
                self.doc.volumes.iter().map(|v| &v.lattice).collect()
            } else {
                self.doc.surfaces.iter().map(|s| &s.object).collect()
            };
            for obj in objects {
                if let Some((deg, pts)) = tensor_points(obj) {
                    for (a, b) in net_edges(&deg) {
                        if let (Some((p, _)), Some((q, _))) =
                            (proj.project(pts[a]), proj.project(pts[b]))
                        {
                            painter.line_segment([p, q], Stroke::new(1.0, net_col));
                        }
                    }
                }
            }
            let font = egui::FontId::proportional(11.0);
            for (h, p) in &handles {
                if let Some((q, _)) = proj.project(*p) {
                    let selected = matches!(
                        (h, self.selection),
                        (Handle::Surface(s, k), Some(Selection::SurfacePoint { surface, point }))
                            if *s == surface && *k == point
                    ) || self.view3d.dragging == Some(*h);
                    painter.circle_filled(q, 4.0, Color32::from_rgb(250, 210, 90));
                    if selected {
                        painter.circle_stroke(q, 7.0, Stroke::new(2.0, visuals.text_color()));
                    }
                    if self.doc.view.show_labels
                        && let Handle::Surface(s, k) = h
                        && let Some(net) = self.doc.surface_net(*s)
                    {
                        let m = net.degree.1 + 1;
                        painter.text(
                            q + egui::vec2(6.0, -6.0),
                            egui::Align2::LEFT_BOTTOM,
                            format!("b{}{}", k / m, k % m),
                            font.clone(),
                            visuals.text_color(),
                        );
                    }
                }
            }
        }
        // Teaching overlay: auxiliary points of the selected stage.
        self.teaching_overlay(&painter, &proj);
        // Axes and title.
        let o = proj.project(DVec3::ZERO);
        for (axis, col, name) in [
            (DVec3::X, Color32::from_rgb(220, 80, 80), "x"),
            (DVec3::Y, Color32::from_rgb(80, 200, 80), "y"),
            (DVec3::Z, Color32::from_rgb(90, 130, 240), "z"),
        ] {
            if let (Some((a, _)), Some((b, _))) = (o, proj.project(axis * 0.2)) {
                painter.line_segment([a, b], Stroke::new(1.5, col));
                painter.text(
                    b,
                    egui::Align2::LEFT_BOTTOM,
                    name,
                    egui::FontId::proportional(11.0),
                    col,
                );
            }
        }
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            if ffd {
                "Free-form deformation — drag lattice points; drag: orbit · right-drag: pan · wheel: zoom"
            } else {
                "Surface — drag control points (Shift: depth); drag: orbit · right-drag: pan · wheel: zoom"
            },
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
        // View presets.
        let bar = Rect::from_min_size(
            rect.left_bottom() + egui::vec2(8.0, -30.0),
            egui::vec2(rect.width() - 16.0, 24.0),
        );
        ui.scope_builder(egui::UiBuilder::new().max_rect(bar), |ui| {
            ui.horizontal(|ui| {
                let cam = &mut self.doc.view.camera;
                let preset = |cam: &mut Camera, yaw: f64, pitch: f64| {
                    cam.yaw = yaw;
                    cam.pitch = pitch;
                };
                if ui.small_button("Reset").clicked() {
                    *cam = Camera::default();
                }
                if ui.small_button("Top").clicked() {
                    preset(cam, -std::f64::consts::FRAC_PI_2, 1.55);
                }
                if ui.small_button("Front").clicked() {
                    preset(cam, -std::f64::consts::FRAC_PI_2, 0.0);
                }
                if ui.small_button("Side").clicked() {
                    preset(cam, 0.0, 0.0);
                }
                if ui.small_button("Iso").clicked() {
                    preset(cam, -0.6, 0.55);
                }
            });
        });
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
