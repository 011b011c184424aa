//! The inspector (left panel): the surface (degree elevation, rational toggle), the domain
//! curves, exact numeric editing of the selected control point, free-form deformation
//! options, and the teaching view of Lasser's construction (Figs. 2c–2f) with an animated de
//! Casteljau evaluation of the composed curve.

use super::command::Command;
use super::{DONE, EditorApp, Selection};
use crate::document::{CurveNet, Surface, TeachingView, Workspace};
use crate::format::{Num, ObjectJson, TensorJson};
use crate::picture::teaching::TeachingPicture;
use blossom::tensor::TensorMap;
use blossom_render::text::indices;
use eframe::egui;

/// Cached data of the teaching view (its settings live in the document's view settings).
#[derive(Debug, Clone)]
pub struct TeachingState {
    /// Animate the de Casteljau parameter.
    pub play: bool,
    /// What the overlay draws besides the auxiliary points (Fig. 2d nets, Fig. 2f
    /// combination, de Casteljau at t).
    pub picture: TeachingPicture,
}

impl Default for TeachingState {
    fn default() -> Self {
        TeachingState {
            play: false,
            picture: TeachingPicture {
                de_casteljau: true,
                ..TeachingPicture::default()
            },
        }
    }
}

impl EditorApp {
    pub(super) fn inspector(&mut self, ui: &mut egui::Ui) {
        let before = self.doc.clone();
        ui.heading("Scene");
        ui.horizontal(|ui| {
            let label = ui.label("Title");
            let w = ui.available_width();
            ui.add(egui::TextEdit::singleline(&mut self.doc.title).desired_width(w))
                .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            let label = ui.label("Caption");
            let w = ui.available_width();
            ui.add(egui::TextEdit::singleline(&mut self.doc.caption).desired_width(w))
                .on_hover_text("What the scene illustrates; drawn under exported pictures")
                .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            ui.selectable_value(
                &mut self.doc.view.workspace,
                Workspace::Composition,
                "Composition",
            )
            .on_hover_text(Command::Composition.tooltip());
            ui.selectable_value(&mut self.doc.view.workspace, Workspace::Ffd, "FFD")
                .on_hover_text(Command::Ffd.tooltip());
            ui.selectable_value(
                &mut self.doc.view.workspace,
                Workspace::Triangles,
                "Triangles",
            )
            .on_hover_text(Command::Triangles.tooltip());
        });
        ui.separator();
        super::workspace::of(self.doc.view.workspace).inspector(self, ui);
        // Inspector edits: one undo step per completed interaction (the pending snapshot is
        // committed when the pointer is released and no field has keyboard focus).
        if self.doc.differs_beyond_view(&before)
            && !self.gesture_in_progress()
            && self.history().last() != Some(&before)
        {
            self.begin_gesture_from(&before, "edit");
        }
    }

    pub(super) fn surface_inspector(&mut self, ui: &mut egui::Ui) {
        ui.strong("Surface");
        let Some(net) = self.doc.surface_net(0) else {
            self.spline_surface_inspector(ui);
            return;
        };
        ui.label(format!(
            "degree ({}, {}), {} control points, {}",
            net.degree.0,
            net.degree.1,
            net.points.len(),
            if net.weights.is_some() {
                "rational"
            } else {
                "polynomial"
            }
        ));
        ui.horizontal(|ui| {
            for (c, name) in [
                (Command::ElevateU, "Elevate u"),
                (Command::ElevateV, "Elevate v"),
            ] {
                if ui.button(name).on_hover_text(c.tooltip()).clicked() {
                    self.run_command(c);
                }
            }
        });
        ui.horizontal(|ui| {
            ui.label("New flat net");
            let id = egui::Id::unique("blossom_flat_degree");
            let mut deg: (usize, usize) = ui.data(|d| d.get_temp(id)).unwrap_or((3, 3));
            ui.add(egui::DragValue::new(&mut deg.0).range(1..=12).prefix("l "));
            ui.add(egui::DragValue::new(&mut deg.1).range(1..=12).prefix("m "));
            ui.data_mut(|d| d.insert_temp(id, deg));
            if ui
                .button("Replace")
                .on_hover_text(
                    "replace the surface by a flat net of degree (l, m) over the unit square \
                     (undoable); the domain curves stay",
                )
                .clicked()
            {
                self.edit("replace the surface", |app| {
                    app.doc.surfaces[0] = flat_surface(deg.0, deg.1, app.doc.surfaces[0].color);
                    app.selection = None;
                    DONE
                });
            }
        });
        self.rational_toggle(ui, net.weights.is_some());
    }

