//! The editor's document: everything the user built, as versioned JSON (the scene format).
//!
//! A document is what the editor saves and opens, what autosave writes for recovery, and what
//! `blossom render SCENE` draws headlessly. The geometric objects inside it are the fixed
//! formats of docs/FORMATS.md §4 ([`ObjectJson`]: `tensor`, `bspline`, `triangle`), so a surface can
//! be pasted from a `blossom compose` input and back. Numbers keep their exactness: a string
//! such as `"1/3"` in a file stays exact until the user drags that point.
//!
//! ```json
//! {
//!   "version": 1,
//!   "title": "Bicubic surface with a cubic domain curve",
//!   "surfaces": [
//!     {"name": "surface", "object": {"type": "tensor", "degree": [3, 3], "points": [[x,y,z], ...]}}
//!   ],
//!   "curves": [
//!     {"name": "curve 1", "surface": 0, "color": [220, 80, 120],
//!      "object": {"type": "tensor", "degree": [3], "points": [[u,v], ...]}}
//!   ],
//!   "volumes": [],
//!   "triangulations": [],
//!   "view": {"workspace": "composition", "show_nets": true, ...}
//! }
//! ```
//!
//! * `surfaces`: two-parameter outer maps (`tensor` or `bspline` with 2 or 3 coordinates per
//!   point; a 2-D surface is Lasser's "2D solid") or Bézier triangles.
//! * `curves`: domain curves, each drawn in the parameter domain of the surface with index
//!   `surface` (the unit square for a tensor net, the knot range for a B-spline, the domain
//!   triangle for a triangle): a one-parameter `tensor` (Bézier curve, with `weights` when
//!   rational) or `bspline` with 2-D points.
//! * `volumes`: free-form deformation: a three-parameter `lattice` (`tensor` with 3-D points)
//!   and the `embedded` surfaces, given in the lattice's parameter cube \[0,1\]³.
//! * `triangulations`: planar point sets with triangles, optional values, Bézier patches of
//!   degree n kept in S_n^r, Clough–Tocher settings and curves: the triangles workspace
//!   ([`triangulation`] documents the fields).
//! * `view`: the workspace shown, display toggles and the 3-D camera.
//!
//! Every field except `version` may be omitted (empty lists, default view); unknown fields are
//! ignored. A file whose `version` is newer than [`DOCUMENT_VERSION`] is refused with a message
//! saying so, rather than half-read. [`Document::save`] writes a temporary file beside the
//! target and renames it over the target, so a crash never leaves a truncated document.

use crate::format::{BsplineJson, FormatError, Num, ObjectJson, TensorJson, nums_f64, rows_f64};
use blossom::glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

pub mod compose;
pub mod ffd;
pub mod objects;
pub mod triangulation;
pub use triangulation::{
    CloughTocherSettings, CtEdgeRule, CtJoins, CtScheme, MeshCurve, SceneTriangulation,
    TriangleDisplay,
};

/// The document format version this build writes (and the newest it reads).
pub const DOCUMENT_VERSION: u32 = 1;

/// The built-in example scene (`assets/default.json`): a bicubic surface with one cubic domain
/// curve, whose composed curve has degree (3+3)·3 = 18.
pub const DEFAULT_SCENE: &str = include_str!("../../../assets/default.json");

/// An error loading, validating or saving a document; the message names the problem.
#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    /// The text is not a valid document; the message names the field.
    #[error("{0}")]
    Format(#[from] FormatError),
    /// The file was written by a newer Blossom.
    #[error(
        "this document has format version {found}, but this build of Blossom reads versions up \
         to {DOCUMENT_VERSION}; open it with a newer Blossom"
    )]
    TooNew {
        /// The version in the file.
        found: u64,
    },
    /// Reading or writing a file failed.
    #[error("{action} {path}: {source}")]
    Io {
        /// "cannot read", "cannot write", ...
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

fn err(msg: impl Into<String>) -> DocumentError {
    DocumentError::Format(FormatError(msg.into()))
}

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// The whole editor document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Document {
    /// The format version ([`DOCUMENT_VERSION`] when written by this build).
    pub version: u32,
    /// A title shown in the window and the status bar.
    #[serde(default)]
    pub title: String,
    /// What the scene illustrates (one line; drawn under exported pictures). Optional in
    /// files: older documents without it read as empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
    /// Help ▸ About this scene: where the scene comes from and what to try in it. Optional.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub about: Option<About>,
    /// Outer maps: TP surfaces (Bézier or B-spline) and Bézier triangles.
    #[serde(default)]
    pub surfaces: Vec<Surface>,
    /// Curves drawn in the parameter domain of a surface.
    #[serde(default)]
    pub curves: Vec<DomainCurve>,
    /// Free-form deformation lattices with their embedded surfaces.
    #[serde(default)]
    pub volumes: Vec<Volume>,
    /// Planar triangulations (triangle workspaces).
    #[serde(default)]
    pub triangulations: Vec<SceneTriangulation>,
    /// View settings.
    #[serde(default)]
    pub view: ViewSettings,
    /// How `blossom render` pictures the scene (docs/FORMATS.md §5.5: view, zoom, shading,
    /// teaching, a construction figure). The editor keeps it as read and saves it back, so
    /// that opening and saving a scene never loses its picture.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub render: Option<serde_json::Value>,
}

/// What Help ▸ About this scene says besides the caption (docs/FORMATS.md §5.1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct About {
    /// The paper and the theorem, figure or example the scene reproduces.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// Things to try in the editor, one sentence each.
    #[serde(default, rename = "try", skip_serializing_if = "Vec::is_empty")]
    pub try_this: Vec<String>,
}

/// An outer map: a two-parameter `tensor`/`bspline` net or a `triangle`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Surface {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The geometry (docs/FORMATS.md §4).
    pub object: ObjectJson,
    /// Display colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgb>,
}

