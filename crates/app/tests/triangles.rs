//! Interaction tests of the triangles workspace with egui_kittest (no GPU): add a vertex,
//! change r, drag an ordinate (the C^r checker still passes), split a triangle, undo, the
//! dimension panel of Morgan–Scott, and refused edits that keep the document.

use blossom::glam::DVec2;
use blossom_app::document::Workspace;
use blossom_app::gui::{EditorApp, HandleKind, Tool};
use blossom_app::picture::triangles::TriangleModel;
use eframe::egui::{Key, Modifiers, Pos2, accesskit::Role};
mod common;
use common::{click, drag, harness};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// The workspace with the example added through its button.
fn with_example(label: &str) -> Harness<'static, EditorApp> {
    let mut h = harness();
    h.get_by_label("Triangles").click();
    h.run();
    assert_eq!(h.state().doc.view.workspace, Workspace::Triangles);
    h.get_by_label(label).click();
    h.run();
    h.run();
    wait_for_dimension(&mut h);
    h
}

/// Runs frames until the worker thread's exact dimension of the current space has arrived
/// and been drawn (bounded: panics after about 10 s).
fn wait_for_dimension(h: &mut Harness<'_, EditorApp>) {
    for _ in 0..1000 {
        h.run();
        let ready = h
            .state_mut()
            .active_triangulation()
            .report()
            .is_none_or(|v| v.current);
        if ready && !h.state().triangles.report_busy() {
            h.run();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the exact dimension did not arrive within the bounded wait");
}

fn plane_pos(h: &Harness<'_, EditorApp>, w: DVec2) -> Pos2 {
    h.state()
        .triangles
        .plane_projector
        .expect("the plane view was drawn")
        .project(w.extend(0.0))
        .expect("visible")
        .0
}

/// Every interior edge of the active triangulation joins at least C^r (the checker).
fn min_order(app: &EditorApp) -> Option<usize> {
    let t = app.tri().unwrap();
    let m = TriangleModel::new(t).unwrap();
    m.badges()
        .iter()
        .map(|b| b.report.order)
        .min()
        .unwrap_or(Some(usize::MAX))
}

#[test]
fn example_button_adds_cubic_c1_patches_that_pass_the_checker() {
    let h = with_example("Cubic C¹ patches");
    let app = h.state();
    let t = app.tri().unwrap();
    assert_eq!((t.degree, t.smoothness), (Some(3), 1));
    assert!(min_order(app).unwrap() >= 1);
    // The dimension panel shows the exact dimension.
    h.get_by_label_contains("dim S₃¹ = ");
}

#[test]
fn click_adds_a_vertex_and_undo_removes_it() {
    let mut h = with_example("Cubic C¹ patches");
    let before = h.state().doc.clone();
    let n = h.state().tri().unwrap().points.len();
    let target = DVec2::new(0.6, 0.25);
    let at = plane_pos(&h, target);
    click(&mut h, at);
    let t = h.state().tri().unwrap().clone();
    assert_eq!(t.points.len(), n + 1);
    let p = t.vertices()[n];
    assert!((p - target).length() < 0.01, "{p}");
    // Re-triangulated (Delaunay) and back in C^1.
    assert!(t.triangles.iter().any(|tr| tr.contains(&n)));
    assert!(min_order(h.state()).unwrap() >= 1);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before);
}

#[test]
fn changing_r_projects_onto_the_new_space() {
    let mut h = with_example("Cubic C¹ patches");
    let slider = h.get_by_role_and_label(Role::Slider, "smoothness r");
    slider.set_value_accesskit(2.0);
    h.run();
    h.run();
    wait_for_dimension(&mut h);
    let t = h.state().tri().unwrap().clone();
    assert_eq!(t.smoothness, 2);
    assert!(min_order(h.state()).unwrap() >= 2, "projected onto C²");
    h.get_by_label_contains("dim S₃² = ");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().tri().unwrap().smoothness, 1);
}

