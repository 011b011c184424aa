//! Bernstein–Bézier polynomials over triangles (Farin 1980, §§II–V).
//!
//! (Being written: see issue 5.)
