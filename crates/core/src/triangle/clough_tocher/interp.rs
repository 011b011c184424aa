//! Clough–Tocher interpolants over a whole triangulation, and their fast evaluation.
//!
//! Every triangle gets the split of [`super::c1`] or [`super::c2`]; neighbours compute their
//! shared edge's data the same way, so the pieces join C¹ (resp. C²) across triangulation
//! edges. Query points are located with a uniform bucket grid over the bounding box (about
//! one cell per triangle, each cell listing the triangles whose bounding boxes meet it),
//! then evaluated by de Casteljau in the subtriangle that contains them: the value and, from
//! the last de Casteljau level, the gradient `n·Σ_m b^{n−1}_m ∇u_m`.

use super::c1::{C1Data, C1Split, EdgeDatum, EdgeRule, sub_barycentric};
use super::c2::{C2Data, C2Edge, C2Joins, C2Split, EdgeJoin};
use super::{centroid, check_triangle};
use crate::triangle::mesh::Triangulation;
use crate::triangle::scattered::{
    Jet, Source, joint_cubic_jets, joint_cubic_jets_guided, local_gradients, local_jets_up_to,
    min_energy_gradients,
};
use crate::triangle::{Domain, TrianglePatch, ordinate_count};
use crate::{Error, Result};
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// Which scheme an interpolant uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// C¹, cubic on the split, with the given edge rule.
    C1(EdgeRule),
    /// C², sextic on the split (reconstruction of Fig. 11).
    C2,
}

/// What evaluation does with a point outside the triangulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outside {
    /// Return NaN (value and gradient).
    Nan,
    /// Return [`Error::OutOfDomain`].
    Error,
}

#[derive(Debug, Clone, PartialEq)]
struct Grid {
    origin: DVec2,
    inv: DVec2,
    nx: usize,
    ny: usize,
    max: DVec2,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(points: &[DVec2], tris: &[[usize; 3]]) -> Self {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for t in tris {
            for &v in t {
                lo = lo.min(points[v]);
                hi = hi.max(points[v]);
            }
        }
        let size = (hi - lo).max(DVec2::splat(1e-300));
        // About four cells per triangle: two or three candidates per cell on average.
        let cells = (4.0 * tris.len() as f64).max(1.0);
        let aspect = size.x / size.y;
        let nx = ((cells * aspect).sqrt().ceil() as usize).clamp(1, 8192);
        let ny = ((cells / nx as f64).ceil() as usize).clamp(1, 8192);
        let inv = DVec2::new(nx as f64 / size.x, ny as f64 / size.y);
        let cell = |p: DVec2| {
            let c = ((p - lo) * inv).floor();
            (
                (c.x.max(0.0) as usize).min(nx - 1),
                (c.y.max(0.0) as usize).min(ny - 1),
            )
        };
        let mut count = vec![0u32; nx * ny + 1];
        let ranges: Vec<_> = tris
            .iter()
            .map(|t| {
                let ps = t.map(|v| points[v]);
                let (a, b) = (ps[0].min(ps[1]).min(ps[2]), ps[0].max(ps[1]).max(ps[2]));
                (cell(a), cell(b))
            })
            .collect();
        for &((x0, y0), (x1, y1)) in &ranges {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * nx + x + 1] += 1;
                }
            }
        }
        for i in 1..count.len() {
            count[i] += count[i - 1];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; *count.last().unwrap_or(&0) as usize];
        for (t, &((x0, y0), (x1, y1))) in ranges.iter().enumerate() {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * nx + x;
                    items[fill[c] as usize] = t as u32;
                    fill[c] += 1;
                }
            }
        }
        Grid {
            origin: lo,
            inv,
            nx,
            ny,
            max: hi,
            start: count,
            items,
        }
    }

    #[inline]
    fn candidates(&self, p: DVec2) -> &[u32] {
        let eps = 1e-12 * (self.max - self.origin).max_element().max(1.0);
        if !(p.x >= self.origin.x - eps
            && p.y >= self.origin.y - eps
            && p.x <= self.max.x + eps
            && p.y <= self.max.y + eps)
        {
            return &[];
        }
        let c = ((p - self.origin) * self.inv).floor();
        let x = (c.x.max(0.0) as usize).min(self.nx - 1);
        let y = (c.y.max(0.0) as usize).min(self.ny - 1);
        let k = y * self.nx + x;
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }
}

/// Per-triangle inputs kept to rebuild the construction record for the editor.
#[derive(Debug, Clone, PartialEq)]
enum TriData {
    C1([EdgeDatum; 3]),
    C2([C2Edge; 3]),
}

/// A Clough–Tocher interpolant over a triangulation.
#[derive(Debug, Clone, PartialEq)]
pub struct CloughTocher {
    scheme: Scheme,
    degree: usize,
    points: Vec<DVec2>,
    triangles: Vec<[usize; 3]>,
    jets: Vec<Jet>,
    data: Vec<TriData>,
    ords: Vec<f64>,
    /// Barycentric maps relative to the first vertex p0 (so that offset coordinates do not
    /// cancel): λ0 = 1 + a0·(p − p0), λ1 = a1·(p − p0), as (a0x, a0y, p0x, a1x, a1y, p0y).
    bary: Vec<[f64; 6]>,
    grid: Grid,
    /// Edges the C² guard joins only C¹ (see [`Self::c1_edges`]).
    c1_edges: Vec<[usize; 2]>,
    /// What the C² safeguard did (see [`Self::c2_fallback`]).
    fallback: Option<C2Fallback>,
}