/// A curve in the parameter domain of a surface (Lasser's inner map K(t)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DomainCurve {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Index into [`Document::surfaces`] of the surface this curve lives on.
    #[serde(default)]
    pub surface: usize,
    /// The curve: one-parameter `tensor` (Bézier, rational with `weights`) or `bspline`, 2-D.
    pub object: ObjectJson,
    /// Display colour (of the domain curve and its composed curve).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgb>,
}

/// A free-form deformation: a TP volume and surfaces embedded in its parameter cube.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Volume {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The lattice: a three-parameter `tensor` with 3-D points (Lasser's outer map of
    /// Theorem 2/4).
    pub lattice: ObjectJson,
    /// Surfaces given in the lattice's parameter cube \[0,1\]³ (inner maps); two-parameter
    /// `tensor` nets with 3-D points.
    #[serde(default)]
    pub embedded: Vec<ObjectJson>,
    /// Display colour of the deformed model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgb>,
}

/// Which workspace the editor shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Workspace {
    /// Domain curves on a surface.
    #[default]
    Composition,
    /// Free-form deformation.
    Ffd,
    /// Triangles, C^r joins, Clough–Tocher.
    Triangles,
}

/// Light or dark user interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Theme {
    /// Dark theme.
    #[default]
    Dark,
    /// Light theme.
    Light,
}

/// Surface shading in the 3-D view (see `render::Shading` for the formulas).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SurfaceShading {
    /// Lambert shading by a camera-fixed light.
    #[default]
    Lambert,
    /// Zebra stripes (reflection lines): breaks show where tangent planes jump.
    Zebra,
    /// Isophotes (bands of equal light intensity).
    Isophote,
}

/// The 3-D camera of a document: an orbit about `target` (the picture's camera is
/// [`blossom_render::Camera`], made from this by the views).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// Rotation about the vertical (z) axis, radians.
    pub yaw: f64,
    /// Elevation above the xy plane, radians.
    pub pitch: f64,
    /// Distance from the target.
    pub distance: f64,
    /// The point looked at.
    pub target: [f64; 3],
}

impl Default for OrbitCamera {
    fn default() -> Self {
        OrbitCamera {
            yaw: -0.6,
            pitch: 0.55,
            distance: 2.5,
            target: [0.5, 0.5, 0.2],
        }
    }
}

/// Display settings saved with the document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewSettings {
    /// The workspace shown.
    pub workspace: Workspace,
    /// Draw the control nets of surfaces and domain curves.
    pub show_nets: bool,
    /// Draw the control polygons of composed curves.
    pub show_composed_nets: bool,
    /// Label control points.
    pub show_labels: bool,
    /// Draw the parameter grid in the domain.
    pub show_grid: bool,
    /// Light or dark theme.
    pub theme: Theme,
    /// The 3-D camera.
    pub camera: OrbitCamera,
    /// How surfaces are shaded in the 3-D view.
    pub shading: SurfaceShading,
    /// The teaching view of the active curve's composition, when shown.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub teaching: Option<TeachingView>,
    /// Marked points (a lesson's targets and landmarks), drawn as rings with labels.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub marks: Vec<Mark>,
}

/// A marked point of the picture (docs/FORMATS.md §5.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mark {
    /// The position: world coordinates, or (u, v, 0) in the parameter domain.
    pub at: [f64; 3],
    /// The label drawn beside it.
    #[serde(default)]
    pub label: String,
    /// In the parameter domain of the first surface instead of the 3-D world.
    #[serde(default)]
    pub domain: bool,
}

/// What the teaching view shows (Lasser's construction, Figs. 2c–2f).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TeachingView {
    /// The stage: 0 = the surface net, 1 = Fig. 2c/2d, last = single points (Fig. 2e).
    pub stage: usize,
    /// The composed control point B_R whose convex combination is shown (Fig. 2f).
    pub combination: usize,
    /// The parameter of the de Casteljau construction drawn on the composed curve.
    pub t: f64,
}

impl Default for TeachingView {
    fn default() -> Self {
        TeachingView {
            stage: 1,
            combination: 0,
            t: 0.5,
        }
    }
}

impl Default for ViewSettings {
    fn default() -> Self {
        ViewSettings {
            workspace: Workspace::Composition,
            show_nets: true,
            show_composed_nets: false,
            show_labels: false,
            show_grid: true,
            theme: Theme::Dark,
            camera: OrbitCamera::default(),
            shading: SurfaceShading::default(),
            teaching: None,
            marks: Vec::new(),
        }
    }
}

impl Default for Document {
    /// An empty document of the current version.
    fn default() -> Self {
        Document {
            version: DOCUMENT_VERSION,
            title: String::new(),
            caption: String::new(),
            about: None,
            render: None,
            surfaces: Vec::new(),
            curves: Vec::new(),
            volumes: Vec::new(),
            triangulations: Vec::new(),
            view: ViewSettings::default(),
        }
    }
}

/// A TP surface net read from a document, in `f64` (2-D points padded with z = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceNet {
    /// Degrees (l, m).
    pub degree: (usize, usize),
    /// Control points `b_{i,j}` at `i*(m+1)+j` (docs/FORMATS.md §3.1).
    pub points: Vec<DVec3>,
    /// Weights (rational nets only).
    pub weights: Option<Vec<f64>>,
    /// Number of coordinates in the file (2: Lasser's planar "2D solid", or 3).
    pub dim: usize,
}

/// A domain curve read from a document, in `f64`: a (rational) Bézier curve, or a (rational)
/// B-spline curve when `spline` is set.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveNet {
    /// Control points in the parameter domain.
    pub points: Vec<DVec2>,
    /// Weights (rational curves only).
    pub weights: Option<Vec<f64>>,
    /// For a B-spline curve: its degree p and full knot vector (points + p + 1 knots).
    pub spline: Option<(usize, Vec<f64>)>,
}

