//! What a user must be able to trust, tested with egui_kittest (no GPU): nothing replaces
//! unsaved work without asking, the numbers in the inspector and status bar describe the
//! picture of the same frame, and File ▸ Export writes the workspace that is on screen.

use blossom::glam::{DVec2, DVec3};
use blossom_app::document::{Document, Workspace};
use blossom_app::gui::{DomainMap, EditorApp, Replacement, examples};
use blossom_render::{DisplayList, Item};
use eframe::egui::{Key, Modifiers, Pos2};
mod common;
use common::{click, harness};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn domain_map(h: &Harness<'_, EditorApp>) -> DomainMap {
    DomainMap::fit(h.state().domain_rect.expect("the domain view was drawn"))
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("blossom-trust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Adds a control point to the default scene's curve (degree 3 → 4): the document is dirty.
fn edit(h: &mut Harness<'_, EditorApp>) {
    let map = domain_map(h);
    click(h, map.to_screen(DVec2::new(0.55, 0.35)));
    assert_eq!(h.state().doc.curve_net(0).unwrap().points.len(), 5);
    assert!(h.state().dirty());
}

#[test]
fn new_with_unsaved_changes_asks_and_cancel_keeps_everything() {
    let mut h = harness();
    edit(&mut h);
    let before = h.state().doc.clone();
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert!(matches!(
        h.state().pending_replacement(),
        Some(Replacement::New)
    ));
    h.get_by_label_contains("has changes that are not saved");
    h.get_by_label("Cancel").click();
    h.run();
    assert_eq!(h.state().doc, before, "Cancel must keep the document");
    assert!(h.state().pending_replacement().is_none());
    // Undo still works: the edit is still in the history.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc.curve_net(0).unwrap().points.len(), 4);
}

#[test]
fn escape_cancels_and_discard_goes_on() {
    let mut h = harness();
    edit(&mut h);
    h.state_mut().new_document();
    h.run();
    h.key_press(Key::Escape);
    h.run();
    assert!(h.state().pending_replacement().is_none());
    assert_eq!(h.state().doc.curves.len(), 1);
    h.state_mut().new_document();
    h.run();
    h.get_by_label("Discard").click();
    h.run();
    assert!(
        h.state().doc.curves.is_empty(),
        "Discard starts the new scene"
    );
    assert!(!h.state().dirty());
}

#[test]
fn open_with_unsaved_changes_can_save_first() {
    let mut h = harness();
    let mine = temp("mine.json");
    h.state_mut().save_to(mine.clone());
    edit(&mut h);
    let edited = h.state().doc.clone();
    let (_, example) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("lasser-example1.json"))
        .expect("the Lasser example");
    assert!(h.state_mut().open_path(example.clone()));
    h.run();
    assert_eq!(
        h.state().doc,
        edited,
        "nothing is replaced before the answer"
    );
    h.get_by_label("Save").click();
    h.run();
    // Saved to its own file first, then the other file opened.
    assert_eq!(Document::load(&mine).unwrap(), edited);
    assert_eq!(h.state().doc, Document::load(&example).unwrap());
    assert_eq!(h.state().path.as_deref(), Some(example.as_path()));
}

#[test]
fn save_without_a_path_asks_for_one_and_then_goes_on() {
    let mut h = harness();
    edit(&mut h);
    let edited = h.state().doc.clone();
    h.state_mut().new_document();
    h.run();
    h.get_by_label("Save").click();
    h.run();
    // The untitled scene has no file: Save As asks for one; nothing is replaced yet.
    assert!(h.state().file_dialog.is_some());
    assert_eq!(h.state().doc, edited);
    let path = temp("untitled.json");
    // The field holds a suggested name; replace it, as a user selecting it and typing does.
    h.state_mut().file_dialog.as_mut().unwrap().path = path.display().to_string();
    h.run();
    h.get_by_label("Save").click();
    h.run();
    assert_eq!(Document::load(&path).unwrap(), edited);
    assert!(h.state().doc.curves.is_empty(), "then the new scene");
}

#[test]
fn closing_with_unsaved_changes_asks() {
    let mut h = harness();
    edit(&mut h);
    h.state_mut().replace_document(Replacement::Quit);
    h.run();
    h.get_by_label_contains("Save them before closing Blossom?");
    h.get_by_label("Cancel").click();
    h.run();
    assert!(!h.state().quit_confirmed());
    h.state_mut().replace_document(Replacement::Quit);
    h.run();
    h.get_by_label("Discard").click();
    h.run();
    assert!(h.state().quit_confirmed());
}

#[test]
fn examples_open_as_untitled_copies() {
    let mut h = harness();
    let (_, example) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("ffd-vase.json"))
        .expect("the vase example");
    assert!(h.state_mut().open_example(example.clone()));
    h.run();
    assert_eq!(h.state().doc, Document::load(&example).unwrap());
    assert!(
        h.state().path.is_none(),
        "Save must not write into the examples"
    );
    // Save As suggests the example's name in the user's documents (or home) folder, and
    // Export the same name with the picture's extension; Open starts in that folder.
    let folder = blossom_app::gui::default_folder();
    assert!(folder.is_absolute() && folder.is_dir(), "{folder:?}");
    let suggested = |h: &mut Harness<'_, EditorApp>, kind| {
        h.state_mut().open_file_dialog(kind);
        let p = std::path::PathBuf::from(&h.state().file_dialog.as_ref().unwrap().path);
        h.state_mut().file_dialog = None;
        p
    };
    let save_as = suggested(&mut h, blossom_app::gui::FileDialogKind::SaveAs);
    assert_eq!(save_as, folder.join("ffd-vase.json"));
    let png = suggested(&mut h, blossom_app::gui::FileDialogKind::ExportPng);
    assert_eq!(png, folder.join("ffd-vase.png"));
    let open = suggested(&mut h, blossom_app::gui::FileDialogKind::Open);
    assert_eq!(open, folder);
    // File ▸ New forgets the name.
    h.state_mut().new_document();
    assert_eq!(
        suggested(&mut h, blossom_app::gui::FileDialogKind::SaveAs),
        folder.join("scene.json")
    );
}

