//! The editor's views as display lists: the one code that turns a document, its derived
//! results ([`Derived`]) and an explicit view state ([`EditorView`]) into what the editor's
//! 3-D view and domain view show, for every workspace. The window draws these lists (with
//! its interaction overlay — the ring of the selected point, the dragged handle — drawn on
//! top), File ▸ Export writes them, and `blossom render SCENE --workspace W` writes them
//! without a window, so that a screenshot test of the command line tests the picture users
//! see (docs/ARCHITECTURE.md, "one picture pipeline").
//!
//! * [`view3d`]: the composition workspace's surfaces (tessellated on a 33×33 grid of their
//!   own nets), the composed curves F∘K of Lasser 1991, Theorems 1/3 and §V (exact nets from
//!   [`crate::document::compose`], with the breakpoints' continuity C^e), control nets and
//!   their points, the teaching overlay (Figs. 2b–2f); the FFD workspace's deformed surfaces
//!   (Theorems 2/4, or the control-point-only approximation) and lattices. A surface that maps
//!   into R² (Lasser's "2D solid") is drawn in a fitted plane ([`planar_view`]).
//! * [`domain`]: the parameter square \[0,1\]² with its grid or knot lines, the domain curves
//!   K(t) with their control polygons and breakpoints, the teaching view's parameter lines
//!   (Fig. 2a).
//! * [`triangles3d`] and [`triangles_plane`]: the triangles workspace (Farin 1980): the
//!   patches with their Bézier ordinates and C^r badges, and the triangulation in its plane.

use super::derived::{Derived, Mesh};
use super::scene::SceneError;
use super::teaching::{self, TeachingPicture};
use super::triangles::{DrawOptions, Drawn, TriangleModel};
use crate::document::{
    CtScheme, CurveNet, Document, DomainCurve, OrbitCamera, Rgb, SceneTriangulation, Workspace,
};
use crate::format::{Num, ObjectJson};
use blossom::curve::{BezierCurve, RationalCurve};
use blossom::glam::{DVec2, DVec3};
use blossom::spline::BSplineCurve;
use blossom::triangle::dimension::{DimensionReport, SplineSpace};
use blossom_render::camera::Camera;
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement, Shading, View};
use blossom_render::text::{indices, script};

/// Vertical field of view of the editor's 3D views, degrees.
pub const FOV_DEG: f64 = 35.0;

/// The render camera of an orbit camera (eye on the sphere of radius `distance` around
/// `target` at azimuth `yaw` and elevation `pitch`, z up, [`FOV_DEG`]).
pub fn orbit_camera(cam: &OrbitCamera) -> Camera {
    Camera::orbit(
        DVec3::from_array(cam.target),
        cam.distance.max(1e-3),
        cam.yaw.to_degrees(),
        cam.pitch.to_degrees(),
        FOV_DEG,
    )
}

/// Palette of domain curves without a colour of their own (curve i takes entry i mod 6).
pub const PALETTE: [Rgb; 6] = [
    [230, 90, 120],
    [80, 190, 120],
    [240, 170, 60],
    [150, 110, 230],
    [60, 180, 220],
    [220, 120, 60],
];

/// Colour of domain curve `i`: its own, else the palette's.
pub fn curve_color(c: &DomainCurve, i: usize) -> Color {
    let [r, g, b] = c.color.unwrap_or(PALETTE[i % PALETTE.len()]);
    Color::rgb(r, g, b)
}

/// Handle colour of control points in the 3-D view (yellow).
pub const HANDLE: Color = Color::rgb(250, 210, 90);

/// The colours a view takes from the editor's theme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewColors {
    /// Background of the view.
    pub background: Color,
    /// Text, axes labels, frames, control nets (with alpha).
    pub text: Color,
    /// Thin grid lines of the domain square.
    pub grid: Color,
}

impl ViewColors {
    /// The light theme (what File ▸ Export and `blossom render` use): the colours of egui's
    /// light visuals (background white, text grey 80, separators grey 190).
    pub const LIGHT: ViewColors = ViewColors {
        background: Color::rgb(255, 255, 255),
        text: Color::rgb(80, 80, 80),
        grid: Color::rgb(190, 190, 190),
    };
    /// The dark theme: egui's dark visuals (background grey 10, text grey 140, separators
    /// grey 60).
    pub const DARK: ViewColors = ViewColors {
        background: Color::rgb(10, 10, 10),
        text: Color::rgb(140, 140, 140),
        grid: Color::rgb(60, 60, 60),
    };
}