#[test]
fn dragging_an_ordinate_keeps_cr_and_is_one_undo_step() {
    let mut h = with_example("Cubic C¹ patches");
    h.run();
    let before = h.state().doc.clone();
    // An interior ordinate of triangle 0 (b_111), drawn in the 3-D view.
    let o = h
        .state()
        .triangles
        .drawn
        .ordinates
        .iter()
        .find(|o| o.triangle == 0 && o.local == 5)
        .copied()
        .expect("ordinates drawn");
    let proj = h.state().triangles.view_projector.unwrap();
    let from = proj.project(o.pos).unwrap().0;
    drag(&mut h, from, from + eframe::egui::vec2(0.0, -40.0));
    let app = h.state();
    assert_ne!(app.doc, before, "the ordinate moved");
    let t = app.tri().unwrap();
    let mesh = t.mesh().unwrap();
    let patches = t.patches(&mesh).unwrap().unwrap();
    let z = patches[0].points()[5];
    assert!(z > o.pos.z + 1e-3, "dragged up: {} -> {z}", o.pos.z);
    // The others followed: the checker still finds C¹ across every interior edge.
    assert!(min_order(app).unwrap() >= 1);
    // The camera did not move while dragging the ordinate.
    assert_eq!(app.doc.view.camera, before.view.camera);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before, "one undo step restores the drag");
}

/// The degree slider reaches 15; a drag there moves the ordinate and keeps C² through all
/// its frames (the first frame projects in full, the later ones add the dragged ordinate's
/// projector column).
#[test]
fn a_drag_at_degree_fifteen_keeps_c2() {
    let mut h = with_example("Cubic C¹ patches");
    assert!(
        h.state_mut()
            .edit("degree", |app| app.active_triangulation().set_degree(15)),
        "{:?}",
        h.state().message
    );
    assert!(
        h.state_mut().edit("smoothness", |app| app
            .active_triangulation()
            .set_smoothness(2)),
        "{:?}",
        h.state().message
    );
    h.run();
    assert_eq!(min_order(h.state()), Some(2));
    let before = h.state().doc.clone();
    let ords = h.state().triangles.drawn.ordinates.clone();
    let mine: Vec<_> = ords.iter().filter(|o| o.triangle == 0).collect();
    assert_eq!(mine.len(), 136, "(15+1)(15+2)/2 ordinates on triangle 0");
    let o = *mine[mine.len() / 2];
    let proj = h.state().triangles.view_projector.unwrap();
    let from = proj.project(o.pos).unwrap().0;
    drag(&mut h, from, from + eframe::egui::vec2(0.0, -40.0));
    let app = h.state();
    assert_ne!(app.doc, before, "an ordinate moved");
    assert_eq!(app.doc.view.camera, before.view.camera);
    assert_eq!(min_order(app), Some(2), "still C² after the drag");
}

