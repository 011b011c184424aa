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
// Exact rational functions for the construction figures and the dimension scenes.

use blossom_app::picture::figures::{self, ordinate_label};
use blossom_app::picture::scene::{Scene, SceneOptions};
use blossom_render::{DisplayList, Item};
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
    // The ordinate of multi-index (i, j, k) in the order of docs/FORMATS.md §3.2 (k outer, j inner).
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

// ---------------------------------------------------------------------------------------
// An independent exact model of C^r splines over a triangulation, for the figure and
// dimension scenes: each triangle carries its own Bézier ordinates (no sharing assumed), the
// pieces are expanded into monomials x^a y^b over ℚ, and C^r across each interior edge is
// imposed as ∂^α(p_T − p_T') = 0 for every |α| ≤ r at n + 1 distinct points of the edge (a
// polynomial of degree ≤ n on a line vanishes there iff it vanishes at n + 1 points). Nothing
// of `blossom`'s Theorem 5 conditions, global numbering or echelon form is used.

/// A bivariate polynomial over ℚ of degree ≤ `n`: `c[a][b]` is the coefficient of x^a y^b.
#[derive(Clone, Debug)]
struct Poly {
    c: Vec<Vec<Q>>,
}

impl Poly {
    fn zero(n: usize) -> Poly {
        Poly {
            c: vec![vec![Q::zero(); n + 1]; n + 1],
        }
    }
    fn deg(&self) -> usize {
        self.c.len() - 1
    }
    /// a + b·x + c·y, stored with room for degree n.
    fn affine(n: usize, a: Q, bx: Q, cy: Q) -> Poly {
        let mut p = Poly::zero(n);
        p.c[0][0] = a;
        if n >= 1 {
            p.c[1][0] = bx;
            p.c[0][1] = cy;
        }
        p
    }
    fn one(n: usize) -> Poly {
        let mut p = Poly::zero(n);
        p.c[0][0] = Q::one();
        p
    }
    /// The product, truncated to degree n (the callers never exceed it).
    fn mul(&self, o: &Poly) -> Poly {
        let n = self.deg();
        let mut p = Poly::zero(n);
        for a in 0..=n {
            for b in 0..=n - a {
                if self.c[a][b].is_zero() {
                    continue;
                }
                for c in 0..=n - a - b {
                    for d in 0..=n - a - b - c {
                        if !o.c[c][d].is_zero() {
                            p.c[a + c][b + d] += &self.c[a][b] * &o.c[c][d];
                        }
                    }
                }
            }
        }
        p
    }
    fn scale(&self, s: &Q) -> Poly {
        Poly {
            c: self
                .c
                .iter()
                .map(|r| r.iter().map(|x| x * s).collect())
                .collect(),
        }
    }
    /// ∂^{da}_x ∂^{db}_y at (x, y).
    fn deriv_at(&self, da: usize, db: usize, x: &Q, y: &Q) -> Q {
        let n = self.deg();
        let ff = |k: usize, d: usize| -> Q {
            // k (k−1) … (k−d+1)
            (0..d).fold(Q::one(), |acc, s| acc * q(k as i64 - s as i64, 1))
        };
        let mut s = Q::zero();
        for a in da..=n {
            for b in db..=n - a {
                if self.c[a][b].is_zero() {
                    continue;
                }
                s += &self.c[a][b] * ff(a, da) * ff(b, db) * pow(x, a - da) * pow(y, b - db);
            }
        }
        s
    }
}

/// An exact triangulation (vertices, triangles) with degree n and smoothness r, and its
/// Bernstein basis polynomials: `basis[t][(i, j, k)]` over triangle t = (P_a, P_b, P_c), the
/// exponents of the barycentric coordinates of P_a, P_b, P_c.
struct ExactSplines {
    pts: Vec<[Q; 2]>,
    tris: Vec<[usize; 3]>,
    n: usize,
    r: usize,
    basis: Vec<Vec<([usize; 3], Poly)>>,
}

