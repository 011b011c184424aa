//! Editor interaction tests with egui_kittest (no GPU): the editor's frame function runs
//! in a headless egui context and receives synthetic pointer and keyboard events.

use blossom::glam::DVec2;
use blossom_app::document::Document;
use blossom_app::gui::{DomainMap, EditorApp, examples};
use eframe::egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn harness() -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), EditorApp::new(None));
    h.run();
    h
}

fn domain_map(h: &Harness<'_, EditorApp>) -> DomainMap {
    DomainMap::fit(h.state().domain_rect.expect("the domain view was drawn"))
}

/// Press, move in a few steps, release: a drag as a user makes it.
fn drag(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=5 {
        h.hover_at(from + (to - from) * (k as f32 / 5.0));
        h.run();
    }
    h.drop_at(to);
    h.run();
}

fn click(h: &mut Harness<'_, EditorApp>, at: Pos2) {
    h.hover_at(at);
    h.run();
    h.drag_at(at);
    h.run();
    h.drop_at(at);
    h.run();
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
    let k = app.composer.curves[0].as_ref().unwrap();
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
    assert_eq!(h.state().composer.curves[0].as_ref().unwrap().degree, 24);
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
    let k = h.state().composer.curves[0].as_ref().unwrap();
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
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    h.run();
    let field = h.get_by_label("Path:");
    field.focus();
    field.type_text(&path.display().to_string());
    h.run();
    h.get_by_label("Open").click();
    h.run();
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
        for (i, c) in app.composer.curves.iter().enumerate() {
            // Bézier curves on Bézier surfaces are composed by the editor.
            let bezier = app.doc.curve_net(i).is_some()
                && app.doc.surface_net(app.doc.curves[i].surface).is_some();
            assert!(!bezier || c.is_ok(), "{name}: curve {i}: {c:?}");
        }
        for d in &app.composer.deformed {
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
    use blossom_app::document::Camera;
    use blossom_app::gui::{DlView, Navigation};
    use blossom_app::render::{Color, DisplayList};
    use eframe::egui;

    struct State {
        cam: Camera,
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
            cam: Camera::default(),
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
    assert_eq!(cam.distance, Camera::default().distance);
}