#[test]
fn select_a_triangle_split_it_and_step_through_fig9() {
    let mut h = with_example("Cubic C¹ patches");
    h.state_mut().triangles.tool = Tool::Select;
    h.run();
    let t = h.state().tri().unwrap().clone();
    let v = t.vertices();
    let tr = t.triangles[2];
    let c = (v[tr[0]] + v[tr[1]] + v[tr[2]]) / 3.0;
    let at = plane_pos(&h, c);
    click(&mut h, at);
    assert_eq!(h.state().triangles.selected_triangle, Some(2));
    h.get_by_label("Clough–Tocher interpolant").click();
    h.run();
    h.get_by_label("Split triangle 2").click();
    h.run();
    let ct = h.state().tri().unwrap().clough_tocher.clone().unwrap();
    assert_eq!((ct.split, ct.step), (Some(2), Some(1)));
    h.get_by_label("next").click();
    h.run();
    assert_eq!(
        h.state()
            .tri()
            .unwrap()
            .clough_tocher
            .as_ref()
            .unwrap()
            .step,
        Some(2)
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(
        h.state()
            .tri()
            .unwrap()
            .clough_tocher
            .as_ref()
            .unwrap()
            .step,
        Some(1)
    );
}

#[test]
fn morgan_scott_dimension_panel_shows_the_disagreement() {
    let h = with_example("Morgan–Scott");
    h.get_by_label_contains("dim S₂¹ = 7");
    // Theorem 11 and the lower bound both say 6.
    h.get_by_label_contains("Schumaker's lower bound: 6 ≠ 7");
    h.get_by_label_contains("(theorem 11): 6 ≠ 7");
    let h = with_example("Quadrilateral + diagonals");
    h.get_by_label_contains("dim S₂¹ = 8");
    h.get_by_label_contains("excluded by Theorem 11");
}

#[test]
fn the_dimension_arrives_from_the_worker_and_a_large_space_says_how_it_is_proven() {
    // Morgan–Scott: after the worker finished, the panel shows the exact result, current
    // (not greyed) and without the "computing" line.
    let mut h = with_example("Morgan–Scott");
    h.get_by_label_contains("dim S₂¹ = 7");
    assert!(
        h.query_by_label_contains("computing the exact dimension")
            .is_none()
    );
    let v = h.state_mut().active_triangulation().report().unwrap();
    assert!(v.current);
    let rep = v.entry.unwrap();
    let rep = rep.report.as_ref().unwrap();
    assert_eq!((rep.dimension(), rep.farin), (7, Some(6)));
    // Back to a space computed before: from the cache, at once (no worker).
    h.state_mut().edit("smoothness", |app| {
        app.active_triangulation().set_smoothness(0)
    });
    wait_for_dimension(&mut h);
    h.state_mut().edit("smoothness", |app| {
        app.active_triangulation().set_smoothness(1)
    });
    let v = h.state_mut().active_triangulation().report().unwrap();
    assert!(v.current && !h.state().triangles.report_busy(), "cached");
    // A jittered 7 × 7 grid (about 70 triangles) of degree 8: 45 local ordinates per triangle,
    // above what exact rational elimination takes; the panel computes it by the modular rank
    // and says how it is proven. For r = 0 the dimension is the number of C⁰ ordinates,
    // V + (n−1)·E + (n−1)(n−2)/2·T, counted here independently.
    let mut pts = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            let jx = 0.011 * (((i * 7 + j) * 37 % 11) as f64 - 5.0);
            let jy = 0.013 * (((i * 5 + j * 3) * 17 % 7) as f64 - 3.0);
            pts.push(format!("[{},{}]", i as f64 / 6.0 + jx, j as f64 / 6.0 + jy));
        }
    }
    let text = format!(
        r#"{{"version":1,"triangulations":[{{"points":[{}],"degree":8,"smoothness":0}}]}}"#,
        pts.join(",")
    );
    let doc = blossom_app::document::Document::from_json(&text).unwrap();
    let tris = doc.triangulations[0].effective_triangles().unwrap();
    let nt = tris.len();
    assert!(nt * 45 > 3000, "{nt} triangles");
    let mut edges: Vec<[usize; 2]> = tris
        .iter()
        .flat_map(|t| (0..3).map(move |m| [t[m].min(t[(m + 1) % 3]), t[m].max(t[(m + 1) % 3])]))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let want = 49 + 7 * edges.len() + 21 * nt;
    h.state_mut().set_document(doc, None);
    h.state_mut().doc.view.workspace = Workspace::Triangles;
    wait_for_dimension(&mut h);
    h.get_by_label_contains(&format!("dim S₈⁰ = {want} "));
    h.get_by_label_contains("proof: ");
}

/// f(x, y) = 1 + x − 2y + 0.7x² − 1.3xy + 0.4y², a quadratic, and its degree-3 blossom
/// F(p1, p2, p3) = c + g·(p1 + p2 + p3)/3 + (p1ᵀAp2 + p1ᵀAp3 + p2ᵀAp3)/3, whose values at the
/// vertices (Pa^i, Pb^j, Pc^k) are the degree-3 Bézier ordinates of f over (Pa, Pb, Pc).
fn quadratic(p: DVec2) -> f64 {
    1.0 + p.x - 2.0 * p.y + 0.7 * p.x * p.x - 1.3 * p.x * p.y + 0.4 * p.y * p.y
}

