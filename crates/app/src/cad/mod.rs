//! CAD export (and import) of a scene's exact geometry.
//!
//! [`bspline::CadModel`] holds the scene as exact B-splines: its surfaces (a Bézier net is a
//! B-spline with clamped knots), its domain curves composed onto their surfaces (Lasser 1991,
//! Theorem 1/3 and §V, Theorem 6) and the deformed patches of its free-form deformations
//! (Theorem 2/4). The writers:
//!
//! * [`step`]: ISO 10303-21, AP214, `B_SPLINE_SURFACE_WITH_KNOTS` and
//!   `B_SPLINE_CURVE_WITH_KNOTS` (the rational complex entities where weighted);
//! * [`iges`]: IGES 5.3, entities 128 (rational B-spline surface) and 126 (curve);
//! * [`gltf`]: glTF 2.0 binary, the tessellated surfaces with normals and the curves as line
//!   strips; [`obj`]: the same as Wavefront OBJ.
//!
//! Numbers are written as the shortest decimal that reads back to the same `f64` (Rust's
//! `{}`/`{:e}` formatting), so a STEP or IGES file read back gives the same control points bit
//! for bit ([`step::read`], [`iges::read`]). With a degree limit, [`approx`] replaces each
//! patch of higher degree by a B-spline of degree ≤ K within a tolerance; [`import`] reads
//! STEP, IGES and Newell `.bpt` files back into a scene.

pub mod approx;
pub mod basis;
pub mod bspline;
pub mod gltf;
pub mod iges;
pub mod import;
pub mod obj;
pub mod step;

pub use bspline::{CadCurve, CadModel, CadSurface};

use crate::document::Document;
use std::path::{Path, PathBuf};

/// An export or import failure; the message names the problem.
#[derive(Debug, thiserror::Error)]
pub enum CadError {
    /// The output name's extension names no format.
    #[error(
        "cannot tell the format of {path}: use the extension .step/.stp (STEP), .igs/.iges \
         (IGES), .glb (glTF binary) or .obj (Wavefront OBJ)"
    )]
    UnknownExtension {
        /// The path given.
        path: String,
    },
    /// The scene could not be read.
    #[error("{0}")]
    Scene(String),
    /// An object of the scene could not be composed or converted.
    #[error("{what}: {message}")]
    Compose {
        /// The object (`curves[2]`, `volumes[0].embedded[3]`).
        what: String,
        /// Why.
        message: String,
    },
    /// The scene holds nothing that the format can hold.
    #[error("the scene has nothing to export (no tensor or B-spline surface, domain curve or \
             volume){}", left_out(.notes))]
    Empty {
        /// What was left out.
        notes: Vec<String>,
    },
    /// Writing the output failed.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The output file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An option is out of range.
    #[error("{0}")]
    Option(String),
    /// A patch could not be approximated within the tolerance.
    #[error(
        "{patch}: no B-spline of degree ≤ {max_degree} within the tolerance {tolerance:e} was \
         found; the best reached {reached:e}"
    )]
    Tolerance {
        /// The patch.
        patch: String,
        /// The degree limit.
        max_degree: usize,
        /// The absolute tolerance.
        tolerance: f64,
        /// The smallest error reached (max distance to the exact composition over a dense
        /// sample).
        reached: f64,
    },
    /// A file being read is malformed.
    #[error("{format} {location}: {message}")]
    Parse {
        /// "STEP", "IGES", "BPT".
        format: &'static str,
        /// Where: `line 12`, `entity #40`, `directory entry 7`.
        location: String,
        /// What is wrong.
        message: String,
    },
}

fn left_out(n: &[String]) -> String {
    if n.is_empty() {
        String::new()
    } else {
        format!("; left out: {}", n.join("; "))
    }
}

/// The output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// ISO 10303-21 (STEP AP214).
    Step,
    /// IGES 5.3.
    Iges,
    /// glTF 2.0 binary.
    Glb,
    /// Wavefront OBJ.
    Obj,
}

