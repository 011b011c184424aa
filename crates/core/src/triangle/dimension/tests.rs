//! Dimension tests: exact rank against Farin's anchors, the closed form, the lower bound, and
//! the configurations where Farin's Theorem 11 fails.

use super::*;
use crate::triangle::continuity::check_continuity;
use crate::triangle::{Bary, Domain};
use glam::DVec3;
use num_traits::Zero;

fn q(a: i64, b: i64) -> BigRational {
    BigRational::new(a.into(), b.into())
}

fn exact_mesh(pts: &[(i64, i64, i64)], tris: Vec<[usize; 3]>) -> Triangulation {
    // (x, y, denominator)
    Triangulation::new_exact(
        pts.iter().map(|&(x, y, d)| [q(x, d), q(y, d)]).collect(),
        tris,
    )
    .unwrap()
}

fn dim(mesh: &Triangulation, n: usize, r: usize) -> usize {
    SplineSpace::new(mesh.clone(), n, r)
        .unwrap()
        .analyze()
        .dimension
}

#[test]
fn farin_anchors_by_exact_rank() {
    let ct = clough_tocher_split();
    assert_eq!(dim(&ct, 3, 1), 12, "dim τ_3^1");
    assert_eq!(dim(&ct, 6, 2), 37, "dim τ_6^2");
    // Example 5 / eq. (44): ρ(3,1) = 12 − 10 = 2.
    assert_eq!(rho(3, 1), 2);
    assert_eq!(rho_printed(3, 1), Some(2));
    assert_eq!(rho_printed(6, 2), Some(9));
    assert_eq!(dim_clough_tocher(6, 2), 37);
}

#[test]
fn theorem7_by_exact_rank() {
    let ct = clough_tocher_split();
    // n = 1 is outside Theorem 6's range 1 ≤ r: τ_1^0 (piecewise linear, 4 vertices) has
    // dimension 4, τ_1^1 = P_1 has 3.
    assert_eq!(dim(&ct, 1, 0), 4);
    assert_eq!(dim(&ct, 1, 1), 3);
    for n in 2..=6 {
        let full = (n + 1) * (n + 2) / 2;
        assert_eq!(dim(&ct, n, n - 1), full, "τ_{n}^{}", n - 1);
        assert_eq!(dim(&ct, n, n), full);
        assert_eq!(rho(n, n - 1), 0);
        assert_eq!(rho_printed(n, n - 1), Some(0));
    }
}

/// The closed form, proven by exact rank for every n ≤ 10 and r ≤ n (about half a second in
/// a debug build, so it always runs).
#[test]
fn closed_form_on_clough_tocher_up_to_10() {
    let table = ct_table(10);
    assert_eq!(table.len(), 65);
    for row in table {
        assert_eq!(row.exact as i64, row.closed_form, "n={} r={}", row.n, row.r);
    }
}

/// The printed Theorem 6 against the proven closed form on the Clough–Tocher split, for
/// 1 ≤ r ≤ n ≤ 10 (the statement of the module documentation and docs/MATH.md): they agree
/// exactly when r ≤ 2 or r ≥ n − 1; in the 21 other cases the printed reading is too large,
/// e.g. (n, r) = (5, 3): 22 instead of 21.
#[test]
fn printed_theorem6_is_too_large_in_21_cases_up_to_10() {
    let mut wrong = Vec::new();
    for row in ct_table(10).into_iter().filter(|r| r.r >= 1) {
        let Some(printed) = row.printed else { continue };
        if printed != row.closed_form {
            assert!(
                printed > row.closed_form,
                "n={} r={}: printed is smaller",
                row.n,
                row.r
            );
            assert!(row.r > 2 && row.r + 1 < row.n, "n={} r={}", row.n, row.r);
            wrong.push((row.n, row.r, printed, row.closed_form));
        } else {
            assert_eq!(row.exact as i64, printed);
        }
    }
    assert_eq!(wrong.len(), 21, "{wrong:?}");
    assert!(
        wrong.iter().any(|w| w.0 == 5 && w.1 == 3 && w.2 - w.3 == 1),
        "{wrong:?}"
    );
}

#[test]
fn printed_reading_disagreements_are_where_expected() {
    // The printed reading agrees for r ≤ 2 and fails e.g. at (5,3), (6,3), (7,3).
    for row in ct_table(7) {
        if row.r >= 1 && row.r <= 2 {
            assert_eq!(
                row.printed,
                Some(row.closed_form),
                "n={} r={}",
                row.n,
                row.r
            );
        }
    }
    assert_eq!(rho(5, 3), 0);
    assert_eq!(rho_printed(5, 3), Some(1));
    assert_eq!(rho(6, 3), 2);
    assert_eq!(rho_printed(6, 3), Some(3));
    assert_eq!(rho(7, 3), 6);
    assert_eq!(rho_printed(7, 3), Some(7));
    // For 2r + 1 ≤ n the closed form is (n−2r)(n−r) + ⌊r²/4⌋.
    for n in 1..20 {
        for r in 0..=(n - 1) / 2 {
            let e = ((n - 2 * r) * (n - r) + r * r / 4) as i64;
            assert_eq!(rho(n, r), e, "n={n} r={r}");
        }
    }
}

