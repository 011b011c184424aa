//! Triangulations in the document: the triangles workspace's data (Farin 1980).
//!
//! A triangulation is a set of points in the plane with triangles. On it the document may
//! carry:
//!
//! * **Bézier patches** of one degree n (`degree`), one functional patch per triangle
//!   (Farin's ordinates are heights over the plane, §II). The ordinates are stored **per
//!   triangle** (`ordinates[t]`, the fixed order of docs/FORMATS.md §3.2 over the triangle's vertices
//!   as listed in `triangles[t]`), so the file does not depend on any global numbering and can
//!   hold patches that do not join smoothly (the editor shows the order attained per edge).
//!   `smoothness` is the r of the space S_n^r the editor keeps them in while dragging
//!   (`SplineSpace::projector`, Theorem 5's conditions). Without `ordinates` the patches are
//!   the piecewise linear interpolant of `values` raised to degree n (zero without values).
//! * **Clough–Tocher** settings (`clough_tocher`, §IV, Figs. 9 and 11): the C¹ or C² scheme,
//!   the edge rule, a test function (`source`, as in `blossom clough-tocher`) or the vertex
//!   `values` with optional `gradients` (scattered data; `reference` names the test function
//!   the error is measured against); which triangle's construction is shown and up to which
//!   step.
//! * **Domain curves** (`curves`): Bézier curves in the plane of the triangulation; over the
//!   patches each piece between triangle edges composes to an exact Bézier curve of degree
//!   n·N (Lasser 1991, Remark 1).
//! * **Display** settings (`display`): net, surface, free/determined colouring, continuity
//!   badges, the edge whose Theorem 5 rows are highlighted, shading.
//!
//! ```json
//! {"name": "two cubics", "points": [[0,0],[1,0],[0,1],[1,1]],
//!  "triangles": [[0,1,2],[1,3,2]], "degree": 3, "smoothness": 1,
//!  "ordinates": [[0,0,0,0, 0,0.2,0, 0,0, 0], [...]],
//!  "clough_tocher": {"scheme": "c1", "edge": "data", "source": "franke", "split": 0, "step": 2},
//!  "curves": [{"object": {"type": "tensor", "degree": [2], "points": [[0.1,0.1],[0.9,0.2],[0.5,0.8]]}}],
//!  "display": {"join": [1, 2], "shading": "zebra"}}
//! ```
//!
//! An empty `triangles` list with `degree` or `clough_tocher` means the Delaunay
//! triangulation of the points. Every field but `points` may be omitted, so files written
//! before these fields existed still load. [`SceneTriangulation::validate`] names the field of
//! every problem, e.g. `triangulations[0].ordinates[3]`.

use crate::document::{DocumentError, Rgb, SurfaceShading, err};
use crate::format::{Num, ObjectJson, nums_f64, rows_f64};
use blossom::glam::DVec2;
use blossom::triangle::clough_tocher::c1::EdgeRule;
use blossom::triangle::interpolate::LatticeInterpolator;
use blossom::triangle::mesh::{self, delaunay_triangles};
use blossom::triangle::scattered::Source;
use blossom::triangle::{TrianglePatch, multi_indices, ordinate_count};
use serde::{Deserialize, Serialize};

/// The largest patch degree the triangles workspace accepts.
pub const MAX_PATCH_DEGREE: usize = 20;