impl Format {
    /// The format named by a path's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Format, CadError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("step" | "stp") => Ok(Format::Step),
            Some("igs" | "iges") => Ok(Format::Iges),
            Some("glb") => Ok(Format::Glb),
            Some("obj") => Ok(Format::Obj),
            _ => Err(CadError::UnknownExtension {
                path: path.display().to_string(),
            }),
        }
    }

    /// The format's name in messages and in the command's output.
    pub fn name(self) -> &'static str {
        match self {
            Format::Step => "step",
            Format::Iges => "iges",
            Format::Glb => "glb",
            Format::Obj => "obj",
        }
    }

    /// Whether the format holds the exact B-splines (else a tessellation).
    pub fn is_exact(self) -> bool {
        matches!(self, Format::Step | Format::Iges)
    }
}

/// How to export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Highest degree written (None: exact, whatever the degree).
    pub max_degree: Option<usize>,
    /// Tolerance of the approximation, relative to the model's bounding-box diagonal.
    pub tolerance: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            max_degree: None,
            tolerance: 1e-9,
        }
    }
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportSummary {
    /// The format.
    pub format: Format,
    /// Surfaces written.
    pub surfaces: usize,
    /// Curves written.
    pub curves: usize,
    /// Bytes written.
    pub bytes: usize,
    /// Lines for stderr: what was left out, the approximation bounds reached.
    pub notes: Vec<String>,
    /// With a degree limit: the largest distance of an approximated piece from the exact
    /// composition over a dense sample (absolute), `None` if nothing was approximated.
    pub max_error: Option<f64>,
    /// The highest degree written.
    pub max_degree_written: usize,
}

/// The file `model` becomes in `format`; `name` is the file name recorded in the header.
pub fn encode(model: &CadModel, format: Format, name: &str) -> Result<Vec<u8>, CadError> {
    match format {
        Format::Step => step::write(model, name).map(String::into_bytes),
        Format::Iges => iges::write(model, name).map(String::into_bytes),
        Format::Glb => gltf::write(model),
        Format::Obj => obj::write(model).map(String::into_bytes),
    }
}

/// Exports `doc` to `path` (the format by its extension): builds the exact model, applies
/// the degree limit, writes the file atomically ([`export_document_bytes`], then the write).
pub fn export_document(
    doc: &Document,
    path: &Path,
    opts: &ExportOptions,
) -> Result<ExportSummary, CadError> {
    let (bytes, summary) = export_document_bytes(doc, path, opts)?;
    crate::document::write_atomic(path, &bytes).map_err(|e| match e {
        crate::document::DocumentError::Io { path, source, .. } => CadError::Write { path, source },
        other => CadError::Scene(other.to_string()),
    })?;
    Ok(summary)
}

/// The file `doc` becomes for a file named `path` (the format by its extension; the name is
/// recorded in the header), with what was written: the exact model, within the degree limit
/// where one is set. Nothing is written (the browser downloads these bytes).
pub fn export_document_bytes(
    doc: &Document,
    path: &Path,
    opts: &ExportOptions,
) -> Result<(Vec<u8>, ExportSummary), CadError> {
    let format = Format::from_path(path)?;
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(CadError::Option(format!(
            "--tolerance {} must be a positive number",
            opts.tolerance
        )));
    }
    if opts.max_degree == Some(0) {
        return Err(CadError::Option(
            "--max-degree 0: a degree limit must be at least 1".into(),
        ));
    }
    let mut model = CadModel::from_document(doc)?;
    if model.is_empty() {
        return Err(CadError::Empty { notes: model.notes });
    }
    let mut notes = model.notes.clone();
    let mut max_error = None;
    if let Some(k) = opts.max_degree {
        let tol = opts.tolerance * model.diagonal().max(f64::MIN_POSITIVE);
        let report = approx::limit_degree(&mut model, k, tol)?;
        if !report.is_empty() {
            let worst = report.iter().map(|r| r.error).fold(0.0, f64::max);
            notes.extend(report.iter().map(|r| r.note(tol)));
            max_error = Some(worst);
        }
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let bytes = encode(&model, format, &name)?;
    let max_degree_written = model
        .surfaces
        .iter()
        .flat_map(|s| s.degree)
        .chain(model.curves.iter().map(|c| c.degree))
        .max()
        .unwrap_or(0);
    let summary = ExportSummary {
        format,
        surfaces: model.surfaces.len(),
        curves: model.curves.len(),
        bytes: bytes.len(),
        notes,
        max_error,
        max_degree_written,
    };
    Ok((bytes, summary))
}