#[test]
fn corollary8_derivatives_of_order_r_plus_1_are_continuous_at_the_centroid() {
    let ct = clough_tocher_split();
    for (n, r) in [(3, 1), (4, 1), (5, 2), (6, 2)] {
        let sp = SplineSpace::new(ct.clone(), n, r).unwrap();
        let a = sp.analyze();
        let vals: Vec<BigRational> = (0..a.dimension)
            .map(|i| q(((i * 7919) % 13) as i64 - 6, 1 + (i % 3) as i64))
            .collect();
        let x: Vec<f64> = a
            .spline_from_free(&vals)
            .unwrap()
            .iter()
            .map(crate::triangle::mesh::rational_f64)
            .collect();
        let patches = sp.patches(&x).unwrap();
        let centre = glam::DVec2::splat(1.0 / 3.0);
        // All mixed derivatives ∂^{a+b}/∂x^a∂y^b, a + b = r + 1, at the centroid.
        for ord in 0..=r + 1 {
            for ax in 0..=ord {
                let vals: Vec<f64> = patches
                    .iter()
                    .map(|p| {
                        let d = p.domain().unwrap();
                        let mut dirs = vec![d.direction(glam::DVec2::X); ax];
                        dirs.extend(vec![d.direction(glam::DVec2::Y); ord - ax]);
                        p.mixed_derivative(d.barycentric(centre), &dirs)
                    })
                    .collect();
                let scale = vals.iter().map(|v| v.abs()).fold(1.0, f64::max);
                for v in &vals {
                    assert!(
                        (v - vals[0]).abs() < 1e-8 * scale,
                        "n={n} r={r} ord={ord}: {vals:?}"
                    );
                }
            }
        }
    }
}

/// A convex quadrilateral with its diagonals: vertex 4 is the diagonals' intersection.
fn star_of_four() -> Triangulation {
    // Diagonals (0,0)-(4,4) and (4,0)-(0,4) meet at (2,2); a non-square quadrilateral:
    // vertices (0,0), (6,0), (4,4)… use the lines y = x and y = 6 − 2x: they meet at (2,2).
    exact_mesh(
        &[(0, 0, 1), (3, 0, 1), (3, 3, 1), (1, 4, 1), (2, 2, 1)],
        vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
    )
}

#[test]
fn star_of_four_with_both_diagonals_exceeds_theorem11() {
    let m = star_of_four();
    let t = Topology::of(&m);
    assert_eq!(t.excluded_vertices, vec![4], "{t:?}");
    assert_eq!(t.slopes, vec![2]);
    for (n, r) in [(2, 1), (3, 1), (4, 1), (4, 2), (5, 2)] {
        let rep = SplineSpace::new(m.clone(), n, r).unwrap().report();
        let farin = rep.farin.unwrap();
        assert!(
            rep.dimension() as i64 > farin,
            "n={n} r={r}: exact {} vs Theorem 11 {farin}",
            rep.dimension()
        );
        // Cells: the lower bound is exact.
        assert_eq!(Some(rep.dimension() as i64), rep.lower_bound, "n={n} r={r}");
    }
    assert_eq!(dim(&m, 2, 1), 8);
}

#[test]
fn star_of_five_overcounted_by_theorem11_for_r2() {
    // A convex pentagon around (0,0) with five distinct edge slopes.
    let m = exact_mesh(
        &[
            (0, 0, 1),
            (5, 0, 1),
            (2, 4, 1),
            (-3, 3, 1),
            (-4, -2, 1),
            (1, -5, 1),
        ],
        vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5], [0, 5, 1]],
    );
    let rep = SplineSpace::new(m.clone(), 5, 2).unwrap().report();
    assert_eq!(rep.topology.slopes, vec![5]);
    assert_eq!(rep.dimension(), 36);
    assert_eq!(rep.farin, Some(37));
    assert_eq!(rep.lower_bound, Some(36));
    // For r = 1 Theorem 11 holds there (σ = 0 for any e ≥ 3).
    let rep = SplineSpace::new(m, 4, 1).unwrap().report();
    assert_eq!(Some(rep.dimension() as i64), rep.farin);
}

/// A square with a square hole: eight triangles, no interior vertex, b = 8.
fn annulus() -> Triangulation {
    exact_mesh(
        &[
            (0, 0, 1),
            (6, 0, 1),
            (6, 6, 1),
            (0, 6, 1),
            (2, 2, 1),
            (4, 2, 1),
            (4, 4, 1),
            (2, 4, 1),
        ],
        vec![
            [0, 1, 5],
            [0, 5, 4],
            [1, 2, 6],
            [1, 6, 5],
            [2, 3, 7],
            [2, 7, 6],
            [3, 0, 4],
            [3, 4, 7],
        ],
    )
}

#[test]
fn corollary12_overcounts_on_a_ring_and_the_lower_bound_is_withheld() {
    // The exact dimensions of the ring (computed by exact rank and, for r = 0, equal to the
    // C⁰ ordinate count V + E(n−1) + T(n−1)(n−2)/2 = 8 + 16·3 + 8·3 = 80 at n = 4).
    let m = annulus();
    let t = Topology::of(&m);
    assert!(t.one_hole() && !t.simply_connected());
    for (n, r, exact, cor12) in [
        (4, 0, 80, 81),
        (4, 1, 48, 51),
        (4, 2, 24, 31),
        (5, 3, 27, 36),
    ] {
        let rep = SplineSpace::new(m.clone(), n, r).unwrap().report();
        assert_eq!(rep.farin_formula, "corollary 12");
        assert_eq!(rep.dimension(), exact, "n={n} r={r}");
        assert_eq!(rep.farin, Some(cor12), "n={n} r={r}");
        assert_eq!(rep.lower_bound, None);
    }
    // Schumaker's formula itself would exceed the truth here (11 > 8 at n = 1, r = 0).
    assert_eq!(schumaker_lower_bound(&m, 1, 0), 11);
    assert_eq!(dim(&m, 1, 0), 8);
}

