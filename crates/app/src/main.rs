//! The `blossom` binary: the editor with no subcommand, the JSON tools with one.
//!
//! Built with `--no-default-features` it is the command-line tool alone, without the GUI
//! stack (no eframe, winit or wgpu): `cargo install --path crates/app --no-default-features`.

use blossom_app::cli::{Cli, execute};
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Some(cmd) => match execute(cmd) {
            Ok(v) => {
                // Not `println!`: it panics when stdout is closed (`blossom … | head`).
                use std::io::Write;
                let mut out = std::io::stdout().lock();
                match writeln!(out, "{v}").and_then(|()| out.flush()) {
                    Ok(()) => ExitCode::SUCCESS,
                    // The reader went away: nothing left to say to it.
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::FAILURE,
                    Err(e) => {
                        eprintln!("blossom: cannot write the output: {e}");
                        ExitCode::FAILURE
                    }
                }
            }
            Err(e) => {
                eprintln!("blossom: {e}");
                ExitCode::FAILURE
            }
        },
        None => run_editor(&cli),
    }
}

/// The editor window (the `gui` feature, on by default).
#[cfg(feature = "gui")]
fn run_editor(cli: &Cli) -> ExitCode {
    let opts = blossom_app::gui::EditorOptions {
        open: cli.open.clone(),
        lesson: cli
            .lesson
            .clone()
            .map(|l| (l, cli.step.unwrap_or(1) as usize)),
        smoke_frames: cli.smoke_frames,
    };
    match blossom_app::gui::run_editor(opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("blossom: the editor could not start: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Without the `gui` feature the binary is the command-line tool alone.
#[cfg(not(feature = "gui"))]
fn run_editor(_cli: &Cli) -> ExitCode {
    eprintln!(
        "blossom: this build has no editor window (built without the `gui` feature); \
         run a subcommand (see `blossom --help`), or build with default features for the editor"
    );
    ExitCode::FAILURE
}
