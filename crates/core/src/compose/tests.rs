use super::*;
use crate::tensor::{RationalTensorNet, TensorMap, TensorNet};
use glam::{DVec2, DVec3};
use proptest::prelude::*;

fn rel_close(a: DVec3, b: DVec3, scale: f64, tol: f64) -> bool {
    (a - b).length() <= tol * scale.max(1.0)
}

fn max_norm(pts: &[DVec3]) -> f64 {
    pts.iter().map(|p| p.length()).fold(0.0, f64::max)
}

/// A random composition case: outer K ∈ 1..=3 (degrees ≤ 5 for K ≤ 2, ≤ 3 for K = 3), inner
/// J ∈ 1..=2 (degree ≤ 5 for curves, ≤ 3 for surfaces), inner points in [−0.1, 1.1]^K, and
/// weights (used when the flags say rational).
#[derive(Debug, Clone)]
struct Case {
    outer: TensorMap<DVec3>,
    inner: InnerMap,
}

fn case(max_outer: usize, max_inner: usize) -> impl Strategy<Value = Case> {
    (1usize..4, 1usize..3, any::<bool>(), any::<bool>())
        .prop_flat_map(move |(k, j, ro, ri)| {
            let omax = if k == 3 { max_outer.min(3) } else { max_outer };
            let imax = if j == 2 { max_inner.min(3) } else { max_inner };
            (
                proptest::collection::vec(0usize..=omax, k),
                proptest::collection::vec(0usize..=imax, j),
                Just((k, ro, ri)),
            )
        })
        .prop_flat_map(|(od, id, (k, ro, ri))| {
            let no: usize = od.iter().map(|d| d + 1).product();
            let ni: usize = id.iter().map(|d| d + 1).product();
            (
                Just((od, id, k, ro, ri)),
                proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0), no),
                proptest::collection::vec(0.3f64..3.0, no),
                proptest::collection::vec(proptest::collection::vec(-0.1f64..1.1, ni), k),
                proptest::collection::vec(0.3f64..3.0, ni),
            )
        })
        .prop_map(|((od, id, _k, ro, ri), op, ow, ic, iw)| {
            let pts: Vec<DVec3> = op
                .into_iter()
                .map(|(x, y, z)| DVec3::new(x, y, z))
                .collect();
            let outer = TensorMap::new(od, pts, ro.then_some(ow)).unwrap();
            let inner = InnerMap::new(id, ic, ri.then_some(iw)).unwrap();
            Case { outer, inner }
        })
}

