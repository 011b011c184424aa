//! Cross-crate tests for Blossom live in `tests/tests/*.rs`; this library is empty.
