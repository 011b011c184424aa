//! Display-list snapshots: a picture written as stable text and compared exactly.
//!
//! A pixel comparison has to forgive antialiasing noise, and what it forgives can hide a real
//! change (a one-digit edit of a caption changes a few dozen pixels of a large image). The
//! snapshot compares what the picture *says* instead: every item of the [`DisplayList`] in
//! order, with its kind, style, label text and coordinates (a point's marker shape when it is
//! not the default disc: `… square`, `… ring`, `… cross`).
//!
//! # Precision
//! Coordinates are rounded to a grid of step `q = 10^⌊log₁₀(10⁻⁶·E)⌋`, where E is the extent
//! of the view — the larger side of a [`View::Plane`] rectangle, or for a [`View::Camera`]
//! the distance from the eye to the target. So a coordinate is written to about 10⁻⁶ of the
//! picture (a thousandth of a pixel in a 1000-pixel image): far above the last-bit
//! differences between CPUs and compilers (≈ 10⁻¹⁵ relative), far below any change a person
//! could see. A point moved by 10⁻³ of the view changes its line. Widths, radii and text
//! sizes are written to 10⁻³ pixel, colours exactly.
//!
//! # Long lists
//! A polyline or mesh with more than [`FULL_POINTS`] vertices is written as its vertex
//! count, its bounding box, an FNV-1a hash of all its rounded coordinates, and every k-th
//! vertex (about [`FULL_POINTS`] of them), so a snapshot stays small and still fails on any
//! change of any vertex (through the hash) while its diff shows where (through the samples).
//!
//! [`check_snapshot`] is the test: it compares the text with a file, writes `<name>.new.txt`
//! beside it and returns a line diff on a mismatch. `UPDATE_SNAPSHOTS` writes files under
//! the rules of [`crate::check_golden`] ([`UpdateMode`]): `missing` only the missing ones,
//! `1` the missing and differing ones, never a matching one, and never with `CI` set.

use super::compare::{UpdateMode, UpdateReason, UpdateRefused, update_mode};
use super::display_list::{Color, DisplayList, Item, Marker, Shading, View};
use blossom::glam::DVec3;
use std::fmt::Write;
use std::hash::Hasher;
use std::path::{Path, PathBuf};

/// Polylines and meshes with at most this many vertices are written vertex by vertex.
pub const FULL_POINTS: usize = 32;

/// The snapshot's word for a marker shape: nothing for the default disc (so lists written
/// before shapes existed read the same), ` square`, ` ring` or ` cross`.
fn marker_name(m: Marker) -> &'static str {
    match m {
        Marker::Disc => "",
        Marker::Square => " square",
        Marker::Ring => " ring",
        Marker::Cross => " cross",
    }
}

/// The rounding step for coordinates of `list` (see the module documentation).
pub fn quantum(list: &DisplayList) -> f64 {
    let extent = match &list.view {
        View::Plane { min, max } => (*max - *min).abs().max_element(),
        View::Camera(c) => (c.eye - c.target).length(),
    };
    let e = if extent.is_finite() && extent > 0.0 {
        extent
    } else {
        1.0
    };
    10f64.powi((1e-6 * e).log10().floor() as i32)
}

/// Rounds and formats coordinates on the grid of step `q`.
#[derive(Debug, Clone, Copy)]
struct Fmt {
    q: f64,
    decimals: usize,
}

impl Fmt {
    fn new(q: f64) -> Self {
        Fmt {
            q,
            decimals: (-q.log10().round()).max(0.0) as usize,
        }
    }

    /// The grid index of `x` (non-finite values map to sentinels).
    fn index(&self, x: f64) -> i64 {
        if x.is_nan() {
            i64::MIN
        } else {
            (x / self.q).round() as i64 // saturates for ±∞ and huge values
        }
    }

    fn num(&self, x: f64) -> String {
        if !x.is_finite() {
            return format!("{x}");
        }
        let k = self.index(x);
        if k == 0 {
            return "0".into(); // never "-0"
        }
        format!("{:.*}", self.decimals, k as f64 * self.q)
    }