/// A C² piece may stray from the C¹ interpolant this many times as far as the Taylor cubics
/// of its vertices' jets do ([`CloughTocher::c2_safeguarded`]).
pub const SAFEGUARD_FACTOR: f64 = 1.5;

/// The most rebuilds of [`CloughTocher::c2_safeguarded`].
pub const SAFEGUARD_PASSES: usize = 4;

/// What the C² safeguard ([`CloughTocher::c2_safeguarded`]) did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct C2Fallback {
    /// The vertices whose jet estimate was guided by the C¹ interpolant.
    pub guided: Vec<usize>,
    /// The triangles whose piece strayed from the C¹ interpolant with the estimated jets.
    pub triangles: Vec<usize>,
    /// The triangles still straying after the last rebuild.
    pub remaining: Vec<usize>,
    /// The rebuilds made (0 when no triangle strayed).
    pub passes: usize,
}

/// The result of [`CloughTocher::leave_one_out`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaveOneOut {
    /// The points left out and predicted by both schemes.
    pub points: usize,
    /// The root-mean-square error of C¹'s predictions (NaN with no point).
    pub c1: f64,
    /// The root-mean-square error of C²'s predictions (NaN with no point).
    pub c2: f64,
}

/// The points (i, j, k)/m, i + j + k = m, of a triangle in barycentric coordinates.
fn grid_points(m: usize) -> impl Iterator<Item = DVec3> {
    (0..=m).flat_map(move |k| {
        (0..=m - k).map(move |j| DVec3::new((m - j - k) as f64, j as f64, k as f64) / m as f64)
    })
}

/// The jets with their first derivatives replaced by `gradients`, where given.
fn with_gradients(mut jets: Vec<Jet>, gradients: Option<&[DVec2]>) -> Result<Vec<Jet>> {
    if let Some(g) = gradients {
        for (j, gr) in jets.iter_mut().zip(g) {
            let mut d = j.partials().to_vec();
            d[1] = gr.x;
            d[2] = gr.y;
            *j = Jet::new(j.order(), d)?;
        }
    }
    Ok(jets)
}

/// The C² splits of every triangle: their ordinates in order and the edges joined C¹ only.
fn build_c2(
    pts: &[DVec2],
    tris: &[[usize; 3]],
    jets: &[Jet],
    edges: &[[C2Edge; 3]],
) -> Result<(Vec<f64>, Vec<[usize; 2]>)> {
    let mut ords = Vec::with_capacity(tris.len() * 3 * 28);
    let mut c1 = Vec::new();
    for (t, (&tv, &edges)) in tris.iter().zip(edges).enumerate() {
        let split = C2Split::new(&C2Data {
            vertices: tv.map(|i| pts[i]),
            jets: tv.map(|i| jets[i].clone()),
            edges,
        })
        .map_err(|e| in_triangle(t, e))?;
        for p in split.patches() {
            ords.extend_from_slice(p.points());
        }
        for (s, join) in split.joins().iter().enumerate() {
            let (a, b) = key(tv[s], tv[(s + 1) % 3]);
            if *join == EdgeJoin::C1 {
                c1.push([a, b]);
            }
        }
    }
    c1.sort_unstable();
    c1.dedup();
    Ok((ords, c1))
}

/// Counter-clockwise triangles of a triangulation and the edge index of each (a, b) pair.
type EdgeMap = HashMap<(usize, usize), usize>;

fn oriented(tri: &Triangulation) -> (Vec<[usize; 3]>, EdgeMap) {
    let tris = tri
        .triangles()
        .iter()
        .map(|&[a, b, c]| {
            if tri.orient(a, b, c) < 0 {
                [a, c, b]
            } else {
                [a, b, c]
            }
        })
        .collect();
    let map = tri
        .edges()
        .iter()
        .enumerate()
        .map(|(i, e)| ((e.a, e.b), i))
        .collect();
    (tris, map)
}

fn key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// The third vertex of the other triangle on edge `e`, seen from triangle `t`.
fn across(tri: &Triangulation, tris: &[[usize; 3]], e: usize, t: usize) -> Option<usize> {
    let me = tri.edges()[e];
    let other = if me.left == t { me.right? } else { me.left };
    tris[other]
        .iter()
        .copied()
        .find(|&v| v != me.a && v != me.b)
}

fn other_triangle(tri: &Triangulation, e: usize, t: usize) -> Option<usize> {
    let me = tri.edges()[e];
    if me.left == t {
        me.right
    } else {
        Some(me.left)
    }
}

/// How [`CloughTocher::vertex_jets`] estimates the vertex derivatives that are not given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GradientMethod {
    /// Over the whole triangulation at once: for C¹ the minimum-energy gradients
    /// ([`min_energy_gradients`]; Nielson 1983), for C² the joint cubic jets
    /// ([`joint_cubic_jets`]).
    #[default]
    Global,
    /// Point by point: for C¹ the least-squares plane through each vertex
    /// ([`local_gradients`]), for C² the local cubic fits ([`local_jets_up_to`]).
    Local,
}