/// The view state a picture of the editor depends on besides the document: everything the
/// editor shows differently for the same document. [`EditorView::opening`] is the state of a
/// document just opened, which `blossom render --workspace` draws.
#[derive(Debug, Clone, PartialEq)]
pub struct EditorView {
    /// Colours.
    pub colors: ViewColors,
    /// The curve the user works on: drawn wider, and explained by the teaching view.
    pub active_curve: Option<usize>,
    /// FFD: show the control-point-only approximation instead of the exact deformation.
    pub approx_ffd: bool,
    /// What the teaching view adds besides the auxiliary points.
    pub teaching: TeachingPicture,
    /// The 3-D view's view: `None` is the document's orbit camera, or for a planar surface
    /// the fitted plane ([`planar_view`]); the editor passes its panned or zoomed plane.
    pub view3d: Option<View>,
    /// The domain view's rectangle: `None` is the unit square with a margin of
    /// [`DOMAIN_PAD`] for its labels (the window keeps a margin of pixels instead).
    pub domain: Option<View>,
}

impl EditorView {
    /// The state of `doc` just opened in the editor: the first domain curve active, the exact
    /// FFD, the teaching view's de Casteljau construction, unpanned views.
    pub fn opening(doc: &Document, colors: ViewColors) -> Self {
        EditorView {
            colors,
            active_curve: (!doc.curves.is_empty()).then_some(0),
            approx_ffd: false,
            teaching: TeachingPicture {
                de_casteljau: true,
                ..TeachingPicture::default()
            },
            view3d: None,
            domain: None,
        }
    }
}

/// The display-list shading of the document's surface shading setting.
pub fn surface_shading(doc: &Document) -> Shading {
    use crate::document::SurfaceShading;
    match doc.view.shading {
        SurfaceShading::Lambert => Shading::Lambert,
        SurfaceShading::Zebra => Shading::Zebra { stripes: 12 },
        SurfaceShading::Isophote => Shading::Isophote { bands: 10 },
    }
}

