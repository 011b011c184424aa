//! Display lists of documents: what `blossom render SCENE` draws.
//!
//! [`display_list_from_document`] turns a [`Document`] into a [`DisplayList`] using the
//! mathematics of `blossom` only — nothing is sampled and fitted:
//!
//! * a composed curve F∘K (Lasser 1991, Theorems 1/3) is computed exactly by
//!   [`blossom::compose::compose`] (tensor surfaces) or [`blossom::compose::compose_triangle`]
//!   (Bézier triangles, Lasser's Remark 1) and drawn through points of that exact composed net;
//!   with `show_composed_nets` its control polygon (degree (l+m)N) is drawn too;
//! * a B-spline domain curve, or any curve on a B-spline surface, is composed by the spline
//!   composition of Lasser §V ([`crate::document::compose`], shared with the editor);
//! * a free-form deformation (Theorems 2/4) is the exact composed surface lattice ∘ embedded;
//! * surfaces are tessellated by evaluating their own nets (`TensorMap::eval`, de Boor for
//!   B-splines, de Casteljau for triangles).
//!
//! In the automatic view a 3D scene shows the parameter domain of its surface as a plane
//! below it (with the domain curves), so that the inner curve and its image appear in one
//! picture (Lasser's Fig. 1); a planar scene ("2D solid") shows the domain beside the image.
//! The camera looks from the document's yaw and pitch and is fitted to the geometry (the
//! document's distance and target are for the interactive view). Pictures always use the
//! light theme.
//!
//! A scene file is a document ([`crate::document`]) with an optional `"caption"` saying which
//! theorem it illustrates; [`Scene::from_json`] reads both.

use super::teaching::TeachingPicture;
use crate::document::compose::{ComposedCurve, compose_curve, compose_on_spline_surface};
use crate::document::objects::{tensor_object3, triangle_map3};
use crate::document::{CurveNet, Document};
use crate::format::ObjectJson;
use blossom::Hom;
use blossom::compose::{InnerMap, Method, TriangleMap, compose, compose_triangle};
use blossom::glam::{DVec2, DVec3};
use blossom::tensor::TensorMap;
use blossom::triangle::Domain;
use blossom_render::camera::Camera;
use blossom_render::display_list::{Color, DisplayList, LabelPlacement, View, segments_for_degree};

pub use super::error::SceneError;

fn err(what: &str, e: impl std::fmt::Display) -> SceneError {
    SceneError(format!("{what}: {e}"))
}

/// Which picture of a document to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SceneView {
    /// The surfaces with their composed curves, and the parameter domain below (3D) or beside
    /// (2D) when there is one surface with domain curves.
    #[default]
    Auto,
    /// Only the surfaces, composed curves, volumes and triangulations.
    Surface,
    /// Only the parameter domain of the first surface with its domain curves (2D).
    Domain,
}

/// Options of [`display_list_from_document`]; `None` takes the document's own setting.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneOptions {
    /// Which picture.
    pub view: SceneView,
    /// Draw control nets of surfaces, lattices and domain curves.
    pub nets: Option<bool>,
    /// Draw control polygons of composed curves.
    pub composed_nets: Option<bool>,
    /// Label control points.
    pub labels: Option<bool>,
    /// What the teaching view (`view.teaching` of the document) adds to the picture;
    /// `None`: [`TeachingPicture::default`].
    pub teaching: Option<TeachingPicture>,
    /// Draw tensor surfaces shaded (`false`: only their isoparametric lines, so that the
    /// nets and auxiliary points of Lasser's Figs. 2c–2f stay visible).
    pub shaded: Option<bool>,
    /// Magnification of the fitted 3D camera (1: the whole bounding sphere in view; larger
    /// values move the eye closer, for small figures whose geometry stays well inside it).
    pub zoom: Option<f64>,
}

/// A scene file: a document, its caption and how to picture it.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The document.
    pub document: Document,
    /// What the scene illustrates (the document's `"caption"` field, when not empty).
    pub caption: Option<String>,
    /// The scene file's own picture options (its `"render"` object, not part of the
    /// document model): used where the caller's options leave a choice open.
    pub options: SceneOptions,
    /// A construction figure (`"render": {"figure": ...}`, [`super::figures`]) drawn
    /// instead of the document picture.
    pub figure: Option<super::figures::Figure>,
}

impl Scene {
    /// Parses a scene file: a document with an optional `"caption"` string and an optional
    /// `"render"` object `{"view": "auto"|"surface"|"domain", "shaded": bool, "zoom": z, "teaching": {"nets": bool,
    /// "combination": bool, "de_casteljau": bool}}` (Lasser's Figs. 2a–2f are one document
    /// pictured in different ways). A `"render"` field of the wrong shape is an error naming
    /// it.
    pub fn from_json(text: &str) -> Result<Scene, SceneError> {
        let document = Document::from_json(text).map_err(|e| SceneError(e.to_string()))?;
        Scene::of_document(document)
    }

    /// The scene of a document read already: its caption and its `"render"` object
    /// ([`Document::render`]).
    pub fn of_document(document: Document) -> Result<Scene, SceneError> {
        let caption = Some(document.caption.clone()).filter(|c| !c.is_empty());
        let options = match &document.render {
            None => SceneOptions::default(),
            Some(r) => render_options(r)?,
        };
        let figure = document
            .render
            .as_ref()
            .and_then(|r| r.get("figure"))
            .map(super::figures::parse)
            .transpose()?;
        Ok(Scene {
            document,
            caption,
            options,
            figure,
        })
    }

    /// The display list of the scene (title and caption included). `opts` wins over the
    /// scene's own options wherever it makes a choice (a view other than `Auto`, `Some`).
    pub fn display_list(&self, opts: &SceneOptions) -> Result<DisplayList, SceneError> {
        let own = &self.options;
        let merged = SceneOptions {
            view: if opts.view == SceneView::Auto {
                own.view
            } else {
                opts.view
            },
            nets: opts.nets.or(own.nets),
            composed_nets: opts.composed_nets.or(own.composed_nets),
            labels: opts.labels.or(own.labels),
            teaching: opts.teaching.or(own.teaching),
            shaded: opts.shaded.or(own.shaded),
            zoom: opts.zoom.or(own.zoom),
        };
        let mut l = match &self.figure {
            Some(f) => {
                let mut l = super::figures::display_list(f, &self.document)?;
                l.title = Some(self.document.title.clone()).filter(|t| !t.is_empty());
                l
            }
            None => display_list_from_document(&self.document, &merged)?,
        };
        l.caption = self.caption.clone();
        Ok(l)
    }
}

