//! The display list: the one description of a picture that every back end draws (the egui
//! window, the tiny-skia raster of [`super::raster`], the SVG of [`super::svg`]).
//!
//! Geometry is given in world coordinates ([`DVec3`]; a 2D scene uses z = 0) and is mapped
//! to the image by the list's [`View`]: a rectangle of the plane ([`View::Plane`]) or a
//! perspective [`Camera`] ([`View::Camera`]). Widths, radii and text sizes are in pixels, so
//! a curve keeps its stroke width when the view zooms.
//!
//! Layer order, the same in every back end: shaded triangles (in 3D sorted back to front by
//! the depth of their centroids — the painter's algorithm), then curves and points in list
//! order, then labels, then the title and caption.
//!
//! The list holds what is *drawn*, not the mathematics: a Bézier curve becomes a polyline of
//! exact curve points ([`DisplayList::bezier_curve`]); a composed curve must first be computed
//! exactly by `blossom` and then drawn the same way.

use super::camera::Camera;
use blossom::Point;
use blossom::curve::BezierCurve;
use blossom::glam::{DVec2, DVec3};

/// A straight (not premultiplied) sRGB colour with alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
    /// Alpha (opacity), 0–255.
    pub a: u8,
}

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Color { r, g, b, a: 255 }
    }
    /// A colour with alpha.
    pub const fn rgba(r: u8, g: u8, b: u8, a: u8) -> Self {
        Color { r, g, b, a }
    }
    /// The same colour with another alpha.
    pub const fn with_alpha(self, a: u8) -> Self {
        Color { a, ..self }
    }
    /// White.
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    /// Black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// Mid grey for control nets.
    pub const GREY: Color = Color::rgb(140, 140, 150);
    /// Dark text colour.
    pub const INK: Color = Color::rgb(30, 30, 40);
    /// The default curve colour (a rose).
    pub const ROSE: Color = Color::rgb(210, 60, 110);
    /// The default point colour (a blue).
    pub const BLUE: Color = Color::rgb(50, 110, 210);
    /// A green for secondary curves.
    pub const GREEN: Color = Color::rgb(40, 150, 90);
    /// An orange for highlights.
    pub const ORANGE: Color = Color::rgb(230, 140, 30);
    /// A light surface colour.
    pub const SURFACE: Color = Color::rgb(170, 190, 225);

    /// `#rrggbb` (alpha is written separately in SVG).
    pub fn hex(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// The colour with its RGB channels multiplied by `k` (clamped to 0–255, rounded).
    pub fn scaled(self, k: f64) -> Color {
        let f = |c: u8| (c as f64 * k).round().clamp(0.0, 255.0) as u8;
        Color {
            r: f(self.r),
            g: f(self.g),
            b: f(self.b),
            a: self.a,
        }
    }
}

/// How world coordinates map to the image.
#[derive(Debug, Clone, PartialEq)]
pub enum View {
    /// A 2D view: the rectangle `[min, max]` of the xy-plane is fitted into the drawing area,
    /// centred, keeping the aspect ratio (y up). z is ignored.
    Plane {
        /// Lower-left corner of the visible rectangle.
        min: DVec2,
        /// Upper-right corner.
        max: DVec2,
    },
    /// A 3D view through a perspective camera.
    Camera(Camera),
}

/// How a triangle mesh is coloured.
///
/// The formulas use the unit normal n in camera coordinates (x right, y up, z towards the
/// viewer) and the camera's light direction l (see [`super::camera`]); every back end
/// evaluates the same function ([`super::frame::shade`]): the tiny-skia raster and the SVG
/// once per triangle (at the mean of its vertex normals), the wgpu window per pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shading {
    /// The mesh colour unchanged.
    Flat,
    /// Two-sided Lambert shading by the camera's light: colour × (ambient + (1 − ambient)·|n·l|).
    Lambert,
    /// Zebra stripes (reflection lines): the view direction v = (0, 0, 1) reflected in the
    /// surface, r = 2(n·v)n − v, and the stripe index ⌊stripes · φ/π⌋ of its angle
    /// φ = atan2(r_y, r_z) ∈ (−π, π] around the camera's x axis decides dark or light. The
    /// stripes are continuous across a G¹ (tangent-continuous) join and break at a crease.
    Zebra {
        /// Stripes per half turn of the reflected direction.
        stripes: u32,
    },
    /// Isophotes: bands of equal |n·l| (light direction l): the band ⌊bands · |n·l|⌋
    /// alternates dark and light, so band edges are the isophote curves |n·l| = k/bands.
    Isophote {
        /// Number of bands in 0 ≤ |n·l| ≤ 1.
        bands: u32,
    },
}