fn quadratic_blossom(q: [DVec2; 3]) -> f64 {
    let a = |u: DVec2, v: DVec2| 0.7 * u.x * v.x - 0.65 * (u.x * v.y + u.y * v.x) + 0.4 * u.y * v.y;
    let s = q[0] + q[1] + q[2];
    1.0 + (s.x - 2.0 * s.y) / 3.0 + (a(q[0], q[1]) + a(q[0], q[2]) + a(q[1], q[2])) / 3.0
}

#[test]
fn moving_a_vertex_refits_and_keeps_a_global_quadratic_exactly() {
    // A square with an interior vertex, four cubic triangles carrying the quadratic f: it lies
    // in every S_3^r, so refitting to the moved triangles and projecting onto C¹ keeps it.
    let v = [
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(0.45, 0.55),
    ];
    let tris = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
    let ords: Vec<String> = tris
        .iter()
        .map(|tr| {
            let row: Vec<String> = blossom::triangle::multi_indices(3)
                .into_iter()
                .map(|[i, j, k]| {
                    let mut q = Vec::new();
                    q.extend(std::iter::repeat_n(v[tr[0]], i));
                    q.extend(std::iter::repeat_n(v[tr[1]], j));
                    q.extend(std::iter::repeat_n(v[tr[2]], k));
                    format!("{:?}", quadratic_blossom([q[0], q[1], q[2]]))
                })
                .collect();
            format!("[{}]", row.join(","))
        })
        .collect();
    let text = format!(
        r#"{{"version":1,"triangulations":[{{"points":{:?},"triangles":{:?},"degree":3,
            "smoothness":1,"ordinates":[{}]}}]}}"#,
        v.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        tris,
        ords.join(",")
    );
    let doc = blossom_app::document::Document::from_json(&text).unwrap();
    let mut h = harness();
    h.state_mut().set_document(doc, None);
    h.state_mut().doc.view.workspace = Workspace::Triangles;
    h.state_mut().triangles.auto_delaunay = false;
    h.run();
    h.run();
    let surface_error = |app: &EditorApp| {
        let t = app.tri().unwrap();
        let mesh = t.mesh().unwrap();
        let patches = t.patches(&mesh).unwrap().unwrap();
        let mut s = 11u64;
        let mut rnd = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        for _ in 0..300 {
            let p = DVec2::new(rnd(), rnd());
            let (tr, u) = mesh.locate(p).expect("inside the square");
            worst = worst.max((patches[tr].eval(u) - quadratic(p)).abs());
        }
        worst
    };
    assert!(surface_error(h.state()) < 1e-12, "the ordinates are f's");
    let before = h.state().doc.clone();
    // Drag the interior vertex in the plane view.
    let from = plane_pos(&h, v[4]);
    let to = plane_pos(&h, DVec2::new(0.6, 0.35));
    drag(&mut h, from, to);
    let moved = h.state().tri().unwrap().vertices()[4];
    assert!((moved - DVec2::new(0.6, 0.35)).length() < 0.02, "{moved}");
    let e = surface_error(h.state());
    assert!(e < 1e-9, "the quadratic is kept after the move: {e}");
    assert!(min_order(h.state()).unwrap() >= 1);
    // One undo step restores the document.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before);
    // The same through the operation, and a folding move is refused.
    assert!(h.state_mut().edit("cannot move the vertex there", |app| {
        app.active_triangulation()
            .move_vertex(4, DVec2::new(0.3, 0.7))
    }));
    let e = surface_error(h.state());
    assert!(e < 1e-9, "{e}");
    let kept = h.state().doc.clone();
    assert!(!h.state_mut().edit("cannot move the vertex there", |app| {
        app.active_triangulation()
            .move_vertex(4, DVec2::new(1.5, 0.5))
    }));
    assert_eq!(h.state().doc, kept);
}

