//! The editor shows what `blossom render` draws: for every example scene, in every workspace
//! and each of its views, the display list the window painted (without its interaction
//! overlay) equals, as a display-list snapshot, the list that `blossom render SCENE
//! --workspace W [--view domain] -o OUT.txt` writes. The editor opens the scene as a user
//! does (File ▸ Open), switches to the light theme and to the workspace, and paints until the
//! exact dimension of a triangulation has arrived from its worker thread. Where the editor
//! shows no picture (the triangles workspace of a scene without triangulations), `blossom
//! render` must refuse with a message saying so.

mod common;

use blossom_app::document::{Theme, Workspace};
use blossom_app::gui::EditorApp;
use blossom_render::snapshot::{line_diff, to_text};
use common::harness;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every example scene under `assets/`.
fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("assets/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(v.len() >= 20, "the example scenes are missing: {v:?}");
    v
}

/// The snapshot text `blossom render` writes for `scene` in `workspace`.
fn rendered(scene: &Path, workspace: &str, domain: bool) -> Result<String, String> {
    let out = std::env::temp_dir().join(format!(
        "blossom-same-picture-{}-{}-{workspace}-{domain}.txt",
        std::process::id(),
        scene.file_stem().unwrap().to_string_lossy()
    ));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_blossom"));
    cmd.arg("render")
        .arg(scene)
        .args(["--workspace", workspace, "--no-titles", "-o"])
        .arg(&out);
    if domain {
        cmd.args(["--view", "domain"]);
    }
    let o = cmd.output().map_err(|e| e.to_string())?;
    if !o.status.success() {
        return Err(String::from_utf8_lossy(&o.stderr).into_owned());
    }
    let text = std::fs::read_to_string(&out).map_err(|e| e.to_string())?;
    let _ = std::fs::remove_file(&out);
    Ok(text)
}

#[test]
fn the_editor_paints_what_blossom_render_draws_for_every_scene_and_workspace() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for scene in scenes() {
        let mut h = harness();
        h.state_mut().record_painted = true;
        assert!(
            h.state_mut().open_path(scene.clone()),
            "{}",
            scene.display()
        );
        h.state_mut().doc.view.theme = Theme::Light;
        h.run();
        for (workspace, name, views) in [
            (
                Workspace::Composition,
                "composition",
                &[("3d", false), ("domain", true)][..],
            ),
            (Workspace::Ffd, "ffd", &[("3d", false)][..]),
            (
                Workspace::Triangles,
                "triangles",
                &[("triangles-3d", false), ("triangles-plane", true)][..],
            ),
        ] {
            let app: &mut EditorApp = h.state_mut();
            app.doc.view.workspace = workspace;
            app.painted.clear();
            h.run();
            // The exact dimension (the free ordinates) comes from a worker thread.
            for _ in 0..600 {
                if !h.state().triangles.report_busy() {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(10));
                h.run();
            }
            h.run();
            for &(view, domain) in views {
                let what = format!("{} in {name}, view {view}", scene.display());
                let Some(list) = h.state().painted.get(view) else {
                    // An empty workspace (the triangles one without a triangulation) shows
                    // no picture; the command line then says why it draws none.
                    match rendered(&scene, name, domain) {
                        Err(e)
                            if e.contains("no triangulation") || e.contains("no domain view") =>
                        {
                            checked += 1
                        }
                        other => failures.push(format!(
                            "{what}: the editor painted no such view, blossom render: {other:?}"
                        )),
                    }
                    continue;
                };
                let editor = to_text(list);
                match rendered(&scene, name, domain) {
                    Ok(cli) if cli == editor => checked += 1,
                    Ok(cli) => {
                        let (n, diff) = line_diff(&cli, &editor, 12);
                        failures.push(format!("{what}: {n} lines differ\n{diff}"));
                    }
                    Err(e) => failures.push(format!("{what}: blossom render failed: {e}")),
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} pictures differ:\n{}",
        failures.len(),
        failures.len() + checked,
        failures.join("\n")
    );
    assert!(checked >= 100, "only {checked} pictures compared");
}

/// The comparison sees the view state: the FFD workspace showing the control-point-only
/// approximation is not the picture of a document just opened.
#[test]
fn a_different_view_state_paints_a_different_picture() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/ffd-vase.json");
    let mut h = harness();
    h.state_mut().record_painted = true;
    assert!(h.state_mut().open_path(scene.clone()));
    h.state_mut().doc.view.theme = Theme::Light;
    h.state_mut().doc.view.workspace = Workspace::Ffd;
    h.run();
    let cli = rendered(&scene, "ffd", false).expect("blossom render");
    assert_eq!(
        to_text(&h.state().painted["3d"]),
        cli,
        "the exact deformation"
    );
    h.state_mut().show_approx_ffd = true;
    h.run();
    assert_ne!(to_text(&h.state().painted["3d"]), cli, "the approximation");
}

/// The colours `blossom render --workspace` uses are those of the window in the light theme,
/// and the dark constants those of the dark theme.
#[test]
fn the_command_line_colours_are_the_windows() {
    use blossom_app::gui::dl_view::view_colors;
    use blossom_app::picture::editor::ViewColors;
    use eframe::egui::Visuals;
    assert_eq!(view_colors(&Visuals::light()), ViewColors::LIGHT);
    assert_eq!(view_colors(&Visuals::dark()), ViewColors::DARK);
}
