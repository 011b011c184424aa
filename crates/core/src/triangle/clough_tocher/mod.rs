//! Clough–Tocher interpolation on the centroid split, C¹ (τ_3^1) and C² (τ_6^2), over whole
//! triangulations (Farin 1980, §IV; Figs. 9–11, Theorems 9–10, Corollary 8).
//!
//! Every triangle T = (P0, P1, P2) (counter-clockwise) is split at its centroid C into the
//! three subtriangles `T_s = (P_s, P_{s+1}, C)`, s = 0, 1, 2 (indices mod 3); subtriangle s
//! holds the edge s from P_s to P_{s+1}. On each subtriangle the interpolant is a Bézier
//! polynomial of degree n (3 or 6) in the fixed ordinate order of docs/FORMATS.md §3.2 (b_{i,j,k}: i
//! for P_s, j for P_{s+1}, k for C). An ordinate on the interior edge P_{s+1}C is shared:
//! `b_{0,j,k}` of T_s is `b_{j,0,k}` of T_{s+1}; the centroid `b_{0,0,n}` belongs to all three.
//!
//! * [`c1`]: the C¹ scheme (Fig. 9, steps •, ■, o, x), three edge rules ([`c1::EdgeRule`]).
//! * [`c2`]: a reconstruction of the C² scheme (Fig. 11), see its module documentation.
//! * [`interp`]: both over a triangulation, with a bucket-grid point locator.
//!
//! Vertex data are [`Jet`]s; an ordinate within distance r of a vertex is read off the jet
//! there by the blossom: with e₂, e₃ the vectors from the vertex to the other two vertices,
//! `b_{n−j−k,j,k} = Σ_{a≤j, b≤k} C(j,a) C(k,b) (n−a−b)!/n! · D^a_{e₂} D^b_{e₃} f` ([`jet_ordinate`]).

pub mod c1;
pub mod c2;
pub mod interp;

pub use c1::{C1Data, C1Split, C1Step};
pub use c2::{C2Data, C2Joins, C2Split, C2Step, EdgeJoin};
pub use interp::{
    C2Fallback, CloughTocher, GradientMethod, LeaveOneOut, Outside, SAFEGUARD_FACTOR,
    SAFEGUARD_PASSES, Scheme, VertexEstimate,
};

use super::scattered::Jet;
use crate::bernstein::binomial;
use crate::curve::falling_factorial;
use crate::{Error, Result};
use glam::DVec2;

/// The Bézier ordinate `b_{n−j−k, j, k}` of the polynomial whose jet at the first vertex is
/// `jet`, over a triangle whose other two vertices lie at `e2`, `e3` from it (needs j + k ≤
/// the jet's order to be exact; higher derivatives count as 0).
pub fn jet_ordinate(jet: &Jet, e2: DVec2, e3: DVec2, n: usize, j: usize, k: usize) -> f64 {
    let mut s = 0.0;
    for a in 0..=j {
        for b in 0..=k {
            let mut dirs = vec![e2; a];
            dirs.extend(std::iter::repeat_n(e3, b));
            let w = binomial(j, a) * binomial(k, b) / falling_factorial(n, a + b);
            s += w * jet.directional(&dirs);
        }
    }
    s
}

/// The centroid (P0 + P1 + P2)/3.
pub fn centroid(v: [DVec2; 3]) -> DVec2 {
    (v[0] + v[1] + v[2]) / 3.0
}

/// Checks that the triangle is counter-clockwise and not degenerate.
pub(crate) fn check_triangle(v: [DVec2; 3], what: &str) -> Result<()> {
    crate::error::check_finite(what, v.iter().flat_map(|p| [p.x, p.y]))?;
    let a = (v[1] - v[0]).perp_dot(v[2] - v[0]);
    let scale = (v[1] - v[0]).length() * (v[2] - v[0]).length();
    if a <= 1e-14 * scale || !a.is_finite() {
        return Err(Error::Degenerate(format!(
            "{what} {v:?} is degenerate or clockwise (signed doubled area {a})"
        )));
    }
    Ok(())
}

/// The owners of an ordinate of the split: every (subtriangle, multi-index) naming it.
pub fn owners(n: usize, s: usize, ijk: [usize; 3]) -> Vec<(usize, [usize; 3])> {
    let [i, j, k] = ijk;
    if k == n {
        return vec![(0, [0, 0, n]), (1, [0, 0, n]), (2, [0, 0, n])];
    }
    let mut v = vec![(s, ijk)];
    if i == 0 {
        v.push(((s + 1) % 3, [j, 0, k]));
    } else if j == 0 {
        v.push(((s + 2) % 3, [0, i, k]));
    }
    v.sort();
    v
}

/// Where the ordinate `b_{ijk}` of subtriangle s sits: (i·P_s + j·P_{s+1} + k·C)/n.
pub fn ordinate_position(v: [DVec2; 3], n: usize, s: usize, ijk: [usize; 3]) -> DVec2 {
    let c = centroid(v);
    (v[s] * ijk[0] as f64 + v[(s + 1) % 3] * ijk[1] as f64 + c * ijk[2] as f64) / n as f64
}

/// The three subtriangle nets of a split of degree n, kept consistent on shared ordinates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SplitNet {
    pub n: usize,
    pub nets: [Vec<f64>; 3],
    pub set: [Vec<bool>; 3],
}

impl SplitNet {
    pub fn new(n: usize) -> Self {
        let m = super::ordinate_count(n);
        SplitNet {
            n,
            nets: [vec![0.0; m], vec![0.0; m], vec![0.0; m]],
            set: [vec![false; m], vec![false; m], vec![false; m]],
        }
    }
    pub fn get(&self, s: usize, ijk: [usize; 3]) -> f64 {
        self.nets[s][super::index(self.n, ijk[1], ijk[2])]
    }
    pub fn is_set(&self, s: usize, ijk: [usize; 3]) -> bool {
        self.set[s][super::index(self.n, ijk[1], ijk[2])]
    }
    pub fn put(&mut self, s: usize, ijk: [usize; 3], x: f64) {
        for (t, a) in owners(self.n, s, ijk) {
            let p = super::index(self.n, a[1], a[2]);
            self.nets[t][p] = x;
            self.set[t][p] = true;
        }
    }
}

/// One ordinate as a construction step sets it (for the editor's step-through).
#[derive(Debug, Clone, PartialEq)]
pub struct StepOrdinate<S> {
    /// The step that determines it.
    pub step: S,
    /// Every (subtriangle, multi-index) naming it.
    pub owners: Vec<(usize, [usize; 3])>,
    /// Its position in the plane.
    pub position: DVec2,
    /// Its value.
    pub value: f64,
}

#[cfg(test)]
mod tests;
