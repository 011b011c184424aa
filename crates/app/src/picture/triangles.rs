//! Display lists of triangulations (Farin 1980): piecewise Bézier patches, their C^r joins,
//! Clough–Tocher splits, and curves composed onto the patches.
//!
//! What is drawn for one document [`SceneTriangulation`] (every number computed by `blossom`):
//!
//! * the triangulation in the plane z = z₀ (z₀ = min(0, lowest height)), with its vertices;
//! * with a `degree`: each triangle's functional patch as a shaded surface — the graph
//!   (x, y, X(x, y)) evaluated by de Casteljau on the n-fold subdivided triangle — and its
//!   3-D control net, the ordinate b_{ijk} at (abscissa (i·Pa + j·Pb + k·Pc)/n, b_{ijk});
//!   ordinates of a minimal determining set of S_n^r (exact rank,
//!   `SplineSpace::analyze`) in [`FREE`], the others in [`DETERMINED`];
//! * per interior edge a badge `C<k>` with the order k attained, from the continuity checker
//!   (`check_continuity`, cross-boundary derivatives compared coefficientwise): green when
//!   k ≥ r, red below; `gap` when the patches do not even meet;
//! * for the edge in `display.join`: the rows k ≤ r parallel to it on both sides, the
//!   ordinates that Farin's Theorem 5 ties together across that edge, in [`JOIN`];
//! * with `clough_tocher`: the C¹ (cubic) or C² (sextic) interpolant on every split triangle,
//!   its split edges, the error against the test function (a label), and for the triangle in
//!   `split` the subtriangle nets and the ordinates of the construction steps up to `step`
//!   coloured by step ([`STEP_COLORS`]) and, for Fig. 9, drawn with Farin's symbols •, ■, ○,
//!   × ([`Marker`]; Fig. 11's six steps by colour alone); for C² the edges the guard joins
//!   only C¹ (docs/MATH.md §6.3) in [`C1_JOIN`], in the plane and on the surface;
//! * each curve in the plane and, piece by piece between the triangle edges it crosses, its
//!   exact image on the patches (`blossom::spline::on_mesh::compose_on_mesh`: degree n·N,
//!   Lasser 1991, Remark 1, split at the edge crossings).

use super::error::SceneError;
use crate::document::{CtJoins, CtScheme, SceneTriangulation, SurfaceShading};
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};
use blossom::spline::on_mesh::compose_on_mesh;
use blossom::triangle::clough_tocher::{CloughTocher, Scheme};
use blossom::triangle::continuity::{ContinuityReport, check_continuity};
use blossom::triangle::dimension::SplineSpace;
use blossom::triangle::mesh;
use blossom::triangle::scattered::Source;
use blossom::triangle::{Bary, TrianglePatch, index_of, multi_indices};
use blossom_render::display_list::{
    Color, DisplayList, Item, LabelPlacement, LegendEntry, Marker, Shading, segments_for_degree,
};

/// Subdivisions per edge of a patch's surface mesh.
pub const PATCH_GRID: usize = 16;
/// Subdivisions per edge of a Clough–Tocher subtriangle's surface mesh.
pub const CT_GRID: usize = 8;
/// The relative tolerance of the continuity badges.
pub const BADGE_TOL: f64 = 1e-9;

/// The triangulation's lines and vertices in the plane.
pub const MESH: Color = Color::rgb(60, 60, 75);
/// Ordinates of the minimal determining set (chosen freely).
pub const FREE: Color = Color::BLUE;
/// Ordinates determined by the C^r conditions.
pub const DETERMINED: Color = Color::rgb(150, 150, 160);
/// The rows of the highlighted join (Theorem 5).
pub const JOIN: Color = Color::ORANGE;
/// A badge whose order meets r.
pub const BADGE_OK: Color = Color::rgb(30, 130, 70);
/// A badge whose order is below r.
pub const BADGE_LOW: Color = Color::rgb(200, 40, 60);
/// The Clough–Tocher surface.
pub const CT_SURFACE: Color = Color::rgb(225, 195, 150);
/// Colour of the edges a C² Clough–Tocher interpolant joins only C¹ (the guard).
pub const C1_JOIN: Color = Color::rgb(200, 40, 140);
/// Colours of the construction steps (Fig. 9: •, ■, o, x; Fig. 11: six steps).
pub const STEP_COLORS: [Color; 6] = [
    Color::BLUE,
    Color::GREEN,
    Color::ORANGE,
    Color::ROSE,
    Color::rgb(130, 70, 190),
    Color::rgb(20, 140, 160),
];
/// Width of composed curves (and of domain curves in the plane).
pub const CURVE_WIDTH: f32 = 2.5;
/// Width of the net lines.
pub const NET_WIDTH: f32 = 0.9;

fn serr(what: &str, e: impl std::fmt::Display) -> SceneError {
    SceneError(format!("{what}: {e}"))
}

/// A Clough–Tocher interpolant with the test function it interpolates (if any).
#[derive(Debug, Clone)]
pub struct CtModel {
    /// The interpolant over the whole triangulation.
    pub interp: CloughTocher,
    /// The test function the error is measured against (`reference`, else `source`).
    pub source: Option<Source>,
}

/// What a triangulation of the document means mathematically: the mesh, the patches, the
/// spline space and the interpolant. Built once per change (the editor caches it).
#[derive(Debug, Clone)]
pub struct TriangleModel {
    /// The mesh (coordinates exact, so the dimension is exact).
    pub mesh: mesh::Triangulation,
    /// One functional patch per triangle, when the triangulation has a degree.
    pub patches: Option<Vec<TrianglePatch<f64>>>,
    /// The space S_n^r the patches are kept in.
    pub space: Option<SplineSpace>,
    /// The Clough–Tocher interpolant.
    pub ct: Option<CtModel>,
}