    /// A B-spline surface (Lasser §V): its degrees, knots and cells, and the rational toggle.
    /// Its control points are dragged in the 3-D view and edited exactly below.
    fn spline_surface_inspector(&mut self, ui: &mut egui::Ui) {
        let Some(sp) = self.doc.spline_surface(0) else {
            ui.label("no tensor-product surface in this scene");
            return;
        };
        ui.label(sp.summary());
        let fmt = |k: &[f64]| {
            k.iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        ui.label(format!(
            "knots u: {}\nknots v: {}",
            fmt(&sp.knots.0),
            fmt(&sp.knots.1)
        ));
        self.rational_toggle(ui, sp.weights.is_some());
    }

    /// The rational checkbox of surface 0 (one undo step).
    fn rational_toggle(&mut self, ui: &mut egui::Ui, mut rational: bool) {
        if ui
            .checkbox(&mut rational, "Rational (weights)")
            .on_hover_text("turning weights on starts with all weights 1 (the same surface)")
            .changed()
        {
            self.edit("weights", |app| {
                app.doc.set_surface_rational(0, rational);
                DONE
            });
        }
    }

    pub(super) fn elevate_surface(&mut self, dir: usize) {
        let Some(net) = self.doc.surface_net(0) else {
            return;
        };
        let Ok(map) = crate::picture::derived::surface_map(&net) else {
            return;
        };
        let elevated = match &map {
            TensorMap::Polynomial(n) => n.elevate(dir, 1).map(TensorMap::from),
            TensorMap::Rational(r) => r.elevate(dir, 1).map(TensorMap::from),
        };
        match elevated {
            Ok(m) => {
                let dim = net.dim;
                let points = m
                    .points()
                    .iter()
                    .map(|p| p.to_array().into_iter().take(dim).map(Num::Float).collect())
                    .collect();
                self.edit("cannot elevate", |app| {
                    app.doc.surfaces[0].object = ObjectJson::Tensor(TensorJson {
                        degree: m.degree().to_vec(),
                        points,
                        weights: m.weights().map(|w| w.into_iter().map(Num::Float).collect()),
                    });
                    app.selection = None;
                    DONE
                });
            }
            Err(e) => self.error(format!("cannot elevate: {e}")),
        }
    }

    pub(super) fn curves_inspector(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.strong("Domain curves");
            if ui
                .button("New curve")
                .on_hover_text(Command::NewCurve.tooltip())
                .clicked()
            {
                self.run_command(Command::NewCurve);
            }
        });
        let mut delete = None;
        for i in 0..self.doc.curves.len() {
            let net = self.doc.curve_net(i);
            ui.horizontal(|ui| {
                let c = &mut self.doc.curves[i];
                let mut rgb = c.color.unwrap_or(super::domain::PALETTE[i % 6]);
                if ui.color_edit_button_srgb(&mut rgb).changed() {
                    c.color = Some(rgb);
                }
                let deg = net.as_ref().map_or(0, CurveNet::degree);
                let composed = match self.derived.curves.get(i) {
                    Some(Ok(k)) => format!(", composed {}", k.degree),
                    _ => String::new(),
                };
                let text = format!("{} (degree {deg}{composed})", c.name);
                // The delete button at the right edge, the name in the width left (cut short
                // where it would widen the panel; the whole of it shows on hover).
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    if ui
                        .small_button("delete")
                        .on_hover_text("delete this curve")
                        .clicked()
                    {
                        delete = Some(i);
                    }
                    let name = ui
                        .add(
                            egui::Button::selectable(self.active_curve == Some(i), &text)
                                .truncate(),
                        )
                        .on_hover_text(&text);
                    if name.clicked() {
                        self.active_curve = Some(i);
                        self.new_curve_pending = false;
                    }
                });
            });
        }
        if let Some(i) = delete {
            self.edit("delete the curve", |app| {
                app.doc.curves.remove(i);
                app.selection = None;
                app.active_curve = app.doc.curves.len().checked_sub(1);
                DONE
            });
        }
        if let Some(i) = self.active_curve
            && let Some(net) = self.doc.curve_net(i)
        {
            ui.horizontal(|ui| {
                let mut spline = net.spline.is_some();
                let mut n = net.clone();
                ui.label("Kind");
                let bez = ui.radio_value(&mut spline, false, "Bézier");
                let bsp = ui
                    .radio_value(&mut spline, true, "B-spline")
                    .on_hover_text("clamped uniform knots; composed by Lasser's §V");
                if bez.changed() || bsp.changed() {
                    n.spline = spline.then(|| {
                        let p = 3.min(n.points.len().saturating_sub(1));
                        (p, crate::document::uniform_clamped_knots(p, n.points.len()))
                    });
                    self.edit("curve kind", |app| {
                        app.doc.set_curve_net(i, &n);
                        DONE
                    });
                }
                if let Some((p, _)) = &net.spline {
                    let mut deg = *p;
                    let max = net.points.len().saturating_sub(1).max(1);
                    if ui
                        .add(
                            egui::DragValue::new(&mut deg)
                                .range(1..=max)
                                .prefix("degree "),
                        )
                        .changed()
                    {
                        let mut n = net.clone();
                        n.spline = Some((
                            deg,
                            crate::document::uniform_clamped_knots(deg, n.points.len()),
                        ));
                        self.doc.set_curve_net(i, &n);
                    }
                }
            });
            let net = self.doc.curve_net(i).unwrap_or(net);
            let mut rational = net.weights.is_some();
            if ui
                .checkbox(&mut rational, "Rational curve (weights)")
                .on_hover_text(
                    "give the domain curve's control points weights: a rational curve on a \
                     (rational) surface composes to a rational curve (Lasser Theorem 3)",
                )
                .changed()
            {
                let mut n = net.clone();
                n.weights = rational.then(|| vec![1.0; n.points.len()]);
                self.edit("curve weights", |app| {
                    app.doc.set_curve_net(i, &n);
                    DONE
                });
            }
            if let Some(Ok(k)) = self.derived.curves.get(i)
                && !k.breakpoints.is_empty()
            {
                let marks: Vec<String> = k
                    .breakpoints
                    .iter()
                    .map(|b| {
                        let c = blossom_render::text::script(&b.continuity.to_string(), false);
                        format!("t = {:.3}: C{c}", b.t)
                    })
                    .collect();
                ui.label(format!("composed B-spline knots: {}", marks.join(", ")));
            }
            if let Some(Ok(k)) = self.derived.curves.get(i) {
                ui.label(format!(
                    "composed: degree {} = (l+m)·N, {} points\nmax |C(t) − F(K(t))| = {:.2e}\ncompose time {}",
                    k.degree,
                    k.points.len(),
                    k.deviation,
                    super::ms_text(k.compose_ms, 3)
                ));
            } else if let Some(Err(e)) = self.derived.curves.get(i) {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
        }
    }

    pub(super) fn point_inspector(&mut self, ui: &mut egui::Ui) {
        ui.strong("Selected point");
        match self.selection {
            Some(Selection::CurvePoint { curve, point }) => {
                let Some(mut net) = self.doc.curve_net(curve) else {
                    return;
                };
                ui.label(format!("{} · k{point}", self.doc.curves[curve].name));
                let mut changed = false;
                let p = &mut net.points[point];
                ui.horizontal(|ui| {
                    changed |= ui
                        .add(
                            egui::DragValue::new(&mut p.x)
                                .speed(0.002)
                                .range(0.0..=1.0)
                                .prefix("u "),
                        )
                        .changed();
                    changed |= ui
                        .add(
                            egui::DragValue::new(&mut p.y)
                                .speed(0.002)
                                .range(0.0..=1.0)
                                .prefix("v "),
                        )
                        .changed();
                });
                if let Some(w) = &mut net.weights {
                    changed |= ui
                        .add(
                            egui::DragValue::new(&mut w[point])
                                .speed(0.01)
                                .range(0.01..=100.0)
                                .prefix("weight "),
                        )
                        .changed();
                }
                if changed {
                    self.doc.set_curve_net(curve, &net);
                }
                if ui.button("Delete point").clicked() {
                    self.delete_selected();
                }
            }
            Some(Selection::SurfacePoint { surface, point }) => {
                self.surface_point_inspector(ui, surface, point);
            }
            None => {
                ui.label("click a control point (domain or 3-D view)");
            }
        }
    }

    /// Exact numeric editing of control point `point` of the Bézier or B-spline surface
    /// `surface`: one field per coordinate (and the weight of a rational net) that takes a
    /// decimal or a fraction ("0.25", "1/3", "-2e-3") and keeps it exact in the document;
    /// Enter (or leaving the field) makes one undo step. (Coarse changes: drag the point in
    /// the 3-D view.)
    fn surface_point_inspector(&mut self, ui: &mut egui::Ui, surface: usize, point: usize) {
        let Some(ctl) = self.doc.surface_control(surface) else {
            return;
        };
        let Some(row) = ctl.points.get(point).cloned() else {
            return;
        };
        let weight = ctl.weights.and_then(|w| w.get(point)).cloned();
        let kind = match self.doc.surfaces[surface].object {
            ObjectJson::Bspline(_) => "B-spline surface",
            _ => "surface",
        };
        ui.label(format!(
            "{kind} · b{}{} (exact: decimals or fractions such as 1/3)",
            point / ctl.cols,
            point % ctl.cols
        ));
        let mut typed: Vec<(usize, String)> = Vec::new();
        egui::Grid::new("blossom_point_fields")
            .num_columns(2)
            .show(ui, |ui| {
                for (c, value) in row.iter().enumerate() {
                    let name = ["x", "y", "z"].get(c).copied().unwrap_or("?");
                    let id = egui::Id::unique(("blossom_surface_coord", surface, point, c));
                    if let Some(t) = exact_field(ui, id, name, value) {
                        typed.push((c, t));
                    }
                    ui.end_row();
                }
                if let Some(w) = &weight {
                    let id = egui::Id::unique(("blossom_surface_weight", surface, point));
                    if let Some(t) = exact_field(ui, id, "weight", w) {
                        typed.push((3, t));
                    }
                    ui.end_row();
                }
            });
        let set = |doc: &mut crate::document::Document, c: usize, n: Num| {
            if c == 3 {
                doc.set_surface_weight(surface, point, n)
            } else {
                doc.set_surface_coordinate(surface, point, c, n)
            }
        };
        for (c, text) in typed {
            match parse_num(&text) {
                Ok(n) => {
                    self.edit("control point", |app| {
                        if set(&mut app.doc, c, n) {
                            Ok(())
                        } else {
                            Err("a weight must be positive")
                        }
                    });
                }
                Err(e) => self.error(format!("not a number: {e}")),
            }
        }
    }

    pub(super) fn ffd_inspector(&mut self, ui: &mut egui::Ui) {
        ui.strong("Free-form deformation");
        if self.doc.volumes.is_empty() {
            ui.label("this scene has no lattice: open File > Examples");
            return;
        }
        ui.checkbox(&mut self.show_approx_ffd, "Show the approximate FFD")
            .on_hover_text(Command::ApproxFfd.tooltip());
        for (i, v) in self.doc.volumes.iter().enumerate() {
            if let Some(d) = self.derived.deformed.get(i) {
                let lat = match &v.lattice {
                    ObjectJson::Tensor(t) => format!("{:?}", t.degree),
                    _ => "?".into(),
                };
                ui.label(format!(
                    "{}: degree {lat}, {} embedded patch(es)",
                    v.name,
                    v.embedded.len()
                ));
                if let Some(e) = &d.error {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
                if let Some(&(a, b)) = d.degrees.first() {
                    ui.label(format!("exact deformed degree ({a}, {b})"));
                }
                ui.label(format!(
                    "compose {} · approximate FFD error {:.3e}",
                    super::ms_text(d.compose_ms, 2),
                    d.approx_error
                ));
            }
        }
    }

    pub(super) fn teaching_inspector(&mut self, ui: &mut egui::Ui) {
        let mut on = self.doc.view.teaching.is_some();
        ui.checkbox(&mut on, "Teaching view (Lasser Figs. 2c–2f)")
            .on_hover_text(
                "Lasser's construction step by step: the auxiliary nets of each stage (Figs. \
                 2c–2e), and each composed control point B₀, B₁, … as a convex combination of the \
                 last stage's points (Fig. 2f)",
            );
        if !on {
            self.doc.view.teaching = None;
            self.teaching = None;
            return;
        }
        if self.doc.view.teaching.is_none() {
            self.doc.view.teaching = Some(TeachingView::default());
        }
        // The construction is a derived result, computed with the others.
        self.derived.update_teaching(&self.doc, self.active_curve);
        let view = self
            .doc
            .view
            .teaching
            .get_or_insert_with(TeachingView::default);
        let st = self.teaching.get_or_insert_with(TeachingState::default);
        match &self.derived.teaching {
            None => {
                ui.label("select a domain curve");
            }
            Some(Err(e)) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
            Some(Ok(t)) => {
                let last = t.stages.len().saturating_sub(1);
                view.stage = view.stage.min(last);
                ui.add(egui::Slider::new(&mut view.stage, 0..=last).text("stage"))
                    .on_hover_text(
                        "stage s: s de Casteljau steps in each direction of the surface at the \
                         curve's blossom arguments (0: the net of F, Fig. 2b; 1: Fig. 2c; the \
                         last: the points of Fig. 2e)",
                    );
                let stage = &t.stages[view.stage];
                ui.label(format!(
                    "α = {:?}: {} auxiliary net(s) of degree ({}, {})",
                    stage.alpha,
                    stage.nets.len(),
                    stage.nets.first().map_or(0, |n| n.net.degree()[0]),
                    stage.nets.first().map_or(0, |n| n.net.degree()[1]),
                ));
                egui::ScrollArea::vertical()
                    .max_height(120.0)
                    .id_salt("aux")
                    .show(ui, |ui| {
                        for n in stage.nets.iter().take(200) {
                            ui.label(format!("{} ×{}", indices(&n.label), n.multiplicity));
                        }
                    });
                let nc = t.combinations.len().saturating_sub(1);
                view.combination = view.combination.min(nc);
                ui.add(egui::Slider::new(&mut view.combination, 0..=nc).text("composed point"))
                    .on_hover_text(
                        "which composed control point B₀, B₁, … (Lasser's B_R) to write as a \
                         convex combination of the last stage's points",
                    );
                if let Some(c) = t.combinations.get(view.combination) {
                    // The weights are ratios of multinomials: shown as the paper writes them,
                    // fractions over their common denominator (1/6, 4/6, 1/6).
                    let ws: Vec<f64> = c.terms.iter().map(|(_, w)| *w).collect();
                    let fr = crate::picture::teaching::fractions(&ws);
                    let terms: Vec<String> = c
                        .terms
                        .iter()
                        .zip(&fr)
                        .take(8)
                        .map(|((k, _), w)| {
                            format!("{w}·{}", indices(&t.stages[last].nets[*k].label))
                        })
                        .collect();
                    let index: Vec<String> = c.index.iter().map(|i| i.to_string()).collect();
                    ui.label(format!(
                        "B{} = {}{}",
                        crate::picture::figures::script(&index.join(""), true),
                        terms.join(" + "),
                        if c.terms.len() > 8 { " + …" } else { "" }
                    ));
                }
                ui.horizontal(|ui| {
                    ui.checkbox(&mut st.picture.nets, "nets (Fig. 2d)")
                        .on_hover_text(
                            "draw the stage's auxiliary nets, each named by its blossom arguments",
                        );
                    ui.checkbox(&mut st.picture.combination, "weights (Fig. 2f, last stage)")
                        .on_hover_text(
                            "at the last stage, write the chosen composed point's convex-\
                             combination weight next to each point it uses",
                        );
                });
                ui.separator();
                ui.checkbox(&mut st.picture.de_casteljau, "de Casteljau at t")
                    .on_hover_text(
                        "the de Casteljau construction of the composed curve at parameter t: \
                         its point is the surface's point over the domain curve's point",
                    );
                ui.horizontal(|ui| {
                    ui.add(egui::Slider::new(&mut view.t, 0.0..=1.0).text("t"))
                        .on_hover_text("the curve parameter of the de Casteljau construction");
                    ui.checkbox(&mut st.play, "animate")
                        .on_hover_text("sweep t from 0 to 1 over and over");
                });
                if st.play {
                    let dt = ui.input(|i| i.stable_dt).min(0.1) as f64;
                    view.t = (view.t + dt * 0.2) % 1.0;
                    ui.ctx().request_repaint();
                }
            }
        }
    }
}

