//! Independent checks of the numbers in the example scenes under `assets/` (the pictures
//! themselves are guarded by `screenshots.rs`): each scene's data are recomputed here with
//! `blossom` and compared with what the file holds.

use blossom::compose::{InnerMap, compose};
use blossom::glam::{DVec2, DVec3};
use blossom::tensor::TensorMap;
use blossom::triangle::join::{FreeOrdinates, join_at};
use blossom::triangle::{Domain, TrianglePatch, multi_indices};
use blossom_app::document::Document;
use blossom_app::format::{ObjectJson, nums_f64, rows_f64};
use std::path::PathBuf;

fn scene(name: &str) -> Document {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/{name}.json"));
    Document::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Farin Theorem 5 (eq. (39)) with u0 = (−1, 3, −1): the rows k ≤ r of the second patch are
/// the blossom values b(P1^i, P2^j, u0^k) of the first, and the free rows differ from the
/// first patch's extension (so the join is exactly C^r, not more).
#[test]
fn farin_join_scenes_satisfy_theorem_5() {
    for (name, r) in [("farin-example2-c1-join", 1), ("farin-example3-c2-join", 2)] {
        let doc = scene(name);
        let t = &doc.triangulations[0];
        let v = t.vertices();
        let (p1, p2, p3, p4) = (v[0], v[1], v[2], v[3]);
        assert!(
            (p2 * 3.0 - p1 - p3 - p4).length() < 1e-15,
            "P4 = 3P2 − P1 − P3"
        );
        let tris = t.effective_triangles().unwrap();
        assert_eq!(tris, vec![[0, 1, 2], [0, 1, 3]]);
        let ords = t.ordinates_f64(&tris).unwrap();
        let a = TrianglePatch::with_domain(3, ords[0].clone(), Domain::new(p1, p2, p3).unwrap())
            .unwrap();
        let ext = join_at(&a, p4, r, FreeOrdinates::Extension).unwrap();
        assert!((ext.u0 - DVec3::new(-1.0, 3.0, -1.0)).length() < 1e-12);
        let mut free_differ = 0;
        for (q, ([_, _, k], (want, got))) in multi_indices(3)
            .into_iter()
            .zip(ext.patch.points().iter().zip(&ords[1]))
            .enumerate()
        {
            if k <= r {
                assert!(ext.determined[q]);
                assert!((want - got).abs() < 1e-12, "{name}: ordinate {q}");
            } else if (want - got).abs() > 1e-3 {
                free_differ += 1;
            }
        }
        assert_eq!(
            free_differ,
            ext.free_count(),
            "{name}: every free ordinate is moved"
        );
    }
}

/// Farin eqs. (25)–(26): the cubic of the elevation scene is the degree elevation of its
/// quadratic (same ordinates as `TrianglePatch::elevate`, same values at every point).
#[test]
fn farin_elevation_scene_holds_one_polynomial_twice() {
    let doc = scene("farin-fig4-elevation");
    let patch = |k: usize| {
        let ObjectJson::Triangle(t) = &doc.surfaces[k].object else {
            panic!("surface {k} is not a triangle")
        };
        let d = rows_f64("domain", t.domain.as_ref().unwrap(), Some(2)).unwrap();
        let coords: Vec<_> = t.points.iter().flat_map(|o| o.coords()).collect();
        let dom = Domain::new(
            DVec2::new(d[0][0], d[0][1]),
            DVec2::new(d[1][0], d[1][1]),
            DVec2::new(d[2][0], d[2][1]),
        )
        .unwrap();
        let ords = nums_f64("points", &coords).unwrap();
        TrianglePatch::with_domain(t.degree, ords, dom).unwrap()
    };
    let (q, c) = (patch(0), patch(1));
    assert_eq!((q.degree(), c.degree()), (2, 3));
    let e = q.elevate(1).unwrap();
    for (a, b) in e.points().iter().zip(c.points()) {
        assert!((a - b).abs() < 1e-12);
    }
    for u in [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.2, 0.3, 0.5),
        DVec3::new(0.6, 0.1, 0.3),
    ] {
        assert!((q.eval(u) - c.eval(u)).abs() < 1e-12);
    }
}