/// The continuity attained across one interior edge.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeBadge {
    /// The edge's vertices (a < b).
    pub edge: [usize; 2],
    /// The two triangles.
    pub triangles: [usize; 2],
    /// The checker's report (jumps per order, order attained).
    pub report: ContinuityReport,
}

impl TriangleModel {
    /// The model of a validated triangulation that [`SceneTriangulation::needs_mesh`].
    pub fn new(t: &SceneTriangulation) -> Result<Self, SceneError> {
        let mesh = t.exact_mesh().map_err(|e| serr("triangles", e))?;
        let patches = t.patches(&mesh).map_err(|e| SceneError(e.to_string()))?;
        let space = match t.degree {
            Some(n) => Some(
                SplineSpace::new(mesh.clone(), n, t.smoothness).map_err(|e| serr("degree", e))?,
            ),
            None => None,
        };
        let ct = match &t.clough_tocher {
            Some(_) => Some(clough_tocher(t, &mesh)?),
            None => None,
        };
        Ok(TriangleModel {
            mesh,
            patches,
            space,
            ct,
        })
    }

    /// Per global ordinate of the space: whether it belongs to the minimal determining set
    /// (exact rank; may take a while for large spaces).
    pub fn free_flags(&self) -> Option<Vec<bool>> {
        let space = self.space.as_ref()?;
        let a = space.analyze();
        let mut free = vec![false; space.ordinate_count()];
        for &id in &a.determining_set {
            free[id] = true;
        }
        Some(free)
    }

    /// The continuity badge of every interior edge (empty without patches).
    pub fn badges(&self) -> Vec<EdgeBadge> {
        let Some(patches) = &self.patches else {
            return Vec::new();
        };
        self.mesh
            .edges()
            .iter()
            .filter_map(|e| {
                let r = e.right?;
                let report = check_continuity(&patches[e.left], &patches[r], BADGE_TOL).ok()?;
                Some(EdgeBadge {
                    edge: [e.a, e.b],
                    triangles: [e.left, r],
                    report,
                })
            })
            .collect()
    }
}

/// The Clough–Tocher interpolant of a triangulation's settings: every datum from the test
/// function when there is one (`CloughTocher::from_source`), else the vertex values with the
/// given gradients or, for C¹, gradients by the global minimum-energy method, for C² 3-jets by
/// the joint cubic estimate (`CloughTocher::from_values`, the one home of these estimates,
/// shared with `blossom clough-tocher`).
pub fn clough_tocher(
    t: &SceneTriangulation,
    mesh: &mesh::Triangulation,
) -> Result<CtModel, SceneError> {
    let what = "clough_tocher";
    let Some(ct) = &t.clough_tocher else {
        return Err(SceneError(format!("{what}: none")));
    };
    let source = ct
        .test_function()
        .map_err(|e| serr(&format!("{what}.source"), e))?;
    let rule = ct.edge_rule().rule();
    let scheme = match ct.scheme {
        CtScheme::C1 => Scheme::C1(rule),
        CtScheme::C2 => Scheme::C2,
    };
    let interp = if let Some(src) = &source {
        CloughTocher::from_source(mesh, src, scheme).map_err(|e| serr(what, e))?
    } else {
        let values = t
            .values_f64()
            .ok_or_else(|| SceneError(format!("{what} needs the vertex values or a source")))?;
        let given = ct.gradients_f64();
        CloughTocher::from_values(mesh, &values, given.as_deref(), scheme, Default::default())
            .map_err(|e| serr(what, e))?
            .0
    };
    let reference = ct
        .error_reference()
        .map_err(|e| serr(&format!("{what}.reference"), e))?;
    let interp = match ct.c2_joins {
        Some(CtJoins::Strict) if ct.scheme == CtScheme::C2 => interp
            .with_c2_joins(CtJoins::Strict.joins())
            .map_err(|e| serr(what, e))?,
        _ => interp,
    };
    Ok(CtModel {
        interp,
        source: reference,
    })
}

/// Options of [`draw`].
#[derive(Debug, Clone, Default)]
pub struct DrawOptions {
    /// Draw control nets (with the document's `display.net`).
    pub nets: bool,
    /// Label ordinates b_{ijk}.
    pub labels: bool,
    /// Per global ordinate, free (determining set) or determined; `None`: all drawn free.
    pub free: Option<Vec<bool>>,
}

/// A control point drawn in 3-D (for picking in the editor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnOrdinate {
    /// The triangle.
    pub triangle: usize,
    /// The local index in the fixed order of docs/FORMATS.md §3.2.
    pub local: usize,
    /// The global ordinate of the spline space.
    pub global: Option<usize>,
    /// Its world position (abscissa, ordinate).
    pub pos: DVec3,
}

/// What [`draw`] drew.
#[derive(Debug, Clone, Default)]
pub struct Drawn {
    /// Whether anything was drawn out of the plane (a 3-D view is needed).
    pub three_d: bool,
    /// The control points of the patches, for picking.
    pub ordinates: Vec<DrawnOrdinate>,
    /// The height of the plane the triangulation is drawn in.
    pub base: f64,
    /// The largest |CT − f| over the sample points (with a test function).
    pub ct_error: Option<f64>,
}

