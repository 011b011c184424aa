//! The teaching view of Lasser's construction as display-list items (Lasser 1991, Theorem 1,
//! Corollary 1, Example 1 and Figs. 2a–2f), drawn headlessly by `blossom render`.
//!
//! The data come from [`blossom::compose::teaching`]: stage s holds the auxiliary nets
//! b_{i,j}^{i+α,j+β}(u_{I^u}, v_{I^v}) after α = min(s, l) de Casteljau steps in u and
//! β = min(s, m) in v (eq. (3)); the last stage holds single points, the blossom values
//! b_{0,0}^{l,m}(u_{I^u}^l, v_{I^v}^m), and each composed Bézier point B_R is the convex
//! combination Σ_{|I|=R} C_R^{l,m}(N, I)·b_{0,0}^{l,m}(…) of Corollary 1 (weights summing
//! to 1; multisets merged by the symmetry of the blossom, so Example 1 reads
//! B_2 = 1/6·b(u0,u0,v1,v1) + 4/6·b(u0,u1,v0,v1) + 1/6·b(u1,u1,v0,v0)).
//!
//! * [`domain_items`]: Fig. 2a — the parameter lines u = u_I, v = v_I through the control
//!   points k_I = (u_I, v_I) of K(t) and their intersections (u_I, v_J), I ≠ J, the
//!   arguments of the blossom values.
//! * [`world_items`]: Figs. 2b–2f — the surface's Bézier net labelled b_ij (stage 0,
//!   Fig. 2b), the auxiliary points of a stage (Fig. 2c, 2e), the auxiliary nets connected
//!   (Fig. 2d), B_R with its convex-combination weights (Fig. 2f), and optionally the de
//!   Casteljau levels of the composed curve at t.

use crate::document::TeachingView;
use blossom::Hom;
use blossom::compose::Teaching;
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement};
use blossom_render::text::indices;

/// What a teaching picture draws besides the auxiliary points of the chosen stage
/// (the scene file's `"render": {"teaching": {...}}`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TeachingPicture {
    /// Connect the points of each auxiliary net (Fig. 2d: the new bilinear nets).
    pub nets: bool,
    /// The composed Bézier point B_R chosen by `view.teaching.combination` as a convex
    /// combination of last-stage points, with its weights (Fig. 2f).
    pub combination: bool,
    /// The de Casteljau levels of the composed curve at `view.teaching.t`.
    pub de_casteljau: bool,
}

impl Default for TeachingPicture {
    /// Points and the chosen combination.
    fn default() -> Self {
        TeachingPicture {
            nets: false,
            combination: true,
            de_casteljau: false,
        }
    }
}

/// The colour of auxiliary points.
pub const AUX: Color = Color::rgb(0, 130, 115);
/// The colour of the parameter lines and intersections in the domain (Fig. 2a).
pub const LINES: Color = Color::rgb(0, 150, 130);

/// Colours told apart for the auxiliary nets of one stage (Fig. 2d).
const NET_COLORS: [Color; 6] = [
    Color::rgb(0, 130, 115),
    Color::rgb(200, 110, 20),
    Color::rgb(120, 60, 180),
    Color::rgb(150, 90, 40),
    Color::rgb(170, 40, 90),
    Color::rgb(90, 130, 30),
];

fn text(l: &mut DisplayList, pos: DVec3, s: String, color: Color, placement: LabelPlacement) {
    l.push(Item::Label {
        pos,
        text: s,
        size: 10.0,
        color,
        placement,
    });
}

/// Weights as fractions over their least common denominator q ≤ 96 (Lasser writes
/// 1/6·(1, 4, 1), so 4/6 stays 4/6), or with 3 decimals when there is none.
pub fn fractions(ws: &[f64]) -> Vec<String> {
    let exact = |q: u32| {
        ws.iter()
            .all(|w| (w * q as f64 - (w * q as f64).round()).abs() < 1e-9)
    };
    match (1..=96u32).find(|&q| exact(q)) {
        Some(1) => ws.iter().map(|w| format!("{}", w.round() as i64)).collect(),
        Some(q) => ws
            .iter()
            .map(|w| format!("{}/{q}", (w * q as f64).round() as i64))
            .collect(),
        None => ws.iter().map(|w| format!("{w:.3}")).collect(),
    }
}