/// After one frame of any edit the status bar and the inspector show the composed degree of
/// the curve the views draw: (3 + 3)·N for the bicubic default surface. One `step` is one
/// painted frame.
#[test]
fn inspector_and_status_bar_agree_with_the_view_in_the_same_frame() {
    let mut h = harness();
    let map = domain_map(&h);
    let at: Pos2 = map.to_screen(DVec2::new(0.55, 0.35));
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.step();
    let app = h.state();
    assert_eq!(app.doc.curve_net(0).unwrap().degree(), 4);
    assert_eq!(app.derived.curves[0].as_ref().unwrap().degree, 24);
    h.get_by_label_contains("degree 4, composed degree 24, 25 points");
    h.get_by_label_contains("(degree 4, composed 24)");
    // Undo: one frame later everything says degree 3 again.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.step();
    h.get_by_label_contains("degree 3, composed degree 18, 19 points");
    h.get_by_label_contains("(degree 3, composed 18)");
    // Redo.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Y);
    h.step();
    h.get_by_label_contains("degree 4, composed degree 24, 25 points");
}

fn xy_bounds(list: &DisplayList, mesh_only: bool) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for item in &list.items {
        let pts: Vec<DVec3> = match item {
            Item::Mesh { positions, .. } => positions.clone(),
            Item::Point { pos, .. } if !mesh_only => vec![*pos],
            _ => continue,
        };
        for p in pts {
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
        }
    }
    (lo, hi)
}