/// The control net of a functional patch in space: each ordinate above its abscissa (the
/// domain point of its Bézier ordinate, Farin eq. (24)); `None` without a domain triangle.
fn net_points(p: &TrianglePatch<f64>) -> Option<Vec<DVec3>> {
    let abs = p.abscissae()?;
    Some(
        abs.iter()
            .zip(p.points())
            .map(|(a, &z)| a.extend(z))
            .collect(),
    )
}

/// The graph point (x, y, X) of a functional patch at barycentric u.
fn graph(p: &TrianglePatch<f64>, u: Bary) -> DVec3 {
    let xy = p.domain().map_or(DVec2::ZERO, |d| d.cartesian(u));
    xy.extend(p.eval(u))
}

/// Draws one triangulation (see the module documentation) with the model built from it: the
/// triangulation in the plane below, the patches with their ordinates (`patch_ordinates`),
/// the C^r badges of the edges (`edge_badges`), the curves on the patches, and the
/// Clough–Tocher interpolant with its construction (`clough_tocher_surfaces`).
pub fn draw(
    list: &mut DisplayList,
    t: &SceneTriangulation,
    model: Option<&TriangleModel>,
    opts: &DrawOptions,
) -> Drawn {
    let values = t.values_f64();
    let Some(model) = model else {
        return bare_points(list, t, values.as_deref());
    };
    let mut drawn = Drawn::default();
    let disp = &t.display;
    let n = t.degree.unwrap_or(0);
    let r = t.smoothness;
    let mut lowest = values.iter().flatten().copied().fold(0.0f64, f64::min);
    if let Some(ps) = &model.patches {
        for p in ps {
            lowest = p.points().iter().copied().fold(lowest, f64::min);
        }
    }
    let base = lowest;
    drawn.base = base;
    drawn.three_d = true;
    let mesh = &model.mesh;
    let mpts = mesh.points();

    // The triangulation in the plane z = base.
    for e in mesh.edges() {
        list.polyline(&[mpts[e.a].extend(base), mpts[e.b].extend(base)], 1.0, MESH);
    }
    for p in mpts {
        list.point(p.extend(base), 2.5, MESH);
    }

    // The patches.
    if let Some(patches) = &model.patches {
        let color = t
            .color
            .map_or(Color::SURFACE, |[r, g, b]| Color::rgb(r, g, b));
        if disp.surface {
            for p in patches {
                surface(list, p, PATCH_GRID, color, disp.shading);
            }
        }
        let rows = join_rows(mesh, disp.join, n, r);
        drawn.ordinates = patch_ordinates(list, t, model, patches, opts, &rows);
        if disp.badges {
            edge_badges(list, model, patches, base, r);
        }
        // Curves composed onto the patches.
        for (c, curve) in t.curves.iter().enumerate() {
            let Some(k) = t.curve_points(c) else { continue };
            let color = curve
                .color
                .map_or(Color::ROSE, |[r, g, b]| Color::rgb(r, g, b));
            let _ = draw_curve(list, mesh, patches, &k, base, color);
        }
    } else {
        for (c, curve) in t.curves.iter().enumerate() {
            let Some(k) = t.curve_points(c) else { continue };
            let color = curve
                .color
                .map_or(Color::ROSE, |[r, g, b]| Color::rgb(r, g, b));
            if let Ok(bc) = BezierCurve::new(k) {
                plane_curve(list, &bc, base, color);
            }
        }
    }
    drawn.ct_error = clough_tocher_surfaces(list, t, model, opts);
    if let Some(ct) = &model.ct {
        guarded_edges(list, &ct.interp, mpts, base);
    }
    drawn
}

/// A triangulation without a model (a bare point set): its edges and points at the data
/// heights.
fn bare_points(list: &mut DisplayList, t: &SceneTriangulation, values: Option<&[f64]>) -> Drawn {
    let verts = t.vertices();
    let mut drawn = Drawn::default();
    // A bare point set: the old picture (edges at the data heights).
    let z = |i: usize| {
        values
            .as_ref()
            .and_then(|v| v.get(i).copied())
            .unwrap_or(0.0)
    };
    drawn.three_d = values.is_some();
    for tri in &t.triangles {
        let pts: Vec<DVec3> = tri
            .iter()
            .filter_map(|&i| verts.get(i).map(|p| p.extend(z(i))))
            .collect();
        if pts.len() == 3 {
            list.push(Item::Polyline {
                points: pts,
                width: 1.0,
                color: MESH,
                closed: true,
                dashed: false,
            });
        }
    }
    for (i, p) in verts.iter().enumerate() {
        list.point(p.extend(z(i)), 3.0, Color::BLUE);
    }
    drawn
}

/// The ordinates of Theorem 5 across the highlighted join edge `join`: in each triangle at the
/// edge, those at distance ≤ r from it, as (triangle, local index).
fn join_rows(
    mesh: &mesh::Triangulation,
    join: Option<[usize; 2]>,
    n: usize,
    r: usize,
) -> Vec<(usize, usize)> {
    join.and_then(|[a, b]| {
        let (a, b) = (a.min(b), a.max(b));
        mesh.edges().iter().find(|e| e.a == a && e.b == b)
    })
    .map(|e| {
        let mut out = Vec::new();
        for tr in std::iter::once(e.left).chain(e.right) {
            let tri = mesh.triangles()[tr];
            // The vertex of `tr` opposite the edge.
            let m = (0..3)
                .find(|&m| tri[m] != e.a && tri[m] != e.b)
                .unwrap_or(0);
            for (pos, ijk) in multi_indices(n).into_iter().enumerate() {
                if ijk[m] <= r {
                    out.push((tr, pos));
                }
            }
        }
        out
    })
    .unwrap_or_default()
}

