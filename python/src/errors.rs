//! Failures of the native calls and their Python exceptions.
//!
//! A computation runs with the interpreter released ([`run`]): it returns a [`Failure`], which
//! holds no Python object, and the exception is made once the interpreter is held again. The
//! exception classes live in `blossom_cagd/_errors.py` (one `ValueError` subclass per kind of
//! bad input); a Rust panic becomes `InternalError` instead of unwinding into Python.

use pyo3::prelude::*;
use pyo3::types::PyType;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Why a native call failed.
#[derive(Debug)]
pub enum Failure {
    /// The core refused the input.
    Core(blossom::Error),
    /// An input error of a given kind (the class name in `_errors.py`) with its message.
    Kind(&'static str, String),
    /// The computation panicked: a bug, reported with the panic's message.
    Panic(String),
}

impl From<blossom::Error> for Failure {
    fn from(e: blossom::Error) -> Self {
        Failure::Core(e)
    }
}

impl From<blossom_app::cli::CliError> for Failure {
    fn from(e: blossom_app::cli::CliError) -> Self {
        use blossom_app::cli::CliError;
        match e {
            CliError::Math(e) => Failure::Core(e),
            CliError::Input(e) => Failure::Kind("InputError", e.to_string()),
            CliError::Render(m) => Failure::Kind("InputError", one_line(&m)),
            other => Failure::Kind("InputError", other.to_string()),
        }
    }
}

/// `s` with line breaks written as spaces (messages are one line).
pub fn one_line(s: &str) -> String {
    s.split(['\n', '\r'])
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// A failure of kind `kind` (a class of `_errors.py`).
pub fn kind(kind: &'static str, msg: impl Into<String>) -> Failure {
    Failure::Kind(kind, msg.into())
}

/// The exception class of a core error.
fn class_of(e: &blossom::Error) -> &'static str {
    use blossom::Error;
    match e {
        Error::Count { .. } => "CountError",
        Error::Shape(_) => "ShapeError",
        Error::NonFinite(_) => "NonFiniteError",
        Error::Weight(_) => "WeightError",
        Error::TooLarge { .. } => "TooLargeError",
        Error::Degenerate(_) => "DegenerateError",
        Error::OutOfDomain(_) => "DomainError",
        Error::BarycentricSum { .. } => "BarycentricError",
        Error::Invalid(_) => "InputError",
    }
}

/// The Python exception of a failure.
pub fn to_py(py: Python<'_>, f: Failure) -> PyErr {
    let (name, msg) = match f {
        Failure::Core(e) => (class_of(&e), one_line(&e.to_string())),
        Failure::Kind(k, m) => (k, one_line(&m)),
        Failure::Panic(m) => (
            "InternalError",
            format!(
                "internal error (a bug in Blossom, please report it with the input): {}",
                one_line(&m)
            ),
        ),
    };
    match py
        .import("blossom_cagd._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from))
    {
        Ok(cls) => PyErr::from_type(cls, msg),
        Err(e) => e,
    }
}

/// Runs `f` with the interpreter released, catching panics; the failure becomes a Python
/// exception.
pub fn run<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Failure> + Send) -> PyResult<T> {
    let out = py.detach(|| match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = if let Some(s) = payload.downcast_ref::<&str>() {
                (*s).to_string()
            } else if let Some(s) = payload.downcast_ref::<String>() {
                s.clone()
            } else {
                "panic without a message".to_string()
            };
            Err(Failure::Panic(msg))
        }
    });
    out.map_err(|f| to_py(py, f))
}