/// The curve the teaching view explains: the first Bézier (tensor) domain curve of the
/// document that lies on a tensor surface.
fn teaching_curve(doc: &Document) -> Option<usize> {
    doc.curves.iter().position(|c| {
        matches!(c.object, ObjectJson::Tensor(_))
            && matches!(
                doc.surfaces.get(c.surface).map(|s| &s.object),
                Some(ObjectJson::Tensor(_))
            )
    })
}

/// The `"render"` object of a scene file (see [`Scene::from_json`]).
fn render_options(r: &serde_json::Value) -> Result<SceneOptions, SceneError> {
    let bad = |field: &str, want: &str| SceneError(format!("render.{field} must be {want}"));
    let obj = r
        .as_object()
        .ok_or_else(|| SceneError("render must be an object".into()))?;
    let mut o = SceneOptions::default();
    if let Some(v) = obj.get("view") {
        o.view = match v.as_str() {
            Some("auto") => SceneView::Auto,
            Some("surface") => SceneView::Surface,
            Some("domain") => SceneView::Domain,
            _ => return Err(bad("view", "\"auto\", \"surface\" or \"domain\"")),
        };
    }
    if let Some(v) = obj.get("zoom") {
        o.zoom = Some(
            v.as_f64()
                .filter(|z| z.is_finite() && (0.1..=10.0).contains(z))
                .ok_or_else(|| bad("zoom", "a number from 0.1 to 10"))?,
        );
    }
    if let Some(v) = obj.get("shaded") {
        o.shaded = Some(v.as_bool().ok_or_else(|| bad("shaded", "true or false"))?);
    }
    if let Some(t) = obj.get("teaching") {
        let t = t.as_object().ok_or_else(|| bad("teaching", "an object"))?;
        let mut pic = TeachingPicture::default();
        for (key, slot) in [
            ("nets", &mut pic.nets),
            ("combination", &mut pic.combination),
            ("de_casteljau", &mut pic.de_casteljau),
        ] {
            if let Some(v) = t.get(key) {
                *slot = v
                    .as_bool()
                    .ok_or_else(|| bad(&format!("teaching.{key}"), "true or false"))?;
            }
        }
        o.teaching = Some(pic);
    }
    Ok(o)
}

/// Surface tessellation: grid cells per direction.
pub const SURFACE_GRID: usize = 32;
/// Triangle tessellation: subdivisions per edge.
pub const TRIANGLE_GRID: usize = 24;
/// Isoparametric lines per direction.
pub const ISOLINES: usize = 8;

const PALETTE: [Color; 5] = [
    Color::ROSE,
    Color::GREEN,
    Color::ORANGE,
    Color::rgb(130, 70, 190),
    Color::rgb(20, 140, 160),
];

fn rgb(c: Option<[u8; 3]>, fallback: Color) -> Color {
    c.map_or(fallback, |[r, g, b]| Color::rgb(r, g, b))
}

/// A Bézier domain curve as a `blossom` map (the conversion lives with the document).
fn curve_map(c: &CurveNet) -> blossom::Result<TensorMap<DVec2>> {
    c.bezier_map()
}

fn curve_inner(c: &CurveNet) -> blossom::Result<InnerMap> {
    c.inner_map()
}

/// The parameter domain of a surface, for drawing domain curves.
#[derive(Debug, Clone)]
enum ParamDomain {
    Rect(DVec2, DVec2),
    Triangle([DVec2; 3]),
}

impl ParamDomain {
    fn bounds(&self) -> (DVec2, DVec2) {
        match self {
            ParamDomain::Rect(a, b) => (*a, *b),
            ParamDomain::Triangle(v) => (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2])),
        }
    }
    fn outline(&self) -> Vec<DVec2> {
        match self {
            ParamDomain::Rect(a, b) => vec![*a, DVec2::new(b.x, a.y), *b, DVec2::new(a.x, b.y)],
            ParamDomain::Triangle(v) => v.to_vec(),
        }
    }
}

/// What one surface contributes.
struct SurfaceGeom {
    domain: ParamDomain,
    planar: bool,
}

/// Appends a composed (one-parameter) map as a polyline through points of the exact net.
fn draw_composed(
    l: &mut DisplayList,
    map: &TensorMap<DVec3>,
    color: Color,
    with_net: bool,
    labels: bool,
) {
    let deg = map.degree().first().copied().unwrap_or(0);
    let n = segments_for_degree(deg);
    let pts: Vec<DVec3> = (0..=n)
        .filter_map(|k| map.eval(&[k as f64 / n as f64]).ok())
        .collect();
    if with_net {
        let net = map.points();
        l.dashed(&net, 1.0, color.with_alpha(170));
        for (i, p) in net.iter().enumerate() {
            l.point(*p, 2.5, color);
            if labels {
                l.push(blossom_render::display_list::Item::Label {
                    pos: *p,
                    text: blossom_render::text::indices(&format!("B{i}")),
                    size: 10.0,
                    color,
                    placement: LabelPlacement::default(),
                });
            }
        }
    }
    l.polyline(&pts, 2.5, color);
}

/// Draws a spline composition (Lasser §V, Theorems 5–6; rational nets through the
/// homogeneous form, §IV) from [`crate::document::compose`] — the minimal composed B-spline,
/// drawn through points of that exact spline, its control polygon dashed with `with_net`,
/// and its breakpoints (the knots left, where the attained continuity is reported) as orange
/// dots. The editor draws the same [`ComposedCurve`].
fn draw_spline_composition(l: &mut DisplayList, k: &ComposedCurve, color: Color, with_net: bool) {
    if with_net {
        l.dashed(&k.points, 1.0, color.with_alpha(170));
    }
    l.polyline(&k.samples, 2.5, color);
    for bp in &k.breakpoints {
        l.point(bp.point, 3.0, Color::ORANGE);
    }
}

