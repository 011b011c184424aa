//! The triangles workspace's inspector: triangulation, degree and smoothness, the dimension
//! panel, display switches, Clough–Tocher and scattered data; and the examples.

use super::{Tool, TrianglesState};
use crate::document::{
    CloughTocherSettings, CtEdgeRule, CtJoins, CtScheme, MeshCurve, SceneTriangulation,
    SurfaceShading, Workspace,
};
use crate::format::{Num, ObjectJson, TensorJson};
use crate::gui::EditorApp;
use crate::gui::command::Command;
use blossom::glam::DVec2;
use blossom::triangle::dimension::DimensionReport;
use blossom::triangle::scattered::Source;
use blossom_render::text::{indices, script};
use eframe::egui;

/// The highest degree the degree slider offers (a file with more keeps its degree): the
/// sparse projector keeps drags interactive there (see `docs/PERFORMANCE.md`).
pub const MAX_EDITOR_DEGREE: usize = 15;

/// What the Clough–Tocher panel says when C² interpolates values alone.
pub const C2_FROM_VALUES: &str = "C² from values alone needs dense data: it also uses the second \
    and third derivatives estimated at each vertex (cubic fits that agree along the edges; \
    at the hull the data lie on one side only), which C¹ ignores. Near the hull, and \
    everywhere when the points are few, C¹ can be the more accurate; with exact data, or \
    inside a dense point set, C² is.";

