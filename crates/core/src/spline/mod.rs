//! Bézier splines and B-splines, and their composition (Lasser 1991, §V, Theorems 5–6).
//!
//! (Being written: see issue 4.)

pub mod bezier_spline;
pub mod bspline;
pub mod compose;
pub mod roots;

pub use bezier_spline::BezierSpline;
pub use bspline::{BSplineCurve, BSplineTensor, BezierCells, KnotContinuity};
