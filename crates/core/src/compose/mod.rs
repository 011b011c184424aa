//! Composition of tensor-product Bézier representations (Lasser 1991, Theorems 1–4).
//!
//! (Being written: see issue 3.)