/// Where a label sits relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelPlacement {
    /// Offset of the text's reference point from the anchor, in pixels (x right, y down).
    pub offset: (f32, f32),
    /// Horizontal alignment of the text at its reference point: 0 left, 0.5 centre, 1 right.
    pub align: f32,
}

impl Default for LabelPlacement {
    /// Slightly to the upper right of the anchor.
    fn default() -> Self {
        LabelPlacement {
            offset: (6.0, -6.0),
            align: 0.0,
        }
    }
}

/// The shape of a point marker: a disc by default; the others are the symbols that figures
/// such as Farin's Figs. 9 and 11 use to tell the steps of a construction apart (•, ■, ○, ×).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Marker {
    /// A filled disc with a thin dark outline (•).
    #[default]
    Disc,
    /// A filled square with a thin dark outline, of side 2·radius (■).
    Square,
    /// A ring: a circle of the colour, 2 px wide, with a light centre (○).
    Ring,
    /// A diagonal cross of the colour, 2 px wide, of half-width radius (×).
    Cross,
}

/// One thing to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// An open or closed polyline (a curve, a control polygon, an isoparametric line).
    Polyline {
        /// The vertices, in world coordinates.
        points: Vec<DVec3>,
        /// Stroke width in pixels.
        width: f32,
        /// Stroke colour.
        color: Color,
        /// Join the last vertex to the first.
        closed: bool,
        /// Draw dashed (dash and gap proportional to the width).
        dashed: bool,
    },
    /// A point drawn as a marker: by default a filled disc with a thin dark outline.
    Point {
        /// Position in world coordinates.
        pos: DVec3,
        /// Radius in pixels.
        radius: f32,
        /// Fill colour.
        color: Color,
        /// The shape.
        marker: Marker,
    },
    /// A text label at a world position.
    Label {
        /// Anchor position in world coordinates.
        pos: DVec3,
        /// The text (one line).
        text: String,
        /// Text height in pixels (the font's ascent − descent).
        size: f32,
        /// Text colour.
        color: Color,
        /// Offset and alignment.
        placement: LabelPlacement,
    },
    /// A triangle mesh: flat-coloured in 2D, shaded and depth-sorted in 3D.
    Mesh {
        /// Vertex positions in world coordinates.
        positions: Vec<DVec3>,
        /// Unit vertex normals in world coordinates (same length as `positions`); `None`:
        /// each triangle's own plane normal is used.
        normals: Option<Vec<DVec3>>,
        /// Triangles as indices into `positions`.
        triangles: Vec<[u32; 3]>,
        /// Base colour.
        color: Color,
        /// Shading model (used in 3D views).
        shading: Shading,
    },
}

/// A picture: a view, a background, items, and an optional title and caption.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayList {
    /// How world coordinates map to the image.
    pub view: View,
    /// Background colour.
    pub background: Color,
    /// The items, drawn in the layer order of the module documentation.
    pub items: Vec<Item>,
    /// A title drawn at the top of the image.
    pub title: Option<String>,
    /// A caption drawn at the bottom (wrapped to the image width).
    pub caption: Option<String>,
    /// A legend: entries drawn in a band at the top of the picture (below the title), each
    /// with its marker, so that the key to the symbols never lies over the geometry.
    pub legend: Vec<LegendEntry>,
}

