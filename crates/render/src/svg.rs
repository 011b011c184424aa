//! SVG export from the same projected [`Frame`] as the raster back end.
//!
//! Meant for 2D views (domain pictures, planar compositions), where it gives resolution-free
//! vector output; a 3D view is exported too, as its depth-sorted flat triangles. Text is
//! written as glyph outlines from the shipped font, so the file needs no font and shows the
//! same letters as the PNG. Coordinates are pixels of the requested size (2 decimals).

use super::display_list::{Color, DisplayList, Marker};
use super::frame::{Frame, Prim, RenderOptions};
use super::text::PathCmd;
use blossom::glam::DVec2;
use std::fmt::Write;

fn paint_attr(out: &mut String, what: &str, c: Color) {
    let _ = write!(out, r#" {what}="{}""#, c.hex());
    if c.a < 255 {
        let _ = write!(out, r#" {what}-opacity="{:.3}""#, c.a as f64 / 255.0);
    }
}

fn points_attr(points: &[DVec2]) -> String {
    let mut s = String::new();
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{:.2},{:.2}", p.x, p.y);
    }
    s
}

fn path_data(cmds: &[PathCmd]) -> String {
    let mut d = String::new();
    for c in cmds {
        let _ = match *c {
            PathCmd::MoveTo(x, y) => write!(d, "M{x:.2} {y:.2}"),
            PathCmd::LineTo(x, y) => write!(d, "L{x:.2} {y:.2}"),
            PathCmd::QuadTo(a, b, x, y) => write!(d, "Q{a:.2} {b:.2} {x:.2} {y:.2}"),
            PathCmd::CubicTo(a, b, c, e, x, y) => {
                write!(d, "C{a:.2} {b:.2} {c:.2} {e:.2} {x:.2} {y:.2}")
            }
            PathCmd::Close => write!(d, "Z"),
        };
    }
    d
}

/// Writes a projected frame as an SVG document.
pub fn frame_to_svg(frame: &Frame) -> String {
    let (w, h) = (frame.width, frame.height);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = write!(out, r#"<rect width="{w}" height="{h}""#);
    paint_attr(&mut out, "fill", frame.background);
    out.push_str("/>\n");
    // The picture is clipped to its rows where bands take some of the image (as the raster
    // does): a group with a clip path around the picture's primitives.
    let (top, bottom) = frame.picture_rows;
    let clip = (top > 0.0 || bottom < h as f32) && frame.clipped > 0;
    if clip {
        let _ = writeln!(
            out,
            r#"<clipPath id="picture"><rect x="0" y="{top:.2}" width="{w}" height="{:.2}"/></clipPath>"#,
            (bottom - top).max(0.0)
        );
        out.push_str("<g clip-path=\"url(#picture)\">\n");
    }
    for (i, prim) in frame.prims.iter().enumerate() {
        if clip && i == frame.clipped {
            out.push_str("</g>\n");
        }
        match prim {
            Prim::Triangle { p, color } => {
                let _ = write!(out, r#"<polygon points="{}""#, points_attr(p));
                paint_attr(&mut out, "fill", *color);
                paint_attr(&mut out, "stroke", *color);
                out.push_str(r#" stroke-width="1" stroke-linejoin="round"/>"#);
            }
            Prim::Polyline {
                points,
                width,
                color,
                closed,
                dashed,
            } => {
                let tag = if *closed { "polygon" } else { "polyline" };
                let _ = write!(
                    out,
                    r#"<{tag} points="{}" fill="none" stroke-width="{width:.2}""#,
                    points_attr(points)
                );
                paint_attr(&mut out, "stroke", *color);
                if *dashed {
                    let u = width.max(1.0);
                    let _ = write!(
                        out,
                        r#" stroke-dasharray="{:.2} {:.2}" stroke-linejoin="round""#,
                        4.0 * u,
                        3.0 * u
                    );
                } else {
                    out.push_str(r#" stroke-linecap="round" stroke-linejoin="round""#);
                }
                out.push_str("/>");
            }
            Prim::Disc {
                centre,
                radius,
                fill,
                outline,
                marker,
            } => {
                let (x, y, r) = (centre.x, centre.y, f64::from(radius.max(0.1)));
                match marker {
                    Marker::Disc | Marker::Ring => {
                        let _ = write!(
                            out,
                            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" stroke-width="{}""#,
                            if *marker == Marker::Ring { 2 } else { 1 }
                        );
                        let (f, s) = if *marker == Marker::Ring {
                            (*outline, *fill)
                        } else {
                            (*fill, *outline)
                        };
                        paint_attr(&mut out, "fill", f);
                        paint_attr(&mut out, "stroke", s);
                    }
                    Marker::Square => {
                        let _ = write!(
                            out,
                            r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" stroke-width="1""#,
                            x - r,
                            y - r,
                            2.0 * r,
                            2.0 * r
                        );
                        paint_attr(&mut out, "fill", *fill);
                        paint_attr(&mut out, "stroke", *outline);
                    }
                    Marker::Cross => {
                        let _ = write!(
                            out,
                            r#"<path d="M{:.2} {:.2}L{:.2} {:.2}M{:.2} {:.2}L{:.2} {:.2}" fill="none" stroke-width="2" stroke-linecap="round""#,
                            x - r,
                            y - r,
                            x + r,
                            y + r,
                            x - r,
                            y + r,
                            x + r,
                            y - r
                        );
                        paint_attr(&mut out, "stroke", *fill);
                    }
                }
                out.push_str("/>");
            }
            Prim::Text { path, color, .. } => {
                // The halo of the background colour, as the raster draws it.
                let d = path_data(path);
                let _ = write!(
                    out,
                    r#"<path d="{d}" fill="none" stroke-width="{}" stroke-linejoin="round""#,
                    crate::raster::TEXT_HALO
                );
                paint_attr(
                    &mut out,
                    "stroke",
                    crate::raster::halo_color(*color, frame.background),
                );
                out.push_str("/>\n");
                let _ = write!(out, r#"<path d="{d}""#);
                paint_attr(&mut out, "fill", *color);
                out.push_str("/>");
            }
        }
        out.push('\n');
    }
    if clip && frame.clipped == frame.prims.len() {
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// The SVG of a display list at the size in `opts`.
pub fn to_svg(list: &DisplayList, opts: &RenderOptions) -> String {
    frame_to_svg(&Frame::build(list, opts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use blossom::glam::DVec2;

    #[test]
    fn svg_has_one_element_per_primitive_and_a_halo_per_text() {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("T");
        l.polyline(&[DVec2::ZERO, DVec2::ONE], 2.0, Color::ROSE.with_alpha(128));
        l.point(DVec2::new(0.5, 0.5), 3.0, Color::BLUE);
        let s = to_svg(&l, &RenderOptions::new(100, 80));
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert_eq!(s.matches("<polyline").count(), 1);
        assert_eq!(s.matches("<circle").count(), 1);
        // The title: its halo of the background colour, then its letters.
        assert_eq!(s.matches("<path").count(), 2);
        assert!(s.contains(r#"fill="none" stroke-width="2.5""#), "{s}");
        assert!(s.contains(r#"stroke-opacity="0.502""#), "{s}");
    }
}
