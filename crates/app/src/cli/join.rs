//! `blossom join` (DESIGN.md §6).

use super::CliError;
use serde_json::Value;

/// Runs the subcommand on the JSON input `text`.
pub fn run(_text: &str, _repeat: Option<u32>) -> Result<Value, CliError> {
    Err(CliError::Input(crate::format::FormatError(
        "`join` is not implemented yet".into(),
    )))
}