/// The control nets and ordinates of the patches: joined (the rows of `rows`), free or
/// determined (the dimension's minimal determining set) in their colours, with labels
/// b_ijk; returns every ordinate drawn, for picking.
fn patch_ordinates(
    list: &mut DisplayList,
    t: &SceneTriangulation,
    model: &TriangleModel,
    patches: &[TrianglePatch<f64>],
    opts: &DrawOptions,
    join_rows: &[(usize, usize)],
) -> Vec<DrawnOrdinate> {
    let disp = &t.display;
    let n = t.degree.unwrap_or(0);
    let mut ordinates = Vec::new();
    for (ti, p) in patches.iter().enumerate() {
        let Some(pos) = net_points(p) else { continue };
        if opts.nets && disp.net {
            net_lines(list, &pos, n, Color::GREY, NET_WIDTH);
        }
        let ids = model.space.as_ref().map(|s| s.triangle_ordinates(ti));
        for (local, &q) in pos.iter().enumerate() {
            let global = ids.and_then(|ids| ids.get(local).copied());
            ordinates.push(DrawnOrdinate {
                triangle: ti,
                local,
                global,
                pos: q,
            });
            if !(opts.nets && disp.net) {
                continue;
            }
            let in_join = join_rows.contains(&(ti, local));
            let free = match (&opts.free, global) {
                (Some(f), Some(g)) if disp.free => f.get(g).copied().unwrap_or(true),
                _ => true,
            };
            let (color, radius) = if in_join {
                (JOIN, 4.5)
            } else if free {
                (FREE, 3.5)
            } else {
                (DETERMINED, 3.0)
            };
            list.point(q, radius, color);
            if opts.labels {
                let [i, j, k] = multi_indices(n)[local];
                list.push(Item::Label {
                    pos: q,
                    text: blossom_render::text::indices(&format!("b{i}{j}{k}")),
                    size: 10.0,
                    color: Color::INK,
                    placement: LabelPlacement::default(),
                });
            }
        }
    }
    ordinates
}

/// The badge of each interior edge: the continuity C^k its two patches attain (green when
/// k ≥ r, red below, "gap" where they do not meet), just above the edge's midpoint on the
/// surface.
fn edge_badges(
    list: &mut DisplayList,
    model: &TriangleModel,
    patches: &[TrianglePatch<f64>],
    base: f64,
    r: usize,
) {
    let mpts = model.mesh.points();
    for b in model.badges() {
        let (pa, pb) = (mpts[b.edge[0]], mpts[b.edge[1]]);
        let mid = (pa + pb) * 0.5;
        let z = patches[b.triangles[0]].eval_at(mid).unwrap_or(base);
        let (text, color) = match b.report.order {
            Some(k) => (
                format!("C{}", blossom_render::text::script(&k.to_string(), false)),
                if k >= r { BADGE_OK } else { BADGE_LOW },
            ),
            None => ("gap".to_string(), BADGE_LOW),
        };
        list.push(Item::Label {
            pos: mid.extend(z),
            text,
            size: 12.0,
            color,
            placement: LabelPlacement {
                // Above the edge's midpoint, clear of the ordinate that sits there for an
                // even degree (the ordinate discs have radius 3–4.5 px).
                offset: (0.0, -BADGE_LIFT),
                align: 0.5,
            },
        });
    }
}

/// Pixels between an edge's midpoint and the baseline of its continuity badge.
const BADGE_LIFT: f32 = 9.0;

/// The Clough–Tocher interpolant (Farin §IV): every split triangle's three cubic patches with
/// their split edges, and the construction of the chosen triangle; the largest |CT − f| over
/// the sample points when the data come from a test function.
fn clough_tocher_surfaces(
    list: &mut DisplayList,
    t: &SceneTriangulation,
    model: &TriangleModel,
    opts: &DrawOptions,
) -> Option<f64> {
    let disp = &t.display;
    let mesh = &model.mesh;
    let mut ct_error = None;
    if let (Some(ct), Some(settings)) = (&model.ct, &t.clough_tocher) {
        let mut err = 0.0f64;
        for tr in 0..mesh.triangles().len() {
            let Ok(subs) = ct.interp.patches(tr) else {
                continue;
            };
            for sp in &subs {
                if disp.surface {
                    surface(list, sp, CT_GRID, CT_SURFACE, disp.shading);
                }
                // The split edge from the vertex to the centroid, on the surface.
                let line: Vec<DVec3> = (0..=24)
                    .map(|s| {
                        let a = s as f64 / 24.0;
                        graph(sp, Bary::new(1.0 - a, 0.0, a))
                    })
                    .collect();
                list.polyline(&line, 0.8, CT_SURFACE.scaled(0.6));
                if let Some(src) = &ct.source {
                    for [i, j, k] in multi_indices(CT_GRID) {
                        let u = Bary::new(i as f64, j as f64, k as f64) / CT_GRID as f64;
                        let q = graph(sp, u);
                        err = err.max((q.z - src.value(q.truncate())).abs());
                    }
                }
            }
        }
        if ct.source.is_some() {
            ct_error = Some(err);
        }
        if let Some(s) = settings.split {
            split_construction(list, ct, settings.scheme, s, settings.step, opts.nets);
        }
    }
    ct_error
}