/// What the scene picture of a document draws, decided once from the document and the
/// options ([`display_list_from_document`]).
struct Style<'a> {
    doc: &'a Document,
    opts: &'a SceneOptions,
    nets: bool,
    composed_nets: bool,
    labels: bool,
}

/// The domain curves of one surface with their indices.
type CurvesOn<'a> = [(usize, &'a crate::document::DomainCurve)];

/// The colour of domain curve `ci` in the scene picture.
fn curve_color(ci: usize, c: &crate::document::DomainCurve) -> Color {
    rgb(c.color, PALETTE[ci % PALETTE.len()])
}

/// Builds the display list of a document (see the module documentation): each surface with
/// its composed curves (`tensor_surface`, `bspline_surface`, `triangle_surface`) and its
/// parameter domain (`domain_picture`), the free-form deformations (`volumes`), the
/// triangulations, then the arrangement of the view (`arrange`).
pub fn display_list_from_document(
    doc: &Document,
    opts: &SceneOptions,
) -> Result<DisplayList, SceneError> {
    let st = Style {
        doc,
        opts,
        nets: opts.nets.unwrap_or(doc.view.show_nets),
        composed_nets: opts.composed_nets.unwrap_or(doc.view.show_composed_nets),
        labels: opts.labels.unwrap_or(doc.view.show_labels),
    };
    // Geometry in world coordinates, drawn into `world`; the domain picture into `dom`
    // (parameter coordinates), placed afterwards.
    let mut world = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    let mut dom = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
    let mut geoms: Vec<SurfaceGeom> = Vec::new();
    let mut any_3d = false;
    for (si, s) in doc.surfaces.iter().enumerate() {
        let curves: Vec<(usize, &crate::document::DomainCurve)> = doc
            .curves
            .iter()
            .enumerate()
            .filter(|(_, c)| c.surface == si)
            .collect();
        let geom = match &s.object {
            ObjectJson::Tensor(_) => tensor_surface(&mut world, &st, si, &curves)?,
            ObjectJson::Bspline(_) => bspline_surface(&mut world, &st, si, &curves)?,
            ObjectJson::Triangle(t) => {
                let read = triangle_map3(&format!("surfaces[{si}].object"), t)?;
                triangle_surface(&mut world, &st, si, read, &curves)?
            }
        };
        any_3d |= !geom.planar;
        domain_picture(&mut dom, &st, si, &geom, &curves)?;
        geoms.push(geom);
    }
    any_3d |= volumes(&mut world, &st)?;
    for (ti, t) in doc.triangulations.iter().enumerate() {
        let what = format!("triangulations[{ti}]");
        any_3d |= super::triangles::draw_triangulation(&mut world, t, &what, st.nets, st.labels)?;
    }
    super::marks::items(&mut world, &doc.view.marks, false);
    super::marks::items(&mut dom, &doc.view.marks, true);
    let mut list = arrange(world, dom, &geoms, any_3d, &st);
    list.title = (!doc.title.is_empty()).then(|| doc.title.clone());
    list.caption = (!doc.caption.is_empty()).then(|| doc.caption.clone());
    Ok(list)
}

/// A tensor-product Bézier surface (shaded, or by its isolines when planar or unshaded) with
/// its net, and every domain curve on it composed exactly (Lasser, Theorems 1/3; a B-spline
/// domain curve by §V), with the teaching view's construction of the first one.
fn tensor_surface(
    world: &mut DisplayList,
    st: &Style,
    si: usize,
    curves: &CurvesOn,
) -> Result<SurfaceGeom, SceneError> {
    let opts = st.opts;
    let doc = st.doc;
    let what = format!("surfaces[{si}]");
    let color = rgb(doc.surfaces[si].color, Color::SURFACE);
    let (nets, composed_nets, labels) = (st.nets, st.composed_nets, st.labels);
    let net = doc
        .surface_net(si)
        .ok_or_else(|| SceneError(format!("{what}.object is not a valid tensor net")))?;
    if net.points.len() != (net.degree.0 + 1) * (net.degree.1 + 1) {
        return Err(SceneError(format!(
            "{what}.object: a surface has 2 parameters"
        )));
    }
    let map = net.tensor_map().map_err(|e| err(&what, e))?;
    let planar = net.dim == 2;
    let f = |u: f64, v: f64| map.eval(&[u, v]).unwrap_or(DVec3::ZERO);
    if !planar && !opts.shaded.unwrap_or(true) {
        // Only the boundary curves: the nets in front stay readable.
        world.isolines(f, 1, 64, 0.8, color.scaled(0.7));
    } else if planar {
        world.isolines(f, ISOLINES, 64, 0.8, color.scaled(0.7));
    } else {
        world.parametric_surface(f, SURFACE_GRID, SURFACE_GRID, color);
        world.isolines(f, ISOLINES, 64, 0.6, color.scaled(0.55));
    }
    if nets {
        world.control_net(&net.points, net.degree.0 + 1, net.degree.1 + 1);
    }
    for (ci, c) in curves {
        let cw = format!("curves[{ci}].object");
        let Some(cn) = doc.curve_net(*ci) else {
            continue;
        };
        if cn.spline.is_some() {
            // Lasser §V: the minimal composed B-spline.
            let k = compose_curve(&net, &cn).map_err(|e| err(&cw, e))?;
            draw_spline_composition(world, &k, curve_color(*ci, c), composed_nets);
            continue;
        }
        {
            let inner = curve_inner(&cn).map_err(|e| err(&cw, e))?;
            let composed = compose(&map, &inner).map_err(|e| err(&cw, e))?;
            draw_composed(world, &composed, curve_color(*ci, c), composed_nets, labels);
            // The teaching view follows the first Bézier curve of the document.
            if let Some(tv) = &doc.view.teaching
                && teaching_curve(doc) == Some(*ci)
            {
                let t = blossom::compose::teaching(&map, &inner)
                    .map_err(|e| err("view.teaching", e))?;
                super::teaching::world_items(
                    world,
                    &t,
                    tv,
                    &opts.teaching.unwrap_or_default(),
                    &net.points,
                    net.degree,
                    labels,
                    Color::INK,
                );
            }
        }
    }
    Ok(SurfaceGeom {
        domain: ParamDomain::Rect(DVec2::ZERO, DVec2::ONE),
        planar,
    })
}

