use super::c1::{EdgeDatum, EdgeRule, sub_barycentric};
use super::c2::{
    along_and_across, c1_ring_forms, completion_diagnostics, ring_amplification, ring_form,
};
use super::*;
use crate::triangle::mesh::Triangulation;
use crate::triangle::scattered::{Source, local_jets, min_energy_gradients};
use crate::triangle::{Domain, TrianglePatch, multi_indices};
use glam::{DVec2, DVec3};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn point(&mut self) -> DVec2 {
        DVec2::new(self.next(), self.next())
    }
}

fn scattered(n: usize, seed: u64) -> Vec<DVec2> {
    let mut r = Rng(seed);
    let mut pts = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(0.0, 1.0),
    ];
    while pts.len() < n {
        pts.push(r.point());
    }
    pts
}

fn cubic() -> Source {
    Source::Polynomial(vec![
        (0.5, 0, 0),
        (1.0, 1, 0),
        (-2.0, 0, 1),
        (1.5, 2, 0),
        (0.7, 1, 1),
        (-1.0, 0, 2),
        (2.0, 3, 0),
        (-1.2, 2, 1),
        (0.9, 1, 2),
        (1.1, 0, 3),
    ])
}

fn quadratic() -> Source {
    Source::Polynomial(vec![
        (0.5, 0, 0),
        (1.0, 1, 0),
        (-2.0, 0, 1),
        (1.5, 2, 0),
        (0.7, 1, 1),
        (-1.0, 0, 2),
    ])
}

fn sextic() -> Source {
    Source::Polynomial(vec![
        (0.3, 0, 0),
        (1.0, 1, 1),
        (-0.5, 2, 2),
        (0.8, 3, 3),
        (1.3, 6, 0),
        (-0.9, 0, 6),
        (0.6, 5, 1),
        (-1.4, 1, 4),
        (0.7, 4, 0),
        (2.0, 2, 3),
    ])
}

#[test]
fn jet_ordinates_are_the_polynomials_bezier_ordinates() {
    // A patch whose every ordinate is read off the jet at P1 (exact when the jet order is
    // the degree) evaluates to the polynomial: an independent check of the blossom formula.
    let s = cubic();
    let v = [
        DVec2::new(0.1, 0.2),
        DVec2::new(1.3, -0.1),
        DVec2::new(0.4, 0.9),
    ];
    let jet = s.jet(v[0], 3);
    let pts = multi_indices(3)
        .into_iter()
        .map(|[_, j, k]| jet_ordinate(&jet, v[1] - v[0], v[2] - v[0], 3, j, k))
        .collect();
    let p = TrianglePatch::with_domain(3, pts, Domain::from_array(v).unwrap()).unwrap();
    let mut r = Rng(3);
    for _ in 0..20 {
        let q = r.point();
        assert!((p.eval_at(q).unwrap() - s.value(q)).abs() < 1e-12);
    }
}

fn c1_data(s: &Source, v: [DVec2; 3]) -> C1Data {
    C1Data {
        vertices: v,
        jets: v.map(|p| s.jet(p, 1)),
        edges: [0, 1, 2].map(|m| {
            let (a, b) = (v[m], v[(m + 1) % 3]);
            EdgeDatum::from_gradient(a, b, s.gradient((a + b) * 0.5))
        }),
    }
}

#[test]
fn c1_split_has_cubic_precision_and_is_c2_at_the_centroid() {
    let s = cubic();
    let v = [
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.3),
        DVec2::new(0.7, 1.6),
    ];
    let split = C1Split::new(&c1_data(&s, v)).unwrap();
    let mut r = Rng(7);
    for _ in 0..50 {
        let l = DVec3::new(r.next(), r.next(), r.next());
        let l = l / (l.x + l.y + l.z);
        let p = v[0] * l.x + v[1] * l.y + v[2] * l.z;
        assert!((split.value(p) - s.value(p)).abs() < 1e-12);
        assert!((split.gradient(p) - s.gradient(p)).length() < 1e-11);
    }
    // Every ordinate is set exactly once, by the step of Fig. 9 it belongs to.
    let counts: Vec<usize> = C1Step::ALL
        .iter()
        .map(|&st| split.step(st).count())
        .collect();
    assert_eq!(counts, vec![12, 3, 3, 1]);
    // Corollary 8: C² at the centroid even for non-polynomial data.
    let split = C1Split::new(&c1_data(&Source::Franke, v)).unwrap();
    let c = split.centroid();
    let second: Vec<Vec<f64>> = split
        .patches()
        .iter()
        .map(|p| {
            let d = *p.domain().unwrap();
            let u = d.barycentric(c);
            let (dx, dy) = (d.direction(DVec2::X), d.direction(DVec2::Y));
            vec![
                p.mixed_derivative(u, &[dx, dx]),
                p.mixed_derivative(u, &[dx, dy]),
                p.mixed_derivative(u, &[dy, dy]),
            ]
        })
        .collect();
    let mut worst: f64 = 0.0;
    for a in &second[1..] {
        for (x, y) in a.iter().zip(&second[0]) {
            worst = worst.max((x - y).abs());
        }
    }
    println!("C¹ split, Franke: largest second-derivative jump at the centroid {worst:.2e}");
    assert!(worst < 1e-9 * (1.0 + second[0][0].abs()));
}

#[test]
fn c1_rejects_bad_input() {
    let s = cubic();
    let v = [DVec2::ZERO, DVec2::X, DVec2::X * 2.0];
    assert!(matches!(
        C1Split::new(&c1_data(&s, v)),
        Err(crate::Error::Degenerate(_))
    ));
    let v = [DVec2::ZERO, DVec2::X, DVec2::Y];
    let mut d = c1_data(&s, v);
    d.edges[0].direction = DVec2::X; // parallel to edge 0
    let e = C1Split::new(&d).unwrap_err();
    assert!(e.to_string().contains("parallel"), "{e}");
    assert!(EdgeRule::parse("normal").is_err());
    assert_eq!(
        EdgeRule::parse("centroid-linear").unwrap(),
        EdgeRule::CentroidLinear
    );
}