impl ExactSplines {
    fn new(pts: Vec<[Q; 2]>, tris: Vec<[usize; 3]>, n: usize, r: usize) -> Self {
        let mut basis = Vec::new();
        for t in &tris {
            let [p1, p2, p3] = t.map(|v| pts[v].clone());
            // λ_m(x, y) = det(P_{m+1} − X, P_{m+2} − X) / det(P2 − P1, P3 − P1): affine.
            let area =
                (&p2[0] - &p1[0]) * (&p3[1] - &p1[1]) - (&p2[1] - &p1[1]) * (&p3[0] - &p1[0]);
            let lam = |a: &[Q; 2], b: &[Q; 2]| {
                Poly::affine(
                    n,
                    (&a[0] * &b[1] - &a[1] * &b[0]) / &area,
                    (&a[1] - &b[1]) / &area,
                    (&b[0] - &a[0]) / &area,
                )
            };
            let l = [lam(&p2, &p3), lam(&p3, &p1), lam(&p1, &p2)];
            let mut b = Vec::new();
            for i in 0..=n {
                for j in 0..=n - i {
                    let k = n - i - j;
                    let mut p = Poly::one(n);
                    for (m, e) in [i, j, k].into_iter().enumerate() {
                        for _ in 0..e {
                            p = p.mul(&l[m]);
                        }
                    }
                    let c = factorial(n) / (factorial(i) * factorial(j) * factorial(k));
                    b.push(([i, j, k], p.scale(&c)));
                }
            }
            basis.push(b);
        }
        ExactSplines {
            pts,
            tris,
            n,
            r,
            basis,
        }
    }

    /// Number of unknowns: every triangle's own ordinates.
    fn unknowns(&self) -> usize {
        self.tris.len() * self.basis[0].len()
    }

    fn col(&self, t: usize, q: usize) -> usize {
        t * self.basis[0].len() + q
    }

    /// The linear functional f ↦ ∂^α p_t(x, y) as a row.
    fn deriv_row(&self, t: usize, da: usize, db: usize, x: &Q, y: &Q) -> Vec<Q> {
        let mut row = vec![Q::zero(); self.unknowns()];
        for (qi, (_, p)) in self.basis[t].iter().enumerate() {
            row[self.col(t, qi)] = p.deriv_at(da, db, x, y);
        }
        row
    }

    /// The unit functional of ordinate (i, j, k) of triangle t.
    fn ordinate_row(&self, t: usize, ijk: [usize; 3]) -> Vec<Q> {
        let mut row = vec![Q::zero(); self.unknowns()];
        let qi = self.basis[t].iter().position(|(e, _)| *e == ijk).unwrap();
        row[self.col(t, qi)] = Q::one();
        row
    }

    /// The triangle and exponents of an ordinate at the domain point `p` (the first triangle
    /// that has one there).
    fn ordinate_at(&self, p: DVec2) -> (usize, [usize; 3]) {
        for (t, tri) in self.tris.iter().enumerate() {
            for (e, _) in &self.basis[t] {
                let a = self.abscissa(tri, *e);
                if (a - p).length() < 1e-9 {
                    return (t, *e);
                }
            }
        }
        panic!("no ordinate at {p}")
    }

    fn abscissa(&self, tri: &[usize; 3], e: [usize; 3]) -> DVec2 {
        let mut s = DVec2::ZERO;
        for m in 0..3 {
            let v = &self.pts[tri[m]];
            s += DVec2::new(fq(&v[0]), fq(&v[1])) * e[m] as f64;
        }
        s / self.n as f64
    }

    /// The C^r conditions of every interior edge.
    fn conditions(&self) -> Vec<Vec<Q>> {
        let mut rows = Vec::new();
        for t in 0..self.tris.len() {
            for u in t + 1..self.tris.len() {
                let shared: Vec<usize> = self.tris[t]
                    .iter()
                    .copied()
                    .filter(|v| self.tris[u].contains(v))
                    .collect();
                if shared.len() != 2 {
                    continue;
                }
                let (a, b) = (&self.pts[shared[0]], &self.pts[shared[1]]);
                for m in 0..=self.n {
                    let s = q(m as i64, self.n as i64);
                    let x = &a[0] + (&b[0] - &a[0]) * &s;
                    let y = &a[1] + (&b[1] - &a[1]) * &s;
                    for da in 0..=self.r {
                        for db in 0..=self.r - da {
                            let mut row = self.deriv_row(t, da, db, &x, &y);
                            for (c, v) in self.deriv_row(u, da, db, &x, &y).into_iter().enumerate()
                            {
                                row[c] -= v;
                            }
                            rows.push(row);
                        }
                    }
                }
            }
        }
        rows
    }

    /// The span of the C^r conditions (to which functionals are added).
    fn space(&self) -> Span {
        let mut s = Span::default();
        for row in self.conditions() {
            s.insert(row);
        }
        s
    }