/// A tensor-product B-spline surface with its net, and every domain curve on it composed by
/// the spline composition of Lasser §V (Theorem 6), split at the knot lines.
fn bspline_surface(
    world: &mut DisplayList,
    st: &Style,
    si: usize,
    curves: &CurvesOn,
) -> Result<SurfaceGeom, SceneError> {
    let doc = st.doc;
    let what = format!("surfaces[{si}]");
    let color = rgb(doc.surfaces[si].color, Color::SURFACE);
    let (nets, composed_nets) = (st.nets, st.composed_nets);
    let sn = doc.spline_surface(si).ok_or_else(|| {
        SceneError(format!(
            "{what}.object is not a valid B-spline surface (a surface has 2 parameters)"
        ))
    })?;
    let spline = sn
        .spline_map()
        .map_err(|e| err(&format!("{what}.object"), e))?;
    let d = spline.domain();
    let (u0, u1, v0, v1) = (d[0].0, d[0].1, d[1].0, d[1].1);
    let f = |u: f64, v: f64| {
        spline
            .eval(&[u0 + (u1 - u0) * u, v0 + (v1 - v0) * v])
            .unwrap_or(DVec3::ZERO)
    };
    let planar = sn.dim == 2;
    if planar {
        world.isolines(f, ISOLINES, 96, 0.8, color.scaled(0.7));
    } else {
        world.parametric_surface(f, SURFACE_GRID, SURFACE_GRID, color);
        world.isolines(f, ISOLINES, 96, 0.6, color.scaled(0.55));
    }
    if nets {
        let (nu, nv) = sn.counts();
        world.control_net(&sn.points, nu, nv);
    }
    // Spline composition (Lasser §V, Theorem 6): every domain curve (Bézier or
    // B-spline) composed exactly into the B-spline surface, split at its knot
    // lines.
    for (ci, c) in curves {
        let cw = format!("curves[{ci}].object");
        let Some(cn) = doc.curve_net(*ci) else {
            continue;
        };
        let k = compose_on_spline_surface(&sn, &cn).map_err(|e| err(&cw, e))?;
        draw_spline_composition(world, &k, curve_color(*ci, c), composed_nets);
    }
    Ok(SurfaceGeom {
        domain: ParamDomain::Rect(DVec2::new(u0, v0), DVec2::new(u1, v1)),
        planar,
    })
}

/// A Bézier triangle (shaded, or by the images of lines parallel to its edges when planar)
/// with its net, and every Bézier domain curve on it composed exactly (Lasser's Remark 1).
fn triangle_surface(
    world: &mut DisplayList,
    st: &Style,
    si: usize,
    (map, domain, planar): (TriangleMap<DVec3>, Domain, bool),
    curves: &CurvesOn,
) -> Result<SurfaceGeom, SceneError> {
    let doc = st.doc;
    let color = rgb(doc.surfaces[si].color, Color::SURFACE);
    let (nets, composed_nets, labels) = (st.nets, st.composed_nets, st.labels);
    let f = |u: f64, v: f64, w: f64| map.eval(DVec3::new(u, v, w)).unwrap_or(DVec3::ZERO);
    if planar {
        // The images of the domain's edges and of a few lines parallel to them.
        for e in 0..3 {
            for k in 0..=ISOLINES {
                let c = k as f64 / ISOLINES as f64;
                let line: Vec<DVec3> = (0..=48)
                    .map(|s| {
                        let a = (1.0 - c) * s as f64 / 48.0;
                        let mut b = [c, a, 1.0 - c - a];
                        b.rotate_right(e);
                        f(b[0], b[1], b[2])
                    })
                    .collect();
                world.polyline(&line, 0.8, color.scaled(0.7));
            }
        }
    } else {
        world.triangular_surface(f, TRIANGLE_GRID, color);
    }
    if nets {
        let pts = match &map {
            TriangleMap::Polynomial(p) => p.points().to_vec(),
            TriangleMap::Rational(p) => p.points().iter().map(|h| h.project()).collect(),
        };
        triangle_net(world, &pts, map.degree());
    }
    for (ci, c) in curves {
        let cw = format!("curves[{ci}].object");
        if let Some(cn) = doc.curve_net(*ci).filter(|c| c.spline.is_none()) {
            let inner = curve_inner(&cn).map_err(|e| err(&cw, e))?;
            let composed =
                compose_triangle(&map, &inner, Method::Product).map_err(|e| err(&cw, e))?;
            draw_composed(world, &composed, curve_color(*ci, c), composed_nets, labels);
        }
    }
    Ok(SurfaceGeom {
        domain: ParamDomain::Triangle(domain.vertices()),
        planar,
    })
}