/// The teapot scene: 32 bicubic patches inside the lattice's parameter cube, a tricubic
/// lattice, and every deformed patch of degree ((3+3+3)·3, (3+3+3)·3) = (27, 27) (Lasser
/// Theorem 2).
#[test]
fn teapot_scene_is_32_bicubic_patches_in_a_tricubic_lattice() {
    let doc = scene("ffd-teapot");
    let v = &doc.volumes[0];
    let ObjectJson::Tensor(lt) = &v.lattice else {
        panic!("lattice")
    };
    assert_eq!(lt.degree, [3, 3, 3]);
    let lpts: Vec<DVec3> = rows_f64("lattice", &lt.points, Some(3))
        .unwrap()
        .iter()
        .map(|r| DVec3::new(r[0], r[1], r[2]))
        .collect();
    let lattice = TensorMap::new(vec![3, 3, 3], lpts, None).unwrap();
    assert_eq!(v.embedded.len(), 32);
    let mut all = Vec::new();
    for e in &v.embedded {
        let ObjectJson::Tensor(t) = e else {
            panic!("patch")
        };
        assert_eq!(t.degree, [3, 3]);
        let pts: Vec<DVec3> = rows_f64("patch", &t.points, Some(3))
            .unwrap()
            .iter()
            .map(|r| DVec3::new(r[0], r[1], r[2]))
            .collect();
        assert!(
            pts.iter()
                .all(|p| p.min_element() >= 0.0 && p.max_element() <= 1.0)
        );
        all.extend(pts.iter().copied());
        let inner = TensorMap::new(vec![3, 3], pts, None).unwrap();
        let deformed = compose(&lattice, &InnerMap::from_map(&inner)).unwrap();
        assert_eq!(deformed.degree(), [27, 27]);
        // Exact: the deformed patch at (u, v) is the lattice at the patch's point.
        let x = deformed.eval(&[0.3, 0.7]).unwrap();
        let y = lattice
            .eval(&inner.eval(&[0.3, 0.7]).unwrap().to_array())
            .unwrap();
        assert!((x - y).length() < 1e-10);
    }
    // The patches share their seam vertices: of the data set's 306 vertices the 32 patches
    // use 302, at 290 distinct positions (the data repeat some positions under new numbers,
    // e.g. where the bottom meets the body) — counted from the source data when the scene
    // was generated.
    all.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    all.dedup();
    assert_eq!(all.len(), 290);
}

// ---------------------------------------------------------------------------------------
// Exact rational helpers for the construction figures and the dimension scenes.

use blossom_app::render::figures::{self, ordinate_label};
use blossom_app::render::scene::{Scene, SceneOptions};
use blossom_app::render::{DisplayList, Item};
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};

type Q = BigRational;

fn q(a: i64, b: i64) -> Q {
    Q::new(a.into(), b.into())
}

/// "a/b" or "a" as an exact rational.
fn qs(s: &str) -> Q {
    match s.split_once('/') {
        Some((a, b)) => q(a.trim().parse().unwrap(), b.trim().parse().unwrap()),
        None => q(s.trim().parse().unwrap(), 1),
    }
}

fn fq(x: &Q) -> f64 {
    x.to_f64().unwrap()
}

fn factorial(n: usize) -> Q {
    (1..=n).fold(Q::one(), |a, k| a * q(k as i64, 1))
}

fn pow(x: &Q, k: usize) -> Q {
    (0..k).fold(Q::one(), |a, _| a * x)
}

fn scene_list(name: &str) -> (Scene, DisplayList) {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/{name}.json"));
    let s = Scene::from_json(&std::fs::read_to_string(p).unwrap()).unwrap();
    let l = s.display_list(&SceneOptions::default()).unwrap();
    (s, l)
}

/// The anchor of the label with exactly this text (there must be one).
fn label_at(l: &DisplayList, text: &str) -> DVec3 {
    let found: Vec<DVec3> = l
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Label { pos, text: t, .. } if t == text => Some(*pos),
            _ => None,
        })
        .collect();
    assert_eq!(found.len(), 1, "label {text:?}: {found:?}");
    found[0]
}

fn has_point_at(l: &DisplayList, p: DVec3) -> bool {
    l.items
        .iter()
        .any(|i| matches!(i, Item::Point { pos, .. } if (*pos - p).length() < 1e-12))
}