/// A planar triangulation with optional data, patches, Clough–Tocher settings and curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneTriangulation {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The vertices `[x, y]` (exact strings such as `"5/2"` stay exact: the dimension panel
    /// computes with them exactly, which matters for Morgan–Scott).
    pub points: Vec<Vec<Num>>,
    /// Triangles as vertex index triples (empty with patches or Clough–Tocher: Delaunay).
    #[serde(default)]
    pub triangles: Vec<[usize; 3]>,
    /// Data values at the vertices (scattered data; the heights of the linear interpolant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Num>>,
    /// The degree n of the Bézier patches; `None`: no patches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degree: Option<usize>,
    /// The smoothness r of the spline space S_n^r kept while editing (0 ≤ r ≤ n).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub smoothness: usize,
    /// Per triangle, its `ordinate_count(n)` ordinates in the order of docs/FORMATS.md §3.2 over
    /// (P_a, P_b, P_c) = `triangles[t]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ordinates: Option<Vec<Vec<Num>>>,
    /// Clough–Tocher interpolation over this triangulation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clough_tocher: Option<CloughTocherSettings>,
    /// Domain curves in the plane of the triangulation.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<MeshCurve>,
    /// What is drawn.
    #[serde(default, skip_serializing_if = "TriangleDisplay::is_default")]
    pub display: TriangleDisplay,
    /// Surface colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgb>,
}

fn is_zero(x: &usize) -> bool {
    *x == 0
}

/// The Clough–Tocher scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CtScheme {
    /// C¹ cubic on the split (Fig. 9).
    #[default]
    C1,
    /// C² sextic on the split (Fig. 11, reconstructed).
    C2,
}

/// How the C² scheme joins neighbouring triangles (as `"c2_joins"` in `blossom clough-tocher`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CtJoins {
    /// C², except C¹ across the edges where C² would amplify the data's disagreement
    /// (docs/MATH.md §6.3, the guard).
    #[default]
    Guarded,
    /// C² across every edge.
    Strict,
}

impl CtJoins {
    /// The core's policy.
    pub fn joins(self) -> blossom::triangle::clough_tocher::C2Joins {
        match self {
            CtJoins::Guarded => blossom::triangle::clough_tocher::C2Joins::Guarded,
            CtJoins::Strict => blossom::triangle::clough_tocher::C2Joins::Strict,
        }
    }
}

/// The C¹ edge rule (names as in `blossom clough-tocher`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CtEdgeRule {
    /// The gradient at each edge midpoint from the test function (cubic precision).
    Data,
    /// The normal derivative linear along each edge.
    NormalLinear,
    /// The centroid-to-centroid derivative linear along each edge (affine invariant).
    CentroidLinear,
}

impl CtEdgeRule {
    /// The core library's rule.
    pub fn rule(self) -> EdgeRule {
        match self {
            CtEdgeRule::Data => EdgeRule::Data,
            CtEdgeRule::NormalLinear => EdgeRule::NormalLinear,
            CtEdgeRule::CentroidLinear => EdgeRule::CentroidLinear,
        }
    }
}

/// Clough–Tocher settings of a triangulation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CloughTocherSettings {
    /// C¹ or C².
    #[serde(default)]
    pub scheme: CtScheme,
    /// The C¹ edge rule; default `data` with a `source`, else `centroid-linear`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<CtEdgeRule>,
    /// A test function giving every datum exactly: `"franke"` or `{"terms": [[c, i, j], ...]}`
    /// (Σ c·xⁱ·yʲ), as in `blossom clough-tocher`. Without it the vertex `values` are used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<serde_json::Value>,
    /// The test function the error is measured against when the data are the vertex
    /// `values` (scattered data); absent: the `source`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<serde_json::Value>,
    /// Vertex gradients `[gx, gy]` (the editor's handles); estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gradients: Option<Vec<Vec<Num>>>,
    /// The triangle whose split and construction are shown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub split: Option<usize>,
    /// How many construction steps are shown (1 = the first of Fig. 9/11; absent: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<usize>,
    /// How the C² scheme joins neighbours; absent: guarded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c2_joins: Option<CtJoins>,
}

impl CloughTocherSettings {
    /// The number of construction steps of the scheme (Fig. 9: •, ■, o, x; Fig. 11: six).
    pub fn step_count(&self) -> usize {
        match self.scheme {
            CtScheme::C1 => 4,
            CtScheme::C2 => 6,
        }
    }

    /// The edge rule in effect.
    pub fn edge_rule(&self) -> CtEdgeRule {
        self.edge.unwrap_or(if self.source.is_some() {
            CtEdgeRule::Data
        } else {
            CtEdgeRule::CentroidLinear
        })
    }

