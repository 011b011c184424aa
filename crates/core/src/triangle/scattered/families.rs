//! Test data for scattered-data interpolation: the classic test functions of Franke (1979) and
//! Renka & Brown (1999), and families of point sets in the unit square drawn by several
//! independent generators.
//!
//! The functions are those of Renka and Brown's accuracy tests (R. J. Renka, R. Brown,
//! *Algorithm 792: accuracy tests of ACM algorithms for interpolation of scattered data in
//! the plane*, ACM TOMS 25 (1999)), F1 being Franke's exponential function:
//!
//! | name | f(x, y) |
//! |---|---|
//! | `franke` | ¾e^{−((9x−2)²+(9y−2)²)/4} + ¾e^{−(9x+1)²/49−(9y+1)/10} + ½e^{−((9x−7)²+(9y−3)²)/4} − ⅕e^{−(9x−4)²−(9y−7)²} |
//! | `cliff` | (tanh(9y − 9x) + 1)/9 |
//! | `saddle` | (1.25 + cos 5.4y)/(6 + 6(3x − 1)²) |
//! | `gentle` | e^{−81((x−½)²+(y−½)²)/16}/3 |
//! | `steep` | e^{−81((x−½)²+(y−½)²)/4}/3 |
//! | `sphere` | √(64 − 81((x−½)²+(y−½)²))/9 − ½ |
//! | `trig` | 2 cos 10x · sin 10y + sin 10xy |
//!
//! Every point set holds the four corners of [0, 1]², so its convex hull is the square, and
//! n − 4 further points from one of the [`Generator`]s. Each generator is deterministic in its
//! seed, and the generators share no code: two pseudo-random generators of different kinds
//! (a 64-bit linear congruential generator and SplitMix64), a shifted Halton sequence, a
//! jittered grid, Gaussian clusters, and points crowded along the sides of the square.

use glam::DVec2;

/// One of the test functions of the table in the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TestFunction {
    /// F1, Franke's exponential function (also [`super::Source::Franke`], with derivatives).
    Franke,
    /// F2, a cliff along the diagonal.
    Cliff,
    /// F3, a saddle.
    Saddle,
    /// F4, a gentle Gaussian hill.
    Gentle,
    /// F5, a steep Gaussian hill.
    Steep,
    /// F6, part of a sphere.
    Sphere,
    /// F7, a trigonometric surface with many oscillations.
    Trig,
}

impl TestFunction {
    /// Every test function, in the order of the table.
    pub const ALL: [TestFunction; 7] = [
        TestFunction::Franke,
        TestFunction::Cliff,
        TestFunction::Saddle,
        TestFunction::Gentle,
        TestFunction::Steep,
        TestFunction::Sphere,
        TestFunction::Trig,
    ];

    /// Its short name.
    pub fn name(self) -> &'static str {
        match self {
            TestFunction::Franke => "franke",
            TestFunction::Cliff => "cliff",
            TestFunction::Saddle => "saddle",
            TestFunction::Gentle => "gentle",
            TestFunction::Steep => "steep",
            TestFunction::Sphere => "sphere",
            TestFunction::Trig => "trig",
        }
    }

    /// f(p).
    pub fn value(self, p: DVec2) -> f64 {
        let (x, y) = (p.x, p.y);
        let r2 = (x - 0.5).powi(2) + (y - 0.5).powi(2);
        match self {
            TestFunction::Franke => super::Source::Franke.value(p),
            TestFunction::Cliff => ((9.0 * y - 9.0 * x).tanh() + 1.0) / 9.0,
            TestFunction::Saddle => {
                (1.25 + (5.4 * y).cos()) / (6.0 + 6.0 * (3.0 * x - 1.0).powi(2))
            }
            TestFunction::Gentle => (-81.0 / 16.0 * r2).exp() / 3.0,
            TestFunction::Steep => (-81.0 / 4.0 * r2).exp() / 3.0,
            TestFunction::Sphere => (64.0 - 81.0 * r2).sqrt() / 9.0 - 0.5,
            TestFunction::Trig => 2.0 * (10.0 * x).cos() * (10.0 * y).sin() + (10.0 * x * y).sin(),
        }
    }
}

/// How the points of a set other than the four corners are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Generator {
    /// Uniform in [0, 1]² from a 64-bit linear congruential generator (Knuth's MMIX
    /// constants, the upper 53 bits).
    UniformLcg,
    /// Uniform in [0, 1]² from SplitMix64 (Steele, Lea and Flood 2014).
    UniformSplitMix,
    /// The Halton sequence in bases 2 and 3, shifted modulo 1 by a random vector
    /// (Cranley–Patterson rotation) and started at a random index.
    Halton,
    /// One uniform point in each cell of a k × k grid, k = ⌈√(n − 4)⌉, the cells visited in a
    /// random order until there are n points.
    JitteredGrid,
    /// Gaussian clusters: 3 to 6 centres, standard deviations 0.04 to 0.15, points outside
    /// the square redrawn; a tenth of the points uniform.
    Clustered,
    /// Crowded near the hull: half of the points at a distance of about 0.005 (exponential)
    /// from a random side of the square, the other half uniform.
    NearHull,
}