/// The JSON of an asset.
fn asset_json(name: &str) -> serde_json::Value {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn json_q(v: &serde_json::Value) -> Q {
    match v {
        serde_json::Value::String(s) => qs(s),
        serde_json::Value::Number(n) => q(n.as_i64().expect("an integer or a string"), 1),
        _ => panic!("not a number: {v}"),
    }
}

/// Farin Fig. 1: every labelled point b_i^r(1/2) of the scene equals the explicit form
/// eq. (14), b_i^r(t) = Σ_j b_{i+j} B_j^r(t), in exact arithmetic (not the recursion (12)
/// the figure uses), at the abscissa (i + r·t)/n; the last one is [B₃φ](½) = Σ b_i B_i^3(½)
/// = 61/80.
#[test]
fn farin_fig1_points_are_the_explicit_de_casteljau_values() {
    let j = asset_json("farin-fig1-de-casteljau");
    let fig = &j["render"]["figure"];
    let b: Vec<Q> = fig["ordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(json_q)
        .collect();
    let t = json_q(&fig["t"]);
    let n = b.len() - 1;
    assert_eq!(n, 3);
    let (_, l) = scene_list("farin-fig1-de-casteljau");
    let bern = |r: usize, jj: usize, t: &Q| {
        factorial(r) / (factorial(jj) * factorial(r - jj))
            * pow(t, jj)
            * pow(&(Q::one() - t), r - jj)
    };
    let mut labelled = 0;
    for r in 0..=n {
        for i in 0..=n - r {
            let v: Q = (0..=r).map(|jj| &b[i + jj] * bern(r, jj, &t)).sum();
            let x = (q(i as i64, 1) + q(r as i64, 1) * &t) / q(n as i64, 1);
            let want = DVec3::new(fq(&x) * figures::ASPECT, fq(&v), 0.0);
            assert!(has_point_at(&l, want), "b_{i}^{r} not drawn at {want}");
            if r < n {
                let at = label_at(&l, &ordinate_label(&i.to_string(), r));
                assert!((at - want).length() < 1e-12, "label of b_{i}^{r}");
                labelled += 1;
            }
        }
    }
    assert_eq!(labelled, 9);
    let result: Q = (0..=n).map(|i| &b[i] * bern(n, i, &t)).sum();
    assert_eq!(result, q(61, 80));
    let at = label_at(&l, "[B₃φ](½) = b³₀");
    assert!((at.y - fq(&result)).abs() < 1e-15 && (at.x - 0.5 * figures::ASPECT).abs() < 1e-15);
}

/// Farin Fig. 5: every labelled point of the scene's triangular scheme equals the explicit
/// form eq. (34), b^r_{ijk}(u) = Σ_{|λ|=r} b_{(i,j,k)+λ} B^r_λ(u), in exact arithmetic, above
/// the abscissa (i·P1 + j·P2 + k·P3 + r·X(u))/n; the last point is [B₃φ](u), the Bernstein sum
/// (24) of the whole net.
#[test]
fn farin_fig5_points_are_the_explicit_triangle_de_casteljau_values() {
    let name = "farin-fig5-triangle-de-casteljau";
    let j = asset_json(name);
    let obj = &j["surfaces"][0]["object"];
    let b: Vec<Q> = obj["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(json_q)
        .collect();
    let dom: Vec<[Q; 2]> = obj["domain"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [json_q(&p[0]), json_q(&p[1])])
        .collect();
    let u: Vec<Q> = j["render"]["figure"]["at"]
        .as_array()
        .unwrap()
        .iter()
        .map(json_q)
        .collect();
    assert_eq!(u, vec![q(1, 2), q(1, 4), q(1, 4)]);
    let n = 3;
    // The ordinate of multi-index (i, j, k) in the order of DESIGN.md §3 (k outer, j inner).
    let idx = |_i: usize, jj: usize, k: usize| -> usize {
        (0..k).map(|kk| n + 1 - kk).sum::<usize>() + jj
    };
    let tri_bern = |r: usize, l: [usize; 3]| {
        factorial(r) / (factorial(l[0]) * factorial(l[1]) * factorial(l[2]))
            * pow(&u[0], l[0])
            * pow(&u[1], l[1])
            * pow(&u[2], l[2])
    };
    let (_, l) = scene_list(name);
    let x = [0, 1].map(|c| &u[0] * &dom[0][c] + &u[1] * &dom[1][c] + &u[2] * &dom[2][c]);
    for r in 0..=n {
        for k in 0..=n - r {
            for jj in 0..=n - r - k {
                let i = n - r - jj - k;
                let mut v = Q::zero();
                for lk in 0..=r {
                    for lj in 0..=r - lk {
                        let li = r - lj - lk;
                        v += &b[idx(i + li, jj + lj, k + lk)] * tri_bern(r, [li, lj, lk]);
                    }
                }
                let a = [0, 1].map(|c| {
                    (q(i as i64, 1) * &dom[0][c]
                        + q(jj as i64, 1) * &dom[1][c]
                        + q(k as i64, 1) * &dom[2][c]
                        + q(r as i64, 1) * &x[c])
                        / q(n as i64, 1)
                });
                let want = DVec3::new(fq(&a[0]), fq(&a[1]), fq(&v));
                let text = if r == n {
                    "[B₃φ](u)".to_string()
                } else {
                    ordinate_label(&format!("{i}{jj}{k}"), r)
                };
                let at = label_at(&l, &text);
                assert!((at - want).length() < 1e-12, "{text}: {at} vs {want}");
                assert!(has_point_at(&l, want));
            }
        }
    }
    // The result is the Bernstein sum (24) of the net.
    let mut sum = Q::zero();
    for k in 0..=n {
        for jj in 0..=n - k {
            sum += &b[idx(n - jj - k, jj, k)] * tri_bern(n, [n - jj - k, jj, k]);
        }
    }
    assert!((label_at(&l, "[B₃φ](u)").z - fq(&sum)).abs() < 1e-15);
}