fn morgan_scott(perturb: bool) -> Triangulation {
    // Outer (0,0), (6,0), (0,6); inner w_i = g + (m_i − g)/2 with g = (2,2) the centroid and
    // m_i the midpoint of the edge opposite v_i: the lines v_i w_i meet at g (symmetric case).
    let w3 = (5, 2, 2);
    let w1 = if perturb { (51, 50, 20) } else { (5, 5, 2) };
    exact_mesh(
        &[(0, 0, 1), (6, 0, 1), (0, 6, 1), w1, (2, 5, 2), w3],
        vec![
            [0, 1, 5],
            [1, 2, 3],
            [2, 0, 4],
            [0, 5, 4],
            [1, 3, 5],
            [2, 4, 3],
            [3, 4, 5],
        ],
    )
}

#[test]
fn morgan_scott_special_position() {
    let sym = morgan_scott(false);
    let generic = morgan_scott(true);
    let rs = SplineSpace::new(sym, 2, 1).unwrap().report();
    let rg = SplineSpace::new(generic, 2, 1).unwrap().report();
    assert_eq!(rs.farin, Some(6));
    assert_eq!(rs.lower_bound, Some(6));
    assert_eq!(rs.dimension(), 7, "symmetric Morgan–Scott");
    assert_eq!(rg.dimension(), 6, "perturbed Morgan–Scott");
}

#[test]
fn lower_bound_never_exceeds_the_exact_dimension() {
    let ms = morgan_scott(true);
    let meshes = [clough_tocher_split(), star_of_four(), ms];
    for m in &meshes {
        for n in 1..=5 {
            for r in 0..=n.min(3) {
                let rep = SplineSpace::new(m.clone(), n, r).unwrap().report();
                assert!(
                    rep.lower_bound.unwrap() <= rep.dimension() as i64,
                    "n={n} r={r}"
                );
            }
        }
    }
}

#[test]
fn c0_dimension_is_the_ordinate_count_and_theorem11_counts_for_r0() {
    let m = morgan_scott(true);
    for n in 1..=4 {
        let sp = SplineSpace::new(m.clone(), n, 0).unwrap();
        let t = Topology::of(&m);
        let expect =
            t.vertices + t.edges * (n - 1) + t.triangles * (n - 1) * n.saturating_sub(2) / 2;
        assert_eq!(sp.ordinate_count(), expect);
        assert_eq!(sp.analyze().dimension, expect);
    }
}

fn random_mesh() -> Triangulation {
    // A jittered 4×3 grid with rational coordinates, Delaunay-triangulated.
    let mut pts = Vec::new();
    for i in 0..4i64 {
        for j in 0..3i64 {
            let jx = ((i * 7 + j * 3) % 5) - 2;
            let jy = ((i * 3 + j * 5) % 7) - 3;
            pts.push((10 * i + jx, 10 * j + jy, 10));
        }
    }
    let f: Vec<glam::DVec2> = pts
        .iter()
        .map(|&(x, y, d)| glam::DVec2::new(x as f64 / d as f64, y as f64 / d as f64))
        .collect();
    let tris = crate::triangle::mesh::delaunay_triangles(&f).unwrap();
    exact_mesh(&pts, tris)
}

#[test]
fn determining_set_determines_a_cr_spline() {
    let m = random_mesh();
    for (n, r) in [(3, 1), (5, 2)] {
        let sp = SplineSpace::new(m.clone(), n, r).unwrap();
        let a = sp.analyze();
        assert_eq!(a.determining_set.len(), a.dimension);
        // The first triangle's ordinates are all free.
        for id in sp.triangle_ordinates(0) {
            assert!(a.determining_set.contains(id));
        }
        let vals: Vec<BigRational> = (0..a.dimension)
            .map(|i| q(((i * 31) % 11) as i64 - 5, 3))
            .collect();
        let x = a.spline_from_free(&vals).unwrap();
        for (k, &id) in a.determining_set.iter().enumerate() {
            assert_eq!(x[id], vals[k]);
        }
        // Exactly in the kernel.
        for row in sp.conditions_exact() {
            let s: BigRational = row.iter().map(|(id, c)| c * &x[*id]).sum();
            assert!(s.is_zero());
        }
        // And C^r across every interior edge by the independent checker.
        let xf: Vec<f64> = x.iter().map(crate::triangle::mesh::rational_f64).collect();
        let patches = sp.patches(&xf).unwrap();
        for e in m.edges() {
            if let Some(rt) = e.right {
                let rep = check_continuity(&patches[e.left], &patches[rt], 1e-7).unwrap();
                assert!(rep.order.unwrap_or(0) >= r, "n={n} r={r}: {rep:?}");
            }
        }
        assert_eq!(
            Some(a.dimension as i64),
            SplineSpace::new(m.clone(), n, r)
                .unwrap()
                .report()
                .lower_bound
        );
    }
}

/// The exact spline whose free ordinates are e_k (the k-th of the determining set), in f64.
fn basis_spline(a: &Analysis, k: usize) -> Vec<f64> {
    let mut v = vec![BigRational::zero(); a.dimension];
    v[k] = q(1, 1);
    a.spline_from_free(&v)
        .unwrap()
        .iter()
        .map(crate::triangle::mesh::rational_f64)
        .collect()
}