/// The edges a C² interpolant joins only C¹ (`CloughTocher::c1_edges`): in [`C1_JOIN`], in the
/// plane z = `base` and along the interpolant's graph, where its second derivatives jump.
fn guarded_edges(list: &mut DisplayList, ct: &CloughTocher, pts: &[DVec2], base: f64) {
    for &[a, b] in ct.c1_edges() {
        let (pa, pb) = (pts[a], pts[b]);
        list.polyline(&[pa.extend(base), pb.extend(base)], 2.5, C1_JOIN);
        let line: Vec<DVec3> = (0..=24)
            .filter_map(|s| {
                let p = pa.lerp(pb, s as f64 / 24.0);
                ct.value(p).map(|z| p.extend(z))
            })
            .collect();
        list.polyline(&line, 2.0, C1_JOIN);
    }
}

/// A patch's graph as a shaded mesh on the `grid`-fold subdivided triangle, with the exact
/// unit normals (−∂f/∂x, −∂f/∂y, 1)/‖·‖ of the patch at the vertices (so zebra and isophote
/// shading show the patch's own tangent planes).
fn surface(
    list: &mut DisplayList,
    p: &TrianglePatch<f64>,
    grid: usize,
    color: Color,
    shading: SurfaceShading,
) {
    let f = |u: f64, v: f64, w: f64| graph(p, Bary::new(u, v, w));
    let mut tmp = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    tmp.triangular_surface(f, grid, color);
    let Some(Item::Mesh {
        positions,
        triangles,
        ..
    }) = tmp.items.pop()
    else {
        return;
    };
    let normals = p.domain().map(|d| {
        positions
            .iter()
            .map(|q| {
                let g = p
                    .gradient(d.barycentric(q.truncate()))
                    .unwrap_or([0.0, 0.0]);
                DVec3::new(-g[0], -g[1], 1.0).normalize()
            })
            .collect()
    });
    list.push(Item::Mesh {
        positions,
        normals,
        triangles,
        color,
        shading: match shading {
            SurfaceShading::Lambert => Shading::Lambert,
            SurfaceShading::Zebra => Shading::Zebra { stripes: 12 },
            SurfaceShading::Isophote => Shading::Isophote { bands: 10 },
        },
    });
}

/// The lines of a triangular control net of degree n (ordinates in the fixed order), parallel
/// to the three edges, `width` pixels wide ([`NET_WIDTH`] in the triangle pictures).
pub fn net_lines(list: &mut DisplayList, pos: &[DVec3], n: usize, color: Color, width: f32) {
    for fixed in 0..3 {
        for c in 0..n {
            let row: Vec<DVec3> = (0..=n - c)
                .filter_map(|a| {
                    let b = n - c - a;
                    let ijk = match fixed {
                        0 => [c, a, b],
                        1 => [a, c, b],
                        _ => [a, b, c],
                    };
                    index_of(n, ijk).and_then(|q| pos.get(q).copied())
                })
                .collect();
            list.polyline(&row, width, color);
        }
    }
}

fn plane_curve(list: &mut DisplayList, k: &BezierCurve<DVec2>, base: f64, color: Color) {
    let m = segments_for_degree(k.degree());
    let pts: Vec<DVec3> = (0..=m)
        .map(|s| k.eval(s as f64 / m as f64).extend(base))
        .collect();
    list.polyline(&pts, CURVE_WIDTH * 0.6, color.with_alpha(200));
}

fn draw_curve(
    list: &mut DisplayList,
    mesh: &mesh::Triangulation,
    patches: &[TrianglePatch<f64>],
    k: &[DVec2],
    base: f64,
    color: Color,
) -> blossom::Result<()> {
    let curve = BezierCurve::new(k.to_vec())?;
    plane_curve(list, &curve, base, color);
    list.dashed(
        &k.iter().map(|p| p.extend(base)).collect::<Vec<_>>(),
        1.0,
        Color::GREY,
    );
    for p in k {
        list.point(p.extend(base), 3.0, color);
    }
    for piece in compose_on_mesh(mesh, patches, k)? {
        let Some(map) = piece.composed else { continue };
        let deg = map.degree().first().copied().unwrap_or(0);
        let m = segments_for_degree(deg);
        let pts: Vec<DVec3> = (0..=m)
            .filter_map(|s| map.eval(&[s as f64 / m as f64]).ok())
            .collect();
        list.polyline(&pts, CURVE_WIDTH, color);
    }
    Ok(())
}

/// The split of triangle `t` with its subtriangle nets and the construction ordinates of the
/// steps before `step` (all steps when `None`), each step in its colour, with a legend.
fn split_construction(
    list: &mut DisplayList,
    ct: &CtModel,
    scheme: CtScheme,
    t: usize,
    step: Option<usize>,
    nets: bool,
) {
    let Ok(subs) = ct.interp.patches(t) else {
        return;
    };
    let deg = ct.interp.degree();
    // (step index, position, value) of every constructed ordinate.
    let (ords, names): (Vec<(usize, DVec2, f64)>, Vec<&str>) = match scheme {
        CtScheme::C1 => match ct.interp.c1_split(t) {
            Ok(s) => (
                s.construction()
                    .iter()
                    .map(|o| (o.step as usize, o.position, o.value))
                    .collect(),
                vec![
                    "vertex data (V1)",
                    "edge data (E1)",
                    "C¹ inside",
                    "centroid",
                ],
            ),
            Err(_) => return,
        },
        CtScheme::C2 => match ct.interp.c2_split(t) {
            Ok(s) => (
                s.construction()
                    .iter()
                    .map(|o| (o.step as usize, o.position, o.value))
                    .collect(),
                vec![
                    "vertex 2-jets",
                    "vertex rings (V3')",
                    "edge data (E2)",
                    "free s1–s4",
                    "butterflies (41'), (42')",
                    "centre (46)",
                ],
            ),
            Err(_) => return,
        },
    };
    let shown = step.unwrap_or(names.len()).min(names.len());
    if nets {
        for sp in &subs {
            let Some(pos) = net_points(sp) else { continue };
            net_lines(list, &pos, deg, Color::rgb(120, 100, 80), NET_WIDTH);
        }
    }
    // Fig. 9's symbols •, ■, ○, × for the four C¹ steps; Fig. 11's are lost with the
    // figure, so its six steps are told apart by colour alone.
    let marker = |s: usize| match (scheme, s) {
        (CtScheme::C1, 1) => Marker::Square,
        (CtScheme::C1, 2) => Marker::Ring,
        (CtScheme::C1, 3) => Marker::Cross,
        _ => Marker::Disc,
    };
    for (s, p, z) in &ords {
        if *s < shown {
            let m = marker(*s);
            let radius = if m == Marker::Disc { 4.0 } else { 4.5 };
            list.marker(p.extend(*z), radius, STEP_COLORS[*s % STEP_COLORS.len()], m);
        }
    }
    // The legend, in the band the frame keeps for it above the picture: each step's
    // marker and colour, in the order of the steps.
    for (i, name) in names.iter().enumerate().take(shown) {
        list.legend.push(LegendEntry {
            text: format!("{}. {name}", i + 1),
            color: STEP_COLORS[i % STEP_COLORS.len()],
            marker: marker(i),
        });
    }
}