/// The text of a document number: an exact one as a fraction ("1/3", "5"), a float in the
/// shortest form that reads back to the same `f64`.
pub fn num_text(n: &Num) -> String {
    match n {
        Num::Float(x) => format!("{x}"),
        Num::Exact(q) if num_traits::One::is_one(q.denom()) => q.numer().to_string(),
        Num::Exact(q) => format!("{}/{}", q.numer(), q.denom()),
    }
}

/// A typed number ("0.25", "1/3", "-2e-3"): a float where the value is one exactly (so files
/// keep plain numbers), else the exact rational.
pub fn parse_num(text: &str) -> Result<Num, String> {
    let q = Num::parse_exact(text).map_err(|e| e.0)?;
    let x = crate::format::rational_to_f64(&q);
    Ok(match num_rational::BigRational::from_float(x) {
        Some(back) if back == q => Num::Float(x),
        _ => Num::Exact(q),
    })
}

/// A labelled text field showing `value` ([`num_text`]); returns the typed text when the
/// user leaves the field (Enter, Tab, a click elsewhere) after changing it.
fn exact_field(ui: &mut egui::Ui, id: egui::Id, name: &str, value: &Num) -> Option<String> {
    let shown = num_text(value);
    let buf = id.with("text");
    let mut text: String = ui
        .data(|d| d.get_temp(buf))
        .unwrap_or_else(|| shown.clone());
    let label = ui.label(name);
    let r = ui
        .add(
            egui::TextEdit::singleline(&mut text)
                .id(id)
                .desired_width(90.0),
        )
        .labelled_by(label.id);
    if r.has_focus() {
        ui.data_mut(|d| d.insert_temp(buf, text));
        return None;
    }
    ui.data_mut(|d| d.remove::<String>(buf));
    (r.lost_focus() && text.trim() != shown).then_some(text)
}

/// A flat (z = 0) net of degree (l, m) over the unit square.
pub fn flat_surface(l: usize, m: usize, color: Option<crate::document::Rgb>) -> Surface {
    let mut points = Vec::new();
    for i in 0..=l {
        for j in 0..=m {
            points.push(vec![
                Num::Float(i as f64 / l as f64),
                Num::Float(j as f64 / m as f64),
                Num::Float(0.0),
            ]);
        }
    }
    Surface {
        name: "surface".into(),
        object: ObjectJson::Tensor(TensorJson {
            degree: vec![l, m],
            points,
            weights: None,
        }),
        color,
    }
}