/// File ▸ Export from the triangles workspace writes the triangles on screen: the 3-D picture
/// is the patches over the triangulation's domain (not the composition surface), the domain
/// picture has a point at every vertex.
#[test]
fn export_from_the_triangles_workspace_writes_the_triangles() {
    let mut h = harness();
    let (composition, _) = h.state_mut().export_list();
    h.get_by_label("Triangles").click();
    h.run();
    assert_eq!(h.state().doc.view.workspace, Workspace::Triangles);
    h.get_by_label("New triangulation").click();
    h.run();
    let verts = h.state().tri().expect("a triangulation").vertices();
    let (vlo, vhi) = verts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let (list, _) = h.state_mut().export_list();
    assert_ne!(list, composition);
    let (lo, hi) = xy_bounds(&list, true);
    assert!(
        (lo - vlo).abs().max_element() < 1e-9 && (hi - vhi).abs().max_element() < 1e-9,
        "patches span {lo}..{hi}, the triangulation {vlo}..{vhi}"
    );
    let (dom, _) = h.state_mut().domain_export_list();
    for v in &verts {
        assert!(
            dom.items.iter().any(|i| matches!(i,
                Item::Point { pos, .. } if (pos.truncate() - *v).length() < 1e-12)),
            "no point at vertex {v}"
        );
    }
    // The PNG of the chosen view is written from that list.
    let (png, w, hgt) = h.state_mut().export_bytes(false).unwrap();
    assert!(png.starts_with(b"\x89PNG") && w > 0 && hgt > 0);
}

#[test]
fn a_new_scene_has_no_caption_of_the_default_curve() {
    let mut h = harness();
    assert!(!h.state().doc.caption.is_empty());
    h.key_press_modifiers(Modifiers::COMMAND, Key::N);
    h.run();
    assert!(h.state().doc.curves.is_empty());
    assert!(
        h.state().doc.caption.is_empty(),
        "{}",
        h.state().doc.caption
    );
}

/// An error stays in the status bar until replaced and is shown whole in the message window;
/// an information message expires.
#[test]
fn messages_are_shown_whole_and_information_expires() {
    let mut h = harness();
    let long = format!(
        "could not open: {} — the end of the message",
        "x".repeat(300)
    );
    h.state_mut().error(long.clone());
    h.run();
    h.state_mut().show_message = true;
    h.run();
    // The whole text is in the window's text field.
    assert!(h.query_all_by_value(&long).count() >= 1);
    h.get_by_label("Dismiss").click();
    h.run();
    assert!(h.state().message.is_none());
    h.state_mut().info("undone");
    h.run();
    assert!(h.state().message.is_some());
    // Seven and a half seconds of egui time later (a kittest step is 1/4 s) it is gone.
    for _ in 0..30 {
        h.step();
    }
    assert!(h.state().message.is_none(), "{:?}", h.state().message);
}

/// The eye of the document's camera, and the bounding box of what the 3-D view shows.
fn eye_and_box(h: &mut Harness<'_, EditorApp>) -> (DVec3, DVec3, DVec3) {
    let cam = blossom_app::gui::orbit_camera(&h.state().doc.view.camera);
    let (list, _) = h.state_mut().export_list();
    let (lo, hi) = list.bounds().unwrap();
    (cam.eye, lo, hi)
}

/// Reset and every preset frame the bounding sphere of what is shown, so the camera is never
/// inside the FFD teapot; opening the teapot frames it too, and a camera that shows the whole
/// scene (the default scene's) is kept.
#[test]
fn camera_presets_frame_the_scene_and_never_sit_inside_it() {
    let mut h = harness();
    let default_camera = h.state().doc.view.camera.clone();
    let (_, teapot) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("ffd-teapot.json"))
        .expect("the teapot example");
    assert!(h.state_mut().open_example(teapot));
    h.run();
    assert_eq!(h.state().doc.view.workspace, Workspace::Ffd);
    assert!(
        h.state_mut().camera_shows_everything(),
        "opening frames the teapot"
    );
    for preset in ["Reset", "Top", "Front", "Side", "Iso"] {
        h.get_by_label(preset).click();
        h.run();
        let (eye, lo, hi) = eye_and_box(&mut h);
        let r = 0.5 * (hi - lo).length();
        assert!(
            (eye - (lo + hi) * 0.5).length() > r,
            "{preset}: the eye {eye} is inside the bounding sphere of {lo}..{hi}"
        );
        assert!(h.state_mut().camera_shows_everything(), "{preset}");
    }
    // The default scene's own camera shows it whole and is kept when it is opened.
    let (_, default) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("default.json"))
        .unwrap();
    h.state_mut().open_example(default);
    h.run();
    assert_eq!(h.state().doc.view.camera, default_camera);
}