fn max_error(ct: &CloughTocher, s: &Source, seed: u64) -> (f64, f64) {
    let mut r = Rng(seed);
    let (mut ev, mut eg) = (0.0f64, 0.0f64);
    for _ in 0..300 {
        let p = r.point();
        let (v, g) = ct.eval(p).expect("inside the unit square");
        ev = ev.max((v - s.value(p)).abs());
        eg = eg.max((g - s.gradient(p)).length());
    }
    (ev, eg)
}

#[test]
fn c1_over_a_triangulation_precision_and_continuity() {
    let tri = Triangulation::delaunay(scattered(60, 11)).unwrap();
    // Cubic precision with E1 data.
    let ct = CloughTocher::from_source(&tri, &cubic(), Scheme::C1(EdgeRule::Data)).unwrap();
    let (ev, eg) = max_error(&ct, &cubic(), 1);
    println!("C¹ data rule, cubic: max value error {ev:.2e}, gradient error {eg:.2e}");
    assert!(ev < 1e-12 && eg < 1e-10);
    // Quadratic precision of both reduced rules; they are not exact for cubics.
    for rule in [EdgeRule::NormalLinear, EdgeRule::CentroidLinear] {
        let ct = CloughTocher::from_source(&tri, &quadratic(), Scheme::C1(rule)).unwrap();
        let (ev, eg) = max_error(&ct, &quadratic(), 2);
        println!(
            "C¹ {}, quadratic: max value error {ev:.2e}, gradient error {eg:.2e}",
            rule.name()
        );
        assert!(ev < 1e-12 && eg < 1e-10);
        let ct = CloughTocher::from_source(&tri, &cubic(), Scheme::C1(rule)).unwrap();
        let (ev, _) = max_error(&ct, &cubic(), 2);
        assert!(ev > 1e-6, "{} should not reproduce cubics", rule.name());
    }
    // Gradient continuity across every interior edge, for data from Franke's function.
    for rule in [
        EdgeRule::Data,
        EdgeRule::NormalLinear,
        EdgeRule::CentroidLinear,
    ] {
        let ct = CloughTocher::from_source(&tri, &Source::Franke, Scheme::C1(rule)).unwrap();
        let j = ct.edge_jumps(2, 5).unwrap();
        println!(
            "C¹ {}, Franke: largest jump across interior edges: value {:.2e}, gradient {:.2e}, second derivatives {:.2e}",
            rule.name(),
            j[0],
            j[1],
            j[2]
        );
        assert!(j[0] < 1e-13 && j[1] < 1e-11, "{j:?}");
        // Only C¹: the second derivatives do jump.
        assert!(j[2] > 1e-3);
    }
}

#[test]
fn fast_evaluation_matches_the_patches_and_outside_is_reported() {
    let tri = Triangulation::delaunay(scattered(30, 5)).unwrap();
    for scheme in [Scheme::C1(EdgeRule::CentroidLinear), Scheme::C2] {
        let ct = CloughTocher::from_source(&tri, &Source::Franke, scheme).unwrap();
        let mut r = Rng(9);
        for _ in 0..100 {
            let p = r.point();
            let (t, l) = ct.locate(p).unwrap();
            let (v, g) = ct.eval_in(t, l);
            let patches = ct.patches(t).unwrap();
            let (s, u) = sub_barycentric(l);
            assert!((patches[s].eval(u) - v).abs() < 1e-12);
            let pg = patches[s].gradient(u).unwrap();
            assert!((DVec2::new(pg[0], pg[1]) - g).length() < 1e-9 * (1.0 + g.length()));
        }
        for q in [
            DVec2::new(-0.1, 0.5),
            DVec2::new(0.5, 1.0001),
            DVec2::splat(9.0),
        ] {
            assert!(ct.eval(q).is_none());
            assert!(ct.eval_or(q, Outside::Nan).unwrap().0.is_nan());
            assert!(matches!(
                ct.eval_or(q, Outside::Error),
                Err(crate::Error::OutOfDomain(_))
            ));
        }
        // Boundary points and vertices are inside.
        assert!(ct.eval(DVec2::new(0.5, 0.0)).is_some());
        assert!(ct.eval(DVec2::new(1.0, 1.0)).is_some());
    }
}

#[test]
fn c1_with_estimated_gradients_reproduces_linear_data() {
    let tri = Triangulation::delaunay(scattered(40, 2)).unwrap();
    let pts = tri.points();
    let lin = Source::Polynomial(vec![(1.0, 0, 0), (-0.5, 1, 0), (2.0, 0, 1)]);
    let vals: Vec<f64> = pts.iter().map(|p| lin.value(*p)).collect();
    let edges: Vec<[usize; 2]> = tri.edges().iter().map(|e| [e.a, e.b]).collect();
    let g = min_energy_gradients(pts, &vals, &edges).unwrap();
    let jets: Vec<_> = vals
        .iter()
        .zip(&g.gradients)
        .map(|(v, g)| crate::triangle::scattered::Jet::linear(*v, *g))
        .collect();
    let ct = CloughTocher::c1(&tri, &jets, EdgeRule::CentroidLinear, None).unwrap();
    let (ev, eg) = max_error(&ct, &lin, 4);
    assert!(ev < 1e-12 && eg < 1e-11, "{ev} {eg}");
}

#[test]
fn c2_completion_has_four_free_ordinates_and_a_unique_rule() {
    let (unknowns, rank, sigma) = completion_diagnostics();
    println!(
        "C² completion: {unknowns} ordinates after step 1, C² rank {rank}, C³-rule smallest singular value {sigma:.3e}"
    );
    assert_eq!((unknowns, rank), (16, 12));
    assert!(sigma > 1e-6);
}