/// How [`CloughTocher::vertex_jets`] obtained the vertex data.
#[derive(Debug, Clone, PartialEq)]
pub enum VertexEstimate {
    /// C¹ with every gradient given.
    Given,
    /// C¹, minimum-energy gradients: conjugate-gradient iterations and the final relative
    /// residual.
    Global {
        /// Iterations used.
        iterations: usize,
        /// Final relative residual.
        residual: f64,
    },
    /// C¹, local least-squares planes.
    Local,
    /// C², the joint cubic estimate ([`joint_cubic_jets`]: local cubic fits coupled along the
    /// edges), with [`GradientMethod::Global`]; given gradients replace the fitted first
    /// derivatives.
    JointCubic,
    /// C², local cubic least-squares fits ([`local_jets_up_to`] of order 3), with
    /// [`GradientMethod::Local`] or where the joint system is not determined; given
    /// gradients replace the fitted first derivatives.
    LocalCubic {
        /// The points whose neighbours do not determine a cubic fit (too few of them, or
        /// too many on one line), where a quadratic or linear fit was used instead, its
        /// higher partials set to zero.
        reduced: Vec<usize>,
    },
}

impl CloughTocher {
    /// The vertex jets of a Clough–Tocher interpolant of scattered `values` (one per point of
    /// `tri`), the one home of this estimation for `blossom clough-tocher` and the editor:
    ///
    /// * C¹ (`scheme` [`Scheme::C1`]): order-1 jets (value, gradient); the gradients are
    ///   `gradients` when given, else estimated by `method`;
    /// * C²: order-3 jets, exact for cubic data where the estimate is unique. With
    ///   [`GradientMethod::Global`] the joint estimate ([`joint_cubic_jets`]), robust near the
    ///   hull; with [`GradientMethod::Local`], or where the joint system is not determined,
    ///   local cubic least-squares fits ([`local_jets_up_to`]), and where the neighbours of a
    ///   point do not determine a cubic (small or collinear point sets) a quadratic or linear
    ///   fit with zero higher partials (listed in [`VertexEstimate::LocalCubic`]). Given
    ///   `gradients` replace the fitted first derivatives.
    pub fn vertex_jets(
        tri: &Triangulation,
        values: &[f64],
        gradients: Option<&[DVec2]>,
        scheme: Scheme,
        method: GradientMethod,
    ) -> Result<(Vec<Jet>, VertexEstimate)> {
        let pts = tri.points();
        if values.len() != pts.len() {
            return Err(Error::count(
                "values (one per point)",
                pts.len(),
                values.len(),
            ));
        }
        if let Some(g) = gradients {
            if g.len() != pts.len() {
                return Err(Error::count(
                    "gradients (one per point)",
                    pts.len(),
                    g.len(),
                ));
            }
            crate::error::check_finite("gradients", g.iter().flat_map(|g| [g.x, g.y]))?;
        }
        match scheme {
            Scheme::C1(_) => {
                let (grads, how) = match (gradients, method) {
                    (Some(g), _) => (g.to_vec(), VertexEstimate::Given),
                    (None, GradientMethod::Local) => (
                        local_gradients(pts, values, &tri.adjacency())?,
                        VertexEstimate::Local,
                    ),
                    (None, GradientMethod::Global) => {
                        let edges: Vec<[usize; 2]> =
                            tri.edges().iter().map(|e| [e.a, e.b]).collect();
                        let g = min_energy_gradients(pts, values, &edges)?;
                        let how = VertexEstimate::Global {
                            iterations: g.iterations,
                            residual: g.residual,
                        };
                        (g.gradients, how)
                    }
                };
                let jets = values
                    .iter()
                    .zip(&grads)
                    .map(|(v, g)| Jet::linear(*v, *g))
                    .collect();
                Ok((jets, how))
            }
            Scheme::C2 => {
                let adj = tri.adjacency();
                let joint = match method {
                    GradientMethod::Global => joint_cubic_jets(pts, values, &adj).ok(),
                    GradientMethod::Local => None,
                };
                let (jets, how) = match joint {
                    Some(j) => (j, VertexEstimate::JointCubic),
                    None => {
                        let (jets, orders) = local_jets_up_to(pts, values, &adj, 3)?;
                        let reduced = (0..orders.len()).filter(|&v| orders[v] < 3).collect();
                        (jets, VertexEstimate::LocalCubic { reduced })
                    }
                };
                Ok((with_gradients(jets, gradients)?, how))
            }
        }
    }

    /// The interpolant of scattered `values` with the vertex data of [`Self::vertex_jets`]
    /// and the edge data of the scheme: C¹ by the edge rule (which cannot be
    /// [`EdgeRule::Data`]: there are no edge data), C² from the jets
    /// ([`Self::edge_second_from_jets`]).
    pub fn from_values(
        tri: &Triangulation,
        values: &[f64],
        gradients: Option<&[DVec2]>,
        scheme: Scheme,
        method: GradientMethod,
    ) -> Result<(Self, VertexEstimate)> {
        let (jets, how) = Self::vertex_jets(tri, values, gradients, scheme, method)?;
        let ct = match scheme {
            Scheme::C1(rule) => Self::c1(tri, &jets, rule, None)?,
            Scheme::C2 => {
                let second = Self::edge_second_from_jets(tri, &jets)?;
                let ct = Self::c2(tri, &jets, &second)?;
                if how != VertexEstimate::JointCubic {
                    ct
                } else {
                    let (c1_jets, _) = Self::vertex_jets(
                        tri,
                        values,
                        gradients,
                        Scheme::C1(EdgeRule::CentroidLinear),
                        method,
                    )?;
                    let c1 = Self::c1(tri, &c1_jets, EdgeRule::CentroidLinear, None)?;
                    Self::c2_safeguarded(tri, values, gradients, ct, &c1, C2Joins::Guarded)?
                }
            }
        };
        Ok((ct, how))
    }

