//! Composition of splines (Lasser 1991, §V: Theorem 5 for Bézier splines, Theorem 6 for
//! B-splines), built on the Bézier composition engine [`crate::compose`].
//!
//! **Inner spline curve, outer Bézier net (Theorem 5).** F∘K is composed piece by piece
//! (Theorem 1/3 per piece, [`crate::compose::product_net`]); every piece has degree
//! N·D with D = Σ_d l_d the sum of the outer degrees (N(l+m) for a surface).
//!
//! **Outer B-spline (Theorem 6).** The inner curve is split wherever it meets a knot line
//! u_d = ξ of the outer spline: the roots of the Bernstein polynomial u_d(t) − ξ (for a
//! rational inner curve its numerator U_d(t) − ξ W(t)) are isolated with [`super::roots`].
//! Each sub-piece lies in one cell of the outer spline, i.e. in one Bézier patch, and is
//! composed with that patch after the affine change to the cell's local coordinates.
//!
//! **Continuity bookkeeping.** The pieces are reassembled into a B-spline of degree N·D whose
//! knot at each breakpoint has multiplicity N·D − e, e being the continuity that is
//! *guaranteed*:
//!
//! * at an inner knot of continuity C^a whose image lies inside one outer cell: e = a;
//! * at a crossing of the knot line u_d = ξ, where the outer spline is C^b: the two outer
//!   pieces differ by (u_d − ξ)^{b+1}·G, so the two composed pieces differ by
//!   (u_d(t) − ξ)^{b+1}·G(K(t)); if u_d(t) − ξ has a root of odd multiplicity k there, that
//!   vanishes to order k(b+1) and e = k(b+1) − 1 (e = b for a transversal crossing — the
//!   statement of Lasser's Theorem 6); through a corner of the knot grid, the minimum over the
//!   directions crossed;
//! * at an inner knot on a knot line: e = min(a, k(b+1) − 1) — Lasser's e = min{a, b}
//!   (Theorem 6) is the transversal case;
//! * a tangential touch (even k), or a split whose two sides lie in the same cell, is no
//!   breakpoint at all (one polynomial on both sides).
//!
//! Then the surplus multiplicity is removed: a breakpoint's multiplicity drops by one for
//! each further order r whose join defect (the distance between the Bézier points that C^r
//! forces to agree, [`BezierSpline::join_defects`] — exactly the residual of removing the knot
//! once more, computed stably by continuing the longer piece onto the shorter) stays below
//! `tol · max|b|`, and the minimal B-spline is built directly from blossoms
//! ([`BezierSpline::to_bspline`]). (Repeated Tiller removal,
//! [`super::bspline::BSplineCurve::remove_knot`], gives the same knots in exact arithmetic
//! but amplifies rounding by 1/α per step next to short pieces; at degree 15 it failed to
//! remove a truly redundant knot at tolerance 1e-12, which is why it is not used here.) Non-generic data (an outer knot that is actually smoother than its
//! multiplicity says, an inner curve with a collinear joint, …) thus come out minimal; the
//! continuity reported per breakpoint is the one attained, and the one guaranteed by the
//! rules above is reported beside it. The redundant C⁰ form (multiplicity N·D everywhere) is
//! what one gets by composing piece by piece and concatenating; Blossom never returns it.
//!
//! **Leaving the domain.** Without `clip`, an inner curve that leaves the outer domain is an
//! error naming the parameter interval and the coordinate. With `clip` it is cut where it
//! crosses the domain boundary (root isolation again); each connected part inside is
//! composed separately, so the result is a list of splines.
//!
//! **Inner surfaces** (and any J ≥ 1 inner parameters), [`compose_tensor_spline`]: each Bézier
//! cell of the inner TP B-spline is composed with the outer Bézier patch that contains its
//! image, and the cells are reassembled into a TP B-spline of degree D·(N_1, …, N_J) — exact
//! whenever every inner cell's image lies in a single outer cell (always for an outer Bézier
//! net: Theorem 5 for surfaces). A TP surface cell whose image crosses an outer knot line is
//! refused with an error naming the cell and the knot line: the crossing is a general curve in
//! the cell's parameter domain, along which a TP surface cannot be split exactly (it would
//! need trimming). Insert inner knots along the crossing parameter lines (when the crossing
//! *is* a parameter line) to make every cell fit. The continuity across an inner knot line is
//! that of the inner spline (no crossing inside any cell means the outer polynomial is the
//! same on both sides), again minimised by knot removal.
//!
//! Rational cases: an inner curve with weights ([`Hom`] points) needs the outer spline in
//! homogeneous form (`T = Hom<P>`); a rational outer spline with a polynomial inner curve may
//! use either. Tolerances for rational results are in homogeneous space.

use crate::bernstein::check_degree;
use crate::compose::{InnerMap, Method, direct::direct_net, product_net};
use crate::curve::BezierCurve;
use crate::point::{Hom, Point};
use crate::spline::bezier_spline::BezierSpline;
use crate::spline::bspline::{BSplineCurve, BSplineTensor, BezierCells};
use crate::spline::roots::roots_in;
use crate::tensor::TensorNet;
use crate::{Error, Result};
use glam::{DVec2, DVec3, DVec4};

/// Points that may be Euclidean or homogeneous: what the composition needs to know about the
/// inner control points (their coordinates in the outer parameter space and their weights) and
/// about the outer ones (whether they are homogeneous).
pub trait MaybeHom: Point {
    /// Whether the point is in homogeneous form ([`Hom`]).
    const HOMOGENEOUS: bool;
    /// The weight (1 for a Euclidean point).
    fn weight(&self) -> f64;
    /// The homogeneous coordinate w·x_k (x_k for a Euclidean point).
    fn hom_coord(&self, k: usize) -> f64;
    /// The Euclidean coordinate x_k.
    fn euclid_coord(&self, k: usize) -> f64 {
        self.hom_coord(k) / self.weight()
    }
    /// The number of Euclidean coordinates.
    fn euclid_dim() -> usize;
}

macro_rules! euclid {
    ($t:ty) => {
        impl MaybeHom for $t {
            const HOMOGENEOUS: bool = false;
            fn weight(&self) -> f64 {
                1.0
            }
            fn hom_coord(&self, k: usize) -> f64 {
                self.coord(k)
            }
            fn euclid_dim() -> usize {
                <$t as Point>::DIM
            }
        }
    };
}
euclid!(f64);
euclid!(DVec2);
euclid!(DVec3);
euclid!(DVec4);

impl<P: Point> MaybeHom for Hom<P> {
    const HOMOGENEOUS: bool = true;
    fn weight(&self) -> f64 {
        self.w
    }
    fn hom_coord(&self, k: usize) -> f64 {
        self.wp.coord(k)
    }
    fn euclid_dim() -> usize {
        P::DIM
    }
}

/// Options of the spline composition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplineComposeOptions {
    /// Cut an inner curve that leaves the outer domain at the boundary (default: error).
    pub clip: bool,
    /// Relative tolerance of the surplus-knot removal (× max |b| of the composed points;
    /// default 1e-10): a knot is reduced only while the join defect in the units of the
    /// longer adjacent piece ([`BezierSpline::join_defects`]) stays below it, so the minimal
    /// spline deviates from the exact composition by about that much at most. Next to a piece
    /// much shorter than its neighbour a truly redundant knot may stay (the short piece's high
    /// derivatives are not determined to the tolerance): exact, but not minimal; raise `tol`
    /// to remove it.
    pub tol: f64,
    /// The Bézier composition algorithm used per piece.
    pub method: Method,
}

impl Default for SplineComposeOptions {
    fn default() -> Self {
        SplineComposeOptions {
            clip: false,
            tol: 1e-10,
            method: Method::Product,
        }
    }
}

/// One outer knot line met by the inner curve at a breakpoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The outer parameter direction d of the knot line u_d = ξ.
    pub direction: usize,
    /// The knot ξ.
    pub knot: f64,
    /// The multiplicity k of the root of u_d(t) − ξ (1: transversal).
    pub root_multiplicity: usize,
    /// The outer spline's continuity b across that knot line (nominal, p_d − μ).
    pub outer_continuity: usize,
}