#[test]
fn projector_matches_exact_dimension_and_is_least_change() {
    let m = random_mesh();
    let sp = SplineSpace::new(m.clone(), 4, 1).unwrap();
    let a = sp.analyze();
    let p = sp.projector().unwrap();
    assert_eq!(p.dimension(), a.dimension);
    let nn = sp.ordinate_count();
    let x: Vec<f64> = (0..nn)
        .map(|i| ((i * 37) % 17) as f64 * 0.1 - 0.8)
        .collect();
    let y = p.project(&x).unwrap();
    let conds = sp.conditions_f64();
    let res = |v: &[f64]| {
        conds
            .iter()
            .map(|row| row.iter().map(|(id, c)| c * v[*id]).sum::<f64>().abs())
            .fold(0.0, f64::max)
    };
    assert!(res(&y) < 1e-10, "{}", res(&y));
    // Idempotent.
    let yy = p.project(&y).unwrap();
    assert!(y.iter().zip(&yy).all(|(a, b)| (a - b).abs() < 1e-12));
    // Least change: x − y is orthogonal to every element of the space (exact basis vectors).
    for k in 0..a.dimension.min(8) {
        let s = basis_spline(&a, k);
        let dot: f64 = x
            .iter()
            .zip(&y)
            .zip(&s)
            .map(|((a, b), c)| (a - b) * c)
            .sum();
        assert!(dot.abs() < 1e-9, "{dot}");
    }
    // Keeping a dragged ordinate fixed.
    let f = sp.triangle_ordinates(3)[7];
    let z = p.project_fixed(&x, &[f]).unwrap();
    assert!((z[f] - x[f]).abs() < 1e-12);
    assert!(res(&z) < 1e-10);
    assert!(p.project_fixed(&x, &[nn]).is_err());
    assert!(p.project(&x[1..]).is_err());
}

/// max_i |a_i − b_i|.
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// max |a·v| over the f64 conditions of `sp`.
fn max_residual(sp: &SplineSpace, v: &[f64]) -> f64 {
    sp.conditions_f64()
        .iter()
        .map(|row| row.iter().map(|(id, c)| c * v[*id]).sum::<f64>().abs())
        .fold(0.0, f64::max)
}

#[test]
fn sparse_projector_equals_the_dense_svd_projector() {
    // Two independent constructions of the same orthogonal projector: the sparse QR
    // factorisation on exactly independent rows, and the SVD of all rows with a numerical
    // rank.
    for (m, n, r) in [
        (random_mesh(), 4, 1),
        (random_mesh(), 5, 2),
        (morgan_scott(false), 2, 1),
        (morgan_scott(true), 2, 1),
        (clough_tocher_split(), 5, 3),
    ] {
        let sp = SplineSpace::new(m, n, r).unwrap();
        let sparse = sp.projector().unwrap();
        let dense = Projector::from_rows(&sp.conditions_f64(), sp.ordinate_count(), 1e-9);
        assert_eq!(sparse.dimension(), dense.dimension(), "n={n} r={r}");
        assert_eq!(sparse.dimension(), sp.analyze().dimension, "n={n} r={r}");
        let x: Vec<DVec3> = (0..sp.ordinate_count())
            .map(|i| {
                let t = i as f64;
                DVec3::new((0.7 * t).sin(), (1.3 * t).cos(), 0.1 * t - 1.0)
            })
            .collect();
        let f = sp.triangle_ordinates(1)[2];
        for fixed in [vec![], vec![f]] {
            let a = sparse.project_fixed(&x, &fixed).unwrap();
            let b = dense.project_fixed(&x, &fixed).unwrap();
            let d = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (*p - *q).length())
                .fold(0.0, f64::max);
            assert!(d < 1e-9, "n={n} r={r} fixed={fixed:?}: {d}");
        }
    }
}

#[test]
fn projector_keeps_the_seventh_morgan_scott_spline() {
    // In the symmetric position the exact dimension is 7 (against the generic 6): the
    // projector must keep the extra spline, not project it away with the generic rank.
    let sp = SplineSpace::new(morgan_scott(false), 2, 1).unwrap();
    let a = sp.analyze();
    assert_eq!(a.dimension, 7);
    let p = sp.projector().unwrap();
    assert_eq!(p.dimension(), 7);
    // Every exact basis spline is fixed by P.
    for k in 0..7 {
        let s = basis_spline(&a, k);
        let ps = p.project(&s).unwrap();
        let d = s
            .iter()
            .zip(&ps)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-12, "basis spline {k}: {d}");
    }
}

#[test]
fn projector_on_a_few_hundred_triangles_meets_every_condition() {
    // S_6^2 on a Delaunay mesh of random dyadic points: the size where the dense SVD took
    // seconds. The projection meets all conditions, including the dependent ones left out of
    // the factor, and is idempotent.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut pts: Vec<glam::DVec2> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
        .iter()
        .map(|&(x, y)| glam::DVec2::new(x, y))
        .collect();
    while pts.len() < 160 {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let c = glam::DVec2::new(
            (seed % 1025) as f64 / 1024.0,
            ((seed >> 20) % 1025) as f64 / 1024.0,
        );
        if !pts.contains(&c) {
            pts.push(c);
        }
    }
    let m = Triangulation::delaunay(pts).unwrap();
    assert!(m.triangles().len() > 250);
    let sp = SplineSpace::new(m, 6, 2).unwrap();
    let p = sp.projector().unwrap();
    assert_eq!(p.dimension() as i64, schumaker_lower_bound(sp.mesh(), 6, 2));
    let x: Vec<f64> = (0..sp.ordinate_count())
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    let id = sp.triangle_ordinates(10)[12];
    let y = p.project_fixed(&x, &[id]).unwrap();
    assert!(max_residual(&sp, &y) < 1e-9, "{}", max_residual(&sp, &y));
    assert!((y[id] - x[id]).abs() < 1e-12);
    let yy = p.project_fixed(&y, &[id]).unwrap();
    assert!(y.iter().zip(&yy).all(|(a, b)| (a - b).abs() < 1e-10));
    // Later frames of the drag: one column added; the same as the full projection of the
    // moved spline with the ordinate kept, frame after frame.
    let col = p.drag_column(id).unwrap();
    let (y0, col0) = p.drag_start(&x, id).unwrap();
    assert!(y0.iter().zip(&y).all(|(a, b)| (a - b).abs() < 1e-13));
    let mut z = y.clone();
    let mut z0 = y.clone();
    col0.step(&mut z0, y[id] + 1.0).unwrap();
    for frame in 1..=20 {
        let v = y[id] + 0.05 * frame as f64;
        col.step(&mut z, v).unwrap();
        assert_eq!(z[id], v);
        let mut moved = z.clone();
        moved[id] = v;
        let full = p.project_fixed(&moved, &[id]).unwrap();
        assert!(max_diff(&z, &full) < 1e-9, "frame {frame}");
    }
    assert!(max_residual(&sp, &z) < 1e-9);
    // Against the full projection from the start of the drag.
    let mut moved = y.clone();
    moved[id] += 1.0;
    let full = p.project_fixed(&moved, &[id]).unwrap();
    assert!(max_diff(&z, &full) < 1e-9);
    assert!(max_diff(&z, &z0) < 1e-9);
    assert!(p.drag_column(sp.ordinate_count()).is_err());
    assert!(col.step(&mut z[1..].to_vec(), 0.0).is_err());
}