    /// The leave-one-out check of the two schemes from values alone (docs/MATH.md §6.3): for
    /// up to `samples` interior points, spread over the point list, the point is left out,
    /// its neighbours up to three rings (at least 30 points where there are) are
    /// triangulated, the C¹ (centroid-linear) and C² interpolants of their values are built
    /// as [`Self::from_values`] builds them, and each predicts the value left out. Returns
    /// the root-mean-square prediction errors of both over the points where both could
    /// predict. It uses the data alone, so it tells a user which scheme their own data
    /// favour; exact for cubic data with C² where the local jets are exact.
    pub fn leave_one_out(
        tri: &Triangulation,
        values: &[f64],
        samples: usize,
    ) -> Result<LeaveOneOut> {
        let pts = tri.points();
        if values.len() != pts.len() {
            return Err(Error::count(
                "values (one per point)",
                pts.len(),
                values.len(),
            ));
        }
        let adj = tri.adjacency();
        let boundary = tri.boundary_flags();
        let interior: Vec<usize> = (0..pts.len()).filter(|&v| !boundary[v]).collect();
        let step = interior.len().div_ceil(samples.max(1)).max(1);
        let (mut n, mut s1, mut s2) = (0usize, 0.0f64, 0.0f64);
        for &i in interior.iter().step_by(step) {
            // Rings of neighbours around i, without i.
            let mut near = vec![i];
            let mut frontier = vec![i];
            for _ in 0..3 {
                let mut next = Vec::new();
                for &u in &frontier {
                    for &w in &adj[u] {
                        if !near.contains(&w) {
                            near.push(w);
                            next.push(w);
                        }
                    }
                }
                frontier = next;
                if near.len() > 30 {
                    break;
                }
            }
            let local: Vec<usize> = near[1..].to_vec();
            let Ok(sub) = Triangulation::delaunay(local.iter().map(|&v| pts[v]).collect()) else {
                continue;
            };
            let vals: Vec<f64> = local.iter().map(|&v| values[v]).collect();
            let predict = |scheme| {
                Self::from_values(&sub, &vals, None, scheme, GradientMethod::Global)
                    .ok()
                    .and_then(|(ct, _)| ct.value(pts[i]))
            };
            if let (Some(a), Some(b)) = (
                predict(Scheme::C1(EdgeRule::CentroidLinear)),
                predict(Scheme::C2),
            ) {
                n += 1;
                s1 += (a - values[i]).powi(2);
                s2 += (b - values[i]).powi(2);
            }
        }
        let rms = |s: f64| {
            if n == 0 {
                f64::NAN
            } else {
                (s / n as f64).sqrt()
            }
        };
        Ok(LeaveOneOut {
            points: n,
            c1: rms(s1),
            c2: rms(s2),
        })
    }

    /// The C² interpolant `ct` of `values` (from their joint jets, [`joint_cubic_jets`])
    /// kept near the C¹ interpolant `c1` of the same values (docs/MATH.md §6.3, "The
    /// safeguard"). A triangle *strays* when its C² piece is farther from `c1` than
    /// [`SAFEGUARD_FACTOR`] times the distance of the nearest of its vertices' Taylor cubics
    /// from `c1` (both sampled at the 28 points of the triangle's degree-6 grid): the C²
    /// construction has then amplified a disagreement of the jets beyond what the jets
    /// themselves say. The vertices of every straying triangle are then *guided*: their
    /// local fits in the joint estimate also fit `c1`, sampled at the 15 points of the
    /// degree-4 grid of each triangle around them ([`joint_cubic_jets_guided`]); the jets are
    /// estimated again and the interpolant rebuilt, at most [`SAFEGUARD_PASSES`] times.
    ///
    /// Only the vertex jets change, and they are shared by every triangle at the vertex, so
    /// the result is C² across every edge that the joins keep C² (`joins`), and C² on every
    /// split. Cubic data give exact jets, a C² piece equal to the cubic and so no straying
    /// triangle: cubic precision is kept.
    pub fn c2_safeguarded(
        tri: &Triangulation,
        values: &[f64],
        gradients: Option<&[DVec2]>,
        mut ct: CloughTocher,
        c1: &CloughTocher,
        joins: C2Joins,
    ) -> Result<Self> {
        let adj = tri.adjacency();
        let mut guided = vec![false; tri.points().len()];
        let mut stars = vec![Vec::new(); tri.points().len()];
        for (t, tv) in c1.triangles.iter().enumerate() {
            for &v in tv {
                stars[v].push(t);
            }
        }
        let mut first_failed = None;
        let mut pass = 0;
        loop {
            let failed: Vec<usize> = (0..ct.triangles.len())
                .filter(|&t| ct.strays_from(c1, t, SAFEGUARD_FACTOR))
                .collect();
            let first = first_failed.get_or_insert_with(|| failed.clone());
            if failed.is_empty() || pass == SAFEGUARD_PASSES {
                ct.fallback = Some(C2Fallback {
                    guided: (0..guided.len()).filter(|&v| guided[v]).collect(),
                    triangles: std::mem::take(first),
                    remaining: failed,
                    passes: pass,
                });
                return Ok(ct);
            }
            for &t in &failed {
                for v in ct.triangles[t] {
                    guided[v] = true;
                }
            }
            let samples = |v: usize| {
                guided[v].then(|| {
                    let mut out = Vec::with_capacity(15 * stars[v].len());
                    for &t in &stars[v] {
                        let p = c1.triangles[t].map(|i| c1.points[i]);
                        for l in grid_points(4) {
                            let x = p[0] * l.x + p[1] * l.y + p[2] * l.z;
                            out.push((x, c1.eval_in(t, l).0));
                        }
                    }
                    out
                })
            };
            let jets = joint_cubic_jets_guided(tri.points(), values, &adj, samples)?;
            let jets = with_gradients(jets, gradients)?;
            let second = Self::edge_second_from_jets(tri, &jets)?;
            ct = Self::c2_joined(tri, &jets, &second, joins)?;
            pass += 1;
        }
    }