/// The points and the weights of a `tensor` or `bspline` surface, to edit.
type SurfaceRowsMut<'a> = (&'a mut Vec<Vec<Num>>, &'a mut Option<Vec<Num>>);

/// The control points of a `tensor` or `bspline` surface as written in the document
/// ([`Document::surface_control`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceControl<'a> {
    /// The points, row-major.
    pub points: &'a [Vec<Num>],
    /// The weights of a rational net.
    pub weights: Option<&'a [Num]>,
    /// Points per row (the second direction).
    pub cols: usize,
}

/// A B-spline surface read from a document, in `f64` (points row-major as for tensors).
#[derive(Debug, Clone, PartialEq)]
pub struct SplineSurfaceNet {
    /// Degrees (p, q).
    pub degree: (usize, usize),
    /// Full knot vectors in u and v.
    pub knots: (Vec<f64>, Vec<f64>),
    /// Control points, `points[i*cols + j]`.
    pub points: Vec<DVec3>,
    /// Weights (rational nets only).
    pub weights: Option<Vec<f64>>,
    /// Number of coordinates in the file.
    pub dim: usize,
}

impl SplineSurfaceNet {
    /// Control points per direction: (knots − degree − 1) in u and in v.
    pub fn counts(&self) -> (usize, usize) {
        (
            self.knots.0.len().saturating_sub(self.degree.0 + 1),
            self.knots.1.len().saturating_sub(self.degree.1 + 1),
        )
    }

    /// The parameter domain [u0, u1] × [v0, v1] (knots p and len − p − 1 in each direction).
    pub fn domain(&self) -> Option<((f64, f64), (f64, f64))> {
        let d = |k: &[f64], p: usize| Some((*k.get(p)?, *k.get(k.len().checked_sub(p + 1)?)?));
        Some((
            d(&self.knots.0, self.degree.0)?,
            d(&self.knots.1, self.degree.1)?,
        ))
    }

    /// The surface as a B-spline tensor on homogeneous points (weights 1 for a polynomial
    /// net): what de Boor evaluates for rational nets (Lasser §IV).
    pub fn homogeneous(
        &self,
    ) -> blossom::Result<blossom::spline::BSplineTensor<blossom::Hom<DVec3>>> {
        let ws = self
            .weights
            .clone()
            .unwrap_or_else(|| vec![1.0; self.points.len()]);
        if ws.len() != self.points.len() {
            return Err(blossom::Error::Count {
                what: "weights of the B-spline surface".into(),
                expected: self.points.len(),
                got: ws.len(),
            });
        }
        let hom = self
            .points
            .iter()
            .zip(&ws)
            .map(|(p, w)| blossom::Hom::new(*p, *w))
            .collect();
        blossom::spline::BSplineTensor::new(
            vec![self.degree.0, self.degree.1],
            vec![self.knots.0.clone(), self.knots.1.clone()],
            hom,
        )
    }

    /// The surface as a `blossom` map on its knot domain (rational when weighted); what the
    /// pictures evaluate by de Boor.
    pub fn spline_map(&self) -> blossom::Result<objects::SplineMap<DVec3>> {
        objects::spline_map(
            &[self.degree.0, self.degree.1],
            &[self.knots.0.clone(), self.knots.1.clone()],
            &self.points,
            self.weights.as_deref(),
        )
    }

    /// One line for the status bar and the inspector: "B-spline surface: degree (p, q),
    /// nu×nv points, cu×cv cells" (cells between knot lines), with ", rational" when weighted.
    pub fn summary(&self) -> String {
        let (nu, nv) = self.counts();
        let (ku, kv) = self.knot_lines();
        format!(
            "B-spline surface: degree ({}, {}), {nu}×{nv} points, {}×{} cells{}",
            self.degree.0,
            self.degree.1,
            ku.len() + 1,
            kv.len() + 1,
            if self.weights.is_some() {
                ", rational"
            } else {
                ""
            }
        )
    }

    /// The distinct interior knots (knot lines) in u and v.
    pub fn knot_lines(&self) -> (Vec<f64>, Vec<f64>) {
        let lines = |k: &[f64], p: usize| -> Vec<f64> {
            let n = k.len();
            if n < 2 * (p + 1) {
                return Vec::new();
            }
            let mut v: Vec<f64> = k[p + 1..n - p - 1].to_vec();
            v.dedup();
            v
        };
        (
            lines(&self.knots.0, self.degree.0),
            lines(&self.knots.1, self.degree.1),
        )
    }
}

impl SurfaceNet {
    /// The surface as a `blossom` map F: \[0,1\]² → R³ (rational when weighted). The one
    /// conversion the editor and the renderer share.
    pub fn tensor_map(&self) -> blossom::Result<blossom::tensor::TensorMap<DVec3>> {
        blossom::tensor::TensorMap::new(
            vec![self.degree.0, self.degree.1],
            self.points.clone(),
            self.weights.clone(),
        )
    }
}

impl CurveNet {
    /// A Bézier domain curve as a `blossom` map K: \[0,1\] → R² (rational when weighted);
    /// for a B-spline curve the map of its control points as one Bézier curve (use `spline`).
    pub fn bezier_map(&self) -> blossom::Result<blossom::tensor::TensorMap<DVec2>> {
        blossom::tensor::TensorMap::new(
            vec![self.degree_bezier()],
            self.points.clone(),
            self.weights.clone(),
        )
    }

    /// A B-spline domain curve as a `blossom` map on its knot range; `None` for a Bézier
    /// curve.
    pub fn spline_map(&self) -> Option<blossom::Result<objects::SplineMap<DVec2>>> {
        let (p, knots) = self.spline.as_ref()?;
        Some(objects::spline_map(
            &[*p],
            std::slice::from_ref(knots),
            &self.points,
            self.weights.as_deref(),
        ))
    }

    /// The Bézier domain curve as the inner map of a composition (K = 2 outer parameters).
    pub fn inner_map(&self) -> blossom::Result<blossom::compose::InnerMap> {
        self.bezier_map()
            .map(|m| blossom::compose::InnerMap::from_map(&m))
    }