#[test]
fn c2_has_sextic_precision_and_is_c2_everywhere() {
    let tri = Triangulation::delaunay(scattered(25, 21)).unwrap();
    let s = sextic();
    let ct = CloughTocher::from_source(&tri, &s, Scheme::C2).unwrap();
    let (ev, eg) = max_error(&ct, &s, 8);
    println!("C² scheme, sextic data: max value error {ev:.2e}, gradient error {eg:.2e}");
    assert!(ev < 1e-10 && eg < 1e-9, "{ev} {eg}");
    // A larger Delaunay triangulation of random points has slivers along the hull, where
    // the ring correction of the (V3') reading is nearly degenerate at one end.
    let big = Triangulation::delaunay(scattered(400, 77)).unwrap();
    let ctb = CloughTocher::from_source(&big, &s, Scheme::C2).unwrap();
    let (ev, eg) = max_error(&ctb, &s, 9);
    println!(
        "C² scheme, sextic data, 400 points: max value error {ev:.2e}, gradient error {eg:.2e}"
    );
    assert!(ev < 1e-9 && eg < 1e-7, "{ev} {eg}");
    // Farin's claim, C² across every edge, holds with the strict joins; the default guard
    // is checked in `c2_guard_joins_c1_only_where_c2_would_amplify`.
    let ctb = CloughTocher::from_source(&big, &Source::Franke, Scheme::C2)
        .unwrap()
        .with_c2_joins(C2Joins::Strict)
        .unwrap();
    assert!(ctb.c1_edges().is_empty());
    let j = ctb.edge_jumps(2, 2).unwrap();
    println!(
        "C² scheme (strict), Franke, 400 points: largest jumps across triangulation edges by order 0..2: {:?}",
        j.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
    );
    assert!(
        j[0] < 1e-11 && j[1] < 1e-8 && j[2] < 1e-5 * (1.0 + j[1]),
        "{j:?}"
    );
    // C² across all triangulation edges, for Franke's function (not C³), with the strict
    // joins.
    let ct = CloughTocher::from_source(&tri, &Source::Franke, Scheme::C2)
        .unwrap()
        .with_c2_joins(C2Joins::Strict)
        .unwrap();
    let j = ct.edge_jumps(3, 4).unwrap();
    println!(
        "C² scheme, Franke: largest jumps across triangulation edges by order 0..3: {:?}",
        j.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
    );
    assert!(j[0] < 1e-12 && j[1] < 1e-10 && j[2] < 1e-7, "{j:?}");
    assert!(j[3] > 1e-3);
    // Inside each split: C² across the interior edges, C³ at the centroid (Corollary 8,
    // Theorem 10), with either joins (the guard's C¹ ring forms keep C² across P_sC).
    let guarded = CloughTocher::from_source(&tri, &Source::Franke, Scheme::C2).unwrap();
    assert!(!guarded.c1_edges().is_empty());
    let mut worst = [0.0f64; 4];
    let mut centre3 = 0.0f64;
    for (ct, t) in (0..ct.triangles().len()).flat_map(|t| [(&ct, t), (&guarded, t)]) {
        let split = ct.c2_split(t).unwrap();
        let v = split.vertices();
        let c = centroid(v);
        let patches = split.patches();
        let partials = |s: usize, p: DVec2, r: usize| {
            let d = *patches[s].domain().unwrap();
            let u = d.barycentric(p);
            let (dx, dy) = (d.direction(DVec2::X), d.direction(DVec2::Y));
            (0..=r)
                .map(|b| {
                    let mut dirs = vec![dx; r - b];
                    dirs.extend(std::iter::repeat_n(dy, b));
                    patches[s].mixed_derivative(u, &dirs)
                })
                .collect::<Vec<_>>()
        };
        for s in 0..3 {
            // Edge P_{s+1}C between T_s and T_{s+1}.
            for q in 1..=4 {
                let tt = q as f64 / 5.0;
                let p = v[(s + 1) % 3] * (1.0 - tt) + c * tt;
                for r in 0..=3 {
                    let a = partials(s, p, r);
                    let b = partials((s + 1) % 3, p, r);
                    for (x, y) in a.iter().zip(&b) {
                        worst[r] = worst[r].max((x - y).abs());
                    }
                }
            }
            let a = partials(s, c, 3);
            let b = partials((s + 1) % 3, c, 3);
            for (x, y) in a.iter().zip(&b) {
                centre3 = centre3.max((x - y).abs());
            }
        }
        if t == 0 {
            let counts: Vec<usize> = C2Step::ALL
                .iter()
                .map(|&st| split.step(st).count())
                .collect();
            assert_eq!(counts.iter().sum::<usize>(), 64);
            assert_eq!(&counts[3..], &[4, 6, 6]);
        }
    }
    println!(
        "C² scheme, Franke: largest jumps across the split's interior edges by order 0..3: {:?}; third derivatives at the centroid: {centre3:.2e}",
        worst.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
    );
    assert!(
        worst[0] < 1e-12 && worst[1] < 1e-10 && worst[2] < 1e-7,
        "{worst:?}"
    );
    assert!(centre3 < 1e-5 * (1.0 + worst[3]), "{centre3}");
}

#[test]
fn c2_with_estimated_jets_reproduces_cubics() {
    let tri = Triangulation::delaunay(scattered(50, 4)).unwrap();
    let pts = tri.points();
    let s = cubic();
    let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    let adj = tri.adjacency();
    let jets = local_jets(pts, &vals, &adj, 3).unwrap();
    let second = CloughTocher::edge_second_from_jets(&tri, &jets).unwrap();
    let ct = CloughTocher::c2(&tri, &jets, &second).unwrap();
    let (ev, eg) = max_error(&ct, &s, 5);
    println!("C² with estimated 3-jets, cubic data: value error {ev:.2e}, gradient {eg:.2e}");
    assert!(ev < 1e-8 && eg < 1e-7);
}