    /// Whether the piece over triangle t strays from `c1` (see [`Self::c2_safeguarded`]).
    fn strays_from(&self, c1: &CloughTocher, t: usize, factor: f64) -> bool {
        let tv = self.triangles[t];
        let v = tv.map(|i| self.points[i]);
        let mut dev = 0.0f64;
        let mut tol = [0.0f64; 3];
        for l in grid_points(6) {
            let p = v[0] * l.x + v[1] * l.y + v[2] * l.z;
            let s1 = c1.eval_in(t, l).0;
            dev = dev.max((self.eval_in(t, l).0 - s1).abs());
            for (m, &vi) in tv.iter().enumerate() {
                tol[m] = tol[m].max((self.jets[vi].taylor(p - self.points[vi]) - s1).abs());
            }
        }
        let tol = tol[0].min(tol[1]).min(tol[2]);
        // The margin keeps rounding from calling exactly reproduced data straying.
        dev > factor * tol + 1e-12 * (1.0 + tol)
    }

    /// What the safeguard of [`Self::c2_safeguarded`] did (`None` where it did not run:
    /// C¹, and C² from given or exact jets).
    pub fn c2_fallback(&self) -> Option<&C2Fallback> {
        self.fallback.as_ref()
    }

    /// The C¹ interpolant (Fig. 9) over `tri` from vertex jets (order ≥ 1, one per point) and
    /// the edge rule; `edge_gradients` (one per edge of [`Triangulation::edges`], the
    /// gradient at the edge midpoint) is required for [`EdgeRule::Data`].
    pub fn c1(
        tri: &Triangulation,
        jets: &[Jet],
        rule: EdgeRule,
        edge_gradients: Option<&[DVec2]>,
    ) -> Result<Self> {
        let pts = tri.points();
        check_jets(pts.len(), jets, 1)?;
        let (tris, emap) = oriented(tri);
        if rule == EdgeRule::Data {
            match edge_gradients {
                None => {
                    return Err(Error::Invalid(
                        "edge rule \"data\" needs a gradient at every edge midpoint".into(),
                    ));
                }
                Some(g) if g.len() != tri.edges().len() => {
                    return Err(Error::count(
                        "edge gradients (one per edge)",
                        tri.edges().len(),
                        g.len(),
                    ));
                }
                _ => {}
            }
        }
        let mut data = Vec::with_capacity(tris.len());
        let mut ords = Vec::with_capacity(tris.len() * 30);
        for (t, &tv) in tris.iter().enumerate() {
            let v = tv.map(|i| pts[i]);
            let c = centroid(v);
            let edges = [0, 1, 2].map(|s| {
                let (a, b) = (tv[s], tv[(s + 1) % 3]);
                let e = emap[&key(a, b)];
                let (pa, pb) = (pts[a], pts[b]);
                let (ga, gb) = (jets[a].gradient(), jets[b].gradient());
                match rule {
                    EdgeRule::Data => {
                        let g = edge_gradients.map(|g| g[e]).unwrap_or_default();
                        EdgeDatum::from_gradient(pa, pb, g)
                    }
                    EdgeRule::NormalLinear => {
                        EdgeDatum::linear((pb - pa).perp().normalize_or_zero(), ga, gb)
                    }
                    EdgeRule::CentroidLinear => {
                        let dir = match other_triangle(tri, e, t) {
                            Some(u) => centroid(tris[u].map(|i| pts[i])) - c,
                            None => c - (pa + pb) * 0.5,
                        };
                        EdgeDatum::linear(dir, ga, gb)
                    }
                }
            });
            let split = C1Split::new(&C1Data {
                vertices: v,
                jets: tv.map(|i| jets[i].clone()),
                edges,
            })
            .map_err(|e| in_triangle(t, e))?;
            for p in split.patches() {
                ords.extend_from_slice(p.points());
            }
            data.push(TriData::C1(edges));
        }
        Self::finish(Scheme::C1(rule), 3, tri, tris, jets, data, ords)
    }

    /// The C² interpolant (reconstructed Fig. 11) over `tri` from vertex 3-jets (one per
    /// point) and, per edge of [`Triangulation::edges`], the second derivative across the
    /// edge at its midpoint, D_N²f(M) with N the unit normal; with the guard
    /// ([`C2Joins::Guarded`]; [`Self::c1_edges`] lists the edges it joins only C¹).
    pub fn c2(tri: &Triangulation, jets: &[Jet], edge_second: &[f64]) -> Result<Self> {
        Self::c2_joined(tri, jets, edge_second, C2Joins::Guarded)
    }

