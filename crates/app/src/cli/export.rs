//! `blossom export SCENE -o OUT [--max-degree K] [--tolerance T]`: the scene's exact
//! geometry for CAD systems ([`crate::cad`]). OUT's extension picks the format: `.step`/`.stp`
//! (STEP AP214 B-spline surfaces and curves), `.igs`/`.iges` (IGES entities 128 and 126),
//! `.glb` (glTF 2.0 binary mesh), `.obj` (Wavefront OBJ mesh).
//!
//! Prints `{"output": ..., "format": ..., "surfaces": n, "curves": n, "bytes": n,
//! "max_degree": d, "notes": [...], "max_error"?: e}`; each note (what was left out, each
//! approximation's bound) also goes to stderr.

use super::CliError;
use crate::cad::{ExportOptions, export_document};
use crate::document::Document;
use serde_json::{Value, json};
use std::path::PathBuf;

/// Arguments of `blossom export`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// The scene (a saved document, JSON), or `-` for standard input.
    pub scene: PathBuf,
    /// The file to write: .step/.stp, .igs/.iges, .glb or .obj.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Highest degree to write; higher-degree pieces are approximated (default: exact).
    #[arg(long, value_name = "K")]
    pub max_degree: Option<usize>,
    /// Tolerance of that approximation, relative to the bounding-box diagonal.
    #[arg(long, value_name = "T", default_value_t = 1e-9)]
    pub tolerance: f64,
}

/// Exports the scene `text` as `args` say; the notes also go to stderr.
pub fn run(text: &str, args: &ExportArgs) -> Result<Value, CliError> {
    let doc = Document::from_json(text).map_err(|e| CliError::Export(e.to_string()))?;
    let opts = ExportOptions {
        max_degree: args.max_degree,
        tolerance: args.tolerance,
    };
    let s =
        export_document(&doc, &args.output, &opts).map_err(|e| CliError::Export(e.to_string()))?;
    {
        use std::io::Write;
        let mut err = std::io::stderr().lock();
        for n in &s.notes {
            // A closed stderr is no reason to fail the export.
            let _ = writeln!(err, "blossom export: {n}");
        }
    }
    let mut out = json!({
        "output": args.output.display().to_string(),
        "format": s.format.name(),
        "surfaces": s.surfaces,
        "curves": s.curves,
        "bytes": s.bytes,
        "max_degree": s.max_degree_written,
        "notes": s.notes,
    });
    if let Some(e) = s.max_error {
        out["max_error"] = json!(e);
    }
    Ok(out)
}