/// The picture of surface `si`'s parameter domain (used when it is the only surface): a light
/// fill, its outline, the grid or a B-spline surface's knot lines, the domain curves with
/// their control polygons, and the teaching view's parameter lines (Lasser's Fig. 2a).
fn domain_picture(
    dom: &mut DisplayList,
    st: &Style,
    si: usize,
    geom: &SurfaceGeom,
    curves: &CurvesOn,
) -> Result<(), SceneError> {
    let doc = st.doc;
    let (nets, labels) = (st.nets, st.labels);
    // The domain picture of this surface (used when it is the only one).
    let outline = geom.domain.outline();
    let mut closed = outline.clone();
    closed.push(outline[0]);
    // A light fill, finely split so that the painter's sort orders it correctly
    // against the surface in 3D.
    let fill = Color::rgb(246, 246, 250);
    let before = dom.items.len();
    match &geom.domain {
        ParamDomain::Rect(a, b) => {
            let (a, b) = (*a, *b);
            dom.parametric_surface(
                |u, v| DVec3::new(a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * v, 0.0),
                8,
                8,
                fill,
            );
        }
        ParamDomain::Triangle(v) => {
            let v = *v;
            dom.triangular_surface(
                |a, b, c| (v[0] * a + v[1] * b + v[2] * c).extend(0.0),
                8,
                fill,
            );
        }
    }
    for item in &mut dom.items[before..] {
        if let blossom_render::display_list::Item::Mesh { shading, .. } = item {
            *shading = blossom_render::display_list::Shading::Flat;
        }
    }
    dom.polyline(&closed, 1.2, Color::rgb(60, 60, 75));
    if doc.view.show_grid
        && let ParamDomain::Rect(a, b) = &geom.domain
    {
        for k in 1..ISOLINES {
            let c = k as f64 / ISOLINES as f64;
            let x = a.x + (b.x - a.x) * c;
            let y = a.y + (b.y - a.y) * c;
            let grey = Color::rgb(215, 215, 222);
            dom.polyline(&[DVec2::new(x, a.y), DVec2::new(x, b.y)], 0.7, grey);
            dom.polyline(&[DVec2::new(a.x, y), DVec2::new(b.x, y)], 0.7, grey);
        }
    }
    // A B-spline surface's knot lines: the cells where it is one polynomial piece and
    // where composed curves get their breakpoints (Lasser §V).
    if let (Some(sn), ParamDomain::Rect(a, b)) = (doc.spline_surface(si), &geom.domain) {
        let (ku, kv) = sn.knot_lines();
        let ink = Color::rgb(120, 120, 140);
        for u in ku {
            dom.polyline(&[DVec2::new(u, a.y), DVec2::new(u, b.y)], 1.0, ink);
        }
        for v in kv {
            dom.polyline(&[DVec2::new(a.x, v), DVec2::new(b.x, v)], 1.0, ink);
        }
    }
    for (ci, c) in curves {
        let cw = format!("curves[{ci}].object");
        let color = curve_color(*ci, c);
        match &c.object {
            ObjectJson::Tensor(_) => {
                let cn = doc
                    .curve_net(*ci)
                    .ok_or_else(|| SceneError(format!("{cw} is not a valid curve")))?;
                let k = curve_map(&cn).map_err(|e| err(&cw, e))?;
                let n = segments_for_degree(k.degree().first().copied().unwrap_or(0));
                let pts: Vec<DVec2> = (0..=n)
                    .filter_map(|s| k.eval(&[s as f64 / n as f64]).ok())
                    .collect();
                if doc.view.teaching.is_some()
                    && teaching_curve(doc) == Some(*ci)
                    && let ParamDomain::Rect(a, b) = &geom.domain
                {
                    // Lasser's Fig. 2a: parameter lines and their intersections.
                    super::teaching::domain_items(dom, &k.points(), *a, *b, labels, Color::INK);
                }
                if nets {
                    dom.dashed(&k.points(), 1.0, Color::GREY);
                }
                dom.polyline(&pts, 2.5, color);
                if nets {
                    for (i, p) in k.points().iter().enumerate() {
                        dom.point(*p, 3.0, Color::BLUE);
                        if labels {
                            dom.label(*p, format!("k{i}"));
                        }
                    }
                }
            }
            ObjectJson::Bspline(_) => {
                let cn = doc
                    .curve_net(*ci)
                    .ok_or_else(|| SceneError(format!("{cw} is not a valid curve")))?;
                let spline = cn
                    .spline_map()
                    .ok_or_else(|| SceneError(format!("{cw} is not a B-spline")))?
                    .map_err(|e| err(&cw, e))?;
                let pts = &cn.points;
                let (t0, t1) = spline.domain().first().copied().unwrap_or((0.0, 1.0));
                let line: Vec<DVec2> = (0..=256)
                    .filter_map(|s| spline.eval(&[t0 + (t1 - t0) * s as f64 / 256.0]))
                    .collect();
                if nets {
                    dom.dashed(pts, 1.0, Color::GREY);
                }
                dom.polyline(&line, 2.5, color);
            }
            ObjectJson::Triangle(_) => {}
        }
    }
    Ok(())
}

/// The free-form deformations: the exact composed surfaces lattice ∘ embedded (Lasser,
/// Theorems 2/4) with the lattices. Whether anything was drawn (all of it is 3D).
fn volumes(world: &mut DisplayList, st: &Style) -> Result<bool, SceneError> {
    let doc = st.doc;
    let nets = st.nets;
    let mut any_3d = false;
    // Free-form deformations: the exact composed surfaces lattice ∘ embedded (Theorem 2/4).
    for (vi, v) in doc.volumes.iter().enumerate() {
        let what = format!("volumes[{vi}]");
        let lattice = tensor_object3(&format!("{what}.lattice"), &v.lattice)?;
        let color = rgb(v.color, Color::SURFACE);
        // A model of many patches (the teapot's 32) is tessellated more coarsely per patch,
        // so that the whole model keeps about the triangle count of 8 patches at full
        // resolution.
        let (grid, lines) = tessellation_for(v.embedded.len());
        for (k, e) in v.embedded.iter().enumerate() {
            let ew = format!("{what}.embedded[{k}]");
            let inner = tensor_object3(&ew, e)?;
            let deformed =
                compose(&lattice, &InnerMap::from_map(&inner)).map_err(|e| err(&ew, e))?;
            let eval = RowEval::new(&deformed);
            let f = |u: f64, v: f64| eval.eval(u, v);
            world.parametric_surface(f, grid, grid, color);
            world.isolines(f, lines, 2 * grid, 0.6, color.scaled(0.55));
        }
        if nets {
            lattice_net(world, &lattice.points(), lattice.degree());
        }
        any_3d = true;
    }
    Ok(any_3d)
}