    /// [`Self::c2`] with the given joining policy.
    pub fn c2_joined(
        tri: &Triangulation,
        jets: &[Jet],
        edge_second: &[f64],
        joins: C2Joins,
    ) -> Result<Self> {
        let pts = tri.points();
        check_jets(pts.len(), jets, 3)?;
        if edge_second.len() != tri.edges().len() {
            return Err(Error::count(
                "edge second derivatives (one per edge)",
                tri.edges().len(),
                edge_second.len(),
            ));
        }
        crate::error::check_finite("edge second derivatives", edge_second.iter().copied())?;
        let (tris, emap) = oriented(tri);
        let edges: Vec<[C2Edge; 3]> = tris
            .iter()
            .enumerate()
            .map(|(t, &tv)| {
                [0, 1, 2].map(|s| {
                    let e = emap[&key(tv[s], tv[(s + 1) % 3])];
                    C2Edge {
                        second: edge_second[e],
                        neighbour: across(tri, &tris, e, t).map(|i| pts[i]),
                        joins,
                    }
                })
            })
            .collect();
        let (ords, c1_edges) = build_c2(pts, &tris, jets, &edges)?;
        let data = edges.into_iter().map(TriData::C2).collect();
        let mut ct = Self::finish(Scheme::C2, 6, tri, tris, jets, data, ords)?;
        ct.c1_edges = c1_edges;
        Ok(ct)
    }

    /// The same C² interpolant (same jets and edge data) with another joining policy, e.g.
    /// [`C2Joins::Strict`] for C² across every edge. Errors for a C¹ interpolant.
    pub fn with_c2_joins(&self, joins: C2Joins) -> Result<Self> {
        let edges: Vec<[C2Edge; 3]> = self
            .data
            .iter()
            .map(|d| match d {
                TriData::C2(edges) => Ok(edges.map(|e| C2Edge { joins, ..e })),
                TriData::C1(_) => Err(Error::Invalid(
                    "a C¹ interpolant has no C² joins to choose".into(),
                )),
            })
            .collect::<Result<_>>()?;
        let (ords, c1_edges) = build_c2(&self.points, &self.triangles, &self.jets, &edges)?;
        Ok(CloughTocher {
            data: edges.into_iter().map(TriData::C2).collect(),
            ords,
            c1_edges,
            ..self.clone()
        })
    }

    /// The edges (vertex pairs, smaller index first, sorted) that the C² guard joins only C¹;
    /// empty for a C¹ interpolant and for [`C2Joins::Strict`].
    pub fn c1_edges(&self) -> &[[usize; 2]] {
        &self.c1_edges
    }

    /// The interpolant of a test function with every datum taken exactly from it: jets
    /// (order 1 or 3), edge-midpoint gradients (C¹ with [`EdgeRule::Data`]) or second normal
    /// derivatives (C²).
    pub fn from_source(tri: &Triangulation, source: &Source, scheme: Scheme) -> Result<Self> {
        let pts = tri.points();
        match scheme {
            Scheme::C1(rule) => {
                let jets: Vec<Jet> = pts.iter().map(|p| source.jet(*p, 1)).collect();
                let eg: Vec<DVec2> = tri
                    .edges()
                    .iter()
                    .map(|e| source.gradient((pts[e.a] + pts[e.b]) * 0.5))
                    .collect();
                Self::c1(tri, &jets, rule, Some(&eg))
            }
            Scheme::C2 => {
                let jets: Vec<Jet> = pts.iter().map(|p| source.jet(*p, 3)).collect();
                let second: Vec<f64> = tri
                    .edges()
                    .iter()
                    .map(|e| {
                        let (a, b) = (pts[e.a], pts[e.b]);
                        let n = (b - a).perp().normalize();
                        source.jet((a + b) * 0.5, 2).directional(&[n, n])
                    })
                    .collect();
                Self::c2(tri, &jets, &second)
            }
        }
    }

    /// The C² edge data estimated from vertex 3-jets: D_N²f(M) as the mean of the two end
    /// vertices' cubic Taylor predictions (exact for cubics).
    pub fn edge_second_from_jets(tri: &Triangulation, jets: &[Jet]) -> Result<Vec<f64>> {
        let pts = tri.points();
        check_jets(pts.len(), jets, 2)?;
        Ok(tri
            .edges()
            .iter()
            .map(|e| {
                let (a, b) = (pts[e.a], pts[e.b]);
                let m = (a + b) * 0.5;
                let n = (b - a).perp().normalize();
                let pred = |j: &Jet, h: DVec2| {
                    // Second derivative of the Taylor polynomial at offset h: the jet's
                    // second derivative plus the third-order term's gradient·h.
                    let j3 = j.truncated(3);
                    j3.directional(&[n, n]) + j3.directional(&[n, n, h])
                };
                0.5 * (pred(&jets[e.a], m - a) + pred(&jets[e.b], m - b))
            })
            .collect())
    }