#[test]
fn dragging_gradient_arrow_tips_and_the_value_handle_edits_the_clough_tocher_data() {
    // Five vertices with values, a C¹ Clough–Tocher interpolant, gradients estimated.
    let text = r#"{"version":1,"triangulations":[{
        "points":[[0,0],[1,0],[1,1],[0,1],[0.45,0.55]],
        "values":[0.2,0.5,0.9,0.1,0.6],
        "clough_tocher":{"scheme":"c1"}}]}"#;
    let doc = blossom_app::document::Document::from_json(text).unwrap();
    let mut h = harness();
    h.state_mut().set_document(doc, None);
    h.state_mut().doc.view.workspace = Workspace::Triangles;
    h.state_mut().fit_camera();
    h.run();
    h.run();
    let before = h.state().doc.clone();
    let hs = h.state().triangles.handles.clone();
    assert_eq!(hs.len(), 15, "a value handle and two arrow tips per vertex");
    let find = |k: HandleKind, v: usize| *hs.iter().find(|x| x.kind == k && x.vertex == v).unwrap();
    let tip = find(HandleKind::GradX, 4);
    // The arrow is the tangent (1, 0, fx) scaled to the plan length L.
    let l = (tip.pos - tip.base).truncate().length();
    assert!((tip.pos - tip.base).y.abs() < 1e-15 && l > 0.0);
    let slope = |x: &blossom_app::gui::CtHandle| (x.pos - x.base).z / l;
    let old: Vec<(f64, f64)> = (0..5)
        .map(|v| {
            (
                slope(&find(HandleKind::GradX, v)),
                slope(&find(HandleKind::GradY, v)),
            )
        })
        .collect();
    // Drag the x-tip of vertex 4 to where the screen shows the point of its vertical line at
    // height z: the new fx is (z − f)/L, computed from the geometry alone.
    let z = tip.pos.z + 1.5 * l;
    let proj = h.state().triangles.view_projector.unwrap();
    let from = proj.project(tip.pos).unwrap().0;
    let to = proj
        .project(DVec2::new(tip.pos.x, tip.pos.y).extend(z))
        .unwrap()
        .0;
    assert!(
        (to - from).length() > 20.0,
        "a visible drag: {from:?} → {to:?}"
    );
    drag(&mut h, from, to);
    let t = h.state().tri().unwrap().clone();
    let g = t.clough_tocher.as_ref().unwrap().gradients.clone().unwrap();
    let g: Vec<(f64, f64)> = g.iter().map(|r| (r[0].to_f64(), r[1].to_f64())).collect();
    let want = (z - tip.base.z) / l;
    assert!(
        (g[4].0 - want).abs() < 1e-3 * want.abs().max(1.0),
        "fx {} vs {want}",
        g[4].0
    );
    assert!((g[4].1 - old[4].1).abs() < 1e-12, "fy kept");
    for v in 0..4 {
        assert!((g[v].0 - old[v].0).abs() < 1e-12 && (g[v].1 - old[v].1).abs() < 1e-12);
    }
    // The interpolant takes the new gradient at the vertex.
    let m = TriangleModel::new(&t).unwrap();
    let (_, grad) = m.ct.as_ref().unwrap().interp.eval(t.vertices()[4]).unwrap();
    assert!((grad.x - g[4].0).abs() < 1e-9, "{grad}");
    // One undo step restores the document (gradients estimated again).
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before);
    // The value handle: up to height z0 + 0.2 on the vertical line through the vertex.
    h.run();
    let val = *h
        .state()
        .triangles
        .handles
        .iter()
        .find(|x| x.kind == HandleKind::Value && x.vertex == 4)
        .unwrap();
    let proj = h.state().triangles.view_projector.unwrap();
    let from = proj.project(val.pos).unwrap().0;
    let to = proj
        .project(val.pos + blossom::glam::DVec3::Z * 0.2)
        .unwrap()
        .0;
    drag(&mut h, from, to);
    let v = h.state().tri().unwrap().values_f64().unwrap();
    assert!(
        (v[4] - (val.pos.z + 0.2)).abs() < 1e-3,
        "{} vs {}",
        v[4],
        val.pos.z + 0.2
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before);
}