/// `x` as the shortest decimal that reads back to the same `f64`, with a decimal point and,
/// for very large or small magnitudes, an exponent `exp` (`E` for STEP, `D` for IGES double
/// precision): `0.5`, `1.`, `-2.5E-12`. The caller has checked that `x` is finite.
pub fn real(x: f64, exp: char) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e15).contains(&a) {
        let s = format!("{x}");
        if s.contains('.') { s } else { s + "." }
    } else {
        let s = format!("{x:e}");
        let (mant, e) = s.split_once('e').unwrap_or((&s, "0"));
        let mant = if mant.contains('.') {
            mant.to_string()
        } else {
            format!("{mant}.")
        };
        format!("{mant}{exp}{e}")
    }
}

/// Parses a real written by [`real`] or by another system (`1.`, `.5`, `1.5E-3`, `1.5D-3`).
pub fn parse_real(s: &str) -> Option<f64> {
    let t: String = s
        .trim()
        .chars()
        .map(|c| if c == 'D' || c == 'd' { 'E' } else { c })
        .collect();
    let t = t.replace(".E", ".0E").replace(".e", ".0e");
    let t = if t.ends_with('.') { format!("{t}0") } else { t };
    let t = if let Some(r) = t.strip_prefix('.') {
        format!("0.{r}")
    } else if let Some(r) = t.strip_prefix("-.") {
        format!("-0.{r}")
    } else if let Some(r) = t.strip_prefix("+.") {
        format!("0.{r}")
    } else {
        t
    };
    t.parse::<f64>().ok().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_are_shortest_and_round_trip() {
        assert_eq!(real(0.5, 'E'), "0.5");
        assert_eq!(real(1.0, 'E'), "1.");
        assert_eq!(real(-3.0, 'E'), "-3.");
        assert_eq!(real(0.0, 'E'), "0.");
        assert_eq!(real(-0.0, 'E'), "-0.");
        assert_eq!(real(2.5e-12, 'E'), "2.5E-12");
        assert_eq!(real(1e-300, 'D'), "1.D-300");
        assert_eq!(real(1e20, 'E'), "1.E20");
        assert_eq!(real(0.1 + 0.2, 'E'), "0.30000000000000004");
        let mut x: f64 = 0.9020640254020691;
        for k in 0..2000 {
            for v in [
                x,
                -x * 1e-9,
                x * 1e17,
                x * 1e-200,
                f64::MIN_POSITIVE * x,
                f64::MAX * x,
            ] {
                for e in ['E', 'D'] {
                    let s = real(v, e);
                    let back = parse_real(&s).unwrap_or_else(|| panic!("{s} does not parse"));
                    assert_eq!(back.to_bits(), v.to_bits(), "{v:e} → {s} → {back:e} ({k})");
                }
            }
            x = (x * 1.618_033_988_749_895 + 0.1).fract();
        }
        for (s, v) in [
            (".5", 0.5),
            ("-.25", -0.25),
            ("1.E3", 1000.0),
            ("2.", 2.0),
            ("3", 3.0),
        ] {
            assert_eq!(parse_real(s), Some(v), "{s}");
        }
        assert_eq!(parse_real("x"), None);
        assert_eq!(parse_real("1.E999"), None);
    }

    #[test]
    fn formats_by_extension() {
        let f = |s: &str| Format::from_path(Path::new(s));
        assert_eq!(f("a.step").unwrap(), Format::Step);
        assert_eq!(f("a.STP").unwrap(), Format::Step);
        assert_eq!(f("a.igs").unwrap(), Format::Iges);
        assert_eq!(f("b/a.iges").unwrap(), Format::Iges);
        assert_eq!(f("a.glb").unwrap(), Format::Glb);
        assert_eq!(f("a.obj").unwrap(), Format::Obj);
        for bad in ["a.stl", "a", "a.step.txt", ".step"] {
            let e = f(bad).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains(".step"), "{e}");
        }
    }
}