    fn degree_bezier(&self) -> usize {
        self.points.len().saturating_sub(1)
    }

    /// A Bézier curve.
    pub fn bezier(points: Vec<DVec2>, weights: Option<Vec<f64>>) -> Self {
        CurveNet {
            points,
            weights,
            spline: None,
        }
    }

    /// The degree: N = number of points − 1 for a Bézier curve, p for a B-spline.
    pub fn degree(&self) -> usize {
        match &self.spline {
            Some((p, _)) => *p,
            None => self.points.len().saturating_sub(1),
        }
    }

    /// For a B-spline whose knot vector no longer fits the number of points (after adding or
    /// deleting one): clamped uniform knots on \[0, 1\], the degree lowered to points − 1 if
    /// needed.
    pub fn fit_knots(&mut self) {
        let n = self.points.len();
        if let Some((p, knots)) = &mut self.spline
            && knots.len() != n + *p + 1
        {
            *p = (*p).min(n.saturating_sub(1));
            *knots = uniform_clamped_knots(*p, n);
        }
    }
}

/// The clamped uniform knot vector on \[0, 1\] for `n` control points of degree `p`
/// (p + 1 zeros, n − p − 1 equally spaced interior knots, p + 1 ones).
pub fn uniform_clamped_knots(p: usize, n: usize) -> Vec<f64> {
    let inner = n.saturating_sub(p + 1);
    let mut k = vec![0.0; p + 1];
    k.extend((1..=inner).map(|i| i as f64 / (inner + 1) as f64));
    k.extend(vec![1.0; p + 1]);
    k
}

fn num(x: f64) -> Num {
    Num::Float(x)
}

impl Document {
    /// Whether the two documents differ in anything but the 3-D camera (orbiting the view
    /// neither modifies a document nor changes a derived number).
    pub fn differs_beyond_camera(&self, other: &Document) -> bool {
        if self.view.camera == other.view.camera {
            self != other
        } else {
            let mut d = self.clone();
            d.view.camera = other.view.camera.clone();
            &d != other
        }
    }

    /// Whether the content differs from `other`'s: anything but the view settings (workspace,
    /// display toggles, camera), which the editor changes without an undo step.
    pub fn differs_beyond_view(&self, other: &Document) -> bool {
        if self.view == other.view {
            self != other
        } else {
            let mut d = self.clone();
            d.view = other.view.clone();
            &d != other
        }
    }

    /// The built-in example scene ([`DEFAULT_SCENE`]).
    pub fn default_scene() -> Document {
        // The asset is checked by a test; fall back to an empty document rather than panic.
        Document::from_json(DEFAULT_SCENE).unwrap_or_default()
    }