/// The view of the picture: the domain alone, the surfaces alone, or (automatic, one surface
/// with domain curves) the domain as a plane below a 3D surface or beside a planar one.
fn arrange(
    mut world: DisplayList,
    mut dom: DisplayList,
    geoms: &[SurfaceGeom],
    any_3d: bool,
    st: &Style,
) -> DisplayList {
    let (doc, opts) = (st.doc, st.opts);
    let single_with_curves = geoms.len() == 1 && !doc.curves.is_empty();
    match opts.view {
        SceneView::Domain => {
            dom.fit_plane(0.06);
            dom
        }
        SceneView::Surface => finish_world(world, any_3d, doc, opts),
        SceneView::Auto if !single_with_curves => finish_world(world, any_3d, doc, opts),
        SceneView::Auto => {
            let (dlo, dhi) = geoms[0].domain.bounds();
            let (wlo, whi) = world.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
            let dsize = (dhi - dlo).max(DVec2::splat(1e-9));
            if any_3d {
                // The domain as a plane below the surface, stretched over its xy extent.
                let wsize = (whi - wlo).max(DVec3::splat(1e-9));
                let z = wlo.z - 0.6 * wsize.x.max(wsize.y);
                let map = |p: DVec3| {
                    let q = (p.truncate() - dlo) / dsize;
                    DVec3::new(wlo.x + q.x * wsize.x, wlo.y + q.y * wsize.y, z)
                };
                place(&mut world, dom, map);
                finish_world(world, true, doc, opts)
            } else {
                // The domain to the left of the planar image, scaled to its height.
                let wsize = (whi - wlo).truncate().max(DVec2::splat(1e-9));
                let s = wsize.y / dsize.y;
                let x0 = wlo.x - 0.2 * wsize.x.max(wsize.y) - dsize.x * s;
                let map = |p: DVec3| {
                    let q = (p.truncate() - dlo) * s;
                    DVec3::new(x0 + q.x, wlo.y + q.y, 0.0)
                };
                place(&mut world, dom, map);
                finish_world(world, false, doc, opts)
            }
        }
    }
}

/// Grid cells and isolines per patch for a model of `patches` patches: [`SURFACE_GRID`] and
/// [`ISOLINES`] up to 8 patches, then fewer, so that the total stays near 8 · 32² cells.
fn tessellation_for(patches: usize) -> (usize, usize) {
    if patches <= 8 {
        return (SURFACE_GRID, ISOLINES);
    }
    let grid = ((8.0 * (SURFACE_GRID * SURFACE_GRID) as f64 / patches as f64).sqrt() as usize)
        .clamp(8, SURFACE_GRID);
    (grid, (ISOLINES / 2).max(1))
}

/// Exact evaluation of a two-parameter net on a grid, one de Casteljau contraction per row:
/// X(u, v) is the curve net `contract(0, u)` evaluated at v (or `contract(1, v)` at u), in
/// homogeneous form for rational nets. The last row and column are cached, so a grid (or an
/// isoparametric line) costs one contraction per line plus one curve evaluation per point
/// instead of a full surface evaluation per point — the high-degree composed FFD patches
/// (degree 27 for a tricubic lattice) stay cheap to draw.
/// The last contracted line: its parameter and the curve net left.
type LineCache = std::cell::RefCell<Option<(f64, blossom::tensor::TensorNet<Hom<DVec3>>)>>;

struct RowEval {
    net: blossom::tensor::TensorNet<Hom<DVec3>>,
    by_u: LineCache,
    by_v: LineCache,
}

impl RowEval {
    fn new(map: &TensorMap<DVec3>) -> RowEval {
        RowEval {
            net: map.homogeneous(),
            by_u: Default::default(),
            by_v: Default::default(),
        }
    }

    fn curve_at(&self, cache: &LineCache, dir: usize, key: f64, along: f64) -> Option<DVec3> {
        let mut c = cache.borrow_mut();
        if c.as_ref().is_none_or(|(k, _)| *k != key) {
            *c = Some((key, self.net.contract(dir, key).ok()?));
        }
        let h = c.as_ref()?.1.eval(&[along]).ok()?;
        (h.w != 0.0).then(|| h.project())
    }

    /// X(u, v); the origin where the net cannot be evaluated (a vanishing weight).
    fn eval(&self, u: f64, v: f64) -> DVec3 {
        if self.net.degree().len() != 2 {
            return DVec3::ZERO;
        }
        let hit_u = self.by_u.borrow().as_ref().is_some_and(|(k, _)| *k == u);
        let hit_v = self.by_v.borrow().as_ref().is_some_and(|(k, _)| *k == v);
        let p = if hit_u || !hit_v {
            if !hit_u {
                // A miss on both: prepare the column too, for isolines of constant v.
                let _ = self.curve_at(&self.by_v, 1, v, u);
            }
            self.curve_at(&self.by_u, 0, u, v)
        } else {
            self.curve_at(&self.by_v, 1, v, u)
        };
        p.unwrap_or(DVec3::ZERO)
    }
}

/// Moves the items of `from` through `map` and appends them to `to`.
fn place(to: &mut DisplayList, from: DisplayList, map: impl Fn(DVec3) -> DVec3) {
    use blossom_render::display_list::Item;
    for mut item in from.items {
        match &mut item {
            Item::Polyline { points, .. } => points.iter_mut().for_each(|p| *p = map(*p)),
            Item::Point { pos, .. } | Item::Label { pos, .. } => *pos = map(*pos),
            Item::Mesh { positions, .. } => positions.iter_mut().for_each(|p| *p = map(*p)),
        }
        to.items.push(item);
    }
}

fn finish_world(
    mut world: DisplayList,
    three_d: bool,
    doc: &Document,
    opts: &SceneOptions,
) -> DisplayList {
    if three_d {
        let (lo, hi) = world.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
        let cam = &doc.view.camera;
        let mut camera = Camera::fit(lo, hi, cam.yaw.to_degrees(), cam.pitch.to_degrees());
        if let Some(z) = opts.zoom {
            camera.eye = camera.target + (camera.eye - camera.target) / z;
        }
        world.view = View::Camera(camera);
    } else {
        world.fit_plane(0.05);
    }
    world
}