/// The 2D view of the composition workspace when every surface maps into R² (control points
/// with two coordinates, Lasser's "2D solid"): the rectangle around the surfaces and their
/// control points with a 6 % margin. `None` for a 3-D scene (or another workspace).
pub fn planar_view(doc: &Document, derived: &Derived) -> Option<View> {
    if doc.view.workspace != Workspace::Composition || doc.surfaces.is_empty() {
        return None;
    }
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for (i, m) in derived.meshes.iter().enumerate() {
        let (ctl, dim) = doc.surface_points(i)?;
        if dim != 2 {
            return None;
        }
        let pts = ctl
            .iter()
            .map(|p| p.truncate())
            .chain(m.points.iter().map(|p| p.truncate()));
        for p in pts {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let pad = (hi - lo).max_element().max(1e-9) * 0.06;
    Some(View::Plane {
        min: lo - DVec2::splat(pad),
        max: hi + DVec2::splat(pad),
    })
}

/// The control points of a tensor or B-spline net with its "degree" per direction (points
/// per direction − 1, which is what `net_edges` needs).
pub fn tensor_points(obj: &ObjectJson) -> Option<(Vec<usize>, Vec<DVec3>)> {
    let (dims, rows) = match obj {
        ObjectJson::Tensor(t) => (t.degree.clone(), &t.points),
        ObjectJson::Bspline(b) => (
            b.knots
                .iter()
                .zip(&b.degree)
                .map(|(k, p)| k.len().checked_sub(p + 2))
                .collect::<Option<Vec<usize>>>()?,
            &b.points,
        ),
        ObjectJson::Triangle(_) => return None,
    };
    if dims.iter().map(|d| d + 1).product::<usize>() != rows.len() {
        return None;
    }
    let pts = rows
        .iter()
        .map(|r| {
            let c = |k: usize| r.get(k).map_or(0.0, Num::to_f64);
            DVec3::new(c(0), c(1), c(2))
        })
        .collect();
    Some((dims, pts))
}

/// Line segments of a TP control net (neighbours along each direction).
fn net_edges(degree: &[usize]) -> Vec<(usize, usize)> {
    let dims: Vec<usize> = degree.iter().map(|d| d + 1).collect();
    let total: usize = dims.iter().product();
    let mut strides = vec![1; dims.len()];
    for d in (0..dims.len().saturating_sub(1)).rev() {
        strides[d] = strides[d + 1] * dims[d + 1];
    }
    let mut edges = Vec::new();
    for f in 0..total {
        for d in 0..dims.len() {
            let idx = (f / strides[d]) % dims[d];
            if idx + 1 < dims[d] {
                edges.push((f, f + strides[d]));
            }
        }
    }
    edges
}

/// The nets whose points the 3-D view of `doc`'s workspace draws (and the editor drags):
/// the FFD lattices, or the composition workspace's surfaces.
pub fn view3d_nets(doc: &Document) -> Vec<&ObjectJson> {
    if doc.view.workspace == Workspace::Ffd {
        doc.volumes.iter().map(|v| &v.lattice).collect()
    } else {
        doc.surfaces.iter().map(|s| &s.object).collect()
    }
}

/// A tessellated surface: the shaded grid, with `iso` every 8th isoparametric line.
fn mesh_items(l: &mut DisplayList, m: &Mesh, c: Color, iso: bool, shading: Shading) {
    let g = m.grid;
    if g == 0 || m.points.len() != (g + 1) * (g + 1) {
        return;
    }
    l.grid_mesh(m.points.clone(), Some(m.normals.clone()), g, c, shading);
    if iso {
        let n = g + 1;
        let step = (g / 8).max(1);
        for i in (0..n).step_by(step) {
            let row: Vec<DVec3> = (0..n).map(|j| m.points[i * n + j]).collect();
            let col: Vec<DVec3> = (0..n).map(|j| m.points[j * n + i]).collect();
            l.polyline(&row, 0.7, Color::rgba(0, 0, 0, 70));
            l.polyline(&col, 0.7, Color::rgba(0, 0, 0, 70));
        }
    }
}

/// The composed curves F∘K of the composition workspace: exact samples, breakpoints with
/// their continuity, and with `show_composed_nets` the composed control polygons.
fn composed_curves(l: &mut DisplayList, doc: &Document, derived: &Derived, view: &EditorView) {
    let text = view.colors.text;
    for (i, c) in doc.curves.iter().enumerate() {
        let col = curve_color(c, i);
        let Some(Ok(k)) = derived.curves.get(i) else {
            continue;
        };
        let w = if view.active_curve == Some(i) {
            4.0
        } else {
            3.0
        };
        l.polyline(&k.samples, w, col);
        for b in &k.breakpoints {
            l.point(b.point, 3.5, text);
            l.push(Item::Label {
                pos: b.point,
                text: format!("C{}", script(&b.continuity.to_string(), false)),
                size: 11.0,
                color: text,
                placement: LabelPlacement {
                    offset: (6.0, 14.0),
                    align: 0.0,
                },
            });
        }
        if doc.view.show_composed_nets {
            l.dashed(&k.points, 1.0, col.with_alpha(200));
            for p in &k.points {
                l.point(*p, 2.5, col);
            }
        }
    }
}

/// The control nets of the 3-D view with their points (and labels b_ij of a surface's).
fn control_nets(l: &mut DisplayList, doc: &Document, text: Color) {
    let ffd = doc.view.workspace == Workspace::Ffd;
    let net_col = text.with_alpha(140);
    let nets = view3d_nets(doc);
    for obj in &nets {
        if let Some((deg, pts)) = tensor_points(obj) {
            for (a, b) in net_edges(&deg) {
                l.polyline(&[pts[a], pts[b]], 1.0, net_col);
            }
        }
    }
    for obj in nets {
        let Some((deg, pts)) = tensor_points(obj) else {
            continue;
        };
        for (k, p) in pts.into_iter().enumerate() {
            l.point(p, 4.0, HANDLE);
            if doc.view.show_labels && !ffd && deg.len() == 2 {
                let m = deg[1] + 1;
                l.push(Item::Label {
                    pos: p,
                    text: indices(&format!("b{}{}", k / m, k % m)),
                    size: 11.0,
                    color: text,
                    placement: LabelPlacement::default(),
                });
            }
        }
    }
}

/// The display list of the 3-D view of the composition or FFD workspace: what the window
/// draws under its interaction overlay and what File ▸ Export writes. `derived` must be up to
/// date with `doc` ([`Derived::update`], and [`Derived::update_teaching`] for the curve
/// `view.active_curve`).
pub fn view3d(doc: &Document, derived: &Derived, view: &EditorView) -> DisplayList {
    let ffd = doc.view.workspace == Workspace::Ffd;
    let mut l = DisplayList::with_camera(orbit_camera(&doc.view.camera));
    let planar = planar_view(doc, derived);
    if let Some(v) = view.view3d.clone().or_else(|| planar.clone()) {
        l.view = v;
    }
    l.background = view.colors.background;
    let text = view.colors.text;
    let shading = surface_shading(doc);
    if ffd {
        for (v, vol) in doc.volumes.iter().enumerate() {
            let [r, g, b] = vol.color.unwrap_or([200, 170, 120]);
            if let Some(d) = derived.deformed.get(v) {
                let meshes = if view.approx_ffd { &d.approx } else { &d.exact };
                for m in meshes {
                    mesh_items(&mut l, m, Color::rgb(r, g, b), false, shading);
                }
            }
        }
    } else {
        for (s, surf) in doc.surfaces.iter().enumerate() {
            let [r, g, b] = surf.color.unwrap_or([110, 160, 210]);
            if let Some(m) = derived.meshes.get(s) {
                mesh_items(&mut l, m, Color::rgb(r, g, b), true, shading);
            }
        }
        composed_curves(&mut l, doc, derived, view);
    }
    if doc.view.show_nets {
        control_nets(&mut l, doc, text);
    }
    // Teaching overlay: the auxiliary points of the selected stage (Lasser's Figs. 2b–2f).
    if let (Some(tv), Some(Ok(t)), Some(surface)) = (
        &doc.view.teaching,
        &derived.teaching,
        derived.teaching_surface(),
    ) {
        teaching::world_items(
            &mut l,
            t,
            tv,
            &view.teaching,
            &surface.points,
            surface.degree,
            doc.view.show_labels,
            text,
        );
    }
    super::marks::items(&mut l, &doc.view.marks, false);
    // Axes (x and y only in the 2D view).
    for (axis, col, name) in [
        (DVec3::X, Color::rgb(220, 80, 80), "x"),
        (DVec3::Y, Color::rgb(80, 200, 80), "y"),
        (DVec3::Z, Color::rgb(90, 130, 240), "z"),
    ]
    .into_iter()
    .take(if planar.is_some() { 2 } else { 3 })
    {
        l.polyline(&[DVec3::ZERO, axis * 0.2], 1.5, col);
        l.push(Item::Label {
            pos: axis * 0.2,
            text: name.into(),
            size: 11.0,
            color: col,
            placement: LabelPlacement {
                offset: (2.0, -2.0),
                align: 0.0,
            },
        });
    }
    titled(l, doc)
}

/// `l` with the document's title and caption (the window leaves them out, exports keep them).
fn titled(mut l: DisplayList, doc: &Document) -> DisplayList {
    l.title = (!doc.title.is_empty()).then(|| doc.title.clone());
    l.caption = (!doc.caption.is_empty()).then(|| doc.caption.clone());
    l
}

/// Points along a (rational) Bézier or B-spline domain curve, evaluated by de Casteljau or
/// de Boor (this is the inner map K(t) itself, not a composition).
pub fn curve_polyline(net: &CurveNet, samples: usize) -> Vec<DVec2> {
    if net.points.is_empty() {
        return Vec::new();
    }
    let ts = (0..=samples).map(|k| k as f64 / samples as f64);
    if let Some((p, knots)) = &net.spline {
        let curve = match &net.weights {
            Some(w) => BSplineCurve::rational(*p, knots.clone(), &net.points, w)
                .map(|c| ts.map(|t| c.eval_projected(t)).collect()),
            None => BSplineCurve::new(*p, knots.clone(), net.points.clone())
                .map(|c| ts.map(|t| c.eval(t)).collect()),
        };
        return curve.unwrap_or_else(|_| net.points.clone());
    }
    match &net.weights {
        Some(w) => match RationalCurve::new(net.points.clone(), w.clone()) {
            Ok(c) => ts.map(|t| c.eval(t)).collect(),
            Err(_) => net.points.clone(),
        },
        None => {
            let c = BezierCurve::from_points_unchecked(net.points.clone());
            ts.map(|t| c.eval(t)).collect()
        }
    }
}

/// The margin around the parameter square in a picture of the domain view (in parameter
/// units), room for the labels "0", "u = 1" and "v = 1".
pub const DOMAIN_PAD: f64 = 0.1;

/// Radius of a domain curve's control points (larger on the active curve).
pub fn domain_point_radius(active: bool) -> f32 {
    if active { 5.5 } else { 4.0 }
}

fn domain_label(l: &mut DisplayList, pos: DVec2, s: String, color: Color, offset: (f32, f32)) {
    l.push(Item::Label {
        pos: pos.extend(0.0),
        text: s,
        size: 12.0,
        color,
        placement: LabelPlacement { offset, align: 0.0 },
    });
}

/// The display list of the domain view: the parameter square \[0,1\]² with its grid (or a
/// B-spline surface's knot lines, Lasser §V), the teaching view's parameter lines (Fig. 2a),
/// every domain curve in its colour with its control polygon and points (the active curve's
/// wider and larger) and the breakpoints of its composition with their continuity C^e.
pub fn domain(doc: &Document, derived: &Derived, view: &EditorView) -> DisplayList {
    let mut l = DisplayList::plane(DVec2::splat(-DOMAIN_PAD), DVec2::splat(1.0 + DOMAIN_PAD));
    if let Some(v) = &view.domain {
        l.view = v.clone();
    }
    l.background = view.colors.background;
    let text = view.colors.text;
    let line = |l: &mut DisplayList, a: DVec2, b: DVec2, w: f32, c: Color| {
        l.polyline(&[a, b], w, c);
    };
    // A B-spline surface shows its knot grid (the cells where it is one polynomial piece,
    // Lasser §V); a Bézier surface a plain 10×10 grid.
    let spline = (0..doc.surfaces.len()).find_map(|i| doc.spline_surface(i));
    if let Some(sp) = &spline {
        let (ku, kv) = sp.knot_lines();
        let c = text.with_alpha(150);
        for u in ku.iter().filter(|u| (0.0..=1.0).contains(*u)) {
            line(&mut l, DVec2::new(*u, 0.0), DVec2::new(*u, 1.0), 1.2, c);
        }
        for v in kv.iter().filter(|v| (0.0..=1.0).contains(*v)) {
            line(&mut l, DVec2::new(0.0, *v), DVec2::new(1.0, *v), 1.2, c);
        }
    }
    if doc.view.show_grid && spline.is_none() {
        for k in 1..10 {
            let t = k as f64 / 10.0;
            let w = if k == 5 { 1.0 } else { 0.5 };
            line(
                &mut l,
                DVec2::new(t, 0.0),
                DVec2::new(t, 1.0),
                w,
                view.colors.grid,
            );
            line(
                &mut l,
                DVec2::new(0.0, t),
                DVec2::new(1.0, t),
                w,
                view.colors.grid,
            );
        }
    }
    let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y, DVec2::ZERO];
    l.polyline(&square, 1.5, text);
    domain_label(&mut l, DVec2::ZERO, "0".into(), text, (0.0, 16.0));
    l.push(Item::Label {
        pos: DVec3::X,
        text: "u = 1".into(),
        size: 12.0,
        color: text,
        placement: LabelPlacement {
            offset: (0.0, 16.0),
            align: 1.0,
        },
    });
    domain_label(&mut l, DVec2::Y, "v = 1".into(), text, (0.0, -4.0));
    let nets: Vec<Option<CurveNet>> = (0..doc.curves.len()).map(|i| doc.curve_net(i)).collect();
    // Teaching view (Lasser Fig. 2a): the parameter lines through the active curve's
    // control points and their intersections, the arguments of the blossom values.
    if doc.view.teaching.is_some()
        && let Some(Some(n)) = view.active_curve.and_then(|i| nets.get(i))
    {
        teaching::domain_items(
            &mut l,
            &n.points,
            DVec2::ZERO,
            DVec2::ONE,
            doc.view.show_labels,
            text,
        );
    }
    super::marks::items(&mut l, &doc.view.marks, true);
    for (i, n) in nets.iter().enumerate() {
        let Some(n) = n else { continue };
        let col = curve_color(&doc.curves[i], i);
        let active = view.active_curve == Some(i);
        if doc.view.show_nets {
            l.polyline(&n.points, 1.0, col.with_alpha(150));
        }
        l.polyline(&curve_polyline(n, 160), if active { 3.0 } else { 2.0 }, col);
        if let Some(Ok(k)) = derived.curves.get(i) {
            for b in &k.breakpoints {
                l.point(b.param, 3.5, text);
                if doc.view.show_labels || active {
                    let s = format!("C{}", script(&b.continuity.to_string(), false));
                    domain_label(&mut l, b.param, s, text, (5.0, 16.0));
                }
            }
        }
        for (k, &p) in n.points.iter().enumerate() {
            l.point(p, domain_point_radius(active), col);
            if doc.view.show_labels {
                let w = n
                    .weights
                    .as_ref()
                    .map(|w| format!(" w={:.3}", w[k]))
                    .unwrap_or_default();
                domain_label(
                    &mut l,
                    p,
                    format!("{}{w}", indices(&format!("k{k}"))),
                    text,
                    (7.0, -7.0),
                );
            }
        }
    }
    titled(l, doc)
}

/// The display list of the triangles workspace's 3-D view: triangulation `t` drawn by
/// [`super::triangles::draw`] (its patches, Bézier ordinates, C^r badges, Clough–Tocher split)
/// from the document's camera. `free` marks the free ordinates of the dimension count where
/// it is known. Returns what was drawn, for picking.
pub fn triangles3d(
    doc: &Document,
    t: Option<&SceneTriangulation>,
    model: Option<&TriangleModel>,
    free: Option<Vec<bool>>,
    colors: ViewColors,
) -> (DisplayList, Drawn) {
    let mut list = DisplayList::with_camera(orbit_camera(&doc.view.camera));
    list.background = colors.background;
    let drawn = match t {
        Some(t) => super::triangles::draw(
            &mut list,
            t,
            model,
            &DrawOptions {
                nets: doc.view.show_nets,
                labels: doc.view.show_labels,
                free,
            },
        ),
        None => Drawn::default(),
    };
    (titled(list, doc), drawn)
}

/// The plane of the triangles workspace's 2D view: the bounding box of the vertices with a
/// 12 % margin (the unit square without vertices).
pub fn triangles_plane_view(t: &SceneTriangulation) -> View {
    let verts = t.vertices();
    let (lo, hi) = verts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let (lo, hi) = if lo.x <= hi.x {
        (lo, hi)
    } else {
        (DVec2::ZERO, DVec2::ONE)
    };
    let size = (hi - lo).max(DVec2::splat(0.2));
    View::Plane {
        min: lo - size * 0.12,
        max: hi + size * 0.12,
    }
}

/// The display list of the triangles workspace's 2D view: the triangulation's edges (each
/// once), the edges a C² Clough–Tocher interpolant joins only C¹ (`c1_edges`, from
/// `CloughTocher::c1_edges`, in [`super::triangles::C1_JOIN`]), the join edge of a C^r join,
/// the Clough–Tocher split of the chosen triangle, the Bézier curves drawn over the mesh and
/// the vertices P_i.
pub fn triangles_plane(
    doc: &Document,
    t: Option<&SceneTriangulation>,
    c1_edges: &[[usize; 2]],
    colors: ViewColors,
) -> DisplayList {
    let empty = SceneTriangulation::from_points(&[]);
    let t = t.unwrap_or(&empty);
    let text = colors.text;
    let verts = t.vertices();
    let tris = t.effective_triangles().unwrap_or_default();
    let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    l.view = triangles_plane_view(t);
    l.background = colors.background;
    // Each edge once, as a segment (closed polylines of slivers get long miter spikes).
    let mut edges: Vec<[usize; 2]> = tris
        .iter()
        .flat_map(|tr| {
            (0..3).map(move |m| [tr[m].min(tr[(m + 1) % 3]), tr[m].max(tr[(m + 1) % 3])])
        })
        .collect();
    edges.sort_unstable();
    edges.dedup();
    for [a, b] in edges {
        if a < verts.len() && b < verts.len() {
            l.polyline(&[verts[a], verts[b]], 1.2, text.with_alpha(200));
        }
    }
    for &[a, b] in c1_edges {
        if a < verts.len() && b < verts.len() {
            l.polyline(&[verts[a], verts[b]], 2.5, super::triangles::C1_JOIN);
        }
    }
    if let Some([a, b]) = t.display.join
        && a < verts.len()
        && b < verts.len()
    {
        l.polyline(&[verts[a], verts[b]], 3.5, super::triangles::JOIN);
    }
    // Clough–Tocher split of the chosen triangle.
    if let Some(s) = t.clough_tocher.as_ref().and_then(|c| c.split)
        && let Some(tr) = tris.get(s)
    {
        let c = (verts[tr[0]] + verts[tr[1]] + verts[tr[2]]) / 3.0;
        for &v in tr {
            l.dashed(&[verts[v], c], 1.0, text.with_alpha(160));
        }
    }
    for c in 0..t.curves.len() {
        if let Some(k) = t.curve_points(c)
            && let Ok(bc) = BezierCurve::new(k.clone())
        {
            let m = 96;
            let pts: Vec<DVec2> = (0..=m).map(|s| bc.eval(s as f64 / m as f64)).collect();
            l.polyline(&pts, 2.0, Color::ROSE);
            l.dashed(&k, 1.0, Color::GREY);
            for p in &k {
                l.point(*p, 3.5, Color::ROSE);
            }
        }
    }
    for (i, p) in verts.iter().enumerate() {
        l.point(*p, 4.5, Color::BLUE);
        if doc.view.show_labels {
            l.push(Item::Label {
                pos: p.extend(0.0),
                text: indices(&format!("P{i}")),
                size: 11.0,
                color: text,
                placement: LabelPlacement::default(),
            });
        }
    }
    titled(l, doc)
}

/// Per global ordinate of `report`'s space: whether it is in the minimal determining set
/// (the ordinates the triangles view draws as free).
pub fn free_flags(report: &DimensionReport) -> Vec<bool> {
    let mut f = vec![false; report.analysis.ordinates];
    for &id in &report.analysis.determining_set {
        if let Some(x) = f.get_mut(id) {
            *x = true;
        }
    }
    f
}

/// Whether `cam` shows what `list` holds: the eye outside its bounding box, the box's centre
/// inside the field of view, and the bounding sphere no wider than 1.5 × the field of view
/// (the sphere is conservative: a camera that frames the box's content well often cuts into
/// its sphere). An empty list is shown by any camera.
pub fn camera_shows(list: &DisplayList, cam: &OrbitCamera) -> bool {
    let Some((lo, hi)) = list
        .bounds()
        .filter(|(l, h)| l.is_finite() && h.is_finite())
    else {
        return true;
    };
    let cam = orbit_camera(cam);
    let inside = (cam.eye.cmpge(lo) & cam.eye.cmple(hi)).all();
    let (c, r) = ((lo + hi) * 0.5, 0.5 * (hi - lo).length());
    let to_c = c - cam.eye;
    let d = to_c.length();
    let axis = (cam.target - cam.eye).normalize_or_zero();
    let half = 0.5 * FOV_DEG.to_radians();
    !inside && d > 0.0 && to_c.angle_between(axis) <= half && (r / d).min(1.0).asin() <= 1.5 * half
}

/// Points `cam` from (`yaw`, `pitch`) at the centre of the bounding box of `list`, from the
/// distance at which the bounding sphere fits the field of view with a 10 % margin: the eye
/// is never inside the model.
pub fn frame_camera(list: &DisplayList, cam: &mut OrbitCamera, yaw: f64, pitch: f64) {
    cam.yaw = yaw;
    cam.pitch = pitch;
    if let Some((lo, hi)) = list.bounds()
        && lo.is_finite()
        && hi.is_finite()
    {
        let radius = (0.5 * (hi - lo).length()).max(1e-6);
        cam.target = ((lo + hi) * 0.5).to_array();
        cam.distance = 1.1 * radius / (0.5 * FOV_DEG.to_radians()).sin();
    }
}

/// The scene's own picture ([`super::scene::Scene::display_list`], what `blossom render
/// SCENE` draws) where the workspace has nothing of the document to show: a construction
/// figure of a scene without surfaces (Farin's Fig. 1) in the composition workspace, and
/// Bézier triangle surfaces or a figure without a triangulation (Farin's Figs. 3–5) in the
/// triangles workspace (tensor-product surfaces are not shown there: the workspace offers to
/// start a triangulation). The editor shows it in place of the empty views; `None` where the workspace
/// has its own picture.
pub fn stand_in(doc: &Document) -> Option<DisplayList> {
    let figure = doc
        .render
        .as_ref()
        .is_some_and(|r| r.get("figure").is_some());
    let wanted = match doc.view.workspace {
        Workspace::Composition => figure && doc.surfaces.is_empty(),
        Workspace::Triangles => {
            let triangles = doc
                .surfaces
                .iter()
                .any(|s| matches!(s.object, ObjectJson::Triangle(_)));
            doc.triangulations.is_empty() && (figure || triangles)
        }
        Workspace::Ffd => false,
    };
    if !wanted {
        return None;
    }
    let scene = super::scene::Scene::of_document(doc.clone()).ok()?;
    scene
        .display_list(&super::scene::SceneOptions::default())
        .ok()
}

/// Which view of a workspace [`opened`] draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WorkspaceView {
    /// The 3-D view (the 2D view of a planar surface).
    View3d,
    /// The domain view (the triangulation's plane in the triangles workspace).
    Domain,
}