/// Test functions offered for Clough–Tocher and scattered data: (name, `source` JSON).
pub const TEST_FUNCTIONS: [(&str, &str); 5] = [
    ("Franke", r#""franke""#),
    (
        "x³ − 2xy² + y/2 (cubic)",
        r#"{"terms":[[1,3,0],[-2,1,2],[0.5,0,1]]}"#,
    ),
    ("x² + y² (quadratic)", r#"{"terms":[[1,2,0],[1,0,2]]}"#),
    (
        "x⁶ + y⁶ − 2x³y³ (sextic)",
        r#"{"terms":[[1,6,0],[1,0,6],[-2,3,3]]}"#,
    ),
    ("x + y/2 (plane)", r#"{"terms":[[1,1,0],[0.5,0,1]]}"#),
];

/// The examples the workspace can create.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Example {
    /// Six points, Delaunay, cubic C¹ patches with Franke heights and a curve across.
    Cubic,
    /// Morgan–Scott's triangulation at its symmetric position (exact coordinates): dim S_2^1
    /// is 7, one more than Theorem 11 and the lower bound.
    MorganScott,
    /// A convex quadrilateral with both diagonals (Farin's excluded case): dim S_2^1 = 8,
    /// Theorem 11 says 7.
    Quadrilateral,
    /// A Clough–Tocher split of one triangle with Franke data, Fig. 9 step by step.
    CloughTocher,
    /// Scattered data (Franke values at 40 points) with the C¹ interpolant.
    Scattered,
}

impl Example {
    /// Every example with its button label.
    pub const ALL: [(Example, &'static str); 5] = [
        (Example::Cubic, "Cubic C¹ patches"),
        (Example::MorganScott, "Morgan–Scott"),
        (Example::Quadrilateral, "Quadrilateral + diagonals"),
        (Example::CloughTocher, "Clough–Tocher split"),
        (Example::Scattered, "Scattered data"),
    ];
}

pub(super) fn source(i: usize) -> serde_json::Value {
    serde_json::from_str(TEST_FUNCTIONS[i % TEST_FUNCTIONS.len()].1).unwrap_or_default()
}

fn franke() -> Source {
    Source::Franke
}

/// A deterministic pseudo-random number in [0, 1).
fn next(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

impl EditorApp {
    /// Adds an example triangulation, makes it active and shows the triangles workspace.
    pub fn tri_new_example(&mut self, e: Example) {
        let f = franke();
        let t = match e {
            Example::Cubic => {
                let pts = [
                    DVec2::new(0.0, 0.0),
                    DVec2::new(1.0, 0.0),
                    DVec2::new(0.0, 1.0),
                    DVec2::new(1.0, 1.0),
                    DVec2::new(0.35, 0.4),
                    DVec2::new(0.7, 0.62),
                ];
                let mut t = SceneTriangulation::from_points(&pts);
                t.name = "cubic C¹ patches".into();
                t.values = Some(pts.iter().map(|p| Num::Float(f.value(*p))).collect());
                t.degree = Some(3);
                t.smoothness = 1;
                t.triangles = blossom::triangle::mesh::delaunay_triangles(&pts).unwrap_or_default();
                t.curves.push(MeshCurve {
                    name: "curve".into(),
                    object: ObjectJson::Tensor(TensorJson {
                        degree: vec![2],
                        points: vec![
                            vec![Num::Float(0.1), Num::Float(0.15)],
                            vec![Num::Float(0.9), Num::Float(0.3)],
                            vec![Num::Float(0.45), Num::Float(0.9)],
                        ],
                        weights: None,
                    }),
                    color: None,
                });
                t
            }
            // The data's one home is the scene file of each (assets/theorem11-*.json).
            Example::MorganScott => crate::picture::figures::theorem11_example(false)
                .unwrap_or_else(|| SceneTriangulation::from_points(&[])),
            Example::Quadrilateral => crate::picture::figures::theorem11_example(true)
                .unwrap_or_else(|| SceneTriangulation::from_points(&[])),
            Example::CloughTocher => {
                let pts = [
                    DVec2::new(0.05, 0.05),
                    DVec2::new(0.95, 0.15),
                    DVec2::new(0.4, 0.95),
                ];
                let mut t = SceneTriangulation::from_points(&pts);
                t.name = "Clough–Tocher split".into();
                t.triangles = vec![[0, 1, 2]];
                t.clough_tocher = Some(CloughTocherSettings {
                    scheme: CtScheme::C1,
                    edge: Some(CtEdgeRule::Data),
                    source: Some(source(0)),
                    split: Some(0),
                    step: Some(1),
                    ..Default::default()
                });
                t
            }
            Example::Scattered => {
                let mut seed = 7;
                let pts: Vec<DVec2> = (0..40)
                    .map(|_| DVec2::new(next(&mut seed), next(&mut seed)))
                    .collect();
                let mut t = SceneTriangulation::from_points(&pts);
                t.name = "scattered data".into();
                t.values = Some(pts.iter().map(|p| Num::Float(f.value(*p))).collect());
                t.clough_tocher = Some(CloughTocherSettings {
                    scheme: CtScheme::C1,
                    reference: Some(source(0)),
                    ..Default::default()
                });
                t
            }
        };
        let added = self.edit("example", |app| {
            app.doc.triangulations.push(t);
            app.triangles.active = app.doc.triangulations.len() - 1;
            app.doc.view.workspace = Workspace::Triangles;
            app.triangles.selected_triangle = None;
            app.triangles.selected_vertex = None;
            app.fit_camera();
            if e == Example::Cubic {
                // The example's ordinates are C¹ already where the projection fails.
                let _ = app.active_triangulation().project();
            }
            crate::gui::DONE
        });
        if added {
            self.info(format!(
                "added the example \"{}\"",
                self.tri().map(|t| t.name.clone()).unwrap_or_default()
            ));
        }
    }

    /// Frames the active triangulation in the 3-D view, keeping the direction of view
    /// ([`EditorApp::frame_view`]).
    pub fn fit_camera(&mut self) {
        let (yaw, pitch) = (self.doc.view.camera.yaw, self.doc.view.camera.pitch);
        self.frame_view(yaw, pitch);
    }

    /// Generates `n` scattered points in [0, 1]² with values of test function `f`
    /// (index into [`TEST_FUNCTIONS`]) and the C¹ or C² interpolant of those values.
    pub fn tri_generate_scattered(&mut self, n: usize, f: usize, scheme: CtScheme) -> bool {
        let src = match crate::format::parse_source(&source(f)) {
            Ok(s) => s,
            Err(e) => {
                self.error(format!("test function: {e}"));
                return false;
            }
        };
        let mut seed = self.triangles.seed;
        self.triangles.seed = self.triangles.seed.wrapping_add(1);
        let pts: Vec<DVec2> = (0..n.max(3))
            .map(|_| DVec2::new(next(&mut seed), next(&mut seed)))
            .collect();
        let mut t = SceneTriangulation::from_points(&pts);
        t.name = format!("{} scattered points", pts.len());
        t.values = Some(pts.iter().map(|p| Num::Float(src.value(*p))).collect());
        t.clough_tocher = Some(CloughTocherSettings {
            scheme,
            reference: Some(source(f)),
            ..Default::default()
        });
        self.edit("scattered data", |app| {
            app.doc.triangulations.push(t);
            app.triangles.active = app.doc.triangulations.len() - 1;
            app.fit_camera();
            crate::gui::DONE
        })
    }

    /// Loads points `x y [z]` (one per line, or a JSON list of `[x, y, z?]`) as a new
    /// triangulation with the C¹ interpolant of the values (zero where none is given).
    pub fn tri_load_points(&mut self, path: &std::path::Path) -> bool {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                self.error(format!("cannot read {}: {e}", path.display()));
                return false;
            }
        };
        let rows: Result<Vec<Vec<f64>>, String> = if text.trim_start().starts_with('[') {
            serde_json::from_str::<Vec<Vec<f64>>>(&text).map_err(|e| format!("invalid JSON: {e}"))
        } else {
            text.lines()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
                .map(|(i, l)| {
                    l.split(|c: char| c.is_whitespace() || c == ',')
                        .filter(|s| !s.is_empty())
                        .map(|s| {
                            s.parse::<f64>()
                                .map_err(|_| format!("line {}: \"{s}\" is not a number", i + 1))
                        })
                        .collect()
                })
                .collect()
        };
        let rows = match rows {
            Ok(r) => r,
            Err(e) => {
                self.error(format!("{}: {e}", path.display()));
                return false;
            }
        };
        if let Some(i) = rows.iter().position(|r| r.len() < 2 || r.len() > 3) {
            self.error(format!(
                "{}: point {i} has {} numbers, expected x y or x y z",
                path.display(),
                rows[i].len()
            ));
            return false;
        }
        let pts: Vec<DVec2> = rows.iter().map(|r| DVec2::new(r[0], r[1])).collect();
        let mut t = SceneTriangulation::from_points(&pts);
        t.name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        t.values = Some(
            rows.iter()
                .map(|r| Num::Float(r.get(2).copied().unwrap_or(0.0)))
                .collect(),
        );
        t.clough_tocher = Some(CloughTocherSettings::default());
        self.edit(&format!("{}", path.display()), |app| {
            app.doc.triangulations.push(t);
            app.triangles.active = app.doc.triangulations.len() - 1;
            app.fit_camera();
            crate::gui::DONE
        })
    }

    /// The inspector of the triangles workspace.
    pub(in crate::gui) fn triangles_inspector(&mut self, ui: &mut egui::Ui) {
        ui.heading("Triangles");
        ui.label("Examples:");
        ui.horizontal_wrapped(|ui| {
            for (e, name) in Example::ALL {
                if ui.small_button(name).clicked() {
                    self.tri_new_example(e);
                }
            }
        });
        if self.doc.triangulations.is_empty() || !self.triangulation_selector(ui) {
            return;
        }
        ui.separator();
        self.plane_tools(ui);
        let Some(t) = self.tri().cloned() else { return };
        ui.label(format!(
            "{} vertices, {} triangles",
            t.points.len(),
            t.effective_triangles().map_or(0, |x| x.len())
        ));
        ui.separator();
        self.patches_rows(ui, &t);
        ui.separator();
        self.display_rows(ui);
        self.continuity_list(ui, t.smoothness);
        ui.separator();
        self.ct_panel(ui, &t);
        ui.separator();
        self.scattered_panel(ui);
    }

    /// The active triangulation's selector and its delete button; false when it was deleted.
    fn triangulation_selector(&mut self, ui: &mut egui::Ui) -> bool {
        let names: Vec<String> = self
            .doc
            .triangulations
            .iter()
            .enumerate()
            .map(|(i, t)| {
                if t.name.is_empty() {
                    super::display_name(i, t)
                } else {
                    format!("{i}: {}", t.name)
                }
            })
            .collect();
        let mut active = self.triangles.active.min(names.len() - 1);
        // A long name is cut with "…" on one line (it would otherwise wrap the box to many
        // lines and squeeze its label into a column of letters); the list shows it whole.
        ui.horizontal(|ui| {
            let name = ui.label("Triangulation");
            egui::ComboBox::from_id_salt("triangulation")
                .selected_text(names[active].clone())
                .width(ui.available_width() - 24.0)
                .truncate()
                .show_ui(ui, |ui| {
                    for (i, n) in names.iter().enumerate() {
                        ui.selectable_value(&mut active, i, n);
                    }
                })
                .response
                .labelled_by(name.id)
                .on_hover_text(&names[active]);
        });
        if active != self.triangles.active {
            self.triangles.active = active;
            self.triangles.selected_vertex = None;
            self.triangles.selected_triangle = None;
            self.fit_camera();
        }
        if ui.small_button("Delete this triangulation").clicked() {
            self.edit("delete", |app| {
                app.doc.triangulations.remove(active);
                app.triangles.active = 0;
                crate::gui::DONE
            });
            return false;
        }
        true
    }

    /// The plane view's tool, Delaunay and the deletion of the selected vertex.
    fn plane_tools(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let st: &mut TrianglesState = &mut self.triangles;
            ui.selectable_value(&mut st.tool, Tool::Vertices, "Vertices")
                .on_hover_text("plane view: click to add a vertex, drag one to move it");
            ui.selectable_value(&mut st.tool, Tool::DrawTriangles, "Draw triangles")
                .on_hover_text("plane view: click three vertices to add the triangle between them");
            ui.selectable_value(&mut st.tool, Tool::Select, "Select")
                .on_hover_text(
                    "plane view: click a triangle (to split it) or an edge (to show the rows of \
                     Theorem 5 across it)",
                );
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.triangles.auto_delaunay, "Auto Delaunay")
                .on_hover_text("triangulate the vertices again (Delaunay) after every edit");
            if ui
                .button("Delaunay")
                .on_hover_text(Command::Delaunay.tooltip())
                .clicked()
            {
                self.run_command(Command::Delaunay);
            }
            if let Some(v) = self.triangles.selected_vertex
                && ui.button(format!("Delete P{v}")).clicked()
            {
                self.edit("cannot delete the vertex", |app| {
                    app.active_triangulation().delete_vertex(v)
                });
            }
        });
    }

    /// Bézier patches on or off, the degree n and the smoothness r (Farin's Theorem 5), and
    /// the dimension of S_n^r.
    fn patches_rows(&mut self, ui: &mut egui::Ui, t: &SceneTriangulation) {
        let mut patches = t.degree.is_some();
        if ui
            .checkbox(&mut patches, "Bézier patches")
            .on_hover_text(
                "a polynomial patch of degree n over every triangle, joined with Cʳ continuity \
                 (Farin's Theorem 5); off: the triangulation alone",
            )
            .changed()
        {
            if patches {
                self.edit("degree 3", |app| app.active_triangulation().set_degree(3));
            } else {
                self.edit("patches", |app| {
                    if let Some(tr) = app.tri_mut() {
                        tr.degree = None;
                        tr.smoothness = 0;
                        tr.ordinates = None;
                    }
                    crate::gui::DONE
                });
            }
        }
        if let Some(n) = t.degree {
            let mut nn = n;
            let mut r = t.smoothness;
            ui.add(egui::Slider::new(&mut nn, 1..=MAX_EDITOR_DEGREE.max(n)).text("degree n"))
                .on_hover_text("the degree of every patch; raising it is exact (degree elevation)");
            if nn != n {
                self.edit(&format!("degree {nn}"), |app| {
                    app.active_triangulation().set_degree(nn)
                });
            }
            ui.add(egui::Slider::new(&mut r, 0..=nn).text("smoothness r"))
                .on_hover_text(
                    "the order of continuity Cʳ across every interior edge (Farin's Theorem 5); \
                     changing it projects the patches onto the space Sₙʳ",
                );
            if r != t.smoothness && nn == n {
                self.edit("smoothness", |app| {
                    app.active_triangulation().set_smoothness(r)
                });
            }
            self.dimension_panel(ui);
        }
    }

    /// What the 3-D view shows of the patches, and the edge whose Theorem 5 rows are marked.
    fn display_rows(&mut self, ui: &mut egui::Ui) {
        let before = self.doc.clone();
        if let Some(tr) = self.tri_mut() {
            let d = &mut tr.display;
            ui.horizontal_wrapped(|ui| {
                ui.checkbox(&mut d.net, "net")
                    .on_hover_text("the Bézier nets of the patches and their ordinates");
                ui.checkbox(&mut d.surface, "surface")
                    .on_hover_text("the patches as shaded surfaces");
                ui.checkbox(&mut d.free, "free/determined").on_hover_text(
                    "colour the ordinates of a minimal determining set (free, blue) apart from \
                     those the Cʳ conditions fix (grey); exact rank",
                );
                ui.checkbox(&mut d.badges, "badges").on_hover_text(
                    "the continuity C^k that each interior edge actually reaches (green: at \
                     least r, red: less), checked on the patches",
                );
            });
            ui.horizontal(|ui| {
                ui.selectable_value(&mut d.shading, SurfaceShading::Lambert, "Shaded")
                    .on_hover_text("diffuse light");
                ui.selectable_value(&mut d.shading, SurfaceShading::Zebra, "Zebra")
                    .on_hover_text(
                        "reflection lines: continuous across a C¹ join, broken at a crease",
                    );
                ui.selectable_value(&mut d.shading, SurfaceShading::Isophote, "Isophotes")
                    .on_hover_text(
                        "bands of equal light: their edges turn smoothly across a C² join and \
                         kink across a join that is only C¹",
                    );
            });
            if let Some([a, b]) = d.join {
                ui.horizontal(|ui| {
                    ui.label(format!("Theorem 5 rows of edge P{a}–P{b}"));
                    if ui.small_button("clear").clicked() {
                        d.join = None;
                    }
                });
            }
        }
        if self.doc != before {
            // The switches changed the document as they were drawn: put it back and make the
            // change through the edit path (one undo step).
            let after = std::mem::replace(&mut self.doc, before);
            self.edit("display", |app| {
                app.doc = after;
                crate::gui::DONE
            });
        }
    }

    /// The continuity each interior edge reaches, red below the smoothness `r` asked for.
    fn continuity_list(&mut self, ui: &mut egui::Ui, r: usize) {
        if let Some(m) = self.active_triangulation().model() {
            let badges = m.badges();
            if !badges.is_empty() {
                ui.collapsing(
                    format!("Continuity ({} interior edges)", badges.len()),
                    |ui| {
                        for b in badges {
                            let txt = match b.report.order {
                                Some(k) => {
                                    indices(&format!("P{}–P{}: C", b.edge[0], b.edge[1]))
                                        + &script(&k.to_string(), false)
                                }
                                None => indices(&format!(
                                    "P{}–P{}: not continuous",
                                    b.edge[0], b.edge[1]
                                )),
                            };
                            let low = b.report.order.is_none_or(|k| k < r);
                            if low {
                                ui.colored_label(egui::Color32::from_rgb(220, 60, 60), txt);
                            } else {
                                ui.label(txt);
                            }
                        }
                    },
                );
            }
        }
    }

    fn dimension_panel(&mut self, ui: &mut egui::Ui) {
        let Some(view) = self.active_triangulation().report() else {
            return;
        };
        if !view.current {
            ui.horizontal(|ui| {
                spinner(ui);
                ui.label("computing the exact dimension…");
            });
        }
        let Some(entry) = view.entry else { return };
        // The previous space's numbers stay, greyed, until the new ones arrive.
        ui.add_enabled_ui(view.current, |ui| match &entry.report {
            Ok(rep) => dimension_rows(ui, rep),
            Err(e) => {
                ui.colored_label(egui::Color32::from_rgb(220, 60, 60), e.clone());
            }
        });
    }

    fn ct_panel(&mut self, ui: &mut egui::Ui, t: &SceneTriangulation) {
        self.ct_switch(ui, t);
        let Some(ct) = t.clough_tocher.clone() else {
            return;
        };
        let mut next = ct.clone();
        Self::ct_scheme_row(ui, t, &ct, &mut next);
        self.ct_guard_row(ui, &mut next);
        Self::ct_data_row(ui, t, &ct, &mut next);
        Self::ct_edge_rule_row(ui, &ct, &mut next);
        self.ct_construction_rows(ui, &mut next);
        if self.ct_vertex_data(ui, t, next.clone()) {
            return;
        }
        if next != ct {
            self.edit("Clough–Tocher", |app| {
                app.active_triangulation()
                    .set_clough_tocher(|c| *c = Some(next))
            });
        }
    }

    /// The switch that gives the triangulation a Clough–Tocher interpolant or takes it away.
    fn ct_switch(&mut self, ui: &mut egui::Ui, t: &SceneTriangulation) {
        let mut on = t.clough_tocher.is_some();
        if ui
            .checkbox(&mut on, "Clough–Tocher interpolant")
            .on_hover_text(
                "split every triangle at its centroid and interpolate the vertex data with a \
                 C¹ cubic (Farin's Theorem 9) or a C² sextic (Theorem 10) spline",
            )
            .changed()
        {
            let has_values = t.values.is_some();
            self.edit("Clough–Tocher", |app| {
                app.active_triangulation().set_clough_tocher(|c| {
                    *c = on.then(|| CloughTocherSettings {
                        source: (!has_values).then(|| source(0)),
                        ..Default::default()
                    })
                })
            });
        }
    }

    /// The scheme: C¹ cubics (Theorem 9) or C² sextics (Theorem 10) on the split.
    fn ct_scheme_row(
        ui: &mut egui::Ui,
        t: &SceneTriangulation,
        ct: &CloughTocherSettings,
        next: &mut CloughTocherSettings,
    ) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut next.scheme, CtScheme::C1, "C¹ (Fig. 9)")
                .on_hover_text(
                    "cubics on the split from values and gradients (V1) and edge data (E1)",
                );
            ui.selectable_value(&mut next.scheme, CtScheme::C2, "C² (Fig. 11)")
                .on_hover_text("sextics on the split from vertex 3-jets (V3) and edge data (E2)");
        });
        if next.scheme == CtScheme::C2 && ct.source.is_none() && t.values.is_some() {
            // Why C² can be less accurate than C¹ on scattered values (docs/MATH.md,
            // "Accuracy from values alone"): it uses the estimated second and third
            // derivatives that C¹ ignores.
            ui.label(
                egui::RichText::new(C2_FROM_VALUES)
                    .small()
                    .color(ui.visuals().weak_text_color()),
            );
        }
    }

    /// For C²: the guard's switch and the edges it joins only C¹ (docs/MATH.md §6.3).
    fn ct_guard_row(&mut self, ui: &mut egui::Ui, next: &mut CloughTocherSettings) {
        if next.scheme != CtScheme::C2 {
            return;
        }
        let mut guarded = next.c2_joins.unwrap_or_default() == CtJoins::Guarded;
        if ui
            .checkbox(&mut guarded, "guard slivers")
            .on_hover_text(
                "on: join C¹ only across the edges where keeping C² would multiply the small \
                 disagreement of the two vertices' data by hundreds or thousands (stars of \
                 nearly collinear lines, e.g. points a few thousandths from the hull); \
                 off: C² across every edge, as Farin states the scheme",
            )
            .changed()
        {
            next.c2_joins = (!guarded).then_some(CtJoins::Strict);
        }
        let (edges, safeguard) = match self.active_triangulation().model() {
            Some(m) => m.ct.as_ref().map_or((Vec::new(), None), |c| {
                (
                    c.interp.c1_edges().to_vec(),
                    c.interp.c2_fallback().cloned(),
                )
            }),
            None => return,
        };
        if let Some(f) = safeguard.filter(|f| !f.triangles.is_empty()) {
            ui.label(
                egui::RichText::new(format!(
                    "safeguard: on {} triangles the C² piece strayed from the C¹ interpolant; \
                     the jets of {} vertices were estimated again, guided by it{}",
                    f.triangles.len(),
                    f.guided.len(),
                    if f.remaining.is_empty() {
                        String::new()
                    } else {
                        format!(" ({} still stray)", f.remaining.len())
                    }
                ))
                .small()
                .color(ui.visuals().weak_text_color()),
            )
            .on_hover_text(
                "with values alone the C² scheme needs second and third derivatives that the \
                 values determine poorly (near the hull, between clusters); where a C² piece \
                 departs from the C¹ interpolant by more than 1.5 times as far as its \
                 vertices' Taylor cubics do, those vertices' derivatives are fitted to the C¹ \
                 interpolant too. The result stays C² (docs/MATH.md §6.3).",
            );
        }
        if edges.is_empty() {
            return;
        }
        let list = edges
            .iter()
            .map(|[a, b]| indices(&format!("P{a}–P{b}")))
            .collect::<Vec<_>>()
            .join(", ");
        ui.label(
            egui::RichText::new(format!(
                "C² across every edge but {} (drawn in magenta): joined C¹ there",
                edges.len()
            ))
            .small()
            .color(ui.visuals().weak_text_color()),
        )
        .on_hover_text(format!(
            "edges joined C¹, where the second derivatives jump: {list}"
        ));
    }

    /// The data interpolated: the vertex values, or a test function.
    fn ct_data_row(
        ui: &mut egui::Ui,
        t: &SceneTriangulation,
        ct: &CloughTocherSettings,
        next: &mut CloughTocherSettings,
    ) {
        let current = ct
            .source
            .as_ref()
            .and_then(|s| TEST_FUNCTIONS.iter().position(|f| source_eq(s, f.1)));
        let label = match current {
            Some(i) => TEST_FUNCTIONS[i].0.to_string(),
            None if ct.source.is_some() => "custom".into(),
            None => "vertex values".into(),
        };
        egui::ComboBox::from_label("data")
            .selected_text(label)
            .show_ui(ui, |ui| {
                if t.values.is_some()
                    && ui
                        .selectable_label(ct.source.is_none(), "vertex values")
                        .clicked()
                {
                    next.source = None;
                    if next.edge == Some(CtEdgeRule::Data) {
                        next.edge = None;
                    }
                }
                for (i, (name, _)) in TEST_FUNCTIONS.iter().enumerate() {
                    if ui.selectable_label(current == Some(i), *name).clicked() {
                        next.source = Some(source(i));
                    }
                }
            });
    }

    /// The C¹ scheme's rule for the cross-boundary derivative at the edge midpoints (E1).
    fn ct_edge_rule_row(
        ui: &mut egui::Ui,
        ct: &CloughTocherSettings,
        next: &mut CloughTocherSettings,
    ) {
        // The edge-rule row stays in place for C² (disabled), so the rows below do not jump.
        let c1 = next.scheme == CtScheme::C1;
        let mut rule = next.edge_rule();
        ui.add_enabled_ui(c1, |ui| {
            ui.horizontal(|ui| {
                ui.label("edge rule").on_hover_text(if c1 {
                    "the cross-boundary derivative at each edge midpoint (Farin's (E1))"
                } else {
                    "C² takes its edge data from the vertex jets: no edge rule"
                });
                if next.source.is_some() {
                    ui.selectable_value(&mut rule, CtEdgeRule::Data, "data")
                        .on_hover_text("taken from the test function: cubic precision");
                }
                ui.selectable_value(&mut rule, CtEdgeRule::NormalLinear, "normal-linear")
                    .on_hover_text(
                        "the normal derivative is linear along the edge (reduced HCT element): \
                         quadratic precision",
                    );
                ui.selectable_value(&mut rule, CtEdgeRule::CentroidLinear, "centroid-linear")
                    .on_hover_text(
                        "the derivative towards the neighbour's centroid is linear along the \
                         edge (affine-invariant): quadratic precision",
                    );
            });
        });
        if c1 && rule != ct.edge_rule() {
            next.edge = Some(rule);
        }
    }

    /// The step-by-step construction of the selected triangle: split, unsplit and the step.
    fn ct_construction_rows(&mut self, ui: &mut egui::Ui, next: &mut CloughTocherSettings) {
        ui.horizontal(|ui| {
            if let Some(s) = self.triangles.selected_triangle
                && ui
                    .button(format!("Split triangle {s}"))
                    .on_hover_text("show the construction of the selected triangle step by step")
                    .clicked()
            {
                next.split = Some(s);
                next.step = Some(1);
            }
            if next.split.is_some()
                && ui
                    .small_button("unsplit")
                    .on_hover_text("leave the step-by-step construction")
                    .clicked()
            {
                next.split = None;
                next.step = None;
            }
        });
        if next.split.is_some() {
            let count = next.step_count();
            let shown = next.step.unwrap_or(count).min(count);
            let mut step = shown;
            ui.horizontal(|ui| {
                if ui.small_button("prev").clicked() && step > 1 {
                    step -= 1;
                }
                ui.add(egui::Slider::new(&mut step, 1..=count).text("step"))
                    .on_hover_text(
                        "the ordinates fixed by the steps up to this one (see the legend)",
                    );
                if ui.small_button("next").clicked() && step < count {
                    step += 1;
                }
            });
            // No step given means all of them: showing the slider at the last step is not an
            // edit (the document stays unmodified until the user moves it).
            if step != shown || next.step.is_some() {
                next.step = Some(step);
            }
        }
        if next.step.is_some_and(|s| s > next.step_count()) {
            next.step = Some(next.step_count());
        }
    }

    /// The selected vertex's value and gradient, edited in place when the interpolant takes
    /// the vertex values (`false`, nothing shown, otherwise).
    fn ct_vertex_data(
        &mut self,
        ui: &mut egui::Ui,
        t: &SceneTriangulation,
        mut next: CloughTocherSettings,
    ) -> bool {
        // Vertex data as handles: the selected vertex's value and gradient.
        if next.source.is_none()
            && let Some(v) = self.triangles.selected_vertex
            && v < t.points.len()
        {
            let mut value = t
                .values_f64()
                .and_then(|x| x.get(v).copied())
                .unwrap_or(0.0);
            let g = next
                .gradients_f64()
                .and_then(|g| g.get(v).map(|g| [g.x, g.y]));
            let mut gr = g.unwrap_or([0.0, 0.0]);
            let mut given = g.is_some();
            ui.horizontal(|ui| {
                let name = ui.label(indices(&format!("P{v}: value")));
                ui.add(egui::DragValue::new(&mut value).speed(0.01))
                    .labelled_by(name.id);
            });
            ui.horizontal(|ui| {
                ui.checkbox(&mut given, "gradient").on_hover_text(
                    "prescribe the gradient at this vertex (off: estimated from the values)",
                );
                let fx = ui.label("fx");
                ui.add_enabled(given, egui::DragValue::new(&mut gr[0]).speed(0.01))
                    .labelled_by(fx.id);
                let fy = ui.label("fy");
                ui.add_enabled(given, egui::DragValue::new(&mut gr[1]).speed(0.01))
                    .labelled_by(fy.id);
            });
            let before = self.doc.clone();
            let np = t.points.len();
            if let Some(tr) = self.tri_mut() {
                if let Some(vals) = tr.values.as_mut()
                    && vals.get(v).map(Num::to_f64) != Some(value)
                {
                    vals[v] = Num::Float(value);
                }
                if given != g.is_some() || (given && Some(gr) != g) {
                    let grads = next.gradients.get_or_insert_with(|| {
                        // Start from the interpolant's own (estimated) gradients.
                        vec![vec![Num::Float(0.0), Num::Float(0.0)]; np]
                    });
                    if given {
                        grads[v] = vec![Num::Float(gr[0]), Num::Float(gr[1])];
                    } else {
                        next.gradients = None;
                    }
                }
                tr.clough_tocher = Some(next.clone());
            }
            if self.doc != before {
                self.begin_gesture_from(&before, "vertex data");
            }
            return true;
        }
        false
    }

    fn scattered_panel(&mut self, ui: &mut egui::Ui) {
        ui.label("Scattered data");
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut self.triangles.scatter_count, 10..=400).text("points"))
                .on_hover_text(
                    "how many random points in the unit square the buttons below generate",
                );
        });
        ui.horizontal(|ui| {
            if ui
                .button("Generate (Franke, C¹)")
                .on_hover_text(
                    "a new triangulation of random points with the values of Franke's test \
                     function, and its C¹ interpolant; the error against the function is shown",
                )
                .clicked()
            {
                let n = self.triangles.scatter_count;
                self.tri_generate_scattered(n, 0, CtScheme::C1);
            }
            if ui
                .button("Generate (Franke, C²)")
                .on_hover_text("the same with the C² interpolant")
                .clicked()
            {
                let n = self.triangles.scatter_count;
                self.tri_generate_scattered(n, 0, CtScheme::C2);
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Load points");
            // The field takes the width left beside the button: a wide field would widen the
            // whole side panel (and it would stay wide in the other workspaces).
            let w = (ui.available_width() - 56.0).max(60.0);
            ui.add(egui::TextEdit::singleline(&mut self.triangles.load_path).desired_width(w))
                .labelled_by(label.id);
            if ui
                .button("Load")
                .on_hover_text("points x y [z], one per line, or a JSON list of [x, y, z]")
                .clicked()
            {
                let p = std::path::PathBuf::from(self.triangles.load_path.trim());
                self.tri_load_points(&p);
            }
        });
        ui.horizontal(|ui| {
            if ui
                .button("Add curve")
                .on_hover_text(
                    "a domain curve across the triangulation, composed exactly with the patches",
                )
                .clicked()
            {
                self.edit("curve", |app| {
                    if let Some(t) = app.tri_mut() {
                        let v = t.vertices();
                        let (lo, hi) = v.iter().fold(
                            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                            |(a, b), p| (a.min(*p), b.max(*p)),
                        );
                        let at = |a: f64, b: f64| {
                            let p = lo + (hi - lo) * DVec2::new(a, b);
                            vec![Num::Float(p.x), Num::Float(p.y)]
                        };
                        t.curves.push(MeshCurve {
                            name: format!("curve {}", t.curves.len() + 1),
                            object: ObjectJson::Tensor(TensorJson {
                                degree: vec![2],
                                points: vec![at(0.15, 0.2), at(0.85, 0.35), at(0.5, 0.85)],
                                weights: None,
                            }),
                            color: None,
                        });
                    }
                    crate::gui::DONE
                });
            }
            let has = self.tri().is_some_and(|t| !t.curves.is_empty());
            if has && ui.button("Remove curve").clicked() {
                self.edit("curve", |app| {
                    if let Some(t) = app.tri_mut() {
                        t.curves.pop();
                    }
                    crate::gui::DONE
                });
            }
        });
    }
}