    /// The given vertex gradients in `f64` (`None` when they are estimated, or when an entry
    /// is not a finite pair: validated documents have none).
    pub fn gradients_f64(&self) -> Option<Vec<DVec2>> {
        super::objects::points2("gradients", self.gradients.as_ref()?).ok()
    }

    /// The test function, if any.
    pub fn test_function(&self) -> Result<Option<Source>, DocumentError> {
        self.source
            .as_ref()
            .map(|v| crate::format::parse_source(v).map_err(|e| err(e.to_string())))
            .transpose()
    }

    /// The function the error is measured against: `reference`, else `source`.
    pub fn error_reference(&self) -> Result<Option<Source>, DocumentError> {
        match &self.reference {
            Some(v) => crate::format::parse_source(v)
                .map(Some)
                .map_err(|e| err(e.to_string())),
            None => self.test_function(),
        }
    }
}

/// A domain curve over a triangulation: a one-parameter Bézier `tensor` with 2-D points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshCurve {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The curve in the plane of the triangulation.
    pub object: ObjectJson,
    /// Colour of the curve and its composed image.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgb>,
}

/// What the triangles workspace and `blossom render` draw for a triangulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TriangleDisplay {
    /// The 3-D control nets of the patches.
    pub net: bool,
    /// The shaded patch surfaces.
    pub surface: bool,
    /// Colour ordinates of a minimal determining set (free) apart from determined ones.
    pub free: bool,
    /// Per-edge continuity badges (the order attained, from the checker).
    pub badges: bool,
    /// The edge (vertex pair) whose Theorem 5 rows k ≤ r are highlighted on both sides.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub join: Option<[usize; 2]>,
    /// Surface shading.
    pub shading: SurfaceShading,
}

impl Default for TriangleDisplay {
    fn default() -> Self {
        TriangleDisplay {
            net: true,
            surface: true,
            free: true,
            badges: true,
            join: None,
            shading: SurfaceShading::Lambert,
        }
    }
}

impl TriangleDisplay {
    fn is_default(&self) -> bool {
        *self == TriangleDisplay::default()
    }
}

impl SceneTriangulation {
    /// A triangulation of `points` (no triangles, no patches).
    pub fn from_points(points: &[DVec2]) -> Self {
        SceneTriangulation {
            name: String::new(),
            points: points
                .iter()
                .map(|p| vec![Num::Float(p.x), Num::Float(p.y)])
                .collect(),
            triangles: Vec::new(),
            values: None,
            degree: None,
            smoothness: 0,
            ordinates: None,
            clough_tocher: None,
            curves: Vec::new(),
            display: TriangleDisplay::default(),
            color: None,
        }
    }

    /// The vertices in `f64` (a point that is not a finite pair becomes the origin; validated
    /// documents have none).
    pub fn vertices(&self) -> Vec<DVec2> {
        self.points
            .iter()
            .map(|p| match p.as_slice() {
                [x, y] => DVec2::new(x.to_f64(), y.to_f64()),
                _ => DVec2::ZERO,
            })
            .collect()
    }

    /// Whether the triangulation carries patches or an interpolant (then it must be a valid
    /// mesh, and an empty triangle list means Delaunay).
    pub fn needs_mesh(&self) -> bool {
        self.degree.is_some() || self.clough_tocher.is_some()
    }

    /// The triangles in use: the given ones, or the Delaunay triangulation when none are given
    /// and [`SceneTriangulation::needs_mesh`].
    pub fn effective_triangles(&self) -> Result<Vec<[usize; 3]>, DocumentError> {
        if self.triangles.is_empty() && self.needs_mesh() {
            delaunay_triangles(&self.vertices()).map_err(|e| err(format!("Delaunay: {e}")))
        } else {
            Ok(self.triangles.clone())
        }
    }