#[test]
fn c2_construction_satisfies_farins_step_equations() {
    // Labels (this reading): E1 = P0C, E2 = P1C, E3 = P2C; T_s = (P_s, P_{s+1}, C).
    // x1, x3, x5: edge ordinates next to C on E1, E2, E3; x2, x4, x6: b_{114} of T_0, T_1,
    // T_2; s1, s2, s3: b_{204} of T_0, T_1, T_2 (on E1, E2, E3); s4: the centroid; g1, g2 =
    // b_{213}, b_{123} of T_0, g3, g4 of T_1, g5, g6 of T_2.
    let tri = Triangulation::delaunay(scattered(12, 31)).unwrap();
    let ct = CloughTocher::from_source(&tri, &Source::Franke, Scheme::C2).unwrap();
    let mut worst_41 = 0.0f64;
    let mut worst_42 = 0.0f64;
    for t in 0..ct.triangles().len() {
        let split = ct.c2_split(t).unwrap();
        let p = split.patches();
        let b = |s: usize, ijk: [usize; 3]| p[s].ordinate(ijk).unwrap();
        let scale = p
            .iter()
            .flat_map(|q| q.points().iter())
            .fold(0.0f64, |m, x| m.max(x.abs()));
        // Step 2, per interior edge P_sC (between T_{s−1} and T_s):
        // (41') 3·s = a15 + g + g':  3·b_{204}(T_s) = b_{303}(T_s) + b_{213}(T_s) + b_{123}(T_{s−1});
        // (42') a + a − 3g = a + a − 3g': row 1 (k = 2, 3) and row 2 (k = 2) on both sides.
        for s in 0..3 {
            let r = (s + 2) % 3;
            let e41 = 3.0 * b(s, [2, 0, 4]) - b(s, [3, 0, 3]) - b(s, [2, 1, 3]) - b(r, [1, 2, 3]);
            let lhs = b(s, [3, 1, 2]) - 3.0 * b(s, [2, 1, 3]) + b(s, [2, 2, 2]);
            let rhs = b(r, [1, 3, 2]) - 3.0 * b(r, [1, 2, 3]) + b(r, [2, 2, 2]);
            worst_41 = worst_41.max(e41.abs() / scale);
            worst_42 = worst_42.max((lhs - rhs).abs() / scale);
        }
        // Step 3, system (46).
        let x = [
            b(0, [1, 0, 5]),
            b(0, [1, 1, 4]),
            b(1, [1, 0, 5]),
            b(1, [1, 1, 4]),
            b(2, [1, 0, 5]),
            b(2, [1, 1, 4]),
        ];
        let sv = [
            b(0, [2, 0, 4]),
            b(1, [2, 0, 4]),
            b(2, [2, 0, 4]),
            b(0, [0, 0, 6]),
        ];
        let g = [
            b(0, [2, 1, 3]),
            b(0, [1, 2, 3]),
            b(1, [2, 1, 3]),
            b(1, [1, 2, 3]),
            b(2, [2, 1, 3]),
            b(2, [1, 2, 3]),
        ];
        let rhs = [
            -sv[0],
            -sv[1],
            -sv[2],
            3.0 * sv[3],
            g[2] + g[3] - g[0] - g[1],
            g[4] + g[5] - g[2] - g[3],
        ];
        let printed: [[f64; 6]; 6] = [
            [-3.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, -3.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, -3.0, 1.0],
            [1.0, 0.0, 1.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, -3.0, 3.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, -3.0, 0.0, 3.0],
        ];
        let mut corrected = printed;
        corrected[4] = [0.0, -3.0, 0.0, 3.0, 0.0, 0.0];
        let residual = |m: &[[f64; 6]; 6], row: usize| {
            (m[row].iter().zip(&x).map(|(a, b)| a * b).sum::<f64>() - rhs[row]).abs() / scale
        };
        for row in 0..6 {
            assert!(residual(&corrected, row) < 1e-12, "(46) row {row}");
        }
        if t == 0 {
            println!(
                "(46) as printed, row 5 (−3x3 + 3x4 = g3 + g4 − g1 − g2): relative residual {:.2e}; \
                 with −3x2 + 3x4 it is {:.2e}",
                residual(&printed, 4),
                residual(&corrected, 4)
            );
            assert!(residual(&printed, 4) > 1e-6);
            // The corrected system is nonsingular: its solution is the construction's x.
            let m = nalgebra::Matrix6::from_fn(|i, j| corrected[i][j]);
            let sol = m
                .lu()
                .solve(&nalgebra::Vector6::from_row_slice(&rhs))
                .unwrap();
            for i in 0..6 {
                assert!((sol[i] - x[i]).abs() < 1e-10 * scale);
            }
        }
    }
    println!("step 2: largest relative residual of (41') {worst_41:.2e}, of (42') {worst_42:.2e}");
    assert!(worst_41 < 1e-12 && worst_42 < 1e-12);
}

#[test]
fn c2_is_invariant_under_scaling_of_the_plane() {
    // The same data on a triangulation shrunk by 1e-4: values agree at the images of the
    // query points (Bézier constructions are affine invariant; no absolute thresholds).
    let pts = scattered(30, 13);
    let small: Vec<DVec2> = pts
        .iter()
        .map(|p| *p * 1e-4 + DVec2::new(5.0, -3.0))
        .collect();
    let s = sextic();
    let f_small = |q: DVec2| (q - DVec2::new(5.0, -3.0)) * 1e4;
    let a =
        CloughTocher::from_source(&Triangulation::delaunay(pts).unwrap(), &s, Scheme::C2).unwrap();
    let tri_small = Triangulation::delaunay(small.clone()).unwrap();
    // Jets of f(T⁻¹x): partials scale by 1e4 per order.
    let jets: Vec<_> = small
        .iter()
        .map(|q| {
            crate::triangle::scattered::Jet::from_fn(3, |i, j| {
                s.partial(f_small(*q), i, j) * 1e4f64.powi((i + j) as i32)
            })
        })
        .collect();
    let second: Vec<f64> = tri_small
        .edges()
        .iter()
        .map(|e| {
            let (p, q) = (small[e.a], small[e.b]);
            let n = (q - p).perp().normalize();
            let m = f_small((p + q) * 0.5);
            let h = [s.partial(m, 2, 0), s.partial(m, 1, 1), s.partial(m, 0, 2)];
            1e8 * (h[0] * n.x * n.x + 2.0 * h[1] * n.x * n.y + h[2] * n.y * n.y)
        })
        .collect();
    let b = CloughTocher::c2(&tri_small, &jets, &second).unwrap();
    let mut r = Rng(17);
    for _ in 0..50 {
        let q = r.point();
        let va = a.value(q).unwrap();
        let vb = b.value(q * 1e-4 + DVec2::new(5.0, -3.0)).unwrap();
        assert!((va - vb).abs() < 1e-8 * (1.0 + va.abs()), "{va} vs {vb}");
    }
}

