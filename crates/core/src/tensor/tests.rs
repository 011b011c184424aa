use super::*;
use crate::bernstein::bernstein;
use crate::curve::RationalCurve;
use glam::DVec3;
use proptest::prelude::*;

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol * (1.0 + a.length().max(b.length()))
}

/// A random net with K ∈ 1..=3 parameters and degrees 0..=3.
fn net() -> impl Strategy<Value = TensorNet<DVec3>> {
    proptest::collection::vec(0usize..4, 1..4).prop_flat_map(|deg| {
        let n: usize = deg.iter().map(|d| d + 1).product();
        proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0), n).prop_map(
            move |v| {
                TensorNet::new(
                    deg.clone(),
                    v.into_iter().map(|(x, y, z)| DVec3::new(x, y, z)).collect(),
                )
                .unwrap()
            },
        )
    })
}

fn params(k: usize, seed: &[f64]) -> Vec<f64> {
    seed[..k].to_vec()
}

/// The explicit sum with single Bernstein polynomials (independent of both evaluators).
fn naive_eval(net: &TensorNet<DVec3>, u: &[f64]) -> DVec3 {
    (0..net.points().len()).fold(DVec3::ZERO, |acc, f| {
        let idx = net.multi_index(f);
        let w: f64 = idx
            .iter()
            .zip(net.degree())
            .zip(u)
            .map(|((&i, &n), &t)| bernstein(n, i, t))
            .product();
        acc + net.points()[f] * w
    })
}

