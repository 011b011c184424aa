//! The one error type of `blossom`.
//!
//! Every fallible operation returns [`Result`]; messages name the offending object or field so
//! that the command line and the editor can show them unchanged.

/// Everything that can go wrong in `blossom`, with a message fit for a user.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A list has the wrong number of entries (control points, weights, knots, ...).
    #[error("{what}: expected {expected} entries, got {got}")]
    Count {
        /// What was counted, e.g. "control points of a (3, 3) surface".
        what: String,
        /// The number required.
        expected: usize,
        /// The number found.
        got: usize,
    },
    /// Objects whose shapes do not fit together (dimensions, parameter counts, ...).
    #[error("shape mismatch: {0}")]
    Shape(String),
    /// A NaN or infinite number where a finite one is needed.
    #[error("{0} is not a finite number")]
    NonFinite(String),
    /// A weight that breaks the mathematics (zero, negative, or a zero denominator).
    #[error("bad weight: {0}")]
    Weight(String),
    /// A degree (or a derived size) above the documented limit.
    #[error("{what} {got} exceeds the limit {limit}")]
    TooLarge {
        /// What is too large, e.g. "composed degree".
        what: String,
        /// The value requested.
        got: usize,
        /// The largest value accepted.
        limit: usize,
    },
    /// Degenerate geometry: a zero-area triangle, a vertex on the shared edge's line, ...
    #[error("degenerate geometry: {0}")]
    Degenerate(String),
    /// A parameter or point outside the domain where the operation is defined.
    #[error("outside the domain: {0}")]
    OutOfDomain(String),
    /// Barycentric coordinates (u, v, w) of an inner control point whose sum is not 1 (within
    /// [`crate::compose::BARYCENTRIC_SUM_TOLERANCE`]).
    #[error(
        "inner control point {index} has barycentric coordinates summing to {sum}, not 1 \
         (barycentric coordinates must sum to 1)"
    )]
    BarycentricSum {
        /// The index of the inner control point.
        index: usize,
        /// The sum u + v + w found.
        sum: f64,
    },
    /// An argument that is invalid for another reason; the message says which and why.
    #[error("invalid input: {0}")]
    Invalid(String),
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Shorthand for [`Error::Count`].
    pub fn count(what: impl Into<String>, expected: usize, got: usize) -> Self {
        Error::Count {
            what: what.into(),
            expected,
            got,
        }
    }
    /// Shorthand for [`Error::TooLarge`].
    pub fn too_large(what: impl Into<String>, got: usize, limit: usize) -> Self {
        Error::TooLarge {
            what: what.into(),
            got,
            limit,
        }
    }
}

/// Checks that every number in `values` is finite; `what` names the list in the error.
pub fn check_finite(what: &str, values: impl IntoIterator<Item = f64>) -> Result<()> {
    for (i, v) in values.into_iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite(format!("{what}[{i}] = {v}")));
        }
    }
    Ok(())
}