/// Fig. 2a in the parameter domain: dashed lines u = u_I and v = v_I through the control
/// points `k` of the domain curve, labelled u_I (above the square) and v_I (left of it),
/// and the intersections (u_I, v_J), I ≠ J, marked (and labelled when `labels`).
/// `lo`/`hi` are the corners of the domain rectangle.
///
/// Labels are written in `ink` (the view's text colour).
pub fn domain_items(
    l: &mut DisplayList,
    k: &[DVec2],
    lo: DVec2,
    hi: DVec2,
    labels: bool,
    ink: Color,
) {
    let above = LabelPlacement {
        offset: (0.0, -5.0),
        align: 0.5,
    };
    let left = LabelPlacement {
        offset: (-6.0, 4.0),
        align: 1.0,
    };
    for (i, p) in k.iter().enumerate() {
        l.dashed(&[DVec2::new(p.x, lo.y), DVec2::new(p.x, hi.y)], 1.0, LINES);
        l.dashed(&[DVec2::new(lo.x, p.y), DVec2::new(hi.x, p.y)], 1.0, LINES);
        text(
            l,
            DVec2::new(p.x, hi.y).extend(0.0),
            indices(&format!("u{i}")),
            LINES,
            above,
        );
        text(
            l,
            DVec2::new(lo.x, p.y).extend(0.0),
            indices(&format!("v{i}")),
            LINES,
            left,
        );
    }
    for (i, p) in k.iter().enumerate() {
        for (j, q) in k.iter().enumerate() {
            if i == j {
                continue;
            }
            let x = DVec2::new(p.x, q.y);
            l.point(x, 3.5, Color::ORANGE);
            if labels {
                text(
                    l,
                    x.extend(0.0),
                    indices(&format!("(u{i},v{j})")),
                    ink,
                    LabelPlacement::default(),
                );
            }
        }
    }
}

/// The lines of a two-parameter net with `rows × cols` points (row-major).
fn net_lines(l: &mut DisplayList, pts: &[DVec3], rows: usize, cols: usize, color: Color) {
    if rows * cols != pts.len() {
        return;
    }
    for i in 0..rows {
        if cols > 1 {
            l.polyline(&pts[i * cols..(i + 1) * cols], 1.2, color);
        }
    }
    for j in 0..cols {
        if rows > 1 {
            let col: Vec<DVec3> = (0..rows).map(|i| pts[i * cols + j]).collect();
            l.polyline(&col, 1.2, color);
        }
    }
}

/// Fig. 2c: in each quadrilateral (i, j) of the surface's net, the image of the parameter
/// grid u = u_I, v = v_J under the bilinear map of that quadrilateral — the points
/// b_{i,j}^{i+1,j+1}(u_I, v_J) of the nets for the pairs (I, J), joined along I and J.
fn parameter_images(l: &mut DisplayList, stage: &blossom::compose::Stage<DVec3>) {
    let mut by_pair = std::collections::BTreeMap::new();
    for (k, n) in stage.nets.iter().enumerate() {
        if let [a, b] = &n.args[..]
            && let ([i], [j]) = (&a[..], &b[..])
        {
            by_pair.insert((*i, *j), k);
        }
    }
    let Some(&(ni, nj)) = by_pair.keys().max() else {
        return;
    };
    let Some(d) = stage.nets.first().map(|n| n.net.degree().to_vec()) else {
        return;
    };
    if d.len() != 2 || by_pair.len() != (ni + 1) * (nj + 1) {
        return;
    }
    let color = AUX.with_alpha(150);
    for qi in 0..=d[0] {
        for qj in 0..=d[1] {
            let at = |i: usize, j: usize| stage.nets[by_pair[&(i, j)]].net.point(&[qi, qj]);
            for i in 0..=ni {
                let line: Vec<DVec3> = (0..=nj).map(|j| at(i, j)).collect();
                l.dashed(&line, 0.9, color);
            }
            for j in 0..=nj {
                let line: Vec<DVec3> = (0..=ni).map(|i| at(i, j)).collect();
                l.dashed(&line, 0.9, color);
            }
        }
    }
}

