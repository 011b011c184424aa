//! The README example, kept compiling and passing: render curves, a patch and a
//! saved scene, compare images, and check goldens (`tests/snapshots/readme-*.png`).
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom_app::picture::scene::{Scene, SceneOptions};
use blossom_render::{
    Camera, Color, DisplayList, GoldenOutcome, RenderOptions, SnapshotOutcome, Tolerance,
    check_golden, check_snapshot, compare_images, render,
};
use std::path::Path;

#[test]
fn my_curves_look_right() {
    // 1. A list of curves in the plane: exact Bézier points, drawn as a polyline.
    let curve = BezierCurve::new(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(0.3, 1.0),
        DVec2::new(1.0, 0.2),
    ])
    .unwrap();
    let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("My parabola");
    list.bezier_curve(&curve, 2.5, Color::ROSE)
        .control_polygon(curve.points());
    // What the picture says, as text (items, labels, coordinates to 1e-6 of the view).
    match check_snapshot(&list, Path::new("snapshots/readme-parabola.txt")) {
        Ok(SnapshotOutcome::Matched) => {}
        Ok(SnapshotOutcome::Updated { file, reason }) => {
            panic!("wrote {} ({reason}): look at it", file.display())
        }
        Err(e) => panic!("{e}"),
    }
    let image = render(&list, &RenderOptions::new(480, 320)).unwrap(); // RGBA, deterministic
    assert_eq!(image.pixel(0, 0), [255, 255, 255, 255]);

    // 2. A patch in 3D: any f(u, v) -> R³, shaded and depth-sorted, seen by a camera.
    let f = |u: f64, v: f64| DVec3::new(u, v, 0.3 * (u * v * 6.0).sin());
    let mut patch = DisplayList::with_camera(Camera::fit(
        DVec3::new(0.0, 0.0, -0.3),
        DVec3::new(1.0, 1.0, 0.3),
        -60.0,
        30.0,
    ));
    patch.parametric_surface(f, 24, 24, Color::SURFACE);
    patch.isolines(f, 6, 48, 0.8, Color::GREY);
    let image3d = render(&patch, &RenderOptions::new(480, 320)).unwrap();

    // 3. A saved Blossom scene (exact compositions computed by blossom).
    let text = std::fs::read_to_string("../assets/default.json").unwrap();
    let scene = Scene::from_json(&text).unwrap();
    let scene_image = render(
        &scene.display_list(&SceneOptions::default()).unwrap(),
        &RenderOptions::new(480, 320),
    )
    .unwrap();

    // Compare two images directly (tolerance + diff image) ...
    let c = compare_images(&image3d, &image3d, Tolerance::default()).unwrap();
    assert!(c.matches(), "{c}");

    // ... or against goldens: a mismatch writes <name>.new.png and <name>.diff.png beside
    // the golden and fails naming them; UPDATE_SNAPSHOTS=missing writes the missing goldens,
    // UPDATE_SNAPSHOTS=1 those that are missing or differ (never in CI), and says which.
    for (name, img) in [
        ("parabola", &image),
        ("patch", &image3d),
        ("default", &scene_image),
    ] {
        let golden = Path::new("snapshots").join(format!("readme-{name}.png"));
        match check_golden(img, &golden, Tolerance::default()) {
            Ok(GoldenOutcome::Matched(_)) => {}
            Ok(GoldenOutcome::Updated { golden, reason }) => {
                panic!("wrote {} ({reason}): look at it", golden.display())
            }
            Err(e) => panic!("{e}"),
        }
    }
}