    /// Parses and validates a document. A missing or newer `version` is refused with a message
    /// that says so; other errors name the field.
    pub fn from_json(text: &str) -> Result<Document, DocumentError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(FormatError::from)?;
        let Some(obj) = value.as_object() else {
            return Err(err("a Blossom document is a JSON object"));
        };
        match obj.get("version") {
            None => {
                return Err(err(
                    "missing field `version`: this is not a Blossom document (a bare \
                     tensor/bspline/triangle object is a `blossom compose` input)",
                ));
            }
            Some(v) => match v.as_u64() {
                Some(found) if found > DOCUMENT_VERSION as u64 => {
                    return Err(DocumentError::TooNew { found });
                }
                Some(0) | None => {
                    return Err(err(format!(
                        "`version` must be a positive integer, found {v}"
                    )));
                }
                Some(_) => {}
            },
        }
        // A type error names its field: `surfaces[0].object.points[3][1]: invalid type: ...`.
        let doc: Document = crate::format::from_value_at("", value)?;
        doc.validate()?;
        Ok(doc)
    }

    /// The document as pretty-printed JSON (always written with the current version).
    pub fn to_json(&self) -> String {
        let mut d = self.clone();
        d.version = DOCUMENT_VERSION;
        // Serialising plain data with string keys cannot fail.
        serde_json::to_string_pretty(&d).unwrap_or_default()
    }

    /// Reads and validates a document file.
    pub fn load(path: &Path) -> Result<Document, DocumentError> {
        let text = std::fs::read_to_string(path).map_err(|source| DocumentError::Io {
            action: "cannot read",
            path: path.to_path_buf(),
            source,
        })?;
        Document::from_json(&text).map_err(|e| match e {
            DocumentError::Format(f) => err(format!("{}: {f}", path.display())),
            other => other,
        })
    }

    /// Saves atomically: writes `<path>.tmp` beside the target, flushes it to disk, then renames
    /// it over `path`.
    pub fn save(&self, path: &Path) -> Result<(), DocumentError> {
        write_atomic(path, self.to_json().as_bytes())
    }

    /// Checks every object: shapes, counts, dimensions, finite numbers, curve → surface
    /// references, and that each surface and volume is read into its `blossom` map by
    /// [`objects`] (so a degenerate domain triangle is refused here, not when it is drawn).
    /// The message names the offending field (e.g. `curves[0].object.points[3]`).
    pub fn validate(&self) -> Result<(), DocumentError> {
        for (i, s) in self.surfaces.iter().enumerate() {
            let what = format!("surfaces[{i}].object");
            match &s.object {
                ObjectJson::Tensor(t) => {
                    check_tensor(&what, t, 2, &[2, 3])?;
                    objects::tensor_map3(&what, t)?;
                }
                ObjectJson::Bspline(b) => {
                    check_bspline(&what, b, 2, &[2, 3])?;
                    if let Some(Err(e)) = self.spline_surface(i).map(|n| n.spline_map()) {
                        return Err(err(format!("{what}: {e}")));
                    }
                }
                ObjectJson::Triangle(t) => {
                    let n = t.degree;
                    // Checked: a huge degree must be an error, not an overflow.
                    let count = n
                        .checked_add(1)
                        .and_then(|a| a.checked_mul(n.checked_add(2)?))
                        .map(|c| c / 2)
                        .filter(|&c| c <= 1 << 20);
                    let Some(count) = count else {
                        return Err(err(format!("{what}.degree {n} is too large")));
                    };
                    if t.points.len() != count {
                        return Err(err(format!(
                            "{what}.points has {} ordinates, a degree-{n} triangle needs {count}",
                            t.points.len()
                        )));
                    }
                    let rows: Vec<Vec<Num>> = t.points.iter().map(|o| o.coords()).collect();
                    let dim = rows.first().map_or(1, Vec::len);
                    rows_f64(&format!("{what}.points"), &rows, Some(dim))?;
                    check_weights(&what, t.weights.as_deref(), count)?;
                    objects::triangle_map3(&what, t)?;
                }
            }
        }
        for (i, c) in self.curves.iter().enumerate() {
            let what = format!("curves[{i}]");
            if c.surface >= self.surfaces.len() {
                return Err(err(format!(
                    "{what}.surface = {} but the document has {} surface(s)",
                    c.surface,
                    self.surfaces.len()
                )));
            }
            match &c.object {
                ObjectJson::Tensor(t) => check_tensor(&format!("{what}.object"), t, 1, &[2])?,
                ObjectJson::Bspline(b) => check_bspline(&format!("{what}.object"), b, 1, &[2])?,
                ObjectJson::Triangle(_) => {
                    return Err(err(format!(
                        "{what}.object: a domain curve is a one-parameter tensor or bspline, \
                         not a triangle"
                    )));
                }
            }
            if let Some(cn) = self.curve_net(i) {
                let read = match cn.spline_map() {
                    Some(spline) => spline.map(drop),
                    None => cn.bezier_map().map(drop),
                };
                read.map_err(|e| err(format!("{what}.object: {e}")))?;
            }
        }
        for (i, v) in self.volumes.iter().enumerate() {
            let what = format!("volumes[{i}]");
            match &v.lattice {
                ObjectJson::Tensor(t) => {
                    check_tensor(&format!("{what}.lattice"), t, 3, &[3])?;
                    objects::tensor_map3(&format!("{what}.lattice"), t)?;
                }
                _ => {
                    return Err(err(format!(
                        "{what}.lattice must be a three-parameter tensor"
                    )));
                }
            }
            for (k, e) in v.embedded.iter().enumerate() {
                match e {
                    ObjectJson::Tensor(t) => {
                        let ew = format!("{what}.embedded[{k}]");
                        check_tensor(&ew, t, 2, &[3])?;
                        objects::tensor_map3(&ew, t)?;
                    }
                    _ => {
                        return Err(err(format!(
                            "{what}.embedded[{k}] must be a two-parameter tensor"
                        )));
                    }
                }
            }
        }
        for (i, t) in self.triangulations.iter().enumerate() {
            t.validate(&format!("triangulations[{i}]"))?;
        }
        Ok(())
    }

    /// The TP Bézier net of surface `i` in `f64`; `None` if it is not a `tensor` object (or
    /// there is no such surface). The document must be valid ([`Document::validate`]).
    pub fn surface_net(&self, i: usize) -> Option<SurfaceNet> {
        let ObjectJson::Tensor(t) = &self.surfaces.get(i)?.object else {
            return None;
        };
        let (points, dim) = objects::points3("points", &t.points).ok()?;
        Some(SurfaceNet {
            degree: (*t.degree.first()?, *t.degree.get(1)?),
            points,
            weights: objects::weights("", &t.weights).ok()?,
            dim,
        })
    }

    /// Surface `i` in `f64` when it is a two-parameter `bspline` object.
    pub fn spline_surface(&self, i: usize) -> Option<SplineSurfaceNet> {
        let ObjectJson::Bspline(b) = &self.surfaces.get(i)?.object else {
            return None;
        };
        if b.degree.len() != 2 || b.knots.len() != 2 {
            return None;
        }
        let (points, dim) = objects::points3("points", &b.points).ok()?;
        Some(SplineSurfaceNet {
            degree: (b.degree[0], b.degree[1]),
            knots: (
                nums_f64("knots", &b.knots[0]).ok()?,
                nums_f64("knots", &b.knots[1]).ok()?,
            ),
            points,
            weights: objects::weights("", &b.weights).ok()?,
            dim,
        })
    }

    /// The control points and weights of the `tensor` or `bspline` surface `i` as written in
    /// the file (exact numbers kept), with the number of points per row (`b_{i,j}` is
    /// `points[i*cols + j]`, docs/FORMATS.md §3.1). `None` for a triangle or a missing surface.
    pub fn surface_control(&self, i: usize) -> Option<SurfaceControl<'_>> {
        let (points, weights, cols) = match &self.surfaces.get(i)?.object {
            ObjectJson::Tensor(t) => (&t.points, &t.weights, *t.degree.get(1)? + 1),
            ObjectJson::Bspline(b) => (
                &b.points,
                &b.weights,
                b.knots.get(1)?.len().checked_sub(*b.degree.get(1)? + 1)?,
            ),
            ObjectJson::Triangle(_) => return None,
        };
        Some(SurfaceControl {
            points,
            weights: weights.as_deref(),
            cols: cols.max(1),
        })
    }

    /// The control points of the `tensor` or `bspline` surface `i` in `f64` (row-major as
    /// in [`Document::surface_control`]) and their number of coordinates in the file. `None`
    /// for a triangle, a missing surface or a point that is not finite.
    pub fn surface_points(&self, i: usize) -> Option<(Vec<DVec3>, usize)> {
        objects::points3("points", self.surface_control(i)?.points).ok()
    }

    /// The points and weights of surface `i`, to edit.
    fn surface_rows_mut(&mut self, i: usize) -> Option<SurfaceRowsMut<'_>> {
        match &mut self.surfaces.get_mut(i)?.object {
            ObjectJson::Tensor(t) => Some((&mut t.points, &mut t.weights)),
            ObjectJson::Bspline(b) => Some((&mut b.points, &mut b.weights)),
            ObjectJson::Triangle(_) => None,
        }
    }

    /// Writes control point `k` of the `tensor` or `bspline` surface `i` (keeps its
    /// dimension).
    pub fn set_surface_point(&mut self, i: usize, k: usize, p: DVec3) -> bool {
        let Some(row) = self.surface_rows_mut(i).and_then(|(pts, _)| pts.get_mut(k)) else {
            return false;
        };
        let dim = row.len();
        *row = [p.x, p.y, p.z].into_iter().take(dim).map(num).collect();
        true
    }

    /// Sets coordinate `coord` (0 = x, 1 = y, 2 = z) of control point `k` of the `tensor` or
    /// `bspline` surface `i` to `value`, kept exact (the inspector's numeric editing). False
    /// when there is no such point or coordinate.
    pub fn set_surface_coordinate(&mut self, i: usize, k: usize, coord: usize, value: Num) -> bool {
        match self
            .surface_rows_mut(i)
            .and_then(|(pts, _)| pts.get_mut(k)?.get_mut(coord))
        {
            Some(slot) => {
                *slot = value;
                true
            }
            None => false,
        }
    }

    /// Sets the weight of control point `k` of the rational `tensor` or `bspline` surface
    /// `i`. Refused (false) for a polynomial surface, a missing point or a weight that is not
    /// positive: a rational net needs positive weights (Lasser §IV).
    pub fn set_surface_weight(&mut self, i: usize, k: usize, value: Num) -> bool {
        if value.to_f64().is_nan() || value.to_f64() <= 0.0 {
            return false;
        }
        match self
            .surface_rows_mut(i)
            .and_then(|(_, w)| w.as_mut()?.get_mut(k))
        {
            Some(slot) => {
                *slot = value;
                true
            }
            None => false,
        }
    }

    /// Makes the `tensor` or `bspline` surface `i` rational with all weights 1 (the same
    /// surface), or polynomial (weights dropped). False for a triangle or a missing surface.
    pub fn set_surface_rational(&mut self, i: usize, rational: bool) -> bool {
        let Some((pts, w)) = self.surface_rows_mut(i) else {
            return false;
        };
        *w = rational.then(|| vec![Num::Float(1.0); pts.len()]);
        true
    }

    /// Domain curve `i` in `f64` (a one-parameter `tensor` or `bspline` object).
    pub fn curve_net(&self, i: usize) -> Option<CurveNet> {
        let (points, weights, spline) = match &self.curves.get(i)?.object {
            ObjectJson::Tensor(t) => (&t.points, &t.weights, None),
            ObjectJson::Bspline(b) => {
                let knots = nums_f64("knots", b.knots.first()?).ok()?;
                (&b.points, &b.weights, Some((*b.degree.first()?, knots)))
            }
            ObjectJson::Triangle(_) => return None,
        };
        Some(CurveNet {
            points: objects::points2("points", points).ok()?,
            weights: objects::weights("", weights).ok()?,
            spline,
        })
    }

    /// Replaces domain curve `i` by `net` (a B-spline's knots are refitted if the number of
    /// points changed, see [`CurveNet::fit_knots`]).
    pub fn set_curve_net(&mut self, i: usize, net: &CurveNet) -> bool {
        let Some(c) = self.curves.get_mut(i) else {
            return false;
        };
        let mut net = net.clone();
        net.fit_knots();
        c.object = curve_object(&net);
        true
    }
}