impl Generator {
    /// Every generator.
    pub const ALL: [Generator; 6] = [
        Generator::UniformLcg,
        Generator::UniformSplitMix,
        Generator::Halton,
        Generator::JitteredGrid,
        Generator::Clustered,
        Generator::NearHull,
    ];

    /// Its short name.
    pub fn name(self) -> &'static str {
        match self {
            Generator::UniformLcg => "uniform-lcg",
            Generator::UniformSplitMix => "uniform-splitmix",
            Generator::Halton => "halton",
            Generator::JitteredGrid => "jittered-grid",
            Generator::Clustered => "clustered",
            Generator::NearHull => "near-hull",
        }
    }

    /// n points (n ≥ 4): the four corners of [0, 1]² and n − 4 drawn by this generator from
    /// `seed`. Points closer than 10⁻⁹ to one already drawn are drawn again, so that the set
    /// has no duplicates.
    pub fn points(self, n: usize, seed: u64) -> Vec<DVec2> {
        let mut pts = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let extra = n.saturating_sub(4);
        let mut draw = self.drawer(extra, seed);
        let mut grid = std::collections::HashSet::new();
        for p in &pts {
            grid.insert(cell(*p));
        }
        let mut tries = 0usize;
        while pts.len() < n && tries < 100 * (n + 10) {
            tries += 1;
            let p = draw().clamp(DVec2::ZERO, DVec2::ONE);
            if pts.iter().rev().take(64).any(|q| q.distance(p) < 1e-9) || !grid.insert(cell(p)) {
                continue;
            }
            pts.push(p);
        }
        pts
    }

    fn drawer(self, count: usize, seed: u64) -> Box<dyn FnMut() -> DVec2> {
        match self {
            Generator::UniformLcg => {
                let mut r = Lcg(seed);
                Box::new(move || DVec2::new(r.next(), r.next()))
            }
            Generator::UniformSplitMix => {
                let mut r = SplitMix(seed);
                Box::new(move || DVec2::new(r.next(), r.next()))
            }
            Generator::Halton => {
                let mut r = SplitMix(seed ^ 0x4841_4c54_4f4e);
                let shift = DVec2::new(r.next(), r.next());
                let mut i = 1 + (r.next() * 1000.0) as u64;
                Box::new(move || {
                    i += 1;
                    let p = DVec2::new(radical_inverse(i, 2), radical_inverse(i, 3)) + shift;
                    DVec2::new(p.x.fract(), p.y.fract())
                })
            }
            Generator::JitteredGrid => {
                let k = ((count.max(1) as f64).sqrt().ceil() as usize).max(1);
                let mut r = SplitMix(seed ^ 0x4a49_5454_4552);
                let mut cells: Vec<usize> = (0..k * k).collect();
                for i in (1..cells.len()).rev() {
                    let j = (r.next() * (i + 1) as f64) as usize;
                    cells.swap(i, j.min(i));
                }
                let mut at = 0usize;
                Box::new(move || {
                    let c = cells[at % cells.len()];
                    at += 1;
                    let (cx, cy) = ((c % k) as f64, (c / k) as f64);
                    DVec2::new((cx + r.next()) / k as f64, (cy + r.next()) / k as f64)
                })
            }
            Generator::Clustered => {
                let mut r = Lcg(seed ^ 0x43_4c55_5354_4552);
                let m = 3 + (r.next() * 4.0) as usize;
                let centres: Vec<(DVec2, f64)> = (0..m)
                    .map(|_| {
                        let c = DVec2::new(0.1 + 0.8 * r.next(), 0.1 + 0.8 * r.next());
                        (c, 0.04 + 0.11 * r.next())
                    })
                    .collect();
                Box::new(move || {
                    if r.next() < 0.1 {
                        return DVec2::new(r.next(), r.next());
                    }
                    let (c, s) = centres[((r.next() * m as f64) as usize).min(m - 1)];
                    loop {
                        let p = c + gaussian(&mut r) * s;
                        if p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0 {
                            return p;
                        }
                    }
                })
            }
            Generator::NearHull => {
                let mut r = SplitMix(seed ^ 0x4855_4c4c);
                Box::new(move || {
                    if r.next() < 0.5 {
                        return DVec2::new(r.next(), r.next());
                    }
                    let d = (-0.005 * (1.0 - r.next()).ln()).min(0.5);
                    let t = r.next();
                    match (r.next() * 4.0) as usize {
                        0 => DVec2::new(t, d),
                        1 => DVec2::new(1.0 - d, t),
                        2 => DVec2::new(t, 1.0 - d),
                        _ => DVec2::new(d, t),
                    }
                })
            }
        }
    }
}