#[test]
fn refused_edits_keep_the_document_and_say_why() {
    let mut h = with_example("Cubic C¹ patches");
    // A triangle overlapping the Delaunay triangles.
    let before = h.state().doc.clone();
    let ok = h.state_mut().edit("cannot add the triangle", |app| {
        app.active_triangulation().add_triangle([0, 1, 3])
    });
    h.run();
    assert!(!ok);
    assert_eq!(h.state().doc, before);
    let msg = h.state().message.clone().unwrap();
    assert!(
        msg.error && msg.text.contains("cannot add the triangle"),
        "{msg:?}"
    );
    // Drawing triangles by hand: three clicks on vertices.
    let mut app_doc = h.state().doc.clone();
    app_doc.triangulations[0].triangles.clear();
    h.state_mut().set_document(app_doc, None);
    h.state_mut().triangles.auto_delaunay = false;
    h.state_mut().triangles.tool = Tool::DrawTriangles;
    h.run();
    let v = h.state().tri().unwrap().vertices();
    for i in [0, 1, 4] {
        let at = plane_pos(&h, v[i]);
        click(&mut h, at);
    }
    let t = h.state().tri().unwrap();
    assert_eq!(t.triangles, vec![[0, 1, 4]]);
}

#[test]
fn scattered_data_example_shows_the_interpolant_and_its_error() {
    let mut h = with_example("Scattered data");
    h.run();
    let e = h
        .state()
        .triangles
        .drawn
        .ct_error
        .expect("error against Franke");
    assert!(e > 0.0 && e < 0.5, "{e}");
    // Franke's function as the data: nothing to explain.
    assert!(h.query_by_label_contains("needs dense data").is_none());
    h.get_by_label("Generate (Franke, C²)").click();
    h.run();
    h.run();
    let t = h.state().tri().unwrap();
    assert_eq!(t.points.len(), 40);
    assert!(h.state().triangles.drawn.ct_error.is_some());
    // C² from 40 values: the panel says why it may be less accurate than C¹.
    assert!(h.query_by_label_contains("needs dense data").is_some());
}