/// File ▸ Export CAD writes the exact STEP of the vase (8 patches of degree (18, 18)); the STEP
/// file dropped onto the window opens as an untitled scene of those 8 B-spline surfaces; a
/// file that cannot be read replaces nothing.
#[test]
fn cad_export_and_a_dropped_step_file() {
    let mut h = harness();
    let (_, vase) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("ffd-vase.json"))
        .unwrap();
    h.state_mut().open_example(vase);
    h.run();
    let step = temp("vase.step");
    assert!(
        h.state_mut().export_cad(step.clone()),
        "{:?}",
        h.state().message
    );
    let m = h.state().message.clone().unwrap();
    assert!(
        m.text.contains("8 surface(s)") && m.text.contains("degree ≤ 18"),
        "{m:?}"
    );
    // Drop it onto the window.
    #[derive(Debug)]
    struct Dropped(std::path::PathBuf);
    impl eframe::egui::DroppedFile for Dropped {
        fn path(&self) -> &std::path::Path {
            &self.0
        }
        fn bytes(&self) -> Result<Vec<u8>, String> {
            std::fs::read(&self.0).map_err(|e| e.to_string())
        }
    }
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(step.clone())));
    h.run();
    let doc = &h.state().doc;
    assert_eq!(doc.surfaces.len(), 8, "{:?}", h.state().message);
    assert!(doc.volumes.is_empty());
    assert!(h.state().path.is_none(), "imported scenes are untitled");
    // A broken file: an error, and the document stays.
    let before = h.state().doc.clone();
    let bad = temp("broken.step");
    std::fs::write(
        &bad,
        "ISO-10303-21;\nDATA;\n#1=B_SPLINE_SURFACE_WITH_KNOTS(",
    )
    .unwrap();
    assert!(!h.state_mut().open_path(bad));
    h.run();
    assert_eq!(h.state().doc, before);
    assert!(h.state().message.as_ref().unwrap().error);
}

/// A STEP file with an entity Blossom does not import asks before the rest opens; Cancel keeps
/// the document. File ▸ CAD degree limit writes the teapot (degree 27) at degree 25 and
/// reports the error reached.
#[test]
fn partial_cad_imports_ask_and_the_degree_limit_reports_its_error() {
    let mut h = harness();
    let (_, teapot) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("ffd-teapot.json"))
        .unwrap();
    h.state_mut().open_example(teapot);
    h.run();
    h.state_mut().cad_max_degree = Some(25);
    let step = temp("teapot.step");
    assert!(
        h.state_mut().export_cad(step.clone()),
        "{:?}",
        h.state().message
    );
    let m = h.state().message.clone().unwrap().text;
    assert!(
        m.contains("degree ≤ 25") && m.contains("approximated within"),
        "{m}"
    );
    // Add a surface type the importer does not take (a plane).
    let text = std::fs::read_to_string(&step).unwrap();
    let extra = text.replacen("DATA;\n", "DATA;\n#999999=PLANE('',#1);\n", 1);
    assert_ne!(extra, text);
    let partial = temp("teapot-extra.step");
    std::fs::write(&partial, extra).unwrap();
    let before = h.state().doc.clone();
    assert!(h.state_mut().open_path(partial.clone()));
    h.run();
    let notes = h
        .state()
        .pending_import_notes()
        .expect("a question")
        .to_vec();
    assert!(
        notes.iter().any(|n| n.contains("PLANE #999999")),
        "{notes:?}"
    );
    h.get_by_label_contains("PLANE #999999");
    h.get_by_label("Cancel").click();
    h.run();
    assert_eq!(h.state().doc, before, "Cancel keeps the document");
    assert!(h.state_mut().open_path(partial));
    h.run();
    h.get_by_label("Open the rest").click();
    h.run();
    assert_eq!(h.state().doc.surfaces.len(), 32, "the teapot's 32 patches");
}