fn cell(p: DVec2) -> (i64, i64) {
    ((p.x * 1e9).round() as i64, (p.y * 1e9).round() as i64)
}

/// A 64-bit linear congruential generator (Knuth's MMIX multiplier and increment).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// SplitMix64.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A standard normal pair by Box–Muller.
fn gaussian(r: &mut Lcg) -> DVec2 {
    let u = 1.0 - r.next();
    let v = r.next();
    let rad = (-2.0 * u.ln()).sqrt();
    let a = std::f64::consts::TAU * v;
    DVec2::new(rad * a.cos(), rad * a.sin())
}

/// The radical inverse of i in base b (van der Corput).
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let (mut x, mut f) = (0.0, 1.0 / b as f64);
    while i > 0 {
        x += (i % b) as f64 * f;
        i /= b;
        f /= b as f64;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_sets_have_the_corners_the_count_and_no_duplicates() {
        for g in Generator::ALL {
            for n in [4usize, 5, 50, 333] {
                let p = g.points(n, 7);
                assert_eq!(p.len(), n, "{}", g.name());
                assert_eq!(p[2], DVec2::ONE);
                assert!(
                    p.iter()
                        .all(|q| q.x >= 0.0 && q.x <= 1.0 && q.y >= 0.0 && q.y <= 1.0)
                );
                for i in 0..p.len() {
                    for j in 0..i {
                        assert!(p[i].distance(p[j]) >= 1e-9, "{} {n}", g.name());
                    }
                }
                if n > 4 {
                    assert_ne!(g.points(n, 8), p, "{}: the seed matters", g.name());
                }
            }
        }
    }

    #[test]
    fn halton_is_evenly_spread_and_near_hull_crowds_the_sides() {
        // Halton: every cell of a 4 × 4 grid gets between half and twice its share.
        let p = Generator::Halton.points(804, 1);
        let mut count = [0usize; 16];
        for q in &p[4..] {
            count[((q.x * 4.0).min(3.0) as usize) * 4 + (q.y * 4.0).min(3.0) as usize] += 1;
        }
        assert!(count.iter().all(|&c| (25..=100).contains(&c)), "{count:?}");
        // Near the hull: about half within 0.02 of a side (uniform points: 8 %).
        let p = Generator::NearHull.points(1004, 1);
        let near = p[4..]
            .iter()
            .filter(|q| q.x.min(q.y).min(1.0 - q.x).min(1.0 - q.y) < 0.02)
            .count();
        assert!((450..650).contains(&near), "{near}");
    }

    #[test]
    fn test_functions_match_their_formulas_at_known_points() {
        let c = DVec2::splat(0.5);
        // Values at the centre, by hand: cliff (tanh 0 + 1)/9, saddle (1.25 + cos 2.7)/7.5,
        // gentle and steep 1/3, sphere 8/9 − 1/2, trig 2 cos 5 sin 5 + sin 2.5.
        let want = [
            (TestFunction::Cliff, 1.0 / 9.0),
            (TestFunction::Saddle, (1.25 + 2.7f64.cos()) / 7.5),
            (TestFunction::Gentle, 1.0 / 3.0),
            (TestFunction::Steep, 1.0 / 3.0),
            (TestFunction::Sphere, 8.0 / 9.0 - 0.5),
            (
                TestFunction::Trig,
                2.0 * 5f64.cos() * 5f64.sin() + 2.5f64.sin(),
            ),
        ];
        for (f, w) in want {
            assert!((f.value(c) - w).abs() < 1e-15, "{}", f.name());
        }
        // Franke's function at (0, 0), its four terms summed by hand.
        let f0 = 0.75 * (-2.0f64).exp()
            + 0.75 * (-1.0 / 49.0 - 0.1f64).exp()
            + 0.5 * (-(49.0 + 9.0) / 4.0f64).exp()
            - 0.2 * (-16.0 - 49.0f64).exp();
        assert!((TestFunction::Franke.value(DVec2::ZERO) - f0).abs() < 1e-15);
        // The steep hill falls to e^{-81/16}/3 at distance 1/2, the gentle one to e^{-81/64}/3.
        let p = DVec2::new(1.0, 0.5);
        assert!((TestFunction::Steep.value(p) - (-81.0f64 / 16.0).exp() / 3.0).abs() < 1e-15);
        assert!((TestFunction::Gentle.value(p) - (-81.0f64 / 64.0).exp() / 3.0).abs() < 1e-15);
    }
}