fn check_against_evaluation(
    c: &Case,
    composed: &TensorMap<DVec3>,
    tol: f64,
) -> Result<(), TestCaseError> {
    let j = c.inner.params();
    let scale = max_norm(&c.outer.points());
    let want: Vec<usize> = c
        .inner
        .degree()
        .iter()
        .map(|&n| n * c.outer.degree().iter().sum::<usize>())
        .collect();
    prop_assert_eq!(composed.degree(), &want[..]);
    prop_assert_eq!(
        composed.is_rational(),
        c.outer.is_rational() || c.inner.is_rational()
    );
    for s in 0..7 {
        let t: Vec<f64> = (0..j)
            .map(|i| ((s * (i + 3) + 1) % 7) as f64 / 6.0)
            .collect();
        let x = composed.eval(&t).unwrap();
        let y = c.outer.eval(&c.inner.eval(&t).unwrap()).unwrap();
        prop_assert!(rel_close(x, y, scale, tol), "t={:?}: {} vs {}", t, x, y);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn product_equals_outer_of_inner(c in case(5, 5)) {
        let r = compose(&c.outer, &c.inner).unwrap();
        check_against_evaluation(&c, &r, 1e-10)?;
    }

    #[test]
    fn direct_agrees_with_product(c in case(2, 2)) {
        let p = compose_with(&c.outer, &c.inner, Method::Product).unwrap();
        let d = compose_with(&c.outer, &c.inner, Method::Direct).unwrap();
        check_against_evaluation(&c, &d, 1e-10)?;
        let scale = max_norm(&c.outer.points());
        // Compare the homogeneous control points (weights are fixed up to no factor here:
        // both paths produce the same homogeneous polynomial).
        let hp = p.homogeneous();
        let hd = d.homogeneous();
        for (a, b) in hp.points().iter().zip(hd.points()) {
            prop_assert!(rel_close(a.wp, b.wp, scale * a.w.abs().max(1.0), 1e-11));
            prop_assert!((a.w - b.w).abs() <= 1e-11 * a.w.abs().max(1.0));
        }
    }
}

fn surface(l: usize, m: usize, f: impl Fn(usize, usize) -> DVec3) -> TensorNet<DVec3> {
    let mut pts = Vec::new();
    for i in 0..=l {
        for j in 0..=m {
            pts.push(f(i, j));
        }
    }
    TensorNet::new(vec![l, m], pts).unwrap()
}

fn wavy(i: usize, j: usize) -> DVec3 {
    let (x, y) = (i as f64, j as f64);
    DVec3::new(
        x + 0.3 * (y * 1.7).sin(),
        y + 0.2 * (x * 2.3).cos(),
        (x * y * 0.7).sin(),
    )
}

#[test]
fn lasser_example_1_weights_and_nine_points() {
    // Biquadratic surface, straight line k0 → k1 in general position: quartic (r·N = 4·1).
    let f = surface(2, 2, wavy);
    let (k0, k1) = (DVec2::new(0.2, 0.1), DVec2::new(0.7, 0.9));
    let line = TensorNet::new(vec![1], vec![k0, k1]).unwrap();
    let inner = InnerMap::from_net(&line);
    let t = teaching(&TensorMap::Polynomial(f.clone()), &inner).unwrap();
    // Stages: α = β = 0 (the net), 1 (Fig. 2c: four bilinear nets), 2 (Fig. 2e).
    assert_eq!(t.stages.len(), 3);
    assert_eq!(t.stages[1].nets.len(), 4);
    assert!(t.stages[1].nets.iter().all(|a| a.net.degree() == [1, 1]));
    let last = &t.stages[2];
    assert_eq!(last.nets.len(), 9, "16 auxiliary points, 9 distinct");
    assert_eq!(last.nets.iter().map(|a| a.multiplicity).sum::<usize>(), 16);
    let label_of = |i: usize| last.nets[i].label.as_str();
    let weights = |r: usize| -> Vec<(String, f64)> {
        let mut v: Vec<(String, f64)> = t.combinations[r]
            .terms
            .iter()
            .map(|&(a, w)| (label_of(a).to_string(), w))
            .collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
    assert_eq!(weights(0).len(), 1);
    assert_eq!(weights(0)[0].0, "b(u0,u0,v0,v0)");
    let w1 = weights(1);
    assert_eq!(w1.len(), 2);
    assert_eq!(w1[0].0, "b(u0,u0,v0,v1)");
    assert_eq!(w1[1].0, "b(u0,u1,v0,v0)");
    assert!(close(w1[0].1, 0.5) && close(w1[1].1, 0.5));
    let w2 = weights(2);
    assert_eq!(w2.len(), 3);
    assert_eq!(w2[0].0, "b(u0,u0,v1,v1)");
    assert_eq!(w2[1].0, "b(u0,u1,v0,v1)");
    assert_eq!(w2[2].0, "b(u1,u1,v0,v0)");
    assert!(close(w2[0].1, 1.0 / 6.0) && close(w2[1].1, 4.0 / 6.0) && close(w2[2].1, 1.0 / 6.0));
    let w3 = weights(3);
    assert_eq!(w3[0].0, "b(u0,u1,v1,v1)");
    assert_eq!(w3[1].0, "b(u1,u1,v0,v1)");
    assert!(close(w3[0].1, 0.5) && close(w3[1].1, 0.5));
    assert_eq!(weights(4)[0].0, "b(u1,u1,v1,v1)");
    // The auxiliary points are the Bézier points of the sub-patch over [u0,u1]×[v0,v1].
    let sub = f.subpatch(&[(k0.x, k1.x), (k0.y, k1.y)]).unwrap();
    for a in &last.nets {
        let i = a.args[0].iter().sum::<usize>();
        let j = a.args[1].iter().sum::<usize>();
        assert!(
            (a.net.points()[0] - sub.point(&[i, j])).length() < 1e-14,
            "{}",
            a.label
        );
    }
    // The combinations reproduce the composed points, which are the product path's.
    let p = compose_polynomial(&f, &line).unwrap();
    assert_eq!(p.degree(), [4]);
    for (r, comb) in t.combinations.iter().enumerate() {
        let b = comb.terms.iter().fold(DVec3::ZERO, |acc, &(a, w)| {
            acc + last.nets[a].net.points()[0] * w
        });
        assert!((b - p.points()[r]).length() < 1e-14);
    }
}

#[test]
fn identity_outer_map_gives_the_elevated_inner_map() {
    // The identity of the unit square as a bilinear net: F(u, v) = (u, v).
    let id = TensorNet::new(
        vec![1, 1],
        vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
        ],
    )
    .unwrap();
    let k = TensorNet::new(
        vec![3],
        vec![
            DVec2::new(0.1, 0.2),
            DVec2::new(0.9, 0.4),
            DVec2::new(-0.3, 1.2),
            DVec2::new(0.5, 0.5),
        ],
    )
    .unwrap();
    let c = compose_polynomial(&id, &k).unwrap();
    assert_eq!(c.degree(), [6]);
    let e = k.elevate(0, 3).unwrap();
    for (a, b) in c.points().iter().zip(e.points()) {
        assert!((*a - *b).length() < 1e-14, "{a} vs {b}");
    }
    // Surface into the identity volume: the surface elevated by 2·(L, M).
    let idv = TensorNet::new(
        vec![1, 1, 1],
        (0..8)
            .map(|f| DVec3::new((f >> 2) as f64, ((f >> 1) & 1) as f64, (f & 1) as f64))
            .collect(),
    )
    .unwrap();
    let s = surface(2, 1, |i, j| {
        DVec3::new(i as f64 / 2.0, j as f64, 0.3 + 0.1 * (i * j) as f64)
    });
    let c = compose_polynomial(&idv, &s).unwrap();
    assert_eq!(c.degree(), [6, 3]);
    let e = s.elevate_to(&[6, 3]).unwrap();
    for (a, b) in c.points().iter().zip(e.points()) {
        assert!((*a - *b).length() < 1e-14);
    }
}

#[test]
fn end_points_and_convex_hull() {
    let f = surface(3, 2, wavy);
    let k = TensorNet::new(
        vec![3],
        vec![
            DVec2::new(0.1, 0.2),
            DVec2::new(0.9, 0.1),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.8, 0.7),
        ],
    )
    .unwrap();
    let c = compose_polynomial(&f, &k).unwrap();
    let n = c.points().len();
    assert!((c.points()[0] - f.eval(&[0.1, 0.2]).unwrap()).length() < 1e-14);
    assert!((c.points()[n - 1] - f.eval(&[0.8, 0.7]).unwrap()).length() < 1e-14);
    // Inner map inside the domain: every composed point is a convex combination of blossom
    // values at domain parameters, hence inside the bounding box of the outer net.
    let lo = f
        .points()
        .iter()
        .fold(DVec3::splat(f64::MAX), |a, &b| a.min(b));
    let hi = f
        .points()
        .iter()
        .fold(DVec3::splat(f64::MIN), |a, &b| a.max(b));
    for p in c.points() {
        assert!(
            p.cmpge(lo - 1e-14).all() && p.cmple(hi + 1e-14).all(),
            "{p}"
        );
    }
}

