//! The C¹ Clough–Tocher scheme τ_3^1 on one triangle (Farin 1980, §IV.1, Fig. 9).
//!
//! Data: (V1) the value and gradient at each vertex, and (E1) one cross-boundary derivative
//! per edge at its midpoint — here a direction d_s not parallel to edge s and the value
//! D_{d_s} f(M_s) ([`EdgeDatum`]). Three cubic patches over T_s = (P_s, P_{s+1}, C):
//!
//! 1. • (`C1Step::Vertex`): `b_{300}, b_{210}, b_{201}` at P_s (and the mirror ones at
//!    P_{s+1}) from (V1): `b_{210} = f + ∇f·(P_{s+1} − P_s)/3`, `b_{201} = f + ∇f·(C − P_s)/3`.
//!    ■ (`C1Step::Edge`): `b_{111}` of T_s from (E1): D_{d}f(M) = 3·b(M, M, d̂) is affine in
//!    b_{111} with the factor 3·2·¼·d̂_w ≠ 0 (d̂ the barycentric direction of d).
//! 2. o (`C1Step::Interior`): C¹ across the interior edge P_sC (eq. (41); P_{s−1} = 3C − P_s −
//!    P_{s+1} has barycentric coordinates (−1, −1, 3) in T_s):
//!    `3·b_{102} = b_{201} + b_{111}(T_s) + b_{111}(T_{s−1})`.
//! 3. x (`C1Step::Centroid`): C¹ at the centroid: b_{003} is the mean of the three o.
//!
//! The construction shows uniqueness; data from a cubic give the cubic (cubic precision), and
//! by Corollary 8 the result is C² at the centroid. Both are checked in the tests.
//!
//! Edge rules over a triangulation ([`EdgeRule`]): the cross-boundary derivative is a quadratic
//! along the edge whose end values come from (V1); fixing its midpoint value from both sides
//! of an edge the same way makes the join C¹. `normal-linear` takes D_n f(M) = n·(∇f_a +
//! ∇f_b)/2 (the normal derivative linear along the edge), `centroid-linear` the same for the
//! direction from this triangle's centroid to the neighbour's (on a boundary edge, from the
//! edge midpoint to the centroid) — affine invariant. Both are exact for quadratics.

use super::{SplitNet, StepOrdinate, centroid, check_triangle, jet_ordinate, ordinate_position};
use crate::triangle::scattered::Jet;
use crate::triangle::{Domain, TrianglePatch, multi_indices};
use crate::{Error, Result};
use glam::{DVec2, DVec3};

/// The steps of Fig. 9.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum C1Step {
    /// "•": ordinates from the vertex values and gradients (V1).
    Vertex,
    /// "■": the ordinate b_{111} of each subtriangle from the edge datum (E1).
    Edge,
    /// "o": the ordinates next to the centroid, from C¹ across the interior edges.
    Interior,
    /// "x": the centroid ordinate, the mean of the three "o".
    Centroid,
}

impl C1Step {
    /// All steps in order.
    pub const ALL: [C1Step; 4] = [
        C1Step::Vertex,
        C1Step::Edge,
        C1Step::Interior,
        C1Step::Centroid,
    ];
    /// The symbol of Fig. 9.
    pub fn symbol(self) -> &'static str {
        match self {
            C1Step::Vertex => "•",
            C1Step::Edge => "■",
            C1Step::Interior => "o",
            C1Step::Centroid => "x",
        }
    }
}

/// The rule giving each edge its cross-boundary datum (E1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EdgeRule {
    /// Given data: the gradient at each edge midpoint (cubic precision).
    Data,
    /// The normal derivative is linear along each edge (quadratic precision).
    NormalLinear,
    /// The derivative from this triangle's centroid towards the neighbour's is linear along
    /// the edge (on a boundary edge: from the midpoint to the centroid); affine invariant,
    /// quadratic precision.
    CentroidLinear,
}

impl EdgeRule {
    /// Parses `"data"`, `"normal-linear"`, `"centroid-linear"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "data" => Ok(EdgeRule::Data),
            "normal-linear" => Ok(EdgeRule::NormalLinear),
            "centroid-linear" => Ok(EdgeRule::CentroidLinear),
            _ => Err(Error::Invalid(format!(
                "edge rule \"{s}\" (use \"data\", \"normal-linear\" or \"centroid-linear\")"
            ))),
        }
    }
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            EdgeRule::Data => "data",
            EdgeRule::NormalLinear => "normal-linear",
            EdgeRule::CentroidLinear => "centroid-linear",
        }
    }
}