#[test]
fn dependent_rows_are_refused_by_the_sparse_factor() {
    let rows = vec![vec![(0, 1.0), (1, -1.0)], vec![(1, 2.0), (0, -2.0)]];
    assert!(Projector::from_independent_rows(&rows, 2).is_err());
    assert!(Projector::from_independent_rows(&[vec![(2, 1.0)]], 2).is_err());
    // The dense one finds the numerical rank 1 instead.
    let d = Projector::from_rows(&rows, 2, 1e-9);
    assert_eq!(d.rank(), 1);
    let y = d.project(&[1.0, 0.0]).unwrap();
    assert!((y[0] - 0.5).abs() < 1e-12 && (y[1] - 0.5).abs() < 1e-12);
}

#[test]
fn global_polynomials_lie_in_every_space() {
    // A cubic over a large triangle, restricted to each mesh triangle, is C^∞ across edges.
    let m = random_mesh();
    let big = Domain::new(
        glam::DVec2::new(-10.0, -10.0),
        glam::DVec2::new(20.0, -10.0),
        glam::DVec2::new(0.0, 20.0),
    )
    .unwrap();
    let vals: Vec<f64> = (0..10).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
    let g = TrianglePatch::with_domain(3, vals, big).unwrap();
    let patches: Vec<TrianglePatch<f64>> = m
        .triangles()
        .iter()
        .map(|t| {
            let b: Vec<Bary> = t.iter().map(|&v| big.barycentric(m.points()[v])).collect();
            g.reparametrize(b[0], b[1], b[2])
        })
        .collect();
    let sp = SplineSpace::new(m.clone(), 3, 3).unwrap();
    let x = sp.gather(&patches).unwrap();
    for row in sp.conditions_f64() {
        let s: f64 = row.iter().map(|(id, c)| c * x[*id]).sum();
        assert!(s.abs() < 1e-9, "{s}");
    }
    let y = sp.projector().unwrap().project(&x).unwrap();
    assert!(x.iter().zip(&y).all(|(a, b)| (a - b).abs() < 1e-9));
    // Point-valued ordinates project coordinate by coordinate.
    let pts: Vec<DVec3> = x.iter().map(|&v| DVec3::new(v, 2.0 * v, -v)).collect();
    let py = sp.projector().unwrap().project(&pts).unwrap();
    assert!((py[5] - pts[5]).length() < 1e-9);
}

#[test]
fn bad_spaces_are_errors() {
    let m = clough_tocher_split();
    assert!(SplineSpace::new(m.clone(), 2, 3).is_err());
    assert!(SplineSpace::new(m.clone(), 0, 0).is_err());
    let sp = SplineSpace::new(m, 2, 1).unwrap();
    assert!(sp.patches(&[0.0; 3]).is_err());
}