/// Tricubic volume ∘ bicubic surface = degree (27, 27): relative error below 1e-12 against
/// direct evaluation, for a polynomial and a rational pair.
#[test]
fn tricubic_of_bicubic_is_accurate_to_1e12() {
    let vol_pts: Vec<DVec3> = (0..64)
        .map(|f| {
            let (i, j, k) = ((f / 16) as f64, ((f / 4) % 4) as f64, (f % 4) as f64);
            DVec3::new(
                i + 0.4 * (j * 1.3 + k).sin(),
                j + 0.3 * (i * 0.7 - k).cos(),
                k + 0.5 * (i * j * 0.4).sin(),
            )
        })
        .collect();
    let vol_w: Vec<f64> = (0..64)
        .map(|f| 1.0 + 0.5 * ((f as f64) * 0.37).sin())
        .collect();
    let surf = surface(3, 3, |i, j| {
        let (x, y) = (i as f64 / 3.0, j as f64 / 3.0);
        DVec3::new(
            0.1 + 0.8 * x + 0.05 * (y * 5.0).sin(),
            0.1 + 0.8 * y + 0.05 * (x * 4.0).cos(),
            0.5 + 0.4 * (x - 0.5) * (y - 0.5) * 4.0,
        )
    });
    let surf_w: Vec<f64> = (0..16)
        .map(|f| 1.0 + 0.3 * ((f as f64) * 0.9).cos())
        .collect();
    let scale = max_norm(&vol_pts);
    for rational in [false, true] {
        let outer = TensorMap::new(
            vec![3, 3, 3],
            vol_pts.clone(),
            rational.then(|| vol_w.clone()),
        )
        .unwrap();
        let inner_map = TensorMap::new(
            vec![3, 3],
            surf.points().to_vec(),
            rational.then(|| surf_w.clone()),
        )
        .unwrap();
        let inner = InnerMap::from_map(&inner_map);
        let c = compose(&outer, &inner).unwrap();
        assert_eq!(c.degree(), [27, 27]);
        let mut worst = 0.0f64;
        for a in 0..=20 {
            for b in 0..=20 {
                let t = [a as f64 / 20.0, b as f64 / 20.0];
                let x = c.eval(&t).unwrap();
                let y = outer.eval(&inner.eval(&t).unwrap()).unwrap();
                worst = worst.max((x - y).length() / scale);
            }
        }
        assert!(
            worst < 1e-12,
            "rational={rational}: relative error {worst:e}"
        );
    }
}