#[test]
fn from_values_estimates_the_vertex_data_with_the_precision_of_each_method() {
    let tri = Triangulation::delaunay(scattered(40, 7)).unwrap();
    let pts = tri.points();
    let lin = Source::Polynomial(vec![(1.0, 0, 0), (-0.5, 1, 0), (2.0, 0, 1)]);
    let vals: Vec<f64> = pts.iter().map(|p| lin.value(*p)).collect();
    // C¹, both gradient estimates reproduce linear data (value and gradient).
    for (method, tag) in [
        (GradientMethod::Global, "global"),
        (GradientMethod::Local, "local"),
    ] {
        let scheme = Scheme::C1(EdgeRule::CentroidLinear);
        let (ct, how) = CloughTocher::from_values(&tri, &vals, None, scheme, method).unwrap();
        match (method, how) {
            (GradientMethod::Global, VertexEstimate::Global { residual, .. }) => {
                assert!(residual < 1e-8, "{residual}")
            }
            (GradientMethod::Local, VertexEstimate::Local) => {}
            (_, h) => panic!("{tag}: {h:?}"),
        }
        let (ev, eg) = max_error(&ct, &lin, 8);
        assert!(ev < 1e-11 && eg < 1e-10, "{tag}: {ev} {eg}");
    }
    // C¹ with the exact gradients of a quadratic and the normal-linear edge rule: quadratic
    // precision (the normal derivative of a quadratic is linear along each edge).
    let q = quadratic();
    let qv: Vec<f64> = pts.iter().map(|p| q.value(*p)).collect();
    let qg: Vec<DVec2> = pts.iter().map(|p| q.gradient(*p)).collect();
    let scheme = Scheme::C1(EdgeRule::NormalLinear);
    let (ct, how) =
        CloughTocher::from_values(&tri, &qv, Some(&qg), scheme, GradientMethod::Global).unwrap();
    assert_eq!(how, VertexEstimate::Given);
    let (ev, eg) = max_error(&ct, &q, 9);
    assert!(ev < 1e-12 && eg < 1e-11, "{ev} {eg}");
    // C²: the joint and the local cubic estimates reproduce cubic data; given gradients
    // replace the fitted ones.
    let s = cubic();
    let cv: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    for (method, expected) in [
        (GradientMethod::Global, VertexEstimate::JointCubic),
        (
            GradientMethod::Local,
            VertexEstimate::LocalCubic { reduced: vec![] },
        ),
    ] {
        let (ct, how) = CloughTocher::from_values(&tri, &cv, None, Scheme::C2, method).unwrap();
        assert_eq!(how, expected);
        let (ev, _) = max_error(&ct, &s, 10);
        assert!(ev < 1e-8, "{method:?}: {ev}");
    }
    let off: Vec<DVec2> = pts.iter().map(|p| s.gradient(*p) + DVec2::X).collect();
    let (jets, _) =
        CloughTocher::vertex_jets(&tri, &cv, Some(&off), Scheme::C2, GradientMethod::Global)
            .unwrap();
    for (j, p) in jets.iter().zip(pts) {
        assert!((j.gradient() - (s.gradient(*p) + DVec2::X)).length() < 1e-12);
        assert!((j.partial(2, 0) - s.partial(*p, 2, 0)).abs() < 1e-6);
    }
    // Errors name the mismatch.
    let e = CloughTocher::from_values(&tri, &vals[1..], None, Scheme::C2, GradientMethod::Local)
        .unwrap_err()
        .to_string();
    assert!(e.contains("values"), "{e}");
    let e = CloughTocher::from_values(
        &tri,
        &vals,
        Some(&qg[1..]),
        Scheme::C1(EdgeRule::CentroidLinear),
        GradientMethod::Local,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("gradients"), "{e}");
    let scheme = Scheme::C1(EdgeRule::Data);
    assert!(CloughTocher::from_values(&tri, &vals, None, scheme, GradientMethod::Global).is_err());
}

/// The maximum errors on an 80 × 80 grid of [0, 1]² (whole square, and [0.2, 0.8]²) of the
/// C¹ scheme (global gradients, centroid-linear edges) and of the C² scheme with vertex jets
/// by `method`, both from Franke's values at n random points plus the four corners.
fn franke_errors(n: usize, seed: u64, method: GradientMethod) -> [(f64, f64); 2] {
    let s = Source::Franke;
    let pts = scattered(n + 4, seed);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    let err = |scheme, method| {
        let (ct, _) = CloughTocher::from_values(&tri, &vals, None, scheme, method).unwrap();
        let (mut max, mut inner) = (0.0f64, 0.0f64);
        for i in 0..80 {
            for j in 0..80 {
                let p = DVec2::new(i as f64 / 79.0, j as f64 / 79.0);
                let e = (ct.value(p).unwrap_or(f64::NAN) - s.value(p)).abs();
                max = max.max(e);
                if p.x > 0.2 && p.x < 0.8 && p.y > 0.2 && p.y < 0.8 {
                    inner = inner.max(e);
                }
            }
        }
        (max, inner)
    };
    [
        err(Scheme::C1(EdgeRule::CentroidLinear), GradientMethod::Global),
        err(Scheme::C2, method),
    ]
}

/// Franke's function from values only at n = 100, 200, 400 random points plus the corners,
/// eight point sets each: with the joint jet estimate and the guard the C² maximum error over
/// the whole square stays within 1.5× of C¹'s at every n, and on [0.2, 0.8]² too at n = 400.
/// Without the guard one set missed it (n = 100, seed 5: 3.2×; two points 0.003 from a hull
/// edge between slivers, see docs/MATH.md §6.3), and still does:
/// `c2_guard_joins_c1_only_where_c2_would_amplify` checks that.
#[test]
fn franke_values_only_c2_within_one_and_a_half_times_c1() {
    for n in [100usize, 200, 400] {
        for seed in 1u64..=8 {
            let [c1, c2] = franke_errors(n, seed, GradientMethod::Global);
            assert!(
                c1.0.is_finite() && c2.0.is_finite(),
                "{n}/{seed}: {c1:?} {c2:?}"
            );
            assert!(
                c2.0 <= 1.5 * c1.0,
                "n {n} seed {seed}: C² max {:.3} > 1.5 × C¹ max {:.3}",
                c2.0,
                c1.0
            );
            if n == 400 {
                assert!(
                    c2.1 <= 1.5 * c1.1,
                    "n {n} seed {seed}: C² interior {:.4} > 1.5 × C¹ interior {:.4}",
                    c2.1,
                    c1.1
                );
            }
        }
    }
}

