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