/// In the triangles workspace the status bar tells triangle facts (size, space, dimension),
/// not the composition's; Ctrl+plus and Ctrl+minus zoom the interface.
#[test]
fn triangles_status_bar_and_interface_zoom() {
    let mut h = harness();
    h.get_by_label("Triangles").click();
    h.run();
    h.get_by_label("New triangulation").click();
    h.run();
    for _ in 0..40 {
        h.step();
        if !h.state().triangles.report_busy() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    h.run();
    let t = h.state().tri().unwrap().clone();
    let n = t.degree.unwrap();
    let facts = format!(
        "{}: {} vertices, {} triangles",
        t.name,
        t.points.len(),
        t.effective_triangles().unwrap().len()
    );
    h.get_by_label(&facts);
    h.get_by_label_contains(&format!(
        "degree {n}, C{} · dimension ",
        blossom_render::text::script(&t.smoothness.to_string(), false)
    ));
    assert!(h.query_by_label_contains("composed degree").is_none());
    // Interface zoom.
    let z0 = h.ctx.zoom_factor();
    h.key_press_modifiers(Modifiers::COMMAND, Key::Plus);
    h.run();
    let z1 = h.ctx.zoom_factor();
    assert!(z1 > z0, "Ctrl+plus: {z0} -> {z1}");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Minus);
    h.run();
    assert!(h.ctx.zoom_factor() < z1);
}

/// The teaching view writes Lasser's combination as the paper does: in Example 1, B₂ is
/// 1/6·(…) + 4/6·(…) + 1/6·(…), shown as fractions, not decimals.
#[test]
fn teaching_view_writes_lassers_weights_as_fractions() {
    let mut h = harness();
    let (_, ex1) = examples()
        .into_iter()
        .find(|(_, p)| p.ends_with("lasser-example1.json"))
        .expect("Lasser's Example 1");
    h.state_mut().open_example(ex1);
    h.run();
    if h.state().doc.view.teaching.is_none() {
        h.get_by_label("Teaching view (Lasser Figs. 2c–2f)").click();
        h.run();
    }
    let tv = h
        .state_mut()
        .doc
        .view
        .teaching
        .as_mut()
        .expect("teaching on");
    tv.stage = 99;
    tv.combination = 2;
    h.run();
    assert_eq!(
        h.query_all_by_label_contains("B₂ = ").count(),
        1,
        "B₂ is written out"
    );
    assert!(h.query_all_by_label_contains("B₂ = 1/6·").count() == 1);
    assert!(h.query_all_by_label_contains(" + 4/6·").count() >= 1);
    assert!(h.query_by_label_contains("0.6667").is_none());
    assert!(h.query_by_label_contains("0.1667").is_none());
}

/// Help ▸ Shortcuts lists the current workspace's own keys first, then the common ones.
#[test]
fn help_shortcuts_follow_the_workspace() {
    let mut h = harness();
    h.state_mut().show_shortcuts = true;
    h.run();
    h.get_by_label("Composition workspace");
    h.get_by_label("click (domain)");
    assert!(h.query_by_label("click (plane)").is_none());
    h.get_by_label("Ctrl+plus / Ctrl+minus");
    h.state_mut().doc.view.workspace = Workspace::Triangles;
    h.run();
    h.get_by_label("Triangles workspace");
    h.get_by_label("click (plane)");
    assert!(h.query_by_label("click (domain)").is_none());
}

#[test]
fn the_side_panel_keeps_its_width_across_workspaces() {
    let mut h = harness();
    let left = |h: &egui_kittest::Harness<'_, EditorApp>| h.state().domain_rect.unwrap().min.x;
    let before = left(&h);
    h.get_by_label("Triangles").click();
    h.run();
    h.run();
    assert_eq!(h.state().doc.view.workspace, Workspace::Triangles);
    h.get_by_label("Morgan–Scott").click();
    h.run();
    h.run();
    // With a triangulation the triangles panel has its widest rows (the load-points field).
    let during = h.state().triangles.plane_rect.unwrap().min.x;
    assert!(
        (during - before).abs() < 1.0,
        "the inspector is {during} wide in Triangles, {before} in Composition"
    );
    h.get_by_label("Composition").click();
    h.run();
    h.run();
    let after = left(&h);
    assert!(
        (after - before).abs() < 1.0,
        "the inspector widened from {before} to {after} after a visit to Triangles"
    );
}

