//! Text for the display list, with a font shipped in the repository
//! (`crates/render/fonts/Ubuntu-Light.ttf`, Ubuntu Font Licence in `crates/render/fonts/UFL.txt`, the same
//! file egui ships as a default font): no system font is ever consulted, so labels look the
//! same on every machine.
//!
//! `ab_glyph` reads the font, maps characters to glyphs, and gives advances, kerning and the
//! glyph outlines. The outlines are laid out here as path commands in pixel coordinates;
//! the raster back end fills them with tiny-skia (antialiased) and the SVG back end writes
//! them as `<path>` elements, so PNG and SVG show identical letter shapes and the SVG needs no
//! font either. Characters the font lacks are taken from a second shipped font,
//! `crates/render/fonts/BlossomSymbols.ttf` (a renamed subset of DejaVu Sans: modifier
//! letters such as the r of Cʳ, letter sub- and superscripts, arrows, mathematical operators,
//! geometric shapes; licence in `crates/render/fonts/BlossomSymbols-LICENSE.txt`); the window
//! uses the same file as egui's fallback font. A character neither font has is drawn as the
//! first font's `.notdef` glyph.

use ab_glyph::{Font, FontRef, OutlineCurve, ScaleFont};
use std::sync::OnceLock;

static FONT_BYTES: &[u8] = include_bytes!("../fonts/Ubuntu-Light.ttf");

/// The bytes of the fallback font for symbols the primary font lacks (see the module
/// documentation); the window hands them to egui.
pub static SYMBOLS_FONT_BYTES: &[u8] = include_bytes!("../fonts/BlossomSymbols.ttf");

/// The fallback font (parsed once).
pub fn symbols_font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(SYMBOLS_FONT_BYTES).expect("the shipped symbols font parses")
    })
}

/// The font that draws `c` and its glyph: the primary font where it has the character, else
/// the symbols font where that has it, else the primary font's `.notdef`.
fn glyph(c: char) -> (&'static FontRef<'static>, ab_glyph::GlyphId, bool) {
    let id = font().glyph_id(c);
    if id.0 != 0 {
        return (font(), id, true);
    }
    let sid = symbols_font().glyph_id(c);
    if sid.0 != 0 {
        (symbols_font(), sid, false)
    } else {
        (font(), id, true)
    }
}

/// The shipped font (parsed once).
pub fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        // The font file is part of the repository and checked by a test; a failure here is
        // a broken build, not bad user input.
        FontRef::try_from_slice(FONT_BYTES).expect("the shipped font parses")
    })
}

/// One command of a glyph outline, in pixel coordinates (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathCmd {
    /// Start a contour.
    MoveTo(f32, f32),
    /// Straight segment.
    LineTo(f32, f32),
    /// Quadratic Bézier segment (control, end).
    QuadTo(f32, f32, f32, f32),
    /// Cubic Bézier segment (control 1, control 2, end).
    CubicTo(f32, f32, f32, f32, f32, f32),
    /// Close the contour.
    Close,
}

/// The decimal digits of `digits` as Unicode subscripts (for `sub`) or superscripts, the
/// only sub- and superscript glyphs the shipped font has (`S₃¹`, `b₁₀₁`); other characters
/// are kept as they are.
pub fn script(digits: &str, sub: bool) -> String {
    const SUB: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    digits
        .chars()
        .map(|c| match c.to_digit(10) {
            Some(d) if sub => SUB[d as usize],
            Some(d) => SUP[d as usize],
            None => c,
        })
        .collect()
}

/// `text` in index notation: every run of digits that directly follows a letter becomes
/// subscript digits, so that `b(u0,u1,v0,v1)` reads b(u₀,u₁,v₀,v₁), `b012` reads b₀₁₂ and
/// `B2` reads B₂; digits after anything else (`1/6`, `×4`, `w=0.5`) stay as they are.
pub fn indices(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut after_letter = false;
    for c in text.chars() {
        if after_letter && c.is_ascii_digit() {
            out.push_str(&script(c.encode_utf8(&mut [0; 4]), true));
        } else {
            after_letter = c.is_alphabetic();
            out.push(c);
        }
    }
    out
}

