//! SVG export: the SVG of a 2D view parses with `usvg`, and its rasterisation by
//! `resvg` resembles the PNG that the tiny-skia back end draws from the same display list.

use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom_render::{
    Color, DisplayList, RenderOptions, RgbaImage, Shading, Tolerance, compare_images, render,
    to_svg,
};

fn rasterize_svg(svg: &str) -> RgbaImage {
    let tree = resvg::usvg::Tree::from_str(svg, &resvg::usvg::Options::default())
        .expect("the exported SVG parses");
    let size = tree.size().to_int_size();
    let mut pm = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pm.as_mut(),
    );
    RgbaImage::decode_png(&pm.encode_png().unwrap()).unwrap()
}

/// Checks that `list` exports to an SVG that parses, has the requested size, and rasterises
/// to (almost) the PNG; returns the comparison for the caller's own checks.
pub fn check_svg_resembles_png(list: &DisplayList, w: u32, h: u32) {
    let opts = RenderOptions::new(w, h);
    let svg = to_svg(list, &opts);
    let from_svg = rasterize_svg(&svg);
    assert_eq!((from_svg.width(), from_svg.height()), (w, h));
    let png = render(list, &opts).unwrap();
    // Both pictures are painted by tiny-skia, but from differently rounded input (the SVG
    // keeps 2 decimals) and through resvg's own stroking: edge pixels may differ by a
    // fraction of their coverage. Allow channel differences up to 64/255 and 1 % of the
    // pixels beyond; a missing or moved curve changes far more than that.
    let tol = Tolerance::fraction_only(64, 0.01);
    let c = compare_images(&from_svg, &png, tol).unwrap();
    println!("SVG vs PNG: {c}");
    assert!(c.matches(), "SVG rasterisation differs from the PNG: {c}");
}

fn plane_scene() -> DisplayList {
    let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE)
        .titled("SVG export")
        .captioned("Curves, dashed polygons, points, labels and a flat mesh.");
    let c = BezierCurve::new(vec![
        DVec2::new(0.05, 0.1),
        DVec2::new(0.3, 1.0),
        DVec2::new(0.7, -0.1),
        DVec2::new(0.95, 0.9),
    ])
    .unwrap();
    l.mesh(
        vec![
            DVec3::new(0.55, 0.55, 0.0),
            DVec3::new(0.95, 0.6, 0.0),
            DVec3::new(0.7, 0.95, 0.0),
        ],
        vec![[0, 1, 2]],
        Color::SURFACE,
        Shading::Flat,
    );
    l.control_polygon(c.points());
    l.bezier_curve(&c, 3.0, Color::ROSE);
    l.label(DVec2::new(0.5, 0.5), "X(t) = Σ b_i B_i(t)");
    l
}

#[test]
fn svg_of_a_2d_view_parses_and_resembles_the_png() {
    check_svg_resembles_png(&plane_scene(), 320, 240);
}

#[test]
fn svg_differs_when_the_picture_differs() {
    // The resemblance check can fail: a moved curve is detected.
    let a = plane_scene();
    let mut b = plane_scene();
    b.items.push(blossom_render::Item::Polyline {
        points: vec![DVec3::new(0.0, 0.2, 0.0), DVec3::new(1.0, 0.3, 0.0)],
        width: 4.0,
        color: Color::BLACK,
        closed: false,
        dashed: false,
    });
    let opts = RenderOptions::new(320, 240);
    let from_svg = rasterize_svg(&to_svg(&b, &opts));
    let png = render(&a, &opts).unwrap();
    let tol = Tolerance::fraction_only(64, 0.01);
    assert!(!compare_images(&from_svg, &png, tol).unwrap().matches());
}

/// The 2D construction figures of `assets/` (Farin Figs. 1, 8, 10 and the Theorem 11 scenes)
/// export to SVG that parses and resembles their PNG.
#[test]
fn svg_of_the_2d_figure_scenes_resembles_the_png() {
    use blossom_app::picture::scene::{Scene, SceneOptions};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    for name in [
        "farin-fig1-de-casteljau",
        "farin-fig8-rho-3-1",
        "farin-fig10-ct-incompatibility",
        "theorem11-morgan-scott",
    ] {
        let text = std::fs::read_to_string(root.join(format!("{name}.json"))).unwrap();
        let list = Scene::from_json(&text)
            .unwrap()
            .display_list(&SceneOptions::default())
            .unwrap();
        check_svg_resembles_png(&list, 480, 320);
    }
}