/// The joint jet estimate against the local cubic fits it replaces, on the same point sets:
/// at n = 100 the worst ratio of the C² to the C¹ maximum error over eight point sets is
/// 1.27 with joint jets against 2.29 with local fits (with the guard, when this was written).
/// At n = 200 and 400 the local fits do as well or better (0.93 and 0.77 against 1.23 and
/// 1.11), both within the 1.5× of `franke_values_only_c2_within_one_and_a_half_times_c1`;
/// only the joint jets pass at every n.
#[test]
fn franke_joint_jets_beat_local_fits_near_the_hull() {
    for n in [100usize] {
        let (mut joint, mut local) = (0.0f64, 0.0f64);
        for seed in 1u64..=8 {
            let [c1, c2] = franke_errors(n, seed, GradientMethod::Global);
            let [_, l2] = franke_errors(n, seed, GradientMethod::Local);
            joint = joint.max(c2.0 / c1.0);
            local = local.max(l2.0 / c1.0);
        }
        assert!(
            joint < 0.75 * local,
            "n {n}: worst C²/C¹ {joint:.2} (joint) against {local:.2} (local)"
        );
    }
}

/// Two pairs of coincident lines at one vertex: at A = (0, −½), inside B = (−1, ½),
/// C = (0, −3/2), D = (1, −½), the split line of ABD (towards its centroid (0, −1/6)) lies on
/// the edge AC, and the split line of ABC (towards (−1/3, −½)) on the edge AD. The five cubes
/// of the ring correction at A then span three dimensions only, and every 4 × 4 minor
/// vanishes. The scheme must still be C² with sextic precision there, also when A is moved by
/// an ulp, which leaves the coincidences up to rounding.
#[test]
fn c2_ring_correction_with_two_pairs_of_coincident_lines_at_a_vertex() {
    let ulp = |x: f64, k: i64| f64::from_bits((x.to_bits() as i64 + k) as u64);
    let s = sextic();
    for a in [
        DVec2::new(0.0, -0.5),
        DVec2::new(5e-324, -0.5),
        DVec2::new(0.0, ulp(-0.5, 1)),
        DVec2::new(-5e-324, ulp(-0.5, -2)),
        DVec2::new(ulp(0.0, 3), ulp(-0.5, 3)),
    ] {
        let pts = vec![
            a,
            DVec2::new(-1.0, 0.5),
            DVec2::new(0.0, -1.5),
            DVec2::new(1.0, -0.5),
        ];
        let tri = Triangulation::delaunay(pts.clone()).unwrap();
        assert_eq!(tri.triangles().len(), 3, "{a}");
        let ct = CloughTocher::from_source(&tri, &s, Scheme::C2)
            .unwrap_or_else(|e| panic!("A = {a:?}: {e}"));
        // Sextic precision, checked at points spread over each triangle.
        let mut worst = 0.0f64;
        for t in tri.triangles() {
            let [p, q, r] = t.map(|i| pts[i]);
            for (u, v) in [
                (0.2, 0.3),
                (0.6, 0.1),
                (0.1, 0.8),
                (1.0 / 3.0, 1.0 / 3.0),
                (0.05, 0.05),
            ] {
                let x = p * (1.0 - u - v) + q * u + r * v;
                let (got, _) = ct.eval(x).unwrap();
                worst = worst.max((got - s.value(x)).abs());
            }
        }
        assert!(worst < 1e-10, "A = {a:?}: sextic error {worst:e}");
        // C² across the triangulation's edges for data that is not a sextic.
        let ct = CloughTocher::from_source(&tri, &Source::Franke, Scheme::C2).unwrap();
        let j = ct.edge_jumps(2, 4).unwrap();
        assert!(
            j[0] < 1e-12 && j[1] < 1e-10 && j[2] < 1e-7,
            "A = {a:?}: {j:?}"
        );
        // And from values alone (the vertex jets estimated).
        let values: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
        let (ct, _) =
            CloughTocher::from_values(&tri, &values, None, Scheme::C2, GradientMethod::Global)
                .unwrap_or_else(|e| panic!("A = {a:?}, values only: {e}"));
        for (p, v) in pts.iter().zip(&values) {
            let got = ct.value(*p).unwrap();
            assert!(
                (got - v).abs() < 1e-9 * (1.0 + v.abs()),
                "A = {a:?} at {p}: {got} vs {v}"
            );
        }
    }
}