/// The `tensor` (Bézier) or `bspline` object of a domain curve.
pub fn curve_object(net: &CurveNet) -> ObjectJson {
    let points = net
        .points
        .iter()
        .map(|p| vec![num(p.x), num(p.y)])
        .collect();
    let weights = net
        .weights
        .as_ref()
        .map(|w| w.iter().copied().map(num).collect());
    match &net.spline {
        None => ObjectJson::Tensor(TensorJson {
            degree: vec![net.degree()],
            points,
            weights,
        }),
        Some((p, knots)) => ObjectJson::Bspline(BsplineJson {
            degree: vec![*p],
            knots: vec![knots.iter().copied().map(num).collect()],
            points,
            weights,
        }),
    }
}

fn check_tensor(
    what: &str,
    t: &TensorJson,
    params: usize,
    dims: &[usize],
) -> Result<(), DocumentError> {
    if t.degree.len() != params {
        return Err(err(format!(
            "{what}.degree has {} entries, expected {params} (one per parameter)",
            t.degree.len()
        )));
    }
    let count = t
        .degree
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d.checked_add(1)?));
    let Some(count) = count.filter(|&c| c <= 1 << 20) else {
        return Err(err(format!("{what}.degree {:?} is too large", t.degree)));
    };
    if t.points.len() != count {
        return Err(err(format!(
            "{what}.points has {} points, degree {:?} needs {count}",
            t.points.len(),
            t.degree
        )));
    }
    let dim = t.points.first().map_or(dims[0], Vec::len);
    if !dims.contains(&dim) {
        return Err(err(format!(
            "{what}.points[0] has {dim} coordinates, expected {}",
            dims.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(" or ")
        )));
    }
    rows_f64(&format!("{what}.points"), &t.points, Some(dim))?;
    check_weights(what, t.weights.as_deref(), count)
}