/// Figs. 2b–2f in world coordinates for the composition F∘K of a surface whose control
/// points are `surface` (degree `(l, m)`): see the module documentation. Labels are drawn
/// when `labels` and the stage has at most 16 auxiliary nets, in `ink` (the view's text
/// colour).
pub fn world_items(
    l: &mut DisplayList,
    t: &Teaching<DVec3>,
    view: &TeachingView,
    pic: &TeachingPicture,
    surface: &[DVec3],
    (lu, lv): (usize, usize),
    labels: bool,
    ink: Color,
) {
    let Some(last) = t.stages.len().checked_sub(1) else {
        return;
    };
    let s = view.stage.min(last);
    let stage = &t.stages[s];
    let few = stage.nets.len() <= 16;
    if s == 0 {
        // Fig. 2b: the Bézier net of F, points b_ij.
        if labels && surface.len() == (lu + 1) * (lv + 1) {
            for (f, p) in surface.iter().enumerate() {
                let (i, j) = (f / (lv + 1), f % (lv + 1));
                text(
                    l,
                    *p,
                    indices(&format!("b{i}{j}")),
                    ink,
                    LabelPlacement::default(),
                );
            }
        }
    } else {
        let mut weights: Vec<Option<String>> = vec![None; stage.nets.len()];
        if let Some(c) = t.combinations.get(view.combination)
            && pic.combination
            && s == last
        {
            let ws: Vec<f64> = c.terms.iter().map(|t| t.1).collect();
            for (&(k, _), f) in c.terms.iter().zip(fractions(&ws)) {
                if let Some(slot) = weights.get_mut(k) {
                    *slot = Some(f);
                }
            }
        }
        // The degree N of the domain curve: the largest index among the blossom arguments.
        let n_inner = stage
            .nets
            .iter()
            .flat_map(|n| n.args.iter().flatten())
            .copied()
            .max()
            .unwrap_or(1)
            .max(1);
        for (k, n) in stage.nets.iter().enumerate() {
            let color = if pic.nets {
                NET_COLORS[k % NET_COLORS.len()]
            } else {
                AUX
            };
            let pts = n.net.points();
            let d = n.net.degree();
            if pic.nets && d.len() == 2 {
                net_lines(l, pts, d[0] + 1, d[1] + 1, color.with_alpha(200));
            }
            for p in pts {
                l.point(*p, 3.5, color);
            }
            let Some(first) = pts.first() else { continue };
            if !(labels && few) {
                continue;
            }
            if s == last {
                // Fig. 2e: b(u0,u1,v0,v1) ×4 — how many of Lasser's index tuples give it;
                // Fig. 2f: the weight in the chosen B_R instead.
                let label = match weights[k].take() {
                    Some(w) => w,
                    None if pic.combination => continue,
                    None if n.multiplicity > 1 => {
                        format!("{} ×{}", indices(&n.label), n.multiplicity)
                    }
                    None => indices(&n.label),
                };
                text(l, *first, label, ink, LabelPlacement::default());
            } else if pic.nets {
                // Fig. 2d: each net named by its blossom arguments, at the corner of the
                // net that points towards its arguments (the net of (u_I, v_J) at its
                // point (I·α/N, J·β/N)), so the labels of one stage spread apart.
                let corner: Vec<usize> = n
                    .args
                    .iter()
                    .zip(d)
                    .map(|(a, &deg)| {
                        let mean = a.iter().sum::<usize>() as f64 / a.len().max(1) as f64;
                        (((mean / n_inner as f64) * deg as f64).round() as usize).min(deg)
                    })
                    .collect();
                let at = if corner.len() == d.len() {
                    n.net.point(&corner)
                } else {
                    *first
                };
                text(l, at, indices(&n.label), color, LabelPlacement::default());
            }
        }
        if s == 1 && !pic.nets && stage.alpha == [1, 1] {
            parameter_images(l, stage);
        }
    }
    let result = t.result.points();
    if pic.combination && s == last {
        // Fig. 2f: B_R = Σ weight · b_{0,0}^{l,m}(…) (the composed control polygon and the
        // labels B_R are drawn with the composed curve, `show_composed_nets`).
        if let (Some(c), Some(b)) = (
            t.combinations.get(view.combination),
            result.get(view.combination),
        ) {
            for &(k, _) in &c.terms {
                if let Some(q) = stage.nets.get(k).and_then(|n| n.net.points().first()) {
                    l.polyline(&[*q, *b], 1.2, Color::ROSE.with_alpha(200));
                }
            }
            l.point(*b, 5.5, Color::ROSE);
        }
    }
    if pic.de_casteljau {
        let ws = t
            .result
            .weights()
            .unwrap_or_else(|| vec![1.0; result.len()]);
        let hom: Vec<Hom<DVec3>> = result
            .iter()
            .zip(&ws)
            .map(|(p, w)| Hom::new(*p, *w))
            .collect();
        if let Ok(curve) = BezierCurve::new(hom) {
            let levels = curve.de_casteljau_levels(view.t);
            let n = levels.len().max(1) as f32;
            for (k, level) in levels.iter().enumerate().skip(1) {
                let line: Vec<DVec3> = level.iter().map(|h| h.project()).collect();
                let c = Color::rgb(230, (60.0 + 140.0 * k as f32 / n) as u8, 30);
                if line.len() > 1 {
                    l.polyline(&line, 1.0, c);
                } else if let Some(&q) = line.first() {
                    l.point(q, 4.5, c);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::picture::scene::{Scene, SceneOptions};
    use blossom::tensor::TensorNet;

    #[test]
    fn fractions_share_the_least_common_denominator() {
        assert_eq!(
            fractions(&[1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0]),
            ["1/6", "4/6", "1/6"]
        );
        assert_eq!(fractions(&[0.5, 0.5]), ["1/2", "1/2"]);
        assert_eq!(fractions(&[1.0]), ["1"]);
        assert_eq!(fractions(&[0.123456789, 0.876543211]), ["0.123", "0.877"]);
    }

    fn items(json: &str) -> (Scene, Vec<Item>) {
        let scene = Scene::from_json(json).unwrap();
        let l = scene.display_list(&SceneOptions::default()).unwrap();
        (scene, l.items)
    }

    fn labels(items: &[Item]) -> Vec<(DVec3, String)> {
        items
            .iter()
            .filter_map(|i| match i {
                Item::Label { pos, text, .. } => Some((*pos, text.clone())),
                _ => None,
            })
            .collect()
    }

    fn points(items: &[Item], radius: f32, color: Color) -> Vec<DVec3> {
        items
            .iter()
            .filter_map(|i| match i {
                Item::Point {
                    pos,
                    radius: r,
                    color: c,
                    ..
                } if *r == radius && *c == color => Some(*pos),
                _ => None,
            })
            .collect()
    }

    /// The surface net and the line's end points k0 = (u0, v0), k1 = (u1, v1) of a Fig. 2
    /// scene, read independently of the renderer.
    fn example1(scene: &Scene) -> (TensorNet<DVec3>, DVec2, DVec2) {
        let s = scene.document.surface_net(0).unwrap();
        let k = scene.document.curve_net(0).unwrap();
        let net = TensorNet::new(vec![s.degree.0, s.degree.1], s.points).unwrap();
        (net, k.points[0], k.points[1])
    }

    #[test]
    fn fig2a_marks_the_parameter_lines_and_their_intersections() {
        let (scene, items) = items(include_str!("../../../../assets/lasser-fig2a.json"));
        let (_, k0, k1) = example1(&scene);
        let texts: Vec<String> = labels(&items).into_iter().map(|l| l.1).collect();
        for t in ["u₀", "u₁", "v₀", "v₁", "(u₀,v₁)", "(u₁,v₀)"] {
            assert!(texts.iter().any(|x| x == t), "{t} missing in {texts:?}");
        }
        let marks = points(&items, 3.5, Color::ORANGE);
        assert_eq!(marks.len(), 2);
        for want in [DVec2::new(k0.x, k1.y), DVec2::new(k1.x, k0.y)] {
            assert!(marks.iter().any(|p| (p.truncate() - want).length() < 1e-12));
        }
    }

    #[test]
    fn fig2e_points_are_the_subpatch_net_with_lassers_multiplicities() {
        // Lasser, after Fig. 2f: the points b_{0,0}^{2,2}(u…, v…) are the Bézier points of
        // the subsegment of F over [u0, u1] × [v0, v1] — checked against subdivision.
        let (scene, items) = items(include_str!("../../../../assets/lasser-fig2e.json"));
        let (net, k0, k1) = example1(&scene);
        let aux = points(&items, 3.5, AUX);
        assert_eq!(aux.len(), 9, "16 tuples, 9 distinct points");
        let sub = net.subpatch(&[(k0.x, k1.x), (k0.y, k1.y)]).unwrap();
        for q in sub.points() {
            assert!(
                aux.iter().any(|p| (*p - *q).length() < 1e-12),
                "{q} missing"
            );
        }
        let texts: Vec<String> = labels(&items).into_iter().map(|l| l.1).collect();
        let count = |suffix: &str| texts.iter().filter(|t| t.ends_with(suffix)).count();
        // 16 = 4·1 + 4·2 + 1·4.
        assert_eq!((count("×2"), count("×4")), (4, 1), "{texts:?}");
        assert!(texts.iter().any(|t| t == "b(u₀,u₁,v₀,v₁) ×4"), "{texts:?}");
    }

    #[test]
    fn fig2f_shows_b2_as_lassers_convex_combination() {
        // Example 1: B_2 = 1/6·b(u0,u0,v1,v1) + 4/6·b(u0,u1,v0,v1) + 1/6·b(u1,u1,v0,v0),
        // with the blossom values computed here by `TensorNet::blossom`.
        let (scene, items) = items(include_str!("../../../../assets/lasser-fig2f.json"));
        let (net, k0, k1) = example1(&scene);
        let (u0, v0, u1, v1) = (k0.x, k0.y, k1.x, k1.y);
        let b = |u: [f64; 2], v: [f64; 2]| net.blossom(&[u.to_vec(), v.to_vec()]).unwrap();
        let b2 = b([u0, u0], [v1, v1]) * (1.0 / 6.0)
            + b([u0, u1], [v0, v1]) * (4.0 / 6.0)
            + b([u1, u1], [v0, v0]) * (1.0 / 6.0);
        let big = points(&items, 5.5, Color::ROSE);
        assert_eq!(big.len(), 1);
        assert!((big[0] - b2).length() < 1e-12, "{} vs {b2}", big[0]);
        let ls = labels(&items);
        for (pos, w) in [
            (b([u0, u0], [v1, v1]), "1/6"),
            (b([u0, u1], [v0, v1]), "4/6"),
            (b([u1, u1], [v0, v0]), "1/6"),
        ] {
            assert!(
                ls.iter()
                    .any(|(p, t)| t == w && (*p - pos).length() < 1e-12),
                "weight {w} at {pos}: {ls:?}"
            );
        }
    }

    #[test]
    fn fig2c_and_2d_draw_the_sixteen_points_of_the_first_step() {
        for json in [
            include_str!("../../../../assets/lasser-fig2c.json"),
            include_str!("../../../../assets/lasser-fig2d.json"),
        ] {
            let (scene, items) = items(json);
            let (net, k0, k1) = example1(&scene);
            let n: usize = NET_COLORS
                .iter()
                .map(|c| points(&items, 3.5, *c).len())
                .sum();
            assert_eq!(n, 16, "four bilinear nets of four points");
            // The point of the net (u1, v0) in quadrilateral (1, 0): one de Casteljau step
            // of that quadrilateral, b_{1,0}^{2,1}(u1, v0), is the bilinear interpolant.
            let q = |i: usize, j: usize| net.point(&[i, j]);
            let (u, v) = (k1.x, k0.y);
            let want = q(1, 0) * ((1.0 - u) * (1.0 - v))
                + q(2, 0) * (u * (1.0 - v))
                + q(1, 1) * ((1.0 - u) * v)
                + q(2, 1) * (u * v);
            let all: Vec<DVec3> = NET_COLORS
                .iter()
                .flat_map(|c| points(&items, 3.5, *c))
                .collect();
            assert!(all.iter().any(|p| (*p - want).length() < 1e-12));
        }
    }
}
