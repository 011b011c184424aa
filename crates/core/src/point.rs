//! Points of an affine space over `f64`, and their homogeneous (rational) form.
//!
//! Every Bézier algorithm in Blossom only forms affine (and, for derivatives, linear)
//! combinations of its control points, so the point type is a small vector-space trait.
//! A *functional* patch in Farin's sense is one with `f64` ordinates.
//!
//! Rational objects are stored in homogeneous form: the control point b with weight w becomes
//! (w·b, w) ([`Hom`]), and a rational Bézier object is the polynomial Bézier object of its
//! homogeneous points followed by one projection (Lasser §IV: every rational case is a
//! polynomial computation in one more dimension).

use crate::{Error, Result};
use glam::{DVec2, DVec3, DVec4};
use std::fmt::Debug;
use std::ops::{Add, Mul, Sub};

/// An element of a real vector space of dimension [`Point::DIM`] (a point or a vector).
pub trait Point:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<f64, Output = Self>
{
    /// Number of coordinates.
    const DIM: usize;
    /// The origin (zero vector).
    fn zero() -> Self;
    /// Coordinate `i` (`i < DIM`; out-of-range indices give 0).
    fn coord(&self, i: usize) -> f64;
    /// Builds a point from its first `DIM` coordinates (missing ones are 0).
    fn from_coords(c: &[f64]) -> Self;
    /// The coordinates as a vector of length `DIM`.
    fn coords(&self) -> Vec<f64> {
        (0..Self::DIM).map(|i| self.coord(i)).collect()
    }
    /// Euclidean norm.
    fn norm(&self) -> f64 {
        (0..Self::DIM)
            .map(|i| self.coord(i) * self.coord(i))
            .sum::<f64>()
            .sqrt()
    }
    /// Whether every coordinate is finite.
    fn is_finite_point(&self) -> bool {
        (0..Self::DIM).all(|i| self.coord(i).is_finite())
    }
    /// The affine combination (1 − t)·a + t·b.
    #[inline]
    fn lerp(a: Self, b: Self, t: f64) -> Self {
        a * (1.0 - t) + b * t
    }
}

impl Point for f64 {
    const DIM: usize = 1;
    fn zero() -> Self {
        0.0
    }
    fn coord(&self, i: usize) -> f64 {
        if i == 0 { *self } else { 0.0 }
    }
    fn from_coords(c: &[f64]) -> Self {
        c.first().copied().unwrap_or(0.0)
    }
}

macro_rules! glam_point {
    ($t:ty, $n:expr) => {
        impl Point for $t {
            const DIM: usize = $n;
            fn zero() -> Self {
                <$t>::ZERO
            }
            fn coord(&self, i: usize) -> f64 {
                if i < $n { self.to_array()[i] } else { 0.0 }
            }
            fn from_coords(c: &[f64]) -> Self {
                let mut a = [0.0; $n];
                for (d, s) in a.iter_mut().zip(c) {
                    *d = *s;
                }
                <$t>::from_array(a)
            }
        }
    };
}
glam_point!(DVec2, 2);
glam_point!(DVec3, 3);
glam_point!(DVec4, 4);

/// A point in homogeneous form: `wp = w·b` and the weight `w`.
///
/// Linear operations act on both parts, so any polynomial algorithm run on `Hom<P>` is the
/// corresponding rational algorithm; [`Hom::project`] returns to Euclidean space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hom<P> {
    /// The weighted point w·b.
    pub wp: P,
    /// The weight w.
    pub w: f64,
}

impl<P: Point> Hom<P> {
    /// The homogeneous form (w·b, w) of the point `b` with weight `w`.
    pub fn new(b: P, w: f64) -> Self {
        Hom { wp: b * w, w }
    }
    /// The Euclidean point wp / w (non-finite when w = 0).
    pub fn project(&self) -> P {
        self.wp * (1.0 / self.w)
    }
}

/// The homogeneous points (w_i·b_i, w_i) of Euclidean points with positive finite weights,
/// one per point; `what` names the object in the count error (e.g. "a rational curve").
pub fn homogenize<P: Point>(what: &str, points: Vec<P>, weights: Vec<f64>) -> Result<Vec<Hom<P>>> {
    if points.len() != weights.len() {
        return Err(Error::count(
            format!("weights of {what}"),
            points.len(),
            weights.len(),
        ));
    }
    for (i, &w) in weights.iter().enumerate() {
        if !w.is_finite() {
            return Err(Error::NonFinite(format!("weight {i}")));
        }
        if w <= 0.0 {
            return Err(Error::Weight(format!(
                "weight {i} is {w}; weights must be positive"
            )));
        }
    }
    Ok(points
        .into_iter()
        .zip(weights)
        .map(|(p, w)| Hom::new(p, w))
        .collect())
}

impl<P: Point> Add for Hom<P> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Hom {
            wp: self.wp + o.wp,
            w: self.w + o.w,
        }
    }
}
impl<P: Point> Sub for Hom<P> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Hom {
            wp: self.wp - o.wp,
            w: self.w - o.w,
        }
    }
}
impl<P: Point> Mul<f64> for Hom<P> {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Hom {
            wp: self.wp * s,
            w: self.w * s,
        }
    }
}

impl<P: Point> Point for Hom<P> {
    const DIM: usize = P::DIM + 1;
    fn zero() -> Self {
        Hom {
            wp: P::zero(),
            w: 0.0,
        }
    }
    fn coord(&self, i: usize) -> f64 {
        if i < P::DIM {
            self.wp.coord(i)
        } else if i == P::DIM {
            self.w
        } else {
            0.0
        }
    }
    fn from_coords(c: &[f64]) -> Self {
        let n = P::DIM.min(c.len());
        Hom {
            wp: P::from_coords(&c[..n]),
            w: c.get(P::DIM).copied().unwrap_or(0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coords_round_trip() {
        let p = DVec3::new(1.0, -2.0, 3.5);
        assert_eq!(DVec3::from_coords(&p.coords()), p);
        let h = Hom::new(DVec2::new(2.0, 4.0), 0.5);
        assert_eq!(h.coords(), vec![1.0, 2.0, 0.5]);
        assert_eq!(Hom::<DVec2>::from_coords(&h.coords()), h);
        assert_eq!(h.project(), DVec2::new(2.0, 4.0));
    }

    #[test]
    fn lerp_and_norm() {
        let a = DVec2::new(0.0, 0.0);
        let b = DVec2::new(3.0, 4.0);
        assert_eq!(b.norm(), 5.0);
        assert_eq!(DVec2::lerp(a, b, 0.5), DVec2::new(1.5, 2.0));
        assert!(!f64::NAN.is_finite_point());
    }
}
