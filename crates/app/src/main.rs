//! The `blossom` binary: the editor with no subcommand, the JSON tools with one.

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
        None => {
            let opts = blossom_app::gui::EditorOptions {
                open: cli.open.clone(),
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
    }
}