fn check_bspline(
    what: &str,
    b: &BsplineJson,
    params: usize,
    dims: &[usize],
) -> Result<(), DocumentError> {
    if b.degree.len() != params || b.knots.len() != params {
        return Err(err(format!(
            "{what}: degree and knots need {params} entries (one per parameter)"
        )));
    }
    let mut count = 1usize;
    for (d, (p, k)) in b.degree.iter().zip(&b.knots).enumerate() {
        let knots = nums_f64(&format!("{what}.knots[{d}]"), k)?;
        if knots.windows(2).any(|w| w[1] < w[0]) {
            return Err(err(format!("{what}.knots[{d}] must be non-decreasing")));
        }
        let n = knots
            .len()
            .checked_sub(p + 1)
            .filter(|&n| n > 0)
            .ok_or_else(|| {
                err(format!(
                    "{what}.knots[{d}] has {} knots, too few for degree {p}",
                    knots.len()
                ))
            })?;
        count = count.saturating_mul(n);
    }
    if b.points.len() != count {
        return Err(err(format!(
            "{what}.points has {} points, the degrees and knots need {count}",
            b.points.len()
        )));
    }
    let dim = b.points.first().map_or(dims[0], Vec::len);
    if !dims.contains(&dim) {
        return Err(err(format!("{what}.points[0] has {dim} coordinates")));
    }
    rows_f64(&format!("{what}.points"), &b.points, Some(dim))?;
    check_weights(what, b.weights.as_deref(), count)
}