/// The triangles examples saved as scene files load back as the same documents. With
/// `$BLOSSOM_SCENES_DIR` set the files are written there (the README screenshots are taken from
/// them with `blossom --open <scene>` and `BLOSSOM_SCREENSHOT`), otherwise into a temporary
/// directory.
#[test]
fn example_scenes_save_and_load_back() {
    let dir = match std::env::var_os("BLOSSOM_SCENES_DIR") {
        Some(d) => std::path::PathBuf::from(d),
        None => std::env::temp_dir().join(format!("blossom-tri-scenes-{}", std::process::id())),
    };
    std::fs::create_dir_all(&dir).unwrap();
    let mut written = Vec::new();
    for (label, file, edit) in [
        ("Cubic C¹ patches", "triangles-cubic.json", 0),
        ("Morgan–Scott", "triangles-morgan-scott.json", 1),
        ("Clough–Tocher split", "triangles-clough-tocher.json", 2),
        ("Scattered data", "triangles-scattered.json", 3),
    ] {
        let mut h = harness();
        h.get_by_label("Triangles").click();
        h.run();
        // Only the example in the document.
        h.state_mut().doc.surfaces.clear();
        h.state_mut().doc.curves.clear();
        h.get_by_label(label).click();
        h.run();
        let app = h.state_mut();
        let a = app.triangles.active;
        let t = &mut app.doc.triangulations[a];
        let name = t.name.clone();
        match edit {
            0 => t.display.join = Some([0, 4]),
            2 => t.clough_tocher.as_mut().unwrap().step = Some(3),
            _ => {}
        }
        app.doc.title = name;
        app.doc.caption = String::new();
        app.doc.save(&dir.join(file)).unwrap();
        written.push((file, app.doc.clone()));
    }
    // Clough–Tocher data handles: five vertices with values, arrows shown at every vertex.
    let text = r#"{"version":1,"title":"Clough–Tocher data handles","triangulations":[{
        "name":"Clough–Tocher data handles",
        "points":[[0,0],[1,0],[1,1],[0,1],[0.45,0.55]],
        "values":[0.2,0.5,0.9,0.1,0.6],
        "clough_tocher":{"scheme":"c1"}}]}"#;
    let mut h = harness();
    let mut doc = blossom_app::document::Document::from_json(text).unwrap();
    doc.view.workspace = Workspace::Triangles;
    h.state_mut().set_document(doc, None);
    h.state_mut().doc.view.workspace = Workspace::Triangles;
    h.state_mut().fit_camera();
    h.state()
        .doc
        .save(&dir.join("triangles-handles.json"))
        .unwrap();
    written.push(("triangles-handles.json", h.state().doc.clone()));
    for (file, doc) in written {
        let back = blossom_app::document::Document::load(&dir.join(file)).unwrap();
        assert_eq!(back, doc, "{file} does not load back as saved");
        assert!(!back.triangulations.is_empty(), "{file}: no triangulation");
    }
    if std::env::var_os("BLOSSOM_SCENES_DIR").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A drag that starts on a drawn ordinate moves that ordinate, never the camera: on an
/// 8-vertex mesh with quartic C² patches (many ordinates, close together on screen), every
/// sampled ordinate that is drawn in front grabs.
#[test]
fn drags_that_start_on_an_ordinate_grab_it() {
    let mut h = with_example("Cubic C¹ patches");
    let n0 = h.state().tri().unwrap().points.len();
    for p in [
        DVec2::new(0.35, 0.62),
        DVec2::new(0.62, 0.3),
        DVec2::new(0.5, 0.45),
    ] {
        if h.state().tri().unwrap().points.len() < 8 {
            assert!(
                h.state_mut().edit("cannot add the vertex", |app| app
                    .active_triangulation()
                    .add_vertex(p)),
                "{:?}",
                h.state().message
            );
        }
    }
    assert!(h.state().tri().unwrap().points.len() >= n0.min(8));
    assert!(
        h.state_mut()
            .edit("degree", |app| app.active_triangulation().set_degree(4))
    );
    assert!(h.state_mut().edit("smoothness", |app| {
        app.active_triangulation().set_smoothness(2)
    }));
    h.run();
    wait_for_dimension(&mut h);
    let ords = h.state().triangles.drawn.ordinates.clone();
    assert!(ords.len() > 60, "{} ordinates", ords.len());
    let mut missed = Vec::new();
    let mut tried = 0;
    for o in ords.iter().step_by(ords.len() / 12) {
        let before = h.state().doc.clone();
        let proj = h.state().triangles.view_projector.unwrap();
        let Some((from, _)) = proj.project(o.pos) else {
            continue;
        };
        // Only ordinates that are the nearest drawn one at their own position (others lie
        // behind or on top of them).
        let pts: Vec<_> = ords.iter().map(|x| x.pos).collect();
        let Some(k) = proj.pick(&pts, from, 10.0) else {
            continue;
        };
        if ords[k].global != o.global {
            continue;
        }
        tried += 1;
        drag(&mut h, from, from + eframe::egui::vec2(0.0, -25.0));
        let app = h.state();
        if app.doc.view.camera != before.view.camera || app.doc == before {
            missed.push((o.triangle, o.local, from));
        }
        h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
        h.run();
        h.state_mut().doc.view.camera = before.view.camera;
        h.run();
    }
    assert!(tried >= 6, "only {tried} ordinates could be tried");
    assert!(missed.is_empty(), "drags that orbited instead: {missed:?}");
}