    /// The validated core mesh (f64 coordinates).
    pub fn mesh(&self) -> Result<mesh::Triangulation, DocumentError> {
        let tris = self.effective_triangles()?;
        mesh::Triangulation::new(self.vertices(), tris).map_err(|e| err(e.to_string()))
    }

    /// The mesh with every coordinate taken exactly (a JSON float is the rational it denotes,
    /// a string such as `"5/2"` the rational it spells), for the exact dimension.
    pub fn exact_mesh(&self) -> Result<mesh::Triangulation, DocumentError> {
        let mut pts = Vec::with_capacity(self.points.len());
        for (i, p) in self.points.iter().enumerate() {
            match p.as_slice() {
                [x, y] => match (x.to_rational(), y.to_rational()) {
                    (Some(x), Some(y)) => pts.push([x, y]),
                    _ => return Err(err(format!("points[{i}] is not finite"))),
                },
                _ => return Err(err(format!("points[{i}] needs 2 coordinates"))),
            }
        }
        mesh::Triangulation::new_exact(pts, self.effective_triangles()?)
            .map_err(|e| err(e.to_string()))
    }

    /// The vertex values in `f64`, if given.
    pub fn values_f64(&self) -> Option<Vec<f64>> {
        self.values
            .as_ref()
            .and_then(|v| nums_f64("values", v).ok())
    }

    /// Per triangle of `tris`, its ordinates in `f64`: the stored ones, else the piecewise
    /// linear interpolant of `values` raised to degree n (zero without values). `None`
    /// without a degree.
    pub fn ordinates_f64(&self, tris: &[[usize; 3]]) -> Option<Vec<Vec<f64>>> {
        let n = self.degree?;
        if let Some(o) = &self.ordinates
            && o.len() == tris.len()
        {
            return o
                .iter()
                .map(|row| nums_f64("ordinates", row).ok())
                .collect();
        }
        let values = self.values_f64();
        Some(
            tris.iter()
                .map(|tri| match &values {
                    // Linear precision: the ordinate at (i·Pa + j·Pb + k·Pc)/n of the raised
                    // linear patch is (i·fa + j·fb + k·fc)/n.
                    Some(v) => multi_indices(n)
                        .into_iter()
                        .map(|[i, j, k]| {
                            let f = |m: usize| v.get(tri[m]).copied().unwrap_or(0.0);
                            (i as f64 * f(0) + j as f64 * f(1) + k as f64 * f(2)) / n as f64
                        })
                        .collect(),
                    None => vec![0.0; ordinate_count(n)],
                })
                .collect(),
        )
    }