/// A breakpoint of a composed spline curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakpoint {
    /// The inner (and composed) curve parameter.
    pub t: f64,
    /// The continuity attained (= degree − multiplicity of the knot in the result).
    pub continuity: usize,
    /// The continuity guaranteed by the rules of the module doc (≤ `continuity`).
    pub guaranteed: usize,
    /// The knot's multiplicity in the result.
    pub multiplicity: usize,
    /// The inner curve's continuity, when t is an inner knot.
    pub inner_continuity: Option<usize>,
    /// The outer knot lines crossed at t.
    pub crossings: Vec<Crossing>,
    /// The inner curve's point K(t) in the outer parameter space.
    pub param: Vec<f64>,
}

/// A composed spline curve (one connected part of the inner curve).
#[derive(Debug, Clone, PartialEq)]
pub struct ComposedSpline<T> {
    /// The minimal B-spline (clamped), degree N·D.
    pub spline: BSplineCurve<T>,
    /// The composed Bézier pieces before reassembly, with the guaranteed continuities.
    pub pieces: BezierSpline<T>,
    /// The breakpoints that remain knots of `spline` (multiplicity ≥ 1), in order.
    pub breakpoints: Vec<Breakpoint>,
    /// The outer cell (per-direction indices) each piece of `pieces` lies in.
    pub cells: Vec<Vec<usize>>,
    /// The largest join defect of `pieces` at the guaranteed order, relative to max |b|
    /// (rounding-level unless the guarantee is wrong: a self-check).
    pub max_join_defect: f64,
}

/// A Bézier net as a B-spline with clamped knots over [0, 1]^K (no interior knots).
pub fn bezier_as_bspline<T: Point>(net: &TensorNet<T>) -> Result<BSplineTensor<T>> {
    let knots = net
        .degree()
        .iter()
        .map(|&p| {
            let mut k = vec![0.0; p + 1];
            k.extend(vec![1.0; p + 1]);
            k
        })
        .collect();
    BSplineTensor::new(net.degree().to_vec(), knots, net.points().to_vec())
}

/// A Bézier curve as a one-piece Bézier spline over [0, 1].
pub fn bezier_curve_as_spline<Q: Point>(c: &BezierCurve<Q>) -> BezierSpline<Q> {
    BezierSpline::new(
        c.degree(),
        vec![0.0, 1.0],
        vec![c.points().to_vec()],
        vec![],
    )
    .expect("one valid piece")
}

#[derive(Debug, Clone)]
struct Event {
    s: f64,
    dir: usize,
    value: f64,
    mult: usize,
    interior: bool,
}

/// A kept or dropped sub-piece of an inner piece.
struct Sub {
    piece: usize,
    s0: f64,
    s1: f64,
    t0: f64,
    t1: f64,
    inside: bool,
    cell: Vec<usize>,
}

/// F∘K for an outer K-parameter TP B-spline F (`T` its points, homogeneous for rational) and
/// an inner spline curve K given as a Bézier spline (e.g. [`BSplineCurve::to_bezier`]) whose
/// points' first K Euclidean coordinates are outer parameters. Returns one composed spline per
/// connected part of the curve inside the domain (always exactly one without `clip`). See the
/// module doc for the rules; errors name the problem (leaving the domain, degree too large,
/// rational inner curve with a Euclidean outer spline, …).
pub fn compose_spline_curve<T: MaybeHom, Q: MaybeHom>(
    outer: &BSplineTensor<T>,
    inner: &BezierSpline<Q>,
    opts: &SplineComposeOptions,
) -> Result<Vec<ComposedSpline<T>>> {
    OuterSpline::new(outer)?.compose_curve(inner, opts)
}

/// The outer spline of a composition with its Bézier cells extracted once (Theorem 6
/// composes cell by cell). Extraction costs about as much as composing a few pieces, so a
/// caller composing many inner curves or surfaces with one outer spline (a drag in an
/// editor, a family of curves) builds this once; [`compose_spline_curve`] and
/// [`compose_tensor_spline`] build it on every call.
#[derive(Debug, Clone)]
pub struct OuterSpline<T> {
    degrees: Vec<usize>,
    domain: Vec<(f64, f64)>,
    /// The cell grid (breaks, continuity); its point lists moved into `nets`.
    cells: BezierCells<T>,
    nets: Vec<TensorNet<T>>,
}

impl<T: MaybeHom> OuterSpline<T> {
    /// Extracts the Bézier cells of `outer` ([`BSplineTensor::to_bezier_cells`]).
    pub fn new(outer: &BSplineTensor<T>) -> Result<Self> {
        let mut cells = outer.to_bezier_cells();
        let nets = std::mem::take(&mut cells.cells)
            .into_iter()
            .map(|c| TensorNet::new(cells.degrees.clone(), c))
            .collect::<Result<_>>()?;
        Ok(OuterSpline {
            degrees: outer.degrees().to_vec(),
            domain: outer.domain(),
            cells,
            nets,
        })
    }

    /// The distinct knots per direction (the cell boundaries).
    pub fn breaks(&self) -> &[Vec<f64>] {
        &self.cells.breaks
    }

    /// The Bézier patch of each cell, row-major over the cell index (last direction fastest),
    /// as in [`BezierCells::cells`].
    pub fn nets(&self) -> &[TensorNet<T>] {
        &self.nets
    }

    /// [`compose_spline_curve`] with this outer spline.
    pub fn compose_curve<Q: MaybeHom>(
        &self,
        inner: &BezierSpline<Q>,
        opts: &SplineComposeOptions,
    ) -> Result<Vec<ComposedSpline<T>>> {
        compose_curve_cells(self, inner, opts)
    }

    /// [`compose_tensor_spline`] with this outer spline.
    pub fn compose_tensor<Q: MaybeHom>(
        &self,
        inner: &BSplineTensor<Q>,
        opts: &SplineComposeOptions,
    ) -> Result<ComposedTensor<T>> {
        compose_tensor_cells(self, inner, opts)
    }
}

fn compose_curve_cells<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    inner: &BezierSpline<Q>,
    opts: &SplineComposeOptions,
) -> Result<Vec<ComposedSpline<T>>> {
    let k = outer.degrees.len();
    if Q::euclid_dim() < k {
        return Err(Error::Shape(format!(
            "the inner curve's points have {} coordinates, the outer spline has {k} parameters",
            Q::euclid_dim()
        )));
    }
    if Q::HOMOGENEOUS && !T::HOMOGENEOUS {
        return Err(Error::Invalid(
            "a rational inner curve needs the outer spline in homogeneous form".into(),
        ));
    }
    let dsum: usize = outer.degrees.iter().sum();
    let deg = inner.degree() * dsum;
    check_degree("composed degree", deg)?;
    if deg == 0 {
        return Err(Error::Invalid(
            "the composed curve would have degree 0 (constant inner curve)".into(),
        ));
    }
    let split = split_at_crossings(outer, inner, opts.clip)?;
    let subs = &split.subs;
    let mut composed = subs
        .iter()
        .map(|sb| {
            sb.inside
                .then(|| compose_sub(outer, inner, sb, opts.method))
                .transpose()
        })
        .collect::<Result<Vec<_>>>()?;
    let mut parts = Vec::new();
    for (start, end) in kept_runs(subs) {
        let joints: Vec<Breakpoint> = (start..end)
            .map(|q| joint(outer, inner, &split, q, deg))
            .collect();
        let breaks = std::iter::once(subs[start].t0)
            .chain(subs[start..=end].iter().map(|sb| sb.t1))
            .collect();
        let pieces = composed[start..=end]
            .iter_mut()
            .map(|c| c.take().unwrap_or_default())
            .collect();
        let guaranteed = joints.iter().map(|j| j.guaranteed).collect();
        let cells_of = subs[start..=end].iter().map(|sb| sb.cell.clone()).collect();
        parts.push(assemble(
            deg, breaks, pieces, guaranteed, joints, cells_of, opts.tol,
        )?);
    }
    if parts.is_empty() {
        return Err(Error::OutOfDomain(
            "the inner curve lies entirely outside the outer domain".into(),
        ));
    }
    Ok(parts)
}

