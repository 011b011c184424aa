//! The fast path against the general path (equal with `==`) and against outer(inner(t))
//! evaluated directly, on random inputs of every combination it takes: curves (J = 1) into
//! K = 1..=4 outer parameters and surfaces (J = 2) into K = 1..=3, polynomial or rational on
//! either side, with one [`Composer`] reused across calls so that both cache hits (outer points
//! changed) and misses (inner map changed) are exercised.

use super::*;
use crate::compose::product::product_net_general;
use glam::DVec3;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    outer: TensorMap<DVec3>,
    moved: TensorMap<DVec3>,
    inner: InnerMap,
    inner2: InnerMap,
}

fn case() -> impl Strategy<Value = Case> {
    (1usize..3, 1usize..5, any::<bool>(), any::<bool>())
        .prop_flat_map(|(j, k, ro, ri)| {
            let k = if j == 2 { k.min(3) } else { k };
            let omax = match (j, k) {
                (1, 1 | 2) => 5,
                (1, 3) | (2, 1 | 2) => 3,
                _ => 2,
            };
            let imax = if j == 1 { 6 } else { 3 };
            (
                proptest::collection::vec(0usize..=omax, k),
                proptest::collection::vec(0usize..=imax, j),
                Just((k, ro, ri)),
            )
        })
        .prop_flat_map(|(od, id, (k, ro, ri))| {
            let ni: usize = id.iter().map(|d| d + 1).product();
            let no: usize = od.iter().map(|d| d + 1).product();
            let pts = || proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0), no);
            let coords =
                || proptest::collection::vec(proptest::collection::vec(-0.1f64..1.1, ni), k);
            (
                Just((od, id, ro, ri)),
                pts(),
                pts(),
                proptest::collection::vec(0.3f64..3.0, no),
                coords(),
                coords(),
                proptest::collection::vec(0.3f64..3.0, ni),
            )
        })
        .prop_map(|((od, id, ro, ri), p1, p2, ow, c1, c2, iw)| {
            let v = |p: Vec<(f64, f64, f64)>| -> Vec<DVec3> {
                p.into_iter().map(|(x, y, z)| DVec3::new(x, y, z)).collect()
            };
            let outer = TensorMap::new(od.clone(), v(p1), ro.then(|| ow.clone())).unwrap();
            let moved = TensorMap::new(od, v(p2), ro.then_some(ow)).unwrap();
            let inner = InnerMap::new(id.clone(), c1, ri.then(|| iw.clone())).unwrap();
            let inner2 = InnerMap::new(id, c2, ri.then_some(iw)).unwrap();
            Case {
                outer,
                moved,
                inner,
                inner2,
            }
        })
}

/// The general path's result for the same case (homogeneous whenever either side is rational).
fn general(outer: &TensorMap<DVec3>, inner: &InnerMap) -> TensorMap<DVec3> {
    match (outer, inner.is_rational()) {
        (TensorMap::Polynomial(o), false) => {
            TensorMap::Polynomial(product_net_general(o, inner).unwrap())
        }
        _ => TensorMap::Rational(RationalTensorNet::from_homogeneous(
            product_net_general(&outer.homogeneous(), inner).unwrap(),
        )),
    }
}

fn check(
    composer: &mut Composer,
    outer: &TensorMap<DVec3>,
    inner: &InnerMap,
) -> std::result::Result<(), TestCaseError> {
    let want = general(outer, inner);
    let got = composer.compose(outer, inner).unwrap();
    // Bit for bit: the same arithmetic in the same order.
    prop_assert_eq!(&got, &want);
    // The plain entry point (per-thread scratch) gives the same.
    let plain = crate::compose::compose(outer, inner).unwrap();
    prop_assert_eq!(&plain, &want);
    // The allocation-free outputs.
    let (mut pts, mut w) = (Vec::new(), Vec::new());
    composer
        .points_into(outer, inner, &mut pts, &mut w)
        .unwrap();
    prop_assert_eq!(&pts, &want.points());
    prop_assert_eq!(w.is_empty(), !want.is_rational());
    if let Some(ww) = want.weights() {
        prop_assert_eq!(&w, &ww);
    }
    let mut hom = Vec::new();
    composer
        .net_into(&outer.homogeneous(), inner, &mut hom)
        .unwrap();
    let wh = product_net_general(&outer.homogeneous(), inner).unwrap();
    prop_assert_eq!(&hom[..], wh.points());
    // Independently: the composed curve is outer(inner(t)).
    let scale = outer
        .points()
        .iter()
        .map(|p| p.length())
        .fold(1.0, f64::max);
    for s in 0..=6 {
        let t: Vec<f64> = (0..inner.params())
            .map(|i| ((s * (i + 3) + 1) % 7) as f64 / 6.0)
            .collect();
        let x = got.eval(&t).unwrap();
        let y = outer.eval(&inner.eval(&t).unwrap()).unwrap();
        prop_assert!(
            (x - y).length() <= 1e-10 * scale,
            "t={:?}: {} vs {}",
            t,
            x,
            y
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn fast_path_equals_general_path(c in case()) {
        let mut composer = Composer::new();
        check(&mut composer, &c.outer, &c.inner)?;
        // Cache hit: same inner map, outer points moved (a drag).
        check(&mut composer, &c.moved, &c.inner)?;
        // Cache miss: the inner map changed.
        check(&mut composer, &c.moved, &c.inner2)?;
        // Back to the first inner map, and a composer without the cache.
        check(&mut composer, &c.outer, &c.inner)?;
        check(&mut Composer::without_cache(), &c.outer, &c.inner2)?;
    }
}

#[test]
fn composer_handles_surfaces_and_errors_like_compose() {
    let vol = TensorMap::Polynomial(
        TensorNet::new(
            vec![2, 1, 2],
            (0..18)
                .map(|f| DVec3::new(f as f64, (f * f) as f64, 1.0))
                .collect(),
        )
        .unwrap(),
    );
    // A J = 3 inner map (a small volume inside the volume) takes the general path.
    let s = InnerMap::new(
        vec![1, 1, 1],
        vec![vec![0.3; 8], vec![0.6; 8], vec![0.1; 8]],
        None,
    )
    .unwrap();
    let mut c = Composer::new();
    assert_eq!(c.compose(&vol, &s).unwrap(), general(&vol, &s));
    let mut pts = Vec::new();
    if let TensorMap::Polynomial(o) = &vol {
        c.net_into(o, &s, &mut pts).unwrap();
    }
    assert_eq!(pts, general(&vol, &s).points());
    // Errors: dimension mismatch, composed degree over the limit.
    let bad = InnerMap::new(vec![1], vec![vec![0.0, 1.0]; 2], None).unwrap();
    assert!(matches!(c.compose(&vol, &bad), Err(Error::Shape(_))));
    let big = InnerMap::new(vec![300], vec![vec![0.5; 301]; 3], None).unwrap();
    assert!(matches!(c.compose(&vol, &big), Err(Error::TooLarge { .. })));
    let (mut p, mut w) = (Vec::new(), Vec::new());
    assert!(c.points_into(&vol, &big, &mut p, &mut w).is_err());
}
