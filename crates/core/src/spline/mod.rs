//! Bézier splines and B-splines, and their composition (Lasser 1991, §V, Theorems 5–6).
//!
//! (Being written: see issue 4.)
