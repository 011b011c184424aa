//! # Blossom — exact Bézier composition and triangular C^r splines
//!
//! The mathematics of two classic reports of computer-aided geometric design, both built on the
//! blossoming (polar form) principle:
//!
//! * D. Lasser, *Composition of Tensor Product Bézier Representations*, Kaiserslautern 1991:
//!   a Bézier curve drawn in the parameter square of a tensor-product surface *is* a Bézier
//!   curve on the surface, of degree (l+m)N (Theorem 1); a surface inside a TP volume *is* a TP
//!   surface (Theorem 2); rational versions (Theorems 3–4); splines (Theorems 5–6).
//!   See [`compose`] and [`spline`].
//! * G. Farin, *Bézier Polynomials over Triangles and the Construction of Piecewise C^r
//!   Polynomials*, Brunel 1980: Bernstein–Bézier triangles, C^r joins (Theorem 5), the dimension
//!   of piecewise C^r spaces (Theorems 6, 7, 11), Clough–Tocher C¹ and C² splits (Theorems 9–10).
//!   See [`triangle`].
//!
//! Conventions (fixed, see `docs/FORMATS.md` §3): scalars are `f64`; points implement [`Point`]
//! (`f64`, [`glam::DVec2`], [`glam::DVec3`], [`glam::DVec4`]); rational objects are held in
//! homogeneous form ([`Hom`]); tensor nets are row-major with the last parameter fastest;
//! triangle ordinates are ordered `for k in 0..=n { for j in 0..=n-k { i = n-j-k } }`.
//!
//! No function of this crate panics on user input: bad shapes, non-finite numbers, degenerate
//! geometry and oversized degrees are reported as [`Error`].

pub mod bernstein;
pub mod compose;
pub mod curve;
pub mod error;
pub mod point;
pub mod spline;
pub mod tensor;
pub mod triangle;

pub use error::{Error, Result};
pub use glam;
pub use point::{Hom, Point};