/// The 3-D view's list of `doc` in its own workspace, computed from scratch.
fn view3d_of(
    doc: &Document,
    derived: &Derived,
    colors: ViewColors,
) -> Result<DisplayList, SceneError> {
    match doc.view.workspace {
        Workspace::Triangles => triangles_of(doc, colors, WorkspaceView::View3d),
        _ => Ok(view3d(doc, derived, &EditorView::opening(doc, colors))),
    }
}

fn triangles_of(
    doc: &Document,
    colors: ViewColors,
    which: WorkspaceView,
) -> Result<DisplayList, SceneError> {
    let t = doc.triangulations.first();
    if which == WorkspaceView::Domain {
        // The guard's edges need the C² interpolant; nothing else in the plane needs a model.
        let c1_edges = match t {
            Some(t)
                if t.clough_tocher
                    .as_ref()
                    .is_some_and(|c| c.scheme == CtScheme::C2) =>
            {
                TriangleModel::new(t)
                    .ok()
                    .and_then(|m| m.ct.map(|c| c.interp.c1_edges().to_vec()))
                    .unwrap_or_default()
            }
            _ => Vec::new(),
        };
        return Ok(triangles_plane(doc, t, &c1_edges, colors));
    }
    let model = match t.filter(|t| t.needs_mesh()) {
        Some(t) => Some(TriangleModel::new(t)?),
        None => None,
    };
    let free = match t {
        Some(t) if t.display.free && t.degree.is_some() => {
            let n = t.degree.unwrap_or(0);
            let report = t
                .exact_mesh()
                .map_err(|e| SceneError(e.to_string()))
                .and_then(|m| {
                    SplineSpace::new(m, n, t.smoothness).map_err(|e| SceneError(e.to_string()))
                })
                .and_then(|s| s.exact_report().map_err(|e| SceneError(e.to_string())))?;
            Some(free_flags(&report))
        }
        _ => None,
    };
    Ok(triangles3d(doc, t, model.as_ref(), free, colors).0)
}