    fn finish(
        scheme: Scheme,
        degree: usize,
        tri: &Triangulation,
        tris: Vec<[usize; 3]>,
        jets: &[Jet],
        data: Vec<TriData>,
        ords: Vec<f64>,
    ) -> Result<Self> {
        let pts = tri.points();
        let bary = tris
            .iter()
            .map(|t| {
                let [p0, p1, p2] = t.map(|i| pts[i]);
                let a = (p1 - p0).perp_dot(p2 - p0);
                // λ0 = (p1 − p)×(p2 − p)/a and λ1 = (p − p0)×(p2 − p0)/a are affine in p, with
                // gradients perp(p2 − p1)/a and −perp(p2 − p0)/a (perp(v) = (−v_y, v_x)), and
                // λ0(p0) = 1, λ1(p0) = 0.
                let g0 = (p2 - p1).perp() / a;
                let g1 = -(p2 - p0).perp() / a;
                [g0.x, g0.y, p0.x, g1.x, g1.y, p0.y]
            })
            .collect();
        let grid = Grid::new(pts, &tris);
        Ok(CloughTocher {
            scheme,
            degree,
            points: pts.to_vec(),
            triangles: tris,
            jets: jets.to_vec(),
            data,
            ords,
            bary,
            grid,
            c1_edges: Vec::new(),
            fallback: None,
        })
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The polynomial degree on the subtriangles (3 or 6).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The triangles, counter-clockwise, in the triangulation's order.
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    /// The vertex jets used.
    pub fn jets(&self) -> &[Jet] {
        &self.jets
    }

    #[inline]
    fn lambda(&self, t: usize, p: DVec2) -> DVec3 {
        let b = &self.bary[t];
        let d = DVec2::new(p.x - b[2], p.y - b[5]);
        let l0 = 1.0 + (b[0] * d.x + b[1] * d.y);
        let l1 = b[3] * d.x + b[4] * d.y;
        DVec3::new(l0, l1, 1.0 - l0 - l1)
    }

    /// The triangle containing p and p's barycentric coordinates there, or `None` outside.
    pub fn locate(&self, p: DVec2) -> Option<(usize, DVec3)> {
        for &t in self.grid.candidates(p) {
            let l = self.lambda(t as usize, p);
            if l.min_element() >= -1e-12 {
                return Some((t as usize, l));
            }
        }
        None
    }

    /// Value and gradient in triangle t at macro barycentric coordinates l.
    #[inline]
    pub fn eval_in(&self, t: usize, l: DVec3) -> (f64, DVec2) {
        let (s, u) = sub_barycentric(l);
        let lin = match self.degree {
            3 => {
                let base = (3 * t + s) * 10;
                to_linear::<3, 10>(&self.ords[base..base + 10], u)
            }
            _ => {
                let base = (3 * t + s) * 28;
                to_linear::<6, 28>(&self.ords[base..base + 28], u)
            }
        };
        let value = u.x * lin[0] + u.y * lin[1] + u.z * lin[2];
        let b = &self.bary[t];
        let gl = [
            DVec2::new(b[0], b[1]),
            DVec2::new(b[3], b[4]),
            DVec2::new(-b[0] - b[3], -b[1] - b[4]),
        ];
        let o = (s + 2) % 3;
        let ga = gl[s] - gl[o];
        let gb = gl[(s + 1) % 3] - gl[o];
        let gc = gl[o] * 3.0;
        let grad = (ga * lin[0] + gb * lin[1] + gc * lin[2]) * self.degree as f64;
        (value, grad)
    }

    /// Value and gradient at p, `None` outside the triangulation.
    #[inline]
    pub fn eval(&self, p: DVec2) -> Option<(f64, DVec2)> {
        self.locate(p).map(|(t, l)| self.eval_in(t, l))
    }

    /// The value at p, `None` outside.
    pub fn value(&self, p: DVec2) -> Option<f64> {
        self.eval(p).map(|x| x.0)
    }

    /// Value and gradient at p; outside the triangulation NaN or an error, as chosen.
    pub fn eval_or(&self, p: DVec2, outside: Outside) -> Result<(f64, DVec2)> {
        match (self.eval(p), outside) {
            (Some(x), _) => Ok(x),
            (None, Outside::Nan) => Ok((f64::NAN, DVec2::splat(f64::NAN))),
            (None, Outside::Error) => Err(Error::OutOfDomain(format!(
                "the point {p} lies outside the triangulation"
            ))),
        }
    }

    /// The three subtriangle patches of triangle t, over (P_s, P_{s+1}, C), with domains.
    pub fn patches(&self, t: usize) -> Result<[TrianglePatch<f64>; 3]> {
        if t >= self.triangles.len() {
            return Err(Error::Invalid(format!(
                "triangle {t} does not exist ({} triangles)",
                self.triangles.len()
            )));
        }
        let v = self.triangles[t].map(|i| self.points[i]);
        check_triangle(v, "triangle")?;
        let c = centroid(v);
        let m = ordinate_count(self.degree);
        let mut out = Vec::with_capacity(3);
        for s in 0..3 {
            let d = Domain::new(v[s], v[(s + 1) % 3], c)?;
            let base = (3 * t + s) * m;
            out.push(TrianglePatch::with_domain(
                self.degree,
                self.ords[base..base + m].to_vec(),
                d,
            )?);
        }
        Ok([out[0].clone(), out[1].clone(), out[2].clone()])
    }

    /// The C¹ construction record of triangle t (Fig. 9 steps), for a C¹ interpolant.
    pub fn c1_split(&self, t: usize) -> Result<C1Split> {
        match self.data.get(t) {
            Some(TriData::C1(edges)) => {
                let tv = self.triangles[t];
                C1Split::new(&C1Data {
                    vertices: tv.map(|i| self.points[i]),
                    jets: tv.map(|i| self.jets[i].clone()),
                    edges: *edges,
                })
            }
            _ => Err(Error::Invalid(format!(
                "triangle {t} has no C¹ construction in this interpolant"
            ))),
        }
    }

    /// The C² construction record of triangle t (Fig. 11 steps), for a C² interpolant.
    pub fn c2_split(&self, t: usize) -> Result<C2Split> {
        match self.data.get(t) {
            Some(TriData::C2(edges)) => {
                let tv = self.triangles[t];
                C2Split::new(&C2Data {
                    vertices: tv.map(|i| self.points[i]),
                    jets: tv.map(|i| self.jets[i].clone()),
                    edges: *edges,
                })
            }
            _ => Err(Error::Invalid(format!(
                "triangle {t} has no C² construction in this interpolant"
            ))),
        }
    }

    /// The derivatives of order `order` (all ∂^{order}/∂x^a∂y^b, b = 0..=order) of the piece
    /// of triangle t at the point p (extrapolated from the subtriangle of p).
    pub fn partials_in(&self, t: usize, p: DVec2, order: usize) -> Result<Vec<f64>> {
        let patches = self.patches(t)?;
        let (s, u) = sub_barycentric(self.lambda(t, p));
        let d = patches[s].domain().copied().expect("with domain");
        let (dx, dy) = (d.direction(DVec2::X), d.direction(DVec2::Y));
        Ok((0..=order)
            .map(|b| {
                let mut dirs = vec![dx; order - b];
                dirs.extend(std::iter::repeat_n(dy, b));
                patches[s].mixed_derivative(u, &dirs)
            })
            .collect())
    }

    /// The largest jump of the derivatives of order 0..=`order` across the interior edges of
    /// the triangulation, sampled at `samples` points per edge (the ends excluded):
    /// `jumps[r]` = max over edges, points and partials of order r.
    pub fn edge_jumps(&self, order: usize, samples: usize) -> Result<Vec<f64>> {
        let mut jumps = vec![0.0f64; order + 1];
        for (_, by_order) in self.edge_jumps_by_edge(order, samples)? {
            for (j, x) in jumps.iter_mut().zip(by_order) {
                *j = j.max(x);
            }
        }
        Ok(jumps)
    }

    /// [`Self::edge_jumps`] for each interior edge (vertex pair, smaller index first), in
    /// the order of the vertex pairs.
    pub fn edge_jumps_by_edge(
        &self,
        order: usize,
        samples: usize,
    ) -> Result<Vec<([usize; 2], Vec<f64>)>> {
        let mut owner: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        for (t, tv) in self.triangles.iter().enumerate() {
            for s in 0..3 {
                owner
                    .entry(key(tv[s], tv[(s + 1) % 3]))
                    .or_default()
                    .push(t);
            }
        }
        let mut owner: Vec<_> = owner.into_iter().filter(|(_, ts)| ts.len() == 2).collect();
        owner.sort_unstable();
        let mut out = Vec::with_capacity(owner.len());
        for ((a, b), ts) in owner {
            let mut jumps = vec![0.0f64; order + 1];
            for q in 1..=samples {
                let t = q as f64 / (samples + 1) as f64;
                let p = self.points[a] * (1.0 - t) + self.points[b] * t;
                for (r, jump) in jumps.iter_mut().enumerate() {
                    let x = self.partials_in(ts[0], p, r)?;
                    let y = self.partials_in(ts[1], p, r)?;
                    for (u, v) in x.iter().zip(&y) {
                        *jump = jump.max((u - v).abs());
                    }
                }
            }
            out.push(([a, b], jumps));
        }
        Ok(out)
    }
}

/// n − 1 de Casteljau steps (Farin eq. (33)) on a degree-N net of M = (N+1)(N+2)/2 ordinates
/// in the fixed order, with sizes known at compile time: the degree-1 net
/// (b_{100}, b_{010}, b_{001}) at u.
#[inline(always)]
fn to_linear<const N: usize, const M: usize>(net: &[f64], u: DVec3) -> [f64; 3] {
    let mut b = [0.0f64; M];
    b.copy_from_slice(&net[..M]);
    let (x, y, z) = (u.x, u.y, u.z);
    let mut m = N;
    while m > 1 {
        // Row k of a degree-m net starts at k(m+1) − k(k−1)/2; the write position never
        // passes the positions still to be read.
        let mut out = 0;
        let mut s = 0;
        for k in 0..m {
            let s1 = s + (m + 1 - k);
            for j in 0..m - k {
                b[out] = b[s + j] * x + b[s + j + 1] * y + b[s1 + j] * z;
                out += 1;
            }
            s = s1;
        }
        m -= 1;
    }
    [b[0], b[1], b[2]]
}

fn check_jets(n: usize, jets: &[Jet], order: usize) -> Result<()> {
    if jets.len() != n {
        return Err(Error::count("vertex data (one per point)", n, jets.len()));
    }
    if let Some(v) = jets.iter().position(|j| j.order() < order) {
        return Err(Error::Invalid(format!(
            "point {v} has derivatives up to order {}, the scheme needs {order}",
            jets[v].order()
        )));
    }
    Ok(())
}

fn in_triangle(t: usize, e: Error) -> Error {
    match e {
        Error::Degenerate(m) => Error::Degenerate(format!("triangle {t}: {m}")),
        Error::Invalid(m) => Error::Invalid(format!("triangle {t}: {m}")),
        Error::NonFinite(m) => Error::NonFinite(format!("triangle {t}: {m}")),
        other => other,
    }
}