fn permutations(k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![vec![]];
    }
    let mut out = Vec::new();
    for p in permutations(k - 1) {
        for pos in 0..=p.len() {
            let mut q = p.clone();
            q.insert(pos, k - 1);
            out.push(q);
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn evaluators_agree_in_every_order(n in net(), seed in proptest::collection::vec(-0.3f64..1.3, 3)) {
        let u = params(n.params(), &seed);
        let a = n.eval(&u).unwrap();
        prop_assert!(close(a, naive_eval(&n, &u), 1e-12));
        prop_assert!(close(a, n.eval_basis(&u).unwrap(), 1e-12));
        for order in permutations(n.params()) {
            prop_assert!(close(a, n.eval_in_order(&u, &order).unwrap(), 1e-12));
        }
    }

    #[test]
    fn partials_match_finite_differences(n in net(), seed in proptest::collection::vec(0.1f64..0.9, 3),
                                         dir in 0usize..3) {
        let k = n.params();
        let dir = dir % k;
        let u = params(k, &seed);
        let mut orders = vec![0; k];
        orders[dir] = 1;
        let d = n.partial_at(&u, &orders).unwrap();
        // Central difference: error O(h²)·|X'''| ≤ 1e-8 for these nets.
        let h = 1e-5;
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[dir] += h;
        dn[dir] -= h;
        let fd = (n.eval(&up).unwrap() - n.eval(&dn).unwrap()) / (2.0 * h);
        prop_assert!((fd - d).length() < 1e-6 * (1.0 + d.length()), "{fd} vs {d}");
        // Against the hodograph of the curve through the fiber at u (independent route).
        let mut curve_net = n.clone();
        let mut alive: Vec<usize> = (0..k).collect();
        for e in (0..k).rev() {
            if e != dir {
                curve_net = curve_net.contract(e, u[e]).unwrap();
                alive.remove(e);
            }
        }
        let c = BezierCurve::new(curve_net.points().to_vec()).unwrap();
        prop_assert!(close(c.derivative_at(u[dir], 1), d, 1e-11));
        // Second derivative against the curve too.
        orders[dir] = 2;
        prop_assert!(close(c.derivative_at(u[dir], 2), n.partial_at(&u, &orders).unwrap(), 1e-10));
    }

    #[test]
    fn mixed_partial_commutes_and_matches_fd(n in net(), seed in proptest::collection::vec(0.1f64..0.9, 3)) {
        prop_assume!(n.params() >= 2);
        let u = params(n.params(), &seed);
        let mut o = vec![0; n.params()];
        o[0] = 1;
        o[1] = 1;
        let d = n.partial_at(&u, &o).unwrap();
        let h = 1e-4;
        let at = |a: f64, b: f64| {
            let mut v = u.clone();
            v[0] += a;
            v[1] += b;
            n.eval(&v).unwrap()
        };
        let fd = (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4.0 * h * h);
        prop_assert!((fd - d).length() < 1e-5 * (1.0 + d.length()));
    }

    #[test]
    fn blossom_symmetric_multiaffine_diagonal(n in net(), seed in proptest::collection::vec(-0.5f64..1.5, 9),
                                              lam in 0.0f64..1.0, x in -1.0f64..2.0) {
        let args: Vec<Vec<f64>> = n.degree().iter().enumerate()
            .map(|(d, &deg)| seed[3 * d..3 * d + deg].to_vec()).collect();
        let b = n.blossom(&args).unwrap();
        // Symmetric within a direction.
        let mut rev = args.clone();
        for a in rev.iter_mut() { a.reverse(); }
        prop_assert!(close(b, n.blossom(&rev).unwrap(), 1e-11));
        // Affine in each argument.
        for d in 0..n.params() {
            if args[d].is_empty() { continue; }
            let mut a1 = args.clone();
            a1[d][0] = x;
            let mut a2 = args.clone();
            a2[d][0] = (1.0 - lam) * args[d][0] + lam * x;
            let lhs = n.blossom(&a2).unwrap();
            let rhs = b * (1.0 - lam) + n.blossom(&a1).unwrap() * lam;
            prop_assert!(close(lhs, rhs, 1e-10));
        }
        // Diagonal = evaluation.
        let u: Vec<f64> = (0..n.params()).map(|d| seed[3 * d]).collect();
        let diag: Vec<Vec<f64>> = n.degree().iter().zip(&u).map(|(&deg, &t)| vec![t; deg]).collect();
        prop_assert!(close(n.blossom(&diag).unwrap(), n.eval(&u).unwrap(), 1e-11));
        // Partial blossoms compose: polar(first half) then blossom of the rest.
        let first: Vec<Vec<f64>> = args.iter().map(|a| a[..a.len() / 2].to_vec()).collect();
        let rest: Vec<Vec<f64>> = args.iter().map(|a| a[a.len() / 2..].to_vec()).collect();
        let p = n.polar(&first).unwrap();
        prop_assert!(close(p.blossom(&rest).unwrap(), b, 1e-11));
    }

    #[test]
    fn subpatch_and_elevation_preserve_the_map(n in net(), seed in proptest::collection::vec(-0.2f64..1.2, 9),
                                                r in 0usize..3, dir in 0usize..3) {
        let k = n.params();
        let ranges: Vec<(f64, f64)> = (0..k).map(|d| (seed[3 * d], seed[3 * d + 1])).collect();
        let x: Vec<f64> = (0..k).map(|d| seed[3 * d + 2]).collect();
        let s = n.subpatch(&ranges).unwrap();
        let y: Vec<f64> = ranges.iter().zip(&x).map(|(&(a, b), &t)| a + (b - a) * t).collect();
        prop_assert!(close(s.eval(&x).unwrap(), n.eval(&y).unwrap(), 1e-10));
        let dir = dir % k;
        let e = n.elevate(dir, r).unwrap();
        prop_assert_eq!(e.degree()[dir], n.degree()[dir] + r);
        prop_assert!(close(e.eval(&x).unwrap(), n.eval(&x).unwrap(), 1e-11));
    }

    #[test]
    fn multiply_is_pointwise(a in net(), seed in proptest::collection::vec(-0.3f64..1.3, 3),
                             c in proptest::collection::vec(-2.0f64..2.0, 64)) {
        let k = a.params();
        let deg: Vec<usize> = (0..k).map(|d| (d + 1) % 3).collect();
        let cnt: usize = deg.iter().map(|d| d + 1).product();
        let s = TensorNet::new(deg, c[..cnt].to_vec()).unwrap();
        let p = multiply(&s, &a).unwrap();
        let u = params(k, &seed);
        let lhs = p.eval(&u).unwrap();
        let rhs = a.eval(&u).unwrap() * s.eval(&u).unwrap();
        prop_assert!(close(lhs, rhs, 1e-11));
    }

    #[test]
    fn rational_is_projection_and_derivative_is_right(n in net(),
            w in proptest::collection::vec(0.2f64..3.0, 64),
            seed in proptest::collection::vec(0.1f64..0.9, 3), dir in 0usize..3) {
        let k = n.params();
        let cnt = n.points().len();
        let r = RationalTensorNet::new(n.degree().to_vec(), n.points().to_vec(), w[..cnt].to_vec()).unwrap();
        let u = params(k, &seed);
        // Projection of the homogeneous form equals Σωb B / Σω B computed naively.
        let num = (0..cnt).fold(DVec3::ZERO, |acc, f| {
            let idx = n.multi_index(f);
            let b: f64 = idx.iter().zip(n.degree()).zip(&u).map(|((&i, &d), &t)| bernstein(d, i, t)).product();
            acc + n.points()[f] * (w[f] * b)
        });
        let den: f64 = (0..cnt).map(|f| {
            let idx = n.multi_index(f);
            let b: f64 = idx.iter().zip(n.degree()).zip(&u).map(|((&i, &d), &t)| bernstein(d, i, t)).product();
            w[f] * b
        }).sum();
        let x = r.eval(&u).unwrap();
        prop_assert!(close(x, num / den, 1e-11));
        // First and mixed partials against central differences.
        let dir = dir % k;
        let mut o = vec![0; k];
        o[dir] = 1;
        let d = r.partial_at(&u, &o).unwrap();
        let h = 1e-5;
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[dir] += h;
        dn[dir] -= h;
        let fd = (r.eval(&up).unwrap() - r.eval(&dn).unwrap()) / (2.0 * h);
        prop_assert!((fd - d).length() < 1e-5 * (1.0 + d.length()), "{fd} vs {d}");
        o[dir] = 2;
        let d2 = r.partial_at(&u, &o).unwrap();
        let o1: Vec<usize> = (0..k).map(|e| usize::from(e == dir)).collect();
        let fd2 = (r.partial_at(&up, &o1).unwrap() - r.partial_at(&dn, &o1).unwrap()) / (2.0 * h);
        prop_assert!((fd2 - d2).length() < 1e-4 * (1.0 + d2.length()), "{fd2} vs {d2}");
    }
}

#[test]
fn rational_one_parameter_net_is_the_rational_curve() {
    let pts = vec![
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.5),
        DVec3::new(0.0, 1.0, 1.0),
        DVec3::new(-1.0, 2.0, 0.0),
    ];
    let w = vec![1.0, 0.5, 2.0, 1.5];
    let c = RationalCurve::new(pts.clone(), w.clone()).unwrap();
    let r = RationalTensorNet::new(vec![3], pts, w).unwrap();
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        assert!(close(c.eval(t), r.eval(&[t]).unwrap(), 1e-14));
        for k in 0..4 {
            assert!(close(
                c.derivative_at(t, k),
                r.partial_at(&[t], &[k]).unwrap(),
                1e-10
            ));
        }
    }
}

