//! `blossom compose` with B-spline objects on either side (Lasser §V, Theorems 5–6).

use super::CliError;
use serde_json::Value;

/// Runs a composition where `outer` or `inner` (or both) is a `bspline` object; `input` is the
/// whole parsed input document of `blossom compose`.
pub fn run(_input: &Value, _repeat: Option<u32>) -> Result<Value, CliError> {
    Err(CliError::Input(crate::format::FormatError(
        "composition with B-spline objects is not implemented yet".into(),
    )))
}