/// The guard of the C² scheme (docs/MATH.md §6.3): where the C² join of an edge would
/// amplify the ends' disagreement more than `GUARD_FACTOR` times as much as a C¹ join, the
/// edge is joined C¹, and only there.
/// * Franke's function from values at the point set that failed without it (n = 100, seed 5):
///   the maximum error falls from 3.2× C¹'s to within 1.5×, and the edges joined C¹ are few
///   (at slivers along the hull, and where lines of a star nearly coincide inside).
/// * On them the interpolant is still C¹ (order-1 jumps at rounding level) but not C²; on
///   every other edge it is C².
/// * Consistent data move nothing: for a global sextic the guarded and strict interpolants
///   agree to rounding, so sextic precision and C² continuity are kept even on those edges.
#[test]
fn c2_guard_joins_c1_only_where_c2_would_amplify() {
    let s = Source::Franke;
    let pts = scattered(104, 5);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    let build = |scheme| {
        CloughTocher::from_values(&tri, &vals, None, scheme, GradientMethod::Global)
            .unwrap()
            .0
    };
    let c1 = build(Scheme::C1(EdgeRule::CentroidLinear));
    let guarded = build(Scheme::C2);
    let strict = guarded.with_c2_joins(C2Joins::Strict).unwrap();
    let max_err = |ct: &CloughTocher| {
        let mut m = 0.0f64;
        for i in 0..80 {
            for j in 0..80 {
                let p = DVec2::new(i as f64 / 79.0, j as f64 / 79.0);
                m = m.max((ct.value(p).unwrap() - s.value(p)).abs());
            }
        }
        m
    };
    let (e1, eg, es) = (max_err(&c1), max_err(&guarded), max_err(&strict));
    let c1_edges = guarded.c1_edges();
    println!(
        "n = 100, seed 5: max error C¹ {e1:.3}, C² guarded {eg:.3}, C² strict {es:.3}; {} of {} edges joined C¹",
        c1_edges.len(),
        tri.edges().len()
    );
    assert!(
        es > 2.0 * e1,
        "the strict C² no longer fails here: {es} against {e1}"
    );
    assert!(eg <= 1.5 * e1, "guarded C² {eg} > 1.5 × C¹ {e1}");
    assert!(!c1_edges.is_empty() && c1_edges.len() * 10 < tri.edges().len());
    // C¹ everywhere, C² off the listed edges, not C² on them.
    let mut largest_on_c1 = 0.0f64;
    for (edge, j) in guarded.edge_jumps_by_edge(2, 3).unwrap() {
        assert!(j[0] < 1e-12 && j[1] < 1e-8, "{edge:?}: {j:?}");
        if c1_edges.contains(&edge) {
            largest_on_c1 = largest_on_c1.max(j[2]);
        } else {
            assert!(j[2] < 1e-6, "{edge:?} is listed C² but jumps: {j:?}");
        }
    }
    assert!(largest_on_c1 > 1e-3, "{largest_on_c1}");
    // Both triangles at an edge make the same decision: C¹ across every edge of every Franke
    // set of `franke_values_only_c2_within_one_and_a_half_times_c1` at n = 100 and 200.
    for n in [100usize, 200] {
        for seed in 1u64..=8 {
            let pts = scattered(n + 4, seed);
            let tri = Triangulation::delaunay(pts.clone()).unwrap();
            let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
            let (ct, _) =
                CloughTocher::from_values(&tri, &vals, None, Scheme::C2, GradientMethod::Global)
                    .unwrap();
            let j = ct.edge_jumps(1, 3).unwrap();
            assert!(j[0] < 1e-12 && j[1] < 1e-8, "n {n} seed {seed}: {j:?}");
        }
    }
    // Consistent data: the guard moves nothing.
    let sx = sextic();
    let g = CloughTocher::from_source(&tri, &sx, Scheme::C2).unwrap();
    let st = g.with_c2_joins(C2Joins::Strict).unwrap();
    assert!(!g.c1_edges().is_empty());
    let mut diff = 0.0f64;
    for i in 0..40 {
        for j in 0..40 {
            let p = DVec2::new(i as f64 / 39.0, j as f64 / 39.0);
            diff = diff.max((g.value(p).unwrap() - st.value(p).unwrap()).abs());
        }
    }
    assert!(diff < 1e-9, "{diff}");
    assert!(g.edge_jumps(2, 3).unwrap()[2] < 1e-6);
}

/// The C¹ join's ring forms (docs/MATH.md §6.3, the guard), at random edges with one
/// triangle on each side: the two sides' forms have X(ê) = 1 and the same derivative across
/// the edge (so rows 0 and 1 along it agree: C¹), and since the C² form is one member of
/// their family and the C¹ form minimises the amplification, it never amplifies more.
#[test]
fn c1_ring_forms_join_c1_and_never_amplify_more_than_c2() {
    let mut rng = Rng(99);
    let mut tested = 0;
    for _ in 0..2000 {
        let mut pt = || DVec2::new(rng.next() * 2.0 - 1.0, rng.next() * 2.0 - 1.0);
        let (p, q, r, n) = (pt(), pt(), pt(), pt());
        let side = |x: DVec2| (q - p).perp_dot(x - p);
        // Lines at least 0.05 rad apart: closer, the forms cancel and rounding grows as the
        // inverse cube of the angle.
        let sine = |x: DVec2| side(x) / ((q - p).length() * (x - p).length());
        if side(r) * side(n) >= 0.0 || sine(r).abs() < 0.05 || sine(n).abs() < 0.05 {
            continue;
        }
        let Ok((c2_form, _)) = ring_form(p, q, r, Some(n)) else {
            continue;
        };
        let (Some((x_r, b)), Some((x_n, b2))) =
            (c1_ring_forms(p, q, r, n), c1_ring_forms(p, q, n, r))
        else {
            continue;
        };
        tested += 1;
        assert!((b - b2).abs() <= 1e-12 * b, "{b} {b2}");
        let e = (q - p).normalize();
        let (ar, br) = along_and_across(&x_r, e);
        let (an, bn) = along_and_across(&x_n, e);
        assert!(
            (ar - 1.0).abs() < 1e-9 && (an - 1.0).abs() < 1e-9,
            "{ar} {an}"
        );
        assert!((br - bn).abs() < 1e-9 * (1.0 + br.abs()), "{br} {bn}");
        // The C² form is in the family: the same value and derivative on both sides too.
        let (a2, b2c) = along_and_across(&c2_form, e);
        assert!(a2.abs() > 0.0 && b2c.is_finite());
        let a = ring_amplification(&c2_form, p, q, r, n);
        assert!(b <= a * (1.0 + 1e-9), "C¹ join amplifies {b} > C² {a}");
    }
    assert!(tested > 400, "{tested}");
}