#[test]
fn index_order_is_row_major_last_fastest() {
    // b_{i,j,k} = (i, j, k): the point at flat index (i*(m+1)+j)*(n+1)+k.
    let deg = vec![2, 1, 3];
    let mut pts = Vec::new();
    for i in 0..=2 {
        for j in 0..=1 {
            for k in 0..=3 {
                pts.push(DVec3::new(i as f64, j as f64, k as f64));
            }
        }
    }
    let n = TensorNet::new(deg, pts).unwrap();
    assert_eq!(n.point(&[2, 0, 1]), DVec3::new(2.0, 0.0, 1.0));
    assert_eq!(n.flat_index(&[1, 1, 2]), (2 + 1) * 4 + 2);
    assert_eq!(n.multi_index(14), vec![1, 1, 2]);
    // Linear precision: this net is the map (u, v, w) ↦ (2u, v, 3w).
    let x = n.eval(&[0.25, 0.5, 0.125]).unwrap();
    assert!(close(x, DVec3::new(0.5, 0.5, 0.375), 1e-15));
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(
        TensorNet::new(vec![1, 1], vec![0.0f64; 3]),
        Err(Error::Count { .. })
    ));
    assert!(matches!(
        TensorNet::new(vec![1], vec![0.0, f64::NAN]),
        Err(Error::NonFinite(_))
    ));
    assert!(matches!(
        TensorNet::new(vec![bernstein::MAX_DEGREE + 1], vec![0.0f64; 2]),
        Err(Error::TooLarge { .. })
    ));
    assert!(matches!(
        TensorNet::new(vec![1000, 1000, 1000], vec![0.0f64; 2]),
        Err(Error::TooLarge { .. })
    ));
    let n = TensorNet::new(vec![1, 2], vec![0.0f64; 6]).unwrap();
    assert!(n.eval(&[0.5]).is_err());
    assert!(n.blossom(&[vec![0.5], vec![0.5]]).is_err());
    assert!(n.polar(&[vec![0.5, 0.2], vec![]]).is_err());
    assert!(n.contract(2, 0.5).is_err());
    assert!(n.elevate(5, 1).is_err());
    assert!(n.eval_in_order(&[0.1, 0.2], &[0, 0]).is_err());
    assert!(n.subpatch(&[(0.0, f64::INFINITY), (0.0, 1.0)]).is_err());
    assert!(matches!(
        RationalTensorNet::new(vec![1], vec![0.0, 1.0], vec![1.0, -1.0]),
        Err(Error::Weight(_))
    ));
    assert!(RationalTensorNet::new(vec![1], vec![0.0, 1.0], vec![1.0]).is_err());
    let s = TensorNet::new(vec![1], vec![1.0, 2.0]).unwrap();
    assert!(matches!(multiply(&s, &n), Err(Error::Shape(_))));
}
