//! Several views in one picture (File ▸ Export view ▸ Both in the editor): the views, left to
//! right at one height, under one title band and over one caption band that span the whole
//! width, as PNG ([`SideBySide::png`]) or SVG ([`SideBySide::svg`]).
//!
//! The bands are an empty display list of the whole picture's size carrying the title and the
//! caption, laid out by [`Frame::build`] as any picture's bands are; the views are drawn without
//! their own title and caption at the height of that list's drawing area, and placed at its top.

use super::display_list::DisplayList;
use super::frame::{Frame, RenderOptions};
use super::image::RgbaImage;
use super::raster::{RenderError, render};
use super::svg::to_svg;
use blossom::glam::DVec2;

/// Views placed left to right under one title and over one caption.
#[derive(Debug, Clone)]
pub struct SideBySide {
    /// The bands: an empty list of the whole picture's size, with the title and the caption.
    pub bands: (DisplayList, RenderOptions),
    /// The views without their own title and caption, all at the drawing area's height.
    pub parts: Vec<(DisplayList, RenderOptions)>,
    /// The row where the views start (the top of the drawing area).
    pub top: u32,
}

impl SideBySide {
    /// Lays out `parts` (at least one): the first title and the first caption among them go to
    /// the bands, the views are drawn at the height of the tallest. `None` without parts.
    pub fn new(mut parts: Vec<(DisplayList, RenderOptions)>) -> Option<Self> {
        let background = parts.first()?.0.background;
        let mut bands = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        bands.background = background;
        bands.title = parts.iter().find_map(|p| p.0.title.clone());
        bands.caption = parts.iter().find_map(|p| p.0.caption.clone());
        let body = parts.iter().map(|p| p.1.height).max()?;
        for (list, opts) in &mut parts {
            (list.title, list.caption) = (None, None);
            opts.height = body;
        }
        let width = parts.iter().map(|p| p.1.width).sum();
        // The bands' heights depend on the width only (the caption wraps to it): measure
        // them once at any height, then make the picture that much taller than the views.
        let probe = Frame::build(&bands, &RenderOptions::new(width, body));
        let (origin, size) = probe.area;
        let top = origin.y.ceil() as u32;
        let below = (f64::from(body) - origin.y - size.y).max(0.0).ceil() as u32;
        Some(SideBySide {
            bands: (bands, RenderOptions::new(width, top + body + below)),
            parts,
            top,
        })
    }

    /// The picture's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.bands.1.width, self.bands.1.height)
    }

    /// The picture through tiny-skia: the bands, with each view's pixels copied in.
    pub fn png(&self) -> Result<RgbaImage, RenderError> {
        let mut out = render(&self.bands.0, &self.bands.1)?;
        let mut x0 = 0;
        for (list, opts) in &self.parts {
            let img = render(list, opts)?;
            for y in 0..img.height() {
                for x in 0..img.width() {
                    out.set_pixel(x0 + x, self.top + y, img.pixel(x, y));
                }
            }
            x0 += img.width();
        }
        Ok(out)
    }

    /// The picture as one SVG document: the bands' SVG, and each view's SVG nested at its
    /// place.
    pub fn svg(&self) -> String {
        let (w, h) = self.size();
        let mut out = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n"
        );
        out.push_str(&to_svg(&self.bands.0, &self.bands.1).replacen(
            "<svg ",
            "<svg x=\"0\" y=\"0\" ",
            1,
        ));
        let mut x = 0;
        for (list, opts) in &self.parts {
            let nested = format!("<svg x=\"{x}\" y=\"{}\" ", self.top);
            out.push_str(&to_svg(list, opts).replacen("<svg ", &nested, 1));
            x += opts.width;
        }
        out.push_str("</svg>\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Color;

    fn part(
        w: u32,
        h: u32,
        title: Option<&str>,
        caption: Option<&str>,
    ) -> (DisplayList, RenderOptions) {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l.polyline(&[DVec2::ZERO, DVec2::ONE], 3.0, Color::ROSE);
        l.title = title.map(String::from);
        l.caption = caption.map(String::from);
        (l, RenderOptions::new(w, h))
    }

    #[test]
    fn the_views_sit_between_one_title_band_and_one_caption_band() {
        let s = SideBySide::new(vec![
            part(120, 100, Some("Left title"), None),
            part(
                80,
                90,
                None,
                Some("A caption long enough to wrap over two lines here"),
            ),
        ])
        .unwrap();
        let (w, h) = s.size();
        assert_eq!(w, 200);
        // Both views at the taller height, without their own bands, below the title band.
        assert!(s.parts.iter().all(|p| p.1.height == 100));
        assert!(
            s.parts
                .iter()
                .all(|p| p.0.title.is_none() && p.0.caption.is_none())
        );
        assert!(
            s.top > 0 && h > s.top + 100,
            "title band {} in height {h}",
            s.top
        );
        // The bands' own drawing area is exactly where the views go.
        let area = Frame::build(&s.bands.0, &s.bands.1).area;
        assert!((area.0.y - f64::from(s.top)).abs() < 1.0);
        assert!((area.0.y + area.1.y - f64::from(s.top + 100)).abs() < 1.0);
        // The PNG holds each view's pixels at its place, and the title band above them.
        let img = s.png().unwrap();
        assert_eq!((img.width(), img.height()), (w, h));
        for (i, x0) in [(0, 0), (1, 120)] {
            let view = render(&s.parts[i].0, &s.parts[i].1).unwrap();
            for (x, y) in [(0, 0), (view.width() / 2, 50), (view.width() - 1, 99)] {
                assert_eq!(
                    img.pixel(x0 + x, s.top + y),
                    view.pixel(x, y),
                    "view {i} ({x}, {y})"
                );
            }
        }
        let bands = render(&s.bands.0, &s.bands.1).unwrap();
        assert_eq!(img.pixel(10, 5), bands.pixel(10, 5));
        assert_eq!(img.pixel(150, h - 3), bands.pixel(150, h - 3));
        // The SVG nests the bands and both views in one document of the same size.
        let svg = s.svg();
        assert_eq!(svg.matches("<svg ").count(), 4);
        assert!(svg.contains(&format!("<svg x=\"120\" y=\"{}\" ", s.top)));
        assert!(svg.starts_with(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\""
        )));
    }

    #[test]
    fn no_title_and_no_caption_give_bare_margins_and_no_parts_none() {
        let s = SideBySide::new(vec![part(50, 40, None, None)]).unwrap();
        let (w, h) = s.size();
        assert_eq!(w, 50);
        assert!(h >= 40 && h - 40 <= 2 * s.top + 2, "{h}");
        assert!(SideBySide::new(Vec::new()).is_none());
    }
}