/// The control net of a Bézier triangle of degree n: the three families of lines parallel to
/// the edges, and the points.
fn triangle_net(l: &mut DisplayList, pts: &[DVec3], n: usize) {
    super::triangles::net_lines(l, pts, n, Color::GREY, 1.0);
    for p in pts {
        l.point(*p, 3.0, Color::BLUE);
    }
}

/// The lines of a K-parameter control lattice along each direction, and its points.
fn lattice_net(l: &mut DisplayList, pts: &[DVec3], degree: &[usize]) {
    let dims: Vec<usize> = degree.iter().map(|d| d + 1).collect();
    let total: usize = dims.iter().product();
    if total != pts.len() {
        return;
    }
    let strides: Vec<usize> = (0..dims.len())
        .map(|d| dims[d + 1..].iter().product())
        .collect();
    for d in 0..dims.len() {
        for start in 0..total {
            // Lines start where the index in direction d is 0.
            if !(start / strides[d]).is_multiple_of(dims[d]) {
                continue;
            }
            let line: Vec<DVec3> = (0..dims[d]).map(|i| pts[start + i * strides[d]]).collect();
            l.polyline(&line, 0.8, Color::GREY);
        }
    }
    for p in pts {
        l.point(*p, 2.5, Color::BLUE);
    }
}

/// The display list of the built-in default scene (`assets/default.json`).
pub fn default_display_list() -> DisplayList {
    display_list_from_document(&Document::default_scene(), &SceneOptions::default())
        .unwrap_or_else(|_| DisplayList::plane(DVec2::ZERO, DVec2::ONE))
}

#[cfg(test)]
mod tests {
    use super::*;
    use blossom_render::display_list::Item;