/// One entry of a [`DisplayList`]'s legend: a marker of the colour and the text after it.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// What the marker stands for.
    pub text: String,
    /// The colour of the marker and the text.
    pub color: Color,
    /// The marker's shape.
    pub marker: Marker,
}

/// Converts the point types of `blossom` to world coordinates (z = 0 for planar points).
pub trait ToWorld {
    /// The point as a 3D world position.
    fn to_world(&self) -> DVec3;
}

impl ToWorld for DVec2 {
    fn to_world(&self) -> DVec3 {
        self.extend(0.0)
    }
}

impl ToWorld for DVec3 {
    fn to_world(&self) -> DVec3 {
        *self
    }
}

/// Number of polyline segments used to draw a Bézier curve of degree `n`: enough that the
/// chordal error of a curve filling the picture stays well under a pixel at 1280×800 for the
/// degrees Blossom produces (a fixed count keeps pictures identical run to run).
pub fn segments_for_degree(n: usize) -> usize {
    (96 + 8 * n).min(1024)
}

impl DisplayList {
    /// An empty 2D list showing `[min, max]` on a white background.
    pub fn plane(min: DVec2, max: DVec2) -> Self {
        DisplayList {
            view: View::Plane { min, max },
            background: Color::WHITE,
            items: Vec::new(),
            title: None,
            caption: None,
            legend: Vec::new(),
        }
    }

    /// An empty 3D list seen through `camera` on a white background.
    pub fn with_camera(camera: Camera) -> Self {
        DisplayList {
            view: View::Camera(camera),
            background: Color::WHITE,
            items: Vec::new(),
            title: None,
            caption: None,
            legend: Vec::new(),
        }
    }

