//! Editor interaction tests with egui_kittest (no GPU): the editor's frame function runs
//! in a headless egui context and receives synthetic pointer and keyboard events.

use blossom::glam::DVec2;
use blossom_app::document::Document;
use blossom_app::format::Num;
use blossom_app::gui::{DomainMap, EditorApp, examples};
use eframe::egui::{Key, Modifiers, Pos2};
mod common;
use common::{click, drag, harness, open_through_the_dialog};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn domain_map(h: &Harness<'_, EditorApp>) -> DomainMap {
    DomainMap::fit(h.state().domain_rect.expect("the domain view was drawn"))
}

/// Screen pixel → parameter tolerance of the domain view.
fn tol(map: &DomainMap) -> f64 {
    1.5 / map.square.width() as f64
}

#[test]
fn default_scene_shows_the_degree_18_composition() {
    let h = harness();
    let app = h.state();
    assert_eq!(app.doc.curves.len(), 1);
    let k = app.derived.curves[0].as_ref().unwrap();
    assert_eq!(k.degree, 18);
    assert!(k.deviation < 1e-12);
    // The status bar shows the live figures.
    h.get_by_label_contains("composed degree 18");
}

#[test]
fn click_places_a_domain_point_and_undo_removes_it() {
    let mut h = harness();
    let map = domain_map(&h);
    let target = DVec2::new(0.55, 0.35);
    click(&mut h, map.to_screen(target));
    let net = h.state().doc.curve_net(0).unwrap();
    assert_eq!(net.points.len(), 5, "a fifth control point was appended");
    assert!(
        (net.points[4] - target).length() < tol(&map),
        "{:?}",
        net.points[4]
    );
    assert_eq!(h.state().derived.curves[0].as_ref().unwrap().degree, 24);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, Document::default_scene());
}

#[test]
fn drag_moves_a_point_and_undo_restores_it() {
    let mut h = harness();
    let original = h.state().doc.clone();
    let map = domain_map(&h);
    let p1 = original.curve_net(0).unwrap().points[1];
    let target = DVec2::new(0.5, 0.6);
    drag(&mut h, map.to_screen(p1), map.to_screen(target));
    let moved = h.state().doc.curve_net(0).unwrap();
    assert_eq!(moved.points.len(), 4, "a drag does not add points");
    assert!(
        (moved.points[1] - target).length() < tol(&map),
        "{:?}",
        moved.points[1]
    );
    // The composed curve followed the drag.
    let k = h.state().derived.curves[0].as_ref().unwrap();
    assert!(k.deviation < 1e-12);
    // One undo step for the whole drag restores the document exactly.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, original);
    // Redo brings the drag back.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert!((h.state().doc.curve_net(0).unwrap().points[1] - target).length() < tol(&map));
}

#[test]
fn delete_key_removes_the_selected_point() {
    let mut h = harness();
    let map = domain_map(&h);
    let p2 = h.state().doc.curve_net(0).unwrap().points[2];
    click(&mut h, map.to_screen(p2));
    h.key_press(Key::Delete);
    h.run();
    let net = h.state().doc.curve_net(0).unwrap();
    assert_eq!(net.points.len(), 3);
    assert!(!net.points.contains(&p2));
}