    /// The patches (with domains) over `mesh` (whose triangles are the effective ones).
    pub fn patches(
        &self,
        mesh: &mesh::Triangulation,
    ) -> Result<Option<Vec<TrianglePatch<f64>>>, DocumentError> {
        let Some(n) = self.degree else {
            return Ok(None);
        };
        let Some(ords) = self.ordinates_f64(mesh.triangles()) else {
            return Ok(None);
        };
        ords.into_iter()
            .enumerate()
            .map(|(t, o)| {
                let d = mesh
                    .domain(t)
                    .map_err(|e| err(format!("triangles[{t}]: {e}")))?;
                TrianglePatch::with_domain(n, o, d).map_err(|e| err(format!("ordinates[{t}]: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// Refits the patches onto this triangulation's (changed) vertices or triangles from the
    /// piecewise surface of `old`: each new triangle's ordinates interpolate the old
    /// surface at the new triangle's domain points (i·P1 + j·P2 + k·P3)/n
    /// ([`LatticeInterpolator`]); a domain point outside the old mesh takes the linear
    /// interpolant of this triangulation's vertex `values` instead (the behaviour before the
    /// refit). A surface that is one polynomial of degree ≤ n inside the old mesh is thus kept
    /// exactly wherever the new triangles lie inside it. The result is not projected onto C^r
    /// (the editor does that next, with the least-change projector). Returns whether it
    /// refitted: not without patches in both, nor when the degrees differ.
    pub fn refit_from(&mut self, old: &SceneTriangulation) -> Result<bool, DocumentError> {
        let (Some(n), Some(on)) = (self.degree, old.degree) else {
            return Ok(false);
        };
        if n != on {
            return Ok(false);
        }
        let old_mesh = old.mesh()?;
        let Some(old_patches) = old.patches(&old_mesh)? else {
            return Ok(false);
        };
        let mesh = self.mesh()?;
        let heights = self.values_f64();
        let it = LatticeInterpolator::new(n).map_err(|e| err(format!("refit: {e}")))?;
        let lattice = it.points();
        let pts = mesh.points();
        let mut ords = Vec::with_capacity(mesh.triangles().len());
        for tri in mesh.triangles() {
            let p = tri.map(|v| pts[v]);
            let h = tri.map(|v| {
                heights
                    .as_ref()
                    .and_then(|h| h.get(v).copied())
                    .unwrap_or(0.0)
            });
            let vals: Vec<f64> = lattice
                .iter()
                .map(|u| {
                    let q = p[0] * u.x + p[1] * u.y + p[2] * u.z;
                    match old_mesh.locate(q) {
                        Some((t, b)) => old_patches[t].eval(b),
                        None => h[0] * u.x + h[1] * u.y + h[2] * u.z,
                    }
                })
                .collect();
            let patch = it.patch(&vals).map_err(|e| err(format!("refit: {e}")))?;
            ords.push(patch.into_points());
        }
        self.set_ordinates(&ords);
        Ok(true)
    }

    /// Stores per-triangle ordinates (as binary floats).
    pub fn set_ordinates(&mut self, ords: &[Vec<f64>]) {
        self.ordinates = Some(
            ords.iter()
                .map(|r| r.iter().map(|&x| Num::Float(x)).collect())
                .collect(),
        );
    }

    /// Checks every field; `what` is this triangulation's path (`triangulations[i]`), and every
    /// message names the offending field.
    pub fn validate(&self, what: &str) -> Result<(), DocumentError> {
        self.check_vertices(what)?;
        self.check_degree(what)?;
        // A mesh carrying patches or an interpolant must be a valid triangulation.
        let mut ntri = self.triangles.len();
        if self.needs_mesh() {
            let mesh = self
                .mesh()
                .map_err(|e| err(format!("{what}.triangles: {e}")))?;
            ntri = mesh.triangles().len();
        }
        self.check_ordinates(what, ntri)?;
        self.check_clough_tocher(what, ntri)?;
        self.check_curves(what)?;
        let np = self.points.len();
        if let Some([a, b]) = self.display.join
            && (a >= np || b >= np)
        {
            return Err(err(format!(
                "{what}.display.join = [{a}, {b}], but there are {np} points"
            )));
        }
        Ok(())
    }

    /// The points (2-D, finite), the triangles' vertex indices and the values (one per point).
    fn check_vertices(&self, what: &str) -> Result<(), DocumentError> {
        rows_f64(&format!("{what}.points"), &self.points, Some(2))?;
        let np = self.points.len();
        for (k, tri) in self.triangles.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&a| a >= np) {
                return Err(err(format!(
                    "{what}.triangles[{k}] uses vertex {bad}, but there are {np} points"
                )));
            }
        }
        if let Some(v) = &self.values {
            if v.len() != np {
                return Err(err(format!(
                    "{what}.values has {} entries for {np} points",
                    v.len()
                )));
            }
            nums_f64(&format!("{what}.values"), v)?;
        }
        Ok(())
    }

    /// The degree (1 to the limit) with the smoothness r ≤ n; ordinates and r > 0 need one.
    fn check_degree(&self, what: &str) -> Result<(), DocumentError> {
        match self.degree {
            None => {
                if self.smoothness > 0 {
                    return Err(err(format!(
                        "{what}.smoothness = {} needs a `degree` (the patches' degree n)",
                        self.smoothness
                    )));
                }
                if self.ordinates.is_some() {
                    return Err(err(format!(
                        "{what}.ordinates needs a `degree` (the patches' degree n)"
                    )));
                }
            }
            Some(n) => {
                if n == 0 || n > MAX_PATCH_DEGREE {
                    return Err(err(format!(
                        "{what}.degree = {n}: the patch degree must be 1 to {MAX_PATCH_DEGREE}"
                    )));
                }
                if self.smoothness > n {
                    return Err(err(format!(
                        "{what}.smoothness = {} exceeds the degree {n} (C^r needs r ≤ n)",
                        self.smoothness
                    )));
                }
            }
        }
        Ok(())
    }

    /// One row of (n+1)(n+2)/2 finite ordinates per triangle (`ntri` of them).
    fn check_ordinates(&self, what: &str, ntri: usize) -> Result<(), DocumentError> {
        if let (Some(n), Some(o)) = (self.degree, &self.ordinates) {
            if o.len() != ntri {
                return Err(err(format!(
                    "{what}.ordinates has {} rows for {ntri} triangles (one per triangle)",
                    o.len()
                )));
            }
            let count = ordinate_count(n);
            for (t, row) in o.iter().enumerate() {
                if row.len() != count {
                    return Err(err(format!(
                        "{what}.ordinates[{t}] has {} ordinates, a degree-{n} triangle needs \
                         {count}",
                        row.len()
                    )));
                }
                nums_f64(&format!("{what}.ordinates[{t}]"), row)?;
            }
        }
        Ok(())
    }

    /// The Clough–Tocher settings: data to interpolate, the edge rule, given gradients, and
    /// the split triangle and step of the construction shown.
    fn check_clough_tocher(&self, what: &str, ntri: usize) -> Result<(), DocumentError> {
        let np = self.points.len();
        if let Some(ct) = &self.clough_tocher {
            let cw = format!("{what}.clough_tocher");
            let source = ct.test_function().map_err(|e| err(format!("{cw}.{e}")))?;
            ct.error_reference()
                .map_err(|e| err(format!("{cw}.reference: {e}")))?;
            if source.is_none() && self.values.is_none() {
                return Err(err(format!(
                    "{cw} needs the vertex `values` or a `source` test function"
                )));
            }
            if source.is_none() && ct.edge == Some(CtEdgeRule::Data) {
                return Err(err(format!(
                    "{cw}.edge = \"data\" takes the edge gradients from a `source`; without one \
                     use \"normal-linear\" or \"centroid-linear\""
                )));
            }
            if let Some(g) = &ct.gradients {
                if g.len() != np {
                    return Err(err(format!(
                        "{cw}.gradients has {} entries for {np} points",
                        g.len()
                    )));
                }
                rows_f64(&format!("{cw}.gradients"), g, Some(2))?;
            }
            if let Some(s) = ct.split
                && s >= ntri
            {
                return Err(err(format!(
                    "{cw}.split = {s}, but there are {ntri} triangles"
                )));
            }
            if let Some(s) = ct.step
                && (s == 0 || s > ct.step_count())
            {
                return Err(err(format!(
                    "{cw}.step = {s}: the {} construction has steps 1 to {}",
                    match ct.scheme {
                        CtScheme::C1 => "C¹ (Fig. 9)",
                        CtScheme::C2 => "C² (Fig. 11)",
                    },
                    ct.step_count()
                )));
            }
        }
        Ok(())
    }

    /// The curves composed onto the patches: one-parameter polynomial Bézier curves in the
    /// plane.
    fn check_curves(&self, what: &str) -> Result<(), DocumentError> {
        for (c, curve) in self.curves.iter().enumerate() {
            let cw = format!("{what}.curves[{c}].object");
            match &curve.object {
                ObjectJson::Tensor(t) => {
                    if t.degree.len() != 1 {
                        return Err(err(format!(
                            "{cw}: a domain curve has one parameter, this tensor has {}",
                            t.degree.len()
                        )));
                    }
                    if t.points.len() != t.degree[0] + 1 {
                        return Err(err(format!(
                            "{cw}.points has {} points, degree {} needs {}",
                            t.points.len(),
                            t.degree[0],
                            t.degree[0] + 1
                        )));
                    }
                    rows_f64(&format!("{cw}.points"), &t.points, Some(2))?;
                    if t.weights.is_some() {
                        return Err(err(format!(
                            "{cw}.weights: curves over a triangulation are polynomial"
                        )));
                    }
                }
                _ => {
                    return Err(err(format!(
                        "{cw}: a curve over a triangulation is a one-parameter Bézier `tensor`"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The control points of curve `c` (a validated document).
    pub fn curve_points(&self, c: usize) -> Option<Vec<DVec2>> {
        let ObjectJson::Tensor(t) = &self.curves.get(c)?.object else {
            return None;
        };
        super::objects::points2("points", &t.points).ok()
    }
}

#[cfg(test)]
mod tests {
    use crate::document::Document;

    /// Two cubic triangles over the unit square's diagonal, every new field used.
    pub(crate) const FULL: &str = r#"{"version": 1, "triangulations": [{
        "name": "two cubics",
        "points": [[0,0],[1,0],[0,1],[1,1]],
        "triangles": [[0,1,2],[1,3,2]],
        "values": [0, 0.5, "1/3", 1],
        "degree": 3, "smoothness": 1,
        "ordinates": [[0,0,0,0, 0,0.2,0, 0,0, 0], [0,0,0,0, 0,0.1,0, 0,0, "1/7"]],
        "clough_tocher": {"scheme": "c1", "source": "franke", "split": 1, "step": 2},
        "curves": [{"name": "k", "color": [200, 40, 90],
                    "object": {"type": "tensor", "degree": [2],
                               "points": [[0.1,0.1],[0.9,0.2],[0.5,0.8]]}}],
        "display": {"join": [1, 2], "shading": "zebra", "badges": false}
    }]}"#;

    fn bad(edit: impl Fn(&mut serde_json::Value)) -> String {
        let mut v: serde_json::Value = serde_json::from_str(FULL).unwrap();
        edit(&mut v["triangulations"][0]);
        Document::from_json(&v.to_string()).unwrap_err().to_string()
    }

    #[test]
    fn full_triangulation_round_trips_exactly() {
        let d = Document::from_json(FULL).unwrap();
        let t = &d.triangulations[0];
        assert_eq!(t.degree, Some(3));
        assert_eq!(t.smoothness, 1);
        assert_eq!(t.display.join, Some([1, 2]));
        assert!(!t.display.badges && t.display.net);
        let again = Document::from_json(&d.to_json()).unwrap();
        assert_eq!(again, d);
        // Exact strings stay exact.
        assert!(d.to_json().contains("\"1/7\"") && d.to_json().contains("\"1/3\""));
        // Per-triangle ordinates in f64, as stored.
        let o = t.ordinates_f64(&t.triangles).unwrap();
        assert_eq!(o[1][9], 1.0 / 7.0);
        assert_eq!(o[0][5], 0.2);
    }

    #[test]
    fn old_files_load_and_stay_small() {
        // A triangulation in the oldest form: points, triangles, values only.
        let old = r#"{"version":1,"triangulations":[{"points":[[0,0],[1,0],[0,1]],
            "triangles":[[0,1,2]],"values":[1,2,3]}]}"#;
        let d = Document::from_json(old).unwrap();
        let t = &d.triangulations[0];
        assert_eq!((t.degree, t.smoothness), (None, 0));
        assert!(t.clough_tocher.is_none() && t.curves.is_empty());
        let json = serde_json::to_string(t).unwrap();
        for field in [
            "degree",
            "smoothness",
            "ordinates",
            "clough_tocher",
            "curves",
            "display",
        ] {
            assert!(
                !json.contains(field),
                "{field} written for an old file: {json}"
            );
        }
        // Without stored ordinates a degree gives the raised linear interpolant: the
        // ordinate at (i·P1 + j·P2 + k·P3)/n is (i·f1 + j·f2 + k·f3)/n.
        let mut t = t.clone();
        t.degree = Some(2);
        let o = t.ordinates_f64(&t.triangles).unwrap();
        assert_eq!(o[0], vec![1.0, 1.5, 2.0, 2.0, 2.5, 3.0]);
    }

    #[test]
    fn validation_names_the_field() {
        let cases: Vec<(String, &str)> = vec![
            (
                bad(|t| t["ordinates"][1] = serde_json::json!([0, 1, 2])),
                "triangulations[0].ordinates[1] has 3 ordinates, a degree-3 triangle needs 10",
            ),
            (
                bad(|t| t["ordinates"] = serde_json::json!([[0, 0, 0, 0, 0, 0, 0, 0, 0, 0]])),
                "triangulations[0].ordinates has 1 rows for 2 triangles",
            ),
            (
                bad(|t| t["ordinates"][0][3] = serde_json::json!("x")),
                "\"x\" is not a number",
            ),
            (
                bad(|t| t["smoothness"] = serde_json::json!(4)),
                "triangulations[0].smoothness = 4 exceeds the degree 3",
            ),
            (
                bad(|t| t["degree"] = serde_json::json!(0)),
                "triangulations[0].degree = 0",
            ),
            (
                bad(|t| t["degree"] = serde_json::Value::Null),
                "triangulations[0].smoothness = 1 needs a `degree`",
            ),
            (
                bad(|t| t["clough_tocher"]["split"] = serde_json::json!(2)),
                "triangulations[0].clough_tocher.split = 2, but there are 2 triangles",
            ),
            (
                bad(|t| t["clough_tocher"]["step"] = serde_json::json!(5)),
                "triangulations[0].clough_tocher.step = 5",
            ),
            (
                bad(|t| t["clough_tocher"]["source"] = serde_json::json!("sin")),
                "triangulations[0].clough_tocher.source must be \"franke\"",
            ),
            (
                bad(|t| {
                    t["clough_tocher"]["source"] = serde_json::Value::Null;
                    t["clough_tocher"]["edge"] = serde_json::json!("data");
                }),
                "triangulations[0].clough_tocher.edge = \"data\"",
            ),
            (
                bad(|t| t["clough_tocher"]["gradients"] = serde_json::json!([[0, 0]])),
                "triangulations[0].clough_tocher.gradients has 1 entries for 4 points",
            ),
            (
                bad(|t| t["curves"][0]["object"]["weights"] = serde_json::json!([1, 2, 1])),
                "triangulations[0].curves[0].object.weights",
            ),
            (
                bad(|t| t["curves"][0]["object"]["degree"] = serde_json::json!([3])),
                "triangulations[0].curves[0].object.points has 3 points, degree 3 needs 4",
            ),
            (
                bad(|t| t["display"]["join"] = serde_json::json!([1, 9])),
                "triangulations[0].display.join = [1, 9]",
            ),
            (
                // Overlapping triangles cannot carry patches.
                bad(|t| t["triangles"] = serde_json::json!([[0, 1, 2], [0, 1, 3]])),
                "triangulations[0].triangles: ",
            ),
            (
                bad(|t| t["points"][2] = serde_json::json!([0])),
                "triangulations[0].points[2] has 1 coordinates",
            ),
        ];
        for (msg, want) in cases {
            assert!(msg.contains(want), "expected «{want}» in «{msg}»");
        }
    }

    #[test]
    fn empty_triangles_with_patches_mean_delaunay() {
        let text = r#"{"version":1,"triangulations":[{"points":[[0,0],[2,0],[0,2],[2,2],[1,1.2]],
            "degree": 2}]}"#;
        let d = Document::from_json(text).unwrap();
        let t = &d.triangulations[0];
        assert_eq!(t.effective_triangles().unwrap().len(), 4);
        assert_eq!(t.mesh().unwrap().triangles().len(), 4);
        // A bare point set keeps no triangles.
        let mut bare = t.clone();
        bare.degree = None;
        assert!(bare.effective_triangles().unwrap().is_empty());
    }
}
