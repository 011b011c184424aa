//! The tiny-skia raster back end: a [`DisplayList`] to an RGBA image, on the CPU.
//!
//! Everything is antialiased (tiny-skia's analytic coverage). Adjacent triangles of a mesh
//! are filled and then outlined by a hairline of their own colour, which hides the faint
//! seams that antialiasing each triangle separately would leave between them.
//!
//! Determinism: the projection is plain `f64` arithmetic, the depth sort is stable with a
//! total order, text comes from the shipped font, and tiny-skia's CPU pipeline has no
//! threads or time dependence, so the same list and size give the same bytes every run on
//! the same machine (checked by a test).

use super::display_list::{Color, DisplayList, Marker};
use super::frame::{Frame, Prim, RenderOptions};
use super::image::RgbaImage;
use super::text::PathCmd;
use blossom::glam::DVec2;
use tiny_skia::{
    FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Stroke, StrokeDash, Transform,
};

/// What can go wrong when rendering.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The requested size is zero or too large.
    #[error("image size {width}×{height} is not allowed (each side 1–{max} pixels)")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Largest side accepted.
        max: u32,
    },
}

/// The largest image side accepted.
pub const MAX_SIDE: u32 = 16384;

fn paint(color: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(color.r, color.g, color.b, color.a);
    p.anti_alias = true;
    p
}

fn polyline_path(points: &[DVec2], closed: bool) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    let (first, rest) = points.split_first()?;
    pb.move_to(first.x as f32, first.y as f32);
    for p in rest {
        pb.line_to(p.x as f32, p.y as f32);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

/// The tiny-skia path of laid-out text.
pub(crate) fn text_path(cmds: &[PathCmd]) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    for c in cmds {
        match *c {
            PathCmd::MoveTo(x, y) => pb.move_to(x, y),
            PathCmd::LineTo(x, y) => pb.line_to(x, y),
            PathCmd::QuadTo(a, b, x, y) => pb.quad_to(a, b, x, y),
            PathCmd::CubicTo(a, b, c, d, x, y) => pb.cubic_to(a, b, c, d, x, y),
            PathCmd::Close => pb.close(),
        }
    }
    pb.finish()
}

/// Width in pixels of the halo of the background colour drawn around every letter (see
/// [`rasterize`]); the SVG and window back ends draw the same halo.
pub const TEXT_HALO: f32 = 2.5;
/// Opacity of the text halo (0–255).
pub const HALO_ALPHA: u8 = 200;

/// The halo colour of text of colour `text` on `background`: the background itself where the
/// two differ enough in relative luminance (at least 0.3 apart, Rec. 709 weights on the
/// sRGB values), else white or near-black, whichever is farther from the text, so that dark
/// text drawn on a dark background (or light on light) still reads over a surface.
pub fn halo_color(text: Color, background: Color) -> Color {
    let lum = |c: Color| (0.2126 * c.r as f32 + 0.7152 * c.g as f32 + 0.0722 * c.b as f32) / 255.0;
    let (lt, lb) = (lum(text), lum(background));
    let c = if (lt - lb).abs() >= 0.3 {
        background
    } else if lt < 0.5 {
        Color::rgb(250, 250, 252)
    } else {
        Color::rgb(18, 18, 24)
    };
    c.with_alpha(HALO_ALPHA)
}