/// A cross-boundary datum: D_{direction} f at the edge midpoint equals `derivative`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeDatum {
    /// A direction not parallel to the edge.
    pub direction: DVec2,
    /// The directional derivative there.
    pub derivative: f64,
}

impl EdgeDatum {
    /// The datum of a gradient g at the midpoint of the edge from a to b: its component along
    /// the unit normal (only the cross-edge part of g is used).
    pub fn from_gradient(a: DVec2, b: DVec2, g: DVec2) -> Self {
        let n = (b - a).perp().normalize_or_zero();
        EdgeDatum {
            direction: n,
            derivative: g.dot(n),
        }
    }
    /// A rule's datum along `direction` from the end gradients: direction·(g_a + g_b)/2.
    pub fn linear(direction: DVec2, ga: DVec2, gb: DVec2) -> Self {
        EdgeDatum {
            direction,
            derivative: direction.dot((ga + gb) * 0.5),
        }
    }
}

/// The data of one C¹ Clough–Tocher triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct C1Data {
    /// The vertices P0, P1, P2, counter-clockwise.
    pub vertices: [DVec2; 3],
    /// Value and gradient at each vertex (jets of order ≥ 1; higher orders are ignored).
    pub jets: [Jet; 3],
    /// The datum of edge s (from P_s to P_{s+1}).
    pub edges: [EdgeDatum; 3],
}

/// The C¹ Clough–Tocher interpolant on one triangle with its construction record.
#[derive(Debug, Clone, PartialEq)]
pub struct C1Split {
    vertices: [DVec2; 3],
    patches: [TrianglePatch<f64>; 3],
    steps: Vec<StepOrdinate<C1Step>>,
}

impl C1Split {
    /// Runs the three steps of Fig. 9. Errors: a degenerate or clockwise triangle, a jet of
    /// order 0, an edge direction parallel to its edge, non-finite data.
    pub fn new(data: &C1Data) -> Result<Self> {
        let v = data.vertices;
        check_triangle(v, "triangle")?;
        for (m, j) in data.jets.iter().enumerate() {
            if j.order() < 1 {
                return Err(Error::Invalid(format!(
                    "vertex {m} needs a gradient (a jet of order ≥ 1)"
                )));
            }
        }
        let c = centroid(v);
        let mut net = SplitNet::new(3);
        let mut steps = Vec::new();
        let mut record = |net: &mut SplitNet, step, s: usize, ijk: [usize; 3], x: f64| {
            if !x.is_finite() {
                return Err(Error::NonFinite(format!(
                    "ordinate {ijk:?} of subtriangle {s} (check the data)"
                )));
            }
            net.put(s, ijk, x);
            steps.push(StepOrdinate {
                step,
                owners: super::owners(3, s, ijk),
                position: ordinate_position(v, 3, s, ijk),
                value: x,
            });
            Ok(())
        };
        // Step 1, •: each vertex's ordinates in the subtriangle whose first vertex it is; the
        // second vertex's b_{030}, b_{120} follow in the next subtriangle's turn, except the
        // row on the edge, which needs both ends.
        for s in 0..3 {
            let (p, q) = (v[s], v[(s + 1) % 3]);
            let (js, jq) = (&data.jets[s], &data.jets[(s + 1) % 3]);
            for ijk in [[3, 0, 0], [2, 1, 0], [2, 0, 1]] {
                record(
                    &mut net,
                    C1Step::Vertex,
                    s,
                    ijk,
                    jet_ordinate(js, q - p, c - p, 3, ijk[1], ijk[2]),
                )?;
            }
            // b_{120} of T_s from the jet at P_{s+1}.
            record(
                &mut net,
                C1Step::Vertex,
                s,
                [1, 2, 0],
                jet_ordinate(jq, p - q, c - q, 3, 1, 0),
            )?;
        }
        // ■: b_{111} of each subtriangle from its edge datum.
        for s in 0..3 {
            let e = data.edges[s];
            let d = Domain::new(v[s], v[(s + 1) % 3], c)?;
            let dir = d.direction(e.direction);
            // D_d f(M) = 3·b(M, M, d̂) = a + (3/2)·d̂_w·b_{111}.
            let coef = 1.5 * dir.z;
            if coef.abs() <= 1e-10 * dir.length() || !coef.is_finite() || !e.derivative.is_finite()
            {
                return Err(Error::Degenerate(format!(
                    "the datum direction {} of edge {s} is parallel to the edge or zero",
                    e.direction
                )));
            }
            let mut trial = net.nets[s].clone();
            trial[crate::triangle::index(3, 1, 1)] = 0.0;
            let patch = TrianglePatch::from_points_unchecked(3, trial, None);
            let m = DVec3::new(0.5, 0.5, 0.0);
            let base = patch.mixed_derivative(m, &[dir]);
            record(
                &mut net,
                C1Step::Edge,
                s,
                [1, 1, 1],
                (e.derivative - base) / coef,
            )?;
        }
        // Step 2, o: 3·b_{102}(T_s) = b_{201}(T_s) + b_{111}(T_s) + b_{111}(T_{s−1}).
        for s in 0..3 {
            let x =
                (net.get(s, [2, 0, 1]) + net.get(s, [1, 1, 1]) + net.get((s + 2) % 3, [1, 1, 1]))
                    / 3.0;
            record(&mut net, C1Step::Interior, s, [1, 0, 2], x)?;
        }
        // Step 3, x: the mean of the three o.
        let x = (0..3).map(|s| net.get(s, [1, 0, 2])).sum::<f64>() / 3.0;
        record(&mut net, C1Step::Centroid, 0, [0, 0, 3], x)?;
        debug_assert!(net.set.iter().all(|s| s.iter().all(|&b| b)));
        let patches = [0, 1, 2].map(|s| {
            let d = Domain::new(v[s], v[(s + 1) % 3], c).expect("checked non-degenerate");
            TrianglePatch::from_points_unchecked(3, net.nets[s].clone(), Some(d))
        });
        Ok(C1Split {
            vertices: v,
            patches,
            steps,
        })
    }