#[test]
fn rational_cases_by_hand() {
    // A quarter circle (rational inner) into the identity-like bilinear map (polynomial
    // outer): the result is the circle itself, rational of degree 2·2.
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let arc = RationalTensorNet::new(
        vec![2],
        vec![
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ],
        vec![1.0, w, 1.0],
    )
    .unwrap();
    let id = TensorNet::new(
        vec![1, 1],
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ],
    )
    .unwrap();
    let inner = InnerMap::from_map(&TensorMap::Rational(arc));
    for m in [Method::Product, Method::Direct] {
        let c = compose_with(&TensorMap::Polynomial(id.clone()), &inner, m).unwrap();
        assert!(c.is_rational());
        assert_eq!(c.degree(), [4]);
        for i in 0..=16 {
            let p = c.eval(&[i as f64 / 16.0]).unwrap();
            assert!((p.length() - 1.0).abs() < 1e-14, "{m:?}: {p}");
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let f = TensorMap::Polynomial(surface(2, 2, wavy));
    // Inner points with 3 coordinates into a 2-parameter map.
    let bad = InnerMap::new(vec![1], vec![vec![0.0, 1.0]; 3], None).unwrap();
    assert!(matches!(compose(&f, &bad), Err(Error::Shape(_))));
    assert!(InnerMap::new(vec![1], vec![vec![0.0, 1.0], vec![0.0]], None).is_err());
    assert!(InnerMap::new(vec![1], vec![vec![0.0, f64::NAN]], None).is_err());
    assert!(matches!(
        InnerMap::new(vec![1], vec![vec![0.0, 1.0]], Some(vec![1.0, 0.0])),
        Err(Error::Weight(_))
    ));
    // Composed degree above the limit: (2 + 2)·300 = 1200.
    let big = InnerMap::new(vec![300], vec![vec![0.5; 301]; 2], None).unwrap();
    assert!(matches!(compose(&f, &big), Err(Error::TooLarge { .. })));
    // Direct term limit: bicubic surface into a tricubic volume (816³ terms).
    let vol = TensorMap::Polynomial(TensorNet::new(vec![3, 3, 3], vec![DVec3::ZERO; 64]).unwrap());
    let s = InnerMap::new(vec![3, 3], vec![vec![0.5; 16]; 3], None).unwrap();
    let e = compose_with(&vol, &s, Method::Direct).unwrap_err();
    assert!(e.to_string().contains("direct"), "{e}");
    assert!(compose(&vol, &s).is_ok());
    assert!(teaching(&vol, &s).is_err());
    assert!("fast".parse::<Method>().is_err());
    assert_eq!("direct".parse::<Method>().unwrap(), Method::Direct);
}

mod triangle_outer {
    use super::*;
    use crate::triangle::{Domain, multi_indices};

    fn patch_points(n: usize) -> Vec<DVec3> {
        multi_indices(n)
            .into_iter()
            .map(|[i, j, k]| {
                let (x, y, z) = (i as f64, j as f64, k as f64);
                DVec3::new(
                    x + 0.3 * (y * 1.1).sin(),
                    y - 0.2 * (z * 0.9).cos(),
                    (x * z * 0.5).sin(),
                )
            })
            .collect()
    }

    fn domain() -> Domain {
        Domain::new(
            DVec2::new(-1.0, 0.0),
            DVec2::new(2.0, 0.5),
            DVec2::new(0.0, 2.0),
        )
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        #[test]
        fn curve_into_triangle_has_degree_n_times_big_n(
            n in 0usize..5, big_n in 0usize..4, rational_outer in any::<bool>(),
            rational_inner in any::<bool>(), with_domain in any::<bool>(),
            xs in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 4),
            w in proptest::collection::vec(0.3f64..3.0, 21),
        ) {
            let pts = patch_points(n);
            let cnt = pts.len();
            let dom = with_domain.then(domain);
            let outer = TriangleMap::new(n, pts, rational_outer.then(|| w[..cnt].to_vec()), dom).unwrap();
            // Inner control points: random barycentric mixtures (inside the triangle), given
            // as cartesian points of the frame.
            let frame = dom.unwrap_or_else(|| Domain::new(DVec2::ZERO, DVec2::X, DVec2::Y).unwrap());
            let pts2: Vec<DVec2> = xs[..=big_n].iter().map(|&(a, b)| {
                let (a, b) = if a + b > 1.0 { (1.0 - a, 1.0 - b) } else { (a, b) };
                frame.cartesian(DVec3::new(1.0 - a - b, a, b))
            }).collect();
            let inner = InnerMap::new(
                vec![big_n],
                vec![pts2.iter().map(|p| p.x).collect(), pts2.iter().map(|p| p.y).collect()],
                rational_inner.then(|| w[..=big_n].to_vec()),
            ).unwrap();
            let c = compose_triangle(&outer, &inner, Method::Product).unwrap();
            prop_assert_eq!(c.degree(), &[n * big_n][..]);
            prop_assert_eq!(c.is_rational(), rational_outer || rational_inner);
            let d = compose_triangle(&outer, &inner, Method::Direct).unwrap();
            for s in 0..=8 {
                let t = s as f64 / 8.0;
                let k = inner.eval(&[t]).unwrap();
                let want = outer.eval(outer.barycentric(&k).unwrap()).unwrap();
                let x = c.eval(&[t]).unwrap();
                prop_assert!((x - want).length() < 1e-11 * (1.0 + want.length()), "{x} vs {want}");
                prop_assert!((d.eval(&[t]).unwrap() - want).length() < 1e-11 * (1.0 + want.length()));
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Barycentric inner control points summing to 1 (w = 1 − u − v in floating point,
        /// points inside and outside the triangle): unit inner weights never change the
        /// result, and both agree with evaluating the patch at the inner map's points.
        #[test]
        fn unit_weights_never_change_a_barycentric_composition(
            n in 0usize..5, big_n in 0usize..4, rational_outer in any::<bool>(),
            uv in proptest::collection::vec((-0.5f64..1.5, -0.5f64..1.5), 4),
            w in proptest::collection::vec(0.3f64..3.0, 15),
            direct in any::<bool>(),
        ) {
            let pts = patch_points(n);
            let cnt = pts.len();
            let outer = TriangleMap::new(n, pts, rational_outer.then(|| w[..cnt].to_vec()), None).unwrap();
            let g = big_n + 1;
            let coords = vec![
                uv[..g].iter().map(|&(u, v)| 1.0 - u - v).collect::<Vec<f64>>(),
                uv[..g].iter().map(|p| p.0).collect(),
                uv[..g].iter().map(|p| p.1).collect(),
            ];
            let plain = InnerMap::new(vec![big_n], coords.clone(), None).unwrap();
            let unit = InnerMap::new(vec![big_n], coords, Some(vec![1.0; g])).unwrap();
            let method = if direct { Method::Direct } else { Method::Product };
            let a = compose_triangle(&outer, &plain, method).unwrap();
            let b = compose_triangle(&outer, &unit, method).unwrap();
            prop_assert!(b.is_rational());
            for s in 0..=8 {
                let t = s as f64 / 8.0;
                let k = plain.eval(&[t]).unwrap();
                let want = outer.eval(DVec3::new(k[0], k[1], k[2])).unwrap();
                let scale = 1.0 + want.length();
                let (x, y) = (a.eval(&[t]).unwrap(), b.eval(&[t]).unwrap());
                prop_assert!((x - y).length() < 1e-12 * scale, "{x} vs {y}");
                prop_assert!((x - want).length() < 1e-11 * scale, "{x} vs {want}");
            }
        }
    }

    #[test]
    fn barycentric_inner_points_must_sum_to_one() {
        // b_{002} = 1, all other ordinates 0: the patch is w² at (u, v, w).
        let pts: Vec<f64> = multi_indices(2)
            .into_iter()
            .map(|[_, _, k]| if k == 2 { 1.0 } else { 0.0 })
            .collect();
        let outer = TriangleMap::new(2, pts, None, None).unwrap();
        let refused = |c: [f64; 3], index: usize, sum: f64| {
            for weights in [None, Some(vec![1.0; 2])] {
                let mut coords = vec![vec![1.0, 0.0], vec![0.0, 1.0], vec![0.0, 0.0]];
                for a in 0..3 {
                    coords[a][index] = c[a];
                }
                let inner = InnerMap::new(vec![1], coords, weights.clone()).unwrap();
                for method in [Method::Product, Method::Direct] {
                    let e = compose_triangle(&outer, &inner, method).unwrap_err();
                    assert_eq!(e, Error::BarycentricSum { index, sum }, "{c:?} {weights:?}");
                    assert!(e.to_string().contains(&format!("point {index}")), "{e}");
                }
            }
        };
        refused([0.5, 0.5, 0.5], 0, 1.5);
        refused([0.0, 0.0, 2.0], 1, 2.0);
        refused([1.0, -2.0, 1.0], 1, 0.0);
        refused([0.0, 0.0, 0.0], 0, 0.0);
        // Within the stated tolerance the point is accepted (and normalised); beyond, refused.
        let ok =
            InnerMap::new(vec![0], vec![vec![0.0], vec![0.0], vec![1.0 + 1e-13]], None).unwrap();
        let c = compose_triangle(&outer, &ok, Method::Product).unwrap();
        assert_eq!(c.eval(&[0.5]).unwrap(), 1.0);
        refused([0.0, 1e-11, 1.0], 0, 1.0 + 1e-11);
    }

    #[test]
    fn surface_into_triangle_and_barycentric_input() {
        // A bilinear surface given in barycentric coordinates (3 per point) into a cubic patch.
        let outer = TriangleMap::new(3, patch_points(3), None, None).unwrap();
        let bary = |u: f64, v: f64| [1.0 - u - v, u, v];
        let corners = [
            bary(0.1, 0.1),
            bary(0.1, 0.6),
            bary(0.5, 0.1),
            bary(0.3, 0.3),
        ];
        let coords: Vec<Vec<f64>> = (0..3)
            .map(|a| corners.iter().map(|c| c[a]).collect())
            .collect();
        let inner = InnerMap::new(vec![1, 1], coords, None).unwrap();
        let c = compose_triangle(&outer, &inner, Method::Product).unwrap();
        assert_eq!(c.degree(), [3, 3]);
        for a in 0..=4 {
            for b in 0..=4 {
                let t = [a as f64 / 4.0, b as f64 / 4.0];
                let k = inner.eval(&t).unwrap();
                let want = outer.eval(outer.barycentric(&k).unwrap()).unwrap();
                assert!((c.eval(&t).unwrap() - want).length() < 1e-13);
            }
        }
        let bad = InnerMap::new(vec![1], vec![vec![0.0, 1.0]; 4], None).unwrap();
        assert!(matches!(
            compose_triangle(&outer, &bad, Method::Product),
            Err(Error::Shape(_))
        ));
    }
}

#[test]
fn teaching_combinations_reproduce_rational_results() {
    // Rational biquadratic outer, rational quadratic inner: the convex weights of every B_R
    // (normalised B_R(N, I)·ω / Ω_R) combine the projected auxiliary points into B_R.
    let f = surface(2, 1, wavy);
    let w: Vec<f64> = (0..6).map(|i| 1.0 + 0.3 * i as f64).collect();
    let outer = TensorMap::new(vec![2, 1], f.points().to_vec(), Some(w)).unwrap();
    let inner = InnerMap::new(
        vec![2],
        vec![vec![0.1, 0.8, 0.4], vec![0.2, 0.3, 0.9]],
        Some(vec![1.0, 2.0, 0.5]),
    )
    .unwrap();
    let t = teaching(&outer, &inner).unwrap();
    let c = compose(&outer, &inner).unwrap();
    assert_eq!(t.result.degree(), [6]);
    let last = t.stages.last().unwrap();
    assert!(last.nets.iter().all(|a| a.weights.is_some()));
    let pts = c.points();
    for (r, comb) in t.combinations.iter().enumerate() {
        let s: f64 = comb.terms.iter().map(|x| x.1).sum();
        assert!((s - 1.0).abs() < 1e-14);
        assert!(comb.terms.iter().all(|x| x.1 >= 0.0));
        let b = comb.terms.iter().fold(DVec3::ZERO, |acc, &(a, w)| {
            acc + last.nets[a].net.points()[0] * w
        });
        assert!((b - pts[r]).length() < 1e-13, "{b} vs {}", pts[r]);
    }
    // Surface-into-volume labels name the inner control points by their multi-index.
    let vol = TensorMap::Polynomial(
        TensorNet::new(
            vec![1, 1, 1],
            (0..8).map(|f| DVec3::splat(f as f64)).collect(),
        )
        .unwrap(),
    );
    let s = InnerMap::new(vec![1, 1], vec![vec![0.5; 4]; 3], None).unwrap();
    let t = teaching(&vol, &s).unwrap();
    assert_eq!(t.stages[1].nets[0].label, "b(u[0,0],v[0,0],w[0,0])");
}