/// Parameters closer than this (in a piece's local parameter) are one split point.
const MERGE: f64 = 1e-12;

/// The inner curve cut wherever it crosses an outer knot line or the domain boundary, so
/// that every sub-piece lies in one outer cell (Theorem 6).
struct Split {
    /// The sub-pieces in order, over all inner pieces.
    subs: Vec<Sub>,
    /// `events_at[i]`: the crossings at the joint of `subs[i]` and `subs[i + 1]` inside one
    /// inner piece (empty where the joint is an inner knot: see `end_events`).
    events_at: Vec<Vec<Event>>,
    /// Per inner piece: the crossings at its start (s = 0) and at its end (s = 1).
    end_events: Vec<(Vec<Event>, Vec<Event>)>,
}

/// The crossings of one inner piece (Bézier points `pts`, local parameter s ∈ [0, 1]) with
/// every knot line u_d = ξ of `breaks` (the domain ends included): the roots of the
/// Bernstein polynomial U_d(s) − ξ W(s), with their multiplicities, sorted by s.
fn crossings_of_piece<Q: MaybeHom>(pts: &[Q], breaks: &[Vec<f64>]) -> Result<Vec<Event>> {
    let mut ev: Vec<Event> = Vec::new();
    for (d, b) in breaks.iter().enumerate() {
        let (lo, hi) = pts
            .iter()
            .map(|p| p.euclid_coord(d))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            });
        let slack = 1e-12 * (b[b.len() - 1] - b[0]);
        for (bi, &xi) in b.iter().enumerate() {
            if xi < lo - slack || xi > hi + slack {
                continue;
            }
            let coeffs: Vec<f64> = pts
                .iter()
                .map(|p| p.hom_coord(d) - xi * p.weight())
                .collect();
            match roots_in(&coeffs, 0.0, 1.0) {
                Ok(rs) => ev.extend(rs.into_iter().map(|r| Event {
                    s: r.t,
                    dir: d,
                    value: xi,
                    mult: r.multiplicity,
                    interior: bi > 0 && bi + 1 < b.len(),
                })),
                // The piece runs along the line u_d = ξ: no split needed.
                Err(Error::Degenerate(_)) => {}
                Err(e) => return Err(e),
            }
        }
    }
    ev.sort_by(|a, b| a.s.total_cmp(&b.s));
    Ok(ev)
}

/// Step 1: the inner curve cut at its crossings ([`Split`]), each sub-piece located in its
/// outer cell and marked inside or outside the domain. Outside without `clip` is an error
/// naming the parameter interval and the coordinate.
fn split_at_crossings<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    inner: &BezierSpline<Q>,
    clip: bool,
) -> Result<Split> {
    let k = outer.degrees.len();
    let (cells, dom) = (&outer.cells, &outer.domain);
    let mut split = Split {
        subs: Vec::new(),
        events_at: Vec::new(),
        end_events: Vec::new(),
    };
    for (j, pts) in inner.pieces().iter().enumerate() {
        let (mut at0, mut at1) = (Vec::new(), Vec::new());
        let mut splits: Vec<(f64, Vec<Event>)> = Vec::new();
        for e in crossings_of_piece(pts, &cells.breaks)? {
            if e.s <= MERGE {
                at0.push(e);
            } else if e.s >= 1.0 - MERGE {
                at1.push(e);
            } else {
                match splits.last_mut() {
                    Some((s, v)) if e.s - *s <= MERGE => v.push(e),
                    _ => splits.push((e.s, vec![e])),
                }
            }
        }
        split.end_events.push((at0, at1));
        let (x0, x1) = (inner.breaks()[j], inner.breaks()[j + 1]);
        let curve = BezierCurve::from_points_unchecked(pts.clone());
        let mut bounds = vec![0.0];
        bounds.extend(splits.iter().map(|(s, _)| *s));
        bounds.push(1.0);
        for w in bounds.windows(2) {
            let m = 0.5 * (w[0] + w[1]);
            let p = curve.eval(m);
            let x: Vec<f64> = (0..k).map(|d| p.euclid_coord(d)).collect();
            let mut inside = true;
            for d in 0..k {
                let (a, b) = dom[d];
                let slack = 1e-12 * (b - a);
                if x[d] < a - slack || x[d] > b + slack {
                    if !clip {
                        let (ta, tb) = (x0 + (x1 - x0) * w[0], x0 + (x1 - x0) * w[1]);
                        return Err(Error::OutOfDomain(format!(
                            "the inner curve leaves the outer domain for t in ({ta}, {tb}): \
                             at t = {} its coordinate {d} is {}, outside [{a}, {b}] \
                             (use the clip option to cut it at the boundary)",
                            x0 + (x1 - x0) * m,
                            x[d]
                        )));
                    }
                    inside = false;
                }
            }
            split.subs.push(Sub {
                piece: j,
                s0: w[0],
                s1: w[1],
                t0: x0 + (x1 - x0) * w[0],
                t1: x0 + (x1 - x0) * w[1],
                inside,
                cell: cells.locate(&x),
            });
        }
        split.events_at.extend(splits.into_iter().map(|(_, v)| v));
        // The joint to the next piece: its crossings are in `end_events`.
        split.events_at.push(Vec::new());
    }
    Ok(split)
}

/// Step 2: one sub-piece composed with the patch of its cell (Theorem 1/3 after the affine
/// change to the cell's local coordinates).
fn compose_sub<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    inner: &BezierSpline<Q>,
    sb: &Sub,
    method: Method,
) -> Result<Vec<T>> {
    let cells = &outer.cells;
    let seg =
        BezierCurve::from_points_unchecked(inner.pieces()[sb.piece].clone()).segment(sb.s0, sb.s1);
    let net = &outer.nets[cells.index(&sb.cell)];
    let coords: Vec<Vec<f64>> = (0..outer.degrees.len())
        .map(|d| {
            let b = &cells.breaks[d];
            let (lo, hi) = (b[sb.cell[d]], b[sb.cell[d] + 1]);
            seg.points()
                .iter()
                .map(|p| (p.euclid_coord(d) - lo) / (hi - lo))
                .collect()
        })
        .collect();
    let weights = Q::HOMOGENEOUS.then(|| seg.points().iter().map(|p| p.weight()).collect());
    let map = InnerMap::new(vec![inner.degree()], coords, weights)?;
    let res = match method {
        Method::Product => product_net(net, &map)?,
        Method::Direct => direct_net(net, &map)?,
    };
    Ok(res.into_points())
}

/// The runs of consecutive sub-pieces inside the domain, as (first, last) indices: the
/// connected parts of the result.
fn kept_runs(subs: &[Sub]) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut i = 0;
    while i < subs.len() {
        if !subs[i].inside {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < subs.len() && subs[i + 1].inside {
            i += 1;
        }
        runs.push((start, i));
        i += 1;
    }
    runs
}

