//! The `blossom` command line (docs/FORMATS.md §6).
//!
//! `blossom` alone opens the editor; each subcommand reads one JSON file (or `-` for stdin),
//! prints one JSON object on stdout, and on failure prints one line on stderr and exits
//! non-zero. Every computing subcommand takes `--repeat N` and then adds
//! `"timing": {"runs": N, "median_ns": ..., "min_ns": ...}` (parsing excluded).

pub mod clough_tocher;
pub mod compose;
pub mod compose_spline;
pub mod dimension;
pub mod export;
pub mod join;
pub mod render;

use clap::{Parser, Subcommand};
use serde_json::Value;
use std::path::PathBuf;
use std::time::Instant;

/// Blossom: exact Bézier composition and triangular C^r splines.
#[derive(Debug, Parser)]
#[command(name = "blossom", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand; none opens the editor.
    #[command(subcommand)]
    pub command: Option<CliCommand>,
    /// Open this scene in the editor instead of the built-in example.
    #[arg(long, global = false)]
    pub open: Option<PathBuf>,
    /// Open the editor at a lesson (a file under `assets/lessons/`, docs/FORMATS.md §10).
    #[arg(long, value_name = "LESSON.json")]
    pub lesson: Option<PathBuf>,
    /// With `--lesson`: start at this step (1 = the first).
    #[arg(long, value_name = "N", requires = "lesson", value_parser = clap::value_parser!(u32).range(1..))]
    pub step: Option<u32>,
    /// Close the editor by itself after this many frames (smoke tests).
    #[arg(long, hide = true)]
    pub smoke_frames: Option<u64>,
}

/// Options shared by the computing subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct Common {
    /// Input JSON file, or `-` for standard input.
    pub file: PathBuf,
    /// Run the computation N times and report its timing.
    #[arg(long, value_name = "N")]
    pub repeat: Option<u32>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum CliCommand {
    /// Compose an inner map into an outer tensor/B-spline/triangle map (Lasser 1991).
    Compose(Common),
    /// Build the C^r neighbour of a triangular patch across its edge P1P2 (Farin Theorem 5).
    Join(Common),
    /// Clough–Tocher C¹/C² interpolation over a triangulation (Farin §IV).
    #[command(name = "clough-tocher")]
    CloughTocher(Common),
    /// Dimension of piecewise C^r polynomials over a triangulation (exact rank).
    Dimension(Common),
    /// Headless picture of a saved scene: `blossom render SCENE -o OUT.png [--size WxH]`.
    Render(render::RenderArgs),
    /// The scene's exact geometry for CAD: `blossom export SCENE -o OUT.step|.igs|.glb|.obj
    /// [--max-degree K] [--tolerance T]`.
    Export(export::ExportArgs),
}

/// A failure of a subcommand: one line for stderr.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Reading the input failed.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The path given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The input is malformed.
    #[error("{0}")]
    Input(#[from] crate::format::FormatError),
    /// The computation refused the input.
    #[error("{}", crate::format::one_line(&.0.to_string()))]
    Math(#[from] blossom::Error),
    /// A scene could not be rendered or its picture not written.
    #[error("{}", crate::format::one_line(.0))]
    Render(String),
    /// A scene could not be exported.
    #[error("{}", crate::format::one_line(.0))]
    Export(String),
}

/// Reads the input file (or stdin for `-`).
pub fn read_input(path: &std::path::Path) -> Result<String, CliError> {
    use std::io::Read;
    let name = path.display().to_string();
    if name == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|source| CliError::Read { path: name, source })?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).map_err(|source| CliError::Read { path: name, source })
    }
}

/// Runs `compute` once, or `repeat` times measuring each run, and returns its result and the
/// `"timing"` object (when repeating).
pub fn timed<T, E>(
    repeat: Option<u32>,
    mut compute: impl FnMut() -> Result<T, E>,
) -> Result<(T, Option<Value>), E> {
    let n = repeat.unwrap_or(1).max(1);
    let mut times = Vec::with_capacity(n as usize);
    let mut last = None;
    for _ in 0..n {
        let t0 = Instant::now();
        let r = compute()?;
        times.push(t0.elapsed().as_nanos() as u64);
        last = Some(r);
    }
    times.sort_unstable();
    let timing = repeat.map(
        |_| serde_json::json!({"runs": n, "median_ns": times[times.len() / 2], "min_ns": times[0]}),
    );
    // `n ≥ 1`, so `last` is set.
    Ok((last.expect("at least one run"), timing))
}

/// Adds the `"timing"` field to an output object.
pub fn with_timing(mut out: Value, timing: Option<Value>) -> Value {
    if let (Some(t), Some(obj)) = (timing, out.as_object_mut()) {
        obj.insert("timing".into(), t);
    }
    out
}

/// Runs one subcommand on its input text; returns the output JSON.
pub fn run_command(cmd: &CliCommand, text: &str) -> Result<Value, CliError> {
    match cmd {
        CliCommand::Compose(c) => compose::run(text, c.repeat),
        CliCommand::Join(c) => join::run(text, c.repeat),
        CliCommand::CloughTocher(c) => clough_tocher::run(text, c.repeat),
        CliCommand::Dimension(c) => dimension::run(text, c.repeat),
        CliCommand::Render(a) => render::run(text, a),
        CliCommand::Export(a) => export::run(text, a),
    }
}

/// Reads the subcommand's file, runs it and returns the output JSON.
pub fn execute(cmd: &CliCommand) -> Result<Value, CliError> {
    let common = match cmd {
        CliCommand::Compose(c)
        | CliCommand::Join(c)
        | CliCommand::CloughTocher(c)
        | CliCommand::Dimension(c) => c,
        CliCommand::Render(a) => return render::run(&read_input(&a.scene)?, a),
        CliCommand::Export(a) => return export::run(&read_input(&a.scene)?, a),
    };
    let text = read_input(&common.file)?;
    run_command(cmd, &text)
}

/// The bad-input corpus (`tests/bad_inputs/`), read by the subcommands' unit tests so that a
/// build without the editor (no `blossom` binary) still checks its files.
#[cfg(test)]
pub(crate) mod corpus {
    use std::path::PathBuf;

    fn dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad_inputs")
    }

    /// Checks that `run` refuses every listed corpus file with a one-line message containing
    /// one of its keywords in `expect.txt` (case-insensitive, `|`-separated).
    pub fn check<E: std::fmt::Display>(
        files: &[&str],
        run: impl Fn(&str) -> Result<serde_json::Value, E>,
    ) {
        let manifest = std::fs::read_to_string(dir().join("expect.txt")).unwrap();
        for file in files {
            let keys = manifest
                .lines()
                .find_map(|l| l.strip_prefix(&format!("{file}\t")))
                .unwrap_or_else(|| panic!("{file} is not listed in expect.txt"));
            let text = std::fs::read_to_string(dir().join(file)).unwrap();
            let e = match run(&text) {
                Ok(v) => panic!("{file}: accepted, gave {v}"),
                Err(e) => e.to_string(),
            };
            assert!(!e.contains('\n'), "{file}: {e}");
            assert!(
                keys.split('|')
                    .any(|k| e.to_lowercase().contains(&k.to_lowercase())),
                "{file}: {e:?} lacks {keys:?}"
            );
        }
    }
}