/// The maximum errors on an 80 × 80 grid of [0, 1]² of C¹ (centroid-linear), of C² with the
/// guard only (the joint jets as estimated) and of the default C² (with the safeguard), from
/// the values of `f` at a set of the test family, and the default C² interpolant.
fn family_errors(
    g: crate::triangle::scattered::families::Generator,
    f: crate::triangle::scattered::families::TestFunction,
    n: usize,
    seed: u64,
) -> ([f64; 3], CloughTocher) {
    let pts = g.points(n, seed);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let vals: Vec<f64> = pts.iter().map(|p| f.value(*p)).collect();
    let max_err = |ct: &CloughTocher| {
        let mut m = 0.0f64;
        for i in 0..80 {
            for j in 0..80 {
                let p = DVec2::new(i as f64 / 79.0, j as f64 / 79.0);
                m = m.max((ct.value(p).unwrap_or(f64::INFINITY) - f.value(p)).abs());
            }
        }
        m
    };
    let c1 = CloughTocher::from_values(
        &tri,
        &vals,
        None,
        Scheme::C1(EdgeRule::CentroidLinear),
        GradientMethod::Global,
    )
    .unwrap()
    .0;
    let (jets, _) =
        CloughTocher::vertex_jets(&tri, &vals, None, Scheme::C2, GradientMethod::Global).unwrap();
    let second = CloughTocher::edge_second_from_jets(&tri, &jets).unwrap();
    let bare = CloughTocher::c2(&tri, &jets, &second).unwrap();
    let c2 = CloughTocher::from_values(&tri, &vals, None, Scheme::C2, GradientMethod::Global)
        .unwrap()
        .0;
    ([max_err(&c1), max_err(&bare), max_err(&c2)], c2)
}

/// The safeguard on a set where the guarded C² scheme fails by far (Gaussian clusters,
/// n = 50, the gentle hill: 5.8× C¹'s maximum error): triangles stray, their vertices are
/// guided, the error falls by more than half, and the interpolant still interpolates and is
/// C² across every edge the guard does not list (C¹ on those).
#[test]
fn c2_safeguard_guides_straying_triangles_and_keeps_c2() {
    use crate::triangle::scattered::families::{Generator, TestFunction};
    let (g, f) = (Generator::Clustered, TestFunction::Gentle);
    let ([c1, bare, c2], ct) = family_errors(g, f, 50, 2);
    assert!(bare > 3.0 * c1, "the guard alone: {bare} against C¹ {c1}");
    assert!(c2 < 0.5 * bare, "with the safeguard {c2}, without {bare}");
    let fb = ct.c2_fallback().expect("the safeguard ran");
    assert!(
        !fb.triangles.is_empty() && !fb.guided.is_empty() && fb.passes >= 1,
        "{fb:?}"
    );
    let pts = g.points(50, 2);
    for p in &pts {
        let v = ct.value(*p).unwrap();
        assert!((v - f.value(*p)).abs() < 1e-10, "at {p}: {v}");
    }
    let scale = pts.iter().map(|p| f.value(*p).abs()).fold(0.0, f64::max);
    for (e, jumps) in ct.edge_jumps_by_edge(2, 5).unwrap() {
        assert!(
            jumps[0] < 1e-10 * scale && jumps[1] < 1e-7 * scale,
            "{e:?}: {jumps:?}"
        );
        if !ct.c1_edges().contains(&e) {
            assert!(jumps[2] < 1e-5 * scale, "{e:?} not listed as C¹: {jumps:?}");
        }
    }
}

/// Cubic data from values: the joint jets are exact, no triangle strays, nothing is guided,
/// and the cubic is reproduced.
#[test]
fn c2_safeguard_leaves_cubic_data_alone() {
    let s = cubic();
    let pts = scattered(60, 11);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    let (ct, _) =
        CloughTocher::from_values(&tri, &vals, None, Scheme::C2, GradientMethod::Global).unwrap();
    let fb = ct.c2_fallback().expect("the safeguard ran");
    assert!(
        fb.triangles.is_empty() && fb.guided.is_empty() && fb.passes == 0,
        "{fb:?}"
    );
    let mut r = Rng(5);
    for _ in 0..200 {
        let p = r.point();
        if let Some(v) = ct.value(p) {
            assert!(
                (v - s.value(p)).abs() < 1e-9,
                "at {p}: {v} vs {}",
                s.value(p)
            );
        }
    }
}

/// A third of the test family of docs/MATH.md §6.3 (every generator and every function at
/// n = 50 and 200, seed 1; the whole family is `benches/c2_families.rs`): the safeguard makes
/// no set fail 1.5× C¹'s maximum error that the guard alone kept within it, and leaves fewer
/// sets beyond the bound.
#[test]
fn c2_safeguard_on_a_third_of_the_test_family() {
    use crate::triangle::scattered::families::{Generator, TestFunction};
    let (mut before, mut after, mut sets) = (0, 0, 0);
    for g in Generator::ALL {
        for f in TestFunction::ALL {
            for n in [50usize, 200] {
                let ([c1, bare, c2], _) = family_errors(g, f, n, 1);
                let name = format!("{} {} n = {n}", g.name(), f.name());
                assert!(c2.is_finite() && c1.is_finite(), "{name}");
                if bare <= 1.5 * c1 {
                    assert!(c2 <= 1.5 * c1, "{name}: {c2} > 1.5 × {c1}, passed before");
                }
                before += usize::from(bare > 1.5 * c1);
                after += usize::from(c2 > 1.5 * c1);
                sets += 1;
            }
        }
    }
    assert_eq!(sets, 84);
    assert!(
        after < before,
        "beyond 1.5×: {after} with the safeguard, {before} without"
    );
}

/// The leave-one-out check: cubic data are predicted exactly by C² (its local jets are exact)
/// and not by C¹ (quadratic precision), so C² wins; the points predicted are interior ones, at
/// most as many as asked for.
#[test]
fn leave_one_out_favours_c2_on_cubic_data() {
    let s = cubic();
    let pts = scattered(200, 9);
    let tri = Triangulation::delaunay(pts.clone()).unwrap();
    let vals: Vec<f64> = pts.iter().map(|p| s.value(*p)).collect();
    let loo = CloughTocher::leave_one_out(&tri, &vals, 20).unwrap();
    assert!(loo.points >= 15 && loo.points <= 20, "{loo:?}");
    assert!(loo.c2 < 1e-8 && loo.c1 > 1e-5, "{loo:?}");
    assert!(CloughTocher::leave_one_out(&tri, &vals[1..], 20).is_err());
}