/// Step 3: the joint of `subs[q]` and `subs[q + 1]` with its guaranteed continuity by the
/// rules of the module doc (the attained continuity is filled in by [`assemble`]).
fn joint<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    inner: &BezierSpline<Q>,
    split: &Split,
    q: usize,
    deg: usize,
) -> Breakpoint {
    let cells = &outer.cells;
    let (a, b) = (&split.subs[q], &split.subs[q + 1]);
    let (inner_c, evs): (Option<usize>, Vec<Event>) = if a.piece != b.piece {
        let mut v = split.end_events[a.piece].1.clone();
        v.extend(split.end_events[b.piece].0.clone());
        (Some(inner.continuity()[a.piece]), v)
    } else {
        (None, split.events_at[q].clone())
    };
    let mut crossings: Vec<Crossing> = Vec::new();
    for e in evs.iter().filter(|e| e.interior) {
        let bi = cells.breaks[e.dir].iter().position(|&x| x == e.value);
        let bcont = bi.map_or(0, |bi| cells.continuity[e.dir][bi - 1]);
        // Same direction and knot seen from both sides of an inner knot: keep the smaller
        // root multiplicity (conservative).
        if let Some(c) = crossings
            .iter_mut()
            .find(|c| c.direction == e.dir && c.knot == e.value)
        {
            c.root_multiplicity = c.root_multiplicity.min(e.mult);
        } else {
            crossings.push(Crossing {
                direction: e.dir,
                knot: e.value,
                root_multiplicity: e.mult,
                outer_continuity: bcont,
            });
        }
    }
    // Only the knot lines between the two cells are crossed.
    crossings.retain(|c| a.cell[c.direction] != b.cell[c.direction]);
    let mut e = inner_c.unwrap_or(deg);
    if a.cell != b.cell {
        for c in &crossings {
            let kb = c.root_multiplicity * (c.outer_continuity + 1);
            e = e.min(kb.saturating_sub(1));
        }
        if crossings.is_empty() {
            // Cells differ without a detected crossing (rounding at a corner): be safe.
            e = e.min(
                cells
                    .continuity
                    .iter()
                    .flatten()
                    .copied()
                    .min()
                    .unwrap_or(0),
            );
        }
    }
    let pt = BezierCurve::from_points_unchecked(inner.pieces()[a.piece].clone()).eval(a.s1);
    Breakpoint {
        t: a.t1,
        continuity: 0,
        guaranteed: e.min(deg),
        multiplicity: 0,
        inner_continuity: inner_c,
        crossings,
        param: (0..outer.degrees.len())
            .map(|d| pt.euclid_coord(d))
            .collect(),
    }
}

/// Reassembles composed pieces: B-spline with multiplicities deg − guaranteed, then knot
/// removal to `tol` (relative).
fn assemble<T: Point>(
    deg: usize,
    breaks: Vec<f64>,
    pieces: Vec<Vec<T>>,
    guaranteed: Vec<usize>,
    mut joints: Vec<Breakpoint>,
    cells: Vec<Vec<usize>>,
    tol: f64,
) -> Result<ComposedSpline<T>> {
    let mut bz = BezierSpline::new(deg, breaks, pieces, guaranteed.clone())?;
    let scale = bz.scale();
    // Per joint, from one difference table: the self-check of the guaranteed order (in the
    // shorter piece's units) and the continuity the pieces actually have (blossom join
    // defects ≤ tol·max|b| in the longer piece's units, the stable form of the knot-removal
    // test), never below the guaranteed one.
    let mut max_defect: f64 = 0.0;
    let mut attained = Vec::with_capacity(guaranteed.len());
    for (q, &e) in guaranteed.iter().enumerate() {
        let (a, check) = bz.joint_check(q + 1, e.min(deg), tol * scale);
        max_defect = max_defect.max(check / scale);
        attained.push(a);
    }
    bz.set_continuity(attained.clone())?;
    let spline = bz.to_bspline_tol(f64::INFINITY)?;
    bz.set_continuity(guaranteed)?;
    for (q, jt) in joints.iter_mut().enumerate() {
        jt.continuity = attained[q];
        jt.multiplicity = deg - attained[q];
    }
    joints.retain(|j| j.multiplicity > 0);
    Ok(ComposedSpline {
        spline,
        pieces: bz,
        breakpoints: joints,
        cells,
        max_join_defect: max_defect,
    })
}

/// [`compose_spline_curve`] with the inner curve as a B-spline (Bézier extraction first).
pub fn compose_bspline_curve<T: MaybeHom, Q: MaybeHom>(
    outer: &BSplineTensor<T>,
    inner: &BSplineCurve<Q>,
    opts: &SplineComposeOptions,
) -> Result<Vec<ComposedSpline<T>>> {
    compose_spline_curve(outer, &inner.to_bezier(), opts)
}

/// The continuity bookkeeping of one interior knot line of a composed TP spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnotLine {
    /// The inner parameter value.
    pub t: f64,
    /// The continuity attained across the line (degree − multiplicity).
    pub continuity: usize,
    /// The continuity guaranteed (min(a, b) where the line's image runs along an outer
    /// knot line, a otherwise).
    pub guaranteed: usize,
    /// The knot's multiplicity in the result.
    pub multiplicity: usize,
}

/// A composed tensor-product spline (inner surface, volume, …).
#[derive(Debug, Clone, PartialEq)]
pub struct ComposedTensor<T> {
    /// The minimal TP B-spline, degree D·(N_1, …, N_J).
    pub spline: BSplineTensor<T>,
    /// Per inner direction, the interior knot lines that remain (multiplicity ≥ 1).
    pub knot_lines: Vec<Vec<KnotLine>>,
    /// Per inner cell (row-major), the outer cell it lies in.
    pub cells: Vec<Vec<usize>>,
}

/// F∘K for an outer K-parameter TP B-spline F and an inner J-parameter TP B-spline K (the
/// first K Euclidean coordinates of its points are outer parameters): each inner Bézier cell
/// is composed with the outer Bézier patch containing it (Theorem 5 per cell; Theorem 2/4 for
/// a surface into a volume), and the cells are reassembled into a TP B-spline of degree
/// D·(N_1, …, N_J), then minimised by knot removal (`opts.tol`).
///
/// Supported: every inner cell's control net lies in one closed outer cell (always true for
/// an outer Bézier net) and in the outer domain. Refused, with an error naming the inner cell
/// and the outer knot line: a cell whose control net straddles a knot line (its image would
/// have to be split along a curve, which a TP spline cannot represent; insert inner knots
/// where the crossing is a parameter line) or leaves the domain (`opts.clip` is not
/// available for surfaces). The test is on the control net (convex hull), so it is
/// conservative: a cell whose net straddles a line its surface does not cross is refused too
/// (refine the inner spline).
pub fn compose_tensor_spline<T: MaybeHom, Q: MaybeHom>(
    outer: &BSplineTensor<T>,
    inner: &BSplineTensor<Q>,
    opts: &SplineComposeOptions,
) -> Result<ComposedTensor<T>> {
    OuterSpline::new(outer)?.compose_tensor(inner, opts)
}

/// [`compose_tensor_spline`] on prepared outer cells, in its steps: the shapes and the
/// composed degree; every inner Bézier cell located in one outer cell and composed with that
/// cell's net ([`locate_inner_cell`], [`compose_located_cell`]); the continuity guaranteed
/// across each inner knot line ([`guaranteed_continuity`]); the cells reassembled into a
/// B-spline and its knots removed where the composition is smoother
/// ([`minimise_knot_lines`]).
fn compose_tensor_cells<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    inner: &BSplineTensor<Q>,
    opts: &SplineComposeOptions,
) -> Result<ComposedTensor<T>> {
    let k = outer.degrees.len();
    if Q::euclid_dim() < k {
        return Err(Error::Shape(format!(
            "the inner points have {} coordinates, the outer spline has {k} parameters",
            Q::euclid_dim()
        )));
    }
    if Q::HOMOGENEOUS && !T::HOMOGENEOUS {
        return Err(Error::Invalid(
            "a rational inner map needs the outer spline in homogeneous form".into(),
        ));
    }
    let dsum: usize = outer.degrees.iter().sum();
    let degrees: Vec<usize> = inner.degrees().iter().map(|n| n * dsum).collect();
    for &d in &degrees {
        check_degree("composed degree", d)?;
    }
    let icells = inner.to_bezier_cells();
    let mut out_cells = Vec::with_capacity(icells.cells.len());
    let mut located = Vec::with_capacity(icells.cells.len());
    for (ci, cell) in icells.cells.iter().enumerate() {
        let oc = locate_inner_cell(outer, cell, &icells.unindex(ci))?;
        out_cells.push(compose_located_cell(
            outer,
            &oc,
            cell,
            &icells.degrees,
            opts,
        )?);
        located.push(oc);
    }
    let guaranteed = guaranteed_continuity(&icells, &located, &outer.cells);
    let composed = BezierCells {
        degrees: degrees.clone(),
        breaks: icells.breaks.clone(),
        continuity: guaranteed.clone(),
        cells: out_cells,
    };
    let spline = BSplineTensor::from_bezier_cells(&composed)?;
    let (spline, knot_lines) =
        minimise_knot_lines(spline, &icells.breaks, &degrees, &guaranteed, opts.tol)?;
    Ok(ComposedTensor {
        spline,
        knot_lines,
        cells: located,
    })
}