/// Paints a projected frame. Text gets a halo of the background colour ([`TEXT_HALO`]) so
/// that labels stay legible where they lie over a surface.
pub fn rasterize(frame: &Frame) -> Result<RgbaImage, RenderError> {
    let bad = RenderError::Size {
        width: frame.width,
        height: frame.height,
        max: MAX_SIDE,
    };
    if frame.width == 0 || frame.height == 0 || frame.width > MAX_SIDE || frame.height > MAX_SIDE {
        return Err(bad);
    }
    let mut pm = Pixmap::new(frame.width, frame.height).ok_or(bad.clone())?;
    let bg = frame.background;
    pm.fill(tiny_skia::Color::from_rgba8(bg.r, bg.g, bg.b, bg.a));
    let id = Transform::identity();
    // The picture's rows, as a mask, where bands take some of the image.
    let (top, bottom) = frame.picture_rows;
    let mask = if top > 0.0 || bottom < frame.height as f32 {
        let mut m = Mask::new(frame.width, frame.height).ok_or(bad)?;
        let rows = tiny_skia::Rect::from_ltrb(0.0, top.max(0.0), frame.width as f32, bottom)
            .map(PathBuilder::from_rect);
        if let Some(r) = rows {
            m.fill_path(&r, FillRule::Winding, false, id);
        }
        Some(m)
    } else {
        None
    };
    for (i, prim) in frame.prims.iter().enumerate() {
        let clip = if i < frame.clipped {
            mask.as_ref()
        } else {
            None
        };
        match prim {
            Prim::Triangle { p, color } => {
                if let Some(path) = polyline_path(p, true) {
                    let pt = paint(*color);
                    pm.fill_path(&path, &pt, FillRule::Winding, id, clip);
                    let seam = Stroke {
                        width: 0.0, // hairline
                        line_join: LineJoin::Round,
                        ..Stroke::default()
                    };
                    pm.stroke_path(&path, &pt, &seam, id, clip);
                }
            }
            Prim::Polyline {
                points,
                width,
                color,
                closed,
                dashed,
            } => {
                if let Some(path) = polyline_path(points, *closed) {
                    let w = width.max(0.0);
                    let dash = if *dashed {
                        StrokeDash::new(vec![4.0 * w.max(1.0), 3.0 * w.max(1.0)], 0.0)
                    } else {
                        None
                    };
                    let stroke = Stroke {
                        width: w,
                        line_cap: if *dashed {
                            LineCap::Butt
                        } else {
                            LineCap::Round
                        },
                        line_join: LineJoin::Round,
                        dash,
                        ..Stroke::default()
                    };
                    pm.stroke_path(&path, &paint(*color), &stroke, id, clip);
                }
            }
            Prim::Disc {
                centre,
                radius,
                fill,
                outline,
                marker,
            } => {
                let (x, y, r) = (centre.x as f32, centre.y as f32, radius.max(0.1));
                let thin = Stroke {
                    width: 1.0,
                    ..Stroke::default()
                };
                let wide = Stroke {
                    width: 2.0,
                    line_cap: LineCap::Round,
                    ..Stroke::default()
                };
                match marker {
                    Marker::Disc | Marker::Square => {
                        let path = if *marker == Marker::Disc {
                            PathBuilder::from_circle(x, y, r)
                        } else {
                            tiny_skia::Rect::from_xywh(x - r, y - r, 2.0 * r, 2.0 * r)
                                .map(PathBuilder::from_rect)
                        };
                        if let Some(path) = path {
                            pm.fill_path(&path, &paint(*fill), FillRule::Winding, id, clip);
                            pm.stroke_path(&path, &paint(*outline), &thin, id, clip);
                        }
                    }
                    Marker::Ring => {
                        if let Some(path) = PathBuilder::from_circle(x, y, r) {
                            pm.fill_path(&path, &paint(*outline), FillRule::Winding, id, clip);
                            pm.stroke_path(&path, &paint(*fill), &wide, id, clip);
                        }
                    }
                    Marker::Cross => {
                        let mut pb = PathBuilder::new();
                        pb.move_to(x - r, y - r);
                        pb.line_to(x + r, y + r);
                        pb.move_to(x - r, y + r);
                        pb.line_to(x + r, y - r);
                        if let Some(path) = pb.finish() {
                            pm.stroke_path(&path, &paint(*fill), &wide, id, clip);
                        }
                    }
                }
            }
            Prim::Text { path, color, .. } => {
                if let Some(p) = text_path(path) {
                    // The halo first: a round-joined stroke of the background under the
                    // letters keeps a label legible over a surface or a net.
                    let halo = Stroke {
                        width: TEXT_HALO,
                        line_join: LineJoin::Round,
                        ..Stroke::default()
                    };
                    let bg = halo_color(*color, frame.background);
                    pm.stroke_path(&p, &paint(bg), &halo, id, clip);
                    pm.fill_path(&p, &paint(*color), FillRule::Winding, id, clip);
                }
            }
        }
    }
    Ok(RgbaImage::from_pixmap(pm))
}