    fn point(&self, p: DVec3) -> String {
        format!("({}, {}, {})", self.num(p.x), self.num(p.y), self.num(p.z))
    }
}

fn px(x: f32) -> String {
    let r = (x as f64 * 1000.0).round() / 1000.0;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

fn color(c: Color) -> String {
    if c.a == 255 {
        c.hex()
    } else {
        format!("{}{:02x}", c.hex(), c.a)
    }
}

fn shading(s: Shading) -> String {
    match s {
        Shading::Flat => "flat".into(),
        Shading::Lambert => "lambert".into(),
        Shading::Zebra { stripes } => format!("zebra {stripes}"),
        Shading::Isophote { bands } => format!("isophote {bands}"),
    }
}

/// Writes `points` either in full or as count, box, hash and samples.
fn points(out: &mut String, f: Fmt, pts: &[DVec3]) {
    if pts.len() <= FULL_POINTS {
        for p in pts {
            let _ = writeln!(out, "    {}", f.point(*p));
        }
        return;
    }
    let mut h = fnv::FnvHasher::default();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in pts {
        for x in p.to_array() {
            h.write_i64(f.index(x));
        }
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let _ = writeln!(
        out,
        "    {} points, box {} – {}, hash {:016x}",
        pts.len(),
        f.point(lo),
        f.point(hi),
        h.finish()
    );
    let step = pts.len().div_ceil(FULL_POINTS);
    for (k, p) in pts.iter().enumerate() {
        if k % step == 0 || k + 1 == pts.len() {
            let _ = writeln!(out, "    [{k}] {}", f.point(*p));
        }
    }
}

/// The display list as stable text (see the module documentation).
pub fn to_text(list: &DisplayList) -> String {
    let q = quantum(list);
    let f = Fmt::new(q);
    let mut out = String::new();
    match &list.view {
        View::Plane { min, max } => {
            let _ = writeln!(
                out,
                "view plane {} – {}",
                f.point(min.extend(0.0)),
                f.point(max.extend(0.0))
            );
        }
        View::Camera(c) => {
            let _ = writeln!(
                out,
                "view camera eye {} target {} up {} fov {}° ambient {}",
                f.point(c.eye),
                f.point(c.target),
                Fmt::new(1e-6).point(c.up),
                px(c.fov_y_deg as f32),
                px(c.ambient as f32)
            );
        }
    }
    let _ = writeln!(out, "precision {q:e}");
    let _ = writeln!(out, "background {}", color(list.background));
    if let Some(t) = &list.title {
        let _ = writeln!(out, "title {t:?}");
    }
    if let Some(c) = &list.caption {
        let _ = writeln!(out, "caption {c:?}");
    }
    for e in &list.legend {
        let _ = writeln!(
            out,
            "legend {:?} {}{}",
            e.text,
            color(e.color),
            marker_name(e.marker)
        );
    }
    for (i, item) in list.items.iter().enumerate() {
        match item {
            Item::Polyline {
                points: pts,
                width,
                color: c,
                closed,
                dashed,
            } => {
                let _ = writeln!(
                    out,
                    "{i} polyline width {} {}{}{}",
                    px(*width),
                    color(*c),
                    if *closed { " closed" } else { "" },
                    if *dashed { " dashed" } else { "" }
                );
                points(&mut out, f, pts);
            }
            Item::Point {
                pos,
                radius,
                color: c,
                marker,
            } => {
                // A disc, the default, is written as before; other shapes are named.
                let shape = marker_name(*marker);
                let _ = writeln!(
                    out,
                    "{i} point {} radius {} {}{shape}",
                    f.point(*pos),
                    px(*radius),
                    color(*c)
                );
            }
            Item::Label {
                pos,
                text,
                size,
                color: c,
                placement,
            } => {
                let _ = writeln!(
                    out,
                    "{i} label {text:?} at {} size {} {} offset ({}, {}) align {}",
                    f.point(*pos),
                    px(*size),
                    color(*c),
                    px(placement.offset.0),
                    px(placement.offset.1),
                    px(placement.align)
                );
            }
            Item::Mesh {
                positions,
                normals,
                triangles,
                color: c,
                shading: s,
            } => {
                let mut h = fnv::FnvHasher::default();
                for t in triangles {
                    for v in t {
                        h.write_u32(*v);
                    }
                }
                let _ = writeln!(
                    out,
                    "{i} mesh {} triangles (index hash {:016x}) {} {}{}",
                    triangles.len(),
                    h.finish(),
                    color(*c),
                    shading(*s),
                    if normals.is_some() { " normals" } else { "" }
                );
                points(&mut out, f, positions);
                if let Some(n) = normals {
                    let _ = writeln!(out, "   normals");
                    points(&mut out, Fmt::new(1e-6), n);
                }
            }
        }
    }
    out
}

/// What [`check_snapshot`] did when it succeeded.
#[derive(Debug, Clone, PartialEq)]
pub enum SnapshotOutcome {
    /// The text equals the file (which was left as it is).
    Matched,
    /// An update was asked for and the file was missing or differed: it was written.
    Updated {
        /// The file written.
        file: PathBuf,
        /// Why.
        reason: UpdateReason,
    },
}

/// A failed snapshot check.
#[derive(Debug, thiserror::Error)]
pub enum SnapshotError {
    /// The text differs from the file; the new text was written beside it.
    #[error(
        "{file} does not match ({changed} lines differ); wrote {new} (look at it; \
         UPDATE_SNAPSHOTS=1 writes the snapshots that differ):\n{diff}"
    )]
    Mismatch {
        /// The snapshot file.
        file: String,
        /// Number of removed plus added lines.
        changed: usize,
        /// Where the new text was written.
        new: String,
        /// A unified line diff (expected → actual), cut after a screenful.
        diff: String,
    },
    /// There is no snapshot yet; the new text was written beside where it belongs.
    #[error(
        "{file} is missing; wrote {new} (look at it; UPDATE_SNAPSHOTS=missing writes the \
         missing snapshots only)"
    )]
    Missing {
        /// The snapshot file expected.
        file: String,
        /// Where the new text was written.
        new: String,
    },
    /// An update was asked for in CI.
    #[error("{0}")]
    Refused(#[from] UpdateRefused),
    /// Reading or writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// A unified diff of two texts, expected → actual, with the number of changed lines;
/// at most `max_lines` lines of diff are kept.
pub fn line_diff(expected: &str, actual: &str, max_lines: usize) -> (usize, String) {
    let diff = similar::TextDiff::from_lines(expected, actual);
    let changed = diff
        .iter_all_changes()
        .filter(|c| c.tag() != similar::ChangeTag::Equal)
        .count();
    let text = diff
        .unified_diff()
        .context_radius(2)
        .header("expected", "actual")
        .to_string();
    let mut lines: Vec<&str> = text.lines().collect();
    let cut = lines.len() > max_lines;
    lines.truncate(max_lines);
    let mut out = lines.join("\n");
    if cut {
        out.push_str("\n… (diff cut)");
    }
    (changed, out)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SnapshotError + '_ {
    move |source| SnapshotError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// `<dir>/<stem>.new.<ext>` beside the snapshot `<dir>/<stem>.<ext>` (`<stem>.new.txt` for
/// `<stem>.txt`).
pub fn new_path(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = file
        .extension()
        .map_or("txt".into(), |e| e.to_string_lossy().into_owned());
    file.with_file_name(format!("{stem}.new.{ext}"))
}

/// Compares `to_text(list)` with the snapshot file `file` (see the module documentation).
pub fn check_snapshot(list: &DisplayList, file: &Path) -> Result<SnapshotOutcome, SnapshotError> {
    check_text(&to_text(list), file)
}

/// [`check_snapshot`] for text already written.
pub fn check_text(text: &str, file: &Path) -> Result<SnapshotOutcome, SnapshotError> {
    check_text_in(text, file, update_mode()?)
}

/// [`check_text`] in the update mode `mode`.
pub fn check_text_in(
    text: &str,
    file: &Path,
    mode: UpdateMode,
) -> Result<SnapshotOutcome, SnapshotError> {
    let new = new_path(file);
    let write = |reason: UpdateReason| -> Result<SnapshotOutcome, SnapshotError> {
        if let Some(dir) = file.parent() {
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        std::fs::write(file, text).map_err(io(file))?;
        let _ = std::fs::remove_file(&new);
        Ok(SnapshotOutcome::Updated {
            file: file.to_path_buf(),
            reason,
        })
    };
    if !file.exists() {
        if mode != UpdateMode::Check {
            return write(UpdateReason::Missing);
        }
        std::fs::write(&new, text).map_err(io(&new))?;
        return Err(SnapshotError::Missing {
            file: file.display().to_string(),
            new: new.display().to_string(),
        });
    }
    let expected = std::fs::read_to_string(file).map_err(io(file))?;
    if expected == text {
        let _ = std::fs::remove_file(&new);
        return Ok(SnapshotOutcome::Matched);
    }
    let (changed, diff) = line_diff(&expected, text, 60);
    if mode == UpdateMode::Differing {
        return write(UpdateReason::Differed(format!("{changed} lines")));
    }
    std::fs::write(&new, text).map_err(io(&new))?;
    Err(SnapshotError::Mismatch {
        file: file.display().to_string(),
        changed,
        new: new.display().to_string(),
        diff,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use blossom::curve::BezierCurve;
    use blossom::glam::DVec2;

    fn scene(caption: &str, b1: DVec2, curve_color: Color) -> DisplayList {
        let c = BezierCurve::new(vec![DVec2::new(0.1, 0.1), b1, DVec2::new(0.9, 0.2)]).unwrap();
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE)
            .titled("Snapshot")
            .captioned(caption);
        l.bezier_curve(&c, 2.5, curve_color)
            .control_polygon(c.points());
        l.label(DVec2::new(0.5, 0.5), "b₁");
        l
    }

    #[test]
    fn quantum_follows_the_view_extent() {
        let l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        assert_eq!(quantum(&l), 1e-6);
        let l = DisplayList::plane(DVec2::ZERO, DVec2::new(300.0, 20.0));
        assert_eq!(quantum(&l), 1e-4);
        let cam = Camera::orbit(DVec3::ZERO, 5.0, 30.0, 20.0, 40.0);
        assert_eq!(quantum(&DisplayList::with_camera(cam)), 1e-6);
    }

    #[test]
    fn text_is_stable_and_names_everything() {
        let a = scene("max |F∘K − X| = 8.6e-16", DVec2::new(0.5, 0.9), Color::ROSE);
        let t = to_text(&a);
        assert_eq!(t, to_text(&a.clone()));
        assert!(
            t.starts_with("view plane (0, 0, 0) – (1.000000, 1.000000, 0)\n"),
            "{t}"
        );
        assert!(t.contains("caption \"max |F∘K − X| = 8.6e-16\""), "{t}");
        assert!(
            t.contains("label \"b₁\" at (0.500000, 0.500000, 0) size"),
            "{t}"
        );
        assert!(t.contains("polyline width 2.5 #d23c6e"), "{t}");
        // The control polygon has three vertices, written in full.
        assert!(t.contains("    (0.500000, 0.900000, 0)\n"), "{t}");
    }

    /// The negative cases: a one-digit label change, a control point moved by 1e-3 of the
    /// view, a colour change — each changes the text; rounding noise far below the
    /// precision does not.
    #[test]
    fn snapshot_catches_labels_moves_and_colours() {
        let base = scene("deviation 8.6e-16", DVec2::new(0.5, 0.9), Color::ROSE);
        let t = to_text(&base);
        let digit = to_text(&scene(
            "deviation 8.7e-16",
            DVec2::new(0.5, 0.9),
            Color::ROSE,
        ));
        let moved = to_text(&scene(
            "deviation 8.6e-16",
            DVec2::new(0.501, 0.9),
            Color::ROSE,
        ));
        let recol = to_text(&scene(
            "deviation 8.6e-16",
            DVec2::new(0.5, 0.9),
            Color::GREEN,
        ));
        for other in [&digit, &moved, &recol] {
            assert_ne!(&t, other);
        }
        let (changed, diff) = line_diff(&t, &digit, 40);
        assert_eq!(changed, 2, "{diff}");
        assert!(diff.contains("-caption \"deviation 8.6e-16\""), "{diff}");
        assert!(diff.contains("+caption \"deviation 8.7e-16\""), "{diff}");
        // The moved point changes the long curve polyline (hash and samples) too.
        let (_, diff) = line_diff(&t, &moved, 200);
        assert!(diff.contains("hash"), "{diff}");
        // A perturbation of 1e-12 (last-bit noise of another CPU is far smaller) is invisible.
        let noise = scene(
            "deviation 8.6e-16",
            DVec2::new(0.5 + 1e-12, 0.9),
            Color::ROSE,
        );
        assert_eq!(t, to_text(&noise));
    }

    #[test]
    fn check_snapshot_writes_new_and_reports_a_diff() {
        // The failure path, whatever UPDATE_SNAPSHOTS says: the mode is given.
        let dir = std::env::temp_dir().join(format!("blossom-snapshot-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("s.txt");
        let check = |l: &DisplayList| check_text_in(&to_text(l), &file, UpdateMode::Check);
        let a = scene("one", DVec2::new(0.5, 0.9), Color::ROSE);
        let e = check(&a).unwrap_err();
        assert!(matches!(e, SnapshotError::Missing { .. }), "{e}");
        assert!(!file.exists(), "a check never writes the snapshot");
        std::fs::rename(new_path(&file), &file).unwrap();
        assert_eq!(check(&a).unwrap(), SnapshotOutcome::Matched);
        let b = scene("two", DVec2::new(0.5, 0.9), Color::ROSE);
        let msg = check(&b).unwrap_err().to_string();
        assert!(
            msg.contains("2 lines differ") && msg.contains("+caption \"two\""),
            "{msg}"
        );
        assert!(new_path(&file).exists());
        assert_eq!(std::fs::read_to_string(&file).unwrap(), to_text(&a));
        // Updates: `missing` leaves a differing file and fails, `1` writes it and says so; a
        // matching file is not written.
        assert!(check_text_in(&to_text(&b), &file, UpdateMode::Missing).is_err());
        assert_eq!(std::fs::read_to_string(&file).unwrap(), to_text(&a));
        let out = check_text_in(&to_text(&b), &file, UpdateMode::Differing).unwrap();
        assert_eq!(
            out,
            SnapshotOutcome::Updated {
                file: file.clone(),
                reason: UpdateReason::Differed("2 lines".into())
            }
        );
        assert_eq!(std::fs::read_to_string(&file).unwrap(), to_text(&b));
        assert!(!new_path(&file).exists());
        let written = std::fs::metadata(&file).unwrap().modified().unwrap();
        let again = check_text_in(&to_text(&b), &file, UpdateMode::Differing).unwrap();
        assert_eq!(again, SnapshotOutcome::Matched);
        assert_eq!(
            std::fs::metadata(&file).unwrap().modified().unwrap(),
            written
        );
        let other = dir.join("t.txt");
        let out = check_text_in("x\n", &other, UpdateMode::Missing).unwrap();
        assert!(matches!(
            out,
            SnapshotOutcome::Updated {
                reason: UpdateReason::Missing,
                ..
            }
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn long_polylines_are_summarised_and_non_finite_values_are_written() {
        let pts: Vec<DVec3> = (0..100)
            .map(|k| DVec3::new(k as f64 / 99.0, 0.5, 0.0))
            .collect();
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l.polyline(&pts, 1.0, Color::BLACK);
        let t = to_text(&l);
        assert!(
            t.contains("100 points, box (0, 0.500000, 0) – (1.000000, 0.500000, 0)"),
            "{t}"
        );
        assert!(t.contains("[99] (1.000000, 0.500000, 0)"), "{t}");
        let mut pts2 = pts;
        pts2[57].y += 2e-6; // not a sample, but the hash sees it
        let mut l2 = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l2.polyline(&pts2, 1.0, Color::BLACK);
        assert_ne!(t, to_text(&l2));
        let mut l3 = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        l3.point(DVec2::new(f64::NAN, 0.0), 3.0, Color::BLACK);
        assert!(to_text(&l3).contains("(NaN, 0, 0)"));
    }
}