/// Draws triangulation `t` of a document into `list` (the hook of `picture::scene`): builds the
/// model (exact determining set when the free/determined colouring is on). Returns whether a
/// 3-D view is needed.
pub fn draw_triangulation(
    list: &mut DisplayList,
    t: &SceneTriangulation,
    what: &str,
    nets: bool,
    labels: bool,
) -> Result<bool, SceneError> {
    let model = if t.needs_mesh() {
        Some(TriangleModel::new(t).map_err(|e| SceneError(format!("{what}.{}", e.0)))?)
    } else {
        None
    };
    let free = match &model {
        Some(m) if nets && t.display.net && t.display.free => m.free_flags(),
        _ => None,
    };
    let drawn = draw(list, t, model.as_ref(), &DrawOptions { nets, labels, free });
    Ok(drawn.three_d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Document;
    use crate::picture::scene::{SceneOptions, display_list_from_document};
    use blossom::triangle::join::{FreeOrdinates, join_at};
    use blossom::triangle::{Domain, ordinate_count};
    use blossom_render::display_list::View;

    /// A deterministic pseudo-random sequence in [−1, 1].
    fn noise(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// Points P1, P2, P3 and P4 across P1P2; triangles (P1, P2, P3) and (P1, P2, P4), so that
    /// the shared edge is the k = 0 row of both (docs/FORMATS.md §3.3).
    fn pair(n: usize, r: usize, second: &[f64], first: &[f64]) -> SceneTriangulation {
        let mut t = SceneTriangulation::from_points(&[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.1),
            DVec2::new(0.3, 0.9),
            DVec2::new(0.6, -0.8),
        ]);
        t.triangles = vec![[0, 1, 2], [0, 1, 3]];
        t.degree = Some(n);
        t.smoothness = r;
        t.set_ordinates(&[first.to_vec(), second.to_vec()]);
        t
    }

    fn c1_pair(n: usize) -> (SceneTriangulation, TrianglePatch<f64>, TrianglePatch<f64>) {
        let mut rnd = noise(7);
        let d1 = Domain::new(
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.1),
            DVec2::new(0.3, 0.9),
        )
        .unwrap();
        let a = TrianglePatch::with_domain(
            n,
            (0..ordinate_count(n)).map(|_| 0.3 * rnd()).collect(),
            d1,
        )
        .unwrap();
        let free: Vec<f64> = (0..(n - 1) * n / 2).map(|_| 0.3 * rnd()).collect();
        let j = join_at(&a, DVec2::new(0.6, -0.8), 1, FreeOrdinates::Values(free)).unwrap();
        let t = pair(n, 1, j.patch.points(), a.points());
        (t, a, j.patch)
    }

    fn items_with(l: &DisplayList, color: Color) -> Vec<&Item> {
        l.items
            .iter()
            .filter(|i| match i {
                Item::Mesh { color: c, .. }
                | Item::Point { color: c, .. }
                | Item::Label { color: c, .. }
                | Item::Polyline { color: c, .. } => *c == color,
            })
            .collect()
    }

    #[test]
    fn drawn_surfaces_and_nets_equal_independent_evaluations() {
        let (t, a, b) = c1_pair(3);
        let model = TriangleModel::new(&t).unwrap();
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        let drawn = draw(
            &mut l,
            &t,
            Some(&model),
            &DrawOptions {
                nets: true,
                labels: false,
                free: model.free_flags(),
            },
        );
        assert!(drawn.three_d);
        // One surface mesh per triangle, in triangle order; every vertex (x, y, z) has z equal
        // to the explicit Bernstein sum (24) of that triangle's patch at (x, y).
        let meshes: Vec<&Vec<DVec3>> = items_with(&l, Color::SURFACE)
            .into_iter()
            .filter_map(|i| match i {
                Item::Mesh { positions, .. } => Some(positions),
                _ => None,
            })
            .collect();
        assert_eq!(meshes.len(), 2);
        for (m, p) in meshes.iter().zip([&a, &b]) {
            let d = p.domain().unwrap();
            assert_eq!(m.len(), ordinate_count(PATCH_GRID));
            for q in m.iter() {
                let u = d.barycentric(q.truncate());
                assert!(
                    u.min_element() > -1e-12,
                    "a surface point outside its triangle"
                );
                assert!((q.z - p.eval_sum(u)).abs() < 1e-12);
            }
        }
        // The net: each ordinate at (abscissa, ordinate) exactly.
        assert_eq!(drawn.ordinates.len(), 20);
        for o in &drawn.ordinates {
            let p = [&a, &b][o.triangle];
            let [i, j, k] = multi_indices(3)[o.local];
            let v = p.domain().unwrap().vertices();
            let abs = (v[0] * i as f64 + v[1] * j as f64 + v[2] * k as f64) / 3.0;
            assert!((o.pos - abs.extend(p.points()[o.local])).length() < 1e-14);
        }
        // Free ordinates: the distinct global ordinates drawn as free number dim S_3^1 = 13
        // on two triangles (10 + 10 − 4 shared − 3 fixed by the C¹ row).
        let free_pts: Vec<DVec3> = items_with(&l, FREE)
            .into_iter()
            .filter_map(|i| match i {
                Item::Point { pos, .. } => Some(*pos),
                _ => None,
            })
            .collect();
        let mut ids: Vec<usize> = drawn
            .ordinates
            .iter()
            .filter(|o| free_pts.iter().any(|p| (*p - o.pos).length() < 1e-14))
            .filter_map(|o| o.global)
            .collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), 13);
        // The C¹ join is reported as C1 (green); generic free values are not C².
        let badges: Vec<&Item> = l
            .items
            .iter()
            .filter(|i| matches!(i, Item::Label { text, .. } if text.starts_with('C')))
            .collect();
        assert_eq!(badges.len(), 1);
        assert!(
            matches!(badges[0], Item::Label { text, color, .. } if text == "C¹" && *color == BADGE_OK),
            "{badges:?}"
        );
    }

    #[test]
    fn badges_report_c0_below_r_and_gaps() {
        let n = 2;
        let first = vec![0.0, 0.5, 1.0, 0.2, 0.7, 0.4];
        // Same edge row (k = 0), other rows unrelated: only C⁰.
        let second = vec![0.0, 0.5, 1.0, -0.9, 0.9, 0.1];
        let t = pair(n, 1, &second, &first);
        let b = TriangleModel::new(&t).unwrap().badges();
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].report.order, Some(0));
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        draw(
            &mut l,
            &t,
            Some(&TriangleModel::new(&t).unwrap()),
            &DrawOptions::default(),
        );
        assert_eq!(items_with(&l, BADGE_LOW).len(), 1);
        // A different edge value: not even continuous.
        let t = pair(n, 0, &[0.0, 0.6, 1.0, 0.0, 0.0, 0.0], &first);
        let b = TriangleModel::new(&t).unwrap().badges();
        assert_eq!(b[0].report.order, None);
    }

    #[test]
    fn join_rows_are_highlighted_on_both_sides() {
        let (mut t, _, _) = c1_pair(4);
        t.display.join = Some([1, 0]);
        let model = TriangleModel::new(&t).unwrap();
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        draw(
            &mut l,
            &t,
            Some(&model),
            &DrawOptions {
                nets: true,
                ..Default::default()
            },
        );
        // Rows k = 0 and 1 of each degree-4 triangle: 5 + 4 ordinates per side.
        assert_eq!(items_with(&l, JOIN).len(), 18);
    }

    #[test]
    fn curves_split_at_edges_compose_exactly() {
        let (mut t, a, b) = c1_pair(3);
        // A quadratic from inside T1 across P1P2 into T2.
        let k = [
            DVec2::new(0.3, 0.4),
            DVec2::new(0.5, 0.0),
            DVec2::new(0.55, -0.4),
        ];
        t.curves.push(crate::document::MeshCurve {
            name: String::new(),
            object: crate::format::ObjectJson::Tensor(crate::format::TensorJson {
                degree: vec![2],
                points: k.iter().map(|p| vec![p.x.into(), p.y.into()]).collect(),
                weights: None,
            }),
            color: None,
        });
        let model = TriangleModel::new(&t).unwrap();
        let pieces = compose_on_mesh(&model.mesh, model.patches.as_ref().unwrap(), &k).unwrap();
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].triangle, Some(0));
        assert_eq!(pieces[1].triangle, Some(1));
        // The cut lies on the edge line (signed distance 0).
        let curve = BezierCurve::new(k.to_vec()).unwrap();
        let cut = curve.eval(pieces[0].interval.1);
        let (p1, p2) = (DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.1));
        assert!((p2 - p1).perp_dot(cut - p1).abs() < 1e-12);
        // Each piece has degree n·N = 6 and equals the patch at K(t) (Bernstein sum).
        for (piece, p) in pieces.iter().zip([&a, &b]) {
            let map = piece.composed.as_ref().unwrap();
            assert_eq!(map.degree(), &[6]);
            let (s, e) = piece.interval;
            for q in 0..=10 {
                let tau = q as f64 / 10.0;
                let x = curve.eval(s + (e - s) * tau);
                let got = map.eval(&[tau]).unwrap();
                let u = p.domain().unwrap().barycentric(x);
                assert!((got - x.extend(p.eval_sum(u))).length() < 1e-12);
            }
        }
        // Drawn: two composed polylines of the curve width.
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        draw(&mut l, &t, Some(&model), &DrawOptions::default());
        let composed = l
            .items
            .iter()
            .filter(|i| matches!(i, Item::Polyline { width, .. } if *width == CURVE_WIDTH))
            .count();
        assert_eq!(composed, 2);
    }

    #[test]
    fn clough_tocher_construction_steps_and_cubic_precision() {
        // A cubic source with edge data: the C¹ scheme reproduces it (cubic precision), so the
        // drawn surface lies on the cubic and the error label is at rounding level.
        let text = r#"{"version":1,"triangulations":[{
            "points":[[0,0],[1,0],[0,1],[1,1],[0.4,0.55]],
            "clough_tocher":{"scheme":"c1","source":{"terms":[[1,3,0],[-2,1,2],[0.5,0,1]]},
                             "split":0,"step":2}}]}"#;
        let d = Document::from_json(text).unwrap();
        let t = &d.triangulations[0];
        let model = TriangleModel::new(t).unwrap();
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        let drawn = draw(
            &mut l,
            t,
            Some(&model),
            &DrawOptions {
                nets: true,
                ..Default::default()
            },
        );
        let f = |p: DVec2| p.x.powi(3) - 2.0 * p.x * p.y * p.y + 0.5 * p.y;
        let mut count = 0;
        for i in items_with(&l, CT_SURFACE) {
            if let Item::Mesh { positions, .. } = i {
                for q in positions {
                    assert!((q.z - f(q.truncate())).abs() < 1e-12);
                    count += 1;
                }
            }
        }
        assert_eq!(
            count,
            3 * model.mesh.triangles().len() * ordinate_count(CT_GRID)
        );
        assert!(drawn.ct_error.unwrap() < 1e-12);
        // Steps 1 (•: 12 ordinates from the vertex data) and 2 (■: 3 from the edge data) are
        // shown, steps 3 and 4 are not.
        let points = |c: Color| {
            items_with(&l, c)
                .iter()
                .filter(|i| matches!(i, Item::Point { .. }))
                .count()
        };
        assert_eq!(points(STEP_COLORS[0]), 12);
        assert_eq!(points(STEP_COLORS[1]), 3);
        assert_eq!(points(STEP_COLORS[2]) + points(STEP_COLORS[3]), 0);
    }

    #[test]
    fn scattered_values_c2_and_old_triangulations_render() {
        // Scattered data on a jittered 5×5 grid with linear values x + y.
        let mut rnd = noise(3);
        let (mut pts, mut vals) = (Vec::new(), Vec::new());
        for i in 0..5 {
            for j in 0..5 {
                let (x, y) = (i as f64 / 4.0 + 0.03 * rnd(), j as f64 / 4.0 + 0.03 * rnd());
                pts.push(format!("[{x},{y}]"));
                vals.push(format!("{}", x + y));
            }
        }
        let text = format!(
            r#"{{"version":1,"triangulations":[{{"points":[{}],"values":[{}],
            "clough_tocher":{{"scheme":"c2"}}}}, {{
            "points":[[2,0],[3,0],[2,1]],"triangles":[[0,1,2]],"values":[0,1,0]}}]}}"#,
            pts.join(","),
            vals.join(",")
        );
        let text = text.as_str();
        let d = Document::from_json(text).unwrap();
        let l = display_list_from_document(&d, &SceneOptions::default()).unwrap();
        assert!(matches!(l.view, View::Camera(_)));
        // The linear data are reproduced (C² has cubic precision with estimated jets).
        for i in items_with(&l, CT_SURFACE) {
            if let Item::Mesh { positions, .. } = i {
                for q in positions {
                    assert!((q.z - (q.x + q.y)).abs() < 1e-9, "{q}");
                }
            }
        }
        // The old picture of the bare triangle: its closed outline at the data heights.
        assert!(
            l.items
                .iter()
                .any(|i| matches!(i, Item::Polyline { points, closed: true, .. }
            if points.len() == 3 && points[1] == DVec3::new(3.0, 0.0, 1.0)))
        );
        let img = blossom_render::render(&l, &blossom_render::RenderOptions::new(160, 120));
        assert!(img.is_ok());
    }
    /// The C² guard's edges are drawn: two lines per edge joined C¹ (in the plane and on the
    /// graph, the latter at the interpolant's own values), none with the strict joins.
    #[test]
    fn edges_joined_c1_by_the_guard_are_drawn() {
        let mut pts = vec![
            "[0,0]".to_string(),
            "[1,0]".into(),
            "[1,1]".into(),
            "[0,1]".into(),
            "[0.997,0.13]".into(),
            "[0.996,0.41]".into(),
            "[0.998,0.77]".into(),
        ];
        for i in 1..5 {
            for j in 1..5 {
                pts.push(format!(
                    "[{},{}]",
                    i as f64 / 5.0 + 0.013 * j as f64,
                    j as f64 / 5.0
                ));
            }
        }
        let text = format!(
            r#"{{"version":1,"triangulations":[{{"points":[{}],
            "clough_tocher":{{"scheme":"c2","source":"franke"}}}}]}}"#,
            pts.join(",")
        );
        let d = Document::from_json(&text).unwrap();
        let model = TriangleModel::new(&d.triangulations[0]).unwrap();
        let ct = &model.ct.as_ref().unwrap().interp;
        assert!(!ct.c1_edges().is_empty());
        let l = display_list_from_document(&d, &SceneOptions::default()).unwrap();
        let lines = items_with(&l, C1_JOIN);
        assert_eq!(lines.len(), 2 * ct.c1_edges().len());
        for i in lines {
            if let Item::Polyline { points, .. } = i
                && points.len() > 2
            {
                for q in points {
                    assert!((q.z - ct.value(q.truncate()).unwrap()).abs() < 1e-12, "{q}");
                }
            }
        }
        let strict = ct
            .with_c2_joins(blossom::triangle::clough_tocher::C2Joins::Strict)
            .unwrap();
        let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        guarded_edges(&mut list, &strict, model.mesh.points(), 0.0);
        assert!(list.items.is_empty());
    }
}