/// Renders a display list to an RGBA image of the size in `opts` (antialiased, deterministic).
pub fn render(list: &DisplayList, opts: &RenderOptions) -> Result<RgbaImage, RenderError> {
    rasterize(&Frame::build(list, opts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use crate::display_list::{Item, Shading};
    use blossom::curve::BezierCurve;
    use blossom::glam::{DVec2, DVec3};

    /// Geometry that reaches past the drawing area (a surface spike, a handle dragged out)
    /// is cut at the bands: the title and caption rows keep the background, while without
    /// bands the same line reaches the image's edge.
    #[test]
    fn the_picture_never_covers_the_title_or_the_caption() {
        let line = |l: &mut DisplayList| {
            l.polyline(
                &[DVec2::new(0.9, -2.0), DVec2::new(0.9, 3.0)],
                6.0,
                Color::ROSE,
            );
        };
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE)
            .titled("T")
            .captioned("C");
        line(&mut l);
        let opts = RenderOptions::new(200, 200);
        let f = Frame::build(&l, &opts);
        let img = rasterize(&f).unwrap();
        let x = f.mapper.map(DVec3::new(0.9, 0.5, 0.0)).unwrap().0.x as u32;
        let (top, bottom) = f.picture_rows;
        assert!(top > 5.0 && bottom < 195.0, "{top} {bottom}");
        assert_eq!(
            img.pixel(x, 2)[..3],
            [255, 255, 255],
            "the title row is painted over"
        );
        assert_eq!(
            img.pixel(x, 198)[..3],
            [255, 255, 255],
            "the caption row is painted over"
        );
        assert_ne!(
            img.pixel(x, 100)[..3],
            [255, 255, 255],
            "the line is drawn in the picture"
        );
        let mut bare = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        line(&mut bare);
        let opts = RenderOptions {
            titles: false,
            ..RenderOptions::new(200, 200)
        };
        let f = Frame::build(&bare, &opts);
        let x = f.mapper.map(DVec3::new(0.9, 0.5, 0.0)).unwrap().0.x as u32;
        let img = rasterize(&f).unwrap();
        assert_ne!(img.pixel(x, 2)[..3], [255, 255, 255], "no bands, no cut");
    }

    fn sample_list() -> DisplayList {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("Test");
        let c = BezierCurve::new(vec![
            DVec2::new(0.1, 0.1),
            DVec2::new(0.3, 0.9),
            DVec2::new(0.9, 0.5),
        ])
        .unwrap();
        l.bezier_curve(&c, 3.0, Color::ROSE);
        l.control_polygon(c.points());
        l.label(DVec2::new(0.5, 0.5), "b(0,1)");
        l
    }

    /// The halo contrasts with the text: the background where that already does, else
    /// white under dark text and near-black under light text.
    #[test]
    fn text_halo_contrasts_with_the_text() {
        let dark_bg = Color::rgb(27, 27, 27);
        assert_eq!(
            halo_color(Color::INK, Color::WHITE),
            Color::WHITE.with_alpha(HALO_ALPHA)
        );
        assert_eq!(
            halo_color(Color::WHITE, dark_bg),
            dark_bg.with_alpha(HALO_ALPHA)
        );
        assert_eq!(
            halo_color(Color::INK, dark_bg),
            Color::rgb(250, 250, 252).with_alpha(HALO_ALPHA)
        );
        assert_eq!(
            halo_color(Color::rgb(240, 240, 240), Color::WHITE),
            Color::rgb(18, 18, 24).with_alpha(HALO_ALPHA)
        );
    }

    #[test]
    fn renders_deterministically() {
        let l = sample_list();
        let a = render(&l, &RenderOptions::new(160, 120)).unwrap();
        let b = render(&l, &RenderOptions::new(160, 120)).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.encode_png().unwrap(), b.encode_png().unwrap());
    }

    #[test]
    fn curve_pixels_have_the_curve_colour_and_edges_are_antialiased() {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::new(100.0, 100.0));
        // A thick horizontal line through the middle of the drawing area.
        l.polyline(
            &[DVec2::new(0.0, 50.0), DVec2::new(100.0, 50.0)],
            9.0,
            Color::rgb(255, 0, 0),
        );
        let img = render(&l, &RenderOptions::new(116, 116)).unwrap();
        // Area 100×100 at (8, 8): y = 50 is the pixel row centred at 58.
        assert_eq!(img.pixel(58, 58), [255, 0, 0, 255]);
        assert_eq!(img.pixel(58, 20), [255, 255, 255, 255]);
        // The stroke spans y ∈ [53.5, 62.5] px: rows 53 and 62 are half covered, so
        // antialiasing gives an intermediate value there.
        let edge = img.pixel(58, 53);
        assert!(edge[1] > 60 && edge[1] < 200, "{edge:?}");
    }

    #[test]
    fn nearer_triangle_hides_the_farther_one() {
        let cam = Camera::orbit(DVec3::ZERO, 10.0, 0.0, 0.0, 40.0);
        let mut l = DisplayList::with_camera(cam);
        let tri = |x: f64| {
            vec![
                DVec3::new(x, -2.0, -2.0),
                DVec3::new(x, 2.0, -2.0),
                DVec3::new(x, 0.0, 2.0),
            ]
        };
        // Listed near first: the painter's sort must still draw the near one last.
        l.mesh(
            tri(1.0),
            vec![[0, 1, 2]],
            Color::rgb(0, 200, 0),
            Shading::Flat,
        );
        l.mesh(
            tri(-1.0),
            vec![[0, 1, 2]],
            Color::rgb(0, 0, 200),
            Shading::Flat,
        );
        let img = render(&l, &RenderOptions::new(100, 100)).unwrap();
        assert_eq!(img.pixel(50, 50), [0, 200, 0, 255]);
    }

    #[test]
    fn lines_behind_a_surface_are_hidden_and_lines_on_it_are_not() {
        let cam = Camera::orbit(DVec3::ZERO, 10.0, 0.0, 0.0, 40.0); // eye on +x
        let mut l = DisplayList::with_camera(cam);
        // A square facing the camera at x = 0, split finely.
        l.parametric_surface(
            |u, v| DVec3::new(0.0, 4.0 * u - 2.0, 4.0 * v - 2.0),
            8,
            8,
            Color::rgb(0, 200, 0),
        );
        if let Some(Item::Mesh { shading, .. }) = l.items.last_mut() {
            *shading = Shading::Flat;
        }
        // A vertical line behind it (x = −1) and a horizontal one on it (x = 0).
        l.polyline(
            &[DVec3::new(-1.0, 0.0, -1.5), DVec3::new(-1.0, 0.0, 1.5)],
            3.0,
            Color::BLACK,
        );
        l.polyline(
            &[DVec3::new(0.0, -1.5, 1.0), DVec3::new(0.0, 1.5, 1.0)],
            3.0,
            Color::BLACK,
        );
        let img = render(&l, &RenderOptions::new(100, 100)).unwrap();
        // The hidden line's place is surface green (±1 from antialiased seam strokes).
        let p = img.pixel(50, 60);
        assert!(p[0] == 0 && p[1] >= 198 && p[2] == 0, "{p:?}");
        // The visible line crosses the centre column above the middle.
        let col: Vec<[u8; 4]> = (10..50).map(|y| img.pixel(50, y)).collect();
        assert!(col.contains(&[0, 0, 0, 255]), "{col:?}");
    }

    #[test]
    fn mesh_has_no_seams() {
        // A square split into two triangles along its diagonal: no background shows through.
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l.mesh(
            vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
            Color::rgb(0, 0, 0),
            Shading::Flat,
        );
        let img = render(&l, &RenderOptions::new(66, 66)).unwrap();
        for k in 10..56 {
            assert_eq!(img.pixel(k, k), [0, 0, 0, 255], "seam at {k}");
        }
    }

    #[test]
    fn bad_sizes_are_errors() {
        let l = sample_list();
        assert!(render(&l, &RenderOptions::new(0, 10)).is_err());
        let e = render(&l, &RenderOptions::new(10, MAX_SIDE + 1)).unwrap_err();
        assert!(e.to_string().contains("10×16385"), "{e}");
    }

    /// The four marker shapes draw four different pictures, told apart by three pixels each
    /// (relative to the centre, radius r = 10): the centre, the diagonal corner (8, 8) (inside
    /// the square, outside the circle, on the cross) and (0, −7) (inside the circle, off the
    /// cross's diagonals). The SVG and the snapshot text name the same shapes.
    #[test]
    fn markers_have_their_shapes() {
        use crate::display_list::Marker;
        let fill = Color::rgb(20, 60, 220);
        let shapes = [Marker::Disc, Marker::Square, Marker::Ring, Marker::Cross];
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::new(4.0, 1.0));
        for (k, m) in shapes.iter().enumerate() {
            l.marker(DVec2::new(k as f64 + 0.5, 0.5), 10.0, fill, *m);
        }
        let opts = RenderOptions {
            titles: false,
            ..RenderOptions::new(400, 100)
        };
        let frame = Frame::build(&l, &opts);
        let centres: Vec<DVec2> = frame
            .prims
            .iter()
            .filter_map(|p| match p {
                Prim::Disc { centre, .. } => Some(*centre),
                _ => None,
            })
            .collect();
        assert_eq!(centres.len(), 4);
        let img = render(&l, &opts).unwrap();
        let is_fill = |c: DVec2, dx: f64, dy: f64| {
            // Blue over red by more than 60: at least 30 % of the fill colour (white, the
            // dark outline and the ring's light centre are all grey).
            let [r, _, b, _] = img.pixel((c.x + dx) as u32, (c.y + dy) as u32);
            i32::from(b) - i32::from(r) > 60
        };
        let seen: Vec<[bool; 3]> = centres
            .iter()
            .map(|c| {
                [
                    is_fill(*c, 0.0, 0.0),
                    is_fill(*c, 8.0, 8.0),
                    is_fill(*c, 0.0, -7.0),
                ]
            })
            .collect();
        assert_eq!(
            seen,
            vec![
                [true, false, true],   // disc
                [true, true, true],    // square
                [false, false, false], // ring: a light centre
                [true, true, false],   // cross
            ]
        );
        // The ring is drawn on its circle.
        assert!(is_fill(centres[2], 10.0, 0.0) || is_fill(centres[2], 9.0, 0.0));
        let svg = crate::svg::to_svg(&l, &opts);
        assert!(svg.contains(r#"width="20.00" height="20.00""#), "square");
        assert!(svg.contains(r#"r="10.00" stroke-width="2""#), "ring");
        assert!(
            svg.contains(r#"fill="none" stroke-width="2" stroke-linecap="round""#),
            "cross"
        );
        let text = crate::snapshot::to_text(&l);
        let points: Vec<&str> = text.lines().filter(|l| l.contains(" point ")).collect();
        assert_eq!(points.len(), 4);
        assert!(!points[0].ends_with("square") && !points[0].ends_with("ring"));
        assert!(points[1].ends_with(" square"));
        assert!(points[2].ends_with(" ring"));
        assert!(points[3].ends_with(" cross"));
    }
}
