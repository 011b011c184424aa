//! Tests of the patch type: every formula against an independent route.

use super::*;
use glam::DVec3;
use proptest::prelude::*;

fn patch_from(n: usize, vals: &[f64]) -> TrianglePatch<f64> {
    TrianglePatch::new(n, vals[..ordinate_count(n)].to_vec()).unwrap()
}

fn bary(a: f64, b: f64) -> Bary {
    DVec3::new(a, b, 1.0 - a - b)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn index_order_is_the_fixed_one() {
    assert_eq!(
        multi_indices(2),
        vec![
            [2, 0, 0],
            [1, 1, 0],
            [0, 2, 0],
            [1, 0, 1],
            [0, 1, 1],
            [0, 0, 2]
        ]
    );
    for n in 0..12 {
        let all = multi_indices(n);
        assert_eq!(all.len(), ordinate_count(n));
        for (pos, a) in all.iter().enumerate() {
            assert_eq!(index(n, a[1], a[2]), pos);
            assert_eq!(index_of(n, *a), Some(pos));
            assert_eq!(multi_index(n, pos), Some(*a));
        }
        assert_eq!(multi_index(n, ordinate_count(n)), None);
    }
    assert_eq!(index_of(3, [1, 1, 0]), None);
}

#[test]
fn bernstein_basis_is_explicit_and_a_partition_of_unity() {
    let u = bary(0.2, 0.3);
    for n in 0..10 {
        let b = bernstein_all(n, u);
        let s: f64 = b.iter().sum();
        assert!(close(s, 1.0, 1e-14));
        for (pos, [i, j, k]) in multi_indices(n).into_iter().enumerate() {
            let e =
                trinomial([i, j, k]) * u.x.powi(i as i32) * u.y.powi(j as i32) * u.z.powi(k as i32);
            assert!(close(b[pos], e, 1e-13), "n={n} {i},{j},{k}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn de_casteljau_equals_bernstein_sum(
        n in 0usize..10,
        vals in proptest::collection::vec(-5.0f64..5.0, 66),
        a in -0.5f64..1.5, b in -0.5f64..1.5,
    ) {
        let p = patch_from(n, &vals);
        let u = bary(a, b);
        prop_assert!(close(p.eval(u), p.eval_sum(u), 1e-11));
    }

    #[test]
    fn elevation_preserves_values(
        n in 0usize..8, r in 0usize..4,
        vals in proptest::collection::vec(-5.0f64..5.0, 45),
        a in -0.5f64..1.5, b in -0.5f64..1.5,
    ) {
        let p = patch_from(n, &vals);
        let e = p.elevate(r).unwrap();
        prop_assert_eq!(e.degree(), n + r);
        let u = bary(a, b);
        prop_assert!(close(p.eval(u), e.eval_sum(u), 1e-11));
    }

    #[test]
    fn blossom_is_symmetric_multiaffine_and_diagonal(
        n in 1usize..7,
        vals in proptest::collection::vec(-5.0f64..5.0, 36),
        args in proptest::collection::vec((-1.0f64..2.0, -1.0f64..2.0), 7),
        s in -1.0f64..2.0,
    ) {
        let p = patch_from(n, &vals);
        let args: Vec<Bary> = args.iter().take(n).map(|&(a, b)| bary(a, b)).collect();
        let v = p.blossom(&args).unwrap();
        // Symmetry: reversing and rotating the arguments.
        let mut rev = args.clone();
        rev.reverse();
        prop_assert!(close(v, p.blossom(&rev).unwrap(), 1e-10));
        let mut rot = args.clone();
        rot.rotate_left(1);
        prop_assert!(close(v, p.blossom(&rot).unwrap(), 1e-10));
        // Affine in the first argument.
        let other = bary(0.3, -0.4);
        let mut mixed = args.clone();
        mixed[0] = args[0] * (1.0 - s) + other * s;
        let mut at_other = args.clone();
        at_other[0] = other;
        let lhs = p.blossom(&mixed).unwrap();
        let rhs = v * (1.0 - s) + p.blossom(&at_other).unwrap() * s;
        prop_assert!(close(lhs, rhs, 1e-10));
        // Diagonal.
        let u = args[0];
        prop_assert!(close(p.blossom(&vec![u; n]).unwrap(), p.eval_sum(u), 1e-10));
    }

    #[test]
    fn derivative_routes_agree_with_finite_differences(
        n in 0usize..8, r in 0usize..4,
        vals in proptest::collection::vec(-2.0f64..2.0, 36),
        a in 0.0f64..1.0, b in 0.0f64..1.0,
        da in -1.0f64..1.0, db in -1.0f64..1.0,
    ) {
        let p = patch_from(n, &vals);
        let u = bary(a, b);
        let d = DVec3::new(da, db, -da - db);
        let d35 = p.derivative(u, d, r);
        let d36 = p.derivative_36(u, d, r);
        let scale = falling_factorial(n, r.min(n)) * 2.0 * (1.0 + d.abs().max_element()).powi(r as i32);
        prop_assert!((d35 - d36).abs() <= 1e-11 * scale, "{d35} vs {d36}");
        prop_assert!((p.mixed_derivative(u, &vec![d; r]) - d35).abs() <= 1e-11 * scale);
        prop_assert!((p.derivative_patch(d, r).eval_sum(u) - d35).abs() <= 1e-11 * scale);
        // Finite differences of X(u + s d): the central first and second differences of a
        // polynomial of degree n in s have truncation error h²/6·|X'''| and h²/12·|X''''|, and
        // rounding error about ε·|X|/h resp. ε·|X|/h²; h = 1e−3 keeps both below 1e−5 here
        // (|X| ≤ 2, |derivatives| ≤ n!/(n−r)!·2·2^r for these nets).
        let h = 1e-3;
        let f = |s: f64| p.eval(u + d * s);
        if r == 1 {
            let fd = (f(h) - f(-h)) / (2.0 * h);
            prop_assert!((fd - d35).abs() <= 1e-5 * scale * 100.0, "{fd} vs {d35}");
        } else if r == 2 {
            let fd = (f(h) - 2.0 * f(0.0) + f(-h)) / (h * h);
            prop_assert!((fd - d35).abs() <= 1e-5 * scale * 100.0, "{fd} vs {d35}");
        }
    }

    #[test]
    fn subdivision_reproduces_the_polynomial(
        n in 0usize..7,
        vals in proptest::collection::vec(-5.0f64..5.0, 36),
        a in 0.05f64..0.6, b in 0.05f64..0.35,
        x in 0.0f64..1.0, y in 0.0f64..1.0,
    ) {
        let p = patch_from(n, &vals);
        let u = bary(a, b);
        let pieces = p.subdivide(u);
        let q = bary(x * 0.5, y * 0.5);
        // Piece m has vertex m replaced by U: its point q maps to q_m·U + the others.
        for (m, piece) in pieces.iter().enumerate() {
            let mut img = DVec3::ZERO;
            for c in 0..3 {
                let vtx = if c == m { u } else { VERTICES[c] };
                img += vtx * q[c];
            }
            prop_assert!(close(piece.eval(q), p.eval(img), 1e-10));
            let rp = p.reparametrize(
                if m == 0 { u } else { VERTICES[0] },
                if m == 1 { u } else { VERTICES[1] },
                if m == 2 { u } else { VERTICES[2] },
            );
            for (s, t) in piece.points().iter().zip(rp.points()) {
                prop_assert!(close(*s, *t, 1e-10));
            }
        }
    }
}

#[test]
fn ordinates_are_blossom_values_at_vertices() {
    let vals: Vec<f64> = (0..15).map(|i| (i as f64 * 0.7).sin()).collect();
    let p = patch_from(4, &vals);
    for (pos, [i, j, k]) in multi_indices(4).into_iter().enumerate() {
        let mut args = vec![VERTICES[0]; i];
        args.extend(vec![VERTICES[1]; j]);
        args.extend(vec![VERTICES[2]; k]);
        assert!(close(p.blossom(&args).unwrap(), vals[pos], 1e-14));
    }
    assert!(matches!(
        p.blossom(&[VERTICES[0]]),
        Err(Error::Count { .. })
    ));
}

#[test]
fn boundary_and_cross_boundary_curves() {
    let vals: Vec<f64> = (0..21).map(|i| (i as f64 * 1.3).cos()).collect();
    let p = patch_from(5, &vals);
    for t in [0.0, 0.25, 0.8, 1.0] {
        let on = [
            DVec3::new(0.0, 1.0 - t, t),
            DVec3::new(t, 0.0, 1.0 - t),
            DVec3::new(1.0 - t, t, 0.0),
        ];
        for e in 0..3 {
            let c = p.boundary_curve(e).unwrap();
            assert!(close(c.eval(t), p.eval(on[e]), 1e-13), "edge {e} t {t}");
            let d = DVec3::new(-0.5, -0.3, 0.8);
            for r in 0..=5 {
                let cb = p.cross_boundary_derivative(e, d, r).unwrap();
                assert_eq!(cb.degree(), 5 - r);
                assert!(close(cb.eval(t), p.derivative(on[e], d, r), 1e-11));
            }
        }
    }
    assert!(p.boundary_curve(3).is_err());
}

#[test]
fn edge_subdivision() {
    let vals: Vec<f64> = (0..10).map(|i| i as f64 * i as f64 - 3.0).collect();
    let d = Domain::new(DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.5, 1.5)).unwrap();
    let p = TrianglePatch::with_domain(3, vals, d).unwrap();
    for e in 0..3 {
        let [a, b] = p.subdivide_edge(e, 0.3).unwrap();
        let (da, db) = (*a.domain().unwrap(), *b.domain().unwrap());
        assert!((da.signed_area2() + db.signed_area2() - d.signed_area2()).abs() < 1e-12);
        let start = d.vertices()[edge_perm(e).unwrap()[0]];
        assert!(da.contains(start, 1e-12));
        for q in [bary(0.2, 0.3), bary(0.6, 0.1), bary(0.1, 0.1)] {
            for piece in [&a, &b] {
                let x = piece.domain().unwrap().cartesian(q);
                assert!(close(piece.eval(q), p.eval_at(x).unwrap(), 1e-12));
            }
        }
    }
}

#[test]
fn domain_conversions_and_degenerate_error() {
    let d = Domain::new(
        DVec2::new(1.0, 1.0),
        DVec2::new(4.0, 2.0),
        DVec2::new(2.0, 5.0),
    )
    .unwrap();
    let p = DVec2::new(2.2, 2.9);
    let b = d.barycentric(p);
    assert!((b.x + b.y + b.z - 1.0).abs() < 1e-15);
    assert!((d.cartesian(b) - p).length() < 1e-14);
    for (m, v) in d.vertices().iter().enumerate() {
        assert!((d.barycentric(*v) - VERTICES[m]).abs().max_element() < 1e-15);
    }
    let v = DVec2::new(0.3, -0.7);
    let dir = d.direction(v);
    assert!(dir.element_sum().abs() < 1e-15);
    assert!((d.vector(dir) - v).length() < 1e-15);
    let e = Domain::new(DVec2::ZERO, DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0)).unwrap_err();
    assert!(matches!(e, Error::Degenerate(_)), "{e}");
    assert!(e.to_string().contains("collinear"));
    assert!(Domain::new(DVec2::ZERO, DVec2::NAN, DVec2::X).is_err());
}

#[test]
fn linear_precision_and_gradient() {
    // The ordinates f(abscissa) of an affine f give f itself (linear precision), at any degree.
    let d = Domain::new(
        DVec2::new(0.0, 0.0),
        DVec2::new(3.0, 0.5),
        DVec2::new(1.0, 2.0),
    )
    .unwrap();
    let f = |p: DVec2| 2.0 * p.x - 3.0 * p.y + 0.5;
    for n in 1..6 {
        let tmp = TrianglePatch::with_domain(n, vec![0.0; ordinate_count(n)], d).unwrap();
        let vals: Vec<f64> = tmp.abscissae().unwrap().into_iter().map(f).collect();
        let p = TrianglePatch::with_domain(n, vals, d).unwrap();
        let q = DVec2::new(1.2, 0.9);
        assert!(close(p.eval_at(q).unwrap(), f(q), 1e-13));
        let g = p.gradient(d.barycentric(q)).unwrap();
        assert!(close(g[0], 2.0, 1e-13) && close(g[1], -3.0, 1e-13), "{g:?}");
    }
    let no = TrianglePatch::new(1, vec![0.0; 3]).unwrap();
    assert!(no.eval_at(DVec2::ZERO).is_err());
}

#[test]
fn permutation_keeps_the_polynomial_and_rejects_bad_input() {
    let vals: Vec<f64> = (0..10).map(|i| (i as f64).sqrt()).collect();
    let p = patch_from(3, &vals);
    let q = p.permuted([2, 0, 1]).unwrap();
    let u = bary(0.2, 0.5);
    assert!(close(q.eval(DVec3::new(u.z, u.x, u.y)), p.eval(u), 1e-14));
    assert!(p.permuted([0, 0, 1]).is_err());
}

#[test]
fn bad_input_is_a_typed_error() {
    assert!(matches!(
        TrianglePatch::new(2, vec![0.0; 5]),
        Err(Error::Count { .. })
    ));
    assert!(matches!(
        TrianglePatch::new(1, vec![0.0, f64::NAN, 1.0]),
        Err(Error::NonFinite(_))
    ));
    assert!(TrianglePatch::<f64>::new(2000, vec![]).is_err());
}

#[test]
fn point_valued_patches_work() {
    let pts: Vec<DVec3> = multi_indices(2)
        .into_iter()
        .map(|[i, j, k]| DVec3::new(i as f64, j as f64 * 2.0, (k * k) as f64))
        .collect();
    let p = TrianglePatch::new(2, pts).unwrap();
    let u = bary(0.3, 0.3);
    assert!((p.eval(u) - p.eval_sum(u)).length() < 1e-14);
    let levels = p.de_casteljau_levels(u);
    assert_eq!(levels.len(), 3);
    assert_eq!(levels[2][0], p.eval(u));
}