/// No example widens the side panel: every scene of the composition workspace puts the
/// domain view where the default scene does (long curve names are cut short, whole on hover).
#[test]
fn no_example_widens_the_side_panel() {
    let mut h = harness();
    let left = |h: &Harness<'_, EditorApp>| h.state().domain_rect.unwrap().min.x;
    let default = left(&h);
    let mut checked = 0;
    for (name, path) in examples() {
        assert!(h.state_mut().open_path(path), "{name}");
        h.run();
        h.run();
        if h.state().doc.view.workspace != Workspace::Composition {
            continue;
        }
        checked += 1;
        let x = left(&h);
        assert!(
            (x - default).abs() < 1.0,
            "{name}: the domain view starts at {x}, at {default} for the default scene"
        );
    }
    assert!(checked >= 10, "{checked}");
}

/// Opening a scene and looking at it changes nothing: after a few frames of every example
/// the document is still unmodified (no "•" in the title, no question when closing).
#[test]
fn looking_at_an_example_leaves_it_unmodified() {
    let mut h = harness();
    let mut changed = Vec::new();
    for (name, path) in examples() {
        assert!(h.state_mut().open_path(path), "{name}");
        for _ in 0..6 {
            h.run();
        }
        if h.state().dirty() {
            changed.push(name);
            // Mark it saved, so that the next example opens without the unsaved-work question.
            let doc = h.state().doc.clone();
            h.state_mut().set_document(doc, None);
        }
    }
    assert!(
        changed.is_empty(),
        "opened and modified by looking: {changed:?}"
    );
}

/// The controls a student would not understand from their names alone say what they do when
/// the pointer rests on them (hovering shows the tooltip).
#[test]
fn controls_explain_themselves_on_hover() {
    fn shows(h: &mut Harness<'_, EditorApp>, control: &str, words: &str) {
        h.get_by_label(control).hover();
        for _ in 0..40 {
            h.step();
            if h.query_by_label_contains(words).is_some() {
                return;
            }
        }
        panic!("hovering {control:?} shows no tooltip with {words:?}");
    }
    let mut h = harness();
    shows(&mut h, "FFD", "deformed exactly");
    shows(&mut h, "Replace", "flat net of degree");
    shows(&mut h, "Rational curve (weights)", "Theorem 3");
    h.get_by_label("Triangles").click();
    h.run();
    h.get_by_label("Cubic C¹ patches").click();
    h.run();
    shows(&mut h, "Bézier patches", "Theorem 5");
    shows(&mut h, "Zebra", "reflection lines");
    shows(&mut h, "Isophotes", "bands of equal light");
    shows(&mut h, "Delaunay", "Delaunay triangulation");
    shows(&mut h, "Draw triangles", "click three vertices");
    shows(&mut h, "Clough–Tocher interpolant", "Theorem 9");
    shows(&mut h, "Generate (Franke, C¹)", "Franke's test");
}

/// The window draws the notation the pictures use: after the first frame egui's fonts have
/// the modifier letters, arrows and shapes that the shipped Ubuntu font lacks (Cʳ, Sₙʳ, →,
/// ■, ○), from the same symbols font as the exported pictures.
#[test]
fn the_window_has_the_glyphs_of_the_notation() {
    let mut h = harness();
    h.run();
    let text = "Cʳ Sₙʳ uᵢ → ∈ ■ ○ ▸ b₀₂ S₃¹ α ∂ ≠";
    for family in [
        eframe::egui::FontId::proportional(12.0),
        eframe::egui::FontId::monospace(12.0),
    ] {
        let missing: Vec<char> = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .filter(|c| !h.ctx.fonts_mut(|f| f.has_glyph(&family, *c)))
            .collect();
        assert!(missing.is_empty(), "{family:?} lacks {missing:?}");
    }
    // The pictures' text has them too.
    assert!(blossom_render::text::missing_glyphs(text).is_empty());
}