    /// Sets the title.
    pub fn titled(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Sets the caption.
    pub fn captioned(mut self, caption: impl Into<String>) -> Self {
        self.caption = Some(caption.into());
        self
    }

    /// Appends an item.
    pub fn push(&mut self, item: Item) -> &mut Self {
        self.items.push(item);
        self
    }

    /// Appends an open polyline.
    pub fn polyline<W: ToWorld>(&mut self, points: &[W], width: f32, color: Color) -> &mut Self {
        self.push(Item::Polyline {
            points: points.iter().map(ToWorld::to_world).collect(),
            width,
            color,
            closed: false,
            dashed: false,
        })
    }

    /// Appends a dashed open polyline (control polygons, construction lines).
    pub fn dashed<W: ToWorld>(&mut self, points: &[W], width: f32, color: Color) -> &mut Self {
        self.push(Item::Polyline {
            points: points.iter().map(ToWorld::to_world).collect(),
            width,
            color,
            closed: false,
            dashed: true,
        })
    }

    /// Appends a point.
    pub fn point<W: ToWorld>(&mut self, pos: W, radius: f32, color: Color) -> &mut Self {
        self.marker(pos, radius, color, Marker::Disc)
    }

    /// Appends a point drawn as `marker`.
    pub fn marker<W: ToWorld>(
        &mut self,
        pos: W,
        radius: f32,
        color: Color,
        marker: Marker,
    ) -> &mut Self {
        self.push(Item::Point {
            pos: pos.to_world(),
            radius,
            color,
            marker,
        })
    }

    /// Appends a label (13 px, ink colour, default placement).
    pub fn label<W: ToWorld>(&mut self, pos: W, text: impl Into<String>) -> &mut Self {
        self.push(Item::Label {
            pos: pos.to_world(),
            text: text.into(),
            size: 13.0,
            color: Color::INK,
            placement: LabelPlacement::default(),
        })
    }

    /// Appends the polyline through `segments + 1` equally spaced parameters t ∈ [0, 1] of a
    /// Bézier curve (points evaluated exactly by de Casteljau; see [`segments_for_degree`]).
    pub fn bezier_curve<P: Point + ToWorld>(
        &mut self,
        curve: &BezierCurve<P>,
        width: f32,
        color: Color,
    ) -> &mut Self {
        let n = segments_for_degree(curve.degree());
        let pts: Vec<DVec3> = (0..=n)
            .map(|k| curve.eval(k as f64 / n as f64).to_world())
            .collect();
        self.polyline(&pts, width, color)
    }

    /// Appends the control polygon of a Bézier curve (dashed grey) with its control points.
    pub fn control_polygon<P: Point + ToWorld>(&mut self, points: &[P]) -> &mut Self {
        self.dashed(points, 1.0, Color::GREY);
        for p in points {
            self.point(*p, 3.5, Color::BLUE);
        }
        self
    }

    /// Appends a triangle mesh.
    pub fn mesh(
        &mut self,
        positions: Vec<DVec3>,
        triangles: Vec<[u32; 3]>,
        color: Color,
        shading: Shading,
    ) -> &mut Self {
        self.push(Item::Mesh {
            positions,
            normals: None,
            triangles,
            color,
            shading,
        })
    }

    /// Appends the mesh of a parametric patch f: \[0,1\]² → R³ sampled on an (nu+1)×(nv+1)
    /// grid of parameters (two triangles per grid cell), Lambert-shaded in 3D.
    pub fn parametric_surface(
        &mut self,
        f: impl Fn(f64, f64) -> DVec3,
        nu: usize,
        nv: usize,
        color: Color,
    ) -> &mut Self {
        let (nu, nv) = (nu.max(1), nv.max(1));
        let mut positions = Vec::with_capacity((nu + 1) * (nv + 1));
        for i in 0..=nu {
            for j in 0..=nv {
                positions.push(f(i as f64 / nu as f64, j as f64 / nv as f64));
            }
        }
        let idx = |i: usize, j: usize| (i * (nv + 1) + j) as u32;
        let mut triangles = Vec::with_capacity(2 * nu * nv);
        for i in 0..nu {
            for j in 0..nv {
                triangles.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
                triangles.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
            }
        }
        self.mesh(positions, triangles, color, Shading::Lambert)
    }

    /// Appends the mesh of a (g+1)×(g+1) grid of points, row-major (`points[i*(g+1)+j]`),
    /// with optional vertex normals (two triangles per grid cell).
    pub fn grid_mesh(
        &mut self,
        points: Vec<DVec3>,
        normals: Option<Vec<DVec3>>,
        g: usize,
        color: Color,
        shading: Shading,
    ) -> &mut Self {
        let n = g + 1;
        if g == 0 || points.len() != n * n {
            return self;
        }
        let normals = normals.filter(|v| v.len() == points.len());
        let idx = |i: usize, j: usize| (i * n + j) as u32;
        let mut triangles = Vec::with_capacity(2 * g * g);
        for i in 0..g {
            for j in 0..g {
                triangles.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
                triangles.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
            }
        }
        self.push(Item::Mesh {
            positions: points,
            normals,
            triangles,
            color,
            shading,
        })
    }

    /// Appends `lines + 1` isoparametric lines in each direction of a parametric patch
    /// f: \[0,1\]² → R³ (u = const and v = const), each sampled at `samples + 1` parameters.
    pub fn isolines(
        &mut self,
        f: impl Fn(f64, f64) -> DVec3,
        lines: usize,
        samples: usize,
        width: f32,
        color: Color,
    ) -> &mut Self {
        let (lines, samples) = (lines.max(1), samples.max(1));
        for k in 0..=lines {
            let c = k as f64 / lines as f64;
            let u_line: Vec<DVec3> = (0..=samples)
                .map(|s| f(c, s as f64 / samples as f64))
                .collect();
            let v_line: Vec<DVec3> = (0..=samples)
                .map(|s| f(s as f64 / samples as f64, c))
                .collect();
            self.polyline(&u_line, width, color);
            self.polyline(&v_line, width, color);
        }
        self
    }

    /// Appends a tensor control net with `rows × cols` points, row-major (docs/FORMATS.md §3.1:
    /// `points[i*cols + j]`): thin grey lines along both directions and the points.
    pub fn control_net<W: ToWorld>(&mut self, points: &[W], rows: usize, cols: usize) -> &mut Self {
        if rows * cols != points.len() {
            return self;
        }
        for i in 0..rows {
            self.polyline(&points[i * cols..(i + 1) * cols], 1.0, Color::GREY);
        }
        for j in 0..cols {
            let col: Vec<DVec3> = (0..rows).map(|i| points[i * cols + j].to_world()).collect();
            self.polyline(&col, 1.0, Color::GREY);
        }
        for p in points {
            self.point(p.to_world(), 3.0, Color::BLUE);
        }
        self
    }

    /// Appends the mesh of a triangular patch given by barycentric evaluation
    /// f(u, v, w), u + v + w = 1, on the n-fold subdivided domain (n² triangles).
    pub fn triangular_surface(
        &mut self,
        f: impl Fn(f64, f64, f64) -> DVec3,
        n: usize,
        color: Color,
    ) -> &mut Self {
        let n = n.max(1);
        // Grid point (j, k) with u = (n−j−k)/n, v = j/n, w = k/n, in the order of
        // docs/FORMATS.md §3.2 (k outer, j inner).
        let mut positions = Vec::new();
        let mut index = vec![vec![0u32; n + 1]; n + 1];
        for k in 0..=n {
            for j in 0..=n - k {
                index[j][k] = positions.len() as u32;
                let (v, w) = (j as f64 / n as f64, k as f64 / n as f64);
                positions.push(f(1.0 - v - w, v, w));
            }
        }
        let mut triangles = Vec::with_capacity(n * n);
        for k in 0..n {
            for j in 0..n - k {
                triangles.push([index[j][k], index[j + 1][k], index[j][k + 1]]);
                if j + k + 2 <= n {
                    triangles.push([index[j + 1][k], index[j + 1][k + 1], index[j][k + 1]]);
                }
            }
        }
        self.mesh(positions, triangles, color, Shading::Lambert)
    }

    /// The axis-aligned bounding box `(min, max)` of every position in the list, or `None`
    /// for a list without geometry.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        // A plain loop over each item's points (no iterator boxed per item): the editor asks
        // for the bounds of its 3-D list several times a frame.
        let mut points = self.items.iter().flat_map(|item| match item {
            Item::Polyline { points, .. } => points.as_slice(),
            Item::Point { pos, .. } | Item::Label { pos, .. } => std::slice::from_ref(pos),
            Item::Mesh { positions, .. } => positions.as_slice(),
        });
        let first = *points.next()?;
        Some(points.fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))))
    }

    /// Sets a 2D view on the bounding box of the geometry, enlarged by `margin` × its size on
    /// each side (a unit square for an empty list).
    pub fn fit_plane(&mut self, margin: f64) -> &mut Self {
        let (lo, hi) = self
            .bounds()
            .map(|(a, b)| (a.truncate(), b.truncate()))
            .unwrap_or((DVec2::ZERO, DVec2::ONE));
        let size = (hi - lo).max(DVec2::splat(1e-9));
        self.view = View::Plane {
            min: lo - size * margin,
            max: hi + size * margin,
        };
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_take_every_kind_of_item() {
        let mut l = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        assert_eq!(l.bounds(), None, "no geometry, no box");
        l.label(DVec3::new(2.0, -1.0, 0.5), "P");
        assert_eq!(
            l.bounds(),
            Some((DVec3::new(2.0, -1.0, 0.5), DVec3::new(2.0, -1.0, 0.5)))
        );
        l.polyline(
            &[DVec3::new(0.0, 3.0, 0.0), DVec3::new(1.0, 0.0, -2.0)],
            1.0,
            Color::rgb(0, 0, 0),
        );
        l.point(DVec3::new(-4.0, 0.0, 0.0), 2.0, Color::rgb(0, 0, 0));
        l.mesh(
            vec![DVec3::ZERO, DVec3::new(0.0, 0.0, 7.0), DVec3::X],
            vec![[0, 1, 2]],
            Color::rgb(0, 0, 0),
            Shading::Lambert,
        );
        assert_eq!(
            l.bounds(),
            Some((DVec3::new(-4.0, -1.0, -2.0), DVec3::new(2.0, 3.0, 7.0)))
        );
    }
}