fn source_eq(v: &serde_json::Value, text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text).is_ok_and(|w| w == *v)
}

/// The exact dimension beside Farin's counts and the lower bound (disagreements in red).
fn dimension_rows(ui: &mut egui::Ui, rep: &DimensionReport) {
    let d = rep.dimension() as i64;
    let red = egui::Color32::from_rgb(220, 60, 60);
    ui.label(format!(
        "dim S{}{} = {d} (rank: {} ordinates, {} conditions, rank {})",
        script(&rep.degree.to_string(), true),
        script(&rep.smoothness.to_string(), false),
        rep.analysis.ordinates,
        rep.analysis.conditions,
        rep.analysis.rank
    ));
    // How the number is known: an exact proof, or a stated probability.
    let certainty = rep.certainty();
    let how = ui.label(certainty.describe());
    if !certainty.is_proof() {
        how.on_hover_text("the dimension may be too large, never too small");
    }
    let row = |ui: &mut egui::Ui, name: String, v: Option<i64>| match v {
        Some(v) if v != d => {
            ui.colored_label(red, format!("{name}: {v} ≠ {d}"));
        }
        Some(v) => {
            ui.label(format!("{name}: {v}"));
        }
        None => {
            ui.label(format!("{name}: does not apply"));
        }
    };
    row(ui, format!("Farin ({})", rep.farin_formula), rep.farin);
    row(ui, "Farin, printed Theorem 6".into(), rep.farin_printed);
    row(ui, "Schumaker's lower bound".into(), rep.lower_bound);
    if !rep.topology.excluded_vertices.is_empty() {
        ui.colored_label(
            red,
            format!(
                "vertices {:?}: a convex quadrilateral with both diagonals (excluded by \
                 Theorem 11)",
                rep.topology.excluded_vertices
            ),
        );
    }
}

/// A small turning arc (egui's spinner asks for an immediate repaint every frame; this one
/// repaints at about 30 Hz, and only while something is computed).
fn spinner(ui: &mut egui::Ui) {
    let size = ui.text_style_height(&egui::TextStyle::Body);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::hover());
    let t = ui.input(|i| i.time);
    let c = rect.center();
    let r = size * 0.4;
    let start = (t * 5.0) % std::f64::consts::TAU;
    let pts: Vec<egui::Pos2> = (0..=16)
        .map(|k| {
            let a = start + k as f64 / 16.0 * 4.5;
            c + egui::vec2(a.cos() as f32, a.sin() as f32) * r
        })
        .collect();
    ui.painter().add(egui::Shape::line(
        pts,
        egui::Stroke::new(2.0, ui.visuals().strong_text_color()),
    ));
    ui.ctx()
        .request_repaint_after(std::time::Duration::from_millis(33));
}