    /// dim S_n^r: unknowns − rank of the conditions.
    fn dimension(&self) -> usize {
        self.unknowns() - self.space().rank()
    }
}

/// The span of rows over ℚ (dense elimination; each stored row has a unit pivot and zeros
/// at the pivots of the rows stored before it).
#[derive(Clone, Default)]
struct Span {
    rows: Vec<(usize, Vec<Q>)>,
}

impl Span {
    fn reduce(&self, mut v: Vec<Q>) -> Vec<Q> {
        for (p, row) in &self.rows {
            if !v[*p].is_zero() {
                let f = v[*p].clone();
                for (x, y) in v.iter_mut().zip(row) {
                    if !y.is_zero() {
                        *x -= &f * y;
                    }
                }
            }
        }
        v
    }
    /// Adds v; whether it was independent of the span.
    fn insert(&mut self, v: Vec<Q>) -> bool {
        let v = self.reduce(v);
        match v.iter().position(|x| !x.is_zero()) {
            None => false,
            Some(p) => {
                let inv = Q::one() / &v[p];
                self.rows
                    .push((p, v.into_iter().map(|x| x * &inv).collect()));
                true
            }
        }
    }
    fn contains(&self, v: Vec<Q>) -> bool {
        self.reduce(v).iter().all(Zero::is_zero)
    }
    fn rank(&self) -> usize {
        self.rows.len()
    }
}

/// The exact vertices and triangles of an asset's first triangulation.
fn asset_triangulation(name: &str) -> (Vec<[Q; 2]>, Vec<[usize; 3]>, usize, usize) {
    let j = asset_json(name);
    let t = &j["triangulations"][0];
    let pts = t["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [json_q(&p[0]), json_q(&p[1])])
        .collect();
    let tris = t["triangles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            let a: Vec<usize> = v
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap() as usize)
                .collect();
            [a[0], a[1], a[2]]
        })
        .collect();
    let n = t["degree"].as_u64().unwrap() as usize;
    let r = t["smoothness"].as_u64().unwrap() as usize;
    (pts, tris, n, r)
}

/// ρ(n, r) from its definition (44), dim τ_n^r − (n+1)‾, by exact rank on the Clough–Tocher
/// split of (0, 0), (3, 0), (0, 3) at its centroid (1, 1).
fn rho_exact(n: usize, r: usize) -> usize {
    let pts = vec![
        [q(0, 1), q(0, 1)],
        [q(3, 1), q(0, 1)],
        [q(0, 1), q(3, 1)],
        [q(1, 1), q(1, 1)],
    ];
    let ct = ExactSplines::new(pts, vec![[0, 1, 3], [1, 2, 3], [2, 0, 3]], n, r);
    ct.dimension() - (n + 1) * (n + 2) / 2
}

/// The anchors of the scene's markers drawn for the marks of a figure, from the figure's own
/// classification, as (position, mark) pairs.
fn marks_of(marks: &[figures::Marked]) -> Vec<(DVec2, figures::OrdinateMark)> {
    marks.iter().map(|m| (m.pos, m.mark)).collect()
}

/// ρ(n, r) from the definition (44) by independent exact rank: ρ(3,1) = 2, ρ(2,1) = 0,
/// ρ(5,2) = 4, ρ(6,2) = 9 (the values behind Farin's dim τ_3^1 = 12 and dim τ_6^2 = 37).
#[test]
fn rho_by_independent_exact_rank() {
    assert_eq!(rho_exact(3, 1), 2);
    assert_eq!(rho_exact(2, 1), 0);
    assert_eq!(rho_exact(5, 2), 4);
}