/// The outer cell (per-direction indices) holding the control net of the inner cell `idx`.
/// Refused when the net leaves the outer domain, or straddles an outer knot line (a TP cell
/// cannot be split along a general curve), with the inner cell and the line named.
fn locate_inner_cell<T, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    cell: &[Q],
    idx: &[usize],
) -> Result<Vec<usize>> {
    let ocells = &outer.cells;
    let mut centre = Vec::with_capacity(outer.degrees.len());
    for (d, &(a, b)) in outer.domain.iter().enumerate() {
        let xs = cell.iter().map(|p| p.euclid_coord(d));
        let lo = xs.clone().fold(f64::INFINITY, f64::min);
        let hi = xs.fold(f64::NEG_INFINITY, f64::max);
        let slack = 1e-12 * (b - a);
        if lo < a - slack || hi > b + slack {
            return Err(Error::OutOfDomain(format!(
                "inner cell {idx:?}: its control net reaches coordinate {d} = {} outside \
                 the outer domain [{a}, {b}]",
                if lo < a - slack { lo } else { hi }
            )));
        }
        let br = &ocells.breaks[d];
        if let Some(&xi) = br[1..br.len() - 1]
            .iter()
            .find(|&&xi| lo < xi - slack && hi > xi + slack)
        {
            return Err(Error::Invalid(format!(
                "inner cell {idx:?} straddles the outer knot line u_{d} = {xi} (its control \
                 net spans [{lo}, {hi}]); a tensor-product cell cannot be split along a \
                 general curve — insert inner knots so that every cell lies in one outer cell"
            )));
        }
        centre.push(0.5 * (lo + hi));
    }
    Ok(ocells.locate(&centre))
}

/// Composes the inner Bézier cell `cell` (degrees `ideg`) with the net of the outer cell `oc`
/// containing it (Theorem 5 per cell), its outer coordinates mapped to that cell's [0, 1]^K.
fn compose_located_cell<T: MaybeHom, Q: MaybeHom>(
    outer: &OuterSpline<T>,
    oc: &[usize],
    cell: &[Q],
    ideg: &[usize],
    opts: &SplineComposeOptions,
) -> Result<Vec<T>> {
    let ocells = &outer.cells;
    let net = &outer.nets[ocells.index(oc)];
    let coords: Vec<Vec<f64>> = (0..outer.degrees.len())
        .map(|d| {
            let b = &ocells.breaks[d];
            let (lo, hi) = (b[oc[d]], b[oc[d] + 1]);
            cell.iter()
                .map(|p| (p.euclid_coord(d) - lo) / (hi - lo))
                .collect()
        })
        .collect();
    let weights = Q::HOMOGENEOUS.then(|| cell.iter().map(|p| p.weight()).collect());
    let map = InnerMap::new(ideg.to_vec(), coords, weights)?;
    let res = match opts.method {
        Method::Product => product_net(net, &map)?,
        Method::Direct => direct_net(net, &map)?,
    };
    Ok(res.into_points())
}

/// The continuity guaranteed across each inner knot line: the inner spline's own, or the
/// least continuity of the outer knot lines in between where two neighbouring inner cells
/// lie in different outer cells.
fn guaranteed_continuity<Q, T>(
    icells: &BezierCells<Q>,
    located: &[Vec<usize>],
    ocells: &BezierCells<T>,
) -> Vec<Vec<usize>> {
    let ishape = icells.shape();
    let mut guaranteed = icells.continuity.clone();
    for (ci, oc) in located.iter().enumerate() {
        let idx = icells.unindex(ci);
        for d in 0..ishape.len() {
            if idx[d] + 1 >= ishape[d] {
                continue;
            }
            let mut nb = idx.clone();
            nb[d] += 1;
            let oc2 = &located[icells.index(&nb)];
            for od in 0..oc.len() {
                if oc[od] != oc2[od] {
                    let lo = oc[od].min(oc2[od]);
                    let hi = oc[od].max(oc2[od]);
                    let b = ocells.continuity[od][lo..hi]
                        .iter()
                        .copied()
                        .min()
                        .unwrap_or(0);
                    guaranteed[d][idx[d]] = guaranteed[d][idx[d]].min(b);
                }
            }
        }
    }
    guaranteed
}