    #[test]
    fn default_scene_has_the_exact_composed_curve_of_degree_18() {
        let doc = Document::default_scene();
        let opts = SceneOptions {
            composed_nets: Some(true),
            ..Default::default()
        };
        let l = display_list_from_document(&doc, &opts).unwrap();
        assert!(matches!(l.view, View::Camera(_)));
        // The composed control polygon has (3+3)·3 + 1 = 19 points (dashed).
        let nets: Vec<usize> = l
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Polyline {
                    points,
                    dashed: true,
                    ..
                } => Some(points.len()),
                _ => None,
            })
            .collect();
        assert!(nets.contains(&19), "{nets:?}");
        // The composed curve runs from F(K(0)) to F(K(1)), evaluated independently here.
        let s = doc.surface_net(0).unwrap();
        let c = doc.curve_net(0).unwrap();
        let f = TensorMap::new(vec![3, 3], s.points.clone(), None).unwrap();
        let start = f.eval(&[c.points[0].x, c.points[0].y]).unwrap();
        let end = f.eval(&[c.points[3].x, c.points[3].y]).unwrap();
        let curve = l
            .items
            .iter()
            .find_map(|i| match i {
                Item::Polyline { points, width, .. } if *width == 2.5 && points[0].z > -0.1 => {
                    Some(points.clone())
                }
                _ => None,
            })
            .unwrap();
        assert!((curve[0] - start).length() < 1e-12);
        assert!((curve[curve.len() - 1] - end).length() < 1e-12);
        // Every drawn point lies on the surface: F(K(t)) for the matching t.
        let k = TensorMap::new(vec![3], c.points.clone(), None).unwrap();
        let n = curve.len() - 1;
        for (i, p) in curve.iter().enumerate() {
            let uv = k.eval(&[i as f64 / n as f64]).unwrap();
            let q = f.eval(&[uv.x, uv.y]).unwrap();
            assert!((*p - q).length() < 1e-12, "t = {i}/{n}");
        }
    }

    /// Curves on a B-spline surface are drawn in 3-D (Lasser §V, Theorem 6): every point of
    /// the drawn composed curves is F(K(t)), F evaluated here by de Boor on the surface net
    /// and K by de Casteljau / de Boor, and the knot-line crossings are marked.
    #[test]
    fn curves_on_a_bspline_surface_are_composed_in_3d() {
        use blossom::spline::{BSplineCurve, BSplineTensor};
        let scene =
            Scene::from_json(include_str!("../../../../assets/bspline-surface.json")).unwrap();
        let doc = &scene.document;
        let sn = doc.spline_surface(0).unwrap();
        let f = BSplineTensor::new(
            vec![sn.degree.0, sn.degree.1],
            vec![sn.knots.0.clone(), sn.knots.1.clone()],
            sn.points.clone(),
        )
        .unwrap();
        let l = display_list_from_document(doc, &SceneOptions::default()).unwrap();
        let curve_of = |rgb: [u8; 3]| {
            l.items
                .iter()
                .find_map(|i| match i {
                    Item::Polyline {
                        points,
                        width,
                        color,
                        ..
                    } if *width == 2.5
                        && [color.r, color.g, color.b] == rgb
                        && points[0].z > -0.1 =>
                    {
                        Some(points.clone())
                    }
                    _ => None,
                })
                .unwrap()
        };
        let bezier = doc.curve_net(0).unwrap();
        let k0 = TensorMap::new(vec![3], bezier.points.clone(), None).unwrap();
        let spline = doc.curve_net(1).unwrap();
        let (p, knots) = spline.spline.clone().unwrap();
        let k1 = BSplineCurve::new(p, knots, spline.points.clone()).unwrap();
        let kk: [&dyn Fn(f64) -> DVec2; 2] = [&|t| k0.eval(&[t]).unwrap(), &|t| k1.eval(t)];
        for (ci, k) in kk.iter().enumerate() {
            let c = doc.curves[ci].color.unwrap();
            let pts = curve_of(c);
            let n = pts.len() - 1;
            assert!(n >= 200, "{n} samples");
            for (i, q) in pts.iter().enumerate() {
                let uv = k(i as f64 / n as f64);
                let want = f.eval(&[uv.x, uv.y]).unwrap();
                assert!((*q - want).length() < 1e-12, "curve {ci}, t = {i}/{n}");
            }
        }
        // Knots of the composed splines: orange dots on the surface (z ≥ 0 here).
        let marks = l
            .items
            .iter()
            .filter(|i| {
                matches!(i, Item::Point { color, pos, .. } if *color == Color::ORANGE && pos.z > -0.1)
            })
            .count();
        assert!(marks >= 3, "{marks} breakpoints");
    }

    #[test]
    fn curves_on_triangles_are_composed_exactly() {
        // A cubic functional triangle and a quadratic domain curve: degree n·N = 6
        // (Lasser Remark 1); the drawn points equal the patch evaluated at K(t).
        let text = r#"{"version":1,"surfaces":[{"object":{"type":"triangle","degree":3,
            "domain":[[0,0],[1,0],[0.4,0.9]],
            "points":[0,0.1,0.3,0.2, 0.4,0.6,0.1, 0.2,0.5, 0.3]}}],
            "curves":[{"surface":0,"object":{"type":"tensor","degree":[2],
            "points":[[0.1,0.05],[0.5,0.8],[0.8,0.1]]}}]}"#;
        let doc = Document::from_json(text).unwrap();
        let opts = SceneOptions {
            view: SceneView::Surface,
            composed_nets: Some(true),
            ..Default::default()
        };
        let l = display_list_from_document(&doc, &opts).unwrap();
        let polys: Vec<&Vec<DVec3>> = l
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Polyline { points, width, .. } if *width == 2.5 => Some(points),
                _ => None,
            })
            .collect();
        assert_eq!(polys.len(), 1);
        let dashed = l
            .items
            .iter()
            .any(|i| matches!(i, Item::Polyline { points, dashed: true, .. } if points.len() == 7));
        assert!(
            dashed,
            "the composed control polygon has 3·2 + 1 = 7 points"
        );
        // Independent evaluation: the patch by the explicit Bernstein sum at K(t).
        let crate::format::ObjectJson::Triangle(t) = &doc.surfaces[0].object else {
            unreachable!()
        };
        let (map, domain, _) = triangle_map3("t", t).unwrap();
        let TriangleMap::Polynomial(patch) = &map else {
            unreachable!()
        };
        let k = curve_map(&doc.curve_net(0).unwrap()).unwrap();
        let pts = polys[0];
        let n = pts.len() - 1;
        for (i, p) in pts.iter().enumerate().step_by(7) {
            let uv = k.eval(&[i as f64 / n as f64]).unwrap();
            let q = patch.eval_sum(domain.barycentric(uv));
            assert!((*p - q).length() < 1e-12, "{p} vs {q}");
            assert!((p.truncate() - uv).length() < 1e-12);
        }
    }

    #[test]
    fn row_evaluation_equals_direct_evaluation() {
        // A rational biquartic net: the cached row/column contraction gives X(u, v) as
        // `TensorMap::eval` does, in any call order (rows, columns, scattered).
        let pts: Vec<DVec3> = (0..25)
            .map(|k| {
                let (i, j) = ((k / 5) as f64, (k % 5) as f64);
                DVec3::new(i, j, (i * 1.3 + j * 0.7).sin())
            })
            .collect();
        let w: Vec<f64> = (0..25).map(|k| 1.0 + 0.1 * (k % 7) as f64).collect();
        let map = TensorMap::new(vec![4, 4], pts, Some(w)).unwrap();
        let r = RowEval::new(&map);
        let params = [
            (0.0, 0.0),
            (0.0, 0.3),
            (0.0, 1.0),
            (0.4, 1.0),
            (0.7, 1.0),
            (0.7, 0.2),
        ];
        for (u, v) in params.iter().chain(params.iter().rev()) {
            let a = r.eval(*u, *v);
            let b = map.eval(&[*u, *v]).unwrap();
            assert!((a - b).length() < 1e-12, "({u}, {v}): {a} vs {b}");
        }
        assert_eq!(tessellation_for(8), (SURFACE_GRID, ISOLINES));
        assert_eq!(tessellation_for(32).0, 16);
    }

    #[test]
    fn render_options_of_a_scene_file_are_read_and_checked() {
        let base = r#"{"version":1,"title":"t","caption":"c","render":RENDER}"#;
        let ok = base.replace(
            "RENDER",
            r#"{"view":"domain","zoom":1.5,"shaded":false,"teaching":{"nets":true}}"#,
        );
        let s = Scene::from_json(&ok).unwrap();
        assert_eq!(s.options.view, SceneView::Domain);
        assert_eq!(s.options.zoom, Some(1.5));
        assert_eq!(s.options.shaded, Some(false));
        let pic = s.options.teaching.unwrap();
        assert!(pic.nets && pic.combination && !pic.de_casteljau);
        for (bad, field) in [
            (r#"{"view":"side"}"#, "render.view"),
            (r#"{"zoom":0}"#, "render.zoom"),
            (r#"{"shaded":1}"#, "render.shaded"),
            (r#"{"teaching":{"nets":"yes"}}"#, "render.teaching.nets"),
            (r#"[1]"#, "render"),
        ] {
            let e = Scene::from_json(&base.replace("RENDER", bad)).unwrap_err();
            assert!(e.0.contains(field), "{bad}: {e}");
        }
    }

    #[test]
    fn domain_view_is_planar_and_errors_name_the_object() {
        let doc = Document::default_scene();
        let l = display_list_from_document(
            &doc,
            &SceneOptions {
                view: SceneView::Domain,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(matches!(l.view, View::Plane { .. }));
        // A valid document whose composed degree (1+1)·600 exceeds blossom's limit.
        let pts: Vec<String> = (0..=600)
            .map(|i| format!("[{},0.5]", i as f64 / 600.0))
            .collect();
        let bad = format!(
            r#"{{"version":1,"surfaces":[{{"object":{{"type":"tensor","degree":[1,1],
            "points":[[0,0,0],[1,0,0],[0,1,0],[1,1,0]]}}}}],
            "curves":[{{"surface":0,"object":{{"type":"tensor","degree":[600],
            "points":[{}]}}}}]}}"#,
            pts.join(",")
        );
        let scene = Scene::from_json(&bad).unwrap();
        let e = scene.display_list(&SceneOptions::default()).unwrap_err();
        assert!(e.0.contains("curves[0]"), "{e}");
    }
}