/// Farin Fig. 8 / Example 5: adding the scene's two cubic triangles at once to its two built
/// C¹ patches raises the exact dimension by ρ(3,1) = 2 (independent rank: 13 → 15), and the
/// scene's markers say the same: the 5 "•" and the 1 "plane quadrilateral" ordinate lie in
/// the span of the built ordinates and the C¹ conditions, the 2 free ones are independent of
/// it, and the 1 "O" is determined by the built and the free ones.
#[test]
fn farin_fig8_adds_rho_3_1_degrees_of_freedom() {
    let name = "farin-fig8-rho-3-1";
    let (pts, tris, n, r) = asset_triangulation(name);
    assert_eq!((n, r), (3, 1));
    let json = asset_json(name);
    let built: Vec<usize> = json["render"]["figure"]["built"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    let all = ExactSplines::new(pts.clone(), tris.clone(), n, r);
    let before = ExactSplines::new(pts.clone(), built.iter().map(|&b| tris[b]).collect(), n, r);
    let (d_all, d_before) = (all.dimension(), before.dimension());
    assert_eq!((d_before, d_all), (13, 15));
    assert_eq!(d_all - d_before, rho_exact(3, 1));

    let doc = scene(name);
    let fig = figures::added_triangles(&doc.triangulations[0], &built).unwrap();
    use figures::OrdinateMark::*;
    let counts = [Given, Fixed, Plane, Free, Determined].map(|m| fig.count(m));
    assert_eq!(counts, [16, 5, 1, 2, 1], "given, •, plane, free, O");
    assert_eq!((fig.dim_built, fig.dim_all), (d_before, d_all));
    // The built ordinates span, with the conditions, what the built patches fix.
    let mut span = all.space();
    for &b in &built {
        for (e, _) in &all.basis[b] {
            span.insert(all.ordinate_row(b, *e));
        }
    }
    let row_at = |p: DVec2| {
        let (t, e) = all.ordinate_at(p);
        all.ordinate_row(t, e)
    };
    let marks = marks_of(&fig.marks);
    for (p, m) in &marks {
        if matches!(m, Fixed | Plane) {
            assert!(
                span.contains(row_at(*p)),
                "{m:?} at {p} is not fixed by the built patches"
            );
        }
    }
    let free: Vec<DVec2> = marks.iter().filter(|x| x.1 == Free).map(|x| x.0).collect();
    for p in &free {
        assert!(
            span.insert(row_at(*p)),
            "free ordinate at {p} is determined"
        );
    }
    for (p, m) in &marks {
        if *m == Determined {
            assert!(span.contains(row_at(*p)), "O at {p} is not determined");
        }
    }
    // Built + free determine the whole spline: rank = number of unknowns.
    assert_eq!(span.rank(), all.unknowns());
    // The picture names ρ(3,1) = 2 and draws a marker for every ordinate.
    let l = figures::AddedTriangles::display_list(&fig);
    label_at(&l, "ρ(3,1) = 15 − 13 = 2");
}

/// The data functionals of the interpolation problem on a Clough–Tocher split (our reading of
/// the cut-off statement, m = n − 2r − 1, Q^k_{i,j} = j/(k+1)·P_i + (1 − j/(k+1))·P_{i+1}):
/// (V_r) all partials of order ≤ r at the corners; (E_ρ), ρ = 1..r, the ρ-th derivative in
/// the direction from the edge's midpoint to the split point at the m + ρ points
/// Q^{m+ρ}_{i,j}, j = 1..m+ρ.
fn ct_data(
    s: &ExactSplines,
    corners: &[usize; 3],
    c: usize,
    upto: usize,
) -> (Vec<Vec<Q>>, Vec<Vec<Q>>) {
    let (n, r) = (s.n, s.r);
    let tri_with = |a: usize, b: Option<usize>| {
        s.tris
            .iter()
            .position(|t| t.contains(&a) && b.is_none_or(|b| t.contains(&b)))
            .unwrap()
    };
    let mut v = Vec::new();
    for &p in corners {
        let t = tri_with(p, None);
        for da in 0..=r {
            for db in 0..=r - da {
                v.push(s.deriv_row(t, da, db, &s.pts[p][0], &s.pts[p][1]));
            }
        }
    }
    let m = n as i64 - 2 * r as i64 - 1;
    let mut e = Vec::new();
    for i in 0..3 {
        let (a, b) = (corners[i], corners[(i + 1) % 3]);
        let t = tri_with(a, Some(b));
        let (pa, pb, pc) = (&s.pts[a], &s.pts[b], &s.pts[c]);
        let d = [
            &pc[0] - (&pa[0] + &pb[0]) / q(2, 1),
            &pc[1] - (&pa[1] + &pb[1]) / q(2, 1),
        ];
        for rho in 1..=upto {
            let k = m + rho as i64;
            for j in 1..=k {
                let w = q(j, k + 1);
                let x = &w * &pa[0] + (Q::one() - &w) * &pb[0];
                let y = &w * &pa[1] + (Q::one() - &w) * &pb[1];
                // (d·∇)^ρ = Σ_a C(ρ, a) d_x^a d_y^(ρ−a) ∂x^a ∂y^(ρ−a).
                let mut row = vec![Q::zero(); s.unknowns()];
                for da in 0..=rho {
                    let c = factorial(rho) / (factorial(da) * factorial(rho - da))
                        * pow(&d[0], da)
                        * pow(&d[1], rho - da);
                    for (col, val) in s.deriv_row(t, da, rho - da, &x, &y).into_iter().enumerate() {
                        row[col] += &c * val;
                    }
                }
                e.push(row);
            }
        }
    }
    (v, e)
}

/// Farin Fig. 10 / Theorem 9 by independent exact rank on the scene's split, (n, r) = (5, 2):
/// dim τ_5^2 = 25; the 21 data of (V2) + (E1) are independent and carry exactly the
/// information of the scene's 30 "•"; each pair of "□" next to a corner adds only one
/// degree of freedom (one fixes the other, through the fat butterfly), and with (E2) the 27
/// data have rank 24 — for data in general position the problem has no solution.
#[test]
fn farin_fig10_interpolation_problem_is_overdetermined() {
    let name = "farin-fig10-ct-incompatibility";
    let (pts, tris, n, r) = asset_triangulation(name);
    assert_eq!((n, r), (5, 2));
    let s = ExactSplines::new(pts, tris, n, r);
    let space = s.space();
    assert_eq!(s.unknowns() - space.rank(), 25, "dim τ_5^2");
    assert_eq!(s.unknowns() - space.rank(), 21 + rho_exact(5, 2));
    let (corners, c) = ([0, 1, 2], 3);
    let (v2, e1) = ct_data(&s, &corners, c, 1);
    let (_, e12) = ct_data(&s, &corners, c, 2);
    assert_eq!((v2.len(), e1.len(), e12.len()), (18, 3, 9));
    let rank_with = |rows: &[Vec<Q>]| {
        let mut sp = space.clone();
        rows.iter().filter(|r| sp.insert((*r).clone())).count()
    };
    let data: Vec<Vec<Q>> = v2.iter().chain(&e1).cloned().collect();
    assert_eq!(rank_with(&data), 21, "(V2) + (E1) are independent");
    let all: Vec<Vec<Q>> = v2.iter().chain(&e12).cloned().collect();
    assert_eq!(all.len(), 27);
    assert_eq!(rank_with(&all), 24, "(V2) + (E2): 27 data of rank 24");

    let doc = scene(name);
    let fig = figures::ct_incompatibility(&doc.triangulations[0], 0).unwrap();
    use figures::OrdinateMark::*;
    assert_eq!((fig.count(Fixed), fig.count(Prescribed)), (30, 6));
    let row_at = |p: DVec2| {
        let (t, e) = s.ordinate_at(p);
        s.ordinate_row(t, e)
    };
    let marks = marks_of(&fig.marks);
    let dots: Vec<Vec<Q>> = marks
        .iter()
        .filter(|x| x.1 == Fixed)
        .map(|x| row_at(x.0))
        .collect();
    // The • carry the information of (V2) + (E1): same rank, and together no more.
    assert_eq!(rank_with(&dots), 21);
    let both: Vec<Vec<Q>> = dots.iter().chain(&data).cloned().collect();
    assert_eq!(rank_with(&both), 21);
    // The □: 6 of them, of rank 3 over the •; the two next to each corner are tied.
    let squares: Vec<DVec2> = marks
        .iter()
        .filter(|x| x.1 == Prescribed)
        .map(|x| x.0)
        .collect();
    let with_sq: Vec<Vec<Q>> = dots
        .iter()
        .cloned()
        .chain(squares.iter().map(|p| row_at(*p)))
        .collect();
    assert_eq!(rank_with(&with_sq), 24);
    for &k in &corners {
        let pk = DVec2::new(fq(&s.pts[k][0]), fq(&s.pts[k][1]));
        let mut near: Vec<DVec2> = squares.clone();
        near.sort_by(|a, b| (*a - pk).length().total_cmp(&(*b - pk).length()));
        let pair: Vec<Vec<Q>> = dots
            .iter()
            .cloned()
            .chain(near[..2].iter().map(|p| row_at(*p)))
            .collect();
        let one: Vec<Vec<Q>> = dots
            .iter()
            .cloned()
            .chain(std::iter::once(row_at(near[0])))
            .collect();
        assert_eq!((rank_with(&one), rank_with(&pair)), (22, 22), "corner {k}");
    }
    // The drawn butterfly at P1 holds both □ of that corner and the edge ordinate between.
    let bf: Vec<figures::OrdinateMark> = fig.butterfly.iter().map(|&i| fig.marks[i].mark).collect();
    assert_eq!(bf, vec![Fixed, Prescribed, Determined, Prescribed, Fixed]);
}

/// The independent dimension of an asset's triangulation, and Farin's count (48) and
/// Schumaker's lower bound computed here from the counts of the triangulation.
fn theorem11_numbers(name: &str) -> (usize, i64, i64) {
    let (pts, tris, n, r) = asset_triangulation(name);
    let s = ExactSplines::new(pts.clone(), tris.clone(), n, r);
    let dim = s.dimension();
    // Edges with the triangles on each side.
    let mut edges: std::collections::BTreeMap<(usize, usize), usize> = Default::default();
    for t in &tris {
        for m in 0..3 {
            let (a, b) = (t[m], t[(m + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let boundary: std::collections::BTreeSet<usize> = edges
        .iter()
        .filter(|(_, c)| **c == 1)
        .flat_map(|((a, b), _)| [*a, *b])
        .collect();
    let interior: Vec<usize> = (0..pts.len()).filter(|v| !boundary.contains(v)).collect();
    let e_i = edges.values().filter(|c| **c == 2).count() as i64;
    let bar = |k: i64| if k <= 0 { 0 } else { k * (k + 1) / 2 };
    let (ni, ri) = (n as i64, r as i64);
    let farin = bar(ni + 1)
        + interior.len() as i64 * rho_exact(n, r) as i64
        + (boundary.len() as i64 - 3) * bar(ni - ri);
    // Schumaker: (n+2 choose 2) + (n−r+1 choose 2)·E_I − [(n+2 choose 2) − (r+2 choose 2)]·V_I + Σ σ_v.
    let c2 = |k: i64| if k < 2 { 0 } else { k * (k - 1) / 2 };
    let mut sigma = 0;
    for &v in &interior {
        let nb: Vec<usize> = edges
            .keys()
            .filter_map(|&(a, b)| {
                if a == v {
                    Some(b)
                } else if b == v {
                    Some(a)
                } else {
                    None
                }
            })
            .collect();
        let mut slopes: Vec<[Q; 2]> = Vec::new();
        for w in nb {
            let d = [&pts[w][0] - &pts[v][0], &pts[w][1] - &pts[v][1]];
            if !slopes
                .iter()
                .any(|s| &s[0] * &d[1] - &s[1] * &d[0] == Q::zero())
            {
                slopes.push(d);
            }
        }
        let e = slopes.len() as i64;
        sigma += (1..=ni - ri)
            .map(|j| (ri + j + 1 - j * e).max(0))
            .sum::<i64>();
    }
    let lower = c2(ni + 2) + c2(ni - ri + 1) * e_i
        - (c2(ni + 2) - c2(ri + 2)) * interior.len() as i64
        + sigma;
    (dim, farin, lower)
}

/// Theorem 11 scenes, by independent exact rank: Morgan–Scott at its symmetric position has
/// dim S_2^1 = 7 where eq. (48) and the lower bound say 6 (and a perturbed copy has 6); the
/// convex quadrilateral with both diagonals has 8 where eq. (48) says 7 (the lower bound,
/// counting the two slopes at the centre, says 8). The scenes' labels show these numbers.
#[test]
fn theorem11_scenes_show_the_exact_dimension_beside_farins_count() {
    for (name, want) in [
        ("theorem11-morgan-scott", (7, 6, 6)),
        ("theorem11-quadrilateral-diagonals", (8, 7, 8)),
    ] {
        let got = theorem11_numbers(name);
        assert_eq!(got, want, "{name}: (exact, Theorem 11, lower bound)");
        let (_, l) = scene_list(name);
        label_at(&l, &format!("exact dim S₂¹ = {}", want.0));
        label_at(&l, &format!("Theorem 11 (48): {}", want.1));
        label_at(&l, &format!("lower bound: {}", want.2));
        // One blue (free) marker per degree of freedom.
        let blue = l
            .items
            .iter()
            .filter(|i| matches!(i, Item::Point { color, radius, .. } if *color == blossom_render::Color::BLUE && *radius > 4.0))
            .count();
        assert_eq!(blue, want.0 + 1, "{name}: determining set + legend marker");
    }
    // Morgan–Scott moved off its symmetric position: the generic dimension 6.
    let (mut pts, tris, n, r) = asset_triangulation("theorem11-morgan-scott");
    pts[3][0] += q(1, 50);
    assert_eq!(ExactSplines::new(pts, tris, n, r).dimension(), 6);
}