/// What the editor shows of `doc` just opened (a saved camera that does not show the scene
/// from its own workspace is reframed from the same direction, as the editor does on
/// opening) and switched to `workspace`: the list of its 3-D view or domain view, in the
/// colours of `colors`, with the document's title and caption. The triangles workspace shows
/// the first triangulation, with its free ordinates computed exactly where the document asks
/// for them; a scene without triangulations is an error there (the editor offers to start
/// one). Where the workspace has nothing of its own, the scene's [`stand_in`] picture is the
/// 3-D view. `blossom render SCENE --workspace W` writes this list.
pub fn opened(
    doc: &Document,
    workspace: Workspace,
    which: WorkspaceView,
    colors: ViewColors,
) -> Result<DisplayList, SceneError> {
    let mut doc = doc.clone();
    // The derived results depend on the geometry only, not on the workspace or the camera:
    // computed once for the framing and the picture.
    let mut derived = Derived::default();
    derived.update(&doc);
    derived.update_teaching(&doc, EditorView::opening(&doc, colors).active_curve);
    let own = view3d_of(&doc, &derived, colors)?;
    let planar = planar_view(&doc, &derived).is_some();
    if !planar && !camera_shows(&own, &doc.view.camera) {
        let (yaw, pitch) = (doc.view.camera.yaw, doc.view.camera.pitch);
        frame_camera(&own, &mut doc.view.camera, yaw, pitch);
    }
    doc.view.workspace = workspace;
    if let Some(l) = stand_in(&doc) {
        return match which {
            WorkspaceView::View3d => Ok(l),
            WorkspaceView::Domain => Err(SceneError(
                "the editor shows this scene's own picture, which has no domain view: use the \
                 3-D view"
                    .into(),
            )),
        };
    }
    if workspace == Workspace::Triangles && doc.triangulations.is_empty() {
        return Err(SceneError(
            "the scene has no triangulation to show in the triangles workspace".into(),
        ));
    }
    match (workspace, which) {
        (Workspace::Triangles, _) => triangles_of(&doc, colors, which),
        (Workspace::Ffd, WorkspaceView::Domain) => Err(SceneError(
            "the FFD workspace has no domain view: use the 3-D view".into(),
        )),
        (_, WorkspaceView::View3d) => view3d_of(&doc, &derived, colors),
        (_, WorkspaceView::Domain) => {
            Ok(domain(&doc, &derived, &EditorView::opening(&doc, colors)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asset(name: &str) -> Document {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets")
            .join(name);
        Document::load(&path).unwrap()
    }

    /// The scene picture stands in only where the workspace has nothing of its own: a figure
    /// without surfaces, Bézier triangles without a triangulation — not a tensor surface in
    /// the triangles workspace, not a scene the workspace draws itself.
    #[test]
    fn the_scene_picture_stands_in_only_for_empty_workspaces() {
        let mut default = asset("default.json");
        assert!(stand_in(&default).is_none());
        default.view.workspace = Workspace::Triangles;
        assert!(
            stand_in(&default).is_none(),
            "a tensor surface is not a triangle"
        );
        assert!(stand_in(&asset("farin-fig1-de-casteljau.json")).is_some());
        assert!(stand_in(&asset("farin-fig3-triangle.json")).is_some());
        assert!(stand_in(&asset("farin-example2-c1-join.json")).is_none());
        let mut vase = asset("ffd-vase.json");
        assert!(stand_in(&vase).is_none());
        vase.view.workspace = Workspace::Composition;
        assert!(stand_in(&vase).is_none(), "no figure");
    }
}