#[test]
fn save_and_reopen_through_the_file_dialog_gives_the_same_document() {
    let dir = std::env::temp_dir().join(format!("blossom-kittest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("saved.json");
    let mut h = harness();
    // Edit something first, so the saved document differs from the default.
    let map = domain_map(&h);
    click(&mut h, map.to_screen(DVec2::new(0.2, 0.8)));
    let edited = h.state().doc.clone();

    h.get_by_label("File").click();
    h.run();
    h.get_by_label_contains("Save As").click();
    h.run();
    // Clear the suggested name, then type the path into the field.
    h.state_mut().file_dialog.as_mut().unwrap().path.clear();
    h.run();
    let field = h.get_by_label("Path:");
    field.focus();
    field.type_text(&path.display().to_string());
    h.run();
    h.get_by_label("Save").click();
    h.run();
    assert!(h.state().file_dialog.is_none(), "{:?}", h.state().message);
    assert!(path.exists());
    assert!(!h.state().dirty());

    // New scene, then open the file again.
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert_ne!(h.state().doc, edited);
    open_through_the_dialog(&mut h, &path);
    assert_eq!(h.state().doc, edited);
    assert_eq!(h.state().path.as_deref(), Some(path.as_path()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn opening_a_bad_path_says_why_and_keeps_the_dialog() {
    let mut h = harness();
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    h.run();
    h.state_mut().file_dialog.as_mut().unwrap().path = "/nonexistent/scene.json".into();
    h.run();
    h.get_by_label("Open").click();
    h.run();
    let app = h.state();
    assert!(app.file_dialog.is_some(), "the dialog stays open");
    let m = app.message.as_ref().unwrap();
    assert!(m.error && m.text.contains("cannot read"), "{m:?}");
}

#[test]
fn every_example_scene_loads_and_draws() {
    let list = examples();
    assert!(!list.is_empty(), "assets/ holds example scenes");
    let mut h = harness();
    for (name, path) in list {
        assert!(
            h.state_mut().open_path(path.clone()),
            "{name}: {:?}",
            h.state().message
        );
        h.run();
        let app = h.state();
        for (i, c) in app.derived.curves.iter().enumerate() {
            // Bézier curves on Bézier surfaces are composed by the editor.
            let bezier = app.doc.curve_net(i).is_some()
                && app.doc.surface_net(app.doc.curves[i].surface).is_some();
            assert!(!bezier || c.is_ok(), "{name}: curve {i}: {c:?}");
        }
        for d in &app.derived.deformed {
            assert!(d.error.is_none(), "{name}: {:?}", d.error);
        }
    }
}

#[test]
fn examples_menu_opens_the_default_scene() {
    let mut h = harness();
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert!(h.state().doc.curves.is_empty());
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Examples").hover();
    h.run();
    h.get_by_label_contains("(default)").click();
    h.run();
    assert_eq!(h.state().doc, Document::default_scene());
}

/// A stand-alone display-list view (the widget the triangles workspace uses too): a primary
/// drag orbits its camera, the projector maps the target to the centre of the rectangle.
#[test]
fn dl_view_orbit_changes_the_camera_and_projects_the_target_to_the_centre() {
    use blossom::glam::DVec3;
    use blossom_app::document::OrbitCamera;
    use blossom_app::gui::{DlView, Navigation};
    use blossom_render::{Color, DisplayList};
    use eframe::egui;

    struct State {
        cam: OrbitCamera,
        centre: Option<Pos2>,
        rect: egui::Rect,
    }
    let rect = egui::Rect::from_min_size(egui::pos2(40.0, 30.0), egui::vec2(400.0, 300.0));
    let mut h = Harness::builder().with_size([480.0, 360.0]).build_ui_state(
        |ui, s: &mut State| {
            let mut list = DisplayList::with_camera(blossom_app::gui::orbit_camera(&s.cam));
            list.parametric_surface(|u, v| DVec3::new(u, v, 0.2 * u * v), 8, 8, Color::SURFACE);
            list.point(DVec3::new(0.5, 0.5, 0.2), 4.0, Color::BLUE);
            let out = DlView::new("test").label("test view").show(
                ui,
                s.rect,
                &list,
                Navigation::Orbit(&mut s.cam),
            );
            s.centre = out
                .projector
                .project(DVec3::from_array(s.cam.target))
                .map(|p| p.0);
        },
        State {
            cam: OrbitCamera::default(),
            centre: None,
            rect,
        },
    );
    h.run();
    let c = h
        .state()
        .centre
        .expect("the target is in front of the camera");
    assert!((c - rect.center()).length() < 1e-3, "{c:?}");
    let yaw0 = h.state().cam.yaw;
    let pitch0 = h.state().cam.pitch;
    h.get_by_label("test view");
    let from = rect.center();
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=5 {
        h.hover_at(from + egui::vec2(12.0 * k as f32, 4.0 * k as f32));
        h.run();
    }
    h.drop_at(from + egui::vec2(60.0, 20.0));
    h.run();
    let cam = &h.state().cam;
    // 0.01 rad per pixel: yaw decreases with a rightward drag, pitch grows downward.
    assert!(cam.yaw < yaw0 - 0.3, "yaw {} -> {}", yaw0, cam.yaw);
    assert!(
        cam.pitch > pitch0 + 0.1,
        "pitch {} -> {}",
        pitch0,
        cam.pitch
    );
    assert_eq!(cam.distance, OrbitCamera::default().distance);
}

#[test]
fn caption_typed_in_the_inspector_survives_save_and_reopen() {
    let dir = std::env::temp_dir().join(format!("blossom-kittest-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("captioned.json");
    let mut h = harness();
    h.state_mut().doc.caption.clear();
    h.run();
    let field = h.get_by_label("Caption");
    field.focus();
    field.type_text("Lasser Theorem 1");
    h.run();
    assert_eq!(h.state().doc.caption, "Lasser Theorem 1");
    assert!(h.state_mut().save_to(path.clone()));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(r#""caption": "Lasser Theorem 1""#), "{text}");
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert_ne!(h.state().doc.caption, "Lasser Theorem 1");
    assert!(h.state_mut().open_path(path.clone()));
    h.run();
    assert_eq!(h.state().doc.caption, "Lasser Theorem 1");
    // A document written before captions existed still opens (serde default).
    let old = text.replace(r#""caption": "Lasser Theorem 1","#, "");
    assert!(!old.contains("caption"));
    assert_eq!(Document::from_json(&old).unwrap().caption, "");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn export_png_and_svg_render_the_view_from_the_display_list() {
    use blossom_render::{RgbaImage, render, to_svg};
    let dir = std::env::temp_dir().join(format!("blossom-kittest-exp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("view.png");
    let svg = dir.join("view.svg");
    let mut h = harness();
    h.state_mut().doc.caption = "the caption".into();
    h.run();
    // Through the menu and the dialog's path field.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label_contains("Export PNG").click();
    h.run();
    h.state_mut().file_dialog.as_mut().unwrap().path = png.display().to_string();
    h.run();
    h.get_by_label("Export").click();
    h.run();
    assert!(h.state().file_dialog.is_none(), "{:?}", h.state().message);
    let img = RgbaImage::decode_png(&std::fs::read(&png).unwrap()).unwrap();
    // The size follows the 3-D view on screen (twice its size), not the 1280×800 window.
    let r = h.state().view_rect.unwrap();
    assert_eq!(
        (img.width(), img.height()),
        (
            (2.0 * r.width()).round() as u32,
            (2.0 * r.height()).round() as u32
        )
    );
    // It is the tiny-skia rendering of the view's display list, byte for byte.
    let (list, opts) = h.state_mut().export_list();
    assert_eq!(list.caption.as_deref(), Some("the caption"));
    assert_eq!(img, render(&list, &opts).unwrap());
    // Light theme: the corner is the light background, not the dark window's.
    assert!(img.pixel(1, 1)[0] > 200, "{:?}", img.pixel(1, 1));

    assert!(
        h.state_mut()
            .file_action(blossom_app::gui::FileDialogKind::ExportSvg, svg.clone())
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text, to_svg(&list, &opts));
    assert!(
        text.matches("<polygon").count() > 1000,
        "the shaded surface"
    );
    // A bad path is an error in the status bar, not a panic.
    assert!(
        !h.state_mut()
            .export_picture("/nonexistent/dir/x.png".into(), false)
    );
    assert!(h.state().message.as_ref().unwrap().error);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A bicubic B-spline surface with knot lines u = 1/2 and v = 1/2 and a cubic Bézier domain
/// curve crossing both: the editor composes it exactly (Lasser §V, Theorem 6) into a B-spline
/// of degree (3 + 3)·3 = 18 with C² breakpoints where it crosses the knot lines.
fn spline_surface_doc() -> Document {
    let mut pts = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let z = ((i * 7 + j * 3) % 5) as f64 * 0.1;
            pts.push(format!("[{},{},{z}]", i as f64 / 4.0, j as f64 / 4.0));
        }
    }
    let text = format!(
        r#"{{"version":1,"title":"spline",
        "surfaces":[{{"object":{{"type":"bspline","degree":[3,3],
          "knots":[[0,0,0,0,0.5,1,1,1,1],[0,0,0,0,0.5,1,1,1,1]],
          "points":[{}]}}}}],
        "curves":[{{"surface":0,"object":{{"type":"tensor","degree":[3],
          "points":[[0.1,0.2],[0.35,0.9],[0.7,0.05],[0.9,0.7]]}}}}]}}"#,
        pts.join(",")
    );
    Document::from_json(&text).unwrap()
}

#[test]
fn bspline_surface_domain_curve_composes_exactly() {
    let doc = spline_surface_doc();
    let mut h = harness();
    h.state_mut().set_document(doc, None);
    h.run();
    let app = h.state();
    let k = app.derived.curves[0].as_ref().expect("composes");
    assert_eq!(k.degree, 18);
    // The deviation is measured against F(K(t)) with F evaluated by de Boor on the surface
    // net and K by de Casteljau, independently of the composition.
    assert!(k.deviation < 1e-12, "deviation {}", k.deviation);
    // K crosses u = 1/2 and v = 1/2 transversally: each crossing is a breakpoint where the
    // composed spline is at least C² (the surface is C² across its simple knots; Theorem 6
    // guarantees e = 2, generic data attain exactly that, and the knot multiplicity is 18 − e).
    let crossings: Vec<_> = k.breakpoints.iter().filter(|b| !b.inner_knot).collect();
    assert!(crossings.len() >= 2, "{:?}", k.breakpoints);
    for b in &crossings {
        assert!((2..18).contains(&b.continuity), "{b:?}");
        let on_line = (b.param.x - 0.5).abs() < 1e-12 || (b.param.y - 0.5).abs() < 1e-12;
        assert!(on_line, "{b:?}");
    }
    h.get_by_label_contains("composed degree 18");
    // The surface's control points are handles in the 3-D view (5 × 5).
    assert_eq!(app.derived.meshes[0].points.len(), 33 * 33);
}

/// Types `text` into the inspector field labelled `label` (replacing what it shows) and
/// presses Enter.
fn type_into(h: &mut Harness<'_, EditorApp>, label: &str, text: &str) {
    let field = h.get_by_label(label);
    field.focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(Key::Enter);
    h.run();
}

/// Coordinate `c` of control point `k` of surface 0 as written in the document.
fn coordinate(doc: &Document, k: usize, c: usize) -> Num {
    doc.surface_control(0).unwrap().points[k][c].clone()
}

/// Exact numeric editing of a B-spline surface's control point: a fraction typed
/// into the inspector is kept exact in the document, the surface and the composed curve
/// follow, and each edit is one undo step.
#[test]
fn bspline_surface_point_is_edited_exactly_in_the_inspector() {
    use blossom_app::gui::Selection;
    use num_rational::BigRational;
    let mut h = harness();
    h.state_mut().set_document(spline_surface_doc(), None);
    h.state_mut().selection = Some(Selection::SurfacePoint {
        surface: 0,
        point: 12,
    });
    h.run();
    let original = h.state().doc.clone();
    let mesh0 = h.state().derived.meshes[0].clone();
    let curve0 = h.state().derived.curves[0].clone().unwrap();
    h.get_by_label_contains("B-spline surface · b22");

    type_into(&mut h, "z", "1/3");
    let third = Num::Exact(BigRational::new(1.into(), 3.into()));
    assert_eq!(coordinate(&h.state().doc, 12, 2), third);
    // Nothing else changed: x and y of that point, every other point.
    let mut expect = original.clone();
    assert!(expect.set_surface_coordinate(0, 12, 2, third.clone()));
    assert_eq!(h.state().doc, expect);
    // The surface and the composed curve follow (the curve passes over the moved point's
    // support), still exact.
    assert_ne!(h.state().derived.meshes[0], mesh0);
    let k = h.state().derived.curves[0].as_ref().unwrap();
    assert_ne!(k.points, curve0.points);
    assert!(k.deviation < 1e-12, "{}", k.deviation);
    // The value reads back exactly through a save.
    let again = Document::from_json(&h.state().doc.to_json()).unwrap();
    assert_eq!(coordinate(&again, 12, 2), third);

    // A second edit, then undo twice: one step each.
    type_into(&mut h, "x", "0.625");
    assert_eq!(coordinate(&h.state().doc, 12, 0), Num::Float(0.625));
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, expect);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, original);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(h.state().doc, expect);

    // Rational: the checkbox adds weights 1, then the weight is edited; a weight that is not
    // positive is refused with a message.
    h.get_by_label("Rational (weights)").click();
    h.run();
    let w = |doc: &Document| doc.surface_control(0).unwrap().weights.unwrap()[12].clone();
    assert_eq!(w(&h.state().doc), Num::Float(1.0));
    type_into(&mut h, "weight", "5/2");
    assert_eq!(w(&h.state().doc), Num::Float(2.5));
    let rational = h.state().doc.clone();
    type_into(&mut h, "weight", "-1");
    assert_eq!(h.state().doc, rational);
    assert!(h.state().message.as_ref().unwrap().error);
    type_into(&mut h, "y", "two");
    assert_eq!(h.state().doc, rational);
    let m = h.state().message.as_ref().unwrap();
    assert!(m.error && m.text.contains("not a number"), "{m:?}");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(w(&h.state().doc), Num::Float(1.0));
}

/// The same fields edit a Bézier surface's point (Lasser's outer map F of the default scene).
#[test]
fn bezier_surface_point_is_edited_exactly_in_the_inspector() {
    use blossom_app::gui::Selection;
    let mut h = harness();
    h.state_mut().selection = Some(Selection::SurfacePoint {
        surface: 0,
        point: 5,
    });
    h.run();
    type_into(&mut h, "z", "1/4");
    assert_eq!(h.state().doc.surface_net(0).unwrap().points[5].z, 0.25);
    let k = h.state().derived.curves[0].as_ref().unwrap();
    assert_eq!(k.degree, 18);
    assert!(k.deviation < 1e-12);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, Document::default_scene());
}

/// The editor's teaching overlay is `picture::teaching`'s (one home): at the last stage the
/// chosen B_R is drawn where the composition put that control point (Lasser Corollary 1,
/// checked against `blossom::compose::compose` through the derived results), and the de Casteljau
/// point at t lies on the composed curve.
#[test]
fn teaching_overlay_draws_lassers_combination_at_the_composed_point() {
    use blossom_render::{Color, Item};
    let mut h = harness();
    h.get_by_label("Teaching view (Lasser Figs. 2c–2f)").click();
    h.run();
    let tv = h
        .state_mut()
        .doc
        .view
        .teaching
        .as_mut()
        .expect("teaching on");
    tv.stage = 99; // clamped to the last stage
    tv.combination = 7;
    tv.t = 0.3;
    h.run();
    let app = h.state();
    let list = app.view3d_list(&eframe::egui::Visuals::dark());
    let k = app.derived.curves[0].as_ref().unwrap();
    let b7 = k.points[7];
    let rose: Vec<_> = list
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Point {
                pos, radius, color, ..
            } if *radius == 5.5 && *color == Color::ROSE => Some(*pos),
            _ => None,
        })
        .collect();
    assert_eq!(rose.len(), 1, "one B_R");
    assert!((rose[0] - b7).length() < 1e-12, "{} vs {b7}", rose[0]);
    // The de Casteljau point C(0.3): the last level, a single point of radius 4.5.
    let c = blossom::curve::BezierCurve::new(k.points.clone())
        .unwrap()
        .eval(0.3);
    let found = list.items.iter().any(|i| {
        matches!(i, Item::Point { pos, radius, .. } if *radius == 4.5 && (*pos - c).length() < 1e-12)
    });
    assert!(found, "de Casteljau point at t = 0.3");
}

/// The domain view is drawn from a display list: File ▸ Export view ▸ Domain
/// writes exactly the tiny-skia rendering of that list, and an SVG that parses; "Both side
/// by side" puts the domain left of the 3-D view in one picture, under one title and over one
/// caption.
#[test]
fn export_of_the_domain_view_and_of_both_views_side_by_side() {
    use blossom_app::gui::{ExportView, FileDialogKind};
    use blossom_render::{RgbaImage, render, to_svg};
    let dir = std::env::temp_dir().join(format!("blossom-kittest-dom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (png, svg) = (dir.join("domain.png"), dir.join("domain.svg"));
    let mut h = harness();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export view").hover();
    h.run();
    h.get_by_label("Domain (parameter square)").click();
    h.run();
    assert_eq!(h.state().export_view, ExportView::Domain);
    assert!(
        h.state_mut()
            .file_action(FileDialogKind::ExportPng, png.clone())
    );
    let img = RgbaImage::decode_png(&std::fs::read(&png).unwrap()).unwrap();
    let (list, opts) = h.state_mut().domain_export_list();
    let r = h.state().domain_rect.unwrap();
    assert_eq!(
        (img.width(), img.height()),
        (
            (2.0 * r.width()).round() as u32,
            (2.0 * r.height()).round() as u32
        )
    );
    assert_eq!(img, render(&list, &opts).unwrap());
    // The list holds the domain curve exactly: K(t) through its control points' polygon
    // ends, and the four control points as handles.
    let k = h.state().doc.curve_net(0).unwrap();
    let points: Vec<_> = list
        .items
        .iter()
        .filter_map(|i| match i {
            blossom_render::Item::Point { pos, radius, .. } if *radius == 5.5 => Some(*pos),
            _ => None,
        })
        .collect();
    assert_eq!(points.len(), 4);
    for (p, q) in points.iter().zip(&k.points) {
        assert!((p.truncate() - *q).length() < 1e-15);
    }
    assert!(
        h.state_mut()
            .file_action(FileDialogKind::ExportSvg, svg.clone())
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text, to_svg(&list, &opts));
    let tree = resvg::usvg::Tree::from_str(&text, &resvg::usvg::Options::default())
        .expect("the domain SVG parses");
    assert_eq!(tree.size().to_int_size().width(), opts.width);

    // Both: domain (left) and 3-D view (right) at one height.
    h.state_mut().export_view = ExportView::Both;
    let both = dir.join("both.png");
    assert!(
        h.state_mut()
            .file_action(FileDialogKind::ExportPng, both.clone())
    );
    let img = RgbaImage::decode_png(&std::fs::read(&both).unwrap()).unwrap();
    let layout = h.state_mut().both_export().unwrap();
    let (od, ov) = (layout.parts[0].1, layout.parts[1].1);
    let (width, height) = layout.size();
    assert_eq!(img, layout.png().unwrap());
    // One title band over both views and one caption band under both: the views sit at the
    // same height, below the title, with neither title nor caption of their own.
    let (d, od_alone) = h.state_mut().domain_export_list();
    let (v, _) = h.state_mut().export_list();
    assert_eq!((width, od.height), (od_alone.width + ov.width, ov.height));
    assert!(layout.top > 0 && height > layout.top + od.height);
    assert_eq!(layout.bands.0.title, d.title.clone().or(v.title.clone()));
    assert_eq!(
        layout.bands.0.caption,
        d.caption.clone().or(v.caption.clone())
    );
    assert!(layout.bands.0.title.is_some() && layout.bands.0.caption.is_some());
    assert!(
        layout
            .parts
            .iter()
            .all(|p| p.0.title.is_none() && p.0.caption.is_none())
    );
    let (left, right) = (
        render(&layout.parts[0].0, &od).unwrap(),
        render(&layout.parts[1].0, &ov).unwrap(),
    );
    for (x, y) in [
        (5, 5),
        (od.width / 2, od.height / 2),
        (od.width - 1, od.height - 1),
    ] {
        assert_eq!(img.pixel(x, layout.top + y), left.pixel(x, y), "({x}, {y})");
    }
    for (x, y) in [
        (0, 0),
        (ov.width / 2, ov.height / 2),
        (ov.width - 1, ov.height / 3),
    ] {
        let px = img.pixel(od.width + x, layout.top + y);
        assert_eq!(px, right.pixel(x, y), "({x}, {y})");
    }
    let both_svg = dir.join("both.svg");
    assert!(
        h.state_mut()
            .file_action(FileDialogKind::ExportSvg, both_svg.clone())
    );
    let text = std::fs::read_to_string(&both_svg).unwrap();
    let tree = resvg::usvg::Tree::from_str(&text, &resvg::usvg::Options::default())
        .expect("the side-by-side SVG parses");
    let size = tree.size().to_int_size();
    assert_eq!((size.width(), size.height()), (width, height));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Domain-view gestures through the display-list widget: a B-spline curve with weights,
/// Shift+click inserts into the nearest leg, a second curve gets its own colour.
#[test]
fn domain_insert_and_a_second_curve_through_the_display_list_view() {
    let mut h = harness();
    let map = domain_map(&h);
    let k = h.state().doc.curve_net(0).unwrap();
    // Shift+click near the middle of leg k1–k2 inserts there (index 2).
    let mid = (k.points[1] + k.points[2]) * 0.5;
    h.hover_at(map.to_screen(mid));
    h.run();
    h.event(eframe::egui::Event::ModifiersChanged(Modifiers::SHIFT));
    h.drag_at(map.to_screen(mid));
    h.run();
    h.drop_at(map.to_screen(mid));
    h.run();
    h.event(eframe::egui::Event::ModifiersChanged(Modifiers::NONE));
    h.run();
    let net = h.state().doc.curve_net(0).unwrap();
    assert_eq!(net.points.len(), 5);
    assert!(
        (net.points[2] - mid).length() < tol(&map),
        "{:?}",
        net.points
    );
    // A new curve: its first point, its own colour, drawn in the domain list.
    h.state_mut().new_curve_pending = true;
    click(&mut h, map.to_screen(DVec2::new(0.8, 0.15)));
    let app = h.state();
    assert_eq!(app.doc.curves.len(), 2);
    assert_ne!(app.doc.curves[0].color, app.doc.curves[1].color);
    let list = app.domain_list(&eframe::egui::Visuals::dark());
    let [r, g, b] = app.doc.curves[1].color.unwrap();
    let found = list.items.iter().any(|i| {
        matches!(i, blossom_render::Item::Point { pos, color, .. }
            if (color.r, color.g, color.b) == (r, g, b)
                && (pos.truncate() - DVec2::new(0.8, 0.15)).length() < tol(&map))
    });
    assert!(found, "the new curve's point is in the domain list");
}

/// A surface that maps into R² (Lasser's "2D solid", Fig. 1) is shown in a 2D view: its
/// control points are dragged in the plane, one undo step per drag.
#[test]
fn planar_surface_gets_a_2d_view_with_draggable_points() {
    use blossom::glam::DVec3;
    use blossom_render::{View, frame::ViewMapper};
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/lasser-fig1.json");
    let mut h = harness();
    assert!(h.state_mut().open_path(path));
    h.run();
    let original = h.state().doc.clone();
    let view = h
        .state()
        .planar_view()
        .expect("a planar surface has a 2D view");
    let list = h.state().view3d_list(&eframe::egui::Visuals::dark());
    let (View::Plane { min, max }, View::Plane { min: a, max: b }) = (&view, &list.view) else {
        panic!("{:?}", list.view)
    };
    assert!((*min - *a).length() < 1e-12 && (*max - *b).length() < 1e-12);
    // Drag control point b11 by (+40, −30) pixels.
    let net = original.surface_net(0).unwrap();
    let k = net.degree.1 + 2; // b_{1,1}
    let rect = h.state().view_rect.unwrap();
    let View::Plane { min, max } = view else {
        unreachable!()
    };
    let mapper = ViewMapper::new(
        &View::Plane { min, max },
        blossom::glam::DVec2::ZERO,
        blossom::glam::DVec2::new(rect.width() as f64, rect.height() as f64),
    );
    let (q, _) = mapper.map(net.points[k]).unwrap();
    let from = rect.min + eframe::egui::vec2(q.x as f32, q.y as f32);
    let to = from + eframe::egui::vec2(40.0, -30.0);
    drag(&mut h, from, to);
    let moved = h.state().doc.surface_net(0).unwrap().points[k];
    let ViewMapper::Plane { scale, .. } = mapper else {
        unreachable!()
    };
    let want = net.points[k] + DVec3::new(40.0, 30.0, 0.0) / scale;
    assert!((moved - want).length() < 1.5 / scale, "{moved} vs {want}");
    assert_eq!(moved.z, 0.0);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, original);
}

/// The domain view pans and zooms like the 2D view: the wheel (here a pinch) zooms about the
/// pointer's view, a click lands where the zoomed picture shows the parameter point, a drag
/// on empty space pans without editing anything, and *Fit* shows the whole square again.
#[test]
fn domain_view_pans_and_zooms_and_clicks_follow() {
    let mut h = harness();
    let rect = h.state().domain_rect.unwrap();
    let whole = h.state().domain_map().unwrap();
    assert_eq!(whole.square, DomainMap::fit(rect).square);
    h.hover_at(rect.center());
    h.run();
    h.event(eframe::egui::Event::Zoom(2.0));
    h.run();
    let zoomed = h.state().domain_map().unwrap();
    let ratio = zoomed.square.width() / whole.square.width();
    assert!((ratio - 2.0).abs() < 1e-3, "zoom ×{ratio}");
    // A click at the zoomed picture of (0.55, 0.45) adds the point (0.55, 0.45).
    let n = h.state().doc.curve_net(0).unwrap().points.len();
    let want = DVec2::new(0.55, 0.45);
    click(&mut h, zoomed.to_screen(want));
    let net = h.state().doc.curve_net(0).unwrap();
    assert_eq!(net.points.len(), n + 1);
    let tol = 1.5 / zoomed.square.width() as f64;
    assert!(
        net.points.iter().any(|p| (*p - want).length() < tol),
        "{:?}",
        net.points
    );
    // A drag that starts away from every control point pans the view.
    let far = |q: Pos2| {
        net.points
            .iter()
            .all(|p| zoomed.to_screen(*p).distance(q) > 40.0)
    };
    let from = (0..20)
        .flat_map(|i| (0..20).map(move |j| (i, j)))
        .map(|(i, j)| {
            rect.min
                + eframe::egui::vec2(rect.width(), rect.height())
                    * eframe::egui::vec2(0.2 + 0.03 * i as f32, 0.2 + 0.03 * j as f32)
        })
        .find(|q| far(*q))
        .expect("a place without control points");
    let doc = h.state().doc.clone();
    drag(&mut h, from, from + eframe::egui::vec2(60.0, 0.0));
    let panned = h.state().domain_map().unwrap();
    let dx = panned.square.center().x - zoomed.square.center().x;
    assert!((40.0..=61.0).contains(&dx), "panned by {dx} px");
    assert_eq!(h.state().doc, doc, "panning edits nothing");
    h.get_by_label("Fit").click();
    h.run();
    assert_eq!(h.state().domain_map().unwrap().square, whole.square);
}

/// While a control point of a planar surface is dragged past the edge of the 2D view, the
/// view keeps its rectangle (no rescaling under the pointer); after the drop it frames the
/// new geometry.
#[test]
fn the_2d_view_keeps_its_bounds_during_a_drag() {
    use blossom_render::{View, frame::ViewMapper};
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/lasser-fig1.json");
    let mut h = harness();
    assert!(h.state_mut().open_path(path));
    h.run();
    let view = h.state().planar_view().expect("a 2D view");
    let net = h.state().doc.surface_net(0).unwrap();
    let rect = h.state().view_rect.unwrap();
    let mapper = ViewMapper::new(
        &view,
        DVec2::ZERO,
        DVec2::new(rect.width() as f64, rect.height() as f64),
    );
    let (q, _) = mapper.map(net.points[0]).unwrap();
    let from = rect.min + eframe::egui::vec2(q.x as f32, q.y as f32);
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=6 {
        h.hover_at(from + eframe::egui::vec2(-25.0, 20.0) * k as f32);
        h.run();
        assert_eq!(h.state().planar_view(), Some(view.clone()), "step {k}");
    }
    h.drop_at(from + eframe::egui::vec2(-150.0, 120.0));
    h.run();
    let moved = h.state().doc.surface_net(0).unwrap().points[0];
    assert!((moved - net.points[0]).length() > 0.05, "the point moved");
    let (View::Plane { min: a, .. }, Some(View::Plane { min: b, .. })) =
        (&view, h.state().planar_view())
    else {
        panic!("a 2D view")
    };
    assert!(
        b.x < a.x && b.y < a.y,
        "after the drop the view frames the moved point"
    );
}