/// Removes the knots of the reassembled composition (degrees `degrees`, interior knot lines
/// at `breaks`) as far as it is smoother than guaranteed, within `tol` relative to its
/// largest point, and lists the knot lines that remain with their continuity.
fn minimise_knot_lines<T: MaybeHom>(
    mut spline: BSplineTensor<T>,
    breaks: &[Vec<f64>],
    degrees: &[usize],
    guaranteed: &[Vec<usize>],
    tol: f64,
) -> Result<(BSplineTensor<T>, Vec<Vec<KnotLine>>)> {
    let scale = spline.points().iter().map(|p| p.norm()).fold(1.0, f64::max);
    let mut knot_lines = Vec::with_capacity(breaks.len());
    for (d, br) in breaks.iter().enumerate() {
        let mut lines = Vec::new();
        for (q, &x) in br[1..br.len() - 1].iter().enumerate() {
            let g = guaranteed[d][q];
            let mult = degrees[d] - g;
            let mut removed = 0;
            if mult > 0 {
                let (s2, r) = spline.remove_knot(d, x, mult, tol * scale)?;
                spline = s2;
                removed = r;
            }
            if mult > removed {
                lines.push(KnotLine {
                    t: x,
                    continuity: degrees[d] - (mult - removed),
                    guaranteed: g,
                    multiplicity: mult - removed,
                });
            }
        }
        knot_lines.push(lines);
    }
    Ok((spline, knot_lines))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A generic bicubic × biquadratic outer B-spline surface in R³ with knots
    /// u: 0.3 (C²), 0.6 (double: C¹); v: 0.5 (C¹).
    fn outer() -> BSplineTensor<DVec3> {
        let ku = vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.6, 0.6, 1.0, 1.0, 1.0, 1.0];
        let kv = vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0];
        let (nu, nv) = (7, 4);
        let pts = (0..nu * nv)
            .map(|g| {
                let (i, j) = (g / nv, g % nv);
                let z = ((g * 37 % 11) as f64 - 5.0) * 0.1 + 0.3 * (i as f64 * j as f64).sin();
                DVec3::new(i as f64 / 6.0, j as f64 / 3.0, z)
            })
            .collect();
        BSplineTensor::new(vec![3, 2], vec![ku, kv], pts).unwrap()
    }

    fn inner() -> BSplineCurve<DVec2> {
        let pts = [
            (0.05, 0.1),
            (0.4, 0.9),
            (0.5, 0.15),
            (0.8, 0.6),
            (0.95, 0.9),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        BSplineCurve::new(3, vec![0.0, 0.0, 0.0, 0.0, 0.45, 1.0, 1.0, 1.0, 1.0], pts).unwrap()
    }

    fn f_of_k(o: &BSplineTensor<DVec3>, c: &BSplineCurve<DVec2>, t: f64) -> DVec3 {
        let p = c.eval(t);
        o.eval(&[p.x, p.y]).unwrap()
    }

    /// Checks derivative agreement at every breakpoint: orders 0..=e agree to rounding and,
    /// where `generic`, order e+1 does not; multiplicity = degree − e.
    fn check_breakpoints(r: &ComposedSpline<DVec3>, generic: bool) {
        let deg = r.spline.degree();
        let bz = r.spline.to_bezier();
        for bp in &r.breakpoints {
            assert_eq!(r.spline.multiplicity(bp.t), bp.multiplicity, "{bp:?}");
            assert_eq!(bp.multiplicity, deg - bp.continuity);
            let k = bz.breaks().iter().position(|&x| x == bp.t).unwrap();
            // Derivatives of order q from a piece of length h carry rounding ~ ε·max|b|·(n/h)^q.
            let h = (bz.breaks()[k] - bz.breaks()[k - 1]).min(bz.breaks()[k + 1] - bz.breaks()[k]);
            let scale = bz.scale();
            for q in 0..=bp.continuity + 1 {
                let (a, b) = bz.one_sided_derivatives(k, q);
                let size = a.length().max(b.length()).max(1.0);
                let diff = (a - b).length();
                if q <= bp.continuity {
                    let allowed = 1e-13 * scale * (deg as f64 / h).powi(q as i32);
                    assert!(diff <= allowed, "order {q} at {bp:?}: {diff} > {allowed}");
                } else if generic {
                    assert!(
                        diff / size > 1e-6,
                        "order {q} should jump at {bp:?}: {diff}"
                    );
                }
            }
        }
    }

    #[test]
    fn one_prepared_outer_spline_serves_many_curves() {
        // Two inner curves composed with one OuterSpline, in both orders, against the
        // composition from scratch and against F(K(t)) by de Boor.
        let o = outer();
        let prepared = OuterSpline::new(&o).unwrap();
        assert_eq!(prepared.breaks()[0], vec![0.0, 0.3, 0.6, 1.0]);
        assert_eq!(prepared.nets().len(), 3 * 2);
        let c1 = inner().to_bezier();
        let c2 = BSplineCurve::new(
            2,
            vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            [(0.9, 0.05), (0.1, 0.4), (0.7, 0.95), (0.2, 0.7)]
                .map(|(x, y)| DVec2::new(x, y))
                .to_vec(),
        )
        .unwrap();
        let opts = SplineComposeOptions::default();
        for (first, second) in [(&c1, &c2.to_bezier()), (&c2.to_bezier(), &c1)] {
            let a = prepared.compose_curve(first, &opts).unwrap();
            let b = prepared.compose_curve(second, &opts).unwrap();
            assert_eq!(a, compose_spline_curve(&o, first, &opts).unwrap());
            assert_eq!(b, compose_spline_curve(&o, second, &opts).unwrap());
        }
        let r = &prepared.compose_curve(&c2.to_bezier(), &opts).unwrap()[0];
        for i in 0..=100 {
            let t = i as f64 / 100.0;
            let p = c2.eval(t);
            let d = (r.spline.eval(t) - o.eval(&[p.x, p.y]).unwrap()).length();
            assert!(d < 1e-12, "t = {t}: {d}");
        }
    }

    #[test]
    fn bspline_curve_on_bspline_surface() {
        let (o, c) = (outer(), inner());
        let parts = compose_bspline_curve(&o, &c, &SplineComposeOptions::default()).unwrap();
        assert_eq!(parts.len(), 1);
        let r = &parts[0];
        assert_eq!(r.spline.degree(), 3 * (3 + 2));
        assert!(r.max_join_defect < 1e-12, "{}", r.max_join_defect);
        // Pointwise, including right at and next to the breakpoints.
        let mut ts: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
        for bp in &r.breakpoints {
            ts.extend([bp.t, bp.t - 1e-9, bp.t + 1e-9]);
        }
        for &t in &ts {
            let d = (r.spline.eval(t) - f_of_k(&o, &c, t)).length();
            assert!(d < 1e-12, "t = {t}: {d}");
        }
        // Expected continuities: u = 0.3 → 2, u = 0.6 → 1, v = 0.5 → 1, the inner knot → 2.
        let mut seen = (false, false, false, false);
        for bp in &r.breakpoints {
            assert_eq!(bp.continuity, bp.guaranteed, "{bp:?}");
            let p = c.eval(bp.t);
            if let Some(a) = bp.inner_continuity {
                assert_eq!(a, 2);
                assert_eq!(bp.t, 0.45);
                assert_eq!(bp.continuity, 2);
                seen.3 = true;
                continue;
            }
            assert_eq!(bp.crossings.len(), 1, "{bp:?}");
            let x = bp.crossings[0];
            let coord = if x.direction == 0 { p.x } else { p.y };
            assert!((coord - x.knot).abs() < 1e-14, "{bp:?}");
            match (x.direction, x.knot) {
                (0, 0.3) => {
                    assert_eq!(bp.continuity, 2);
                    seen.0 = true
                }
                (0, 0.6) => {
                    assert_eq!(bp.continuity, 1);
                    seen.1 = true
                }
                (1, 0.5) => {
                    assert_eq!(bp.continuity, 1);
                    seen.2 = true
                }
                _ => panic!("unexpected crossing {bp:?}"),
            }
        }
        assert_eq!(seen, (true, true, true, true), "{:?}", r.breakpoints);
        check_breakpoints(r, true);
        // The direct (Corollary) path per piece agrees.
        let opts = SplineComposeOptions {
            method: Method::Direct,
            ..Default::default()
        };
        let small = BSplineCurve::new(
            1,
            vec![0.0, 0.0, 0.5, 1.0, 1.0],
            vec![
                DVec2::new(0.1, 0.2),
                DVec2::new(0.5, 0.7),
                DVec2::new(0.9, 0.3),
            ],
        )
        .unwrap();
        let a = compose_bspline_curve(&o, &small, &opts).unwrap();
        let b = compose_bspline_curve(&o, &small, &SplineComposeOptions::default()).unwrap();
        assert_eq!(a[0].spline.knots(), b[0].spline.knots());
        for (p, q) in a[0].spline.points().iter().zip(b[0].spline.points()) {
            assert!((*p - *q).length() < 1e-12);
        }
    }

    #[test]
    fn redundant_outer_knot_is_removed() {
        // Inserting a knot changes nothing; the composition must come out the same, with no
        // breakpoint at the crossing of the inserted knot line (peers would return C⁰ there).
        let (o, c) = (outer(), inner());
        let o2 = o
            .insert_knot(0, 0.8, 1)
            .unwrap()
            .insert_knot(1, 0.25, 2)
            .unwrap();
        // The first crossing of u = 0.8 leaves a piece 2.5 times shorter than its neighbour:
        // degree-15 rounding there needs a tolerance above the default to certify removal.
        let opts = SplineComposeOptions {
            tol: 1e-9,
            ..Default::default()
        };
        let r1 = &compose_bspline_curve(&o, &c, &opts).unwrap()[0];
        let r2 = &compose_bspline_curve(&o2, &c, &opts).unwrap()[0];
        assert!(r2.pieces.pieces().len() > r1.pieces.pieces().len());
        let t1: Vec<f64> = r1.breakpoints.iter().map(|b| b.t).collect();
        let t2: Vec<f64> = r2.breakpoints.iter().map(|b| b.t).collect();
        assert_eq!(t1.len(), t2.len(), "{t1:?} vs {t2:?}");
        for (a, b) in t1.iter().zip(&t2) {
            assert!((a - b).abs() < 1e-14);
        }
        assert_eq!(r1.spline.points().len(), r2.spline.points().len());
        for (p, q) in r1.spline.points().iter().zip(r2.spline.points()) {
            assert!((*p - *q).length() < 1e-9);
        }
    }

    #[test]
    fn irrational_crossing() {
        // u(t) = 1/2 + (t² − 3t + 1)/2 (Bernstein (1, 1/4, 0)), v(t) = t; the outer spline
        // has the knot u = 1/2, met at t = (3 − √5)/2.
        let ku = vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0];
        let kv = vec![0.0, 0.0, 1.0, 1.0];
        let pts: Vec<DVec3> = (0..8)
            .map(|g| DVec3::new((g / 2) as f64, (g % 2) as f64, ((g * 5 % 7) as f64).cos()))
            .collect();
        let o = BSplineTensor::new(vec![2, 1], vec![ku, kv], pts).unwrap();
        let k = BezierCurve::new(vec![
            DVec2::new(1.0, 0.0),
            DVec2::new(0.25, 0.5),
            DVec2::new(0.0, 1.0),
        ])
        .unwrap();
        let r =
            &compose_spline_curve(&o, &bezier_curve_as_spline(&k), &Default::default()).unwrap()[0];
        assert_eq!(r.breakpoints.len(), 1);
        let exact = (3.0 - 5f64.sqrt()) / 2.0;
        assert!((r.breakpoints[0].t - exact).abs() < 1e-14);
        assert_eq!(r.breakpoints[0].continuity, 1); // a simple knot of a quadratic: C¹
        check_breakpoints(r, true);
        for i in 0..=50 {
            let t = i as f64 / 50.0;
            let p = k.eval(t);
            assert!((r.spline.eval(t) - o.eval(&[p.x, p.y]).unwrap()).length() < 1e-12);
        }
    }

    #[test]
    fn corner_tangency_and_inner_knot_on_a_knot_line() {
        let o = outer();
        // Through the corner (0.3, 0.5) at t = 0.5: e = min(2, 1) = 1, two crossings.
        let line = BezierCurve::new(vec![DVec2::new(0.1, 0.2), DVec2::new(0.5, 0.8)]).unwrap();
        let r = &compose_spline_curve(&o, &bezier_curve_as_spline(&line), &Default::default())
            .unwrap()[0];
        assert_eq!(r.breakpoints.len(), 1, "{:?}", r.breakpoints);
        assert!((r.breakpoints[0].t - 0.5).abs() < 1e-14);
        assert_eq!(r.breakpoints[0].crossings.len(), 2);
        assert_eq!(r.breakpoints[0].continuity, 1);
        check_breakpoints(r, true);
        // Touching u = 0.3 from above at t = 1/2: no breakpoint at all.
        let touch = BezierCurve::new(vec![
            DVec2::new(0.55, 0.1),
            DVec2::new(0.05, 0.25),
            DVec2::new(0.55, 0.4),
        ])
        .unwrap();
        let r = &compose_spline_curve(&o, &bezier_curve_as_spline(&touch), &Default::default())
            .unwrap()[0];
        assert!(r.breakpoints.is_empty(), "{:?}", r.breakpoints);
        assert_eq!(r.spline.knots().len(), 2 * (r.spline.degree() + 1));
        for i in 0..=40 {
            let t = i as f64 / 40.0;
            let p = touch.eval(t);
            assert!((r.spline.eval(t) - o.eval(&[p.x, p.y]).unwrap()).length() < 1e-12);
        }
        // A linear inner spline whose knot lies on u = 0.6 (a C¹ knot line): e = min(a, b) = 0
        // since a = 0 here; with a C¹ inner knot... a quadratic with its knot on the line.
        let quad = BSplineCurve::new(
            2,
            vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            vec![
                DVec2::new(0.4, 0.1),
                DVec2::new(0.5, 0.2),
                DVec2::new(0.7, 0.4),
                DVec2::new(0.9, 0.45),
            ],
        )
        .unwrap();
        assert!((quad.eval(0.5).x - 0.6).abs() < 1e-15);
        let r = &compose_bspline_curve(&o, &quad, &Default::default()).unwrap()[0];
        let bp = r.breakpoints.iter().find(|b| b.t == 0.5).unwrap();
        assert_eq!(bp.inner_continuity, Some(1));
        assert_eq!(bp.crossings.len(), 1);
        assert_eq!(bp.continuity, 1); // min(a = 1, b = 1)
        check_breakpoints(r, true);
    }

    #[test]
    fn leaving_the_domain_errors_or_clips() {
        let o = outer();
        let out_and_back = BezierCurve::new(vec![
            DVec2::new(0.5, 0.2),
            DVec2::new(1.6, 0.5),
            DVec2::new(0.5, 0.8),
        ])
        .unwrap();
        let s = bezier_curve_as_spline(&out_and_back);
        let e = compose_spline_curve(&o, &s, &Default::default()).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("leaves the outer domain") && msg.contains("coordinate 0"),
            "{msg}"
        );
        assert!(!msg.contains("  "), "one sentence, single spaces: {msg}");
        let opts = SplineComposeOptions {
            clip: true,
            ..Default::default()
        };
        let parts = compose_spline_curve(&o, &s, &opts).unwrap();
        assert_eq!(parts.len(), 2);
        // u(t) = 0.5 + 1.1·2t(1−t)... = 1 at 2.2 t(1−t) = 0.5: t = (1 ∓ √(1 − 2/2.2))/2.
        let r = (1.0 - 2.0 / 2.2f64).sqrt();
        let (ta, tb) = ((1.0 - r) / 2.0, (1.0 + r) / 2.0);
        assert!((parts[0].spline.domain().1 - ta).abs() < 1e-14);
        assert!((parts[1].spline.domain().0 - tb).abs() < 1e-14);
        for (part, t) in [(&parts[0], ta), (&parts[1], tb)] {
            let p = out_and_back.eval(t);
            assert!((p.x - 1.0).abs() < 1e-13);
            assert!((part.spline.eval(t) - o.eval(&[1.0, p.y]).unwrap()).length() < 1e-12);
        }
        let far = BezierCurve::new(vec![DVec2::new(2.0, 2.0), DVec2::new(3.0, 2.0)]).unwrap();
        assert!(compose_spline_curve(&o, &bezier_curve_as_spline(&far), &opts).is_err());
    }

    #[test]
    fn rational_outer_and_inner() {
        let o = outer();
        let ws: Vec<f64> = (0..o.points().len())
            .map(|g| 0.5 + (g % 3) as f64 * 0.4)
            .collect();
        let oh = BSplineTensor::new(
            o.degrees().to_vec(),
            o.knots().to_vec(),
            crate::spline::bspline::to_homogeneous(o.points(), &ws).unwrap(),
        )
        .unwrap();
        let c = inner();
        let ch = BSplineCurve::rational(
            3,
            c.knots().to_vec(),
            c.points(),
            &[1.0, 2.0, 0.7, 1.3, 1.0],
        )
        .unwrap();
        let r = &compose_bspline_curve(&oh, &ch, &Default::default()).unwrap()[0];
        for i in 0..=100 {
            let t = i as f64 / 100.0;
            let p = ch.eval_projected(t);
            let want = oh.eval(&[p.x, p.y]).unwrap().project();
            assert!(
                (r.spline.eval(t).project() - want).length() < 1e-11,
                "t = {t}"
            );
        }
        assert!(!r.breakpoints.is_empty());
        // A rational inner curve into a Euclidean outer spline is refused.
        assert!(compose_bspline_curve(&o, &ch, &Default::default()).is_err());
    }

    /// A separable inner surface [0,1]² → [0,1]² whose cells fit the outer cells of
    /// `outer_q` (knots u = 0.3, v = 0.5).
    fn aligned_inner() -> BSplineTensor<DVec2> {
        let xs = [0.0, 0.12, 0.72, 1.0]; // joint 0.7·0.12 + 0.3·0.72 = 0.3
        let ys = [0.0, 0.2, 0.8, 1.0]; // joint 0.5
        let pts = (0..16).map(|g| DVec2::new(xs[g / 4], ys[g % 4])).collect();
        BSplineTensor::new(
            vec![2, 2],
            vec![
                vec![0.0, 0.0, 0.0, 0.3, 1.0, 1.0, 1.0],
                vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            ],
            pts,
        )
        .unwrap()
    }

    fn outer_q() -> BSplineTensor<DVec3> {
        let pts = (0..16)
            .map(|g| {
                let (i, j) = (g / 4, g % 4);
                DVec3::new(i as f64, j as f64, ((g * 7 % 5) as f64 - 2.0) * 0.3)
            })
            .collect();
        BSplineTensor::new(
            vec![2, 2],
            vec![
                vec![0.0, 0.0, 0.0, 0.3, 1.0, 1.0, 1.0],
                vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            ],
            pts,
        )
        .unwrap()
    }

    #[test]
    fn surface_into_bspline_surface_with_aligned_cells() {
        let (o, inn) = (outer_q(), aligned_inner());
        let r = compose_tensor_spline(&o, &inn, &Default::default()).unwrap();
        assert_eq!(r.spline.degrees(), &[8, 8]);
        for a in 0..=10 {
            for b in 0..=10 {
                let (s, t) = (a as f64 / 10.0, b as f64 / 10.0);
                let p = inn.eval(&[s, t]).unwrap();
                let want = o.eval(&[p.x, p.y]).unwrap();
                let got = r.spline.eval(&[s, t]).unwrap();
                assert!((got - want).length() < 1e-12, "({s}, {t})");
            }
        }
        // Across s = 0.3 and t = 0.5: e = min(a, b) = 1, multiplicity 7; measured agrees.
        for d in 0..2 {
            assert_eq!(r.knot_lines[d].len(), 1);
            let kl = r.knot_lines[d][0];
            assert_eq!((kl.continuity, kl.guaranteed, kl.multiplicity), (1, 1, 7));
            let kc = r.spline.knot_continuity(d, 1e-9).unwrap();
            assert_eq!(kc[0].measured, 1);
        }
        // Cross-boundary derivatives: order 1 agrees, order 2 jumps.
        let h = 1e-7;
        for &t in &[0.2, 0.7] {
            let left = r.spline.partial_at(&[0.3 - h, t], &[1, 0]).unwrap();
            let right = r.spline.partial_at(&[0.3 + h, t], &[1, 0]).unwrap();
            assert!((left - right).length() < 1e-4);
            let l2 = r.spline.partial_at(&[0.3 - h, t], &[2, 0]).unwrap();
            let r2 = r.spline.partial_at(&[0.3 + h, t], &[2, 0]).unwrap();
            assert!((l2 - r2).length() > 1e-3);
        }
    }

    #[test]
    fn surface_into_bezier_volume_and_refusals() {
        // Theorem 5 for surfaces: an inner B-spline surface in a Bézier volume of degree
        // (1, 2, 1): degree 4·(2, 2), continuity across the inner knot lines = the inner one.
        let vol_pts: Vec<DVec3> = (0..12)
            .map(|g| {
                let (i, j, k) = (g / 6, (g / 2) % 3, g % 2);
                DVec3::new(
                    i as f64,
                    j as f64 + 0.2 * k as f64,
                    k as f64 + 0.1 * (g % 5) as f64,
                )
            })
            .collect();
        let vol = bezier_as_bspline(&TensorNet::new(vec![1, 2, 1], vol_pts).unwrap()).unwrap();
        let base = aligned_inner();
        let inn = BSplineTensor::new(
            base.degrees().to_vec(),
            base.knots().to_vec(),
            base.points()
                .iter()
                .enumerate()
                .map(|(g, p)| DVec3::new(p.x, p.y, 0.2 + 0.05 * (g % 7) as f64))
                .collect(),
        )
        .unwrap();
        let r = compose_tensor_spline(&vol, &inn, &Default::default()).unwrap();
        assert_eq!(r.spline.degrees(), &[8, 8]);
        for a in 0..=8 {
            for b in 0..=8 {
                let x = [a as f64 / 8.0, b as f64 / 8.0];
                let p = inn.eval(&x).unwrap();
                let want = vol.eval(&[p.x, p.y, p.z]).unwrap();
                assert!((r.spline.eval(&x).unwrap() - want).length() < 1e-12);
            }
        }
        for d in 0..2 {
            assert_eq!(r.knot_lines[d][0].continuity, 1);
        }
        // A cell straddling an outer knot line, and a net outside the domain, are refused.
        let o = outer_q();
        let bad = bezier_as_bspline(
            &TensorNet::new(
                vec![1, 1],
                vec![
                    DVec2::new(0.1, 0.1),
                    DVec2::new(0.1, 0.4),
                    DVec2::new(0.6, 0.1),
                    DVec2::new(0.6, 0.4),
                ],
            )
            .unwrap(),
        )
        .unwrap();
        let e = compose_tensor_spline(&o, &bad, &Default::default()).unwrap_err();
        assert!(
            e.to_string()
                .contains("straddles the outer knot line u_0 = 0.3"),
            "{e}"
        );
        assert!(!e.to_string().contains("  "), "single spaces: {e}");
        let out = bezier_as_bspline(
            &TensorNet::new(vec![1], vec![DVec2::new(0.1, 0.1), DVec2::new(0.2, 1.5)]).unwrap(),
        )
        .unwrap();
        let e = compose_tensor_spline(&o, &out, &Default::default()).unwrap_err();
        assert!(matches!(e, Error::OutOfDomain(_)), "{e}");
    }

    #[test]
    fn short_piece_next_to_an_inner_knot() {
        // Regression (found by the property test): a crossing of v = 0.5 only 1.6e-4 before
        // an inner C² knot. The short piece's defects are tiny in its own units, but removing
        // the inner knot would move the long neighbour by ~1e-10; it must stay.
        let o = outer();
        let ys = [
            0.02,
            0.28665538869728596,
            0.5328678562870495,
            0.6792208240625786,
            0.02,
            0.02,
        ];
        let pts: Vec<DVec2> = ys.iter().map(|&y| DVec2::new(0.02, y)).collect();
        let mid = 0.3613153505939375;
        let k1 = mid / 2.0 + (1.0 - mid) / 3.0;
        let k2 = mid + (1.0 - mid) * 2.0 / 3.0;
        let kn = vec![0.0, 0.0, 0.0, 0.0, k1, k2, 1.0, 1.0, 1.0, 1.0];
        let c = BSplineCurve::new(3, kn, pts).unwrap();
        let r = &compose_bspline_curve(&o, &c, &Default::default()).unwrap()[0];
        let bp = r.breakpoints.iter().find(|b| b.t == k1).unwrap();
        assert_eq!(bp.continuity, 2);
        assert!(
            r.breakpoints
                .iter()
                .any(|b| (b.t - k1).abs() < 2e-4 && b.t != k1)
        );
        for i in 0..=300 {
            let t = i as f64 / 300.0;
            assert!(
                (r.spline.eval(t) - f_of_k(&o, &c, t)).length() < 1e-12,
                "t = {t}"
            );
        }
        check_breakpoints(r, false);
    }

    mod random {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(12))]
            #[test]
            fn random_inner_curves(
                p in 1usize..4,
                pts in proptest::collection::vec((0.02f64..0.98, 0.02f64..0.98), 6),
                mid in 0.2f64..0.8,
            ) {
                let o = outer();
                let pts: Vec<DVec2> = pts.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
                let n = pts.len();
                let mut kn = vec![0.0; p + 1];
                for i in 1..n - p {
                    kn.push(mid * i as f64 / (n - p - 1) as f64 + (1.0 - mid) * (i as f64 / (n - p) as f64));
                }
                kn.extend(vec![1.0; p + 1]);
                let c = BSplineCurve::new(p, kn, pts).unwrap();
                let r = &compose_bspline_curve(&o, &c, &Default::default()).unwrap()[0];
                prop_assert!(r.max_join_defect < 1e-10);
                for i in 0..=60 {
                    let t = i as f64 / 60.0;
                    // The composed pieces are exact; the minimal spline is within the removal
                    // tolerance (1e-10 × max|b|, times a small constant).
                    let want = f_of_k(&o, &c, t);
                    prop_assert!((r.pieces.eval(t) - want).length() < 1e-12);
                    let d = (r.spline.eval(t) - want).length();
                    prop_assert!(d < 1e-9 * r.pieces.scale(), "t = {t}: {d}, {:?}", r.breakpoints);
                }
                for bp in &r.breakpoints {
                    prop_assert!(bp.continuity >= bp.guaranteed);
                    prop_assert_eq!(r.spline.multiplicity(bp.t), bp.multiplicity);
                    for x in &bp.crossings {
                        let q = c.eval(bp.t);
                        let coord = if x.direction == 0 { q.x } else { q.y };
                        prop_assert!((coord - x.knot).abs() < 1e-13);
                    }
                }
                check_breakpoints(r, false);
            }
        }
    }
}