/// The advance width of `text` at height `size` px (ascent − descent = `size`), kerning
/// included.
pub fn measure(text: &str, size: f32) -> f32 {
    let primary = font().as_scaled(size);
    let mut w = 0.0;
    let mut prev = None;
    for c in text.chars() {
        let (f, id, is_primary) = glyph(c);
        // Kerning within the primary font only.
        if let (Some(p), true) = (prev, is_primary) {
            w += primary.kern(p, id);
        }
        w += f.as_scaled(size).h_advance(id);
        prev = is_primary.then_some(id);
    }
    w
}

/// The ascent of the font at height `size` (baseline to the top of tall letters).
pub fn ascent(size: f32) -> f32 {
    font().as_scaled(size).ascent()
}

/// Splits `text` into lines no wider than `max_width` at height `size` (breaking at spaces;
/// a single over-long word gets a line of its own).
pub fn wrap(text: &str, size: f32, max_width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if !line.is_empty() && measure(&candidate, size) > max_width {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// The outlines of `text` at height `size` px with its baseline starting at (x, y), shifted
/// left by `align` × its width (0 left, 0.5 centred, 1 right-aligned).
pub fn layout(text: &str, size: f32, x: f32, y: f32, align: f32) -> Vec<PathCmd> {
    let primary = font().as_scaled(size);
    let mut pen = x - align * measure(text, size);
    let mut out = Vec::new();
    let mut prev = None;
    for c in text.chars() {
        let (fnt, id, is_primary) = glyph(c);
        let scaled = fnt.as_scaled(size);
        let (sx, sy) = (scaled.h_scale_factor(), scaled.v_scale_factor());
        if let (Some(p), true) = (prev, is_primary) {
            pen += primary.kern(p, id);
        }
        if let Some(outline) = fnt.outline(id) {
            // Font units, y up → pixels, y down.
            let tx = |p: ab_glyph::Point| (pen + p.x * sx, y - p.y * sy);
            let mut last: Option<ab_glyph::Point> = None;
            for curve in &outline.curves {
                let start = match curve {
                    OutlineCurve::Line(a, _)
                    | OutlineCurve::Quad(a, _, _)
                    | OutlineCurve::Cubic(a, _, _, _) => *a,
                };
                if last != Some(start) {
                    if last.is_some() {
                        out.push(PathCmd::Close);
                    }
                    let (mx, my) = tx(start);
                    out.push(PathCmd::MoveTo(mx, my));
                }
                let end = match curve {
                    OutlineCurve::Line(_, b) => {
                        let (bx, by) = tx(*b);
                        out.push(PathCmd::LineTo(bx, by));
                        *b
                    }
                    OutlineCurve::Quad(_, c1, b) => {
                        let ((cx, cy), (bx, by)) = (tx(*c1), tx(*b));
                        out.push(PathCmd::QuadTo(cx, cy, bx, by));
                        *b
                    }
                    OutlineCurve::Cubic(_, c1, c2, b) => {
                        let ((c1x, c1y), (c2x, c2y), (bx, by)) = (tx(*c1), tx(*c2), tx(*b));
                        out.push(PathCmd::CubicTo(c1x, c1y, c2x, c2y, bx, by));
                        *b
                    }
                };
                last = Some(end);
            }
            if last.is_some() {
                out.push(PathCmd::Close);
            }
        }
        pen += scaled.h_advance(id);
        prev = is_primary.then_some(id);
    }
    out
}

/// The characters of `text` that neither shipped font has a glyph for (they would be drawn
/// as the `.notdef` box), each once, in order of appearance. Whitespace is not drawn and never
/// missing.
pub fn missing_glyphs(text: &str) -> Vec<char> {
    let mut out: Vec<char> = Vec::new();
    for c in text.chars() {
        if !c.is_whitespace() && glyph(c).1.0 == 0 && !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_font_has_the_glyphs_labels_use() {
        assert_eq!(
            missing_glyphs("AZaz09()[],.=+-/ΔαβγλμπΣ×·–²³ \n"),
            Vec::<char>::new()
        );
        // Letter scripts, arrows and set symbols come from the symbols font.
        assert_eq!(missing_glyphs("Cʳ Sₙʳ uᵢ → ∈ ′ ▸ ■ ○"), Vec::<char>::new());
        assert_eq!(font().glyph_id('ʳ').0, 0, "the primary font lacks ʳ");
        assert!(measure("Cʳ", 20.0) > measure("C", 20.0));
        assert!(
            layout("ʳ", 20.0, 0.0, 20.0, 0.0).len() > 2,
            "ʳ has an outline"
        );
        // The check can fail: a character outside the font is reported once.
        assert_eq!(missing_glyphs("a\u{1F600}b\u{1F600}"), vec!['\u{1F600}']);
    }

    /// Index notation: digits after a letter are subscripts, all others stay.
    #[test]
    fn indices_are_written_as_subscripts() {
        assert_eq!(indices("b(u0,u1,v0,v1) ×4"), "b(u₀,u₁,v₀,v₁) ×4");
        assert_eq!(indices("b012"), "b₀₁₂");
        assert_eq!(indices("B10 = 1/6"), "B₁₀ = 1/6");
        assert_eq!(indices("u[1,2] w=0.5"), "u[1,2] w=0.5");
        assert_eq!(missing_glyphs(&indices("b0123456789")), Vec::<char>::new());
    }

    #[test]
    fn measure_and_wrap() {
        let w1 = measure("a", 20.0);
        let w2 = measure("aa", 20.0);
        assert!(w1 > 0.0 && (w2 - 2.0 * w1).abs() < 1e-3);
        assert!((measure("abc", 40.0) - 2.0 * measure("abc", 20.0)).abs() < 1e-3);
        let lines = wrap(
            "aa aa aa aa aaaaaaaaaa aa",
            12.0,
            measure("aa aa", 12.0) + 0.5,
        );
        assert_eq!(lines, ["aa aa", "aa aa", "aaaaaaaaaa", "aa"]);
        assert!(wrap("", 12.0, 100.0).is_empty());
    }

    #[test]
    fn layout_places_glyphs_near_the_baseline() {
        let cmds = layout("H", 20.0, 10.0, 50.0, 0.0);
        assert!(matches!(cmds[0], PathCmd::MoveTo(..)));
        assert_eq!(cmds.last(), Some(&PathCmd::Close));
        let ys: Vec<f32> = cmds
            .iter()
            .filter_map(|c| match c {
                PathCmd::MoveTo(_, y) | PathCmd::LineTo(_, y) => Some(*y),
                _ => None,
            })
            .collect();
        let top = ys.iter().cloned().fold(f32::MAX, f32::min);
        let bottom = ys.iter().cloned().fold(f32::MIN, f32::max);
        // "H" sits on the baseline and rises by about the cap height (< ascent).
        assert!((bottom - 50.0).abs() < 0.5, "{bottom}");
        assert!(top < 50.0 - 0.5 * ascent(20.0) && top > 50.0 - ascent(20.0) - 0.5);
        // Centring shifts by half the width.
        let centred = layout("H", 20.0, 10.0, 50.0, 0.5);
        let dx = match (cmds[0], centred[0]) {
            (PathCmd::MoveTo(a, _), PathCmd::MoveTo(b, _)) => a - b,
            _ => unreachable!(),
        };
        assert!((dx - 0.5 * measure("H", 20.0)).abs() < 1e-3);
    }
}
