//! Bézier splines and B-splines, and their composition (Lasser 1991, §V, Theorems 5–6).
//!
//! * [`bspline`]: B-spline curves ([`BSplineCurve`]) and K-parameter tensor-product B-splines
//!   ([`BSplineTensor`]), polynomial or rational (`Hom<P>` points): de Boor evaluation,
//!   derivatives, knot insertion, Bézier extraction, knot removal to a tolerance, nominal and
//!   measured continuity at each knot.
//! * [`bezier_spline`]: piecewise Bézier curves with a stated continuity at each breakpoint
//!   ([`BezierSpline`]), measured join continuity, conversion to and from B-splines.
//! * [`roots`]: all roots of a Bernstein polynomial in an interval with multiplicities
//!   (Bézier clipping + subdivision; tangential and multiple roots reported; bounded work).
//! * [`compose`]: F∘K for spline K and/or spline F — piece by piece (Theorem 5), split at
//!   knot-line crossings (Theorem 6), reassembled into the *minimal* B-spline with the
//!   continuity at each breakpoint.
//! * [`on_mesh`]: a Bézier curve over a triangulation's patches, split at the mesh edges and
//!   composed piece by piece (Remark 1 per triangle).
//!
//! # Editor-facing API (what the composition workspace needs)
//!
//! Build the outer map as a [`BSplineTensor`] (a Bézier net converts with
//! [`compose::bezier_as_bspline`]) and the inner curve as a [`BezierSpline`]
//! (from a B-spline: [`BSplineCurve::to_bezier`]; from one Bézier curve:
//! [`compose::bezier_curve_as_spline`]). Rational objects use `Hom<P>` points
//! ([`bspline::to_homogeneous`], [`BSplineCurve::rational`]); a rational inner curve needs a
//! homogeneous outer spline. Then
//!
//! ```text
//! compose::compose_spline_curve(&outer, &inner, &SplineComposeOptions { clip, tol, method })
//!     -> Result<Vec<ComposedSpline<T>>>        // one entry per connected part (1 without clip)
//! ```
//!
//! (or, composing many inner curves with one outer spline, build
//! [`compose::OuterSpline::new`]`(&outer)` once — it extracts the outer Bézier cells — and
//! call its `compose_curve(&inner, &opts)` per curve), and draw, per part `c`:
//!
//! * the composed curve: `c.spline` (a clamped [`BSplineCurve`]; `eval(t)` /
//!   `eval_projected(t)`, or its Bézier pieces `c.spline.to_bezier()` for the control
//!   polygons), over `c.spline.domain()` of the inner parameter;
//! * the composed pieces as computed, before knot removal: `c.pieces` (a [`BezierSpline`],
//!   `breaks()`, `pieces()`), and `c.cells[i]`, the outer cell (per-direction indices into
//!   `outer.to_bezier_cells().breaks`) that piece i lies in — colour the pieces by cell;
//! * the breakpoints `c.breakpoints` ([`compose::Breakpoint`]): `t`, the point `param` in the
//!   outer parameter domain (mark it on the inner curve) and `c.spline.eval(t)` on the
//!   composed surface curve, the attained `continuity` e (label "C^e"), `multiplicity`
//!   (= degree − e), `guaranteed` (the rule-based lower bound), `inner_continuity` (Some(a)
//!   at an inner knot) and `crossings` (which knot line u_d = ξ, root multiplicity, and the
//!   outer continuity b across it);
//! * the outer knot lines: `outer.knots()` / `outer.to_bezier_cells().breaks` per direction,
//!   with `BSplineTensor::knot_continuity(d, tol)` for their labels;
//! * errors to show as they are: leaving the domain (`Error::OutOfDomain`, names the
//!   parameter interval and the coordinate; offer the `clip` option), degree too large, a
//!   rational inner curve with a Euclidean outer map.
//!
//! [`compose::compose_tensor_spline`] is the same for inner tensor-product splines (surfaces
//! into volumes or surfaces, any J): it returns a [`compose::ComposedTensor`] with the minimal
//! composed [`BSplineTensor`] (`spline`), per inner direction the remaining `knot_lines`
//! (`t`, `continuity`, `guaranteed`, `multiplicity`) and per inner cell the outer cell it lies
//! in. Supported: every inner cell's control net inside one outer cell (always for a Bézier
//! outer net); a straddling cell is an error naming the cell and the knot line.
//!
//! Root isolation for interactive picking (e.g. where a drawn curve meets a knot line) is
//! [`roots::roots_in`] on the Bernstein coefficients u_d − ξ of a piece.

pub mod bezier_spline;
pub mod bspline;
pub mod compose;
pub mod on_mesh;
pub mod roots;

pub use bezier_spline::BezierSpline;
pub use bspline::{BSplineCurve, BSplineTensor, BezierCells, KnotContinuity};
pub use compose::{
    Breakpoint, ComposedSpline, ComposedTensor, Crossing, KnotLine, OuterSpline,
    SplineComposeOptions, compose_bspline_curve, compose_spline_curve, compose_tensor_spline,
};
