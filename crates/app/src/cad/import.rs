//! Import into a scene: the B-spline surfaces of a STEP or IGES file (rational too, read by
//! [`super::step::read`] and [`super::iges::read`]) and the patches of a Newell Bézier-patch
//! file (`.bpt`), as the scene's surfaces (`bspline` objects; `.bpt` patches as `tensor`
//! nets). Everything else is named in [`Imported::notes`]: curves (a scene's curves live in
//! a surface's parameter domain, not in space) and unsupported entities (type and entity
//! number or directory entry, with the line).
//!
//! `.bpt` (Newell's teapot format, as in Eric Haines' Standard Procedural Databases): the
//! number of patches, then per patch a line `m n` (the degrees) and (m+1)(n+1) lines `x y z`,
//! the points row by row (`b_{i,j}` at `i*(n+1) + j`, i along u).

use super::{CadError, CadModel};
use crate::document::{Document, Surface};
use crate::format::{BsplineJson, Num, ObjectJson, TensorJson};
use std::path::Path;

/// A scene read from a CAD file, with what was left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The scene: one surface per B-spline surface or Bézier patch.
    pub document: Document,
    /// What was not imported, one line each.
    pub notes: Vec<String>,
}

fn nums(v: impl IntoIterator<Item = f64>) -> Vec<Num> {
    v.into_iter().map(Num::Float).collect()
}

/// The scene of `model`'s surfaces (`bspline` objects, control points and knots unchanged).
pub fn to_document(model: &CadModel, title: &str) -> Document {
    let surfaces = model
        .surfaces
        .iter()
        .map(|s| Surface {
            name: s.name.clone(),
            object: ObjectJson::Bspline(BsplineJson {
                degree: s.degree.to_vec(),
                knots: vec![nums(s.knots[0].clone()), nums(s.knots[1].clone())],
                points: s.points.iter().map(|p| nums([p.x, p.y, p.z])).collect(),
                weights: s.weights.clone().map(nums),
            }),
            color: None,
        })
        .collect();
    Document {
        title: title.to_string(),
        surfaces,
        view: crate::document::ViewSettings {
            show_grid: false,
            ..Default::default()
        },
        ..Document::default()
    }
}

fn finish(model: CadModel, mut notes: Vec<String>, title: &str) -> Result<Imported, CadError> {
    if !model.curves.is_empty() {
        notes.insert(
            0,
            format!(
                "{} curve(s) not imported: a scene's curves live in a surface's parameter \
                 domain",
                model.curves.len()
            ),
        );
    }
    if model.surfaces.is_empty() {
        return Err(CadError::Parse {
            format: "import",
            location: title.to_string(),
            message: format!(
                "no B-spline surface to import{}",
                if notes.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", notes.join("; "))
                }
            ),
        });
    }
    let document = to_document(&model, title);
    document
        .validate()
        .map_err(|e| CadError::Scene(e.to_string()))?;
    Ok(Imported { document, notes })
}

/// Reads a Newell Bézier-patch file into a scene of `tensor` surfaces.
pub fn read_bpt(text: &str, title: &str) -> Result<Imported, CadError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(n, l)| (n + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let err = |line: usize, message: String| CadError::Parse {
        format: "BPT",
        location: format!("line {line}"),
        message,
    };
    let (n0, first) = lines.next().ok_or_else(|| {
        err(
            1,
            "the file is empty (expected the number of patches)".into(),
        )
    })?;
    let count: usize = first
        .parse()
        .ok()
        .filter(|&c| c <= 1 << 16)
        .ok_or_else(|| err(n0, format!("{first:?} is not a number of patches")))?;
    let mut surfaces = Vec::new();
    for k in 0..count {
        let (ln, l) = lines
            .next()
            .ok_or_else(|| err(n0, format!("the file ends before patch {k} of {count}")))?;
        let d: Vec<usize> = l
            .split_whitespace()
            .map(|x| x.parse().ok().filter(|&d| (1..=64).contains(&d)))
            .collect::<Option<Vec<_>>>()
            .filter(|d| d.len() == 2)
            .ok_or_else(|| err(ln, format!("patch {k}: {l:?} is not two degrees 1–64")))?;
        let mut points = Vec::new();
        for _ in 0..(d[0] + 1) * (d[1] + 1) {
            let (pn, pl) = lines
                .next()
                .ok_or_else(|| err(ln, format!("patch {k}: the file ends inside its points")))?;
            let p: Vec<f64> = pl
                .split_whitespace()
                .map(super::parse_real)
                .collect::<Option<Vec<_>>>()
                .filter(|p| p.len() == 3)
                .ok_or_else(|| err(pn, format!("patch {k}: {pl:?} is not a point x y z")))?;
            points.push(nums(p));
        }
        surfaces.push(Surface {
            name: format!("patch {k}"),
            object: ObjectJson::Tensor(TensorJson {
                degree: d,
                points,
                weights: None,
            }),
            color: None,
        });
    }
    if let Some((ln, l)) = lines.next() {
        return Err(err(ln, format!("{l:?} after the last of {count} patches")));
    }
    let document = Document {
        title: title.to_string(),
        surfaces,
        ..Document::default()
    };
    document
        .validate()
        .map_err(|e| CadError::Scene(e.to_string()))?;
    Ok(Imported {
        document,
        notes: Vec::new(),
    })
}

/// Reads a `.step`/`.stp`, `.igs`/`.iges` or `.bpt` file into a scene.
pub fn import_file(path: &Path) -> Result<Imported, CadError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let title = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if !matches!(
        ext.as_deref(),
        Some("step" | "stp" | "igs" | "iges" | "bpt")
    ) {
        return Err(CadError::Scene(format!(
            "cannot tell the format of {}: import reads .step/.stp, .igs/.iges and .bpt",
            path.display()
        )));
    }
    let bytes = std::fs::read(path)
        .map_err(|e| CadError::Scene(format!("cannot read {}: {e}", path.display())))?;
    let text = String::from_utf8_lossy(&bytes);
    match ext.as_deref() {
        Some("step" | "stp") => {
            let r = super::step::read(&text)?;
            let notes = r
                .unsupported
                .iter()
                .map(|u| format!("unsupported: {u}"))
                .collect();
            finish(r.model, notes, &title)
        }
        Some("igs" | "iges") => {
            let r = super::iges::read(&text)?;
            let notes = r
                .unsupported
                .iter()
                .map(|u| format!("unsupported: {u}"))
                .collect();
            finish(r.model, notes, &title)
        }
        _ => read_bpt(&text, &title),
    }
}