    /// The vertices P0, P1, P2.
    pub fn vertices(&self) -> [DVec2; 3] {
        self.vertices
    }

    /// The centroid C.
    pub fn centroid(&self) -> DVec2 {
        centroid(self.vertices)
    }

    /// The cubic patches over (P_s, P_{s+1}, C), with their domains.
    pub fn patches(&self) -> &[TrianglePatch<f64>; 3] {
        &self.patches
    }

    /// Every distinct ordinate once, in construction order, with the step that set it.
    pub fn construction(&self) -> &[StepOrdinate<C1Step>] {
        &self.steps
    }

    /// The ordinates set by one step.
    pub fn step(&self, step: C1Step) -> impl Iterator<Item = &StepOrdinate<C1Step>> {
        self.steps.iter().filter(move |o| o.step == step)
    }

    /// The subtriangle containing p and p's barycentric coordinates there (p outside T is
    /// extrapolated from the nearest sector).
    pub fn sub_barycentric(&self, p: DVec2) -> (usize, DVec3) {
        let d = Domain::new(self.vertices[0], self.vertices[1], self.vertices[2])
            .expect("checked non-degenerate");
        sub_barycentric(d.barycentric(p))
    }

    /// The interpolant's value at p.
    pub fn value(&self, p: DVec2) -> f64 {
        let (s, u) = self.sub_barycentric(p);
        self.patches[s].eval(u)
    }

    /// The interpolant's gradient at p (from the subtriangle containing p).
    pub fn gradient(&self, p: DVec2) -> DVec2 {
        let (s, u) = self.sub_barycentric(p);
        let g = self.patches[s].gradient(u).expect("patches have domains");
        DVec2::new(g[0], g[1])
    }

    /// All multi-indices of the degree-3 subtriangle nets (for display).
    pub fn multi_indices() -> Vec<[usize; 3]> {
        multi_indices(3)
    }
}

/// From macro barycentric coordinates λ to (subtriangle s, coordinates in (P_s, P_{s+1}, C)):
/// s is the subtriangle whose opposite macro vertex P_{s+2} has the smallest λ, and then
/// (λ_s − λ_{s+2}, λ_{s+1} − λ_{s+2}, 3λ_{s+2}).
#[inline]
pub fn sub_barycentric(l: DVec3) -> (usize, DVec3) {
    let la = [l.x, l.y, l.z];
    let m = if la[0] <= la[1] && la[0] <= la[2] {
        0
    } else if la[1] <= la[2] {
        1
    } else {
        2
    };
    let s = (m + 1) % 3;
    (
        s,
        DVec3::new(la[s] - la[m], la[(s + 1) % 3] - la[m], 3.0 * la[m]),
    )
}