#[test]
fn the_exact_size_limit_names_the_size_and_is_checked_before_any_work() {
    // 632·633/2 = 200 028 local ordinates on one triangle: refused; 631·632/2 = 199 396 and
    // 76·77/2 = 2926: accepted.
    assert_eq!(check_exact_size(1, 75).unwrap(), 2926);
    assert_eq!(check_exact_size(1, 630).unwrap(), 199_396);
    let e = check_exact_size(1, 631).unwrap_err();
    assert!(
        matches!(
            e,
            Error::TooLarge {
                got: 200_028,
                limit: 200_000,
                ..
            }
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("1 triangle(s) of degree 631")
            && msg.contains("local ordinates 200028 exceeds the limit 200000"),
        "{msg}"
    );
    // Many small triangles count too (20 001 · 10 = 200 010); an absurd degree is the degree
    // limit (no overflow in the count).
    let e = check_exact_size(20_001, 3).unwrap_err().to_string();
    assert!(
        e.contains("20001 triangle(s) of degree 3") && e.contains("200010"),
        "{e}"
    );
    let e = check_exact_size(usize::MAX, 5000).unwrap_err().to_string();
    assert!(
        e.contains("spline degree 5000 exceeds the limit 1000"),
        "{e}"
    );
    let e = check_exact_size(usize::MAX / 2, 3).unwrap_err().to_string();
    assert!(e.contains(&format!("{}", usize::MAX)), "{e}");
    // exact_report checks first: the Clough–Tocher cell at n = 6 is within the limit.
    let ct = SplineSpace::new(clough_tocher_split(), 6, 2).unwrap();
    assert_eq!(ct.exact_report().unwrap().dimension(), 37);
    // 3 · 367·368/2 = 202 584: refused at once (an elimination of this size would take
    // minutes and the test runs in milliseconds).
    let big = SplineSpace::new(clough_tocher_split(), 366, 365).unwrap();
    let e = big.exact_report().unwrap_err().to_string();
    assert!(e.contains("202584 exceeds the limit 200000"), "{e}");
}

#[test]
fn the_condition_size_limit_names_edges_degree_and_smoothness() {
    // By hand: r = 1 has n rows of 4 entries per interior edge; the Clough–Tocher split
    // (3 interior edges) at n = 100, r = 99: 3 · Σ_{k=1}^{99} (101 − k)((k+1)(k+2)/2 + 1)
    // = 13 793 769 (summed outside the code).
    assert_eq!(check_condition_size(2950, 5, 1).unwrap(), 2950 * 20);
    assert_eq!(check_condition_size(7, 5, 0).unwrap(), 0);
    let e = check_condition_size(3, 100, 99).unwrap_err();
    assert!(
        matches!(
            e,
            Error::TooLarge {
                got: 13_793_769,
                limit: 1_000_000,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("3 interior edge(s) with degree 100 and smoothness 99"),
        "{e}"
    );
    assert!(check_condition_size(usize::MAX, 3, 2).is_err());
    // exact_report refuses it before building the conditions; r = 1 on the same cell is
    // fine (15 453 local ordinates).
    let sp = SplineSpace::new(clough_tocher_split(), 100, 99).unwrap();
    assert!(
        sp.exact_report()
            .unwrap_err()
            .to_string()
            .contains("13793769 exceeds the limit 1000000")
    );
    let sp = SplineSpace::new(clough_tocher_split(), 100, 1).unwrap();
    let rep = sp.exact_report().unwrap();
    assert_eq!(rep.dimension() as i64, dim_clough_tocher(100, 1));
    assert!(rep.certainty().is_proof());
}

/// Whether `set` determines the splines of `sp`: the conditions together with the unit rows
/// of `set` have full rank (independent exact rank), and `set` has `dim` elements.
fn determines(sp: &SplineSpace, set: &[usize], dim: usize) -> bool {
    let mut rows = sp.conditions_exact();
    for &id in set {
        rows.push(vec![(id, q(1, 1))]);
    }
    set.len() == dim
        && crate::triangle::exact::rank(&rows, sp.ordinate_count()) == sp.ordinate_count()
}

fn test_meshes() -> Vec<(&'static str, Triangulation)> {
    let star5 = exact_mesh(
        &[
            (0, 0, 1),
            (5, 0, 1),
            (2, 4, 1),
            (-3, 3, 1),
            (-4, -2, 1),
            (1, -5, 1),
        ],
        vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5], [0, 5, 1]],
    );
    vec![
        ("clough-tocher", clough_tocher_split()),
        ("star of four", star_of_four()),
        ("star of five", star5),
        ("annulus", annulus()),
        ("morgan-scott symmetric", morgan_scott(false)),
        ("morgan-scott perturbed", morgan_scott(true)),
        ("jittered grid", random_mesh()),
    ]
}

#[test]
fn modular_rank_agrees_with_exact_rational_elimination_on_every_test_mesh() {
    // Two fixed primes (reproducible) and two random ones.
    let fixed = [(1u64 << 61) - 1, (1u64 << 62) - 57];
    for (name, m) in test_meshes() {
        for n in 1..=5 {
            for r in 0..n.min(4) {
                let sp = SplineSpace::new(m.clone(), n, r).unwrap();
                let exact = sp.analyze_rational();
                assert_eq!(exact.certainty, Certainty::ExactRational);
                let with_fixed = sp.analyze_modular_with_primes(&fixed).unwrap();
                assert!(
                    determines(&sp, &with_fixed.determining_set, exact.dimension),
                    "{name} n={n} r={r}"
                );
                for a in [with_fixed, sp.analyze_modular(2)] {
                    assert_eq!(a.rank, exact.rank, "{name} n={n} r={r}");
                    assert_eq!(a.dimension, exact.dimension, "{name} n={n} r={r}");
                    assert_eq!(a.conditions, exact.conditions);
                    assert_eq!(a.determining_set.len(), a.dimension);
                    for id in sp.triangle_ordinates(0) {
                        assert!(a.determining_set.contains(id), "{name} n={n} r={r}");
                    }
                    assert!(a.spline_from_free(&[]).is_err());
                }
            }
        }
    }
}

#[test]
fn special_positions_are_never_misreported_by_the_modular_path() {
    // Morgan–Scott: 7, not the generic 6; the lower bound (6) cannot prove it, so the answer
    // is probabilistic, and never below the truth.
    let sp = SplineSpace::new(morgan_scott(false), 2, 1).unwrap();
    for _ in 0..5 {
        let a = sp.analyze_modular(1);
        assert_eq!(a.dimension, 7);
        assert!(
            !matches!(
                a.certainty,
                Certainty::Proven {
                    reason: ProofReason::SchumakerLowerBound,
                    ..
                }
            ),
            "{:?}",
            a.certainty
        );
    }
    let a = sp.analyze_modular(2);
    match a.certainty {
        Certainty::Probabilistic {
            primes,
            log2_failure,
        } => {
            assert_eq!(primes, 2);
            assert!(log2_failure < -64.0, "{log2_failure}");
        }
        Certainty::Proven {
            reason: ProofReason::HadamardBound,
            ..
        } => {}
        c => panic!("{c:?}"),
    }
    assert!(a.certainty.describe().contains("probability") || a.certainty.is_proof());
    // Chosen primes: only the bound direction is claimed.
    let a = sp.analyze_modular_with_primes(&[(1 << 61) - 1]).unwrap();
    assert_eq!(a.dimension, 7);
    assert!(matches!(
        a.certainty,
        Certainty::RankLowerBound { primes: 1 } | Certainty::Proven { .. }
    ));
    assert!(a.certainty.failure_log2().is_none() || a.certainty.is_proof());
    // A small chosen prime proves nothing (it may divide the minors): only the bound.
    for p in [3u64, 5, 7] {
        let a = sp.analyze_modular_with_primes(&[p]).unwrap();
        assert!(a.dimension >= 7, "p = {p}");
        assert_eq!(
            a.certainty,
            Certainty::RankLowerBound { primes: 1 },
            "p = {p}"
        );
    }
    // The quadrilateral with both diagonals (a singular vertex): the modular path meets
    // Schumaker's bound, which is exact on cells, and says it is proven. By hand:
    // (n+2 choose 2) + 4·(n−r+1 choose 2) − [(n+2 choose 2) − (r+2 choose 2)] + Σ_j (r+1−j)₊:
    // 6 + 4 − 3 + 1 = 8, 10 + 12 − 7 + 1 = 16, 21 + 24 − 15 + 3 = 33.
    let m = star_of_four();
    for (n, r, want) in [(2, 1, 8), (3, 1, 16), (5, 2, 33)] {
        let sp = SplineSpace::new(m.clone(), n, r).unwrap();
        let a = sp.analyze_modular(2);
        assert_eq!(a.dimension, sp.analyze_rational().dimension, "n={n} r={r}");
        assert_eq!(a.dimension, want, "n={n} r={r}");
        assert!(a.certainty.is_proof(), "{:?}", a.certainty);
    }
    // Bad primes are refused by name.
    let e = sp
        .analyze_modular_with_primes(&[91])
        .unwrap_err()
        .to_string();
    assert!(e.contains("91 is not an odd prime"), "{e}");
    assert!(sp.analyze_modular_with_primes(&[]).is_err());
}

/// Random points with coordinates k/1024 in [0, 1]², Delaunay-triangulated until it has
/// `triangles` triangles (the corners first, so the hull is the square).
fn random_delaunay(triangles: usize, mut seed: u64) -> Triangulation {
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut pts: Vec<(i64, i64)> = vec![(0, 0), (1024, 0), (1024, 1024), (0, 1024)];
    // Add points one by one until the triangle count is reached (each interior point adds 2).
    while pts.len() < 4 + (triangles - 2) / 2 {
        let c = ((next() % 1025) as i64, (next() % 1025) as i64);
        if !pts.contains(&c) {
            pts.push(c);
        }
    }
    let f: Vec<glam::DVec2> = pts
        .iter()
        .map(|&(x, y)| glam::DVec2::new(x as f64 / 1024.0, y as f64 / 1024.0))
        .collect();
    Triangulation::delaunay(f).unwrap()
}

#[test]
fn hong_theorem_on_a_random_mesh_above_the_former_limit() {
    // Hong (1991): for n ≥ 3r + 2, dim S_n^r is Schumaker's lower bound on any
    // (simply connected) triangulation. S₅¹ on about 300 triangles: 6300 local ordinates,
    // beyond the former exact limit of 3000.
    let m = random_delaunay(300, 0x9e37_79b9_7f4a_7c15);
    let t = Topology::of(&m);
    assert!(t.simply_connected() && t.triangles >= 290, "{t:?}");
    let sp = SplineSpace::new(m.clone(), 5, 1).unwrap();
    let rep = sp.exact_report().unwrap();
    assert!(t.triangles * 21 > 3000);
    assert_eq!(Some(rep.dimension() as i64), rep.lower_bound);
    assert_eq!(
        *rep.certainty(),
        Certainty::Proven {
            primes: PRIMES,
            reason: ProofReason::SchumakerLowerBound
        }
    );
    assert_eq!(rep.analysis.determining_set.len(), rep.dimension());
    // S₈² (n = 3r + 2) on about 100 triangles: 4500 local ordinates.
    let m8 = random_delaunay(100, 0x2545_f491_4f6c_dd1d);
    let rep8 = SplineSpace::new(m8.clone(), 8, 2)
        .unwrap()
        .exact_report()
        .unwrap();
    assert!(m8.triangles().len() * 45 > 3000);
    assert_eq!(Some(rep8.dimension() as i64), rep8.lower_bound);
    assert!(rep8.certainty().is_proof());
    // S₄¹ (n < 3r + 2, not covered by Hong's theorem): the modular dimension, an upper bound
    // of the truth, is at least the lower bound.
    let a = SplineSpace::new(m.clone(), 4, 1).unwrap().analyze();
    assert!(a.dimension as i64 >= schumaker_lower_bound(&m, 4, 1));
}

#[test]
fn modular_rows_are_the_exact_rows_scaled_and_reduced() {
    // Each residue row is A^k times the rational row reduced mod p (numerator · denominator⁻¹):
    // the right triangle's entry of the rational row is 1, so the residue row divided by its
    // own first entry is the rational row mod p.
    let p = (1u64 << 62) - 57;
    let f = modular::Field::new(p).unwrap();
    let red = |x: &BigRational| {
        let d = f.from_bigint(x.denom());
        f.mul(f.from_bigint(x.numer()), f.inv(d).unwrap())
    };
    for m in [morgan_scott(false), random_mesh(), star_of_four()] {
        for (n, r) in [(2, 1), (4, 2), (5, 3)] {
            let sp = SplineSpace::new(m.clone(), n, r).unwrap();
            let exact = sp.conditions_exact();
            let edges = sp.edge_data();
            let cols = sp.condition_columns();
            let rows = sp.conditions_modular(&edges, &cols, &f);
            assert_eq!(rows.len(), exact.len());
            for (mr, er) in rows.iter().zip(&exact) {
                let s = f.inv(mr.vals[0]).unwrap();
                let mut got: Vec<(usize, u64)> = mr
                    .cols
                    .iter()
                    .zip(&mr.vals)
                    .map(|(&c, &v)| (c, f.to_u64(f.mul(v, s))))
                    .filter(|x| x.1 != 0)
                    .collect();
                let mut want: Vec<(usize, u64)> = er
                    .iter()
                    .map(|(c, v)| (*c, f.to_u64(red(v))))
                    .filter(|x| x.1 != 0)
                    .collect();
                got.sort_unstable();
                want.sort_unstable();
                assert_eq!(got, want, "n={n} r={r}");
            }
        }
    }
}

#[test]
fn certainty_statements() {
    let p = Certainty::Probabilistic {
        primes: 2,
        log2_failure: -90.3,
    };
    assert_eq!(
        p.describe(),
        "exact with probability ≥ 1 − 2^-90 (rank modulo 2 random primes in [2^61, 2^62)); \
         the dimension is never below the true one"
    );
    assert!(!p.is_proof() && p.failure_log2() == Some(-90.3));
    let s = Certainty::Proven {
        primes: 2,
        reason: ProofReason::SchumakerLowerBound,
    };
    assert!(s.is_proof() && s.describe().starts_with("proof: rank modulo 2 primes"));
    assert_eq!(
        Certainty::ExactRational.describe(),
        "proof: exact rational elimination"
    );
    let c = Certainty::RankLowerBound { primes: 1 };
    assert!(!c.is_proof() && c.failure_log2().is_none());
    assert!(c.describe().starts_with("upper bound of the dimension"));
}

/// Runs `task` in steps of `work` units; the analysis and the number of calls.
fn run_task(mut task: AnalysisTask, work: usize) -> (Analysis, usize) {
    let mut calls = 1;
    loop {
        if let Some(a) = task.advance(work) {
            return (a, calls);
        }
        let (done, total) = task.progress();
        assert!(done <= total, "{done} of {total}");
        calls += 1;
    }
}

#[test]
fn the_analysis_in_steps_equals_the_analysis_at_once() {
    // Every path of analyze: rational (small), modular with a proof (Schumaker's bound, a
    // large mesh), and modular without a proof followed by the rational elimination (a mesh
    // with a hole, between the rational and the proof limits).
    let mut big_pts = Vec::new();
    for i in 0..9i64 {
        for j in 0..8i64 {
            big_pts.push((16 * i + (i * j) % 5, 16 * j + (i + 2 * j) % 7, 16));
        }
    }
    let f: Vec<glam::DVec2> = big_pts
        .iter()
        .map(|&(x, y, d)| glam::DVec2::new(x as f64 / d as f64, y as f64 / d as f64))
        .collect();
    let tris = crate::triangle::mesh::delaunay_triangles(&f).unwrap();
    let big = exact_mesh(&big_pts, tris.clone());
    // The same mesh with an interior triangle removed: a hole, so no Schumaker bound, and
    // interior vertices, so dependent rows: the modular rank is no proof.
    let mut holed = tris;
    let inner = holed
        .iter()
        .position(|t| {
            t.iter().all(|&v| {
                let (x, y, _) = big_pts[v];
                (40..=90).contains(&x) && (40..=80).contains(&y)
            })
        })
        .unwrap();
    holed.remove(inner);
    let holed = exact_mesh(&big_pts, holed);
    assert!(!Topology::of(&holed).simply_connected());
    let cases = [
        (random_mesh(), 4, 1, "exact rational"),
        (morgan_scott(false), 2, 1, "exact rational"),
        (clough_tocher_split(), 9, 6, "exact rational"),
        (big.clone(), 5, 1, "modular"),
        (holed, 5, 1, "exact rational"),
        (annulus(), 12, 2, "exact rational"),
    ];
    for (m, n, r, method) in cases {
        let sp = SplineSpace::new(m, n, r).unwrap();
        let at_once = sp.analyze();
        let (stepped, calls) = run_task(sp.analysis_task().unwrap(), 5);
        assert!(calls > 3, "n={n} r={r}: done in {calls} calls");
        assert_eq!(stepped.dimension, at_once.dimension, "n={n} r={r}");
        assert_eq!(stepped.rank, at_once.rank, "n={n} r={r}");
        assert_eq!(stepped.conditions, at_once.conditions, "n={n} r={r}");
        assert_eq!(
            stepped.determining_set, at_once.determining_set,
            "n={n} r={r}"
        );
        assert_eq!(
            stepped.certainty.method(),
            at_once.certainty.method(),
            "n={n} r={r}"
        );
        assert!(
            stepped.certainty.method().contains(method),
            "n={n} r={r}: {}",
            stepped.certainty.describe()
        );
        assert!(stepped.certainty.is_proof(), "n={n} r={r}");
    }
    // The size checks come first, as for exact_report.
    let huge = SplineSpace::new(clough_tocher_split(), 60, 1).unwrap();
    assert_eq!(huge.analysis_task().is_err(), huge.exact_report().is_err());
}
