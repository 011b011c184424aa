//! Tensor-product Bézier nets with K parameters (Lasser 1991, §II).
//!
//! (Being written: see issue 2.)