fn check_weights(what: &str, w: Option<&[Num]>, count: usize) -> Result<(), DocumentError> {
    if let Some(w) = w {
        if w.len() != count {
            return Err(err(format!(
                "{what}.weights has {} entries for {count} points",
                w.len()
            )));
        }
        let w = nums_f64(&format!("{what}.weights"), w)?;
        if let Some(i) = w.iter().position(|&x| x <= 0.0) {
            return Err(err(format!(
                "{what}.weights[{i}] = {} must be positive",
                w[i]
            )));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed, then
/// renamed over `path` (a rename within one file system replaces the target in one step).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), DocumentError> {
    let io = |action, source| DocumentError::Io {
        action,
        path: path.to_path_buf(),
        source,
    };
    let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let mut f = std::fs::File::create(&tmp).map_err(|e| io("cannot write", e))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| io("cannot write", e))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io("cannot replace", e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_is_valid_and_round_trips() {
        let doc = Document::from_json(DEFAULT_SCENE).unwrap();
        assert_eq!(doc.surfaces.len(), 1);
        let s = doc.surface_net(0).unwrap();
        assert_eq!(s.degree, (3, 3));
        assert_eq!(s.points.len(), 16);
        let c = doc.curve_net(0).unwrap();
        assert_eq!(c.degree(), 3);
        // Composed degree (l + m)·N = 18 (Lasser, Theorem 1).
        assert_eq!((s.degree.0 + s.degree.1) * c.degree(), 18);
        let again = Document::from_json(&doc.to_json()).unwrap();
        assert_eq!(again, doc);
    }

    /// A scene's picture options survive the editor: read, saved, read again, equal; the
    /// figure of Farin's Fig. 1 is still there after a save.
    #[test]
    fn the_render_object_is_saved_back() {
        let text = r#"{"version": 1, "title": "t",
            "render": {"figure": {"type": "de_casteljau", "ordinates": ["1/10", "9/10"], "t": "1/2"},
                       "zoom": 1.5}}"#;
        let doc = Document::from_json(text).unwrap();
        let saved = doc.to_json();
        let back: serde_json::Value = serde_json::from_str(&saved).unwrap();
        assert_eq!(back["render"]["figure"]["ordinates"][0], "1/10");
        assert_eq!(back["render"]["zoom"], 1.5);
        assert_eq!(Document::from_json(&saved).unwrap(), doc);
        // A document without one writes none.
        let plain = Document::from_json(DEFAULT_SCENE).unwrap();
        assert!(!plain.to_json().contains("\"render\""));
    }

    #[test]
    fn version_checks() {
        let e = Document::from_json(r#"{"surfaces": []}"#).unwrap_err();
        assert!(e.to_string().contains("version"), "{e}");
        let e = Document::from_json(r#"{"version": 7}"#).unwrap_err();
        assert!(matches!(e, DocumentError::TooNew { found: 7 }));
        assert!(e.to_string().contains("newer Blossom"), "{e}");
        let e = Document::from_json(r#"{"version": "x"}"#).unwrap_err();
        assert!(e.to_string().contains("positive integer"), "{e}");
        // Minimal document: everything else defaults; unknown fields are ignored.
        let d = Document::from_json(r#"{"version": 1, "future_field": 3}"#).unwrap();
        assert_eq!(d, Document::default());
    }

    #[test]
    fn validation_names_the_field() {
        let bad_count = r#"{"version":1,"surfaces":[{"object":{"type":"tensor","degree":[1,1],
            "points":[[0,0,0],[1,0,0],[0,1,0]]}}]}"#;
        let e = Document::from_json(bad_count).unwrap_err().to_string();
        assert!(
            e.contains("surfaces[0].object.points") && e.contains("needs 4"),
            "{e}"
        );
        let bad_ref = r#"{"version":1,"curves":[{"surface":0,"object":{"type":"tensor",
            "degree":[1],"points":[[0,0],[1,1]]}}]}"#;
        let e = Document::from_json(bad_ref).unwrap_err().to_string();
        assert!(e.contains("curves[0].surface"), "{e}");
        let bad_weight = r#"{"version":1,"surfaces":[{"object":{"type":"tensor","degree":[1,0],
            "points":[[0,0],[1,0]],"weights":[1,0]}}]}"#;
        let e = Document::from_json(bad_weight).unwrap_err().to_string();
        assert!(e.contains("weights[1]"), "{e}");
        let bad_dim = r#"{"version":1,"surfaces":[{"object":{"type":"tensor","degree":[1,0],
            "points":[[0],[1]]}}]}"#;
        let e = Document::from_json(bad_dim).unwrap_err().to_string();
        assert!(e.contains("coordinates"), "{e}");
        let e = Document::from_json("[1]").unwrap_err().to_string();
        assert!(e.contains("JSON object"), "{e}");
        // Validation reads every object into its map: a domain triangle of zero area is
        // refused on opening, named, rather than when it is drawn.
        let flat_domain = r#"{"version":1,"surfaces":[{"object":{"type":"triangle","degree":1,
            "domain":[[0,0],[1,1],[2,2]],"points":[0,0,1]}}]}"#;
        let e = Document::from_json(flat_domain).unwrap_err().to_string();
        assert!(e.starts_with("surfaces[0].object.domain: "), "{e}");
        let rational_spline_curve = r#"{"version":1,"curves":[{"surface":0,"object":{"type":"bspline",
            "degree":[1],"knots":[[0,0,1,1]],"points":[[0,0],[1,1]],"weights":[1,1]}}],
            "surfaces":[{"object":{"type":"tensor","degree":[1,1],
            "points":[[0,0,0],[1,0,0],[0,1,0],[1,1,1]]}}]}"#;
        Document::from_json(rational_spline_curve).unwrap();
    }

    #[test]
    fn exact_numbers_survive_a_round_trip() {
        let text = r#"{"version":1,"surfaces":[{"object":{"type":"tensor","degree":[1,0],
            "points":[["1/3",0],[1,"2.4"]]}}]}"#;
        let d = Document::from_json(text).unwrap();
        let again = Document::from_json(&d.to_json()).unwrap();
        assert_eq!(d, again);
        assert!(d.to_json().contains("\"1/3\""));
    }

    /// Found by the end-to-end recovery test (tests/e2e/): serde_json's default float parser
    /// is off by one unit in the last place for some numbers, so a dragged point moved by
    /// 1 ulp on every save and load. With `float_roundtrip` every f64 comes back bit for bit.
    #[test]
    fn float_coordinates_survive_a_round_trip_bit_for_bit() {
        let mut d = Document::default_scene();
        let mut net = d.curve_net(0).unwrap();
        let mut x: f64 = 0.9020640254020691;
        for k in 0..200 {
            net.points
                .push(blossom::glam::DVec2::new(x, 1.0 / (k as f64 + 3.0)));
            x = (x * 1.618_033_988_749_895).fract();
        }
        d.set_curve_net(0, &net);
        let again = Document::from_json(&d.to_json()).unwrap();
        let back = again.curve_net(0).unwrap();
        for (a, b) in net.points.iter().zip(&back.points) {
            assert_eq!(a.x.to_bits(), b.x.to_bits(), "{} came back as {}", a.x, b.x);
            assert_eq!(a.y.to_bits(), b.y.to_bits(), "{} came back as {}", a.y, b.y);
        }
        assert_eq!(again, d);
    }

    #[test]
    fn edits_through_the_helpers() {
        let mut d = Document::default_scene();
        assert!(d.set_surface_point(0, 5, DVec3::new(0.25, 0.5, 1.0)));
        assert_eq!(
            d.surface_net(0).unwrap().points[5],
            DVec3::new(0.25, 0.5, 1.0)
        );
        let mut c = d.curve_net(0).unwrap();
        c.points.push(DVec2::new(0.9, 0.9));
        assert!(d.set_curve_net(0, &c));
        assert_eq!(d.curve_net(0).unwrap().degree(), 4);
        d.validate().unwrap();
        assert!(!d.set_curve_net(9, &c));
        // Exact coordinates and weights of surface points.
        let third = Num::Exact(num_rational::BigRational::new(1.into(), 3.into()));
        assert!(d.set_surface_coordinate(0, 5, 1, third.clone()));
        assert_eq!(d.surface_control(0).unwrap().points[5][1], third);
        assert_eq!(d.surface_control(0).unwrap().cols, 4);
        assert!(
            !d.set_surface_coordinate(0, 5, 3, third.clone()),
            "no 4th coordinate"
        );
        assert!(
            !d.set_surface_weight(0, 5, Num::Float(2.0)),
            "polynomial net"
        );
        assert!(d.set_surface_rational(0, true));
        assert!(d.set_surface_weight(0, 5, Num::Float(2.0)));
        assert!(
            !d.set_surface_weight(0, 5, Num::Float(0.0)),
            "weights are positive"
        );
        assert!(!d.set_surface_weight(0, 5, Num::Float(f64::NAN)));
        assert_eq!(d.surface_net(0).unwrap().weights.unwrap()[5], 2.0);
        d.validate().unwrap();
        assert!(d.set_surface_rational(0, false));
        assert!(d.surface_net(0).unwrap().weights.is_none());
        assert!(!d.set_surface_point(0, 99, DVec3::ZERO));
        // A B-spline curve: adding a point refits clamped uniform knots.
        c.spline = Some((2, uniform_clamped_knots(2, 5)));
        assert_eq!(
            c.spline.as_ref().unwrap().1,
            [0.0, 0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 1.0]
        );
        assert!(d.set_curve_net(0, &c));
        d.validate().unwrap();
        c.points.push(DVec2::new(0.5, 0.5));
        d.set_curve_net(0, &c);
        let back = d.curve_net(0).unwrap();
        assert_eq!(back.degree(), 2);
        assert_eq!(back.spline.unwrap().1.len(), 6 + 3);
        assert!(matches!(d.curves[0].object, ObjectJson::Bspline(_)));
        d.validate().unwrap();
    }

    #[test]
    fn atomic_save_and_load() {
        let dir = std::env::temp_dir().join(format!("blossom-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("scene.json");
        let doc = Document::default_scene();
        doc.save(&path).unwrap();
        // Overwrite: the rename replaces the old file, no temporary file stays behind.
        doc.save(&path).unwrap();
        assert_eq!(Document::load(&path).unwrap(), doc);
        assert!(!dir.join("scene.json.tmp").exists());
        let e = Document::load(&dir.join("missing.json")).unwrap_err();
        assert!(e.to_string().contains("cannot read"), "{e}");
        std::fs::write(&path, r#"{"version": 99}"#).unwrap();
        assert!(matches!(
            Document::load(&path).unwrap_err(),
            DocumentError::TooNew { found: 99 }
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
